//! Files the window reads and writes, on both targets. On the desktop a
//! file is a path: written beside its target and renamed into place (so
//! none is ever half-written), read when asked. In the browser there are
//! no paths: a saved file is a download under the path's file name, and an
//! opened one comes from the browser's file picker, a frame or more later,
//! through the [`Inbox`].

use std::path::Path;
use std::sync::{Arc, Mutex};

use eframe::egui;

/// What a file is opened as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wanted {
    /// A scenario TOML, for the field editor.
    Scenario,
    /// A checkpoint, for Load state.
    State,
}

/// An opened file: its name and bytes.
pub type Opened = (String, Vec<u8>);

/// Files asked for and not yet handled (the browser's picker answers
/// later, from outside the frame).
#[derive(Clone, Debug, Default)]
pub struct Inbox(Arc<Mutex<Vec<(Wanted, Opened)>>>);

impl Inbox {
    /// Asks for a file as `want`. On the desktop it is the one at `path`,
    /// read now; in the browser the picker opens and `None` says that the
    /// file, once picked, comes through [`Inbox::take`].
    pub fn ask(
        &self,
        ctx: &egui::Context,
        want: Wanted,
        path: &str,
    ) -> Option<Result<Opened, String>> {
        #[cfg(target_arch = "wasm32")]
        {
            let _ = path;
            web::pick(self.clone(), ctx.clone(), want);
            None
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            let _ = (ctx, want);
            let read = std::fs::read(path).map_err(|e| format!("{path}: {e}"));
            Some(read.map(|bytes| (path.to_string(), bytes)))
        }
    }

    /// The files picked since the last call, in order.
    pub fn take(&self) -> Vec<(Wanted, Opened)> {
        self.0
            .lock()
            .map(|mut v| std::mem::take(&mut *v))
            .unwrap_or_default()
    }

    /// Puts a picked file in (the browser's picker, or a test).
    pub fn put(&self, want: Wanted, opened: Opened) {
        if let Ok(mut v) = self.0.lock() {
            v.push((want, opened));
        }
    }
}

/// Saves `bytes` as `path`: on the desktop, written atomically (its
/// directory made); in the browser, downloaded as the path's file name.
pub fn save(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    #[cfg(target_arch = "wasm32")]
    {
        let name = path
            .file_name()
            .map_or("marsim-file".into(), |n| n.to_string_lossy());
        web::download(&name, bytes).map_err(std::io::Error::other)
    }
    #[cfg(not(target_arch = "wasm32"))]
    {
        write_atomic(path, bytes)
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::fs;
    use std::io::Write;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        fs::create_dir_all(dir)?;
    }
    let name = path
        .file_name()
        .map_or("out".into(), |n| n.to_string_lossy());
    let tmp = path.with_file_name(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// The browser's side: a Blob downloaded through an anchor, and an
/// `<input type=file>` whose file is read as an ArrayBuffer.
#[cfg(target_arch = "wasm32")]
mod web {
    use eframe::egui;
    use wasm_bindgen::JsCast;
    use wasm_bindgen::prelude::*;

    use super::{Inbox, Wanted};

    fn document() -> Result<web_sys::Document, String> {
        web_sys::window()
            .and_then(|w| w.document())
            .ok_or_else(|| "no document".to_string())
    }

    fn js(e: JsValue) -> String {
        e.as_string().unwrap_or_else(|| format!("{e:?}"))
    }

    /// Downloads `bytes` as a file called `name`.
    pub fn download(name: &str, bytes: &[u8]) -> Result<(), String> {
        let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
        let opts = web_sys::BlobPropertyBag::new();
        opts.set_type("application/octet-stream");
        let blob =
            web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &opts).map_err(js)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(js)?;
        let a: web_sys::HtmlAnchorElement = document()?
            .create_element("a")
            .map_err(js)?
            .dyn_into()
            .map_err(|_| "no anchor".to_string())?;
        a.set_href(&url);
        a.set_download(name);
        a.click();
        // Freed a minute later, not at once: some browsers read the Blob
        // after the click has returned.
        let free = Closure::once_into_js(move || {
            let _ = web_sys::Url::revoke_object_url(&url);
        });
        web_sys::window()
            .ok_or_else(|| "no window".to_string())?
            .set_timeout_with_callback_and_timeout_and_arguments_0(free.unchecked_ref(), 60_000)
            .map(|_| ())
            .map_err(js)
    }

    /// Opens the file picker; the picked file goes into `inbox`, and the
    /// page repaints.
    pub fn pick(inbox: Inbox, ctx: egui::Context, want: Wanted) {
        let Ok(input) = document()
            .and_then(|d| d.create_element("input").map_err(js))
            .and_then(|e| {
                e.dyn_into::<web_sys::HtmlInputElement>()
                    .map_err(|_| "no input".into())
            })
        else {
            return;
        };
        input.set_type("file");
        input.set_accept(match want {
            Wanted::Scenario => ".toml",
            Wanted::State => ".ckpt",
        });
        let picked = input.clone();
        let on_change = Closure::once_into_js(move || {
            let Some(file) = picked.files().and_then(|f| f.get(0)) else {
                return;
            };
            wasm_bindgen_futures::spawn_local(async move {
                if let Ok(buf) = wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await {
                    inbox.put(want, (file.name(), js_sys::Uint8Array::new(&buf).to_vec()));
                    ctx.request_repaint();
                }
            });
        });
        input.set_onchange(Some(on_change.unchecked_ref()));
        input.click();
    }
}
