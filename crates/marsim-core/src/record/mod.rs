//! What a run records or restores (Figure 4's last box, "record", and
//! beyond it): the step's statistics and the state's digest, a run's
//! outcome, live changes, checkpoints, the timeline, lineages and groups.
//! None of it changes the model's course: a run records the same whatever
//! reads it.
//!
//! | what | file |
//! |---|---|
//! | the step's statistics, the map creation rate, the state's digest (which `World::record` and `World::digest` fill, in `world/report.rs`) | [`stats`] |
//! | a whole run's totals and milestones | [`outcome`] |
//! | parameters changed while a run goes (the paper's sliders) | [`live`] |
//! | a world's whole state, resumed to the bit | [`checkpoint`] |
//! | a recorded run as keyframes, any step reached again | [`timeline`] |
//! | who copied whom in group evolution | [`lineage`] |
//! | how the agents group (section 4.2's "dumpling group") | [`grouping`] |

pub mod checkpoint;
pub mod grouping;
pub mod lineage;
pub mod live;
pub mod outcome;
pub mod stats;
pub mod timeline;
