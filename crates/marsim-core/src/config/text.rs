//! Reading and writing the configuration as TOML, and `KEY=VALUE` overrides.
//!
//! Text in, text out: the caller does the file I/O. `to_toml` output is
//! accepted back by `from_toml` unchanged.

use serde::Deserialize;

use super::{Config, ConfigError};

impl Config {
    /// Parses a TOML document; missing keys take their defaults, unknown keys
    /// and wrong types are errors that name the key. Does not validate.
    pub fn from_toml(text: &str) -> Result<Self, ConfigError> {
        let de = toml::Deserializer::new(text);
        serde_path_to_error::deserialize(de).map_err(|e| ConfigError::Parse {
            key: e.path().to_string(),
            message: first_line(&e.inner().to_string()),
        })
    }

    /// The complete configuration as TOML. Fails only for values TOML
    /// cannot hold (a seed above `i64::MAX`), which validation rejects.
    pub fn to_toml(&self) -> Result<String, ConfigError> {
        toml::to_string(self).map_err(|e| ConfigError::Parse {
            key: ".".into(),
            message: e.to_string(),
        })
    }

    /// Sets the dotted `key` (e.g. `learning.e_low`) to `value`, written as
    /// TOML (`0.3`, `"band"`, `[1.0, 2.0]`); a bare word is taken as a string.
    /// Does not validate.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ConfigError> {
        if optional_key(key) && value.trim().is_empty() {
            self.food.respawn_region = None;
            return Ok(());
        }
        let mut root = toml::Value::try_from(&*self).map_err(|e| ConfigError::Parse {
            key: key.into(),
            message: e.to_string(),
        })?;
        let parsed = parse_value(value);
        let slot = walk(&mut root, key, true)?;
        *slot = parsed;
        *self = serde_path_to_error::deserialize(root).map_err(|e| ConfigError::Parse {
            key: key.into(),
            message: format!("{value}: {}", first_line(&e.inner().to_string())),
        })?;
        Ok(())
    }

    /// The value at the dotted `key`, written as TOML (`0.3`, `"band"`);
    /// an unset optional key (`food.respawn_region`) reads as `""`.
    pub fn get(&self, key: &str) -> Result<String, ConfigError> {
        let mut root = toml::Value::try_from(self).map_err(|e| ConfigError::Parse {
            key: key.into(),
            message: e.to_string(),
        })?;
        if optional_key(key) && self.food.respawn_region.is_none() {
            return Ok(String::new());
        }
        Ok(walk(&mut root, key, false)?.to_string())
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
    ConfigError::invalid(key, "(unknown key)", "a key printed by `marsim config`")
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
        let mut c = Config::default();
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
        assert_eq!(Config::default().get("food.respawn_region").unwrap(), "");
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
