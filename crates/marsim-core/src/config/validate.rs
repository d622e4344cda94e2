//! Validation of a whole configuration, in one place, before any run: the
//! numbers here, the field's geometry in `layout`.
//!
//! Each check names the key, the value and the allowed range. The limits keep
//! a run within memory and time: see [`limits`].

use super::{Config, ConfigError};

mod fuzzy;

/// The largest inputs accepted, chosen so that one run fits in a few GiB.
pub mod limits {
    /// Largest field side, in field units.
    pub const FIELD_SIDE: f64 = 1.0e5;
    /// Most agents in one run.
    pub const AGENTS: usize = 1_000_000;
    /// Most steps in one run.
    pub const STEPS: u64 = 100_000_000;
    /// Most agent-steps (agents × steps) in one run: about a day of compute.
    pub const AGENT_STEPS: f64 = 1.0e11;
    /// Most obstacles.
    pub const OBSTACLES: usize = 1_000;
    /// Most vertices of all obstacles together.
    pub const VERTICES: usize = 10_000;
    /// Most food points.
    pub const FOOD_POINTS: usize = 100_000;
    /// Most search points on all walls together.
    pub const SEARCH_POINTS: f64 = 1.0e7;
    /// Most fuzzy terms per input.
    pub const FUZZY_TERMS: usize = 16;
    /// Largest energy-like quantity.
    pub const ENERGY: f64 = 1.0e9;
    /// Largest gain.
    pub const GAIN: f64 = 1.0e6;
    /// Most map areas per axis, over the whole field (tiles included).
    pub const AREAS: usize = 1_024;
    /// Most tiles of the layout (`field.tiles`), in all.
    pub const TILES: usize = 100_000;
    /// Longest fitness window, in steps.
    pub const FITNESS_WINDOW: usize = 1_000;
    /// Most fitness records kept (agents × window), about 1.6 GB.
    pub const HISTORY_RECORDS: f64 = 1.0e8;
    /// Largest seed: TOML integers are signed 64-bit.
    pub const SEED: u64 = i64::MAX as u64;
}

/// The upper end of a range: a constant, or a bound that comes from other
/// keys, which the message then names with its value.
#[derive(Clone, Debug)]
struct Hi {
    value: f64,
    from: Option<String>,
}

impl From<f64> for Hi {
    fn from(value: f64) -> Self {
        Self { value, from: None }
    }
}

impl Hi {
    /// The bound `value`, which is `from` (e.g. `learning.g_fpmax`).
    fn from_key(from: &str, value: f64) -> Self {
        Self {
            value,
            from: Some(from.to_string()),
        }
    }
}

impl std::fmt::Display for Hi {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.from {
            Some(k) => write!(f, "{k} = {}", self.value),
            None => write!(f, "{}", self.value),
        }
    }
}

/// A number check: finite and within `[lo, hi]`, ends open as asked.
fn num(
    key: &str,
    v: f64,
    lo: f64,
    lo_open: bool,
    hi: impl Into<Hi>,
    hi_open: bool,
) -> Result<(), ConfigError> {
    let hi = hi.into();
    let ok = v.is_finite()
        && (if lo_open { v > lo } else { v >= lo })
        && (if hi_open { v < hi.value } else { v <= hi.value });
    if ok {
        return Ok(());
    }
    let l = if lo_open { ">" } else { "≥" };
    let h = if hi_open { "<" } else { "≤" };
    Err(ConfigError::invalid(
        key,
        v,
        format!("a finite number {l} {lo} and {h} {hi}"),
    ))
}

fn positive(key: &str, v: f64, hi: impl Into<Hi>) -> Result<(), ConfigError> {
    num(key, v, 0.0, true, hi, false)
}

fn non_negative(key: &str, v: f64, hi: impl Into<Hi>) -> Result<(), ConfigError> {
    num(key, v, 0.0, false, hi, false)
}

pub(super) fn count(key: &str, v: usize, lo: usize, hi: usize) -> Result<(), ConfigError> {
    if (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            key,
            v,
            format!("a whole number from {lo} to {hi}"),
        ))
    }
}

impl Config {
    /// `field.tiles`: at least one tile each way, at most [`limits::TILES`]
    /// in all, and a whole field no wider than [`limits::FIELD_SIDE`].
    fn validate_tiles(&self) -> Result<(), ConfigError> {
        let f = &self.field;
        let [tx, ty] = f.tiles;
        let bad = |allowed: String| {
            ConfigError::invalid("field.tiles", format!("{:?}", f.tiles), allowed)
        };
        if tx == 0 || ty == 0 || tx.saturating_mul(ty) > limits::TILES {
            return Err(bad(format!(
                "[nx, ny], whole numbers from 1 with nx × ny ≤ {}",
                limits::TILES
            )));
        }
        let side = limits::FIELD_SIDE;
        if tx as f64 * f.width > side || ty as f64 * f.height > side {
            return Err(bad(format!(
                "nx · field.width ≤ {side} and ny · field.height ≤ {side} \
                 (field.width = {}, field.height = {})",
                f.width, f.height
            )));
        }
        Ok(())
    }

    /// Checks every key; the first problem found is returned.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.validate_scalars()?;
        self.validate_fuzzy()?;
        self.validate_layout()
    }

    fn validate_scalars(&self) -> Result<(), ConfigError> {
        use limits::*;
        if self.run.seed > SEED {
            return Err(ConfigError::invalid(
                "run.seed",
                self.run.seed,
                format!("a whole number from 0 to {SEED}"),
            ));
        }
        if !(1..=STEPS).contains(&self.run.steps) {
            return Err(ConfigError::invalid(
                "run.steps",
                self.run.steps,
                format!("a whole number from 1 to {STEPS}"),
            ));
        }
        let f = &self.field;
        positive("field.width", f.width, FIELD_SIDE)?;
        positive("field.height", f.height, FIELD_SIDE)?;
        positive("field.scale", f.scale, super::layouts::MAX_SCALE)?;
        self.validate_tiles()?;
        let a = &self.agents;
        count("agents.count", a.count, 1, AGENTS)?;
        let agent_steps = a.count as f64 * self.run.steps as f64;
        if agent_steps > AGENT_STEPS {
            return Err(ConfigError::invalid(
                "run.steps",
                self.run.steps,
                format!("agents.count × run.steps ≤ {AGENT_STEPS:e} (here {agent_steps:e})"),
            ));
        }
        let side = f.width.min(f.height);
        let shorter = |div: f64| {
            Hi::from_key(
                &format!("min(field.width, field.height) / {div}"),
                side / div,
            )
        };
        positive("agents.radius", a.radius, shorter(4.0))?;
        positive("agents.speed", a.speed, shorter(2.0))?;
        let e = &self.energy;
        positive("energy.e_max", e.e_max, ENERGY)?;
        num(
            "agents.initial_energy",
            a.initial_energy,
            0.0,
            true,
            Hi::from_key("energy.e_max", e.e_max),
            false,
        )?;
        num(
            "sonar.beam_deg",
            self.sonar.beam_deg,
            0.0,
            true,
            90.0,
            false,
        )?;
        num(
            "sonar.mark_fraction",
            self.sonar.mark_fraction,
            0.0,
            true,
            1.0,
            false,
        )?;
        num(
            "sonar.spacing_deg",
            self.sonar.spacing_deg,
            0.0,
            true,
            45.0,
            false,
        )?;
        // Beyond the field's longer side a range sees nothing more.
        let longer = Hi::from_key("max(field.width, field.height)", f.width.max(f.height));
        positive("sonar.range", self.sonar.range, longer.clone())?;
        let s = &self.steering;
        non_negative("steering.g_s", s.g_s, GAIN)?;
        non_negative("steering.g_wall", s.g_wall, GAIN)?;
        non_negative("steering.g_sp", s.g_sp, GAIN)?;
        non_negative("steering.wall_r", s.wall_r, 100.0)?;
        let c = &self.collision;
        positive("collision.danger_radius", c.danger_radius, FIELD_SIDE)?;
        positive("collision.perception_range", c.perception_range, longer)?;
        // Eqs (5) and (9) act on the nearest agent out to 2·D_c.
        if c.perception_range < 2.0 * c.danger_radius {
            return Err(ConfigError::invalid(
                "collision.perception_range",
                c.perception_range,
                format!(
                    "at least 2 × collision.danger_radius = {}",
                    2.0 * c.danger_radius
                ),
            ));
        }
        non_negative("energy.loss_per_step", e.loss_per_step, ENERGY)?;
        non_negative("energy.g_p", e.g_p, GAIN)?;
        non_negative("energy.e_spmax", e.e_spmax, ENERGY)?;
        let fd = &self.food;
        positive("food.energy", fd.energy, ENERGY)?;
        non_negative("food.e_reumax", fd.e_reumax, ENERGY)?;
        non_negative("food.radius", fd.radius, shorter(4.0))?;
        let l = &self.learning;
        non_negative("learning.g_fpmax", l.g_fpmax, GAIN)?;
        non_negative("learning.g_colmax", l.g_colmax, GAIN)?;
        let g_fpmax = Hi::from_key("learning.g_fpmax", l.g_fpmax);
        non_negative("learning.g_fp", l.g_fp, g_fpmax)?;
        let g_colmax = Hi::from_key("learning.g_colmax", l.g_colmax);
        non_negative("learning.g_col", l.g_col, g_colmax)?;
        for (k, v) in [
            ("learning.g_fpup", l.g_fpup),
            ("learning.g_fpdown", l.g_fpdown),
            ("learning.g_colup", l.g_colup),
            ("learning.g_coldown", l.g_coldown),
        ] {
            non_negative(k, v, GAIN)?;
        }
        num("learning.e_low", l.e_low, 0.0, false, 1.0, false)?;
        num("learning.e_high", l.e_high, 0.0, false, 1.0, false)?;
        if l.e_low > l.e_high {
            return Err(ConfigError::invalid(
                "learning.e_low",
                l.e_low,
                format!("at most learning.e_high = {}", l.e_high),
            ));
        }
        count(
            "evolution.fitness_window",
            self.evolution.fitness_window,
            1,
            FITNESS_WINDOW,
        )?;
        let records = a.count as f64 * self.evolution.fitness_window as f64;
        if records > HISTORY_RECORDS {
            return Err(ConfigError::invalid(
                "evolution.fitness_window",
                self.evolution.fitness_window,
                format!(
                    "agents.count × evolution.fitness_window ≤ {HISTORY_RECORDS:e} (here {records:e})"
                ),
            ));
        }
        let m = &self.map;
        positive("map.spacing", m.spacing, FIELD_SIDE)?;
        let [tx, ty] = self.field.tiles;
        for (axis, areas, tiles) in [("x", m.areas_x, tx), ("y", m.areas_y, ty)] {
            if !(1..=AREAS / tiles).contains(&areas) {
                let i = usize::from(axis == "y");
                return Err(ConfigError::invalid(
                    format!("map.areas_{axis}"),
                    areas,
                    format!(
                        "a whole number from 1 to {} (map.areas_{axis} × field.tiles[{i}] ≤ {AREAS}, field.tiles = {:?})",
                        AREAS / tiles,
                        self.field.tiles
                    ),
                ));
            }
        }
        positive("map.sp_distance_scale", m.sp_distance_scale, GAIN)?;
        Ok(())
    }
}

/// The key of the first problem `validate` finds (for tests).
#[cfg(test)]
pub(super) fn key_of(c: &Config) -> String {
    c.validate().unwrap_err().key().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_presets_are_valid() {
        for p in crate::config::PRESETS {
            p.config().validate().unwrap();
        }
    }

    type Break = fn(&mut Config);

    /// The error of the default configuration broken by `f`.
    fn broken(f: Break) -> ConfigError {
        let mut c = crate::config::pre_calibration();
        f(&mut c);
        c.validate().unwrap_err()
    }

    #[test]
    fn rejects_bad_scalars_naming_the_key() {
        let cases: [(Break, &str); 15] = [
            (|c| c.sonar.beam_deg = 0.0, "sonar.beam_deg"),
            (|c| c.sonar.mark_fraction = 1.5, "sonar.mark_fraction"),
            (
                |c| c.map.sp_distance_scale = f64::NAN,
                "map.sp_distance_scale",
            ),
            (|c| c.field.scale = 0.0, "field.scale"),
            (|c| c.agents.count = 0, "agents.count"),
            (|c| c.field.width = f64::NAN, "field.width"),
            (|c| c.energy.g_p = f64::INFINITY, "energy.g_p"),
            (|c| c.run.steps = 0, "run.steps"),
            (
                |c| (c.agents.count, c.evolution.fitness_window) = (1_000_000, 1_000),
                "evolution.fitness_window",
            ),
            (
                |c| c.collision.perception_range = 1e5,
                "collision.perception_range",
            ),
            (
                |c| c.collision.danger_radius = 6.0,
                "collision.perception_range",
            ),
            (|c| c.learning.e_low = 0.97, "learning.e_low"),
            (|c| c.agents.count = 1_000_000_000_000, "agents.count"),
            (
                |c| (c.agents.count, c.run.steps) = (1_000_000, 10_000_000),
                "run.steps",
            ),
            (|c| c.field.width = 1e12, "field.width"),
        ];
        for (break_it, key) in cases {
            assert_eq!(broken(break_it).key(), key);
        }
        // A bound that comes from another key names that key and its value.
        let cross: [(Break, &str, &str); 4] = [
            (
                |c| c.learning.g_fpmax = 0.0,
                "learning.g_fp",
                "learning.g_fpmax = 0",
            ),
            (
                |c| c.learning.g_colmax = 0.0,
                "learning.g_col",
                "learning.g_colmax = 0",
            ),
            (
                |c| c.energy.e_max = 50.0,
                "agents.initial_energy",
                "energy.e_max = 50",
            ),
            (
                |c| c.sonar.range = 200.0,
                "sonar.range",
                "max(field.width, field.height) = 100",
            ),
        ];
        for (break_it, key, names) in cross {
            let e = broken(break_it);
            assert_eq!(e.key(), key, "{e}");
            assert!(e.to_string().contains(names), "{e}");
        }
        // The message names the limit, too.
        let mut c = crate::config::pre_calibration();
        c.field.width = 1e12;
        let msg = c.validate().unwrap_err().to_string();
        assert!(
            msg.contains("field.width") && msg.contains("100000"),
            "{msg}"
        );
    }
}
