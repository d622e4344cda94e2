//! Collision avoidance by simplified fuzzy reasoning (section 3.1, Figure 3).
//!
//! The paper's rule table (Figure 3) is lost; `MODEL.md` documents ours, kept
//! as data in the configuration (`[collision]`). Inputs: the distance D_r to
//! the nearest agent, in units of D_c, and its bearing. Each input has a
//! triangular partition (memberships sum to one). Simplified fuzzy reasoning:
//! singleton consequents, rule strength = product of the memberships, output =
//! strength-weighted average of the singletons.

use crate::config::CollisionConfig;
use std::f64::consts::TAU;

/// The rule base in radians, ready for inference.
#[derive(Clone, Debug, PartialEq)]
pub struct RuleBase {
    distance_peaks: Vec<f64>,
    direction_peaks: Vec<f64>,
    /// Row-major `[distance term][direction term]`, radians.
    rules: Vec<f64>,
    /// Per distance interval i, `peaks[i + 1] − peaks[i]`: the divisor of
    /// [`linear_memberships`]' μ, worked out once.
    distance_spans: Vec<f64>,
    /// Per direction peak i, [`circular_memberships`]' next peak j, its
    /// angle as the interval from i reads it (a turn added where it wraps)
    /// and the interval's width: the same operations, worked out once.
    direction_next: Vec<(usize, f64, f64)>,
}

/// A rule that fired: (distance term, direction term, strength).
pub type Firing = (u8, u8, f64);

/// The output of one inference.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Inference {
    /// ΔS_col, radians (positive = turn left).
    pub angle: f64,
    /// Up to four rules with non-zero strength (a partition fires at most
    /// two terms per input); unused slots have strength 0.
    pub fired: [Firing; 4],
}

impl RuleBase {
    /// The rule base of a validated `[collision]` table.
    pub fn new(c: &CollisionConfig) -> Self {
        let distance_peaks = c.distance_peaks.clone();
        let direction_peaks: Vec<f64> = c
            .direction_peaks_deg
            .iter()
            .map(|d| d.to_radians())
            .collect();
        let distance_spans = distance_peaks.windows(2).map(|w| w[1] - w[0]).collect();
        let n = direction_peaks.len();
        let direction_next = (0..n)
            .map(|i| {
                let j = if i + 1 == n { 0 } else { i + 1 };
                let (lo, mut hi) = (direction_peaks[i], direction_peaks[j]);
                if hi <= lo {
                    hi += TAU;
                }
                (j, hi, hi - lo)
            })
            .collect();
        Self {
            distance_peaks,
            direction_peaks,
            rules: c.rules.iter().flatten().map(|d| d.to_radians()).collect(),
            distance_spans,
            direction_next,
        }
    }

    /// ΔS_col for the nearest agent at `distance` (units of D_c) and
    /// `bearing` (radians in (−π, π], positive to the left), with the rules
    /// that fired.
    pub fn infer(&self, distance: f64, bearing: f64) -> Inference {
        let mut out = Inference::default();
        // At most 2 × 2 rules fire: one slot each, in the order they fire.
        let mut slots = out.fired.iter_mut();
        out.angle = self.reason(distance, bearing, |di, ki, w| {
            if let Some(slot) = slots.next() {
                *slot = (di as u8, ki as u8, w);
            }
        });
        out
    }

    /// [`RuleBase::infer`]'s angle alone (what the agent steers by; the
    /// rules that fired are for the inspector), to the bit.
    #[inline(always)]
    pub fn angle(&self, distance: f64, bearing: f64) -> f64 {
        self.reason(distance, bearing, |_, _, _| {})
    }

    /// The inference: each rule that fires (distance term, direction term,
    /// strength) is passed to `fired` in turn; returns ΔS_col.
    #[inline(always)]
    fn reason(&self, distance: f64, bearing: f64, mut fired: impl FnMut(usize, usize, f64)) -> f64 {
        let [d0, d1] = self.distance_memberships(distance);
        let [k0, k1] = self.direction_memberships(bearing);
        let cols = self.direction_peaks.len();
        let (mut num, mut den) = (0.0, 0.0);
        // The (at most) four rules in the order of the table's rows and
        // columns as the partitions name them, spelt out, so that no loop
        // runs over the pairs. Each adds its terms only if it fires (both
        // memberships above 0), and otherwise adds +0, without a jump:
        // neither sum is ever −0 (each starts at +0, and x + y is −0 only
        // for x = −0), so adding ±0 (a rule is finite) changes no bit.
        let mut rule = |(di, dm): (usize, f64), (ki, km): (usize, f64)| {
            let on = (dm > 0.0) & (km > 0.0);
            let w = if on { dm * km } else { 0.0 };
            num += w * self.rules[di * cols + ki];
            den += w;
            if on {
                fired(di, ki, w);
            }
        };
        rule(d0, k0);
        rule(d0, k1);
        rule(d1, k0);
        rule(d1, k1);
        if den > 0.0 { num / den } else { 0.0 }
    }

    /// [`linear_memberships`] of the distance peaks, to the bit, with the
    /// interval found by counting (for a NaN, the last, as there) and its
    /// width read from [`RuleBase::distance_spans`]; of one peak, its term
    /// alone, a NaN's too.
    #[inline(always)]
    fn distance_memberships(&self, x: f64) -> [(usize, f64); 2] {
        let peaks = &self.distance_peaks;
        let last = peaks.len() - 1;
        // One peak: its term alone (the plain partition's, but for a NaN,
        // where that one fails).
        if x <= peaks[0] || last == 0 {
            return [(0, 1.0), (0, 0.0)];
        }
        if x >= peaks[last] {
            return [(last, 1.0), (last, 0.0)];
        }
        // The first interval whose upper peak lies above x: the last but
        // those inner peaks above it.
        let inner = &peaks[1..last];
        let above = match <&[f64; 1]>::try_from(inner) {
            // The default three peaks, one inner.
            Ok(&[p]) => usize::from(x < p),
            Err(_) => inner.iter().map(|&p| usize::from(x < p)).sum::<usize>(),
        };
        let i = last - 1 - above;
        let mu = (peaks[i + 1] - x) / self.distance_spans[i];
        [(i, mu), (i + 1, 1.0 - mu)]
    }

    /// [`circular_memberships`] of the direction peaks, to the bit, the
    /// next peak and the interval's width read from
    /// [`RuleBase::direction_next`].
    #[inline(always)]
    fn direction_memberships(&self, a: f64) -> [(usize, f64); 2] {
        let peaks = &self.direction_peaks;
        let n = peaks.len();
        if n == 1 {
            return [(0, 1.0), (0, 0.0)];
        }
        // None at or below: the last peak.
        let i = peaks_at_or_below(peaks, a).wrapping_sub(1).min(n - 1);
        let (j, hi, span) = self.direction_next[i];
        let lo = peaks[i];
        let x = if a < lo { a + TAU } else { a };
        let mu = ((hi - x) / span).clamp(0.0, 1.0);
        [(i, mu), (j, 1.0 - mu)]
    }
}

/// Memberships of `x` in triangles peaking at `peaks` (increasing), with
/// shoulders below the first and above the last: at most two are non-zero.
#[inline(always)]
pub fn linear_memberships(peaks: &[f64], x: f64) -> [(usize, f64); 2] {
    let last = peaks.len() - 1;
    if x <= peaks[0] {
        return [(0, 1.0), (0, 0.0)];
    }
    if x >= peaks[last] {
        return [(last, 1.0), (last, 0.0)];
    }
    let i = peaks.windows(2).position(|w| x < w[1]).unwrap_or(last - 1);
    let mu = (peaks[i + 1] - x) / (peaks[i + 1] - peaks[i]);
    [(i, mu), (i + 1, 1.0 - mu)]
}

/// Memberships of angle `a` in triangles on the circle peaking at `peaks`
/// (radians, increasing, in (−π, π]); neighbours wrap around.
#[inline(always)]
pub fn circular_memberships(peaks: &[f64], a: f64) -> [(usize, f64); 2] {
    let n = peaks.len();
    if n == 1 {
        return [(0, 1.0), (0, 0.0)];
    }
    // The peak at or before `a`, going round the circle: the last of
    // those at or below `a`, which, the peaks increasing, are the first
    // so many (counted without a branch; none: the last peak).
    let i = peaks_at_or_below(peaks, a).checked_sub(1).unwrap_or(n - 1);
    let j = if i + 1 == n { 0 } else { i + 1 };
    let lo = peaks[i];
    let mut hi = peaks[j];
    let mut x = a;
    if hi <= lo {
        hi += TAU;
    }
    if x < lo {
        x += TAU;
    }
    let mu = ((hi - x) / (hi - lo)).clamp(0.0, 1.0);
    [(i, mu), (j, 1.0 - mu)]
}

/// How many of `peaks` lie at or below `a`: counted without a branch,
/// the default four unrolled.
#[inline(always)]
fn peaks_at_or_below(peaks: &[f64], a: f64) -> usize {
    let count = |peaks: &[f64]| peaks.iter().map(|&p| usize::from(p <= a)).sum::<usize>();
    match <&[f64; 4]>::try_from(peaks) {
        Ok(four) => count(four),
        Err(_) => count(peaks),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn deg(x: f64) -> f64 {
        x.to_radians()
    }

    #[test]
    fn memberships_partition() {
        assert_eq!(
            linear_memberships(&[0.0, 1.0, 2.0], 0.25),
            [(0, 0.75), (1, 0.25)]
        );
        assert_eq!(linear_memberships(&[0.0, 1.0, 2.0], 5.0)[0], (2, 1.0));
        let peaks = [deg(-90.0), 0.0, deg(90.0), deg(180.0)];
        let m = circular_memberships(&peaks, deg(30.0));
        assert_eq!((m[0].0, m[1].0), (1, 2));
        assert!((m[0].1 - 2.0 / 3.0).abs() < 1e-12);
        // Between 180° and −90° (through the back, wrapping).
        let m = circular_memberships(&peaks, deg(-135.0));
        assert_eq!((m[0].0, m[1].0), (3, 0));
        assert!((m[0].1 - 0.5).abs() < 1e-12);
    }

    #[test]
    fn default_rules_turn_away() {
        let rb = RuleBase::new(&crate::config::pre_calibration().collision);
        // Nearest agent at 0.5·D_c, 30° to the left: near 0.5 / mid 0.5,
        // front 2/3 / left 1/3. Output = Σ w·y with the default table:
        // near: front −60, left −45; mid: front −30, left −20 (degrees).
        let inf = rb.infer(0.5, deg(30.0));
        let expect = 0.5 * (2.0 / 3.0 * -60.0 + 1.0 / 3.0 * -45.0)
            + 0.5 * (2.0 / 3.0 * -30.0 + 1.0 / 3.0 * -20.0);
        assert!((inf.angle - deg(expect)).abs() < 1e-12);
        assert_eq!(inf.fired.iter().filter(|f| f.2 > 0.0).count(), 4);
        // On the right: turn left. Far away: no turn.
        assert!(rb.infer(0.5, deg(-60.0)).angle > 0.0);
        assert_eq!(rb.infer(2.5, deg(10.0)).angle, 0.0);
    }

    /// [`RuleBase::reason`] as it read before its memberships were worked
    /// out from tables and its rules added without a jump: the plain
    /// partitions, each rule only if it fires. The reference of the
    /// proptest below.
    fn plain_angle(rb: &RuleBase, distance: f64, bearing: f64) -> f64 {
        let [d0, d1] = linear_memberships(&rb.distance_peaks, distance);
        let [k0, k1] = circular_memberships(&rb.direction_peaks, bearing);
        let cols = rb.direction_peaks.len();
        let (mut num, mut den) = (0.0, 0.0);
        for (di, dm) in [d0, d1] {
            if dm > 0.0 {
                for (ki, km) in [k0, k1] {
                    if km > 0.0 {
                        let w = dm * km;
                        num += w * rb.rules[di * cols + ki];
                        den += w;
                    }
                }
            }
        }
        if den > 0.0 { num / den } else { 0.0 }
    }

    /// Increasing peaks from `start` by `steps`.
    fn peaks_of(start: f64, steps: &[f64]) -> Vec<f64> {
        std::iter::once(start)
            .chain(steps.iter().scan(start, |p, s| {
                *p += s;
                Some(*p)
            }))
            .collect()
    }

    /// A distance input: on, near and between the peaks, beyond both ends,
    /// and NaN.
    fn an_input(peaks: Vec<f64>) -> impl Strategy<Value = f64> {
        let last = peaks[peaks.len() - 1];
        prop_oneof![
            (peaks[0] - 1.0)..(last + 1.0),
            proptest::sample::select(peaks.clone()),
            proptest::sample::select(peaks).prop_map(|p| p + 1e-12),
            Just(f64::NAN),
        ]
    }

    proptest::proptest! {
        /// The tables' memberships are the plain partitions' to the bit
        /// (indices included, a NaN's too), for any increasing peaks and
        /// inputs on, near and between them.
        #[test]
        fn the_tables_memberships_are_the_plain_ones(
            (d, x) in proptest::collection::vec(0.01f64..2.0, 0..6)
                .prop_flat_map(|steps| {
                    let d = peaks_of(0.0, &steps);
                    (Just(d.clone()), an_input(d))
                }),
            (k, a) in proptest::collection::vec(0.01f64..2.0, 0..7)
                .prop_filter("peaks within a turn", |steps: &Vec<f64>| steps.iter().sum::<f64>() < 6.2)
                .prop_flat_map(|steps| {
                    let k = peaks_of(-3.1, &steps);
                    (Just(k.clone()), an_input(k))
                }),
            rules in proptest::collection::vec(-180.0f64..180.0, 49),
        ) {
            let mut c = crate::config::pre_calibration().collision;
            c.distance_peaks = d.clone();
            c.direction_peaks_deg = k.iter().map(|r| r.to_degrees()).collect();
            c.rules = (0..d.len()).map(|i| rules[i * 7..i * 7 + k.len()].to_vec()).collect();
            let rb = RuleBase::new(&c);
            // The plain partition of one peak fails on a NaN (`last − 1`).
            prop_assume!(d.len() > 1 || !x.is_nan());
            let bits = |m: [(usize, f64); 2]| m.map(|(i, v)| (i, v.to_bits()));
            proptest::prop_assert_eq!(
                bits(rb.distance_memberships(x)),
                bits(linear_memberships(&rb.distance_peaks, x))
            );
            proptest::prop_assert_eq!(
                bits(rb.direction_memberships(a)),
                bits(circular_memberships(&rb.direction_peaks, a))
            );
            proptest::prop_assert_eq!(rb.angle(x, a).to_bits(), plain_angle(&rb, x, a).to_bits());
            proptest::prop_assert_eq!(rb.infer(x, a).angle.to_bits(), plain_angle(&rb, x, a).to_bits());
        }

        /// The peak found by counting is the last at or below the angle
        /// (`rposition`), or the last peak, for any increasing peaks.
        #[test]
        fn the_counted_peak_is_the_last_at_or_below(
            steps in proptest::collection::vec(0.01f64..2.0, 1..8),
            a in proptest::prop_oneof![-3.2f64..3.2, proptest::strategy::Just(f64::NAN)],
        ) {
            let peaks: Vec<f64> = steps.iter().scan(-3.1, |p, s| { *p += s; Some(*p) }).collect();
            let n = peaks.len();
            let want = peaks.iter().rposition(|&p| p <= a).unwrap_or(n - 1);
            let [(i, _), _] = circular_memberships(&peaks, a);
            proptest::prop_assert_eq!(i, want);
        }
    }

    /// The angle alone is the inference's angle, to the bit, on and
    /// between every peak and through the back.
    #[test]
    fn the_angle_alone_is_the_inferences() {
        let rb = RuleBase::new(&crate::config::pre_calibration().collision);
        for i in 0..=60 {
            for j in -90..=90 {
                let (d, b) = (i as f64 * 0.05, deg(j as f64 * 2.0));
                assert_eq!(
                    rb.angle(d, b).to_bits(),
                    rb.infer(d, b).angle.to_bits(),
                    "{d} {b}"
                );
            }
        }
    }
}
