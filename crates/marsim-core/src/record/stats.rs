//! What a step leaves behind (Figure 4, "record"): the group's statistics,
//! the map creation rate of section 2.2, and a digest of the whole state.

use sha2::{Digest, Sha256};

/// The group's statistics after one step.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepStats {
    /// Steps completed (1 after the first step).
    pub step: u64,
    /// Map creation rate = searched / total search points, in [0, 1].
    pub map_rate: f64,
    /// Mean self-energy.
    pub mean_energy: f64,
    /// Mean fitness, eq (10).
    pub mean_fitness: f64,
    /// Lowest fitness.
    pub min_fitness: f64,
    /// Highest fitness.
    pub max_fitness: f64,
    /// Mean food point gain.
    pub mean_g_fp: f64,
    /// Mean collision avoidance gain.
    pub mean_g_col: f64,
    /// Agents that died (and took a parent's gains) this step.
    pub deaths: u32,
    /// Blocked moves this step (walls plus agents).
    pub collisions: u32,
    /// Moves blocked by walls or obstacles.
    pub blocked_wall: u32,
    /// Moves blocked by other agents.
    pub blocked_agent: u32,
    /// Agents whose nearest neighbour was inside D_c (punished by eq (5)).
    pub in_danger: u32,
    /// Food point visits rewarded by eq (4).
    pub food_visits: u32,
    /// Search points newly searched this step.
    pub new_points: u32,
    /// Search points still unsearched after this step.
    pub unsearched_points: u32,
}

/// Column names of [`StepStats::row`], in order.
pub const STEP_COLUMNS: [&str; 16] = [
    "step",
    "map_rate",
    "mean_energy",
    "mean_fitness",
    "min_fitness",
    "max_fitness",
    "mean_g_fp",
    "mean_g_col",
    "deaths",
    "collisions",
    "blocked_wall",
    "blocked_agent",
    "in_danger",
    "food_visits",
    "new_points",
    "unsearched_points",
];

impl StepStats {
    /// The values in the order of [`STEP_COLUMNS`].
    pub fn row(&self) -> [f64; 16] {
        [
            self.step as f64,
            self.map_rate,
            self.mean_energy,
            self.mean_fitness,
            self.min_fitness,
            self.max_fitness,
            self.mean_g_fp,
            self.mean_g_col,
            self.deaths as f64,
            self.collisions as f64,
            self.blocked_wall as f64,
            self.blocked_agent as f64,
            self.in_danger as f64,
            self.food_visits as f64,
            self.new_points as f64,
            self.unsearched_points as f64,
        ]
    }
}

impl StepStats {
    /// One `timeseries.csv` line (no newline): the values of
    /// [`StepStats::row`] in shortest round-trip form, comma-separated.
    pub fn csv(&self) -> String {
        let mut line = String::with_capacity(160);
        for (k, v) in self.row().iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            line.push_str(&v.to_string());
        }
        line
    }
}

/// A SHA-256 of little-endian numbers, fed in a fixed order.
#[derive(Default)]
pub(crate) struct StateHasher(Sha256);

impl StateHasher {
    /// Feeds floats by their exact bits.
    pub(crate) fn floats(&mut self, xs: impl IntoIterator<Item = f64>) {
        for x in xs {
            self.0.update(x.to_bits().to_le_bytes());
        }
    }

    /// Feeds integers.
    pub(crate) fn ints(&mut self, xs: impl IntoIterator<Item = u64>) {
        for x in xs {
            self.0.update(x.to_le_bytes());
        }
    }

    /// The digest as lower-case hex.
    pub fn hex(self) -> String {
        self.0
            .finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect()
    }
}
