//! The eight front sonars (section 3.2): "eight sonar sensors in front at
//! intervals of 15 degrees", range S_lim, seeing walls and other agents.
//!
//! Sonar `i` (0…7) points at `(3.5 − i) × spacing` from the heading, so sonar
//! 0 is the leftmost (+52.5°) and sonar 7 the rightmost (−52.5°); angles are
//! positive counter-clockwise. With this numbering eq (1) turns right
//! (negative) for an obstacle on the left (El_min < 3.5), i.e. away from it.
//! Each sonar is a ray from the body's centre; its reading is the distance
//! from the body's surface to the first wall or agent on the ray.

use crate::geometry::{Segment, Vec2, ray_circle, unit};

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

/// The sonars' angles from the heading, in radians: `(3.5 − i) × spacing`.
pub fn sonar_offsets(spacing_deg: f64) -> [f64; SONARS] {
    std::array::from_fn(|i| (3.5 - i as f64) * spacing_deg.to_radians())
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

/// Casts the eight rays of `body` up to `range` beyond its surface against
/// the candidate `walls` (ids into `segments`) and the candidate `agents`
/// (id, centre), each of radius `agent_radius`.
pub fn scan(
    body: Body,
    offsets: &[f64; SONARS],
    range: f64,
    segments: &[Segment],
    walls: &[u32],
    agents: &[(u32, Vec2)],
    agent_radius: f64,
) -> Scan {
    let reach = range + body.radius;
    let mut out = Scan {
        dist: [range; SONARS],
        echo: [Echo::Nothing; SONARS],
    };
    for (k, off) in offsets.iter().enumerate() {
        let dir = unit(body.heading + off);
        let mut best = reach;
        let mut echo = Echo::Nothing;
        for &i in walls {
            if let Some((s, t)) = segments[i as usize].ray_hit(body.pos, dir)
                && s < best
            {
                best = s;
                echo = Echo::Wall { segment: i, t };
            }
        }
        for &(j, c) in agents {
            if let Some(s) = ray_circle(body.pos, dir, c, agent_radius)
                && s < best
            {
                best = s;
                echo = Echo::Agent(j);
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
