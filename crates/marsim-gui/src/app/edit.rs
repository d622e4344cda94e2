//! Edit mode in the window: the toolbar's "Edit field" toggle, and the
//! editor ([`crate::edit_view::EditView`]) shown in the field's place.

use eframe::egui;

use super::MarsimApp;
use crate::edit_view::{Action, EditView};
use crate::files::Wanted;

impl MarsimApp {
    /// The top bar's "Edit field": enters Edit mode on the configuration
    /// the next run uses (pausing this one), or leaves it.
    pub(crate) fn edit_toggle(&mut self, ui: &mut egui::Ui) {
        let toggled = ui
            .selectable_label(self.edit.is_some(), "Edit field")
            .on_hover_text("draw obstacles, place food, move the start region")
            .clicked();
        if toggled {
            self.edit = match self.edit {
                Some(_) => None,
                None => {
                    self.session.pause();
                    Some(EditView::new(&self.session.pending))
                }
            };
        }
    }

    /// The editor in the field's place, in Edit mode; returns whether it
    /// was shown.
    pub(crate) fn edit_panel(&mut self, ui: &mut egui::Ui) -> bool {
        let Some(ev) = &mut self.edit else {
            return false;
        };
        match ev.show(ui) {
            Some(Action::Run(cfg)) => {
                self.edit = None;
                match self.session.load(*cfg, "") {
                    Ok(()) => self.after_restart(),
                    Err(e) => self.status = e.to_string(),
                }
            }
            Some(Action::Leave) => self.edit = None,
            Some(Action::Open) => {
                if let Some(r) = self.inbox.ask(ui.ctx(), Wanted::Scenario, &ev.file) {
                    ev.opened(r);
                }
            }
            None => {}
        }
        true
    }
}
