//! The phases after the move (Figure 4): self-energy by eqs (3)–(7),
//! learning by eqs (8) and (9), and evolution by eq (10); and the map's
//! marks, which run beside the move.
//!
//! What one agent gains, learns and remembers depends on its own state
//! alone, except for food: a visit drains the point for whoever comes next,
//! so visits go one agent at a time in move order. Everything else runs over
//! the agents in parallel, with the same result on any number of threads.

use rayon::prelude::*;

use super::World;
use crate::config::{Config, Restart, SpReward};
use crate::index::par_loop;
use crate::index::spatial::Grid;
use crate::model::arena::Arena;
use crate::model::energy::{
    collision_avoidance_energy, locomotion_loss, map_creation_reward, target_reaching_reward,
    total_energy,
};
use crate::model::evolution::{Death, select_parent};
use crate::model::food::random_free_place;
use crate::model::geometry::Vec2;
use crate::model::learning::{ColLearning, FpLearning, collision_gain, food_point_gain};
use crate::model::map::SearchMap;
use crate::model::motion::move_order;
use crate::model::rng::ModelRng;
use crate::model::tiling::Tiling;

/// Agents per parallel work item in these phases.
const CHUNK: usize = 1024;

impl World {
    /// Eqs (3)–(7) in the order of eq (7), each capped reward computed on
    /// the energy reached so far; food points are visited in move order.
    pub(super) fn update_energy(&mut self) -> u32 {
        let (cfg, n) = (&self.cfg, self.agents.len());
        let e = &cfg.energy;
        let reach = cfg.agents.radius + cfg.food.radius;
        let loss = locomotion_loss(e.loss_per_step, 1.0);
        // E_tr first, in move order; `payoff` holds it until the rest is in.
        let mut visits = 0;
        self.payoff.iter_mut().for_each(|p| *p = 0.0);
        for i in move_order(self.first_mover(), n) {
            let a = &mut self.agents;
            // A food point other than the last visited lay at least
            // `food_distance` away when sensed, and the agent has moved at
            // most `speed` since: nothing nearer than that can be reached
            // (with a hair of slack for rounding).
            let may_reach =
                self.sensing.briefs[i].food_distance <= (reach + cfg.agents.speed) * (1.0 + 1e-9);
            if let Some(f) = may_reach
                .then(|| self.food.reached(a.pos[i], reach, a.last_food[i]))
                .flatten()
            {
                let want = target_reaching_reward(a.energy[i] + loss, cfg.food.e_reumax, e.e_max);
                self.payoff[i] = self.food.take(f, want);
                a.last_food[i] = Some(self.food.points()[f].id);
                visits += 1;
            }
        }
        let a = &mut self.agents;
        let n = a.energy.len();
        let agents = (a.energy.par_iter_mut())
            .zip(&mut a.in_danger)
            .zip(&mut self.payoff)
            .zip(&self.sensing.briefs)
            .zip(&self.sensing.new_points);
        par_loop::for_each(
            n,
            agents,
            CHUNK,
            |((((energy, in_danger), payoff), p), &new)| {
                let (e_o, tr) = (*energy, *payoff);
                let (ca, danger) = match p.nearest {
                    Some(d_r) => {
                        let ca = collision_avoidance_energy(
                            e.g_p,
                            e.e_max,
                            cfg.collision.danger_radius,
                            d_r,
                            e.ca_reward,
                            *in_danger,
                        );
                        (ca, d_r < cfg.collision.danger_radius)
                    }
                    None => (0.0, false),
                };
                *in_danger = danger;
                let sp = match (new, e.sp_reward) {
                    (0, _) => 0.0,
                    (_, SpReward::PerStep) => {
                        map_creation_reward(e_o + loss + tr + ca, e.e_spmax, e.e_max)
                    }
                    (m, SpReward::PerPoint) => {
                        map_creation_reward(e_o + loss + tr + ca, m as f64 * e.e_spmax, e.e_max)
                    }
                };
                // A band reward of eq (5) can exceed E_max: energy is capped there.
                *energy = total_energy(e_o, loss, tr, ca, sp).min(e.e_max);
                *payoff = tr + ca + sp;
            },
        );
        let (arena, tiling) = (&self.arena, &self.tiling);
        let region = |k: usize| {
            let tile = tiling.tile_of_food(k);
            match &cfg.food.respawn_region {
                Some(r) => arena.clip(&tiling.rect(r, tile)),
                None => arena.clip(&tiling.tile_rect(tile)),
            }
        };
        self.food.respawn(
            arena,
            region,
            cfg.food.radius,
            cfg.food.energy,
            &mut self.rng,
        );
        visits
    }

    /// "An agent without its self-energy evolves and that with some
    /// self-energy learns": eqs (8) and (9) for the living.
    pub(super) fn learn(&mut self) {
        let (cfg, a) = (&self.cfg, &mut self.agents);
        let l = &cfg.learning;
        let fp = FpLearning {
            up: l.g_fpup,
            down: l.g_fpdown,
            e_low: l.e_low * cfg.energy.e_max,
            e_high: l.e_high * cfg.energy.e_max,
            max: l.g_fpmax,
            rule: l.fp_rule,
        };
        let col = ColLearning {
            up: l.g_colup,
            down: l.g_coldown,
            max: l.g_colmax,
            rule: l.col_rule,
        };
        let d_c = cfg.collision.danger_radius;
        let n = a.g_fp.len();
        let agents = (a.g_fp.par_iter_mut())
            .zip(&mut a.g_col)
            .zip(&a.energy)
            .zip(&self.sensing.briefs);
        par_loop::for_each(n, agents, CHUNK, |(((g_fp, g_col), &energy), p)| {
            // The living only.
            if energy >= 0.0 {
                *g_fp = food_point_gain(*g_fp, energy, &fp);
                if let Some(d_r) = p.nearest {
                    *g_col = collision_gain(*g_col, d_c, d_r, &col);
                }
            }
        });
    }

    /// Fitness by eq (10) for all, then every agent with E_all < 0 takes the
    /// gains of the fittest living agent and restarts with the initial energy.
    pub(super) fn evolve(&mut self) {
        let (cfg, a) = (&self.cfg, &mut self.agents);
        a.history.record_all(
            &a.energy,
            &self.payoff,
            cfg.evolution.fitness_weights,
            &mut a.fitness,
        );
        self.deaths.clear();
        // Most steps nobody dies: then nothing is listed.
        if a.energy.iter().all(|&e| e >= 0.0) {
            return;
        }
        let alive: Vec<bool> = a.energy.iter().map(|&e| e >= 0.0).collect();
        let parent = select_parent(cfg.evolution.select, &alive, &a.fitness, &a.energy);
        let mut moved: Vec<usize> = Vec::new();
        for i in (0..a.len()).filter(|&i| !alive[i]) {
            let (g_fp, g_col, parent_fitness) = match parent {
                Some(p) => (a.g_fp[p], a.g_col[p], a.fitness[p]),
                None => (cfg.learning.g_fp, cfg.learning.g_col, 0.0),
            };
            a.g_fp[i] = g_fp;
            a.g_col[i] = g_col;
            a.energy[i] = cfg.agents.initial_energy;
            a.history.clear(i);
            a.history.push(i, cfg.agents.initial_energy, 0.0);
            a.fitness[i] = cfg.agents.initial_energy;
            a.in_danger[i] = false;
            a.parent[i] = parent.map(|p| p as u32);
            a.deaths[i] += 1;
            if let Some(p) = restart_place(
                cfg,
                &self.arena,
                &self.tiling,
                &self.agent_grid,
                &a.pos,
                i,
                &moved,
                &mut self.rng,
            ) {
                a.pos[i] = p;
                moved.push(i);
            }
            self.deaths.push(Death {
                step: self.step + 1,
                agent: i as u32,
                parent: parent.map(|p| p as u32),
                parent_fitness,
                g_fp,
                g_col,
            });
        }
    }
}

/// Where dead agent `i` restarts, if it moves (see [`Restart`]): a free
/// place apart from every other agent; `None` keeps it where it died.
#[allow(clippy::too_many_arguments)]
fn restart_place(
    cfg: &Config,
    arena: &Arena,
    tiling: &Tiling,
    grid: &Grid,
    pos: &[Vec2],
    i: usize,
    moved: &[usize],
    rng: &mut ModelRng,
) -> Option<Vec2> {
    let region = match cfg.evolution.restart {
        Restart::InPlace => return None,
        Restart::StartRegion => {
            arena.clip(&tiling.rect(&cfg.field.start_region, tiling.tile_of_agent(i)))
        }
        Restart::Anywhere => (Vec2::ZERO, Vec2::new(arena.width(), arena.height())),
    };
    let r = cfg.agents.radius;
    let min = 2.0 * r;
    let apart = |p: Vec2| {
        let mut clear = moved.iter().all(|&j| (pos[j] - p).length() >= min);
        // The grid holds positions from before this step's moves.
        grid.for_each_near(p, min + cfg.agents.speed, |j| {
            clear &= j as usize == i || (pos[j as usize] - p).length() >= min;
        });
        clear
    };
    random_free_place(arena, region, r, rng, &mut Vec::new(), apart)
}

/// Marks every point sensed this step, `marks` as sensing gathered them
/// (each agent's new points, agent after agent). Each agent is credited
/// with the points that were unsearched at the snapshot, even if another
/// agent sensed the same point in the same step (sensing counted them).
pub(super) fn create_map(map: &mut SearchMap, marks: &[Vec<u32>]) {
    for &k in marks.iter().flatten() {
        map.mark(k);
    }
}
