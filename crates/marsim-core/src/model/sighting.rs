//! What a sonar marks as searched (section 2.2: "When a agent sensed an
//! non-search area in the locomotion, the searched attribute is set").
//!
//! With `sonar.marks = "echo"` (the default) a sonar marks the piece of wall
//! its echo lands on; that is [`crate::model::perception`]'s work. With `"beam"`,
//! each sonar sees a beam `sonar.beam_deg` wide on each side of its axis,
//! and every unsearched point in a beam, within range and in line of sight,
//! is marked; half the sonar spacing (7.5°) tiles the whole ±60° fan. Only
//! walls hide points; agents do not (the map holds only walls).

use crate::index::wall_ids::WallIds;
use crate::model::geometry::{Segment, Vec2};
use crate::model::map::SearchMap;
use crate::model::sonar::{SONARS, Sonars};

/// Whether no wall but `own` (the one holding `to`) crosses the sight line
/// from `from` to `to`; `walls` (named through `ids`) must hold every
/// segment near the line.
pub fn in_sight(
    segments: &[Segment],
    walls: &[u32],
    ids: impl WallIds,
    from: Vec2,
    to: Vec2,
    own: u32,
) -> bool {
    let d = to - from;
    let len = d.length();
    if len == 0.0 {
        return true;
    }
    let dir = d / len;
    walls.iter().all(|&listed| {
        ids.id(listed) == own
            || (ids.segment(segments, listed))
                .ray_hit(from, dir)
                .is_none_or(|(s, _)| s >= len)
    })
}

/// What one agent's beams can see.
pub struct Beams<'a> {
    /// Sonar directions relative to the heading.
    pub sonars: &'a Sonars,
    /// Half-width of each beam, radians.
    pub half_width: f64,
    /// How far from the agent's centre points are marked.
    pub reach: f64,
}

/// The unsearched points inside the beams of an agent at `pos` facing
/// `facing` (unit), in reach and in sight of the walls `walls` (named
/// through `ids`), each once, in the map's fixed order, appended to `out`.
#[allow(clippy::too_many_arguments)]
pub fn sighted_points(
    b: &Beams,
    pos: Vec2,
    facing: Vec2,
    map: &SearchMap,
    segments: &[Segment],
    walls: &[u32],
    ids: impl WallIds,
    out: &mut Vec<u32>,
) {
    let axes: [Vec2; SONARS] = std::array::from_fn(|k| {
        let cs = b.sonars.offsets[k].cos_sin;
        Vec2::new(
            facing.x * cs.x - facing.y * cs.y,
            facing.x * cs.y + facing.y * cs.x,
        )
    });
    let cos_beam = libm::cos(b.half_width);
    map.for_each_unsearched_near(pos, b.reach, |k, q| {
        let d = q - pos;
        let len = d.length();
        if len > b.reach || len == 0.0 {
            return;
        }
        let seen = axes.iter().any(|u| d.dot(*u) >= len * cos_beam);
        if seen && in_sight(segments, walls, ids, pos, q, map.segment_of(k)) {
            out.push(k);
        }
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::index::wall_ids::Own;
    use crate::model::arena::Arena;

    #[test]
    fn a_wall_hides_what_lies_behind_it() {
        let segs = [
            Segment::new(Vec2::new(5.0, -1.0), Vec2::new(5.0, 1.0)),
            Segment::new(Vec2::new(8.0, -3.0), Vec2::new(8.0, 3.0)),
        ];
        let o = Vec2::ZERO;
        // The far wall's middle is behind the near wall.
        assert!(!in_sight(&segs, &[0, 1], Own, o, Vec2::new(8.0, 0.0), 1));
        // Its top end is not.
        assert!(in_sight(&segs, &[0, 1], Own, o, Vec2::new(8.0, 2.9), 1));
        // The near wall's own point is seen.
        assert!(in_sight(&segs, &[0, 1], Own, o, Vec2::new(5.0, 0.0), 0));
    }

    #[test]
    fn beams_see_the_wall_ahead_and_not_behind() {
        let cfg = crate::config::pre_calibration();
        let arena = Arena::new(&cfg.field, 20.0);
        let map = SearchMap::new(&arena, &cfg.map);
        let sonars = Sonars::new(15.0, 10.0);
        let b = Beams {
            sonars: &sonars,
            half_width: 7.5_f64.to_radians(),
            reach: 11.0,
        };
        let all: Vec<u32> = (0..arena.segments().len() as u32).collect();
        let mut out = Vec::new();
        // At (10, 5) facing down (−y): the bottom wall, 5 below, fills the fan.
        let pos = Vec2::new(10.0, 5.0);
        sighted_points(
            &b,
            pos,
            Vec2::new(0.0, -1.0),
            &map,
            arena.segments(),
            &all,
            Own,
            &mut out,
        );
        assert!(!out.is_empty());
        for &k in &out {
            let q = map.points()[k as usize];
            assert_eq!(q.y, 0.0, "{q:?}");
            // Within ±60° of straight down.
            assert!((q.x - pos.x).abs() <= 5.0 * 60f64.to_radians().tan() + 1e-9);
        }
        // Facing up, nothing within 11 is ahead.
        out.clear();
        sighted_points(
            &b,
            pos,
            Vec2::new(0.0, 1.0),
            &map,
            arena.segments(),
            &all,
            Own,
            &mut out,
        );
        assert!(out.is_empty(), "{out:?}");
    }
}
