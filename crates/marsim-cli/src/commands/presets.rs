//! `marsim presets`: Table 1's initial conditions.

use anyhow::Result;
use marsim_core::config::PRESETS;

pub fn presets() -> Result<()> {
    println!(
        "{:<4} {:<12} {:>6} {:>6} {:>5} {:>10}  summary",
        "name", "alias", "E_high", "E_low", "G_sp", "G_coldown"
    );
    for p in PRESETS {
        println!(
            "{:<4} {:<12} {:>6.2} {:>6.2} {:>5.1} {:>10.2}  {}",
            p.name, p.alias, p.e_high, p.e_low, p.g_sp, p.g_coldown, p.summary
        );
    }
    println!(
        "\nEvery other value is shared; print one in full with `marsim config --preset NAME`."
    );
    Ok(())
}
