//! What the window saves: the configuration the run started from (TOML
//! that `marsim run --config` loads), its live changes (for `--events`), the
//! time series as `marsim run` writes it, and PNG screenshots. Every file is
//! written beside its target and renamed into place, so none is ever left
//! half-written.

use std::fs;
use std::io::Write;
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

/// Writes `bytes` to `path` atomically, creating its directory.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ExportError> {
    let io = |source| ExportError::Io {
        path: path.to_path_buf(),
        source,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir).map_err(io)?;
    }
    let name = path
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy());
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result.map_err(io)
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
