//! Section 4.2's claims about the three initial conditions, each turned
//! into a test on the measured statistics, so the report can say, in
//! numbers, which hold.
//!
//! Every test and threshold here was fixed before any result of the
//! readings of issue 9 was looked at, and is the same for every reading.
//! One measure behind them was corrected after the search, because it was
//! empty on the fields chosen: which walls are "near the initial position"
//! (`trace.rs`; docs/calibration/README.md, "A measure fixed").
//! Each claim also has a margin: a signed distance to its threshold, in
//! units of a typical difference, ≥ 0 where the claim holds. Optimizers
//! climb it between whole claims; the verdict is `holds` alone.

use super::margins::{all, capped, gap, highest, lowest, unit, within};
use super::measures::{Measures, STALL_BAND, STALL_WIDTH};
use super::stats::Band;

/// One claim of the paper beside what we measured.
#[derive(Clone, Debug)]
pub struct Claim {
    /// A stable name, e.g. `1-plateau`.
    pub id: &'static str,
    /// "#1", "#2", "#3" or "conclusion".
    pub about: &'static str,
    /// The paper's words.
    pub paper: &'static str,
    /// The test applied, in words.
    pub test: String,
    /// The numbers the test read.
    pub measured: String,
    pub holds: bool,
    /// Signed distance to the threshold in typical units; ≥ 0 when it holds.
    pub margin: f64,
    /// The part of the test that sets the margin (its least part).
    pub part: usize,
    /// Each part's unit of margin, e.g. "10 fitness" ([`Claim::units`]).
    pub units: Vec<String>,
    /// For a second reading of the paper's words, the id of the claim read
    /// as primary (the one the headline counts); `None` for a primary.
    pub reading_of: Option<&'static str>,
    /// The share of the seeds' bootstrap resamples in which it holds
    /// ([`super::support`]); `None` until measured.
    pub support: Option<f64>,
}

/// A verdict, its margin, and the part of the test that sets the margin.
pub struct Held(pub bool, pub f64, pub usize);

impl From<(bool, f64)> for Held {
    fn from((holds, margin): (bool, f64)) -> Self {
        Self(holds, margin, 0)
    }
}

impl From<(bool, f64, usize)> for Held {
    fn from((holds, margin, part): (bool, f64, usize)) -> Self {
        Self(holds, margin, part)
    }
}

impl Claim {
    /// A primary claim: its id, whom it is about, the paper's words, the
    /// test in words, the numbers read, and (verdict, margin), with the
    /// index of the part that sets the margin where the test has parts.
    pub(super) fn new(
        id: &'static str,
        about: &'static str,
        paper: &'static str,
        test: String,
        measured: String,
        held: impl Into<Held>,
    ) -> Self {
        let Held(holds, margin, part) = held.into();
        Self {
            id,
            about,
            paper,
            test,
            measured,
            holds,
            margin,
            part,
            units: Vec::new(),
            reading_of: None,
            support: None,
        }
    }

    /// This claim with each part's unit of margin, in the order of its
    /// parts (one for a test of one part).
    pub(super) fn units<const N: usize>(self, units: [String; N]) -> Self {
        Self {
            units: units.into(),
            ..self
        }
    }

    /// The margin as the report prints it, in the unit of the part that
    /// sets it: "−0.02 × 10 fitness" is 0.02 of a unit of 10 fitness, a
    /// fifth of a fitness point, short of its threshold.
    pub fn margin_text(&self) -> String {
        let m = format!("{:+.2}", self.margin).replace('-', "−");
        match self.units.get(self.part).or(self.units.last()) {
            Some(u) => format!("{m} × {u}"),
            None => m,
        }
    }

    /// The verdict as the report prints it: "yes", "**no**", or "**no**
    /// (tie)" when the claim fails with a part exactly on its threshold
    /// (margin 0), say two conditions equal where one must exceed the other.
    pub fn verdict(&self) -> &'static str {
        match (self.holds, self.margin == 0.0) {
            (true, _) => "yes",
            (false, true) => "**no** (tie)",
            (false, false) => "**no**",
        }
    }

    /// [`Claim::verdict`] with the support, if measured: "yes (0.97)".
    pub fn verdict_with_support(&self) -> String {
        match self.support {
            Some(s) => format!("{} ({s:.2})", self.verdict()),
            None => self.verdict().to_string(),
        }
    }

    /// Holds, with a support of at least [`super::FIRM`].
    pub fn holds_firmly(&self) -> bool {
        self.holds && self.support.is_some_and(|s| s >= super::FIRM)
    }

    /// Counted in the headline: not a second reading of another claim.
    pub fn is_primary(&self) -> bool {
        self.reading_of.is_none()
    }

    /// This claim, marked as the second reading of claim `primary`.
    fn second_reading_of(self, primary: &'static str) -> Self {
        Self {
            reading_of: Some(primary),
            ..self
        }
    }
}

/// The outcome claims of section 4.2 tested on the measures of conditions
/// #1–#3 (the mechanism claims are [`super::mechanisms::claims`]; both, in
/// the report's order, are [`super::claims`]).
pub fn outcome_claims(m: &[Measures; 3]) -> Vec<Claim> {
    let [m1, m2, m3] = m;
    let w = m1.windows;
    let (early, soon, mid, steps) = (w.early, w.soon, w.mid, w.steps);
    let med = |f: fn(&Measures) -> Band| [f(m1).median, f(m2).median, f(m3).median];
    let three = |f: fn(&Measures) -> Band| format!("#1 {}; #2 {}; #3 {}", f(m1), f(m2), f(m3));
    let tenth = 0.1 * steps as f64;
    let t90 = med(|m| m.t90).map(|t| capped(t, steps));
    let fin = med(|m| m.map_final);
    let fit = med(|m| m.fitness_late);
    let deaths = med(|m| m.deaths_per_agent);
    let largest = med(|m| m.largest_late);
    let u3 = m3.unsearched_final.median;
    [
        Claim::new(
            "1-plateau-stall",
            "#1",
            "\"Map creation rate almost continued 0.5 since a certain time\", with the conclusion's \"final map creation rate is relatively high\" (a stall, not the end).",
            format!(
                "#1's map rate stalls: its longest stretch within {STALL_WIDTH} of itself and inside [{}, {}] lasts ≥ {} steps (median over seeds); the final rate is free",
                STALL_BAND.0, STALL_BAND.1, steps / 10
            ),
            format!("longest stall, steps: {}", three(|m| m.stall)),
            (
                m1.stall.median >= (steps / 10) as f64,
                gap(m1.stall.median, (steps / 10) as f64, tenth),
            ),
        )
        .units([unit(tenth, "steps")]),
        Claim::new(
            "1-plateau",
            "#1",
            "\"Map creation rate almost continued 0.5 since a certain time.\"",
            format!(
                "#1's final map rate has median in [0.40, 0.65] and gains < 0.05 from step {mid} to {steps}"
            ),
            format!(
                "final map rate {}; gain over the second half {}",
                m1.map_final, m1.late_gain
            ),
            all(&[
                (
                    (0.40..=0.65).contains(&m1.map_final.median),
                    gap(0.125, (m1.map_final.median - 0.525).abs(), 0.125),
                ),
                (
                    m1.late_gain.median < 0.05,
                    gap(0.05, m1.late_gain.median, 0.05),
                ),
            ]),
        )
        .units([unit(0.125, "map rate"), unit(0.05, "map rate")])
        .second_reading_of("1-plateau-stall"),
        Claim::new(
            "1-slow",
            "#1",
            "\"The environmental map was created slowly.\"",
            "#1 reaches map rate 0.9 later than #2 (median first step)".into(),
            format!("step to 0.9: {}", three(|m| m.t90)),
            (t90[0] > t90[1], gap(t90[0], t90[1], tenth)),
        )
        .units([unit(tenth, "steps")]),
        Claim::new(
            "1-survives",
            "#1",
            "\"It is easy to survive because of high food point gains.\"",
            "#1 has the fewest deaths per agent of the three".into(),
            format!("deaths per agent: {}", three(|m| m.deaths_per_agent)),
            lowest(deaths, 0, 0.5),
        )
        .units([unit(0.5, "deaths per agent")]),
        Claim::new(
            "1-early-food",
            "#1",
            "\"Each agent does not almost move toward the food point because the food point gain decreases by the energy obtained by map creation.\"",
            format!(
                "#1's mean G_fp falls by ≥ 0.5 from its start to step {early}, with ≤ 0.5 food visits per agent in steps 1–{early}"
            ),
            format!(
                "G_fp change by step {early}: {}. Food visits per agent: {}",
                three(|m| m.g_fp_early_change),
                three(|m| m.food_early)
            ),
            all(&[
                (
                    m1.g_fp_early_change.median <= -0.5,
                    gap(-0.5, m1.g_fp_early_change.median, 0.5),
                ),
                (
                    m1.food_early.median <= 0.5,
                    gap(0.5, m1.food_early.median, 0.5),
                ),
            ]),
        )
        .units([unit(0.5, "G_fp"), unit(0.5, "food visits per agent")]),
        Claim::new(
            "1-gfp-rise",
            "#1",
            "\"When each agent finished to create maps near the initial position, the food point gain begins to increase.\"",
            format!(
                "#1: the walls near the start are mapped ahead of the rest by step {early}, 90 % of them by the step where the mean G_fp (smoothed over 51 steps) is lowest, that step is ≤ {}, and G_fp over the last tenth is ≥ 0.5 above that minimum",
                steps * 8 / 10
            ),
            format!(
                "start walls ahead of the map at step {early}: {}. Step 90 % of them mapped: {}. Step of the G_fp minimum: {}. G_fp rise after it: {}",
                three(|m| m.start_first),
                three(|m| m.near_start_t90),
                three(|m| m.g_fp_min_step),
                three(|m| m.g_fp_rise)
            ),
            all(&[
                (
                    m1.start_first.median > 0.0,
                    gap(m1.start_first.median, 0.0, 0.1),
                ),
                (
                    m1.near_start_t90.median <= m1.g_fp_min_step.median,
                    gap(
                        m1.g_fp_min_step.median,
                        capped(m1.near_start_t90.median, steps),
                        tenth,
                    ),
                ),
                (
                    m1.g_fp_min_step.median <= 0.8 * steps as f64,
                    gap(0.8 * steps as f64, m1.g_fp_min_step.median, tenth),
                ),
                (
                    m1.g_fp_rise.median >= 0.5,
                    gap(m1.g_fp_rise.median, 0.5, 0.5),
                ),
            ]),
        )
        .units([unit(0.1, "share of the start walls"), unit(tenth, "steps"), unit(tenth, "steps"), unit(0.5, "G_fp")]),
        Claim::new(
            "1-dumpling",
            "#1",
            "\"Agents formed a dumpling group and map creation behavior was not stable.\"",
            format!(
                "over steps {}–{steps}, #1's largest group (centres within 3 body diameters, linked) holds ≥ 25 % of the agents on average, more than #2's",
                mid + 1
            ),
            format!(
                "share in the largest group: {}. Mean distance to the nearest agent: {}",
                three(|m| m.largest_late),
                three(|m| m.nearest_late)
            ),
            all(&[
                (largest[0] >= 0.25, gap(largest[0], 0.25, 0.1)),
                (largest[0] > largest[1], gap(largest[0], largest[1], 0.05)),
            ]),
        )
        .units([unit(0.1, "share of the agents"), unit(0.05, "share of the agents")]),
        Claim::new(
            "2-cooperative",
            "#2",
            "\"Soon began to search the non-search area. Then we observed map creation behaviors by several agents cooperatively.\"",
            format!(
                "at step {soon}, #2's map rate is above #1's, and more agents share the finding of new points over steps 1–{soon} in #2 than in #1 (effective number, 1/Σp²)"
            ),
            format!(
                "map rate at step {soon}: {}. Effective finders: {}",
                three(|m| m.map_soon),
                three(|m| m.finders_soon)
            ),
            all(&[
                (
                    m2.map_soon.median > m1.map_soon.median,
                    gap(m2.map_soon.median, m1.map_soon.median, 0.05),
                ),
                (
                    m2.finders_soon.median > m1.finders_soon.median,
                    gap(m2.finders_soon.median, m1.finders_soon.median, 1.0),
                ),
            ]),
        )
        .units([unit(0.05, "map rate"), unit(1.0, "effective finders")]),
        Claim::new(
            "2-by-mid",
            "#2",
            "\"The map is almost perfectly created in about 1500 generations.\"",
            format!("#2's median map rate at step {mid} is ≥ 0.95"),
            format!("map rate at step {mid}: {}", three(|m| m.map_mid)),
            (
                m2.map_mid.median >= 0.95,
                gap(m2.map_mid.median, 0.95, 0.05),
            ),
        )
        .units([unit(0.05, "map rate")]),
        Claim::new(
            "2-best",
            "#2",
            "\"The map creation rate and its changing speed are stably high.\"",
            "#2 has the highest final map rate and reaches 0.9 first (medians)".into(),
            format!(
                "final map rate: {}. Step to 0.9: {}",
                three(|m| m.map_final),
                three(|m| m.t90)
            ),
            all(&[highest(fin, 1, 0.02), lowest(t90, 1, 0.5 * tenth)]),
        )
        .units([unit(0.02, "map rate"), unit(0.5 * tenth, "steps")]),
        Claim::new(
            "3-fast-start",
            "#3",
            "\"Immediately after starting simulation, the changing speed of map creation rate was a little high.\"",
            format!("#3's map rate at step {early} is above #1's"),
            format!("map rate at step {early}: {}", three(|m| m.map_early)),
            (
                m3.map_early.median > m1.map_early.median,
                gap(m3.map_early.median, m1.map_early.median, 0.05),
            ),
        )
        .units([unit(0.05, "map rate")]),
        Claim::new(
            "3-walls-crowd",
            "#3",
            "\"Agents which can not avoid obstacles wandered about to the non-search area on the opposite side of the wall and the behavior which the other agents are gathering toward the same place was observed.\"",
            format!(
                "over steps {}–{steps}, #3's agents are blocked by walls more often than #2's, or more of them crowd in one group",
                mid + 1
            ),
            format!(
                "wall blocks per agent-step: {}. Share in the largest group: {}",
                three(|m| m.wall_late),
                three(|m| m.largest_late)
            ),
            {
                let walls = gap(m3.wall_late.median, m2.wall_late.median, 0.01);
                let crowd = gap(largest[2], largest[1], 0.05);
                (
                    m3.wall_late.median > m2.wall_late.median || largest[2] > largest[1],
                    walls.max(crowd),
                    usize::from(crowd > walls),
                )
            },
        )
        .units([unit(0.01, "wall blocks per agent-step"), unit(0.05, "share of the agents")]),
        Claim::new(
            "3-left-10pct",
            "#3",
            "\"Non-search areas were remained about 10 after over 3000 generations\", read as about 10 % of the wall (the count depends on our map spacing; the share does not).",
            "#3 ends with 5 % to 20 % of the search points unsearched (about 10 %, within a factor of 2) and a lower final map rate than #2".into(),
            format!(
                "unsearched share at the end: {}. Final map rate: {}",
                three(|m| m.unsearched_share_final),
                three(|m| m.map_final)
            ),
            {
                let u = m3.unsearched_share_final.median;
                all(&[
                    within(u, (0.05, 0.20), (0.05, 0.10)),
                    (fin[2] < fin[1], gap(fin[1], fin[2], 0.01)),
                ])
            },
        )
        .units(["0.05 or 0.10 (below or above the band) unsearched share".into(), unit(0.01, "map rate")]),
        Claim::new(
            "3-left-10",
            "#3",
            "\"Non-search areas were remained about 10 after over 3000 generations.\"",
            "#3 ends with 5 to 20 unsearched points (about 10, within a factor of 2) and a lower final map rate than #2".into(),
            format!(
                "unsearched points at the end: {}. Final map rate: {}",
                three(|m| m.unsearched_final),
                three(|m| m.map_final)
            ),
            all(&[
                within(u3, (5.0, 20.0), (5.0, 10.0)),
                (fin[2] < fin[1], gap(fin[1], fin[2], 0.01)),
            ]),
        )
        .units(["5 or 10 (below or above the band) unsearched points".into(), unit(0.01, "map rate")])
        .second_reading_of("3-left-10pct"),
        Claim::new(
            "3-low-fitness",
            "#3",
            "\"Fitness values of all agents becomes very low.\"",
            format!(
                "#3 has the lowest mean fitness of the three, averaged over steps {}–{steps}",
                mid + 1
            ),
            format!(
                "mean fitness over steps {}–{steps}: {}",
                mid + 1,
                three(|m| m.fitness_late)
            ),
            lowest(fit, 2, 10.0),
        )
        .units([unit(10.0, "fitness")]),
        Claim::new(
            "conclusion",
            "conclusion",
            "\"Setting the balanced parameters of both cooperative and individual behaviors\" (#2) gives the best cooperative behaviour.",
            "#2 has the highest final map rate, and its late mean fitness is not the lowest".into(),
            format!(
                "final map rate: {}. Mean fitness over steps {}–{steps}: {}",
                three(|m| m.map_final),
                mid + 1,
                three(|m| m.fitness_late)
            ),
            {
                let others = fit[0].min(fit[2]);
                all(&[
                    highest(fin, 1, 0.02),
                    (fit[1] >= others, gap(fit[1], others, 10.0)),
                ])
            },
        )
        .units([unit(0.02, "map rate"), unit(10.0, "fitness")]),
    ]
    .into()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reproduction::margins::lowest;

    #[test]
    fn a_claim_failing_on_a_tie_says_so() {
        let c = |held: (bool, f64)| Claim::new("x", "#1", "", String::new(), String::new(), held);
        // #1 and #2 equal where #1 must be the lowest: a tie.
        assert_eq!(c(lowest([1.0, 1.0, 3.0], 0, 1.0)).verdict(), "**no** (tie)");
        assert_eq!(c(lowest([2.0, 1.0, 3.0], 0, 1.0)).verdict(), "**no**");
        assert_eq!(c(lowest([0.0, 1.0, 3.0], 0, 1.0)).verdict(), "yes");
    }

    #[test]
    fn a_margin_is_printed_in_the_unit_of_the_part_that_sets_it() {
        // issue 35: "#2 106; #3 106" then "no" hid how close 3-low-fitness was.
        let c = |held: (bool, f64, usize)| {
            Claim::new("x", "#3", "", String::new(), String::new(), held)
                .units([unit(0.02, "map rate"), unit(10.0, "fitness")])
        };
        let fit = [133.0, 105.8, 106.0];
        let low = all(&[(true, 0.5), lowest(fit, 2, 10.0)]);
        assert_eq!(c(low).margin_text(), "−0.02 × 10 fitness");
        assert_eq!(
            c(all(&[(true, 0.25), (true, 3.0)])).margin_text(),
            "+0.25 × 0.02 map rate"
        );
        let bare = Claim::new("y", "#1", "", String::new(), String::new(), (true, 1.5));
        assert_eq!(bare.margin_text(), "+1.50");
    }
}
