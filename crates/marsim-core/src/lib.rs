//! # marsim-core
//!
//! The model of Y. Maeda, "Multi-Agent Robot Simulation for Evolutionary
//! Learning of Cooperative Behavior" (FLAIRS 1999), as a deterministic
//! library: robots with eight front sonars steer by a gain-weighted mix of
//! four angles, earn and lose self-energy, learn their gains from it, copy
//! the fittest when they die, and together map the obstacles' walls.
//!
//! One module per mechanism of the paper; `MODEL.md` maps each equation to
//! its function. The model does no I/O and uses only the seeded RNG it is
//! given, so a configuration and a seed fix a run to the bit.
//!
//! ```
//! use marsim_core::{World, config::preset};
//!
//! let mut cfg = preset("2").unwrap();
//! cfg.run.steps = 50;
//! let mut world = World::new(cfg).unwrap();
//! let stats = (0..50).map(|_| world.step()).last().unwrap();
//! assert!(stats.map_rate > 0.0 && stats.map_rate <= 1.0);
//! ```
#![warn(missing_docs)]

#[path = "model/agents.rs"]
pub mod agents;
#[path = "index/area_points.rs"]
pub mod area_points;
#[path = "model/arena.rs"]
pub mod arena;
#[path = "index/atan.rs"]
pub mod atan;
#[path = "index/awake.rs"]
pub mod awake;
#[path = "index/best_areas.rs"]
pub mod best_areas;
#[path = "record/checkpoint.rs"]
pub mod checkpoint;
#[path = "model/collision.rs"]
pub mod collision;
pub mod config;
#[path = "model/energy.rs"]
pub mod energy;
#[path = "model/evolution.rs"]
pub mod evolution;
#[path = "model/food.rs"]
pub mod food;
pub mod geometry;
#[path = "record/grouping.rs"]
pub mod grouping;
#[path = "index/kept.rs"]
pub mod kept;
#[path = "model/learning.rs"]
pub mod learning;
#[path = "record/lineage.rs"]
pub mod lineage;
#[path = "record/live.rs"]
pub mod live;
#[path = "model/map.rs"]
pub mod map;
#[path = "model/motion.rs"]
pub mod motion;
#[path = "index/move_groups.rs"]
pub mod move_groups;
#[path = "record/outcome.rs"]
pub mod outcome;
#[path = "model/perception.rs"]
pub mod perception;
#[path = "record/stats.rs"]
pub mod record;
pub mod rng;
#[path = "model/sighting.rs"]
pub mod sighting;
#[path = "model/sonar.rs"]
pub mod sonar;
#[path = "index/spatial.rs"]
pub mod spatial;
#[path = "model/steering.rs"]
pub mod steering;
#[path = "model/tiling.rs"]
pub mod tiling;
#[path = "record/timeline.rs"]
pub mod timeline;
#[path = "index/tree.rs"]
pub mod tree;
#[path = "index/wall_runs.rs"]
pub mod wall_runs;
pub mod world;

pub use config::{Config, ConfigError};
pub use record::{STEP_COLUMNS, StepStats};
pub use world::{Control, OBSERVATION, OBSERVATION_NAMES, World};
