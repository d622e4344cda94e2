//! `marsim._core.VecWorld`: N worlds of one size stepped in one call under
//! a policy's control (`World::step_under`), for `marsim.env`. The worlds
//! step side by side on the pool without the GIL, observations and rewards
//! go into the caller's numpy arrays in place, and the actions are checked
//! whole before any world moves. One world is `parallel_env`; N is
//! `VecEnv`: the same code, so N worlds give the bits of N envs.

use marsim_core::index::par_loop;
use marsim_core::record::checkpoint::{CheckpointError, decode};
use marsim_core::record::outcome::Outcome;
use marsim_core::{Config, Control, OBSERVATION, OBSERVATION_NAMES, World};
use numpy::{PyReadonlyArray3, PyReadwriteArray2, PyReadwriteArray3, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use rayon::prelude::*;

use crate::{ConfigError, config_err};

/// Worlds per piece of a loop over a `VecEnv`'s worlds: all of them when
/// rayon's pool has one worker, so that they run on the calling thread
/// (Python's, outside the pool) rather than on a worker that must first
/// wake up. On the project's 2-core VMs such a wake took 56-66 µs after
/// 50-500 µs idle (`cargo bench -p marsim-core --bench pool_wake`), about
/// an eighth of a 64-world step (docs/performance.md, 2026-12-25, later).
/// With more workers, a world at a time.
fn piece(worlds: usize) -> usize {
    if rayon::current_num_threads() == 1 {
        worlds
    } else {
        1
    }
}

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

/// One world and its buffers. `ids` is the row of each of its agents in
/// the arrays: `0..agents` until `on_death="remove"` removes some.
struct Slot {
    world: World,
    ids: Vec<usize>,
    gains: Vec<[f64; 4]>,
    turns: Vec<f64>,
    energy_before: Vec<f64>,
    obs: Vec<f32>,
}

impl Slot {
    fn new(world: World) -> Self {
        let ids = (0..world.agents().len()).collect();
        Self::with_ids(world, ids)
    }

    fn with_ids(world: World, ids: Vec<usize>) -> Self {
        Self {
            world,
            ids,
            gains: Vec::new(),
            turns: Vec::new(),
            energy_before: Vec::new(),
            obs: Vec::new(),
        }
    }

    /// Writes the observations into `out` (all rows), zeros in the rows
    /// of removed agents.
    fn observe(&mut self, out: &mut [f32]) {
        if self.ids.len() * OBSERVATION == out.len() {
            return self.world.observe(out);
        }
        out.fill(0.0);
        if self.ids.is_empty() {
            return;
        }
        self.obs.resize(self.ids.len() * OBSERVATION, 0.0);
        self.world.observe(&mut self.obs);
        for (&row, o) in self.ids.iter().zip(self.obs.chunks_exact(OBSERVATION)) {
            out[row * OBSERVATION..(row + 1) * OBSERVATION].copy_from_slice(o);
        }
    }

    /// One step under the actions `act` of every row (those of removed
    /// agents unread); each row's reward and restart (see `VecWorld::step`)
    /// into `reward` and `parent`. A world with no agents left stands still.
    fn step(
        &mut self,
        mode: Mode,
        copy: bool,
        act: &[f64],
        [w_energy, w_map]: [f64; 2],
        reward: &mut [f32],
        parent: &mut [i64],
    ) -> Result<(), CheckpointError> {
        reward.fill(0.0);
        parent.fill(-3);
        if self.ids.is_empty() {
            return Ok(());
        }
        self.energy_before.clear();
        self.energy_before
            .extend_from_slice(&self.world.agents().energy);
        let found = self.world.map().searched_count();
        let k = mode.width();
        let rows = self.ids.iter().map(|&r| &act[r * k..(r + 1) * k]);
        match mode {
            Mode::Gains => {
                self.gains.clear();
                self.gains.extend(rows.map(|g| [g[0], g[1], g[2], g[3]]));
                self.world.step_under(Control::Gains(&self.gains), copy);
            }
            Mode::Steer => {
                self.turns.clear();
                self.turns.extend(rows.map(|t| t[0]));
                self.world.step_under(Control::Steer(&self.turns), copy);
            }
        }
        let team = (self.world.map().searched_count() - found) as f64;
        let spent = self.world.energy_spent();
        for (j, &row) in self.ids.iter().enumerate() {
            reward[row] = (w_energy * (spent[j] - self.energy_before[j]) + w_map * team) as f32;
            parent[row] = -1;
        }
        for d in self.world.deaths() {
            parent[self.ids[d.agent as usize]] =
                d.parent.map_or(-2, |p| self.ids[p as usize] as i64);
        }
        Ok(())
    }

    /// Removes this step's dead (`on_death="remove"`); a world left with
    /// none keeps its last state with no rows.
    fn remove_dead(&mut self) -> Result<(), CheckpointError> {
        if self.world.deaths().is_empty() {
            return Ok(());
        }
        let mut gone = vec![false; self.ids.len()];
        for d in self.world.deaths() {
            gone[d.agent as usize] = true;
        }
        if let Some(w) = self.world.without_agents(&gone)? {
            self.world = w;
        }
        self.ids = (self.ids.iter().zip(&gone))
            .filter(|&(_, &g)| !g)
            .map(|(&row, _)| row)
            .collect();
        Ok(())
    }
}

#[pyclass(module = "marsim._core")]
pub struct VecWorld {
    slots: Vec<Slot>,
    mode: Mode,
    copy_gains: bool,
    remove: bool,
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

    /// Puts world `w` in place of world `i`, which must exist, its agents
    /// in the rows `ids` (increasing, below `agents`; all rows if `None`);
    /// `what` opens the error otherwise.
    fn put(&mut self, i: usize, w: World, ids: Option<Vec<usize>>, what: &str) -> PyResult<()> {
        let ids = ids.unwrap_or_else(|| (0..self.agents).collect());
        // A world whose agents are all removed keeps its last state, no rows.
        let rows = (ids.is_empty() || ids.len() == w.agents().len())
            && ids.windows(2).all(|p| p[0] < p[1])
            && ids.last().is_none_or(|&r| r < self.agents);
        if !rows || i >= self.slots.len() || (ids.len() < self.agents && !self.remove) {
            return Err(ConfigError::new_err(format!(
                "{what}: world {i} of {} agents in rows {ids:?} (allowed: a world below {} of {} agents, fewer only with on_death=\"remove\", in increasing rows)",
                w.agents().len(),
                self.slots.len(),
                self.agents
            )));
        }
        self.slots[i] = Slot::with_ids(w, ids);
        Ok(())
    }
}

#[pymethods]
impl VecWorld {
    /// Worlds of the configurations `configs` (TOML), each validated; all
    /// must have the same number of agents. `control` is "gains" or
    /// "steer"; `evolution` says whether the dead take the fittest's gains;
    /// `remove`, whether the dead are removed after the step (their rows
    /// then read zeros and their actions are ignored).
    #[new]
    #[pyo3(signature = (configs, control, evolution, remove=false))]
    fn new(configs: Vec<String>, control: &str, evolution: bool, remove: bool) -> PyResult<Self> {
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
            remove,
            agents,
        })
    }

    /// Replaces world `i` with a new one of `config` (same size).
    fn reset(&mut self, i: usize, config: &str) -> PyResult<()> {
        let w = world_of(config)?;
        self.put(i, w, None, "invalid value for `config`")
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

    /// World `i`'s field as an RGB picture `width` pixels wide, uint8
    /// (height, width, 3) (`marsim_cli::render`).
    fn render<'py>(
        &self,
        py: Python<'py>,
        i: usize,
        width: u32,
    ) -> PyResult<Bound<'py, numpy::PyArray3<u8>>> {
        let p = marsim_cli::render::render(self.world(i)?, width)
            .map_err(|e| PyValueError::new_err(format!("{e:#}")))?;
        numpy::ndarray::Array3::from_shape_vec([p.height as usize, p.width as usize, 3], p.rgb)
            .map(|a| numpy::IntoPyArray::into_pyarray(a, py))
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// World `i` as checkpoint bytes (for pickling an env).
    fn checkpoint<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = self
            .world(i)?
            .checkpoint(&Outcome::default())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// World `i`'s control memory (`World::control_memory`: the last
    /// action's G_sp and G_wall, the paper's gains), which a checkpoint
    /// does not hold, for pickling.
    fn control_memory(&self, i: usize) -> PyResult<[Vec<[f64; 2]>; 2]> {
        Ok(self.world(i)?.control_memory())
    }

    /// Replaces world `i` with the world of checkpoint `bytes`, its agents
    /// in rows `ids` (all rows if `None`), with `memory` from
    /// `control_memory` if given.
    #[pyo3(signature = (i, bytes, ids=None, memory=None))]
    fn restore(
        &mut self,
        i: usize,
        bytes: &[u8],
        ids: Option<Vec<usize>>,
        memory: Option<[Vec<[f64; 2]>; 2]>,
    ) -> PyResult<()> {
        let bad = |e: CheckpointError| ConfigError::new_err(format!("invalid checkpoint: {e}"));
        let (cfg, body) = decode(bytes).map_err(bad)?;
        let mut w = World::resume(cfg, body.state).map_err(bad)?;
        if let Some(m) = memory
            && !w.set_control_memory(m)
        {
            return Err(ConfigError::new_err(format!(
                "invalid value for `memory`: not {} agents' gains (allowed: what control_memory gave)",
                w.agents().len()
            )));
        }
        self.put(i, w, ids, "invalid checkpoint")
    }

    /// The rows of world `i`'s agents still in it (all, unless
    /// `on_death="remove"` removed some).
    fn rows(&self, i: usize) -> PyResult<Vec<usize>> {
        self.world(i)?;
        Ok(self.slots[i].ids.clone())
    }

    /// World `i`'s map creation rate and its agents' mean fitness (eq
    /// (10)), as `timeseries.csv` has them.
    fn measures(&self, i: usize) -> PyResult<(f64, f64)> {
        let w = self.world(i)?;
        let f = &w.agents().fitness;
        Ok((
            w.map().rate(),
            f.iter().sum::<f64>() / f.len().max(1) as f64,
        ))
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
                .for_each(|(s, o)| s.observe(o));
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
            o.fill(0.0);
            for (g, &row) in s.world.paper_gains().iter().zip(&s.ids) {
                o[row * 4..row * 4 + 4].copy_from_slice(g);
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
    /// agent restarted with this step (−2 with none), −1 if it lives on,
    /// −3 if it is not in the world (removed, with `remove`, this step or
    /// before: its reward is its last change of self-energy, then 0).
    /// A NaN or out-of-range action is refused, naming the world, agent and
    /// entry, before any world moves. With `obs` [worlds, agents,
    /// OBSERVATION], each world then writes its observations there as
    /// `observe` would, while its state is still in cache (`observe` after
    /// the step reads every world again, and 64 worlds of 20 agents do not
    /// stay in a core's L2). With `removed` [worlds, agents], whether each
    /// row of `restarted` is −3. Returns the worlds that ended with this
    /// step: their step count reached their `run.steps` (the env's
    /// `max_steps`), or, with `remove`, no agent is left (worked out here,
    /// where each world is at hand: in Python, after the step, the same
    /// took about 20 µs a step).
    #[pyo3(signature = (actions, w_energy, w_map, rewards, restarted, obs=None, removed=None))]
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        py: Python<'_>,
        actions: PyReadonlyArray3<f64>,
        w_energy: f64,
        w_map: f64,
        mut rewards: PyReadwriteArray2<f32>,
        mut restarted: PyReadwriteArray2<i64>,
        mut obs: Option<PyReadwriteArray3<f32>>,
        mut removed: Option<PyReadwriteArray2<bool>>,
    ) -> PyResult<Vec<usize>> {
        let (n, a, k) = (self.slots.len(), self.agents, self.mode.width());
        check_shape("actions", actions.shape(), [n, a, k])?;
        if let Some(o) = &obs {
            check_shape("obs", o.shape(), [n, a, OBSERVATION])?;
        }
        let wide = [n, a];
        let removed_shape = removed.as_ref().map(|r| r.shape().to_vec());
        for (what, shape) in [
            ("rewards", rewards.shape()),
            ("restarted", restarted.shape()),
            ("removed", removed_shape.as_deref().unwrap_or(&wide)),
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
        // Row by row without a branch per entry (about a fifth of the
        // checks entry by entry); only where some row fails, world by
        // world, agent by agent, entry by entry, whether a bad entry is a
        // removed agent's (ignored) or the first to refuse.
        let entry_ok = |(&v, (&l, &h)): (&f64, (&f64, &f64))| v.is_finite() & (l <= v) & (v <= h);
        let row_ok = |row: &[f64]| {
            row.iter()
                .zip(lo.iter().zip(&hi))
                .fold(true, |ok, e| ok & entry_ok(e))
        };
        if !acts.chunks_exact(k).all(row_ok) {
            for (w, world) in acts.chunks_exact(a * k).enumerate() {
                for (i, row) in world.chunks_exact(k).enumerate() {
                    for (e, entry) in row.iter().zip(lo.iter().zip(&hi)).enumerate() {
                        let ids = &self.slots[w].ids;
                        let removed = ids.len() < a && ids.binary_search(&i).is_err();
                        if entry_ok(entry) || removed {
                            continue;
                        }
                        return Err(PyValueError::new_err(format!(
                            "invalid action for agent_{i} (world {w}), entry {e}: {} (allowed: a finite number from {} to {})",
                            entry.0, lo[e], hi[e]
                        )));
                    }
                }
            }
        }
        let rewards = rewards
            .as_slice_mut()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let restarted = restarted
            .as_slice_mut()
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let outs: Vec<Option<&mut [f32]>> = match obs.as_mut() {
            Some(o) => o
                .as_slice_mut()
                .map_err(|e| PyValueError::new_err(e.to_string()))?
                .chunks_mut(a * OBSERVATION)
                .map(Some)
                .collect(),
            None => (0..n).map(|_| None).collect(),
        };
        let gone: Vec<Option<&mut [bool]>> = match removed.as_mut() {
            Some(r) => r
                .as_slice_mut()
                .map_err(|e| PyValueError::new_err(e.to_string()))?
                .chunks_mut(a)
                .map(Some)
                .collect(),
            None => (0..n).map(|_| None).collect(),
        };
        let (mode, copy, remove) = (self.mode, self.copy_gains, self.remove);
        // Each world's end, or what failed it: the first failure in world
        // order is reported, whichever thread ran it.
        let mut ended: Vec<Result<bool, CheckpointError>> = (0..n).map(|_| Ok(false)).collect();
        py.allow_threads(|| {
            let worlds = (self.slots.par_iter_mut())
                .zip(acts.par_chunks(a * k))
                .zip(rewards.par_chunks_mut(a))
                .zip(restarted.par_chunks_mut(a))
                .zip(outs)
                .zip(gone)
                .zip(ended.par_iter_mut());
            par_loop::for_each(n, worlds, piece(n), |(world, end)| {
                let (((((s, act), reward), parent), out), gone) = world;
                *end = (|| {
                    s.step(mode, copy, act, [w_energy, w_map], reward, parent)?;
                    if remove {
                        s.remove_dead()?;
                        parent.fill(-3);
                        for &row in &s.ids {
                            parent[row] = -1;
                        }
                    }
                    if let Some(out) = out {
                        s.observe(out);
                    }
                    if let Some(gone) = gone {
                        gone.iter_mut()
                            .zip(&*parent)
                            .for_each(|(g, &p)| *g = p == -3);
                    }
                    let w = &s.world;
                    Ok(w.step_count() >= w.config().run.steps
                        || (remove && parent.iter().all(|&p| p == -3)))
                })();
            });
        });
        let ended = (ended.into_iter().collect::<Result<Vec<bool>, _>>())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok((0..n).filter(|&w| ended[w]).collect())
    }
}
