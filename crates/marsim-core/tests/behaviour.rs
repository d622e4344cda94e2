//! End-to-end behaviour: short runs whose outcome follows from the model's
//! rules (eqs (3)–(10) and section 3.4), so that a wrong model fails them.

use marsim_core::config::{CaReward, Config, Rect};
use marsim_core::{StepStats, World};

/// Table 1's condition `name` on the pre-calibration world, where these
/// tests' hand-computed cases are laid out.
fn preset(name: &str) -> Result<Config, marsim_core::ConfigError> {
    let p = marsim_core::config::find_preset(name).expect("presets 1, 2 and 3 exist");
    Ok(p.on(marsim_core::config::pre_calibration()))
}

fn world(cfg: Config) -> World {
    World::new(cfg).expect("a valid configuration")
}

/// Food out of reach: one point in the far corner from the start region.
fn far_food(cfg: &mut Config) {
    cfg.food.positions = vec![[95.0, 95.0]];
}

/// Runs `steps` steps, calling `check(before, after, stats)` after each.
fn run_checking(w: &mut World, steps: u64, mut check: impl FnMut(&Snapshot, &World, &StepStats)) {
    for _ in 0..steps {
        let before = Snapshot::of(w);
        let stats = w.step();
        check(&before, w, &stats);
    }
}

/// The per-agent state before a step.
struct Snapshot {
    energy: Vec<f64>,
    last_food: Vec<Option<marsim_core::model::food::FoodId>>,
    deaths: Vec<u32>,
}

impl Snapshot {
    fn of(w: &World) -> Self {
        let a = w.agents();
        Self {
            energy: a.energy.clone(),
            last_food: a.last_food.clone(),
            deaths: a.deaths.clone(),
        }
    }
}

/// With E_spmax = 0 (and G_sp = 0, no band reward) the only income is food,
/// eq (4): an agent that reached no food point ends every step with at most
/// its energy minus ΔE_loss, and one that did with at most E_reumax more.
/// The same run with E_spmax = 2 must break the first bound, or the check
/// would not see search rewards at all.
#[test]
fn without_e_spmax_only_food_pays() {
    let setup = |e_spmax: f64| {
        let mut cfg = preset("1").unwrap();
        cfg.energy.e_spmax = e_spmax;
        cfg.energy.ca_reward = CaReward::None;
        world(cfg)
    };
    let mut w = setup(0.0);
    let (loss, e_reumax) = (w.config().energy.loss_per_step, w.config().food.e_reumax);
    let mut visits = 0;
    run_checking(&mut w, 600, |before, w, stats| {
        let a = w.agents();
        for i in 0..a.len() {
            if a.deaths[i] != before.deaths[i] {
                continue;
            }
            let (e0, e1) = (before.energy[i], a.energy[i]);
            if a.last_food[i] == before.last_food[i] {
                assert!(
                    e1 <= e0 - loss,
                    "step {}: agent {i} earned {e0} → {e1} without food",
                    stats.step
                );
            } else {
                visits += 1;
                assert!(
                    e1 <= e0 - loss + e_reumax + 1e-9,
                    "step {}: agent {i} earned {e0} → {e1} at food",
                    stats.step
                );
            }
        }
    });
    assert!(visits > 0, "the run should reach some food");
    assert!(
        w.map().rate() > 0.0,
        "sensing maps walls even without rewards"
    );

    let mut w = setup(2.0);
    let mut paid = 0;
    run_checking(&mut w, 600, |before, w, _| {
        let a = w.agents();
        paid += (0..a.len())
            .filter(|&i| {
                a.deaths[i] == before.deaths[i]
                    && a.last_food[i] == before.last_food[i]
                    && a.energy[i] > before.energy[i] - loss
            })
            .count();
    });
    assert!(
        paid > 0,
        "with E_spmax > 0 the map creation reward of eq (6) is paid"
    );
}

/// One agent, no food within reach, no neighbours, no search reward: its
/// energy falls by exactly ΔE_loss a step (eq (3)), G_fp rises by G_fpup
/// once E < E_low (eq (8)) up to G_fpmax, and it dies in the first step its
/// energy would go below zero (E = 0 is still alive), restarting with the
/// initial energy and, with nobody to copy, the initial gains.
#[test]
fn a_lone_starving_agent_dies_on_time() {
    let mut cfg = preset("2").unwrap();
    cfg.agents.count = 1;
    cfg.energy.loss_per_step = 5.0;
    cfg.energy.e_spmax = 0.0;
    far_food(&mut cfg);
    let mut w = world(cfg.clone());
    let l = &cfg.learning;
    // E_low = 0.35 · 200 = 70: reached at step 6 (not below it), passed at 7.
    for k in 1..=20u32 {
        let stats = w.step();
        let a = w.agents();
        assert_eq!(a.energy[0], 100.0 - 5.0 * f64::from(k), "step {k}");
        assert_eq!(stats.deaths, 0, "step {k}");
        let want = (l.g_fp + l.g_fpup * f64::from(k.saturating_sub(6))).min(l.g_fpmax);
        assert!(
            (a.g_fp[0] - want).abs() < 1e-9,
            "step {k}: G_fp {} ≠ {want}",
            a.g_fp[0]
        );
        assert_eq!(a.g_col[0], l.g_col, "no neighbour, no change of G_col");
    }
    assert_eq!(w.agents().g_fp[0], l.g_fpmax);
    let stats = w.step();
    assert_eq!(stats.deaths, 1, "E = −5 < 0 at step 21");
    let d = w.deaths()[0];
    assert_eq!((d.step, d.agent, d.parent), (21, 0, None));
    let a = w.agents();
    assert_eq!(a.energy[0], cfg.agents.initial_energy);
    assert_eq!((a.g_fp[0], a.g_col[0]), (l.g_fp, l.g_col));
    assert_eq!((d.g_fp, d.g_col), (l.g_fp, l.g_col));
    assert_eq!(a.deaths[0], 1);
}

/// Food out of reach and a high loss: agents die, and each dead agent takes
/// the gains of the fittest agent that survived the step, then restarts with
/// the initial energy.
#[test]
fn the_dead_copy_the_fittest_survivor() {
    let mut cfg = preset("2").unwrap();
    cfg.energy.loss_per_step = 5.0;
    far_food(&mut cfg);
    let mut w = world(cfg.clone());
    // The most an agent can lose in a step: ΔE_loss and the full punishment
    // of eq (5) (D_r = 0); food, band and search rewards are never negative.
    let worst = cfg.energy.loss_per_step + cfg.energy.g_p * cfg.energy.e_max;
    let mut deaths = 0;
    run_checking(&mut w, 60, |before, w, stats| {
        let a = w.agents();
        let dead: Vec<usize> = w.deaths().iter().map(|d| d.agent as usize).collect();
        assert_eq!(stats.deaths as usize, dead.len());
        for i in 0..a.len() {
            let died = dead.contains(&i);
            assert_eq!(a.deaths[i], before.deaths[i] + u32::from(died), "agent {i}");
            if before.energy[i] >= worst {
                assert!(
                    !died,
                    "step {}: agent {i} died with {} ≥ {worst} before the step",
                    stats.step, before.energy[i]
                );
            }
        }
        for d in w.deaths() {
            deaths += 1;
            let (i, p) = (
                d.agent as usize,
                d.parent.expect("someone survives") as usize,
            );
            assert_ne!(p, i);
            assert!(!dead.contains(&p), "the parent {p} survived the step");
            assert!(a.energy[p] >= 0.0);
            assert_eq!(
                (a.g_fp[i], a.g_col[i]),
                (d.g_fp, d.g_col),
                "the dead took the event's gains"
            );
            assert_eq!(
                (a.g_fp[p], a.g_col[p]),
                (d.g_fp, d.g_col),
                "the event's gains are the parent's"
            );
            assert_eq!(a.energy[i], cfg.agents.initial_energy);
            assert_eq!(a.parent[i], Some(p as u32));
            assert_eq!(d.parent_fitness, a.fitness[p]);
            for j in (0..a.len()).filter(|j| !dead.contains(j)) {
                assert!(
                    a.fitness[p] >= a.fitness[j],
                    "parent {p} is not fitter than survivor {j}"
                );
            }
        }
    });
    assert!(
        deaths >= 5,
        "a loss of 5 a step kills within 60 steps ({deaths} deaths)"
    );
}

/// Eq (4): reaching a food point pays E_reumax, or only what is left below
/// E_max, and drains the point by as much; the agent never takes from the
/// point it visited last.
#[test]
fn food_pays_eq_4_and_is_not_revisited() {
    for (initial, capped) in [(100.0, false), (190.0, true)] {
        let mut cfg = preset("2").unwrap();
        cfg.agents.count = 1;
        cfg.agents.initial_energy = initial;
        cfg.energy.e_spmax = 0.0;
        // Steer by the food point alone, straight at it.
        (cfg.steering.g_wall, cfg.steering.g_sp, cfg.learning.g_col) = (0.0, 0.0, 0.0);
        cfg.field.start_region = Rect {
            min: [9.0, 9.0],
            max: [12.0, 12.0],
        };
        cfg.food.positions = vec![[16.0, 10.5], [90.0, 90.0]];
        let (loss, e_max, e_reumax, food) = (
            cfg.energy.loss_per_step,
            cfg.energy.e_max,
            cfg.food.e_reumax,
            cfg.food.energy,
        );
        let mut w = world(cfg);
        let mut visit = None;
        for _ in 0..15 {
            let e0 = w.agents().energy[0];
            let stats = w.step();
            if stats.food_visits > 0 {
                visit = Some((stats.step, e0));
                break;
            }
            assert_eq!(w.agents().energy[0], e0 - loss);
        }
        let (step, e0) = visit.expect("the agent reaches the food point 5 units ahead");
        let a = w.agents();
        let f = w.food().points()[0];
        assert_eq!(a.last_food[0], Some(f.id));
        let paid = a.energy[0] - (e0 - loss);
        if capped {
            assert!(
                (a.energy[0] - e_max).abs() < 1e-9,
                "step {step}: filled to E_max, not {}",
                a.energy[0]
            );
            assert!(paid < e_reumax);
        } else {
            assert_eq!(paid, e_reumax);
        }
        assert!(
            (food - f.energy - paid).abs() < 1e-9,
            "the point gave {} but paid {paid}",
            food - f.energy
        );
        // The next target is the other point, 80 units away: no more food.
        for _ in 0..30 {
            assert_eq!(w.step().food_visits, 0);
        }
        assert_eq!(w.food().points()[0], f);
    }
}

/// A single agent senses walls from the start: the map grows within 200 steps.
#[test]
fn a_single_agent_maps() {
    let mut cfg = preset("2").unwrap();
    cfg.agents.count = 1;
    let mut w = world(cfg);
    let mut rates = (0..200).map(|_| w.step().map_rate);
    assert!(rates.any(|r| r > 0.0));
}

// The ordering of the three presets (section 4.2) is a calibration claim,
// not a rule of the model: it is tested with the reproduction, after the
// constants the paper leaves open are calibrated.

/// The window's inspector asks `World::fuzzy` for the rules that fired: it
/// recomputes them from the perceived nearest agent, and its angle is the
/// ΔS_col the agent steered by, to the bit; rules fire only with an agent
/// within the perception range.
#[test]
fn the_fuzzy_record_is_the_inference_the_agent_steered_by() {
    let mut w = world(preset("2").expect("preset 2 exists"));
    assert_eq!(w.fuzzy(0), None, "no inference before the first step");
    let (mut fired, mut idle) = (0, 0);
    for _ in 0..200 {
        w.step();
        for (i, p) in w.perceptions().iter().enumerate() {
            let f = w.fuzzy(i).expect("every agent has perceived");
            assert_eq!(f.angle.to_bits(), p.angles.col.to_bits(), "agent {i}");
            let any = f.fired.iter().any(|r| r.2 > 0.0);
            assert_eq!(any, p.nearest.is_some(), "agent {i}");
            if any { fired += 1 } else { idle += 1 }
        }
    }
    assert_eq!(w.fuzzy(w.agents().len()), None);
    assert!(
        fired > 0 && idle > 0,
        "{fired} with rules fired, {idle} without"
    );
}
