//! Map creation, the agents' cooperative task (section 2.2, Figure 2).
//!
//! The environmental map is the boundary of the obstacles and of the outer
//! walls, cut into search points: each wall segment of length L holds
//! ⌈L / spacing⌉ equal pieces, each piece one point at its middle. A point
//! becomes searched when a sonar echo lands on its piece. The field is cut
//! into `areas_x × areas_y` equal areas (3 × 3 in the paper); an area's
//! non-search rate is the fraction of its points not yet searched, and the
//! map creation rate is searched / total over the whole map.

use crate::config::MapConfig;
use crate::index::area_points::AreaPoints;
use crate::index::best_areas::BestAreas;
use crate::index::spatial::Grid;
use crate::index::wide::trunc_index;
use crate::model::arena::Arena;
use crate::model::geometry::Vec2;

mod target;

/// An area's search points, all and unsearched, and its centre.
#[derive(Clone, Copy, Debug, Default)]
struct Area {
    total: u32,
    unsearched: u32,
    centre: Vec2,
}

/// The shared map of searched wall points.
#[derive(Clone, Debug)]
pub struct SearchMap {
    points: Vec<Vec2>,
    /// First point of each segment, plus one past the end.
    offsets: Vec<u32>,
    searched: Vec<bool>,
    area_of: Vec<u32>,
    /// Each area's counts and centre, side by side: what a kept target
    /// reads of an area is one record, with one bound checked.
    areas: Vec<Area>,
    area_size: Vec2,
    areas_x: usize,
    areas_y: usize,
    searched_count: usize,
    grid: Grid,
    /// Unsearched points per grid cell, so that searches skip finished cells.
    cell_unsearched: Vec<u32>,
    /// Unsearched points per wall segment, so that an echo on a wall
    /// mapped end to end (most echoes, once the walls near the agents are
    /// mapped) finds nothing to mark without looking up its point.
    segment_unsearched: Vec<u32>,
    /// Each area's unsearched points.
    area_points: AreaPoints,
    /// [`SearchMap::best_areas`] as last worked out, and whether a mark
    /// has made it stale since: a step without a new searched point (most,
    /// once the walls near the agents are mapped) keeps it.
    best: BestAreas,
    best_stale: bool,
}

impl SearchMap {
    /// Cuts the walls of `arena` into search points.
    pub fn new(arena: &Arena, cfg: &MapConfig) -> Self {
        let (w, h) = (arena.width(), arena.height());
        let mut points = Vec::new();
        let mut offsets = vec![0u32];
        for s in arena.segments() {
            let n = ((s.length() / cfg.spacing).ceil() as usize).max(1);
            for k in 0..n {
                points.push(s.at((k as f64 + 0.5) / n as f64));
            }
            offsets.push(points.len() as u32);
        }
        let area_size = Vec2::new(w / cfg.areas_x as f64, h / cfg.areas_y as f64);
        let n_areas = cfg.areas_x * cfg.areas_y;
        let area_index = |p: Vec2| {
            let ax = ((p.x / area_size.x) as usize).min(cfg.areas_x - 1);
            let ay = ((p.y / area_size.y) as usize).min(cfg.areas_y - 1);
            (ay * cfg.areas_x + ax) as u32
        };
        let area_of: Vec<u32> = points.iter().map(|p| area_index(*p)).collect();
        let centre = |a: usize| {
            let (ax, ay) = ((a % cfg.areas_x) as f64, (a / cfg.areas_x) as f64);
            Vec2::new((ax + 0.5) * area_size.x, (ay + 0.5) * area_size.y)
        };
        let mut areas = vec![Area::default(); n_areas];
        for (a, area) in areas.iter_mut().enumerate() {
            area.centre = centre(a);
        }
        for &a in &area_of {
            areas[a as usize].total += 1;
            areas[a as usize].unsearched += 1;
        }
        // Cells of eight pieces a side (measured best on the default field:
        // smaller cells leave nearest-point searches walking empty cells,
        // larger ones scanning searched points), but coarser where walls are
        // sparse, so that a search never walks more than a few cells per point.
        let sparse = (w * h * 4.0 / points.len().max(1) as f64).sqrt();
        let mut grid = Grid::new(w, h, (8.0 * cfg.spacing).max(sparse));
        grid.rebuild_points(&points);
        let segment_unsearched = offsets.windows(2).map(|w| w[1] - w[0]).collect();
        let mut cell_unsearched = vec![0u32; grid.columns() * grid.rows()];
        for p in &points {
            let (cx, cy) = grid.cell_of(*p);
            cell_unsearched[cy * grid.columns() + cx] += 1;
        }
        Self {
            area_points: AreaPoints::on_walls(
                &points,
                &area_of,
                n_areas,
                arena.segments(),
                &offsets,
            ),
            searched: vec![false; points.len()],
            points,
            offsets,
            area_of,
            areas,
            area_size,
            areas_x: cfg.areas_x,
            areas_y: cfg.areas_y,
            searched_count: 0,
            grid,
            cell_unsearched,
            segment_unsearched,
            best: BestAreas::default(),
            best_stale: true,
        }
    }

    /// Number of search points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the map has no points (never, for a valid field).
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Position of every search point.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    /// Whether each point has been searched.
    pub fn searched(&self) -> &[bool] {
        &self.searched
    }

    /// The points of wall segment `segment`.
    pub fn segment_points(&self, segment: u32) -> std::ops::Range<usize> {
        self.offsets[segment as usize] as usize..self.offsets[segment as usize + 1] as usize
    }

    /// The point whose piece holds position `t ∈ [0, 1]` of `segment`.
    pub(crate) fn point_at(&self, segment: u32, t: f64) -> u32 {
        let r = self.segment_points(segment);
        let n = r.len();
        // Clamped to [0, n] (a NaN to 0, as the cast would), then truncated
        // by the bare conversion: a segment has far fewer than 2³¹ points.
        let x = t * f64::from(n as u32);
        let x = if x > 0.0 { x } else { 0.0 };
        let max = f64::from(n as u32);
        let k = trunc_index(if x < max { x } else { max }).min(n - 1);
        (r.start + k) as u32
    }

    /// The wall segment point `k` lies on.
    pub(crate) fn segment_of(&self, k: u32) -> u32 {
        (self.offsets.partition_point(|&o| o <= k) - 1) as u32
    }

    /// Every unsearched point within `r` of `p`, in a fixed order.
    pub(crate) fn for_each_unsearched_near(&self, p: Vec2, r: f64, mut f: impl FnMut(u32, Vec2)) {
        self.grid.for_each_point_near(p, r, |k, q| {
            if !self.searched[k as usize] {
                f(k, q);
            }
        });
    }

    /// Marks point `i` searched; true if it was not yet.
    pub fn mark(&mut self, i: u32) -> bool {
        let i = i as usize;
        if self.searched[i] {
            return false;
        }
        self.searched[i] = true;
        self.searched_count += 1;
        self.best_stale = true;
        let a = self.area_of[i] as usize;
        self.areas[a].unsearched -= 1;
        self.area_points.remove(i as u32, a);
        let (cx, cy) = self.grid.cell_of(self.points[i]);
        self.cell_unsearched[cy * self.grid.columns() + cx] -= 1;
        let s = self.segment_of(i as u32) as usize;
        self.segment_unsearched[s] -= 1;
        true
    }

    /// Whether every point of wall segment `segment` has been searched.
    #[inline]
    pub(crate) fn segment_searched(&self, segment: u32) -> bool {
        self.segment_unsearched[segment as usize] == 0
    }

    /// Map creation rate = searched points / all points, in [0, 1].
    pub fn rate(&self) -> f64 {
        self.searched_count as f64 / self.points.len().max(1) as f64
    }

    /// Number of searched points.
    pub fn searched_count(&self) -> usize {
        self.searched_count
    }

    /// Areas across and up.
    pub fn areas(&self) -> (usize, usize) {
        (self.areas_x, self.areas_y)
    }

    /// Non-search rate of area `a` = unsearched / points in the area (0 for
    /// an area without walls). The paper prints "non-search area / searched
    /// area"; both orders rank areas alike, see `MODEL.md`.
    pub fn area_rate(&self, a: usize) -> f64 {
        let area = &self.areas[a];
        match area.total {
            0 => 0.0,
            t => area.unsearched as f64 / t as f64,
        }
    }

    /// Centre of area `a`.
    pub fn area_centre(&self, a: usize) -> Vec2 {
        self.areas[a].centre
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{SpArea, SpTarget};

    fn map() -> SearchMap {
        let cfg = crate::config::pre_calibration();
        SearchMap::new(&Arena::new(&cfg.field, 10.0), &cfg.map)
    }

    /// The kept best areas are the map's best areas after every mark,
    /// whether it searched a point or found it searched already.
    #[test]
    fn the_kept_best_areas_follow_the_marks() {
        let mut m = map();
        let n = m.len() as u32;
        for k in 0..3 * n {
            // Every point, in a scattered order, some twice.
            m.mark((k * 7919) % n);
            m.refresh_best_areas();
            let (kept, fresh) = (m.kept_best_areas(), m.best_areas());
            assert_eq!(kept.list(), fresh.list(), "after {k} marks");
            assert_eq!(kept.level().to_bits(), fresh.level().to_bits());
        }
        assert!(m.kept_best_areas().list().is_empty());
    }

    /// A segment counts as searched exactly when all its points are, after
    /// every mark, in a scattered order, some twice.
    #[test]
    fn a_segment_is_searched_when_all_its_points_are() {
        let mut m = map();
        let (n, segments) = (m.len() as u32, m.offsets.len() as u32 - 1);
        for k in 0..2 * n {
            m.mark((k * 7919) % n);
            for s in 0..segments {
                let all = m.segment_points(s).all(|q| m.searched()[q]);
                assert_eq!(m.segment_searched(s), all, "segment {s} after {k} marks");
            }
        }
        assert!((0..segments).all(|s| m.segment_searched(s)));
    }

    #[test]
    fn walls_are_cut_into_pieces_of_at_most_spacing() {
        let m = map();
        // The bottom wall (segment 0) is 100 long: 50 pieces of 2.
        assert_eq!(m.segment_points(0).len(), 50);
        assert_eq!(m.points()[0], Vec2::new(1.0, 0.0));
        assert_eq!(m.point_at(0, 0.0), 0);
        assert_eq!(m.point_at(0, 0.999), 49);
        assert_eq!(m.point_at(0, 1.0), 49);
        assert_eq!(m.point_at(1, 0.0), 50);
    }

    #[test]
    fn rates_follow_marks() {
        let mut m = map();
        assert_eq!(m.rate(), 0.0);
        let n = m.len();
        assert!(m.mark(0));
        assert!(!m.mark(0), "marking twice counts once");
        assert_eq!(m.rate(), 1.0 / n as f64);
        // Point 0 at (1, 0) is in area 0 (bottom left).
        assert!(m.area_rate(0) < 1.0);
        assert_eq!(m.area_rate(1), 1.0);
        assert_eq!(
            m.areas.iter().map(|a| a.unsearched).sum::<u32>() as usize,
            n - 1
        );
        assert_eq!(m.cell_unsearched.iter().sum::<u32>() as usize, n - 1);
        let best = m.best_areas();
        assert!(!best.list().contains(&0) && best.list().len() == 8);
        for i in 0..n as u32 {
            m.mark(i);
        }
        assert_eq!(m.rate(), 1.0);
        assert!(m.best_areas().list().is_empty());
        let cfg = MapConfig::default();
        assert_eq!(
            m.search_target(Vec2::new(50.0, 50.0), &BestAreas::default(), &cfg),
            None
        );
    }

    #[test]
    fn target_is_centre_outside_and_nearest_point_inside() {
        let m = map();
        let mut cfg = MapConfig {
            sp_target: SpTarget::CentreThenNearest,
            ..MapConfig::default()
        };
        let from_outside = m
            .search_target(Vec2::new(50.0, 50.0), &m.best_of([0]), &cfg)
            .unwrap();
        assert_eq!(from_outside, m.area_centre(0));
        // Inside area 0 at (5, 3): the nearest point is on the bottom wall at (5, 0).
        let inside = m
            .search_target(Vec2::new(5.0, 3.0), &m.best_of([0]), &cfg)
            .unwrap();
        assert_eq!(inside, Vec2::new(5.0, 0.0));
        // The literal reading keeps the centre inside too.
        cfg.sp_target = SpTarget::Centre;
        let literal = m
            .search_target(Vec2::new(5.0, 3.0), &m.best_of([0]), &cfg)
            .unwrap();
        assert_eq!(literal, m.area_centre(0));
        // `nearest` takes the area's nearest point from outside as well.
        cfg.sp_target = SpTarget::Nearest;
        let far = m
            .search_target(Vec2::new(5.0, 60.0), &m.best_of([0]), &cfg)
            .unwrap();
        assert!(m.in_area(far, 0) && far.y < 34.0, "{far:?}");
    }

    #[test]
    fn per_agent_targets_divide_the_work() {
        let mut m = map();
        // Search everything in the bottom row of areas.
        for k in 0..m.len() {
            if m.points()[k].y < 100.0 / 3.0 {
                m.mark(k as u32);
            }
        }
        let weighted = MapConfig {
            sp_area: SpArea::Weighted,
            ..MapConfig::default()
        };
        let best = m.best_areas();
        let left = m
            .search_target(Vec2::new(5.0, 40.0), &best, &weighted)
            .unwrap();
        let right = m
            .search_target(Vec2::new(95.0, 40.0), &best, &weighted)
            .unwrap();
        assert!(left.x < 50.0 && right.x > 50.0, "{left:?} {right:?}");
        // The nearest unsearched point anywhere, against brute force.
        let p = Vec2::new(37.0, 21.0);
        let brute = (0..m.len())
            .filter(|&k| !m.searched()[k])
            .map(|k| m.points()[k])
            .min_by(|a, b| (*a - p).length().total_cmp(&(*b - p).length()))
            .unwrap();
        assert_eq!(m.nearest_unsearched_anywhere(p), Some(brute));
        assert_eq!(m.segment_of(0), 0);
        assert_eq!(m.segment_of(50), 1);
    }

    /// More areas than a u16 can number (300 × 300 on a tiled field):
    /// each point's own area lists it, and only points of that area.
    #[test]
    fn many_areas_keep_their_own_points() {
        let mut cfg = crate::config::pre_calibration();
        cfg.field.tiles = [100, 100];
        let t = crate::model::tiling::Tiling::new(&cfg);
        let m = SearchMap::new(&Arena::new(&t.field(&cfg.field), 10.0), &t.map(&cfg.map));
        assert_eq!(m.areas(), (300, 300));
        let (w, h) = (t.size().x / 300.0, t.size().y / 300.0);
        for (k, &p) in m.points().iter().enumerate().step_by(7) {
            let a = (p.y / h).min(299.0) as usize * 300 + (p.x / w).min(299.0) as usize;
            let q = m.nearest_unsearched(p, a).expect("its own area lists it");
            assert_eq!(q, p, "point {k}");
        }
    }
}
