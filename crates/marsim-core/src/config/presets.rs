//! The three initial conditions of Table 1 as named presets.
//!
//! Section 4.2 of the paper: #1 favours individual behaviour (G_sp = 0), #2
//! balances individual and cooperative behaviour, #3 favours map creation.
//! Everything Table 1 does not list comes from the defaults of the schema.

use super::{Config, ConfigError};

/// A named initial condition.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Preset {
    /// The paper's number: "1", "2" or "3".
    pub name: &'static str,
    /// A descriptive alias.
    pub alias: &'static str,
    /// One line on what it is.
    pub summary: &'static str,
    /// E_high of Table 1 (fraction of E_max).
    pub e_high: f64,
    /// E_low of Table 1 (fraction of E_max).
    pub e_low: f64,
    /// G_sp of Table 1.
    pub g_sp: f64,
    /// G_coldown of Table 1.
    pub g_coldown: f64,
}

/// Table 1's three columns. The rows they share (20 agents, energy 100,
/// E_max 200, G_fp 5/10, G_col 5/10, G_wall 5, G_fpup 0.40, G_fpdown 0.02,
/// G_colup 0.50) are the schema's defaults.
pub const PRESETS: [Preset; 3] = [
    Preset {
        name: "1",
        alias: "individual",
        summary: "individual behaviour first: no map search (G_sp = 0)",
        e_high: 0.95,
        e_low: 0.25,
        g_sp: 0.0,
        g_coldown: 0.20,
    },
    Preset {
        name: "2",
        alias: "balanced",
        summary: "balanced individual and cooperative behaviour (G_sp = 5)",
        e_high: 0.95,
        e_low: 0.35,
        g_sp: 5.0,
        g_coldown: 0.20,
    },
    Preset {
        name: "3",
        alias: "cooperative",
        summary: "too much map creation: G_sp = 10, low E_low and G_coldown",
        e_high: 0.80,
        e_low: 0.15,
        g_sp: 10.0,
        g_coldown: 0.05,
    },
];

impl Preset {
    /// The full configuration of this initial condition.
    pub fn config(&self) -> Config {
        self.on(Config::default())
    }

    /// This initial condition's Table 1 values on top of `base`.
    pub fn on(&self, base: Config) -> Config {
        let mut c = base;
        c.learning.e_high = self.e_high;
        c.learning.e_low = self.e_low;
        c.steering.g_sp = self.g_sp;
        c.learning.g_coldown = self.g_coldown;
        c
    }
}

/// The defaults as they were before the calibration of issue 9: the
/// `corner_food` field at scale 1, echo-marking sonars of range 10, and the
/// readings and constants the grid sweeps of issue 4 chose (the first part
/// of docs/calibration/README.md). The model's unit tests lay their
/// hand-computed cases out on this world, and the calibration compares
/// against it.
pub fn pre_calibration() -> Config {
    use super::{CaReward, FpRule, Restart, SpTarget};
    // Issue 9's world, with the keys that its search changed as they were.
    let mut c = issue9_calibration();
    c.field.scale = 1.0;
    c.apply_layout("corner_food")
        .unwrap_or_else(|_| c.field = super::FieldConfig::default());
    c.agents.speed = 1.0;
    c.sonar.range = 10.0;
    c.sonar.mark_fraction = 1.0;
    c.steering.g_s = 1.0;
    c.steering.wall_r = std::f64::consts::PI;
    c.collision.danger_radius = 3.0;
    c.collision.rules[2] = vec![0.0; 4];
    c.energy.loss_per_step = 0.25;
    c.energy.g_p = 0.005;
    c.energy.ca_reward = CaReward::Band;
    c.energy.e_spmax = 2.0;
    c.food.energy = 400.0;
    c.food.e_reumax = 50.0;
    c.learning.fp_rule = FpRule::ThreeBand;
    c.evolution.restart = Restart::InPlace;
    c.map.spacing = 2.0;
    c.map.sp_target = SpTarget::Centre;
    c
}

/// The defaults that the calibration of issue 9 adopted (its trial 46,
/// rounded; docs/calibration/README.md), every key that search or issue
/// 27's searched set explicitly, so this world stays reproducible whatever
/// the defaults become. Under it the mechanisms idle: almost nobody dies
/// (issue 27). Table 1's presets go on top with [`Preset::on`].
pub fn issue9_calibration() -> Config {
    use super::{
        CaReward, ColRule, FitnessWeights, FpRule, NearestAgent, Restart, Selection, SonarMarks,
        SpAngle, SpArea, SpReward, SpTarget, WallSense,
    };
    let mut c = Config::default();
    c.field.scale = 2.2;
    c.apply_layout("corner_food")
        .unwrap_or_else(|_| c.field = super::FieldConfig::default());
    c.agents.speed = 1.1;
    c.agents.initial_energy = 100.0;
    c.sonar.range = 5.4;
    c.sonar.mark_fraction = 0.67;
    c.sonar.marks = SonarMarks::Echo;
    c.sonar.beam_deg = 7.5;
    c.steering.g_s = 1.3;
    c.steering.wall_r = 2.4;
    c.steering.sp_angle = SpAngle::UnitSum;
    c.steering.wall_sense = WallSense::Walls;
    c.collision.danger_radius = 4.5;
    c.collision.perception_range = 10.0;
    c.collision.nearest = NearestAgent::InRange;
    c.collision.rules[2] = vec![-20.0, 0.0, 20.0, 0.0];
    c.energy.loss_per_step = 0.074;
    c.energy.g_p = 0.0018;
    c.energy.ca_reward = CaReward::None;
    c.energy.e_spmax = 1.1;
    c.energy.sp_reward = SpReward::PerStep;
    c.food.energy = 3400.0;
    c.food.e_reumax = 45.0;
    c.learning.fp_rule = FpRule::TwoBand;
    c.learning.col_rule = ColRule::Printed;
    c.evolution.select = Selection::Fitness;
    c.evolution.fitness_weights = FitnessWeights::Linear;
    c.evolution.restart = Restart::StartRegion;
    c.map.spacing = 3.0;
    c.map.sp_target = SpTarget::Nearest;
    c.map.sp_area = SpArea::Highest;
    c.map.sp_distance_scale = 1.0;
    c
}

/// The preset called `name` (its number or its alias, any case, with or
/// without `#`), if there is one.
pub fn find_preset(name: &str) -> Option<&'static Preset> {
    let wanted = name.trim().trim_start_matches('#').to_ascii_lowercase();
    PRESETS
        .iter()
        .find(|p| p.name == wanted || p.alias == wanted)
}

/// The configuration of the preset called `name` (see [`find_preset`]).
pub fn preset(name: &str) -> Result<Config, ConfigError> {
    preset_on(name, Config::default())
}

/// The preset called `name` on top of `base` (a world of
/// [`super::WORLDS`], say).
pub fn preset_on(name: &str, base: Config) -> Result<Config, ConfigError> {
    find_preset(name)
        .map(|p| p.on(base))
        .ok_or_else(|| ConfigError::Invalid {
            key: "preset".into(),
            value: name.into(),
            allowed: "1, 2, 3, individual, balanced or cooperative".into(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_match_table_1() {
        let c1 = preset("1").unwrap();
        let c3 = preset("cooperative").unwrap();
        assert_eq!(c1.steering.g_sp, 0.0);
        assert_eq!(c1.learning.e_low, 0.25);
        assert_eq!(c3.learning.e_high, 0.80);
        assert_eq!(c3.learning.g_coldown, 0.05);
        assert_eq!(preset("#2").unwrap(), Config::default());
        for p in PRESETS {
            let c = p.config();
            assert_eq!(c.agents.count, 20);
            // Eq (4)'s legend, "E_max: Initial self-energy", since issue 27
            // (Table 1's "Energy" 100 under issue 9's calibration).
            assert_eq!(c.agents.initial_energy, c.energy.e_max);
            assert_eq!(p.on(issue9_calibration()).agents.initial_energy, 100.0);
            assert_eq!(c.energy.e_max, 200.0);
            assert_eq!(c.learning.g_fpup, 0.40);
            assert_eq!(c.learning.g_colup, 0.50);
        }
        assert!(preset("4").is_err());
        assert_eq!(find_preset(" #Balanced").map(|p| p.name), Some("2"));
    }
}
