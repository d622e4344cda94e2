//! A run's steps (Figure 4's loop, repeated until the run's last step): the
//! live changes due, the step, its rows and checkpoints, and Ctrl-C, which
//! saves a checkpoint with the rows so far and says how to go on.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};
use marsim_core::{Config, StepStats, World};

use super::{Course, Summary};
use crate::checkpoints::Checkpoints;
use crate::error::Interrupted;
use crate::interrupt;
use crate::rows::{self, Rows};
use crate::summary::Outcome;

pub(super) fn simulate(
    world: &mut World,
    cfg: &Config,
    mut outcome: Outcome,
    mut rows: Option<Rows>,
    run: Course,
) -> Result<Summary> {
    let Course {
        changes,
        agents_every,
        ..
    } = run;
    let steps = cfg.run.steps;
    let from = world.step_count();
    // No row, checkpoint, picture or digest reads the perceptions.
    world.keep_perceptions(false);
    let bar = ProgressBar::new(steps - from).with_style(
        ProgressStyle::with_template(
            "{spinner} step {pos}/{len} [{bar:30}] {elapsed_precise} elapsed, ETA {eta}",
        )
        .map(|s| s.progress_chars("=> "))
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    interrupt::listen(if run.out.is_some() {
        "stopping after this step to save a checkpoint"
    } else {
        "stopping after this step (nothing is saved without --out)"
    });
    let shown = !bar.is_hidden();
    let start = Instant::now();
    for _ in from..steps {
        for ch in changes.due(world.step_count()) {
            world.set_live(&ch.key, &ch.new)?;
        }
        let last = world.step();
        outcome.update(&last);
        if let Some(r) = &mut rows {
            write_rows(r, world, &last, agents_every)?;
        }
        if let Some(c) = &run.checkpoints
            && c.due(last.step)
        {
            c.save(world, &outcome, rows.as_mut())?;
        }
        // A hidden bar (no terminal) is not ticked: a tick cost about 750
        // instructions a step, more than a small world's agent-step.
        if shown {
            bar.inc(1);
        }
        if interrupt::requested() && world.step_count() < steps {
            bar.finish_and_clear();
            return Err(stop(world, &outcome, rows, &run));
        }
    }
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    Ok(Summary {
        marsim_version: env!("CARGO_PKG_VERSION"),
        seed: cfg.run.seed,
        steps,
        agents: cfg.agents.count,
        outcome,
        digest: world.digest(),
        live_changes: changes.change.len(),
        resumed_from: run.resumed_from,
        wall_time_s: wall,
        agent_steps_per_s: ((steps - from) as f64 * cfg.agents.count as f64) / wall.max(1e-9),
        config: cfg.clone(),
        rows,
    })
}

/// The rows of the step just taken: its timeseries row, its deaths, and
/// the agents if due.
fn write_rows(rows: &mut Rows, world: &World, last: &StepStats, agents_every: u64) -> Result<()> {
    if let Some(w) = rows.file(rows::TIMESERIES) {
        writeln!(w, "{}", last.csv())?;
    }
    if let Some(w) = rows.file(rows::EVENTS) {
        for d in world.deaths() {
            let parent = d.parent.map_or(String::new(), |p| p.to_string());
            writeln!(
                w,
                "{},death,{},{},{},{},{}",
                d.step, d.agent, parent, d.parent_fitness, d.g_fp, d.g_col
            )?;
        }
    }
    if let Some(w) = rows.file(rows::AGENTS)
        && last.step % agents_every == 0
    {
        write_agents(w, world)?;
    }
    Ok(())
}

/// Ctrl-C: saves a checkpoint at this step and the rows so far beside it
/// (with `--out`), and gives the error that says how to go on.
fn stop(world: &World, outcome: &Outcome, rows: Option<Rows>, run: &Course) -> anyhow::Error {
    let step = world.step_count();
    let Some(out) = run.out else {
        return Interrupted(format!("stopped at step {step}; nothing saved (no --out)")).into();
    };
    let saved = (|| -> Result<PathBuf> {
        let opened;
        let c = match &run.checkpoints {
            Some(c) => c,
            None => {
                opened = Checkpoints::open(out, None, run.agents_every, run.start)?;
                &opened
            }
        };
        let mut rows = rows.map(|r| r.relocate(&c.rows_dir())).transpose()?;
        c.save(world, outcome, rows.as_mut())
    })();
    match saved {
        Ok(path) => {
            let events = run
                .events_file
                .map_or(String::new(), |f| format!(" --events {}", f.display()));
            Interrupted(format!(
                "stopped at step {step}; saved {}; go on with:\n  {} run --resume {} --out {}{events}",
                path.display(),
                interrupt::program(),
                path.display(),
                out.display()
            ))
            .into()
        }
        Err(e) => e.context(format!(
            "stopped at step {step}, but saving a checkpoint failed"
        )),
    }
}

fn write_agents(w: &mut impl Write, world: &World) -> std::io::Result<()> {
    let a = world.agents();
    let step = world.step_count();
    for i in 0..a.len() {
        let p = a.pos[i];
        let parent = a.parent[i].map_or(String::new(), |p| p.to_string());
        writeln!(
            w,
            "{step},{i},{},{},{},{},{},{},{},{parent}",
            p.x, p.y, a.heading[i], a.energy[i], a.g_fp[i], a.g_col[i], a.fitness[i]
        )?;
    }
    Ok(())
}
