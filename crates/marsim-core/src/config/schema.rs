//! The configuration schema: every constant of the model, grouped as in the paper.
//!
//! One struct per mechanism (sections 2–3 of the paper), serialised as TOML
//! tables with the same names. Every field has a default, the default being
//! initial condition #2 of Table 1 on our default field; `MODEL.md` gives each
//! one's unit and source. A partial file is completed from these defaults.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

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

/// Which sonar returns eq (1) steers away from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum WallSense {
    /// The nearest wall or obstacle seen by any sonar (the name "ΔS_wall").
    Walls,
    /// The nearest object of any kind, agents included (the text "El_min:
    /// Sonar number detected the nearest object").
    Objects,
}

/// Eq (1) and (2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct SteeringConfig {
    /// Steering gain G_s of eq (2), dimensionless.
    pub g_s: f64,
    /// Wall avoidance gain G_wall (Table 1: 5.0).
    pub g_wall: f64,
    /// Map search gain G_sp (Table 1: 0, 5 or 10).
    pub g_sp: f64,
    /// The factor r of eq (1), in radians.
    pub wall_r: f64,
    /// Which sonar returns eq (1) uses.
    pub wall_sense: WallSense,
    /// How ΔS_sp reads "the angle of a vector sum between the vector toward
    /// the center … and the vector of the locomotive direction".
    pub sp_angle: SpAngle,
}

/// How ΔS_sp reads section 2.2's vector sum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpAngle {
    /// Both vectors of unit length: the sum bisects them, ΔS_sp = α/2.
    UnitSum,
    /// The displacement to the target (its length the distance) plus the
    /// velocity (its length the speed), as printed: near α when far away.
    VectorSum,
    /// The whole angle α from the heading to the target.
    Full,
}

impl Default for SteeringConfig {
    fn default() -> Self {
        Self {
            g_s: 0.26,
            g_wall: 5.0,
            g_sp: 5.0,
            wall_r: 2.9,
            wall_sense: WallSense::Objects,
            sp_angle: SpAngle::VectorSum,
        }
    }
}

/// The simplified fuzzy rule base for collision avoidance (Figure 3, lost).
///
/// Distance terms are triangles peaking at `distance_peaks` (in units of
/// D_c), with shoulders at both ends. Direction terms are triangles on the
/// circle peaking at `direction_peaks_deg` (bearing of the nearest agent,
/// positive to the left). `rules[d][k]` is the singleton turn, in degrees
/// (positive = left), for distance term `d` and direction term `k`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct CollisionConfig {
    /// Radius D_c of the dangerous area, in field units (centre distance).
    pub danger_radius: f64,
    /// How far an agent perceives the nearest other agent, in field units.
    pub perception_range: f64,
    /// Peaks of the distance terms (near, middle, far), in units of D_c.
    pub distance_peaks: Vec<f64>,
    /// Peaks of the direction terms (right, front, left, behind), in degrees.
    pub direction_peaks_deg: Vec<f64>,
    /// Consequent turn per (distance term, direction term), in degrees.
    pub rules: Vec<Vec<f64>>,
    /// Which agent ΔS_col reacts to.
    pub nearest: NearestAgent,
}

/// Which agent the fuzzy rules of ΔS_col take as "the nearest agent".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum NearestAgent {
    /// The nearest within `collision.perception_range`; none beyond.
    InRange,
    /// The nearest at any distance ("the distance and direction between
    /// itself and the nearest agent"); eqs (5) and (9) still act only
    /// within 2·D_c.
    AnyDistance,
}

impl Default for CollisionConfig {
    fn default() -> Self {
        Self {
            danger_radius: 4.9,
            perception_range: 10.0,
            distance_peaks: vec![0.0, 1.0, 2.0],
            direction_peaks_deg: vec![-90.0, 0.0, 90.0, 180.0],
            rules: vec![
                vec![45.0, -60.0, -45.0, 0.0],
                vec![20.0, -30.0, -20.0, 0.0],
                vec![10.0, -15.0, -10.0, 0.0],
            ],
            nearest: NearestAgent::InRange,
        }
    }
}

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
        let g = super::layouts::default_geometry();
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
            restart: Restart::StartRegion,
            fitness_window: 10,
            fitness_weights: FitnessWeights::Uniform,
        }
    }
}

/// What the map search steers to in the chosen area.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpTarget {
    /// Always the centre of the area, as section 2.2 reads (default).
    Centre,
    /// The centre from outside; inside, the nearest unsearched point.
    CentreThenNearest,
    /// The area's unsearched point nearest to the agent, from anywhere
    /// (section 3.2: "the nearest non-search area (Search Point)").
    Nearest,
    /// The unsearched point nearest to the agent on the whole map; the
    /// areas are not consulted.
    NearestAnywhere,
}

/// Which area the map search chooses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpArea {
    /// The area with the highest non-search rate, the same for every agent
    /// (the nearest centre on a tie), as section 2.2 reads.
    Highest,
    /// Per agent: the highest rate / (1 + d / (sp_distance_scale × area
    /// side)), d the distance to the area, so near agents take near work.
    Weighted,
}

/// Map creation (section 2.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct MapConfig {
    /// Length of wall each search point stands for, in field units.
    pub spacing: f64,
    /// Number of areas across the field (paper: 3).
    pub areas_x: usize,
    /// Number of areas up the field (paper: 3).
    pub areas_y: usize,
    /// What ΔS_sp steers to in the chosen area.
    pub sp_target: SpTarget,
    /// Which area ΔS_sp chooses.
    pub sp_area: SpArea,
    /// Distance scale of `sp_area = "weighted"`, in area sides.
    pub sp_distance_scale: f64,
}

impl Default for MapConfig {
    fn default() -> Self {
        Self {
            spacing: 1.5,
            areas_x: 3,
            areas_y: 3,
            sp_target: SpTarget::Centre,
            sp_area: SpArea::Highest,
            sp_distance_scale: 1.0,
        }
    }
}
