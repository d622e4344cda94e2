//! `marsim._core.VecWorld`: N worlds of one size stepped in one call under
//! a policy's control (`World::step_under`), for `marsim.env`. The worlds
//! step side by side on the pool without the GIL, observations and rewards
//! go into the caller's numpy arrays in place, and the actions are checked
//! whole before any world moves. One world is `parallel_env`; N is
//! `VecEnv`: the same code, so N worlds give the bits of N envs.

use marsim_core::checkpoint::{CheckpointError, decode};
use marsim_core::outcome::Outcome;
use marsim_core::{Config, Control, OBSERVATION, OBSERVATION_NAMES, World};
use numpy::{PyReadonlyArray3, PyReadwriteArray2, PyReadwriteArray3, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use rayon::prelude::*;

use crate::{ConfigError, config_err};

/// What an action sets: four gains, or a turn.
#[derive(Clone, Copy, PartialEq)]
enum Mode {
    Gains,
    Steer,
}

impl Mode {
    fn width(self) -> usize {
        match self {
            Mode::Gains => 4,
            Mode::Steer => 1,
        }
    }
}

/// One world and its buffers.
struct Slot {
    world: World,
    gains: Vec<[f64; 4]>,
    turns: Vec<f64>,
    energy_before: Vec<f64>,
}

impl Slot {
    fn new(world: World) -> Self {
        Self {
            world,
            gains: Vec::new(),
            turns: Vec::new(),
            energy_before: Vec::new(),
        }
    }
}

#[pyclass(module = "marsim._core")]
pub struct VecWorld {
    slots: Vec<Slot>,
    mode: Mode,
    copy_gains: bool,
    agents: usize,
}

fn world_of(toml_text: &str) -> PyResult<World> {
    let cfg = Config::from_toml(toml_text).map_err(config_err)?;
    World::new(cfg).map_err(config_err)
}

/// Checks that `shape` is `want`, naming the array.
fn check_shape(what: &str, shape: &[usize], want: [usize; 3]) -> PyResult<()> {
    if shape != want {
        return Err(PyValueError::new_err(format!(
            "invalid value for `{what}`: an array of shape {shape:?} (allowed: shape {want:?}, worlds × agents × entries)"
        )));
    }
    Ok(())
}

impl VecWorld {
    /// World `i`, or the error naming it.
    fn world(&self, i: usize) -> PyResult<&World> {
        self.slots.get(i).map(|s| &s.world).ok_or_else(|| {
            PyValueError::new_err(format!(
                "invalid value for `world`: {i} (allowed: 0 to {})",
                self.slots.len() - 1
            ))
        })
    }

    /// Puts world `w` in place of world `i`, which must exist and have
    /// as many agents; `what` opens the error otherwise.
    fn put(&mut self, i: usize, w: World, what: &str) -> PyResult<()> {
        if w.agents().len() != self.agents || i >= self.slots.len() {
            return Err(ConfigError::new_err(format!(
                "{what}: world {i} of {} agents (allowed: a world below {} of {} agents)",
                w.agents().len(),
                self.slots.len(),
                self.agents
            )));
        }
        self.slots[i] = Slot::new(w);
        Ok(())
    }
}

#[pymethods]
impl VecWorld {
    /// Worlds of the configurations `configs` (TOML), each validated; all
    /// must have the same number of agents. `control` is "gains" or
    /// "steer"; `evolution` says whether the dead take the fittest's gains.
    #[new]
    fn new(configs: Vec<String>, control: &str, evolution: bool) -> PyResult<Self> {
        let mode = match control {
            "gains" => Mode::Gains,
            "steer" => Mode::Steer,
            _ => {
                return Err(ConfigError::new_err(format!(
                    "invalid value for `control`: {control:?} (allowed: \"gains\", \"steer\")"
                )));
            }
        };
        let slots = configs
            .iter()
            .map(|c| world_of(c).map(Slot::new))
            .collect::<PyResult<Vec<_>>>()?;
        let agents = slots.first().map_or(0, |s| s.world.agents().len());
        if slots.is_empty() || slots.iter().any(|s| s.world.agents().len() != agents) {
            return Err(ConfigError::new_err(
                "invalid value for `configs`: worlds of different sizes, or none (allowed: one or more, with the same agents.count)",
            ));
        }
        Ok(Self {
            slots,
            mode,
            copy_gains: evolution,
            agents,
        })
    }

    /// Replaces world `i` with a new one of `config` (same size).
    fn reset(&mut self, i: usize, config: &str) -> PyResult<()> {
        let w = world_of(config)?;
        self.put(i, w, "invalid value for `config`")
    }

    #[getter]
    fn agents(&self) -> usize {
        self.agents
    }

    #[getter]
    fn worlds(&self) -> usize {
        self.slots.len()
    }

    /// Entries per action: 4 gains, or 1 turn.
    #[getter]
    fn action_size(&self) -> usize {
        self.mode.width()
    }

    /// The largest value of each action entry (the smallest is 0 for
    /// gains, −π for a turn).
    #[getter]
    fn action_max(&self) -> Vec<f64> {
        match self.mode {
            Mode::Gains => self.slots[0].world.gain_max().to_vec(),
            Mode::Steer => vec![std::f64::consts::PI],
        }
    }

    #[staticmethod]
    fn observation_names() -> Vec<&'static str> {
        OBSERVATION_NAMES.to_vec()
    }

    fn step_count(&self, i: usize) -> PyResult<u64> {
        Ok(self.world(i)?.step_count())
    }

    fn run_steps(&self, i: usize) -> PyResult<u64> {
        Ok(self.world(i)?.config().run.steps)
    }

    fn digest(&self, i: usize) -> PyResult<String> {
        Ok(self.world(i)?.digest())
    }

    /// World `i` as checkpoint bytes (for pickling an env).
    fn checkpoint<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = self
            .world(i)?
            .checkpoint(&Outcome::default())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// Replaces world `i` with the world of checkpoint `bytes` (same size).
    fn restore(&mut self, i: usize, bytes: &[u8]) -> PyResult<()> {
        let bad = |e: CheckpointError| ConfigError::new_err(format!("invalid checkpoint: {e}"));
        let (cfg, body) = decode(bytes).map_err(bad)?;
        let w = World::resume(cfg, body.state).map_err(bad)?;
        self.put(i, w, "invalid checkpoint")
    }

    /// World `i`'s map creation rate and its agents' mean fitness (eq
    /// (10)), as `timeseries.csv` has them.
    fn measures(&self, i: usize) -> (f64, f64) {
        let w = &self.slots[i].world;
        let f = &w.agents().fitness;
        (
            w.map().rate(),
            f.iter().sum::<f64>() / f.len().max(1) as f64,
        )
    }

    /// Writes every world's observations into `out` [worlds, agents,
    /// OBSERVATION], in place.
    fn observe(&mut self, py: Python<'_>, mut out: PyReadwriteArray3<f32>) -> PyResult<()> {
        let want = [self.slots.len(), self.agents, OBSERVATION];
        check_shape("out", out.shape(), want)?;
        let buf = out
            .as_slice_mut()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let per = self.agents * OBSERVATION;
        py.allow_threads(|| {
            self.slots
                .par_iter_mut()
                .zip(buf.par_chunks_mut(per))
                .for_each(|(s, o)| s.world.observe(o));
        });
        Ok(())
    }

    /// The gains eqs (8)–(10) would have left, per world and agent, into
    /// `out` [worlds, agents, 4]: the paper's learning as a policy.
    fn paper_gains(&self, mut out: PyReadwriteArray3<f64>) -> PyResult<()> {
        check_shape("out", out.shape(), [self.slots.len(), self.agents, 4])?;
        let buf = out
            .as_slice_mut()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        for (s, o) in self.slots.iter().zip(buf.chunks_mut(self.agents * 4)) {
            for (g, o) in s.world.paper_gains().iter().zip(o.chunks_mut(4)) {
                o.copy_from_slice(g);
            }
        }
        Ok(())
    }

    /// Sets world `i`'s G_fp and G_col from `paper_gains`' array (to
    /// compare its digest with a paper world's).
    fn align_gains(&mut self, i: usize) -> PyResult<()> {
        let g = self.world(i)?.paper_gains();
        self.slots[i].world.set_gains(&g);
        Ok(())
    }

    /// One step of every world under `actions` [worlds, agents,
    /// action_size]; each agent's reward (`w_energy` × its change of
    /// self-energy, eq (7), + `w_map` × the wall points its group found)
    /// into `rewards` [worlds, agents], and into `restarted` the parent an
    /// agent restarted with this step (−2 with none), −1 if it lives on.
    /// A NaN or out-of-range action is refused, naming the world, agent and
    /// entry, before any world moves.
    fn step(
        &mut self,
        py: Python<'_>,
        actions: PyReadonlyArray3<f64>,
        w_energy: f64,
        w_map: f64,
        mut rewards: PyReadwriteArray2<f32>,
        mut restarted: PyReadwriteArray2<i64>,
    ) -> PyResult<()> {
        let (n, a, k) = (self.slots.len(), self.agents, self.mode.width());
        check_shape("actions", actions.shape(), [n, a, k])?;
        let wide = [n, a];
        for (what, shape) in [
            ("rewards", rewards.shape()),
            ("restarted", restarted.shape()),
        ] {
            if shape != wide {
                return Err(PyValueError::new_err(format!(
                    "invalid value for `{what}`: an array of shape {shape:?} (allowed: shape {wide:?})"
                )));
            }
        }
        let acts = actions
            .as_slice()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let (lo, hi) = match self.mode {
            Mode::Gains => (vec![0.0; 4], self.action_max()),
            Mode::Steer => (vec![-std::f64::consts::PI], self.action_max()),
        };
        for (j, &v) in acts.iter().enumerate() {
            let (w, i, e) = (j / (a * k), (j / k) % a, j % k);
            if !(v.is_finite() && lo[e] <= v && v <= hi[e]) {
                return Err(PyValueError::new_err(format!(
                    "invalid action for agent_{i} (world {w}), entry {e}: {v} (allowed: a finite number from {} to {})",
                    lo[e], hi[e]
                )));
            }
        }
        let rewards = rewards
            .as_slice_mut()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let restarted = restarted
            .as_slice_mut()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let (mode, copy) = (self.mode, self.copy_gains);
        py.allow_threads(|| {
            self.slots
                .par_iter_mut()
                .zip(acts.par_chunks(a * k))
                .zip(rewards.par_chunks_mut(a))
                .zip(restarted.par_chunks_mut(a))
                .for_each(|(((s, act), reward), parent)| {
                    s.energy_before.clear();
                    s.energy_before.extend_from_slice(&s.world.agents().energy);
                    let found = s.world.map().searched_count();
                    match mode {
                        Mode::Gains => {
                            s.gains.clear();
                            s.gains
                                .extend(act.chunks(4).map(|g| [g[0], g[1], g[2], g[3]]));
                            s.world.step_under(Control::Gains(&s.gains), copy);
                        }
                        Mode::Steer => {
                            s.turns.clear();
                            s.turns.extend_from_slice(act);
                            s.world.step_under(Control::Steer(&s.turns), copy);
                        }
                    }
                    let team = (s.world.map().searched_count() - found) as f64;
                    let spent = s.world.energy_spent();
                    for i in 0..reward.len() {
                        reward[i] =
                            (w_energy * (spent[i] - s.energy_before[i]) + w_map * team) as f32;
                    }
                    parent.fill(-1);
                    for d in s.world.deaths() {
                        parent[d.agent as usize] = d.parent.map_or(-2, i64::from);
                    }
                });
        });
        Ok(())
    }
}
