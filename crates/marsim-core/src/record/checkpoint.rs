//! Checkpoints: a world's whole dynamic state at the end of a step, in a
//! versioned file that a later run resumes to the bit (Figure 4's loop,
//! taken up where it stopped).
//!
//! The file is, in order:
//!
//! | bytes | what |
//! |---|---|
//! | 8 | the magic `MARSIMCK` |
//! | 4 | the format version, little-endian ([`FORMAT`]) |
//! | 8 | the body's length in bytes, little-endian |
//! | n | the body: [`Body`] in postcard |
//! | 32 | SHA-256 of the body |
//!
//! The body carries the marsim version that wrote it, the configuration in
//! force (as TOML, live changes included) with its SHA-256, the step, the
//! state, and the run's [`Outcome`] so far, so that a resumed run reports
//! the whole run. What is derived from the state (the grids, the map's per-area
//! lists and counts) is rebuilt on resume, not stored.

use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::config::{Config, ConfigError};
use crate::model::agents::Agents;
use crate::model::food::{FoodId, FoodPoint};
use crate::model::rng::ModelRng;
use crate::record::outcome::Outcome;

/// The file's first bytes.
pub const MAGIC: [u8; 8] = *b"MARSIMCK";
/// The format this marsim writes and reads.
pub const FORMAT: u32 = 1;
/// Magic, format and length.
const HEADER: usize = 8 + 4 + 8;
const CHECKSUM: usize = 32;

/// Why a checkpoint cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// Not a marsim checkpoint at all.
    #[error("not a marsim checkpoint (it does not start with MARSIMCK)")]
    NotACheckpoint,
    /// Written by a newer marsim.
    #[error(
        "checkpoint format {found} is newer than this marsim reads (format {FORMAT}); use the marsim that wrote it"
    )]
    Newer {
        /// The file's format.
        found: u32,
    },
    /// Shorter than its header says.
    #[error("truncated: {got} bytes where the header announces {expected}")]
    Truncated {
        /// Bytes the header implies.
        expected: u64,
        /// Bytes there are.
        got: u64,
    },
    /// The body does not match its checksum.
    #[error("corrupted: the SHA-256 of its body does not match the checksum it carries")]
    Corrupted,
    /// The body does not decode, or does not fit its configuration.
    #[error("malformed: {0}")]
    Malformed(String),
    /// The configuration it carries is not valid here.
    #[error("its configuration is not valid: {0}")]
    Config(#[from] ConfigError),
}

/// The body of a checkpoint file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// The marsim version that wrote it.
    pub marsim_version: String,
    /// The configuration in force at `step`, as TOML.
    pub config: String,
    /// SHA-256 (hex) of `config`.
    pub config_sha256: String,
    /// Steps completed.
    pub step: u64,
    /// The model's state.
    pub state: State,
    /// The run's totals, milestones and last statistics up to `step`.
    pub outcome: Outcome,
}

/// What a world is at the end of a step, beyond its configuration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Steps completed.
    pub step: u64,
    /// Every agent, fitness histories included.
    pub agents: Agents,
    /// Which search points are searched, one bit each (point k is bit k % 64
    /// of word k / 64).
    pub searched: Vec<u64>,
    /// The food points, in order.
    pub food: Vec<FoodPoint>,
    /// The id the next respawned food point gets.
    pub next_food_id: FoodId,
    /// The RNG: its ChaCha8 key, stream and position in the stream.
    pub rng: RngState,
}

/// A ChaCha8 generator's whole state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RngState {
    /// The key.
    pub seed: [u8; 32],
    /// The stream number.
    pub stream: u64,
    /// The position in the stream, in 32-bit words.
    pub word_pos: u128,
}

impl RngState {
    /// The state of `rng`.
    pub fn of(rng: &ModelRng) -> Self {
        Self {
            seed: rng.get_seed(),
            stream: rng.get_stream(),
            word_pos: rng.get_word_pos(),
        }
    }

    /// A generator in this state.
    pub fn rng(&self) -> ModelRng {
        let mut rng = ModelRng::from_seed(self.seed);
        rng.set_stream(self.stream);
        rng.set_word_pos(self.word_pos);
        rng
    }
}

/// Packs flags into 64-bit words, flag k at bit k % 64 of word k / 64.
pub(crate) fn pack_bits(flags: &[bool]) -> Vec<u64> {
    let mut words = vec![0u64; flags.len().div_ceil(64)];
    for (k, _) in flags.iter().enumerate().filter(|(_, f)| **f) {
        words[k / 64] |= 1 << (k % 64);
    }
    words
}

/// The indices of the set bits below `n`, or `None` when `words` does not
/// hold exactly `n` flags.
pub(crate) fn set_bits(words: &[u64], n: usize) -> Option<Vec<u32>> {
    if words.len() != n.div_ceil(64) {
        return None;
    }
    let past = (0..words.len() * 64).skip(n);
    if past.clone().any(|k| words[k / 64] >> (k % 64) & 1 == 1) {
        return None;
    }
    Some(
        (0..n)
            .filter(|&k| words[k / 64] >> (k % 64) & 1 == 1)
            .map(|k| k as u32)
            .collect(),
    )
}

/// Checks that restored `agents` fit `cfg`: one entry per agent in every
/// array, histories of the configured window, parents that are agents,
/// finite positions, headings, energies and gains.
pub(crate) fn check_agents(cfg: &Config, a: &Agents) -> Result<(), CheckpointError> {
    let malformed = CheckpointError::Malformed;
    let n = cfg.agents.count;
    let lens = [
        a.pos.len(),
        a.heading.len(),
        a.facing.len(),
        a.energy.len(),
        a.g_fp.len(),
        a.g_col.len(),
        a.fitness.len(),
        a.last_food.len(),
        a.in_danger.len(),
        a.parent.len(),
        a.deaths.len(),
        a.history.len(),
    ];
    if lens.iter().any(|&l| l != n) {
        return Err(malformed(format!(
            "the state holds {lens:?} agents where agents.count is {n}"
        )));
    }
    if a.history.window() != cfg.evolution.fitness_window || !a.history.is_consistent() {
        return Err(malformed(format!(
            "the fitness histories do not fit evolution.fitness_window = {}",
            cfg.evolution.fitness_window
        )));
    }
    if a.parent.iter().flatten().any(|&p| p as usize >= n) {
        return Err(malformed("a parent is not an agent".into()));
    }
    let finite = a.pos.iter().all(|p| p.is_finite())
        && [&a.heading, &a.energy, &a.g_fp, &a.g_col]
            .iter()
            .all(|v| v.iter().all(|x| x.is_finite()));
    if !finite {
        return Err(malformed(
            "an agent's position, heading, energy or gain is not a finite number".into(),
        ));
    }
    Ok(())
}

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The checkpoint file of `state` under `cfg`, with the run's `outcome`.
pub fn encode(cfg: &Config, state: &State, outcome: &Outcome) -> Result<Vec<u8>, CheckpointError> {
    let config = cfg.to_toml()?;
    let body = Body {
        marsim_version: env!("CARGO_PKG_VERSION").to_string(),
        config_sha256: sha256_hex(config.as_bytes()),
        config,
        step: state.step,
        state: state.clone(),
        outcome: outcome.clone(),
    };
    let bytes =
        postcard::to_stdvec(&body).map_err(|e| CheckpointError::Malformed(e.to_string()))?;
    Ok(seal(&bytes))
}

/// A checkpoint file around encoded `body` bytes: the header (magic,
/// format, length) before them and their SHA-256 after.
pub fn seal(body: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER + body.len() + CHECKSUM);
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT.to_le_bytes());
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(body);
    out.extend_from_slice(&Sha256::digest(body));
    out
}

/// Reads a checkpoint file: header, checksum, body, and the configuration
/// it carries (validated). The state is checked against that configuration
/// by [`crate::World::resume`].
pub fn decode(file: &[u8]) -> Result<(Config, Body), CheckpointError> {
    if file.len() < MAGIC.len() || file[..MAGIC.len()] != MAGIC {
        return Err(CheckpointError::NotACheckpoint);
    }
    let word = |at: usize, n: usize| file.get(at..at + n);
    let (Some(format), Some(len)) = (word(8, 4), word(12, 8)) else {
        return Err(CheckpointError::Truncated {
            expected: HEADER as u64,
            got: file.len() as u64,
        });
    };
    let format = u32::from_le_bytes(format.try_into().unwrap_or_default());
    if format > FORMAT {
        return Err(CheckpointError::Newer { found: format });
    }
    if format != FORMAT {
        return Err(CheckpointError::Malformed(format!(
            "format {format} is not one this marsim reads (format {FORMAT})"
        )));
    }
    let len = u64::from_le_bytes(len.try_into().unwrap_or_default());
    let expected = (HEADER as u64 + CHECKSUM as u64).saturating_add(len);
    if (file.len() as u64) != expected {
        return Err(if (file.len() as u64) < expected {
            CheckpointError::Truncated {
                expected,
                got: file.len() as u64,
            }
        } else {
            CheckpointError::Malformed(format!(
                "{} bytes where the header announces {expected}",
                file.len()
            ))
        });
    }
    let body = &file[HEADER..file.len() - CHECKSUM];
    if Sha256::digest(body)[..] != file[file.len() - CHECKSUM..] {
        return Err(CheckpointError::Corrupted);
    }
    let body: Body = match postcard::take_from_bytes(body) {
        Ok((b, [])) => b,
        Ok(_) => return Err(CheckpointError::Malformed("bytes after the body".into())),
        Err(e) => return Err(CheckpointError::Malformed(e.to_string())),
    };
    if sha256_hex(body.config.as_bytes()) != body.config_sha256 {
        return Err(CheckpointError::Malformed(
            "the configuration does not match its SHA-256".into(),
        ));
    }
    if body.step != body.state.step {
        return Err(CheckpointError::Malformed(format!(
            "the header's step {} is not the state's {}",
            body.step, body.state.step
        )));
    }
    let cfg = Config::from_toml(&body.config)?;
    cfg.validate()?;
    Ok((cfg, body))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bits_pack_and_unpack() {
        let flags: Vec<bool> = (0..130).map(|k| k % 3 == 0 || k == 129).collect();
        let words = pack_bits(&flags);
        assert_eq!(words.len(), 3);
        assert_eq!(words[0] & 0b1001, 0b1001);
        let set = set_bits(&words, 130).unwrap();
        let want: Vec<u32> = (0..130u32).filter(|&k| flags[k as usize]).collect();
        assert_eq!(set, want);
        // A word short, or a bit past the end: refused.
        assert_eq!(set_bits(&words[..2], 130), None);
        assert_eq!(set_bits(&words, 129), None);
    }

    #[test]
    fn the_rng_resumes_where_it_stopped() {
        use rand::RngCore;
        let mut a = crate::model::rng::run_rng(9, 4);
        for _ in 0..77 {
            a.next_u32();
        }
        let mut b = RngState::of(&a).rng();
        let xs: Vec<u64> = (0..10).map(|_| a.next_u64()).collect();
        let ys: Vec<u64> = (0..10).map(|_| b.next_u64()).collect();
        assert_eq!(xs, ys);
    }
}
