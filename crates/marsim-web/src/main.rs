//! marsim in a browser: the thin main of the web build, as eframe's
//! template has one per target. The app is the window's own
//! (`marsim_gui::MarsimApp`: field, graphs, sliders, inspector, editor,
//! Run info), on eframe's web backend; `web/build.sh` builds it into
//! `web/dist/`. The page's URL query picks the run
//! (`?preset=2&world=printed&seed=1&run_to=500`, see `marsim_gui::page_run`), and the
//! page writes the step and the state's digest into the document (the
//! title and `#marsim-status`), so that a script can compare them with
//! `marsim run`'s.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    eprintln!("marsim-web is the browser build: run `bash web/build.sh`, then serve web/dist/");
    std::process::ExitCode::from(2)
}

#[cfg(target_arch = "wasm32")]
fn main() {
    wasm_bindgen_futures::spawn_local(async {
        if let Err(e) = web::run().await {
            web::fail(&e);
        }
    });
}

#[cfg(target_arch = "wasm32")]
mod web {
    use eframe::egui;
    use marsim_gui::{Autopilot, MarsimApp, page_run};
    use wasm_bindgen::JsCast;

    /// The page's document, or the error naming what is missing.
    fn document() -> Result<web_sys::Document, String> {
        web_sys::window()
            .and_then(|w| w.document())
            .ok_or_else(|| "no window or document".into())
    }

    /// The URL query's `(key, value)` pairs, decoded (`+` is a space).
    fn query() -> Result<Vec<(String, String)>, String> {
        let search = web_sys::window()
            .ok_or("no window")?
            .location()
            .search()
            .map_err(|e| format!("{e:?}"))?;
        let decode = |s: &str| -> Result<String, String> {
            js_sys::decode_uri_component(&s.replace('+', " "))
                .map(String::from)
                .map_err(|_| format!("the query's {s:?} is not percent-encoded text"))
        };
        search
            .trim_start_matches('?')
            .split('&')
            .filter(|p| !p.is_empty())
            .map(|p| {
                let (k, v) = p.split_once('=').unwrap_or((p, ""));
                Ok((decode(k)?, decode(v)?))
            })
            .collect()
    }

    /// Shows why the page could not start, in the status element and the
    /// title (where a test reads it), and hides the loading text.
    pub fn fail(message: &str) {
        if let Ok(doc) = document() {
            doc.set_title(&format!("marsim — error: {message}"));
            if let Some(el) = doc.get_element_by_id("marsim-status") {
                let _ = el.set_attribute("data-error", message);
                el.set_text_content(Some(&format!("error: {message}")));
            }
            if let Some(el) = doc.get_element_by_id("loading") {
                el.set_text_content(Some(&format!("marsim could not start: {message}")));
            }
        }
    }

    pub async fn run() -> Result<(), String> {
        let doc = document()?;
        let canvas = doc
            .get_element_by_id("marsim-canvas")
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
            .ok_or("no <canvas id=\"marsim-canvas\"> in the page")?;
        let run = page_run(&query()?).map_err(|e| format!("in the URL query: {e}"))?;
        let mut app = MarsimApp::new(run.cfg, &run.preset, Autopilot::default())
            .map_err(|e| e.to_string())?;
        app.session.world_name = run.world;
        app.set_fastest(run.fastest);
        if run.run_to.is_some() {
            app.session.start();
        }
        let status = doc.get_element_by_id("marsim-status");
        eframe::WebRunner::new()
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(move |cc| {
                    cc.egui_ctx.set_visuals(egui::Visuals::light());
                    Ok(Box::new(Page {
                        app,
                        status,
                        shown: None,
                        first_frame_ms: None,
                        running_since: None,
                    }))
                }),
            )
            .await
            .map_err(|e| format!("eframe could not start: {e:?}"))?;
        if let Some(el) = doc.get_element_by_id("loading") {
            el.remove();
        }
        Ok(())
    }

    /// The app, writing its step and digest into the document.
    struct Page {
        app: MarsimApp,
        status: Option<web_sys::Element>,
        /// The step and run state last written.
        shown: Option<(u64, bool)>,
        /// When the first frame was drawn, ms after navigation started.
        first_frame_ms: Option<f64>,
        /// When and at which step the run was first seen running.
        running_since: Option<(f64, u64)>,
    }

    /// Milliseconds since navigation started (`performance.now()`).
    fn now_ms() -> f64 {
        web_sys::window()
            .and_then(|w| w.performance())
            .map_or(0.0, |p| p.now())
    }

    impl eframe::App for Page {
        fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
            self.app.clear_color(visuals)
        }

        fn update(&mut self, ctx: &egui::Context, _frame: &mut eframe::Frame) {
            self.app.ui(ctx);
            let t = now_ms();
            let s = &self.app.session;
            let now = (s.step_count(), s.state == marsim_gui::RunState::Running);
            if let (Some(el), None) = (&self.status, self.first_frame_ms) {
                self.first_frame_ms = Some(t);
                let _ = el.set_attribute("data-first-frame-ms", &format!("{t:.0}"));
            }
            if now.1 && self.running_since.is_none() {
                self.running_since = Some((t, now.0));
            }
            // The digest (a hash of the whole state) when the step has
            // changed and the run rests, or every 64 steps while it runs.
            if self.shown == Some(now) || (now.1 && now.0 % 64 != 0) {
                return;
            }
            self.shown = Some(now);
            let digest = s.world().digest();
            let state = if now.1 { "running" } else { "stopped" };
            if let Ok(doc) = document() {
                doc.set_title(&format!("marsim — step {} {state}", now.0));
            }
            if let Some(el) = &self.status {
                let _ = el.set_attribute("data-step", &now.0.to_string());
                let _ = el.set_attribute("data-digest", &digest);
                let _ = el.set_attribute("data-state", state);
                if let Some((t0, s0)) = self.running_since.filter(|&(t0, _)| t > t0) {
                    let rate = (now.0 - s0) as f64 / ((t - t0) / 1000.0);
                    let _ = el.set_attribute("data-steps-per-s", &format!("{rate:.1}"));
                    let _ = el.set_attribute("data-fps", &format!("{:.1}", self.app.mean_fps()));
                }
                el.set_text_content(Some(&format!("step {} {state} digest {digest}", now.0)));
            }
        }
    }
}
