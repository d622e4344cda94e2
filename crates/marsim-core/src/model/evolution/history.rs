//! Each agent's last `window` energies and payoffs, the records eq (10)
//! averages (section 3.4), and the step's fitness from them.
//!
//! The records are kept four agents side by side, so that a step's records
//! and fitness run in vector lanes ([`crate::index::wide`]): for group `g`
//! of four agents, slot `s` (0 the oldest place, `window − 1` the newest)
//! and lane `l`, at `(g·window + s)·4 + l`. An agent with `len` records
//! holds them in its last `len` slots; a push moves every slot one place
//! to the front and writes the newest last, for all four alike. Each lane
//! sums its own records, oldest first, as the plain loop does (the slots
//! before its first record add +0 to a sum that starts at +0, which
//! changes no bit), so the fitness is the plain loop's to the bit in any
//! lane width (proptest `lanes_give_the_plain_fitness`).
//!
//! A checkpoint holds the records as before, agent after agent, oldest
//! first ([`HistoryFile`]); what lies beyond an agent's records there is
//! written as 0 and never read.

use rayon::prelude::*;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::fitness;
use crate::config::FitnessWeights;
use crate::index::par_loop;

/// Agents side by side in a group.
const GROUP: usize = 4;

/// Agents per work item of [`History::record_all`] (whole groups).
const RECORD_CHUNK: usize = 1024;

/// Each agent's last `window` energies and payoffs, oldest first.
#[derive(Clone, Debug)]
pub struct History {
    window: usize,
    energy: Vec<f64>,
    payoff: Vec<f64>,
    len: Vec<u32>,
}

impl History {
    /// Empty histories for `n` agents over `window` steps.
    pub fn new(n: usize, window: usize) -> Self {
        let slots = n.div_ceil(GROUP) * window * GROUP;
        Self {
            window,
            energy: vec![0.0; slots],
            payoff: vec![0.0; slots],
            len: vec![0; n],
        }
    }

    /// Where agent `i`'s slot `s` lies.
    #[inline(always)]
    fn at(&self, i: usize, s: usize) -> usize {
        ((i / GROUP) * self.window + s) * GROUP + i % GROUP
    }

    /// Records agent `i`'s energy and payoff (rewards + punishments) of a step.
    pub fn push(&mut self, i: usize, energy: f64, payoff: f64) {
        let w = self.window;
        for s in 1..w {
            let (from, to) = (self.at(i, s), self.at(i, s - 1));
            self.energy[to] = self.energy[from];
            self.payoff[to] = self.payoff[from];
        }
        let last = self.at(i, w - 1);
        (self.energy[last], self.payoff[last]) = (energy, payoff);
        self.len[i] = (self.len[i] + 1).min(w as u32);
    }

    /// [`History::push`] of every agent's `energy` and `payoff`, then
    /// [`History::fitness`] into `fitness`, agents in parallel: in work
    /// items of [`RECORD_CHUNK`] agents, each its groups in lanes.
    pub(crate) fn record_all(
        &mut self,
        energy: &[f64],
        payoff: &[f64],
        weights: FitnessWeights,
        fitness: &mut [f64],
    ) {
        let w = self.window;
        let block = RECORD_CHUNK * w;
        let n = energy.len().div_ceil(RECORD_CHUNK);
        let chunks = (self.energy.par_chunks_mut(block))
            .zip(self.payoff.par_chunks_mut(block))
            .zip(self.len.par_chunks_mut(RECORD_CHUNK))
            .zip(energy.par_chunks(RECORD_CHUNK))
            .zip(payoff.par_chunks(RECORD_CHUNK))
            .zip(fitness.par_chunks_mut(RECORD_CHUNK));
        par_loop::for_each(n, chunks, 1, |(((((eb, pb), len), e), p), f)| {
            let chunk = RecordChunk {
                window: w,
                energy_slots: eb,
                payoff_slots: pb,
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

    /// Whether the slots fit `len()` agents over `window()` steps, each
    /// with at most `window()` records (a check on restored histories).
    pub(crate) fn is_consistent(&self) -> bool {
        let n = self.len.len().div_ceil(GROUP) * self.window * GROUP;
        self.window > 0
            && self.energy.len() == n
            && self.payoff.len() == n
            && self.len.iter().all(|&l| l as usize <= self.window)
    }

    /// The histories of agents `keep` only, in that order.
    pub fn select(&self, keep: &[usize]) -> Self {
        let mut h = Self::new(keep.len(), self.window);
        for (j, &i) in keep.iter().enumerate() {
            for s in 0..self.window {
                let (from, to) = (self.at(i, s), h.at(j, s));
                h.energy[to] = self.energy[from];
                h.payoff[to] = self.payoff[from];
            }
            h.len[j] = self.len[i];
        }
        h
    }

    /// Forgets agent `i`'s past (a new life).
    pub fn clear(&mut self, i: usize) {
        self.len[i] = 0;
    }

    /// Agent `i`'s recorded (energy, payoff) pairs, oldest first.
    pub fn records(&self, i: usize) -> impl Iterator<Item = (f64, f64)> + '_ {
        let w = self.window;
        (w - self.len[i] as usize..w).map(move |s| {
            let k = self.at(i, s);
            (self.energy[k], self.payoff[k])
        })
    }

    /// Eq (10) for agent `i` (0 with no record).
    pub fn fitness(&self, i: usize, weights: FitnessWeights) -> f64 {
        let n = self.len[i] as usize;
        if n == 0 {
            return 0.0;
        }
        let (mut we, mut wp) = (0.0, 0.0);
        for (k, (e, p)) in self.records(i).enumerate() {
            let wk = weight(weights, k);
            we += wk * e;
            wp += wk * p;
        }
        let sw = weight_sum(weights, n);
        fitness(we / sw, wp / sw)
    }
}

/// Histories are equal when they hold the same records: what lies before
/// an agent's records is never read.
impl PartialEq for History {
    fn eq(&self, other: &Self) -> bool {
        self.window == other.window
            && self.len == other.len
            && (0..self.len()).all(|i| self.records(i).eq(other.records(i)))
    }
}

/// A [`History`] as checkpoints hold it: each agent's `window` slots in
/// turn, its records first, oldest first, then zeros.
#[derive(Serialize, Deserialize)]
struct HistoryFile {
    window: usize,
    energy: Vec<f64>,
    payoff: Vec<f64>,
    len: Vec<u32>,
}

impl Serialize for History {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let (w, n) = (self.window, self.len());
        let (mut energy, mut payoff) = (vec![0.0; n * w], vec![0.0; n * w]);
        for i in 0..n {
            for (k, (e, p)) in self.records(i).enumerate() {
                (energy[i * w + k], payoff[i * w + k]) = (e, p);
            }
        }
        HistoryFile {
            window: w,
            energy,
            payoff,
            len: self.len.clone(),
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for History {
    /// A file whose sizes do not fit is read as a history of window 0,
    /// which the checkpoint's check of a history refuses.
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let f = HistoryFile::deserialize(d)?;
        let (w, n) = (f.window, f.len.len());
        let fits = w > 0
            && f.energy.len() == n * w
            && f.payoff.len() == n * w
            && f.len.iter().all(|&l| l as usize <= w);
        if !fits {
            // Window 0: refused by the check, whatever the rest.
            return Ok(Self {
                window: 0,
                energy: Vec::new(),
                payoff: Vec::new(),
                len: f.len,
            });
        }
        let mut h = Self::new(n, w);
        for i in 0..n {
            let l = f.len[i] as usize;
            for k in 0..l {
                let at = h.at(i, w - l + k);
                (h.energy[at], h.payoff[at]) = (f.energy[i * w + k], f.payoff[i * w + k]);
            }
        }
        h.len = f.len;
        Ok(h)
    }
}

/// One work item of [`History::record_all`], for [`pulp::Arch::dispatch`]:
/// compiled for the widest lanes the CPU has (the same operations, so the
/// same bits).
struct RecordChunk<'a> {
    window: usize,
    energy_slots: &'a mut [f64],
    payoff_slots: &'a mut [f64],
    len: &'a mut [u32],
    energy: &'a [f64],
    payoff: &'a [f64],
    fitness: &'a mut [f64],
    weights: FitnessWeights,
}

impl pulp::WithSimd for RecordChunk<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        let w = self.window;
        let groups = (self.energy_slots.chunks_exact_mut(w * GROUP))
            .zip(self.payoff_slots.chunks_exact_mut(w * GROUP))
            .zip(self.len.chunks_mut(GROUP))
            .zip(self.energy.chunks(GROUP))
            .zip(self.payoff.chunks(GROUP))
            .zip(self.fitness.chunks_mut(GROUP));
        for (((((es, ps), len), e), p), f) in groups {
            // The last group of a swarm may have fewer than four agents:
            // its other lanes take zeros, and nothing of them is written.
            let lane = |v: &[f64]| {
                <[f64; GROUP]>::try_from(v)
                    .unwrap_or_else(|_| std::array::from_fn(|l| v.get(l).copied().unwrap_or(0.0)))
            };
            let lens = <[u32; GROUP]>::try_from(&*len)
                .unwrap_or_else(|_| std::array::from_fn(|l| len.get(l).copied().unwrap_or(0)));
            let (e, p) = (lane(e), lane(p));
            // The paper's window of 10 with its size known, so that its
            // slots are read and moved without a check.
            let [e_ave, p_ave] = match (
                <&mut [f64; 10 * GROUP]>::try_from(&mut *es),
                <&mut [f64; 10 * GROUP]>::try_from(&mut *ps),
            ) {
                (Ok(es), Ok(ps)) => push_and_averages(simd, 10, es, ps, lens, e, p, self.weights),
                _ => push_and_averages(simd, w, es, ps, lens, e, p, self.weights),
            };
            for (l, f) in f.iter_mut().enumerate() {
                *f = fitness(e_ave[l], p_ave[l]);
            }
            for l in len.iter_mut() {
                *l = (*l + 1).min(w as u32);
            }
        }
    }
}

/// One group's push and eq (10)'s two averages, in the lanes of `simd`:
/// each lane's sum over the records that stay, oldest first (weights from
/// 1 at its oldest), then the new one, as the plain loop sums them; the
/// slots moved one place to the front as they are read, and the new
/// records written last. (A sum read after the push would load what the
/// push has just stored, and a load that spans two fresh stores waits for
/// both.)
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn push_and_averages<S: pulp::Simd>(
    simd: S,
    w: usize,
    energy: &mut [f64],
    payoff: &mut [f64],
    len: [u32; GROUP],
    e: [f64; GROUP],
    p: [f64; GROUP],
    weights: FitnessWeights,
) -> [[f64; GROUP]; 2] {
    // Records that stay (all but the oldest of a full window), and the
    // slot of the first that stays, per lane.
    let stay: [f64; GROUP] = len.map(|n| (n as usize).min(w - 1) as f64);
    let first: [f64; GROUP] = stay.map(|m| (w as f64) - m);
    let linear = matches!(weights, FitnessWeights::Linear);
    let k = |v: f64| simd.splat_f64s(v);
    let zero = k(0.0);
    let mut out = [[0.0; GROUP]; 2];
    let [e_out, p_out] = &mut out;
    let ((firsts, odd), (stays, _)) = (S::as_simd_f64s(&first), S::as_simd_f64s(&stay));
    // Every lane width pulp offers divides four.
    debug_assert!(odd.is_empty());
    let ((es, _), (ps, _)) = (S::as_simd_f64s(&e), S::as_simd_f64s(&p));
    let ((e_outs, _), (p_outs, _)) = (S::as_mut_simd_f64s(e_out), S::as_mut_simd_f64s(p_out));
    let outs = e_outs.iter_mut().zip(p_outs.iter_mut());
    let lanes = outs.zip(firsts).zip(stays).zip(es.iter().zip(ps));
    for (c, ((((e_out, p_out), &first), &stay), (&e, &p))) in lanes.enumerate() {
        let (mut we, mut wp) = (zero, zero);
        for s in 1..w {
            let row = s * GROUP;
            let (re, rp) = (lanes_of::<S>(energy, row)[c], lanes_of::<S>(payoff, row)[c]);
            // The k-th record that stays weighs k + 1 (1 for "uniform");
            // s is small, so its float is exact.
            let at = k(s as f64);
            let held = simd.greater_than_or_equal_f64s(at, first);
            let wk = if linear {
                simd.sub_f64s(simd.add_f64s(at, k(1.0)), first)
            } else {
                k(1.0)
            };
            we = simd.add_f64s(we, simd.select_f64s(held, simd.mul_f64s(wk, re), zero));
            wp = simd.add_f64s(wp, simd.select_f64s(held, simd.mul_f64s(wk, rp), zero));
            lanes_of_mut::<S>(energy, row - GROUP)[c] = re;
            lanes_of_mut::<S>(payoff, row - GROUP)[c] = rp;
        }
        // The new record weighs one more than the last that stays; the
        // weights' sum, n(n + 1)/2 or n, is an exact integer.
        let n = simd.add_f64s(stay, k(1.0));
        let (wk, sw) = if linear {
            (
                n,
                simd.mul_f64s(simd.mul_f64s(n, simd.add_f64s(n, k(1.0))), k(0.5)),
            )
        } else {
            (k(1.0), n)
        };
        we = simd.add_f64s(we, simd.mul_f64s(wk, e));
        wp = simd.add_f64s(wp, simd.mul_f64s(wk, p));
        let last = (w - 1) * GROUP;
        lanes_of_mut::<S>(energy, last)[c] = e;
        lanes_of_mut::<S>(payoff, last)[c] = p;
        (*e_out, *p_out) = (simd.div_f64s(we, sw), simd.div_f64s(wp, sw));
    }
    out
}

/// The row of four slots from `at`, in `S`'s lanes.
#[inline(always)]
fn lanes_of<S: pulp::Simd>(v: &[f64], at: usize) -> &[S::f64s] {
    S::as_simd_f64s(&v[at..at + GROUP]).0
}

/// [`lanes_of`], to write.
#[inline(always)]
fn lanes_of_mut<S: pulp::Simd>(v: &mut [f64], at: usize) -> &mut [S::f64s] {
    S::as_mut_simd_f64s(&mut v[at..at + GROUP]).0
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

/// The weight of the `k`-th oldest record (k = 0 is the oldest kept).
#[inline(always)]
fn weight(weights: FitnessWeights, k: usize) -> f64 {
    match weights {
        FitnessWeights::Linear => (k + 1) as f64,
        FitnessWeights::Uniform => 1.0,
    }
}

#[cfg(test)]
mod tests;
