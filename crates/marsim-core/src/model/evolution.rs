//! Group evolution (section 3.4): fitness by eq (10), and the copying of the
//! fittest living agent's parameters into an agent whose energy ran out.
//!
//! "If E_all < 0, then the agent dies" and "parameters of the agent with the
//! highest fitness value" are copied to it. The parameters are the learnt
//! gains G_fp and G_col; G_s, G_wall and G_sp are the same for all agents.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::config::{FitnessWeights, Selection};

/// Agents per work item of [`History::record_all`].
const RECORD_CHUNK: usize = 1024;

/// Each agent's last `window` energies and payoffs, oldest first, in one
/// contiguous block per quantity (a push shifts the window by one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct History {
    window: usize,
    energy: Vec<f64>,
    payoff: Vec<f64>,
    len: Vec<u32>,
}

impl History {
    /// Empty histories for `n` agents over `window` steps.
    pub fn new(n: usize, window: usize) -> Self {
        Self {
            window,
            energy: vec![0.0; n * window],
            payoff: vec![0.0; n * window],
            len: vec![0; n],
        }
    }

    /// Records agent `i`'s energy and payoff (rewards + punishments) of a step.
    pub fn push(&mut self, i: usize, energy: f64, payoff: f64) {
        let block = i * self.window..(i + 1) * self.window;
        push_block(
            &mut self.energy[block.clone()],
            &mut self.payoff[block],
            &mut self.len[i],
            energy,
            payoff,
        );
    }

    /// [`History::push`] of every agent's `energy` and `payoff`, then
    /// [`History::fitness`] into `fitness`, agents in parallel: in work
    /// items of [`RECORD_CHUNK`] agents, each a plain loop over its blocks.
    pub(crate) fn record_all(
        &mut self,
        energy: &[f64],
        payoff: &[f64],
        weights: FitnessWeights,
        fitness: &mut [f64],
    ) {
        let w = self.window;
        (self.energy.par_chunks_mut(w * RECORD_CHUNK))
            .zip(self.payoff.par_chunks_mut(w * RECORD_CHUNK))
            .zip(self.len.par_chunks_mut(RECORD_CHUNK))
            .zip(energy.par_chunks(RECORD_CHUNK))
            .zip(payoff.par_chunks(RECORD_CHUNK))
            .zip(fitness.par_chunks_mut(RECORD_CHUNK))
            .for_each(|(((((eb, pb), len), e), p), f)| {
                let chunk = RecordChunk {
                    window: w,
                    energy_blocks: eb,
                    payoff_blocks: pb,
                    len,
                    energy: e,
                    payoff: p,
                    fitness: f,
                    weights,
                };
                crate::index::wide::arch().dispatch(chunk);
            });
    }

    /// The window length, steps.
    pub fn window(&self) -> usize {
        self.window
    }

    /// Agents held.
    pub fn len(&self) -> usize {
        self.len.len()
    }

    /// Whether it holds no agents.
    pub fn is_empty(&self) -> bool {
        self.len.is_empty()
    }

    /// Whether the blocks fit `len()` agents over `window()` steps, each
    /// with at most `window()` records (a check on restored histories).
    pub(crate) fn is_consistent(&self) -> bool {
        let n = self.len.len() * self.window;
        self.energy.len() == n
            && self.payoff.len() == n
            && self.len.iter().all(|&l| l as usize <= self.window)
    }

    /// The histories of agents `keep` only, in that order.
    pub fn select(&self, keep: &[usize]) -> Self {
        let w = self.window;
        let blocks = |v: &[f64]| {
            keep.iter()
                .flat_map(|&i| v[i * w..(i + 1) * w].iter().copied())
                .collect()
        };
        Self {
            window: w,
            energy: blocks(&self.energy),
            payoff: blocks(&self.payoff),
            len: keep.iter().map(|&i| self.len[i]).collect(),
        }
    }

    /// Forgets agent `i`'s past (a new life).
    pub fn clear(&mut self, i: usize) {
        self.len[i] = 0;
    }

    /// Agent `i`'s recorded (energy, payoff) pairs, oldest first.
    pub fn records(&self, i: usize) -> impl Iterator<Item = (f64, f64)> + '_ {
        let (w, len) = (self.window, self.len[i] as usize);
        let start = i * w;
        self.energy[start..start + len]
            .iter()
            .copied()
            .zip(self.payoff[start..start + len].iter().copied())
    }

    /// Eq (10) for agent `i` (0 with no record).
    pub fn fitness(&self, i: usize, weights: FitnessWeights) -> f64 {
        let (w, len) = (self.window, self.len[i] as usize);
        block_fitness(
            &self.energy[i * w..i * w + len],
            &self.payoff[i * w..i * w + len],
            weights,
        )
    }
}

/// One work item of [`History::record_all`], for [`pulp::Arch::dispatch`]:
/// compiled for the widest lanes the CPU has (the same operations, so the
/// same bits).
struct RecordChunk<'a> {
    window: usize,
    energy_blocks: &'a mut [f64],
    payoff_blocks: &'a mut [f64],
    len: &'a mut [u32],
    energy: &'a [f64],
    payoff: &'a [f64],
    fitness: &'a mut [f64],
    weights: FitnessWeights,
}

impl pulp::WithSimd for RecordChunk<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        let w = self.window;
        let blocks =
            (self.energy_blocks.chunks_exact_mut(w)).zip(self.payoff_blocks.chunks_exact_mut(w));
        let each = blocks
            .zip(self.len)
            .zip(self.energy)
            .zip(self.payoff)
            .zip(self.fitness);
        for (((((eb, pb), len), &e), &p), f) in each {
            *f = push_and_fitness(eb, pb, len, e, p, self.weights);
        }
    }
}

/// Appends a record to one agent's window (`len` records held in the
/// blocks `energy`, `payoff`), dropping the oldest when it is full.
#[inline(always)]
fn push_block(energy: &mut [f64], payoff: &mut [f64], len: &mut u32, e: f64, p: f64) {
    let w = energy.len();
    let at = if (*len as usize) < w {
        *len += 1;
        *len as usize - 1
    } else {
        shift_left(energy);
        shift_left(payoff);
        w - 1
    };
    energy[at] = e;
    payoff[at] = p;
}

/// Moves every element of `v` one place to the front (the first is lost).
/// The paper's window of 10 is shifted in registers; another, by `memmove`.
#[inline(always)]
fn shift_left(v: &mut [f64]) {
    match <&mut [f64; 10]>::try_from(&mut *v) {
        Ok(ten) => ten.copy_within(1.., 0),
        Err(_) => v.copy_within(1.., 0),
    }
}

/// [`push_block`], then [`block_fitness`] of the window pushed, summed
/// from the records that stay, as they were, and the new one. A sum read
/// after the push would load what the push has just stored, and a load
/// that spans two fresh stores waits for both (at 10 000 agents that made
/// the phase 40 % slower).
#[inline(always)]
fn push_and_fitness(
    energy: &mut [f64],
    payoff: &mut [f64],
    len: &mut u32,
    e: f64,
    p: f64,
    weights: FitnessWeights,
) -> f64 {
    let (w, n) = (energy.len(), *len as usize);
    let stay = if n < w { 0..n } else { 1..w };
    let m = stay.len();
    let (se, sp) = (&energy[stay.clone()], &payoff[stay]);
    // The paper's window of 10, full: 9 stay, unrolled.
    let (mut we, mut wp) = match (<&[f64; 9]>::try_from(se), <&[f64; 9]>::try_from(sp)) {
        (Ok(se), Ok(sp)) => weighted_sums(se, sp, weights),
        _ => weighted_sums(se, sp, weights),
    };
    let wk = weight(weights, m);
    we += wk * e;
    wp += wk * p;
    push_block(energy, payoff, len, e, p);
    let sw = weight_sum(weights, m + 1);
    fitness(we / sw, wp / sw)
}

/// Eq (10) over one agent's records `e`, `p`, oldest first (0 with none).
fn block_fitness(e: &[f64], p: &[f64], weights: FitnessWeights) -> f64 {
    let n = e.len().min(p.len());
    if n == 0 {
        return 0.0;
    }
    let (we, wp) = weighted_sums(&e[..n], &p[..n], weights);
    let sw = weight_sum(weights, n);
    fitness(we / sw, wp / sw)
}

/// The sum of the weights of `n` records. It is an integer below 2⁵³
/// (`n(n + 1)/2` or `n`), so the closed form is exact, as the sum is.
#[inline(always)]
fn weight_sum(weights: FitnessWeights, n: usize) -> f64 {
    match weights {
        FitnessWeights::Linear => (n * (n + 1) / 2) as f64,
        FitnessWeights::Uniform => n as f64,
    }
}

/// Σ w_k·e_k and Σ w_k·p_k, oldest first.
#[inline(always)]
fn weighted_sums(e: &[f64], p: &[f64], weights: FitnessWeights) -> (f64, f64) {
    let (mut we, mut wp) = (0.0, 0.0);
    for (k, (e, p)) in e.iter().zip(p).enumerate() {
        let wk = weight(weights, k);
        we += wk * e;
        wp += wk * p;
    }
    (we, wp)
}

/// The weight of the `k`-th oldest record (k = 0 is the oldest kept).
#[inline(always)]
fn weight(weights: FitnessWeights, k: usize) -> f64 {
    match weights {
        FitnessWeights::Linear => (k + 1) as f64,
        FitnessWeights::Uniform => 1.0,
    }
}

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
    use proptest::prelude::*;

    proptest! {
        /// Eq (10) as `record_all` and `fitness` give it, to the bit, is
        /// the plain loop's over the window's records (weights summed in
        /// the loop), for any window, full or not.
        #[test]
        fn fitness_equals_the_plain_loop(
            window in 1usize..13,
            records in prop::collection::vec((-300.0f64..300.0, -50.0f64..50.0), 1..30),
            uniform in any::<bool>(),
        ) {
            let weights = if uniform { FitnessWeights::Uniform } else { FitnessWeights::Linear };
            let mut h = History::new(2, window);
            let (&(e, p), before) = records.split_last().unwrap();
            before.iter().for_each(|&(e, p)| h.push(1, e, p));
            let mut fit = [0.0; 2];
            h.record_all(&[0.0, e], &[0.0, p], weights, &mut fit);
            let (mut we, mut wp, mut sw) = (0.0, 0.0, 0.0);
            for (k, (e, p)) in h.records(1).enumerate() {
                let wk = if uniform { 1.0 } else { (k + 1) as f64 };
                we += wk * e;
                wp += wk * p;
                sw += wk;
            }
            let plain = we / sw + wp / sw;
            prop_assert_eq!(fit[1].to_bits(), plain.to_bits());
            prop_assert_eq!(h.fitness(1, weights).to_bits(), plain.to_bits());
        }
    }

    #[test]
    fn eq10_linear_weights_hand_value() {
        let mut h = History::new(2, 3);
        for (e, p) in [(10.0, 1.0), (20.0, 0.0), (30.0, -1.0), (40.0, 2.0)] {
            h.push(1, e, p);
        }
        // Kept: (20, 0), (30, −1), (40, 2) with weights 1, 2, 3:
        // E_ave = (20 + 60 + 120)/6 = 33.33…, P_ave = (0 − 2 + 6)/6 = 0.66…
        let f = h.fitness(1, FitnessWeights::Linear);
        assert!((f - (200.0 / 6.0 + 4.0 / 6.0)).abs() < 1e-12);
        assert_eq!(h.fitness(1, FitnessWeights::Uniform), 30.0 + 1.0 / 3.0);
        assert_eq!(h.fitness(0, FitnessWeights::Linear), 0.0);
        h.clear(1);
        h.push(1, 100.0, 0.0);
        assert_eq!(h.fitness(1, FitnessWeights::Linear), 100.0);
    }

    #[test]
    fn the_paper_window_of_ten_drops_the_oldest() {
        // Window 10 (shifted in registers): after 1…12, 3…12 are kept, weights
        // 1…10: E_ave = Σ k·(k + 2) / 55 = (385 + 110)/55 = 9.
        let mut h = History::new(1, 10);
        for e in 1..=12 {
            h.push(0, f64::from(e), 0.0);
        }
        let kept: Vec<f64> = h.records(0).map(|r| r.0).collect();
        assert_eq!(kept, (3..=12).map(f64::from).collect::<Vec<_>>());
        assert_eq!(h.fitness(0, FitnessWeights::Linear), 9.0);
    }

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
