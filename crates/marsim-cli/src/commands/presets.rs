//! `marsim presets`: Table 1's initial conditions.

use std::fmt::Write;

use anyhow::Result;
use marsim_core::config::{LAYOUTS, PRESETS, WORLDS};

use crate::output::print_stdout;

pub fn presets() -> Result<()> {
    let mut s = format!(
        "{:<4} {:<12} {:>6} {:>6} {:>5} {:>10}  summary\n",
        "name", "alias", "E_high", "E_low", "G_sp", "G_coldown"
    );
    for p in PRESETS {
        writeln!(
            s,
            "{:<4} {:<12} {:>6.2} {:>6.2} {:>5.1} {:>10.2}  {}",
            p.name, p.alias, p.e_high, p.e_low, p.g_sp, p.g_coldown, p.summary
        )?;
    }
    s.push_str(
        "\nEvery other value is shared; print one in full with `marsim config --preset NAME`.\n",
    );
    s.push_str("\nWorlds, the base a preset goes on (--world NAME; default: default):\n");
    for w in WORLDS {
        writeln!(s, "  {:<18} {}", w.name, w.summary)?;
    }
    s.push_str("\nLayouts (--set field.layout=NAME; field.scale=K multiplies one):\n");
    for l in LAYOUTS {
        writeln!(s, "  {:<18} {}", l.name, l.summary)?;
    }
    print_stdout(&s)
}
