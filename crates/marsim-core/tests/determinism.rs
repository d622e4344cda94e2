//! Determinism: a configuration and a seed fix a run to the bit, whatever the
//! number of threads, and the digests of three short runs are pinned.

use marsim_core::config::{CaReward, Config, Rect, Restart, SpReward, preset};
use marsim_core::{StepStats, World};

/// Runs `cfg` for `steps` steps: the final digest and every step's statistics.
fn run(cfg: &Config, steps: u64) -> (String, Vec<StepStats>) {
    let mut world = World::new(cfg.clone()).expect("a valid configuration");
    let stats = (0..steps).map(|_| world.step()).collect();
    (world.digest(), stats)
}

/// The statistics as raw bits, so that `-0.0 ≠ 0.0` and NaN = NaN.
fn bits(stats: &[StepStats]) -> Vec<[u64; 16]> {
    stats.iter().map(|s| s.row().map(f64::to_bits)).collect()
}

fn preset_run(name: &str, seed: u64, steps: u64) -> Config {
    let mut cfg = preset(name).expect("presets 1, 2 and 3 exist");
    cfg.run.seed = seed;
    cfg.run.steps = steps;
    cfg
}

#[test]
fn same_config_and_seed_repeat_to_the_bit() {
    for (name, seed) in [("1", 7), ("2", 1), ("3", 12_345)] {
        let mut cfg = preset_run(name, seed, 400);
        // Deaths and restarts exercise the RNG after the layout.
        cfg.energy.loss_per_step = 1.5;
        cfg.evolution.restart = Restart::Anywhere;
        let (d1, s1) = run(&cfg, 400);
        let (d2, s2) = run(&cfg, 400);
        assert_eq!(d1, d2, "preset {name}, seed {seed}");
        assert_eq!(bits(&s1), bits(&s2), "preset {name}, seed {seed}");
        assert!(
            s1.iter().map(|s| s.deaths).sum::<u32>() > 0,
            "the run should exercise deaths"
        );
    }
}

#[test]
fn digest_tracks_the_state() {
    let cfg = preset_run("2", 3, 50);
    let mut a = World::new(cfg.clone()).unwrap();
    let mut b = World::new(cfg).unwrap();
    assert_eq!(a.digest(), b.digest());
    a.step();
    assert_ne!(a.digest(), b.digest(), "a step changes the digest");
    b.step();
    assert_eq!(a.digest(), b.digest());
}

#[test]
fn different_seeds_give_different_runs() {
    let digests: Vec<String> = [0, 1, 2, 3, 1 << 40, i64::MAX as u64]
        .iter()
        .map(|&seed| run(&preset_run("2", seed, 100), 100).0)
        .collect();
    for i in 0..digests.len() {
        for j in i + 1..digests.len() {
            assert_ne!(digests[i], digests[j], "seeds #{i} and #{j}");
        }
    }
    // Run indices of one seed are different runs too.
    let cfg = preset_run("2", 1, 100);
    let mut w0 = World::with_run_index(cfg.clone(), 0).unwrap();
    let mut w1 = World::with_run_index(cfg.clone(), 1).unwrap();
    let mut w = World::new(cfg).unwrap();
    for _ in 0..100 {
        w0.step();
        w1.step();
        w.step();
    }
    assert_ne!(w0.digest(), w1.digest());
    assert_eq!(w0.digest(), w.digest(), "World::new is run index 0");
}

/// More agents than one parallel chunk (256) several times over, on a field
/// three times the default's side.
fn parallel_config() -> Config {
    let mut cfg = preset_run("2", 99, 30);
    cfg.field.width = 300.0;
    cfg.field.height = 300.0;
    cfg.field.start_region = Rect {
        min: [3.0, 3.0],
        max: [297.0, 297.0],
    };
    cfg.agents.count = 1100;
    cfg.energy.loss_per_step = 2.0;
    cfg
}

#[test]
fn thread_count_does_not_change_the_run() {
    thread_count_does_not_change(parallel_config());
}

/// A big swarm on a tiled field: many move groups per task, and deaths.
#[test]
fn thread_count_does_not_change_a_tiled_swarm() {
    let mut cfg = preset_run("2", 5, 30);
    cfg.set("field.tiles", "[10, 10]").unwrap();
    cfg.agents.count = 2000;
    cfg.energy.loss_per_step = 2.0;
    thread_count_does_not_change(cfg);
}

/// Ten thousand agents (issue 10's size): the agents' grid is filed in
/// bands of rows on each worker, and the map's marks run beside the move.
#[test]
fn thread_count_does_not_change_ten_thousand_agents() {
    let mut cfg = preset_run("2", 5, 3);
    cfg.set("field.tiles", "[20, 25]").unwrap();
    cfg.agents.count = 10_000;
    thread_count_does_not_change_in(cfg, 3);
}

/// The readings of issue 9 that take other paths through sense and decide
/// (beams, per-agent targets, the nearest agent anywhere) stay identical
/// across thread counts too.
#[test]
fn thread_count_does_not_change_the_readings() {
    let mut cfg = parallel_config();
    for (k, v) in [
        ("sonar.marks", "beam"),
        ("sonar.mark_fraction", "0.7"),
        ("map.sp_area", "weighted"),
        ("map.sp_target", "nearest"),
        ("steering.sp_angle", "vector_sum"),
        ("collision.nearest", "any_distance"),
        ("learning.col_rule", "reversed"),
    ] {
        cfg.set(k, v).unwrap();
    }
    thread_count_does_not_change(cfg);
}

/// Sensing lists the pairs of agents the move's grouping reads only where
/// the move groups (a swarm of 256 or more, on more than one thread). A
/// world sensed in one pool (as `World::sense` does for an observation)
/// and stepped in another gives the same bits either way round: a move
/// that finds no pairs listed moves as one group.
#[test]
fn sensing_in_one_pool_and_moving_in_another_changes_no_bit() {
    let mut cfg = preset_run("2", 5, 20);
    cfg.set("field.tiles", "[5, 5]").unwrap();
    cfg.agents.count = 400;
    let pool = |k| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(k)
            .build()
            .expect("a thread pool")
    };
    let (one, two) = (pool(1), pool(2));
    let (want, want_stats) = two.install(|| run(&cfg, 20));
    for (sense_in, step_in) in [(&one, &two), (&two, &one)] {
        let mut world = World::new(cfg.clone()).expect("a valid configuration");
        let stats: Vec<StepStats> = (0..20)
            .map(|_| {
                sense_in.install(|| world.sense());
                step_in.install(|| world.step())
            })
            .collect();
        assert_eq!(world.digest(), want);
        assert_eq!(bits(&stats), bits(&want_stats));
    }
}

fn thread_count_does_not_change(cfg: Config) {
    thread_count_does_not_change_in(cfg, 30);
}

fn thread_count_does_not_change_in(cfg: Config, steps: u64) {
    let runs: Vec<(usize, String, Vec<[u64; 16]>)> = [1, 2, 4]
        .into_iter()
        .map(|k| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(k)
                .build()
                .expect("a thread pool");
            let (digest, stats) = pool.install(|| run(&cfg, steps));
            (k, digest, bits(&stats))
        })
        .collect();
    for (k, digest, stats) in &runs[1..] {
        assert_eq!(digest, &runs[0].1, "{k} threads vs 1");
        assert_eq!(stats, &runs[0].2, "{k} threads vs 1");
    }
}

/// Golden digests of preset 1, 2 and 3, seed 1, after 300 steps.
///
/// These pin the model's behaviour bit for bit: any change to the model's
/// arithmetic, order of updates or use of the RNG changes them. A deliberate
/// model change must update them (and say so in its description); to print
/// the new values, run
///
/// ```text
/// MARSIM_PRINT_DIGEST=1 cargo test -p marsim-core --test determinism golden -- --nocapture
/// ```
const GOLDEN: [(&str, &str); 3] = [
    (
        "1",
        "36d6fe479e6d925da01d7ccee2a3876630bb346e69a3c8e296474c19cce7f26e",
    ),
    (
        "2",
        "d3b61b85982628c84e3d032db78bf8e0a14baaff451554ba1b4fee3dcbcbd392",
    ),
    (
        "3",
        "cada6f417ae087f498aa1a68fbb8576c5d97c6e952ba783fb251141cea4a4441",
    ),
];

/// The same on the world of issue 9's calibration
/// (`config::issue9_calibration`), the defaults before issue 27: these were
/// `GOLDEN` until issue 27 changed the defaults, and pin that world still.
const GOLDEN_ISSUE9: [(&str, &str); 3] = [
    (
        "1",
        "42cf7ec1872184e528d50af3df390b62832b3eb2ae988d06763a8ecf6060963f",
    ),
    (
        "2",
        "2fcb4905c744c36d5fdbeadc09faae3b32d16264972fd1c57f81381706661e3c",
    ),
    (
        "3",
        "eb79b3d3a3cb115ad892789a910997b0b79211c15ed3cb99f8cc6d02986004e5",
    ),
];

/// The same on the pre-calibration world (`config::pre_calibration`): the
/// digests pinned before issue 9, unchanged, which shows that the readings
/// added since leave the earlier defaults' path bit for bit as it was.
const GOLDEN_PRE_CALIBRATION: [(&str, &str); 3] = [
    (
        "1",
        "fad086080dc36df617749631092344ea0d25678879bbdfbe07d8dd038ff7ba1b",
    ),
    (
        "2",
        "13e481cf0e2aa441af5d9c186b0718d43adb6e1d29d8923c087d5c683d80c72b",
    ),
    (
        "3",
        "83d5be62083fbfd46abb76c7be38c26428f3cb4a5a7fab8aa36e6905877dd54c",
    ),
];

/// The same on the printed world (`config::printed`, issue 34): every
/// reading in its printed form, pinned when that world was named.
const GOLDEN_PRINTED: [(&str, &str); 3] = [
    (
        "1",
        "9bb298f00acaceaa9b7f50d99b856d6c7d084106036ec8aab1d0d92734d1e2c1",
    ),
    (
        "2",
        "c1cc69da05fb7c0938dcb8b4e45a332068e10604430b9030a034e506bf4ecd40",
    ),
    (
        "3",
        "6af025c2a937bbe640727368c2c17129d2e4febfb7d2db9dbdc1982b0acd6329",
    ),
];

/// Preset `name` of Table 1 on `base`, seed 1, 300 steps.
fn preset_on(base: Config, name: &str) -> Config {
    let p = marsim_core::config::find_preset(name).expect("presets 1, 2 and 3 exist");
    let mut c = p.on(base);
    (c.run.seed, c.run.steps) = (1, 300);
    c
}

#[test]
fn golden_digests() {
    let print = std::env::var_os("MARSIM_PRINT_DIGEST").is_some();
    let mut wrong = Vec::new();
    for (pins, config) in [
        (GOLDEN, (|n| preset_run(n, 1, 300)) as fn(&str) -> Config),
        (GOLDEN_ISSUE9, |n| {
            preset_on(marsim_core::config::issue9_calibration(), n)
        }),
        (GOLDEN_PRE_CALIBRATION, |n| {
            preset_on(marsim_core::config::pre_calibration(), n)
        }),
        (GOLDEN_PRINTED, |n| {
            preset_on(marsim_core::config::printed(), n)
        }),
    ] {
        for (name, want) in pins {
            let (got, _) = run(&config(name), 300);
            if print {
                println!("preset {name}, seed 1, 300 steps: {got}");
            }
            if got != want {
                wrong.push(format!("preset {name}: got {got}, pinned {want}"));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "golden digests changed (see the comment on GOLDEN):\n{}",
        wrong.join("\n")
    );
}

#[test]
fn toml_round_trip_runs_the_same() {
    let mut cfg = preset_run("3", i64::MAX as u64, 200);
    // Values whose shortest decimal form matters, and every optional key.
    cfg.energy.g_p = 0.1 + 0.2;
    cfg.energy.loss_per_step = 1.0 / 3.0;
    cfg.steering.wall_r = std::f64::consts::PI * 0.9;
    cfg.learning.e_low = 0.123_456_789_012_345_67;
    cfg.energy.ca_reward = CaReward::OnEscape;
    cfg.energy.sp_reward = SpReward::PerPoint;
    cfg.evolution.restart = Restart::StartRegion;
    cfg.food.respawn_region = Some(Rect {
        min: [50.0, 60.0],
        max: [99.0, 99.0],
    });
    cfg.agents.count = 17;
    let text = cfg.to_toml().unwrap();
    let back = Config::from_toml(&text).unwrap();
    assert_eq!(back, cfg, "{text}");
    let (d1, s1) = run(&cfg, 200);
    let (d2, s2) = run(&back, 200);
    assert_eq!(d1, d2);
    assert_eq!(bits(&s1), bits(&s2));
}
