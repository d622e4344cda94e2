//! What the reproduction keeps of one run, gathered as it goes: the series
//! the plots draw, and the few quantities the narrated claims of section
//! 4.2 read (early food visits, which walls were mapped first, who found
//! new points, how the agents grouped late in the run).

use marsim_core::record::grouping::grouping;
use marsim_core::record::lineage::Lineages;
use marsim_core::{StepStats, World};

/// Late in the run, the grouping is sampled every this many steps.
pub const GROUP_EVERY: u64 = 10;

/// Every agent's G_fp and G_col are kept every this many steps, for the
/// model-health band plot (median and quartiles across agents and seeds).
pub const GAINS_EVERY: u64 = 10;

/// Two agents belong to one group when their centres are within this many
/// body radii (three body diameters), whatever the reading or D_c.
pub const GROUP_LINK_RADII: f64 = 6.0;

/// The steps at which the claims read the run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Windows {
    /// "Immediately after starting": steps / 10.
    pub early: u64,
    /// "Soon": steps / 5.
    pub soon: u64,
    /// The second half starts after this step: steps / 2.
    pub mid: u64,
    /// The run's length.
    pub steps: u64,
}

impl Windows {
    /// The windows of a run of `steps` steps.
    pub fn of(steps: u64) -> Self {
        Self {
            early: (steps / 10).max(1),
            soon: (steps / 5).max(1),
            mid: (steps / 2).max(1),
            steps,
        }
    }
}

/// One run, as the reproduction keeps it.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Map creation rate after each step (index 0 = after step 1).
    pub map_rate: Vec<f64>,
    /// The group's mean fitness after each step.
    pub mean_fitness: Vec<f64>,
    /// The group's mean food point gain after each step.
    pub mean_g_fp: Vec<f64>,
    /// G_fp at the start (Table 1).
    pub initial_g_fp: f64,
    /// Food visits over steps 1…early, per agent.
    pub food_early: f64,
    /// Share of the points near the start region searched by step `early`
    /// (NaN when no wall is near it).
    pub near_start_early: f64,
    /// First step by which 90 % of the points near the start region were
    /// searched (`None`: never).
    pub near_start_t90: Option<u64>,
    /// New points credited to each agent over steps 1…soon.
    pub found_soon: Vec<u64>,
    /// Over the second half: the mean share of agents in the largest group,
    /// the mean nearest-neighbour distance, and moves blocked by walls per
    /// agent-step.
    pub largest_late: f64,
    pub nearest_late: f64,
    pub wall_late: f64,
    /// Unsearched points after the last step.
    pub unsearched_final: u32,
    /// The founding lineages (section 3.3's copies), as of the last step.
    pub lineages: Lineages,
    /// Deaths in the second half of the run (steps after `mid`).
    pub deaths_late: u64,
    /// Agent-steps with G_fp at a bound (0 or G_fpmax), with G_col at one
    /// (0 or G_colmax), and in all, in the first half [0] and second [1].
    pub fp_bound: [u64; 2],
    pub col_bound: [u64; 2],
    pub agent_steps: [u64; 2],
    /// Every agent's G_fp and G_col at steps GAINS_EVERY, 2·GAINS_EVERY, …
    /// (one run of `agents` values a sample).
    pub g_fp_samples: Vec<f32>,
    pub g_col_samples: Vec<f32>,
    windows: Option<Windows>,
    near_start: Vec<u32>,
    samples: u64,
    late_steps: u64,
}

impl Trace {
    /// Starts the trace of `world` (at any step before its last: the
    /// quantities it sets up are the layout's and the population's).
    pub fn start(world: &World) -> Self {
        let cfg = world.config();
        let n = world.agents().len();
        // A point is "near the initial position" when it lies within the
        // start region's mean side of the region: a distance of the layout
        // alone, the same whatever the sensors. (A first version used the
        // sonar's reach, which leaves no wall near the start of the default
        // field and made the measure vacuous.)
        let (lo, hi) = world.arena().clip(&cfg.field.start_region);
        let reach = 0.5 * ((hi.x - lo.x) + (hi.y - lo.y));
        let near_start = world
            .map()
            .points()
            .iter()
            .enumerate()
            .filter(|(_, q)| {
                (lo - **q)
                    .max(**q - hi)
                    .max(marsim_core::model::geometry::Vec2::ZERO)
                    .length()
                    <= reach
            })
            .map(|(k, _)| k as u32)
            .collect();
        let steps = cfg.run.steps as usize;
        Self {
            map_rate: Vec::with_capacity(steps),
            mean_fitness: Vec::with_capacity(steps),
            mean_g_fp: Vec::with_capacity(steps),
            initial_g_fp: cfg.learning.g_fp,
            found_soon: vec![0; n],
            windows: Some(Windows::of(cfg.run.steps)),
            near_start,
            lineages: Lineages::new(n),
            ..Self::default()
        }
    }

    /// Takes in step `s`, just done by `world`.
    pub fn update(&mut self, s: &StepStats, world: &World) {
        let Some(w) = self.windows else { return };
        self.lineages.record(world.deaths());
        let n = world.agents().len().max(1) as f64;
        self.map_rate.push(s.map_rate);
        self.gains(s.step, w, world);
        if s.step > w.mid {
            self.deaths_late += u64::from(s.deaths);
        }
        self.mean_fitness.push(s.mean_fitness);
        self.mean_g_fp.push(s.mean_g_fp);
        self.unsearched_final = s.unsearched_points;
        if s.step <= w.early {
            self.food_early += f64::from(s.food_visits) / n;
        }
        if s.step <= w.soon {
            for (count, &n) in self.found_soon.iter_mut().zip(world.new_points()) {
                *count += u64::from(n);
            }
        }
        let near = self.near_start_share(world);
        if s.step == w.early {
            self.near_start_early = near;
        }
        if self.near_start_t90.is_none() && near >= 0.9 {
            self.near_start_t90 = Some(s.step);
        }
        if s.step > w.mid {
            self.late_steps += 1;
            self.wall_late += f64::from(s.blocked_wall) / n;
            if s.step % GROUP_EVERY == 0 {
                let cfg = world.config();
                let link = GROUP_LINK_RADII * cfg.agents.radius;
                let g = grouping(&world.agents().pos, cfg.field.width, cfg.field.height, link);
                self.samples += 1;
                self.largest_late += g.largest as f64 / n;
                self.nearest_late += g.mean_nearest;
            }
        }
        if s.step == w.steps {
            self.finish();
        }
    }

    /// Counts the agents whose gains sit at a bound this step, and keeps
    /// every agent's gains at the sampled steps.
    fn gains(&mut self, step: u64, w: Windows, world: &World) {
        let (a, l) = (world.agents(), &world.config().learning);
        let half = usize::from(step > w.mid);
        let at_bound = |g: &[f64], max: f64| g.iter().filter(|&&x| x <= 0.0 || x >= max).count();
        self.fp_bound[half] += at_bound(&a.g_fp, l.g_fpmax) as u64;
        self.col_bound[half] += at_bound(&a.g_col, l.g_colmax) as u64;
        self.agent_steps[half] += a.g_fp.len() as u64;
        if step % GAINS_EVERY == 0 {
            self.g_fp_samples.extend(a.g_fp.iter().map(|&g| g as f32));
            self.g_col_samples.extend(a.g_col.iter().map(|&g| g as f32));
        }
    }

    /// The share of the walls near the start searched so far; NaN (not
    /// measurable, so the claim reading it fails) when there are none.
    fn near_start_share(&self, world: &World) -> f64 {
        if self.near_start.is_empty() {
            return f64::NAN;
        }
        let searched = world.map().searched();
        let done = self
            .near_start
            .iter()
            .filter(|&&k| searched[k as usize])
            .count();
        done as f64 / self.near_start.len() as f64
    }

    /// Turns the late sums into means.
    fn finish(&mut self) {
        let per = |sum: f64, n: u64| if n == 0 { f64::NAN } else { sum / n as f64 };
        self.wall_late = per(self.wall_late, self.late_steps);
        self.largest_late = per(self.largest_late, self.samples);
        self.nearest_late = per(self.nearest_late, self.samples);
    }
}

/// The effective number of agents sharing `counts` (inverse Simpson index,
/// 1 / Σ pᵢ²): n when all found alike, 1 when one found everything, 0 when
/// nobody found anything.
pub fn effective_number(counts: &[u64]) -> f64 {
    let total: u64 = counts.iter().sum();
    if total == 0 {
        return 0.0;
    }
    let t = total as f64;
    1.0 / counts.iter().map(|&c| (c as f64 / t).powi(2)).sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn effective_number_by_hand() {
        assert_eq!(effective_number(&[3, 3, 3, 3]), 4.0);
        assert_eq!(effective_number(&[0, 7, 0]), 1.0);
        assert_eq!(effective_number(&[0, 0]), 0.0);
        // Shares 1/2, 1/4, 1/4: 1 / (1/4 + 1/16 + 1/16) = 8/3.
        assert!((effective_number(&[2, 1, 1]) - 8.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn windows_by_hand() {
        let w = Windows::of(3000);
        assert_eq!((w.early, w.soon, w.mid, w.steps), (300, 600, 1500, 3000));
        assert_eq!(Windows::of(5).early, 1);
    }
}
