//! The schema's tables for self-energy and what it drives (sections 3.3 and
//! 3.4): eqs (3)–(7)'s energy, the food points, eqs (8)–(9)'s learning and
//! eq (10)'s group evolution.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::Rect;

/// When eq (5) pays its reward for D_c < D_r < 2·D_c.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum CaReward {
    /// Every step the nearest agent is in the band, as the formula reads.
    Band,
    /// Only in the step the agent leaves the dangerous area into the band
    /// ("only when he could avoid the agent B out of the dangerous area").
    OnEscape,
    /// Never: punishment only.
    None,
}

/// How eq (6) counts a success of map creation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpReward {
    /// One reward of up to E_spmax per step in which new points were sensed.
    PerStep,
    /// Up to E_spmax for each newly sensed point, capped as eq (6).
    PerPoint,
}

/// Eqs (3)–(7).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct EnergyConfig {
    /// Maximum self-energy E_max (Table 1: 200).
    pub e_max: f64,
    /// ΔE_loss of eq (3), energy per step.
    pub loss_per_step: f64,
    /// Punishment/reward gain G_p of eq (5), dimensionless.
    pub g_p: f64,
    /// When eq (5) rewards.
    pub ca_reward: CaReward,
    /// Maximum map creation reward E_spmax of eq (6), energy.
    pub e_spmax: f64,
    /// How eq (6) counts.
    pub sp_reward: SpReward,
}

impl Default for EnergyConfig {
    fn default() -> Self {
        Self {
            e_max: 200.0,
            loss_per_step: 0.69,
            g_p: 0.0016,
            ca_reward: CaReward::Band,
            e_spmax: 0.71,
            sp_reward: SpReward::PerPoint,
        }
    }
}

/// Food points and eq (4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct FoodConfig {
    /// Initial food points `[x, y]`.
    pub positions: Vec<[f64; 2]>,
    /// Energy each food point holds when it appears.
    pub energy: f64,
    /// Maximum reward E_reumax of eq (4), energy.
    pub e_reumax: f64,
    /// Radius of a food point: an agent reaches it when the centre distance
    /// is at most the agent's radius plus this, in field units.
    pub radius: f64,
    /// Where an emptied food point reappears; absent means the whole field
    /// (also in a `[food]` table that leaves it out, so that a printed
    /// configuration without it reads back the same).
    #[serde(default)]
    pub respawn_region: Option<Rect>,
}

impl Default for FoodConfig {
    /// The food of the default layout, and the calibrated amounts.
    fn default() -> Self {
        let g = crate::config::layouts::default_geometry();
        Self {
            positions: g.food_positions,
            respawn_region: g.respawn_region,
            ..Self::without_layout()
        }
    }
}

impl FoodConfig {
    /// The default amounts, with no positions (a layout sets them).
    pub(super) fn without_layout() -> Self {
        Self {
            positions: Vec::new(),
            energy: 120.0,
            e_reumax: 46.0,
            radius: 1.0,
            respawn_region: None,
        }
    }
}

/// How eq (8) reads the thresholds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FpRule {
    /// Raise below E_low, lower at or above E_high, hold in between.
    ThreeBand,
    /// As printed: raise below E_low, lower at or above E_low.
    TwoBand,
}

/// Eqs (8) and (9): the learnt gains and their bounds (Table 1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct LearningConfig {
    /// Initial food point gain G_fp.
    pub g_fp: f64,
    /// Upper bound G_fpmax.
    pub g_fpmax: f64,
    /// Initial collision avoidance gain G_col.
    pub g_col: f64,
    /// Upper bound G_colmax.
    pub g_colmax: f64,
    /// G_fpup of eq (8), per step.
    pub g_fpup: f64,
    /// G_fpdown of eq (8), per step.
    pub g_fpdown: f64,
    /// G_colup of eq (9), per step.
    pub g_colup: f64,
    /// G_coldown of eq (9), per step.
    pub g_coldown: f64,
    /// E_low as a fraction of E_max.
    pub e_low: f64,
    /// E_high as a fraction of E_max.
    pub e_high: f64,
    /// How eq (8) reads the thresholds.
    pub fp_rule: FpRule,
    /// The signs of eq (9).
    pub col_rule: ColRule,
}

/// The signs of eq (9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum ColRule {
    /// As printed: G_col falls while a neighbour is inside D_c and rises
    /// while it is in the band D_c…2·D_c.
    Printed,
    /// Reversed: G_col rises by G_colup·(D_c − D_r)/D_c inside D_c and falls
    /// by G_coldown·(2·D_c − D_r)/D_c in the band, so danger strengthens
    /// avoidance.
    Reversed,
}

impl Default for LearningConfig {
    fn default() -> Self {
        Self {
            g_fp: 5.0,
            g_fpmax: 10.0,
            g_col: 5.0,
            g_colmax: 10.0,
            g_fpup: 0.40,
            g_fpdown: 0.02,
            g_colup: 0.50,
            g_coldown: 0.20,
            e_low: 0.35,
            e_high: 0.95,
            fp_rule: FpRule::ThreeBand,
            col_rule: ColRule::Reversed,
        }
    }
}

/// Whose parameters a dead agent takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Selection {
    /// The living agent with the highest fitness, eq (10) (section 3.4).
    Fitness,
    /// The living agent with the largest self-energy (the rule as first stated).
    Energy,
}

/// Where a dead agent restarts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Restart {
    /// Where it died: only its parameters change.
    InPlace,
    /// At a random free place in the start region.
    StartRegion,
    /// At a random free place anywhere in the field.
    Anywhere,
}

/// Weights of the averages in eq (10).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FitnessWeights {
    /// Weight k for the k-th oldest of the last n steps (newest weighs n).
    Linear,
    /// Equal weights.
    Uniform,
}

/// Eq (10) and group evolution (section 3.4).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct EvolutionConfig {
    /// Whose parameters a dead agent takes.
    pub select: Selection,
    /// Where a dead agent restarts.
    pub restart: Restart,
    /// Number of past steps averaged in eq (10) (paper: 10).
    pub fitness_window: usize,
    /// Weights of the averages in eq (10).
    pub fitness_weights: FitnessWeights,
}

impl Default for EvolutionConfig {
    fn default() -> Self {
        Self {
            select: Selection::Energy,
            // Printed forms since issue 34's backward elimination (neither
            // departure paid for itself on the test sets).
            restart: Restart::InPlace,
            fitness_window: 10,
            fitness_weights: FitnessWeights::Linear,
        }
    }
}
