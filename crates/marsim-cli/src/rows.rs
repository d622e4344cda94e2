//! The rows a run writes as it goes: `timeseries.csv` (a row per step),
//! `events.csv` (deaths) and `agents.csv` (every `--agents-every` steps).
//!
//! A run without checkpoints writes them in its staging directory. A run
//! that checkpoints writes them beside its checkpoints, in
//! `DIR/checkpoints/rows/`, flushed and synced at each checkpoint, whose
//! sidecar records their lengths then ([`Lengths`]). A kill thus leaves
//! every row up to the last checkpoint on disk, and a resume takes the
//! files up to those lengths and appends the rest: the finished files are
//! byte for byte those of the uninterrupted run.

use std::collections::BTreeMap;
use std::fs::{self, File, OpenOptions};
use std::io::{BufWriter, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use marsim_core::STEP_COLUMNS;

/// The row files, in the order a step writes them.
pub const FILES: [&str; 3] = [TIMESERIES, EVENTS, AGENTS];
pub const TIMESERIES: &str = "timeseries.csv";
pub const EVENTS: &str = "events.csv";
pub const AGENTS: &str = "agents.csv";

/// The subdirectory of `DIR/checkpoints` that holds a checkpointing run's
/// rows until it ends.
pub const SUBDIR: &str = "rows";

const AGENT_COLUMNS: &str = "step,agent,x,y,heading,energy,g_fp,g_col,fitness,parent\n";
const EVENT_COLUMNS: &str = "step,event,agent,parent,parent_fitness,g_fp,g_col\n";

/// The byte length of each row file at a checkpoint, by file name.
pub type Lengths = BTreeMap<String, u64>;

/// The header line of row file `name`.
fn header(name: &str) -> String {
    match name {
        TIMESERIES => format!("{}\n", STEP_COLUMNS.join(",")),
        EVENTS => EVENT_COLUMNS.to_string(),
        _ => AGENT_COLUMNS.to_string(),
    }
}

/// The open row files of a run.
pub struct Rows {
    dir: PathBuf,
    files: Vec<(&'static str, BufWriter<File>)>,
}

/// Where a resume finds the rows written before its checkpoint: the files
/// and the lengths they had at its step.
pub struct Before {
    /// The directory holding them (a checkpointing run's rows, or a
    /// finished output).
    pub dir: PathBuf,
    pub lengths: Lengths,
}

impl Rows {
    /// Row files in `dir`, which is made if need be: `agents` says whether
    /// agents.csv is written. Each file starts as the first `before`
    /// bytes of the same file in `before.dir` (truncated in place if that
    /// is `dir`), or as its header.
    pub fn create(dir: &Path, agents: bool, before: Option<&Before>) -> Result<Self> {
        fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let mut files = Vec::new();
        for name in FILES {
            if name == AGENTS && !agents {
                continue;
            }
            let path = dir.join(name);
            let kept = before.and_then(|b| b.lengths.get(name).map(|&n| (b, n)));
            let file = match kept {
                Some((b, n)) if same_file(&b.dir.join(name), &path) => {
                    let mut f = OpenOptions::new().write(true).open(&path)?;
                    f.set_len(n)?;
                    f.seek(SeekFrom::End(0))?;
                    f
                }
                Some((b, n)) => {
                    let mut f = File::create(&path)?;
                    let mut src = File::open(b.dir.join(name))?.take(n);
                    std::io::copy(&mut src, &mut f)
                        .with_context(|| format!("copying the rows of {}", b.dir.display()))?;
                    f
                }
                None => {
                    let mut f = File::create(&path)
                        .with_context(|| format!("creating {}", path.display()))?;
                    f.write_all(header(name).as_bytes())?;
                    f
                }
            };
            files.push((name, BufWriter::with_capacity(1 << 20, file)));
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            files,
        })
    }

    /// The writer of row file `name`, if the run writes it.
    pub fn file(&mut self, name: &str) -> Option<&mut BufWriter<File>> {
        self.files
            .iter_mut()
            .find(|(n, _)| *n == name)
            .map(|(_, w)| w)
    }

    /// Flushes and syncs every file, and gives their lengths: what a
    /// checkpoint records.
    pub fn sync(&mut self) -> Result<Lengths> {
        let mut lengths = Lengths::new();
        for (name, w) in &mut self.files {
            w.flush()
                .with_context(|| format!("writing {}", self.dir.join(*name).display()))?;
            let f = w.get_ref();
            f.sync_data()?;
            lengths.insert(name.to_string(), f.metadata()?.len());
        }
        Ok(lengths)
    }

    /// Moves the files, synced, into `dir` (made if need be), where they
    /// go on: a run without checkpoints stopped by Ctrl-C keeps its rows
    /// beside the checkpoint it then writes.
    pub fn relocate(self, dir: &Path) -> Result<Self> {
        let agents = self.files.iter().any(|(n, _)| *n == AGENTS);
        fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        let lengths = self.finish_into(dir)?;
        let before = Before {
            dir: dir.to_path_buf(),
            lengths,
        };
        Self::create(dir, agents, Some(&before))
    }

    /// Finishes the files and moves them into `out` (a no-op where they
    /// are written there already).
    pub fn finish(self, out: &Path) -> Result<()> {
        self.finish_into(out).map(|_| ())
    }

    fn finish_into(mut self, out: &Path) -> Result<Lengths> {
        let lengths = self.sync()?;
        for (name, _) in &self.files {
            if self.dir != out {
                fs::rename(self.dir.join(name), out.join(name))
                    .with_context(|| format!("moving {name} into {}", out.display()))?;
            }
        }
        if self.dir != out {
            // Empty now; a killed run's leftovers would keep it.
            let _ = fs::remove_dir(&self.dir);
        }
        Ok(lengths)
    }
}

/// Whether `a` and `b` name one file that exists.
fn same_file(a: &Path, b: &Path) -> bool {
    matches!((fs::canonicalize(a), fs::canonicalize(b)), (Ok(x), Ok(y)) if x == y)
}

/// Checks that the row files in `dir` hold what a checkpoint at `step`
/// says they held: each at least as long as `lengths` gives, cut at a line
/// end, and `timeseries.csv` ending then with step `step`'s row. The
/// reason it doesn't, if not.
pub fn check(dir: &Path, lengths: &Lengths, step: u64) -> std::result::Result<(), String> {
    for (name, &n) in lengths {
        let path = dir.join(name);
        let len = fs::metadata(&path)
            .map_err(|e| format!("{}: {e}", path.display()))?
            .len();
        if len < n {
            return Err(format!(
                "{} has {len} bytes, fewer than the {n} it had at step {step}",
                path.display()
            ));
        }
        let tail = tail(&path, n).map_err(|e| format!("{}: {e}", path.display()))?;
        if !tail.ends_with('\n') {
            return Err(format!("{} does not end a row at byte {n}", path.display()));
        }
        let last = tail.trim_end().rsplit('\n').next().unwrap_or_default();
        let first_field = last.split(',').next().unwrap_or_default();
        if name == TIMESERIES && step > 0 && first_field != step.to_string() {
            return Err(format!(
                "{}'s row at byte {n} is not step {step}'s",
                path.display()
            ));
        }
    }
    Ok(())
}

/// Up to 64 KiB of `path` ending at byte `end`, as text.
fn tail(path: &Path, end: u64) -> std::io::Result<String> {
    let start = end.saturating_sub(1 << 16);
    let mut f = File::open(path)?;
    f.seek(SeekFrom::Start(start))?;
    let mut buf = Vec::new();
    f.take(end - start).read_to_end(&mut buf)?;
    Ok(String::from_utf8_lossy(&buf).into_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_resume_truncates_in_place_or_copies_the_prefix() {
        let t = tempfile::tempdir().unwrap();
        let a = t.path().join("a");
        let mut rows = Rows::create(&a, false, None).unwrap();
        writeln!(rows.file(TIMESERIES).unwrap(), "1,x").unwrap();
        let at_1 = rows.sync().unwrap();
        writeln!(rows.file(TIMESERIES).unwrap(), "2,y").unwrap();
        rows.sync().unwrap();
        assert!(rows.file(AGENTS).is_none());
        drop(rows);
        assert_eq!(check(&a, &at_1, 1), Ok(()));
        assert!(check(&a, &at_1, 2).unwrap_err().contains("not step 2's"));
        let head = header(TIMESERIES);
        let before = Before {
            dir: a.clone(),
            lengths: at_1.clone(),
        };
        // Into another directory: a copy of the first row.
        let b = t.path().join("b");
        let mut copy = Rows::create(&b, false, Some(&before)).unwrap();
        writeln!(copy.file(TIMESERIES).unwrap(), "2,z").unwrap();
        copy.finish(&b).unwrap();
        let text = fs::read_to_string(b.join(TIMESERIES)).unwrap();
        assert_eq!(text, format!("{head}1,x\n2,z\n"));
        assert_eq!(
            fs::read_to_string(a.join(TIMESERIES)).unwrap(),
            format!("{head}1,x\n2,y\n")
        );
        // In place: the row after the checkpoint is cut.
        let mut again = Rows::create(&a, false, Some(&before)).unwrap();
        writeln!(again.file(TIMESERIES).unwrap(), "2,w").unwrap();
        let out = t.path().join("out");
        fs::create_dir(&out).unwrap();
        again.finish(&out).unwrap();
        let text = fs::read_to_string(out.join(TIMESERIES)).unwrap();
        assert_eq!(text, format!("{head}1,x\n2,w\n"));
        assert!(!a.exists(), "the emptied rows directory is removed");
        // Shorter than recorded, or cut mid-row.
        let mut long = at_1.clone();
        *long.get_mut(TIMESERIES).unwrap() += 100;
        assert!(check(&out, &long, 1).unwrap_err().contains("fewer than"));
        let mut mid = at_1;
        *mid.get_mut(TIMESERIES).unwrap() -= 1;
        assert!(
            check(&out, &mid, 1)
                .unwrap_err()
                .contains("does not end a row")
        );
    }
}
