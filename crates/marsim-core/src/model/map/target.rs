//! The Search Point that ΔS_sp steers to (sections 2.2 and 3.2): the areas
//! sharing the highest non-search rate ("the center in a area with the
//! highest non-search rate"), the one an agent takes, and the point in it.

use super::SearchMap;
use crate::config::{MapConfig, SpArea, SpTarget};
use crate::index::best_areas::BestAreas;
use crate::model::geometry::Vec2;

impl SearchMap {
    /// The areas sharing the highest non-search rate, if it is above zero.
    pub fn best_areas(&self) -> BestAreas {
        let n = self.areas.len();
        let best = (0..n).map(|a| self.area_rate(a)).fold(0.0, f64::max);
        self.best_of((0..n).filter(|&a| best > 0.0 && self.area_rate(a) == best))
    }

    /// Works [`SearchMap::best_areas`] out again if a point was marked
    /// since it last was, for [`SearchMap::kept_best_areas`].
    pub(crate) fn refresh_best_areas(&mut self) {
        if self.best_stale {
            self.best = self.best_areas();
            self.best_stale = false;
        }
    }

    /// [`SearchMap::best_areas`] as of the last
    /// [`SearchMap::refresh_best_areas`] (no mark may come between).
    pub(crate) fn kept_best_areas(&self) -> &BestAreas {
        debug_assert!(
            !self.best_stale,
            "a mark since the best areas were refreshed"
        );
        &self.best
    }

    /// The areas `list` as the best, indexed for [`SearchMap::nearest_area`].
    pub(crate) fn best_of(&self, list: impl IntoIterator<Item = usize>) -> BestAreas {
        let list: Vec<usize> = list.into_iter().collect();
        let centres = list.iter().map(|&a| self.areas[a].centre).collect();
        let level = list.first().map_or(0.0, |&a| self.area_rate(a));
        let lattice = (self.areas_x, self.areas_y);
        BestAreas::new(list, centres, level, lattice, self.area_size)
    }

    /// Whether `p` lies in area `a`.
    pub(crate) fn in_area(&self, p: Vec2, a: usize) -> bool {
        self.in_area_at(p, self.area_centre(a))
    }

    /// Whether `p` lies in the area centred on `c`.
    #[inline]
    pub(crate) fn in_area_at(&self, p: Vec2, c: Vec2) -> bool {
        let half = self.area_size * 0.5;
        (p.x - c.x).abs() <= half.x && (p.y - c.y).abs() <= half.y
    }

    /// The nearest unsearched point of area `a` to `p`, the lower point on
    /// a tie.
    pub(crate) fn nearest_unsearched(&self, p: Vec2, a: usize) -> Option<Vec2> {
        self.area_points.nearest(p, a).map(|(_, q)| q)
    }

    /// The unsearched point nearest to `p` on the whole map.
    pub(crate) fn nearest_unsearched_anywhere(&self, p: Vec2) -> Option<Vec2> {
        self.grid
            .nearest(
                p,
                None,
                |c| self.cell_unsearched[c] > 0,
                |i| {
                    (!self.searched[i as usize])
                        .then(|| (self.points[i as usize] - p).length_squared())
                },
            )
            .map(|(i, _)| self.points[i as usize])
    }

    /// The area an agent at `p` takes with `sp_area = "weighted"`: the
    /// highest non-search rate / (1 + d / (scale · side)), d the distance
    /// from `p` to the area (0 inside), side the mean side of an area; the
    /// lower index on a tie. O(areas).
    pub(crate) fn weighted_area(&self, p: Vec2, scale: f64) -> Option<usize> {
        let side = 0.5 * (self.area_size.x + self.area_size.y);
        let half = self.area_size * 0.5;
        let mut best: Option<(usize, f64)> = None;
        for a in 0..self.areas.len() {
            let rate = self.area_rate(a);
            if rate <= 0.0 {
                continue;
            }
            let d = ((p - self.areas[a].centre).abs() - half)
                .max(Vec2::ZERO)
                .length();
            let w = rate / (1.0 + d / (scale * side));
            if best.is_none_or(|(_, bw)| w > bw) {
                best = Some((a, w));
            }
        }
        best.map(|(a, _)| a)
    }

    /// The area of `best` whose centre is nearest to `p`, the lower index
    /// on a tie (see [`BestAreas::nearest`]).
    pub(crate) fn nearest_area(&self, p: Vec2, best: &BestAreas) -> Option<usize> {
        best.nearest(p)
    }

    /// The Search Point that ΔS_sp steers to from `p` (section 2.2 and
    /// 3.2), given the areas sharing the highest non-search rate: first the
    /// area (`m.sp_area`), then the point in it (`m.sp_target`). `None` once
    /// the map is complete.
    pub(crate) fn search_target(&self, p: Vec2, best: &BestAreas, m: &MapConfig) -> Option<Vec2> {
        if m.sp_target == SpTarget::NearestAnywhere {
            return self.nearest_unsearched_anywhere(p);
        }
        let a = match m.sp_area {
            SpArea::Highest => self.nearest_area(p, best)?,
            SpArea::Weighted => self.weighted_area(p, m.sp_distance_scale)?,
        };
        match m.sp_target {
            SpTarget::CentreThenNearest if self.in_area(p, a) => self.nearest_unsearched(p, a),
            SpTarget::Nearest => self.nearest_unsearched(p, a),
            _ => Some(self.area_centre(a)),
        }
    }
}
