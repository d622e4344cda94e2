//! A built-in layout's data file (`layouts/NAME.toml`, section 4.1's field
//! and food), as `build.rs` reads it to write the layouts' constants and
//! as a test reads it back to check them. Both include this one file: it
//! uses serde alone, nothing of the crate.

use serde::Deserialize;

/// One layout file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Data {
    pub field: FieldData,
    pub food: FoodData,
}

/// The file's `[field]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldData {
    pub width: f64,
    pub height: f64,
    pub obstacles: Vec<Obstacle>,
    pub start_region: Rect,
}

/// One `[[field.obstacles]]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    pub vertices: Vec<[f64; 2]>,
}

/// A rectangle, `{ min = [x, y], max = [x, y] }`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    pub min: [f64; 2],
    pub max: [f64; 2],
}

/// The file's `[food]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FoodData {
    pub positions: Vec<[f64; 2]>,
    #[serde(default)]
    pub respawn_region: Option<Rect>,
}
