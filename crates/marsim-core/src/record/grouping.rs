//! How the agents group (section 4.2: #1's agents "formed a dumpling group",
//! #3's were "gathering toward the same place"): the largest group of agents
//! linked by short distances, and the mean distance to the nearest agent.
//!
//! Statistics only, computed on demand (not every step): they read the
//! positions and change nothing. O(n) through a uniform grid, no all-pairs
//! loop.

use crate::index::spatial::Grid;
use crate::model::geometry::Vec2;

/// The grouping of a population at one moment.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Grouping {
    /// Agents in the largest group, where two agents are linked when their
    /// centres lie within the link distance and a group is what links join.
    pub largest: usize,
    /// Mean centre distance to the nearest other agent, each capped at the
    /// link distance × 4 (so a lone agent counts as far, not as infinite).
    pub mean_nearest: f64,
}

/// The grouping of agents at `pos` in a `width × height` field, with
/// `link` the distance that joins two agents into one group.
pub fn grouping(pos: &[Vec2], width: f64, height: f64, link: f64) -> Grouping {
    let n = pos.len();
    if n == 0 {
        return Grouping::default();
    }
    let cap = 4.0 * link;
    let mut grid = Grid::new(width, height, cap);
    grid.rebuild_points(pos);
    let mut parent: Vec<u32> = (0..n as u32).collect();
    let mut nearest_sum = 0.0;
    for (i, &p) in pos.iter().enumerate() {
        let mut nearest = cap;
        grid.for_each_point_near(p, cap, |j, q| {
            if j as usize == i {
                return;
            }
            let d = (q - p).length();
            nearest = nearest.min(d);
            if d <= link && (j as usize) > i {
                let (a, b) = (root(&mut parent, i as u32), root(&mut parent, j));
                if a != b {
                    parent[a.max(b) as usize] = a.min(b);
                }
            }
        });
        nearest_sum += nearest;
    }
    let mut size = vec![0usize; n];
    for i in 0..n as u32 {
        size[root(&mut parent, i) as usize] += 1;
    }
    Grouping {
        largest: size.into_iter().max().unwrap_or(0),
        mean_nearest: nearest_sum / n as f64,
    }
}

/// The representative of `x`'s group, halving the path on the way.
fn root(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let up = parent[parent[x as usize] as usize];
        parent[x as usize] = up;
        x = up;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_join_and_gaps_split() {
        // 0–1–2 a chain 2 apart; 3 alone; 4–5 a pair.
        let pos = [
            Vec2::new(10.0, 10.0),
            Vec2::new(12.0, 10.0),
            Vec2::new(14.0, 10.0),
            Vec2::new(40.0, 40.0),
            Vec2::new(70.0, 10.0),
            Vec2::new(70.0, 11.5),
        ];
        let g = grouping(&pos, 100.0, 100.0, 2.0);
        assert_eq!(g.largest, 3);
        // Nearest: 2, 2, 2, capped 8, 1.5, 1.5.
        assert!((g.mean_nearest - 17.0 / 6.0).abs() < 1e-12);
        assert_eq!(grouping(&pos, 100.0, 100.0, 1.5).largest, 2);
        assert_eq!(grouping(&pos, 100.0, 100.0, 1.0).largest, 1);
        assert_eq!(grouping(&[], 1.0, 1.0, 1.0), Grouping::default());
    }
}
