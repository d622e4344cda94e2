//! Replays the committed seed corpus of the fuzz targets (`fuzz/seeds/`)
//! through the properties they check (`marsim_cli::fuzzing`), so that an
//! input that once crashed marsim stays fixed. The campaigns themselves
//! run with `cargo fuzz run <target>` (README, "Reliability").

use std::path::Path;

type Property = fn(&[u8]);

#[test]
fn every_seed_input_keeps_its_properties() {
    let seeds = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds");
    let targets: [(&str, Property); 4] = [
        ("checkpoint", marsim_cli::fuzzing::checkpoint),
        ("config", marsim_cli::fuzzing::config),
        ("experiment", marsim_cli::fuzzing::experiment),
        ("events", marsim_cli::fuzzing::events),
    ];
    for (name, property) in targets {
        let dir = seeds.join(name);
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).expect("the seed corpus is committed") {
            let path = entry.expect("a readable entry").path();
            let data = std::fs::read(&path).expect("a readable seed");
            // A failing property panics; name the input that made it.
            let run = std::panic::catch_unwind(|| property(&data));
            assert!(run.is_ok(), "{name}: {} fails its property", path.display());
            n += 1;
        }
        assert!(n >= 3, "{name}: only {n} seed inputs in {}", dir.display());
    }
}
