//! Save state, Load state and Fork here (the window's checkpoints): files
//! that `marsim run --resume` takes too, written into the export folder.

use std::path::{Path, PathBuf};

use eframe::egui;

use crate::app::MarsimApp;
use crate::export;

impl MarsimApp {
    /// Save state, Load state and Fork here: checkpoints that `marsim run
    /// --resume` also takes, in the export folder.
    pub(crate) fn states(&mut self, ui: &mut egui::Ui) {
        let dir = PathBuf::from(&self.export_dir);
        let step = self.session.step_count();
        if ui
            .button("Save state")
            .on_hover_text("a checkpoint of this step, in the export folder")
            .clicked()
        {
            let path = dir.join(format!("state-{step:06}.ckpt"));
            self.status = match self.session.checkpoint() {
                Ok(bytes) => self.write_state(&path, &bytes),
                Err(e) => e.to_string(),
            };
        }
        if ui
            .button("Load state")
            .on_hover_text("the checkpoint named under Export → state file")
            .clicked()
        {
            let path = PathBuf::from(&self.state_file);
            let loaded = std::fs::read(&path)
                .map_err(|e| e.to_string())
                .and_then(|b| {
                    self.session
                        .resume(&b, path.clone())
                        .map_err(|e| e.to_string())
                });
            match loaded {
                Ok(()) => {
                    self.after_restart();
                    self.status = format!(
                        "loaded {} at step {}",
                        path.display(),
                        self.session.step_count()
                    );
                }
                Err(e) => self.status = format!("cannot load {}: {e}", path.display()),
            }
        }
        if ui
            .button("Fork here")
            .on_hover_text("keep this step as a checkpoint, then make the edits that wait")
            .clicked()
        {
            let path = dir.join(format!("fork-{step:06}.ckpt"));
            self.status = match self.session.fork() {
                Ok(bytes) => self.write_state(&path, &bytes),
                Err(e) => e,
            };
        }
    }

    /// Writes a checkpoint and names it as the state file.
    fn write_state(&mut self, path: &Path, bytes: &[u8]) -> String {
        match export::write_atomic(path, bytes) {
            Ok(()) => {
                self.state_file = path.display().to_string();
                format!("wrote {}", path.display())
            }
            Err(e) => e.to_string(),
        }
    }
}
