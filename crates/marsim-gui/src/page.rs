//! What a web page's URL query opens: `?preset=2&seed=1&run_to=500` is
//! the run `marsim run --preset 2 --seed 1 --steps 500` makes (and
//! `&world=printed` the one of `--world printed`), so a link
//! in a paper, or a test, opens exactly that run. The browser splits and
//! decodes the query; this checks and applies it, on any target.

use marsim_core::config::preset_on;
use marsim_core::{Config, ConfigError};

/// The run a query asks for.
#[derive(Clone, Debug, PartialEq)]
pub struct PageRun {
    pub cfg: Config,
    /// The preset's name ("" for none given: preset 2).
    pub preset: String,
    /// The named world the preset went on ("default" for none given).
    pub world: String,
    /// Run at once, to this step (`run.steps`), then stop there.
    pub run_to: Option<u64>,
    /// Step as fast as the frame budget allows, rather than one a frame.
    pub fastest: bool,
}

/// The keys a query takes besides dotted configuration keys.
const KEYS: &str = "preset, world, seed, run_to, agents, fastest, or a dotted configuration key such as field.tiles";

fn invalid(key: &str, value: &str, allowed: &str) -> ConfigError {
    ConfigError::Invalid {
        key: key.into(),
        value: value.into(),
        allowed: allowed.into(),
    }
}

fn whole(key: &str, value: &str, lo: u64, hi: u64) -> Result<u64, ConfigError> {
    value
        .parse::<u64>()
        .ok()
        .filter(|v| (lo..=hi).contains(v))
        .ok_or_else(|| invalid(key, value, &format!("a whole number from {lo} to {hi}")))
}

/// The run of the query's `(key, value)` pairs, in order: `preset` first
/// whatever its place, then `seed` (as `--seed`), `agents` (as
/// `--agents`), dotted keys (as `--set`), and `run_to` (as `--steps`,
/// which also starts the run). Each bad key or value is an error naming it.
pub fn page_run(pairs: &[(String, String)]) -> Result<PageRun, ConfigError> {
    let name = pairs
        .iter()
        .rev()
        .find(|(k, _)| k == "preset")
        .map_or("", |(_, v)| v.as_str());
    let world = pairs
        .iter()
        .rev()
        .find(|(k, _)| k == "world")
        .map_or("default", |(_, v)| v.as_str());
    let base = marsim_core::config::world(world)?;
    let mut cfg = preset_on(if name.is_empty() { "2" } else { name }, base)?;
    let (mut run_to, mut fastest) = (None, false);
    for (k, v) in pairs {
        match k.as_str() {
            "preset" | "world" => {}
            "seed" => cfg.run.seed = whole("seed", v, 0, i64::MAX as u64)?,
            "agents" => cfg.agents.count = whole("agents", v, 1, 1_000_000)? as usize,
            "run_to" => run_to = Some(whole("run_to", v, 1, 100_000_000)?),
            "fastest" => {
                fastest = match v.as_str() {
                    "" | "1" | "true" => true,
                    "0" | "false" => false,
                    _ => return Err(invalid("fastest", v, "1, true, 0 or false")),
                }
            }
            k if k.contains('.') => cfg.set(k, v)?,
            _ => return Err(invalid(k, v, KEYS)),
        }
    }
    if let Some(n) = run_to {
        cfg.run.steps = n;
    }
    cfg.validate()?;
    Ok(PageRun {
        cfg,
        preset: name.to_string(),
        world: world.to_string(),
        run_to,
        fastest,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use marsim_core::config::preset;

    fn q(s: &str) -> Vec<(String, String)> {
        s.split('&')
            .filter(|p| !p.is_empty())
            .map(|p| {
                let (k, v) = p.split_once('=').unwrap_or((p, ""));
                (k.to_string(), v.to_string())
            })
            .collect()
    }

    #[test]
    fn the_papers_link_is_the_cli_run() {
        let r = page_run(&q("preset=2&seed=1&run_to=500")).unwrap();
        let mut cli = preset("2").unwrap();
        (cli.run.seed, cli.run.steps) = (1, 500);
        assert_eq!(r.cfg, cli);
        assert_eq!(
            (r.run_to, r.fastest, r.preset.as_str()),
            (Some(500), false, "2")
        );
        let tiled = page_run(&q("agents=1000&field.tiles=[5,5]&preset=3&fastest")).unwrap();
        assert_eq!(
            (tiled.cfg.agents.count, tiled.cfg.field.tiles),
            (1000, [5, 5])
        );
        assert!(tiled.fastest && tiled.cfg.steering == preset("3").unwrap().steering);
    }

    #[test]
    fn a_world_in_the_query_is_the_cli_world() {
        let r = page_run(&q("world=printed&preset=1&seed=4")).unwrap();
        let mut cli = marsim_core::config::preset_on("1", marsim_core::config::printed()).unwrap();
        cli.run.seed = 4;
        assert_eq!((r.cfg, r.world.as_str()), (cli, "printed"));
        assert_eq!(page_run(&q("preset=1")).unwrap().world, "default");
    }

    #[test]
    fn a_bad_query_names_the_key_and_value() {
        for (query, key) in [
            ("preset=9", "preset"),
            ("world=printd", "world"),
            ("seed=-1", "seed"),
            ("run_to=0", "run_to"),
            ("agents=x", "agents"),
            ("fastest=maybe", "fastest"),
            ("colour=red", "colour"),
            ("energy.e_max=-3", "energy.e_max"),
        ] {
            let e = page_run(&q(query)).unwrap_err();
            assert_eq!(e.key(), key, "{query}: {e}");
        }
    }
}
