//! `marsim reproduce`: Table 1's three initial conditions over many seeds,
//! then the plots, tables and report of `docs/reproduction/`.

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::Result;
use indicatif::ProgressBar;
use marsim_core::Config;
use marsim_core::model::rng::derive_seed;
use rayon::prelude::*;

use crate::args::ReproduceArgs;
use crate::batch::{run_all, run_bar, run_one, threads};
use crate::error::input;
use crate::load::{apply_sets, split_set};
use crate::output::{Staging, print_stdout};
use crate::owners::Writer;
use crate::reproduction::{
    Claim, Condition, FieldSnapshot, Measures, RESAMPLES, RunData, RunInfo, Trace, band, claims,
    measures, report, support, write_plots,
};
use crate::summary::outcome_columns;

/// Most seeds per condition.
const MAX_SEEDS: usize = 100_000;
/// Most seeds × steps per condition (16 bytes each are kept per condition).
const MAX_SEED_STEPS: f64 = 2e7;
/// The conditions of Table 1.
const CONDITIONS: [&str; 3] = ["1", "2", "3"];

pub fn reproduce(a: &ReproduceArgs) -> Result<()> {
    if !(1..=MAX_SEEDS).contains(&a.seeds) {
        return Err(input(format!(
            "invalid value for `--seeds`: {} (allowed: 1 to {MAX_SEEDS})",
            a.seeds
        )));
    }
    if a.steps < 10 || a.steps as f64 * a.seeds as f64 > MAX_SEED_STEPS {
        return Err(input(format!(
            "invalid value for `--steps`: {} (allowed: at least 10, and seeds × steps ≤ {MAX_SEED_STEPS:e}: every step of every run is kept for the plots)",
            a.steps
        )));
    }
    let jobs = jobs(a.seeds, a.steps, a.master_seed, &a.world, &a.set)?;
    threads(a.threads)?;
    // The output directory is made before the runs, so that one that
    // cannot be written is refused before any work.
    let staging = (!a.score)
        .then(|| Staging::new(&a.out, Writer::Reproduce))
        .transpose()?;
    let start = Instant::now();
    let bar = if a.quiet {
        ProgressBar::hidden()
    } else {
        run_bar(jobs.len(), 0)
    };
    let conds = simulate(&jobs, a.master_seed, &bar)?;
    let wall = start.elapsed().as_secs_f64();
    let (m0, (m1, m2)) = rayon::join(
        || measures(&conds[0]),
        || rayon::join(|| measures(&conds[1]), || measures(&conds[2])),
    );
    let m: [Measures; 3] = [m0, m1, m2];
    let mut claims = claims(&m);
    let Some(staging) = staging else {
        // --score: the verdicts alone, without the bootstrap (an optimizer
        // reads the verdicts and margins of the seeds it ran).
        return print_stdout(&format!("{}\n", score_json(a, &claims, &m, wall)?));
    };
    for (c, s) in claims.iter_mut().zip(support(&conds, a.master_seed)) {
        c.support = Some(s);
    }
    let command = command_line(a);
    let (model_md, calibration) = links(&a.out);
    let info = RunInfo {
        command: &command,
        seeds: a.seeds,
        steps: a.steps,
        master_seed: a.master_seed,
        world: &a.world,
        sets: &a.set,
        wall_time_s: wall,
        threads: rayon::current_num_threads(),
        model_md,
        calibration,
    };
    // The figures and the tables, side by side.
    let (plots, (summary, bands)) = rayon::join(
        || write_plots(staging.path(), &conds),
        || rayon::join(|| summary_csv(&conds), || bands_csv(&conds)),
    );
    plots?;
    staging.write("report.md", report(&info, &m, &claims).as_bytes())?;
    staging.write("summary.csv", summary.as_bytes())?;
    staging.write("bands.csv", bands.as_bytes())?;
    let verdicts: Vec<serde_json::Value> = claims
        .iter()
        .map(|c| {
            serde_json::json!({"id": c.id, "about": c.about, "paper": c.paper, "test": c.test,
                               "measured": c.measured, "holds": c.holds,
                               "margin": c.margin, "margin_unit": c.units.get(c.part),
                               "primary": c.is_primary(),
                               "reading_of": c.reading_of, "support": c.support})
        })
        .collect();
    let json = serde_json::json!({
        "marsim_version": env!("CARGO_PKG_VERSION"),
        "command": command,
        "seeds": a.seeds, "steps": a.steps, "master_seed": a.master_seed, "world": a.world,
        "wall_time_s": wall,
        "claims_holding": holding(&claims),
        "claims_holding_firmly": claims.iter().filter(|c| c.is_primary() && c.holds_firmly()).count(),
        "bootstrap_resamples": RESAMPLES,
        "primary_claims": claims.iter().filter(|c| c.is_primary()).count(),
        "claims": verdicts,
        "health": health_json(&m),
    });
    staging.write(
        "summary.json",
        serde_json::to_string_pretty(&json)?.as_bytes(),
    )?;
    let dir = staging.commit()?;
    // Status on standard error, as `marsim run` prints it.
    if !a.quiet {
        eprintln!(
            "marsim: {} of {} claims hold (primary readings); {} runs in {wall:.1} s; wrote {}",
            holding(&claims),
            claims.iter().filter(|c| c.is_primary()).count(),
            jobs.len(),
            dir.join("report.md").display()
        );
    }
    Ok(())
}

/// The primary claims that hold (the headline: second readings are shown
/// beside their primary, not counted).
fn holding(claims: &[Claim]) -> usize {
    claims.iter().filter(|c| c.is_primary() && c.holds).count()
}

/// The model's health per condition ("1", "2", "3"), medians over seeds:
/// deaths per agent, and the shares of agent-steps with G_fp and with
/// G_col at a bound in each half (the report's "Model health").
fn health_json(m: &[Measures; 3]) -> serde_json::Value {
    let per = |m: &Measures| {
        serde_json::json!({
            "deaths_per_agent": m.deaths_per_agent.median,
            "fp_bound": m.fp_bound.map(|b| b.median),
            "col_bound": m.col_bound.map(|b| b.median),
        })
    };
    serde_json::json!({"1": per(&m[0]), "2": per(&m[1]), "3": per(&m[2])})
}

/// The verdicts alone, for `--score`: each claim's id, verdict and margin.
fn score_json(a: &ReproduceArgs, claims: &[Claim], m: &[Measures; 3], wall: f64) -> Result<String> {
    let list: Vec<serde_json::Value> = claims
        .iter()
        .map(|c| {
            serde_json::json!({"id": c.id, "holds": c.holds, "margin": c.margin,
                               "primary": c.is_primary(), "reading_of": c.reading_of})
        })
        .collect();
    Ok(serde_json::to_string(&serde_json::json!({
        "seeds": a.seeds, "steps": a.steps, "master_seed": a.master_seed, "world": a.world, "set": a.set,
        "claims_holding": holding(claims),
        "claims": list,
        "health": health_json(m),
        "wall_time_s": wall,
    }))?)
}

/// Links from the report in `out` to MODEL.md and the calibration notes of
/// the checkout marsim was built from, as paths relative to `out` (the
/// report then reads well on GitHub and on disk alike); absolute only when
/// no relative path exists (another drive).
fn links(out: &std::path::Path) -> (String, String) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let root = root.canonicalize().unwrap_or(root);
    let here = std::env::current_dir()
        .ok()
        .map(|d| d.join(out))
        .map(|d| d.canonicalize().unwrap_or(d));
    let to = |rel: &str| {
        let target = root.join(rel);
        here.as_deref()
            .and_then(|d| pathdiff::diff_paths(&target, d))
            .unwrap_or(target)
            .to_string_lossy()
            .replace('\\', "/")
    };
    (to("MODEL.md"), to("docs/calibration/README.md"))
}

/// Runs every job in parallel and gathers the runs by condition; the first
/// seed's final field is kept for the snapshot figure.
fn simulate(
    jobs: &[(usize, Config)],
    master_seed: u64,
    bar: &ProgressBar,
) -> Result<Vec<Condition>> {
    let first = derive_seed(master_seed, 0);
    let results = run_all(jobs, bar, |(c, cfg)| {
        let mut snap = None;
        let mut trace: Option<Trace> = None;
        let r = run_one(
            cfg,
            1,
            |s, w| {
                trace.get_or_insert_with(|| Trace::start(w)).update(s, w);
                Ok(())
            },
            |w| {
                if cfg.run.seed == first {
                    snap = Some(FieldSnapshot::of(w));
                }
            },
        )?;
        let data = RunData {
            seed: cfg.run.seed,
            trace: trace.unwrap_or_default(),
            outcome: r.outcome,
            agents: cfg.agents.count,
            digest: r.digest,
            derived: Default::default(),
        };
        Ok((*c, data, snap))
    })?;
    let mut conds: Vec<Condition> = CONDITIONS
        .iter()
        .map(|n| Condition {
            name: n.to_string(),
            runs: Vec::new(),
            snapshot: FieldSnapshot::default(),
        })
        .collect();
    for (c, data, snap) in results {
        conds[c].runs.push(data);
        if let Some(s) = snap {
            conds[c].snapshot = s;
        }
    }
    Ok(conds)
}

/// (condition index, configuration) for every run, all validated first.
fn jobs(
    seeds: usize,
    steps: u64,
    master_seed: u64,
    world: &str,
    sets: &[String],
) -> Result<Vec<(usize, Config)>> {
    let mut jobs = Vec::with_capacity(3 * seeds);
    for kv in sets {
        if split_set(kv)?.0.starts_with("run.") {
            return Err(input(format!(
                "invalid value for `--set`: {kv:?} (allowed: not a `run.` key; use --steps and --master-seed)"
            )));
        }
    }
    for (c, name) in CONDITIONS.iter().enumerate() {
        let mut base = crate::load::on_world(name, Some(world))?;
        apply_sets(&mut base, sets)?;
        base.run.steps = steps;
        for k in 0..seeds {
            let mut cfg = base.clone();
            cfg.run.seed = derive_seed(master_seed, k as u64);
            crate::load::validate(&cfg, sets)?;
            jobs.push((c, cfg));
        }
    }
    Ok(jobs)
}

fn command_line(a: &ReproduceArgs) -> String {
    let mut s = format!(
        "marsim reproduce --seeds {} --steps {} --master-seed {}",
        a.seeds, a.steps, a.master_seed
    );
    if a.world != "default" {
        let _ = write!(s, " --world {}", a.world);
    }
    for kv in &a.set {
        let _ = write!(s, " --set {kv}");
    }
    s
}

fn summary_csv(conds: &[Condition]) -> String {
    let mut s = format!("condition,seed,{},digest\n", outcome_columns().join(","));
    for c in conds {
        for r in &c.runs {
            let _ = writeln!(
                s,
                "{},{},{},{}",
                c.name,
                r.seed,
                r.outcome.row().join(","),
                r.digest
            );
        }
    }
    s
}

fn bands_csv(conds: &[Condition]) -> String {
    let header = "condition,step,map_rate_q25,map_rate_median,map_rate_q75,fitness_q25,fitness_median,fitness_q75\n";
    // A condition's rows each, in parallel, then in order.
    let rows: Vec<String> = conds.par_iter().map(condition_bands).collect();
    std::iter::once(header.to_string()).chain(rows).collect()
}

/// One condition's rows of `bands.csv`.
fn condition_bands(c: &Condition) -> String {
    let mut s = String::new();
    let steps = c.runs.first().map_or(0, |r| r.trace.map_rate.len());
    for t in 0..steps {
        let m: Vec<f64> = c.runs.iter().map(|r| r.trace.map_rate[t]).collect();
        let f: Vec<f64> = c.runs.iter().map(|r| r.trace.mean_fitness[t]).collect();
        let (m, f) = (band(&m), band(&f));
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{}",
            c.name,
            t + 1,
            m.q25,
            m.median,
            m.q75,
            f.q25,
            f.median,
            f.q75
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The claims the committed reproduction (30 seeds × 3000 steps, master
    /// seed 1) meets with a bootstrap support of at least 0.9, second
    /// readings included: those also hold on the test's 10 seeds. Its two
    /// mechanism claims among them, so a change that idles evolution or
    /// learning fails here. (`2-by-mid`, `2-best` and the conclusion hold
    /// there on 66–71 % of the resamples only, too few for a third of the
    /// seeds.)
    const HELD: &[&str] = &[
        "1-plateau-stall",
        "1-plateau",
        "1-slow",
        "1-survives",
        "1-dumpling",
        "2-cooperative",
        "3-fast-start",
        "3-walls-crowd",
        "3-low-fitness",
        "evolution-acts",
        "1-high-gfp",
    ];

    /// The claims the full reproduction meets, on a third of the seeds: a
    /// model change that breaks them fails here.
    #[test]
    fn the_reproduced_ordering_of_the_conditions_holds() {
        let jobs = jobs(10, 3000, 1, "default", &[]).unwrap();
        let conds = simulate(&jobs, 1, &ProgressBar::hidden()).unwrap();
        let m = [
            measures(&conds[0]),
            measures(&conds[1]),
            measures(&conds[2]),
        ];
        let got = claims(&m);
        for (c, m) in conds.iter().zip(&m) {
            eprintln!("#{}: {m:?}", c.name);
        }
        let holds = |id: &str| {
            let c = got.iter().find(|c| c.id == id).expect("a claim of that id");
            assert!(c.holds, "{id} no longer holds: {c:?}");
        };
        for id in HELD {
            holds(id);
        }
    }
}
