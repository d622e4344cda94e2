//! The step under outside control, for reinforcement learning
//! (`marsim.env`): a policy's four gains in place of the paper's learning,
//! eqs (8)–(9), or its turn in place of eq (2); what each agent observes
//! is `world::observation`'s. Not the paper's model, which is
//! [`World::step`]: everything else here (sensing, the fuzzy rules,
//! moves, energy, fitness, restarts) is that step's own code, so a policy
//! that returns what eqs (8)–(9) would set ([`World::paper_gains`]) walks
//! the paper's trajectory to the bit.

use crate::model::agents::Agents;
use crate::model::geometry::wrap_angle;
use crate::model::sonar::SONARS;
use crate::model::steering::{Gains, steering_angle};
use crate::record::checkpoint::CheckpointError;

use super::World;

/// What a policy sets for each agent this step.
#[derive(Clone, Copy, Debug)]
pub enum Control<'a> {
    /// Each agent's [G_fp, G_col, G_sp, G_wall], each in
    /// [0, [`World::gain_max`]]: they steer this step by eq (2), and the
    /// agent keeps them in place of what eqs (8)–(9) would make of them.
    Gains(&'a [[f64; 4]]),
    /// Each agent's turn this step, radians in [−π, π], in place of eq
    /// (2)'s; the gains then learn as in the paper, unused.
    Steer(&'a [f64]),
}

/// The length of one agent's observation ([`World::observe`]).
pub const OBSERVATION: usize = SONARS + 9 + 1 + 4;

/// The name of each entry of an observation, in order.
pub const OBSERVATION_NAMES: [&str; OBSERVATION] = [
    "sonar_0",
    "sonar_1",
    "sonar_2",
    "sonar_3",
    "sonar_4",
    "sonar_5",
    "sonar_6",
    "sonar_7",
    "food_sin",
    "food_cos",
    "food_distance",
    "target_sin",
    "target_cos",
    "target_distance",
    "agent_sin",
    "agent_cos",
    "agent_distance",
    "energy",
    "g_fp",
    "g_col",
    "g_sp",
    "g_wall",
];

impl World {
    /// Indexes the agents and senses (and decides by the paper's rules)
    /// now, if not done since the last step: the next step starts from
    /// this sensing, which is the very one it would have made, so an
    /// observation costs no second sensing.
    pub fn sense(&mut self) {
        if !self.sensed {
            self.agent_grid.rebuild_points_par(&self.agents.pos);
            self.sense_and_decide();
            self.sensed = true;
        }
    }

    /// The largest gain a [`Control::Gains`] action may set, for each of
    /// G_fp, G_col, G_sp and G_wall: the learnt ones' maxima, and for the
    /// constant two (which the paper gives no maximum) the larger of those.
    pub fn gain_max(&self) -> [f64; 4] {
        let l = &self.cfg.learning;
        let both = l.g_fpmax.max(l.g_colmax);
        [l.g_fpmax, l.g_colmax, both, both]
    }

    /// One step of Figure 4 with `control` in place of the paper's
    /// decision (see [`Control`]); `copy_gains` says whether the dead take
    /// the fittest's gains (eq (10)'s group evolution) or restart with the
    /// initial ones. The actions must be checked before: one per agent,
    /// finite and in range.
    pub fn step_under(&mut self, control: Control<'_>, copy_gains: bool) -> crate::StepStats {
        self.sense_kept();
        let g_s = self.cfg.steering.g_s;
        match control {
            Control::Gains(g) => {
                for (i, g) in g.iter().enumerate() {
                    (self.agents.g_fp[i], self.agents.g_col[i]) = (g[0], g[1]);
                    self.sensing.theta[i] = steering_angle(
                        self.agents.heading[i],
                        g_s,
                        self.sensing.perceptions[i].angles,
                        Gains {
                            fp: g[0],
                            col: g[1],
                            sp: g[2],
                            wall: g[3],
                        },
                    );
                }
                self.steer_gains.clear();
                self.steer_gains.extend(g.iter().map(|g| [g[2], g[3]]));
            }
            Control::Steer(t) => {
                for (i, &t) in t.iter().enumerate() {
                    self.sensing.theta[i] = wrap_angle(self.agents.heading[i] + t);
                }
            }
        }
        let blocked = self.move_and_map();
        let visits = self.update_energy();
        self.energy_spent.clear();
        self.energy_spent.extend_from_slice(&self.agents.energy);
        self.chosen.clear();
        self.chosen.extend(both_gains(&self.agents));
        // The paper's learning and evolution, for paper_gains; a policy's
        // own gains are put back after.
        self.learn();
        self.evolve();
        self.paper.clear();
        self.paper.extend(both_gains(&self.agents));
        if let Control::Gains(_) = control {
            let initial = [self.cfg.learning.g_fp, self.cfg.learning.g_col];
            for d in &self.deaths {
                self.chosen[d.agent as usize] = match d.parent {
                    Some(p) if copy_gains => self.chosen[p as usize],
                    _ => initial,
                };
            }
            let a = &mut self.agents;
            for ((fp, col), &[f, c]) in a.g_fp.iter_mut().zip(&mut a.g_col).zip(&self.chosen) {
                (*fp, *col) = (f, c);
            }
        }
        self.step += 1;
        self.sensed = false;
        self.record(blocked, visits)
    }

    /// The gains the paper's step would have left each agent with after the
    /// last step, [G_fp, G_col, G_sp, G_wall]: eqs (8)–(9) applied to the
    /// gains it steered with, and for the dead the fittest's (eq (10)). As
    /// a policy for [`Control::Gains`] it walks [`World::step`]'s course.
    pub fn paper_gains(&self) -> Vec<[f64; 4]> {
        let s = &self.cfg.steering;
        let a = &self.agents;
        (0..a.len())
            .map(|i| {
                let [fp, col] = self
                    .paper
                    .get(i)
                    .copied()
                    .unwrap_or([a.g_fp[i], a.g_col[i]]);
                [fp, col, s.g_sp, s.g_wall]
            })
            .collect()
    }

    /// This world without the agents where `gone` is true, the others
    /// renumbered in order (`marsim.env`'s `on_death="remove"`); `None` if
    /// none would be left. It is the resumed checkpoint of this world with
    /// those agents cut out of the state (and `agents.count` lowered), so
    /// it steps as a world of the rest would; the gains of the last action
    /// and the paper's gains of the kept agents go with them.
    pub fn without_agents(&self, gone: &[bool]) -> Result<Option<World>, CheckpointError> {
        let keep: Vec<usize> = (0..self.agents.len())
            .filter(|&i| !gone.get(i).copied().unwrap_or(false))
            .collect();
        if keep.is_empty() {
            return Ok(None);
        }
        let mut state = self.state();
        state.agents = state.agents.select(&keep);
        let mut cfg = self.cfg.clone();
        cfg.agents.count = keep.len();
        let mut w = World::resume(cfg, state)?;
        let kept = |v: &[[f64; 2]]| -> Vec<[f64; 2]> {
            if v.len() == self.agents.len() {
                keep.iter().map(|&i| v[i]).collect()
            } else {
                Vec::new()
            }
        };
        w.steer_gains = kept(&self.steer_gains);
        w.paper = kept(&self.paper);
        Ok(Some(w))
    }

    /// What outside control keeps beyond the model's state: each agent's
    /// G_sp and G_wall of the last action, and the G_fp and G_col the
    /// paper's learning made of the last step ([`World::paper_gains`]);
    /// empty before any step under control. A checkpoint holds the model's
    /// state only; with [`World::set_control_memory`] the resumed world
    /// observes and answers `paper_gains` as the saved one did.
    pub fn control_memory(&self) -> [Vec<[f64; 2]>; 2] {
        [self.steer_gains.clone(), self.paper.clone()]
    }

    /// Puts back [`World::control_memory`]; a part of another length than
    /// the agents' is refused (false) and nothing changes.
    pub fn set_control_memory(&mut self, [steer, paper]: [Vec<[f64; 2]>; 2]) -> bool {
        let n = self.agents.len();
        if [&steer, &paper]
            .iter()
            .any(|v| !v.is_empty() && v.len() != n)
        {
            return false;
        }
        (self.steer_gains, self.paper) = (steer, paper);
        self.sensed = false;
        true
    }

    /// Each agent's self-energy after the last step's energy phase, before
    /// the dead restart (E_all of eq (7)); the current energy before any
    /// step under control.
    pub fn energy_spent(&self) -> &[f64] {
        if self.energy_spent.len() == self.agents.len() {
            &self.energy_spent
        } else {
            &self.agents.energy
        }
    }

    /// Sets each agent's G_fp and G_col (as `paper_gains` gives them), for
    /// comparing a controlled world with a paper one.
    pub fn set_gains(&mut self, gains: &[[f64; 4]]) {
        for (i, g) in gains.iter().enumerate().take(self.agents.len()) {
            (self.agents.g_fp[i], self.agents.g_col[i]) = (g[0], g[1]);
        }
        self.sensed = false;
    }
}

/// Each agent's [G_fp, G_col], in order.
fn both_gains(a: &Agents) -> impl Iterator<Item = [f64; 2]> + '_ {
    a.g_fp.iter().zip(&a.g_col).map(|(&fp, &col)| [fp, col])
}
