//! `marsim run`: one headless simulation, its files and its summary.

use std::path::Path;

use anyhow::{Context, Result};
use marsim_core::index::awake;
use marsim_core::record::live::Changes;
use marsim_core::{Config, World};
use serde::Serialize;

use crate::args::RunArgs;
use crate::batch::threads;
use crate::checkpoints::{self, Checkpoints, Resumed};
use crate::error::input;
use crate::load::resolve;
use crate::output::{Staging, print_stdout};
use crate::owners::{self, Writer};
use crate::rows::{self, Before, Rows};

mod stepping;
use crate::summary::Outcome;
use stepping::simulate;

/// Most agents.csv rows one run may write (about 20 GB).
const MAX_AGENT_ROWS: f64 = 2.0e8;

/// `--agents-every` unless told, or unless resumed from a run that had
/// another.
pub const DEFAULT_AGENTS_EVERY: u64 = 50;
pub use crate::owners::{LIVE_CHANGES, RESUMED_FROM};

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
    // A resumed run goes on as its checkpoint's run went, unless told.
    let sidecar = resumed.as_ref().and_then(|r| r.sidecar.as_ref());
    let agents_every = a
        .agents_every
        .or(sidecar.map(|s| s.agents_every))
        .unwrap_or(DEFAULT_AGENTS_EVERY);
    let every = match a.checkpoint_every {
        Some(0) => None,
        Some(n) => Some(n),
        None => sidecar.and_then(|s| s.every),
    };
    if a.out.is_some() && agents_every > 0 {
        let rows = cfg.agents.count as f64 * ((cfg.run.steps - from) / agents_every) as f64;
        if rows > MAX_AGENT_ROWS {
            return Err(input(format!(
                "invalid value for `--agents-every`: {agents_every} (allowed: 0, or large enough that agents × steps / N ≤ {MAX_AGENT_ROWS:e} rows; here {rows:e})"
            )));
        }
    }
    if let Some(dir) = &a.out {
        owners::check(dir, "--out", Writer::Run)?;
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
    let mut staging = a
        .out
        .as_deref()
        .map(|d| Staging::new(d, Writer::Run))
        .transpose()?;
    if let Some(s) = &mut staging
        && (in_place || every.is_some())
    {
        s.carry(checkpoints::SUBDIR);
    }
    let mut resumed_from = None;
    let mut before = None;
    if let (Some(r), Some(file)) = (&resumed, &a.resume) {
        let mut copy = None;
        if let Some(s) = &staging {
            before = rows_before(file, r, a.quiet);
            // A fork's output holds the checkpoint it started from, so
            // that it replays wherever its parent has gone.
            if !in_place {
                s.write(RESUMED_FROM, &r.bytes)?;
                copy = Some(RESUMED_FROM.to_string());
            }
        }
        resumed_from = Some(ResumedFrom {
            file: file.display().to_string(),
            step: from,
            copy,
            rows_before: before.is_some(),
        });
    }
    // On a worker of the pool, so that each step's parallel phases start
    // there rather than waking the pool from outside.
    let mut summary = rayon::scope(|_| {
        let (mut world, outcome) = match resumed {
            Some(r) => (r.world, r.outcome),
            None => (World::new(cfg.clone())?, Outcome::default()),
        };
        let start = if in_place { from } else { 0 };
        let ckpts = match (&a.out, every) {
            (Some(dir), Some(_)) => Some(Checkpoints::open(dir, every, agents_every, start)?),
            _ => None,
        };
        let rows = match (&staging, &ckpts) {
            (Some(_), Some(c)) => Some(Rows::create(
                &c.rows_dir(),
                agents_every > 0,
                before.as_ref(),
            )?),
            (Some(s), None) => Some(Rows::create(s.path(), agents_every > 0, before.as_ref())?),
            _ => None,
        };
        let run = Course {
            changes: &changes,
            out: a.out.as_deref(),
            agents_every,
            checkpoints: ckpts,
            start,
            resumed_from,
            events_file: a.events.as_deref(),
        };
        // For a swarm with phases to share, the other workers spin between
        // the phases rather than sleep (waking one costs about a phase).
        let agents = world.agents().len();
        awake::for_swarm_of(agents, || simulate(&mut world, &cfg, outcome, rows, run))
    })?;
    let json = serde_json::to_string_pretty(&summary).context("encoding summary.json")?;
    match staging {
        Some(s) => {
            if let Some(rows) = summary.rows.take() {
                rows.finish(s.path())?;
            }
            if !course.change.is_empty() {
                s.write(LIVE_CHANGES, course.to_toml()?.as_bytes())?;
            }
            s.write("summary.json", json.as_bytes())?;
            if let Some(d) = &a.out {
                // A killed run's rows, taken up now, or no longer needed.
                let _ = std::fs::remove_dir_all(d.join(checkpoints::SUBDIR).join(rows::SUBDIR));
            }
            let dir = s.commit()?;
            if !a.quiet {
                eprintln!("marsim: wrote {}", dir.display());
            }
        }
        None => print_stdout(&format!("{json}\n"))?,
    }
    Ok(())
}

/// The rows before the checkpoint of resumed run `r` (from `file`), to
/// start its output's files with; none, with a note saying so, where they
/// can't be found.
fn rows_before(file: &Path, r: &Resumed, quiet: bool) -> Option<Before> {
    let why = match &r.sidecar {
        Some(side) => match checkpoints::rows_before(file, side, r.step) {
            Ok(b) => return Some(b),
            Err(why) => why,
        },
        None => format!("{} has no sidecar listing them", file.display()),
    };
    if !quiet {
        eprintln!(
            "marsim: note: the rows before step {} are not at hand ({why}); the output's files start after it",
            r.step
        );
    }
    None
}

/// Reads an events file and checks every change in turn against `cfg`, so
/// a bad file is refused before anything runs. A run resumed at step
/// `from` takes the changes before it as made (they are in its checkpoint's
/// configuration) and replays the rest.
fn load_changes(path: &Path, cfg: &Config, from: u64) -> Result<Changes> {
    let text = crate::load::read_text(path, "--events", crate::load::MAX_CONFIG_BYTES)?;
    check_changes(&text, &format!("events {}", path.display()), cfg, from)
}

/// [`load_changes`] on the text of events file `name`.
pub(crate) fn check_changes(text: &str, name: &str, cfg: &Config, from: u64) -> Result<Changes> {
    let mut changes = Changes::from_toml(text).with_context(|| format!("in {name}"))?;
    changes.change.retain(|c| c.step >= from);
    let mut c = cfg.clone();
    for (i, ch) in changes.change.iter().enumerate() {
        let at = || format!("in {name}, change[{i}]");
        if ch.step >= cfg.run.steps {
            return Err(input(format!(
                "invalid value for `change[{i}].step`: {} (allowed: below the run's {} steps)",
                ch.step, cfg.run.steps,
            ))
            .context(at()));
        }
        let mut was = c.clone();
        was.set(&ch.key, &ch.old).with_context(at)?;
        if was != c {
            return Err(input(format!(
                "invalid value for `change[{i}].old`: {} (allowed: the value `{}` has at step {} in this configuration, {}; were the events recorded with another config?)",
                ch.old,
                ch.key,
                ch.step,
                c.get(&ch.key).unwrap_or_default(),
            ))
            .context(at()));
        }
        c.set(&ch.key, &ch.new)
            .and_then(|()| c.validate())
            .with_context(at)?;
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
    crate::load::validate(&cfg, &a.source.set)?;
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
    /// The row files, still to be moved into the output.
    #[serde(skip)]
    rows: Option<Rows>,
}

#[derive(Serialize)]
struct ResumedFrom {
    file: String,
    step: u64,
    /// The copy of the checkpoint in the output, if it was resumed into
    /// another directory than its own.
    #[serde(skip_serializing_if = "Option::is_none")]
    copy: Option<String>,
    /// Whether the files hold the rows before the checkpoint too.
    rows_before: bool,
}

/// How a run goes beyond its configuration: changes, outputs, checkpoints.
struct Course<'a> {
    changes: &'a Changes,
    out: Option<&'a Path>,
    agents_every: u64,
    checkpoints: Option<Checkpoints>,
    /// The first step of this course of the output's checkpoints.
    start: u64,
    resumed_from: Option<ResumedFrom>,
    events_file: Option<&'a Path>,
}
