//! Each claim's seed-bootstrap support (issue 34; MODEL.md, "Reproduction
//! and calibration"): the share of [`RESAMPLES`] resamples of the seeds in
//! which the claim holds. A verdict then shows how firm it is: a claim that
//! holds on the seeds run but fails on a third of their resamples is a near
//! miss, not a flat yes.
//!
//! A resample draws n seed indices with replacement from the n run, and the
//! same indices for all three conditions: run k of every condition uses the
//! seed derived from (master seed, k), so the comparisons between conditions
//! stay paired, as the claims read them. The measures and every claim's
//! test are those of the report, unchanged, on the resampled runs. The
//! draws come from a ChaCha8 stream seeded by the master seed, drawn in
//! order before any is evaluated, so the support is the same on any number
//! of threads.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use super::measures::measures_of;
use super::{Condition, claims};

/// Resamples of the seeds behind each support.
pub const RESAMPLES: usize = 1000;

/// The support from which the headline counts a claim that holds as
/// holding firmly.
pub const FIRM: f64 = 0.9;

/// The resampler's ChaCha8 stream, apart from the runs' own.
const STREAM: u64 = 0xb0_07_57_a9;

/// Per claim, in [`claims`]' order, the share of the resamples of the
/// seeds of conditions #1–#3 in which it holds (empty for other than three).
pub fn support(conds: &[Condition], master_seed: u64) -> Vec<f64> {
    let Ok(conds) = <&[Condition; 3]>::try_from(conds) else {
        return Vec::new();
    };
    let n = conds.iter().map(|c| c.runs.len()).min().unwrap_or(0);
    shares(n, master_seed, RESAMPLES, |draw| {
        let m = conds.each_ref().map(|c| {
            let runs: Vec<_> = draw.iter().map(|&k| &c.runs[k]).collect();
            measures_of(&runs)
        });
        claims(&m).iter().map(|c| c.holds).collect()
    })
}

/// For `resamples` draws of `n` indices in 0..n with replacement (from
/// ChaCha8 seeded by `seed`), the share of draws in which each verdict
/// `holds(draw)` returns is true; empty when there is nothing to draw.
fn shares(
    n: usize,
    seed: u64,
    resamples: usize,
    holds: impl Fn(&[usize]) -> Vec<bool> + Sync,
) -> Vec<f64> {
    if n == 0 || resamples == 0 {
        return Vec::new();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(STREAM);
    let draws: Vec<Vec<usize>> = (0..resamples)
        .map(|_| (0..n).map(|_| rng.random_range(0..n)).collect())
        .collect();
    let verdicts: Vec<Vec<bool>> = draws.par_iter().map(|d| holds(d)).collect();
    let claims = verdicts.first().map_or(0, Vec::len);
    (0..claims)
        .map(|j| verdicts.iter().filter(|v| v[j]).count() as f64 / resamples as f64)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_verdict_true_on_every_draw_has_support_one_and_false_zero() {
        let s = shares(7, 1, 200, |_| vec![true, false]);
        assert_eq!(s, vec![1.0, 0.0]);
    }

    #[test]
    fn the_share_of_draws_holding_seed_0_is_near_one_minus_one_less_one_over_n_to_the_n() {
        // P(index 0 drawn at least once in n draws) = 1 − (1 − 1/n)ⁿ: for
        // n = 10, 0.6513. With 4000 resamples the share's standard error is
        // 0.0075; 0.03 is four of them.
        let s = shares(10, 3, 4000, |d| vec![d.contains(&0)]);
        let p = 1.0 - 0.9f64.powi(10);
        assert!((s[0] - p).abs() < 0.03, "{} against {p}", s[0]);
    }

    #[test]
    fn a_median_threshold_by_hand() {
        // Values 0..9 over ten seeds; "the median ≥ 4.5" holds on the seeds
        // themselves (median 4.5) and on about half of the resamples.
        let v: Vec<f64> = (0..10).map(f64::from).collect();
        let median = |d: &[usize]| {
            let mut x: Vec<f64> = d.iter().map(|&k| v[k]).collect();
            x.sort_by(f64::total_cmp);
            0.5 * (x[4] + x[5])
        };
        let s = shares(10, 5, 2000, |d| vec![median(d) >= 4.5]);
        assert!((0.4..0.7).contains(&s[0]), "{}", s[0]);
    }

    #[test]
    fn the_same_seed_gives_the_same_support_on_any_thread_count() {
        let f = |d: &[usize]| vec![d.iter().sum::<usize>() % 3 == 0];
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| shares(9, 11, 300, f));
        let two = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(|| shares(9, 11, 300, f));
        assert_eq!(one, two);
        assert_ne!(shares(9, 11, 300, f), shares(9, 12, 300, f));
    }
}
