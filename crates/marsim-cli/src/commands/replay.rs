//! `marsim replay DIR`: the window on a recorded run, from the
//! configuration, seed, live changes and checkpoint its output holds, with
//! a timeline to seek any of its steps. The course is checked against the
//! run's digest first.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use marsim_core::record::live::Changes;
use marsim_core::record::outcome::Outcome;
use marsim_core::{Config, World};

use crate::args::ReplayArgs;
use crate::checkpoints;
use crate::commands::run::{LIVE_CHANGES, RESUMED_FROM};
use crate::error::input;

/// A recorded run, ready to step along again.
#[cfg_attr(not(feature = "gui"), allow(dead_code))] // only the window reads it
pub struct Course {
    /// The world where the run began (step 0, or its checkpoint).
    pub world: World,
    /// The run's outcome there.
    pub outcome: Outcome,
    /// Its live changes.
    pub changes: Changes,
    /// The digest the run ended with.
    pub digest: String,
}

fn bad(dir: &Path, why: impl std::fmt::Display) -> anyhow::Error {
    input(format!(
        "invalid value for `DIR`: {} ({why})",
        dir.display()
    ))
}

/// Reads the course of the run recorded in `dir` (`marsim run --out DIR`).
pub fn course(dir: &Path) -> Result<Course> {
    let text = std::fs::read_to_string(dir.join("summary.json")).map_err(|e| {
        bad(
            dir,
            format!("allowed: the output of `marsim run --out DIR`; summary.json: {e}"),
        )
    })?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(dir, format!("summary.json: {e}")))?;
    let field = |k: &str| {
        summary
            .get(k)
            .ok_or_else(|| bad(dir, format!("summary.json has no `{k}`")))
    };
    let cfg: Config = serde_json::from_value(field("config")?.clone())
        .map_err(|e| bad(dir, format!("summary.json's config: {e}")))?;
    cfg.validate()?;
    let digest = field("digest")?.as_str().unwrap_or_default().to_string();
    let changes = match std::fs::read_to_string(dir.join(LIVE_CHANGES)) {
        Ok(t) => Changes::from_toml(&t)
            .with_context(|| format!("in {}", dir.join(LIVE_CHANGES).display()))?,
        Err(_)
            if field("live_changes")?.as_u64() == Some(0)
                || summary.get("resumed_from").is_some() =>
        {
            Changes::default()
        }
        Err(e) => {
            return Err(bad(
                dir,
                format!("the run replayed live changes, but {LIVE_CHANGES}: {e}"),
            ));
        }
    };
    let (world, outcome) = match summary.get("resumed_from") {
        None => (World::new(cfg)?, Outcome::default()),
        Some(from) => {
            let step = from["step"].as_u64().unwrap_or_default();
            // Its own checkpoint (resumed in place), its copy (a fork), or
            // the file it was resumed from.
            let own = dir
                .join(checkpoints::SUBDIR)
                .join(checkpoints::file_name(step));
            let copy = dir.join(RESUMED_FROM);
            let file = [own, copy]
                .into_iter()
                .find(|f| f.is_file())
                .unwrap_or_else(|| PathBuf::from(from["file"].as_str().unwrap_or_default()));
            let r = checkpoints::take_up(&file, "DIR", Some(cfg.run.steps), &[]).with_context(
                || format!("the checkpoint the run in {} went on from", dir.display()),
            )?;
            (r.world, r.outcome)
        }
    };
    Ok(Course {
        world,
        outcome,
        changes,
        digest,
    })
}

/// `marsim replay DIR`: the window on the run (`--video` is
/// [`super::video`]'s).
pub fn replay(a: &ReplayArgs) -> Result<()> {
    let c = course(&a.dir)?;
    open(c, a)
}

/// `marsim replay`: the window on `course`, its timeline recorded first
/// and checked against the run's digest.
fn open(course: Course, a: &ReplayArgs) -> Result<()> {
    crate::commands::gui::check_shot(a.screenshot.as_deref(), a.frames)?;
    let end = course.world.config().run.steps;
    if let Some(t) = a.at.filter(|&t| t < course.world.step_count() || t > end) {
        return Err(input(format!(
            "invalid value for `--at`: {t} (allowed: a step of the run, {} to {end})",
            course.world.step_count()
        )));
    }
    open_replay(course, a)
}

#[cfg(feature = "gui")]
fn open_replay(c: Course, a: &ReplayArgs) -> Result<()> {
    let source = a.dir.display().to_string();
    let replay = marsim_gui::Replay::record(c.world, c.outcome, c.changes, &source);
    if replay.final_digest() != c.digest {
        eprintln!(
            "marsim: warning: {source} does not replay to its recorded digest (made by another marsim version, or edited?); showing the course as this marsim runs it"
        );
    }
    let mut session = marsim_gui::Session::replaying(replay).map_err(|e| input(e.to_string()))?;
    if let Some(t) = a.at {
        session.seek(t).map_err(|e| input(e.to_string()))?;
    }
    let autopilot = marsim_gui::Autopilot {
        screenshot: a.screenshot.clone(),
        frames: a.frames,
        hold: true,
        edit: false,
        size: Some(a.size),
    };
    let r = marsim_gui::run_session(session, autopilot).map_err(|e| match e {
        marsim_gui::GuiError::NoDisplay => input(e.to_string()),
        e => e.into(),
    })?;
    if let Some(p) = &a.screenshot {
        let step = r.shot.map_or(r.steps, |(_, s)| s);
        eprintln!("marsim: wrote {} at step {step}", p.display());
    }
    Ok(())
}

#[cfg(not(feature = "gui"))]
fn open_replay(_c: Course, _a: &ReplayArgs) -> Result<()> {
    Err(input(
        "invalid command `replay`: this marsim was built without the window (--no-default-features); rebuild with the default features",
    ))
}
