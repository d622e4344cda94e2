//! MODEL.md describes the model in the ODD protocol (Grimm et al. 2006,
//! 2010, 2020), so that a port can be written from it alone: its sections
//! come in ODD's order, the fourteen rules a Mesa port had to read the
//! source for are each stated, and every function it cites exists.

#![allow(clippy::unwrap_used)] // a test of the docs: a failed unwrap is a failed test

use std::path::Path;

fn model_md() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../MODEL.md");
    std::fs::read_to_string(path).expect("MODEL.md at the repository's root")
}

/// The headings of `level` (`## ` or `### `) in order.
fn headings<'a>(text: &'a str, level: &str) -> Vec<&'a str> {
    text.lines()
        .filter_map(|l| l.strip_prefix(level))
        .map(str::trim)
        .collect()
}

/// Whether `want` appears in `have` in order (other items between).
fn in_order(have: &[&str], want: &[&str]) -> Result<(), String> {
    let mut at = 0;
    for w in want {
        match have[at..].iter().position(|h| h == w) {
            Some(i) => at += i + 1,
            None => return Err(format!("`{w}` missing or out of order in {have:?}")),
        }
    }
    Ok(())
}

#[test]
fn the_sections_follow_odd() {
    let md = model_md();
    let top = [
        "1. Purpose and patterns",
        "2. Entities, state variables, and scales",
        "3. Process overview and scheduling",
        "4. Design concepts",
        "5. Initialization",
        "6. Input data",
        "7. Submodels",
    ];
    in_order(&headings(&md, "## "), &top).unwrap();
    // The design concepts, inside section 4.
    let four = &md[md.find("## 4. Design concepts").unwrap()..md.find("## 5.").unwrap()];
    let concepts = [
        "Basic principles",
        "Emergence",
        "Adaptation",
        "Objectives",
        "Learning",
        "Prediction",
        "Sensing",
        "Interaction",
        "Stochasticity",
        "Collectives",
        "Observation",
    ];
    in_order(&headings(four, "### "), &concepts).unwrap();
    // Today's tables are kept inside it.
    for kept in [
        "## Parameters",
        "## Model versus implementation",
        "| phase | what | where |",
    ] {
        assert!(md.contains(kept), "MODEL.md lost `{kept}`");
    }
}

#[test]
fn each_of_the_fourteen_port_rules_is_stated() {
    let md = model_md();
    for n in 1..=14 {
        let marker = format!("**Port rule {n}.**");
        let starts: Vec<_> = md
            .split("\n\n")
            .filter(|p| p.trim_start().starts_with(&marker))
            .collect();
        assert_eq!(
            starts.len(),
            1,
            "{marker} opens {} paragraphs",
            starts.len()
        );
        // The rule with what follows it up to the next rule or heading.
        let at = md.find(&format!("\n{marker}")).unwrap() + 1;
        let rest = &md[at + marker.len()..];
        let end = [rest.find("\n**Port rule "), rest.find("\n#")]
            .into_iter()
            .flatten()
            .min()
            .unwrap_or(rest.len());
        let words = rest[..end].split_whitespace().count();
        assert!(words >= 60, "{marker} says only {words} words");
    }
}

/// The core's source files: path under `src/` (with `/`) and text.
fn sources() -> Vec<(String, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    let mut dirs = vec![src.clone()];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p
                    .strip_prefix(&src)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                files.push((rel, std::fs::read_to_string(&p).unwrap()));
            }
        }
    }
    files
}

/// Whether `code` defines `item` (as a fn, type, constant or module).
fn defines(code: &str, item: &str) -> bool {
    [
        "fn", "struct", "enum", "const", "type", "trait", "mod", "static",
    ]
    .iter()
    .any(|kw| {
        code.match_indices(&format!("{kw} {item}")).any(|(i, m)| {
            let next = code[i + m.len()..].chars().next();
            !next.is_some_and(|c| c.is_alphanumeric() || c == '_')
        })
    })
}

/// The core's top-level modules, as a cited path starts.
const ROOTS: [&str; 5] = ["model", "index", "record", "config", "world"];

#[test]
fn every_function_cited_exists_where_its_path_says() {
    let md = model_md();
    let files = sources();
    let all: String = files.iter().map(|(_, t)| t.as_str()).collect();
    let mut missing = Vec::new();
    for cited in md.split('`').skip(1).step_by(2) {
        // A file: `model/learning.rs`, or `world/life.rs: create_map`.
        if let Some((file, rest)) = cited.split_once(".rs") {
            if file
                .chars()
                .all(|c| c.is_lowercase() || c == '_' || c == '/')
                && !file.is_empty()
            {
                let file = format!("{file}.rs");
                let root = Path::new(env!("CARGO_MANIFEST_DIR"));
                let found = files.iter().find(|(p, _)| *p == file).map(|(_, t)| t);
                let elsewhere = root.join(&file).is_file()
                    || root.join("../marsim-cli/src").join(&file).is_file();
                match (found, rest.trim_start_matches(':').trim()) {
                    (Some(t), item) if !item.is_empty() && !defines(t, item) => {
                        missing.push(cited.to_string())
                    }
                    (None, _) if !elsewhere => missing.push(cited.to_string()),
                    _ => {}
                }
            }
            continue;
        }
        // A path: `model::learning::food_point_gain`, `World::step`.
        let parts: Vec<&str> = cited.split("::").collect();
        let is_path = parts.len() >= 2
            && parts
                .iter()
                .all(|p| !p.is_empty() && p.chars().all(|c| c.is_alphanumeric() || c == '_'));
        if !is_path || ["module", "rayon", "std", "libm", "Iterator"].contains(&parts[0]) {
            continue;
        }
        let item = parts[parts.len() - 1];
        let lower = parts[0].chars().all(|c| c.is_lowercase() || c == '_');
        if !lower {
            // A type's item (`World::step`, `Perception::theta`): defined,
            // or a field, somewhere in the core.
            let field =
                all.contains(&format!("pub {item}:")) || all.contains(&format!(" {item}: "));
            if !defines(&all, item) && !field {
                missing.push(cited.to_string());
            }
            continue;
        }
        if !ROOTS.contains(&parts[0]) {
            missing.push(format!("{cited} (not a path from the core's root)"));
            continue;
        }
        // The deepest module the path names, as a file or a directory,
        // must define the item (in its file or a file below it).
        let modules: Vec<&str> = parts[..parts.len() - 1]
            .iter()
            .copied()
            .take_while(|p| p.chars().all(|c| c.is_lowercase() || c == '_'))
            .collect();
        let here = (1..=modules.len())
            .rev()
            .map(|k| modules[..k].join("/"))
            .find(|m| {
                files
                    .iter()
                    .any(|(p, _)| *p == format!("{m}.rs") || *p == format!("{m}/mod.rs"))
            });
        let ok = here.is_some_and(|m| {
            files
                .iter()
                .filter(|(p, _)| *p == format!("{m}.rs") || p.starts_with(&format!("{m}/")))
                .any(|(_, t)| defines(t, item))
        });
        if !ok {
            missing.push(cited.to_string());
        }
    }
    assert!(
        missing.is_empty(),
        "MODEL.md cites what the code lacks there: {missing:?}"
    );
}
