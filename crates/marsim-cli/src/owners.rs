//! Which command wrote a directory: the one rule every `--out` follows.
//!
//! Each command that writes a directory names the files it writes. A
//! directory is a command's output when it holds that command's key file
//! and nothing that command does not write. An `--out` is taken when it is
//! new, empty, or an output the command may write over (its own, and for
//! `marsim lineage` a run's too); anything else is refused with exit status
//! 2, naming what is there: another command's output, or files no command
//! of marsim wrote. So `marsim reproduce --out` never replaces a run, and
//! `marsim run --out` never replaces a report.

use std::ffi::OsString;
use std::fs;
use std::path::Path;

use anyhow::Result;

use crate::error::input;

/// A command that writes a directory.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Writer {
    Run,
    Reproduce,
    Sweep,
    Lineage,
}

/// The files `marsim lineage` writes (into a run's output by default).
pub const LINEAGE_FILES: [&str; 4] = ["lineages.csv", "copies.csv", "lineages.svg", "lineages.png"];

/// The course's live changes (forks and `--events`), for `marsim replay`.
pub const LIVE_CHANGES: &str = "live_changes.toml";
/// A fork's copy of the checkpoint it started from.
pub const RESUMED_FROM: &str = "resumed_from.ckpt";
/// The subdirectory of a run's output that holds its checkpoints.
pub const CHECKPOINTS: &str = "checkpoints";
/// A sweep's record of what it runs.
pub const MANIFEST: &str = "manifest.json";

const RUN_FILES: [&str; 7] = [
    "summary.json",
    crate::rows::TIMESERIES,
    crate::rows::EVENTS,
    crate::rows::AGENTS,
    LIVE_CHANGES,
    RESUMED_FROM,
    CHECKPOINTS,
];

const REPRODUCE_FILES: [&str; 14] = [
    "report.md",
    "summary.csv",
    "bands.csv",
    "summary.json",
    "map_rate.png",
    "map_rate.svg",
    "fitness.png",
    "fitness.svg",
    "g_fp.png",
    "g_fp.svg",
    "field.png",
    "field.svg",
    "gains.png",
    "gains.svg",
];

const SWEEP_FILES: [&str; 4] = [MANIFEST, "runs", "timeseries.csv", "summary.csv"];

impl Writer {
    const ALL: [Writer; 4] = [
        Writer::Run,
        Writer::Reproduce,
        Writer::Sweep,
        Writer::Lineage,
    ];

    /// The command as a user types it.
    pub fn command(self) -> &'static str {
        match self {
            Writer::Run => "marsim run",
            Writer::Reproduce => "marsim reproduce",
            Writer::Sweep => "marsim sweep",
            Writer::Lineage => "marsim lineage",
        }
    }

    /// Whether `name`, at the top of a directory, is one this command
    /// writes. A run's output may also hold its lineage.
    fn writes(self, name: &str) -> bool {
        let own: &[&str] = match self {
            Writer::Run => &RUN_FILES,
            Writer::Reproduce => &REPRODUCE_FILES,
            Writer::Sweep => &SWEEP_FILES,
            Writer::Lineage => &LINEAGE_FILES,
        };
        own.contains(&name) || (self == Writer::Run && LINEAGE_FILES.contains(&name))
    }

    /// Whether the names make a finished output of this command, or a run
    /// killed before its end (its checkpoints alone).
    fn made(self, names: &[String]) -> bool {
        let has = |n: &str| names.iter().any(|x| x == n);
        let keys = match self {
            Writer::Run if names.len() == 1 => has(CHECKPOINTS),
            Writer::Run => has("summary.json") && has(crate::rows::TIMESERIES),
            Writer::Reproduce => has("report.md"),
            Writer::Sweep => has(MANIFEST),
            Writer::Lineage => has("lineages.csv"),
        };
        keys && names.iter().all(|n| self.writes(n))
    }

    /// The outputs this command may write over or into.
    fn takes(self, owner: Writer) -> bool {
        owner == self || (self == Writer::Lineage && owner == Writer::Run)
    }
}

/// What a directory holds.
#[derive(Debug, PartialEq, Eq)]
pub enum Contents {
    /// Nothing, or it does not exist.
    Empty,
    /// A command's output.
    Output(Writer),
    /// Files no command wrote in this arrangement (their names, sorted).
    Foreign(Vec<String>),
}

/// What `dir` holds. A stale hidden file of ours (`.NAME.tmp-PID`, left by
/// a kill) counts as nothing. Errors are the listing's.
pub fn contents(dir: &Path) -> std::io::Result<Contents> {
    if !dir.exists() {
        return Ok(Contents::Empty);
    }
    let mut names: Vec<String> = fs::read_dir(dir)?
        .map(|e| e.map(|e| name(e.file_name())))
        .collect::<std::io::Result<_>>()?;
    names.retain(|n| !is_stale_temp(n));
    names.sort();
    if names.is_empty() {
        return Ok(Contents::Empty);
    }
    Ok(match Writer::ALL.into_iter().find(|w| w.made(&names)) {
        Some(w) => Contents::Output(w),
        None => Contents::Foreign(names),
    })
}

fn name(n: OsString) -> String {
    n.to_string_lossy().into_owned()
}

/// `.NAME.tmp-PID`, the hidden name [`crate::output`] writes under.
fn is_stale_temp(n: &str) -> bool {
    n.starts_with('.')
        && n.rsplit_once(".tmp-")
            .is_some_and(|(_, pid)| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
}

/// Checks that `writer` may write `target` (`flag`'s value) before any work
/// is done: new, empty, or an output it takes; else an input error naming
/// what is in the way.
pub fn check(target: &Path, flag: &str, writer: Writer) -> Result<()> {
    if target.exists() && !target.is_dir() {
        return Err(input(format!(
            "invalid value for `{flag}`: {} (allowed: a directory path; this is a file)",
            target.display()
        )));
    }
    let found = contents(target).map_err(|e| crate::error::unwritable(target, &e))?;
    let allowed = match writer {
        Writer::Lineage => {
            "a new or empty directory, a `marsim run` output, or an earlier `marsim lineage` output"
                .to_string()
        }
        Writer::Sweep => {
            "a new or empty directory, or the directory of a sweep to --resume".to_string()
        }
        w => format!(
            "a new or empty directory, or an earlier `{}` output to replace",
            w.command()
        ),
    };
    let held = match found {
        Contents::Empty => return Ok(()),
        Contents::Output(w) if writer.takes(w) => return Ok(()),
        Contents::Output(w) => format!("holds the output of `{}`", w.command()),
        Contents::Foreign(names) => {
            // The names in the way; all, where each alone would be ours
            // (a summary.json without the rest of a run).
            let odd: Vec<String> = names
                .iter()
                .filter(|n| !writer.writes(n))
                .cloned()
                .collect();
            let shown = if odd.is_empty() { names } else { odd };
            format!(
                "holds files `{}` did not write: {}",
                writer.command(),
                listed(target, &shown)
            )
        }
    };
    Err(input(format!(
        "invalid value for `{flag}`: {} {held} (allowed: {allowed})",
        target.display()
    )))
}

/// Up to five names, directories marked with `/`, then how many more.
fn listed(dir: &Path, names: &[String]) -> String {
    let mut shown: Vec<String> = names
        .iter()
        .take(5)
        .map(|n| {
            if dir.join(n).is_dir() {
                format!("{n}/")
            } else {
                n.clone()
            }
        })
        .collect();
    if names.len() > 5 {
        shown.push(format!("and {} more", names.len() - 5));
    }
    shown.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir_with(names: &[&str]) -> tempfile::TempDir {
        let t = tempfile::tempdir().unwrap();
        for n in names {
            if let Some(d) = n.strip_suffix('/') {
                fs::create_dir(t.path().join(d)).unwrap();
            } else {
                fs::write(t.path().join(n), "x").unwrap();
            }
        }
        t
    }

    #[test]
    fn each_command_knows_its_own_output() {
        let run = dir_with(&[
            "summary.json",
            "timeseries.csv",
            "events.csv",
            "checkpoints/",
        ]);
        let killed = dir_with(&["checkpoints/"]);
        let report = dir_with(&["report.md", "summary.json", "summary.csv", "field.png"]);
        let sweep = dir_with(&["manifest.json", "runs/"]);
        let lineage = dir_with(&["lineages.csv", "copies.csv"]);
        let run_with_lineage = dir_with(&["summary.json", "timeseries.csv", "lineages.csv"]);
        for (d, w) in [
            (&run, Writer::Run),
            (&killed, Writer::Run),
            (&report, Writer::Reproduce),
            (&sweep, Writer::Sweep),
            (&lineage, Writer::Lineage),
            (&run_with_lineage, Writer::Run),
        ] {
            assert_eq!(contents(d.path()).unwrap(), Contents::Output(w));
        }
        // A stray file makes any output foreign.
        let stray = dir_with(&["summary.json", "timeseries.csv", "notes.txt"]);
        assert_eq!(
            contents(stray.path()).unwrap(),
            Contents::Foreign(vec![
                "notes.txt".into(),
                "summary.json".into(),
                "timeseries.csv".into()
            ])
        );
        // A summary.json alone is neither a run nor a report.
        let bare = dir_with(&["summary.json"]);
        assert!(matches!(
            contents(bare.path()).unwrap(),
            Contents::Foreign(_)
        ));
        // A killed writer's hidden file is nothing.
        let temp = dir_with(&[".lineages.csv.tmp-123"]);
        assert_eq!(contents(temp.path()).unwrap(), Contents::Empty);
    }

    #[test]
    fn check_refuses_another_commands_output_naming_it() {
        let run = dir_with(&["summary.json", "timeseries.csv", "events.csv"]);
        let e = check(run.path(), "--out", Writer::Reproduce).unwrap_err();
        let msg = format!("{e:#}");
        assert!(msg.contains("holds the output of `marsim run`"), "{msg}");
        assert!(
            msg.contains("an earlier `marsim reproduce` output to replace"),
            "{msg}"
        );
        assert!(check(run.path(), "--out", Writer::Run).is_ok());
        assert!(check(run.path(), "--out", Writer::Lineage).is_ok());
        assert!(check(run.path(), "--out", Writer::Sweep).is_err());
        let report = dir_with(&["report.md", "summary.json"]);
        assert!(check(report.path(), "--out", Writer::Run).is_err());
        assert!(check(report.path(), "--out", Writer::Lineage).is_err());
        let mine = dir_with(&["a.txt", "b/", "c", "d", "e", "f", "g"]);
        let msg = format!(
            "{:#}",
            check(mine.path(), "--out", Writer::Run).unwrap_err()
        );
        assert!(
            msg.contains("holds files `marsim run` did not write: a.txt, b/, c, d, e, and 2 more"),
            "{msg}"
        );
    }
}
