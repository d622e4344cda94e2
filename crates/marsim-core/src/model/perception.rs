//! Sense and decide (section 3.2, the first boxes of Figure 4): what each
//! agent senses from the step's snapshot, and the heading it chooses.
//!
//! Every agent reads the same snapshot (positions, gains, map and food as they
//! were when the step began), so the order in which agents are processed
//! cannot bias the result, and the agents can be processed in parallel.

use crate::config::{Config, NearestAgent, SonarMarks, WallSense};
use crate::index::best_areas::BestAreas;
use crate::index::kept::Kept;
use crate::index::spatial::Grid;
use crate::index::wall_ids::WallIds;
use crate::model::arena::Arena;
use crate::model::collision::{Inference, RuleBase};
use crate::model::food::{Food, FoodId};
use crate::model::geometry::{Vec2, angles_of_in, turn_from};
use crate::model::map::SearchMap;
use crate::model::sighting::{Beams, sighted_points};
use crate::model::sonar::{Body, Scan, Sonars, Targets, scan_prepared_in};
use crate::model::steering::{
    Angles, Gains, map_search_sum, map_search_turn, steering_angle, wall_avoidance_angle,
};

/// The nearest other agent, as perceived.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Neighbour {
    /// Its index.
    pub id: u32,
    /// Centre distance D_r, field units.
    pub distance: f64,
    /// Bearing from the heading, radians, positive to the left.
    pub bearing: f64,
}

/// Everything one agent sensed and decided in a step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Perception {
    /// The eight sonar readings.
    pub scan: Scan,
    /// The nearest other agent within `collision.perception_range`.
    pub nearest: Option<Neighbour>,
    /// Index of the food point steered to.
    pub food_target: Option<usize>,
    /// Distance to that food point (infinite without one).
    pub food_distance: f64,
    /// The Search Point steered to.
    pub sp_target: Option<Vec2>,
    /// The four steering angles (ΔS_col's fuzzy inference:
    /// [`crate::World::fuzzy`]).
    pub angles: Angles,
    /// The chosen heading θ, eq (2).
    pub theta: f64,
}

/// The little of a [`Perception`] that the phases after the move read,
/// kept apart in a short record so that those passes over all the agents
/// read memory in sequence (a perception is about 300 bytes).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Brief {
    /// [`Perception::food_distance`].
    pub food_distance: f64,
    /// The distance D_r of [`Perception::nearest`], if any.
    pub nearest: Option<f64>,
}

impl Brief {
    /// The brief of `p`.
    pub fn of(p: &Perception) -> Self {
        Self {
            food_distance: p.food_distance,
            nearest: p.nearest.map(|n| n.distance),
        }
    }
}

/// The read-only world an agent perceives.
pub struct Snapshot<'a> {
    /// The run's configuration.
    pub cfg: &'a Config,
    /// Walls.
    pub arena: &'a Arena,
    /// The map as it was when the step began.
    pub map: &'a SearchMap,
    /// The food points.
    pub food: &'a Food,
    /// The fuzzy rules.
    pub rules: &'a RuleBase,
    /// Agent positions.
    pub pos: &'a [Vec2],
    /// Agent headings.
    pub heading: &'a [f64],
    /// `(cos, sin)` of the headings.
    pub facing: &'a [Vec2],
    /// Food point gains.
    pub g_fp: &'a [f64],
    /// Collision avoidance gains.
    pub g_col: &'a [f64],
    /// The food point each agent visited last.
    pub last_food: &'a [Option<FoodId>],
    /// Agents indexed by position.
    pub agent_grid: &'a Grid,
    /// The areas with the highest non-search rate.
    pub best_areas: &'a BestAreas,
    /// Sonar angles from the heading.
    pub sonars: &'a Sonars,
    /// The radius of each agent's close list (see [`perceive`]), if
    /// sensing's neighbourhood covers it (`None`: the lists stay empty).
    pub close_reach: Option<f64>,
}

/// Reusable buffers for one worker.
#[derive(Default)]
pub(crate) struct Scratch {
    walls: Vec<u32>,
    targets: Targets,
    sighted: Vec<u32>,
}

/// Sense, then decide, for agent `i` (Figure 4's first two boxes), into
/// `out` (written in place); what the phases after read at once goes
/// beside it, not into it (a perception is rewritten every step, and at
/// many worlds or agents its writes miss the cache): the search points its
/// sonars mark are appended to `marks`, each once, and its close agents to
/// `close`: the others whose centres lie within
/// [`crate::index::move_groups::reach`] of it (those its move may meet), in
/// a fixed order, when sensing reaches that far (see
/// [`Snapshot::close_reach`]); none otherwise. `close` is the work item's
/// [`crate::index::move_groups::Listed`], open for this agent's list, which
/// sensing writes in place. `kept` holds the agent's nearest answers of the
/// step before (see [`crate::index::kept`]).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn perceive<S: pulp::Simd, W: WallIds>(
    simd: S,
    s: &Snapshot,
    i: usize,
    scratch: &mut Scratch,
    close: &mut Vec<u32>,
    kept: &mut Kept,
    out: &mut Perception,
    marks: &mut Vec<u32>,
) {
    // The agent's own place, read once for both.
    let body = Body {
        pos: s.pos[i],
        heading: s.heading[i],
        facing: s.facing[i],
        radius: s.cfg.agents.radius,
    };
    let closest = sense::<S, W>(simd, s, i, body, scratch, close, out);
    decide(simd, s, i, body, closest, kept, out);
    match s.cfg.sonar.marks {
        // The unsearched points the echoes land on.
        SonarMarks::Echo => {
            let limit = s.cfg.sonar.mark_fraction * s.cfg.sonar.range;
            new_points(simd, &out.scan, s.map, limit, marks);
        }
        // The unsearched points in the beams, in range and in sight.
        SonarMarks::Beam => marks.extend_from_slice(&scratch.sighted),
    }
}

/// The nearest other agent as sensed: its id, centre and squared distance.
type Closest = Option<(u32, Vec2, f64)>;

/// Sense, from the snapshot, for agent `i` at `body` (its place, which
/// [`perceive`] reads once for both halves): the eight sonars into `out`,
/// the close agents appended to `close`; the nearest other agent, returned.
#[inline(always)]
fn sense<S: pulp::Simd, W: WallIds>(
    simd: S,
    s: &Snapshot,
    i: usize,
    body: Body,
    scratch: &mut Scratch,
    close: &mut Vec<u32>,
    out: &mut Perception,
) -> Closest {
    let cfg = s.cfg;
    let (p, r) = (body.pos, body.radius);
    let range = cfg.sonar.range;

    // Walls and agents near enough to matter, then the sonars.
    let (walls, ids) = s.arena.walls_listed::<W>(p, range + r, &mut scratch.walls);
    let reach = (range + 2.0 * r).max(cfg.collision.perception_range);
    let targets = &mut scratch.targets;
    let fan = targets.begin(body, s.sonars);
    // The nearest within the perception range, found on the way: the lower
    // id on a tie.
    let range2 = cfg.collision.perception_range.powi(2);
    // A ray meets no body whose centre lies beyond range + 2r (a hair of
    // slack for rounding): only nearer agents are sonar candidates.
    let seen2 = ((range + 2.0 * r) * (1.0 + 1e-9)).powi(2);
    // The move phase's predicate for a pair within reach, exactly.
    let close2 = s.close_reach.map_or(f64::NEG_INFINITY, |c| c * c);
    let mut closest: Closest = None;
    s.agent_grid.for_each_point_near(p, reach, |j, q| {
        let d2 = (q - p).length_squared();
        if j as usize != i && d2 <= reach * reach {
            if d2 <= seen2 {
                targets.add_agent(body, fan, j, q, d2, r);
            }
            if d2 < close2 {
                close.push(j);
            }
            if d2 <= range2 && closest.is_none_or(|(bj, _, bd)| d2 < bd || (d2 == bd && j < bj)) {
                closest = Some((j, q, d2));
            }
        }
    });
    let segments = s.arena.segments();
    targets.add_walls_named(body, fan, segments, walls, ids);
    scan_prepared_in(simd, body, s.sonars, targets, &mut out.scan);
    scratch.sighted.clear();
    if cfg.sonar.marks == SonarMarks::Beam {
        let beams = Beams {
            sonars: s.sonars,
            half_width: cfg.sonar.beam_deg.to_radians(),
            reach: cfg.sonar.mark_fraction * range + r,
        };
        sighted_points(
            &beams,
            p,
            body.facing,
            s.map,
            segments,
            walls,
            ids,
            &mut scratch.sighted,
        );
    }
    if closest.is_none() && cfg.collision.nearest == NearestAgent::AnyDistance {
        closest = s
            .agent_grid
            .nearest(
                p,
                None,
                |_| true,
                |j| (j as usize != i).then(|| (s.pos[j as usize] - p).length_squared()),
            )
            .map(|(j, _)| {
                let q = s.pos[j as usize];
                (j, q, (q - p).length_squared())
            });
    }
    closest
}

/// Decide, for agent `i` at `body`, from what `out` sensed: the four
/// steering angles, then θ by eq (2), into `out`.
#[inline(always)]
fn decide<S: pulp::Simd>(
    simd: S,
    s: &Snapshot,
    i: usize,
    body: Body,
    closest: Closest,
    kept: &mut Kept,
    out: &mut Perception,
) {
    let cfg = s.cfg;
    let (p, heading) = (body.pos, body.heading);
    let range = cfg.sonar.range;
    let sc = &out.scan;
    let food_target = s.food.nearest_kept(p, s.last_food[i], &mut kept.food);
    let sp_target = s.map.search_target_kept(p, s.best_areas, &cfg.map, kept);
    // The three directions, as `food_point_angle`, `map_search_angle` and
    // the bearing take them, at once.
    let to_food = food_target.map(|k| s.food.points()[k].pos - p);
    let speed = cfg.agents.speed;
    let sp_sum =
        sp_target.and_then(|t| map_search_sum(p, body.facing, speed, t, cfg.steering.sp_angle));
    // Two lanes when no agent is near (about half the time).
    let [to_food, sp_sum, to_nearest] = match closest {
        Some((_, q, _)) => angles_of_in(simd, [to_food, sp_sum, Some(q - p)]),
        None => {
            let [f, s] = angles_of_in(simd, [to_food, sp_sum]);
            [f, s, None]
        }
    };
    let fp = to_food.map_or(0.0, |a| turn_from(heading, a));
    let sp = sp_sum.map_or(0.0, |a| {
        map_search_turn(turn_from(heading, a), cfg.steering.sp_angle)
    });
    let nearest = closest.zip(to_nearest).map(|((id, _, d2), a)| Neighbour {
        id,
        distance: d2.sqrt(),
        bearing: turn_from(heading, a),
    });
    let col = fuzzy_angle(s.rules, cfg, nearest);
    let wall = sc
        .nearest_in(simd, cfg.steering.wall_sense == WallSense::Walls)
        .map_or(0.0, |(el, d)| {
            wall_avoidance_angle(el, d, range, cfg.steering.wall_r)
        });
    let angles = Angles { fp, col, wall, sp };
    let gains = Gains {
        fp: s.g_fp[i],
        col: s.g_col[i],
        wall: cfg.steering.g_wall,
        sp: cfg.steering.g_sp,
    };
    let theta = steering_angle(heading, cfg.steering.g_s, angles, gains);

    out.nearest = nearest;
    out.food_target = food_target;
    out.food_distance =
        food_target.map_or(f64::INFINITY, |k| (s.food.points()[k].pos - p).length());
    out.sp_target = sp_target;
    out.angles = angles;
    out.theta = theta;
}

/// The fuzzy inference behind ΔS_col (Figure 3's rules) for the nearest
/// agent `nearest` as perceived, D_r in units of D_c: nothing fires
/// without one.
pub(crate) fn fuzzy(rules: &RuleBase, cfg: &Config, nearest: Option<Neighbour>) -> Inference {
    nearest
        .map(|n| rules.infer(n.distance / cfg.collision.danger_radius, n.bearing))
        .unwrap_or_default()
}

/// [`fuzzy`]'s angle ΔS_col alone, what the agent steers by.
#[inline(always)]
fn fuzzy_angle(rules: &RuleBase, cfg: &Config, nearest: Option<Neighbour>) -> f64 {
    // A `match`, not `map_or`: the rules inline into the dispatched body.
    match nearest {
        Some(n) => rules.angle(n.distance / cfg.collision.danger_radius, n.bearing),
        None => 0.0,
    }
}

/// Appends to `marks` the unsearched points the scan's wall echoes within
/// `limit` of the body land on, each once, in the sonars' order.
#[inline(always)]
fn new_points<S: pulp::Simd>(
    simd: S,
    sc: &Scan,
    map: &SearchMap,
    limit: f64,
    marks: &mut Vec<u32>,
) {
    let before = marks.len();
    let searched = map.searched();
    // A wall mapped end to end has nothing left to mark.
    let unmapped = sc
        .walls_within(simd, limit)
        .filter(|&(s, _)| !map.segment_searched(s));
    for (segment, t) in unmapped {
        let k = map.point_at(segment, t);
        if !searched[k as usize] && !marks[before..].contains(&k) {
            marks.push(k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every step rewrites every agent's perception, and at many worlds or
    /// agents those writes miss the cache (issue 33: 64 worlds of 20 agents
    /// missed it 21 % fewer times once the lists went beside it), so a
    /// field added here should be one the phases after sensing cannot do
    /// without: they read the rest from the hand-offs beside it.
    #[test]
    fn a_perception_stays_small() {
        let size = std::mem::size_of::<Perception>();
        assert!(size <= 320, "a perception takes {size} bytes");
    }
}
