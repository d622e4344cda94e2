//! `marsim run --checkpoint-every N` and `--resume FILE`: checkpoint files
//! written as the run goes, where a killed run leaves them, and runs taken
//! up from one, unchanged or forked with live `--set` changes.
//!
//! A run's checkpoints are `DIR/checkpoints/step-<step>.ckpt`, each written
//! whole (a hidden file renamed into place). They go into the output
//! directory itself, not its staging copy, so that they survive a kill; the
//! finished output takes them over. Beside each is its sidecar
//! `step-<step>.rows.json` ([`Sidecar`]): the interval the run checkpoints
//! at, its `--agents-every`, and the length of each row file at that step
//! (the rows themselves are in `DIR/checkpoints/rows/` until the run ends,
//! see [`crate::rows`]). The sidecar is written first, so a checkpoint
//! never lacks one.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use marsim_core::record::checkpoint::decode;
use marsim_core::record::live::Change;
use marsim_core::{Config, World};
use serde::{Deserialize, Serialize};

use crate::error::input;
use crate::load::split_set;
use crate::output::AtomicFile;
use crate::rows::{self, Before, Lengths, Rows};
use crate::summary::Outcome;

/// The subdirectory of an output that holds its checkpoints.
pub const SUBDIR: &str = crate::owners::CHECKPOINTS;

/// The file name of the checkpoint after `step` steps.
pub fn file_name(step: u64) -> String {
    format!("step-{step}.ckpt")
}

/// The sidecar of checkpoint file `ckpt`: `step-1500.ckpt` has
/// `step-1500.rows.json` beside it.
pub fn sidecar_path(ckpt: &Path) -> PathBuf {
    let stem = ckpt.file_stem().unwrap_or_default().to_string_lossy();
    ckpt.with_file_name(format!("{stem}.rows.json"))
}

/// The step a checkpoint's or sidecar's file name gives, if it is one.
fn step_of(name: &str) -> Option<u64> {
    let rest = name.strip_prefix("step-")?;
    let digits = rest
        .strip_suffix(".ckpt")
        .or(rest.strip_suffix(".rows.json"))?;
    digits.parse().ok()
}

/// What a checkpoint's sidecar says of the run that wrote it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Sidecar {
    /// The run's `--checkpoint-every` (none: a checkpoint made by Ctrl-C).
    pub every: Option<u64>,
    /// The run's `--agents-every`.
    pub agents_every: u64,
    /// Each row file's length in bytes at the checkpoint's step.
    pub rows: Lengths,
}

/// Where a run writes its checkpoints, and how often.
pub struct Checkpoints {
    dir: PathBuf,
    every: Option<u64>,
    agents_every: u64,
}

impl Checkpoints {
    /// Checkpoints every `every` steps (none: only when Ctrl-C stops the
    /// run) into `out/checkpoints`, which is made now. Checkpoints and
    /// sidecars already there past `from` (the step the run starts at) are
    /// removed, since they belong to another course of the run, and so are
    /// files a killed run left half-written.
    pub fn open(out: &Path, every: Option<u64>, agents_every: u64, from: u64) -> Result<Self> {
        if every == Some(0) {
            return Err(input(
                "invalid value for `--checkpoint-every`: 0 (allowed: a whole number of steps, 1 or more)",
            ));
        }
        let dir = out.join(SUBDIR);
        fs::create_dir_all(&dir).map_err(|e| crate::error::unwritable(out, &e))?;
        for entry in fs::read_dir(&dir)? {
            let entry = entry?;
            let name = entry.file_name();
            let name = name.to_string_lossy();
            // Later steps, and half-written files of a killed run.
            if step_of(&name).is_some_and(|s| s > from) || name.starts_with(".step-") {
                fs::remove_file(entry.path())?;
            }
        }
        Ok(Self {
            dir,
            every,
            agents_every,
        })
    }

    /// Where a checkpointing run keeps its rows until it ends.
    pub fn rows_dir(&self) -> PathBuf {
        self.dir.join(rows::SUBDIR)
    }

    /// Whether `step` is due for a checkpoint.
    pub fn due(&self, step: u64) -> bool {
        self.every.is_some_and(|n| step % n == 0)
    }

    /// Writes the checkpoint of `world`, with the run's totals so far, and
    /// first its sidecar with the lengths of `rows`, synced. Gives the
    /// checkpoint's path.
    pub fn save(
        &self,
        world: &World,
        outcome: &Outcome,
        rows: Option<&mut Rows>,
    ) -> Result<PathBuf> {
        let step = world.step_count();
        let sidecar = Sidecar {
            every: self.every,
            agents_every: self.agents_every,
            rows: rows.map(Rows::sync).transpose()?.unwrap_or_default(),
        };
        let path = self.dir.join(file_name(step));
        let json = serde_json::to_string_pretty(&sidecar)?;
        AtomicFile::write(&sidecar_path(&path), json.as_bytes())?;
        AtomicFile::write(&path, &world.checkpoint(outcome)?)?;
        Ok(path)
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
    /// The checkpoint file's bytes, for a copy in a fork's output.
    pub bytes: Vec<u8>,
    /// Its sidecar, if it has one.
    pub sidecar: Option<Sidecar>,
}

/// Reads checkpoint `path` for `--resume`, sets run.steps to `steps` if
/// given, and makes the `--set` changes, which must be live keys (a fork).
pub fn resume(path: &Path, steps: Option<u64>, sets: &[String]) -> Result<Resumed> {
    take_up(path, "--resume", steps, sets)
}

/// [`resume`], with errors naming `what` as the input at fault (`--resume`,
/// or the output directory `marsim replay` was given).
pub fn take_up(path: &Path, what: &str, steps: Option<u64>, sets: &[String]) -> Result<Resumed> {
    let bad = |why: String| {
        input(format!(
            "invalid value for `{what}`: {} ({why})",
            path.display()
        ))
    };
    let bytes = fs::read(path).map_err(|e| bad(e.to_string()))?;
    let (mut cfg, body) = decode(&bytes).map_err(|e| bad(e.to_string()))?;
    let step = body.step;
    let outcome = body.outcome;
    if let Some(n) = steps {
        if n <= step && what != "--resume" {
            return Err(bad(format!(
                "its checkpoint is at step {step}, not before the run's last step {n}"
            )));
        }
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
        if !marsim_core::record::live::is_live(key) {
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
    let sidecar = read_sidecar(path, what)?;
    Ok(Resumed {
        world,
        cfg,
        outcome,
        step,
        forks,
        bytes,
        sidecar,
    })
}

/// The sidecar of checkpoint `ckpt`: none if it has none (a checkpoint of
/// the window, or of a marsim before sidecars), an error if it is damaged.
fn read_sidecar(ckpt: &Path, what: &str) -> Result<Option<Sidecar>> {
    let path = sidecar_path(ckpt);
    let Ok(text) = fs::read_to_string(&path) else {
        return Ok(None);
    };
    serde_json::from_str(&text).map(Some).map_err(|e| {
        input(format!(
            "invalid value for `{what}`: {} (its sidecar {} is damaged: {e})",
            ckpt.display(),
            path.display()
        ))
    })
}

/// The rows written before checkpoint `ckpt` at `step`, as its sidecar
/// gives them: in the checkpointing run's `rows/` beside it (a run killed
/// or stopped), or in the finished output that holds the checkpoints. The
/// reason they can't be used, if neither holds them.
pub fn rows_before(
    ckpt: &Path,
    sidecar: &Sidecar,
    step: u64,
) -> std::result::Result<Before, String> {
    let dir = ckpt.parent().unwrap_or(Path::new("."));
    let candidates = [dir.join(rows::SUBDIR), dir.join("..")];
    let mut why = String::new();
    for c in candidates {
        match rows::check(&c, &sidecar.rows, step) {
            Ok(()) => {
                return Ok(Before {
                    dir: c,
                    lengths: sidecar.rows.clone(),
                });
            }
            Err(e) if why.is_empty() => why = e,
            Err(_) => {}
        }
    }
    Err(why)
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
        assert_eq!(step_of("step-1500.rows.json"), Some(1500));
        let side = sidecar_path(Path::new("runs/a/checkpoints/step-1500.ckpt"));
        assert_eq!(side, Path::new("runs/a/checkpoints/step-1500.rows.json"));
    }
}
