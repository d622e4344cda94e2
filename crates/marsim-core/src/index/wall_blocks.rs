//! The wall segments near a point without a search: the field cut into
//! cells, and for each cell the segments of its 3 × 3 neighbourhood listed
//! once, in increasing order. A body within one cell's width of a wall
//! finds that wall in its own cell's list. The arena keeps two such lists,
//! one at the sonars' reach (sensing, section 3.2) and a finer one at a
//! move's (Figure 4's "move"), where the coarse lists hold whole obstacles.
//! Not a mechanism of the paper: its plain rule is "every segment within
//! r of p", and each list holds all of those (and others, that the tests
//! which read the list reject).

use crate::index::spatial::Grid;
use crate::model::geometry::{Segment, Vec2};

/// The segments filed by cell, with each cell's neighbourhood listed.
#[derive(Clone, Debug)]
pub(crate) struct WallBlocks {
    index: Grid,
    /// Per cell, the segments filed in it and its eight neighbours, each
    /// once (CSR: `starts`, `items`).
    starts: Vec<u32>,
    items: Vec<u32>,
    /// A bit per cell: whether its 3 × 3 neighbourhood holds any segment
    /// (small enough to stay in cache, unlike `starts` on a big field).
    any: Vec<u64>,
}

impl WallBlocks {
    /// The `segments` of a `width × height` field in cells of at least
    /// `cell` units (see [`Grid::new`]).
    pub fn new(width: f64, height: f64, cell: f64, segments: &[Segment]) -> Self {
        let mut index = Grid::new(width, height, cell);
        index.rebuild_segments(segments);
        let (starts, items) = neighbourhoods(&index);
        let mut any = vec![0u64; starts.len().div_ceil(64)];
        for (c, w) in starts.windows(2).enumerate() {
            if w[1] > w[0] {
                any[c / 64] |= 1 << (c % 64);
            }
        }
        Self {
            index,
            starts,
            items,
            any,
        }
    }

    /// The segments filed cell by cell (each in every cell it passes).
    pub fn index(&self) -> &Grid {
        &self.index
    }

    /// The width of a cell: the farthest a listed neighbourhood reaches.
    pub fn cell_size(&self) -> f64 {
        self.index.cell_size()
    }

    /// The segments of the 3 × 3 cells around `p`, each once, increasing:
    /// every segment that comes within a cell's width of `p` among them.
    #[inline]
    pub fn around(&self, p: Vec2) -> &[u32] {
        let (cx, cy) = self.index.cell_of(p);
        let c = cy * self.index.columns() + cx;
        if self.any[c / 64] & (1 << (c % 64)) == 0 {
            return &[];
        }
        &self.items[self.starts[c] as usize..self.starts[c + 1] as usize]
    }
}

/// For every cell of `index`, the sorted, deduplicated ids of its 3 × 3
/// neighbourhood, as CSR arrays. Each occupied cell hands its ids to its
/// neighbours (a counting sort by cell), and each list is then sorted: a
/// big tiled field has millions of cells, most of them without a wall
/// near, and those cost a count and a copy.
fn neighbourhoods(index: &Grid) -> (Vec<u32>, Vec<u32>) {
    let (nx, ny) = (index.columns(), index.rows());
    let cells = nx * ny;
    // Room for every id each cell is handed, duplicates and all.
    let mut room = vec![0u32; cells + 1];
    for_each_filed(index, |block, ids| {
        block(&mut |n| room[n + 1] += ids.len() as u32);
    });
    for c in 0..cells {
        room[c + 1] += room[c];
    }
    let mut items = vec![0u32; room[cells] as usize];
    let mut next = room.clone();
    for_each_filed(index, |block, ids| {
        block(&mut |n| {
            let at = next[n] as usize;
            items[at..at + ids.len()].copy_from_slice(ids);
            next[n] += ids.len() as u32;
        });
    });
    // Each cell's ids sorted and kept once, moved down over the room of
    // the duplicates.
    let mut starts = Vec::with_capacity(cells + 1);
    starts.push(0u32);
    let mut kept = 0;
    for c in 0..cells {
        let (a, b) = (room[c] as usize, room[c + 1] as usize);
        if b > a {
            items[a..b].sort_unstable();
            for k in a..b {
                if k == a || items[k] != items[k - 1] {
                    items[kept] = items[k];
                    kept += 1;
                }
            }
        }
        starts.push(kept as u32);
    }
    items.truncate(kept);
    (starts, items)
}

/// Calls `f` for every cell of `index` that has ids filed, with a function
/// that visits the cells of its 3 × 3 block and with its ids.
fn for_each_filed(index: &Grid, mut f: impl FnMut(&dyn Fn(&mut dyn FnMut(usize)), &[u32])) {
    let (nx, ny) = (index.columns(), index.rows());
    for cy in 0..ny {
        for cx in 0..nx {
            let ids = index.cell_items(cx, cy);
            if ids.is_empty() {
                continue;
            }
            let block = |g: &mut dyn FnMut(usize)| {
                for y in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                    for x in cx.saturating_sub(1)..=(cx + 1).min(nx - 1) {
                        g(y * nx + x);
                    }
                }
            };
            f(&block, ids);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Every segment within a cell's width of a point is in its list,
        /// and the list is increasing, for cells of any size.
        #[test]
        fn a_block_holds_every_wall_within_a_cell(
            cell in 0.5f64..15.0,
            points in prop::collection::vec((0.0f64..100.0, 0.0f64..100.0), 50),
        ) {
            let cfg = crate::config::pre_calibration();
            let arena = crate::model::arena::Arena::new(&cfg.field, 10.0);
            let segments = arena.segments();
            let blocks = WallBlocks::new(cfg.field.width, cfg.field.height, cell, segments);
            let reach = blocks.cell_size();
            for (x, y) in points {
                let p = Vec2::new(x, y);
                let block = blocks.around(p);
                prop_assert!(block.windows(2).all(|w| w[0] < w[1]));
                for (i, s) in segments.iter().enumerate() {
                    if s.distance_to(p) <= reach {
                        prop_assert!(block.contains(&(i as u32)), "{i} near {p:?}");
                    }
                }
            }
        }
    }
}
