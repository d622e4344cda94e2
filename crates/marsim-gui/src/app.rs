//! The window (section 4.1, Figures 5–7): the field in the centre, the bar
//! graph and the slider knobs on the right, the time-scale graph below, and
//! the Start, Pause, Step, End and Restart buttons on top. [`MarsimApp::ui`]
//! draws one frame from an `egui::Context`, so tests drive it headless.

use std::path::PathBuf;

use web_time::Instant;

use eframe::egui::{self, Color32};
use marsim_core::Config;

use crate::edit_view::EditView;
use crate::export;
use crate::field::FieldView;
use crate::files::{Inbox, Wanted};
use crate::graphs;
use crate::inspect;
use crate::params;
use crate::session::{FRAME_BUDGET, RunState, Session, Speed};

mod edit;
mod timeline;
mod toolbar;

/// Unattended runs: take a screenshot after some frames, then close.
#[derive(Clone, Debug, Default)]
pub struct Autopilot {
    /// Save the window here after `frames` frames, then exit.
    pub screenshot: Option<PathBuf>,
    /// Frames to run (the simulation runs meanwhile).
    pub frames: u32,
    /// Keep the session paused meanwhile (a replay's picture of one step).
    pub hold: bool,
    /// Open in the field editor (`marsim gui --edit`), paused.
    pub edit: bool,
    /// The window's inner size in points (default 1400 × 900).
    pub size: Option<[f32; 2]>,
}

/// The whole window's state.
pub struct MarsimApp {
    pub session: Session,
    pub view: FieldView,
    pub selected: Option<usize>,
    pub status: String,
    pub export_dir: String,
    /// The checkpoint Load state reads (Save state and Fork here set it).
    pub state_file: String,
    /// The step typed into the timeline's "go to".
    pub goto: String,
    /// The scenario editor, while in Edit mode.
    pub edit: Option<EditView>,
    /// The digest shown under Run info, and the step it is of.
    pub(crate) digest: Option<(u64, String)>,
    seed_text: String,
    steps_per_frame: u32,
    fastest: bool,
    pub(crate) autopilot: Autopilot,
    /// Frames drawn, and when the first was.
    pub frames: u32,
    started: Option<Instant>,
    fps: f32,
    last_frame: Option<Instant>,
    shot_path: Option<PathBuf>,
    /// The frame and step at which the autopilot asked for its screenshot:
    /// what the image shows.
    pub shot: Option<(u32, u64)>,
    /// Set when the autopilot has saved its screenshot.
    pub done: bool,
    /// The steps the timeline's x axis showed in the last frame.
    pub timeline_x: [f64; 2],
    /// Why the autopilot's screenshot could not be saved.
    pub failure: Option<String>,
    /// Files asked for (the browser's picker answers in a later frame).
    pub inbox: Inbox,
}

impl MarsimApp {
    /// A window over `cfg` (from preset `preset`, or "" for a file).
    pub fn new(
        cfg: Config,
        preset: &str,
        autopilot: Autopilot,
    ) -> Result<Self, marsim_core::ConfigError> {
        Ok(Self::with_session(Session::new(cfg, preset)?, autopilot))
    }

    /// A window over `session` (e.g. a replay, [`Session::replaying`]).
    pub fn with_session(mut session: Session, autopilot: Autopilot) -> Self {
        let seed_text = session.world().config().run.seed.to_string();
        if autopilot.screenshot.is_some() && !autopilot.hold && !autopilot.edit {
            session.start();
        }
        let edit = autopilot.edit.then(|| EditView::new(&session.pending));
        Self {
            session,
            view: FieldView::default(),
            selected: None,
            status: String::new(),
            export_dir: "marsim-export".into(),
            state_file: String::new(),
            goto: String::new(),
            edit,
            digest: None,
            seed_text,
            steps_per_frame: 1,
            fastest: false,
            autopilot,
            frames: 0,
            started: None,
            fps: 0.0,
            last_frame: None,
            shot_path: None,
            shot: None,
            done: false,
            timeline_x: [0.0, 0.0],
            failure: None,
            inbox: Inbox::default(),
        }
    }

    /// Steps as fast as the frame budget allows (the "fastest" box), or
    /// at the steps per frame set.
    pub fn set_fastest(&mut self, on: bool) {
        self.fastest = on;
    }

    /// Mean frames per second since the first frame.
    pub fn mean_fps(&self) -> f64 {
        match self.started {
            Some(t) if self.frames > 1 => f64::from(self.frames - 1) / t.elapsed().as_secs_f64(),
            _ => 0.0,
        }
    }

    /// One frame: step the model within the frame budget, then draw.
    pub fn ui(&mut self, ctx: &egui::Context) {
        let now = Instant::now();
        self.started.get_or_insert(now);
        if let Some(last) = self.last_frame {
            let dt = now.duration_since(last).as_secs_f32().max(1e-6);
            self.fps = 0.9 * self.fps + 0.1 / dt;
        }
        self.last_frame = Some(now);
        self.frames += 1;
        for (want, file) in self.inbox.take() {
            match (want, &mut self.edit) {
                (Wanted::Scenario, Some(ev)) => ev.opened(Ok(file)),
                (Wanted::Scenario, None) => {}
                (Wanted::State, _) => self.load_state(Ok(file)),
            }
        }
        self.session.speed = if self.fastest {
            Speed::Fastest
        } else {
            Speed::PerFrame(self.steps_per_frame)
        };
        self.session.advance(FRAME_BUDGET);
        self.view.follow(self.session.world());
        self.screenshots(ctx);
        // Panels without fills of their own: the clear colour is theirs
        // ([`panel_fill`]), so software GL fills each pixel once less.
        let bare = egui::Frame::side_top_panel(&ctx.style()).fill(Color32::TRANSPARENT);
        egui::TopBottomPanel::top("controls")
            .frame(bare)
            .show(ctx, |ui| self.controls(ui));
        egui::SidePanel::right("side")
            .frame(bare)
            .resizable(true)
            .default_width(380.0)
            .show(ctx, |ui| {
                ui.heading("Energy and gains");
                graphs::bars(ui, self.session.world(), 170.0);
                ui.separator();
                egui::ScrollArea::vertical().show(ui, |ui| self.side(ui));
            });
        egui::TopBottomPanel::bottom("timeline")
            .frame(bare)
            .resizable(true)
            .default_height(230.0)
            .show(ctx, |ui| {
                timeline::controls(ui, &mut self.session, &mut self.goto, &mut self.status);
                ui.label("Fitness and map creation rate");
                self.timeline_x =
                    graphs::timeline(ui, &self.session, self.selected, ui.available_height());
            });
        let central = egui::Frame::central_panel(&ctx.style()).fill(Color32::TRANSPARENT);
        egui::CentralPanel::default()
            .frame(central)
            .show(ctx, |ui| {
                if self.edit_panel(ui) {
                    return;
                }
                let s = &self.session;
                if let Some(i) = self.view.show(ui, s.world(), &s.sensed_from, self.selected) {
                    self.selected = Some(i);
                }
                let watch = self.selected.filter(|_| !self.session.traces.per_agent());
                self.session.traces.watch(watch);
            });
        if let Some(i) = self.selected {
            let mut open = true;
            inspect::window(ctx, &self.session, i, &mut open);
            if !open {
                self.selected = None;
            }
        }
        if self.session.state == RunState::Running || self.autopilot.screenshot.is_some() {
            ctx.request_repaint();
        }
    }

    fn side(&mut self, ui: &mut egui::Ui) {
        self.run_info(ui);
        ui.heading("Field");
        ui.horizontal_wrapped(|ui| {
            ui.checkbox(&mut self.view.sonar, "sonar rays");
            ui.checkbox(&mut self.view.danger, "D_c");
            ui.checkbox(&mut self.view.trails, "trails");
            ui.checkbox(&mut self.view.areas, "areas");
        });
        ui.label("wheel: zoom · drag: pan · double-click: fit · click an agent to inspect");
        ui.separator();
        ui.heading("Parameters");
        params::panel(ui, &mut self.session, &mut self.status);
        ui.separator();
        ui.heading("Export");
        if cfg!(target_arch = "wasm32") {
            ui.label("files download; Load state and Open TOML ask for a file");
        } else {
            ui.horizontal(|ui| {
                ui.label("folder");
                ui.text_edit_singleline(&mut self.export_dir);
            });
            ui.horizontal(|ui| {
                ui.label("state file");
                ui.text_edit_singleline(&mut self.state_file);
            });
        }
        ui.horizontal_wrapped(|ui| {
            let dir = PathBuf::from(&self.export_dir);
            if ui.button("config + events").clicked() {
                self.status = match export::config_and_events(&self.session, &dir) {
                    Ok(p) => match &self.session.origin {
                        None => format!("wrote {} and {}", p[0].display(), p[1].display()),
                        Some((f, _)) => format!(
                            "wrote {}; this run went on from a checkpoint: marsim run --resume {} --events {} --steps {}",
                            p[1].display(),
                            f.display(),
                            p[1].display(),
                            self.session.step_count()
                        ),
                    },
                    Err(e) => e.to_string(),
                };
            }
            if ui.button("time series CSV").clicked() {
                self.status = match export::timeseries(&self.session, &dir) {
                    Ok(p) => format!("wrote {}", p.display()),
                    Err(e) => e.to_string(),
                };
            }
            if ui.button("summary.json").clicked() {
                self.status = match export::summary(&self.session, &dir) {
                    Ok(p) => format!("wrote {}", p.display()),
                    Err(e) => e.to_string(),
                };
            }
            if ui.button("screenshot PNG").clicked() {
                self.shot_path =
                    Some(dir.join(format!("screenshot-{:06}.png", self.session.step_count())));
                ui.ctx()
                    .send_viewport_cmd(
                        egui::ViewportCommand::Screenshot(egui::UserData::default()),
                    );
            }
        });
    }

    fn restart(&mut self, new_seed: bool) {
        match self.session.restart(new_seed) {
            Ok(()) => self.after_restart(),
            Err(e) => self.status = e.to_string(),
        }
    }

    pub(crate) fn after_restart(&mut self) {
        self.digest = None;
        self.view.reset();
        self.selected = None;
        self.seed_text = self.session.world().config().run.seed.to_string();
        self.status.clear();
    }

    /// Requests the autopilot's screenshot and saves any that arrived.
    fn screenshots(&mut self, ctx: &egui::Context) {
        if let Some(path) = &self.autopilot.screenshot
            && self.frames == self.autopilot.frames.max(1)
        {
            self.shot_path = Some(path.clone());
            self.shot = Some((self.frames, self.session.step_count()));
            ctx.send_viewport_cmd(egui::ViewportCommand::Screenshot(egui::UserData::default()));
        }
        let images: Vec<_> = ctx.input(|i| {
            i.raw
                .events
                .iter()
                .filter_map(|e| match e {
                    egui::Event::Screenshot { image, .. } => Some(image.clone()),
                    _ => None,
                })
                .collect()
        });
        for image in images {
            let Some(path) = self.shot_path.take() else {
                continue;
            };
            let saved = export::png(&image, &path);
            self.status = match &saved {
                Ok(()) => format!("wrote {}", path.display()),
                Err(e) => e.to_string(),
            };
            if self.autopilot.screenshot.is_some() {
                match saved {
                    Ok(()) => self.done = true,
                    Err(e) => self.failure = Some(e.to_string()),
                }
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
    }
}

/// The window's clear colour: the panels' fill, which they leave to it.
pub fn panel_fill(visuals: &egui::Visuals) -> [f32; 4] {
    visuals.panel_fill.to_normalized_gamma_f32()
}

/// A seed typed into the seed field.
pub fn parse_seed(text: &str) -> Result<u64, String> {
    text.trim()
        .parse::<u64>()
        .ok()
        .filter(|&s| s <= i64::MAX as u64)
        .ok_or_else(|| {
            format!(
                "invalid value for `seed`: {text:?} (allowed: a whole number from 0 to {})",
                i64::MAX
            )
        })
}

impl eframe::App for MarsimApp {
    fn update(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
        self.ui(ctx);
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        panel_fill(visuals)
    }
}
