//! Which vector lanes the hot kernels run in: AVX2's four `f64` lanes where
//! the CPU has them, else one lane at a time (pulp's scalar path, which the
//! browser's wasm build runs too). Not a rule of the paper, and never what a
//! kernel computes: a kernel is one `#[inline(always)]` body dispatched by
//! [`pulp`], with plain adds, multiplies, divisions, square roots and
//! comparisons (Rust never fuses them into a multiply–add), so it gives the
//! same IEEE bits in any lane width. The tests run each kernel both ways
//! and compare the bits.
//!
//! The loops around the kernels are dispatched too, once per work item:
//! a work item's sensing (`world::sensing`), a group's moves and a task's
//! turns (`model::motion`) and a chunk of eq (10)'s records
//! (`model::evolution`).
//! Code compiled for AVX2 runs three-operand instructions and no run-time
//! check, and a kernel called with the loop's own `simd` token (`cast_in`,
//! `atan2_lanes_in`) inlines into it, with no call between. So everything
//! such a loop calls is `#[inline(always)]`: a function left out of line
//! runs the baseline's code (issue 33: 194.6 M → 180.6 M instructions for
//! the paper's run, with the turns' `sincos` dispatched per task too). The
//! baseline runs the same bodies with pulp's scalar token. Worse, a
//! `*_in` body left out of line with the AVX2 token calls each lane
//! operation (a closure passing the token on did that to the turns: 199.8 M);
//! `benchmarks/instructions.sh` would catch it.

#[cfg(test)]
use std::sync::atomic::{AtomicBool, Ordering};

/// Set by [`force_baseline`]: run the baseline kernels even on AVX2
/// (the tests' switch; other builds have none to read).
#[cfg(test)]
static BASELINE: AtomicBool = AtomicBool::new(false);

/// The lanes to dispatch a kernel to: the widest the CPU has (detected
/// once, then cached loads), or, in the tests, the baseline under
/// [`force_baseline`].
#[inline]
pub(crate) fn arch() -> pulp::Arch {
    #[cfg(test)]
    if BASELINE.load(Ordering::Relaxed) {
        return pulp::Arch::Scalar;
    }
    pulp::Arch::new()
}

/// Runs the baseline kernels from now on (`true`) or the widest the CPU
/// has (`false`), for the tests that compare the two.
#[cfg(test)]
pub(crate) fn force_baseline(on: bool) {
    BASELINE.store(on, Ordering::Relaxed);
}

/// `v` truncated toward zero, for a `v` the caller has clamped to
/// `[0, 2³¹)` (so no NaN): there Rust's saturating `as` and the processor's
/// bare conversion agree to the bit. On x86-64 the bare one is SSE2's
/// `cvttsd2si`, one instruction where `as` adds six for a NaN and the
/// bounds (issue 33: a grid's `cell_of` pays it twice a query); elsewhere,
/// as in the browser's wasm build, it is `as`.
#[inline(always)]
pub(crate) fn trunc_index(v: f64) -> usize {
    debug_assert!((0.0..2_147_483_648.0).contains(&v), "{v}");
    #[cfg(target_arch = "x86_64")]
    if let Some(sse2) = pulp::core_arch::x86::Sse2::try_new() {
        return sse2._mm_cvttsd_si32(sse2._mm_set_sd(v)) as u32 as usize;
    }
    v as u32 as usize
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

    /// The bare conversion truncates as `as` does over the clamped range:
    /// at zero, just below and at whole numbers, and at the top.
    #[test]
    fn the_bare_truncation_is_the_cast() {
        let top = 2_147_483_647.0_f64;
        let mut cases = vec![0.0, -0.0, f64::MIN_POSITIVE, 0.5, 1.0, top, top - 0.5];
        for k in [1.0_f64, 2.0, 3.0, 1e3, 65_536.0, 1e9] {
            cases.extend([k, k.next_down(), k.next_up(), k + 0.5]);
        }
        for v in cases {
            assert_eq!(trunc_index(v), v as u32 as usize, "{v}");
        }
    }
}
