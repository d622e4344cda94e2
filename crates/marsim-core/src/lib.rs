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

pub mod config;
pub mod index;
pub mod model;
pub mod record;
pub mod world;

pub use config::{Config, ConfigError};
pub use record::stats::{STEP_COLUMNS, StepStats};
pub use world::{Control, OBSERVATION, OBSERVATION_NAMES, World};
