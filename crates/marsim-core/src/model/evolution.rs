//! Group evolution (section 3.4): fitness by eq (10), and the copying of the
//! fittest living agent's parameters into an agent whose energy ran out.
//!
//! "If E_all < 0, then the agent dies" and "parameters of the agent with the
//! highest fitness value" are copied to it. The parameters are the learnt
//! gains G_fp and G_col; G_s, G_wall and G_sp are the same for all agents.

use crate::config::Selection;

mod history;
pub use history::History;

/// Eq (10), the fitness value of an agent:
///
/// ```text
/// F_fit = E_ave + P_ave
/// ```
///
/// with E_ave the weighted average of the self-energy over the last 10 steps
/// and P_ave that of the rewards plus punishments (E_tr + E_ca + E_sp), both
/// in energy units. The weights are `[evolution] fitness_weights`.
#[inline(always)]
pub fn fitness(e_ave: f64, p_ave: f64) -> f64 {
    e_ave + p_ave
}

/// The living agent whose parameters a dead one takes: the highest fitness
/// (or energy) among those with `alive[i]`, the lowest index on a tie.
pub fn select_parent(
    select: Selection,
    alive: &[bool],
    fitness: &[f64],
    energy: &[f64],
) -> Option<usize> {
    let score = match select {
        Selection::Fitness => fitness,
        Selection::Energy => energy,
    };
    (0..alive.len())
        .filter(|&i| alive[i])
        .fold(None, |best, i| match best {
            Some(b) if score[b] >= score[i] => Some(b),
            _ => Some(i),
        })
}

/// One death and copy: "the agent dies and the agent with the largest …
/// in the group is multiplied".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Death {
    /// Step at which it happened (1-based: the step just completed).
    pub step: u64,
    /// The agent that died.
    pub agent: u32,
    /// The agent whose gains it took; `None` if every agent died at once
    /// (then it restarts with the initial gains).
    pub parent: Option<u32>,
    /// The parent's fitness when copied (0 without a parent).
    pub parent_fitness: f64,
    /// G_fp taken.
    pub g_fp: f64,
    /// G_col taken.
    pub g_col: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parent_is_fittest_living_lowest_index_on_tie() {
        let alive = [true, false, true, true];
        let fit = [5.0, 99.0, 7.0, 7.0];
        let energy = [50.0, 0.0, 10.0, 20.0];
        assert_eq!(
            select_parent(Selection::Fitness, &alive, &fit, &energy),
            Some(2)
        );
        assert_eq!(
            select_parent(Selection::Energy, &alive, &fit, &energy),
            Some(0)
        );
        assert_eq!(
            select_parent(Selection::Fitness, &[false; 4], &fit, &energy),
            None
        );
    }
}
