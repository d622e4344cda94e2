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
    /// Deaths per agent in the second half (steps after `mid`).
    pub deaths_late_per_agent: Band,
    /// The group's mean G_fp averaged over the second half.
    pub g_fp_late: Band,
    /// The longest stretch of steps (section 4.2's "since a certain time")
    /// over which the map rate stays within [`STALL_WIDTH`] of itself and
    /// inside [`STALL_BAND`]; 0 when it never enters the band.
    pub stall: Band,
    /// Share of the search points still unsearched at the end (1 − the
    /// final map rate): the count's scale-free reading.
    pub unsearched_share_final: Band,
    /// Copies (deaths that took a parent's gains) per founding lineage.
    pub copies_per_lineage: Band,
    /// The largest lineage's share of the agents at the end.
    pub largest_lineage: Band,
    /// Share of agent-steps with G_fp / G_col at a bound (0 or its max),
    /// first half [0] and second half [1].
    pub fp_bound: [Band; 2],
    pub col_bound: [Band; 2],
}

/// The values between which a stall of `1-plateau-stall` must stay: "almost
/// continued 0.5", read as about [0.4, 0.6].
pub const STALL_BAND: (f64, f64) = (0.4, 0.6);
/// How much the map rate may move during a stall (max − min).
pub const STALL_WIDTH: f64 = 0.05;

/// The longest run of consecutive steps during which `xs` stays inside
/// [`STALL_BAND`] and moves by at most [`STALL_WIDTH`] (its maximum minus
/// its minimum), in steps; 0 when no value lies in the band. Two monotone
/// deques keep the window's extremes, so it is linear in the run.
pub fn longest_stall(xs: &[f64]) -> usize {
    use std::collections::VecDeque;
    let (mut lo, mut hi) = (VecDeque::new(), VecDeque::new());
    let (mut start, mut best) = (0, 0);
    for (i, &x) in xs.iter().enumerate() {
        if !(STALL_BAND.0..=STALL_BAND.1).contains(&x) {
            lo.clear();
            hi.clear();
            start = i + 1;
            continue;
        }
        while lo.back().is_some_and(|&j| xs[j] >= x) {
            lo.pop_back();
        }
        lo.push_back(i);
        while hi.back().is_some_and(|&j| xs[j] <= x) {
            hi.pop_back();
        }
        hi.push_back(i);
        while xs[hi[0]] - xs[lo[0]] > STALL_WIDTH {
            start += 1;
            if lo[0] < start {
                lo.pop_front();
            }
            if hi[0] < start {
                hi.pop_front();
            }
        }
        best = best.max(i + 1 - start);
    }
    best
}

/// The share `part` of `whole`, NaN for nothing counted.
fn share(part: u64, whole: u64) -> f64 {
    if whole == 0 {
        f64::NAN
    } else {
        part as f64 / whole as f64
    }
}

fn at(xs: &[f64], step: u64) -> f64 {
    xs.get((step as usize).saturating_sub(1))
        .copied()
        .unwrap_or(f64::NAN)
}

fn over(runs: &[&RunData], f: impl Fn(&RunData) -> f64) -> Band {
    band(&runs.iter().map(|r| f(r)).collect::<Vec<_>>())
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

/// What a run's measures read of its whole series or its lineages,
/// computed once a run ([`RunData::derived`]): the bootstrap of
/// `support.rs` reads each run a thousand times.
#[derive(Clone, Copy, Debug, Default)]
pub struct Derived {
    stall: f64,
    /// [`smoothed_min`] of the mean G_fp: its step and value.
    g_fp_min: (f64, f64),
    /// The mean G_fp over the last tenth of the run.
    g_fp_last: f64,
    fitness_run: f64,
    fitness_late: f64,
    g_fp_late: f64,
    finders_soon: f64,
    lineages_final: f64,
    copies_per_lineage: f64,
    largest_lineage: f64,
}

impl Derived {
    /// The derived values of run `r`, whose steps are its series' length.
    pub fn of(r: &RunData) -> Self {
        let t = &r.trace;
        let w = Windows::of((t.map_rate.len() as u64).max(1));
        let (f, g) = (&t.mean_fitness, &t.mean_g_fp);
        let second_half = |xs: &[f64]| mean(&xs[(w.mid as usize).min(xs.len())..]);
        let l = &t.lineages;
        let founders = l.sizes().len().max(1) as f64;
        let copies = l.copies().iter().filter(|c| c.parent.is_some()).count();
        let top = l.sizes().iter().copied().max().unwrap_or(0);
        Self {
            stall: longest_stall(&t.map_rate) as f64,
            g_fp_min: smoothed_min(g),
            g_fp_last: mean(&g[g.len() - (g.len() / 10).max(1).min(g.len())..]),
            fitness_run: mean(f),
            fitness_late: second_half(f),
            g_fp_late: second_half(g),
            finders_soon: effective_number(&t.found_soon),
            lineages_final: l.surviving() as f64,
            copies_per_lineage: copies as f64 / founders,
            largest_lineage: f64::from(top) / founders,
        }
    }
}

/// The measures of one condition.
pub fn measures(c: &Condition) -> Measures {
    measures_of(&c.runs.iter().collect::<Vec<_>>())
}

/// The measures of the runs `runs` (a condition's, or a resample of them,
/// a run as often as it was drawn).
pub fn measures_of(runs: &[&RunData]) -> Measures {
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
        fitness_run: over(runs, |r| r.derived().fitness_run),
        fitness_late: over(runs, |r| r.derived().fitness_late),
        deaths_per_agent: over(runs, |r| {
            r.outcome.totals.deaths as f64 / r.agents.max(1) as f64
        }),
        energy_final: over(runs, |r| r.outcome.final_metrics.mean_energy),
        g_fp_early_change: over(runs, |r| {
            at(&r.trace.mean_g_fp, w.early) - r.trace.initial_g_fp
        }),
        food_early: over(runs, |r| r.trace.food_early),
        g_fp_min_step: over(runs, |r| r.derived().g_fp_min.0),
        g_fp_rise: over(runs, |r| {
            let d = r.derived();
            d.g_fp_last - d.g_fp_min.1
        }),
        start_first: over(runs, |r| {
            r.trace.near_start_early - at(&r.trace.map_rate, w.early)
        }),
        near_start_t90: over(runs, |r| never(r.trace.near_start_t90)),
        finders_soon: over(runs, |r| r.derived().finders_soon),
        largest_late: over(runs, |r| r.trace.largest_late),
        nearest_late: over(runs, |r| r.trace.nearest_late),
        wall_late: over(runs, |r| r.trace.wall_late),
        lineages_final: over(runs, |r| r.derived().lineages_final),
        deaths_late_per_agent: over(runs, |r| {
            r.trace.deaths_late as f64 / r.agents.max(1) as f64
        }),
        g_fp_late: over(runs, |r| r.derived().g_fp_late),
        stall: over(runs, |r| r.derived().stall),
        unsearched_share_final: over(runs, |r| 1.0 - at(&r.trace.map_rate, steps)),
        copies_per_lineage: over(runs, |r| r.derived().copies_per_lineage),
        largest_lineage: over(runs, |r| r.derived().largest_lineage),
        fp_bound: [0, 1]
            .map(|h| over(runs, |r| share(r.trace.fp_bound[h], r.trace.agent_steps[h]))),
        col_bound: [0, 1].map(|h| {
            over(runs, |r| {
                share(r.trace.col_bound[h], r.trace.agent_steps[h])
            })
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_longest_stall_by_hand() {
        // 0.30 (out of the band), then 0.41, 0.43, 0.44, 0.47: from 0.41 to
        // 0.44 is 0.03 (three steps), 0.43 to 0.47 0.04; 0.41 to 0.47 is too
        // wide. Then 0.5 for five steps: the longest, with the 0.47 before.
        let xs = [0.30, 0.41, 0.43, 0.44, 0.47, 0.5, 0.5, 0.5, 0.5, 0.5, 0.7];
        assert_eq!(longest_stall(&xs), 6, "0.47 and five steps at 0.5");
        assert_eq!(longest_stall(&[0.30, 0.41, 0.43, 0.44, 0.47]), 3);
        assert_eq!(longest_stall(&[0.1, 0.9]), 0, "never in the band");
        assert_eq!(longest_stall(&[]), 0);
        // A dip out of the band breaks a stall; a rise inside it does not
        // until the window is wider than 0.05.
        assert_eq!(longest_stall(&[0.5, 0.5, 0.7, 0.5, 0.5, 0.5]), 3);
        assert_eq!(longest_stall(&[0.45, 0.5, 0.54, 0.52, 0.5]), 4);
    }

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
