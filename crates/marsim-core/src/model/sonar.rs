//! The eight front sonars (section 3.2): "eight sonar sensors in front at
//! intervals of 15 degrees", range S_lim, seeing walls and other agents.
//!
//! Sonar `i` (0…7) points at `(3.5 − i) × spacing` from the heading, so sonar
//! 0 is the leftmost (+52.5°) and sonar 7 the rightmost (−52.5°); angles are
//! positive counter-clockwise. With this numbering eq (1) turns right
//! (negative) for an obstacle on the left (El_min < 3.5), i.e. away from it.
//! Each sonar is a ray from the body's centre; its reading is the distance
//! from the body's surface to the first wall or agent on the ray.

use crate::index::wall_ids::{Own, WallIds};
use crate::model::geometry::{Segment, Vec2, unit};

mod cast;
mod reading;
use cast::{Rays, cast, cast_in};
use reading::NOTHING;
pub use reading::{Echo, Scan};

/// Number of sonars (the paper's eight; eq (1) is written for them).
pub const SONARS: usize = 8;

/// One sonar's direction relative to the heading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Offset {
    /// The angle from the heading, radians: `(3.5 − i) × spacing`.
    pub angle: f64,
    /// `(cos, sin)` of the angle, to rotate the heading without trigonometry.
    pub cos_sin: Vec2,
}

/// The eight sonars of every agent: their directions and range S_lim.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sonars {
    /// Each sonar's direction relative to the heading.
    pub offsets: [Offset; SONARS],
    /// Detection range S_lim beyond the body's surface, field units.
    pub range: f64,
    /// The offsets' `(cos, sin)`, lane by lane: the rays of a body facing +x.
    pub(crate) fan: Rays,
    /// Whether the fan is at most a half-turn wide ([`Fan`]), worked out
    /// once, not per candidate.
    narrow: bool,
}

impl Sonars {
    /// Sonars `spacing_deg` apart with range `range`.
    pub fn new(spacing_deg: f64, range: f64) -> Self {
        let offsets = sonar_offsets(spacing_deg);
        Self {
            offsets,
            range,
            fan: Rays {
                dx: offsets.map(|o| o.cos_sin.x),
                dy: offsets.map(|o| o.cos_sin.y),
            },
            narrow: offsets[0].angle <= std::f64::consts::FRAC_PI_2,
        }
    }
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
    /// `(cos, sin)` of the heading.
    pub facing: Vec2,
    /// Radius.
    pub radius: f64,
}

impl Body {
    /// A body at `pos` facing `heading`.
    pub fn new(pos: Vec2, heading: f64, radius: f64) -> Self {
        Self {
            pos,
            heading,
            facing: unit(heading),
            radius,
        }
    }
}

/// A wall candidate prepared for many rays from one origin.
#[derive(Clone, Copy, Debug)]
pub(crate) struct WallTarget {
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
pub(crate) struct AgentTarget {
    id: u32,
    /// Ray origin minus the agent's centre.
    m: Vec2,
    /// `|m|² − radius²`.
    c: f64,
}

/// Candidates prepared for one scan; reused between scans.
#[derive(Clone, Debug, Default)]
pub(crate) struct Targets {
    forward: Vec2,
    walls: Vec<WallTarget>,
    agents: Vec<AgentTarget>,
}

/// The edges of one body's fan of rays, which culling tests candidates
/// against: the rays span a fan from sonar 7 (right) to sonar 0 (left).
/// When it is at most a half-turn wide it is convex, so a segment with both
/// ends beyond one edge of the fan, or a disc wholly beyond an edge by more
/// than its radius, cannot meet a ray.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Fan {
    left: Vec2,
    right: Vec2,
    narrow: bool,
    /// The edges' x and y, the right one negated, lane by lane: a disc's
    /// two tests at once ([`Targets::add_agent`]).
    edges_x: Vec2,
    edges_y: Vec2,
}

impl Targets {
    /// Clears the candidates and starts a scan of `body`: the edges of its
    /// fan, for [`Targets::add_walls`] and [`Targets::add_agent`].
    #[inline(always)]
    pub(crate) fn begin(&mut self, body: Body, sonars: &Sonars) -> Fan {
        let offsets = &sonars.offsets;
        let forward = body.facing;
        self.forward = forward;
        self.walls.clear();
        self.agents.clear();
        let left = rotate(forward, offsets[0].cos_sin);
        let right = rotate(forward, offsets[SONARS - 1].cos_sin);
        Fan {
            left,
            right,
            narrow: sonars.narrow,
            edges_x: Vec2::new(left.x, -right.x),
            edges_y: Vec2::new(left.y, -right.y),
        }
    }

    /// Adds the walls `walls` (ids into `segments`) but those wholly beyond
    /// an edge of `fan` (the range is the scan's to test: a wall test in
    /// lanes costs less than a distance).
    #[inline(always)]
    pub(crate) fn add_walls(&mut self, body: Body, fan: Fan, segments: &[Segment], walls: &[u32]) {
        self.add_walls_named(body, fan, segments, walls, Own);
    }

    /// [`Targets::add_walls`] of the listed `walls` as `ids` names them.
    #[inline(always)]
    pub(crate) fn add_walls_named(
        &mut self,
        body: Body,
        fan: Fan,
        segments: &[Segment],
        walls: &[u32],
        ids: impl WallIds,
    ) {
        let Fan {
            left,
            right,
            narrow,
            ..
        } = fan;
        let in_fan = |s: &Segment| {
            let (a, b) = (s.a - body.pos, s.b - body.pos);
            let beyond_left = left.perp_dot(a) > 0.0 && left.perp_dot(b) > 0.0;
            let beyond_right = right.perp_dot(a) < 0.0 && right.perp_dot(b) < 0.0;
            !narrow || !(beyond_left || beyond_right)
        };
        for &listed in walls {
            let s = ids.segment(segments, listed);
            if in_fan(&s) {
                let (w, e) = (s.a - body.pos, s.b - s.a);
                self.walls.push(WallTarget {
                    id: ids.id(listed),
                    w,
                    e,
                    w_cross_e: w.perp_dot(e),
                });
            }
        }
    }

    /// Adds agent `id` of radius `r` centred at `c`, `d2` the square of its
    /// distance from `body`, unless it lies wholly beyond an edge of `fan`.
    #[inline(always)]
    pub(crate) fn add_agent(&mut self, body: Body, fan: Fan, id: u32, c: Vec2, d2: f64, r: f64) {
        let v = c - body.pos;
        // `left.perp_dot(v)` and `−right.perp_dot(v)` side by side, each to
        // the bit (a negation is exact, and rounding is symmetric): within
        // `r` of both edges' inner sides.
        let beyond = fan.edges_x * v.y - fan.edges_y * v.x;
        if !fan.narrow || (beyond.x <= r && beyond.y <= r) {
            // |m|² is |v|² to the bit.
            self.agents.push(AgentTarget {
                id,
                m: body.pos - c,
                c: d2 - r * r,
            });
        }
    }
}

/// Prepares the candidate walls and agents (id, centre) for [`scan_prepared`]:
/// [`Targets::begin`], [`Targets::add_walls`], then [`Targets::add_agent`]
/// for each agent.
pub(crate) fn prepare(
    body: Body,
    sonars: &Sonars,
    segments: &[Segment],
    walls: &[u32],
    agents: &[(u32, Vec2)],
    agent_radius: f64,
    out: &mut Targets,
) {
    let fan = out.begin(body, sonars);
    out.add_walls(body, fan, segments, walls);
    for &(id, c) in agents {
        let d2 = (body.pos - c).length_squared();
        out.add_agent(body, fan, id, c, d2, agent_radius);
    }
}

/// Casts the eight rays of `body` up to the range beyond its surface against
/// the candidate `walls` (ids into `segments`) and the candidate `agents`
/// (id, centre), each of radius `agent_radius`.
pub fn scan(
    body: Body,
    sonars: &Sonars,
    segments: &[Segment],
    walls: &[u32],
    agents: &[(u32, Vec2)],
    agent_radius: f64,
) -> Scan {
    let mut targets = Targets::default();
    prepare(
        body,
        sonars,
        segments,
        walls,
        agents,
        agent_radius,
        &mut targets,
    );
    let mut out = Scan::default();
    scan_prepared(body, sonars, &targets, &mut out);
    out
}

/// [`scan`] over prepared candidates, into `out`: the same ray–segment and ray–circle
/// tests as [`Segment::ray_hit`] and [`crate::model::geometry::ray_circle`], laid
/// out candidate by candidate over the eight rays, without branches, so that
/// the rays run in vector lanes (four where the CPU has AVX2, see [`cast`]).
#[inline(always)]
pub(crate) fn scan_prepared(body: Body, sonars: &Sonars, targets: &Targets, out: &mut Scan) {
    if !nothing_in_range(sonars, targets, out) {
        cast(&sonars.fan, sonars.range, body.radius, targets, out);
    }
}

/// [`scan_prepared`] in the lanes of `simd`, for a caller already
/// dispatched.
#[inline(always)]
pub(crate) fn scan_prepared_in<S: pulp::Simd>(
    simd: S,
    body: Body,
    sonars: &Sonars,
    targets: &Targets,
    out: &mut Scan,
) {
    if !nothing_in_range(sonars, targets, out) {
        cast_in(simd, &sonars.fan, sonars.range, body.radius, targets, out);
    }
}

/// Writes the reading of no echo and says so, when there is no candidate
/// (most agents of a sparse swarm have nothing in range).
#[inline(always)]
fn nothing_in_range(sonars: &Sonars, targets: &Targets, out: &mut Scan) -> bool {
    let none = targets.walls.is_empty() && targets.agents.is_empty();
    if none {
        out.dist = [sonars.range; SONARS];
        out.tag = [NOTHING; SONARS];
    }
    none
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::geometry::ray_circle;
    use proptest::prelude::*;

    /// The scan written plainly: every ray against every candidate with
    /// [`Segment::ray_hit`] and [`ray_circle`], no culling.
    fn naive_scan(
        body: Body,
        sonars: &Sonars,
        segs: &[Segment],
        agents: &[(u32, Vec2)],
        r: f64,
    ) -> Scan {
        let forward = unit(body.heading);
        let mut dist = [sonars.range; SONARS];
        let mut echoes = [Echo::Nothing; SONARS];
        for (k, off) in sonars.offsets.iter().enumerate() {
            let dir = rotate(forward, off.cos_sin);
            let mut best = sonars.range + body.radius;
            let mut echo = Echo::Nothing;
            for (i, sg) in segs.iter().enumerate() {
                if let Some((s, t)) = sg.ray_hit(body.pos, dir)
                    && s < best
                {
                    (best, echo) = (
                        s,
                        Echo::Wall {
                            segment: i as u32,
                            t,
                        },
                    );
                }
            }
            for &(j, c) in agents {
                if let Some(s) = ray_circle(body.pos, dir, c, r)
                    && s < best
                {
                    (best, echo) = (s, Echo::Agent(j));
                }
            }
            if echo != Echo::Nothing {
                dist[k] = (best - body.radius).max(0.0);
                echoes[k] = echo;
            }
        }
        Scan::new(dist, echoes)
    }

    proptest! {
        /// Culling and the branch-free layout change nothing, to the bit,
        /// for any fan width (culling is off beyond a half-turn).
        #[test]
        fn prepared_scan_equals_naive_scan(
            heading in -3.2f64..3.2,
            spacing in 1.0f64..45.0,
            walls in prop::collection::vec(((-15.0f64..15.0, -15.0f64..15.0), (-15.0f64..15.0, -15.0f64..15.0)), 0..8),
            agents in prop::collection::vec((-14.0f64..14.0, -14.0f64..14.0), 0..8),
        ) {
            let segs: Vec<Segment> = walls.iter().map(|&((ax, ay), (bx, by))| Segment::new(Vec2::new(ax, ay), Vec2::new(bx, by))).collect();
            let ids: Vec<u32> = (0..segs.len() as u32).collect();
            let others: Vec<(u32, Vec2)> = agents.iter().enumerate()
                .map(|(j, &(x, y))| (j as u32, Vec2::new(x, y)))
                .filter(|(_, c)| c.length() >= 2.0)
                .collect();
            let body = Body::new(Vec2::ZERO, heading, 1.0);
            let sonars = Sonars::new(spacing, 10.0);
            let fast = scan(body, &sonars, &segs, &ids, &others, 1.0);
            let slow = naive_scan(body, &sonars, &segs, &others, 1.0);
            prop_assert_eq!(fast, slow);
        }
    }

    #[test]
    fn a_wide_fan_sees_behind() {
        // Sonars 40° apart reach ±140°: an agent at bearing +135° is seen by
        // sonar 0, which a front-only cull would miss.
        let body = Body::new(Vec2::ZERO, 0.0, 1.0);
        let c = 5.0 * unit(135f64.to_radians());
        let s = scan(body, &Sonars::new(40.0, 10.0), &[], &[], &[(3, c)], 1.0);
        assert_eq!(s.echo(0), Echo::Agent(3));
    }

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
        let body = Body::new(Vec2::ZERO, 0.0, 1.0);
        let s = scan(body, &Sonars::new(15.0, 10.0), &segs, &[0], &[], 1.0);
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
        let Echo::Wall { t, .. } = s.echo(0) else {
            panic!()
        };
        assert!((t - (20.0 + 6.0 * 52.5f64.to_radians().tan()) / 40.0).abs() < 1e-12);
    }

    #[test]
    fn agent_on_the_left_is_seen_by_left_sonars_only() {
        let body = Body::new(Vec2::ZERO, 0.0, 1.0);
        // An agent at bearing 45°, distance 5: sonar 0 (+52.5°) and 1 (+37.5°).
        let c = 5.0 * unit(45f64.to_radians());
        let s = scan(body, &Sonars::new(15.0, 10.0), &[], &[], &[(7, c)], 1.0);
        assert_eq!(s.echo(0), Echo::Agent(7));
        assert_eq!(s.echo(1), Echo::Agent(7));
        for k in 2..SONARS {
            assert_eq!(s.echo(k), Echo::Nothing);
            assert_eq!(s.dist[k], 10.0);
        }
    }

    #[test]
    fn nothing_beyond_range() {
        let segs = [Segment::new(Vec2::new(12.0, -20.0), Vec2::new(12.0, 20.0))];
        let body = Body::new(Vec2::ZERO, 0.0, 1.0);
        let s = scan(body, &Sonars::new(15.0, 10.0), &segs, &[0], &[], 1.0);
        // 12 / cos 7.5° − 1 > 10: nothing at all.
        assert!(s.echoes().iter().all(|e| *e == Echo::Nothing));
    }
}
