//! Reading and writing the configuration as TOML, and `KEY=VALUE` overrides.
//!
//! Text in, text out: the caller does the file I/O. `to_toml` output is
//! accepted back by `from_toml` unchanged.

use serde::Deserialize;
use serde::de::DeserializeOwned;

use super::{Config, ConfigError};

impl Config {
    /// Parses a TOML document; missing keys take their defaults. Text that
    /// is not TOML, unknown keys and wrong types are errors: see
    /// [`parse_toml`]. Does not validate.
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        parse_toml(text)
    }

    /// The complete configuration as TOML. Fails only for values TOML
    /// cannot hold (a seed above `i64::MAX`), which validation rejects.
    pub fn to_toml(&self) -> Result<String, ConfigError> {
        toml::to_string(self).map_err(ConfigError::encode)
    }

    /// Sets the dotted `key` (e.g. `learning.e_low`) to `value`, written as
    /// TOML (`0.3`, `"band"`, `[1.0, 2.0]`); a bare word is taken as a string.
    /// Does not validate.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        // Two keys act on the whole layout (see `layouts`).
        let word = value.trim().trim_matches('"');
        match key {
            "field.layout" => return self.apply_layout(word),
            "field.scale" => {
                let s = word.parse::<f64>().map_err(|_| {
                    ConfigError::invalid(key, value, super::layouts::scale_allowed())
                })?;
                return self.set_scale(s);
            }
            _ => {}
        }
        if optional_key(key) && value.trim().is_empty() {
            self.food.respawn_region = None;
            return Ok(());
        }
        let mut root = toml::Value::try_from(&*self).map_err(ConfigError::encode)?;
        let parsed = parse_value(value);
        let slot = walk(&mut root, key, true)?;
        *slot = parsed;
        *self = from_value(root, Some(value))?;
        Ok(())
    }

    /// Applies `(key, value)` overrides as [`Config::set`] does, except that
    /// the keys that replace or rescale the whole layout (`field.layout`,
    /// then `field.scale`) go first, so the others refine the layout
    /// whatever order they were given in. Stops at the first error, with
    /// its index.
    pub fn set_all<'a>(
        &mut self,
        pairs: impl IntoIterator<Item = (&'a str, &'a str)>,
    ) -> Result<(), (usize, ConfigError)> {
        let mut pairs: Vec<(usize, (&str, &str))> = pairs.into_iter().enumerate().collect();
        pairs.sort_by_key(|(_, (k, _))| layout_rank(k));
        for (i, (k, v)) in pairs {
            self.set(k, v).map_err(|e| (i, e))?;
        }
        Ok(())
    }

    /// The value at the dotted `key`, written as TOML (`0.3`, `"band"`);
    /// an unset optional key (`food.respawn_region`) reads as `""`.
    pub fn get(&self, key: &str) -> Result<String, ConfigError> {
        if key == "field.layout" {
            return Ok(format!("\"{}\"", self.layout_name().unwrap_or("custom")));
        }
        let mut root = toml::Value::try_from(self).map_err(ConfigError::encode)?;
        if optional_key(key) && self.food.respawn_region.is_none() {
            return Ok(String::new());
        }
        Ok(walk(&mut root, key, false)?.to_string())
    }
}

/// 0 for `field.layout`, 1 for `field.scale`, 2 for every other key.
fn layout_rank(key: &str) -> u8 {
    match key {
        "field.layout" => 0,
        "field.scale" => 1,
        _ => 2,
    }
}

/// Parses TOML text into `T` (a [`Config`], an events file, an experiment
/// file), with the errors a user can act on:
/// - text that is not TOML gives [`ConfigError::Syntax`], the parser's own
///   report with line, column and a caret under the fault;
/// - a wrong type, an unknown variant, an unknown or missing key gives
///   [`ConfigError::Invalid`] naming the key, the value and what is allowed.
pub fn parse_toml<T: DeserializeOwned>(text: &str) -> Result<T, ConfigError> {
    let root: toml::Table = text
        .parse()
        .map_err(|e: toml::de::Error| ConfigError::Syntax {
            message: e.to_string().trim_end().to_string(),
        })?;
    from_value(toml::Value::Table(root), None)
}

/// Deserialises `root`; `given` is the value as the user typed it (a
/// `--set`), shown instead of the TOML found at the failing key.
fn from_value<T: DeserializeOwned>(
    mut root: toml::Value,
    given: Option<&str>,
) -> Result<T, ConfigError> {
    serde_path_to_error::deserialize(root.clone()).map_err(|e| {
        let path = e.path().to_string();
        let message = e.inner().to_string();
        let (key, unknown_key) = error_key(&path, &message);
        if unknown_key {
            return unknown_in_table(&key, &message);
        }
        let value = match (given, unknown_key) {
            (_, true) => "(unknown key)".to_string(),
            (Some(v), false) => v.to_string(),
            (None, false) => walk(&mut root, &key, false)
                .map_or_else(|_| "(missing)".to_string(), |v| v.to_string()),
        };
        let allowed = range_of(&key, &message).unwrap_or_else(|| allowed(&message));
        ConfigError::invalid(key, value, allowed)
    })
}

/// The dotted key a serde error is about, and whether it is a key the
/// schema does not have.
fn error_key(path: &str, message: &str) -> (String, bool) {
    let path = if path == "." { "" } else { path };
    let named = |prefix: &str| {
        let rest = message.strip_prefix(prefix)?;
        Some(rest.split('`').next().unwrap_or(rest).to_string())
    };
    let join = |field: String| {
        let last = path.rsplit('.').next().unwrap_or(path);
        if last == field {
            path.to_string()
        } else if path.is_empty() {
            field
        } else {
            format!("{path}.{field}")
        }
    };
    if let Some(f) = named("unknown field `") {
        return (join(f), true);
    }
    if let Some(f) = named("missing field `") {
        return (join(f), false);
    }
    (path.to_string(), false)
}

/// For a number of the wrong type at a configuration key, the range that
/// validation allows there, so that `-1` and `0` get the same answer: the
/// default configuration with an out-of-range number of the right type put
/// at `key` is validated, and its error kept if it is about `key`. `None`
/// for keys validation does not bound (or that are not configuration keys).
fn range_of(key: &str, message: &str) -> Option<String> {
    let sentinel = match expected(&first_line(message))? {
        "usize" | "u64" | "u32" | "u16" | "u8" => toml::Value::Integer(i64::MAX),
        "f64" | "f32" => toml::Value::Float(f64::NAN),
        _ => return None,
    };
    let mut root = toml::Value::try_from(Config::default()).ok()?;
    *walk(&mut root, key, false).ok()? = sentinel;
    let broken: Config = root.try_into().ok()?;
    match broken.validate() {
        Err(ConfigError::Invalid {
            key: k, allowed, ..
        }) if k == key => Some(allowed),
        _ => None,
    }
}

/// What serde's one-line `message` says was expected ("usize"), without
/// the place toml appends ("usize in `agents.count`").
fn expected(message: &str) -> Option<&str> {
    let e = message.rsplit_once("expected ")?.1;
    Some(e.split(" in `").next().unwrap_or(e))
}

/// What serde expected, in the words of the range errors.
fn allowed(message: &str) -> String {
    let message = first_line(message);
    if message.starts_with("missing field") {
        return "a value: this key has no default".into();
    }
    if message.contains("untagged enum") {
        return "one of the forms in the documentation".into();
    }
    match expected(&message).unwrap_or(&message) {
        "usize" | "u64" | "u32" | "u16" | "u8" => "a whole number, 0 or more".into(),
        "i64" | "i32" => "a whole number".into(),
        "f64" | "f32" => "a number".into(),
        "a boolean" => "true or false".into(),
        "a sequence" => "a list, e.g. [1.0, 2.0]".into(),
        "a string" => "a string in quotes".into(),
        e if e.starts_with("one of ") || e.starts_with('`') => {
            // serde writes "`a`", "`a` or `b`", or "one of `a`, `b`, `c`".
            let names = e
                .trim_start_matches("one of ")
                .replace("` or `", "`, `")
                .replace('`', "\"");
            format!("one of {names}")
        }
        e if e.starts_with("an array of length ") => {
            format!(
                "a list of {} numbers",
                e.trim_start_matches("an array of length ")
            )
        }
        e if e.starts_with("struct ") || e == "a map" => "a table".into(),
        e => e.to_string(),
    }
}

/// The value at `key` inside `root`; with `create`, an optional key that is
/// unset is made (for `set` to fill).
fn walk<'a>(
    root: &'a mut toml::Value,
    key: &str,
    create: bool,
) -> Result<&'a mut toml::Value, ConfigError> {
    let mut slot = root;
    for part in key.split('.') {
        let (name, index) = split_index(part).ok_or_else(|| unknown(key))?;
        let table = slot.as_table_mut().ok_or_else(|| unknown(key))?;
        let may_create = create && optional_key(key);
        if !(table.contains_key(name) || may_create) {
            return Err(unknown(key));
        }
        slot = table.entry(name).or_insert(toml::Value::Boolean(false));
        for i in index {
            slot = slot
                .as_array_mut()
                .and_then(|a| a.get_mut(i))
                .ok_or_else(|| unknown(key))?;
        }
    }
    Ok(slot)
}

/// `name`, `name[i]` or `name[i][j]…` as the name and its indices; `None`
/// if malformed.
fn split_index(part: &str) -> Option<(&str, Vec<usize>)> {
    let Some((name, rest)) = part.split_once('[') else {
        return Some((part, Vec::new()));
    };
    let indices = rest
        .strip_suffix(']')?
        .split("][")
        .map(|i| i.parse().ok())
        .collect::<Option<Vec<usize>>>()?;
    Some((name, indices))
}

/// Keys that serialise to nothing while unset.
fn optional_key(key: &str) -> bool {
    key == "food.respawn_region"
}

fn unknown(key: &str) -> ConfigError {
    super::keys::unknown(key)
}

/// An unknown field of a file's table, from serde's "unknown field `x`,
/// expected one of `a`, `b`": the nearest of the table's own keys (the
/// file's schema, whatever it is: a configuration, an experiment, events).
fn unknown_in_table(key: &str, message: &str) -> ConfigError {
    let parent = key
        .rsplit_once('.')
        .map_or(String::new(), |(p, _)| format!("{p}."));
    let fields: Vec<String> = first_line(message)
        .split_once("`, expected ")
        .map(|(_, rest)| {
            rest.split('`')
                .skip(1)
                .step_by(2)
                .map(|f| format!("{parent}{f}"))
                .collect()
        })
        .unwrap_or_default();
    ConfigError::UnknownKey {
        key: key.to_string(),
        suggestion: super::keys::nearest_of(key, fields.iter().cloned()),
        allowed: if fields.is_empty() {
            "a key of this file's format".into()
        } else {
            format!("one of {}", fields.join(", "))
        },
    }
}

fn parse_value(value: &str) -> toml::Value {
    #[derive(Deserialize)]
    struct Wrap {
        v: toml::Value,
    }
    toml::from_str::<Wrap>(&format!("v = {value}"))
        .map(|w| w.v)
        .unwrap_or_else(|_| toml::Value::String(value.to_string()))
}

fn first_line(s: &str) -> String {
    s.lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_round_trip() {
        let c = crate::config::preset("3").unwrap();
        let back = Config::from_toml(&c.to_toml().unwrap()).unwrap();
        assert_eq!(back, c);
    }

    #[test]
    fn an_unset_respawn_region_survives_set_and_toml() {
        // A layout may respawn food in a region; one without (food anywhere)
        // must stay so through `set` and TOML, whatever the default.
        let mut c = Config::default();
        c.set("field.layout", "food_behind_walls").unwrap();
        assert!(c.food.respawn_region.is_some());
        c.set("field.layout", "corner_food").unwrap();
        assert!(c.food.respawn_region.is_none());
        c.set("food.energy", "300").unwrap();
        assert!(
            c.food.respawn_region.is_none(),
            "another key keeps it unset"
        );
        let back = Config::from_toml(&c.to_toml().unwrap()).unwrap();
        assert_eq!(back, c);
    }

    #[test]
    fn partial_file_takes_defaults() {
        let c = Config::from_toml("[learning]\ne_low = 0.3\n").unwrap();
        assert_eq!(c.learning.e_low, 0.3);
        assert_eq!(c.agents, Config::default().agents);
    }

    #[test]
    fn errors_name_the_key() {
        let e = Config::from_toml("[learning]\ne_lo = 0.3\n").unwrap_err();
        assert!(e.to_string().contains("e_lo"), "{e}");
        let e = Config::from_toml("[agents]\ncount = \"many\"\n").unwrap_err();
        assert_eq!(e.key(), "agents.count");
    }

    #[test]
    fn set_overrides_and_rejects() {
        let mut c = crate::config::pre_calibration();
        c.set("learning.e_low", "0.3").unwrap();
        c.set("energy.ca_reward", "on_escape").unwrap();
        c.set(
            "food.respawn_region",
            "{ min = [1.0, 1.0], max = [5.0, 5.0] }",
        )
        .unwrap();
        assert_eq!(c.learning.e_low, 0.3);
        assert_eq!(c.energy.ca_reward, crate::config::CaReward::OnEscape);
        assert!(c.food.respawn_region.is_some());
        assert_eq!(
            c.set("learning.nope", "1").unwrap_err().key(),
            "learning.nope"
        );
        assert_eq!(
            c.set("agents.count", "-3").unwrap_err().key(),
            "agents.count"
        );
        assert!(c.set("energy.ca_reward", "sometimes").is_err());
        c.set(
            "field.obstacles[1].vertices",
            "[[1.0, 1.0], [3.0, 1.0], [2.0, 2.0]]",
        )
        .unwrap();
        assert_eq!(c.field.obstacles[1].vertices[2], [2.0, 2.0]);
        c.set("collision.rules[0][1]", "-50.0").unwrap();
        assert_eq!(c.collision.rules[0][1], -50.0);
        assert_eq!(c.get("collision.rules[0][1]").unwrap(), "-50.0");
        assert_eq!(c.get("energy.ca_reward").unwrap(), "\"on_escape\"");
        assert_eq!(
            crate::config::pre_calibration()
                .get("food.respawn_region")
                .unwrap(),
            ""
        );
        let mut unset = c.clone();
        unset.set("food.respawn_region", "").unwrap();
        assert!(
            unset.food.respawn_region.is_none(),
            "\"\" unsets, as get reads it"
        );
        assert_eq!(c.get("learning.nope").unwrap_err().key(), "learning.nope");
        assert_eq!(
            c.set("field.obstacles[9].vertices", "[]")
                .unwrap_err()
                .key(),
            "field.obstacles[9].vertices"
        );
    }
}
