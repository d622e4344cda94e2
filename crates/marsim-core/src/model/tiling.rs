//! Big swarms as an input: `field.tiles = [nx, ny]` repeats the layout of
//! section 4.1 (obstacles, food points, start region and the map's areas)
//! nx × ny times over a field that many times larger, so that a swarm of
//! thousands meets the walls, food and crowding of the paper's field.
//!
//! The configuration describes one tile; [`Tiling`] expands it when a world
//! is built. Tile `k` sits at column `k % nx`, row `k / nx`. Only the whole
//! field has outer walls: agents, echoes and the map cross the tiles'
//! borders freely. The agents are dealt to the tiles in runs of consecutive
//! indices, agent `i` of `n` to tile `⌊i·nx·ny / n⌋`, so that agents that
//! start near each other are near in memory too: it starts (and,
//! with `evolution.restart = "start_region"`, restarts) in that tile's start
//! region. Food point `k` belongs to tile `k / (food points per tile)` and
//! respawns in that tile. With `[1, 1]` every function here is the identity,
//! so the paper's field is built exactly as without tiling.

use crate::config::{Config, FieldConfig, FoodConfig, MapConfig, Obstacle, Rect};
use crate::model::geometry::Vec2;

/// How one tile's layout is repeated over the field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tiling {
    /// Tiles across (x).
    pub nx: usize,
    /// Tiles up (y).
    pub ny: usize,
    /// One tile's size, field units.
    pub tile: Vec2,
    /// Food points in one tile.
    food_per_tile: usize,
    /// Agents on the whole field.
    agents: usize,
}

impl Tiling {
    /// The tiling `cfg.field.tiles` of `cfg`'s layout.
    pub fn new(cfg: &Config) -> Self {
        let f = &cfg.field;
        Self {
            nx: f.tiles[0].max(1),
            ny: f.tiles[1].max(1),
            tile: Vec2::new(f.width, f.height),
            food_per_tile: cfg.food.positions.len().max(1),
            agents: cfg.agents.count.max(1),
        }
    }

    /// Number of tiles.
    pub fn count(&self) -> usize {
        self.nx * self.ny
    }

    /// The whole field's size.
    pub fn size(&self) -> Vec2 {
        Vec2::new(self.tile.x * self.nx as f64, self.tile.y * self.ny as f64)
    }

    /// The lower-left corner of tile `k`.
    pub fn origin(&self, k: usize) -> Vec2 {
        let k = k % self.count();
        Vec2::new(
            (k % self.nx) as f64 * self.tile.x,
            (k / self.nx) as f64 * self.tile.y,
        )
    }

    /// The tile agent `i` belongs to: agents `0..n` in `nx·ny` runs of
    /// consecutive indices, whose lengths differ by at most one.
    pub fn tile_of_agent(&self, i: usize) -> usize {
        (i as u128 * self.count() as u128 / self.agents as u128) as usize % self.count()
    }

    /// The tile food point `k` belongs to.
    pub fn tile_of_food(&self, k: usize) -> usize {
        k / self.food_per_tile
    }

    /// `r`, a rectangle of one tile, in tile `k`.
    pub fn rect(&self, r: &Rect, k: usize) -> Rect {
        let o = self.origin(k);
        Rect {
            min: [o.x + r.min[0], o.y + r.min[1]],
            max: [o.x + r.max[0], o.y + r.max[1]],
        }
    }

    /// The whole of tile `k`.
    pub fn tile_rect(&self, k: usize) -> Rect {
        self.rect(
            &Rect {
                min: [0.0, 0.0],
                max: [self.tile.x, self.tile.y],
            },
            k,
        )
    }

    /// `points` of one tile, repeated in every tile, tile by tile.
    fn repeat(&self, points: &[[f64; 2]]) -> Vec<[f64; 2]> {
        (0..self.count())
            .flat_map(|k| self.repeat_in(points, k))
            .collect()
    }

    /// The whole field: its size, and every tile's obstacles (tile 0's
    /// first). Its start region is tile 0's; use [`Tiling::rect`] per agent.
    pub fn field(&self, f: &FieldConfig) -> FieldConfig {
        let size = self.size();
        FieldConfig {
            width: size.x,
            height: size.y,
            obstacles: (0..self.count())
                .flat_map(|k| {
                    f.obstacles.iter().map(move |o| Obstacle {
                        vertices: self.repeat_in(&o.vertices, k),
                    })
                })
                .collect(),
            tiles: [1, 1],
            ..f.clone()
        }
    }

    /// `points` of one tile, in tile `k`.
    fn repeat_in(&self, points: &[[f64; 2]], k: usize) -> Vec<[f64; 2]> {
        let o = self.origin(k);
        points.iter().map(|p| [o.x + p[0], o.y + p[1]]).collect()
    }

    /// The food of the whole field: every tile's food points, tile by tile.
    pub fn food(&self, food: &FoodConfig) -> FoodConfig {
        FoodConfig {
            positions: self.repeat(&food.positions),
            ..food.clone()
        }
    }

    /// The map of the whole field: each tile has the configured areas.
    pub fn map(&self, map: &MapConfig) -> MapConfig {
        MapConfig {
            areas_x: map.areas_x * self.nx,
            areas_y: map.areas_y * self.ny,
            ..map.clone()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tiled(nx: usize, ny: usize) -> Config {
        let mut c = crate::config::pre_calibration();
        c.field.tiles = [nx, ny];
        c
    }

    #[test]
    fn one_tile_is_the_identity() {
        let c = crate::config::pre_calibration();
        let t = Tiling::new(&c);
        let f = t.field(&c.field);
        assert_eq!(f, c.field);
        assert_eq!(t.food(&c.food), c.food);
        assert_eq!(t.map(&c.map), c.map);
        assert_eq!(t.rect(&c.field.start_region, 0), c.field.start_region);
    }

    #[test]
    fn tiles_repeat_the_layout_row_by_row() {
        // Three tiles across, two up, of the 100 × 100 pre-calibration field.
        let c = tiled(3, 2);
        let t = Tiling::new(&c);
        assert_eq!(t.count(), 6);
        assert_eq!(t.size(), Vec2::new(300.0, 200.0));
        // Tile 4 is column 1, row 1.
        assert_eq!(t.origin(4), Vec2::new(100.0, 100.0));
        let f = t.field(&c.field);
        let per = c.field.obstacles.len();
        assert_eq!(f.obstacles.len(), 6 * per);
        let v0 = c.field.obstacles[2].vertices[1];
        assert_eq!(
            f.obstacles[4 * per + 2].vertices[1],
            [v0[0] + 100.0, v0[1] + 100.0]
        );
        let food = t.food(&c.food);
        let fp = c.food.positions.len();
        assert_eq!(food.positions.len(), 6 * fp);
        assert_eq!(t.tile_of_food(5 * fp + fp - 1), 5);
        // The pre-calibration's 20 agents over 6 tiles: runs of 4, 3, 3, 4, 3, 3.
        let tiles: Vec<usize> = (0..20).map(|i| t.tile_of_agent(i)).collect();
        assert_eq!(
            tiles,
            [0, 0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3, 3, 4, 4, 4, 5, 5, 5]
        );
        let m = t.map(&c.map);
        assert_eq!((m.areas_x, m.areas_y), (9, 6));
        let r = t.rect(&c.field.start_region, 5);
        assert_eq!(r.min[0], c.field.start_region.min[0] + 200.0);
        assert_eq!(r.max[1], c.field.start_region.max[1] + 100.0);
        assert_eq!(
            t.tile_rect(5),
            Rect {
                min: [200.0, 100.0],
                max: [300.0, 200.0]
            }
        );
    }
}
