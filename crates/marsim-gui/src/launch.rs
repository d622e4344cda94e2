//! Opening the window: eframe with the glow (OpenGL) renderer, which runs
//! on Mesa's software GL where there is no GPU.

use std::sync::{Arc, Mutex};

use eframe::egui;
use marsim_core::Config;

use crate::app::{Autopilot, MarsimApp};
use crate::session::Session;

/// What an unattended run measured.
#[derive(Clone, Debug, Default)]
pub struct Report {
    pub frames: u32,
    pub mean_fps: f64,
    pub steps: u64,
    pub agents: usize,
    /// The frame and the step the autopilot's screenshot shows (its image
    /// arrives frames later, while the run goes on).
    pub shot: Option<(u32, u64)>,
    /// Whether the autopilot's screenshot was written.
    pub saved: bool,
    /// Why it was not.
    pub failure: Option<String>,
}

/// Why the window could not run.
#[derive(Debug, thiserror::Error)]
pub enum GuiError {
    #[error(transparent)]
    Config(#[from] marsim_core::ConfigError),
    #[error(
        "no display found: set DISPLAY (or WAYLAND_DISPLAY) to open the window; on a server, a screenshot works under a virtual display: `xvfb-run -a marsim gui --screenshot FILE.png`; or run headless with `marsim run`"
    )]
    NoDisplay,
    #[error("the window could not open: {0}")]
    Window(String),
    #[error("the window closed before the screenshot was saved")]
    NoScreenshot,
    #[error("the screenshot could not be saved: {0}")]
    Screenshot(String),
}

/// Opens the window on `cfg` and returns when it closes.
pub fn run(cfg: Config, preset: &str, autopilot: Autopilot) -> Result<Report, GuiError> {
    if !has_display() {
        return Err(GuiError::NoDisplay);
    }
    open(MarsimApp::new(cfg, preset, autopilot)?)
}

/// Opens the window on a prepared session (a replay) and returns when it
/// closes.
pub fn run_session(session: Session, autopilot: Autopilot) -> Result<Report, GuiError> {
    if !has_display() {
        return Err(GuiError::NoDisplay);
    }
    open(MarsimApp::with_session(session, autopilot))
}

fn open(app: MarsimApp) -> Result<Report, GuiError> {
    let wants_shot = app.autopilot.screenshot.is_some();
    let size = app.autopilot.size.unwrap_or([1400.0, 900.0]);
    let report = Arc::new(Mutex::new(Report::default()));
    let shared = Arc::clone(&report);
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(size)
            .with_title("marsim — Maeda (1999) multi-agent robot simulator"),
        renderer: eframe::Renderer::Glow,
        vsync: false,
        ..Default::default()
    };
    eframe::run_native(
        "marsim",
        options,
        Box::new(move |cc| {
            cc.egui_ctx.set_visuals(egui::Visuals::light());
            Ok(Box::new(Reporting {
                app,
                report: shared,
            }))
        }),
    )
    .map_err(|e| window_error(&e.to_string()))?;
    let report = report.lock().map(|r| r.clone()).unwrap_or_default();
    if let Some(e) = &report.failure {
        return Err(GuiError::Screenshot(e.clone()));
    }
    if wants_shot && !report.saved {
        return Err(GuiError::NoScreenshot);
    }
    Ok(report)
}

/// Whether a window can be opened here: on Linux and the BSDs, an X11 or
/// Wayland display must be named; elsewhere the system always has one.
fn has_display() -> bool {
    if cfg!(any(
        target_os = "linux",
        target_os = "freebsd",
        target_os = "openbsd"
    )) {
        ["DISPLAY", "WAYLAND_DISPLAY"]
            .iter()
            .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()))
    } else {
        true
    }
}

/// eframe's error in one line, without the source paths winit puts in it.
fn window_error(message: &str) -> GuiError {
    if message.contains("DISPLAY") || message.contains("failed to open display") {
        return GuiError::NoDisplay;
    }
    let first = message.lines().next().unwrap_or_default();
    let clean = first
        .split_whitespace()
        .filter(|w| !(w.contains(".rs:") || w.contains("/.cargo/")))
        .collect::<Vec<_>>()
        .join(" ");
    GuiError::Window(clean)
}

/// The app, copying its measurements out after every frame.
struct Reporting {
    app: MarsimApp,
    report: Arc<Mutex<Report>>,
}

impl eframe::App for Reporting {
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        self.app.clear_color(visuals)
    }

    fn update(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        self.app.ui(ctx);
        if let Ok(mut r) = self.report.lock() {
            r.frames = self.app.frames;
            r.mean_fps = self.app.mean_fps();
            r.steps = self.app.session.step_count();
            r.agents = self.app.session.world().agents().len();
            r.shot = self.app.shot;
            r.saved = self.app.done;
            r.failure = self.app.failure.clone();
        }
    }
}
