//! What every key means, for `marsim config --explain` and `--schema`.
//!
//! The text is the schema's own doc comments (`schema.rs`), read through
//! schemars' JSON Schema of [`Config`], so the help a user reads and the
//! code's documentation are one text. `--explain` writes each key's text as
//! TOML comments above it; the file stays valid input for `--config`.

use std::collections::BTreeMap;

use serde_json::Value;

use super::{Config, ConfigError};

/// Width of a comment line, `# ` included.
const WIDTH: usize = 78;

const HEADER: &str = "\
# marsim configuration: every key, with what it means above it.
# `marsim run --config FILE` accepts this file as it is, and a partial file
# takes the defaults for what it omits. Units and the paper's source of each
# value: MODEL.md. Lengths are field units, times are steps.

";

impl Config {
    /// The JSON Schema (draft 2020-12) of the configuration file, with every
    /// key's description and default.
    pub fn json_schema() -> String {
        let schema = schemars::schema_for!(Config);
        serde_json::to_string_pretty(&schema).unwrap_or_default()
    }

    /// The complete configuration as TOML, each table and key preceded by
    /// its description as comments. Parses back to the same configuration.
    pub fn to_toml_explained(&self) -> Result<String, ConfigError> {
        let docs = key_docs();
        let mut out = String::from(HEADER);
        let mut table = String::new();
        for line in self.to_toml()?.lines() {
            if let Some(name) = table_header(line) {
                if name != table {
                    out.push_str(&comment(docs.get(&name)));
                }
                table = name;
            } else if let Some(key) = key_of_line(line) {
                let full = if table.is_empty() {
                    key.to_string()
                } else {
                    format!("{table}.{key}")
                };
                out.push_str(&comment(docs.get(&full)));
            }
            out.push_str(line);
            out.push('\n');
        }
        Ok(out)
    }
}

/// `[a.b]` or `[[a.b]]` as `a.b`.
fn table_header(line: &str) -> Option<String> {
    let inner = line.strip_prefix('[')?.strip_suffix(']')?;
    let inner = inner
        .strip_prefix('[')
        .and_then(|i| i.strip_suffix(']'))
        .unwrap_or(inner);
    Some(inner.trim().to_string())
}

/// The bare key of a `key = value` line that starts a key (not the
/// continuation of a multi-line value).
fn key_of_line(line: &str) -> Option<&str> {
    let (key, _) = line.split_once(" = ")?;
    let bare = !key.is_empty()
        && key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    bare.then_some(key)
}

/// `doc` as `# ` lines wrapped at [`WIDTH`]; nothing for no doc.
fn comment(doc: Option<&String>) -> String {
    let Some(doc) = doc else {
        return String::new();
    };
    // A doc comment's lines join into one paragraph; each choice of an
    // enum (a line starting with its quoted name) starts its own.
    // A blank line ends a paragraph too.
    let mut paras: Vec<String> = Vec::new();
    for l in doc.lines().map(str::trim) {
        match paras.last_mut() {
            _ if l.is_empty() => paras.push(String::new()),
            Some(p) if !l.starts_with('"') => {
                if !p.is_empty() {
                    p.push(' ');
                }
                p.push_str(l);
            }
            _ => paras.push(l.to_string()),
        }
    }
    let mut out = String::new();
    for para in paras.iter().filter(|p| !p.is_empty()) {
        let mut line = String::from("#");
        for word in para.split_whitespace() {
            if line.len() + 1 + word.len() > WIDTH && line.len() > 1 {
                out.push_str(&line);
                out.push('\n');
                line = String::from("#  ");
            }
            line.push(' ');
            line.push_str(word);
        }
        out.push_str(&line);
        out.push('\n');
    }
    out
}

/// Every dotted key (`learning.e_low`, `field.obstacles.vertices`) with its
/// description and, for a choice, the allowed values with theirs.
fn key_docs() -> BTreeMap<String, String> {
    let schema = serde_json::to_value(schemars::schema_for!(Config)).unwrap_or(Value::Null);
    let defs = schema.get("$defs").cloned().unwrap_or(Value::Null);
    let mut out = BTreeMap::new();
    collect(&schema, &defs, "", &mut out);
    out
}

fn collect(node: &Value, defs: &Value, path: &str, out: &mut BTreeMap<String, String>) {
    let target = resolve(node, defs);
    let target = match target.get("items") {
        Some(items) => resolve(items, defs),
        None => target,
    };
    let Some(props) = target.get("properties").and_then(Value::as_object) else {
        return;
    };
    for (name, prop) in props {
        let key = if path.is_empty() {
            name.clone()
        } else {
            format!("{path}.{name}")
        };
        let def = resolve(prop, defs);
        let mut doc = description(prop)
            .or_else(|| description(def))
            .unwrap_or_default()
            .to_string();
        doc.push_str(&choices(def));
        out.insert(key.clone(), doc);
        collect(prop, defs, &key, out);
    }
}

/// The schema a `$ref` (or an optional's `anyOf`) points to.
fn resolve<'a>(node: &'a Value, defs: &'a Value) -> &'a Value {
    if let Some(r) = node.get("$ref").and_then(Value::as_str) {
        let name = r.rsplit('/').next().unwrap_or_default();
        return defs.get(name).unwrap_or(node);
    }
    if let Some(first) = node.get("anyOf").and_then(Value::as_array).and_then(|a| {
        a.iter()
            .find(|v| v.get("type") != Some(&Value::from("null")))
    }) {
        return resolve(first, defs);
    }
    node
}

fn description(node: &Value) -> Option<&str> {
    node.get("description").and_then(Value::as_str)
}

/// The values of an enum, one line each with its description.
fn choices(def: &Value) -> String {
    let mut out = String::new();
    if let Some(variants) = def.get("oneOf").and_then(Value::as_array) {
        for v in variants {
            if let Some(name) = v.get("const").and_then(Value::as_str) {
                let doc = description(v).unwrap_or_default();
                out.push_str(&format!("\n\"{name}\": {doc}"));
            }
        }
    } else if let Some(values) = def.get("enum").and_then(Value::as_array) {
        let names: Vec<String> = values.iter().map(Value::to_string).collect();
        out.push_str(&format!("\nOne of {}.", names.join(", ")));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn explained_toml_reads_back_and_documents_every_key() {
        for p in crate::config::PRESETS {
            let cfg = p.config();
            let text = cfg.to_toml_explained().unwrap();
            assert_eq!(Config::from_toml(&text).unwrap(), cfg);
            let lines: Vec<&str> = text.lines().collect();
            let mut seen = std::collections::BTreeSet::new();
            for (i, line) in lines.iter().enumerate() {
                // A repeated `[[table]]` header is explained at its first.
                let first = table_header(line).is_some_and(|t| seen.insert(t));
                if key_of_line(line).is_some() || first {
                    assert!(
                        lines[i - 1].starts_with('#'),
                        "no explanation above `{line}`"
                    );
                }
            }
        }
    }

    #[test]
    fn explanations_are_the_schema_doc_comments() {
        let text = Config::default().to_toml_explained().unwrap();
        assert!(
            text.contains("# Initial food point gain G_fp.\ng_fp = 5.0"),
            "{text}"
        );
        assert!(
            text.contains("\"slide\": Move along the obstacle"),
            "{text}"
        );
        let docs = key_docs();
        assert!(docs["field.obstacles.vertices"].contains("vertices"));
        assert!(docs["food.respawn_region"].contains("reappears"));
    }
}
