//! The window's toolbar (section 4.1: "Start, End, Pause and Restart of the
//! simulation by using the buttons"): the run buttons, Edit field, the
//! states, the speed, the preset, seed and agents, and the status line.

use eframe::egui::{self, Color32, RichText};

use super::{MarsimApp, parse_seed};
use crate::session::RunState;

impl MarsimApp {
    pub(super) fn controls(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let s = &mut self.session;
            if ui.button("Start").clicked() {
                s.start();
            }
            if ui.button("Pause").clicked() {
                s.pause();
            }
            if ui.button("Step").clicked() {
                s.step_once();
            }
            if ui.button("End").clicked() {
                s.end();
            }
            if ui.button("Restart").on_hover_text("same seed").clicked() {
                self.restart(false);
            }
            if ui
                .button("New seed")
                .on_hover_text("restart with a new seed, derived from the old one")
                .clicked()
            {
                self.restart(true);
            }
            ui.separator();
            self.edit_toggle(ui);
            self.states(ui);
            ui.separator();
            // Narrow enough that the whole bar fits one row at 1280 points.
            ui.spacing_mut().slider_width = 80.0;
            ui.add_enabled(
                !self.fastest,
                egui::Slider::new(&mut self.steps_per_frame, 1..=1000)
                    .logarithmic(true)
                    .text("steps/frame"),
            );
            ui.checkbox(&mut self.fastest, "fastest")
                .on_hover_text("as many steps as the frame's budget takes");
            ui.separator();
            self.setup(ui);
        });
        ui.horizontal(|ui| {
            let s = &self.session;
            let w = s.world();
            let state = match s.state {
                RunState::Paused => "paused",
                RunState::Running => "running",
                RunState::Ended => "ended",
            };
            ui.label(format!(
                "step {} / {}   {state}   map creation rate {:.3}   agents {}   seed {}   {:.0} fps",
                s.step_count(),
                w.config().run.steps,
                w.map().rate(),
                w.agents().len(),
                w.config().run.seed,
                self.fps
            ));
            if s.restart_needed() {
                ui.label(RichText::new("edits wait for Restart").color(Color32::from_rgb(200, 120, 0)));
            }
            if !self.status.is_empty() {
                ui.label(RichText::new(&self.status).color(Color32::from_rgb(200, 40, 40)));
            }
        });
    }

    /// What the preset box shows: the preset, "config file", or in a
    /// replay "as recorded".
    pub fn preset_text(&self) -> &str {
        if self.session.replay.is_some() {
            "as recorded"
        } else if self.session.preset.is_empty() {
            "config file"
        } else {
            &self.session.preset
        }
    }

    fn setup(&mut self, ui: &mut egui::Ui) {
        let mut chosen = None;
        let mut world = None;
        egui::ComboBox::from_label("preset")
            .width(90.0)
            .selected_text(self.preset_text())
            .show_ui(ui, |ui| {
                for p in marsim_core::config::PRESETS {
                    if ui
                        .selectable_label(
                            self.session.preset == p.name,
                            format!("{} ({})", p.name, p.alias),
                        )
                        .clicked()
                    {
                        chosen = Some(p.name);
                    }
                }
                // The world the presets go on, in the same box so that the
                // toolbar keeps one row.
                ui.separator();
                ui.label("on the world");
                for w in marsim_core::config::WORLDS {
                    let on = self.session.world_name == w.name;
                    if ui
                        .selectable_label(on, w.name)
                        .on_hover_text(w.summary)
                        .clicked()
                    {
                        world = Some(w.name);
                    }
                }
            });
        if let Some(w) = world {
            // A new world reloads the preset on it (preset 2 after a file).
            self.session.world_name = w.to_string();
            if chosen.is_none() {
                let p = marsim_core::config::find_preset(&self.session.preset);
                chosen = Some(p.map_or("2", |p| p.name));
            }
        }
        ui.label("seed");
        ui.add(egui::TextEdit::singleline(&mut self.seed_text).desired_width(70.0));
        let load = ui.button("Load").clicked();
        if chosen.is_none() && !load {
            return;
        }
        let seed = match parse_seed(&self.seed_text) {
            Ok(seed) => seed,
            Err(e) => {
                self.status = e;
                return;
            }
        };
        let result = match chosen {
            Some(name) => self.session.load_preset(name, seed),
            None => {
                // Load keeps every edit (and --set override); only the seed changes.
                let mut cfg = self.session.pending.clone();
                cfg.run.seed = seed;
                let preset = self.session.preset.clone();
                self.session.load(cfg, &preset)
            }
        };
        match result {
            Ok(()) => self.after_restart(),
            Err(e) => self.status = e.to_string(),
        }
    }
}
