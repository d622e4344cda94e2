//! What each agent observes under outside control, for reinforcement
//! learning (`marsim.env`): its sensing of the step, scaled to [0, 1] or
//! [−1, 1]. Not the paper's model: it reads the sensing that the step
//! under control (`world::control`) goes on from.
//!
//! The entries are computed in vector lanes ([`crate::index::wide`]): the
//! eight sonars four at a time, and the three bearings side by side. The
//! operations are those of the plain formulas, one for one, so the bits
//! are theirs in any lane width (the test
//! `lanes_write_the_plain_observation` compares them on many worlds).

use crate::model::geometry::Vec2;
use crate::model::sonar::SONARS;

use super::World;
use super::control::OBSERVATION;

/// The three objects an agent takes bearings on, in a lane each (and a
/// fourth, unused).
const BEARINGS: usize = 4;

impl World {
    /// Writes each agent's observation ([`super::OBSERVATION_NAMES`]) into
    /// `out`, agent after agent, from sensing now ([`World::sense`]):
    /// - the eight sonar distances / the sonar range (1: no echo);
    /// - the bearing from the heading (sin, cos) and the distance of the
    ///   food point steered to, of the map-search target, and of the
    ///   nearest agent in the perception range: distances over the field's
    ///   diagonal, over it, and over the perception range; (0, 0, 1) where
    ///   there is none;
    /// - the self-energy / E_max;
    /// - the gains it steers with / [`World::gain_max`].
    pub fn observe(&mut self, out: &mut [f32]) {
        self.sense_kept();
        crate::index::wide::arch().dispatch(Observe { world: self, out });
    }
}

/// [`World::observe`]'s arguments, for [`pulp::Arch::dispatch`].
struct Observe<'a> {
    world: &'a World,
    out: &'a mut [f32],
}

impl pulp::WithSimd for Observe<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        let w = self.world;
        let cfg = &w.cfg;
        let range = cfg.sonar.range;
        let diagonal = w.arena.width().hypot(w.arena.height());
        let near = cfg.collision.perception_range;
        let max = w.gain_max();
        let e_max = cfg.energy.e_max;
        let default_sp_wall = [cfg.steering.g_sp, cfg.steering.g_wall];
        let scale = [diagonal, diagonal, near, 1.0];
        let a = &w.agents;
        let rows = self.out.chunks_exact_mut(OBSERVATION).take(a.len());
        for (i, o) in rows.enumerate() {
            let p = &w.sensing.perceptions[i];
            let (pos, facing) = (a.pos[i], a.facing[i]);
            let sonars = unit_scaled(simd, &p.scan.dist, range);
            for (o, v) in o[..SONARS].iter_mut().zip(sonars) {
                *o = v as f32;
            }
            // The objects, each where it is (the agent's own place stands
            // in for one absent, whose lane is not read).
            let at = [
                p.food_target.map(|k| w.food.points()[k].pos),
                p.sp_target,
                p.nearest.as_ref().map(|nb| a.pos[nb.id as usize]),
                None,
            ];
            let [sin, cos, dist] = bearings(simd, at.map(|q| q.unwrap_or(pos)), pos, facing, scale);
            for (k, q) in at[..3].iter().enumerate() {
                let entry = match q {
                    Some(_) => [sin[k], cos[k], dist[k]],
                    None => [0.0, 0.0, 1.0],
                };
                for (o, v) in o[SONARS + 3 * k..SONARS + 3 * k + 3].iter_mut().zip(entry) {
                    *o = v as f32;
                }
            }
            // The nearest agent's distance as sensed, not as filed now.
            if let Some(nb) = &p.nearest {
                o[SONARS + 8] = (nb.distance / near).min(1.0) as f32;
            }
            o[SONARS + 9] = (a.energy[i] / e_max) as f32;
            let [sp, wall] = w.steer_gains.get(i).copied().unwrap_or(default_sp_wall);
            let g = [a.g_fp[i], a.g_col[i], sp, wall];
            for ((o, g), max) in o[SONARS + 10..].iter_mut().zip(g).zip(max) {
                *o = (g / max) as f32;
            }
        }
    }
}

/// `d / range` clamped to [0, 1] for each of the eight readings, in the
/// lanes of `simd`: as `f64::clamp` does it (below 0, 0; above 1, 1; NaN
/// stays).
#[inline(always)]
fn unit_scaled<S: pulp::Simd>(simd: S, dist: &[f64; SONARS], range: f64) -> [f64; SONARS] {
    let mut out = [0.0; SONARS];
    let ((ds, odd), (os, _)) = (S::as_simd_f64s(dist), S::as_mut_simd_f64s(&mut out));
    // Every lane width pulp offers divides eight.
    debug_assert!(odd.is_empty());
    let (zero, one, range) = (
        simd.splat_f64s(0.0),
        simd.splat_f64s(1.0),
        simd.splat_f64s(range),
    );
    for (o, &d) in os.iter_mut().zip(ds) {
        let v = simd.div_f64s(d, range);
        let v = simd.select_f64s(simd.less_than_f64s(v, zero), zero, v);
        *o = simd.select_f64s(simd.greater_than_f64s(v, one), one, v);
    }
    out
}

/// The bearing from the heading (`facing`: cos θ, sin θ) of each point
/// `at` seen from `pos`, as its sine and cosine, and its distance over
/// `scale`, at most 1: `facing × d / |d|` and `facing · d / |d|`, with no
/// angle in between (at d = 0, the bearing of atan2(0, 0) − θ = −θ), in
/// the lanes of `simd`.
#[inline(always)]
fn bearings<S: pulp::Simd>(
    simd: S,
    at: [Vec2; BEARINGS],
    pos: Vec2,
    facing: Vec2,
    scale: [f64; BEARINGS],
) -> [[f64; BEARINGS]; 3] {
    let (qx, qy) = (at.map(|q| q.x), at.map(|q| q.y));
    let mut out = [[0.0; BEARINGS]; 3];
    let [sin_out, cos_out, dist_out] = &mut out;
    let ((qx, odd), (qy, _), (scale, _)) = (
        S::as_simd_f64s(&qx),
        S::as_simd_f64s(&qy),
        S::as_simd_f64s(&scale),
    );
    // Every lane width pulp offers divides four.
    debug_assert!(odd.is_empty());
    let (sins, _) = S::as_mut_simd_f64s(sin_out);
    let (coss, _) = S::as_mut_simd_f64s(cos_out);
    let (dists, _) = S::as_mut_simd_f64s(dist_out);
    let k = |v: f64| simd.splat_f64s(v);
    let (px, py, fx, fy) = (k(pos.x), k(pos.y), k(facing.x), k(facing.y));
    let outs = sins.iter_mut().zip(coss.iter_mut()).zip(dists.iter_mut());
    for ((((sin, cos), dist), (&qx, &qy)), &scale) in outs.zip(qx.iter().zip(qy)).zip(scale) {
        // `q − pos`, its length as glam's (`(x·x + y·y).sqrt()`).
        let (dx, dy) = (simd.sub_f64s(qx, px), simd.sub_f64s(qy, py));
        let len = simd.sqrt_f64s(simd.add_f64s(simd.mul_f64s(dx, dx), simd.mul_f64s(dy, dy)));
        let apart = simd.greater_than_f64s(len, k(0.0));
        // `facing.perp_dot(d)` and `facing.dot(d)`, as glam's.
        let cross = simd.sub_f64s(simd.mul_f64s(fx, dy), simd.mul_f64s(fy, dx));
        let dot = simd.add_f64s(simd.mul_f64s(fx, dx), simd.mul_f64s(fy, dy));
        *sin = simd.select_f64s(apart, simd.div_f64s(cross, len), simd.neg_f64s(fy));
        *cos = simd.select_f64s(apart, simd.div_f64s(dot, len), fx);
        // `f64::min(len / scale, 1)`: the length is not NaN.
        let d = simd.div_f64s(len, scale);
        *dist = simd.select_f64s(simd.less_than_f64s(d, k(1.0)), d, k(1.0));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::find_preset;
    use crate::index::wide::force_baseline;

    /// The observation written plainly, entry by entry, as it was before
    /// the lanes.
    fn plain(w: &World) -> Vec<f32> {
        let range = w.cfg.sonar.range;
        let diagonal = w.arena.width().hypot(w.arena.height());
        let near = w.cfg.collision.perception_range;
        let max = w.gain_max();
        let e_max = w.cfg.energy.e_max;
        let mut out = vec![0.0f32; w.agents.len() * OBSERVATION];
        for (i, o) in out.chunks_exact_mut(OBSERVATION).enumerate() {
            let p = &w.sensing.perceptions[i];
            let (pos, facing) = (w.agents.pos[i], w.agents.facing[i]);
            for (o, d) in o.iter_mut().zip(&p.scan.dist) {
                *o = (d / range).clamp(0.0, 1.0) as f32;
            }
            let towards = |q: Vec2, scale: f64| {
                let d = q - pos;
                let len = d.length();
                let (sin, cos) = if len > 0.0 {
                    (facing.perp_dot(d) / len, facing.dot(d) / len)
                } else {
                    (-facing.y, facing.x)
                };
                [sin as f32, cos as f32, (len / scale).min(1.0) as f32]
            };
            let none = [0.0, 0.0, 1.0];
            let food = p
                .food_target
                .map_or(none, |k| towards(w.food.points()[k].pos, diagonal));
            let target = p.sp_target.map_or(none, |q| towards(q, diagonal));
            let agent = p.nearest.as_ref().map_or(none, |nb| {
                let [sin, cos, _] = towards(w.agents.pos[nb.id as usize], near);
                [sin, cos, (nb.distance / near).min(1.0) as f32]
            });
            o[SONARS..SONARS + 3].copy_from_slice(&food);
            o[SONARS + 3..SONARS + 6].copy_from_slice(&target);
            o[SONARS + 6..SONARS + 9].copy_from_slice(&agent);
            o[SONARS + 9] = (w.agents.energy[i] / e_max) as f32;
            let [sp, wall] = w
                .steer_gains
                .get(i)
                .copied()
                .unwrap_or([w.cfg.steering.g_sp, w.cfg.steering.g_wall]);
            let g = [w.agents.g_fp[i], w.agents.g_col[i], sp, wall];
            for ((o, g), max) in o[SONARS + 10..].iter_mut().zip(g).zip(max) {
                *o = (g / max) as f32;
            }
        }
        out
    }

    #[test]
    fn lanes_write_the_plain_observation() {
        // Presets 1–3 over 400 steps, an observation every 7: agents near
        // and far, food targets and none, readings from 0 to the range.
        // The widest lanes, then the baseline's one, each to the bit.
        for baseline in [false, true] {
            force_baseline(baseline);
            for name in ["1", "2", "3"] {
                let mut w = World::new(find_preset(name).unwrap().config()).unwrap();
                let mut obs = vec![f32::NAN; w.agents.len() * OBSERVATION];
                let (mut fed, mut met) = (0, 0);
                for step in 0..400 {
                    if step % 7 == 0 {
                        w.observe(&mut obs);
                        let want = plain(&w);
                        assert_eq!(
                            obs.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                            want.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                            "preset {name}, step {step}, baseline {baseline}"
                        );
                        let p = &w.sensing.perceptions;
                        fed += p.iter().filter(|p| p.food_target.is_some()).count();
                        met += p.iter().filter(|p| p.nearest.is_some()).count();
                    }
                    w.step();
                }
                assert!(
                    fed > 0 && met > 0,
                    "preset {name}: targets {fed}, neighbours {met}"
                );
            }
        }
        force_baseline(false);
    }
}
