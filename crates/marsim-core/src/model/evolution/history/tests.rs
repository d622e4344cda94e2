//! The tests of [`super::History`]: eq (10) as the plain loop gives it,
//! and the records as a plain queue keeps them.

use super::*;
use proptest::prelude::*;
use std::collections::VecDeque;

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

/// The plain model of the records: a queue per agent, and eq (10)
/// summed oldest first.
struct Plain {
    window: usize,
    records: Vec<VecDeque<(f64, f64)>>,
}

impl Plain {
    fn push(&mut self, i: usize, e: f64, p: f64) {
        let q = &mut self.records[i];
        if q.len() == self.window {
            q.pop_front();
        }
        q.push_back((e, p));
    }

    fn fitness(&self, i: usize, weights: FitnessWeights) -> f64 {
        let q = &self.records[i];
        if q.is_empty() {
            return 0.0;
        }
        let (mut we, mut wp, mut sw) = (0.0, 0.0, 0.0);
        for (k, &(e, p)) in q.iter().enumerate() {
            let wk = weight(weights, k);
            we += wk * e;
            wp += wk * p;
            sw += wk;
        }
        fitness(we / sw, wp / sw)
    }
}

proptest! {
    /// Agents four to a group, a last group part full, lives cut short
    /// and pushed alone (a death's restart), steps recorded in lanes:
    /// the records and the fitness are the plain queue's, to the bit,
    /// in both lane widths; a checkpoint's copy holds the same records,
    /// agent after agent, oldest first, then zeros.
    #[test]
    fn lanes_give_the_plain_fitness(
        n in 1usize..11,
        window in 1usize..13,
        steps in prop::collection::vec(
            (prop::collection::vec((-300.0f64..300.0, -50.0f64..50.0), 10), any::<prop::sample::Index>(), any::<bool>()),
            1..30,
        ),
        uniform in any::<bool>(),
        baseline in any::<bool>(),
    ) {
        crate::index::wide::force_baseline(baseline);
        let weights = if uniform { FitnessWeights::Uniform } else { FitnessWeights::Linear };
        let mut h = History::new(n, window);
        let mut plain = Plain { window, records: vec![VecDeque::new(); n] };
        for (records, dead, dies) in &steps {
            let (e, p): (Vec<f64>, Vec<f64>) = records[..n].iter().copied().unzip();
            let mut fit = vec![f64::NAN; n];
            h.record_all(&e, &p, weights, &mut fit);
            for i in 0..n {
                plain.push(i, e[i], p[i]);
                prop_assert_eq!(fit[i].to_bits(), plain.fitness(i, weights).to_bits(), "agent {}", i);
                prop_assert_eq!(h.fitness(i, weights).to_bits(), fit[i].to_bits());
            }
            if *dies {
                let i = dead.index(n);
                h.clear(i);
                h.push(i, 100.0, 0.0);
                plain.records[i].clear();
                plain.push(i, 100.0, 0.0);
            }
            for i in 0..n {
                prop_assert!(h.records(i).eq(plain.records[i].iter().copied()));
            }
        }
        crate::index::wide::force_baseline(false);
        let bytes = postcard::to_stdvec(&h).unwrap();
        let file: HistoryFile = postcard::from_bytes(&bytes).unwrap();
        for i in 0..n {
            let q = &plain.records[i];
            let slots: Vec<(f64, f64)> = (0..window).map(|k| (file.energy[i * window + k], file.payoff[i * window + k])).collect();
            let want: Vec<(f64, f64)> = q.iter().copied().chain(std::iter::repeat((0.0, 0.0))).take(window).collect();
            prop_assert_eq!(slots, want);
        }
        let back: History = postcard::from_bytes(&bytes).unwrap();
        prop_assert!(back.is_consistent());
        prop_assert_eq!(&back, &h);
        let kept: Vec<usize> = (0..n).step_by(2).collect();
        let sel = h.select(&kept);
        for (j, &i) in kept.iter().enumerate() {
            prop_assert!(sel.records(j).eq(h.records(i)));
        }
    }
}

#[test]
fn a_file_that_does_not_fit_is_refused() {
    // Too few energies; a record count beyond the window.
    for (energies, len) in [(5, vec![1, 2]), (6, vec![1, 4])] {
        let file = HistoryFile {
            window: 3,
            energy: vec![0.0; energies],
            payoff: vec![0.0; 6],
            len,
        };
        let h: History = postcard::from_bytes(&postcard::to_stdvec(&file).unwrap()).unwrap();
        assert!(!h.is_consistent());
    }
}
