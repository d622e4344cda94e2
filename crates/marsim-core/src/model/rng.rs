//! Random numbers: one seeded, portable ChaCha8 stream per run, passed down
//! explicitly. No global or thread RNG exists anywhere in the model.
//!
//! A run's stream is ChaCha8 keyed by the master seed, on stream number =
//! the run's index, so run k of a sweep gets the same numbers whatever the
//! thread count or order in which runs execute.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The random number generator of the model.
pub type ModelRng = ChaCha8Rng;

/// The generator of run `run_index` under `master_seed`.
pub fn run_rng(master_seed: u64, run_index: u64) -> ModelRng {
    let mut rng = ChaCha8Rng::seed_from_u64(master_seed);
    rng.set_stream(run_index);
    rng
}

/// A 64-bit seed for run `run_index` under `master_seed`, for tools that
/// need a plain number (e.g. to print or to seed a single run). It is below
/// 2⁶³, so a TOML configuration (whose integers are signed) can hold it.
pub fn derive_seed(master_seed: u64, run_index: u64) -> u64 {
    use rand::RngCore;
    run_rng(master_seed, run_index).next_u64() >> 1
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngCore;

    #[test]
    fn streams_differ_and_repeat() {
        let a: Vec<u64> = (0..4).map(|_| run_rng(1, 0).next_u64()).collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        assert_ne!(run_rng(1, 0).next_u64(), run_rng(1, 1).next_u64());
        assert_ne!(run_rng(1, 0).next_u64(), run_rng(2, 0).next_u64());
        assert_ne!(derive_seed(1, 0), derive_seed(1, 1));
        assert!((0..64).all(|k| derive_seed(7, k) <= i64::MAX as u64));
    }
}
