//! The verdicts' arithmetic: orders between the three conditions, and each
//! claim's margin, its signed distance to the threshold in units of a
//! typical difference (≥ 0 where the claim holds), which optimizers climb
//! between whole claims.

/// `v[i]` below every other, and by how much (in units of `unit`).
pub fn lowest(v: [f64; 3], i: usize, unit: f64) -> (bool, f64) {
    let others = (0..3).filter(|&j| j != i).map(|j| v[j]);
    let next = others.fold(f64::INFINITY, f64::min);
    (v[i] < next, gap(next, v[i], unit))
}

/// `v[i]` above every other, and by how much.
pub fn highest(v: [f64; 3], i: usize, unit: f64) -> (bool, f64) {
    let next = (0..3)
        .filter(|&j| j != i)
        .map(|j| v[j])
        .fold(f64::NEG_INFINITY, f64::max);
    (v[i] > next, gap(v[i], next, unit))
}

/// (a − b) / unit, clamped to ±1000, with "never" (∞) read as twice the
/// run's length by the caller's capping; equal infinities give 0, and a
/// quantity that could not be measured (NaN, e.g. a run too short to have
/// a second half) the worst margin, never a good one.
pub fn gap(a: f64, b: f64, unit: f64) -> f64 {
    if a == b {
        return 0.0;
    }
    let g = (a - b) / unit;
    if g.is_nan() { -1e3 } else { g.clamp(-1e3, 1e3) }
}

/// `x` inside [lo, hi], and by how much: the lesser of its distances to
/// the two ends, each in its own unit (below `lo` in `lo_unit`, above `hi`
/// in `hi_unit`).
pub fn within(x: f64, (lo, hi): (f64, f64), (lo_unit, hi_unit): (f64, f64)) -> (bool, f64) {
    (
        (lo..=hi).contains(&x),
        gap(x, lo, lo_unit).min(gap(hi, x, hi_unit)),
    )
}

/// Both parts must hold: the verdict is their "and", the margin their
/// least, and the index of the part that sets it (the first, on a tie), so
/// that the report can give the margin in that part's unit.
pub fn all(parts: &[(bool, f64)]) -> (bool, f64, usize) {
    let mut least = (0, f64::INFINITY);
    for (i, &(_, m)) in parts.iter().enumerate() {
        if m < least.1 {
            least = (i, m);
        }
    }
    (parts.iter().all(|p| p.0), least.1, least.0)
}

/// A margin's unit as the report names it: "0.05 map rate".
pub fn unit(size: f64, what: &str) -> String {
    format!("{size} {what}")
}

/// A step that may be "never" (∞), capped at twice the run for margins.
pub fn capped(t: f64, steps: u64) -> f64 {
    t.min(2.0 * steps as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_and_margins_by_hand() {
        assert_eq!(lowest([1.0, 2.0, 3.0], 0, 1.0), (true, 1.0));
        assert_eq!(lowest([2.0, 2.0, 3.0], 0, 1.0), (false, 0.0));
        assert_eq!(highest([1.0, 4.0, 3.0], 1, 0.5), (true, 2.0));
        assert_eq!(all(&[(true, 2.0), (false, -1.0)]), (false, -1.0, 1));
        assert_eq!(
            all(&[(true, 0.5), (true, 0.5), (true, 2.0)]),
            (true, 0.5, 0)
        );
        assert_eq!(unit(0.05, "map rate"), "0.05 map rate");
        assert_eq!(unit(300.0, "steps"), "300 steps");
        let inf = f64::INFINITY;
        assert_eq!(gap(inf, inf, 1.0), 0.0);
        assert_eq!(capped(inf, 3000), 6000.0);
        assert_eq!(gap(f64::NAN, 1.0, 1.0), -1e3, "unmeasured is the worst");
        assert_eq!(all(&[(false, gap(f64::NAN, 0.0, 1.0))]), (false, -1e3, 0));
        // 8 in [5, 20]: 3 above the low end (units of 5), 12 below the high (of 10).
        assert_eq!(within(8.0, (5.0, 20.0), (5.0, 10.0)), (true, 0.6));
        assert_eq!(within(30.0, (5.0, 20.0), (5.0, 10.0)), (false, -1.0));
    }
}
