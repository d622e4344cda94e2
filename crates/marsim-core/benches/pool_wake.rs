//! What a loop handed to rayon's pool from a thread outside it costs, such
//! as a `VecEnv` step called from Python: 64 tiny items on a pool of one
//! worker, after the worker has been idle for a while (the caller's own
//! work between calls), against the same loop run in place on the calling
//! thread by `par_loop::for_each` with a piece of all the items. On a
//! virtual machine the worker sleeps within microseconds of idling, and
//! waking it takes tens of microseconds.
//!
//! ```text
//! cargo bench -p marsim-core --bench pool_wake
//! ```

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use marsim_core::index::par_loop;
use rayon::prelude::*;

/// Spins for `gap`: the caller busy between two calls.
fn busy(gap: Duration) {
    let start = Instant::now();
    while start.elapsed() < gap {
        std::hint::spin_loop();
    }
}

fn pool_wake(c: &mut Criterion) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a pool of one");
    let mut items = vec![0u64; 64];
    for gap_us in [0, 50, 500] {
        let gap = Duration::from_micros(gap_us);
        // Only the call is timed, not the gap before it.
        let timed = |iters: u64, call: &mut dyn FnMut()| {
            let mut total = Duration::ZERO;
            for _ in 0..iters {
                busy(gap);
                let start = Instant::now();
                call();
                total += start.elapsed();
            }
            total
        };
        c.bench_function(
            &format!("pool_wake/handed_to_the_pool_after_{gap_us}us"),
            |b| {
                b.iter_custom(|iters| {
                    timed(iters, &mut || {
                        pool.install(|| items.par_iter_mut().for_each(|x| *x += 1));
                        black_box(&items);
                    })
                })
            },
        );
        c.bench_function(&format!("pool_wake/in_place_after_{gap_us}us"), |b| {
            b.iter_custom(|iters| {
                timed(iters, &mut || {
                    let n = items.len();
                    par_loop::for_each(n, items.par_iter_mut(), n, |x| *x += 1);
                    black_box(&items);
                })
            })
        });
    }
}

criterion_group!(benches, pool_wake);
criterion_main!(benches);
