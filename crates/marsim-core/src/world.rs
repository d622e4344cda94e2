//! The world and its step: the paper's Figure 4 flowchart.
//!
//! [`World::step`] runs, in order: index → sense → decide → move → map →
//! energy → learn → evolve → record. Sense and decide read one snapshot for
//! every agent (in parallel when there are many); the later phases apply
//! their effects in documented orders, so a run is a pure function of its
//! configuration and seed.

use std::sync::Arc;

use crate::config::{Config, ConfigError};
use crate::index::move_groups::{Near, Sensed};
use crate::index::spatial::Grid;
use crate::model::agents::Agents;
use crate::model::arena::Arena;
use crate::model::collision::{Inference, RuleBase};
use crate::model::evolution::Death;
use crate::model::food::Food;
use crate::model::map::SearchMap;
use crate::model::motion::{Blocked, MoveScratch, Stride, apply_moves};
use crate::model::perception::{Perception, Snapshot, fuzzy};
use crate::model::rng::{ModelRng, run_rng};
use crate::model::sonar::Sonars;
use crate::model::tiling::Tiling;
use crate::record::checkpoint::{
    CheckpointError, RngState, State, check_agents, pack_bits, set_bits,
};
use crate::record::outcome::Outcome;
use crate::record::stats::StepStats;

mod arenas;
mod control;
mod life;
mod observation;
mod report;
mod sensing;

pub use control::{Control, OBSERVATION, OBSERVATION_NAMES};
use sensing::Sensing;

/// The agents' grid: cells wide enough for every neighbourhood query.
fn agent_grid(cfg: &Config, arena: &Arena) -> Grid {
    let r = cfg.agents.radius;
    let cell = (cfg.sonar.range + 2.0 * r)
        .max(cfg.collision.perception_range)
        .max(2.0 * r + cfg.agents.speed);
    Grid::new(arena.width(), arena.height(), cell)
}

/// The field of `cfg`: its tiling and walls, the walls shared by every
/// world of the same field ([`arenas`]).
fn layout(cfg: &Config) -> (Tiling, Arc<Arena>) {
    let tiling = Tiling::new(cfg);
    let arena = arenas::arena_of(
        &tiling.field(&cfg.field),
        ([tiling.nx, tiling.ny], tiling.tile),
        cfg.sonar.range + cfg.agents.radius,
        cfg.agents.speed + cfg.agents.radius,
    );
    (tiling, arena)
}

/// From this many agents the move and the map phase run side by side
/// (from the size at which `marsim run` keeps the other workers awake).
const SIDE_BY_SIDE: usize = crate::index::awake::AGENTS_TO_SHARE;

/// A running simulation.
pub struct World {
    cfg: Config,
    /// Shared by the worlds of one field ([`arenas`]).
    arena: Arc<Arena>,
    tiling: Tiling,
    map: SearchMap,
    food: Food,
    rules: RuleBase,
    agents: Agents,
    rng: ModelRng,
    step: u64,
    agent_grid: Grid,
    sonars: Sonars,
    /// What sensing and deciding leave for the rest of the step.
    sensing: Sensing,
    payoff: Vec<f64>,
    deaths: Vec<Death>,
    moves: MoveScratch,
    /// Whether the agents were sensed since the last step ([`World::sense`]).
    sensed: bool,
    /// Under outside control ([`Control`], not state): each agent's G_sp
    /// and G_wall of the last action, its G_fp and G_col as chosen, those
    /// the paper's learning and evolution made of them, and E_all before
    /// the restarts.
    steer_gains: Vec<[f64; 2]>,
    chosen: Vec<[f64; 2]>,
    paper: Vec<[f64; 2]>,
    energy_spent: Vec<f64>,
}

impl World {
    /// Validates `cfg` and lays out run 0 of seed `cfg.run.seed`.
    pub fn new(cfg: Config) -> Result<Self, ConfigError> {
        Self::with_run_index(cfg, 0)
    }

    /// Validates `cfg` and lays out run `run_index` of seed `cfg.run.seed`.
    pub fn with_run_index(cfg: Config, run_index: u64) -> Result<Self, ConfigError> {
        cfg.validate()?;
        let mut rng = run_rng(cfg.run.seed, run_index);
        let (tiling, arena) = layout(&cfg);
        let agents = Agents::place(&cfg, &arena, &tiling, &mut rng)?;
        Ok(Self::assemble(cfg, tiling, arena, agents, rng))
    }

    /// The world of a checkpoint: `cfg` in force and `state` reached (see
    /// [`crate::record::checkpoint`]). Stepping it goes on exactly as the world that
    /// was saved would have.
    pub fn resume(cfg: Config, state: State) -> Result<Self, CheckpointError> {
        cfg.validate()?;
        check_agents(&cfg, &state.agents)?;
        let malformed = CheckpointError::Malformed;
        let (tiling, arena) = layout(&cfg);
        let mut world = Self::assemble(cfg, tiling, arena, state.agents, state.rng.rng());
        let points = world.map.len();
        let searched = set_bits(&state.searched, points).ok_or_else(|| {
            malformed(format!(
                "the map's flags do not fit its {points} search points"
            ))
        })?;
        for k in searched {
            world.map.mark(k);
        }
        if state.food.len() != world.food.points().len() {
            return Err(malformed(format!(
                "{} food points where the layout has {}",
                state.food.len(),
                world.food.points().len()
            )));
        }
        world.food.restore(state.food, state.next_food_id);
        world.step = state.step;
        Ok(world)
    }

    /// The world's state at the end of the last step, for a checkpoint.
    pub fn state(&self) -> State {
        State {
            step: self.step,
            agents: self.agents.clone(),
            searched: pack_bits(self.map.searched()),
            food: self.food.points().to_vec(),
            next_food_id: self.food.next_id(),
            rng: RngState::of(&self.rng),
        }
    }

    /// The checkpoint file of this world now, carrying the run's `outcome`
    /// so far.
    pub fn checkpoint(&self, outcome: &Outcome) -> Result<Vec<u8>, CheckpointError> {
        crate::record::checkpoint::encode(&self.cfg, &self.state(), outcome)
    }

    /// The parts every world has, around its agents and RNG.
    fn assemble(
        cfg: Config,
        tiling: Tiling,
        arena: Arc<Arena>,
        agents: Agents,
        rng: ModelRng,
    ) -> Self {
        let map = SearchMap::new(&arena, &tiling.map(&cfg.map));
        let food = Food::new(&tiling.food(&cfg.food), arena.width(), arena.height());
        let n = agents.len();
        Self {
            rules: RuleBase::new(&cfg.collision),
            sonars: Sonars::new(cfg.sonar.spacing_deg, cfg.sonar.range),
            agent_grid: agent_grid(&cfg, &arena),
            tiling,
            cfg,
            arena,
            map,
            food,
            agents,
            rng,
            step: 0,
            sensing: Sensing::new(n),
            payoff: vec![0.0; n],
            deaths: Vec::new(),
            moves: MoveScratch::default(),
            sensed: false,
            steer_gains: Vec::new(),
            chosen: Vec::new(),
            paper: Vec::new(),
            energy_spent: Vec::new(),
        }
    }

    /// Changes the live parameter `key` to `value` (TOML) between steps, as
    /// the paper's slider knobs do, and returns the old value. The whole
    /// configuration is validated; a refused change leaves the world as it
    /// was. Keys that need a restart ([`crate::record::live::is_live`]) are refused.
    pub fn set_live(&mut self, key: &str, value: &str) -> Result<String, ConfigError> {
        if !crate::record::live::is_live(key) {
            return Err(ConfigError::invalid(
                key,
                value,
                "a key that can change while running; this one takes effect on restart",
            ));
        }
        let old = self.cfg.get(key)?;
        let mut cfg = self.cfg.clone();
        cfg.set(key, value)?;
        cfg.validate()?;
        self.rules = RuleBase::new(&cfg.collision);
        self.sonars = Sonars::new(cfg.sonar.spacing_deg, cfg.sonar.range);
        self.agent_grid = agent_grid(&cfg, &self.arena);
        self.cfg = cfg;
        self.sensed = false;
        // A kept answer may rest on the old value.
        self.sensing.kept.clear();
        Ok(old)
    }

    /// One step of Figure 4's flowchart for every agent.
    pub fn step(&mut self) -> StepStats {
        self.sense(); // index the snapshot; sense → decide, all from it
        // move, and map (mark what the sonars sensed) beside it
        let blocked = self.move_and_map();
        let visits = self.update_energy(); // energy: eqs (3)–(7)
        self.learn(); // learn: eqs (8), (9)
        self.evolve(); // evolve: eq (10), the fittest's gains to the dead
        self.step += 1;
        self.sensed = false;
        self.paper.clear();
        self.energy_spent.clear();
        self.steer_gains.clear();
        self.record(blocked, visits) // record
    }

    /// Sense and decide (Figure 4's first boxes): the step-start snapshot
    /// that every agent reads, then each agent's perception and θ.
    fn sense_and_decide(&mut self) {
        self.sense_and_decide_by(Sensing::sense_and_decide);
    }

    /// [`World::sense_and_decide`], the sensing itself done by `sense`
    /// (the snapshot, the number of agents, whether the move groups them).
    fn sense_and_decide_by(&mut self, sense: impl FnOnce(&mut Sensing, &Snapshot, usize, bool)) {
        self.map.refresh_best_areas();
        let snap = Snapshot {
            cfg: &self.cfg,
            arena: &self.arena,
            map: &self.map,
            food: &self.food,
            rules: &self.rules,
            pos: &self.agents.pos,
            heading: &self.agents.heading,
            facing: &self.agents.facing,
            g_fp: &self.agents.g_fp,
            g_col: &self.agents.g_col,
            last_food: &self.agents.last_food,
            agent_grid: &self.agent_grid,
            best_areas: self.map.kept_best_areas(),
            sonars: &self.sonars,
            close_reach: self.close_reach(),
        };
        let n = self.agents.len();
        sense(&mut self.sensing, &snap, n, self.moves.wants_pairs(n));
    }

    fn first_mover(&self) -> usize {
        (self.step % self.agents.len() as u64) as usize
    }

    fn stride(&self) -> Stride {
        let ag = &self.cfg.agents;
        Stride {
            speed: ag.speed,
            radius: ag.radius,
            on_block: ag.on_block,
        }
    }

    /// The move phase's reach, if sensing's neighbourhood covers it: then
    /// sensing lists each agent's close ones for the move.
    fn close_reach(&self) -> Option<f64> {
        let cfg = &self.cfg;
        let sensed =
            (cfg.sonar.range + 2.0 * cfg.agents.radius).max(cfg.collision.perception_range);
        Some(crate::index::move_groups::reach(self.stride())).filter(|&r| r <= sensed)
    }

    /// The move phase and the map phase side by side: the moves read and
    /// write the agents, the marks the map, and both read only what was
    /// sensed, so either order gives the same bits.
    fn move_and_map(&mut self) -> Blocked {
        let stride = self.stride();
        let first = self.first_mover();
        // Sensing lists the close agents whenever it looks far enough.
        let near = match self.close_reach() {
            Some(_) => Near::Sensed(Sensed {
                lists: &self.sensing.close_lists,
                pairs: &self.sensing.close_pairs,
                paired: self.sensing.paired,
            }),
            None => Near::Grid(&self.agent_grid),
        };
        let (a, moves) = (&mut self.agents, &mut self.moves);
        let (map, marks, sensed) = (
            &mut self.map,
            &self.sensing.marks,
            &self.sensing.perceptions,
        );
        let (turn, arena) = (&self.sensing.theta, &self.arena);
        let mut do_move = || {
            let (pos, heading, facing) = (&mut a.pos, &mut a.heading, &mut a.facing);
            apply_moves(
                first, pos, heading, facing, turn, arena, near, stride, moves,
            )
        };
        let mut do_map = || life::create_map(map, marks);
        // Below, a second thread would likely be asleep, and waking it
        // costs more than a small swarm's marks.
        if sensed.len() < SIDE_BY_SIDE {
            let blocked = do_move();
            do_map();
            blocked
        } else {
            rayon::join(do_move, do_map).0
        }
    }

    /// The configuration in force.
    pub fn config(&self) -> &Config {
        &self.cfg
    }

    /// Steps completed.
    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// The agents.
    pub fn agents(&self) -> &Agents {
        &self.agents
    }

    /// The field.
    pub fn arena(&self) -> &Arena {
        &self.arena
    }

    /// How the layout is repeated over the field.
    pub fn tiling(&self) -> &Tiling {
        &self.tiling
    }

    /// The map.
    pub fn map(&self) -> &SearchMap {
        &self.map
    }

    /// The food points.
    pub fn food(&self) -> &Food {
        &self.food
    }

    /// What each agent sensed and decided in the last step (empty before
    /// the first, and when not kept: [`World::keep_perceptions`]).
    pub fn perceptions(&self) -> &[Perception] {
        &self.sensing.perceptions
    }

    /// How many search points each agent's sonars marked in the last step
    /// (none before the first).
    pub fn new_points(&self) -> &[u32] {
        &self.sensing.new_points
    }

    /// The fuzzy inference behind agent `i`'s ΔS_col in the last step
    /// (which of Figure 3's rules fired, and how strongly): the one sensing
    /// made, from the nearest agent it perceived. `None` before the first
    /// step, past the last agent, or when the perceptions are not kept.
    pub fn fuzzy(&self, i: usize) -> Option<Inference> {
        let p = self.sensing.perceptions.get(i)?;
        Some(fuzzy(&self.rules, &self.cfg, p.nearest))
    }

    /// Deaths of the last step.
    pub fn deaths(&self) -> &[Death] {
        &self.deaths
    }
}
