//! The wall lists of a big tiled field (`field.tiles`), kept once per kind
//! of tile rather than once per cell of the field. Not a mechanism of the
//! paper: [`crate::index::wall_blocks`]' lists, for a field too big for
//! those to stay in cache.
//!
//! A tiled field repeats one tile's obstacles, so a cell's list is its
//! twin's in any tile of the same kind (interior, one of four edges, one
//! of four corners, or a row or column of one tile), each obstacle
//! segment named by its tile's place from the list's and its index in
//! that tile ([`TileIds`]), which the reader turns into the field's id and
//! segment. The outer walls (ids `0..4`, the lowest) are the same in every
//! tile and are listed as they are. A list here holds every segment within the reach of
//! any point of its cell in each tile of its kind, increasing, and a few
//! more, which the tests that read it reject: so it serves as
//! [`crate::index::wall_blocks::WallBlocks::around`]'s does, with the
//! same walls met in the same order.

use crate::index::spatial::clamped_cell;
use crate::model::geometry::{Segment, Vec2};

use crate::index::wall_ids::{OUTER, TileIds, WallIds};

/// How much farther than the reach a listed segment may come, over the
/// field's size: above the rounding of a tile's offset (a few ulps of the
/// field's size), so that a segment listed for one tile is listed for all.
const MARGIN: f64 = 1e-9;

/// The lists of every kind of tile, at one reach.
#[derive(Clone, Debug)]
pub(crate) struct TileWalls {
    reach: f64,
    /// One tile's size.
    tile: Vec2,
    /// Tiles across and cells across one tile (x; y follows).
    tiles: usize,
    cells: usize,
    /// One over a tile's and a cell's size (a point's cell may come out
    /// one off by rounding; every list reaches a hair beyond its cell).
    per_unit: [Vec2; 2],
    /// The last tile's and the last cell's coordinates.
    max: [Vec2; 2],
    /// Every kind's cells' lists, kind after kind, in one CSR (the ids as
    /// in the first tile of that kind): per cell, where its list starts in
    /// `items`, and one more cell's start at the end.
    starts: Vec<u32>,
    items: Vec<u32>,
    /// Per tile, its kind's first cell in `starts`.
    of_tile: Vec<u32>,
    /// Obstacle segments in one tile.
    per_tile: u32,
}

/// A tile's kind: which of the field's edges it lies on.
fn kind(t: [usize; 2], tiles: [usize; 2]) -> usize {
    usize::from(t[0] == 0)
        | usize::from(t[0] + 1 == tiles[0]) << 1
        | usize::from(t[1] == 0) << 2
        | usize::from(t[1] + 1 == tiles[1]) << 3
}

impl TileWalls {
    /// The lists within `reach`, in cells of at most `cell` units that
    /// divide a tile, of `segments`: the four outer walls, then
    /// `tiles[0] × tiles[1]` tiles' segments, tile after tile (row after
    /// row), each tile's the first's moved by its origin (`tile` in size),
    /// to the bit, as [`crate::model::tiling::Tiling::field`] makes them.
    /// `None` if the segments are not so laid out, if there is one tile,
    /// or if the reach is not short of a tile (a list would then see tiles
    /// beyond the next).
    pub fn new(
        tile: Vec2,
        tiles: [usize; 2],
        cell: f64,
        reach: f64,
        segments: &[Segment],
    ) -> Option<Self> {
        let count = tiles[0] * tiles[1];
        let size = Vec2::new(tile.x * tiles[0] as f64, tile.y * tiles[1] as f64);
        let others = segments.len().checked_sub(OUTER as usize)?;
        if count < 2 || others % count != 0 || cell.is_nan() || cell <= 0.0 {
            return None;
        }
        let per_tile = others / count;
        if per_tile >= 1 << 16 || count > u32::MAX as usize / per_tile.max(1) {
            return None;
        }
        let at = |t: usize| [t % tiles[0], t / tiles[0]];
        let margin = MARGIN * size.x.max(size.y);
        // Every tile's segments are its first tile's, moved, to the bit:
        // the ids read in place rebuild them so (`TileIds::segment`).
        let repeated = (0..count).all(|t| {
            let ids = TileIds::new(at(t), tiles[0], per_tile as u32, tile);
            let these = &segments[OUTER as usize + t * per_tile..][..per_tile];
            (these.iter().enumerate()).all(|(j, s)| {
                let moved = ids.segment(segments, TileIds::listed(j as u32, [0, 0]));
                [moved.a, moved.b] == [s.a, s.b]
            })
        });
        let cells = [tile.x, tile.y].map(|t| ((t / cell).ceil() as usize).max(1));
        let cell = Vec2::new(tile.x / cells[0] as f64, tile.y / cells[1] as f64);
        // A point filed in a cell lies within half its diagonal of the
        // centre (a hair more for rounding), as in `wall_blocks`.
        let within =
            (reach + cell.length() / 2.0) * (1.0 + 1e-9) + 1e-9 * cell.max_element() + margin;
        if !repeated || within >= tile.min_element() {
            return None;
        }
        let layout = Layout {
            segments,
            tiles,
            per_tile,
            cells,
            cell,
            within,
        };
        let origin = |t: usize| {
            let [x, y] = at(t);
            Vec2::new(x as f64 * tile.x, y as f64 * tile.y)
        };
        // Each kind's lists are made in its first tile, which comes before
        // the others of its kind: per kind, that tile and its first cell.
        let mut first_of: [Option<u32>; 16] = [None; 16];
        let (mut starts, mut items) = (Vec::new(), Vec::new());
        let of_tile = (0..count)
            .map(|t| {
                *first_of[kind(at(t), tiles)].get_or_insert_with(|| {
                    let first_cell = starts.len() as u32;
                    layout.lists(at(t), origin(t), &mut starts, &mut items);
                    first_cell
                })
            })
            .collect();
        starts.push(items.len() as u32);
        Some(Self {
            reach,
            tile,
            tiles: tiles[0],
            cells: cells[0],
            per_unit: [tile.recip(), cell.recip()],
            max: [tiles, cells].map(|[x, y]| Vec2::new((x - 1) as f64, (y - 1) as f64)),
            starts,
            items,
            of_tile,
            per_tile: per_tile as u32,
        })
    }

    /// The distance within which [`TileWalls::around`] lists every wall.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// The list of `p`'s cell in its tile kind's ids, and how they name
    /// the segments of `p`'s tile and those around it (see
    /// [`TileWalls::around`]).
    #[inline(always)]
    pub fn list(&self, p: Vec2) -> (&[u32], TileIds) {
        let (tx, ty) = clamped_cell(p, self.per_unit[0], self.max[0]);
        let o = Vec2::new(tx as f64, ty as f64) * self.tile;
        let (cx, cy) = clamped_cell(p - o, self.per_unit[1], self.max[1]);
        let first_cell = self.of_tile[ty * self.tiles + tx];
        let c = first_cell as usize + cy * self.cells + cx;
        let list = &self.items[self.starts[c] as usize..self.starts[c + 1] as usize];
        (
            list,
            TileIds::new([tx, ty], self.tiles, self.per_tile, self.tile),
        )
    }

    /// Fills `out` with the segments that come within the reach of `p`'s
    /// cell, each once, increasing: every segment within the reach of `p`
    /// among them.
    pub fn around(&self, p: Vec2, out: &mut Vec<u32>) {
        let (list, ids) = self.list(p);
        out.clear();
        out.extend(list.iter().map(|&i| ids.id(i)));
    }
}

/// What a kind's lists are made from: the field's segments, its tiles and
/// the segments in each, a tile's cells and their size, and the distance
/// from a cell's centre within which a segment is listed.
struct Layout<'a> {
    segments: &'a [Segment],
    tiles: [usize; 2],
    per_tile: usize,
    cells: [usize; 2],
    cell: Vec2,
    within: f64,
}

impl Layout<'_> {
    /// The lists of the cells of the tile at `at` (origin `o`), appended
    /// to `starts` and `items`: in each, the outer walls and the segments
    /// of this tile and its neighbours that come within `within` of the
    /// cell's centre, in increasing order.
    fn lists(&self, at: [usize; 2], o: Vec2, starts: &mut Vec<u32>, items: &mut Vec<u32>) {
        let Self {
            segments,
            tiles,
            per_tile,
            cells,
            cell,
            within,
        } = *self;
        let mut near: Vec<u32> = (0..OUTER).collect();
        for ny in at[1].saturating_sub(1)..=(at[1] + 1).min(tiles[1] - 1) {
            for nx in at[0].saturating_sub(1)..=(at[0] + 1).min(tiles[0] - 1) {
                let base = OUTER as usize + (ny * tiles[0] + nx) * per_tile;
                near.extend((base..base + per_tile).map(|i| i as u32));
            }
        }
        // Row after row of tiles, each tile's ids after the last's: increasing.
        debug_assert!(near.windows(2).all(|w| w[0] < w[1]));
        // An obstacle's id as listed: its tile's place from `at`, and its
        // index in that tile (`TileIds::listed`).
        let listed = |i: u32| {
            if i < OUTER {
                return i;
            }
            let (t, j) = (
                (i - OUTER) as usize / per_tile,
                (i - OUTER) as usize % per_tile,
            );
            let d = [t % tiles[0], t / tiles[0]].map(|c| c as i32);
            TileIds::listed(j as u32, [d[0] - at[0] as i32, d[1] - at[1] as i32])
        };
        // Each candidate's box grown by `within`: a centre outside it is
        // farther than that.
        let grow = Vec2::splat(within);
        let boxes: Vec<(Vec2, Vec2)> = (near.iter())
            .map(|&i| {
                let s = &segments[i as usize];
                (s.a.min(s.b) - grow, s.a.max(s.b) + grow)
            })
            .collect();
        for cy in 0..cells[1] {
            for cx in 0..cells[0] {
                let centre = o + (Vec2::new(cx as f64, cy as f64) + 0.5) * cell;
                let inside =
                    |(lo, hi): &(Vec2, Vec2)| centre.cmpge(*lo).all() && centre.cmple(*hi).all();
                starts.push(items.len() as u32);
                items.extend(
                    (near.iter().zip(&boxes))
                        .filter(|&(&i, b)| {
                            inside(b) && segments[i as usize].distance_to(centre) <= within
                        })
                        .map(|(&i, _)| listed(i)),
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::arena::Arena;
    use crate::model::tiling::Tiling;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]
        /// On tiled fields of the paper's layout, every segment within the
        /// reach of a point is in its list, and the list is increasing.
        #[test]
        fn a_tile_list_holds_every_wall_within_its_reach(
            tiles in (1usize..6, 1usize..6),
            cell in 0.8f64..6.0,
            reach in 0.5f64..12.0,
            points in prop::collection::vec((-0.01f64..1.01, -0.01f64..1.01), 60),
        ) {
            let mut cfg = crate::config::preset("2").unwrap();
            cfg.field.tiles = [tiles.0, tiles.1];
            let tiling = Tiling::new(&cfg);
            let field = tiling.field(&cfg.field);
            let arena = Arena::new(&field, 10.0);
            let segments = arena.segments();
            let size = Vec2::new(field.width, field.height);
            let lists = TileWalls::new(tiling.tile, [tiles.0, tiles.1], cell, reach, segments);
            prop_assert_eq!(lists.is_some(), tiles.0 * tiles.1 > 1);
            let Some(lists) = lists else { return Ok(()) };
            let mut out = Vec::new();
            for (x, y) in points {
                let p = Vec2::new(x * size.x, y * size.y);
                lists.around(p, &mut out);
                // Each listed segment rebuilt in place is the field's, to the bit.
                let (list, ids) = lists.list(p);
                for &l in list {
                    let (s, f) = (ids.segment(segments, l), segments[ids.id(l) as usize]);
                    prop_assert_eq!([s.a, s.b].map(|v| v.to_array().map(f64::to_bits)),
                        [f.a, f.b].map(|v| v.to_array().map(f64::to_bits)));
                }
                prop_assert!(out.windows(2).all(|w| w[0] < w[1]), "{:?}", out);
                prop_assert!(out.iter().all(|&i| (i as usize) < segments.len()));
                for (i, s) in segments.iter().enumerate() {
                    if s.distance_to(p) <= reach {
                        prop_assert!(out.contains(&(i as u32)), "{i} near {p:?}");
                    }
                }
            }
        }
    }

    /// A field whose tiles differ, even by one ulp, or a tiling it was
    /// not built with, gets no lists.
    #[test]
    fn tiles_that_differ_have_no_lists() {
        let mut cfg = crate::config::preset("2").unwrap();
        cfg.field.tiles = [3, 2];
        let tiling = Tiling::new(&cfg);
        let field = tiling.field(&cfg.field);
        let tile = tiling.tile;
        let good = Arena::new(&field, 10.0);
        assert!(TileWalls::new(tile, [3, 2], 2.5, 10.0, good.segments()).is_some());
        assert!(TileWalls::new(tile, [2, 3], 2.5, 10.0, good.segments()).is_none());
        let other = Vec2::new(tile.x, tile.y * 1.5);
        assert!(TileWalls::new(other, [3, 2], 2.5, 10.0, good.segments()).is_none());
        let last = field.obstacles.len() - 1;
        // By half a unit, and by one ulp (which the lists' margin would
        // hide, but not a segment rebuilt in place).
        for moved in [|v: f64| v + 0.5, |v: f64| f64::from_bits(v.to_bits() + 1)] {
            let mut field = field.clone();
            let v = &mut field.obstacles[last].vertices[0][0];
            *v = moved(*v);
            let moved = Arena::new(&field, 10.0);
            assert!(TileWalls::new(tile, [3, 2], 2.5, 10.0, moved.segments()).is_none());
        }
    }
}
