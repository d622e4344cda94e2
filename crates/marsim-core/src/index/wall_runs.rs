//! The unsearched search points of each map area as runs along the walls
//! (section 2.2), so that ΔS_sp's "nearest unsearched point of the chosen
//! area" costs a few operations a wall instead of one a point. Not a
//! mechanism of the paper: the answer is [`crate::index::area_points`]'s, to the bit.
//!
//! A run is a stretch of one wall segment's points that lie in one area:
//! point j of the run sits at `a + t_j·(b − a)`, with `t_j` evenly spaced.
//! From `p`, the squared distance to point j is the squared distance to the
//! segment's line plus `h²·(j − u)²`, where h is the spacing and u the
//! foot of `p` on the line, counted in points. So the nearest unsearched
//! point of a run is the nearest unsearched one on either side of u, found
//! in a bit set, and the area's answer is the nearest of those, by the
//! same `(q − p).length()` and lower id as a scan of the whole list.
//!
//! Rounding: any other point of the run lies at least `h²·(1 − 2ε)` farther,
//! in squared distance, than the nearer of the two (ε being u's rounding
//! error, far below 1), while the computed squared distances are within a
//! few ulps of the field's squared size. The runs are used only when h² is
//! above [`SPACING`] times the field's squared size, many orders of
//! magnitude above that error, and for points within that field.

use crate::model::geometry::{Segment, Vec2};

/// Least squared spacing, relative to the squared extent of the points,
/// for which the runs are used.
const SPACING: f64 = 1e-9;

/// One segment's points that lie in one area.
#[derive(Clone, Copy, Debug)]
struct Run {
    /// The segment's start.
    origin: Vec2,
    /// The segment's direction, `b − a`.
    dir: Vec2,
    /// Pieces of the segment per unit of `(p − a)·(b − a)`: `n / |b − a|²`.
    scale: f64,
    /// The run's first point's place on the segment, plus ½ (its piece's
    /// middle), in pieces.
    shift: f64,
    /// The run's first point's id.
    lo: u32,
    /// Points in the run.
    len: u32,
    /// Of those, unsearched.
    left: u32,
}

/// Each area's runs, and which points are unsearched.
#[derive(Clone, Debug)]
pub struct WallRuns {
    /// Area `a`'s runs are `runs[first[a]..first[a + 1]]`.
    first: Vec<u32>,
    runs: Vec<Run>,
    /// Each point's run.
    run_of: Vec<u32>,
    /// Unsearched points, a bit each.
    live: Vec<u64>,
    /// The points' positions.
    pos: Vec<Vec2>,
    /// Every point's coordinates, and every query's, lie within this.
    extent: f64,
}

impl WallRuns {
    /// Runs of `points` (in `areas` areas, `area_of`), all unsearched, where
    /// `segments[s]`'s points are `points[offsets[s]..offsets[s + 1]]`, at
    /// the middles of its equal pieces. `None` if the spacing is too fine
    /// for the runs' exactness (see the module's text).
    pub fn new(
        points: &[Vec2],
        area_of: &[u32],
        areas: usize,
        segments: &[Segment],
        offsets: &[u32],
    ) -> Option<Self> {
        let extent = points
            .iter()
            .map(|q| q.x.abs().max(q.y.abs()))
            .fold(0.0, f64::max);
        let mut by_area: Vec<Vec<Run>> = vec![Vec::new(); areas];
        for (s, seg) in segments.iter().enumerate() {
            let (lo, hi) = (offsets[s], offsets[s + 1]);
            let n = hi - lo;
            let dir = seg.b - seg.a;
            let h2 = dir.length_squared() / f64::from(n).powi(2);
            // (A NaN refuses too.)
            if n > 1
                && h2.partial_cmp(&(SPACING * 8.0 * extent * extent))
                    != Some(std::cmp::Ordering::Greater)
            {
                return None;
            }
            let mut k = lo;
            while k < hi {
                let a = area_of[k as usize];
                let end = (k..hi).find(|&j| area_of[j as usize] != a).unwrap_or(hi);
                by_area[a as usize].push(Run {
                    origin: seg.a,
                    dir,
                    scale: f64::from(n) / dir.length_squared(),
                    shift: f64::from(k - lo) + 0.5,
                    lo: k,
                    len: end - k,
                    left: end - k,
                });
                k = end;
            }
        }
        let mut first = vec![0u32];
        let mut runs = Vec::new();
        let mut run_of = vec![0u32; points.len()];
        for list in by_area {
            for r in list {
                (r.lo..r.lo + r.len).for_each(|k| run_of[k as usize] = runs.len() as u32);
                runs.push(r);
            }
            first.push(runs.len() as u32);
        }
        let mut live = vec![0u64; points.len().div_ceil(64)];
        (0..points.len()).for_each(|k| live[k / 64] |= 1 << (k % 64));
        Some(Self {
            first,
            runs,
            run_of,
            live,
            pos: points.to_vec(),
            extent,
        })
    }

    /// Marks point `k`, unsearched until now, searched.
    pub fn remove(&mut self, k: u32) {
        let k = k as usize;
        self.live[k / 64] &= !(1 << (k % 64));
        self.runs[self.run_of[k] as usize].left -= 1;
    }

    /// The unsearched point of area `a` nearest to `p` by `(q − p).length()`,
    /// the lower id on a tie; `None` when `p` lies beyond the points'
    /// extent (the caller then scans).
    pub fn nearest(&self, p: Vec2, a: usize) -> Option<Option<(u32, Vec2)>> {
        if p.x.abs().max(p.y.abs()).partial_cmp(&self.extent) == Some(std::cmp::Ordering::Greater)
            || p.is_nan()
        {
            return None;
        }
        let mut best: Option<(f64, u32)> = None;
        let runs = &self.runs[self.first[a] as usize..self.first[a + 1] as usize];
        for r in runs.iter().filter(|r| r.left > 0) {
            // u, in points from the run's first; points up to `split` lie
            // on its near side.
            let u = (p - r.origin).dot(r.dir) * r.scale - r.shift;
            // ⌊u⌋ within −1..len: the cast truncates, so u ≥ 0 only (a
            // NaN casts to 0).
            let split = if u < 0.0 {
                -1
            } else {
                (u as i64).min(i64::from(r.len) - 1)
            };
            let below = (split >= 0)
                .then(|| self.live_at_or_below(r.lo + split as u32, r.lo))
                .flatten();
            let above = self.live_at_or_above(r.lo + (split + 1) as u32, r.lo + r.len);
            for k in below.into_iter().chain(above) {
                let d = (self.pos[k as usize] - p).length();
                if best.is_none_or(|(bd, bk)| d < bd || (d == bd && k < bk)) {
                    best = Some((d, k));
                }
            }
        }
        Some(best.map(|(_, k)| (k, self.pos[k as usize])))
    }

    /// The greatest unsearched point in `lo..=from`.
    fn live_at_or_below(&self, from: u32, lo: u32) -> Option<u32> {
        let (mut w, bit) = (from as usize / 64, from % 64);
        let mut word = self.live[w] & (u64::MAX >> (63 - bit));
        loop {
            if word != 0 {
                let k = (w * 64 + 63 - word.leading_zeros() as usize) as u32;
                return (k >= lo).then_some(k);
            }
            if w * 64 <= lo as usize || w == 0 {
                return None;
            }
            w -= 1;
            word = self.live[w];
        }
    }

    /// The least unsearched point in `from..end`.
    fn live_at_or_above(&self, from: u32, end: u32) -> Option<u32> {
        if from >= end {
            return None;
        }
        let (mut w, bit) = (from as usize / 64, from % 64);
        let mut word = self.live[w] & (u64::MAX << bit);
        loop {
            if word != 0 {
                let k = (w * 64 + word.trailing_zeros() as usize) as u32;
                return (k < end).then_some(k);
            }
            w += 1;
            if w * 64 >= end as usize {
                return None;
            }
            word = self.live[w];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Wall ends, `((ax, ay), (bx, by))`.
    type Walls = [((f64, f64), (f64, f64))];

    /// Walls cut as [`crate::model::map::SearchMap`] cuts them: ⌈L / spacing⌉
    /// pieces, a point at each middle; areas a 3 × 3 lattice over 0..30.
    fn cut(walls: &Walls, spacing: f64) -> (Vec<Segment>, Vec<u32>, Vec<Vec2>, Vec<u32>) {
        let segments: Vec<Segment> = walls
            .iter()
            .map(|&((ax, ay), (bx, by))| Segment::new(Vec2::new(ax, ay), Vec2::new(bx, by)))
            .collect();
        let (mut offsets, mut points) = (vec![0u32], Vec::new());
        for s in &segments {
            let n = ((s.length() / spacing).ceil() as usize).max(1);
            points.extend((0..n).map(|k| s.at((k as f64 + 0.5) / n as f64)));
            offsets.push(points.len() as u32);
        }
        let area_of = points
            .iter()
            .map(|q| ((q.y / 10.0).min(2.0) as u32) * 3 + (q.x / 10.0).min(2.0) as u32)
            .collect();
        (segments, offsets, points, area_of)
    }

    proptest! {
        /// After any marks, every area's answer is a brute-force scan's:
        /// the least `(q − p).length()`, then the lower id.
        #[test]
        fn nearest_equals_a_scan(
            walls in prop::collection::vec(((0.0f64..30.0, 0.0f64..30.0), (0.0f64..30.0, 0.0f64..30.0)), 1..40),
            axis in prop::collection::vec(any::<bool>(), 40),
            one_area in any::<bool>(),
            spacing in 0.3f64..4.0,
            marks in prop::collection::vec(0usize..2000, 0..300),
            queries in prop::collection::vec((0.0f64..30.0, 0.0f64..30.0), 1..8),
        ) {
            // Half the walls axis-aligned, as most of a field's are.
            let walls: Vec<_> = walls
                .iter()
                .zip(&axis)
                .map(|(&(a, b), &flat)| if flat { (a, (b.0, a.1)) } else { (a, b) })
                .filter(|(a, b)| a != b)
                .collect();
            prop_assume!(!walls.is_empty());
            let (segments, offsets, points, mut area_of) = cut(&walls, spacing);
            if one_area {
                // Many runs in one area.
                area_of.iter_mut().for_each(|a| *a = 0);
            }
            let mut runs = WallRuns::new(&points, &area_of, 9, &segments, &offsets).unwrap();
            let mut searched = vec![false; points.len()];
            for m in marks {
                let k = m % points.len();
                if !std::mem::replace(&mut searched[k], true) {
                    runs.remove(k as u32);
                }
            }
            for (x, y) in queries {
                let p = Vec2::new(x, y).min(Vec2::splat(runs.extent));
                for a in 0..9 {
                    let brute = (0..points.len())
                        .filter(|&k| !searched[k] && area_of[k] as usize == a)
                        .min_by(|&i, &j| {
                            (points[i] - p).length().total_cmp(&(points[j] - p).length()).then(i.cmp(&j))
                        })
                        .map(|k| (k as u32, points[k]));
                    prop_assert_eq!(runs.nearest(p, a), Some(brute));
                }
            }
        }
    }

    #[test]
    fn a_tie_across_the_foot_goes_to_the_lower_point() {
        // Points at x = 1, 3, 5, 7 on y = 0; from (4, 2), 3 and 5 tie.
        let (segments, offsets, points, _) = cut(&[((0.0, 0.0), (8.0, 0.0))], 2.0);
        let mut runs = WallRuns::new(&points, &[0; 4], 1, &segments, &offsets).unwrap();
        assert_eq!(
            runs.nearest(Vec2::new(4.0, 2.0), 0),
            Some(Some((1, points[1])))
        );
        runs.remove(1);
        assert_eq!(
            runs.nearest(Vec2::new(4.0, 2.0), 0),
            Some(Some((2, points[2])))
        );
        runs.remove(2);
        // Both neighbours of the foot searched: the next on either side.
        assert_eq!(
            runs.nearest(Vec2::new(4.0, 2.0), 0),
            Some(Some((0, points[0])))
        );
        // Beyond the points' extent, the caller scans.
        assert_eq!(runs.nearest(Vec2::new(9.0, 0.0), 0), None);
    }

    #[test]
    fn too_fine_a_spacing_is_refused() {
        let (segments, offsets, points, area_of) = cut(&[((0.0, 0.0), (20.0, 0.0))], 1e-4);
        assert!(WallRuns::new(&points, &area_of, 9, &segments, &offsets).is_none());
    }
}
