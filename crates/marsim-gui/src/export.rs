//! What the window saves: the configuration the run started from (TOML
//! that `marsim run --config` loads), its live changes (for `--events`), the
//! time series and the summary as `marsim run` writes them, and PNG
//! screenshots. Every file goes through [`crate::files::save`]: written
//! atomically on the desktop, downloaded in the browser.

use std::path::{Path, PathBuf};

use eframe::egui::ColorImage;
use marsim_core::STEP_COLUMNS;

use crate::session::Session;

/// Why a file could not be saved.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    #[error("writing {path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("encoding {path}: {message}")]
    Encode { path: PathBuf, message: String },
}

/// Saves `bytes` as `path` ([`crate::files::save`]), naming the path in
/// the error.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ExportError> {
    crate::files::save(path, bytes).map_err(|source| ExportError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `config.toml` and `events.toml` into `dir`: together they repeat
/// this run up to its current step with `marsim run --config config.toml
/// --events events.toml`.
pub fn config_and_events(s: &Session, dir: &Path) -> Result<Vec<PathBuf>, ExportError> {
    let cfg_path = dir.join("config.toml");
    let ev_path = dir.join("events.toml");
    let encode = |path: &Path, e: marsim_core::ConfigError| ExportError::Encode {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let cfg = s.replay_config().map_err(|e| encode(&cfg_path, e))?;
    let text = cfg.to_toml().map_err(|e| encode(&cfg_path, e))?;
    write_atomic(&cfg_path, text.as_bytes())?;
    let events = s.changes.to_toml().map_err(|e| encode(&ev_path, e))?;
    write_atomic(&ev_path, events.as_bytes())?;
    Ok(vec![cfg_path, ev_path])
}

/// The time series so far, with the columns and number format of
/// `marsim run`'s `timeseries.csv`.
pub fn timeseries_csv(s: &Session) -> String {
    let mut out = STEP_COLUMNS.join(",");
    out.push('\n');
    for st in &s.history {
        out.push_str(&st.csv());
        out.push('\n');
    }
    out
}

/// Writes `timeseries.csv` into `dir`.
pub fn timeseries(s: &Session, dir: &Path) -> Result<PathBuf, ExportError> {
    let path = dir.join("timeseries.csv");
    write_atomic(&path, timeseries_csv(s).as_bytes())?;
    Ok(path)
}

/// `summary.json` as `marsim run` writes it for the steps so far, without
/// its timings (a window's run has no wall time of its own) and its
/// resume record.
pub fn summary_json(s: &Session) -> Result<String, ExportError> {
    let w = s.world();
    let cfg = s
        .replay_config()
        .map_err(|e| encode("summary.json", e.to_string()))?;
    let mut v = serde_json::json!({
        "marsim_version": env!("CARGO_PKG_VERSION"),
        "seed": w.config().run.seed,
        "steps": w.step_count(),
        "agents": w.agents().len(),
    });
    let outcome =
        serde_json::to_value(&s.outcome).map_err(|e| encode("summary.json", e.to_string()))?;
    if let (Some(m), serde_json::Value::Object(o)) = (v.as_object_mut(), outcome) {
        m.extend(o);
        m.insert("digest".into(), w.digest().into());
        m.insert("live_changes".into(), s.changes.change.len().into());
        let c = serde_json::to_value(&cfg).map_err(|e| encode("summary.json", e.to_string()))?;
        m.insert("config".into(), c);
    }
    serde_json::to_string_pretty(&v).map_err(|e| encode("summary.json", e.to_string()))
}

fn encode(path: &str, message: String) -> ExportError {
    ExportError::Encode {
        path: PathBuf::from(path),
        message,
    }
}

/// Writes `summary.json` into `dir`.
pub fn summary(s: &Session, dir: &Path) -> Result<PathBuf, ExportError> {
    let path = dir.join("summary.json");
    write_atomic(&path, summary_json(s)?.as_bytes())?;
    Ok(path)
}

/// Encodes a screenshot as PNG and writes it to `path`.
pub fn png(image: &ColorImage, path: &Path) -> Result<(), ExportError> {
    let [w, h] = image.size;
    let rgba: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
    let mut bytes = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut bytes);
    image::ImageEncoder::write_image(
        encoder,
        &rgba,
        w as u32,
        h as u32,
        image::ExtendedColorType::Rgba8,
    )
    .map_err(|e| ExportError::Encode {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    write_atomic(path, &bytes)
}
