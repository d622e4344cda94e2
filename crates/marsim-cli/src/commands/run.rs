//! `marsim run`: one headless simulation, its files and its summary.

use std::io::Write;
use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use marsim_core::awake;
use marsim_core::live::Changes;
use marsim_core::{Config, STEP_COLUMNS, World};
use serde::Serialize;

use crate::args::RunArgs;
use crate::batch::threads;
use crate::checkpoints::{self, Checkpoints};
use crate::error::input;
use crate::load::resolve;
use crate::output::{Staging, check_target, print_stdout};
use crate::summary::Outcome;

/// Most agents.csv rows one run may write (about 20 GB).
const MAX_AGENT_ROWS: f64 = 2.0e8;

const AGENT_COLUMNS: &str = "step,agent,x,y,heading,energy,g_fp,g_col,fitness,parent\n";
/// The course's live changes (forks and `--events`), for `marsim replay`.
pub const LIVE_CHANGES: &str = "live_changes.toml";
const EVENT_COLUMNS: &str = "step,event,agent,parent,parent_fitness,g_fp,g_col\n";

pub fn run(a: &RunArgs) -> Result<()> {
    let resumed = match &a.resume {
        Some(file) => Some(checkpoints::resume(file, a.steps, &a.source.set)?),
        None => None,
    };
    let cfg = match &resumed {
        Some(r) => r.cfg.clone(),
        None => configure(a)?,
    };
    let from = resumed.as_ref().map_or(0, |r| r.step);
    threads(a.threads)?;
    if a.out.is_some() && a.agents_every > 0 {
        let rows = cfg.agents.count as f64 * ((cfg.run.steps - from) / a.agents_every) as f64;
        if rows > MAX_AGENT_ROWS {
            return Err(input(format!(
                "invalid value for `--agents-every`: {} (allowed: 0, or large enough that agents × steps / N ≤ {MAX_AGENT_ROWS:e} rows; here {rows:e})",
                a.agents_every
            )));
        }
    }
    if let Some(dir) = &a.out {
        check_target(dir)?;
    }
    let changes = match &a.events {
        Some(path) => load_changes(path, &cfg, from)?,
        None => Changes::default(),
    };
    // The live changes of this course, forks first, for `marsim replay`.
    let mut course = Changes {
        change: resumed.as_ref().map_or(Vec::new(), |r| r.forks.clone()),
    };
    course.change.extend(changes.change.iter().cloned());
    // A resume into the output it came from keeps that output's
    // checkpoints up to its own step.
    let in_place = match (&a.resume, &a.out) {
        (Some(f), Some(o)) => checkpoints::is_inside(f, o),
        _ => false,
    };
    let mut staging = a.out.as_deref().map(Staging::new).transpose()?;
    if let Some(s) = &mut staging
        && (in_place || a.checkpoint_every.is_some())
    {
        s.carry(checkpoints::SUBDIR);
    }
    // On a worker of the pool, so that each step's parallel phases start
    // there rather than waking the pool from outside.
    let summary = rayon::scope(|_| {
        let (mut world, outcome) = match resumed {
            Some(r) => (r.world, r.outcome),
            None => (World::new(cfg.clone())?, Outcome::default()),
        };
        let ckpts = match (&a.out, a.checkpoint_every) {
            (Some(dir), Some(n)) => {
                Some(Checkpoints::open(dir, n, if in_place { from } else { 0 })?)
            }
            _ => None,
        };
        let run = Course {
            changes: &changes,
            out: staging.as_ref(),
            agents_every: a.agents_every,
            checkpoints: ckpts.as_ref(),
            resumed_from: a.resume.as_ref().map(|f| ResumedFrom {
                file: f.display().to_string(),
                step: from,
            }),
        };
        // For a swarm with phases to share, the other workers spin between
        // the phases rather than sleep (waking one costs about a phase).
        let agents = world.agents().len();
        awake::for_swarm_of(agents, || simulate(&mut world, &cfg, outcome, run))
    })?;
    let json = serde_json::to_string_pretty(&summary).context("encoding summary.json")?;
    match staging {
        Some(s) => {
            if !course.change.is_empty() {
                s.write(LIVE_CHANGES, course.to_toml()?.as_bytes())?;
            }
            s.write("summary.json", json.as_bytes())?;
            let dir = s.commit()?;
            if !a.quiet {
                eprintln!("marsim: wrote {}", dir.display());
            }
        }
        None => print_stdout(&format!("{json}\n"))?,
    }
    Ok(())
}

/// Reads an events file and checks every change in turn against `cfg`, so
/// a bad file is refused before anything runs. A run resumed at step
/// `from` takes the changes before it as made (they are in its checkpoint's
/// configuration) and replays the rest.
fn load_changes(path: &Path, cfg: &Config, from: u64) -> Result<Changes> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        input(format!(
            "invalid value for `--events`: {} ({e})",
            path.display()
        ))
    })?;
    let mut changes =
        Changes::from_toml(&text).with_context(|| format!("in events {}", path.display()))?;
    changes.change.retain(|c| c.step >= from);
    let mut c = cfg.clone();
    for (i, ch) in changes.change.iter().enumerate() {
        if ch.step >= cfg.run.steps {
            return Err(input(format!(
                "invalid value for `change[{i}].step`: {} (allowed: below the run's {} steps) in events {}",
                ch.step,
                cfg.run.steps,
                path.display()
            )));
        }
        let mut was = c.clone();
        was.set(&ch.key, &ch.old)
            .with_context(|| format!("in events {}, change[{i}].old", path.display()))?;
        if was != c {
            return Err(input(format!(
                "invalid value for `change[{i}].old`: {} (allowed: the value `{}` has at step {} in this configuration, {}; were the events recorded with another config?) in events {}",
                ch.old,
                ch.key,
                ch.step,
                c.get(&ch.key).unwrap_or_default(),
                path.display()
            )));
        }
        c.set(&ch.key, &ch.new)
            .and_then(|()| c.validate())
            .with_context(|| format!("in events {}, change[{i}]", path.display()))?;
    }
    Ok(changes)
}

/// The resolved configuration with the dedicated flags applied.
fn configure(a: &RunArgs) -> Result<Config> {
    let mut cfg = resolve(&a.source)?;
    if let Some(s) = a.seed {
        cfg.run.seed = s;
    }
    if let Some(s) = a.steps {
        cfg.run.steps = s;
    }
    if let Some(n) = a.agents {
        cfg.agents.count = n;
    }
    cfg.validate()?;
    Ok(cfg)
}

#[derive(Serialize)]
struct Summary {
    marsim_version: &'static str,
    seed: u64,
    steps: u64,
    agents: usize,
    #[serde(flatten)]
    outcome: Outcome,
    /// SHA-256 of the final state: equal digests, equal runs.
    digest: String,
    /// Live changes replayed from `--events`.
    live_changes: usize,
    /// The checkpoint a resumed run went on from.
    #[serde(skip_serializing_if = "Option::is_none")]
    resumed_from: Option<ResumedFrom>,
    wall_time_s: f64,
    agent_steps_per_s: f64,
    config: Config,
}

#[derive(Serialize)]
struct ResumedFrom {
    file: String,
    step: u64,
}

/// How a run goes beyond its configuration: changes, outputs, checkpoints.
struct Course<'a> {
    changes: &'a Changes,
    out: Option<&'a Staging>,
    agents_every: u64,
    checkpoints: Option<&'a Checkpoints>,
    resumed_from: Option<ResumedFrom>,
}

fn simulate(world: &mut World, cfg: &Config, mut outcome: Outcome, run: Course) -> Result<Summary> {
    let Course {
        changes,
        out,
        agents_every,
        ..
    } = run;
    let steps = cfg.run.steps;
    let from = world.step_count();
    let mut series = out.map(|s| s.create("timeseries.csv")).transpose()?;
    let mut agents = out
        .filter(|_| agents_every > 0)
        .map(|s| s.create("agents.csv"))
        .transpose()?;
    let mut events = out.map(|s| s.create("events.csv")).transpose()?;
    if let Some(w) = &mut series {
        writeln!(w, "{}", STEP_COLUMNS.join(","))?;
    }
    if let Some(w) = &mut agents {
        w.write_all(AGENT_COLUMNS.as_bytes())?;
    }
    if let Some(w) = &mut events {
        w.write_all(EVENT_COLUMNS.as_bytes())?;
    }
    let bar = ProgressBar::new(steps - from).with_style(
        ProgressStyle::with_template(
            "{spinner} step {pos}/{len} [{bar:30}] {elapsed_precise} elapsed, ETA {eta}",
        )
        .map(|s| s.progress_chars("=> "))
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let start = Instant::now();
    for _ in from..steps {
        for ch in changes.due(world.step_count()) {
            world.set_live(&ch.key, &ch.new)?;
        }
        let last = world.step();
        outcome.update(&last);
        if let Some(w) = &mut series {
            writeln!(w, "{}", last.csv())?;
        }
        if let Some(w) = &mut agents
            && last.step % agents_every == 0
        {
            write_agents(w, world)?;
        }
        if let Some(c) = run.checkpoints {
            c.after_step(world, &outcome)?;
        }
        if let Some(w) = &mut events {
            for d in world.deaths() {
                let parent = d.parent.map_or(String::new(), |p| p.to_string());
                writeln!(
                    w,
                    "{},death,{},{},{},{},{}",
                    d.step, d.agent, parent, d.parent_fitness, d.g_fp, d.g_col
                )?;
            }
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    for w in [series, agents, events].into_iter().flatten() {
        w.into_inner()
            .map_err(|e| e.into_error())
            .context("writing output")?
            .sync_all()?;
    }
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
    })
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
