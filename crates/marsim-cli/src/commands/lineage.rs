//! `marsim lineage DIR`: the genealogy of a recorded run's group evolution
//! (section 3.3), from its `events.csv`: `lineages.csv` (each founding
//! lineage's size whenever it changes), `copies.csv` (who copied whom, at
//! which step) and `lineages.svg`/`.png`, a plot with time along x and each
//! founding lineage a band as high as its number of agents.

use std::path::PathBuf;

use anyhow::{Context, Result};

use crate::args::LineageArgs;
use crate::genealogy::read;
use crate::output::AtomicFile;

pub fn lineage(a: &LineageArgs) -> Result<()> {
    let g = read(&a.dir)?;
    let out: PathBuf = a.out.clone().unwrap_or_else(|| a.dir.clone());
    if a.out.is_some() {
        // A new or empty directory, a run's output, or an earlier
        // lineage output; anything else is refused, as every --out is.
        crate::owners::check(&out, "--out", crate::owners::Writer::Lineage)?;
    }
    std::fs::create_dir_all(&out).map_err(|e| crate::error::unwritable(&out, &e))?;
    if g.start > 0 && !a.quiet {
        eprintln!(
            "marsim: {} resumed from step {}: its lineages are counted from there, each agent founding its own",
            a.dir.display(),
            g.start
        );
    }
    let mut sizes = String::from("step,lineage,size\n");
    for k in 0..g.agents {
        sizes.push_str(&format!("{},{k},1\n", g.start));
    }
    let l = g.replay(|step, l, changed| {
        for &k in changed {
            sizes.push_str(&format!("{step},{k},{}\n", l.sizes()[k as usize]));
        }
    });
    let mut copies = String::from("step,agent,parent,from_lineage,to_lineage\n");
    for c in l.copies() {
        let parent = c.parent.map_or(String::new(), |p| p.to_string());
        copies.push_str(&format!(
            "{},{},{parent},{},{}\n",
            c.step, c.agent, c.from, c.to
        ));
    }
    AtomicFile::write(&out.join("lineages.csv"), sizes.as_bytes())?;
    AtomicFile::write(&out.join("copies.csv"), copies.as_bytes())?;
    crate::lineage_plot::write(&out, &g).context("drawing the lineage plot")?;
    if !a.quiet {
        eprintln!(
            "marsim: wrote lineages.csv, copies.csv, lineages.svg and lineages.png in {}: {} of {} founding lineages survive at step {}",
            out.display(),
            l.surviving(),
            g.agents,
            g.end
        );
    }
    Ok(())
}
