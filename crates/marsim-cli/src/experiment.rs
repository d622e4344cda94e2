//! The experiment file of `marsim sweep`, in the manner of NetLogo's
//! BehaviorSpace: a base configuration, fixed overrides, a grid of values
//! for any config keys, the seeds, the steps and how often to record.
//!
//! ```toml
//! preset = "2"              # or: config = "base.toml" (beside this file)
//! world = "printed"         # the preset's base (default: default; see --world)
//! steps = 3000
//! record_every = 10
//! replicates = 30           # seeds derived from (master_seed, replicate)
//! master_seed = 1           # or: seeds = [1, 2, 3] / seeds = { from = 1, to = 30 }
//! [set]
//! "food.energy" = 300.0
//! [grid]
//! preset = ["1", "2", "3"]  # the special key: swaps the base preset
//! "steering.g_sp" = [0.0, 5.0, 10.0]
//! "learning.fp_rule" = ["three_band", "two_band"]
//! ```
//!
//! Runs are numbered grid point by grid point (keys in sorted order, the
//! last varying fastest), each point taking every seed in turn. Every grid
//! point uses the same seeds, so points are compared on common random
//! numbers; each seed is also what `marsim run --seed` takes to repeat a run.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use marsim_core::model::rng::derive_seed;
use marsim_core::{Config, ConfigError};
use serde::Deserialize;

use crate::error::input;

mod runs;

/// Most runs one sweep may hold.
pub const MAX_RUNS: usize = 1_000_000;
/// Most recorded rows (runs × steps / record_every) one sweep may write.
const MAX_ROWS: f64 = 1e9;
/// Most recorded rows one run may write (its rows are kept until it ends).
const MAX_RUN_ROWS: f64 = 1e7;
/// Largest experiment file read, in bytes.
const MAX_FILE_BYTES: u64 = 1 << 20;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    preset: Option<String>,
    world: Option<String>,
    config: Option<PathBuf>,
    steps: Option<u64>,
    #[serde(default = "one")]
    record_every: u64,
    #[serde(default = "one")]
    master_seed: u64,
    replicates: Option<u64>,
    seeds: Option<Seeds>,
    #[serde(default)]
    set: toml::Table,
    #[serde(default)]
    grid: toml::Table,
}

fn one() -> u64 {
    1
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum Seeds {
    List(Vec<u64>),
    Range { from: u64, to: u64 },
}

/// One swept key and the values it takes.
#[derive(Clone, Debug)]
pub struct Axis {
    pub key: String,
    pub values: Vec<toml::Value>,
}

/// A parsed, validated experiment.
#[derive(Debug)]
pub struct Experiment {
    /// The file as written.
    pub text: String,
    /// The base configuration, before `[set]`.
    base: Config,
    /// The world a `[grid]` preset goes on (`None`: the default world).
    world: Option<String>,
    /// The fixed overrides of `[set]`, in sorted key order.
    sets: Vec<(String, toml::Value)>,
    /// Steps per run.
    pub steps: u64,
    /// The grid, keys in sorted order.
    pub axes: Vec<Axis>,
    /// The seeds every grid point runs.
    pub seeds: Vec<u64>,
    /// Record one row every this many steps.
    pub record_every: u64,
}

/// One run of the sweep.
#[derive(Clone, Debug)]
pub struct RunSpec {
    /// Run index, from 0.
    pub id: usize,
    /// The run's seed (`run.seed`).
    pub seed: u64,
    /// The swept values as written in CSV, one per axis.
    pub values: Vec<String>,
    /// The run's full, validated configuration.
    pub config: Config,
}

impl Experiment {
    /// Reads and checks the experiment file at `path`.
    pub fn load(path: &Path) -> Result<Self> {
        let text = crate::load::read_text(path, "--experiment", MAX_FILE_BYTES)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::parse(&text, dir).with_context(|| format!("in experiment {}", path.display()))
    }

    /// Parses experiment text; a `config` path is taken relative to `dir`.
    pub fn parse(text: &str, dir: &Path) -> Result<Self> {
        let f: File = marsim_core::config::parse_toml(text).map_err(|e| match e {
            ConfigError::Invalid { key, value, .. } if key == "seeds" => ConfigError::invalid(
                key,
                value,
                "a list of whole numbers, or { from = A, to = B }",
            ),
            e => e,
        })?;
        let base = match (&f.preset, &f.config) {
            (Some(_), Some(_)) => {
                return Err(input(
                    "invalid experiment: `preset` and `config` both given (allowed: one of them)",
                ));
            }
            (_, Some(_)) if f.world.is_some() => {
                return Err(input(
                    "invalid experiment: `world` and `config` both given (allowed: `world` with a preset, or a `config` file)",
                ));
            }
            (_, Some(p)) => {
                let path = dir.join(p);
                let t = crate::load::read_text(&path, "config", crate::load::MAX_CONFIG_BYTES)?;
                Config::from_toml(&t).with_context(|| format!("in config {}", path.display()))?
            }
            (name, None) => {
                crate::load::on_world(name.as_deref().unwrap_or("2"), f.world.as_deref())?
            }
        };
        if let Some(s) = f.steps
            && !(1..=marsim_core::config::limits::STEPS).contains(&s)
        {
            return Err(input(format!(
                "invalid value for `steps`: {s} (allowed: 1 to {})",
                marsim_core::config::limits::STEPS
            )));
        }
        let sets = leaves(&f.set, "");
        if let Some((k, _)) = sets.iter().find(|(k, _)| k.starts_with("run.")) {
            return Err(input(format!(
                "invalid experiment key `set.{k}` (allowed: not a `run.` key; give `steps` and `seeds`/`replicates` at the top of the file)"
            )));
        }
        let mut with_sets = base.clone();
        apply_sets(&mut with_sets, &sets)?;
        let steps = f.steps.unwrap_or(with_sets.run.steps);
        if f.record_every == 0 || f.record_every > steps.max(1) {
            return Err(input(format!(
                "invalid value for `record_every`: {} (allowed: 1 to steps = {steps})",
                f.record_every
            )));
        }
        let axes = axes(&f.grid)?;
        if let Some(a) = axes.iter().find(|a| a.key.starts_with("run.")) {
            return Err(input(format!(
                "invalid experiment key `grid.{}` (allowed: not a `run.` key; give `steps` and `seeds`/`replicates` at the top of the file)",
                a.key
            )));
        }
        if f.config.is_some() && axes.iter().any(|a| a.key == PRESET) {
            return Err(input(
                "invalid value for `grid.preset`: a preset grid with a `config` base (allowed: a preset grid with a preset base, or no preset grid)",
            ));
        }
        let seeds = seeds(&f)?;
        let exp = Self {
            text: text.to_string(),
            base,
            world: f.world.clone(),
            sets,
            steps,
            axes,
            seeds,
            record_every: f.record_every,
        };
        let n = exp.points().saturating_mul(exp.seeds.len());
        if n > MAX_RUNS {
            return Err(input(format!(
                "invalid experiment: {n} runs (allowed: at most {MAX_RUNS}; grid points × seeds)"
            )));
        }
        let per_run = (exp.steps / exp.record_every) as f64;
        if per_run > MAX_RUN_ROWS {
            return Err(input(format!(
                "invalid value for `record_every`: {} (allowed: large enough that steps / record_every ≤ {MAX_RUN_ROWS:e} rows per run; here {per_run:e})",
                exp.record_every
            )));
        }
        let rows = n as f64 * per_run;
        if rows > MAX_ROWS {
            return Err(input(format!(
                "invalid value for `record_every`: {} (allowed: large enough that runs × steps / record_every ≤ {MAX_ROWS:e}; here {rows:e})",
                exp.record_every
            )));
        }
        Ok(exp)
    }
}

/// The grid key that swaps the base preset (e.g. `preset = ["1", "2", "3"]`).
pub(crate) const PRESET: &str = "preset";

/// Applies `[set]` alone.
fn apply_sets(cfg: &mut Config, sets: &[(String, toml::Value)]) -> Result<()> {
    apply_keys(
        cfg,
        sets.iter().map(|(k, v)| (k.as_str(), v, "[set]")).collect(),
    )
}

/// Applies (key, value, table) as `Config::set_all` does: in order, but
/// the keys which replace or rescale the whole layout first.
pub(crate) fn apply_keys(cfg: &mut Config, keys: Vec<(&str, &toml::Value, &str)>) -> Result<()> {
    let texts: Vec<String> = keys.iter().map(|(_, v, _)| v.to_string()).collect();
    cfg.set_all(
        keys.iter()
            .zip(&texts)
            .map(|((k, _, _), t)| (*k, t.as_str())),
    )
    .map_err(|(i, e)| {
        let (key, _, from) = keys[i];
        anyhow::Error::new(e).context(format!("in {from} {key}"))
    })
}

/// The dotted keys and values under `t`. A section name (`learning`) is
/// walked into, so `[grid] learning.e_low = [...]` and
/// `"learning.e_low" = [...]` agree; below it a table is a value
/// (`"food.respawn_region" = { min = [..], max = [..] }`).
fn leaves(t: &toml::Table, prefix: &str) -> Vec<(String, toml::Value)> {
    let mut out = Vec::new();
    for (k, v) in t {
        match v {
            toml::Value::Table(sub) if prefix.is_empty() && !k.contains('.') => {
                out.extend(leaves(sub, k));
            }
            _ if prefix.is_empty() => out.push((k.clone(), v.clone())),
            _ => out.push((format!("{prefix}.{k}"), v.clone())),
        }
    }
    out
}

fn axes(grid: &toml::Table) -> Result<Vec<Axis>> {
    let mut axes: Vec<Axis> = leaves(grid, "")
        .into_iter()
        .map(|(key, v)| match v {
            toml::Value::Array(values) if !values.is_empty() => Ok(Axis { key, values }),
            other => Err(input(format!(
                "invalid value for `grid.{key}`: {other} (allowed: a non-empty list of values)"
            ))),
        })
        .collect::<Result<_>>()?;
    axes.sort_by(|a, b| a.key.cmp(&b.key));
    Ok(axes)
}

fn seeds(f: &File) -> Result<Vec<u64>> {
    let seeds = match (&f.seeds, f.replicates) {
        (Some(_), Some(_)) => {
            return Err(input(
                "invalid experiment: `seeds` and `replicates` both given (allowed: one of them)",
            ));
        }
        (None, None) => {
            return Err(input(
                "invalid experiment: no seeds (allowed: `seeds = [..]`, `seeds = { from = A, to = B }` or `replicates = N`)",
            ));
        }
        (Some(Seeds::List(list)), None) => list.clone(),
        (Some(Seeds::Range { from, to }), None) => {
            if from > to || to - from >= MAX_RUNS as u64 {
                return Err(input(format!(
                    "invalid value for `seeds`: {{ from = {from}, to = {to} }} (allowed: from ≤ to, at most {MAX_RUNS} seeds)"
                )));
            }
            (*from..=*to).collect()
        }
        (None, Some(n)) => {
            if n == 0 || n > MAX_RUNS as u64 {
                return Err(input(format!(
                    "invalid value for `replicates`: {n} (allowed: 1 to {MAX_RUNS})"
                )));
            }
            (0..n).map(|k| derive_seed(f.master_seed, k)).collect()
        }
    };
    if let Some(s) = seeds
        .iter()
        .find(|&&s| s > marsim_core::config::limits::SEED)
    {
        return Err(input(format!(
            "invalid value for `seeds`: {s} (allowed: whole numbers from 0 to {})",
            marsim_core::config::limits::SEED
        )));
    }
    if seeds.is_empty() || seeds.len() > MAX_RUNS {
        return Err(input(format!(
            "invalid value for `seeds`: {} seeds (allowed: 1 to {MAX_RUNS})",
            seeds.len()
        )));
    }
    Ok(seeds)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Experiment> {
        Experiment::parse(text, Path::new("."))
    }

    #[test]
    fn grid_runs_in_order_with_common_seeds() {
        let e = parse(
            r#"preset = "1"
steps = 40
record_every = 10
seeds = { from = 5, to = 6 }
[set]
"food.energy" = 300.0
[grid]
steering.g_sp = [0.0, 5.0]
"learning.fp_rule" = ["three_band", "two_band", "three_band"]
"#,
        )
        .unwrap();
        let runs = e.runs().unwrap();
        assert_eq!(runs.len(), 2 * 3 * 2);
        // keys sorted: learning.fp_rule first, steering.g_sp fastest
        assert_eq!(e.axes[0].key, "learning.fp_rule");
        assert_eq!(runs[0].values, ["three_band", "0.0"]);
        assert_eq!(runs[2].values, ["three_band", "5.0"]);
        assert_eq!(runs[4].values, ["two_band", "0.0"]);
        assert_eq!(
            runs.iter().map(|r| r.seed).collect::<Vec<_>>()[..4],
            [5, 6, 5, 6]
        );
        assert_eq!(runs[3].config.steering.g_sp, 5.0);
        assert_eq!(runs[3].config.food.energy, 300.0);
        assert_eq!(runs[3].config.learning.e_low, 0.25, "preset 1's E_low");
        assert!(runs.iter().all(|r| r.config.run.steps == 40));
    }

    #[test]
    fn a_preset_grid_swaps_the_base_and_keeps_the_sets() {
        let e = parse(
            "seeds = [1]\nsteps = 20\n[set]\n\"food.energy\" = 250.0\nfood.respawn_region = { min = [50.0, 50.0], max = [90.0, 90.0] }\n[grid]\npreset = [\"1\", \"3\"]\n",
        )
        .unwrap();
        let runs = e.runs().unwrap();
        assert_eq!(runs[0].config.steering.g_sp, 0.0);
        assert_eq!(runs[1].config.steering.g_sp, 10.0);
        assert!(
            runs.iter()
                .all(|r| r.config.food.energy == 250.0 && r.config.run.steps == 20)
        );
        assert_eq!(runs[1].values, ["3"]);
        let r = runs[1].config.food.respawn_region.as_ref().unwrap();
        assert_eq!((r.min, r.max), ([50.0, 50.0], [90.0, 90.0]));
    }

    #[test]
    fn a_layout_goes_first_whatever_the_key_order() {
        // Sorted, "field.layout" would come after "field.in_between".
        let e = parse(
            "seeds = [1]\nsteps = 5\n[set]\n\"field.start_region\" = { min = [1.0, 1.0], max = [9.0, 9.0] }\n\"field.layout\" = \"food_near_start\"\n[grid]\n\"field.scale\" = [1.0, 2.0]\n",
        )
        .unwrap();
        let runs = e.runs().unwrap();
        let (one, two) = (&runs[0].config, &runs[1].config);
        assert_eq!(one.food.positions[0], [32.0, 8.0], "the layout applies");
        assert_eq!(two.food.positions[0], [64.0, 16.0], "then the scale");
        assert_eq!(
            two.field.start_region.max,
            [9.0, 9.0],
            "then the explicit key"
        );
    }

    #[test]
    fn replicates_derive_seeds_from_the_master_seed() {
        let e = parse("replicates = 3\nmaster_seed = 9\nsteps = 10\n").unwrap();
        assert_eq!(
            e.seeds,
            (0..3).map(|k| derive_seed(9, k)).collect::<Vec<_>>()
        );
        assert_ne!(e.seeds[0], e.seeds[1]);
    }

    #[test]
    fn bad_experiments_name_the_key() {
        for (text, key) in [
            ("replicates = 0", "replicates"),
            ("seeds = { from = 3, to = 1 }", "seeds"),
            ("seeds = [1]\nrecord_every = 0", "record_every"),
            (
                "seeds = [1]\n[grid]\n\"learning.e_low\" = 0.3",
                "grid.learning.e_low",
            ),
            (
                "seeds = [1]\n[grid]\n\"learning.nope\" = [1.0]",
                "learning.nope",
            ),
            (
                "seeds = [1]\n[grid]\n\"learning.e_low\" = [2.0]",
                "learning.e_low",
            ),
            ("seeds = [1]\nstepz = 3", "stepz"),
            ("seeds = [1]\nreplicates = 2", "replicates"),
            ("seeds = [1]\npreset = \"9\"", "preset"),
            ("seeds = [1]\nsteps = 0", "`steps`"),
            ("seeds = \"many\"", "{ from = A, to = B }"),
            (
                "seeds = [1]\n[grid]\n\"run.seed\" = [1, 2]",
                "grid.run.seed",
            ),
            ("seeds = [1]\n[set]\n\"run.steps\" = 5", "set.run.steps"),
            ("seeds = [1]\nsteps = 100000000", "record_every"),
        ] {
            let err = parse(text).and_then(|e| e.runs().map(|_| ()));
            let msg = format!("{:#}", err.expect_err(text));
            assert!(msg.contains(key), "{text}: {msg}");
        }
    }
}
