//! The paper's model: one file per box of Figure 4 and per equation group.
//! What a porter reads; everything here is a rule of the paper (or a
//! reading of it that `MODEL.md` states), never a cache of a rule's answer.
//!
//! | Figure 4's box, or the paper's part | file |
//! |---|---|
//! | plane geometry of the field: angles, rays, segments, polygons | [`geometry`] |
//! | the run's one seeded random stream, and each run's seed | [`rng`] |
//! | the agents' state (section 3.1) | [`agents`] |
//! | the field: outer walls and polygonal obstacles (section 4.1) | [`arena`], [`tiling`] |
//! | sense: the eight front sonars (section 3.2) | [`sonar`] |
//! | sense and decide, per agent (section 3.2) | [`perception`] |
//! | the fuzzy rules of collision avoidance, ΔS_col (Figure 3) | [`collision`] |
//! | decide: the four steering angles and θ, eqs (1)–(2) | [`steering`] |
//! | move (Figure 4's "move") | [`motion`] |
//! | map creation and the non-search rates (section 2.2) | [`map`], [`sighting`] |
//! | self-energy, eqs (3)–(7) | [`energy`] |
//! | food points, eq (4)'s supply (section 3.3) | [`food`] |
//! | learning, eqs (8)–(9) | [`learning`] |
//! | fitness and group evolution, eq (10) (section 3.4) | [`evolution`] |
//!
//! The structures that answer these rules' questions faster live in
//! [`crate::index`]; what a run records, in [`crate::record`].

pub mod agents;
pub mod arena;
pub mod collision;
pub mod energy;
pub mod evolution;
pub mod food;
pub mod geometry;
pub mod learning;
pub mod map;
pub(crate) mod motion;
pub mod perception;
pub mod rng;
pub(crate) mod sighting;
pub mod sonar;
pub mod steering;
pub mod tiling;
