//! Named field layouts (section 4.1: "some polygonal obstacles are set up in
//! a virtual field and agents and food points … are set up in the other
//! place"), kept as data files in `crates/marsim-core/layouts/`, and the
//! field's scale. The files become constants at build time (`build.rs`),
//! so no run parses them.
//!
//! A layout owns the field's size, obstacles and start region and the food's
//! positions and respawn region. `--set field.layout=NAME` writes them into
//! the configuration, which then prints and reruns as plain geometry;
//! `field.scale` multiplies every length the layout owns, so a field can
//! grow against fixed sonars, speeds and radii. The two commute.

use super::{Config, ConfigError, FieldConfig, Obstacle, Rect};

/// One named layout.
#[derive(Clone, Copy, Debug)]
pub struct Layout {
    /// Its name, for `field.layout`.
    pub name: &'static str,
    /// What it is, in one line.
    pub summary: &'static str,
    data: &'static Built,
}

/// A layout's data file as constants (`build.rs` writes them, from
/// `layouts/NAME.toml`, into `built`).
#[derive(Debug)]
struct Built {
    width: f64,
    height: f64,
    obstacles: &'static [&'static [[f64; 2]]],
    start_region: Rect,
    food_positions: &'static [[f64; 2]],
    respawn_region: Option<Rect>,
}

mod built {
    use super::{Built, Rect};
    include!(concat!(env!("OUT_DIR"), "/layouts.rs"));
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
        data: &built::CORNER_FOOD,
    },
    Layout {
        name: "large_obstacles",
        summary: "the five obstacles grown, corridors narrowed",
        data: &built::LARGE_OBSTACLES,
    },
    Layout {
        name: "food_near_start",
        summary: "food beside the start region, reappearing only there",
        data: &built::FOOD_NEAR_START,
    },
    Layout {
        name: "food_behind_walls",
        summary: "food in a walled pocket upper right, open by a corridor (the default, at scale 1.1)",
        data: &built::FOOD_BEHIND_WALLS,
    },
];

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
    let mut g = LAYOUTS[i].data.geometry();
    g.scale(scale, 1.0);
    g.field.scale = scale;
    Ok(g)
}

impl Built {
    /// The layout's geometry at scale 1.
    fn geometry(&self) -> Geometry {
        Geometry {
            field: FieldConfig {
                width: self.width,
                height: self.height,
                scale: 1.0,
                obstacles: (self.obstacles.iter())
                    .map(|v| Obstacle {
                        vertices: v.to_vec(),
                    })
                    .collect(),
                start_region: self.start_region,
                tiles: [1, 1],
            },
            food_positions: self.food_positions.to_vec(),
            respawn_region: self.respawn_region,
        }
    }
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
/// [`DEFAULT_SCALE`]. Were [`DEFAULT_LAYOUT`] not among [`LAYOUTS`] (a
/// test checks it is), the field would be empty rather than a panic.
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
    use crate::config::layout_file::Data;

    /// build.rs's constants are their files, bit for bit: each file read
    /// back here gives its layout's geometry exactly; and every file is a
    /// layout.
    #[test]
    fn each_built_layout_is_its_data_file() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("layouts");
        let mut files: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        files.sort();
        let mut names: Vec<String> = LAYOUTS.iter().map(|l| format!("{}.toml", l.name)).collect();
        names.sort();
        assert_eq!(files, names, "the files in layouts/ and the layouts");
        for l in LAYOUTS {
            let text = std::fs::read_to_string(dir.join(format!("{}.toml", l.name))).unwrap();
            let d: Data = toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", l.name));
            let g = l.data.geometry();
            let f = &g.field;
            assert_eq!(
                (f.width, f.height),
                (d.field.width, d.field.height),
                "{}",
                l.name
            );
            let vertices =
                |o: &[Obstacle]| o.iter().map(|o| o.vertices.clone()).collect::<Vec<_>>();
            let read: Vec<_> = d
                .field
                .obstacles
                .iter()
                .map(|o| o.vertices.clone())
                .collect();
            assert_eq!(vertices(&f.obstacles), read, "{}", l.name);
            let rect = |r: &Rect| (r.min, r.max);
            let read_rect = |r: &crate::config::layout_file::Rect| (r.min, r.max);
            assert_eq!(
                rect(&f.start_region),
                read_rect(&d.field.start_region),
                "{}",
                l.name
            );
            assert_eq!(g.food_positions, d.food.positions, "{}", l.name);
            let respawn = d.food.respawn_region.as_ref().map(read_rect);
            assert_eq!(g.respawn_region.as_ref().map(rect), respawn, "{}", l.name);
            assert!(g.field.obstacles.len() >= 3, "{} has obstacles", l.name);
        }
    }

    #[test]
    fn the_default_field_is_a_named_layout_at_the_default_scale() {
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
