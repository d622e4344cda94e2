//! The schema's tables for behaviour decision (section 3.2): eq (1)'s wall
//! sensing, eq (2)'s steering gains and ΔS_sp's reading, the fuzzy rules'
//! inputs, and the map search's choice of area and target (section 2.2).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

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
