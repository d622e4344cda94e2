//! A recorded run's genealogy (section 3.3's group evolution: who copied
//! whom, at which step), read from its `summary.json` and `events.csv`, for
//! `marsim lineage` and its plot ([`crate::lineage_plot`]).

use std::path::Path;

use anyhow::Result;
use marsim_core::model::evolution::Death;
use marsim_core::record::lineage::Lineages;

use crate::error::input;
use crate::owners::{Contents, Writer, contents};

/// A recorded run's genealogy.
pub struct Genealogy {
    /// Agents in the group.
    pub agents: usize,
    /// The run's first step (0, or the checkpoint it resumed from) and last.
    pub start: u64,
    pub end: u64,
    /// The deaths, grouped by step, in order.
    pub steps: Vec<(u64, Vec<Death>)>,
}

fn bad(what: &Path, why: impl std::fmt::Display) -> anyhow::Error {
    input(format!(
        "invalid value for `DIR`: {} ({why})",
        what.display()
    ))
}

/// Reads the deaths of the run in `dir` (its `summary.json` and `events.csv`).
pub fn read(dir: &Path) -> Result<Genealogy> {
    // Another command's output is named as such (a report's summary.json
    // has no `agents`, which said little).
    if let Ok(Contents::Output(w)) = contents(dir)
        && w != Writer::Run
    {
        return Err(bad(
            dir,
            format!(
                "the output of `{}`, not of `marsim run` (allowed: the output of `marsim run --out DIR`)",
                w.command()
            ),
        ));
    }
    let summary = dir.join("summary.json");
    let text = std::fs::read_to_string(&summary).map_err(|e| {
        bad(
            dir,
            format!("allowed: the output of `marsim run --out DIR`; summary.json: {e}"),
        )
    })?;
    let s: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(&summary, e))?;
    let number = |k: &str| {
        s.get(k)
            .and_then(serde_json::Value::as_u64)
            .ok_or_else(|| bad(&summary, format!("no whole number `{k}`")))
    };
    let (agents, end) = (number("agents")? as usize, number("steps")?);
    // A resumed run whose files hold the rows before its checkpoint too
    // starts at 0, as the run it completes.
    let from = &s["resumed_from"];
    let start = match from["rows_before"].as_bool() {
        Some(true) => 0,
        _ => from["step"].as_u64().unwrap_or(0),
    };
    let events = dir.join("events.csv");
    let text = std::fs::read_to_string(&events).map_err(|e| bad(&events, e))?;
    let mut steps: Vec<(u64, Vec<Death>)> = Vec::new();
    for (k, line) in text.lines().enumerate().skip(1) {
        let d =
            parse(line, agents).map_err(|why| bad(&events, format!("line {}: {why}", k + 1)))?;
        match steps.last_mut() {
            Some((step, ds)) if *step == d.step => ds.push(d),
            Some((step, _)) if *step > d.step => {
                return Err(bad(
                    &events,
                    format!("line {}: step {} after step {step}", k + 1, d.step),
                ));
            }
            _ => steps.push((d.step, vec![d])),
        }
    }
    Ok(Genealogy {
        agents,
        start,
        end,
        steps,
    })
}

/// One `events.csv` row: `step,death,agent,parent,parent_fitness,g_fp,g_col`.
fn parse(line: &str, agents: usize) -> Result<Death, String> {
    let f: Vec<&str> = line.split(',').collect();
    if f.len() != 7 || f[1] != "death" {
        return Err(format!(
            "{line:?} is not step,death,agent,parent,parent_fitness,g_fp,g_col"
        ));
    }
    let id = |s: &str| {
        s.parse::<u32>()
            .ok()
            .filter(|&i| (i as usize) < agents)
            .ok_or_else(|| format!("{s:?} is not an agent (0 to {})", agents.saturating_sub(1)))
    };
    let num = |s: &str| {
        s.parse::<f64>()
            .map_err(|_| format!("{s:?} is not a number"))
    };
    Ok(Death {
        step: f[0]
            .parse()
            .map_err(|_| format!("step {:?} is not a whole number", f[0]))?,
        agent: id(f[2])?,
        parent: if f[3].is_empty() {
            None
        } else {
            Some(id(f[3])?)
        },
        parent_fitness: num(f[4])?,
        g_fp: num(f[5])?,
        g_col: num(f[6])?,
    })
}

impl Genealogy {
    /// The lineages after every step, in order: `visit(step, lineages,
    /// changed)` sees each step with deaths, `changed` the lineages whose
    /// size it changed.
    pub fn replay(&self, mut visit: impl FnMut(u64, &Lineages, &[u32])) -> Lineages {
        let mut l = Lineages::new(self.agents);
        let mut changed = Vec::new();
        for (step, deaths) in &self.steps {
            let done = l.copies().len();
            l.record(deaths);
            // The lineages this step's copies left or joined, but for those
            // that lost as many as they gained.
            let mut net: std::collections::BTreeMap<u32, i64> = Default::default();
            for c in &l.copies()[done..] {
                *net.entry(c.from).or_default() -= 1;
                *net.entry(c.to).or_default() += 1;
            }
            changed.clear();
            changed.extend(net.into_iter().filter(|&(_, d)| d != 0).map(|(k, _)| k));
            visit(*step, &l, &changed);
        }
        l
    }
}
