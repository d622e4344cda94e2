//! From flags to a validated [`Config`]: base (preset or file), then every
//! `--set`, then the dedicated flags; validated once, at the end.

use std::io::Read;
use std::path::Path;

use anyhow::{Context, Result};
use marsim_core::Config;
use marsim_core::config::preset;

use crate::args::Source;
use crate::error::input;

/// Largest configuration file read, in bytes.
const MAX_CONFIG_BYTES: u64 = 16 << 20;

/// The configuration named by `src`, overrides applied, not yet validated.
pub fn resolve(src: &Source) -> Result<Config> {
    let mut cfg = match (&src.preset, &src.config) {
        (_, Some(path)) => {
            let text = read_config(path)?;
            Config::from_toml(&text).with_context(|| format!("in config {}", path.display()))?
        }
        (Some(name), None) => preset(name)?,
        (None, None) => preset("2")?,
    };
    apply_sets(&mut cfg, &src.set)?;
    Ok(cfg)
}

/// Applies `--set KEY=VALUE` overrides in order, but `field.layout` and
/// `field.scale` first (see `Config::set_all`).
pub fn apply_sets(cfg: &mut Config, sets: &[String]) -> Result<()> {
    let pairs = sets
        .iter()
        .map(|kv| split_set(kv))
        .collect::<Result<Vec<_>>>()?;
    cfg.set_all(pairs)
        .map_err(|(i, e)| anyhow::Error::new(e).context(format!("in --set {}", sets[i])))?;
    Ok(())
}

/// Validates `cfg`, made with `sets`: an error about a key one of them
/// set says so, "in --set KEY=VALUE: …", as an error in a file names the
/// file.
pub fn validate(cfg: &Config, sets: &[String]) -> Result<()> {
    cfg.validate().map_err(|e| {
        let key = e.key().to_string();
        let by = sets.iter().rev().find(|kv| {
            split_set(kv).is_ok_and(|(k, _)| {
                !k.is_empty()
                    && key
                        .strip_prefix(k)
                        .is_some_and(|r| r.is_empty() || r.starts_with(['.', '[']))
            })
        });
        match by {
            Some(kv) => anyhow::Error::new(e).context(format!("in --set {kv}")),
            None => e.into(),
        }
    })
}

/// One `--set` argument as (key, value).
pub fn split_set(kv: &str) -> Result<(&str, &str)> {
    let (k, v) = kv.split_once('=').ok_or_else(|| {
        input(format!(
            "invalid value for `--set`: {kv:?} (allowed: KEY=VALUE, e.g. learning.e_low=0.3)"
        ))
    })?;
    Ok((k.trim(), v.trim()))
}

fn read_config(path: &Path) -> Result<String> {
    let mut text = String::new();
    let limit = MAX_CONFIG_BYTES + 1;
    let n = if path == Path::new("-") {
        std::io::stdin().take(limit).read_to_string(&mut text)
    } else {
        let f = std::fs::File::open(path).map_err(|e| {
            input(format!(
                "invalid value for `--config`: {} ({e})",
                path.display()
            ))
        })?;
        f.take(limit).read_to_string(&mut text)
    }
    .map_err(|e| {
        input(format!(
            "invalid value for `--config`: {} is not UTF-8 text ({e})",
            path.display()
        ))
    })?;
    if n as u64 > MAX_CONFIG_BYTES {
        return Err(input(format!(
            "invalid value for `--config`: {} (allowed: a file of at most {MAX_CONFIG_BYTES} bytes)",
            path.display()
        )));
    }
    Ok(text)
}
