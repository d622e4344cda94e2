//! Save state, Load state and Fork here (the window's checkpoints): files
//! that `marsim run --resume` takes too, written into the export folder;
//! and Run info, the state's digest, to compare with `marsim run`'s.

use std::path::{Path, PathBuf};

use eframe::egui;

use crate::app::MarsimApp;
use crate::export;
use crate::files::{Opened, Wanted};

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
            .on_hover_text(
                "the checkpoint named under Export → state file (in a browser, a file you pick)",
            )
            .clicked()
            && let Some(file) = self.inbox.ask(ui.ctx(), Wanted::State, &self.state_file)
        {
            self.load_state(file);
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

    /// Goes on from an opened checkpoint (or says why it cannot).
    pub(crate) fn load_state(&mut self, file: Result<Opened, String>) {
        let loaded = file.and_then(|(name, b)| {
            self.session
                .resume(&b, PathBuf::from(&name))
                .map(|()| name.clone())
                .map_err(|e| format!("cannot load {name}: {e}"))
        });
        self.status = match loaded {
            Ok(name) => {
                self.after_restart();
                format!("loaded {name} at step {}", self.session.step_count())
            }
            Err(e) => e,
        };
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

    /// Run info: the seed, the step and the state's digest (as
    /// `summary.json` has it after the same steps), computed when the step
    /// changes while it is shown. Open by default up to 1000 agents.
    pub(crate) fn run_info(&mut self, ui: &mut egui::Ui) {
        let w = self.session.world();
        let open = w.agents().len() <= 1000;
        egui::CollapsingHeader::new("Run info")
            .default_open(open)
            .show(ui, |ui| {
                let step = w.step_count();
                if self.digest.as_ref().is_none_or(|(s, _)| *s != step) {
                    self.digest = Some((step, w.digest()));
                }
                let digest = self.digest.as_ref().map_or("", |(_, d)| d.as_str());
                ui.label(format!("seed {}   step {step}", w.config().run.seed));
                ui.label(format!("digest {digest}"))
                    .on_hover_text("marsim run --steps <step> gives this digest for the same configuration, seed and changes");
            });
    }
}
