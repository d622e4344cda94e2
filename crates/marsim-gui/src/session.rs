//! The simulation behind the window (section 4.1's Start, End, Pause and
//! Restart): the world, its history for the graphs, and every live change
//! stamped for replay. No drawing here, and no random numbers: the window
//! only reads the model, so it follows `marsim run` step for step.

use std::path::PathBuf;
use std::time::Duration;

use web_time::Instant;

use marsim_core::config::preset_on;
use marsim_core::model::rng::derive_seed;
use marsim_core::record::checkpoint::{CheckpointError, decode};
use marsim_core::record::lineage::Lineages;
use marsim_core::record::live::{Change, Changes, is_live};
use marsim_core::record::outcome::Outcome;
use marsim_core::{Config, ConfigError, StepStats, World};

use crate::replay::Replay;
use crate::traces::Traces;

/// Whether the simulation advances by itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunState {
    /// Not yet started, or paused: only Step advances it.
    Paused,
    /// Advancing every frame.
    Running,
    /// Ended by End (or by reaching `run.steps`): Restart to go on.
    Ended,
}

/// How many steps one frame may take.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Speed {
    /// At most this many steps per frame.
    PerFrame(u32),
    /// As many as fit in the frame's time budget.
    Fastest,
}

/// Time one frame may spend stepping, so the window stays responsive.
pub const FRAME_BUDGET: Duration = Duration::from_millis(14);

/// A simulation and what the window shows of it.
pub struct Session {
    /// The preset the configuration came from ("" for a file).
    pub preset: String,
    /// The named world the presets go on (`marsim_core::config::WORLDS`).
    pub world_name: String,
    /// The configuration the next Restart uses (restart-only edits land here).
    pub pending: Config,
    world: World,
    /// Every step's statistics, as `timeseries.csv` has them.
    pub history: Vec<StepStats>,
    /// Per-agent energy and fitness over time, thinned for plotting.
    pub traces: Traces,
    /// Live changes of this run, in order.
    pub changes: Changes,
    /// Where each agent was, and its heading, when it sensed in the last
    /// step (the sonar readings are measured from there).
    pub sensed_from: Vec<(marsim_core::model::geometry::Vec2, f64)>,
    pub state: RunState,
    pub speed: Speed,
    /// The run's totals and milestones, as `marsim run` reports them.
    pub outcome: Outcome,
    /// Who copied whom (section 3.3), since this run began (or was loaded).
    pub lineages: Lineages,
    /// The checkpoint this run was loaded from, and its step.
    pub origin: Option<(PathBuf, u64)>,
    /// Edits that did not take effect when made (restart-only keys, or
    /// any key once the run had ended), in order.
    waiting: Vec<(String, String)>,
    /// A recorded run being replayed: stepping follows its course, and any
    /// step of it can be sought.
    pub replay: Option<Replay>,
    restarts: u64,
}

impl Session {
    /// A paused session of `cfg` (validated).
    pub fn new(cfg: Config, preset: &str) -> Result<Self, ConfigError> {
        Ok(Self::of(World::new(cfg)?, Outcome::default(), preset))
    }

    /// A paused session of `world`, whose run has come to `outcome`.
    fn of(world: World, outcome: Outcome, preset: &str) -> Self {
        let n = world.agents().len();
        Self {
            preset: preset.to_string(),
            world_name: "default".to_string(),
            pending: world.config().clone(),
            world,
            history: Vec::new(),
            traces: Traces::new(n),
            changes: Changes::default(),
            sensed_from: Vec::new(),
            state: RunState::Paused,
            speed: Speed::PerFrame(1),
            outcome,
            lineages: Lineages::new(n),
            origin: None,
            waiting: Vec::new(),
            replay: None,
            restarts: 0,
        }
    }

    /// The world as of the last step.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// Steps done.
    pub fn step_count(&self) -> u64 {
        self.world.step_count()
    }

    /// Start (or resume).
    pub fn start(&mut self) {
        if self.state != RunState::Ended {
            self.state = RunState::Running;
        }
    }

    /// Pause.
    pub fn pause(&mut self) {
        if self.state == RunState::Running {
            self.state = RunState::Paused;
        }
    }

    /// End the run: stepping stops until Restart.
    pub fn end(&mut self) {
        self.state = RunState::Ended;
    }

    /// One step, whatever the state but Ended.
    pub fn step_once(&mut self) {
        if self.state != RunState::Ended {
            self.advance_one();
        }
    }

    fn advance_one(&mut self) {
        let a = self.world.agents();
        self.sensed_from.clear();
        self.sensed_from
            .extend(a.pos.iter().copied().zip(a.heading.iter().copied()));
        let course = self.replay.as_ref().map(|r| r.timeline.changes());
        let due = course.is_some_and(|c| !c.due(self.world.step_count()).is_empty());
        let s = marsim_core::record::timeline::advance(
            &mut self.world,
            course.unwrap_or(&Changes::default()),
            &mut self.outcome,
        );
        if due {
            // The course changed a live key, as a slider would have.
            self.pending = self.world.config().clone();
        }
        self.traces.record(&self.world);
        self.lineages.record(self.world.deaths());
        self.history.push(s);
        if self.step_count() >= self.world.config().run.steps {
            self.state = RunState::Ended;
        }
    }

    /// The frame's stepping: while running, up to the speed's steps within
    /// `budget` (always at least one). Returns the steps taken.
    pub fn advance(&mut self, budget: Duration) -> u32 {
        if self.state != RunState::Running {
            return 0;
        }
        let start = Instant::now();
        let most = match self.speed {
            Speed::PerFrame(n) => n.max(1),
            Speed::Fastest => u32::MAX,
        };
        let mut done = 0;
        while done < most && self.state == RunState::Running {
            self.advance_one();
            done += 1;
            if start.elapsed() >= budget {
                break;
            }
        }
        done
    }

    /// Restarts from `pending` with the same seed, or with a new one derived
    /// from (current seed, number of restarts): never from a clock or a
    /// thread RNG, so a session can be written down and repeated.
    pub fn restart(&mut self, new_seed: bool) -> Result<(), ConfigError> {
        let mut cfg = self.pending.clone();
        if new_seed {
            self.restarts += 1;
            cfg.run.seed = derive_seed(cfg.run.seed, self.restarts);
        }
        self.load(cfg, &self.preset.clone())
    }

    /// Replaces the run with a fresh one of `cfg`, paused.
    pub fn load(&mut self, cfg: Config, preset: &str) -> Result<(), ConfigError> {
        let world = World::new(cfg.clone())?;
        self.replace(world, Outcome::default(), None);
        self.preset = preset.to_string();
        Ok(())
    }

    /// Replaces the run with the one checkpoint file `bytes` holds (read
    /// from `origin`), paused at its step, as `marsim run --resume` does.
    pub fn resume(&mut self, bytes: &[u8], origin: PathBuf) -> Result<(), CheckpointError> {
        let (cfg, body) = decode(bytes)?;
        let world = World::resume(cfg, body.state)?;
        let step = world.step_count();
        self.replace(world, body.outcome, Some((origin, step)));
        self.preset.clear();
        Ok(())
    }

    fn replace(&mut self, world: World, outcome: Outcome, origin: Option<(PathBuf, u64)>) {
        self.traces = Traces::new(world.agents().len());
        self.lineages = Lineages::new(world.agents().len());
        self.pending = world.config().clone();
        self.world = world;
        self.history.clear();
        self.sensed_from.clear();
        self.changes = Changes::default();
        self.outcome = outcome;
        self.origin = origin;
        self.waiting.clear();
        self.replay = None;
        self.state = RunState::Paused;
    }

    /// A session replaying `replay` from its first step, paused.
    pub fn replaying(replay: Replay) -> Result<Self, CheckpointError> {
        let (world, outcome) = replay.timeline.keyframe(0)?;
        let mut s = Self::of(world, outcome, "");
        s.changes = replay.timeline.changes().clone();
        s.replay = Some(replay);
        Ok(s)
    }

    /// Goes to step `t` of the replayed course (clamped to it), paused: the
    /// nearest keyframe before it, stepped forward. Returns whether there
    /// is a course to seek in.
    pub fn seek(&mut self, t: u64) -> Result<bool, CheckpointError> {
        let Some(r) = self.replay.take() else {
            return Ok(false);
        };
        let tl = &r.timeline;
        let t = t.clamp(tl.start(), tl.end());
        let (k, _) = tl.keyframe_before(t);
        let found = tl.keyframe(k);
        let Ok((world, outcome)) = found else {
            self.replay = Some(r);
            return found.map(|_| true);
        };
        self.world = world;
        self.outcome = outcome;
        self.traces = r.traces[k].clone();
        self.lineages = r.lineages[k].clone();
        self.history = tl.history()[..(self.world.step_count() - tl.start()) as usize].to_vec();
        self.sensed_from.clear();
        self.pending = self.world.config().clone();
        self.replay = Some(r);
        self.state = RunState::Paused;
        while self.step_count() < t {
            self.advance_one();
        }
        if self.step_count() >= self.world.config().run.steps {
            self.state = RunState::Ended;
        }
        Ok(true)
    }

    /// The checkpoint file of the run now (`marsim run --resume` takes it).
    pub fn checkpoint(&self) -> Result<Vec<u8>, CheckpointError> {
        self.world.checkpoint(&self.outcome)
    }

    /// Fork here: returns the checkpoint of the state now (the branch
    /// point, to keep), then makes the edits that waited because the run
    /// had ended, stamped at this step, and pauses. Refused, with nothing
    /// changed, while a restart-only edit waits: a fork keeps the state.
    pub fn fork(&mut self) -> Result<Vec<u8>, String> {
        let restart_only: Vec<&str> = self
            .waiting
            .iter()
            .map(|(k, _)| k.as_str())
            .filter(|k| !is_live(k))
            .collect();
        if !restart_only.is_empty() {
            return Err(format!(
                "Fork here keeps the state, and {} take effect only on Restart: Restart, or set them back",
                restart_only.join(", ")
            ));
        }
        let bytes = self.checkpoint().map_err(|e| e.to_string())?;
        for (key, value) in std::mem::take(&mut self.waiting) {
            let old = self
                .world
                .set_live(&key, &value)
                .map_err(|e| e.to_string())?;
            self.stamp(&key, old, &value);
        }
        if self.step_count() < self.world.config().run.steps {
            self.state = RunState::Paused;
        }
        Ok(bytes)
    }

    /// Loads preset `name` on the session's world with the seed `seed`.
    pub fn load_preset(&mut self, name: &str, seed: u64) -> Result<(), ConfigError> {
        let mut cfg = preset_on(name, marsim_core::config::world(&self.world_name)?)?;
        cfg.run.seed = seed;
        cfg.run.steps = self.pending.run.steps;
        self.load(cfg, name)
    }

    /// Changes `key` to `value`: at once and stamped if it is live, on the
    /// next Restart if not. Returns whether it took effect now.
    pub fn set(&mut self, key: &str, value: &str) -> Result<bool, ConfigError> {
        let mut next = self.pending.clone();
        next.set(key, value)?;
        next.validate()?;
        // An ended run takes no more steps: its edits are for the next one.
        if !is_live(key) || self.state == RunState::Ended {
            self.pending = next;
            self.waiting.push((key.to_string(), value.to_string()));
            return Ok(false);
        }
        let old = self.world.set_live(key, value)?;
        self.pending = next;
        if self.replay.take().is_some() {
            // A new course from here: the recorded one's later changes go.
            let now = self.step_count();
            self.changes.change.retain(|c| c.step < now);
        }
        self.stamp(key, old, value);
        Ok(true)
    }

    /// Records a live change made now.
    fn stamp(&mut self, key: &str, old: String, value: &str) {
        let step = self.step_count();
        match self.changes.change.last_mut() {
            // A slider dragged within one step: one change, first old, last new.
            Some(c) if c.step == step && c.key == key => c.new = value.to_string(),
            _ => self.changes.change.push(Change {
                step,
                key: key.to_string(),
                old,
                new: value.to_string(),
            }),
        }
    }

    /// The configuration the run started from: its live keys as they were
    /// before the first change (what `marsim run --config` must be given
    /// with the events to repeat this run).
    pub fn initial_config(&self) -> Result<Config, ConfigError> {
        let mut cfg = self.world.config().clone();
        for c in self.changes.change.iter().rev() {
            cfg.set(&c.key, &c.old)?;
        }
        // Restart-only edits wait in `pending`; the running world has none.
        Ok(cfg)
    }

    /// The configuration to export: the initial one, ending where this
    /// session is now (so a replay reaches the window's state exactly).
    pub fn replay_config(&self) -> Result<Config, ConfigError> {
        let mut cfg = self.initial_config()?;
        if self.step_count() > 0 {
            cfg.run.steps = self.step_count();
        }
        Ok(cfg)
    }

    /// Whether edits wait for a restart (live changes reach both the world
    /// and `pending`, so any difference is a restart-only edit).
    pub fn restart_needed(&self) -> bool {
        &self.pending != self.world.config()
    }
}
