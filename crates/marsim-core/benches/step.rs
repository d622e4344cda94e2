//! `World::step` at 20, 1 000, 10 000 and 100 000 agents, on one thread and
//! on two.
//!
//! Each size is preset 2 with its layout repeated over the field by
//! `field.tiles` and 20 agents per tile (preset 2's own density): 1 × 1,
//! 5 × 10, 20 × 25 and 50 × 100 tiles, see [`SIZES`]. Each world is warmed
//! up by 50 steps, then one iteration is one step (one of steps 51–250 of
//! the seeded run, see [`timed_steps`]), and the throughput is reported in
//! elements = agents, so criterion's `elem/s` reads as agent-steps per
//! second. The output is the same on any number of threads; only the time
//! differs.
//!
//! ```text
//! cargo bench -p marsim-core --bench step
//! ```

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use marsim_core::World;
use marsim_core::config::{Config, find_preset};
use marsim_core::index::awake;

/// Steps run before measuring, so that the map, gains and deaths are under way.
const WARM_UP_STEPS: usize = 50;
/// Steps measured per run before the world is rebuilt (see [`timed_steps`]).
const WINDOW: usize = 200;
/// Agents and tiles `[nx, ny]`: 20 agents a tile each time.
const SIZES: [(usize, [usize; 2]); 4] = [
    (20, [1, 1]),
    (1_000, [5, 10]),
    (10_000, [20, 25]),
    (100_000, [50, 100]),
];
/// Thread counts measured, each size at every one.
const THREADS: [usize; 2] = [1, 2];

/// Preset 2 with `n` agents on `tiles` copies of its layout.
fn tiled_config(n: usize, tiles: [usize; 2]) -> Config {
    let mut cfg = find_preset("2").expect("preset 2 exists").config();
    cfg.field.tiles = tiles;
    cfg.agents.count = n;
    cfg
}

/// A world of `n` agents, warmed up.
fn warm_world(n: usize, tiles: [usize; 2]) -> World {
    let mut world = World::new(tiled_config(n, tiles))
        .unwrap_or_else(|e| panic!("{n} agents on {tiles:?} tiles is invalid: {e}"));
    for _ in 0..WARM_UP_STEPS {
        world.step();
    }
    world
}

/// Runs `iters` measured steps, each one of steps `WARM_UP_STEPS + 1 ..=
/// WARM_UP_STEPS + WINDOW` of the same seeded run: the world is rebuilt and
/// warmed up again, untimed, whenever it leaves that window. So every size
/// is measured on the same early stretch of its run, whatever the number of
/// iterations criterion picks (agents gather as a run goes on, and a
/// crowded step costs more).
fn timed_steps(world: &mut World, n: usize, tiles: [usize; 2], iters: u64) -> Duration {
    let mut total = Duration::ZERO;
    let mut left = iters;
    while left > 0 {
        let end = (WARM_UP_STEPS + WINDOW) as u64;
        if world.step_count() >= end {
            *world = warm_world(n, tiles);
        }
        let chunk = left.min(end - world.step_count());
        let start = Instant::now();
        for _ in 0..chunk {
            black_box(world.step());
        }
        total += start.elapsed();
        left -= chunk;
    }
    total
}

fn bench_sizes(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    for threads in THREADS {
        // The pool runs whole batches of steps (`iter_custom`), so that
        // entering it costs nothing per step.
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a rayon pool");
        for (n, tiles) in SIZES {
            let mut world = pool.install(|| warm_world(n, tiles));
            group.throughput(Throughput::Elements(n as u64));
            group.bench_function(format!("{n}_agents_{threads}_threads"), |b| {
                // As `marsim run` steps: big swarms with the workers awake.
                b.iter_custom(|iters| {
                    let steps = || timed_steps(&mut world, n, tiles, iters);
                    pool.install(|| awake::for_swarm_of(n, steps))
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench_sizes);
criterion_main!(benches);
