//! The schema's dotted keys, as `marsim config` prints them, and for a
//! mistyped key the nearest of them ("did you mean"), by strsim's
//! Jaro–Winkler similarity.

use super::{Config, ConfigError};

/// Similarity from which a key is offered as the one meant.
const LIKE: f64 = 0.85;

/// Every key a `--set` or a file may name: the schema's leaves (an array,
/// such as `collision.rules`, is one key), in schema order, and the keys
/// that print as nothing while unset or stand for others
/// (`food.respawn_region`, `field.layout`).
pub fn all_keys() -> Vec<String> {
    let mut keys = Vec::new();
    if let Ok(toml::Value::Table(t)) = toml::Value::try_from(Config::default()) {
        leaves(&t, "", &mut keys);
    }
    for extra in ["field.layout", "food.respawn_region"] {
        if !keys.iter().any(|k| k == extra) {
            keys.push(extra.to_string());
        }
    }
    keys
}

fn leaves(table: &toml::Table, prefix: &str, out: &mut Vec<String>) {
    for (name, value) in table {
        let key = format!("{prefix}{name}");
        match value {
            toml::Value::Table(t) => leaves(t, &format!("{key}."), out),
            _ => out.push(key),
        }
    }
}

/// The one of `candidates` most like `key`, if one is alike enough. An
/// index such as `collision.rules[9]` is compared without it.
pub fn nearest_of(key: &str, candidates: impl IntoIterator<Item = String>) -> Option<String> {
    let bare = key.split('[').next().unwrap_or(key);
    candidates
        .into_iter()
        .map(|k| (strsim::jaro_winkler(bare, &k), k))
        .filter(|(s, _)| *s >= LIKE)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, k)| k)
}

/// The configuration key most like `key`, if one is alike enough.
pub fn nearest(key: &str) -> Option<String> {
    nearest_of(key, all_keys())
}

/// The error for a configuration key the schema does not have (a `--set`,
/// a window edit), with the nearest key.
pub fn unknown(key: &str) -> ConfigError {
    ConfigError::UnknownKey {
        key: key.to_string(),
        suggestion: nearest(key),
        allowed: "a key printed by `marsim config`".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_typo_names_the_key_meant() {
        let keys = all_keys();
        assert!(keys.iter().any(|k| k == "learning.e_low"));
        assert!(keys.iter().any(|k| k == "collision.rules"));
        assert!(!keys.iter().any(|k| k == "learning"), "tables are not keys");
        assert_eq!(
            unknown("learning.elow").to_string(),
            "unknown key `learning.elow`; did you mean `learning.e_low`?"
        );
        assert_eq!(
            nearest("energy.loss_per_stp").as_deref(),
            Some("energy.loss_per_step")
        );
        assert_eq!(
            unknown("zzz").to_string(),
            "unknown key `zzz` (allowed: a key printed by `marsim config`)"
        );
        assert_eq!(unknown("learning.elow").key(), "learning.elow");
    }
}
