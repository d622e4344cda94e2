//! An experiment expanded into its runs: each grid point (keys in sorted
//! order, the last varying fastest) with every seed in turn, each run's
//! configuration built as `marsim run` would build it and validated.

use anyhow::{Context, Result};

use super::{Experiment, PRESET, RunSpec, apply_keys};

impl Experiment {
    /// Number of grid points (1 with no grid).
    pub fn points(&self) -> usize {
        self.axes
            .iter()
            .fold(1usize, |n, a| n.saturating_mul(a.values.len()))
    }

    /// Every run, in order, each configuration validated.
    pub fn runs(&self) -> Result<Vec<RunSpec>> {
        let mut out = Vec::with_capacity(self.points() * self.seeds.len());
        for point in 0..self.points() {
            let mut rest = point;
            let mut picks = vec![0; self.axes.len()];
            for (k, a) in self.axes.iter().enumerate().rev() {
                picks[k] = rest % a.values.len();
                rest /= a.values.len();
            }
            let picked: Vec<(&str, &toml::Value)> = self
                .axes
                .iter()
                .zip(&picks)
                .map(|(a, &i)| (a.key.as_str(), &a.values[i]))
                .collect();
            let mut cfg = match picked.iter().find(|(k, _)| *k == PRESET) {
                Some((_, v)) => crate::load::on_world(&csv_value(v), self.world.as_deref())
                    .context("in [grid] preset")?,
                None => self.base.clone(),
            };
            // [set] before [grid], but the keys that replace or rescale the
            // whole layout before either, so the others refine it.
            let keys: Vec<(&str, &toml::Value, &str)> = self
                .sets
                .iter()
                .map(|(k, v)| (k.as_str(), v, "[set]"))
                .chain(
                    picked
                        .iter()
                        .filter(|(k, _)| *k != PRESET)
                        .map(|&(k, v)| (k, v, "[grid]")),
                )
                .collect();
            apply_keys(&mut cfg, keys)?;
            cfg.run.steps = self.steps;
            let values: Vec<String> = picked.iter().map(|(_, v)| csv_value(v)).collect();
            for &seed in &self.seeds {
                let mut c = cfg.clone();
                c.run.seed = seed;
                let id = out.len();
                c.validate().with_context(|| {
                    let point: Vec<String> = self
                        .axes
                        .iter()
                        .zip(&values)
                        .map(|(a, v)| format!("{}={v}", a.key))
                        .collect();
                    format!("in run {id} ({}, seed {seed})", point.join(", "))
                })?;
                out.push(RunSpec {
                    id,
                    seed,
                    values: values.clone(),
                    config: c,
                });
            }
        }
        Ok(out)
    }
}

/// A swept value as one CSV field's content: strings bare, the rest as TOML.
fn csv_value(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}
