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
        let mut c = Config::default();
        c.learning.e_high = self.e_high;
        c.learning.e_low = self.e_low;
        c.steering.g_sp = self.g_sp;
        c.learning.g_coldown = self.g_coldown;
        c
    }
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
    find_preset(name)
        .map(Preset::config)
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
            assert_eq!(c.agents.initial_energy, 100.0);
            assert_eq!(c.energy.e_max, 200.0);
            assert_eq!(c.learning.g_fpup, 0.40);
            assert_eq!(c.learning.g_colup, 0.50);
        }
        assert!(preset("4").is_err());
        assert_eq!(find_preset(" #Balanced").map(|p| p.name), Some("2"));
    }
}
