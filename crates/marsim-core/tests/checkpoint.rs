//! Checkpoints: a world saved at step t and resumed goes on to the bit as
//! the uninterrupted run, and a damaged file is refused, never trusted.

use marsim_core::config::{Restart, preset};
use marsim_core::record::checkpoint::{CheckpointError, FORMAT, decode};
use marsim_core::record::outcome::Outcome;
use marsim_core::{Config, StepStats, World};
use proptest::prelude::*;

fn bits(stats: &[StepStats]) -> Vec<[u64; 16]> {
    stats.iter().map(|s| s.row().map(f64::to_bits)).collect()
}

/// Deaths, restarts and food respawns all draw on the RNG: a resume that
/// lost any of its state would show here.
fn busy(name: &str, seed: u64) -> Config {
    let mut cfg = preset(name).expect("presets exist");
    cfg.run.seed = seed;
    cfg.energy.loss_per_step = 1.5;
    cfg.evolution.restart = Restart::Anywhere;
    // Small food points empty and respawn often.
    cfg.food.energy = 5.0;
    cfg
}

/// Runs `cfg` for `steps`, saving (through the file's bytes) after `at`
/// steps; returns the uninterrupted and the resumed tails and digests, and
/// whether food respawned after the checkpoint.
fn interrupted(cfg: &Config, at: u64, steps: u64) -> ([(String, Vec<StepStats>); 2], bool) {
    let mut world = World::new(cfg.clone()).expect("valid");
    for _ in 0..at {
        world.step();
    }
    let file = world.checkpoint(&Outcome::default()).expect("encodes");
    let respawned = world.food().next_id();
    let tail: Vec<StepStats> = (at..steps).map(|_| world.step()).collect();
    let (cfg2, body) = decode(&file).expect("decodes");
    assert_eq!(body.step, at);
    let mut resumed = World::resume(cfg2, body.state).expect("resumes");
    assert_eq!(resumed.step_count(), at);
    let tail2: Vec<StepStats> = (at..steps).map(|_| resumed.step()).collect();
    let respawns = world.food().next_id() > respawned;
    (
        [(world.digest(), tail), (resumed.digest(), tail2)],
        respawns,
    )
}

#[test]
fn a_resumed_world_goes_on_to_the_bit() {
    for (name, seed, at) in [("1", 3, 137), ("2", 1, 250), ("3", 8, 61)] {
        let ([(d1, s1), (d2, s2)], respawns) = interrupted(&busy(name, seed), at, 400);
        assert_eq!(d1, d2, "preset {name}");
        assert_eq!(bits(&s1), bits(&s2), "preset {name}");
        assert!(s1.iter().map(|s| s.deaths).sum::<u32>() > 0, "deaths");
        assert!(respawns, "food respawns after the checkpoint");
    }
}

#[test]
fn the_state_at_the_checkpoint_has_the_same_digest() {
    let mut world = World::new(busy("2", 5)).expect("valid");
    for _ in 0..90 {
        world.step();
    }
    let mut outcome = Outcome::default();
    outcome.totals.deaths = 7;
    let (cfg, body) = decode(&world.checkpoint(&outcome).expect("encodes")).expect("decodes");
    assert_eq!(body.outcome, outcome);
    assert_eq!(body.marsim_version, env!("CARGO_PKG_VERSION"));
    let resumed = World::resume(cfg, body.state).expect("resumes");
    assert_eq!(resumed.digest(), world.digest());
}

#[test]
fn the_configuration_in_force_is_saved_with_its_live_changes() {
    let mut cfg = busy("2", 2);
    cfg.field.tiles = [2, 2];
    cfg.agents.count = 80;
    let mut world = World::new(cfg).expect("valid");
    for _ in 0..40 {
        world.step();
    }
    world.set_live("steering.g_sp", "2.5").expect("live");
    let (cfg2, _) =
        decode(&world.checkpoint(&Outcome::default()).expect("encodes")).expect("decodes");
    assert_eq!(cfg2, *world.config());
    assert_eq!(cfg2.steering.g_sp, 2.5);
}

fn saved() -> Vec<u8> {
    let mut world = World::new(busy("2", 1)).expect("valid");
    for _ in 0..20 {
        world.step();
    }
    world.checkpoint(&Outcome::default()).expect("encodes")
}

#[test]
fn damaged_files_are_refused_with_the_reason() {
    let good = saved();
    let truncated = &good[..good.len() - 100];
    assert!(matches!(
        decode(truncated),
        Err(CheckpointError::Truncated { .. })
    ));
    assert!(matches!(
        decode(&good[..10]),
        Err(CheckpointError::Truncated { .. })
    ));
    let mut flipped = good.clone();
    flipped[good.len() / 2] ^= 0x10;
    assert!(matches!(decode(&flipped), Err(CheckpointError::Corrupted)));
    let mut newer = good.clone();
    newer[8..12].copy_from_slice(&(FORMAT + 1).to_le_bytes());
    let e = decode(&newer).expect_err("newer");
    assert!(matches!(e, CheckpointError::Newer { found } if found == FORMAT + 1));
    assert!(e.to_string().contains("newer"), "{e}");
    assert!(matches!(
        decode(b"step,map_rate\n1,0.5\n"),
        Err(CheckpointError::NotACheckpoint)
    ));
    let mut longer = good.clone();
    longer.push(0);
    assert!(matches!(
        decode(&longer),
        Err(CheckpointError::Malformed(_))
    ));
}

#[test]
fn a_state_that_does_not_fit_its_configuration_is_refused() {
    let (mut cfg, body) = decode(&saved()).expect("decodes");
    cfg.agents.count += 1;
    let e = World::resume(cfg, body.state.clone())
        .err()
        .expect("one agent short");
    assert!(e.to_string().contains("agents.count"), "{e}");
    let (cfg, mut state) = {
        let (c, b) = decode(&saved()).expect("decodes");
        (c, b.state)
    };
    state.searched.pop();
    let e = World::resume(cfg, state).err().expect("flags short");
    assert!(e.to_string().contains("search points"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Any step of any seed, tiled or not: the resumed run is the run.
    #[test]
    fn resuming_anywhere_changes_nothing(seed in 0u64..1_000, at in 1u64..120, tiled in any::<bool>()) {
        let mut cfg = busy("2", seed);
        if tiled {
            cfg.field.tiles = [2, 1];
            cfg.agents.count = 40;
        }
        let ([(d1, s1), (d2, s2)], _) = interrupted(&cfg, at, 130);
        prop_assert_eq!(d1, d2);
        prop_assert_eq!(bits(&s1), bits(&s2));
    }
}
