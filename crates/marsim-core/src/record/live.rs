//! Parameters changed while a simulation runs: the paper's slider knobs
//! (section 4.1, "can change almost parameters in the simulation in real
//! time"), as stamped, replayable events.
//!
//! A change is applied between steps: `step` is the number of steps done
//! when it took effect. Recorded at the window and replayed by `marsim run
//! --events FILE`, the same changes at the same steps give the same run to
//! the bit. Keys that shape the field, the population or the indexes (the
//! layout, the number of agents, the sonar range…) take effect only on a
//! restart; [`is_live`] tells which is which.

use serde::{Deserialize, Serialize};

use crate::config::ConfigError;

/// Keys (or whole sections) that can change while the simulation runs.
const LIVE: &[&str] = &[
    "agents.speed",
    "agents.initial_energy",
    "agents.on_block",
    "sonar.spacing_deg",
    "sonar.marks",
    "sonar.beam_deg",
    "sonar.mark_fraction",
    "steering.",
    "collision.",
    "energy.",
    "food.energy",
    "food.e_reumax",
    "food.radius",
    "food.respawn_region",
    "learning.",
    "evolution.select",
    "evolution.restart",
    "evolution.fitness_weights",
    "map.sp_target",
    "map.sp_area",
    "map.sp_distance_scale",
];

/// Whether `key` can change while the simulation runs (otherwise it takes
/// effect on a restart).
pub fn is_live(key: &str) -> bool {
    LIVE.iter().any(|k| {
        if k.ends_with('.') {
            key.starts_with(k)
        } else {
            key == *k || key.starts_with(&format!("{k}["))
        }
    })
}

/// One stamped change of a parameter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Change {
    /// Steps done when the change took effect (it acts from step `step + 1`).
    pub step: u64,
    /// The dotted config key.
    pub key: String,
    /// The value before, as TOML.
    pub old: String,
    /// The value after, as TOML.
    pub new: String,
}

/// The changes of a session, in the order they were made.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Changes {
    /// The changes; their steps never decrease.
    #[serde(default)]
    pub change: Vec<Change>,
}

impl Changes {
    /// Parses an events file (`[[change]]` tables) and checks its order and
    /// keys.
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let c: Self = crate::config::parse_toml(text)?;
        for (i, w) in c.change.windows(2).enumerate() {
            if w[1].step < w[0].step {
                return Err(ConfigError::invalid(
                    format!("change[{}].step", i + 1),
                    w[1].step,
                    format!("at least the step of the change before ({})", w[0].step),
                ));
            }
        }
        for (i, ch) in c.change.iter().enumerate() {
            if !is_live(&ch.key) {
                return Err(ConfigError::invalid(
                    format!("change[{i}].key"),
                    &ch.key,
                    "a key that can change while running (see `marsim config`; layout, counts and ranges need a restart)",
                ));
            }
        }
        Ok(c)
    }

    /// The events file text.
    pub fn to_toml(&self) -> Result<String, ConfigError> {
        toml::to_string(self).map_err(ConfigError::encode)
    }

    /// The changes due after exactly `step` steps.
    pub fn due(&self, step: u64) -> &[Change] {
        let from = self.change.partition_point(|c| c.step < step);
        let to = self.change.partition_point(|c| c.step <= step);
        &self.change[from..to]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::World;
    use crate::config::preset;

    #[test]
    fn live_and_restart_keys() {
        assert!(is_live("steering.g_sp"));
        assert!(is_live("learning.e_low"));
        assert!(is_live("collision.rules[0][1]"));
        assert!(is_live("food.respawn_region"));
        assert!(!is_live("agents.count"));
        assert!(!is_live("sonar.range"));
        assert!(!is_live("field.width"));
        assert!(!is_live("food.positions"));
        assert!(!is_live("food.energyx"));
        assert!(!is_live("evolution.fitness_window"));
    }

    #[test]
    fn a_live_change_moves_the_run_and_a_replay_repeats_it() {
        let cfg = preset("2").unwrap();
        let run = |changes: &Changes| {
            let mut w = World::new(cfg.clone()).unwrap();
            for _ in 0..80 {
                for c in changes.due(w.step_count()) {
                    w.set_live(&c.key, &c.new).unwrap();
                }
                w.step();
            }
            w.digest()
        };
        let mut w = World::new(cfg.clone()).unwrap();
        for _ in 0..30 {
            w.step();
        }
        let old = w.set_live("steering.g_sp", "9.5").unwrap();
        assert_eq!(old, "5.0");
        assert_eq!(w.config().steering.g_sp, 9.5);
        let changes = Changes {
            change: vec![Change {
                step: 30,
                key: "steering.g_sp".into(),
                old,
                new: "9.5".into(),
            }],
        };
        assert_eq!(changes.due(30).len(), 1);
        assert!(changes.due(29).is_empty() && changes.due(31).is_empty());
        let text = changes.to_toml().unwrap();
        let back = Changes::from_toml(&text).unwrap();
        assert_eq!(back, changes);
        assert_eq!(run(&back), run(&changes));
        assert_ne!(run(&back), run(&Changes::default()));
    }

    #[test]
    fn every_live_reading_changes_the_run() {
        // A live key the world ignored would be stamped and replayed for nothing.
        let base = crate::config::find_preset("3")
            .unwrap()
            .on(crate::config::pre_calibration());
        let digest = |key: &str, value: &str| {
            let mut w = World::new(base.clone()).unwrap();
            for _ in 0..40 {
                w.step();
            }
            if !key.is_empty() {
                w.set_live(key, value).unwrap();
            }
            for _ in 0..200 {
                w.step();
            }
            w.digest()
        };
        let unchanged = digest("", "");
        for (key, value) in [
            ("map.sp_target", "\"centre_then_nearest\""),
            ("steering.g_sp", "2.0"),
            ("agents.speed", "0.7"),
            ("collision.danger_radius", "2.0"),
            ("sonar.spacing_deg", "10.0"),
            ("energy.loss_per_step", "0.6"),
            ("learning.e_low", "0.3"),
        ] {
            assert_ne!(
                digest(key, value),
                unchanged,
                "{key} = {value} had no effect"
            );
        }
    }

    #[test]
    fn bad_changes_name_the_key() {
        let mut w = World::new(preset("1").unwrap()).unwrap();
        let before = w.config().clone();
        let e = w.set_live("agents.count", "40").unwrap_err();
        assert_eq!(e.key(), "agents.count");
        let e = w.set_live("learning.e_low", "1.5").unwrap_err();
        assert_eq!(e.key(), "learning.e_low");
        let e = w.set_live("collision.perception_range", "1.0").unwrap_err();
        assert_eq!(e.key(), "collision.perception_range");
        assert_eq!(
            w.config(),
            &before,
            "a refused change leaves the world as it was"
        );
        let e = Changes::from_toml(
            "[[change]]\nstep = 3\nkey = \"field.width\"\nold = \"1\"\nnew = \"2\"\n",
        )
        .unwrap_err();
        assert_eq!(e.key(), "change[0].key");
        let e = Changes::from_toml(
            "[[change]]\nstep = 3\nkey = \"energy.g_p\"\nold = \"1\"\nnew = \"2\"\n[[change]]\nstep = 1\nkey = \"energy.g_p\"\nold = \"1\"\nnew = \"2\"\n",
        )
        .unwrap_err();
        assert_eq!(e.key(), "change[1].step");
        assert_eq!(
            Changes::from_toml("[[change]]\nstep = -1\n")
                .unwrap_err()
                .key(),
            "change[0].step"
        );
    }
}
