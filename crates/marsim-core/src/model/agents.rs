//! The agents' state (section 3.1), one contiguous array per quantity, and
//! their placement at the start.
//!
//! "Each agent has several parameters, for example, self-energy E_all, food
//! point gain G_fp, collision avoidance gain G_col, fitness value F_fit and
//! so on." All agents start with the same parameters (section 4.2).

use rand::Rng;
use serde::{Deserialize, Serialize};

use crate::config::{Config, ConfigError};
use crate::index::spatial::Grid;
use crate::model::arena::Arena;
use crate::model::evolution::History;
use crate::model::food::{FoodId, random_free_place};
use crate::model::geometry::{Vec2, unit, wrap_angle};
use crate::model::tiling::Tiling;

/// The state of every agent, structure-of-arrays.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Agents {
    /// Centre positions.
    pub pos: Vec<Vec2>,
    /// Headings θ, radians in (−π, π].
    pub heading: Vec<f64>,
    /// `(cos θ, sin θ)` of each heading, kept with it so that it is computed
    /// once per turn rather than in every phase that needs it.
    pub facing: Vec<Vec2>,
    /// Self-energy E_all.
    pub energy: Vec<f64>,
    /// Food point gain G_fp.
    pub g_fp: Vec<f64>,
    /// Collision avoidance gain G_col.
    pub g_col: Vec<f64>,
    /// Fitness F_fit, eq (10).
    pub fitness: Vec<f64>,
    /// The food point visited last, never headed for.
    pub last_food: Vec<Option<FoodId>>,
    /// Whether the nearest agent was inside D_c last step.
    pub in_danger: Vec<bool>,
    /// The agent whose gains were copied at the last death, if any.
    pub parent: Vec<Option<u32>>,
    /// Deaths so far, per agent.
    pub deaths: Vec<u32>,
    /// The last 10 energies and payoffs for eq (10).
    pub history: History,
}

impl Agents {
    /// Number of agents.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether there are none (never, for a valid config).
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Agents `keep` only (indices in increasing order), renumbered
    /// `0..keep.len()`; a parent that is not kept becomes `None`.
    pub fn select(&self, keep: &[usize]) -> Self {
        fn pick<T: Clone>(v: &[T], keep: &[usize]) -> Vec<T> {
            keep.iter().map(|&i| v[i].clone()).collect()
        }
        let mut renumber = vec![None; self.len()];
        for (j, &i) in keep.iter().enumerate() {
            renumber[i] = Some(j as u32);
        }
        Self {
            pos: pick(&self.pos, keep),
            heading: pick(&self.heading, keep),
            facing: pick(&self.facing, keep),
            energy: pick(&self.energy, keep),
            g_fp: pick(&self.g_fp, keep),
            g_col: pick(&self.g_col, keep),
            fitness: pick(&self.fitness, keep),
            last_food: pick(&self.last_food, keep),
            in_danger: pick(&self.in_danger, keep),
            parent: keep
                .iter()
                .map(|&i| self.parent[i].and_then(|p| renumber[p as usize]))
                .collect(),
            deaths: pick(&self.deaths, keep),
            history: self.history.select(keep),
        }
    }

    /// Places `agents.count` agents at random free places of the start
    /// region, not overlapping, with random headings and Table 1's initial
    /// energy and gains. Agent `i` starts in the start region of tile
    /// [`Tiling::tile_of_agent`]`(i)`.
    pub fn place(
        cfg: &Config,
        arena: &Arena,
        tiling: &Tiling,
        rng: &mut impl Rng,
    ) -> Result<Self, ConfigError> {
        let n = cfg.agents.count;
        let r = cfg.agents.radius;
        let region = |i: usize| arena.clip(&tiling.rect(&cfg.field.start_region, i));
        let (lo, hi) = region(0);
        let area = (hi - lo).x * (hi - lo).y;
        let per_tile = n.div_ceil(tiling.count());
        let crowded = || {
            ConfigError::invalid(
                "agents.count",
                n,
                format!(
                    "few enough agents of radius {r} to fit, apart, in the free part of field.start_region \
                     ({per_tile} a tile; its area {area} holds at most about {} at 50% cover)",
                    (0.5 * area / (std::f64::consts::PI * r * r)).floor()
                ),
            )
        };
        if per_tile as f64 * std::f64::consts::PI * r * r > 0.5 * area {
            return Err(crowded());
        }
        // Cells of at least the spacing, and about one agent each.
        let cell = (2.0 * r).max((arena.width() * arena.height() / n as f64).sqrt());
        let mut placed = PlacementGrid::new(arena.width(), arena.height(), cell);
        let mut pos = Vec::with_capacity(n);
        let mut scratch = Vec::new();
        for i in 0..n {
            let p = random_free_place(
                arena,
                region(tiling.tile_of_agent(i)),
                r,
                rng,
                &mut scratch,
                |p| !placed.overlaps(p, &pos, 2.0 * r),
            )
            .ok_or_else(crowded)?;
            placed.insert(p, pos.len() as u32);
            pos.push(p);
        }
        let heading: Vec<f64> = (0..n)
            .map(|_| wrap_angle(rng.random_range(-std::f64::consts::PI..std::f64::consts::PI)))
            .collect();
        let mut history = History::new(n, cfg.evolution.fitness_window);
        for i in 0..n {
            history.push(i, cfg.agents.initial_energy, 0.0);
        }
        Ok(Self {
            pos,
            facing: heading.iter().map(|&h| unit(h)).collect(),
            heading,
            energy: vec![cfg.agents.initial_energy; n],
            g_fp: vec![cfg.learning.g_fp; n],
            g_col: vec![cfg.learning.g_col; n],
            fitness: vec![cfg.agents.initial_energy; n],
            last_food: vec![None; n],
            in_danger: vec![false; n],
            parent: vec![None; n],
            deaths: vec![0; n],
            history,
        })
    }
}

/// A growable grid of placed agents, for placement only.
struct PlacementGrid {
    cells: Vec<Vec<u32>>,
    grid: Grid,
    nx: usize,
}

impl PlacementGrid {
    fn new(w: f64, h: f64, cell: f64) -> Self {
        let grid = Grid::new(w, h, cell);
        let nx = (w / grid.cell_size()).ceil().max(1.0) as usize;
        let ny = (h / grid.cell_size()).ceil().max(1.0) as usize;
        Self {
            cells: vec![Vec::new(); nx * ny],
            grid,
            nx,
        }
    }

    fn insert(&mut self, p: Vec2, id: u32) {
        let (cx, cy) = self.grid.cell_of(p);
        self.cells[cy * self.nx + cx].push(id);
    }

    /// Whether a disc at `p` comes closer than `min_dist` to a placed one.
    fn overlaps(&self, p: Vec2, pos: &[Vec2], min_dist: f64) -> bool {
        let (x0, y0) = self.grid.cell_of(p - Vec2::splat(min_dist));
        let (x1, y1) = self.grid.cell_of(p + Vec2::splat(min_dist));
        (y0..=y1).any(|cy| {
            (x0..=x1).any(|cx| {
                self.cells[cy * self.nx + cx]
                    .iter()
                    .any(|&j| (pos[j as usize] - p).length() < min_dist)
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn placement_is_free_apart_and_in_the_start_region() {
        let cfg = crate::config::pre_calibration();
        let arena = Arena::new(&cfg.field, 10.0);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let a = Agents::place(&cfg, &arena, &Tiling::new(&cfg), &mut rng).unwrap();
        assert_eq!(a.len(), 20);
        let mut s = Vec::new();
        for (i, p) in a.pos.iter().enumerate() {
            assert!(arena.is_free(*p, 1.0, &mut s));
            let r = cfg.field.start_region;
            assert!(p.x >= r.min[0] && p.x <= r.max[0] && p.y >= r.min[1] && p.y <= r.max[1]);
            for q in &a.pos[i + 1..] {
                assert!((*p - *q).length() >= 2.0);
            }
        }
    }

    #[test]
    fn crowded_start_is_an_error_naming_agents_count() {
        let mut cfg = crate::config::pre_calibration();
        cfg.agents.count = 500;
        let arena = Arena::new(&cfg.field, 10.0);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let e = Agents::place(&cfg, &arena, &Tiling::new(&cfg), &mut rng).unwrap_err();
        assert_eq!(e.key(), "agents.count");
    }
}
