//! Keeping rayon's workers awake through a run of steps. Not a mechanism of
//! the paper: it changes when work runs, never what it computes (every
//! parallel phase gives the same bits on any number of threads, scheduled
//! any way).
//!
//! A step alternates short parallel phases with short sequential ones. An
//! idle rayon worker soon goes to sleep, and on a virtual machine waking it
//! can take longer than a phase: measured on this project's 2-core
//! machines, a parallel loop of 170 µs gained 1.24× on 2 threads right after
//! another, and nothing at all after 200 µs of sequential work, the second
//! worker never joining in time. [`with_workers_awake`] runs the steps while
//! the other workers spin, running any job they can steal.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Agents from which a swarm's steps have phases to share (sensing's work
/// items hold 256 agents), so that keeping the workers awake pays; below,
/// they would only spin.
pub const AGENTS_TO_SHARE: usize = 512;

/// Runs `f`, the steps of a swarm of `agents`, with the workers kept awake
/// ([`with_workers_awake`]) if the swarm has phases to share
/// ([`AGENTS_TO_SHARE`]), on a worker of rayon's global pool if called from
/// outside any pool; otherwise just runs it.
pub fn for_swarm_of<R: Send>(agents: usize, f: impl FnOnce() -> R + Send) -> R {
    if agents < AGENTS_TO_SHARE {
        f()
    } else if rayon::current_thread_index().is_none() {
        rayon::scope(|_| with_workers_awake(f))
    } else {
        with_workers_awake(f)
    }
}

/// Runs `f` on the calling worker of rayon's pool while every other worker
/// of the pool spins, stealing and running jobs (`rayon::yield_now`), until
/// `f` returns: for a batch of steps, where a sleeping worker would miss
/// most of each short phase. It costs the other cores' time while it lasts,
/// so it is meant for runs, not for a window between frames. Outside a
/// pool, with one worker, with more workers than cores, or while another
/// call keeps the workers awake (say, from a second Python thread), it just
/// runs `f`.
pub fn with_workers_awake<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    let others = rayon::current_num_threads().saturating_sub(1);
    // A spinner on a core of its own only: more workers than cores would
    // take turns with the one running `f`.
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if others == 0 || others >= cores || rayon::current_thread_index().is_none() {
        return f();
    }
    // One caller at a time: two callers' spinners, each waiting for its
    // own caller, could take each other's workers for good.
    let Some(_region) = raise(&AWAKE) else {
        return f();
    };
    let (done, started) = (AtomicBool::new(false), AtomicUsize::new(0));
    rayon::scope(|s| {
        for _ in 0..others {
            s.spawn(|_| {
                started.fetch_add(1, Ordering::AcqRel);
                while !done.load(Ordering::Acquire) {
                    if rayon::yield_now() != Some(rayon::Yield::Executed) {
                        std::hint::spin_loop();
                    }
                }
            });
        }
        // The spinners stop when `f` returns or panics (the scope then
        // waits for them, and passes the panic on).
        let _stop = SetOnDrop(&done, true);
        // Every spinner must have left this worker's queue before `f` runs
        // (so this waits without looking for work): this worker, waiting
        // inside `f` for a stolen job, could otherwise pick a spinner up and
        // spin until `f` returns, which it never would.
        while started.load(Ordering::Acquire) < others {
            std::hint::spin_loop();
        }
        f()
    })
}

/// Whether some call keeps the workers awake.
static AWAKE: AtomicBool = AtomicBool::new(false);

/// Raises `flag` if it is down: a guard that lowers it when dropped.
fn raise(flag: &AtomicBool) -> Option<SetOnDrop<'_>> {
    flag.compare_exchange(false, true, Ordering::AcqRel, Ordering::Acquire)
        .ok()
        .map(|_| SetOnDrop(flag, false))
}

/// Sets the flag to the value given when dropped (returned from or
/// unwound through alike).
struct SetOnDrop<'a>(&'a AtomicBool, bool);

impl Drop for SetOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(self.1, Ordering::Release);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    #[test]
    fn parallel_work_inside_gives_the_same_result_and_returns() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let sum = |v: &[u64]| v.par_iter().map(|x| x * x).sum::<u64>();
        let v: Vec<u64> = (0..100_000).collect();
        let want = sum(&v);
        let got =
            pool.install(|| with_workers_awake(|| (0..50).map(|_| sum(&v)).collect::<Vec<_>>()));
        assert!(got.iter().all(|&s| s == want));
        // Outside any pool it just runs.
        assert_eq!(with_workers_awake(|| sum(&v)), want);
    }

    /// `f`'s result, or a failure if it takes over a minute (a hang).
    fn within_a_minute<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || tx.send(f()));
        rx.recv_timeout(std::time::Duration::from_secs(60))
            .expect("hung: no result within a minute")
    }

    fn squares() -> u64 {
        (0..100_000u64).into_par_iter().map(|x| x * x).sum()
    }

    #[test]
    fn callers_side_by_side_and_a_panic_do_not_hang() {
        let want = squares();
        // Two threads stepping at once on the global pool: one keeps the
        // workers awake, the other runs plainly; both finish.
        let both = within_a_minute(|| {
            std::thread::scope(|t| {
                [(); 2]
                    .map(|_| {
                        t.spawn(|| {
                            for_swarm_of(AGENTS_TO_SHARE, || (0..20).map(|_| squares()).max())
                        })
                    })
                    .map(|r| r.join().unwrap())
            })
        });
        assert_eq!(both, [Some(want); 2]);
        // A panic inside stops the spinners and reaches the caller.
        let caught = within_a_minute(|| {
            std::panic::catch_unwind(|| for_swarm_of(AGENTS_TO_SHARE, || panic!("inside"))).is_err()
        });
        assert!(caught);
        assert_eq!(
            within_a_minute(|| for_swarm_of(AGENTS_TO_SHARE, squares)),
            want
        );
    }

    #[test]
    fn the_flag_is_held_once_and_lowered_when_dropped_or_unwound() {
        static TEST: AtomicBool = AtomicBool::new(false);
        let held = raise(&TEST).unwrap();
        assert!(raise(&TEST).is_none());
        drop(held);
        let caught = std::panic::catch_unwind(|| {
            let _held = raise(&TEST).unwrap();
            panic!("inside");
        });
        assert!(caught.is_err());
        assert!(raise(&TEST).is_some());
    }
}
