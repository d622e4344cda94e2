//! The timeline of a replayed run in the window (a recorded run's course,
//! [`crate::replay::Replay`]): a slider over its steps, a step back, and a
//! step to go to.

use eframe::egui;

use crate::session::Session;

/// The timeline's controls, above the graphs while a run is replayed: a
/// slider over the course's steps, a step back, and a step to go to.
pub(super) fn controls(ui: &mut egui::Ui, s: &mut Session, goto: &mut String, status: &mut String) {
    let Some(r) = &s.replay else {
        return;
    };
    let (start, end, source) = (r.timeline.start(), r.timeline.end(), r.source.clone());
    let mut target = None;
    ui.horizontal(|ui| {
        ui.label(format!("replay of {source}"));
        let mut t = s.step_count();
        ui.spacing_mut().slider_width = (ui.available_width() - 420.0).max(150.0);
        let slider = egui::Slider::new(&mut t, start..=end).text("timeline step");
        if ui.add(slider).changed() {
            target = Some(t);
        }
        if ui.button("◀ step back").clicked() {
            target = Some(s.step_count().saturating_sub(1));
        }
        let label = ui.label("go to");
        let edit = ui
            .add(egui::TextEdit::singleline(goto).desired_width(70.0))
            .labelled_by(label.id);
        if edit.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
            match goto.trim().parse::<u64>() {
                Ok(t) => target = Some(t),
                Err(_) => {
                    *status = format!(
                        "invalid value for `go to`: {goto:?} (allowed: a step from {start} to {end})"
                    )
                }
            }
        }
    });
    if let Some(t) = target
        && let Err(e) = s.seek(t)
    {
        *status = e.to_string();
    }
}
