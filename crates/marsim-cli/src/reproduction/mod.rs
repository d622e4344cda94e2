//! The paper's experiments (section 4.2, Table 1): the three initial
//! conditions over many seeds, their statistics, the claims of the paper
//! checked against them, and the plots and report that show it.

mod claims;
mod gain_bands;
mod margins;
mod measures;
mod mechanisms;
mod plots;
mod report;
mod stats;
mod style;
mod support;
mod trace;

pub use claims::Claim;
pub use measures::{Measures, measures};
pub use plots::{FieldSnapshot, write_plots};
pub use report::{RunInfo, report};
pub use stats::band;
pub(crate) use style::{FONT, err as plot_error, font};
pub use support::{FIRM, RESAMPLES, support};
pub use trace::Trace;

/// One run of one condition, as the reproduction keeps it.
pub struct RunData {
    pub seed: u64,
    /// Its series and the quantities the claims read.
    pub trace: Trace,
    pub outcome: crate::summary::Outcome,
    pub agents: usize,
    pub digest: String,
    /// What its measures derive from the whole run, once.
    pub derived: std::sync::OnceLock<measures::Derived>,
}

impl RunData {
    /// [`measures::Derived::of`] this run, computed on first use.
    pub fn derived(&self) -> &measures::Derived {
        self.derived.get_or_init(|| measures::Derived::of(self))
    }
}

/// All runs of one initial condition.
pub struct Condition {
    /// The preset's name ("1", "2", "3").
    pub name: String,
    pub runs: Vec<RunData>,
    /// The field after the last step of the first seed.
    pub snapshot: FieldSnapshot,
}

/// Every claim of the report: the outcome claims of section 4.2, then the
/// mechanism claims, tested on the measures of conditions #1–#3.
pub fn claims(m: &[Measures; 3]) -> Vec<Claim> {
    let mut all = claims::outcome_claims(m);
    all.extend(mechanisms::claims(m));
    all
}
