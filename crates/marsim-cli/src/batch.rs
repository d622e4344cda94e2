//! Many independent runs at once: rayon spreads them over the cores, a
//! progress bar counts them, and each run's result depends only on its own
//! configuration, so the output is the same at any thread count.

use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use marsim_core::{Config, StepStats, World};
use rayon::prelude::*;

use crate::error::{Interrupted, input};
use crate::summary::Outcome;

/// Most worker threads.
pub const MAX_THREADS: usize = 1024;

/// What one run leaves: its outcome and its digest.
pub struct RunResult {
    pub outcome: Outcome,
    pub digest: String,
    pub wall_time_s: f64,
}

/// Runs `cfg` to its end, handing every `record_every`-th step's statistics
/// and the world after it to `row` as it goes (so nothing grows with the
/// run's length); `last` sees the final world (e.g. to draw it). Ctrl-C
/// stops it before its next step, with an [`Interrupted`] error.
pub fn run_one(
    cfg: &Config,
    record_every: u64,
    mut row: impl FnMut(&StepStats, &World) -> Result<()>,
    last: impl FnOnce(&World),
) -> Result<RunResult> {
    let start = Instant::now();
    let mut world = World::new(cfg.clone())?;
    // No row, picture or digest reads the perceptions.
    world.keep_perceptions(false);
    let mut outcome = Outcome::default();
    for _ in 0..cfg.run.steps {
        if crate::interrupt::requested() {
            let step = world.step_count();
            return Err(Interrupted(format!("a run stopped at step {step}")).into());
        }
        let s = world.step();
        outcome.update(&s);
        if s.step % record_every.max(1) == 0 {
            row(&s, &world)?;
        }
    }
    last(&world);
    Ok(RunResult {
        outcome,
        digest: world.digest(),
        wall_time_s: start.elapsed().as_secs_f64(),
    })
}

/// Sets the number of worker threads (all cores when `None`). The calling
/// thread is the first of them: a command's work then starts on it, with
/// no wake of another thread and no hand-back at the end, and `--threads
/// 1` starts no worker at all: the paper's run starts in 2.0 ms, not 2.5
/// (docs/performance.md, 2026-12-25, later).
pub fn threads(n: Option<usize>) -> Result<()> {
    if let Some(n) = n
        && !(1..=MAX_THREADS).contains(&n)
    {
        return Err(input(format!(
            "invalid value for `--threads`: {n} (allowed: 1 to {MAX_THREADS})"
        )));
    }
    let built = rayon::ThreadPoolBuilder::new()
        .num_threads(n.unwrap_or(0))
        .use_current_thread()
        .build_global();
    match (n, built) {
        (Some(_), Err(e)) => Err(e).context("starting worker threads"),
        // Without `--threads`, a pool already started serves as well.
        _ => Ok(()),
    }
}

/// A bar counting runs, drawn only on a terminal.
pub fn run_bar(total: usize, done: usize) -> ProgressBar {
    let bar = counting_bar(total as u64, "runs");
    bar.set_position(done as u64);
    bar.reset_eta();
    bar
}

/// A bar counting `total` of `what` (runs, steps), drawn only on a terminal.
pub fn counting_bar(total: u64, what: &str) -> ProgressBar {
    ProgressBar::new(total).with_style(
        ProgressStyle::with_template(&format!(
            "{{spinner}} {{pos}}/{{len}} {what} [{{bar:30}}] {{elapsed_precise}} elapsed, ETA {{eta}}"
        ))
        .map(|s| s.progress_chars("=> "))
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    )
}

/// `f` over every job in parallel, results in job order; stops at the
/// first error.
pub fn run_all<J: Sync, T: Send>(
    jobs: &[J],
    bar: &ProgressBar,
    f: impl Fn(&J) -> Result<T> + Sync,
) -> Result<Vec<T>> {
    let out = jobs
        .par_iter()
        .with_max_len(1)
        .map(|j| {
            let r = f(j);
            bar.inc(1);
            r
        })
        .collect::<Result<Vec<T>>>();
    bar.finish_and_clear();
    out
}
