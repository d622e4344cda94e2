//! Helpers shared by the window's headless tests.

// Each test file uses some of them.
#![allow(dead_code)]

use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use marsim_core::World;
use marsim_core::config::preset;
use marsim_core::record::live::Changes;
use marsim_gui::{Autopilot, MarsimApp};

/// The window on preset 2, after its first frames.
pub fn harness() -> Harness<'static, MarsimApp> {
    harness_on(preset("2").unwrap())
}

/// The window on configuration `cfg` (shown as preset 2), after its first
/// frames.
pub fn harness_on(cfg: marsim_core::Config) -> Harness<'static, MarsimApp> {
    let app = MarsimApp::new(cfg, "2", Autopilot::default()).unwrap();
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(1400.0, 900.0))
        .build_state(|ctx, app: &mut MarsimApp| app.ui(ctx), app);
    h.run_steps(2);
    h
}

/// Clicks the widget labelled `label`, then draws a frame.
pub fn click(h: &mut Harness<'static, MarsimApp>, label: &str) {
    h.get_by_label(label).click();
    h.run_steps(1);
}

/// A primary click at screen point `pos`.
pub fn click_at(h: &mut Harness<'static, MarsimApp>, pos: egui::Pos2) {
    h.input_mut().events.push(egui::Event::PointerMoved(pos));
    h.run_steps(1);
    for pressed in [true, false] {
        h.input_mut().events.push(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
        h.run_steps(1);
    }
}

/// The digest of a headless world of `cfg` after `steps` steps with
/// `changes` replayed, as `marsim run --events` does.
pub fn headless(cfg: marsim_core::Config, steps: u64, changes: &Changes) -> String {
    let mut w = World::new(cfg).unwrap();
    for _ in 0..steps {
        for c in changes.due(w.step_count()) {
            w.set_live(&c.key, &c.new).unwrap();
        }
        w.step();
    }
    w.digest()
}
