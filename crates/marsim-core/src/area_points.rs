//! The unsearched search points of each map area (section 2.2), kept as one
//! contiguous list per area and in a 2-d tree per area ([`PointTree`]), so
//! that ΔS_sp's "nearest unsearched point of the chosen area" looks at that
//! area's points alone: a short list is scanned (branch-free, the faster on
//! this machine), a long one searched in the tree, in O(log n).
//!
//! Area `a`'s unsearched points are `ids[start[a] .. start[a] + left[a]]`,
//! with their positions beside them in `pos`; marking a point swaps it past
//! the end of its area's list. The order inside a list is therefore not the
//! points' order, and [`AreaPoints::nearest`] breaks ties by point id, so
//! its answer depends on the set alone.

use crate::geometry::Vec2;
use crate::tree::PointTree;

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
    pos: Vec<Vec2>,
    /// Where each point sits in `ids`.
    slot: Vec<u32>,
    /// Each area's points, unsearched ones live; tree ids are places in
    /// the area's first `ids` order, `tree_ids[start[a]..]`.
    trees: Vec<PointTree>,
    tree_ids: Vec<u32>,
    /// Each point's id in its area's tree.
    local: Vec<u32>,
}

impl AreaPoints {
    /// Every point (positions `points`, areas `area_of`) unsearched, in
    /// `areas` areas.
    pub fn new(points: &[Vec2], area_of: &[u32], areas: usize) -> Self {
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
            pos,
            slot,
            trees,
            tree_ids,
            local,
        }
    }

    /// Unsearched points left in area `a`.
    pub fn left(&self, a: usize) -> usize {
        self.left[a] as usize
    }

    /// Takes point `k` of area `a`, unsearched until now, off its list.
    pub fn remove(&mut self, k: u32, a: usize) {
        let s = self.slot[k as usize] as usize;
        let last = (self.start[a] + self.left[a] - 1) as usize;
        self.ids.swap(s, last);
        self.pos.swap(s, last);
        self.slot[self.ids[s] as usize] = s as u32;
        self.slot[k as usize] = last as u32;
        self.left[a] -= 1;
        self.trees[a].kill(self.local[k as usize]);
    }

    /// The unsearched point of area `a` nearest to `p` (by the same
    /// `(q − p).length()` as the grid search), the lower id on a tie.
    ///
    /// Squared distances are compared first, without a square root: only
    /// the points whose squared distance is within rounding of the least can
    /// tie with it in `length()`, and those are compared as the grid search
    /// compares them.
    pub fn nearest(&self, p: Vec2, a: usize) -> Option<(u32, Vec2)> {
        let s = self.start[a] as usize;
        if self.left[a] as usize > SCAN {
            let (l, _) = self.trees[a].nearest(p, |_| true)?;
            let k = self.tree_ids[s + l as usize];
            return Some((k, self.pos[self.slot[k as usize] as usize]));
        }
        let range = s..s + self.left[a] as usize;
        let (ids, pos) = (&self.ids[range.clone()], &self.pos[range]);
        let least = min_distance_squared(pos, p)?;
        // sqrt is monotonic: a point whose length() equals the least one's
        // has a squared distance within a few ulps of `least`.
        let near = least * (1.0 + 1e-12);
        let mut best: Option<(u32, f64, Vec2)> = None;
        for (&k, &q) in ids.iter().zip(pos) {
            if (q - p).length_squared() > near {
                continue;
            }
            let d = (q - p).length();
            if best.is_none_or(|(bk, bd, _)| d < bd || (d == bd && k < bk)) {
                best = Some((k, d, q));
            }
        }
        best.map(|(k, _, q)| (k, q))
    }
}

/// The least `|q − p|²` over `pos`, four lanes at a time (`None` if empty).
fn min_distance_squared(pos: &[Vec2], p: Vec2) -> Option<f64> {
    let d2 = |q: &Vec2| (*q - p).length_squared();
    let mut lanes = [f64::INFINITY; 4];
    let mut chunks = pos.chunks_exact(4);
    for c in &mut chunks {
        for (l, q) in lanes.iter_mut().zip(c) {
            let d = d2(q);
            *l = if d < *l { d } else { *l };
        }
    }
    let rest = chunks.remainder().iter().map(d2);
    let least = lanes.into_iter().chain(rest).fold(f64::INFINITY, f64::min);
    (!pos.is_empty()).then_some(least)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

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
