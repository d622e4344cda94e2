//! The run's configuration: schema, Table 1 presets, TOML text and validation.
//!
//! One schema, validated in one place ([`Config::validate`]), printed by
//! `marsim config` and accepted back by `--config`.

mod error;
mod explain;
mod keys;
mod layout;
#[cfg(test)]
mod layout_file;
mod layouts;
mod presets;
mod schema;
mod text;
mod validate;
mod worlds;

pub use error::ConfigError;
pub use layouts::{LAYOUTS, Layout};
pub use presets::{
    PRESETS, Preset, find_preset, issue9_calibration, pre_calibration, preset, preset_on,
};
pub use schema::*;
pub use text::parse_toml;
pub use validate::limits;
pub use worlds::{NamedWorld, WORLDS, printed, world, world_names};
