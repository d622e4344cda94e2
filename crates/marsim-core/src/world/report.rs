//! What a step reports (Figure 4's last box, "record"): the step's
//! statistics, and the digest of the whole state that pins a trajectory.

use super::World;
use crate::motion::Blocked;
use crate::record::{StateHasher, StepStats};

impl World {
    /// The step's statistics, from its blocked moves and food visits.
    pub(super) fn record(&self, blocked: Blocked, food_visits: u32) -> StepStats {
        let a = &self.agents;
        let n = a.len() as f64;
        let mean = |v: &[f64]| v.iter().sum::<f64>() / n;
        StepStats {
            step: self.step,
            map_rate: self.map.rate(),
            mean_energy: mean(&a.energy),
            mean_fitness: mean(&a.fitness),
            min_fitness: a.fitness.iter().copied().fold(f64::INFINITY, f64::min),
            max_fitness: a.fitness.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            mean_g_fp: mean(&a.g_fp),
            mean_g_col: mean(&a.g_col),
            deaths: self.deaths.len() as u32,
            collisions: blocked.wall + blocked.agent,
            blocked_wall: blocked.wall,
            blocked_agent: blocked.agent,
            in_danger: a.in_danger.iter().filter(|&&d| d).count() as u32,
            food_visits,
            new_points: self.new_points.iter().sum(),
            unsearched_points: (self.map.len() - self.map.searched_count()) as u32,
        }
    }

    /// SHA-256 of the whole state: step, agents (fitness histories
    /// included), map, food and the RNG's position. Equal digests mean equal trajectories so far.
    pub fn digest(&self) -> String {
        let a = &self.agents;
        let mut h = StateHasher::default();
        h.ints([self.step, a.len() as u64]);
        h.floats(a.pos.iter().flat_map(|p| [p.x, p.y]));
        h.floats(
            a.heading
                .iter()
                .chain(&a.energy)
                .chain(&a.g_fp)
                .chain(&a.g_col)
                .chain(&a.fitness)
                .copied(),
        );
        h.ints(a.last_food.iter().map(|f| f.map_or(u64::MAX, u64::from)));
        h.ints(a.parent.iter().map(|p| p.map_or(u64::MAX, u64::from)));
        h.ints(a.in_danger.iter().map(|&d| d as u64));
        h.ints(a.deaths.iter().map(|&d| d as u64));
        for i in 0..a.len() {
            let records: Vec<(f64, f64)> = a.history.records(i).collect();
            h.ints([records.len() as u64]);
            h.floats(records.into_iter().flat_map(|(e, p)| [e, p]));
        }
        h.ints(self.map.searched().iter().map(|&s| s as u64));
        h.ints([self.food.next_id()]);
        for f in self.food.points() {
            h.ints([f.id]);
            h.floats([f.pos.x, f.pos.y, f.energy]);
        }
        let word = self.rng.get_word_pos();
        h.ints([word as u64, (word >> 64) as u64]);
        h.hex()
    }
}
