//! Behaviour decision (section 3.2): the four steering angles and eq (2).
//!
//! Angles are radians, positive counter-clockwise (to the agent's left),
//! relative to the heading θ₀ unless said otherwise.

use crate::config::SpAngle;
use crate::model::geometry::{Vec2, relative_angle, unit, wrap_angle};

/// Eq (1), the steering angle for avoiding the nearest wall, in radians:
///
/// ```text
/// ΔS_wall = (−1/2 + (3.5 − El_min)/12) · (S_lim · r / (Dist + S_lim))   [El_min < 3.5]
///         = (+1/2 + (3.5 − El_min)/12) · (S_lim · r / (Dist + S_lim))   [El_min ≥ 3.5]
/// ```
///
/// `el_min` is the number (0…7) of the sonar with the nearest echo, `dist`
/// its reading and `s_lim` the sonar range (field units), `r` the gain in
/// radians. With sonars numbered from the left (see [`crate::model::sonar`]), an
/// obstacle on the left gives a right (negative) turn, and one straight ahead
/// the largest turn.
pub fn wall_avoidance_angle(el_min: usize, dist: f64, s_lim: f64, r: f64) -> f64 {
    let el = el_min as f64;
    let side = if el < 3.5 { -0.5 } else { 0.5 };
    (side + (3.5 - el) / 12.0) * (s_lim * r / (dist + s_lim))
}

/// ΔS_fp, the steering angle toward the food point at `target`: "easily
/// obtained by the vector for facing to the absolute position of the nearest
/// food point". Radians in (−π, π]. (Deciding takes it with the other
/// angles at once, [`crate::model::geometry::angles_of`], to the same bits.)
pub fn food_point_angle(pos: Vec2, heading: f64, target: Vec2) -> f64 {
    relative_angle(heading, target - pos)
}

/// ΔS_sp (section 2.2): "the angle of a vector sum between the vector toward
/// the center in a area with the highest non-search rate and the vector of
/// the locomotive direction". With α ∈ (−π, π] the angle from the heading
/// θ₀ to the target, `mode` reads the sum as:
///
/// ```text
/// unit_sum:   ΔS_sp = α / 2
/// vector_sum: ΔS_sp = ∠( (target − pos) + v ) − θ₀,   v = speed · (cos θ₀, sin θ₀)
/// full:       ΔS_sp = α
/// ```
///
/// The sum of two unit vectors bisects them: ∠(û + (cos θ₀, sin θ₀)) − θ₀ =
/// α/2 for α < π; at α = π that sum is zero, and α/2 = π/2 is the rule
/// there (MODEL.md, section 7.6). With the displacement's own
/// length, the sum tends to α when the target is far and to α/2 when it is
/// one step away. Zero at the target itself, and for a vector sum of zero
/// (the target exactly one step behind).
pub fn map_search_angle(pos: Vec2, heading: f64, speed: f64, target: Vec2, mode: SpAngle) -> f64 {
    map_search_sum(pos, unit(heading), speed, target, mode)
        .map_or(0.0, |v| map_search_turn(relative_angle(heading, v), mode))
}

/// The vector of [`map_search_angle`]'s sum, read as `mode` says (`None`
/// for no turn): the displacement to the target, or for `vector_sum` the
/// displacement plus the step; `facing` is the heading θ₀'s `(cos θ₀, sin
/// θ₀)` ([`unit`]).
pub fn map_search_sum(
    pos: Vec2,
    facing: Vec2,
    speed: f64,
    target: Vec2,
    mode: SpAngle,
) -> Option<Vec2> {
    let to = target - pos;
    if to == Vec2::ZERO {
        return None;
    }
    match mode {
        SpAngle::UnitSum | SpAngle::Full => Some(to),
        SpAngle::VectorSum => {
            let sum = to + facing * speed;
            (sum != Vec2::ZERO).then_some(sum)
        }
    }
}

/// ΔS_sp from `alpha`, the angle from the heading to [`map_search_sum`]'s
/// vector: the bisector of two unit vectors for `unit_sum`, `alpha` itself
/// otherwise.
pub fn map_search_turn(alpha: f64, mode: SpAngle) -> f64 {
    match mode {
        SpAngle::UnitSum => alpha / 2.0,
        SpAngle::Full | SpAngle::VectorSum => alpha,
    }
}

/// The four steering angles of eq (2), in radians.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Angles {
    /// ΔS_fp, toward the nearest food point.
    pub fp: f64,
    /// ΔS_col, fuzzy collision avoidance.
    pub col: f64,
    /// ΔS_wall, eq (1).
    pub wall: f64,
    /// ΔS_sp, map search.
    pub sp: f64,
}

/// The four gains of eq (2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Gains {
    /// G_fp, food point gain (learnt, eq (8)).
    pub fp: f64,
    /// G_col, collision avoidance gain (learnt, eq (9)).
    pub col: f64,
    /// G_wall, wall avoidance gain (constant).
    pub wall: f64,
    /// G_sp, map search gain (constant).
    pub sp: f64,
}

/// Eq (2), the new absolute heading θ in radians, wrapped to (−π, π]:
///
/// ```text
/// θ = θ₀ + G_s · (ΔS_fp·G_fp + ΔS_col·G_col + ΔS_wall·G_wall + ΔS_sp·G_sp)
///              / (G_fp + G_col + G_wall + G_sp)
/// ```
///
/// All four gains stay in the denominator whether or not their stimulus is
/// present, as printed. If every gain is zero the heading is kept.
pub fn steering_angle(theta0: f64, g_s: f64, a: Angles, g: Gains) -> f64 {
    let sum = g.fp + g.col + g.wall + g.sp;
    if sum <= 0.0 {
        return theta0;
    }
    let mix = (a.fp * g.fp + a.col * g.col + a.wall * g.wall + a.sp * g.sp) / sum;
    wrap_angle(theta0 + g_s * mix)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    #[test]
    fn eq1_hand_values() {
        // El_min = 0 (far left), Dist = 0: (−0.5 + 3.5/12)·r = −0.208333·r.
        assert!((wall_avoidance_angle(0, 0.0, 10.0, 1.0) - (-0.5 + 3.5 / 12.0)).abs() < 1e-15);
        // El_min = 3, Dist = S_lim: (−0.5 + 0.5/12)·(r/2) = −0.2291667·r.
        assert!((wall_avoidance_angle(3, 10.0, 10.0, 2.0) - (-0.5 + 0.5 / 12.0)).abs() < 1e-15);
        // El_min = 4, Dist = 5, S_lim = 10, r = 3: (0.5 − 0.5/12)·(30/15) = 0.9166667.
        assert!((wall_avoidance_angle(4, 5.0, 10.0, 3.0) - 11.0 / 12.0).abs() < 1e-15);
        // El_min = 7: (0.5 − 3.5/12) = 0.2083333.
        assert!((wall_avoidance_angle(7, 0.0, 10.0, 1.0) - 2.5 / 12.0).abs() < 1e-15);
        // Mirror symmetry: sonar i and 7 − i turn opposite ways, equally.
        for i in 0..8 {
            let a = wall_avoidance_angle(i, 3.0, 10.0, 1.5);
            let b = wall_avoidance_angle(7 - i, 3.0, 10.0, 1.5);
            assert!((a + b).abs() < 1e-15);
        }
    }

    #[test]
    fn food_and_map_angles() {
        let p = Vec2::new(1.0, 1.0);
        assert!((food_point_angle(p, 0.0, Vec2::new(1.0, 5.0)) - FRAC_PI_2).abs() < 1e-15);
        let sp = |h: f64, t: Vec2, m: SpAngle| map_search_angle(p, h, 1.0, t, m);
        // The vector sum of unit(90°) and unit(0°) points at 45°.
        assert!((sp(0.0, Vec2::new(1.0, 5.0), SpAngle::UnitSum) - FRAC_PI_4).abs() < 1e-15);
        assert_eq!(sp(0.3, p, SpAngle::UnitSum), 0.0);
        assert!((sp(0.0, Vec2::new(-3.0, 1.0), SpAngle::UnitSum) - FRAC_PI_2).abs() < 1e-15);
        // As printed: (0, 4) + (1, 0) points at atan2(4, 1), nearer α = 90°.
        let printed = sp(0.0, Vec2::new(1.0, 5.0), SpAngle::VectorSum);
        assert!((printed - libm::atan2(4.0, 1.0)).abs() < 1e-15);
        assert!((sp(0.0, Vec2::new(1.0, 5.0), SpAngle::Full) - FRAC_PI_2).abs() < 1e-15);
        // One step straight behind: the sum vanishes, no turn.
        assert_eq!(sp(0.0, Vec2::new(0.0, 1.0), SpAngle::VectorSum), 0.0);
    }

    #[test]
    fn eq2_hand_value() {
        let a = Angles {
            fp: 0.4,
            col: -0.2,
            wall: 0.1,
            sp: 1.0,
        };
        let g = Gains {
            fp: 5.0,
            col: 5.0,
            wall: 5.0,
            sp: 5.0,
        };
        // (2 − 1 + 0.5 + 5)/20 = 0.325; θ = 1 + 0.5·0.325.
        assert!((steering_angle(1.0, 0.5, a, g) - 1.1625).abs() < 1e-15);
        let zero = Gains::default();
        assert_eq!(steering_angle(0.7, 1.0, a, zero), 0.7);
        // Wrapped into (−π, π].
        let big = Angles {
            fp: 3.0,
            ..Angles::default()
        };
        let theta = steering_angle(
            PI - 0.1,
            1.0,
            big,
            Gains {
                fp: 1.0,
                ..Gains::default()
            },
        );
        assert!((theta - (PI - 0.1 + 3.0 - 2.0 * PI)).abs() < 1e-12);
    }
}
