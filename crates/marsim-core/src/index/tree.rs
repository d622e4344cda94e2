//! A static 2-d tree over a fixed set of points, some of them live: exact
//! nearest-live-point queries in O(log n), for ΔS_sp's nearest unsearched
//! point of an area with many points left (section 2.2; see
//! [`crate::index::area_points`]). (For the few best areas and food points, a scan
//! or a grid measured faster: a tree's descent mispredicts.)
//!
//! The points are split at the median of their wider side down to leaves of
//! at most `LEAF`; every node keeps its bounding box and how many of its
//! points are live, so a query skips dead and distant subtrees. Killing a
//! point (a search point searched) updates the counts on its path. Not a
//! mechanism of the paper: the answer is that of a scan of the live points
//! by `(q − p).length()`, to the bit, ties (to the lower id) included.

use crate::model::geometry::Vec2;

/// Most points of a leaf.
const LEAF: usize = 8;

/// Slack on a subtree's least distance, so that rounding never prunes a
/// subtree that holds a point as near as the best (or tied with it).
const SLACK: f64 = 1e-12;

#[derive(Clone, Copy, Debug)]
struct Node {
    lo: Vec2,
    hi: Vec2,
    /// Its points: `slots[start..end]`.
    start: u32,
    end: u32,
    /// Its first child (the second is `left + 1`), 0 for a leaf.
    left: u32,
    parent: u32,
    live: u32,
}

/// Points with ids `0..n`, some live.
#[derive(Clone, Debug, Default)]
pub struct PointTree {
    nodes: Vec<Node>,
    /// Positions and ids in tree order.
    pos: Vec<Vec2>,
    ids: Vec<u32>,
    alive: Vec<bool>,
    /// Each id's place in tree order, and the leaf that holds it.
    slot: Vec<u32>,
    leaf: Vec<u32>,
}

impl PointTree {
    /// The tree of `points` (ids: their indices), all live.
    pub fn new(points: &[Vec2]) -> Self {
        let n = points.len();
        let mut pairs: Vec<(Vec2, u32)> = points.iter().copied().zip(0..).collect();
        let mut nodes = Vec::with_capacity(2 * n / LEAF + 1);
        let mut leaf = vec![0; n];
        if n > 0 {
            nodes.push(node(&pairs, 0, n, 0));
            split(&mut pairs, &mut nodes, &mut leaf, 0);
        }
        let mut slot = vec![0; n];
        for (s, &(_, id)) in pairs.iter().enumerate() {
            slot[id as usize] = s as u32;
        }
        Self {
            nodes,
            pos: pairs.iter().map(|p| p.0).collect(),
            ids: pairs.iter().map(|p| p.1).collect(),
            alive: vec![true; n],
            slot,
            leaf,
        }
    }

    /// Number of live points.
    pub fn live(&self) -> usize {
        self.nodes.first().map_or(0, |n| n.live as usize)
    }

    /// Makes point `id` dead (nothing if it is already).
    pub fn kill(&mut self, id: u32) {
        let s = self.slot[id as usize] as usize;
        if !std::mem::replace(&mut self.alive[s], false) {
            return;
        }
        let mut k = self.leaf[id as usize] as usize;
        loop {
            self.nodes[k].live -= 1;
            if k == 0 {
                break;
            }
            k = self.nodes[k].parent as usize;
        }
    }

    /// The live point nearest to `p` (by `(q − p).length()`) among those
    /// `keep` accepts, the lower id on a tie: its id and squared distance.
    pub fn nearest(&self, p: Vec2, keep: impl Fn(u32) -> bool) -> Option<(u32, f64)> {
        if self.live() == 0 {
            return None;
        }
        // Best so far: id, squared distance, distance; nodes and points
        // beyond `limit` can neither beat nor tie it (points whose squared
        // distances differ can tie once rounded to a distance).
        let mut best: Option<(u32, f64, f64)> = None;
        let mut limit = f64::INFINITY;
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let n = &self.nodes[stack[top] as usize];
            // The least squared distance from `p` to the box: no point in
            // it is nearer (subtraction and squares are monotone).
            let bound = (n.lo - p).max(p - n.hi).max(Vec2::ZERO).length_squared();
            if n.live == 0 || bound > limit {
                continue;
            }
            if n.left == 0 {
                let r = n.start as usize..n.end as usize;
                let leaf = self.pos[r.clone()]
                    .iter()
                    .zip(&self.ids[r.clone()])
                    .zip(&self.alive[r]);
                for ((&q, &id), &alive) in leaf {
                    if !alive {
                        continue;
                    }
                    let d2 = (q - p).length_squared();
                    if d2 > limit || !keep(id) {
                        continue;
                    }
                    let v = d2.sqrt();
                    if best.is_none_or(|(bid, _, bv)| v < bv || (v == bv && id < bid)) {
                        best = Some((id, d2, v));
                        limit = d2 * (1.0 + SLACK);
                    }
                }
                continue;
            }
            // The child whose centre is nearer is searched first (pushed last).
            let l = n.left as usize;
            let centre = |k: usize| (self.nodes[k].lo + self.nodes[k].hi) * 0.5;
            let left_first =
                (centre(l) - p).length_squared() <= (centre(l + 1) - p).length_squared();
            let (near, far) = if left_first { (l, l + 1) } else { (l + 1, l) };
            stack[top] = far as u32;
            stack[top + 1] = near as u32;
            top += 2;
        }
        best.map(|(id, d2, _)| (id, d2))
    }
}

/// The node of `pairs[start..end]`, all live.
fn node(pairs: &[(Vec2, u32)], start: usize, end: usize, parent: u32) -> Node {
    let (lo, hi) = pairs[start..end].iter().fold(
        (Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY)),
        |(lo, hi), (p, _)| (lo.min(*p), hi.max(*p)),
    );
    Node {
        lo,
        hi,
        start: start as u32,
        end: end as u32,
        left: 0,
        parent,
        live: (end - start) as u32,
    }
}

/// Splits node `k` at the median of its wider side, and its children in
/// turn, down to leaves; `leaf` learns each id's leaf.
fn split(pairs: &mut [(Vec2, u32)], nodes: &mut Vec<Node>, leaf: &mut [u32], k: usize) {
    let Node {
        lo, hi, start, end, ..
    } = nodes[k];
    let (start, end) = (start as usize, end as usize);
    if end - start <= LEAF {
        for &(_, id) in &pairs[start..end] {
            leaf[id as usize] = k as u32;
        }
        return;
    }
    let mid = start + (end - start) / 2;
    let wide_x = hi.x - lo.x >= hi.y - lo.y;
    let axis = |p: &Vec2| if wide_x { p.x } else { p.y };
    pairs[start..end].select_nth_unstable_by(mid - start, |a, b| {
        axis(&a.0).total_cmp(&axis(&b.0)).then(a.1.cmp(&b.1))
    });
    let left = nodes.len();
    nodes[k].left = left as u32;
    nodes.push(node(pairs, start, mid, k as u32));
    nodes.push(node(pairs, mid, end, k as u32));
    split(pairs, nodes, leaf, left);
    split(pairs, nodes, leaf, left + 1);
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The scan the tree must agree with.
    fn scan(pts: &[Vec2], live: &[bool], p: Vec2) -> Option<u32> {
        (0..pts.len())
            .filter(|&k| live[k])
            .map(|k| ((pts[k] - p).length(), k as u32))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)))
            .map(|(_, k)| k)
    }

    proptest! {
        /// After any kills the tree answers as a scan of the live points;
        /// points on a coarse lattice make ties common.
        #[test]
        fn nearest_equals_a_scan(
            pts in prop::collection::vec((0u8..12, 0u8..12), 0..120),
            kills in prop::collection::vec(0usize..120, 0..100),
            p in (0.0f64..12.0, 0.0f64..12.0),
        ) {
            let pts: Vec<Vec2> = pts.iter().map(|&(x, y)| Vec2::new(x as f64, y as f64) * 0.7).collect();
            let mut t = PointTree::new(&pts);
            let mut live = vec![true; pts.len()];
            for k in kills.into_iter().filter(|&k| k < pts.len()) {
                t.kill(k as u32);
                live[k] = false;
            }
            prop_assert_eq!(t.live(), live.iter().filter(|&&l| l).count());
            let p = Vec2::new(p.0, p.1);
            prop_assert_eq!(t.nearest(p, |_| true).map(|(k, _)| k), scan(&pts, &live, p));
            // `keep` excludes as a dead point would.
            let odd: Vec<bool> = (0..pts.len()).map(|k| live[k] && k % 2 == 1).collect();
            let got = t.nearest(p, |k| k % 2 == 1).map(|(k, _)| k);
            prop_assert_eq!(got, scan(&pts, &odd, p));
        }
    }

    #[test]
    fn a_tie_goes_to_the_lower_id() {
        // Four points at distance 1 from (1, 1).
        let pts = [
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 0.0),
        ];
        let mut t = PointTree::new(&pts);
        assert_eq!(t.nearest(Vec2::ONE, |_| true), Some((0, 1.0)));
        t.kill(0);
        t.kill(0);
        assert_eq!(t.live(), 3);
        assert_eq!(t.nearest(Vec2::ONE, |_| true), Some((1, 1.0)));
        for k in 1..4 {
            t.kill(k);
        }
        assert_eq!(t.nearest(Vec2::ONE, |_| true), None);
        assert_eq!(PointTree::new(&[]).nearest(Vec2::ONE, |_| true), None);
    }
}
