//! The nearest item to a point, and the distance of the next one, searched
//! ring by ring over a [`Grid`]'s cells. Not a mechanism of the paper: the
//! food point an agent steers to (section 3.2) and the nearest agent at any
//! distance are each such a question, and a kept answer's lease
//! ([`crate::index::kept`]) needs the next candidate's distance too.
//!
//! One search serves both: what it keeps ([`Keep`]) says how far it must
//! still look. The nearest alone may stop at the best distance so far; the
//! nearest with the next may stop only at the second best, so it visits
//! every cell the first visits, and finds the same nearest. A plain scan of
//! a few items ([`scan_nearest`], [`scan_nearest_two`]) keeps the same way.

use super::Grid;
use crate::model::geometry::Vec2;

/// What a ring search keeps of the candidates offered so far.
trait Keep {
    /// Offers candidate `i` at squared distance `d2`.
    fn offer(&mut self, i: u32, d2: f64);
    /// How far a candidate may lie and still change the answer, if bounded.
    fn reach(&self) -> Option<f64>;
    /// Squared distances above this cannot change the answer (and are not
    /// offered: they cost no square root).
    fn limit(&self) -> f64;
}

/// The nearest: the lowest `(√d2, id)`.
#[derive(Default)]
struct Nearest {
    best: Option<(u32, f64)>,
    limit: Option<f64>,
}

impl Nearest {
    /// Offers candidate `i` at squared distance `d2`, distance `d` (its
    /// root); whether it is now the nearest.
    #[inline]
    fn take(&mut self, i: u32, d2: f64, d: f64) -> bool {
        let nearer = self
            .best
            .is_none_or(|(bi, bd)| d < bd || (d == bd && i < bi));
        if nearer {
            self.best = Some((i, d));
            self.limit = Some(d2 * (1.0 + 1e-12));
        }
        nearer
    }
}

impl Keep for Nearest {
    #[inline]
    fn offer(&mut self, i: u32, d2: f64) {
        self.take(i, d2, d2.sqrt());
    }

    #[inline]
    fn reach(&self) -> Option<f64> {
        self.best.map(|(_, d)| d)
    }

    #[inline]
    fn limit(&self) -> f64 {
        self.limit.unwrap_or(f64::INFINITY)
    }
}

/// The nearest, as [`Nearest`] keeps it, and the lowest distance of the
/// others (infinite while there is none).
struct NearestTwo {
    first: Nearest,
    /// The nearest's squared distance, to take over when it is displaced.
    first2: f64,
    second: f64,
    second2: f64,
    /// [`Keep::limit`]: above both the nearest's and the second's.
    limit: f64,
}

impl NearestTwo {
    fn new() -> Self {
        Self {
            first: Nearest::default(),
            first2: f64::INFINITY,
            second: f64::INFINITY,
            second2: f64::INFINITY,
            limit: f64::INFINITY,
        }
    }

    /// The nearest, its distance and the next distance.
    fn answer(&self) -> Option<(u32, f64, f64)> {
        self.first.best.map(|(i, d)| (i, d, self.second))
    }
}

impl Keep for NearestTwo {
    #[inline]
    fn offer(&mut self, i: u32, d2: f64) {
        let before = self.first.best;
        let d = d2.sqrt();
        if self.first.take(i, d2, d) {
            // The displaced nearest (if any) is now the nearest of the
            // others: it was no farther than any of them.
            if let Some((_, bd)) = before {
                (self.second, self.second2) = (bd, self.first2);
            }
            self.first2 = d2;
        } else if d < self.second {
            (self.second, self.second2) = (d, d2);
        } else {
            return;
        }
        // Beyond it a candidate neither beats or ties the nearest nor
        // comes nearer than the second.
        self.limit = self.first.limit().max(self.second2 * (1.0 + 1e-12));
    }

    #[inline]
    fn reach(&self) -> Option<f64> {
        (self.second < f64::INFINITY).then_some(self.second)
    }

    #[inline]
    fn limit(&self) -> f64 {
        self.limit
    }
}

impl Grid {
    /// The id minimising the distance `√dist2(id)` over ids for which
    /// `dist2` is `Some`, and that distance, searched
    /// ring by ring around `p` within the cell range `bounds` (inclusive
    /// `(x0, y0, x1, y1)`, or the whole grid). Ties go to the lower id.
    /// Cells for which `cell_ok(cy · columns + cx)` is false are skipped.
    /// `dist2` must return a true squared distance from `p`, so that a ring
    /// whose cells are all farther than the best so far ends the search. Only
    /// a candidate within rounding of the best so far costs a square root.
    pub fn nearest(
        &self,
        p: Vec2,
        bounds: Option<(usize, usize, usize, usize)>,
        cell_ok: impl Fn(usize) -> bool,
        dist2: impl FnMut(u32) -> Option<f64>,
    ) -> Option<(u32, f64)> {
        let mut keep = Nearest::default();
        self.search(p, bounds, cell_ok, dist2, &mut keep);
        keep.best
    }

    /// [`Grid::nearest`] over the whole grid, and the distance of the
    /// nearest of the other ids (infinite if there is none): what a second
    /// search without the nearest would find, in one search. For a grid
    /// of points ([`Grid::rebuild_points`]), where each id is filed once.
    pub fn nearest_two(
        &self,
        p: Vec2,
        dist2: impl FnMut(u32) -> Option<f64>,
    ) -> Option<(u32, f64, f64)> {
        let mut keep = NearestTwo::new();
        self.search(p, None, |_| true, dist2, &mut keep);
        keep.answer()
    }

    /// Offers `keep` every candidate that may change its answer, ring by
    /// ring around `p`, until the rings lie beyond its reach.
    #[inline]
    fn search<K: Keep>(
        &self,
        p: Vec2,
        bounds: Option<(usize, usize, usize, usize)>,
        cell_ok: impl Fn(usize) -> bool,
        mut dist2: impl FnMut(u32) -> Option<f64>,
        keep: &mut K,
    ) {
        let (bx0, by0, bx1, by1) = bounds.unwrap_or(self.all_cells());
        let (cx, cy) = self.cell_of(p);
        let (cx, cy) = (cx.clamp(bx0, bx1), cy.clamp(by0, by1));
        let max_ring = (cx - bx0).max(bx1 - cx).max(cy - by0).max(by1 - cy);
        let mut consider = |i: u32, keep: &mut K| consider(keep, i, dist2(i));
        // Rings 0 and 1 together, the 3 × 3 block, a row of cells at a time
        // (consecutive in the CSR arrays; `cell_ok` only saves work, so it
        // is not needed here).
        let (x0, x1) = (cx.saturating_sub(1).max(bx0), (cx + 1).min(bx1));
        for y in cy.saturating_sub(1).max(by0)..=(cy + 1).min(by1) {
            let row =
                self.starts[y * self.nx + x0] as usize..self.starts[y * self.nx + x1 + 1] as usize;
            self.items[row].iter().for_each(|&i| consider(i, keep));
        }
        for ring in 2..=max_ring {
            if let Some(reach) = keep.reach() {
                // Every cell of this ring is at least (ring − 1) cells away.
                if (ring as f64 - 1.0) * self.cell > reach {
                    break;
                }
            }
            self.ring_cells((cx, cy), ring, (bx0, by0, bx1, by1), |x, y| {
                // A cell wholly beyond the reach holds nothing that changes
                // the answer (this prunes most of a far range when `p` lies
                // outside `bounds`).
                let far = keep
                    .reach()
                    .is_some_and(|r| self.cell_distance(p, x, y) > r);
                if !far && cell_ok(y * self.nx + x) {
                    self.cell_items(x, y)
                        .iter()
                        .for_each(|&i| consider(i, keep));
                }
            });
        }
    }
}

/// Offers `keep` candidate `i` at squared distance `d2`, if it has one
/// within the keep's limit.
#[inline]
fn consider(keep: &mut impl Keep, i: u32, d2: Option<f64>) {
    if let Some(d2) = d2.filter(|&d2| d2 <= keep.limit()) {
        keep.offer(i, d2);
    }
}

/// [`Grid::nearest`]'s answer over ids `0..n` by a plain scan in id order
/// (for a few items, where a grid would visit more empty cells than items).
pub(crate) fn scan_nearest(n: usize, dist2: impl FnMut(u32) -> Option<f64>) -> Option<(u32, f64)> {
    let mut keep = Nearest::default();
    scan(n, dist2, &mut keep);
    keep.best
}

/// [`Grid::nearest_two`]'s answer over ids `0..n` by a plain scan.
pub(crate) fn scan_nearest_two(
    n: usize,
    dist2: impl FnMut(u32) -> Option<f64>,
) -> Option<(u32, f64, f64)> {
    let mut keep = NearestTwo::new();
    scan(n, dist2, &mut keep);
    keep.answer()
}

/// Offers `keep` every id of `0..n` that has a distance, in order: a few
/// items, for which the limit's test would cost more than the roots it
/// spares (the answer is the same either way).
#[inline]
fn scan(n: usize, mut dist2: impl FnMut(u32) -> Option<f64>, keep: &mut impl Keep) {
    for i in 0..n as u32 {
        if let Some(d2) = dist2(i) {
            keep.offer(i, d2);
        }
    }
}
