//! The areas with the highest non-search rate (section 2.2: "the center in
//! a area with the highest non-search rate"), and, for an agent, the nearest
//! of them.
//!
//! Several areas can share the highest rate (all of them at the start; a
//! few, scattered over a tiled field, later on). The step lists them once
//! and indexes them for the agents' "nearest best area": a few are scanned;
//! many, filling an eighth of the field or more, are flagged on the area
//! lattice and searched ring by ring from the agent's own area; fewer are
//! filed in a coarse grid of a few centres a cell, so that an agent far
//! from all of them still looks at a few cells. Not a mechanism of the
//! paper: the answer is that of a scan of the whole list, to the bit.

use crate::index::spatial::Grid;
use crate::model::geometry::Vec2;

/// The lattice's mark for an area that is not among the best.
const NOT_BEST: u32 = u32::MAX;

/// Below this many best areas, a query scans the list.
const SCAN: usize = 16;

/// Best-area centres per bucket, on average (3 measured faster than 1 for
/// 100–200 clustered best areas on preset 2 tiled 20 × 20).
const BUCKET_LOAD: f64 = 3.0;

/// How the best areas are searched.
#[derive(Clone, Debug, Default)]
enum Index {
    /// A scan of the list.
    #[default]
    Scan,
    /// Per area of the lattice, its place in the list (`NOT_BEST` if none).
    Lattice(Vec<u32>),
    /// The centres (ids: places in the list) in cells of a few centres.
    Buckets(Grid),
}

/// The areas sharing the highest non-search rate, ascending, with their
/// centres indexed.
#[derive(Clone, Debug, Default)]
pub struct BestAreas {
    list: Vec<usize>,
    centres: Vec<Vec2>,
    level: f64,
    /// Areas across and up.
    lattice: (usize, usize),
    area_size: Vec2,
    index: Index,
}

impl BestAreas {
    /// The areas `list` (ascending) with their `centres` (in the same
    /// order), sharing the non-search rate `level`, on a lattice of
    /// `areas_x × areas_y` areas of `area_size`.
    pub fn new(
        list: Vec<usize>,
        centres: Vec<Vec2>,
        level: f64,
        (areas_x, areas_y): (usize, usize),
        area_size: Vec2,
    ) -> Self {
        let areas = areas_x * areas_y;
        let index = if list.len() <= SCAN {
            Index::Scan
        } else if list.len() * 8 >= areas {
            let mut places = vec![NOT_BEST; areas];
            list.iter()
                .enumerate()
                .for_each(|(k, &a)| places[a] = k as u32);
            Index::Lattice(places)
        } else {
            let size = area_size * Vec2::new(areas_x as f64, areas_y as f64);
            let cell = (BUCKET_LOAD * size.x * size.y / list.len() as f64)
                .sqrt()
                .max(area_size.x.min(area_size.y));
            let mut g = Grid::new(size.x, size.y, cell);
            g.rebuild_points(&centres);
            Index::Buckets(g)
        };
        Self {
            list,
            centres,
            level,
            lattice: (areas_x, areas_y),
            area_size,
            index,
        }
    }

    /// The best areas, ascending.
    pub fn list(&self) -> &[usize] {
        &self.list
    }

    /// The best area whose centre is nearest to `p` (least squared
    /// distance), the lower index on a tie.
    pub fn nearest(&self, p: Vec2) -> Option<usize> {
        self.search(p, Top::new(1)).first.map(|(_, k)| self.list[k])
    }

    /// The nearest best area as [`BestAreas::nearest`] finds it, its
    /// distance, and the distance of the next nearest (infinite if none),
    /// found in one search.
    pub fn nearest_two(&self, p: Vec2) -> Option<(usize, f64, f64)> {
        let top = self.search(p, Top::new(2));
        let (d2, k) = top.first?;
        let next = top.second.map_or(f64::INFINITY, |(d2, _)| d2);
        Some((self.list[k], d2.sqrt(), next.sqrt()))
    }

    /// The highest non-search rate, that the listed areas share.
    pub fn level(&self) -> f64 {
        self.level
    }

    /// `top` offered the best areas near `p`, until no other can enter it.
    fn search(&self, p: Vec2, top: Top) -> Top {
        match &self.index {
            Index::Scan => self.scan(p, top),
            Index::Lattice(places) => self.nearest_on_lattice(p, places, top),
            Index::Buckets(g) => self.nearest_in_buckets(p, g, top),
        }
    }

    /// Every best area in turn.
    fn scan(&self, p: Vec2, mut top: Top) -> Top {
        for (k, &c) in self.centres.iter().enumerate() {
            top.offer(((c - p).length_squared(), k));
        }
        top
    }

    /// Ring by ring over the area lattice from `p`'s area, until the ring's
    /// lower bound passes what `top` holds.
    fn nearest_on_lattice(&self, p: Vec2, places: &[u32], mut top: Top) -> Top {
        let (nx, ny) = (self.lattice.0 as isize, self.lattice.1 as isize);
        let (sx, sy) = (self.area_size.x, self.area_size.y);
        let ax = ((p.x / sx) as isize).clamp(0, nx - 1);
        let ay = ((p.y / sy) as isize).clamp(0, ny - 1);
        let step = sx.min(sy);
        for k in 0..nx.max(ny) {
            // Every centre on ring k lies at least (k − ½)·step from `p`,
            // which is in area (ax, ay) (or within rounding of its edge,
            // the division `p / size` being rounded): a relative hair less
            // leaves slack for that and for the distances' own rounding.
            let bound = (k as f64 - 0.5).max(0.0) * step * (1.0 - 1e-9);
            if top.full_within(bound * bound) {
                break;
            }
            // Rings 0..=k hold (2k + 1)² areas: past the list's length,
            // scanning the list is cheaper.
            if ((2 * k + 1) * (2 * k + 1)) as usize > self.list.len() {
                return self.scan(p, Top::new(top.want));
            }
            let mut visit = |x: isize, y: isize| {
                let a = (y * nx + x) as usize;
                if (0..nx).contains(&x) && places[a] != NOT_BEST {
                    let k = places[a] as usize;
                    top.offer(((self.centres[k] - p).length_squared(), k));
                }
            };
            for y in (ay - k).max(0)..=(ay + k).min(ny - 1) {
                if y == ay - k || y == ay + k {
                    ((ax - k).max(0)..=(ax + k).min(nx - 1)).for_each(|x| visit(x, y));
                } else {
                    visit(ax - k, y);
                    visit(ax + k, y);
                }
            }
        }
        top
    }

    /// Ring by ring over the buckets from `p`'s, until the ring's lower
    /// bound passes what `top` holds.
    fn nearest_in_buckets(&self, p: Vec2, g: &Grid, mut top: Top) -> Top {
        let (cx, cy) = g.cell_of(p);
        let all = g.all_cells();
        let (_, _, x1, y1) = all;
        let max_ring = cx.max(x1 - cx).max(cy).max(y1 - cy);
        for ring in 0..=max_ring {
            // `p` lies in cell (cx, cy): every centre filed in ring k is at
            // least (k − 1) cells away, less a hair for rounding.
            let bound = ring.saturating_sub(1) as f64 * g.cell_size() * (1.0 - 1e-9);
            if top.full_within(bound * bound) {
                break;
            }
            g.ring_cells((cx, cy), ring, all, |x, y| {
                // A cell wholly beyond the last one wanted holds none that
                // could enter (this spares most cells of a far ring).
                let near = g.cell_distance(p, x, y).max(0.0);
                if top.full_within(near * near) {
                    return;
                }
                let (ids, pos) = g.cell_points(x, y);
                for (&k, &c) in ids.iter().zip(pos) {
                    top.offer(((c - p).length_squared(), k as usize));
                }
            });
        }
        top
    }
}

/// The nearest one or two candidates offered, by [`closer`].
#[derive(Clone, Copy, Debug)]
struct Top {
    /// How many are wanted: 1 or 2.
    want: usize,
    first: Option<(f64, usize)>,
    second: Option<(f64, usize)>,
}

impl Top {
    fn new(want: usize) -> Self {
        Self {
            want,
            first: None,
            second: None,
        }
    }

    /// Takes candidate `c` (squared distance, place) if it is among the
    /// nearest.
    #[inline]
    fn offer(&mut self, c: (f64, usize)) {
        if self.first.is_none_or(|f| closer(&c, &f).is_lt()) {
            self.second = self.first;
            self.first = Some(c);
        } else if self.second.is_none_or(|s| closer(&c, &s).is_lt()) {
            self.second = Some(c);
        }
    }

    /// Whether all that are wanted are held, nearer than `bound2` (no
    /// candidate from that far can enter).
    fn full_within(&self, bound2: f64) -> bool {
        let last = if self.want == 1 {
            self.first
        } else {
            self.second
        };
        last.is_some_and(|(d2, _)| d2 < bound2)
    }
}

/// The order of candidates: squared distance, then index (an area, or a
/// place in the ascending list, which orders alike).
fn closer(x: &(f64, usize), y: &(f64, usize)) -> std::cmp::Ordering {
    x.0.total_cmp(&y.0).then(x.1.cmp(&y.1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The bucket search finds what a scan of every best area finds,
        /// for any number of best areas on a 30 × 30-area field, and so
        /// does the search for the next nearest.
        #[test]
        fn nearest_equals_a_scan(
            best in proptest::collection::btree_set(0usize..900, 0..300),
            x in 0.0f64..1000.0,
            y in 0.0f64..1000.0,
        ) {
            let side = 1000.0 / 30.0;
            let centre = |a: usize| Vec2::new((a % 30) as f64 + 0.5, (a / 30) as f64 + 0.5) * side;
            let list: Vec<usize> = best.into_iter().collect();
            let centres = list.iter().map(|&a| centre(a)).collect();
            let b = BestAreas::new(list.clone(), centres, 1.0, (30, 30), Vec2::splat(side));
            let p = Vec2::new(x, y);
            let scan = list.iter().copied().min_by(|&a, &b| {
                let (da, db) = ((centre(a) - p).length_squared(), (centre(b) - p).length_squared());
                da.total_cmp(&db).then(a.cmp(&b))
            });
            prop_assert_eq!(b.nearest(p), scan);
            // The next nearest: the least distance over the others.
            let next = list
                .iter()
                .filter(|&&a| Some(a) != scan)
                .map(|&a| (centre(a) - p).length_squared())
                .fold(f64::INFINITY, f64::min)
                .sqrt();
            let two = b.nearest_two(p);
            prop_assert_eq!(two.map(|t| t.0), scan);
            prop_assert_eq!(two.map(|t| t.2), scan.map(|_| next));
            prop_assert_eq!(two.map(|t| t.1), scan.map(|a| (centre(a) - p).length()));
        }
    }

    #[test]
    fn a_tie_goes_to_the_lower_area() {
        // Areas 0 and 2 of a 3 × 1 field, both 1 area away from (1.5, 0.5).
        let centres = vec![Vec2::new(0.5, 0.5), Vec2::new(2.5, 0.5)];
        let b = BestAreas::new(vec![0, 2], centres, 1.0, (3, 1), Vec2::ONE);
        assert_eq!(b.nearest(Vec2::new(1.5, 0.5)), Some(0));
        assert_eq!(b.nearest(Vec2::new(1.6, 0.5)), Some(2));
        assert_eq!(BestAreas::default().nearest(Vec2::ZERO), None);
        // All 900 areas of a 30 × 30 field (buckets): (1, 1) is the corner
        // of areas 0, 1, 30 and 31, all √0.5 away.
        let all: Vec<usize> = (0..900).collect();
        let centres = all
            .iter()
            .map(|&a| Vec2::new((a % 30) as f64 + 0.5, (a / 30) as f64 + 0.5))
            .collect();
        let b = BestAreas::new(all, centres, 1.0, (30, 30), Vec2::ONE);
        assert_eq!(b.nearest(Vec2::new(1.0, 1.0)), Some(0));
        assert_eq!(b.nearest(Vec2::new(1.0, 1.01)), Some(30));
    }
}
