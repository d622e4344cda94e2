//! Property tests: random valid configurations and seeds, invariants checked
//! after every step.
//!
//! Each case starts from one of the three Table 1 presets and perturbs a few
//! keys within their valid ranges, then runs a [`World`] for 100–200 steps.
//! After every step it checks that nothing is NaN, that every agent is inside
//! the field and clear of every wall by one radius, that no two agents
//! overlap, that energies and gains stay within their bounds, that the map
//! creation rate never decreases, that the population is constant, and that
//! the step's statistics and death events agree with the state.

use marsim_core::config::{
    CaReward, Config, FitnessWeights, FpRule, OnBlock, Restart, Selection, SpReward, SpTarget,
    WallSense,
};
use marsim_core::{StepStats, World};
use proptest::prelude::*;

/// Table 1's condition `name` on the pre-calibration world, where these
/// tests' hand-computed cases are laid out.
fn preset(name: &str) -> Result<Config, marsim_core::ConfigError> {
    let p = marsim_core::config::find_preset(name).expect("presets 1, 2 and 3 exist");
    Ok(p.on(marsim_core::config::pre_calibration()))
}

/// Relative slack for the geometric checks: positions are computed in
/// floating point, the model's own checks are exact comparisons.
const SLACK: f64 = 1.0 - 1e-9;

fn ca_reward() -> impl Strategy<Value = CaReward> {
    prop_oneof![
        Just(CaReward::Band),
        Just(CaReward::OnEscape),
        Just(CaReward::None)
    ]
}

fn sp_reward() -> impl Strategy<Value = SpReward> {
    prop_oneof![Just(SpReward::PerStep), Just(SpReward::PerPoint)]
}

fn fp_rule() -> impl Strategy<Value = FpRule> {
    prop_oneof![Just(FpRule::ThreeBand), Just(FpRule::TwoBand)]
}

fn restart() -> impl Strategy<Value = Restart> {
    prop_oneof![
        Just(Restart::InPlace),
        Just(Restart::StartRegion),
        Just(Restart::Anywhere)
    ]
}

fn on_block() -> impl Strategy<Value = OnBlock> {
    prop_oneof![Just(OnBlock::Slide), Just(OnBlock::Stop)]
}

fn select() -> impl Strategy<Value = Selection> {
    prop_oneof![Just(Selection::Fitness), Just(Selection::Energy)]
}

fn wall_sense() -> impl Strategy<Value = WallSense> {
    prop_oneof![Just(WallSense::Walls), Just(WallSense::Objects)]
}

fn sp_target() -> impl Strategy<Value = SpTarget> {
    prop_oneof![Just(SpTarget::Centre), Just(SpTarget::CentreThenNearest)]
}

fn fitness_weights() -> impl Strategy<Value = FitnessWeights> {
    prop_oneof![Just(FitnessWeights::Linear), Just(FitnessWeights::Uniform)]
}

/// A valid configuration: a preset with some keys perturbed, and a step count.
fn config() -> impl Strategy<Value = (Config, u64)> {
    let scalars = (
        prop::sample::select(vec!["1", "2", "3"]),
        1usize..40,
        0.0f64..2.0,
        (0.0f64..=1.0, 0.0f64..=1.0),
        0.0f64..10.0,
        0.0f64..0.05,
        0u64..=i64::MAX as u64,
        1.0f64..=200.0,
        0.0f64..5.0,
        on_block(),
    );
    let modes = (
        ca_reward(),
        sp_reward(),
        fp_rule(),
        restart(),
        select(),
        wall_sense(),
        sp_target(),
        fitness_weights(),
    );
    (scalars, modes, 100u64..=200).prop_map(|(s, m, steps)| {
        let (name, count, loss, (a, b), g_sp, g_p, seed, initial, e_spmax, on_block) = s;
        let mut c = preset(name).expect("presets 1, 2 and 3 exist");
        c.run.seed = seed;
        c.run.steps = steps;
        c.agents.count = count;
        c.agents.initial_energy = initial;
        c.agents.on_block = on_block;
        c.energy.loss_per_step = loss;
        c.energy.g_p = g_p;
        c.energy.e_spmax = e_spmax;
        c.learning.e_low = a.min(b);
        c.learning.e_high = a.max(b);
        c.steering.g_sp = g_sp;
        (
            c.energy.ca_reward,
            c.energy.sp_reward,
            c.learning.fp_rule,
            c.evolution.restart,
        ) = (m.0, m.1, m.2, m.3);
        (
            c.evolution.select,
            c.steering.wall_sense,
            c.map.sp_target,
            c.evolution.fitness_weights,
        ) = (m.4, m.5, m.6, m.7);
        (c, steps)
    })
}

/// What the checks remember from the step before.
struct Before {
    map_rate: f64,
    searched: usize,
    last_food: Vec<Option<marsim_core::model::food::FoodId>>,
}

impl Before {
    fn of(world: &World) -> Self {
        Self {
            map_rate: world.map().rate(),
            searched: world.map().searched_count(),
            last_food: world.agents().last_food.clone(),
        }
    }
}

/// Every invariant of the state after one step.
fn check(
    world: &World,
    stats: &StepStats,
    before: &Before,
    scratch: &mut Vec<u32>,
) -> Result<(), TestCaseError> {
    let cfg = world.config();
    let a = world.agents();
    let n = cfg.agents.count;
    let r = cfg.agents.radius;
    let step = world.step_count();

    // Population and array lengths.
    prop_assert_eq!(a.len(), n);
    for len in [
        a.heading.len(),
        a.energy.len(),
        a.g_fp.len(),
        a.g_col.len(),
        a.fitness.len(),
    ] {
        prop_assert_eq!(len, n);
    }
    for len in [
        a.last_food.len(),
        a.in_danger.len(),
        a.parent.len(),
        a.deaths.len(),
    ] {
        prop_assert_eq!(len, n);
    }

    // No NaN anywhere.
    for (i, p) in a.pos.iter().enumerate() {
        prop_assert!(
            p.x.is_finite() && p.y.is_finite(),
            "step {}: agent {} at {:?}",
            step,
            i,
            p
        );
    }
    for (name, v) in [
        ("heading", &a.heading),
        ("energy", &a.energy),
        ("g_fp", &a.g_fp),
        ("g_col", &a.g_col),
        ("fitness", &a.fitness),
    ] {
        prop_assert!(
            v.iter().all(|x| x.is_finite()),
            "step {}: non-finite {}: {:?}",
            step,
            name,
            v
        );
    }
    prop_assert!(
        stats.row().iter().all(|x| x.is_finite()),
        "step {}: non-finite stats {:?}",
        step,
        stats
    );
    for d in world.deaths() {
        prop_assert!(
            d.parent_fitness.is_finite() && d.g_fp.is_finite() && d.g_col.is_finite(),
            "{:?}",
            d
        );
    }

    // Headings in (−π, π].
    for &h in &a.heading {
        prop_assert!(
            h > -std::f64::consts::PI && h <= std::f64::consts::PI,
            "step {}: heading {}",
            step,
            h
        );
    }

    // Inside the field, outside every obstacle, one radius from every wall.
    for (i, p) in a.pos.iter().enumerate() {
        prop_assert!(
            world.arena().is_free(*p, r * SLACK, scratch),
            "step {}: agent {} at {:?} is not free",
            step,
            i,
            p
        );
    }

    // No two bodies overlap.
    for i in 0..n {
        for j in i + 1..n {
            let d = (a.pos[i] - a.pos[j]).length();
            prop_assert!(
                d >= 2.0 * r * SLACK,
                "step {}: agents {} and {} overlap at distance {}",
                step,
                i,
                j,
                d
            );
        }
    }

    // Energy within [0, E_max]: the dead (E < 0) have restarted this step.
    let e_max = cfg.energy.e_max;
    for (i, &e) in a.energy.iter().enumerate() {
        prop_assert!(
            (0.0..=e_max).contains(&e),
            "step {}: agent {} energy {} outside [0, {}]",
            step,
            i,
            e,
            e_max
        );
    }

    // Gains within their bounds.
    let l = &cfg.learning;
    for i in 0..n {
        prop_assert!(
            (0.0..=l.g_fpmax).contains(&a.g_fp[i]),
            "step {}: g_fp[{}] = {}",
            step,
            i,
            a.g_fp[i]
        );
        prop_assert!(
            (0.0..=l.g_colmax).contains(&a.g_col[i]),
            "step {}: g_col[{}] = {}",
            step,
            i,
            a.g_col[i]
        );
    }

    // The map only grows; the statistics report it.
    let rate = world.map().rate();
    prop_assert!(
        (0.0..=1.0).contains(&rate),
        "step {}: map rate {}",
        step,
        rate
    );
    prop_assert!(
        rate >= before.map_rate,
        "step {}: map rate fell from {} to {}",
        step,
        before.map_rate,
        rate
    );
    prop_assert_eq!(stats.map_rate.to_bits(), rate.to_bits());
    let searched = world.map().searched_count();
    prop_assert_eq!(
        searched,
        world.map().searched().iter().filter(|&&s| s).count()
    );
    // Each agent is credited with the points that were unsearched at the
    // snapshot, so the credited total is at least the map's growth.
    let grown = (searched - before.searched) as u32;
    prop_assert!(
        stats.new_points >= grown,
        "step {}: {} new points credited, map grew by {}",
        step,
        stats.new_points,
        grown
    );
    if n == 1 {
        prop_assert_eq!(stats.new_points, grown);
    }

    // Statistics agree with the state.
    prop_assert_eq!(
        stats.unsearched_points as usize,
        world.map().len() - searched
    );
    prop_assert_eq!(stats.step, step);
    prop_assert_eq!(stats.collisions, stats.blocked_wall + stats.blocked_agent);
    prop_assert!(stats.collisions as usize <= n);
    prop_assert_eq!(
        stats.in_danger as usize,
        a.in_danger.iter().filter(|&&d| d).count()
    );
    let tol = 1e-9 * stats.mean_fitness.abs().max(1.0);
    prop_assert!(
        stats.min_fitness <= stats.mean_fitness + tol
            && stats.mean_fitness <= stats.max_fitness + tol,
        "{:?}",
        stats
    );
    // A visit sets the visitor's last food point to the one reached, which
    // is never the one it visited before.
    let visitors = (0..n)
        .filter(|&i| a.last_food[i] != before.last_food[i])
        .count();
    prop_assert_eq!(stats.food_visits as usize, visitors);

    // Deaths: each dead agent took its parent's gains and restarted.
    prop_assert_eq!(stats.deaths as usize, world.deaths().len());
    let dead: Vec<usize> = world.deaths().iter().map(|d| d.agent as usize).collect();
    for d in world.deaths() {
        let i = d.agent as usize;
        prop_assert_eq!(d.step, step);
        prop_assert_eq!(a.energy[i], cfg.agents.initial_energy);
        prop_assert_eq!(a.g_fp[i], d.g_fp);
        prop_assert_eq!(a.g_col[i], d.g_col);
        prop_assert_eq!(a.parent[i], d.parent);
        match d.parent {
            Some(p) => {
                let p = p as usize;
                prop_assert!(
                    !dead.contains(&p),
                    "step {}: parent {} of {} died too",
                    step,
                    p,
                    i
                );
                prop_assert_eq!(a.g_fp[p], d.g_fp);
                prop_assert_eq!(a.g_col[p], d.g_col);
                prop_assert_eq!(a.fitness[p], d.parent_fitness);
            }
            None => {
                prop_assert_eq!(dead.len(), n, "no parent although some agent lived");
                prop_assert_eq!(d.g_fp, l.g_fp);
                prop_assert_eq!(d.g_col, l.g_col);
            }
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn invariants_hold_after_every_step((cfg, steps) in config()) {
        cfg.validate().expect("the strategy makes valid configurations");
        let mut world = World::new(cfg).expect("a valid configuration lays out");
        let mut scratch = Vec::new();
        let mut before = Before::of(&world);
        for _ in 0..steps {
            let stats = world.step();
            check(&world, &stats, &before, &mut scratch)?;
            before = Before::of(&world);
        }
    }
}
