//! The eight front sonars (section 3.2): "eight sonar sensors in front at
//! intervals of 15 degrees", range S_lim, seeing walls and other agents.
//!
//! Sonar `i` (0…7) points at `(3.5 − i) × spacing` from the heading, so sonar
//! 0 is the leftmost (+52.5°) and sonar 7 the rightmost (−52.5°); angles are
//! positive counter-clockwise. With this numbering eq (1) turns right
//! (negative) for an obstacle on the left (El_min < 3.5), i.e. away from it.
//! Each sonar is a ray from the body's centre; its reading is the distance
//! from the body's surface to the first wall or agent on the ray.

use crate::geometry::{Segment, Vec2, unit};

/// Number of sonars (the paper's eight; eq (1) is written for them).
pub const SONARS: usize = 8;

/// What a sonar's ray met first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Echo {
    /// Nothing within range.
    Nothing,
    /// Wall segment `segment`, at position `t ∈ [0, 1]` along it.
    Wall {
        /// The segment's index in the arena.
        segment: u32,
        /// Where along the segment.
        t: f64,
    },
    /// Another agent.
    Agent(u32),
}

/// One reading of all eight sonars.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scan {
    /// Distance from the body's surface to the echo, or the range if none.
    pub dist: [f64; SONARS],
    /// What each sonar met.
    pub echo: [Echo; SONARS],
}

impl Scan {
    /// The sonar with the nearest echo accepted by `keep`, and its distance
    /// (El_min and Dist of eq (1)); the lowest number wins a tie.
    pub fn nearest(&self, keep: impl Fn(&Echo) -> bool) -> Option<(usize, f64)> {
        (0..SONARS)
            .filter(|&i| keep(&self.echo[i]))
            .fold(None, |best: Option<(usize, f64)>, i| match best {
                Some((_, d)) if d <= self.dist[i] => best,
                _ => Some((i, self.dist[i])),
            })
    }
}

/// One sonar's direction relative to the heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Offset {
    /// The angle from the heading, radians: `(3.5 − i) × spacing`.
    pub angle: f64,
    /// `(cos, sin)` of the angle, to rotate the heading without trigonometry.
    pub cos_sin: Vec2,
}

/// The sonars' directions relative to the heading.
pub fn sonar_offsets(spacing_deg: f64) -> [Offset; SONARS] {
    std::array::from_fn(|i| {
        let angle = (3.5 - i as f64) * spacing_deg.to_radians();
        Offset {
            angle,
            cos_sin: unit(angle),
        }
    })
}

/// `v` rotated by the angle whose `(cos, sin)` is `cs`.
#[inline]
fn rotate(v: Vec2, cs: Vec2) -> Vec2 {
    Vec2::new(v.x * cs.x - v.y * cs.y, v.x * cs.y + v.y * cs.x)
}

/// The body the scan starts from.
#[derive(Clone, Copy, Debug)]
pub struct Body {
    /// Centre.
    pub pos: Vec2,
    /// Heading, radians.
    pub heading: f64,
    /// Radius.
    pub radius: f64,
}

/// A wall candidate prepared for many rays from one origin.
#[derive(Clone, Copy, Debug)]
pub struct WallTarget {
    id: u32,
    /// Segment start minus the ray origin.
    w: Vec2,
    /// Segment direction `b − a`.
    e: Vec2,
    /// `w × e`.
    w_cross_e: f64,
}

/// An agent candidate prepared for many rays from one origin.
#[derive(Clone, Copy, Debug)]
pub struct AgentTarget {
    id: u32,
    /// Ray origin minus the agent's centre.
    m: Vec2,
    /// `|m|² − radius²`.
    c: f64,
}

/// Prepares the candidate walls and agents (id, centre) for [`scan_prepared`],
/// dropping agents wholly behind the body, which no front ray can meet.
pub fn prepare(
    body: Body,
    segments: &[Segment],
    walls: &[u32],
    agents: &[(u32, Vec2)],
    agent_radius: f64,
    wall_out: &mut Vec<WallTarget>,
    agent_out: &mut Vec<AgentTarget>,
) {
    wall_out.clear();
    wall_out.extend(walls.iter().map(|&id| {
        let s = &segments[id as usize];
        let (w, e) = (s.a - body.pos, s.b - s.a);
        WallTarget {
            id,
            w,
            e,
            w_cross_e: w.perp_dot(e),
        }
    }));
    let forward = unit(body.heading);
    agent_out.clear();
    agent_out.extend(
        agents
            .iter()
            .filter(|(_, c)| (*c - body.pos).dot(forward) > -agent_radius)
            .map(|&(id, c)| {
                let m = body.pos - c;
                AgentTarget {
                    id,
                    m,
                    c: m.length_squared() - agent_radius * agent_radius,
                }
            }),
    );
}

/// Casts the eight rays of `body` up to `range` beyond its surface against
/// the candidate `walls` (ids into `segments`) and the candidate `agents`
/// (id, centre), each of radius `agent_radius`.
pub fn scan(
    body: Body,
    offsets: &[Offset; SONARS],
    range: f64,
    segments: &[Segment],
    walls: &[u32],
    agents: &[(u32, Vec2)],
    agent_radius: f64,
) -> Scan {
    let (mut w, mut a) = (Vec::new(), Vec::new());
    prepare(body, segments, walls, agents, agent_radius, &mut w, &mut a);
    scan_prepared(body, offsets, range, &w, &a)
}

/// [`scan`] over prepared candidates: the same ray–segment and ray–circle
/// tests as [`Segment::ray_hit`] and [`crate::geometry::ray_circle`], with
/// the per-candidate parts computed once instead of once per ray.
pub fn scan_prepared(
    body: Body,
    offsets: &[Offset; SONARS],
    range: f64,
    walls: &[WallTarget],
    agents: &[AgentTarget],
) -> Scan {
    let reach = range + body.radius;
    let mut out = Scan {
        dist: [range; SONARS],
        echo: [Echo::Nothing; SONARS],
    };
    let forward = unit(body.heading);
    for (k, off) in offsets.iter().enumerate() {
        let dir = rotate(forward, off.cos_sin);
        let mut best = reach;
        let mut echo = Echo::Nothing;
        for wt in walls {
            let denom = dir.perp_dot(wt.e);
            if denom == 0.0 {
                continue;
            }
            let s = wt.w_cross_e / denom;
            if s < 0.0 || s >= best {
                continue;
            }
            let t = wt.w.perp_dot(dir) / denom;
            if (0.0..=1.0).contains(&t) {
                best = s;
                echo = Echo::Wall { segment: wt.id, t };
            }
        }
        for at in agents {
            let b = at.m.dot(dir);
            if at.c <= 0.0 {
                best = 0.0;
                echo = Echo::Agent(at.id);
                continue;
            }
            let disc = b * b - at.c;
            if b > 0.0 || disc < 0.0 {
                continue;
            }
            let s = -b - disc.sqrt();
            if s < best {
                best = s;
                echo = Echo::Agent(at.id);
            }
        }
        if !matches!(echo, Echo::Nothing) {
            out.dist[k] = (best - body.radius).max(0.0);
            out.echo[k] = echo;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wall across the field 6 units ahead of an agent at the origin
    /// facing +x. Picture (agent `>`, wall `|`):
    ///
    /// ```text
    ///   0 ·        |      sonar 0 (+52.5°) meets the wall at x = 6
    ///     ·  ·     |
    ///   > · · · · ·|      sonars 3, 4 (±7.5°) meet it first
    ///     ·  ·     |
    ///   7 ·        |      sonar 7 (−52.5°)
    /// ```
    #[test]
    fn wall_ahead_seen_by_all_sonars_nearest_in_the_middle() {
        let segs = [Segment::new(Vec2::new(6.0, -20.0), Vec2::new(6.0, 20.0))];
        let body = Body {
            pos: Vec2::ZERO,
            heading: 0.0,
            radius: 1.0,
        };
        let s = scan(body, &sonar_offsets(15.0), 10.0, &segs, &[0], &[], 1.0);
        // Sonar at angle a meets x = 6 at 6 / cos a from the centre.
        let expect = |deg: f64| 6.0 / deg.to_radians().cos() - 1.0;
        assert!((s.dist[3] - expect(7.5)).abs() < 1e-12);
        assert!((s.dist[0] - expect(52.5)).abs() < 1e-12);
        assert_eq!(s.dist[0], s.dist[7]);
        assert_eq!(
            s.nearest(|e| matches!(e, Echo::Wall { .. })),
            Some((3, s.dist[3]))
        );
        // t along the wall: y = 6·tan(52.5°) on a wall from y = −20 to 20.
        let Echo::Wall { t, .. } = s.echo[0] else {
            panic!()
        };
        assert!((t - (20.0 + 6.0 * 52.5f64.to_radians().tan()) / 40.0).abs() < 1e-12);
    }

    #[test]
    fn agent_on_the_left_is_seen_by_left_sonars_only() {
        let body = Body {
            pos: Vec2::ZERO,
            heading: 0.0,
            radius: 1.0,
        };
        // An agent at bearing 45°, distance 5: sonar 0 (+52.5°) and 1 (+37.5°).
        let c = 5.0 * Vec2::new(45f64.to_radians().cos(), 45f64.to_radians().sin());
        let s = scan(body, &sonar_offsets(15.0), 10.0, &[], &[], &[(7, c)], 1.0);
        assert_eq!(s.echo[0], Echo::Agent(7));
        assert_eq!(s.echo[1], Echo::Agent(7));
        for k in 2..SONARS {
            assert_eq!(s.echo[k], Echo::Nothing);
            assert_eq!(s.dist[k], 10.0);
        }
    }

    #[test]
    fn nothing_beyond_range() {
        let segs = [Segment::new(Vec2::new(12.0, -20.0), Vec2::new(12.0, 20.0))];
        let body = Body {
            pos: Vec2::ZERO,
            heading: 0.0,
            radius: 1.0,
        };
        let s = scan(body, &sonar_offsets(15.0), 10.0, &segs, &[0], &[], 1.0);
        // 12 / cos 7.5° − 1 > 10: nothing at all.
        assert!(s.echo.iter().all(|e| *e == Echo::Nothing));
    }
}
