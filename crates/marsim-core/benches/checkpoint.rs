//! Checkpoints at 20 and 10 000 agents (preset 2, tiled as in the `step`
//! bench, after 50 steps): encoding a world's file, and decoding one and
//! resuming its world, and a seek on the timeline of the paper's run. The
//! file sizes are printed beside the times.
//!
//! ```text
//! cargo bench -p marsim-core --bench checkpoint
//! ```

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use marsim_core::World;
use marsim_core::config::find_preset;
use marsim_core::record::checkpoint::decode;
use marsim_core::record::live::Changes;
use marsim_core::record::outcome::Outcome;
use marsim_core::record::timeline::{KEYFRAME_EVERY, Timeline};

fn world(n: usize, tiles: [usize; 2]) -> World {
    let mut cfg = find_preset("2").expect("preset 2 exists").config();
    cfg.field.tiles = tiles;
    cfg.agents.count = n;
    let mut w = World::new(cfg).expect("a valid configuration");
    for _ in 0..50 {
        w.step();
    }
    w
}

fn checkpoints(c: &mut Criterion) {
    for (n, tiles) in [(20, [1, 1]), (10_000, [20, 25])] {
        let w = world(n, tiles);
        let file = w.checkpoint(&Outcome::default()).expect("encodes");
        println!("checkpoint of {n} agents: {} bytes", file.len());
        c.bench_function(&format!("checkpoint/write_{n}_agents"), |b| {
            b.iter(|| black_box(w.checkpoint(&Outcome::default()).expect("encodes")))
        });
        c.bench_function(&format!("checkpoint/resume_{n}_agents"), |b| {
            b.iter(|| {
                let (cfg, body) = decode(black_box(&file)).expect("decodes");
                black_box(World::resume(cfg, body.state).expect("resumes"))
            })
        });
    }
}

/// A seek on the timeline of the paper's run (preset 2, 20 agents, 3000
/// steps): the worst case steps 99 from the keyframe at 2900.
fn seeks(c: &mut Criterion) {
    let cfg = find_preset("2").expect("preset 2 exists").config();
    let end = cfg.run.steps;
    let world = World::new(cfg).expect("a valid configuration");
    let tl = Timeline::record(
        world,
        Outcome::default(),
        Changes::default(),
        end,
        KEYFRAME_EVERY,
        |_, _, _| {},
    );
    c.bench_function("timeline/seek_to_2999_of_3000_20_agents", |b| {
        b.iter(|| black_box(tl.seek(black_box(2999)).expect("seeks")))
    });
    c.bench_function("timeline/seek_to_1234_of_3000_20_agents", |b| {
        b.iter(|| black_box(tl.seek(black_box(1234)).expect("seeks")))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = checkpoints, seeks
}
criterion_main!(benches);
