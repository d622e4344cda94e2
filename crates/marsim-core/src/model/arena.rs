//! The field: a rectangle of outer walls with polygonal obstacles (section 2.2,
//! section 4.1), its wall segments and their spatial index.
//!
//! Walls are segments; each knows which boundary it belongs to (the outer wall
//! or obstacle k). A point is free for a body of radius r when it lies inside
//! the field, outside every obstacle, and at least r from every wall.

use crate::config::{FieldConfig, Rect};
use crate::index::spatial::Grid;
use crate::index::tile_walls::TileWalls;
use crate::index::wall_blocks::WallBlocks;
use crate::index::wall_ids::{TileIds, WallIds};
use crate::model::geometry::{Segment, Vec2, point_in_polygon, polygon_edges};

/// Which boundary a wall segment belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Boundary {
    /// The field's outer wall.
    Outer,
    /// Obstacle number k of the configuration.
    Obstacle(u32),
}

/// How far beyond a segment's box [`Arena::blocking_wall`] still tests it:
/// far above the rounding of any coordinate a field may have.
const BOX_MARGIN: f64 = 1e-6;

/// The static geometry of the field.
#[derive(Clone, Debug)]
pub struct Arena {
    width: f64,
    height: f64,
    obstacles: Vec<Vec<Vec2>>,
    obstacle_boxes: Vec<(Vec2, Vec2)>,
    /// Per cell, the obstacles whose bounding box meets it.
    obstacle_index: Grid,
    segments: Vec<Segment>,
    owners: Vec<Boundary>,
    /// The segments filed in every cell they pass.
    index: Grid,
    /// Each cell's list of the segments within the reach `new` was given
    /// (the sonars').
    blocks: WallBlocks,
    /// The same within a move's reach (see [`Arena::with_move_reach`]).
    move_blocks: Option<WallBlocks>,
    /// A tiled field's lists, once per kind of tile, at a move's reach and
    /// the sonars' (see [`Arena::with_tiles`]), shortest reach first.
    tile_walls: Vec<TileWalls>,
}

/// The sonars' lists are kept in cells of a quarter of their reach where
/// the field allows it (a list then covers a rounded square about 1.6
/// reaches wide, not 3), else of a half (2.3), else of the reach. Finer
/// lists hold fewer walls that no ray can meet, each a cast of eight rays
/// the fewer: the paper's run read 3.61 walls an agent-step at a half and
/// took 178.44 M instructions, 177.07 M at a quarter (and 177.64 M at a
/// third, 177.20 M at a sixth, 177.40 M at an eighth).
const CELLS_PER_REACH: [f64; 2] = [4.0, 2.0];

/// The finest cells the move's wall lists are kept in, as a part of the
/// sonars' reach: 9 times as many cells as at that reach, at most.
const MOVE_CELLS_PER_REACH: f64 = 3.0;

/// Most cells finer lists may have (128 KiB of offsets), so that they stay
/// in cache beside the agents; a bigger field keeps the coarser ones. The
/// lists are read at each agent's place, in no order: on 10,000 agents'
/// field (215,000 and 485,000 finer cells) the step read 5.5 % fewer
/// instructions and took 15 % longer.
const MAX_FINE_CELLS: f64 = 32_768.0;

/// The number of cells of `cell` units a `width × height` field takes.
fn cells_of(width: f64, height: f64, cell: f64) -> f64 {
    (width / cell).ceil() * (height / cell).ceil()
}

impl Arena {
    /// The field of `cfg`, its walls indexed in cells of about `cell` units,
    /// and listed by the cells they come within `cell` of.
    pub fn new(cfg: &FieldConfig, cell: f64) -> Self {
        let (w, h) = (cfg.width, cfg.height);
        let corners = [
            Vec2::ZERO,
            Vec2::new(w, 0.0),
            Vec2::new(w, h),
            Vec2::new(0.0, h),
        ];
        let mut segments: Vec<Segment> = polygon_edges(&corners).collect();
        let mut owners = vec![Boundary::Outer; segments.len()];
        let obstacles: Vec<Vec<Vec2>> = cfg
            .obstacles
            .iter()
            .map(|o| o.vertices.iter().map(|v| Vec2::new(v[0], v[1])).collect())
            .collect();
        for (k, poly) in obstacles.iter().enumerate() {
            for e in polygon_edges(poly) {
                segments.push(e);
                owners.push(Boundary::Obstacle(k as u32));
            }
        }
        let obstacle_boxes: Vec<_> = obstacles.iter().map(|p| bounding_box(p)).collect();
        let mut obstacle_index = Grid::new(w, h, cell);
        obstacle_index.rebuild_boxes(&obstacle_boxes);
        let mut index = Grid::new(w, h, cell);
        index.rebuild_segments(&segments);
        // The finest cells that fit.
        let size = CELLS_PER_REACH
            .iter()
            .map(|k| cell / k)
            .find(|&fine| cells_of(w, h, fine) <= MAX_FINE_CELLS)
            .unwrap_or(cell);
        let blocks = WallBlocks::new(w, h, size, cell, &segments);
        Self {
            width: w,
            height: h,
            obstacles,
            obstacle_boxes,
            obstacle_index,
            segments,
            owners,
            index,
            blocks,
            move_blocks: None,
            tile_walls: Vec::new(),
        }
    }

    /// This arena with its walls also listed by the cells they come within
    /// a move's `reach` of (a move's length and the body's radius), in cells
    /// of that reach or a third of the sonars' if that is more: there a move
    /// reads the few walls of its own neighbourhood, not an obstacle's
    /// worth. Unchanged if that reach is more than half the sonars', or
    /// such cells more than [`MAX_FINE_CELLS`].
    pub fn with_move_reach(mut self, reach: f64) -> Self {
        let coarse = self.blocks.reach();
        let cell = reach.max(coarse / MOVE_CELLS_PER_REACH);
        if reach <= coarse / 2.0 && cells_of(self.width, self.height, cell) <= MAX_FINE_CELLS {
            let blocks = WallBlocks::new(self.width, self.height, cell, reach, &self.segments);
            self.move_blocks = Some(blocks);
        }
        self
    }

    /// This arena, for a field of `tiles` tiles, with its wall lists kept
    /// once per kind of tile ([`TileWalls`]) where the finer lists of the
    /// whole field would not stay in cache: at the sonars' reach and at a
    /// move's `move_reach`, in the cells the field's lists would use. The
    /// sonars and the moves then read them in place
    /// ([`Arena::walls_listed`]), other look-ups through
    /// [`Arena::segments_near`] (a copy), and the field's own lists are
    /// dropped.
    /// On 10 000 agents' field, finer lists held for the whole field read
    /// 6.6 % fewer instructions in the step but took 1.26 × the time; held
    /// per kind of tile they take 0.945 of the time for 2 % more
    /// instructions, the look-up's copy (docs/performance.md, 2026-12-25,
    /// later). Unchanged if the field's own finer lists fit, or if the
    /// tiles' walls do not repeat.
    pub fn with_tiles(mut self, tiles: [usize; 2], tile: Vec2, move_reach: f64) -> Self {
        let coarse = self.blocks.reach();
        // Where the field's own finer lists fit (at a quarter of the reach
        // or a half), they are read in place, which costs less.
        let coarsest = CELLS_PER_REACH[CELLS_PER_REACH.len() - 1];
        let fits = cells_of(self.width, self.height, coarse / coarsest) <= MAX_FINE_CELLS;
        if fits || self.move_blocks.is_some() || move_reach > coarse / 2.0 {
            return self;
        }
        let fine = coarse / CELLS_PER_REACH[0];
        let move_cell = move_reach.max(coarse / MOVE_CELLS_PER_REACH);
        let lists = [(move_cell, move_reach), (fine, coarse)]
            .map(|(cell, reach)| TileWalls::new(tile, tiles, cell, reach, &self.segments));
        if let [Some(moves), Some(sonars)] = lists {
            self.tile_walls = vec![moves, sonars];
            // A list of no cell and no reach: `walls_around` answers `None`.
            let whole = self.width.max(self.height);
            self.blocks = WallBlocks::new(self.width, self.height, whole, f64::NEG_INFINITY, &[]);
        }
        self
    }

    /// Width of the field.
    pub fn width(&self) -> f64 {
        self.width
    }

    /// Height of the field.
    pub fn height(&self) -> f64 {
        self.height
    }

    /// Every wall segment: the four outer walls first, then each obstacle's edges.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// The boundary of segment `i`.
    pub fn owner(&self, i: u32) -> Boundary {
        self.owners[i as usize]
    }

    /// The obstacles' vertices.
    pub fn obstacles(&self) -> &[Vec<Vec2>] {
        &self.obstacles
    }

    /// Fills `out` with the ids of the segments that may come within `r` of
    /// `p`, each once, in increasing order.
    #[inline(never)]
    pub(crate) fn segments_near(&self, p: Vec2, r: f64, out: &mut Vec<u32>) {
        match self.tile_walls_within(r) {
            Some(lists) => lists.around(p, out),
            None => self.segments_near_in_grid(p, r, out),
        }
    }

    /// Whether the arena keeps tile lists ([`Arena::with_tiles`]), which
    /// [`Arena::tile_list`] reads in place.
    pub(crate) fn has_tile_lists(&self) -> bool {
        !self.tile_walls.is_empty()
    }

    /// [`Arena::segments_near`]'s list at `p` and `r` in place, where a
    /// tile list holds it: in its tile kind's ids, with how they name the
    /// field's segments. `None` where none does.
    #[inline(always)]
    pub(crate) fn tile_list(&self, p: Vec2, r: f64) -> Option<(&[u32], TileIds)> {
        Some(self.tile_walls_within(r)?.list(p))
    }

    /// The tile lists of the shortest reach at least `r`, if any.
    #[inline(always)]
    fn tile_walls_within(&self, r: f64) -> Option<&TileWalls> {
        self.tile_walls.iter().find(|t| r <= t.reach())
    }

    /// The walls that may come within `r` of `p`, each once, in increasing
    /// order of the segments they name, and how the list's ids name them:
    /// for ids `W` that read in place ([`WallIds::IN_PLACE`]), a tile list
    /// where one holds them; else the field's own list of `p`'s cell, or
    /// [`Arena::segments_near`]'s copy in `scratch`.
    #[inline(always)]
    pub(crate) fn walls_listed<'a, W: WallIds>(
        &'a self,
        p: Vec2,
        r: f64,
        scratch: &'a mut Vec<u32>,
    ) -> (&'a [u32], W) {
        if W::IN_PLACE
            && let Some((list, ids)) = self.tile_list(p, r)
        {
            return (list, W::of_tile(ids));
        }
        match self.walls_around(p, r) {
            Some(w) => (w, W::plain()),
            None => {
                self.segments_near(p, r, scratch);
                (scratch, W::plain())
            }
        }
    }

    /// [`Arena::segments_near`] from the grid of the cells the segments
    /// pass (kept apart, so that a tile list's look-up saves no registers
    /// for it).
    #[inline(never)]
    fn segments_near_in_grid(&self, p: Vec2, r: f64, out: &mut Vec<u32>) {
        out.clear();
        self.index.for_each_near(p, r, |i| out.push(i));
        // Cells list a long segment several times; short lists are the rule.
        out.sort_unstable();
        out.dedup();
    }

    /// The segments that may come within `r` of `p`, each once, in
    /// increasing order, without copying: the list of `p`'s cell, of the
    /// shortest reach `r` fits in. `None` if `r` exceeds the sonars' reach,
    /// when [`Arena::segments_near`] must be used.
    #[inline(always)]
    pub(crate) fn walls_around(&self, p: Vec2, r: f64) -> Option<&[u32]> {
        match &self.move_blocks {
            Some(fine) if r <= fine.reach() => Some(fine.around(p)),
            _ if r <= self.blocks.reach() => Some(self.blocks.around(p)),
            _ => None,
        }
    }

    /// Whether a body of radius `clearance` centred on `p` lies inside the
    /// field, outside every obstacle, and touches no wall.
    pub fn is_free(&self, p: Vec2, clearance: f64, scratch: &mut Vec<u32>) -> bool {
        let inside = p.x >= clearance
            && p.y >= clearance
            && p.x <= self.width - clearance
            && p.y <= self.height - clearance;
        if !inside {
            return false;
        }
        let (cx, cy) = self.obstacle_index.cell_of(p);
        let in_obstacle = self.obstacle_index.cell_items(cx, cy).iter().any(|&k| {
            let (lo, hi) = self.obstacle_boxes[k as usize];
            p.x >= lo.x
                && p.x <= hi.x
                && p.y >= lo.y
                && p.y <= hi.y
                && point_in_polygon(p, &self.obstacles[k as usize])
        });
        if in_obstacle {
            return false;
        }
        self.segments_near(p, clearance, scratch);
        scratch
            .iter()
            .all(|&i| self.segments[i as usize].distance_to(p) >= clearance)
    }

    /// The wall that stops the move from `from` to `to`, if any: of the
    /// segments the move would touch or cross, the one nearest to `from`,
    /// which must itself be free (at least `clearance` from every wall): its
    /// id, and its closest point to `from` (which ranked it). The segments
    /// are those of the list `near`, named through `ids`.
    #[inline(always)]
    pub(crate) fn blocking_wall(
        &self,
        from: Vec2,
        to: Vec2,
        clearance: f64,
        near: &[u32],
        ids: impl WallIds,
    ) -> Option<(u32, Vec2)> {
        let path = Segment::new(from, to);
        // From a free start, a path shorter than 2·clearance whose end is
        // clear cannot have crossed a wall: only longer paths need the test.
        let long = (to - from).length_squared() >= 4.0 * clearance * clearance;
        // Four compares against a segment's box rule out both tests: the end
        // can come within `clearance` of a segment only inside its box grown
        // by that much, and the path can meet it only where their boxes do
        // (each box widened by a margin far above rounding, so that no
        // segment either test would keep is skipped).
        let grow = Vec2::splat(clearance + BOX_MARGIN);
        let (end_lo, end_hi) = (to - grow, to + grow);
        let m = Vec2::splat(BOX_MARGIN);
        // The path's box only for a long path (a step is seldom one).
        let path_box = long.then(|| (from.min(to) - m, from.max(to) + m));
        let meets = |(lo, hi): (Vec2, Vec2), a: Vec2, b: Vec2| {
            lo.x <= b.x && hi.x >= a.x && lo.y <= b.y && hi.y >= a.y
        };
        // The nearest to `from` of those the move touches or crosses, the
        // first of equals.
        let mut nearest: Option<(u32, Vec2, f64)> = None;
        for &listed in near {
            // The box from the segment itself, not from a table of boxes:
            // the same numbers, and one cache line read where the sonars
            // read the same segment this step (a big field's boxes missed).
            let s = ids.segment(&self.segments, listed);
            let bx = (s.a.min(s.b), s.a.max(s.b));
            let crossed = |(lo, hi)| meets(bx, lo, hi);
            if !(meets(bx, end_lo, end_hi) || path_box.is_some_and(crossed)) {
                continue;
            }
            let touches = (to - s.closest_point(to)).length_squared() < clearance * clearance;
            if touches || (long && s.intersects(&path)) {
                // `Segment::distance_to`, its closest point kept.
                let c = s.closest_point(from);
                let d = (from - c).length();
                if nearest.is_none_or(|(_, _, bd)| d.total_cmp(&bd).is_lt()) {
                    nearest = Some((listed, c, d));
                }
            }
        }
        nearest.map(|(listed, c, _)| (ids.id(listed), c))
    }

    /// A rectangle clipped to the field.
    pub fn clip(&self, r: &Rect) -> (Vec2, Vec2) {
        let lo = Vec2::new(r.min[0].max(0.0), r.min[1].max(0.0));
        let hi = Vec2::new(r.max[0].min(self.width), r.max[1].min(self.height));
        (lo, hi)
    }
}

/// The smallest axis-aligned box holding all `points`.
pub(crate) fn bounding_box(points: &[Vec2]) -> (Vec2, Vec2) {
    points.iter().fold(
        (Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), v| (lo.min(*v), hi.max(*v)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::index::wall_ids::Own;
    use proptest::prelude::*;

    proptest! {
        /// The boxes only skip walls that neither test keeps: the blocking
        /// wall is the one the plain filter over every listed wall finds.
        #[test]
        fn the_box_filter_finds_the_plain_blocking_wall(
            from in (0.0f64..100.0, 0.0f64..100.0),
            step in (-3.0f64..3.0, -3.0f64..3.0),
            clearance in 0.2f64..2.0,
        ) {
            let cfg = crate::config::pre_calibration();
            let arena = Arena::new(&cfg.field, 10.0);
            let (from, to) = (Vec2::new(from.0, from.1), Vec2::new(from.0 + step.0, from.1 + step.1));
            let all: Vec<u32> = (0..arena.segments().len() as u32).collect();
            let path = Segment::new(from, to);
            let long = (to - from).length_squared() >= 4.0 * clearance * clearance;
            let plain = all
                .iter()
                .map(|&i| arena.segments()[i as usize])
                .filter(|s| {
                    (to - s.closest_point(to)).length_squared() < clearance * clearance
                        || (long && s.intersects(&path))
                })
                .min_by(|a, b| a.distance_to(from).total_cmp(&b.distance_to(from)));
            let got = arena.blocking_wall(from, to, clearance, &all, Own);
            let got_wall = got.map(|(i, _)| arena.segments()[i as usize]);
            prop_assert_eq!(got_wall.map(|s| (s.a, s.b)), plain.map(|s| (s.a, s.b)));
            prop_assert_eq!(got.map(|(_, c)| c), plain.map(|s| s.closest_point(from)));
        }
    }

    #[test]
    fn free_space_respects_walls_and_obstacles() {
        let cfg = crate::config::pre_calibration();
        let arena = Arena::new(&cfg.field, 10.0);
        let mut s = Vec::new();
        assert_eq!(
            arena.segments().len(),
            4 + cfg
                .field
                .obstacles
                .iter()
                .map(|o| o.vertices.len())
                .sum::<usize>()
        );
        assert!(arena.is_free(Vec2::new(10.0, 10.0), 1.0, &mut s));
        assert!(
            !arena.is_free(Vec2::new(0.5, 10.0), 1.0, &mut s),
            "too near the outer wall"
        );
        assert!(
            !arena.is_free(Vec2::new(30.0, 66.0), 1.0, &mut s),
            "inside obstacle 0"
        );
        assert!(
            !arena.is_free(Vec2::new(21.5, 66.0), 1.0, &mut s),
            "touching obstacle 0"
        );
        assert_eq!(arena.owner(0), Boundary::Outer);
        assert_eq!(arena.owner(4), Boundary::Obstacle(0));
    }

    #[test]
    fn the_block_around_a_point_holds_every_wall_near_it() {
        let cfg = crate::config::pre_calibration();
        let arena = Arena::new(&cfg.field, 6.0);
        let (mut near, mut empty) = (Vec::new(), 0);
        for k in 0..10_000 {
            let p = Vec2::new((k % 100) as f64 + 0.31, (k / 100) as f64 + 0.57);
            let block = arena.walls_around(p, 6.0).expect("6 is the reach");
            arena.segments_near(p, 6.0, &mut near);
            near.retain(|&i| arena.segments()[i as usize].distance_to(p) <= 6.0);
            assert!(near.iter().all(|i| block.contains(i)), "{p:?}");
            assert!(block.windows(2).all(|w| w[0] < w[1]), "{p:?}");
            empty += block.is_empty() as usize;
        }
        assert!(empty > 0, "some points are far from every wall");
        assert!(arena.walls_around(Vec2::splat(50.0), 6.5).is_none());
    }

    /// A move's reach reads the finer lists: each holds every wall within
    /// that reach, and they are shorter than the sonars' lists.
    #[test]
    fn a_move_reads_the_walls_of_its_finer_block() {
        let cfg = crate::config::pre_calibration();
        let arena = Arena::new(&cfg.field, 10.0).with_move_reach(2.0);
        let (mut fine, mut coarse) = (0, 0);
        for k in 0..10_000 {
            let p = Vec2::new((k % 100) as f64 + 0.31, (k / 100) as f64 + 0.57);
            let block = arena.walls_around(p, 2.0).expect("2 fits a cell");
            for (i, s) in arena.segments().iter().enumerate() {
                assert!(
                    s.distance_to(p) > 2.0 || block.contains(&(i as u32)),
                    "{p:?}"
                );
            }
            fine += block.len();
            coarse += arena.walls_around(p, 10.0).expect("10 fits").len();
        }
        assert!(2 * fine < coarse, "{fine} walls listed against {coarse}");
    }

    #[test]
    fn moves_never_cross_walls() {
        let cfg = crate::config::pre_calibration();
        let arena = Arena::new(&cfg.field, 10.0);
        let mut near = Vec::new();
        let from = Vec2::new(20.0, 66.0);
        let to = Vec2::new(24.0, 66.0);
        arena.segments_near(from, 5.0, &mut near);
        assert!(arena.blocking_wall(from, to, 1.0, &near, Own).is_some());
        assert!(
            arena
                .blocking_wall(from, Vec2::new(20.0, 67.0), 1.0, &near, Own)
                .is_none()
        );
    }
}
