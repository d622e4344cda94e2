//! Named field layouts (section 4.1: "some polygonal obstacles are set up in
//! a virtual field and agents and food points … are set up in the other
//! place"), kept as data files in `crates/marsim-core/layouts/`, and the
//! field's scale.
//!
//! A layout owns the field's size, obstacles and start region and the food's
//! positions and respawn region. `--set field.layout=NAME` writes them into
//! the configuration, which then prints and reruns as plain geometry;
//! `field.scale` multiplies every length the layout owns, so a field can
//! grow against fixed sonars, speeds and radii. The two commute.

use std::sync::OnceLock;

use serde::Deserialize;

use super::{Config, ConfigError, FieldConfig, Obstacle, Rect, parse_toml};

/// One named layout.
#[derive(Clone, Copy, Debug)]
pub struct Layout {
    /// Its name, for `field.layout`.
    pub name: &'static str,
    /// What it is, in one line.
    pub summary: &'static str,
    text: &'static str,
}

/// The layout of the default configuration, chosen by the calibration of
/// issue 27 (docs/calibration/README.md).
pub const DEFAULT_LAYOUT: &str = "food_behind_walls";

/// The scale of the default configuration, chosen with it.
pub const DEFAULT_SCALE: f64 = 1.1;

/// Every layout.
pub const LAYOUTS: [Layout; 4] = [
    Layout {
        name: "corner_food",
        summary: "five obstacles; start lower left, food upper right (issue 9's default, at scale 2.2)",
        text: include_str!("../../layouts/corner_food.toml"),
    },
    Layout {
        name: "large_obstacles",
        summary: "the five obstacles grown, corridors narrowed",
        text: include_str!("../../layouts/large_obstacles.toml"),
    },
    Layout {
        name: "food_near_start",
        summary: "food beside the start region, reappearing only there",
        text: include_str!("../../layouts/food_near_start.toml"),
    },
    Layout {
        name: "food_behind_walls",
        summary: "food in a walled pocket upper right, open by a corridor (the default, at scale 1.1)",
        text: include_str!("../../layouts/food_behind_walls.toml"),
    },
];

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Data {
    field: FieldData,
    food: FoodData,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FieldData {
    width: f64,
    height: f64,
    obstacles: Vec<Obstacle>,
    start_region: Rect,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FoodData {
    positions: Vec<[f64; 2]>,
    #[serde(default)]
    respawn_region: Option<Rect>,
}

/// Largest `field.scale`.
pub const MAX_SCALE: f64 = 100.0;

/// What `field.scale` allows, in words.
pub(super) fn scale_allowed() -> String {
    format!("a finite number > 0 and ≤ {MAX_SCALE}")
}

fn names() -> String {
    let n: Vec<String> = LAYOUTS.iter().map(|l| format!("\"{}\"", l.name)).collect();
    format!("one of {}", n.join(", "))
}

/// What a layout owns: the field (its scale set) and the food's positions
/// and respawn region.
#[derive(Clone)]
pub(super) struct Geometry {
    pub field: FieldConfig,
    pub food_positions: Vec<[f64; 2]>,
    pub respawn_region: Option<Rect>,
}

/// The geometry of layout `name` at scale `scale`.
fn geometry(name: &str, scale: f64) -> Result<Geometry, ConfigError> {
    let i = LAYOUTS
        .iter()
        .position(|l| l.name == name)
        .ok_or_else(|| ConfigError::invalid("field.layout", name, names()))?;
    let mut g = PARSED[i].get_or_init(|| parse(&LAYOUTS[i])).clone()?;
    g.scale(scale, 1.0);
    g.field.scale = scale;
    Ok(g)
}

/// Each built-in layout's geometry at scale 1, parsed once a process: every
/// `Config::default()` (which each `--set`, partial file and preset builds)
/// takes the default layout's, and parsing its TOML again cost about 2 M
/// instructions each time.
static PARSED: [OnceLock<Result<Geometry, ConfigError>>; LAYOUTS.len()] =
    [const { OnceLock::new() }; LAYOUTS.len()];

/// Layout `layout`'s data file as geometry at scale 1.
fn parse(layout: &Layout) -> Result<Geometry, ConfigError> {
    let d: Data = parse_toml(layout.text)?;
    Ok(Geometry {
        field: FieldConfig {
            width: d.field.width,
            height: d.field.height,
            scale: 1.0,
            obstacles: d.field.obstacles,
            start_region: d.field.start_region,
            tiles: [1, 1],
        },
        food_positions: d.food.positions,
        respawn_region: d.food.respawn_region,
    })
}

impl Geometry {
    /// Multiplies every length by `num / den` (as `x · num / den`, rounded
    /// to 10⁻⁹ u, so that 22 × 1.3 reads 28.6 and scaling back and forth
    /// returns the very coordinates).
    fn scale(&mut self, num: f64, den: f64) {
        if num == den {
            return;
        }
        let k = |x: f64| (x * num / den * 1e9).round() / 1e9;
        let p = |v: &mut [f64; 2]| *v = [k(v[0]), k(v[1])];
        let f = &mut self.field;
        f.width = k(f.width);
        f.height = k(f.height);
        for o in &mut f.obstacles {
            o.vertices.iter_mut().for_each(p);
        }
        p(&mut f.start_region.min);
        p(&mut f.start_region.max);
        self.food_positions.iter_mut().for_each(p);
        if let Some(r) = &mut self.respawn_region {
            p(&mut r.min);
            p(&mut r.max);
        }
    }
}

/// The default field and food geometry: [`DEFAULT_LAYOUT`] at
/// [`DEFAULT_SCALE`]. The built-in layouts parse (a test checks it); were
/// one broken, the field would be empty rather than a panic.
pub(super) fn default_geometry() -> Geometry {
    geometry(DEFAULT_LAYOUT, DEFAULT_SCALE).unwrap_or_else(|_| Geometry {
        field: FieldConfig {
            width: 100.0,
            height: 100.0,
            scale: 1.0,
            obstacles: Vec::new(),
            start_region: Rect {
                min: [3.0, 3.0],
                max: [28.0, 28.0],
            },
            tiles: [1, 1],
        },
        food_positions: vec![[80.0, 80.0]],
        respawn_region: None,
    })
}

impl Config {
    /// Replaces the geometry with layout `name`, at the current
    /// `field.scale`.
    pub fn apply_layout(&mut self, name: &str) -> Result<(), ConfigError> {
        let g = geometry(name, self.field.scale)?;
        // A layout is one tile: the tiling stays.
        let tiles = self.field.tiles;
        self.field = g.field;
        self.field.tiles = tiles;
        self.food.positions = g.food_positions;
        self.food.respawn_region = g.respawn_region;
        Ok(())
    }

    /// Sets `field.scale` to `scale`, multiplying the layout's lengths by
    /// the ratio to the old scale.
    pub fn set_scale(&mut self, scale: f64) -> Result<(), ConfigError> {
        let ok = |s: f64| s.is_finite() && s > 0.0 && s <= MAX_SCALE;
        if !ok(scale) {
            return Err(ConfigError::invalid("field.scale", scale, scale_allowed()));
        }
        let old = self.field.scale;
        if !ok(old) {
            return Err(ConfigError::invalid(
                "field.scale",
                old,
                format!("{} (the scale in force)", scale_allowed()),
            ));
        }
        let mut g = Geometry {
            field: self.field.clone(),
            food_positions: std::mem::take(&mut self.food.positions),
            respawn_region: self.food.respawn_region.take(),
        };
        g.scale(scale, old);
        self.field = g.field;
        self.food.positions = g.food_positions;
        self.food.respawn_region = g.respawn_region;
        self.field.scale = scale;
        Ok(())
    }

    /// The layout whose geometry this is at the current scale, if any.
    pub fn layout_name(&self) -> Option<&'static str> {
        LAYOUTS.iter().map(|l| l.name).find(|name| {
            let mut c = self.clone();
            c.apply_layout(name).is_ok() && c.field == self.field && c.food == self.food
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_field_is_a_named_layout_at_the_default_scale() {
        for l in LAYOUTS {
            let parsed: Result<Data, _> = parse_toml(l.text);
            assert!(parsed.is_ok(), "{}: {:?}", l.name, parsed.err());
        }
        let c = Config::default();
        assert_eq!(c.layout_name(), Some(DEFAULT_LAYOUT));
        assert_eq!(c.field.scale, DEFAULT_SCALE);
        let mut again = c.clone();
        again.apply_layout(DEFAULT_LAYOUT).unwrap();
        assert_eq!(again, c);
        // Scaled coordinates read as written: 22 × 1.1 = 24.2, 58 × 1.1 = 63.8.
        assert_eq!(c.field.obstacles[0].vertices[0], [24.2, 63.8]);
    }

    #[test]
    fn every_layout_is_valid_under_every_preset_and_named_back() {
        for l in LAYOUTS {
            for p in crate::config::PRESETS {
                let mut c = p.config();
                c.set("field.layout", l.name).unwrap();
                c.validate().unwrap_or_else(|e| panic!("{}: {e}", l.name));
                assert_eq!(c.layout_name(), Some(l.name));
                assert_eq!(c.get("field.layout").unwrap(), format!("\"{}\"", l.name));
            }
        }
        let mut c = Config::default();
        c.field.obstacles.pop();
        assert_eq!(c.get("field.layout").unwrap(), "\"custom\"");
        let e = c.set("field.layout", "maze").unwrap_err();
        assert_eq!(e.key(), "field.layout");
        assert!(e.to_string().contains("\"food_near_start\""), "{e}");
    }

    #[test]
    fn scale_multiplies_the_layout_and_commutes_with_it() {
        let mut a = Config::default();
        a.set("field.scale", "1").unwrap();
        a.set("field.scale", "3").unwrap();
        a.set("field.layout", "food_near_start").unwrap();
        let mut b = Config::default();
        b.set("field.scale", "1").unwrap();
        b.set("field.layout", "food_near_start").unwrap();
        b.set("field.scale", "3").unwrap();
        assert_eq!(a, b);
        assert_eq!(a.field.width, 300.0);
        assert_eq!(a.field.obstacles[1].vertices[2], [210.0, 108.0]);
        assert_eq!(a.food.respawn_region.unwrap().max, [120.0, 120.0]);
        assert_eq!(
            a.sonar.range,
            Config::default().sonar.range,
            "sensors keep their size"
        );
        a.validate().unwrap();
        assert_eq!(a.layout_name(), Some("food_near_start"));
        a.set("field.scale", "1").unwrap();
        let mut one = Config::default();
        one.set("field.scale", "1").unwrap();
        one.set("field.layout", "food_near_start").unwrap();
        assert_eq!(a.field, one.field, "scaling back is exact");
        assert_eq!(a.set("field.scale", "0").unwrap_err().key(), "field.scale");
    }
}
