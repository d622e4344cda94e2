//! Plane geometry for the field: angles, rays, segments and polygons.
//!
//! Supports the field of section 4.1 (outer walls and polygonal obstacles) and
//! the sonars of section 3.2. Every transcendental function goes through
//! [`libm`], a pure-Rust port of musl's maths library, so a run gives the same
//! bits on every platform; `sqrt` is exact in IEEE 754 and is taken from std.

use crate::index::atan;
use glam::DVec2;

/// A point or vector in field units.
pub type Vec2 = DVec2;

/// `atan2(y, x)` in radians, portable: [`libm::atan2`]'s bits, by
/// [`crate::index::atan::atan2`].
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    crate::index::atan::atan2(y, x)
}

/// [`angle_of`] of each vector given, their operations side by side;
/// `None` for none.
#[inline(always)]
pub fn angles_of<const N: usize>(v: [Option<Vec2>; N]) -> [Option<f64>; N] {
    let u = stand_ins(v);
    let a = atan::atan2_lanes(u.map(|u| u.y), u.map(|u| u.x));
    std::array::from_fn(|k| v[k].map(|_| a[k]))
}

/// [`angles_of`] in the lanes of `simd`, for a caller already dispatched.
/// Not through a closure: one shared by two instantiations of its caller
/// is left out of line, and its intrinsics with it.
#[inline(always)]
pub(crate) fn angles_of_in<S: pulp::Simd, const N: usize>(
    simd: S,
    v: [Option<Vec2>; N],
) -> [Option<f64>; N] {
    let u = stand_ins(v);
    let a = atan::atan2_lanes_in(simd, u.map(|u| u.y), u.map(|u| u.x));
    std::array::from_fn(|k| v[k].map(|_| a[k]))
}

/// Absent vectors take an ordinary stand-in, so that no lane branches.
#[inline(always)]
fn stand_ins<const N: usize>(v: [Option<Vec2>; N]) -> [Vec2; N] {
    v.map(|v| v.unwrap_or(Vec2::new(2.0, 1.0)))
}

/// The unit vector `(cos θ, sin θ)` of a heading θ in radians, portable.
#[inline]
pub fn unit(theta: f64) -> Vec2 {
    let (s, c) = libm::sincos(theta);
    Vec2::new(c, s)
}

/// [`unit`] of each heading of `theta` (at most
/// [`crate::index::sincos::LANES`]), into `out`, in vector lanes: the same
/// bits.
#[inline]
pub fn units_into(theta: &[f64], out: &mut [Vec2]) {
    let sc = crate::index::sincos::sincos_lanes(padded(theta));
    write_units(out, sc);
}

/// [`units_into`] in the lanes of `simd`, for a caller already dispatched.
#[inline(always)]
pub(crate) fn units_into_in<S: pulp::Simd>(simd: S, theta: &[f64], out: &mut [Vec2]) {
    let sc = crate::index::sincos::sincos_lanes_in(simd, padded(theta));
    write_units(out, sc);
}

/// `theta` in a full set of lanes, the rest 0.
#[inline(always)]
fn padded(theta: &[f64]) -> [f64; crate::index::sincos::LANES] {
    let mut t = [0.0; crate::index::sincos::LANES];
    t[..theta.len()].copy_from_slice(theta);
    t
}

/// Each `(sin, cos)` of `sc` as the unit vector `(cos, sin)`, into `out`.
#[inline(always)]
fn write_units(out: &mut [Vec2], sc: [(f64, f64); crate::index::sincos::LANES]) {
    for (u, (s, c)) in out.iter_mut().zip(sc) {
        *u = Vec2::new(c, s);
    }
}

/// The absolute direction of a vector, in radians in (−π, π].
#[inline]
pub fn angle_of(v: Vec2) -> f64 {
    atan2(v.y, v.x)
}

/// Wraps an angle in radians into (−π, π].
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if a > -PI && a <= PI {
        return a;
    }
    // `floor` is exact, so any implementation gives these bits: the
    // processor's `roundsd` where the code is compiled for it (inline in
    // the loops dispatched to AVX2), a library's elsewhere.
    let r = a - TAU * ((a + PI) / TAU).floor();
    // r is in [−π, π); move −π to π so the interval is half-open at −π.
    if r <= -PI { r + TAU } else { r }
}

/// The signed angle in (−π, π] that turns heading θ toward vector `v`
/// (positive = counter-clockwise = to the agent's left).
#[inline]
pub fn relative_angle(theta: f64, v: Vec2) -> f64 {
    turn_from(theta, angle_of(v))
}

/// The signed angle in (−π, π] that turns heading θ to the absolute
/// direction `angle` (radians).
#[inline]
pub fn turn_from(theta: f64, angle: f64) -> f64 {
    wrap_angle(angle - theta)
}

/// A straight wall piece from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// First end.
    pub a: Vec2,
    /// Second end.
    pub b: Vec2,
}

impl Segment {
    /// The segment from `a` to `b`.
    pub fn new(a: Vec2, b: Vec2) -> Self {
        Self { a, b }
    }

    /// Its length.
    pub fn length(&self) -> f64 {
        (self.b - self.a).length()
    }

    /// The point `a + (b − a)·t`.
    pub fn at(&self, t: f64) -> Vec2 {
        self.a + (self.b - self.a) * t
    }

    /// The point of the segment closest to `p`.
    pub fn closest_point(&self, p: Vec2) -> Vec2 {
        let d = self.b - self.a;
        let len2 = d.length_squared();
        let t = if len2 > 0.0 {
            ((p - self.a).dot(d) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        self.at(t)
    }

    /// The distance from `p` to the closest point of the segment.
    pub fn distance_to(&self, p: Vec2) -> f64 {
        (p - self.closest_point(p)).length()
    }

    /// Where the ray `origin + dir·s`, `s ≥ 0`, first meets the segment:
    /// `(s, t)` with `s` the distance along the unit `dir` and `t ∈ [0, 1]` the
    /// position along the segment. `None` if it misses or runs parallel.
    pub fn ray_hit(&self, origin: Vec2, dir: Vec2) -> Option<(f64, f64)> {
        let e = self.b - self.a;
        let denom = dir.perp_dot(e);
        if denom == 0.0 {
            return None;
        }
        let w = self.a - origin;
        let s = w.perp_dot(e) / denom;
        let t = w.perp_dot(dir) / denom;
        (s >= 0.0 && (0.0..=1.0).contains(&t)).then_some((s, t))
    }

    /// Whether the two closed segments share a point.
    pub fn intersects(&self, other: &Segment) -> bool {
        let (p, q) = (self, other);
        let d1 = orient(q.a, q.b, p.a);
        let d2 = orient(q.a, q.b, p.b);
        let d3 = orient(p.a, p.b, q.a);
        let d4 = orient(p.a, p.b, q.b);
        if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
            && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
        {
            return true;
        }
        (d1 == 0.0 && on_box(q.a, q.b, p.a))
            || (d2 == 0.0 && on_box(q.a, q.b, p.b))
            || (d3 == 0.0 && on_box(p.a, p.b, q.a))
            || (d4 == 0.0 && on_box(p.a, p.b, q.b))
    }
}

/// Twice the signed area of triangle (a, b, c): > 0 when c is left of a→b.
fn orient(a: Vec2, b: Vec2, c: Vec2) -> f64 {
    (b - a).perp_dot(c - a)
}

fn on_box(a: Vec2, b: Vec2, p: Vec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// The distance along the unit ray `origin + dir·s`, `s ≥ 0`, to a circle of
/// `radius` around `centre`; `None` if it misses. A ray starting inside the
/// circle hits at `s = 0`.
pub fn ray_circle(origin: Vec2, dir: Vec2, centre: Vec2, radius: f64) -> Option<f64> {
    let m = origin - centre;
    let c = m.length_squared() - radius * radius;
    if c <= 0.0 {
        return Some(0.0);
    }
    let b = m.dot(dir);
    if b > 0.0 {
        return None;
    }
    let disc = b * b - c;
    (disc >= 0.0).then(|| -b - disc.sqrt())
}

/// The polygon's edges, closing the last vertex back to the first.
pub fn polygon_edges(vertices: &[Vec2]) -> impl Iterator<Item = Segment> + '_ {
    let n = vertices.len();
    (0..n).map(move |i| Segment::new(vertices[i], vertices[(i + 1) % n]))
}

/// Whether `p` lies strictly inside the polygon (even-odd rule).
pub fn point_in_polygon(p: Vec2, vertices: &[Vec2]) -> bool {
    let mut inside = false;
    for e in polygon_edges(vertices) {
        if (e.a.y > p.y) != (e.b.y > p.y) {
            let x = e.a.x + (p.y - e.a.y) / (e.b.y - e.a.y) * (e.b.x - e.a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Whether two edges of the polygon that are not neighbours touch, or two
/// neighbours fold back onto each other. A simple polygon gives `false`.
pub fn polygon_self_intersects(vertices: &[Vec2]) -> bool {
    let edges: Vec<Segment> = polygon_edges(vertices).collect();
    let n = edges.len();
    for i in 0..n {
        for j in (i + 1)..n {
            let adjacent = j == i + 1 || (i == 0 && j == n - 1);
            if adjacent {
                // Neighbours share one vertex; they intersect elsewhere only
                // if they are collinear and overlap.
                let (p, q) = (edges[i], edges[j]);
                let shared = if j == i + 1 { p.b } else { p.a };
                let other_p = if j == i + 1 { p.a } else { p.b };
                let other_q = if j == i + 1 { q.b } else { q.a };
                let collinear = orient(other_p, shared, other_q) == 0.0;
                let folds = (other_p - shared).dot(other_q - shared) > 0.0;
                if collinear && folds {
                    return true;
                }
            } else if edges[i].intersects(&edges[j]) {
                return true;
            }
        }
    }
    false
}

/// The signed area of the polygon (> 0 when counter-clockwise).
pub fn polygon_area(vertices: &[Vec2]) -> f64 {
    polygon_edges(vertices)
        .map(|e| e.a.perp_dot(e.b))
        .sum::<f64>()
        * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    /// [`unit`]'s `sincos` gives `cos` and `sin` to the bit (musl computes
    /// both from one reduction and the same kernels), so an agent's kept
    /// facing serves wherever the model needs `(cos θ, sin θ)`.
    #[test]
    fn unit_is_cos_and_sin_to_the_bit() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let special = [
            0.0,
            -0.0,
            PI,
            -PI,
            FRAC_PI_2,
            1e-30,
            1e300,
            f64::MIN_POSITIVE,
        ];
        let random = (0..1_000_000).map(|_| rng.random_range(-10.0..10.0));
        for t in special.into_iter().chain(random) {
            let u = unit(t);
            assert_eq!(u.x.to_bits(), libm::cos(t).to_bits(), "cos {t:e}");
            assert_eq!(u.y.to_bits(), libm::sin(t).to_bits(), "sin {t:e}");
        }
    }

    #[test]
    fn wrap_angle_keeps_half_open_interval() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-FRAC_PI_2 - 2.0 * PI) + FRAC_PI_2).abs() < 1e-12);
        assert!((wrap_angle(7.0) - (7.0 - 2.0 * PI)).abs() < 1e-12);
    }

    #[test]
    fn relative_angle_is_positive_to_the_left() {
        // Facing +x, a target at +y is 90° to the left.
        assert!((relative_angle(0.0, Vec2::new(0.0, 5.0)) - FRAC_PI_2).abs() < 1e-12);
        assert!((relative_angle(FRAC_PI_2, Vec2::new(1.0, 0.0)) + FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn ray_hits_segment_at_hand_computed_point() {
        let s = Segment::new(Vec2::new(4.0, -1.0), Vec2::new(4.0, 3.0));
        let (d, t) = s.ray_hit(Vec2::ZERO, Vec2::X).unwrap();
        assert_eq!(d, 4.0);
        assert_eq!(t, 0.25);
        assert!(s.ray_hit(Vec2::ZERO, -Vec2::X).is_none());
        assert!(s.ray_hit(Vec2::ZERO, Vec2::Y).is_none());
    }

    #[test]
    fn ray_circle_distance() {
        let d = ray_circle(Vec2::ZERO, Vec2::X, Vec2::new(5.0, 0.0), 1.0).unwrap();
        assert_eq!(d, 4.0);
        // 3-4-5: offset 0.6 from the axis, radius 1 → chord half 0.8.
        let d = ray_circle(Vec2::ZERO, Vec2::X, Vec2::new(5.0, 0.6), 1.0).unwrap();
        assert!((d - 4.2).abs() < 1e-12);
        assert!(ray_circle(Vec2::ZERO, Vec2::X, Vec2::new(-5.0, 0.0), 1.0).is_none());
        assert!(ray_circle(Vec2::ZERO, Vec2::X, Vec2::new(5.0, 1.5), 1.0).is_none());
    }

    #[test]
    fn segment_distance_clamps_to_ends() {
        let s = Segment::new(Vec2::ZERO, Vec2::new(10.0, 0.0));
        assert_eq!(s.distance_to(Vec2::new(5.0, 3.0)), 3.0);
        assert_eq!(s.distance_to(Vec2::new(13.0, 4.0)), 5.0);
    }

    #[test]
    fn polygons() {
        let square = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(0.0, 2.0),
        ];
        assert!(point_in_polygon(Vec2::new(1.0, 1.0), &square));
        assert!(!point_in_polygon(Vec2::new(3.0, 1.0), &square));
        assert!(!polygon_self_intersects(&square));
        assert_eq!(polygon_area(&square), 4.0);
        let bow_tie = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 2.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(0.0, 2.0),
        ];
        assert!(polygon_self_intersects(&bow_tie));
        // An L shape (concave) is simple.
        let l_shape = [
            Vec2::new(0.0, 0.0),
            Vec2::new(3.0, 0.0),
            Vec2::new(3.0, 1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(1.0, 3.0),
            Vec2::new(0.0, 3.0),
        ];
        assert!(!polygon_self_intersects(&l_shape));
        assert!(!point_in_polygon(Vec2::new(2.0, 2.0), &l_shape));
        assert!(point_in_polygon(Vec2::new(0.5, 2.0), &l_shape));
        // A spike that folds back on itself.
        let folded = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(1.0, 0.0),
        ];
        assert!(polygon_self_intersects(&folded));
    }
}
