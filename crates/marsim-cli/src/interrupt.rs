//! Ctrl-C. The first SIGINT asks a run to stop after its current step (it
//! then saves a checkpoint and its rows, and says how to go on); a second
//! one, or the first where no run listens, exits at once. Either way the
//! hidden files and directories being written are removed first, so no
//! `.NAME.tmp-PID` is left behind.
//!
//! Only the `marsim` binary installs the handler. In Python, Ctrl-C stays
//! Python's: the package polls Python's signals while a command runs and
//! calls [`request`] when one comes, so a run stops, saves and says how to
//! go on just as it does on the command line.

use std::path::PathBuf;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set by the first Ctrl-C where a run listens.
static STOP: AtomicBool = AtomicBool::new(false);
/// Whether a run is listening (it polls [`requested`] between steps).
static LISTENING: AtomicBool = AtomicBool::new(false);
/// What a first Ctrl-C says the listening command will do.
static STOPPING: Mutex<&str> = Mutex::new("stopping");
/// The hidden paths being written now, removed on an exit at once.
static TEMPS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Installs the handler (once, from `main`).
pub fn install() {
    // Without a handler Ctrl-C still stops marsim, only less tidily.
    let _ = ctrlc::set_handler(|| {
        if LISTENING.load(Ordering::SeqCst) && !STOP.swap(true, Ordering::SeqCst) {
            let what = *STOPPING.lock().unwrap_or_else(|e| e.into_inner());
            eprintln!("\nmarsim: {what} (Ctrl-C again to quit at once)");
            return;
        }
        // The list stays locked until the exit: no hidden file can be
        // made after its removal ([`create_hidden`] waits on the lock).
        let temps = TEMPS.lock().unwrap_or_else(|e| e.into_inner());
        remove_all(&temps);
        std::process::exit(130);
    });
}

/// From now on the first Ctrl-C asks for a stop instead of exiting, and
/// says `stopping`: what the command will do.
pub fn listen(stopping: &'static str) {
    *STOPPING.lock().unwrap_or_else(|e| e.into_inner()) = stopping;
    LISTENING.store(true, Ordering::SeqCst);
}

/// Asks the running command to stop, as a first Ctrl-C does (for a host
/// that receives the signal itself, such as Python).
pub fn request() {
    STOP.store(true, Ordering::SeqCst);
}

/// Forgets an earlier request, before a new command starts (a host runs
/// many commands in one process).
pub fn reset() {
    STOP.store(false, Ordering::SeqCst);
}

/// Whether Ctrl-C has asked the run to stop.
pub fn requested() -> bool {
    STOP.load(Ordering::SeqCst)
}

/// Makes hidden `path` with `make` and notes it for removal on an exit at
/// once, both under the list's lock: an exit then comes before the path
/// exists or after it is noted, never between.
pub fn create_hidden<T>(
    path: &std::path::Path,
    make: impl FnOnce() -> std::io::Result<T>,
) -> std::io::Result<T> {
    let mut temps = TEMPS.lock().unwrap_or_else(|e| e.into_inner());
    let made = make()?;
    temps.push(path.to_path_buf());
    Ok(made)
}

/// `path` is finished or gone.
pub fn untrack(path: &std::path::Path) {
    if let Ok(mut t) = TEMPS.lock() {
        t.retain(|p| p != path);
    }
}

fn remove_all(temps: &[PathBuf]) {
    for p in temps {
        // A file or a directory; the writer may still add to it, so try
        // again if a directory was not yet empty.
        for _ in 0..10 {
            let gone = if p.is_dir() {
                std::fs::remove_dir_all(p).is_ok()
            } else {
                std::fs::remove_file(p).is_ok()
            };
            if gone || !p.exists() {
                break;
            }
        }
    }
}

/// The program as it was invoked (`marsim`, `./target/release/marsim`), for
/// the command a stopped run prints: the user can paste it back.
pub fn program() -> String {
    std::env::args_os()
        .next()
        .map(|a| a.to_string_lossy().into_owned())
        .filter(|a| !a.is_empty())
        .unwrap_or_else(|| "marsim".into())
}
