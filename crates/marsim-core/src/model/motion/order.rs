//! The move's two rules that its parallel grouping shares (Figure 4,
//! "move"; see [`crate::model::motion`]): an agent's stride, and the order
//! in which the agents move, one at a time. Kept apart so that
//! [`crate::index::move_groups`], which groups the agents by how far a
//! stride reaches, and the move, which runs those groups, both read them
//! from here.

use crate::config::OnBlock;

/// The body parameters of a move.
#[derive(Clone, Copy, Debug)]
pub struct Stride {
    /// Distance per step.
    pub speed: f64,
    /// Body radius.
    pub radius: f64,
    /// What a blocked move does.
    pub on_block: OnBlock,
}

/// The order in which moves (and food visits) are applied: agents
/// `first, first + 1, …, n − 1, 0, …, first − 1`.
pub fn move_order(first: usize, n: usize) -> impl Iterator<Item = usize> {
    (first..n).chain(0..first.min(n))
}
