//! The step under outside control (`World::step_under`), which the RL
//! environment drives: with the paper's own learning as the policy it
//! walks `World::step`'s course to the bit; sensing ahead for an
//! observation changes nothing; observations and turns read as documented.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use marsim_core::config::preset;
use marsim_core::{Config, Control, OBSERVATION, World};

/// Preset 3 with a costly step, so that agents die and evolution copies.
fn dying() -> Config {
    let mut cfg = preset("3").unwrap();
    cfg.set("energy.loss_per_step", "1.5").unwrap();
    cfg
}

#[test]
fn the_paper_learning_as_policy_walks_the_paper_course_to_the_bit() {
    let mut paper = World::new(dying()).unwrap();
    let mut env = World::new(dying()).unwrap();
    let mut obs = vec![0.0f32; env.agents().len() * OBSERVATION];
    let mut deaths = 0;
    for _ in 0..400 {
        let gains = env.paper_gains();
        env.observe(&mut obs); // sensing ahead, as the env does
        env.step_under(Control::Gains(&gains), true);
        paper.step();
        deaths += paper.deaths().len();
        let (a, b) = (paper.agents(), env.agents());
        assert_eq!(a.pos, b.pos, "step {}", paper.step_count());
        assert_eq!(a.energy, b.energy);
        assert_eq!(a.fitness, b.fitness);
        assert_eq!(
            env.paper_gains().iter().map(|g| g[0]).collect::<Vec<_>>(),
            a.g_fp
        );
    }
    assert!(deaths > 20, "evolution ran: {deaths} deaths");
    let gains = env.paper_gains();
    env.set_gains(&gains);
    assert_eq!(env.digest(), paper.digest());
}

#[test]
fn sensing_ahead_changes_no_bit() {
    let (mut a, mut b) = (World::new(dying()).unwrap(), World::new(dying()).unwrap());
    let mut obs = vec![0.0f32; a.agents().len() * OBSERVATION];
    for _ in 0..200 {
        a.step();
        b.observe(&mut obs);
        b.sense();
        b.step();
    }
    assert_eq!(a.digest(), b.digest());
}

#[test]
fn an_observation_reads_as_documented() {
    let mut w = World::new(preset("2").unwrap()).unwrap();
    let n = w.agents().len();
    let mut obs = vec![f32::NAN; n * OBSERVATION];
    w.observe(&mut obs);
    assert!(obs.iter().all(|x| x.is_finite()), "every entry written");
    let e_max = w.config().energy.e_max;
    let max = w.gain_max();
    let (mut foods, mut neighbours) = (0, 0);
    for (i, o) in obs.chunks(OBSERVATION).enumerate() {
        assert!(
            o[..8].iter().all(|&d| (0.0..=1.0).contains(&d)),
            "sonars scaled"
        );
        for k in [8, 11, 14] {
            let (s, c) = (f64::from(o[k]), f64::from(o[k + 1]));
            assert!(
                (s * s + c * c - 1.0).abs() < 1e-5 || (s, c) == (0.0, 0.0),
                "a bearing"
            );
            assert!((0.0..=1.0).contains(&o[k + 2]));
        }
        // The bearings, read from the kept facing without an angle, are the
        // angle's sine and cosine: the food point's, and the nearest agent's
        // as perception measured it (D_r's bearing).
        let p = &w.perceptions()[i];
        let (pos, heading) = (w.agents().pos[i], w.agents().heading[i]);
        if let Some(k) = p.food_target {
            let d = w.food().points()[k].pos - pos;
            let b = d.y.atan2(d.x) - heading;
            assert!(
                (f64::from(o[8]) - b.sin()).abs() < 1e-6,
                "food sin, agent {i}"
            );
            assert!(
                (f64::from(o[9]) - b.cos()).abs() < 1e-6,
                "food cos, agent {i}"
            );
            foods += 1;
        }
        if let Some(nb) = p.nearest.as_ref() {
            assert!(
                (f64::from(o[14]) - nb.bearing.sin()).abs() < 1e-6,
                "agent {i}"
            );
            assert!(
                (f64::from(o[15]) - nb.bearing.cos()).abs() < 1e-6,
                "agent {i}"
            );
            neighbours += 1;
        }
        assert_eq!(o[17], (w.agents().energy[i] / e_max) as f32);
        assert_eq!(o[18], (w.agents().g_fp[i] / max[0]) as f32);
        assert_eq!(o[21], (w.config().steering.g_wall / max[3]) as f32);
    }
    assert!(
        foods > 0 && neighbours > 0,
        "{foods} food bearings, {neighbours} neighbours"
    );
}

#[test]
fn a_zero_turn_goes_straight_ahead() {
    let mut w = World::new(preset("2").unwrap()).unwrap();
    let before = w.agents().pos.clone();
    let heading = w.agents().heading.clone();
    let turns = vec![0.0; before.len()];
    let stats = w.step_under(Control::Steer(&turns), true);
    let speed = w.config().agents.speed;
    let mut straight = 0;
    for i in 0..before.len() {
        let step = w.agents().pos[i] - before[i];
        let ahead = glam::DVec2::new(heading[i].cos(), heading[i].sin()) * speed;
        if (step - ahead).length() < 1e-12 {
            straight += 1;
        }
    }
    // Every unblocked agent moved straight ahead at full speed.
    assert!(
        straight + stats.collisions as usize >= before.len(),
        "{straight} straight"
    );
    assert!(straight > 0);
}

#[test]
fn a_world_without_no_agent_goes_on_to_the_same_bits() {
    let (mut a, mut b) = (World::new(dying()).unwrap(), World::new(dying()).unwrap());
    let n = a.agents().len();
    let (mut oa, mut ob) = (vec![0.0f32; n * OBSERVATION], vec![0.0f32; n * OBSERVATION]);
    for t in 0..300 {
        // G_sp and G_wall off the paper's, so that the observations show
        // whether the last action's gains went with the agents.
        let max = a.gain_max();
        let odd = |g: Vec<[f64; 4]>| -> Vec<[f64; 4]> {
            g.iter()
                .map(|g| [g[0], g[1], 0.5 * max[2], 0.25 * max[3]])
                .collect()
        };
        let (ga, gb) = (odd(a.paper_gains()), odd(b.paper_gains()));
        a.step_under(Control::Gains(&ga), true);
        b.step_under(Control::Gains(&gb), true);
        if t % 100 == 50 {
            b = b.without_agents(&vec![false; n]).unwrap().unwrap();
        }
        a.observe(&mut oa);
        b.observe(&mut ob);
        assert_eq!(oa, ob, "step {t}");
        assert_eq!(a.paper_gains(), b.paper_gains());
    }
    assert_eq!(a.digest(), b.digest());
}

#[test]
fn the_removed_agents_are_gone_and_the_rest_renumbered_in_order() {
    let mut w = World::new(dying()).unwrap();
    let n = w.agents().len();
    while w.deaths().len() < 2 {
        let g = w.paper_gains();
        w.step_under(Control::Gains(&g), true);
    }
    let mut gone = vec![false; n];
    for d in w.deaths() {
        gone[d.agent as usize] = true;
    }
    let rest = w.without_agents(&gone).unwrap().unwrap();
    let keep: Vec<usize> = (0..n).filter(|&i| !gone[i]).collect();
    let (a, b) = (w.agents(), rest.agents());
    assert_eq!(b.len(), keep.len());
    assert_eq!(rest.config().agents.count, keep.len());
    for (j, &i) in keep.iter().enumerate() {
        assert_eq!(
            (b.pos[j], b.energy[j], b.fitness[j]),
            (a.pos[i], a.energy[i], a.fitness[i])
        );
        assert_eq!(
            b.history
                .fitness(j, rest.config().evolution.fitness_weights),
            a.fitness[i]
        );
        let parent = a.parent[i].and_then(|p| keep.iter().position(|&k| k == p as usize));
        assert_eq!(b.parent[j], parent.map(|p| p as u32), "agent {i}");
    }
    assert_eq!(rest.step_count(), w.step_count());
    assert!(w.without_agents(&vec![true; n]).unwrap().is_none());
}

#[test]
fn an_agent_alone_sees_no_agent() {
    let mut w = World::new(preset("2").unwrap()).unwrap();
    let n = w.agents().len();
    let mut obs = vec![0.0f32; n * OBSERVATION];
    w.observe(&mut obs);
    let seen = (0..n).filter(|i| obs[i * OBSERVATION + 16] < 1.0).count();
    assert!(seen > 0, "some agent sees another at the start");
    let gone: Vec<bool> = (0..n).map(|i| i != 0).collect();
    let mut alone = w.without_agents(&gone).unwrap().unwrap();
    let mut one = vec![0.0f32; OBSERVATION];
    alone.observe(&mut one);
    assert_eq!(one[14..17], [0.0, 0.0, 1.0]);
    // Fewer bodies can only lengthen an echo.
    assert!(
        (0..8).all(|k| one[k] >= obs[k]),
        "{:?} against {:?}",
        &one[..8],
        &obs[..8]
    );
}
