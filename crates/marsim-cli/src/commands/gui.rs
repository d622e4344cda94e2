//! `marsim gui`: the interactive window, when built with the `gui` feature
//! (the default); a headless build says how to get it.

use anyhow::Result;

use crate::args::GuiArgs;
use crate::error::input;
use crate::load::resolve;

/// Longest run the window holds (it keeps every step's statistics, about
/// 120 bytes each, for the CSV export).
const MAX_WINDOW_STEPS: u64 = 10_000_000;
/// Most frames an unattended run may take.
const MAX_FRAMES: u32 = 1_000_000;

pub fn gui(a: &GuiArgs) -> Result<()> {
    let mut cfg = resolve(&a.source)?;
    if let Some(s) = a.seed {
        cfg.run.seed = s;
    }
    crate::load::validate(&cfg, &a.source.set)?;
    check_shot(a.screenshot.as_deref(), a.frames)?;
    if cfg.run.steps > MAX_WINDOW_STEPS {
        return Err(input(format!(
            "invalid value for `run.steps`: {} (allowed: 1 to {MAX_WINDOW_STEPS} in the window, which keeps every step's statistics; use `marsim run` for longer runs)",
            cfg.run.steps
        )));
    }
    let preset = match (&a.source.preset, &a.source.config) {
        (_, Some(_)) => String::new(),
        (Some(p), None) => {
            marsim_core::config::find_preset(p).map_or(String::new(), |x| x.name.to_string())
        }
        (None, None) => "2".to_string(),
    };
    open(cfg, &preset, a)
}

/// Checks `--screenshot` and `--frames`.
pub(crate) fn check_shot(screenshot: Option<&std::path::Path>, frames: u32) -> Result<()> {
    if !(1..=MAX_FRAMES).contains(&frames) {
        return Err(input(format!(
            "invalid value for `--frames`: {frames} (allowed: 1 to {MAX_FRAMES})"
        )));
    }
    if let Some(p) = screenshot
        && p.extension().is_none_or(|e| !e.eq_ignore_ascii_case("png"))
    {
        return Err(input(format!(
            "invalid value for `--screenshot`: {} (allowed: a path ending in .png)",
            p.display()
        )));
    }
    if let Some(p) = screenshot {
        writable_dir_of(p)?;
    }
    Ok(())
}

/// Checks, before any frame runs, that the screenshot's directory can take
/// a new file: a probe file is made there and removed.
fn writable_dir_of(shot: &std::path::Path) -> Result<()> {
    let dir = match shot.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => std::path::Path::new("."),
    };
    let probe = dir.join(format!(".marsim-probe-{}", std::process::id()));
    let made = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe);
    match made {
        Ok(_) => std::fs::remove_file(&probe).map_err(Into::into),
        Err(e) => Err(crate::error::unwritable_as(
            "--screenshot",
            "a .png path in a directory marsim can write",
            shot,
            &e,
        )),
    }
}

#[cfg(feature = "gui")]
fn open(cfg: marsim_core::Config, preset: &str, a: &GuiArgs) -> Result<()> {
    let autopilot = marsim_gui::Autopilot {
        screenshot: a.screenshot.clone(),
        frames: a.frames,
        hold: false,
        edit: a.edit,
        size: Some(a.size),
    };
    let mut session = marsim_gui::Session::new(cfg, preset)?;
    session.world_name = a.source.world.clone().unwrap_or_else(|| "default".into());
    let r = marsim_gui::run_session(session, autopilot).map_err(|e| match e {
        // The user can mend this one: exit 2, one line.
        marsim_gui::GuiError::NoDisplay => input(e.to_string()),
        e => e.into(),
    })?;
    if let Some(p) = &a.screenshot {
        let (frame, step) = r.shot.unwrap_or((r.frames, r.steps));
        eprintln!(
            "marsim: wrote {}: step {step}, frame {frame} ({:.1} fps mean), {} agents",
            p.display(),
            r.mean_fps,
            r.agents
        );
    }
    Ok(())
}

#[cfg(not(feature = "gui"))]
fn open(_cfg: marsim_core::Config, _preset: &str, _a: &GuiArgs) -> Result<()> {
    Err(input(
        "invalid command `gui`: this marsim was built without the window (--no-default-features); allowed: run, sweep, reproduce, presets, config, or rebuild with the default features",
    ))
}
