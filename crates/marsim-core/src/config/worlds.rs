//! Named worlds: the bases that Table 1's presets go on top of
//! ([`super::Preset::on`]). `default` is today's defaults (issue 27's
//! calibration); `printed` takes every key that has a reading in the form
//! that the printed equations and Table 1 give (issue 34; MODEL.md,
//! "Readings added since the paper"), and keeps the free parameters, on
//! which the text is silent, at the defaults; `issue9_calibration` and
//! `pre_calibration` are earlier defaults, kept reproducible.

use super::{
    ColRule, Config, ConfigError, FitnessWeights, FpRule, Restart, Selection, SpReward, WallSense,
    issue9_calibration, pre_calibration,
};

/// A named base configuration.
#[derive(Clone, Copy, Debug)]
pub struct NamedWorld {
    /// Its name, as `--world` takes it.
    pub name: &'static str,
    /// One line on what it is.
    pub summary: &'static str,
    /// Its configuration, before a preset.
    pub config: fn() -> Config,
}

/// Every named world, `default` first.
pub const WORLDS: [NamedWorld; 4] = [
    NamedWorld {
        name: "default",
        summary: "today's defaults: issue 27's calibration, its readings included",
        config: Config::default,
    },
    NamedWorld {
        name: "printed",
        summary: "every reading as the printed equations and Table 1 give it; free parameters as default",
        config: printed,
    },
    NamedWorld {
        name: "issue9_calibration",
        summary: "the defaults of issue 9's calibration, before issue 27",
        config: issue9_calibration,
    },
    NamedWorld {
        name: "pre_calibration",
        summary: "the defaults before issue 9's calibration",
        config: pre_calibration,
    },
];

/// The names of [`WORLDS`], for messages.
pub fn world_names() -> String {
    WORLDS.map(|w| w.name).join(", ")
}

/// The world called `name` (exactly, or any case).
pub fn world(name: &str) -> Result<Config, ConfigError> {
    let wanted = name.trim().to_ascii_lowercase();
    WORLDS
        .iter()
        .find(|w| w.name == wanted)
        .map(|w| (w.config)())
        .ok_or_else(|| ConfigError::Invalid {
            key: "world".into(),
            value: name.into(),
            allowed: world_names(),
        })
}

/// The printed world: today's defaults with each reading of MODEL.md's
/// table "Readings added since the paper" in its printed form. Where the
/// text disagrees with itself, the equation or the table decides:
/// - `agents.initial_energy` 100: Table 1's row "Energy 100" (against eq
///   (4)'s legend, "E_max: Initial self-energy");
/// - `steering.wall_sense = walls`: "ΔS_wall: Steering angle for avoiding
///   the nearest wall" (against eq (1)'s "El_min: … the nearest object");
/// - `energy.sp_reward = per_step`: eq (6), one reward "when an agent
///   succeeded the map creation";
/// - `learning.fp_rule = two_band` and `learning.col_rule = printed`: eqs
///   (8) and (9) as printed;
/// - `evolution.select = fitness`: eq (10), "the agent with the highest
///   fitness value" (against "the agent with the largest self-energy");
/// - `evolution.fitness_weights = linear`: eq (10)'s "weighting calculated
///   average";
/// - `evolution.restart = in_place`: the dead agent's "parameters … are
///   reset"; the text moves no body;
/// - `food.respawn_region` none: "a new food point appears in a random
///   place" (anywhere on its tile).
///
/// Already printed in the defaults: eq (5)'s band (`energy.ca_reward`),
/// section 2.2's vector sum (`steering.sp_angle`) toward "the center in a
/// area with the highest non-search rate" (`map.sp_target`, `map.sp_area`),
/// and the echo marks (`sonar.marks`).
pub fn printed() -> Config {
    let mut c = Config::default();
    c.agents.initial_energy = 100.0;
    c.steering.wall_sense = WallSense::Walls;
    c.energy.sp_reward = SpReward::PerStep;
    c.learning.fp_rule = FpRule::TwoBand;
    c.learning.col_rule = ColRule::Printed;
    c.evolution.select = Selection::Fitness;
    c.evolution.fitness_weights = FitnessWeights::Linear;
    c.evolution.restart = Restart::InPlace;
    c.food.respawn_region = None;
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_world_validates_and_is_found_by_its_name() {
        for w in WORLDS {
            let c = world(w.name).unwrap();
            c.validate().unwrap_or_else(|e| panic!("{}: {e}", w.name));
            assert_eq!(world(&w.name.to_uppercase()).unwrap(), c);
        }
        assert_eq!(world("default").unwrap(), Config::default());
    }

    #[test]
    fn an_unknown_world_names_the_key_the_value_and_the_choices() {
        let e = world("printd").unwrap_err().to_string();
        for part in [
            "world",
            "printd",
            "default, printed, issue9_calibration, pre_calibration",
        ] {
            assert!(e.contains(part), "{e}");
        }
    }

    #[test]
    fn the_printed_world_differs_from_the_defaults_in_its_readings_only() {
        let (p, d) = (printed(), Config::default());
        assert_eq!(p.agents.initial_energy, 100.0);
        assert_eq!(p.learning.fp_rule, FpRule::TwoBand);
        assert_eq!(p.evolution.restart, Restart::InPlace);
        assert_eq!(p.food.respawn_region, None);
        // The free parameters stay as they are.
        assert_eq!(
            (p.sonar.range, p.energy.loss_per_step),
            (d.sonar.range, d.energy.loss_per_step)
        );
        assert_eq!(
            (&p.field, &p.map, &p.collision),
            (&d.field, &d.map, &d.collision)
        );
    }
}
