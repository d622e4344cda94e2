//! How the ids in a wall list name the arena's segments: as they are (the
//! field's own lists, [`crate::index::wall_blocks`]), or as a tile kind's
//! list names them, read in one tile's place ([`crate::index::tile_walls`]).
//! Not a mechanism of the paper, and never what is computed: either way a
//! reader meets the same segments, to the bit, in the same order as in a
//! copied list of the field's ids
//! ([`crate::model::arena::Arena::segments_near`]).
//!
//! A move's wall test and sensing are each compiled once for each: a small
//! field's code is the one it always was, and a big tiled field reads its
//! tile lists in place instead of copying each (about 130 instructions a
//! move; 10 000 agents 0.956 of the time for the sonars', docs/performance.md,
//! 2026-12-25, later morning).

use crate::model::geometry::{Segment, Vec2};

/// How a wall list's ids name segments.
pub(crate) trait WallIds: Copy {
    /// Whether a reader of these ids reads a tile kind's list in place
    /// ([`crate::model::arena::Arena::walls_listed`]).
    const IN_PLACE: bool;

    /// The ids of a list of the field's own ids.
    fn plain() -> Self;

    /// The ids of a tile kind's list read in tile `tile`'s place (only
    /// for [`WallIds::IN_PLACE`] ids).
    fn of_tile(tile: TileIds) -> Self;

    /// The segment that the listed id `listed` names.
    fn id(self, listed: u32) -> u32;

    /// That segment itself, of the field's `segments`.
    fn segment(self, segments: &[Segment], listed: u32) -> Segment;
}

/// The field's own ids.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Own;

impl WallIds for Own {
    const IN_PLACE: bool = false;

    #[inline(always)]
    fn plain() -> Self {
        Own
    }

    #[inline(always)]
    fn of_tile(_: TileIds) -> Self {
        Own
    }

    #[inline(always)]
    fn id(self, listed: u32) -> u32 {
        listed
    }

    #[inline(always)]
    fn segment(self, segments: &[Segment], listed: u32) -> Segment {
        segments[listed as usize]
    }
}

/// A tile kind's ids read in one tile's place. An obstacle's listed id
/// says which of the 3 × 3 tiles around the list's holds the segment and
/// which of a tile's segments it is ([`TileIds::listed`]); the field's
/// outer walls (the lowest ids) are listed as they are. The segment is
/// then the first tile's moved by that tile's origin, which is how the
/// field's are made ([`crate::model::tiling::Tiling::field`]: the same
/// sums, so the same bits), read from the first tile's few segments,
/// which stay in cache, rather than from the whole field's 0.9 MB on 10 000
/// agents' field, read in the agents' mixed order (docs/performance.md,
/// 2026-12-25, midday: 0.922 of the time, 31 pairs, for 3.2 % more
/// instructions over 300 steps).
#[derive(Clone, Copy, Debug)]
pub(crate) struct TileIds {
    /// The tile's column and row less [`TileIds::NEAR`] (below 0 at the
    /// field's edge: no list names a tile beyond it), and a tile's size.
    corner: [i32; 2],
    tile: Vec2,
    /// The first id of the segments of the tile at `corner` (wrapping),
    /// the ids of a row of tiles, and of one tile.
    first: u32,
    row: u32,
    per_tile: u32,
    /// The ids below which a listed id is the field's own: the outer
    /// walls', or every id (a list that is not a tile's).
    own_below: u32,
}

/// The field's outer walls: the first segments, the same in every tile.
pub(crate) const OUTER: u32 = 4;

/// Where an obstacle's column and row among the 3 × 3 tiles start in its
/// listed id, above its index among a tile's segments.
const COLUMN: u32 = 16;
const ROW: u32 = 18;

impl TileIds {
    /// What a listed column and row is, less the tile's own: −1, 0 and +1
    /// are 1, 2 and 3, so that every obstacle's listed id is at least
    /// `1 << COLUMN`, above the outer walls'.
    const NEAR: i32 = 2;

    /// The ids as listed in tile `at` (column, row) of a field of `nx`
    /// tiles across, each `tile` in size, of `per_tile` segments each.
    #[inline(always)]
    pub fn new(at: [usize; 2], nx: usize, per_tile: u32, tile: Vec2) -> Self {
        let corner = at.map(|c| c as i32 - Self::NEAR);
        let t = (corner[1] as u32).wrapping_mul(nx as u32);
        let t = t.wrapping_add(corner[0] as u32);
        Self {
            corner,
            tile,
            first: OUTER.wrapping_add(t.wrapping_mul(per_tile)),
            row: (nx as u32).wrapping_mul(per_tile),
            per_tile,
            own_below: OUTER,
        }
    }

    /// How a tile kind's list names obstacle segment `j` (below
    /// `1 << 16`) of the tile `d` (−1, 0 or +1 in x and y) from the list's
    /// own.
    pub fn listed(j: u32, d: [i32; 2]) -> u32 {
        debug_assert!(j < 1 << COLUMN && d.iter().all(|d| d.abs() <= 1));
        let [c, r] = d.map(|d| (d + Self::NEAR) as u32);
        j | c << COLUMN | r << ROW
    }

    /// The column and row (from `corner`) and the index in its tile of the
    /// obstacle segment `listed` names.
    #[inline(always)]
    fn place(listed: u32) -> (usize, usize, u32) {
        let c = (listed >> COLUMN & 3) as usize;
        let r = (listed >> ROW & 3) as usize;
        (c, r, listed & ((1 << COLUMN) - 1))
    }
}

impl WallIds for TileIds {
    const IN_PLACE: bool = true;

    #[inline(always)]
    fn plain() -> Self {
        Self {
            corner: [0; 2],
            tile: Vec2::ZERO,
            first: 0,
            row: 0,
            per_tile: 0,
            own_below: u32::MAX,
        }
    }

    #[inline(always)]
    fn of_tile(tile: TileIds) -> Self {
        tile
    }

    #[inline(always)]
    fn id(self, listed: u32) -> u32 {
        if listed < self.own_below {
            listed
        } else {
            let (c, r, j) = Self::place(listed);
            let first = (self.first)
                .wrapping_add((r as u32).wrapping_mul(self.row))
                .wrapping_add((c as u32).wrapping_mul(self.per_tile));
            first.wrapping_add(j)
        }
    }

    #[inline(always)]
    fn segment(self, segments: &[Segment], listed: u32) -> Segment {
        if listed < self.own_below {
            segments[listed as usize]
        } else {
            let (c, r, j) = Self::place(listed);
            let s = segments[(OUTER + j) as usize];
            // As `Tiling::origin` has it.
            let [x, y] = [self.corner[0] + c as i32, self.corner[1] + r as i32];
            let o = Vec2::new(f64::from(x) * self.tile.x, f64::from(y) * self.tile.y);
            Segment::new(o + s.a, o + s.b)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::arena::Arena;
    use crate::model::tiling::Tiling;

    /// Every obstacle of the 3 × 3 tiles around one is listed above the
    /// outer walls, and named as the field's id and segment, the lower
    /// left tile's first segment included.
    #[test]
    fn each_place_names_its_tiles_segment() {
        let (nx, per_tile, tile) = (4, 5, Vec2::new(10.0, 20.0));
        let first: Vec<Segment> = (0..OUTER + per_tile)
            .map(|j| Segment::new(Vec2::new(j as f64, 0.5), Vec2::new(0.25, j as f64)))
            .collect();
        let ids = TileIds::new([1, 2], nx, per_tile, tile);
        for j in 0..per_tile {
            for d in [-1, 0, 1]
                .into_iter()
                .flat_map(|y| [[-1, y], [0, y], [1, y]])
            {
                let listed = TileIds::listed(j, d);
                assert!(listed >= OUTER, "{j} {d:?}");
                let (x, y) = ((1 + d[0]) as usize, (2 + d[1]) as usize);
                assert_eq!(ids.id(listed), OUTER + ((y * nx + x) as u32) * per_tile + j);
                let o = Vec2::new(x as f64 * tile.x, y as f64 * tile.y);
                let s = ids.segment(&first, listed);
                let f = first[(OUTER + j) as usize];
                assert_eq!([s.a, s.b], [o + f.a, o + f.b], "{j} {d:?}");
            }
        }
        for outer in 0..OUTER {
            assert_eq!(ids.id(outer), outer);
            assert_eq!(ids.segment(&first, outer).a, first[outer as usize].a);
        }
    }

    /// On a big tiled field, a list read in place names, in order, the
    /// segments the copied list holds, at both reaches and anywhere.
    #[test]
    fn a_list_in_place_names_the_copied_lists_segments() {
        let mut cfg = crate::config::preset("2").unwrap();
        cfg.field.tiles = [20, 25];
        let field = Tiling::new(&cfg).field(&cfg.field);
        let reach = cfg.sonar.range + cfg.agents.radius;
        let move_reach = cfg.agents.speed + cfg.agents.radius;
        let arena = Arena::new(&field, reach)
            .with_move_reach(move_reach)
            .with_tiles([20, 25], Tiling::new(&cfg).tile, move_reach);
        let (mut copied, mut scratch) = (Vec::new(), Vec::new());
        let mut in_place = 0;
        for k in 0..4000 {
            // A walk over the whole field, edges and corners included.
            let p = Vec2::new(
                (k as f64 * 0.618_033_988_75).fract() * field.width,
                (k as f64 * 0.754_877_666_25).fract() * field.height,
            );
            for r in [reach, move_reach] {
                arena.segments_near(p, r, &mut copied);
                let (list, ids) = arena.walls_listed::<TileIds>(p, r, &mut scratch);
                // Read in place: the tile list itself, no copy made.
                let tile = arena.tile_list(p, r).map(|(l, _)| l.as_ptr());
                in_place += usize::from(tile == Some(list.as_ptr()));
                let named: Vec<u32> = list.iter().map(|&l| ids.id(l)).collect();
                assert_eq!(named, copied, "at {p:?}, reach {r}");
                // And each segment, rebuilt from the first tile's, is the field's.
                for &l in list {
                    let (s, f) = (
                        ids.segment(arena.segments(), l),
                        arena.segments()[ids.id(l) as usize],
                    );
                    assert_eq!([s.a, s.b], [f.a, f.b], "at {p:?}, reach {r}");
                }
            }
        }
        // Every look-up of this field is in place, and none copies.
        assert_eq!(in_place, 8000);
        assert!(scratch.is_empty());
    }
}
