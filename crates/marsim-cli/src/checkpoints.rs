//! `marsim run --checkpoint-every N` and `--resume FILE`: checkpoint files
//! written as the run goes, where a killed run leaves them, and runs taken
//! up from one, unchanged or forked with live `--set` changes.
//!
//! A run's checkpoints are `DIR/checkpoints/step-<step>.ckpt`, each written
//! whole (a hidden file renamed into place). They go into the output
//! directory itself, not its staging copy, so that they survive a kill; the
//! finished output takes them over.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use marsim_core::checkpoint::decode;
use marsim_core::live::Change;
use marsim_core::{Config, World};

use crate::error::input;
use crate::load::split_set;
use crate::output::AtomicFile;
use crate::summary::Outcome;

/// The subdirectory of an output that holds its checkpoints.
pub const SUBDIR: &str = "checkpoints";

/// The file name of the checkpoint after `step` steps.
pub fn file_name(step: u64) -> String {
    format!("step-{step}.ckpt")
}

/// The step a checkpoint's file name gives, if it is one.
fn step_of(name: &str) -> Option<u64> {
    name.strip_prefix("step-")?
        .strip_suffix(".ckpt")?
        .parse()
        .ok()
}

/// Where a run writes its checkpoints, and how often.
pub struct Checkpoints {
    dir: PathBuf,
    every: u64,
}

impl Checkpoints {
    /// Checkpoints every `every` steps into `out/checkpoints`, which is
    /// made now. Checkpoints already there past `from` (the step the run
    /// starts at) are removed, since they belong to another course of the
    /// run, and so are files a killed run left half-written.
    pub fn open(out: &Path, every: u64, from: u64) -> Result<Self> {
        if every == 0 {
            return Err(input(
                "invalid value for `--checkpoint-every`: 0 (allowed: a whole number of steps, 1 or more)",
            ));
        }
        let dir = out.join(SUBDIR);
        fs::create_dir_all(&dir).map_err(|e| crate::output::unwritable(out, &e))?;
        for entry in fs::read_dir(&dir)? {
            let entry = entry?;
            let name = entry.file_name();
            let name = name.to_string_lossy();
            // Later steps, and half-written files of a killed run.
            if step_of(&name).is_some_and(|s| s > from) || name.starts_with(".step-") {
                fs::remove_file(entry.path())?;
            }
        }
        Ok(Self { dir, every })
    }

    /// Writes the checkpoint of `world` if its step is due, with the run's
    /// totals so far.
    pub fn after_step(&self, world: &World, outcome: &Outcome) -> Result<()> {
        let step = world.step_count();
        if step % self.every != 0 {
            return Ok(());
        }
        let bytes = world.checkpoint(outcome)?;
        AtomicFile::write(&self.dir.join(file_name(step)), &bytes)
    }
}

/// A run taken up from a checkpoint.
pub struct Resumed {
    /// The world at the checkpoint, with the `--set` changes made.
    pub world: World,
    /// The configuration the run goes on with (`--steps` and the changes
    /// applied).
    pub cfg: Config,
    /// The totals of the run up to the checkpoint.
    pub outcome: Outcome,
    /// The checkpoint's step.
    pub step: u64,
    /// The `--set` changes, stamped at the checkpoint's step as `--events`
    /// would have them.
    pub forks: Vec<Change>,
}

/// Reads checkpoint `path` for `--resume`, sets run.steps to `steps` if
/// given, and makes the `--set` changes, which must be live keys (a fork).
pub fn resume(path: &Path, steps: Option<u64>, sets: &[String]) -> Result<Resumed> {
    let bad = |why: String| {
        input(format!(
            "invalid value for `--resume`: {} ({why})",
            path.display()
        ))
    };
    let bytes = fs::read(path).map_err(|e| bad(e.to_string()))?;
    let (mut cfg, body) = decode(&bytes).map_err(|e| bad(e.to_string()))?;
    let step = body.step;
    let outcome = body.outcome;
    if let Some(n) = steps {
        if n <= step {
            return Err(input(format!(
                "invalid value for `--steps`: {n} (allowed with --resume: more than the checkpoint's {step} steps; --steps is the run's last step, not a count from the checkpoint)"
            )));
        }
        cfg.run.steps = n;
        cfg.validate()?;
    }
    if cfg.run.steps <= step {
        return Err(input(format!(
            "invalid value for `--resume`: {} (its run of {} steps is already done at step {step}; give --steps to go further)",
            path.display(),
            cfg.run.steps
        )));
    }
    let mut world = World::resume(cfg, body.state).map_err(|e| bad(e.to_string()))?;
    let mut forks = Vec::new();
    for kv in sets {
        let (key, value) = split_set(kv)?;
        if !marsim_core::live::is_live(key) {
            return Err(input(format!(
                "invalid value for `--set`: {kv} (allowed with --resume: a live key, one that can change while running, as in the window; `{key}` takes effect only on restart, so start a new run instead)"
            )));
        }
        let old = world
            .set_live(key, value)
            .with_context(|| format!("in --set {kv}"))?;
        forks.push(Change {
            step,
            key: key.to_string(),
            old,
            new: value.to_string(),
        });
    }
    let cfg = world.config().clone();
    Ok(Resumed {
        world,
        cfg,
        outcome,
        step,
        forks,
    })
}

/// Whether `file` lies in the checkpoints of output `out`.
pub fn is_inside(file: &Path, out: &Path) -> bool {
    let dir = out.join(SUBDIR);
    match (file.parent().map(fs::canonicalize), fs::canonicalize(&dir)) {
        (Some(Ok(a)), Ok(b)) => a == b,
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_names_give_their_steps() {
        assert_eq!(file_name(1500), "step-1500.ckpt");
        assert_eq!(step_of("step-1500.ckpt"), Some(1500));
        assert_eq!(step_of("step-x.ckpt"), None);
        assert_eq!(step_of(".step-1500.ckpt.tmp-12"), None);
    }
}
