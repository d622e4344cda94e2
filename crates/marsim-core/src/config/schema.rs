//! The configuration schema: every constant of the model, grouped as in the paper.
//!
//! One struct per mechanism (sections 2–3 of the paper), serialised as TOML
//! tables with the same names. Every field has a default, the default being
//! initial condition #2 of Table 1 on our default field; `MODEL.md` gives each
//! one's unit and source. A partial file is completed from these defaults.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

mod decide;
mod reward;

pub use decide::*;
pub use reward::*;

/// The whole configuration of one simulation run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Config {
    /// Seed and length of the run.
    pub run: RunConfig,
    /// The field: size, obstacles and the agents' start region.
    pub field: FieldConfig,
    /// The robots' bodies.
    pub agents: AgentConfig,
    /// The eight front sonars.
    pub sonar: SonarConfig,
    /// Eq (1) and (2): wall avoidance and the gain-weighted steering.
    pub steering: SteeringConfig,
    /// The fuzzy collision avoidance (Figure 3) and the dangerous area D_c.
    pub collision: CollisionConfig,
    /// Eqs (3)–(7): self-energy.
    pub energy: EnergyConfig,
    /// Food points and eq (4).
    pub food: FoodConfig,
    /// Eqs (8)–(9): online learning of the gains.
    pub learning: LearningConfig,
    /// Eq (10) and group evolution.
    pub evolution: EvolutionConfig,
    /// Map creation (section 2.2).
    pub map: MapConfig,
}

/// Seed and length of the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct RunConfig {
    /// Master seed of the run's random numbers.
    pub seed: u64,
    /// Number of steps ("generations" in the paper).
    pub steps: u64,
}

impl Default for RunConfig {
    fn default() -> Self {
        Self {
            seed: 1,
            steps: 3000,
        }
    }
}

/// An axis-aligned rectangle in field units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    /// Lower-left corner `[x, y]`.
    pub min: [f64; 2],
    /// Upper-right corner `[x, y]`.
    pub max: [f64; 2],
}

/// A polygonal obstacle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Its vertices `[x, y]` in order, convex or not; the last joins the first.
    pub vertices: Vec<[f64; 2]>,
}

/// The field of section 4.1: a rectangle with outer walls and obstacles.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct FieldConfig {
    /// Width of the field (x), in field units.
    pub width: f64,
    /// Height of the field (y), in field units.
    pub height: f64,
    /// The factor by which the layout's lengths (size, obstacles, start
    /// region, food) written here were multiplied. In a file it only
    /// records that; `--set field.scale=K` rescales the lengths to K, while
    /// sonars, speeds and radii keep their size. `--set field.layout=NAME`
    /// replaces the geometry with a named layout (`marsim presets` lists
    /// them).
    pub scale: f64,
    /// The polygonal obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Where the agents start.
    pub start_region: Rect,
    /// `[nx, ny]`: the layout above is one tile, repeated nx × ny times
    /// over a field nx·width × ny·height with outer walls only around the
    /// whole. Each tile has its obstacles, food points, start region (the
    /// agents are dealt to the tiles in runs of consecutive indices) and
    /// map areas. `[1, 1]` is the paper's single field.
    pub tiles: [usize; 2],
}

impl Default for FieldConfig {
    /// The field of [`super::layouts::DEFAULT_LAYOUT`] at
    /// [`super::layouts::DEFAULT_SCALE`] (the calibration's choice).
    fn default() -> Self {
        super::layouts::default_geometry().field
    }
}

/// The robots' bodies and their start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct AgentConfig {
    /// Number of agents (Table 1: 20).
    pub count: usize,
    /// Body radius, in field units.
    pub radius: f64,
    /// Distance moved per step, in field units per step.
    pub speed: f64,
    /// Self-energy at the start and after a death. The default, 200, is
    /// eq (4)'s legend "E_max: Initial self-energy (Maximum energy)";
    /// Table 1's row "Energy" gives 100 (search 27 chose; see MODEL.md).
    pub initial_energy: f64,
    /// What a blocked move does.
    pub on_block: OnBlock,
}

impl Default for AgentConfig {
    fn default() -> Self {
        Self {
            count: 20,
            radius: 1.0,
            speed: 1.4,
            initial_energy: 200.0,
            on_block: OnBlock::Slide,
        }
    }
}

/// What an agent does when its move would hit a wall or another agent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum OnBlock {
    /// Move along the obstacle instead: the part of the step toward it is
    /// removed, as a bumper-guided robot slides along a wall.
    Slide,
    /// Stay in place, only turning.
    Stop,
}

/// The eight front sonars (section 3.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct SonarConfig {
    /// Angle between neighbouring sonars, in degrees (paper: 15).
    pub spacing_deg: f64,
    /// Detection range S_lim, in field units.
    pub range: f64,
    /// What a sonar marks as searched (section 2.2: "when a agent sensed an
    /// non-search area").
    pub marks: SonarMarks,
    /// Half-width of each sonar's beam for `marks = "beam"`, in degrees;
    /// 7.5 (half the spacing) makes the eight beams tile the whole fan.
    pub beam_deg: f64,
    /// Points are marked only within this fraction of the range S_lim.
    pub mark_fraction: f64,
}

/// What a sonar marks as searched.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SonarMarks {
    /// The piece of wall each sonar's echo lands on: at most eight a step.
    Echo,
    /// Every unsearched point within `beam_deg` of a sonar's axis, in range
    /// and in line of sight (walls hide what lies behind them).
    Beam,
}

impl Default for SonarConfig {
    fn default() -> Self {
        Self {
            spacing_deg: 15.0,
            range: 9.6,
            marks: SonarMarks::Echo,
            beam_deg: 7.5,
            mark_fraction: 0.38,
        }
    }
}
