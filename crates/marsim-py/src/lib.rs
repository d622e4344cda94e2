//! `marsim._core`: the Rust half of the `marsim` Python package, thin over
//! `marsim-core` (the model) and `marsim-cli` (configurations, runs and
//! sweeps, so that a run from Python writes the bytes `marsim run` writes).
//! The Python half (`python/marsim/__init__.py`) holds the documented API.
//!
//! Errors: anything the command line would answer with exit status 2 (a
//! bad key, value, flag or file) raises `marsim.ConfigError`, a subclass of
//! `ValueError`, with the command line's message; anything else raises
//! `RuntimeError`. Nothing panics across the boundary: the model reports
//! bad input as errors, and PyO3 turns any panic into a Python exception.

use std::path::PathBuf;
use std::sync::mpsc::RecvTimeoutError;
use std::time::{Duration, Instant};

mod env;

use marsim_cli::commands::sweep::Sweep;
use marsim_cli::error::Interrupted;
use marsim_cli::interrupt;
use marsim_cli::load::apply_sets;
use marsim_core::config::{PRESETS, WORLDS, preset_on, world};
use marsim_core::index::awake;
use marsim_core::record::checkpoint::{CheckpointError, decode};
use marsim_core::record::outcome::Outcome;
use marsim_core::{Config, STEP_COLUMNS, StepStats, World as CoreWorld};
use numpy::IntoPyArray;
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::GILOnceCell;
use pyo3::types::{PyBytes, PyDict, PyString};

create_exception!(
    marsim,
    ConfigError,
    PyValueError,
    "A bad key, value, flag or file: the message names the key, the value and what is allowed."
);

/// An error of the command line's kinds as the Python exception for it.
fn to_py(e: anyhow::Error) -> PyErr {
    let msg = format!("{e:#}");
    if marsim_cli::error::exit_code(&e) == 2 {
        ConfigError::new_err(msg)
    } else {
        PyRuntimeError::new_err(msg)
    }
}

fn config_err(e: marsim_core::ConfigError) -> PyErr {
    ConfigError::new_err(e.to_string())
}

/// The named worlds' names, in order (`default` first).
#[pyfunction]
fn worlds() -> Vec<String> {
    WORLDS.iter().map(|w| w.name.to_string()).collect()
}

/// The presets' names, in order.
#[pyfunction]
fn presets() -> Vec<String> {
    PRESETS.iter().map(|p| p.name.to_string()).collect()
}

/// The validated configuration as TOML: `toml` (a whole configuration) or
/// else `preset` on the world `world` (default: `default`), then `sets`
/// (key, value) in order as `--set` applies them, then `seed`.
#[pyfunction]
#[pyo3(signature = (preset_name=None, toml_text=None, sets=Vec::new(), seed=None, world_name=None))]
fn resolve(
    preset_name: Option<String>,
    toml_text: Option<String>,
    sets: Vec<(String, String)>,
    seed: Option<u64>,
    world_name: Option<String>,
) -> PyResult<String> {
    let mut cfg = match toml_text {
        Some(t) => Config::from_toml(&t).map_err(config_err)?,
        None => {
            let base = world(world_name.as_deref().unwrap_or("default")).map_err(config_err)?;
            preset_on(preset_name.as_deref().unwrap_or("2"), base).map_err(config_err)?
        }
    };
    let kv: Vec<String> = sets.iter().map(|(k, v)| format!("{k}={v}")).collect();
    apply_sets(&mut cfg, &kv).map_err(to_py)?;
    if let Some(s) = seed {
        cfg.run.seed = s;
    }
    cfg.validate().map_err(config_err)?;
    cfg.to_toml().map_err(config_err)
}

/// The configuration `toml_text` as JSON text (for a nested dict).
#[pyfunction]
fn config_json(toml_text: &str) -> PyResult<String> {
    let cfg = Config::from_toml(toml_text).map_err(config_err)?;
    serde_json::to_string(&cfg).map_err(|e| PyRuntimeError::new_err(e.to_string()))
}

/// How often a waiting call looks at Python's signals: Ctrl-C (or a
/// notebook's interrupt) is seen within this.
const SIGNAL_POLL: Duration = Duration::from_millis(20);

/// Runs `marsim` with `argv` (without the program's name) in this process,
/// on a thread of its own, while this one waits without the GIL and looks
/// at Python's signals every [`SIGNAL_POLL`]. A Ctrl-C asks the command to
/// stop as the command line's first Ctrl-C does (a run stops after its
/// step and, with `--out`, saves a checkpoint and its rows), and raises
/// `KeyboardInterrupt` with what the command said.
#[pyfunction]
fn cli(py: Python<'_>, argv: Vec<String>) -> PyResult<()> {
    let full: Vec<String> = std::iter::once("marsim".to_string()).chain(argv).collect();
    interrupt::reset();
    let (done, mut result) = std::sync::mpsc::channel();
    std::thread::scope(|s| {
        let worker = s.spawn(move || {
            let _ = done.send(marsim_cli::invoke(full));
        });
        let mut signal = None;
        let outcome = loop {
            // The receiver goes into the GIL-free wait and back (it is not
            // Sync, so it cannot be lent).
            let got;
            (result, got) = py.allow_threads(move || {
                let got = result.recv_timeout(SIGNAL_POLL);
                (result, got)
            });
            match got {
                Ok(r) => break Some(r),
                Err(RecvTimeoutError::Disconnected) => break None,
                Err(RecvTimeoutError::Timeout) => {}
            }
            if signal.is_none()
                && let Err(e) = py.check_signals()
            {
                interrupt::request();
                signal = Some(e);
            }
        };
        let _ = worker.join();
        match (outcome, signal) {
            (None, _) => Err(PyRuntimeError::new_err(
                "marsim stopped without a result (a panic)",
            )),
            (Some(Err(e)), _) if e.chain().any(|c| c.is::<Interrupted>()) => {
                Err(PyKeyboardInterrupt::new_err(format!("{e:#}")))
            }
            // A command that finished before it saw the request: the
            // signal's own exception, as Python would have raised it.
            (Some(_), Some(sig)) => Err(sig),
            (Some(r), None) => r.map_err(to_py),
        }
    })
}

/// Opens (or, with `resume`, reopens) the sweep directory `out` for the
/// experiment file; returns the ids of the runs still to do.
#[pyfunction]
fn sweep_open(
    py: Python<'_>,
    experiment: PathBuf,
    out: PathBuf,
    resume: bool,
) -> PyResult<Vec<usize>> {
    py.allow_threads(|| {
        let s = Sweep::open(&experiment, &out, resume)?;
        Ok(s.todo().iter().map(|r| r.id).collect())
    })
    .map_err(to_py)
}

/// Runs the runs `ids` of the sweep in `out` into their part files.
#[pyfunction]
fn sweep_run(py: Python<'_>, experiment: PathBuf, out: PathBuf, ids: Vec<usize>) -> PyResult<()> {
    py.allow_threads(|| {
        let s = Sweep::join(&experiment, &out)?;
        for id in ids {
            let r = s.runs.get(id).ok_or_else(|| {
                marsim_cli::error::input(format!(
                    "invalid value for `run`: {id} (allowed: 0 to {})",
                    s.runs.len().saturating_sub(1)
                ))
            })?;
            s.run(r)?;
        }
        Ok(())
    })
    .map_err(to_py)
}

/// Writes the sweep's `timeseries.csv` and `summary.csv` from its parts.
#[pyfunction]
fn sweep_finish(py: Python<'_>, experiment: PathBuf, out: PathBuf) -> PyResult<()> {
    py.allow_threads(|| Sweep::join(&experiment, &out)?.finish())
        .map_err(to_py)
}

/// One world of the model (see `marsim.World`).
#[pyclass(module = "marsim._core")]
struct World {
    world: CoreWorld,
    last: Option<StepStats>,
    /// The run's totals and milestones, which a checkpoint carries.
    outcome: Outcome,
}

/// A dict of [`STEP_COLUMNS`] and its keys, made once: each `World.step`
/// call copies the dict and sets its values. A dict built afresh, its keys
/// made and its table grown as they went in, cost 9 k instructions a call
/// more, a sixth of a 20-agent step (issue 33).
static STEP_DICT: GILOnceCell<(Py<PyDict>, Vec<Py<PyString>>)> = GILOnceCell::new();

fn stats_dict<'py>(py: Python<'py>, s: &StepStats) -> PyResult<Bound<'py, PyDict>> {
    let (template, keys) = STEP_DICT.get_or_try_init(py, || -> PyResult<_> {
        let keys: Vec<_> = STEP_COLUMNS
            .iter()
            .map(|k| PyString::intern(py, k))
            .collect();
        let d = PyDict::new(py);
        for k in &keys {
            d.set_item(k, 0.0)?;
        }
        Ok((d.unbind(), keys.into_iter().map(Bound::unbind).collect()))
    })?;
    let d = template.bind(py).copy()?;
    for (k, v) in keys.iter().zip(s.row()) {
        d.set_item(k.bind(py), v)?;
    }
    Ok(d)
}

#[pymethods]
impl World {
    /// A world of the validated configuration `toml_text`.
    #[new]
    fn new(toml_text: &str) -> PyResult<Self> {
        let cfg = Config::from_toml(toml_text).map_err(config_err)?;
        let mut world = CoreWorld::new(cfg).map_err(config_err)?;
        // Python reads no perceptions (an observation keeps them again).
        world.keep_perceptions(false);
        Ok(Self {
            world,
            last: None,
            outcome: Outcome::default(),
        })
    }

    /// The world of a checkpoint file's bytes (as `marsim run --resume`
    /// reads them).
    #[staticmethod]
    fn resume(bytes: &[u8]) -> PyResult<Self> {
        let bad = |e: CheckpointError| ConfigError::new_err(format!("invalid checkpoint: {e}"));
        let (cfg, body) = decode(bytes).map_err(bad)?;
        let mut world = CoreWorld::resume(cfg, body.state).map_err(bad)?;
        world.keep_perceptions(false);
        Ok(Self {
            world,
            last: Some(body.outcome.final_metrics).filter(|_| body.step > 0),
            outcome: body.outcome,
        })
    }

    /// The checkpoint file of the world now, as bytes.
    fn checkpoint<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = self
            .world
            .checkpoint(&self.outcome)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Runs `n` steps without the GIL; the last step's statistics, or
    /// `None` when `n` is 0 and no step ran yet. A big swarm's steps run as
    /// `marsim run` runs them, on a worker of the pool with the others kept
    /// awake (`awake::for_swarm_of`); a small one's where they are called
    /// (entering the pool would cost more than it saved). The steps go in
    /// slices of about [`SIGNAL_POLL`], Python's signals looked at between
    /// them: Ctrl-C raises `KeyboardInterrupt` at once, the world left
    /// after its last whole step.
    #[pyo3(signature = (n=1))]
    fn step<'py>(&mut self, py: Python<'py>, n: u64) -> PyResult<Option<Bound<'py, PyDict>>> {
        let agents = self.world.agents().len();
        let mut left = n;
        while left > 0 {
            let (w, o) = (&mut self.world, &mut self.outcome);
            let slice = || {
                let start = Instant::now();
                let (mut done, mut last) = (0, None);
                while done < left && (done == 0 || start.elapsed() < SIGNAL_POLL) {
                    let s = w.step();
                    o.update(&s);
                    last = Some(s);
                    done += 1;
                }
                (done, last)
            };
            let (done, last) = py.allow_threads(|| awake::for_swarm_of(agents, slice));
            left -= done;
            if last.is_some() {
                self.last = last;
            }
            py.check_signals()?;
        }
        self.last.as_ref().map(|s| stats_dict(py, s)).transpose()
    }

    /// Steps run so far.
    #[getter]
    fn step_count(&self) -> u64 {
        self.world.step_count()
    }

    /// SHA-256 of the state, as `summary.json`'s `digest`.
    fn digest(&self) -> String {
        self.world.digest()
    }

    /// The agents' state as numpy arrays (each one copy of the model's).
    fn agents<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let a = self.world.agents();
        let d = PyDict::new(py);
        let col = |f: fn(&marsim_core::model::geometry::Vec2) -> f64| {
            a.pos.iter().map(f).collect::<Vec<_>>()
        };
        d.set_item("x", col(|p| p.x).into_pyarray(py))?;
        d.set_item("y", col(|p| p.y).into_pyarray(py))?;
        for (k, v) in [
            ("heading", &a.heading),
            ("energy", &a.energy),
            ("g_fp", &a.g_fp),
            ("g_col", &a.g_col),
            ("fitness", &a.fitness),
        ] {
            d.set_item(k, v.clone().into_pyarray(py))?;
        }
        Ok(d)
    }

    /// The field now as an RGB picture `width` pixels wide: a uint8 array
    /// of shape (height, width, 3) (`marsim_cli::render`).
    fn render<'py>(
        &self,
        py: Python<'py>,
        width: u32,
    ) -> PyResult<Bound<'py, numpy::PyArray3<u8>>> {
        let p = marsim_cli::render::render(&self.world, width).map_err(to_py)?;
        let shape = [p.height as usize, p.width as usize, 3];
        numpy::ndarray::Array3::from_shape_vec(shape, p.rgb)
            .map(|a| a.into_pyarray(py))
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// The same picture as PNG bytes.
    fn png<'py>(&self, py: Python<'py>, width: u32) -> PyResult<Bound<'py, PyBytes>> {
        let p = marsim_cli::render::render(&self.world, width).map_err(to_py)?;
        let bytes =
            marsim_cli::render::png(&p).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// The map's search points: x, y and whether each is searched.
    fn map_points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = self.world.map();
        let d = PyDict::new(py);
        let pts = m.points();
        d.set_item(
            "x",
            pts.iter().map(|p| p.x).collect::<Vec<_>>().into_pyarray(py),
        )?;
        d.set_item(
            "y",
            pts.iter().map(|p| p.y).collect::<Vec<_>>().into_pyarray(py),
        )?;
        d.set_item("searched", m.searched().to_vec().into_pyarray(py))?;
        Ok(d)
    }

    /// The food points: id, x, y and the energy left in each.
    fn food<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let f = self.world.food().points();
        let d = PyDict::new(py);
        d.set_item(
            "id",
            f.iter().map(|p| p.id).collect::<Vec<_>>().into_pyarray(py),
        )?;
        d.set_item(
            "x",
            f.iter()
                .map(|p| p.pos.x)
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        d.set_item(
            "y",
            f.iter()
                .map(|p| p.pos.y)
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        d.set_item(
            "energy",
            f.iter()
                .map(|p| p.energy)
                .collect::<Vec<_>>()
                .into_pyarray(py),
        )?;
        Ok(d)
    }

    /// Changes a live key to `value` (TOML text) between steps, as the
    /// window's sliders do; returns the old value (TOML text).
    fn set_live(&mut self, key: &str, value: &str) -> PyResult<String> {
        self.world.set_live(key, value).map_err(config_err)
    }

    /// The world's configuration as TOML.
    fn config_toml(&self) -> PyResult<String> {
        self.world.config().to_toml().map_err(config_err)
    }
}

/// The Rust half of the `marsim` package.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ConfigError", m.py().get_type::<ConfigError>())?;
    m.add("STEP_COLUMNS", STEP_COLUMNS.to_vec())?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<World>()?;
    m.add_class::<env::VecWorld>()?;
    m.add("OBSERVATION", marsim_core::OBSERVATION)?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    m.add_function(wrap_pyfunction!(worlds, m)?)?;
    m.add_function(wrap_pyfunction!(resolve, m)?)?;
    m.add_function(wrap_pyfunction!(config_json, m)?)?;
    m.add_function(wrap_pyfunction!(cli, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_open, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_finish, m)?)?;
    Ok(())
}
