//! Section 4.2's claims about the three initial conditions, each turned
//! into a test on the measured statistics, so the report can say, in
//! numbers, which hold.

use super::stats::{Band, band};
use super::{Condition, RunData};

/// What was measured for one condition, across its seeds.
#[derive(Clone, Debug)]
pub struct Measures {
    pub seeds: usize,
    /// The steps at which `map_early` and `map_mid` are read.
    pub early_step: usize,
    pub mid_step: usize,
    pub steps: usize,
    pub map_early: Band,
    pub map_mid: Band,
    pub map_final: Band,
    /// Map rate gained over the second half of the run.
    pub late_gain: Band,
    /// Search points still unsearched at the end.
    pub unsearched_final: Band,
    /// First step with map rate ≥ 0.9 (infinite when never reached).
    pub t90: Band,
    /// Seeds whose map rate reached 0.9.
    pub reached_90: usize,
    pub fitness_final: Band,
    /// Mean fitness averaged over all steps.
    pub fitness_run: Band,
    /// Mean fitness averaged over the second half of the run.
    pub fitness_late: Band,
    /// Deaths over the run per agent.
    pub deaths_per_agent: Band,
    pub energy_final: Band,
}

fn at(xs: &[f64], step: usize) -> f64 {
    xs.get(step.saturating_sub(1)).copied().unwrap_or(f64::NAN)
}

fn over(runs: &[RunData], f: impl Fn(&RunData) -> f64) -> Band {
    band(&runs.iter().map(f).collect::<Vec<_>>())
}

/// The measures of one condition.
pub fn measures(c: &Condition) -> Measures {
    let runs = &c.runs;
    let steps = runs.first().map_or(0, |r| r.map_rate.len());
    let (early, mid) = ((steps / 10).max(1), (steps / 2).max(1));
    Measures {
        seeds: runs.len(),
        early_step: early,
        mid_step: mid,
        steps,
        map_early: over(runs, |r| at(&r.map_rate, early)),
        map_mid: over(runs, |r| at(&r.map_rate, mid)),
        map_final: over(runs, |r| at(&r.map_rate, steps)),
        late_gain: over(runs, |r| at(&r.map_rate, steps) - at(&r.map_rate, mid)),
        unsearched_final: over(runs, |r| {
            ((1.0 - at(&r.map_rate, steps)) * r.points as f64).round()
        }),
        t90: over(runs, |r| {
            r.outcome
                .first_step_reaching
                .map_rate_0_9
                .map_or(f64::INFINITY, |s| s as f64)
        }),
        reached_90: runs
            .iter()
            .filter(|r| r.outcome.first_step_reaching.map_rate_0_9.is_some())
            .count(),
        fitness_final: over(runs, |r| at(&r.mean_fitness, steps)),
        fitness_run: over(runs, |r| {
            r.mean_fitness.iter().sum::<f64>() / r.mean_fitness.len().max(1) as f64
        }),
        fitness_late: over(runs, |r| {
            let late = &r.mean_fitness[mid.min(r.mean_fitness.len())..];
            late.iter().sum::<f64>() / late.len().max(1) as f64
        }),
        deaths_per_agent: over(runs, |r| {
            r.outcome.totals.deaths as f64 / r.agents.max(1) as f64
        }),
        energy_final: over(runs, |r| r.outcome.final_metrics.mean_energy),
    }
}

/// One claim of the paper beside what we measured.
#[derive(Clone, Debug)]
pub struct Claim {
    /// "#1", "#2", "#3" or "conclusion".
    pub about: &'static str,
    /// The paper's words.
    pub paper: &'static str,
    /// The test applied, in words.
    pub test: String,
    /// The numbers the test read.
    pub measured: String,
    pub holds: bool,
}

/// The claims of section 4.2 tested on the measures of conditions #1–#3.
pub fn claims(m: &[Measures; 3]) -> Vec<Claim> {
    let [m1, m2, m3] = m;
    let med = |f: fn(&Measures) -> Band| [f(m1).median, f(m2).median, f(m3).median];
    let t90 = med(|m| m.t90);
    let fin = med(|m| m.map_final);
    let fit = med(|m| m.fitness_late);
    let deaths = med(|m| m.deaths_per_agent);
    let (early, mid, steps) = (m1.early_step, m1.mid_step, m1.steps);
    let three = |f: fn(&Measures) -> Band| format!("#1 {}; #2 {}; #3 {}", f(m1), f(m2), f(m3));
    let lowest = |v: [f64; 3], i: usize| (0..3).all(|j| j == i || v[i] < v[j]);
    let highest = |v: [f64; 3], i: usize| (0..3).all(|j| j == i || v[i] > v[j]);
    vec![
        Claim {
            about: "#1",
            paper: "\"Map creation rate almost continued 0.5 since a certain time.\"",
            test: format!(
                "#1's final map rate has median in [0.40, 0.65] and gains < 0.05 from step {mid} to {steps}"
            ),
            measured: format!(
                "final map rate {}; gain over the second half {}",
                m1.map_final, m1.late_gain
            ),
            holds: (0.40..=0.65).contains(&m1.map_final.median) && m1.late_gain.median < 0.05,
        },
        Claim {
            about: "#1",
            paper: "\"The environmental map was created slowly.\"",
            test: "#1 reaches map rate 0.9 later than #2 (median first step)".into(),
            measured: format!("step to 0.9: {}", three(|m| m.t90)),
            holds: t90[0] > t90[1],
        },
        Claim {
            about: "#1",
            paper: "\"It is easy to survive because of high food point gains.\"",
            test: "#1 has the fewest deaths per agent of the three".into(),
            measured: format!("deaths per agent: {}", three(|m| m.deaths_per_agent)),
            holds: lowest(deaths, 0),
        },
        Claim {
            about: "#2",
            paper: "\"The map is almost perfectly created in about 1500 generations.\"",
            test: format!("#2's median map rate at step {mid} is ≥ 0.95"),
            measured: format!("map rate at step {mid}: {}", three(|m| m.map_mid)),
            holds: m2.map_mid.median >= 0.95,
        },
        Claim {
            about: "#2",
            paper: "\"The map creation rate and its changing speed are stably high.\"",
            test: "#2 has the highest final map rate and reaches 0.9 first (medians)".into(),
            measured: format!(
                "final map rate: {}. Step to 0.9: {}",
                three(|m| m.map_final),
                three(|m| m.t90)
            ),
            holds: highest(fin, 1) && lowest(t90, 1),
        },
        Claim {
            about: "#3",
            paper: "\"Immediately after starting simulation, the changing speed of map creation rate was a little high.\"",
            test: format!("#3's map rate at step {early} is above #1's"),
            measured: format!("map rate at step {early}: {}", three(|m| m.map_early)),
            holds: m3.map_early.median > m1.map_early.median,
        },
        Claim {
            about: "#3",
            paper: "\"Non-search areas were remained about 10 after over 3000 generations.\"",
            test: "#3 ends with unsearched points left and a lower final map rate than #2".into(),
            measured: format!(
                "unsearched points at the end: {}. Final map rate: {}",
                three(|m| m.unsearched_final),
                three(|m| m.map_final)
            ),
            holds: m3.unsearched_final.median > 0.0 && fin[2] < fin[1],
        },
        Claim {
            about: "#3",
            paper: "\"Fitness values of all agents becomes very low.\"",
            test: format!(
                "#3 has the lowest mean fitness of the three, averaged over steps {}–{steps}",
                mid + 1
            ),
            measured: format!(
                "mean fitness over steps {}–{steps}: {}",
                mid + 1,
                three(|m| m.fitness_late)
            ),
            holds: lowest(fit, 2),
        },
        Claim {
            about: "conclusion",
            paper: "\"Setting the balanced parameters of both cooperative and individual behaviors\" (#2) gives the best cooperative behaviour.",
            test: "#2 has the highest final map rate, and its late mean fitness is not the lowest"
                .into(),
            measured: format!(
                "final map rate: {}. Mean fitness over steps {}–{steps}: {}",
                three(|m| m.map_final),
                mid + 1,
                three(|m| m.fitness_late)
            ),
            holds: highest(fin, 1) && !lowest(fit, 1),
        },
    ]
}
