//! What a step reports (Figure 4's last box, "record"): the step's
//! statistics, and the digest of the whole state that pins a trajectory.

use super::World;
use crate::model::motion::Blocked;
use crate::record::stats::{StateHasher, StepStats};

impl World {
    /// The step's statistics, from its blocked moves and food visits.
    pub(super) fn record(&self, blocked: Blocked, food_visits: u32) -> StepStats {
        let a = &self.agents;
        let n = a.len() as f64;
        let t = Totals::of(&a.energy, &a.fitness, &a.g_fp, &a.g_col, &a.in_danger);
        StepStats {
            step: self.step,
            map_rate: self.map.rate(),
            mean_energy: t.energy / n,
            mean_fitness: t.fitness / n,
            min_fitness: t.min_fitness,
            max_fitness: t.max_fitness,
            mean_g_fp: t.g_fp / n,
            mean_g_col: t.g_col / n,
            deaths: self.deaths.len() as u32,
            collisions: blocked.wall + blocked.agent,
            blocked_wall: blocked.wall,
            blocked_agent: blocked.agent,
            in_danger: t.in_danger,
            food_visits,
            new_points: self.sensing.new_points.iter().sum(),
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

/// The sums, least and greatest of the agents' values that a step reports,
/// in one pass. Each runs in agent order from the value `Iterator::sum` and
/// `fold` start from (−0 for a sum), so each is what its own pass would
/// give, to the bit; in one pass their chains of additions and comparisons
/// overlap instead of following each other.
struct Totals {
    energy: f64,
    fitness: f64,
    g_fp: f64,
    g_col: f64,
    min_fitness: f64,
    max_fitness: f64,
    in_danger: u32,
}

impl Totals {
    fn of(energy: &[f64], fitness: &[f64], g_fp: &[f64], g_col: &[f64], danger: &[bool]) -> Self {
        let mut t = Self {
            energy: -0.0,
            fitness: -0.0,
            g_fp: -0.0,
            g_col: -0.0,
            min_fitness: f64::INFINITY,
            max_fitness: f64::NEG_INFINITY,
            in_danger: 0,
        };
        let values = (energy.iter().zip(fitness))
            .zip(g_fp.iter().zip(g_col))
            .zip(danger);
        for (((&e, &f), (&g_fp, &g_col)), &danger) in values {
            t.energy += e;
            t.fitness += f;
            t.g_fp += g_fp;
            t.g_col += g_col;
            // Compares, not f64::min and max, which may give either zero
            // of a tie between +0 and -0 (and did differ between two
            // builds): the first of equals stays, on every target.
            t.min_fitness = if f < t.min_fitness { f } else { t.min_fitness };
            t.max_fitness = if f > t.max_fitness { f } else { t.max_fitness };
            t.in_danger += u32::from(danger);
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A value, now and then a signed zero or an infinity.
    fn value() -> impl Strategy<Value = f64> {
        prop_oneof![
            8 => -1e6f64..1e6,
            1 => Just(-0.0),
            1 => Just(0.0),
            1 => Just(f64::NEG_INFINITY),
        ]
    }

    proptest! {
        /// One pass gives each total to the bit as a pass of its own does.
        #[test]
        fn totals_equal_separate_passes(
            rows in prop::collection::vec((value(), value(), value(), value(), any::<bool>()), 0..40),
        ) {
            let col = |k: usize| -> Vec<f64> {
                rows.iter().map(|r| [r.0, r.1, r.2, r.3][k]).collect()
            };
            let (e, f, gf, gc) = (col(0), col(1), col(2), col(3));
            let danger: Vec<bool> = rows.iter().map(|r| r.4).collect();
            let t = Totals::of(&e, &f, &gf, &gc, &danger);
            let sum = |v: &[f64]| v.iter().sum::<f64>().to_bits();
            prop_assert_eq!(t.energy.to_bits(), sum(&e));
            prop_assert_eq!(t.fitness.to_bits(), sum(&f));
            prop_assert_eq!(t.g_fp.to_bits(), sum(&gf));
            prop_assert_eq!(t.g_col.to_bits(), sum(&gc));
            // The first of equal values (as +0 and -0 are): see Totals::of.
            let min = f.iter().copied().fold(f64::INFINITY, |m, x| if x < m { x } else { m });
            let max = f.iter().copied().fold(f64::NEG_INFINITY, |m, x| if x > m { x } else { m });
            prop_assert_eq!(t.min_fitness.to_bits(), min.to_bits());
            prop_assert_eq!(t.max_fitness.to_bits(), max.to_bits());
            prop_assert_eq!(t.in_danger as usize, danger.iter().filter(|&&d| d).count());
        }
    }
}
