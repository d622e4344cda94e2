//! What a whole run comes to: the model's [`marsim_core::record::outcome`], which
//! `run`, `sweep` and `reproduce` share, so they report alike.

pub use marsim_core::record::outcome::{Milestones, Outcome, Totals, outcome_columns};
