//! `marsim sweep`: every run of an experiment file, in parallel, into tidy
//! tables. Each finished run is kept as its own pair of files under
//! `runs/`, written atomically, so a killed sweep resumes where it stopped;
//! the tables are assembled from them at the end.
//!
//! The output directory holds:
//! - `manifest.json`: the experiment, the marsim version, the git commit
//!   and the start time (and each resume);
//! - `timeseries.csv`: one row per run per recorded step;
//! - `summary.csv`: one row per run;
//! - `runs/NNNNNN.csv` and `runs/NNNNNN.json`: the per-run parts.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use marsim_core::{STEP_COLUMNS, World};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::args::SweepArgs;
use crate::batch::{run_all, run_bar, run_one, threads};
use crate::error::input;
use crate::experiment::{Experiment, RunSpec};
use crate::output::{AtomicFile, csv_field};
use crate::summary::{Outcome, outcome_columns};

use crate::owners::MANIFEST;

#[derive(Serialize, Deserialize)]
struct Manifest {
    marsim_version: String,
    git_commit: Option<String>,
    started_at: String,
    #[serde(default)]
    resumed_at: Vec<String>,
    experiment_file: String,
    experiment_sha256: String,
    /// Digest of the first run after a few steps: a resume under a model
    /// that behaves differently is refused.
    model_check: String,
    /// SHA-256 of every run's resolved configuration: a resume whose base
    /// file or presets changed is refused.
    #[serde(default)]
    configs_sha256: String,
    runs: usize,
    keys: Vec<String>,
    seeds: Vec<u64>,
    experiment: String,
}

/// One finished run, as kept in `runs/NNNNNN.json`.
#[derive(Serialize, Deserialize)]
struct RunRecord {
    run: usize,
    seed: u64,
    values: Vec<String>,
    #[serde(flatten)]
    outcome: Outcome,
    digest: String,
    wall_time_s: f64,
}

pub fn sweep(a: &SweepArgs) -> Result<()> {
    threads(a.threads)?;
    let out = a.out.clone().unwrap_or_else(|| {
        let stem = a
            .experiment
            .file_stem()
            .map_or("sweep".into(), |s| s.to_string_lossy());
        PathBuf::from("runs").join(format!("sweep-{stem}"))
    });
    let s = Sweep::open(&a.experiment, &out, a.resume)?;
    let todo = s.todo();
    if !a.quiet {
        eprintln!(
            "marsim: sweep of {} runs ({} to do) into {}",
            s.runs.len(),
            todo.len(),
            out.display()
        );
    }
    let bar = if a.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        run_bar(s.runs.len(), s.runs.len() - todo.len())
    };
    crate::interrupt::listen("stopping the runs; the finished ones are kept");
    if let Err(e) = run_all(&todo, &bar, |r| s.run(r)) {
        return Err(stopped(e, a, &s, &out));
    }
    s.finish()?;
    if !a.quiet {
        eprintln!("marsim: wrote {}", out.display());
    }
    Ok(())
}

/// Ctrl-C during the runs: how many are done, and the command that
/// finishes the sweep (its finished runs are kept in `runs/`); any other
/// error as it came.
fn stopped(e: anyhow::Error, a: &SweepArgs, s: &Sweep, out: &Path) -> anyhow::Error {
    if !e.chain().any(|c| c.is::<crate::error::Interrupted>()) {
        return e;
    }
    let done = s.runs.len() - s.todo().len();
    crate::error::Interrupted(format!(
        "stopped with {done} of {} runs done; finish with:\n  {} sweep --experiment {} --out {} --resume",
        s.runs.len(),
        crate::interrupt::program(),
        a.experiment.display(),
        out.display()
    ))
    .into()
}

/// A sweep in its output directory, in three parts that may run on
/// different machines: [`Sweep::open`] (once), [`Sweep::run`] (each run to
/// do, anywhere that sees the directory), [`Sweep::finish`] (once, last).
pub struct Sweep {
    exp: Experiment,
    /// Every run of the experiment, in order.
    pub runs: Vec<RunSpec>,
    out: PathBuf,
    manifest: Option<Manifest>,
}

impl Sweep {
    /// Creates the sweep directory `out` for the experiment file, or checks
    /// that it holds this very sweep when resuming (as `--resume`).
    pub fn open(experiment: &Path, out: &Path, resume: bool) -> Result<Self> {
        let exp = Experiment::load(experiment)?;
        let runs = runs_of(&exp, experiment)?;
        let manifest = open_dir(out, experiment, &exp, &runs, resume)?;
        if resume {
            // Said at once, for a sweep whose runs and finish happen
            // elsewhere (a Dask sweep finishes without a manifest in hand).
            let m = serde_json::to_string_pretty(&manifest)?;
            AtomicFile::write(&out.join(MANIFEST), m.as_bytes())?;
        }
        Ok(Self {
            exp,
            runs,
            out: out.to_path_buf(),
            manifest: Some(manifest),
        })
    }

    /// The sweep in `out`, already opened, for running some of its runs.
    pub fn join(experiment: &Path, out: &Path) -> Result<Self> {
        let exp = Experiment::load(experiment)?;
        let runs = runs_of(&exp, experiment)?;
        Ok(Self {
            exp,
            runs,
            out: out.to_path_buf(),
            manifest: None,
        })
    }

    /// The runs not finished yet.
    pub fn todo(&self) -> Vec<&RunSpec> {
        let parts = self.out.join("runs");
        self.runs
            .iter()
            .filter(|r| !part(&parts, r.id, "json").is_file())
            .collect()
    }

    /// Runs `r` into its part files (atomically: a killed run leaves none).
    pub fn run(&self, r: &RunSpec) -> Result<()> {
        save_part(&self.out.join("runs"), r, self.exp.record_every)
    }

    /// Writes `timeseries.csv` and `summary.csv` from every run's parts
    /// (all must be done), and the manifest.
    pub fn finish(&self) -> Result<()> {
        assemble(&self.out, &self.exp, &self.runs)?;
        if let Some(m) = &self.manifest {
            let m = serde_json::to_string_pretty(m)?;
            AtomicFile::write(&self.out.join(MANIFEST), m.as_bytes())?;
        }
        Ok(())
    }
}

/// The experiment's runs, an error naming the file it came from (a bad
/// `[grid]` or `[set]` key is found only here).
fn runs_of(exp: &Experiment, file: &Path) -> Result<Vec<RunSpec>> {
    exp.runs()
        .with_context(|| format!("in experiment {}", file.display()))
}

/// Creates the output directory, or checks that it holds this very sweep
/// when resuming. Returns the manifest to keep.
fn open_dir(
    out: &Path,
    file: &Path,
    exp: &Experiment,
    runs: &[RunSpec],
    resume: bool,
) -> Result<Manifest> {
    let now = humantime::format_rfc3339_seconds(std::time::SystemTime::now()).to_string();
    let sha: String = Sha256::digest(exp.text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let check = model_check(runs)?;
    let configs = configs_sha256(runs)?;
    let path = out.join(MANIFEST);
    if path.is_file() {
        let text = fs::read_to_string(&path)?;
        let mut old: Manifest =
            serde_json::from_str(&text).with_context(|| format!("reading {}", path.display()))?;
        if !resume {
            let done = fs::read_dir(out.join("runs")).map_or(0, |d| d.count() / 2);
            return Err(input(format!(
                "the sweep directory {} already holds a sweep ({done} of {} runs done): run again with --resume to finish it, or give --out a new directory",
                out.display(),
                old.runs
            )));
        }
        if old.experiment_sha256 != sha {
            return Err(input(format!(
                "invalid value for `--resume`: {} was started from a different experiment file (allowed: the same file, unchanged)",
                out.display()
            )));
        }
        if old.configs_sha256 != configs {
            return Err(input(format!(
                "invalid value for `--resume`: {} was started with other run configurations (its base config or presets changed; allowed: the same)",
                out.display()
            )));
        }
        if old.model_check != check {
            return Err(input(format!(
                "invalid value for `--resume`: {} was started by a marsim whose model gives other results (started by {} at commit {}; allowed: the same model)",
                out.display(),
                old.marsim_version,
                old.git_commit.as_deref().unwrap_or("unknown")
            )));
        }
        clear_partial(&out.join("runs"))?;
        old.resumed_at.push(now);
        return Ok(old);
    }
    crate::owners::check(out, "--out", crate::owners::Writer::Sweep)?;
    if resume {
        return Err(input(format!(
            "invalid value for `--resume`: {} holds no sweep to resume (allowed: a directory an earlier sweep wrote)",
            out.display()
        )));
    }
    fs::create_dir_all(out.join("runs")).map_err(|e| crate::error::unwritable(out, &e))?;
    let m = Manifest {
        marsim_version: env!("CARGO_PKG_VERSION").into(),
        git_commit: option_env!("MARSIM_GIT_COMMIT").map(String::from),
        started_at: now,
        resumed_at: Vec::new(),
        experiment_file: file.display().to_string(),
        experiment_sha256: sha,
        model_check: check,
        configs_sha256: configs,
        runs: runs.len(),
        keys: exp.axes.iter().map(|a| a.key.clone()).collect(),
        seeds: exp.seeds.clone(),
        experiment: exp.text.clone(),
    };
    AtomicFile::write(&path, serde_json::to_string_pretty(&m)?.as_bytes())?;
    Ok(m)
}

/// SHA-256 over every run's configuration, as TOML, in run order.
fn configs_sha256(runs: &[RunSpec]) -> Result<String> {
    let mut h = Sha256::new();
    for r in runs {
        h.update(r.config.to_toml()?.as_bytes());
    }
    Ok(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}

/// Removes the hidden half-written parts a killed sweep left behind.
fn clear_partial(parts: &Path) -> Result<()> {
    for e in fs::read_dir(parts)?.flatten() {
        if e.file_name().to_string_lossy().starts_with('.') {
            fs::remove_file(e.path())?;
        }
    }
    Ok(())
}

/// The digest of the first run after 20 steps.
fn model_check(runs: &[RunSpec]) -> Result<String> {
    let Some(first) = runs.first() else {
        return Ok(String::new());
    };
    let mut w = World::new(first.config.clone())?;
    for _ in 0..first.config.run.steps.min(20) {
        w.step();
    }
    Ok(w.digest())
}

fn part(dir: &Path, id: usize, ext: &str) -> PathBuf {
    dir.join(format!("{id:06}.{ext}"))
}

/// The leading CSV fields of a run's rows: run, seed, swept values.
fn lead(r: &RunSpec) -> String {
    let mut s = format!("{},{}", r.id, r.seed);
    for v in &r.values {
        s.push(',');
        s.push_str(&csv_field(v));
    }
    s
}

/// Runs one run, streaming its rows into its part, then writes its record,
/// which marks it done.
fn save_part(dir: &Path, r: &RunSpec, record_every: u64) -> Result<()> {
    let mut f = AtomicFile::create(&part(dir, r.id, "csv"))?;
    let lead = lead(r);
    let res = run_one(
        &r.config,
        record_every,
        |s, _| Ok(writeln!(f, "{lead},{}", s.csv())?),
        |_| {},
    )?;
    f.commit()?;
    let rec = RunRecord {
        run: r.id,
        seed: r.seed,
        values: r.values.clone(),
        outcome: res.outcome,
        digest: res.digest,
        wall_time_s: res.wall_time_s,
    };
    AtomicFile::write(
        &part(dir, r.id, "json"),
        serde_json::to_vec(&rec)?.as_slice(),
    )
}

/// Writes `timeseries.csv` and `summary.csv` from the per-run parts.
fn assemble(out: &Path, exp: &Experiment, runs: &[RunSpec]) -> Result<()> {
    let parts = out.join("runs");
    let keys: Vec<String> = exp.axes.iter().map(|a| csv_field(&a.key)).collect();
    let head = |cols: &[&str]| {
        let mut h = vec!["run".to_string(), "seed".to_string()];
        h.extend(keys.iter().cloned());
        h.extend(cols.iter().map(|c| c.to_string()));
        h.join(",")
    };
    let mut series = AtomicFile::create(&out.join("timeseries.csv"))?;
    writeln!(series, "{}", head(&STEP_COLUMNS))?;
    let mut summary = AtomicFile::create(&out.join("summary.csv"))?;
    let mut cols = outcome_columns();
    cols.push("digest");
    writeln!(summary, "{}", head(&cols))?;
    for r in runs {
        let csv = part(&parts, r.id, "csv");
        let bytes = fs::read(&csv).with_context(|| format!("reading {}", csv.display()))?;
        series.write_all(&bytes)?;
        let json = part(&parts, r.id, "json");
        let rec: RunRecord = serde_json::from_slice(
            &fs::read(&json).with_context(|| format!("reading {}", json.display()))?,
        )
        .with_context(|| format!("reading {}", json.display()))?;
        writeln!(
            summary,
            "{},{},{}",
            lead(r),
            rec.outcome.row().join(","),
            rec.digest
        )?;
    }
    series.commit()?;
    summary.commit()
}
