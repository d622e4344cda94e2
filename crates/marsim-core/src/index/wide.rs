//! Which vector lanes the hot kernels run in: AVX2's four `f64` lanes where
//! the CPU has them, else one lane at a time (pulp's scalar path, which the
//! browser's wasm build runs too). Not a rule of the paper, and never what a
//! kernel computes: a kernel is one `#[inline(always)]` body dispatched by
//! [`pulp`], with plain adds, multiplies, divisions, square roots and
//! comparisons (Rust never fuses them into a multiply–add), so it gives the
//! same IEEE bits in any lane width. The tests run each kernel both ways
//! and compare the bits.

use std::sync::atomic::{AtomicBool, Ordering};

/// Set by [`force_baseline`]: run the baseline kernels even on AVX2.
static BASELINE: AtomicBool = AtomicBool::new(false);

/// The lanes to dispatch a kernel to: the widest the CPU has (detected
/// once, then cached loads), or the baseline under [`force_baseline`].
#[inline]
pub(crate) fn arch() -> pulp::Arch {
    if BASELINE.load(Ordering::Relaxed) {
        pulp::Arch::Scalar
    } else {
        pulp::Arch::new()
    }
}

/// Runs the baseline kernels from now on (`true`) or the widest the CPU
/// has (`false`), for the tests that compare the two.
#[cfg(test)]
pub(crate) fn force_baseline(on: bool) {
    BASELINE.store(on, Ordering::Relaxed);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::World;

    /// The paper's world, stepped with the baseline kernels and with the
    /// widest this CPU has, ends in the same bits. (Where the widest is the
    /// baseline, both runs take it, and the test says so.)
    #[test]
    fn lanes_change_no_bit() {
        if matches!(pulp::Arch::new(), pulp::Arch::Scalar) {
            eprintln!(
                "lanes_change_no_bit: this CPU has no wider lanes; both runs take the baseline"
            );
        }
        let run = |baseline: bool| {
            force_baseline(baseline);
            let mut w = World::new(crate::config::preset("2").unwrap()).unwrap();
            for _ in 0..300 {
                w.step();
            }
            force_baseline(false);
            w.digest()
        };
        assert_eq!(run(true), run(false));
    }
}
