//! The wall segments near a point without a search: the field cut into
//! cells, and for each cell, listed once and in increasing order, the
//! segments that come within a reach of some point of it. A body finds
//! every wall within that reach in its own cell's list. The arena keeps two
//! such lists, one at the sonars' reach (sensing, section 3.2) and one at a
//! move's (Figure 4's "move"). Not a mechanism of the paper: its plain rule
//! is "every segment within r of p", and each list holds all of those (and
//! a few others, that the tests which read the list reject).

use crate::index::spatial::Grid;
use crate::model::geometry::{Segment, Vec2};

/// Each cell's near segments.
#[derive(Clone, Debug)]
pub(crate) struct WallBlocks {
    /// The cells (nothing filed in them).
    cells: Grid,
    /// How near to a cell a listed segment comes, at most.
    reach: f64,
    /// Per cell, the segments that come within `reach` of it, each once
    /// (CSR: `starts`, `items`).
    starts: Vec<u32>,
    items: Vec<u32>,
    /// A bit per cell: whether its list holds any segment (small enough to
    /// stay in cache, unlike `starts` on a big field).
    any: Vec<u64>,
    /// Whether the cells are at most [`FEW_CELLS`]: their offsets then
    /// stay in cache, and the bits are not read (the paper's run: 0.3 M
    /// fewer instructions).
    few: bool,
}

/// Cells whose offsets (128 KiB) stay in cache beside the agents.
const FEW_CELLS: usize = 32_768;

/// How much nearer than `reach` a segment is taken to come, for rounding:
/// a relative and an absolute hair (a list may hold a wall too many, never
/// one too few).
const SLACK: f64 = 1e-9;

impl WallBlocks {
    /// The `segments` of a `width × height` field in cells of at least
    /// `cell` units (see [`Grid::new`]), each cell listing those within
    /// `reach` of it.
    pub fn new(width: f64, height: f64, cell: f64, reach: f64, segments: &[Segment]) -> Self {
        let cells = Grid::new(width, height, cell);
        let (starts, items) = near_lists(&cells, reach, segments);
        let mut any = vec![0u64; starts.len().div_ceil(64)];
        for (c, w) in starts.windows(2).enumerate() {
            if w[1] > w[0] {
                any[c / 64] |= 1 << (c % 64);
            }
        }
        Self {
            few: starts.len() <= FEW_CELLS + 1,
            cells,
            reach,
            starts,
            items,
            any,
        }
    }

    /// The distance within which [`WallBlocks::around`] lists every wall.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// The segments that come within the reach of `p`'s cell, each once,
    /// increasing: every segment within the reach of `p` among them.
    #[inline(always)]
    pub fn around(&self, p: Vec2) -> &[u32] {
        let (cx, cy) = self.cells.cell_of(p);
        let c = cy * self.cells.columns() + cx;
        if !self.few && self.any[c / 64] & (1 << (c % 64)) == 0 {
            return &[];
        }
        &self.items[self.starts[c] as usize..self.starts[c + 1] as usize]
    }
}

/// For every cell of `grid`, in increasing order, the ids of the
/// `segments` that come within `reach` of some point of it, and a few
/// more: those within `reach` and half the cell's diagonal of its centre
/// (a disc about as tight as the cell grown by the reach). Each segment is
/// offered to the cells its box grown so far meets, in segment order, and
/// a counting sort by cell puts the (cell, segment) pairs found in CSR
/// arrays, each cell's in segment order. A big tiled field has millions of
/// cells, most of them without a wall near: those cost a count.
fn near_lists(grid: &Grid, reach: f64, segments: &[Segment]) -> (Vec<u32>, Vec<u32>) {
    let (nx, ny) = (grid.columns(), grid.rows());
    let cell = grid.cell_size();
    // A point filed in a cell lies within half its diagonal of the centre,
    // a hair more for rounding.
    let within = (reach + cell * std::f64::consts::FRAC_1_SQRT_2) * (1.0 + SLACK) + SLACK * cell;
    // Every (cell, segment) near, segment after segment: each distance
    // worked out once (the pairs take twice the lists' bytes while the
    // lists are built).
    let margin = Vec2::splat(within);
    let mut pairs: Vec<(u32, u32)> = Vec::new();
    for (i, s) in segments.iter().enumerate() {
        let (x0, y0) = grid.cell_of(s.a.min(s.b) - margin);
        let (x1, y1) = grid.cell_of(s.a.max(s.b) + margin);
        for cy in y0..=y1 {
            for cx in x0..=x1 {
                let centre = (Vec2::new(cx as f64, cy as f64) + 0.5) * cell;
                if s.distance_to(centre) <= within {
                    pairs.push(((cy * nx + cx) as u32, i as u32));
                }
            }
        }
    }
    let cells = nx * ny;
    let mut starts = vec![0u32; cells + 1];
    for &(c, _) in &pairs {
        starts[c as usize + 1] += 1;
    }
    for c in 0..cells {
        starts[c + 1] += starts[c];
    }
    let mut next = starts.clone();
    let mut items = vec![0u32; pairs.len()];
    for &(c, i) in &pairs {
        let n = &mut next[c as usize];
        items[*n as usize] = i;
        *n += 1;
    }
    (starts, items)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Every segment within the reach of a point is in its list, and
        /// the list is increasing, for cells and reaches of any size.
        #[test]
        fn a_block_holds_every_wall_within_its_reach(
            cell in 0.5f64..15.0,
            reach in 0.1f64..20.0,
            points in prop::collection::vec((0.0f64..100.0, 0.0f64..100.0), 50),
        ) {
            let cfg = crate::config::pre_calibration();
            let arena = crate::model::arena::Arena::new(&cfg.field, 10.0);
            let segments = arena.segments();
            let blocks = WallBlocks::new(cfg.field.width, cfg.field.height, cell, reach, segments);
            // The bits read or not, the same lists.
            let flipped = WallBlocks { few: !blocks.few, ..blocks.clone() };
            for (x, y) in points {
                let p = Vec2::new(x, y);
                let block = blocks.around(p);
                prop_assert_eq!(block, flipped.around(p));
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
