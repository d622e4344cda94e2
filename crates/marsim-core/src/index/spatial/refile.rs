//! Mending a points grid in place when a few points changed cell. Not a
//! mechanism of the paper: the agents' grid is filed again every step, and
//! in a small swarm one agent or two cross into another cell in a step.
//! The counting sort then passes over every cell (the paper's run: 1 300
//! instructions a step for 20 agents); moving those few items costs a
//! fraction of it.
//!
//! A grid's lists are its points sorted by (cell, id), which the cells
//! decide alone. Moving one point's id from its old cell's list to its
//! place by id in the new cell's list keeps that order, with the other
//! moved points still in their old cells. So after the last move the lists
//! are the sort's, to the item.

use super::Grid;

/// Most points moved to other cells that are mended in place; with more,
/// the grid is sorted afresh.
pub(super) const FEW: usize = 4;

impl Grid {
    /// Applies the moves of [`Grid::rebuild_points`] (`self.moves`, each
    /// point's id, old cell and new cell) to the lists in place; false,
    /// leaving them to be sorted afresh, when there were more than
    /// [`FEW`] or the items and cells to shift would cost about what the
    /// sort does. Positions are the caller's to copy.
    pub(super) fn refile_few(&mut self) -> bool {
        if self.moves.len() > FEW {
            return false;
        }
        // The sort passes over the cells twice and the items twice.
        let budget = (self.items.len() + self.nx * self.ny) / 2;
        let mut work = 0;
        for &(i, from, to) in &self.moves {
            let (from, to) = (from as usize, to as usize);
            let start = |c: usize| self.starts[c] as usize;
            // Ids ascend within a cell: where `i` is, and where it goes
            // in the new cell's list as it stands.
            let at =
                start(from) + self.items[start(from)..start(from + 1)].partition_point(|&j| j < i);
            let into = start(to) + self.items[start(to)..start(to + 1)].partition_point(|&j| j < i);
            debug_assert_eq!(self.items[at], i, "point {i} not in its old cell {from}");
            work += at.abs_diff(into) + from.abs_diff(to);
            if work > budget {
                return false;
            }
            if to > from {
                // The items between move back by one; the cells after the
                // old one, up to the new one, start one earlier.
                self.items.copy_within(at + 1..into, at);
                self.items[into - 1] = i;
                self.starts[from + 1..=to].iter_mut().for_each(|s| *s -= 1);
            } else {
                self.items.copy_within(into..at, into + 1);
                self.items[into] = i;
                self.starts[to + 1..=from].iter_mut().for_each(|s| *s += 1);
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use crate::index::spatial::Grid;
    use crate::model::geometry::Vec2;
    use proptest::prelude::*;

    proptest! {
        /// Filing points again after some moved, a few or many, near or
        /// far (mended in place, or sorted afresh when too many or too
        /// far), gives the grid a fresh filing gives.
        #[test]
        fn mending_a_few_is_the_sort(
            pts in prop::collection::vec((0.0f64..50.0, 0.0f64..30.0), 1..80),
            moved in prop::collection::vec((any::<prop::sample::Index>(), -12.0f64..12.0, -12.0f64..12.0), 0..14),
            cell in 0.5f64..20.0,
            again_in_turn in 1usize..4,
        ) {
            let mut pts: Vec<Vec2> = pts.into_iter().map(|(x, y)| Vec2::new(x, y)).collect();
            let mut mended = Grid::new(50.0, 30.0, cell);
            mended.rebuild_points(&pts);
            // A few rounds of moves, each filed on the grid of the last.
            for round in 0..again_in_turn {
                for (k, dx, dy) in &moved {
                    let i = k.index(pts.len());
                    let p = pts[i] + Vec2::new(*dx, *dy) / (round + 1) as f64;
                    pts[i] = p.clamp(Vec2::ZERO, Vec2::new(50.0, 30.0));
                }
                mended.rebuild_points(&pts);
                let mut fresh = Grid::new(50.0, 30.0, cell);
                fresh.rebuild_points(&pts);
                prop_assert_eq!(&mended.starts, &fresh.starts);
                prop_assert_eq!(&mended.items, &fresh.items);
                prop_assert_eq!(&mended.item_pos, &fresh.item_pos);
                prop_assert_eq!(&mended.item_cell, &fresh.item_cell);
            }
        }
    }
}
