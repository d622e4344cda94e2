//! The paper's mechanisms as claims (issue 27): group evolution and online
//! learning must be seen acting, not only the outcome they are meant to
//! produce. Pattern-oriented modelling (Grimm et al. 2005) rejects a model
//! that reproduces the outcome with its mechanisms idle.
//!
//! The tests and thresholds here were committed before any search result
//! under them was looked at (commit "reproduce: the mechanisms as claims").
//!
//! - `evolution-acts`. Section 3.4: "An agent without its self-energy
//!   evolves and that with some self-energy learns", and "these processes
//!   are repeated until 3000 generations"; of #3, "fitness values of all
//!   agents becomes very low"; of #1, "it is easy to survive". The issue's
//!   floor is a median of 2 deaths per run of 20 agents in #2 and #3 (0.1
//!   per agent), and #1 dying less than #3. We make it stricter where the
//!   text supports it: "repeated until 3000 generations" says evolution
//!   goes on to the end, not only in an early cull, so #2 and #3 must also
//!   have a median of ≥ 1 death per 20 agents (0.05 per agent) in the
//!   second half.
//! - `1-high-gfp`. Section 4.2, #1: "it is easy to survive because of high
//!   food point gains": #1's mean G_fp over the second half is the highest
//!   of the three conditions (medians over seeds).

use super::claims::Claim;
use super::margins::{all, gap, highest, unit};
use super::measures::Measures;

/// Deaths per agent over the run that #2 and #3 must reach: 2 per 20.
pub const DEATHS_PER_AGENT: f64 = 0.1;
/// Deaths per agent in the second half that #2 and #3 must reach: 1 per 20.
pub const LATE_DEATHS_PER_AGENT: f64 = 0.05;

/// The two mechanism claims, on the measures of conditions #1–#3.
pub fn claims(m: &[Measures; 3]) -> Vec<Claim> {
    let [m1, m2, m3] = m;
    let w = m1.windows;
    let three = |f: fn(&Measures) -> String| format!("#1 {}; #2 {}; #3 {}", f(m1), f(m2), f(m3));
    let d = [m1, m2, m3].map(|m| m.deaths_per_agent.median);
    let late = [m1, m2, m3].map(|m| m.deaths_late_per_agent.median);
    let g_fp = [m1, m2, m3].map(|m| m.g_fp_late.median);
    vec![
        Claim::new(
            "evolution-acts",
            "mechanism",
            "\"An agent without its self-energy evolves and that with some self-energy learns … these processes are repeated until 3000 generations\"; #3's \"fitness values of all agents becomes very low\"; #1 \"is easy to survive\".",
            format!(
                "#2 and #3 each have a median of ≥ {DEATHS_PER_AGENT} deaths per agent over the run (2 per 20 agents) and ≥ {LATE_DEATHS_PER_AGENT} in steps {}–{} (1 per 20), and #1 has fewer deaths per agent than #3",
                w.mid + 1,
                w.steps
            ),
            format!(
                "deaths per agent: {}. In the second half: {}",
                three(|m| m.deaths_per_agent.to_string()),
                three(|m| m.deaths_late_per_agent.to_string())
            ),
            all(&[
                (
                    d[1] >= DEATHS_PER_AGENT,
                    gap(d[1], DEATHS_PER_AGENT, DEATHS_PER_AGENT),
                ),
                (
                    d[2] >= DEATHS_PER_AGENT,
                    gap(d[2], DEATHS_PER_AGENT, DEATHS_PER_AGENT),
                ),
                (
                    late[1] >= LATE_DEATHS_PER_AGENT,
                    gap(late[1], LATE_DEATHS_PER_AGENT, LATE_DEATHS_PER_AGENT),
                ),
                (
                    late[2] >= LATE_DEATHS_PER_AGENT,
                    gap(late[2], LATE_DEATHS_PER_AGENT, LATE_DEATHS_PER_AGENT),
                ),
                (d[0] < d[2], gap(d[2], d[0], DEATHS_PER_AGENT)),
            ]),
        )
        .units([unit(DEATHS_PER_AGENT, "deaths per agent"), unit(DEATHS_PER_AGENT, "deaths per agent"), unit(LATE_DEATHS_PER_AGENT, "deaths per agent in the second half"), unit(LATE_DEATHS_PER_AGENT, "deaths per agent in the second half"), unit(DEATHS_PER_AGENT, "deaths per agent")]),
        Claim::new(
            "1-high-gfp",
            "#1",
            "\"It is easy to survive because of high food point gains.\"",
            format!(
                "#1's mean G_fp averaged over steps {}–{} is the highest of the three (medians)",
                w.mid + 1,
                w.steps
            ),
            format!(
                "mean G_fp over the second half: {}",
                three(|m| m.g_fp_late.to_string())
            ),
            highest(g_fp, 0, 0.5),
        )
        .units([unit(0.5, "G_fp")]),
    ]
}
