//! A recorded run in the window: its course as a [`Timeline`], with the
//! graphs' traces kept at every keyframe, so that a seek to any step shows
//! the field, the bars and the graphs as they were at that step.

use marsim_core::World;
use marsim_core::record::lineage::Lineages;
use marsim_core::record::live::Changes;
use marsim_core::record::outcome::Outcome;
use marsim_core::record::timeline::{KEYFRAME_EVERY, Timeline};

use crate::traces::Traces;

/// A recorded course and the traces at each of its keyframes.
pub struct Replay {
    /// The course.
    pub timeline: Timeline,
    /// The traces as they were at each keyframe.
    pub traces: Vec<Traces>,
    /// The lineages likewise.
    pub lineages: Vec<Lineages>,
    /// Where the run was recorded (shown in the window).
    pub source: String,
    /// The digest of the course's last state.
    final_digest: String,
}

impl Replay {
    /// Records the course of `world` (at its step, with the run's
    /// `outcome` so far) to `run.steps`, replaying `changes`.
    pub fn record(world: World, outcome: Outcome, changes: Changes, source: &str) -> Self {
        let end = world.config().run.steps;
        let mut traces = Traces::new(world.agents().len());
        let mut kept = vec![traces.clone()];
        let mut lineages = Lineages::new(world.agents().len());
        let mut kept_lineages = vec![lineages.clone()];
        let mut final_digest = world.digest();
        let timeline =
            Timeline::record(world, outcome, changes, end, KEYFRAME_EVERY, |w, _, key| {
                if w.step_count() == end {
                    final_digest = w.digest();
                }
                traces.record(w);
                lineages.record(w.deaths());
                if key {
                    kept.push(traces.clone());
                    kept_lineages.push(lineages.clone());
                }
            });
        Self {
            timeline,
            traces: kept,
            lineages: kept_lineages,
            source: source.to_string(),
            final_digest,
        }
    }

    /// The digest of the course's last state, to check a recording by.
    pub fn final_digest(&self) -> &str {
        &self.final_digest
    }
}
