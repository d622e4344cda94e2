//! `World::step` at 20, 1 000 and 10 000 agents, single-threaded.
//!
//! The field grows with the number of agents so that the agent density stays
//! that of the default preset (20 agents on 100 × 100): side = 100·√(n/20).
//! The default layout (5 obstacles, 4 food points) is tiled over it, one copy
//! per tile; see [`scaled_config`]. Each world is warmed up by 50 steps, then
//! one iteration is one step (one of steps 51–250 of the seeded run, see
//! [`timed_steps`]), and the throughput is reported in elements = agents, so
//! criterion's `elem/s` reads as agent-steps per second. Sensing runs in a
//! one-thread rayon pool.
//!
//! ```text
//! cargo bench -p marsim-core --bench step
//! ```

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use marsim_core::World;
use marsim_core::config::{Config, Obstacle, Rect, find_preset, limits, pre_calibration};

/// Side of the default field, and of one tile of its layout.
const TILE: f64 = 100.0;
/// Agents on the default field.
const DEFAULT_AGENTS: f64 = 20.0;
/// Steps run before measuring, so that the map, gains and deaths are under way.
const WARM_UP_STEPS: usize = 50;
/// Steps measured per run before the world is rebuilt (see [`timed_steps`]).
const WINDOW: usize = 200;

/// Preset 2 on the pre-calibration world with `n` agents on a field of side
/// 100·√(n/20), tiled with copies of its layout (`corner_food`).
///
/// The field is cut into `t × t` equal tiles, `t` = the side / 100 rounded
/// (at least 1), and each tile holds the default obstacles and food points,
/// scaled by tile / 100 and offset by the tile's origin. When `5·t²` would
/// exceed [`limits::OBSTACLES`], `t` is reduced to fit and the tiles (and
/// their obstacles) are correspondingly larger, so the wall density is then
/// lower than the default's. The start region is the whole field minus a
/// margin of 3 (the default start region's margin); agents are placed at
/// random free places in it. Everything else, the map's 3 × 3 areas
/// included, is the default.
fn scaled_config(n: usize) -> Config {
    // The pre-calibration world (corner_food at scale 1, 10 u sonars), on
    // which the README's figures were measured, so they stay comparable.
    let mut cfg = find_preset("2")
        .expect("preset 2 exists")
        .on(pre_calibration());
    let side = TILE * (n as f64 / DEFAULT_AGENTS).sqrt();
    let per_tile = cfg.field.obstacles.len().max(1);
    let most = ((limits::OBSTACLES / per_tile) as f64)
        .sqrt()
        .floor()
        .max(1.0) as usize;
    let t = ((side / TILE).round() as usize).clamp(1, most);
    let tile = side / t as f64;
    let scale = tile / TILE;
    let base_obstacles = std::mem::take(&mut cfg.field.obstacles);
    let base_food = std::mem::take(&mut cfg.food.positions);
    for ty in 0..t {
        for tx in 0..t {
            let origin = [tx as f64 * tile, ty as f64 * tile];
            let place = |v: &[f64; 2]| [origin[0] + v[0] * scale, origin[1] + v[1] * scale];
            cfg.field
                .obstacles
                .extend(base_obstacles.iter().map(|o| Obstacle {
                    vertices: o.vertices.iter().map(place).collect(),
                }));
            cfg.food.positions.extend(base_food.iter().map(place));
        }
    }
    cfg.field.width = side;
    cfg.field.height = side;
    let margin = cfg.field.start_region.min[0];
    cfg.field.start_region = Rect {
        min: [margin, margin],
        max: [side - margin, side - margin],
    };
    cfg.agents.count = n;
    cfg
}

/// A world of `n` agents, warmed up.
fn warm_world(n: usize) -> World {
    let cfg = scaled_config(n);
    let mut world = World::new(cfg)
        .unwrap_or_else(|e| panic!("the scaled layout for {n} agents is invalid: {e}"));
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
fn timed_steps(world: &mut World, n: usize, iters: u64) -> Duration {
    let mut total = Duration::ZERO;
    let mut left = iters;
    while left > 0 {
        let end = (WARM_UP_STEPS + WINDOW) as u64;
        if world.step_count() >= end {
            *world = warm_world(n);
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
    // One thread, so that the figures are per core whatever the machine. The
    // pool runs whole batches of steps (`iter_custom`), so that entering it
    // costs nothing per step.
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread rayon pool");
    let mut group = c.benchmark_group("step");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5));
    for n in [20, 1_000, 10_000] {
        let mut world = pool.install(|| warm_world(n));
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(format!("{n}_agents"), |b| {
            b.iter_custom(|iters| pool.install(|| timed_steps(&mut world, n, iters)))
        });
    }
    group.finish();
}

criterion_group!(benches, bench_sizes);
criterion_main!(benches);
