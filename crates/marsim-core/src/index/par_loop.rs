//! Parallel loops run in place when rayon would not split them. Not a
//! mechanism of the paper: it changes where a loop's work is handed out,
//! never what it computes or in which order.
//!
//! A loop over a small world's agents (the paper's 20) is one piece:
//! rayon's bridge then runs it on the calling thread, in order, after
//! asking for the pool's size, building a splitter and a consumer, and
//! calling itself once. [`for_each`] runs such a loop through the
//! producer's own sequential iterator, as the bridge ends up doing, without
//! the rest: about 80 instructions a loop (the bridge's and rayon's count
//! of a zip's length), four loops a step.
//!
//! A front end's loop over many worlds uses it too, from a thread outside
//! rayon's pool (Python's): with a pool of one worker, [`for_each`] with a
//! piece of all the items runs them on the calling thread rather than
//! handing them to a worker that must first wake up.

use rayon::iter::plumbing::{Producer, ProducerCallback};
use rayon::prelude::*;

/// `iter.with_min_len(min_len).for_each(f)` for an `iter` of `len` items:
/// in place when it is too short for rayon to split (fewer than twice
/// `min_len` items, at least one), else through rayon. The same calls of
/// `f`, in the same order on one thread, either way. The caller says the
/// length (checked in debug builds; a wrong one would change only where
/// the loop runs, never which items it visits): rayon's count of a zip of
/// several is a call of its own, about 23 instructions a loop.
#[inline]
pub fn for_each<I, F>(len: usize, iter: I, min_len: usize, f: F)
where
    I: IndexedParallelIterator,
    F: Fn(I::Item) + Sync + Send,
{
    debug_assert_eq!(len, iter.len());
    let min_len = min_len.max(1);
    if len / 2 < min_len {
        iter.with_producer(InPlace(f));
    } else {
        iter.with_min_len(min_len).for_each(f);
    }
}

/// Runs a producer's items through `F` in order, on the calling thread.
struct InPlace<F>(F);

impl<T, F: Fn(T)> ProducerCallback<T> for InPlace<F> {
    type Output = ();

    #[inline]
    fn callback<P: Producer<Item = T>>(self, producer: P) {
        producer.into_iter().for_each(self.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    /// Every item once, in order, both in place and through rayon, at the
    /// edge between them and on two threads.
    #[test]
    fn every_item_once_in_order_either_way() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        for (n, min_len) in [
            (0, 4),
            (1, 1),
            (7, 4),
            (8, 4),
            (9, 4),
            (1000, 1),
            (1000, 600),
        ] {
            let mut v: Vec<usize> = vec![0; n];
            pool.install(|| {
                for_each(n, v.par_iter_mut().enumerate(), min_len, |(i, x)| {
                    *x += i + 1
                })
            });
            assert!(
                v.iter().enumerate().all(|(i, &x)| x == i + 1),
                "n {n}, min {min_len}"
            );
            let seen = Mutex::new(Vec::new());
            let in_place = n / 2 < min_len;
            pool.install(|| {
                for_each(n, (0..n).into_par_iter(), min_len, |i| {
                    seen.lock()
                        .unwrap()
                        .push((i, rayon::current_thread_index()));
                })
            });
            let seen = seen.into_inner().unwrap();
            if in_place {
                let order: Vec<usize> = seen.iter().map(|s| s.0).collect();
                assert_eq!(order, (0..n).collect::<Vec<_>>(), "n {n}, min {min_len}");
                assert!(seen.iter().all(|s| s.1 == seen[0].1), "one thread");
            } else {
                let mut all: Vec<usize> = seen.iter().map(|s| s.0).collect();
                all.sort_unstable();
                assert_eq!(all, (0..n).collect::<Vec<_>>(), "n {n}, min {min_len}");
            }
        }
    }
}
