//! From flags to a validated [`Config`]: base (preset or file), then every
//! `--set`, then the dedicated flags; validated once, at the end.

use std::io::Read;
use std::path::Path;

use anyhow::{Context, Result};
use marsim_core::Config;
use marsim_core::config::preset_on;

use crate::args::Source;
use crate::error::input;

/// Largest configuration or events file read, in bytes.
pub const MAX_CONFIG_BYTES: u64 = 16 << 20;

/// The configuration named by `src`, overrides applied, not yet validated.
pub fn resolve(src: &Source) -> Result<Config> {
    let mut cfg = match (&src.preset, &src.config) {
        (_, Some(path)) => {
            let text = read_config(path)?;
            Config::from_toml(&text).with_context(|| format!("in config {}", path.display()))?
        }
        (name, None) => on_world(name.as_deref().unwrap_or("2"), src.world.as_deref())?,
    };
    apply_sets(&mut cfg, &src.set)?;
    Ok(cfg)
}

/// Preset `name` on the world `world` (`None`: the default world).
pub fn on_world(name: &str, world: Option<&str>) -> Result<Config> {
    let base = marsim_core::config::world(world.unwrap_or("default"))?;
    Ok(preset_on(name, base)?)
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
    read_text(path, "--config", MAX_CONFIG_BYTES)
}

/// The text of `flag`'s file `path` (`-`: standard input), read through a
/// bound of `limit` bytes, so that `/dev/zero` or a huge file is refused
/// rather than read into memory whole.
pub fn read_text(path: &Path, flag: &str, limit: u64) -> Result<String> {
    let bad = |why: String| {
        input(format!(
            "invalid value for `{flag}`: {} ({why})",
            path.display()
        ))
    };
    let mut bytes = Vec::new();
    let n = if path == Path::new("-") {
        std::io::stdin().take(limit + 1).read_to_end(&mut bytes)
    } else {
        let f = std::fs::File::open(path).map_err(|e| bad(e.to_string()))?;
        f.take(limit + 1).read_to_end(&mut bytes)
    }
    .map_err(|e| bad(e.to_string()))?;
    if n as u64 > limit {
        return Err(bad(format!("allowed: a file of at most {limit} bytes")));
    }
    String::from_utf8(bytes).map_err(|e| bad(format!("not UTF-8 text: {e}")))
}
