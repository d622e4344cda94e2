//! The sonar scan's kernel (section 3.2's eight rays): the rays of one
//! body against its prepared candidates, in vector lanes, into a [`Scan`].

use super::reading::{AGENT_TAG, NOTHING};
use super::{SONARS, Scan, Targets};

/// The eight rays' directions, lane by lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Rays {
    pub(super) dx: [f64; SONARS],
    pub(super) dy: [f64; SONARS],
}

/// The rays of the `fan` turned to the targets' heading against the
/// candidates, up to `range` beyond the surface of a body of `radius`: AVX2's
/// four lanes where the CPU has them, else one ([`crate::index::wide`]).
/// One body serves both, and its operations (no fused multiply–add) give
/// the same IEEE bits in any lane width, and so the browser's build the
/// native bits.
#[inline(always)]
pub(super) fn cast(fan: &Rays, range: f64, radius: f64, targets: &Targets, out: &mut Scan) {
    crate::index::wide::arch().dispatch(Cast {
        fan,
        range,
        radius,
        targets,
        out,
    })
}

/// [`cast`] in the lanes of `simd`, for a caller already dispatched.
#[inline(always)]
pub(super) fn cast_in<S: pulp::Simd>(
    simd: S,
    fan: &Rays,
    range: f64,
    radius: f64,
    targets: &Targets,
    out: &mut Scan,
) {
    pulp::WithSimd::with_simd(
        Cast {
            fan,
            range,
            radius,
            targets,
            out,
        },
        simd,
    )
}

/// The kernel's arguments, for [`pulp::Arch::dispatch`].
struct Cast<'a> {
    fan: &'a Rays,
    /// The sonars' range beyond the surface, and the body's radius: a ray
    /// reaches their sum from the centre.
    range: f64,
    radius: f64,
    targets: &'a Targets,
    /// Where each ray's reading goes.
    out: &'a mut Scan,
}

impl pulp::WithSimd for Cast<'_> {
    type Output = ();

    /// Candidate by candidate, the eight rays in lanes, without branches:
    /// the same ray–segment and ray–circle tests, operation for operation,
    /// as [`Segment::ray_hit`] and [`crate::model::geometry::ray_circle`].
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        let reach = self.range + self.radius;
        // The running nearest hits kept here, in registers, and written
        // out once (read and written through `out` they made each
        // candidate wait on the last one's stores).
        let (mut best, mut hit_tag, mut hit_t) =
            ([reach; SONARS], [NOTHING; SONARS], [0.0; SONARS]);
        // Each ray turned by the heading, as `rotate` turns it.
        let mut rays = Rays::default();
        let ((cos, odd), (sin, _)) = (S::as_simd_f64s(&self.fan.dx), S::as_simd_f64s(&self.fan.dy));
        // Every lane width pulp offers divides eight.
        debug_assert!(odd.is_empty());
        let (fx, fy) = (
            simd.splat_f64s(self.targets.forward.x),
            simd.splat_f64s(self.targets.forward.y),
        );
        {
            let (dx, _) = S::as_mut_simd_f64s(&mut rays.dx);
            for (d, (c, s)) in dx.iter_mut().zip(cos.iter().zip(sin)) {
                *d = simd.sub_f64s(simd.mul_f64s(fx, *c), simd.mul_f64s(fy, *s));
            }
            let (dy, _) = S::as_mut_simd_f64s(&mut rays.dy);
            for (d, (c, s)) in dy.iter_mut().zip(cos.iter().zip(sin)) {
                *d = simd.add_f64s(simd.mul_f64s(fx, *s), simd.mul_f64s(fy, *c));
            }
        }
        let ((dx, _), (dy, _)) = (S::as_simd_f64s(&rays.dx), S::as_simd_f64s(&rays.dy));
        let (best, _) = S::as_mut_simd_f64s(&mut best);
        let (tag, _) = S::as_mut_simd_f64s(&mut hit_tag);
        let (at_t, _) = S::as_mut_simd_f64s(&mut hit_t);
        let (zero, one) = (simd.splat_f64s(0.0), simd.splat_f64s(1.0));
        for wt in &self.targets.walls {
            let (ex, ey) = (simd.splat_f64s(wt.e.x), simd.splat_f64s(wt.e.y));
            let (wx, wy) = (simd.splat_f64s(wt.w.x), simd.splat_f64s(wt.w.y));
            let (wce, id) = (
                simd.splat_f64s(wt.w_cross_e),
                simd.splat_f64s(f64::from(wt.id)),
            );
            for c in 0..dx.len() {
                // s = (w × e)/(dir × e), t = (w × dir)/(dir × e); a parallel
                // ray divides by zero, and the comparisons reject ±∞ and NaN.
                let denom = simd.sub_f64s(simd.mul_f64s(dx[c], ey), simd.mul_f64s(dy[c], ex));
                let s = simd.div_f64s(wce, denom);
                let cross = simd.sub_f64s(simd.mul_f64s(wx, dy[c]), simd.mul_f64s(wy, dx[c]));
                let t = simd.div_f64s(cross, denom);
                let ahead = simd.and_m64s(
                    simd.greater_than_or_equal_f64s(s, zero),
                    simd.less_than_f64s(s, best[c]),
                );
                let on = simd.and_m64s(
                    simd.less_than_or_equal_f64s(zero, t),
                    simd.less_than_or_equal_f64s(t, one),
                );
                let hit = simd.and_m64s(ahead, on);
                best[c] = simd.select_f64s(hit, s, best[c]);
                tag[c] = simd.select_f64s(hit, id, tag[c]);
                at_t[c] = simd.select_f64s(hit, t, at_t[c]);
            }
        }
        for a in &self.targets.agents {
            let id = simd.splat_f64s(f64::from(a.id) + AGENT_TAG);
            let (mx, my, cc) = (
                simd.splat_f64s(a.m.x),
                simd.splat_f64s(a.m.y),
                simd.splat_f64s(a.c),
            );
            for c in 0..dx.len() {
                let (s, hit) = if a.c <= 0.0 {
                    // The ray starts inside the disc.
                    (zero, simd.less_than_f64s(zero, best[c]))
                } else {
                    // `m` runs from the centre to the origin: b > 0 points away.
                    let b = simd.add_f64s(simd.mul_f64s(mx, dx[c]), simd.mul_f64s(my, dy[c]));
                    let disc = simd.sub_f64s(simd.mul_f64s(b, b), cc);
                    let meets = simd.and_m64s(
                        simd.less_than_or_equal_f64s(b, zero),
                        simd.greater_than_or_equal_f64s(disc, zero),
                    );
                    // Where it misses, the root of max(disc, 0) is unused.
                    let root = simd.sqrt_f64s(simd.max_f64s(disc, zero));
                    let s = simd.sub_f64s(simd.neg_f64s(b), root);
                    (s, simd.and_m64s(meets, simd.less_than_f64s(s, best[c])))
                };
                best[c] = simd.select_f64s(hit, s, best[c]);
                tag[c] = simd.select_f64s(hit, id, tag[c]);
            }
        }
        // The readings: from the surface, not below 0; the range where
        // nothing was met.
        let h = self.out;
        let (dist, _) = S::as_mut_simd_f64s(&mut h.dist);
        let (radius, range) = (simd.splat_f64s(self.radius), simd.splat_f64s(self.range));
        for c in 0..dist.len() {
            let d = simd.max_f64s(simd.sub_f64s(best[c], radius), zero);
            dist[c] = simd.select_f64s(simd.less_than_f64s(tag[c], zero), range, d);
        }
        (h.tag, h.t) = (hit_tag, hit_t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::geometry::{Segment, Vec2};
    use crate::model::sonar::{Body, Sonars, prepare};
    use proptest::prelude::*;

    proptest! {
        /// The widest kernel this CPU has gives the baseline's bits.
        #[test]
        fn wide_kernel_equals_baseline(
            heading in -3.2f64..3.2,
            walls in prop::collection::vec(((-12.0f64..12.0, -12.0f64..12.0), (-12.0f64..12.0, -12.0f64..12.0)), 0..8),
            agents in prop::collection::vec((-11.0f64..11.0, -11.0f64..11.0), 0..8),
        ) {
            let segs: Vec<Segment> = walls.iter().map(|&((ax, ay), (bx, by))| Segment::new(Vec2::new(ax, ay), Vec2::new(bx, by))).collect();
            let ids: Vec<u32> = (0..segs.len() as u32).collect();
            let others: Vec<(u32, Vec2)> = agents.iter().enumerate().map(|(j, &(x, y))| (j as u32, Vec2::new(x, y))).collect();
            let body = Body::new(Vec2::ZERO, heading, 1.0);
            let sonars = Sonars::new(15.0, 10.0);
            let mut targets = Targets::default();
            prepare(body, &sonars, &segs, &ids, &others, 1.0, &mut targets);
            let run = |arch: pulp::Arch| {
                let mut out = Scan::default();
                arch.dispatch(Cast { fan: &sonars.fan, range: 10.0, radius: 1.0, targets: &targets, out: &mut out });
                out
            };
            let (plain, wide) = (run(pulp::Arch::Scalar), run(pulp::Arch::new()));
            prop_assert_eq!(plain.dist.map(f64::to_bits), wide.dist.map(f64::to_bits));
            prop_assert_eq!(plain.tag.map(f64::to_bits), wide.tag.map(f64::to_bits));
            prop_assert_eq!(plain.t.map(f64::to_bits), wide.t.map(f64::to_bits));
        }
    }
}
