//! The unsearched search points of each map area (section 2.2), kept as one
//! contiguous list per area and in a 2-d tree per area ([`PointTree`]), so
//! that ΔS_sp's "nearest unsearched point of the chosen area" looks at that
//! area's points alone: a short list is scanned (branch-free, the faster on
//! this machine), a long one searched in the tree, in O(log n).
//!
//! Area `a`'s unsearched points are `ids[start[a] .. start[a] + left[a]]`,
//! with their positions beside them in `xs`, `ys`; marking a point swaps it past
//! the end of its area's list. The order inside a list is therefore not the
//! points' order, and [`AreaPoints::nearest`] breaks ties by point id, so
//! its answer depends on the set alone.

use crate::index::tree::PointTree;
use crate::index::wall_runs::WallRuns;
use crate::model::geometry::{Segment, Vec2};

/// Up to this many unsearched points, an area's list is scanned; beyond,
/// its tree is searched (measured on preset 2 tiled 20 × 20: a scan of 60 to
/// 100 points beats the tree, a long list does not).
const SCAN: usize = 128;

/// Unsearched points per area, CSR-style.
#[derive(Clone, Debug)]
pub struct AreaPoints {
    start: Vec<u32>,
    left: Vec<u32>,
    ids: Vec<u32>,
    /// The positions beside `ids`, x and y apart so that a scan runs in
    /// vector lanes.
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// Where each point sits in `ids`.
    slot: Vec<u32>,
    /// Each area's points, unsearched ones live; tree ids are places in
    /// the area's first `ids` order, `tree_ids[start[a]..]`. Empty when
    /// `runs` answers instead (for every agent within the field).
    trees: Vec<PointTree>,
    tree_ids: Vec<u32>,
    /// Each point's id in its area's tree.
    local: Vec<u32>,
    /// The points as runs along walls, when they were given as such.
    runs: Option<WallRuns>,
}

impl AreaPoints {
    /// Every point (positions `points`, areas `area_of`) unsearched, in
    /// `areas` areas, searched in lists and trees (the tests' entry: the
    /// map builds them by [`AreaPoints::on_walls`]).
    #[cfg(test)]
    pub fn new(points: &[Vec2], area_of: &[u32], areas: usize) -> Self {
        Self::lists(points, area_of, areas, true)
    }

    /// The lists, with a tree per area if `trees`.
    fn lists(points: &[Vec2], area_of: &[u32], areas: usize, trees: bool) -> Self {
        let mut start = vec![0u32; areas + 1];
        for &a in area_of {
            start[a as usize + 1] += 1;
        }
        for a in 0..areas {
            start[a + 1] += start[a];
        }
        let left: Vec<u32> = (0..areas).map(|a| start[a + 1] - start[a]).collect();
        let mut next = start.clone();
        let mut ids = vec![0u32; points.len()];
        let mut pos = vec![Vec2::ZERO; points.len()];
        let mut slot = vec![0u32; points.len()];
        for (k, (&a, &p)) in area_of.iter().zip(points).enumerate() {
            let s = next[a as usize] as usize;
            next[a as usize] += 1;
            ids[s] = k as u32;
            pos[s] = p;
            slot[k] = s as u32;
        }
        let trees = (0..areas)
            .filter(|_| trees)
            .map(|a| PointTree::new(&pos[start[a] as usize..start[a + 1] as usize]))
            .collect();
        let local = (0..points.len())
            .map(|k| slot[k] - start[area_of[k] as usize])
            .collect();
        let tree_ids = ids.clone();
        start.pop();
        Self {
            start,
            left,
            ids,
            xs: pos.iter().map(|q| q.x).collect(),
            ys: pos.iter().map(|q| q.y).collect(),
            slot,
            trees,
            tree_ids,
            local,
            runs: None,
        }
    }

    /// The lists for points cut from walls, `segments[s]`'s being
    /// `points[offsets[s]..offsets[s + 1]]` at the middles of equal pieces:
    /// [`AreaPoints::nearest`] then looks along the walls ([`WallRuns`]).
    pub fn on_walls(
        points: &[Vec2],
        area_of: &[u32],
        areas: usize,
        segments: &[Segment],
        offsets: &[u32],
    ) -> Self {
        let runs = WallRuns::new(points, area_of, areas, segments, offsets);
        // With runs, the trees would never be searched.
        let lists = Self::lists(points, area_of, areas, runs.is_none());
        Self { runs, ..lists }
    }

    /// Unsearched points left in area `a`.
    #[cfg(test)]
    pub fn left(&self, a: usize) -> usize {
        self.left[a] as usize
    }

    /// Takes point `k` of area `a`, unsearched until now, off its list.
    pub fn remove(&mut self, k: u32, a: usize) {
        let s = self.slot[k as usize] as usize;
        let last = (self.start[a] + self.left[a] - 1) as usize;
        self.ids.swap(s, last);
        self.xs.swap(s, last);
        self.ys.swap(s, last);
        self.slot[self.ids[s] as usize] = s as u32;
        self.slot[k as usize] = last as u32;
        self.left[a] -= 1;
        if let Some(tree) = self.trees.get_mut(a) {
            tree.kill(self.local[k as usize]);
        }
        if let Some(r) = &mut self.runs {
            r.remove(k);
        }
    }

    /// The unsearched point of area `a` nearest to `p` (by the same
    /// `(q − p).length()` as the grid search), the lower id on a tie.
    ///
    /// Squared distances are compared first, without a square root: only
    /// the points whose squared distance is within rounding of the least can
    /// tie with it in `length()`, and those are compared as the grid search
    /// compares them.
    pub fn nearest(&self, p: Vec2, a: usize) -> Option<(u32, Vec2)> {
        if let Some(found) = self.runs.as_ref().and_then(|r| r.nearest(p, a)) {
            return found;
        }
        let s = self.start[a] as usize;
        let at = |slot: usize| Vec2::new(self.xs[slot], self.ys[slot]);
        if self.left[a] as usize > SCAN && !self.trees.is_empty() {
            let (l, _) = self.trees[a].nearest(p, |_| true)?;
            let k = self.tree_ids[s + l as usize];
            return Some((k, at(self.slot[k as usize] as usize)));
        }
        let range = s..s + self.left[a] as usize;
        let (xs, ys) = (&self.xs[range.clone()], &self.ys[range.clone()]);
        let (least, first) = least_distance_squared(xs, ys, p)?;
        // sqrt is monotonic: a point whose length() equals the least one's
        // has a squared distance within a few ulps of `least`.
        let near = least * (1.0 + 1e-12);
        let within = xs
            .iter()
            .zip(ys)
            .map(|(&x, &y)| u32::from(distance_squared(x, y, p) <= near))
            .sum::<u32>();
        if within == 1 {
            return Some((self.ids[s + first], at(s + first)));
        }
        // Points within rounding of a tie: the lengths decide, then the ids.
        let mut best: Option<(u32, f64, usize)> = None;
        for (((slot, &k), &x), &y) in range.zip(&self.ids[s..]).zip(xs).zip(ys) {
            let d2 = distance_squared(x, y, p);
            if d2 > near {
                continue;
            }
            let d = d2.sqrt();
            if best.is_none_or(|(bk, bd, _)| d < bd || (d == bd && k < bk)) {
                best = Some((k, d, slot));
            }
        }
        best.map(|(k, _, slot)| (k, at(slot)))
    }
}

/// `(q − p).length_squared()` for q = (x, y), as glam computes it.
#[inline]
fn distance_squared(x: f64, y: f64, p: Vec2) -> f64 {
    let (dx, dy) = (x - p.x, y - p.y);
    dx * dx + dy * dy
}

/// The least `|q − p|²` over the points `(xs[k], ys[k])` and a `k` that
/// has it, four lanes at a time (`None` if there are no points).
fn least_distance_squared(xs: &[f64], ys: &[f64], p: Vec2) -> Option<(f64, usize)> {
    let mut lanes = [(f64::INFINITY, 0usize); 4];
    let (cx, cy) = (xs.chunks_exact(4), ys.chunks_exact(4));
    let done = xs.len() - cx.remainder().len();
    let rest = cx.remainder().iter().zip(cy.remainder());
    for (c, (x4, y4)) in cx.zip(cy).enumerate() {
        for (lane, ((l, &x), &y)) in lanes.iter_mut().zip(x4).zip(y4).enumerate() {
            let d = distance_squared(x, y, p);
            *l = if d < l.0 { (d, 4 * c + lane) } else { *l };
        }
    }
    let rest = rest
        .enumerate()
        .map(|(k, (&x, &y))| (distance_squared(x, y, p), done + k));
    let least = lanes
        .into_iter()
        .chain(rest)
        .reduce(|a, b| if b.0 < a.0 { b } else { a });
    least.filter(|_| !xs.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn a_tie_goes_to_the_lower_point() {
        // Points 1 and 3 are both 1 from the origin, 0 and 2 farther; the
        // list's order after removing point 0 is 3, 1, 2.
        let points =
            [(0.0, 2.0), (0.0, -1.0), (5.0, 5.0), (1.0, 0.0)].map(|(x, y)| Vec2::new(x, y));
        let mut lists = AreaPoints::new(&points, &[0; 4], 1);
        assert_eq!(lists.nearest(Vec2::ZERO, 0), Some((1, points[1])));
        lists.remove(0, 0);
        assert_eq!(lists.nearest(Vec2::ZERO, 0), Some((1, points[1])));
        lists.remove(1, 0);
        assert_eq!(lists.nearest(Vec2::ZERO, 0), Some((3, points[3])));
        // A tie in length only: point 0's squared distance is 1 + 2⁻⁵², one
        // ulp above point 1's, but both lengths round to 1: the lower id.
        let close = [Vec2::new(1.5e-8, -1.0), Vec2::new(1.0, 0.0)];
        assert!(close[0].length_squared() > close[1].length_squared());
        assert_eq!(close[0].length(), close[1].length());
        let lists = AreaPoints::new(&close, &[0, 0], 1);
        assert_eq!(lists.nearest(Vec2::ZERO, 0).map(|t| t.0), Some(0));
    }

    proptest! {
        /// After any marks, the lists hold exactly the unsearched points of
        /// each area, and `nearest` is a brute-force scan's answer, whether
        /// it scans (a short list) or searches the tree (a long one).
        #[test]
        fn lists_follow_marks(
            pts in prop::collection::vec((0.0f64..10.0, 0.0f64..10.0, 0u32..4), 1..700),
            marks in prop::collection::vec(0usize..700, 0..500),
            p in (0.0f64..10.0, 0.0f64..10.0),
        ) {
            let points: Vec<Vec2> = pts.iter().map(|&(x, y, _)| Vec2::new(x, y)).collect();
            let area_of: Vec<u32> = pts.iter().map(|t| t.2).collect();
            let mut lists = AreaPoints::new(&points, &area_of, 4);
            let mut searched = vec![false; points.len()];
            for m in marks {
                let k = m % points.len();
                if !searched[k] {
                    searched[k] = true;
                    lists.remove(k as u32, area_of[k] as usize);
                }
            }
            let p = Vec2::new(p.0, p.1);
            for a in 0..4 {
                let open: Vec<usize> = (0..points.len())
                    .filter(|&k| !searched[k] && area_of[k] as usize == a)
                    .collect();
                prop_assert_eq!(lists.left(a), open.len());
                let brute = open.iter().copied().min_by(|&x, &y| {
                    (points[x] - p).length().total_cmp(&(points[y] - p).length()).then(x.cmp(&y))
                });
                prop_assert_eq!(lists.nearest(p, a).map(|(k, _)| k as usize), brute);
            }
        }
    }
}
