//! Online behaviour learning (section 3.3): the self-energy tunes the food
//! point gain, eq (8), and the distance to the nearest agent tunes the
//! collision avoidance gain, eq (9). Gains are dimensionless, per step.

use crate::config::{ColRule, FpRule};

/// The step sizes, bound and signs of eq (9).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ColLearning {
    /// G_colup.
    pub up: f64,
    /// G_coldown.
    pub down: f64,
    /// G_colmax.
    pub max: f64,
    /// The signs.
    pub rule: ColRule,
}

/// The step sizes and bounds of eq (8), with thresholds in energy units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FpLearning {
    /// G_fpup.
    pub up: f64,
    /// G_fpdown.
    pub down: f64,
    /// E_low in energy units (fraction × E_max).
    pub e_low: f64,
    /// E_high in energy units (fraction × E_max).
    pub e_high: f64,
    /// G_fpmax.
    pub max: f64,
    /// How the thresholds are read.
    pub rule: FpRule,
}

/// Eq (8), the new food point gain, clamped to [0, G_fpmax]:
///
/// ```text
/// G_fp = G_fp0 + G_fpup     (E_all < E_low)
///      = G_fp0 − G_fpdown   (E_all ≥ E_low)          [two_band, as printed]
/// ```
///
/// With `three_band` (the default) the decrease applies only at
/// `E_all ≥ E_high`, and E_low ≤ E_all < E_high leaves G_fp unchanged.
pub fn food_point_gain(g_fp0: f64, e_all: f64, p: &FpLearning) -> f64 {
    let g = if e_all < p.e_low {
        g_fp0 + p.up
    } else {
        match p.rule {
            FpRule::TwoBand => g_fp0 - p.down,
            FpRule::ThreeBand if e_all >= p.e_high => g_fp0 - p.down,
            FpRule::ThreeBand => g_fp0,
        }
    };
    clamp_gain(g, p.max)
}

/// Eq (9), the new collision avoidance gain, clamped to [0, G_colmax]:
///
/// ```text
/// G_col = G_col0 − (D_c − D_r)/D_c × G_coldown     (D_c > D_r)
///       = G_col0 + (2·D_c − D_r)/D_c × G_colup     (D_c < D_r < 2·D_c)
/// ```
///
/// as printed (`ColRule::Printed`), and unchanged otherwise (no agent
/// within 2·D_c). `ColRule::Reversed` flips both signs: G_col rises by
/// (D_c − D_r)/D_c × G_colup inside D_c and falls by (2·D_c − D_r)/D_c ×
/// G_coldown in the band.
pub fn collision_gain(g_col0: f64, d_c: f64, d_r: f64, l: &ColLearning) -> f64 {
    let inside = (d_c - d_r) / d_c;
    let band = (2.0 * d_c - d_r) / d_c;
    let g = if d_r < d_c {
        match l.rule {
            ColRule::Printed => g_col0 - inside * l.down,
            ColRule::Reversed => g_col0 + inside * l.up,
        }
    } else if d_r > d_c && d_r < 2.0 * d_c {
        match l.rule {
            ColRule::Printed => g_col0 + band * l.up,
            ColRule::Reversed => g_col0 - band * l.down,
        }
    } else {
        g_col0
    };
    clamp_gain(g, l.max)
}

/// `g.clamp(0.0, max)` to the bit, a NaN and −0 kept as there, without
/// its check that 0 ≤ max (a panic's compare and jump on every agent's
/// learning), which the configuration's validation makes: G_fpmax and
/// G_colmax are not negative.
#[inline(always)]
fn clamp_gain(g: f64, max: f64) -> f64 {
    debug_assert!(max >= 0.0, "a negative gain bound {max}");
    let g = if g < 0.0 { 0.0 } else { g };
    if g > max { max } else { g }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fp(rule: FpRule) -> FpLearning {
        FpLearning {
            up: 0.4,
            down: 0.02,
            e_low: 70.0,
            e_high: 190.0,
            max: 10.0,
            rule,
        }
    }

    #[test]
    fn eq8_three_band() {
        let p = fp(FpRule::ThreeBand);
        assert_eq!(food_point_gain(5.0, 69.9, &p), 5.4);
        assert_eq!(food_point_gain(5.0, 70.0, &p), 5.0);
        assert_eq!(food_point_gain(5.0, 189.0, &p), 5.0);
        assert_eq!(food_point_gain(5.0, 190.0, &p), 4.98);
        assert_eq!(food_point_gain(9.8, 10.0, &p), 10.0, "clamped at G_fpmax");
        assert_eq!(food_point_gain(0.01, 200.0, &p), 0.0, "clamped at 0");
    }

    #[test]
    fn eq8_two_band_as_printed() {
        let p = fp(FpRule::TwoBand);
        assert_eq!(food_point_gain(5.0, 69.9, &p), 5.4);
        assert_eq!(food_point_gain(5.0, 70.0, &p), 4.98);
        assert_eq!(food_point_gain(5.0, 120.0, &p), 4.98);
    }

    fn col(rule: ColRule) -> ColLearning {
        ColLearning {
            up: 0.5,
            down: 0.2,
            max: 10.0,
            rule,
        }
    }

    #[test]
    fn eq9_as_printed() {
        let l = col(ColRule::Printed);
        // D_c = 3, D_r = 1.5: 5 − 0.5·0.2 = 4.9.
        assert!((collision_gain(5.0, 3.0, 1.5, &l) - 4.9).abs() < 1e-15);
        // D_r = 4.5: 5 + (6 − 4.5)/3·0.5 = 5.25.
        assert_eq!(collision_gain(5.0, 3.0, 4.5, &l), 5.25);
        assert_eq!(collision_gain(5.0, 3.0, 7.0, &l), 5.0);
        assert_eq!(collision_gain(5.0, 3.0, 3.0, &l), 5.0);
        assert_eq!(collision_gain(9.9, 3.0, 3.1, &l), 10.0);
        assert_eq!(collision_gain(0.05, 3.0, 0.0, &l), 0.0);
    }

    #[test]
    fn eq9_reversed() {
        let l = col(ColRule::Reversed);
        // D_r = 1.5: 5 + 0.5·0.5 = 5.25; D_r = 4.5: 5 − 0.5·0.2 = 4.9.
        assert_eq!(collision_gain(5.0, 3.0, 1.5, &l), 5.25);
        assert!((collision_gain(5.0, 3.0, 4.5, &l) - 4.9).abs() < 1e-15);
        assert_eq!(collision_gain(5.0, 3.0, 7.0, &l), 5.0);
    }

    /// The same bits as `f64::clamp`: the edges, ±0, the infinities and a
    /// NaN by hand, then random gains and bounds.
    #[test]
    fn clamp_gain_is_clamp_to_the_bit() {
        let same = |g: f64, max: f64| {
            let (a, b) = (clamp_gain(g, max), g.clamp(0.0, max));
            assert_eq!(a.to_bits(), b.to_bits(), "g {g} max {max}: {a} against {b}");
        };
        for g in [
            0.0,
            -0.0,
            1.0,
            2.0,
            -1.0,
            3.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ] {
            for max in [0.0, 2.0, f64::INFINITY] {
                same(g, max);
            }
        }
        proptest::proptest!(|(g in proptest::num::f64::ANY, max in 0.0f64..1e3)| same(g, max));
    }
}
