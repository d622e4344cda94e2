//! A recorded run as a timeline (the paper's Figures 5–7 are snapshots in
//! time): its course is recorded once, keeping the state every `every`
//! steps as a keyframe, so that any step can be reached again by resuming
//! the nearest keyframe before it and stepping forward, deterministically.
//!
//! The course is the run's configuration and its live changes
//! ([`Changes`], as `--events` replays them), from its first step (or the
//! checkpoint it resumed from) to its last.

use crate::World;
use crate::config::Config;
use crate::record::checkpoint::{CheckpointError, State};
use crate::record::live::Changes;
use crate::record::outcome::Outcome;
use crate::record::stats::StepStats;

/// Steps between keyframes by default: a seek steps at most this many.
pub const KEYFRAME_EVERY: u64 = 100;

/// One kept state of the course.
#[derive(Clone, Debug)]
struct Keyframe {
    cfg: Config,
    state: State,
    outcome: Outcome,
}

/// A recorded course, seekable to any of its steps.
#[derive(Clone, Debug)]
pub struct Timeline {
    changes: Changes,
    start: u64,
    end: u64,
    keyframes: Vec<Keyframe>,
    history: Vec<StepStats>,
}

/// One step along a course: the changes due now, then the step.
pub fn advance(world: &mut World, changes: &Changes, outcome: &mut Outcome) -> StepStats {
    for c in changes.due(world.step_count()) {
        // Checked when the changes were loaded; one that failed now would
        // leave the parameter as it was, as the window's slider does.
        let _ = world.set_live(&c.key, &c.new);
    }
    let s = world.step();
    outcome.update(&s);
    s
}

impl Timeline {
    /// Records the course of `world` (now at its step, with the run's
    /// `outcome` so far) up to step `end`, replaying `changes`, with a
    /// keyframe every `every` steps. `on_step` sees the world after each
    /// step, and whether a keyframe was kept there.
    pub fn record(
        mut world: World,
        mut outcome: Outcome,
        changes: Changes,
        end: u64,
        every: u64,
        mut on_step: impl FnMut(&World, &StepStats, bool),
    ) -> Self {
        let every = every.max(1);
        let start = world.step_count();
        let keep = |w: &World, o: &Outcome| Keyframe {
            cfg: w.config().clone(),
            state: w.state(),
            outcome: o.clone(),
        };
        let mut keyframes = vec![keep(&world, &outcome)];
        let mut history = Vec::with_capacity(end.saturating_sub(start) as usize);
        while world.step_count() < end {
            let s = advance(&mut world, &changes, &mut outcome);
            let key = world.step_count() % every == 0;
            if key {
                keyframes.push(keep(&world, &outcome));
            }
            on_step(&world, &s, key);
            history.push(s);
        }
        Self {
            changes,
            start,
            end: end.max(start),
            keyframes,
            history,
        }
    }

    /// The first step of the course (0, or the checkpoint's).
    pub fn start(&self) -> u64 {
        self.start
    }

    /// The last step of the course.
    pub fn end(&self) -> u64 {
        self.end
    }

    /// The live changes of the course.
    pub fn changes(&self) -> &Changes {
        &self.changes
    }

    /// Every step's statistics, from step `start() + 1` to `end()`.
    pub fn history(&self) -> &[StepStats] {
        &self.history
    }

    /// The index of the keyframe nearest before (or at) step `t`, and its
    /// step.
    pub fn keyframe_before(&self, t: u64) -> (usize, u64) {
        let t = t.clamp(self.start, self.end);
        let k = self.keyframes.partition_point(|k| k.state.step <= t) - 1;
        (k, self.keyframes[k].state.step)
    }

    /// The world and outcome of keyframe `k` (see [`Self::keyframe_before`]).
    pub fn keyframe(&self, k: usize) -> Result<(World, Outcome), CheckpointError> {
        let kf = &self.keyframes[k.min(self.keyframes.len() - 1)];
        Ok((
            World::resume(kf.cfg.clone(), kf.state.clone())?,
            kf.outcome.clone(),
        ))
    }

    /// The world at step `t` of the course (clamped to it), and the run's
    /// outcome there: the nearest keyframe before, stepped forward.
    pub fn seek(&self, t: u64) -> Result<(World, Outcome), CheckpointError> {
        let t = t.clamp(self.start, self.end);
        let (k, _) = self.keyframe_before(t);
        let (mut world, mut outcome) = self.keyframe(k)?;
        while world.step_count() < t {
            advance(&mut world, &self.changes, &mut outcome);
        }
        Ok((world, outcome))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::preset;
    use crate::record::live::Change;

    fn course() -> (Config, Changes) {
        let mut cfg = preset("2").expect("preset 2");
        cfg.energy.loss_per_step = 1.5;
        let changes = Changes {
            change: vec![Change {
                step: 130,
                key: "steering.g_sp".into(),
                old: "5.0".into(),
                new: "9".into(),
            }],
        };
        (cfg, changes)
    }

    #[test]
    fn a_seek_reaches_the_recorded_world_forwards_and_back() {
        let (cfg, changes) = course();
        let mut digests = Vec::new();
        let tl = Timeline::record(
            World::new(cfg).expect("valid"),
            Outcome::default(),
            changes,
            300,
            50,
            |w, _, _| digests.push(w.digest()),
        );
        assert_eq!((tl.start(), tl.end(), tl.history().len()), (0, 300, 300));
        assert_eq!(tl.keyframe_before(149), (2, 100));
        for t in [299, 7, 150, 131, 130, 100, 1, 300] {
            let (w, o) = tl.seek(t).expect("seeks");
            assert_eq!(w.digest(), digests[t as usize - 1], "step {t}");
            assert_eq!(o.final_metrics, tl.history()[t as usize - 1]);
        }
        assert_eq!(tl.seek(0).expect("seeks").0.step_count(), 0);
        assert_eq!(tl.seek(10_000).expect("seeks").0.step_count(), 300);
    }
}
