//! MODEL.md describes the model in the ODD protocol (Grimm et al. 2006,
//! 2010, 2020), so that a port can be written from it alone: its sections
//! come in ODD's order, the fourteen rules a Mesa port had to read the
//! source for are each stated, and every function it cites exists.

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

#[test]
fn every_function_cited_exists() {
    let md = model_md();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut code = String::new();
    let mut dirs = vec![src];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                code.push_str(&std::fs::read_to_string(p).unwrap());
            }
        }
    }
    let mut missing = Vec::new();
    // Every `module::item` in backticks, but the placeholder and rayon's.
    for cited in md.split('`').skip(1).step_by(2) {
        let parts: Vec<&str> = cited.split("::").collect();
        let is_path = parts.len() >= 2
            && parts
                .iter()
                .all(|p| !p.is_empty() && p.chars().all(|c| c.is_alphanumeric() || c == '_'))
            && parts[0].chars().all(|c| c.is_lowercase() || c == '_');
        if !is_path || ["module", "rayon", "std"].contains(&parts[0]) {
            continue;
        }
        let item = parts[parts.len() - 1];
        let defined = [
            "fn", "struct", "enum", "const", "type", "trait", "mod", "static",
        ]
        .iter()
        .any(|kw| {
            code.match_indices(&format!("{kw} {item}")).any(|(i, m)| {
                let next = code[i + m.len()..].chars().next();
                !next.is_some_and(|c| c.is_alphanumeric() || c == '_')
            })
        });
        if !defined {
            missing.push(cited.to_string());
        }
    }
    assert!(
        missing.is_empty(),
        "MODEL.md cites what the code lacks: {missing:?}"
    );
}
