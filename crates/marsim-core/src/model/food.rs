//! Food points (section 3.3): energy supplies whose absolute positions every
//! agent knows. Reaching one pays eq (4) and drains the point by as much; an
//! emptied point vanishes and a new one appears at a random free place.

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::config::FoodConfig;
use crate::index::spatial::{Grid, scan_nearest, scan_nearest_two};
use crate::model::arena::Arena;
use crate::model::geometry::Vec2;

/// Identity of a food point; a respawned point gets a new one.
pub type FoodId = u64;

/// One food point.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FoodPoint {
    /// Its identity.
    pub id: FoodId,
    /// Its position.
    pub pos: Vec2,
    /// Energy left in it.
    pub energy: f64,
}

/// All food points, indexed for nearest queries.
#[derive(Clone, Debug)]
pub struct Food {
    points: Vec<FoodPoint>,
    next_id: FoodId,
    grid: Grid,
    /// Calls of [`Food::respawn`] so far (two more for a restore).
    generation: u64,
    /// Where the latest respawn placed new points.
    appeared: Vec<Vec2>,
}

/// Up to this many food points, the nearest is found by a scan of all of
/// them: the grid's ring search would visit more empty cells than points.
/// Both give the same answer ([`scan_nearest`]).
const SCAN_UP_TO: usize = 32;

/// Attempts at finding a free place before giving up.
const PLACE_ATTEMPTS: usize = 10_000;

impl Food {
    /// The initial food points of `cfg` on a field of the given size.
    pub fn new(cfg: &FoodConfig, width: f64, height: f64) -> Self {
        let points: Vec<FoodPoint> = cfg
            .positions
            .iter()
            .enumerate()
            .map(|(i, p)| FoodPoint {
                id: i as FoodId,
                pos: Vec2::new(p[0], p[1]),
                energy: cfg.energy,
            })
            .collect();
        let cell = (width * height / points.len().max(1) as f64).sqrt();
        let mut food = Self {
            next_id: points.len() as FoodId,
            points,
            grid: Grid::new(width, height, cell),
            generation: 0,
            appeared: Vec::new(),
        };
        food.reindex();
        food
    }

    /// Food points as a checkpoint held them: `points` in their order, and
    /// the id the next respawned point gets.
    pub fn restore(&mut self, points: Vec<FoodPoint>, next_id: FoodId) {
        self.points = points;
        self.next_id = next_id;
        // No kept answer survives a restore.
        self.generation += 2;
        self.appeared.clear();
        self.reindex();
    }

    fn reindex(&mut self) {
        let pos: Vec<Vec2> = self.points.iter().map(|f| f.pos).collect();
        self.grid.rebuild_points(&pos);
    }

    /// The identity the next respawned point will get.
    pub fn next_id(&self) -> FoodId {
        self.next_id
    }

    /// The food points, in a stable order.
    pub fn points(&self) -> &[FoodPoint] {
        &self.points
    }

    /// The nearest food point to `p` other than the one with id `except`
    /// ("Agent robot never go toward the previous food point"), as an index.
    pub(crate) fn nearest_except(&self, p: Vec2, except: Option<FoodId>) -> Option<usize> {
        self.nearest_other(p, except, u32::MAX)
            .map(|(i, _)| i as usize)
    }

    /// How many respawns so far, and where the latest placed new points:
    /// what a kept answer ([`crate::index::kept`]) checks it against.
    #[inline(always)]
    pub(crate) fn placements(&self) -> (u64, &[Vec2]) {
        (self.generation, &self.appeared)
    }

    /// The point at index `i`.
    #[inline(always)]
    pub(crate) fn point(&self, i: usize) -> Option<&FoodPoint> {
        self.points.get(i)
    }

    /// The nearest food point to `p` other than the one with id `except` and
    /// index `skip`, holding energy: its index and distance.
    pub(crate) fn nearest_other(
        &self,
        p: Vec2,
        except: Option<FoodId>,
        skip: u32,
    ) -> Option<(u32, f64)> {
        let candidate = |i: u32| {
            let f = &self.points[i as usize];
            (i != skip && Some(f.id) != except && f.energy > 0.0)
                .then(|| (f.pos - p).length_squared())
        };
        if self.points.len() <= SCAN_UP_TO {
            scan_nearest(self.points.len(), candidate)
        } else {
            self.grid.nearest(p, None, |_| true, candidate)
        }
    }

    /// [`Food::nearest_other`] with no point skipped, and the distance of
    /// the nearest of the others (infinite if there is none): what
    /// `nearest_other` skipping the nearest finds, in one search.
    pub(crate) fn nearest_two(&self, p: Vec2, except: Option<FoodId>) -> Option<(u32, f64, f64)> {
        let candidate = |i: u32| {
            let f = &self.points[i as usize];
            (Some(f.id) != except && f.energy > 0.0).then(|| (f.pos - p).length_squared())
        };
        if self.points.len() <= SCAN_UP_TO {
            scan_nearest_two(self.points.len(), candidate)
        } else {
            self.grid.nearest_two(p, candidate)
        }
    }

    /// The nearest food point within `reach` of `p` that still holds energy
    /// and is not `except`.
    pub fn reached(&self, p: Vec2, reach: f64, except: Option<FoodId>) -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        self.grid.for_each_near(p, reach, |i| {
            let f = &self.points[i as usize];
            let d = (f.pos - p).length();
            if d <= reach
                && f.energy > 0.0
                && Some(f.id) != except
                && best.is_none_or(|(b, bd)| d < bd || (d == bd && (i as usize) < b))
            {
                best = Some((i as usize, d));
            }
        });
        best.map(|(i, _)| i)
    }

    /// Takes up to `amount` of energy from point `i`; returns what it gave.
    pub fn take(&mut self, i: usize, amount: f64) -> f64 {
        let f = &mut self.points[i];
        let given = amount.min(f.energy).max(0.0);
        f.energy -= given;
        given
    }

    /// Replaces every emptied point `k` by a new one (new id, full energy)
    /// at a random place in `region(k)` where a disc of `clearance` is free.
    /// If no such place is found, the new point appears where the old one was.
    pub fn respawn(
        &mut self,
        arena: &Arena,
        region: impl Fn(usize) -> (Vec2, Vec2),
        clearance: f64,
        energy: f64,
        rng: &mut impl Rng,
    ) {
        let mut changed = false;
        let mut scratch = Vec::new();
        self.generation += 1;
        self.appeared.clear();
        for k in 0..self.points.len() {
            if self.points[k].energy > 0.0 {
                continue;
            }
            let pos = random_free_place(arena, region(k), clearance, rng, &mut scratch, |_| true)
                .unwrap_or(self.points[k].pos);
            self.points[k] = FoodPoint {
                id: self.next_id,
                pos,
                energy,
            };
            self.next_id += 1;
            self.appeared.push(pos);
            changed = true;
        }
        if changed {
            self.reindex();
        }
    }
}

/// A uniformly random point of `region` where a disc of `clearance` is free
/// of walls and satisfies `accept`, or `None` after many attempts.
pub(crate) fn random_free_place(
    arena: &Arena,
    (lo, hi): (Vec2, Vec2),
    clearance: f64,
    rng: &mut impl Rng,
    scratch: &mut Vec<u32>,
    mut accept: impl FnMut(Vec2) -> bool,
) -> Option<Vec2> {
    for _ in 0..PLACE_ATTEMPTS {
        let p = Vec2::new(rng.random_range(lo.x..=hi.x), rng.random_range(lo.y..=hi.y));
        if arena.is_free(p, clearance, scratch) && accept(p) {
            return Some(p);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand::SeedableRng;

    proptest! {
        /// The scan finds what the grid finds, ties and exclusions alike.
        #[test]
        fn a_scan_is_the_grids_nearest(
            pts in prop::collection::vec((0u8..40, 0u8..40, any::<bool>()), 1..60),
            at in (0.0f64..40.0, 0.0f64..40.0),
            skip in 0u32..60,
        ) {
            // Whole coordinates, so that ties are common.
            let pos: Vec<Vec2> = pts.iter().map(|&(x, y, _)| Vec2::new(x as f64, y as f64)).collect();
            let mut grid = Grid::new(40.0, 40.0, 5.0);
            grid.rebuild_points(&pos);
            let p = Vec2::new(at.0, at.1);
            let d2 = |i: u32| {
                (i != skip && pts[i as usize].2).then(|| (pos[i as usize] - p).length_squared())
            };
            prop_assert_eq!(scan_nearest(pos.len(), d2), grid.nearest(p, None, |_| true, d2));
        }

        /// The nearest and the next in one search, by the scan and by the
        /// grid, are what two searches find: the nearest, then the nearest
        /// with it skipped (ties and exclusions alike).
        #[test]
        fn one_search_finds_the_nearest_and_the_next(
            pts in prop::collection::vec((0u8..40, 0u8..40, any::<bool>()), 1..60),
            at in (0.0f64..40.0, 0.0f64..40.0),
            cell in 1.0f64..30.0,
        ) {
            let pos: Vec<Vec2> = pts.iter().map(|&(x, y, _)| Vec2::new(x as f64, y as f64)).collect();
            let mut grid = Grid::new(40.0, 40.0, cell);
            grid.rebuild_points(&pos);
            let p = Vec2::new(at.0, at.1);
            let d2 = |skip: u32| {
                let (pts, pos) = (&pts, &pos);
                move |i: u32| (i != skip && pts[i as usize].2).then(|| (pos[i as usize] - p).length_squared())
            };
            let two = scan_nearest(pos.len(), d2(u32::MAX)).map(|(i, d)| {
                let next = scan_nearest(pos.len(), d2(i)).map_or(f64::INFINITY, |(_, d)| d);
                (i, d, next)
            });
            prop_assert_eq!(scan_nearest_two(pos.len(), d2(u32::MAX)), two);
            prop_assert_eq!(grid.nearest_two(p, d2(u32::MAX)), two);
        }
    }

    #[test]
    fn nearest_skips_the_last_visited_and_respawn_gives_new_ids() {
        let cfg = crate::config::pre_calibration();
        let arena = Arena::new(&cfg.field, 10.0);
        let mut food = Food::new(&cfg.food, 100.0, 100.0);
        let p = Vec2::new(80.0, 80.0);
        let first = food.nearest_except(p, None).unwrap();
        assert_eq!(food.points()[first].pos, Vec2::new(82.0, 86.0));
        let second = food
            .nearest_except(p, Some(food.points()[first].id))
            .unwrap();
        assert_ne!(first, second);
        // Drain it: it gives at most what it holds, then respawns with a new id.
        assert_eq!(food.take(first, 1000.0), cfg.food.energy);
        assert_eq!(food.take(first, 1.0), 0.0);
        assert_eq!(food.reached(Vec2::new(82.0, 85.0), 2.0, None), None);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        food.respawn(
            &arena,
            |_| (Vec2::ZERO, Vec2::splat(100.0)),
            1.0,
            400.0,
            &mut rng,
        );
        let new = food.points()[first];
        assert_eq!(new.id, cfg.food.positions.len() as u64);
        assert_eq!(new.energy, 400.0);
        let mut s = Vec::new();
        assert!(arena.is_free(new.pos, 1.0, &mut s));
    }
}
