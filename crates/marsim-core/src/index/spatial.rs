//! Uniform grids: the spatial indexes that keep every query of a step local.
//!
//! Agents, wall segments, search points and food points are each filed in a
//! grid of square cells stored as one contiguous CSR array (`starts`,
//! `items`), so a neighbourhood query touches a few cells, never all items.
//! Not a mechanism of the paper: it is what lets the paper's model scale.

use crate::index::wide::trunc_index;
use crate::model::geometry::{Segment, Vec2};

mod bands;
mod nearest;
mod refile;

pub(crate) use nearest::{scan_nearest, scan_nearest_two};

/// Most cells a grid may have; larger fields get coarser cells.
pub const MAX_CELLS: usize = 4_000_000;

/// A uniform grid over `[0, width] × [0, height]` whose cells list item ids.
#[derive(Clone, Debug)]
pub struct Grid {
    cell: f64,
    /// 1 / `cell`, and the largest cell coordinates as floats, for `cell_of`.
    inv_cell: f64,
    max_x: f64,
    max_y: f64,
    nx: usize,
    ny: usize,
    starts: Vec<u32>,
    items: Vec<u32>,
    /// With [`Grid::rebuild_points`], each item's position, in item order,
    /// so that neighbourhood scans read memory in sequence.
    item_pos: Vec<Vec2>,
    /// With [`Grid::rebuild_points`], each point's cell (a reused buffer).
    item_cell: Vec<u32>,
    /// Whether the grid holds points (not segments or boxes), filed in the
    /// cells `item_cell` lists.
    points_filed: bool,
    /// With [`Grid::rebuild_points`], the points that changed cell since
    /// the last filing (id, old cell, new cell), up to one more than
    /// [`refile::FEW`] (a reused buffer).
    moves: Vec<(u32, u32, u32)>,
}

impl Grid {
    /// An empty grid with cells of at least `cell` units (coarser if the
    /// field would otherwise need more than [`MAX_CELLS`] cells).
    pub fn new(width: f64, height: f64, cell: f64) -> Self {
        let min_cell = (width * height / MAX_CELLS as f64).sqrt();
        let cell = cell.max(min_cell).max(f64::MIN_POSITIVE);
        let nx = ((width / cell).ceil() as usize).max(1);
        let ny = ((height / cell).ceil() as usize).max(1);
        Self {
            cell,
            inv_cell: 1.0 / cell,
            max_x: (nx - 1) as f64,
            max_y: (ny - 1) as f64,
            nx,
            ny,
            starts: vec![0; nx * ny + 1],
            items: Vec::new(),
            item_pos: Vec::new(),
            item_cell: Vec::new(),
            points_filed: false,
            moves: Vec::new(),
        }
    }

    /// Number of cells across.
    pub fn columns(&self) -> usize {
        self.nx
    }

    /// Number of cells up.
    pub fn rows(&self) -> usize {
        self.ny
    }

    /// The side of one cell.
    pub fn cell_size(&self) -> f64 {
        self.cell
    }

    /// The cell holding `p`, clamped to the grid.
    #[inline(always)]
    pub fn cell_of(&self, p: Vec2) -> (usize, usize) {
        let max = Vec2::new(self.max_x, self.max_y);
        clamped_cell(p, Vec2::splat(self.inv_cell), max)
    }

    /// Files point `i` in the cell of `points[i]` (counting sort, O(n + cells)),
    /// ids ascending within a cell. Reuses its buffers: no allocation once
    /// the grid has held as many points. When every point lies in the cell
    /// it was filed in before (most steps of a small swarm: an agent crosses
    /// a cell in tens of steps), the cells' lists stand and only the
    /// positions are copied: the same grid, without the pass over all cells.
    /// When a few changed cell, their lists are mended in place
    /// ([`refile`]), again the same grid.
    pub fn rebuild_points(&mut self, points: &[Vec2]) {
        let cells = self.nx * self.ny;
        let mut filed = std::mem::take(&mut self.item_cell);
        let refiled = self.points_filed && filed.len() == points.len();
        filed.resize(points.len(), 0);
        // The moves go to a buffer apart, and the grid is read through a
        // shared borrow, so that its fields stay in registers.
        let mut moves = std::mem::take(&mut self.moves);
        moves.clear();
        let grid = &*self;
        for (i, (c, p)) in filed.iter_mut().zip(points).enumerate() {
            let (cx, cy) = grid.cell_of(*p);
            let cell = (cy * grid.nx + cx) as u32;
            if cell != *c && moves.len() <= refile::FEW {
                moves.push((i as u32, *c, cell));
            }
            *c = cell;
        }
        self.moves = moves;
        self.item_cell = filed;
        self.points_filed = true;
        // A few points moved to other cells: their lists are mended in
        // place (the same lists as the sort's), else sorted afresh.
        if refiled && (self.moves.is_empty() || self.refile_few()) {
            for (q, &i) in self.item_pos.iter_mut().zip(&self.items) {
                *q = points[i as usize];
            }
            return;
        }
        self.starts.iter_mut().for_each(|s| *s = 0);
        for &c in &self.item_cell {
            self.starts[c as usize] += 1;
        }
        // Each cell's end, then, filling from the back, each cell's start.
        let mut end = 0;
        for s in &mut self.starts[..cells] {
            end += *s;
            *s = end;
        }
        self.starts[cells] = end;
        self.items.resize(points.len(), 0);
        self.item_pos.resize(points.len(), Vec2::ZERO);
        for (i, &c) in self.item_cell.iter().enumerate().rev() {
            let s = &mut self.starts[c as usize];
            *s -= 1;
            self.items[*s as usize] = i as u32;
            self.item_pos[*s as usize] = points[i];
        }
    }

    /// Files segment `i` in every cell it passes through (and, for safety
    /// against rounding, possibly a neighbour of such a cell). The work and
    /// memory are proportional to the cells crossed, not to the segment's
    /// bounding box.
    pub fn rebuild_segments(&mut self, segments: &[Segment]) {
        // (cell, segment) for every cell a segment passes, in segment order;
        // then a stable counting sort by cell, so each cell lists its
        // segments in increasing order. No list per cell: a big tiled field
        // has millions of cells, most of them without a wall.
        self.points_filed = false;
        let mut filed: Vec<(u32, u32)> = Vec::new();
        let eps = 1e-7 * self.cell;
        for (i, sg) in segments.iter().enumerate() {
            let (lo, hi) = (sg.a.min(sg.b), sg.a.max(sg.b));
            let (_, y0) = self.cell_of(lo - Vec2::splat(eps));
            let (_, y1) = self.cell_of(hi + Vec2::splat(eps));
            let d = sg.b - sg.a;
            for cy in y0..=y1 {
                // The part of the segment within this row's band of y.
                let band_lo = (cy as f64 * self.cell - eps).max(lo.y);
                let band_hi = ((cy + 1) as f64 * self.cell + eps).min(hi.y);
                let (xa, xb) = if d.y == 0.0 {
                    (lo.x, hi.x)
                } else {
                    let x_at = |y: f64| sg.a.x + d.x * ((y - sg.a.y) / d.y).clamp(0.0, 1.0);
                    let (p, q) = (x_at(band_lo), x_at(band_hi));
                    (p.min(q), p.max(q))
                };
                let (x0, _) = self.cell_of(Vec2::new(xa - eps, 0.0));
                let (x1, _) = self.cell_of(Vec2::new(xb + eps, 0.0));
                for cx in x0..=x1 {
                    filed.push(((cy * self.nx + cx) as u32, i as u32));
                }
            }
        }
        self.starts.iter_mut().for_each(|s| *s = 0);
        for &(c, _) in &filed {
            self.starts[c as usize + 1] += 1;
        }
        for c in 0..self.nx * self.ny {
            self.starts[c + 1] += self.starts[c];
        }
        let mut next = self.starts.clone();
        self.items.clear();
        self.items.resize(filed.len(), 0);
        for &(c, i) in &filed {
            let at = &mut next[c as usize];
            self.items[*at as usize] = i;
            *at += 1;
        }
    }

    /// Files box `i` (its corners `lo`, `hi`) in every cell it overlaps.
    pub fn rebuild_boxes(&mut self, boxes: &[(Vec2, Vec2)]) {
        let mut lists: Vec<Vec<u32>> = vec![Vec::new(); self.nx * self.ny];
        for (i, &(lo, hi)) in boxes.iter().enumerate() {
            let (x0, y0, x1, y1) = self.cell_range(lo, hi);
            for cy in y0..=y1 {
                for list in &mut lists[cy * self.nx + x0..=cy * self.nx + x1] {
                    list.push(i as u32);
                }
            }
        }
        self.fill_from(&lists);
    }

    /// The CSR arrays from one list of ids per cell.
    fn fill_from(&mut self, lists: &[Vec<u32>]) {
        self.points_filed = false;
        self.starts[0] = 0;
        self.items.clear();
        for (c, list) in lists.iter().enumerate() {
            self.items.extend_from_slice(list);
            self.starts[c + 1] = self.items.len() as u32;
        }
    }

    /// The ids filed in cell `(cx, cy)`.
    #[inline]
    pub fn cell_items(&self, cx: usize, cy: usize) -> &[u32] {
        let c = cy * self.nx + cx;
        &self.items[self.starts[c] as usize..self.starts[c + 1] as usize]
    }

    /// The ids filed in cell `(cx, cy)` of a grid built by
    /// [`Grid::rebuild_points`], and their positions.
    #[inline]
    pub fn cell_points(&self, cx: usize, cy: usize) -> (&[u32], &[Vec2]) {
        let c = cy * self.nx + cx;
        let r = self.starts[c] as usize..self.starts[c + 1] as usize;
        (&self.items[r.clone()], &self.item_pos[r])
    }

    /// The ranges of `items` filed in the cells that meet the square of
    /// half-side `r` around `p`: one range per row of cells, since the cells
    /// of a row are consecutive in the CSR arrays.
    #[inline(always)]
    fn rows_near(&self, p: Vec2, r: f64) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        let (x0, y0) = self.cell_of(p - Vec2::splat(r));
        let (x1, y1) = self.cell_of(p + Vec2::splat(r));
        (y0..=y1).map(move |cy| {
            self.starts[cy * self.nx + x0] as usize..self.starts[cy * self.nx + x1 + 1] as usize
        })
    }

    /// Calls `f` with the range of `items` of each row of the cells that
    /// meet the square of half-side `r` around `p`, as [`Grid::rows_near`]
    /// lists them: one cell index a row, stepped by a row's width, and the
    /// rows' end tested at the end (the paper's run read 1.7 M fewer
    /// instructions than through the iterator). `r` is not negative (every
    /// caller's is a reach).
    #[inline(always)]
    fn for_each_row_near(&self, p: Vec2, r: f64, mut f: impl FnMut(std::ops::Range<usize>)) {
        debug_assert!(r >= 0.0 || r.is_nan(), "a negative reach {r}");
        let (x0, y0) = self.cell_of(p - Vec2::splat(r));
        let (x1, y1) = self.cell_of(p + Vec2::splat(r));
        let (nx, w) = (self.nx, x1 + 1 - x0);
        let (mut c, last) = (y0 * nx + x0, y1 * nx + x0);
        let starts = &self.starts[..];
        loop {
            f(starts[c] as usize..starts[c + w] as usize);
            if c >= last {
                break;
            }
            c += nx;
        }
    }

    /// Like [`Grid::for_each_near`] for a grid built by
    /// [`Grid::rebuild_points`], passing each point's position as filed.
    #[inline(always)]
    pub fn for_each_point_near(&self, p: Vec2, r: f64, mut f: impl FnMut(u32, Vec2)) {
        // The two lists as slices of one length, taken once: a row's
        // range is then checked against one length, kept in a register.
        let items = &self.items[..];
        let pos = &self.item_pos[..items.len()];
        self.for_each_row_near(p, r, |row| {
            for (&i, &q) in items[row.clone()].iter().zip(&pos[row]) {
                f(i, q);
            }
        });
    }

    /// [`Grid::for_each_point_near`]'s points as an iterator: (id, position
    /// as filed). Not the other's body: sensing's loop written through it
    /// cost 10.7 M more instructions on the paper's run (issue 33).
    #[inline(always)]
    pub fn points_near(&self, p: Vec2, r: f64) -> impl Iterator<Item = (u32, Vec2)> + '_ {
        self.rows_near(p, r).flat_map(move |row| {
            let items = self.items[row.clone()].iter().copied();
            items.zip(self.item_pos[row].iter().copied())
        })
    }

    /// Calls `f` with every id filed in a cell that meets the square of
    /// half-side `r` around `p`. An id filed in several cells comes several times.
    #[inline]
    pub fn for_each_near(&self, p: Vec2, r: f64, mut f: impl FnMut(u32)) {
        self.for_each_row_near(p, r, |row| self.items[row].iter().for_each(|&i| f(i)));
    }

    /// The distance from `p` to cell `(x, y)` (0 inside), less a hair, so
    /// that it never exceeds the distance to a point filed there.
    #[inline]
    pub(crate) fn cell_distance(&self, p: Vec2, x: usize, y: usize) -> f64 {
        let lo = Vec2::new(x as f64, y as f64) * self.cell;
        let d = (lo - p)
            .max(p - (lo + Vec2::splat(self.cell)))
            .max(Vec2::ZERO);
        d.length() * (1.0 - 1e-9) - 1e-9 * self.cell
    }

    /// Calls `f(x, y)` for every cell at Chebyshev distance `ring` from
    /// `centre` within the inclusive cell range `bounds`, row by row.
    pub fn ring_cells(
        &self,
        (cx, cy): (usize, usize),
        ring: usize,
        (bx0, by0, bx1, by1): (usize, usize, usize, usize),
        mut f: impl FnMut(usize, usize),
    ) {
        let (x0, x1) = (cx.saturating_sub(ring).max(bx0), (cx + ring).min(bx1));
        let (y0, y1) = (cy.saturating_sub(ring).max(by0), (cy + ring).min(by1));
        for y in y0..=y1 {
            if y.abs_diff(cy) == ring {
                (x0..=x1).for_each(|x| f(x, y));
            } else {
                // Inside the ring's box only its left and right columns are new.
                if cx >= bx0 + ring {
                    f(cx - ring, y);
                }
                if cx + ring <= bx1 {
                    f(cx + ring, y);
                }
            }
        }
    }

    /// The whole grid as an inclusive cell range.
    pub fn all_cells(&self) -> (usize, usize, usize, usize) {
        (0, 0, self.nx - 1, self.ny - 1)
    }

    /// The inclusive cell range covering the box `(lo, hi)`.
    pub fn cell_range(&self, lo: Vec2, hi: Vec2) -> (usize, usize, usize, usize) {
        let (x0, y0) = self.cell_of(lo);
        let (x1, y1) = self.cell_of(hi);
        (x0, y0, x1, y1)
    }
}

/// The cell `(⌊p.x·per.x⌋, ⌊p.y·per.y⌋)` of `p`, each coordinate clamped to
/// `0..=max` first (a NaN to 0): a grid's cell, for cells of any shape.
#[inline(always)]
pub(crate) fn clamped_cell(p: Vec2, per: Vec2, max: Vec2) -> (usize, usize) {
    // On x86-64 both coordinates go in SSE2's two lanes: `maxpd` and
    // `minpd` are the plain form's two compares (each returns its second
    // operand unless the first compares true, so a NaN gives 0), and
    // `cvttpd2dq` truncates as `trunc_index` does (the paper's run: 1.4 M
    // fewer instructions than one coordinate at a time).
    #[cfg(target_arch = "x86_64")]
    if let Some(sse2) = pulp::core_arch::x86::Sse2::try_new() {
        let v = sse2._mm_mul_pd(sse2._mm_set_pd(p.y, p.x), sse2._mm_set_pd(per.y, per.x));
        let v = sse2._mm_max_pd(v, sse2._mm_setzero_pd());
        let v = sse2._mm_min_pd(v, sse2._mm_set_pd(max.y, max.x));
        let c = sse2._mm_cvttpd_epi32(v);
        let y = sse2._mm_shuffle_epi32::<1>(c);
        return (
            sse2._mm_cvtsi128_si32(c) as u32 as usize,
            sse2._mm_cvtsi128_si32(y) as u32 as usize,
        );
    }
    clamped_cell_plain(p, per, max)
}

/// [`clamped_cell`] one coordinate at a time, as the browser's wasm build
/// runs it (and the tests' reference for the lanes).
#[inline(always)]
fn clamped_cell_plain(p: Vec2, per: Vec2, max: Vec2) -> (usize, usize) {
    // Clamped to 0..=max first (a NaN to 0), then truncated toward zero
    // (floor for x ≥ 0). A grid has fewer than 2³¹ cells a side, so the
    // clamped value needs no saturating cast. The clamp is written as two
    // compares, which compile to one `maxsd` and one `minsd`, where
    // `f64::max` and `min` also order NaNs (the same results here).
    let clamp = |v: f64, max: f64| {
        let v = if v > 0.0 { v } else { 0.0 };
        trunc_index(if v < max { v } else { max })
    };
    (clamp(p.x * per.x, max.x), clamp(p.y * per.y, max.y))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn points_are_filed_in_their_cells() {
        let mut g = Grid::new(10.0, 10.0, 5.0);
        g.rebuild_points(&[
            Vec2::new(1.0, 1.0),
            Vec2::new(6.0, 1.0),
            Vec2::new(2.0, 2.0),
        ]);
        assert_eq!(g.cell_items(0, 0), &[0, 2]);
        assert_eq!(g.cell_items(1, 0), &[1]);
        assert!(g.cell_items(1, 1).is_empty());
    }

    #[test]
    fn a_diagonal_is_filed_only_along_its_path() {
        let mut g = Grid::new(100.0, 100.0, 1.0);
        g.rebuild_segments(&[Segment::new(Vec2::new(0.5, 0.5), Vec2::new(99.5, 99.5))]);
        let filed: usize = (0..100)
            .flat_map(|y| (0..100).map(move |x| (x, y)))
            .map(|(x, y)| g.cell_items(x, y).len())
            .sum();
        // The diagonal crosses the 100 cells (k, k) and, within rounding, may
        // touch their neighbours; a bounding-box filing would use 10 000.
        assert!((100..=300).contains(&filed), "{filed}");
        assert!((0..100).all(|k| g.cell_items(k, k) == [0]));
    }

    proptest! {
        /// Every cell a segment passes through lists it.
        #[test]
        fn segments_are_filed_in_every_cell_they_cross(
            a in (0.0f64..50.0, 0.0f64..30.0),
            b in (0.0f64..50.0, 0.0f64..30.0),
            cell in 0.5f64..10.0,
        ) {
            let sg = Segment::new(Vec2::new(a.0, a.1), Vec2::new(b.0, b.1));
            let mut g = Grid::new(50.0, 30.0, cell);
            g.rebuild_segments(&[sg]);
            for k in 0..=200 {
                let (cx, cy) = g.cell_of(sg.at(k as f64 / 200.0));
                prop_assert_eq!(g.cell_items(cx, cy), &[0u32][..]);
            }
        }

        /// Filing points again after a small move, in place where no point
        /// changed cell, gives the grid a fresh filing gives: the same
        /// cells, items and positions. Also after a segment filing, whose
        /// lists must not be taken for the points'.
        #[test]
        fn refiling_in_place_is_a_fresh_filing(
            pts in prop::collection::vec((0.0f64..50.0, 0.0f64..30.0), 0..60),
            moves in prop::collection::vec((-0.3f64..0.3, -0.3f64..0.3), 60),
            cell in 0.5f64..20.0,
            segments_first in any::<bool>(),
        ) {
            let pts: Vec<Vec2> = pts.into_iter().map(|(x, y)| Vec2::new(x, y)).collect();
            let moved: Vec<Vec2> = pts.iter().zip(&moves).map(|(p, m)| *p + Vec2::new(m.0, m.1)).collect();
            let mut again = Grid::new(50.0, 30.0, cell);
            if segments_first {
                again.rebuild_segments(&[Segment::new(Vec2::new(1.0, 1.0), Vec2::new(40.0, 20.0))]);
            }
            let mut fresh = again.clone();
            again.rebuild_points(&pts);
            again.rebuild_points(&moved);
            fresh.rebuild_points(&moved);
            prop_assert_eq!(&again.starts, &fresh.starts);
            prop_assert_eq!(&again.items, &fresh.items);
            prop_assert_eq!(&again.item_pos, &fresh.item_pos);
            prop_assert_eq!(&again.item_cell, &fresh.item_cell);
        }

        /// The walks row by row visit what the iterator over `rows_near`
        /// does, in its order, also where the square leaves the grid.
        #[test]
        fn row_walks_are_the_rows_iterators(
            pts in prop::collection::vec((0.0f64..50.0, 0.0f64..30.0), 0..60),
            q in (-10.0f64..60.0, -10.0f64..40.0),
            r in 0.0f64..25.0,
            cell in 0.5f64..20.0,
        ) {
            let pts: Vec<Vec2> = pts.into_iter().map(|(x, y)| Vec2::new(x, y)).collect();
            let q = Vec2::new(q.0, q.1);
            let mut g = Grid::new(50.0, 30.0, cell);
            g.rebuild_points(&pts);
            let mut walked = Vec::new();
            g.for_each_point_near(q, r, |i, p| walked.push((i, p)));
            prop_assert_eq!(&walked, &g.points_near(q, r).collect::<Vec<_>>());
            let mut ids = Vec::new();
            g.for_each_near(q, r, |i| ids.push(i));
            let rows: Vec<u32> = g.rows_near(q, r).flat_map(|row| g.items[row].to_vec()).collect();
            prop_assert_eq!(ids, rows);
        }

        /// `cell_of` in lanes is the plain clamp and truncation, also off
        /// the grid, at its edges, and for NaN and infinite coordinates.
        #[test]
        fn cell_of_in_lanes_is_the_plain_clamp(
            x in prop_oneof![-1e12f64..1e12, Just(f64::NAN), Just(f64::INFINITY), Just(-0.0), Just(50.0)],
            y in prop_oneof![-100.0f64..100.0, Just(f64::NAN), Just(f64::NEG_INFINITY), Just(0.0), Just(30.0)],
            (w, h) in (0.5f64..1e4, 0.5f64..1e4),
            cell in 0.01f64..20.0,
        ) {
            let g = Grid::new(w, h, cell);
            let p = Vec2::new(x, y);
            let (cx, cy) = g.cell_of(p);
            let (per, max) = (Vec2::splat(g.inv_cell), Vec2::new(g.max_x, g.max_y));
            prop_assert_eq!((cx, cy), clamped_cell_plain(p, per, max));
            prop_assert!(cx < g.columns() && cy < g.rows());
        }

        #[test]
        fn nearest_matches_brute_force(
            pts in prop::collection::vec((0.0f64..50.0, 0.0f64..30.0), 1..60),
            q in (0.0f64..50.0, 0.0f64..30.0),
            cell in 0.5f64..20.0,
        ) {
            let pts: Vec<Vec2> = pts.into_iter().map(|(x, y)| Vec2::new(x, y)).collect();
            let q = Vec2::new(q.0, q.1);
            let mut g = Grid::new(50.0, 30.0, cell);
            g.rebuild_points(&pts);
            let (id, d) = g.nearest(q, None, |_| true, |i| Some((pts[i as usize] - q).length_squared())).unwrap();
            let brute = pts.iter().map(|p| (*p - q).length()).fold(f64::INFINITY, f64::min);
            prop_assert_eq!(d, brute);
            prop_assert_eq!((pts[id as usize] - q).length(), brute);
        }
    }
}
