//! Turns the built-in layouts' data files (`layouts/*.toml`) into Rust
//! constants, `$OUT_DIR/layouts.rs`, that `config::layouts` includes: a
//! run then reads its field as data and parses no TOML for it (issue 33:
//! the default layout's parse was 0.49 M instructions of the paper's run).
//! The files stay the source; a test reads each one back and checks that
//! it equals its constant. A file that does not parse stops the build.

use std::fmt::Write;
use std::path::Path;

#[path = "src/config/layout_file.rs"]
mod layout_file;

use layout_file::{Data, Rect};

/// `x` as a Rust literal that reads back as the very same `f64`.
fn num(x: f64) -> String {
    assert!(x.is_finite(), "a layout's number is not finite: {x}");
    format!("{x:?}")
}

fn point([x, y]: [f64; 2]) -> String {
    format!("[{}, {}]", num(x), num(y))
}

fn points(ps: &[[f64; 2]]) -> String {
    let p: Vec<String> = ps.iter().map(|&p| point(p)).collect();
    format!("&[{}]", p.join(", "))
}

fn rect(r: &Rect) -> String {
    format!("Rect {{ min: {}, max: {} }}", point(r.min), point(r.max))
}

fn main() {
    let dir = Path::new("layouts");
    println!("cargo:rerun-if-changed=layouts");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .expect("crates/marsim-core/layouts")
        .map(|e| e.expect("a layout file").path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let mut out = String::from("// Written by build.rs from layouts/*.toml: do not edit.\n");
    for path in files {
        println!("cargo:rerun-if-changed={}", path.display());
        let text = std::fs::read_to_string(&path).expect("a readable layout file");
        let d: Data = toml::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .expect("a UTF-8 name");
        let obstacles: Vec<String> = d
            .field
            .obstacles
            .iter()
            .map(|o| points(&o.vertices))
            .collect();
        let respawn = d
            .food
            .respawn_region
            .as_ref()
            .map_or("None".into(), |r| format!("Some({})", rect(r)));
        writeln!(
            out,
            "/// `layouts/{stem}.toml`.\npub(super) const {}: Built = Built {{\n    width: {},\n    height: {},\n    obstacles: &[{}],\n    start_region: {},\n    food_positions: {},\n    respawn_region: {},\n}};",
            stem.to_uppercase(),
            num(d.field.width),
            num(d.field.height),
            obstacles.join(", "),
            rect(&d.field.start_region),
            points(&d.food.positions),
            respawn,
        )
        .expect("a string takes any write");
    }
    let target =
        Path::new(&std::env::var("OUT_DIR").expect("cargo sets OUT_DIR")).join("layouts.rs");
    std::fs::write(target, out).expect("OUT_DIR is writable");
}
