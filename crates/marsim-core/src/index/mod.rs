//! Structures that answer a model question faster: none is a rule of the
//! paper. Each states the plain rule whose answer it gives, and gives that
//! answer to the bit (the golden digests and the tests that compare each
//! with its plain rule pin it), so a port may drop any of them for a scan.
//!
//! | structure | the plain rule it answers |
//! |---|---|
//! | [`spatial`] (its bands, its ring search) | every agent, wall, point or food within a distance, and the nearest (and the next): a scan of all |
//! | [`best_areas`] | the areas with the highest non-search rate, and the nearest of them |
//! | [`area_points`], [`wall_runs`], [`tree`] | the nearest unsearched point of an area |
//! | [`kept`] | the nearest food point or search target, kept while it provably still holds |
//! | [`wall_blocks`] | every wall within a distance of a point: a scan of all |
//! | [`wall_ids`] | which segments a wall list names (never which walls are met, nor in what order) |
//! | [`move_groups`] | the move in index order (Figure 4's "move"), in parallel where moves cannot meet |
//! | [`atan`] | `atan2`, bit for bit libm's, several at once |
//! | [`sincos`] | `sin` and `cos` of a heading, bit for bit libm's, several at once |
//! | [`awake`] | when rayon's workers run (never what they compute) |
//! | [`par_loop`] | whether a parallel loop goes through rayon at all (never what it computes) |
//! | [`wide`] | which vector lanes the hot kernels run in (never what they compute) |

pub(crate) mod area_points;
pub(crate) mod atan;
pub mod awake;
pub(crate) mod best_areas;
pub(crate) mod kept;
pub(crate) mod move_groups;
pub mod par_loop;
pub(crate) mod sincos;
pub(crate) mod spatial;
pub(crate) mod tile_walls;
pub(crate) mod tree;
pub(crate) mod wall_blocks;
pub(crate) mod wall_ids;
pub(crate) mod wall_runs;
pub(crate) mod wide;
