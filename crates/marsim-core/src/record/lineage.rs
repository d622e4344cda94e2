//! The genealogy of group evolution (section 3.3): "the agent without its
//! self-energy copies the parameters of the agent with the highest
//! fitness", so gains descend from agent to agent in a forest of lineages.
//!
//! Each agent founds a lineage at the start (lineage `i` for agent `i`).
//! A dead agent that copies a parent joins the parent's lineage; one that
//! restarts with the initial gains (every agent died at once, no parent)
//! founds its own lineage again. A lineage is *surviving* while some agent
//! belongs to it.

use crate::model::evolution::Death;

/// One copy: at `step`, `agent` took `parent`'s gains and moved from
/// lineage `from` to lineage `to`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Copy {
    /// The step it died at.
    pub step: u64,
    /// The agent that died.
    pub agent: u32,
    /// The agent it copied (`None`: the initial gains).
    pub parent: Option<u32>,
    /// Its lineage before.
    pub from: u32,
    /// Its lineage after.
    pub to: u32,
}

/// Every agent's founding lineage, the lineages' sizes, and every copy.
#[derive(Clone, Debug, Default)]
pub struct Lineages {
    lineage: Vec<u32>,
    sizes: Vec<u32>,
    copies: Vec<Copy>,
    /// Each agent's copies, as indices into `copies`, oldest first.
    by_agent: Vec<Vec<u32>>,
}

impl Lineages {
    /// `n` agents, each the founder of its own lineage.
    pub fn new(n: usize) -> Self {
        Self {
            lineage: (0..n as u32).collect(),
            sizes: vec![1; n],
            copies: Vec::new(),
            by_agent: vec![Vec::new(); n],
        }
    }

    /// Takes in a step's deaths (their parents were alive, so none of them
    /// changes lineage in the same step). Deaths of agents beyond the
    /// group, or of parents beyond it, are ignored.
    pub fn record(&mut self, deaths: &[Death]) {
        let n = self.lineage.len();
        for d in deaths {
            let a = d.agent as usize;
            if a >= n || d.parent.is_some_and(|p| p as usize >= n) {
                continue;
            }
            let from = self.lineage[a];
            let to = d.parent.map_or(d.agent, |p| self.lineage[p as usize]);
            self.sizes[from as usize] -= 1;
            self.sizes[to as usize] += 1;
            self.lineage[a] = to;
            self.by_agent[a].push(self.copies.len() as u32);
            self.copies.push(Copy {
                step: d.step,
                agent: d.agent,
                parent: d.parent,
                from,
                to,
            });
        }
    }

    /// Agent `i`'s lineage now (its founder's index).
    pub fn lineage_of(&self, i: usize) -> u32 {
        self.lineage[i]
    }

    /// Agents in each lineage now, by founder.
    pub fn sizes(&self) -> &[u32] {
        &self.sizes
    }

    /// Founding lineages with an agent left.
    pub fn surviving(&self) -> usize {
        self.sizes.iter().filter(|&&s| s > 0).count()
    }

    /// Every copy, in order.
    pub fn copies(&self) -> &[Copy] {
        &self.copies
    }

    /// Agent `i`'s ancestry now: whom it copied and when, then whom that
    /// one had copied before, and so on back to a founder (or to the
    /// initial gains). Each entry is (step, parent).
    pub fn ancestry(&self, i: usize) -> Vec<(u64, Option<u32>)> {
        let mut chain = Vec::new();
        let (mut agent, mut before) = (i, u64::MAX);
        while let Some(c) = self.by_agent[agent]
            .iter()
            .rev()
            .map(|&k| self.copies[k as usize])
            .find(|c| c.step < before)
        {
            chain.push((c.step, c.parent));
            match c.parent {
                Some(p) => (agent, before) = (p as usize, c.step),
                None => break,
            }
        }
        chain
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn death(step: u64, agent: u32, parent: Option<u32>) -> Death {
        Death {
            step,
            agent,
            parent,
            parent_fitness: 0.0,
            g_fp: 0.0,
            g_col: 0.0,
        }
    }

    #[test]
    fn copies_move_agents_between_lineages_by_hand() {
        let mut l = Lineages::new(4);
        assert_eq!(l.surviving(), 4);
        // Step 5: 1 and 2 copy 0. Step 9: 0 copies 3. Step 12: 3 copies 1
        // (of lineage 0 by then), so lineage 3 lives on only in agent 0.
        l.record(&[death(5, 1, Some(0)), death(5, 2, Some(0))]);
        l.record(&[death(9, 0, Some(3))]);
        l.record(&[death(12, 3, Some(1))]);
        assert_eq!(l.sizes(), &[3, 0, 0, 1]);
        assert_eq!(l.surviving(), 2);
        assert_eq!(
            (0..4).map(|i| l.lineage_of(i)).collect::<Vec<_>>(),
            [3, 0, 0, 0]
        );
        // 3 copied 1 at 12; 1 copied 0 at 5; 0 had copied nobody before 5.
        assert_eq!(l.ancestry(3), vec![(12, Some(1)), (5, Some(0))]);
        // 0 copied 3 at 9; 3 had copied nobody before 9.
        assert_eq!(l.ancestry(0), vec![(9, Some(3))]);
        assert_eq!(l.ancestry(2), vec![(5, Some(0))]);
        assert_eq!(l.copies().len(), 4);
        assert_eq!((l.copies()[2].from, l.copies()[2].to), (0, 3));
    }

    #[test]
    fn without_a_parent_an_agent_founds_its_lineage_again() {
        let mut l = Lineages::new(2);
        l.record(&[death(3, 1, Some(0))]);
        l.record(&[death(7, 0, None), death(7, 1, None)]);
        assert_eq!(l.sizes(), &[1, 1]);
        assert_eq!(l.ancestry(1), vec![(7, None)]);
    }
}
