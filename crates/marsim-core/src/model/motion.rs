//! Locomotion (Figure 4, "move"): each agent turns to its chosen heading θ
//! and advances at constant speed, unless the move is blocked.
//!
//! A move is blocked when its end would come within one radius of a wall or
//! obstacle, when its path would cross a wall, or when its end would overlap
//! another agent. Then, with `on_block = "slide"` (the default), the part of
//! the step pointing into the obstacle is removed and the remainder, along
//! the obstacle, is tried once; with `"stop"`, or if the slide is blocked too,
//! the agent stays where it is. Either way it keeps its new heading and the
//! block is counted. Moves are applied one agent at a time, so that no two
//! bodies ever overlap, starting each step at a different agent
//! (`step mod n`) so that no agent always moves first. (Agents too far
//! apart to touch move side by side, see [`crate::index::move_groups`], with the
//! same result.)

use std::marker::PhantomData;

use rayon::prelude::*;

use crate::config::OnBlock;
use crate::index::move_groups::{MoveGroups, Near};
use crate::index::par_loop;
use crate::index::sincos::LANES;
use crate::index::wall_ids::{Own, TileIds, WallIds};
use crate::model::arena::Arena;
use crate::model::geometry::{Vec2, units_into_in};

pub(crate) mod order;
pub use order::{Stride, move_order};

/// How many moves a step blocked, by cause.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Blocked {
    /// Moves stopped by a wall or obstacle.
    pub wall: u32,
    /// Moves stopped by another agent.
    pub agent: u32,
}

/// What stopped a move, and the unit normal pointing away from it.
enum Block {
    Wall(Vec2),
    Agent(Vec2),
}

/// Reusable buffers of the move phase.
#[derive(Clone, Debug, Default)]
pub struct MoveScratch {
    groups: MoveGroups,
    /// Positions in group order while the groups move.
    cur: Vec<Vec2>,
    /// Groups even below [`SMALL_SWARM`] (for the tests).
    always_group: bool,
    /// The wall list of a move phase of one group (a small swarm's).
    walls: Vec<u32>,
}

/// Agents turned by one task.
const TURN_CHUNK: usize = 1024;

/// Groups of at most this many are moved by one task together.
const PAR_GROUPS: usize = 64;

/// Below this many agents the move phase is one group: splitting costs more
/// than moving side by side saves (the result is the same either way).
const SMALL_SWARM: usize = 256;

/// Whether the move phase of `n` agents splits them into groups, and so
/// reads the pairs that sensing lists ([`MoveScratch::wants_pairs`]). One
/// worker gains nothing from groups, nor does a small swarm; one group
/// gives the same result.
fn groups_wanted(n: usize, always_group: bool) -> bool {
    always_group || (n >= SMALL_SWARM && rayon::current_num_threads() > 1)
}

impl MoveScratch {
    /// Whether the next move phase of `n` agents, in the thread pool of
    /// the caller, would read sensing's pairs. Where it would not, sensing
    /// need not list them (a small swarm's agent-step: 25 instructions);
    /// a move that finds none listed moves as one group, with the same bits.
    pub fn wants_pairs(&self, n: usize) -> bool {
        groups_wanted(n, self.always_group)
    }
}

/// Turns every agent to `theta[i]` (and `facing[i]` to its unit vector)
/// and moves it if it can, one agent at a time in [`move_order`]. `near`
/// finds the agents near each one from the positions as they were before
/// any move. Groups of agents that cannot touch move in
/// parallel ([`MoveGroups`]); the result is the sequential one, to the bit.
#[allow(clippy::too_many_arguments)]
pub fn apply_moves(
    first: usize,
    pos: &mut [Vec2],
    heading: &mut [f64],
    facing: &mut [Vec2],
    theta: &[f64],
    arena: &Arena,
    near: Near,
    stride: Stride,
    scratch: &mut MoveScratch,
) -> Blocked {
    let MoveScratch {
        groups,
        cur,
        always_group,
        walls,
    } = scratch;
    if !(groups_wanted(pos.len(), *always_group) && near.paired()) {
        turn(heading, facing, theta);
        groups.one(first, pos.len());
    } else {
        // The grouping reads only the positions: the turns go beside it.
        rayon::join(
            || groups.build(first, pos, near, stride),
            || turn(heading, facing, theta),
        );
    }
    cur.clear();
    cur.extend(groups.members.iter().map(|&i| pos[i as usize]));
    let (g, before, facing) = (&*groups, &*pos, &*facing);
    let move_group = |walls: &mut Vec<u32>, (base, part): (usize, &mut [Vec2])| {
        let members = &g.members[base..base + part.len()];
        let group = MoveGroup {
            members,
            base,
            cur: part,
            groups: g,
            before,
            facing,
            arena,
            near,
            stride,
            walls,
        };
        // A big tiled field's wall lists are read in place, in its tile
        // kinds' ids; any other field's are the field's own.
        let arch = crate::index::wide::arch();
        if arena.has_tile_lists() {
            arch.dispatch(Named::<TileIds>(group, PhantomData))
        } else {
            arch.dispatch(Named::<Own>(group, PhantomData))
        }
    };
    // One group (every step of a small swarm) moves here, with no list of
    // parts, no pool and a wall list kept from the last step.
    let blocked = if g.len() == 1 {
        move_group(walls, (0, &mut cur[..]))
    } else {
        let mut parts: Vec<(usize, &mut [Vec2])> = Vec::with_capacity(g.len());
        let mut rest = &mut cur[..];
        for w in g.starts.windows(2) {
            let (part, tail) = rest.split_at_mut((w[1] - w[0]) as usize);
            parts.push((w[0] as usize, part));
            rest = tail;
        }
        parts
            .into_par_iter()
            .with_min_len(PAR_GROUPS)
            .map_init(Vec::new, move_group)
            .reduce(Blocked::default, |a, b| Blocked {
                wall: a.wall + b.wall,
                agent: a.agent + b.agent,
            })
    };
    for (&i, &p) in groups.members.iter().zip(cur.iter()) {
        pos[i as usize] = p;
    }
    blocked
}

/// Turns every agent to `theta[i]` and `facing[i]` to its unit vector,
/// a few at once in vector lanes.
fn turn(heading: &mut [f64], facing: &mut [Vec2], theta: &[f64]) {
    let n = heading.len().div_ceil(TURN_CHUNK);
    let chunks = (heading.par_chunks_mut(TURN_CHUNK))
        .zip(facing.par_chunks_mut(TURN_CHUNK))
        .zip(theta.par_chunks(TURN_CHUNK));
    par_loop::for_each(n, chunks, 1, |((h, f), t)| {
        h.copy_from_slice(t);
        crate::index::wide::arch().dispatch(Turn {
            theta: t,
            facing: f,
        });
    });
}

/// A task's new facings, for [`pulp::Arch::dispatch`]: `sincos` in lanes,
/// compiled for the widest the CPU has.
struct Turn<'a> {
    theta: &'a [f64],
    facing: &'a mut [Vec2],
}

impl pulp::WithSimd for Turn<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        for (t, f) in self.theta.chunks(LANES).zip(self.facing.chunks_mut(LANES)) {
            units_into_in(simd, t, f);
        }
    }
}

/// One group's moves: its `members` (in move order, from `base` in the
/// group order), whose positions `cur` are updated as they move; every
/// other agent is read at its step-start position in `before` (none is
/// ever near). Dispatched by [`pulp::Arch::dispatch`], so that the moves
/// are compiled for the widest lanes the CPU has (the same operations, so
/// the same bits), their tests inlined.
struct MoveGroup<'a> {
    members: &'a [u32],
    base: usize,
    cur: &'a mut [Vec2],
    groups: &'a MoveGroups,
    before: &'a [Vec2],
    facing: &'a [Vec2],
    arena: &'a Arena,
    near: Near<'a>,
    stride: Stride,
    walls: &'a mut Vec<u32>,
}

/// A group's moves with its wall lists' ids named as `W` names them.
struct Named<'a, W>(MoveGroup<'a>, PhantomData<W>);

impl<W: WallIds> pulp::WithSimd for Named<'_, W> {
    type Output = Blocked;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Blocked {
        self.0.run::<W>()
    }
}

impl MoveGroup<'_> {
    /// Moves the members in turn; what blocked them.
    #[inline(always)]
    fn run<W: WallIds>(self) -> Blocked {
        let MoveGroup {
            members,
            base,
            cur,
            groups,
            before,
            facing,
            arena,
            near: agents,
            stride,
            walls,
        } = self;
        let mut blocked = Blocked::default();
        for (m, &i) in members.iter().enumerate() {
            let i = i as usize;
            let from = cur[m];
            let pos_of = |cur: &[Vec2], j: usize| {
                let s = (groups.slot[j] as usize).wrapping_sub(base);
                if s < cur.len() { cur[s] } else { before[j] }
            };
            // The walls listed within a move's reach of `from`'s cell (the
            // arena's finer lists where it has them): in increasing order, as
            // `segments_near`'s, and the walls a move can meet are in both, so
            // the nearest of them is the same.
            let reach = stride.speed + stride.radius;
            let walls = arena.walls_listed::<W>(from, reach, walls);
            let pos = |j| pos_of(cur, j);
            let step = facing[i] * stride.speed;
            let normal = match check(i, from, step, pos, before, arena, agents, stride, walls) {
                None => {
                    cur[m] = from + step;
                    continue;
                }
                Some(Block::Wall(n)) => {
                    blocked.wall += 1;
                    n
                }
                Some(Block::Agent(n)) => {
                    blocked.agent += 1;
                    n
                }
            };
            if stride.on_block == OnBlock::Slide {
                let slide = step - normal * step.dot(normal).min(0.0);
                let pos = |j| pos_of(cur, j);
                if slide.length_squared() > 1e-18
                    && check(i, from, slide, pos, before, arena, agents, stride, walls).is_none()
                {
                    cur[m] = from + slide;
                }
            }
        }
        blocked
    }
}

/// What, if anything, blocks agent `i` moving by `step` from `from`: the
/// walls listed in `walls` (as its ids name them), or the agents near it (current positions `pos`, step-start
/// positions `before`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn check(
    i: usize,
    from: Vec2,
    step: Vec2,
    pos: impl Fn(usize) -> Vec2,
    before: &[Vec2],
    arena: &Arena,
    agents: Near,
    stride: Stride,
    (walls, ids): (&[u32], impl WallIds),
) -> Option<Block> {
    let to = from + step;
    if let Some((_, closest)) = arena.blocking_wall(from, to, stride.radius, walls, ids) {
        return Some(Block::Wall((from - closest).normalize_or_zero()));
    }
    let min = 2.0 * stride.radius;
    // Agents moved at most `speed` since the grid was built: one filed
    // farther than `min + speed` from `to` is not within `min` now (with a
    // hair of slack for the rounding of a step's length).
    let far = (min + stride.speed) * (1.0 + 1e-9);
    // The candidates: every agent that may lie within `far` of `to` at the
    // step's start (`to` lies within `speed` of agent `i`'s start, and
    // `far + speed` within the groups' reach), maybe others, maybe `i`.
    // Each kind of neighbourhood is read in place, so that the test inlines
    // into the loop that reads it (passed on as a closure, it stayed a call).
    let nearest = match agents {
        Near::Grid(g) => nearest_blocking(i, to, far, min, &pos, g.points_near(to, far)),
        Near::Sensed(s) => {
            let close = s.close_to(i).iter().map(|&j| (j, before[j as usize]));
            nearest_blocking(i, to, far, min, &pos, close)
        }
    };
    nearest.map(|(_, j)| Block::Agent((from - pos(j)).normalize_or_zero()))
}

/// Of the agents `near` (id, position as filed), the nearest other than `i`
/// whose current position `pos` lies within `min` of `to` (the lower id on
/// a tie), with its squared distance; one filed `far` or more from `to`
/// is not looked at.
#[inline(always)]
fn nearest_blocking(
    i: usize,
    to: Vec2,
    far: f64,
    min: f64,
    pos: &impl Fn(usize) -> Vec2,
    near: impl Iterator<Item = (u32, Vec2)>,
) -> Option<(f64, usize)> {
    let mut nearest: Option<(f64, usize)> = None;
    for (j, filed) in near {
        if (filed - to).length_squared() >= far * far {
            continue;
        }
        let j = j as usize;
        let d2 = (pos(j) - to).length_squared();
        if j != i
            && d2 < min * min
            && nearest.is_none_or(|(bd, bj)| d2 < bd || (d2 == bd && j < bj))
        {
            nearest = Some((d2, j));
        }
    }
    nearest
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::index::move_groups::{Listed, Sensed, lower_pairs};
    use crate::index::spatial::Grid;
    use std::f64::consts::{FRAC_PI_2, PI};

    fn setup(pos: &[Vec2]) -> (Arena, Grid) {
        let cfg = Config::default();
        let arena = Arena::new(&cfg.field, 10.0);
        let mut grid = Grid::new(100.0, 100.0, 3.0);
        grid.rebuild_points(pos);
        (arena, grid)
    }

    fn stride(on_block: OnBlock) -> Stride {
        Stride {
            speed: 1.0,
            radius: 1.0,
            on_block,
        }
    }

    #[test]
    fn free_move_advances_by_speed() {
        let mut pos = vec![Vec2::new(10.0, 10.0)];
        let (arena, grid) = setup(&pos);
        let mut heading = vec![0.0];
        let mut facing = vec![Vec2::ZERO];
        let b = apply_moves(
            0,
            &mut pos,
            &mut heading,
            &mut facing,
            &[FRAC_PI_2],
            &arena,
            Near::Grid(&grid),
            stride(OnBlock::Stop),
            &mut MoveScratch::default(),
        );
        assert_eq!(b, Blocked::default());
        assert!((pos[0] - Vec2::new(10.0, 11.0)).length() < 1e-12);
        assert_eq!(heading[0], FRAC_PI_2);
    }

    #[test]
    fn walls_and_agents_stop() {
        // Agent 0 faces the outer wall at x = 0 from x = 1.5; agent 1 faces agent 2.
        let mut pos = vec![
            Vec2::new(1.5, 10.0),
            Vec2::new(10.0, 20.0),
            Vec2::new(12.5, 20.0),
        ];
        let (arena, grid) = setup(&pos);
        let mut heading = vec![0.0; 3];
        let mut facing = vec![Vec2::ZERO; 3];
        let theta = [PI, 0.0, 0.0];
        let before = pos.clone();
        let b = apply_moves(
            1,
            &mut pos,
            &mut heading,
            &mut facing,
            &theta,
            &arena,
            Near::Grid(&grid),
            stride(OnBlock::Stop),
            &mut MoveScratch::default(),
        );
        // Order 1, 2, 0: agent 1 would come to 11.0, 1.5 from agent 2 → blocked;
        // agent 2 moves to 13.5; agent 0 is blocked by the wall.
        assert_eq!(b, Blocked { wall: 1, agent: 1 });
        assert_eq!(pos[0], before[0]);
        assert_eq!(pos[1], before[1]);
        assert!((pos[2] - Vec2::new(13.5, 20.0)).length() < 1e-12);
        assert_eq!(heading[0], PI);
    }

    #[test]
    fn blocked_moves_slide_along_the_wall() {
        // Heading 135° into the wall x = 0 from x = 1.5: the x part is removed,
        // the y part, sin 45°, remains.
        let mut pos = vec![Vec2::new(1.5, 10.0)];
        let (arena, grid) = setup(&pos);
        let mut heading = vec![0.0];
        let mut facing = vec![Vec2::ZERO];
        let b = apply_moves(
            0,
            &mut pos,
            &mut heading,
            &mut facing,
            &[0.75 * PI],
            &arena,
            Near::Grid(&grid),
            stride(OnBlock::Slide),
            &mut MoveScratch::default(),
        );
        assert_eq!(b.wall, 1);
        assert!((pos[0] - Vec2::new(1.5, 10.0 + 0.5f64.sqrt())).length() < 1e-12);
        // Straight into the wall leaves nothing to slide on.
        let b = apply_moves(
            0,
            &mut pos,
            &mut heading,
            &mut facing,
            &[PI],
            &arena,
            Near::Grid(&grid),
            stride(OnBlock::Slide),
            &mut MoveScratch::default(),
        );
        assert_eq!(b.wall, 1);
        assert!((pos[0].x - 1.5).abs() < 1e-12);
    }

    proptest::proptest! {
        /// Groups moved side by side give the one-at-a-time result, bit
        /// for bit: positions, headings and blocks.
        #[test]
        fn grouped_moves_are_the_sequential_ones(
            agents in proptest::collection::vec((2.0f64..98.0, 2.0f64..98.0, -PI..PI), 1..120),
            first in 0usize..120,
            slide in proptest::bool::ANY,
        ) {
            let n = agents.len();
            let first = first % n;
            let start: Vec<Vec2> = agents.iter().map(|a| Vec2::new(a.0, a.1)).collect();
            let theta: Vec<f64> = agents.iter().map(|a| a.2).collect();
            let (arena, grid) = setup(&start);
            let s = stride(if slide { OnBlock::Slide } else { OnBlock::Stop });
            let mut pos = start.clone();
            let (mut heading, mut facing) = (vec![0.0; n], vec![Vec2::ZERO; n]);
            let mut scratch = MoveScratch { always_group: true, ..MoveScratch::default() };
            let b = apply_moves(
                first, &mut pos, &mut heading, &mut facing, &theta, &arena, Near::Grid(&grid), s,
                &mut scratch,
            );
            let mut one = MoveGroups::default();
            one.one(first, n);
            let mut cur: Vec<Vec2> = one.members.iter().map(|&i| start[i as usize]).collect();
            let want = MoveGroup {
                members: &one.members,
                base: 0,
                cur: &mut cur,
                groups: &one,
                before: &start,
                facing: &facing,
                arena: &arena,
                near: Near::Grid(&grid),
                stride: s,
                walls: &mut Vec::new(),
            }
            .run::<Own>();
            proptest::prop_assert_eq!(b, want);
            for (&i, &p) in one.members.iter().zip(&cur) {
                proptest::prop_assert_eq!(pos[i as usize], p);
            }
            // Sensing's lists of the others within reach, in place of the
            // grid, give the same moves.
            let r2 = crate::index::move_groups::reach(s).powi(2);
            let sensed: Vec<Vec<u32>> = start
                .iter()
                .enumerate()
                .map(|(i, &p)| {
                    (0..n as u32)
                        .filter(|&j| j as usize != i && (start[j as usize] - p).length_squared() < r2)
                        .collect()
                })
                .collect();
            let pairs: Vec<(u32, u32)> = sensed
                .iter()
                .enumerate()
                .flat_map(|(i, close)| lower_pairs(i, close))
                .collect();
            let chunks = Listed::chunks_of(&sensed);
            let mut listed = start.clone();
            let b = apply_moves(
                first, &mut listed, &mut heading, &mut facing, &theta, &arena,
                Near::Sensed(Sensed { lists: &chunks, pairs: &[pairs], paired: true }), s,
                &mut MoveScratch { always_group: true, ..MoveScratch::default() },
            );
            proptest::prop_assert_eq!(b, want);
            proptest::prop_assert_eq!(listed, pos);
        }
    }
}
