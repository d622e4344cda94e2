//! The properties the fuzz targets (`fuzz/`, `cargo fuzz run <target>`)
//! check on the inputs users hand us, shared with the test that replays
//! the committed seed corpus (`tests/fuzz_corpus.rs`). Each takes any
//! bytes and panics only where a property fails:
//! - nothing panics or aborts on any input (a bad one is an error value);
//! - an accepted input round-trips where marsim has a writer for it.
//!
//! Memory stays bounded because every reader checks a size before it
//! allocates by it: the checkpoint's length header against the file,
//! postcard's lengths against the bytes left, a configuration's sizes
//! against validation's limits before any world is built.

use std::path::Path;

use marsim_core::record::checkpoint::{decode, seal};
use marsim_core::record::live::Changes;
use marsim_core::{Config, World};

use crate::commands::run::check_changes;
use crate::experiment::Experiment;

/// Worlds at most this big are built, stepped and written again; larger
/// ones (allowed, but slow for a fuzzer) are only parsed and validated.
const SMALL_WORLD: usize = 64;

fn small(cfg: &Config) -> bool {
    cfg.agents.count <= SMALL_WORLD && cfg.field.tiles[0] * cfg.field.tiles[1] <= 4
}

/// Checkpoint decoding: `data` as a whole file, and as the body of a file
/// with a valid header and checksum (so that the fuzzer reaches postcard,
/// the configuration and the state checks, past the SHA-256). An accepted
/// checkpoint resumes, steps, and written again decodes to the same world
/// and the same bytes.
pub fn checkpoint(data: &[u8]) {
    for file in [data.to_vec(), seal(data)] {
        let Ok((cfg, body)) = decode(&file) else {
            continue;
        };
        if !small(&cfg) {
            continue;
        }
        let outcome = body.outcome.clone();
        let Ok(mut world) = World::resume(cfg, body.state) else {
            continue;
        };
        let again = world.checkpoint(&outcome).expect("a resumed world encodes");
        let (cfg2, body2) = decode(&again).expect("a written checkpoint decodes");
        let world2 = World::resume(cfg2, body2.state).expect("a written checkpoint resumes");
        assert_eq!(
            world2.digest(),
            world.digest(),
            "the round trip changed the world"
        );
        assert_eq!(
            world2.checkpoint(&body2.outcome).ok(),
            Some(again),
            "a written checkpoint is not written again the same"
        );
        if world.step_count() < world.config().run.steps {
            world.step();
        }
    }
}

/// Configuration text and `--set`: `data` as TOML, with each comment line
/// `#set KEY=VALUE` applied as `--set` would. A configuration that
/// validates round-trips through its TOML, and a small one builds a world
/// that steps.
pub fn config(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(mut cfg) = Config::from_toml(text) else {
        return;
    };
    for line in text.lines() {
        if let Some((k, v)) = line.strip_prefix("#set ").and_then(|kv| kv.split_once('=')) {
            let _ = cfg.set(k.trim(), v.trim());
        }
    }
    if cfg.validate().is_err() {
        return;
    }
    let toml = cfg.to_toml().expect("a valid configuration writes");
    let back = Config::from_toml(&toml).expect("a written configuration parses");
    assert_eq!(back, cfg, "the TOML round trip changed the configuration");
    assert!(
        back.validate().is_ok(),
        "a written configuration no longer validates"
    );
    if small(&cfg)
        && let Ok(mut world) = World::new(cfg)
    {
        world.step();
    }
}

/// Experiment files: parsed (with any `config` path taken from a
/// directory that does not exist) and expanded into their runs. marsim
/// writes none, so there is no round trip.
pub fn experiment(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(exp) = Experiment::parse(text, Path::new("/nonexistent/marsim-fuzz")) {
        let _ = exp.runs();
    }
}

/// Events files: parsed, written again to the same changes, and checked
/// change by change against the default configuration as `--events` is.
pub fn events(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(changes) = Changes::from_toml(text) {
        let toml = changes.to_toml().expect("accepted changes write");
        let back = Changes::from_toml(&toml).expect("written changes parse");
        assert_eq!(back, changes, "the TOML round trip changed the changes");
    }
    let _ = check_changes(text, "events", &Config::default(), 0);
}
