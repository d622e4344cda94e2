//! What was measured for each initial condition across its seeds: the
//! medians and quartiles that the claims of `claims.rs` read, from the
//! runs' traces (`trace.rs`).

use super::stats::{Band, band};
use super::trace::{Windows, effective_number};
use super::{Condition, RunData};

/// What was measured for one condition, across its seeds.
#[derive(Clone, Debug)]
pub struct Measures {
    pub seeds: usize,
    /// The steps at which the claims read the runs.
    pub windows: Windows,
    pub map_early: Band,
    pub map_soon: Band,
    pub map_mid: Band,
    pub map_final: Band,
    /// Map rate gained over the second half of the run.
    pub late_gain: Band,
    /// Search points still unsearched at the end.
    pub unsearched_final: Band,
    /// First step with map rate ≥ 0.9 (infinite when never reached).
    pub t90: Band,
    /// Seeds whose map rate reached 0.9.
    pub reached_90: usize,
    pub fitness_final: Band,
    /// Mean fitness averaged over all steps.
    pub fitness_run: Band,
    /// Mean fitness averaged over the second half of the run.
    pub fitness_late: Band,
    /// Deaths over the run per agent.
    pub deaths_per_agent: Band,
    pub energy_final: Band,
    /// Mean G_fp at step `early` minus its initial value.
    pub g_fp_early_change: Band,
    /// Food visits per agent over steps 1…early.
    pub food_early: Band,
    /// Step of the smoothed mean G_fp's minimum.
    pub g_fp_min_step: Band,
    /// Mean G_fp over the last tenth of the run minus that minimum.
    pub g_fp_rise: Band,
    /// Share of the walls near the start searched by step `early`, minus the
    /// map rate then: positive when the start's walls were mapped first.
    pub start_first: Band,
    /// First step with 90 % of the walls near the start searched (∞: never).
    pub near_start_t90: Band,
    /// Effective number of agents finding new points over steps 1…soon.
    pub finders_soon: Band,
    /// Second half: share of agents in the largest group.
    pub largest_late: Band,
    /// Second half: mean distance to the nearest agent.
    pub nearest_late: Band,
    /// Second half: moves blocked by walls per agent-step.
    pub wall_late: Band,
    /// Founding lineages with an agent left at the end.
    pub lineages_final: Band,
}

fn at(xs: &[f64], step: u64) -> f64 {
    xs.get((step as usize).saturating_sub(1))
        .copied()
        .unwrap_or(f64::NAN)
}

fn over(runs: &[RunData], f: impl Fn(&RunData) -> f64) -> Band {
    band(&runs.iter().map(f).collect::<Vec<_>>())
}

fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len().max(1) as f64
}

/// Half-width of the moving average that smooths G_fp before its minimum
/// is taken, in steps.
const SMOOTH: usize = 25;

/// The first step at which the centred moving average of `xs` (half-width
/// [`SMOOTH`]) is lowest, and that lowest value.
fn smoothed_min(xs: &[f64]) -> (f64, f64) {
    let n = xs.len();
    let mut prefix = vec![0.0; n + 1];
    for (i, x) in xs.iter().enumerate() {
        prefix[i + 1] = prefix[i] + x;
    }
    let mut best = (f64::NAN, f64::INFINITY);
    for i in 0..n {
        let (lo, hi) = (i.saturating_sub(SMOOTH), (i + SMOOTH + 1).min(n));
        let m = (prefix[hi] - prefix[lo]) / (hi - lo) as f64;
        if m < best.1 {
            best = ((i + 1) as f64, m);
        }
    }
    best
}

/// The measures of one condition.
pub fn measures(c: &Condition) -> Measures {
    let runs = &c.runs;
    let steps = runs.first().map_or(0, |r| r.trace.map_rate.len()) as u64;
    let w = Windows::of(steps.max(1));
    let never = |s: Option<u64>| s.map_or(f64::INFINITY, |s| s as f64);
    Measures {
        seeds: runs.len(),
        windows: w,
        map_early: over(runs, |r| at(&r.trace.map_rate, w.early)),
        map_soon: over(runs, |r| at(&r.trace.map_rate, w.soon)),
        map_mid: over(runs, |r| at(&r.trace.map_rate, w.mid)),
        map_final: over(runs, |r| at(&r.trace.map_rate, steps)),
        late_gain: over(runs, |r| {
            at(&r.trace.map_rate, steps) - at(&r.trace.map_rate, w.mid)
        }),
        unsearched_final: over(runs, |r| f64::from(r.trace.unsearched_final)),
        t90: over(runs, |r| never(r.outcome.first_step_reaching.map_rate_0_9)),
        reached_90: runs
            .iter()
            .filter(|r| r.outcome.first_step_reaching.map_rate_0_9.is_some())
            .count(),
        fitness_final: over(runs, |r| at(&r.trace.mean_fitness, steps)),
        fitness_run: over(runs, |r| mean(&r.trace.mean_fitness)),
        fitness_late: over(runs, |r| {
            let f = &r.trace.mean_fitness;
            mean(&f[(w.mid as usize).min(f.len())..])
        }),
        deaths_per_agent: over(runs, |r| {
            r.outcome.totals.deaths as f64 / r.agents.max(1) as f64
        }),
        energy_final: over(runs, |r| r.outcome.final_metrics.mean_energy),
        g_fp_early_change: over(runs, |r| {
            at(&r.trace.mean_g_fp, w.early) - r.trace.initial_g_fp
        }),
        food_early: over(runs, |r| r.trace.food_early),
        g_fp_min_step: over(runs, |r| smoothed_min(&r.trace.mean_g_fp).0),
        g_fp_rise: over(runs, |r| {
            let g = &r.trace.mean_g_fp;
            let last = &g[g.len() - (g.len() / 10).max(1).min(g.len())..];
            mean(last) - smoothed_min(g).1
        }),
        start_first: over(runs, |r| {
            r.trace.near_start_early - at(&r.trace.map_rate, w.early)
        }),
        near_start_t90: over(runs, |r| never(r.trace.near_start_t90)),
        finders_soon: over(runs, |r| effective_number(&r.trace.found_soon)),
        largest_late: over(runs, |r| r.trace.largest_late),
        nearest_late: over(runs, |r| r.trace.nearest_late),
        wall_late: over(runs, |r| r.trace.wall_late),
        lineages_final: over(runs, |r| r.trace.lineages.surviving() as f64),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_smoothed_minimum_by_hand() {
        // A V with its bottom after step 51: the centred mean is lowest there.
        let g: Vec<f64> = (0..200).map(|i| (i as f64 - 50.0).abs()).collect();
        let (step, low) = smoothed_min(&g);
        assert_eq!(step, 51.0);
        // Mean of |−25…25| = 2·(1 + … + 25)/51 = 650/51.
        assert!((low - 650.0 / 51.0).abs() < 1e-12);
    }
}
