//! What a whole run comes to (Figure 4's "record", summed over the run):
//! totals, the first steps at which the map creation rate reached 0.5, 0.9,
//! 0.99 and 1, and the final statistics. `marsim run`, `sweep`, `reproduce`
//! and the window report alike through it, and a checkpoint carries it, so
//! a resumed run reports the whole run.

use serde::{Deserialize, Serialize};

use crate::record::stats::{STEP_COLUMNS, StepStats};

/// Totals over the run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Totals {
    /// Deaths.
    pub deaths: u64,
    /// Blocked moves.
    pub collisions: u64,
    /// Moves blocked by walls or obstacles.
    pub blocked_wall: u64,
    /// Moves blocked by other agents.
    pub blocked_agent: u64,
    /// Food point visits rewarded.
    pub food_visits: u64,
}

/// The first step at which the map creation rate reached each level.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Milestones {
    /// First step with a map creation rate of 0.5 or more.
    pub map_rate_0_5: Option<u64>,
    /// … of 0.9 or more.
    pub map_rate_0_9: Option<u64>,
    /// … of 0.99 or more.
    pub map_rate_0_99: Option<u64>,
    /// … of 1: every wall searched.
    pub map_rate_1: Option<u64>,
}

/// Accumulates a run's [`StepStats`] into its outcome.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The last step's statistics.
    #[serde(rename = "final")]
    pub final_metrics: StepStats,
    /// Totals over the run.
    pub totals: Totals,
    /// Milestones of the map creation rate.
    pub first_step_reaching: Milestones,
}

/// The step columns the per-run tables repeat from the last step
/// (`map_rate` to `mean_g_col`).
const FINAL: std::ops::Range<usize> = 1..8;

/// Names of [`Outcome::row`], in order: the final metrics carry the
/// names of their step columns (`map_rate` to `mean_g_col`).
pub fn outcome_columns() -> Vec<&'static str> {
    let mut cols = STEP_COLUMNS[FINAL].to_vec();
    cols.extend([
        "unsearched_points",
        "deaths",
        "collisions",
        "blocked_wall",
        "blocked_agent",
        "food_visits",
        "step_map_0_5",
        "step_map_0_9",
        "step_map_0_99",
        "step_map_1",
    ]);
    cols
}

impl Outcome {
    /// Takes in the statistics of the step just done.
    pub fn update(&mut self, s: &StepStats) {
        let t = &mut self.totals;
        t.deaths += u64::from(s.deaths);
        t.collisions += u64::from(s.collisions);
        t.blocked_wall += u64::from(s.blocked_wall);
        t.blocked_agent += u64::from(s.blocked_agent);
        t.food_visits += u64::from(s.food_visits);
        let m = &mut self.first_step_reaching;
        for (level, slot) in [
            (0.5, &mut m.map_rate_0_5),
            (0.9, &mut m.map_rate_0_9),
            (0.99, &mut m.map_rate_0_99),
            (1.0, &mut m.map_rate_1),
        ] {
            if slot.is_none() && s.map_rate >= level {
                *slot = Some(s.step);
            }
        }
        self.final_metrics = *s;
    }

    /// The values of [`outcome_columns`] as CSV fields (a level never
    /// reached is an empty field).
    pub fn row(&self) -> Vec<String> {
        let t = &self.totals;
        let m = &self.first_step_reaching;
        let mut row: Vec<String> = self.final_metrics.row()[FINAL]
            .iter()
            .map(f64::to_string)
            .collect();
        row.push(self.final_metrics.unsearched_points.to_string());
        row.extend(
            [
                t.deaths,
                t.collisions,
                t.blocked_wall,
                t.blocked_agent,
                t.food_visits,
            ]
            .iter()
            .map(u64::to_string),
        );
        row.extend(
            [
                m.map_rate_0_5,
                m.map_rate_0_9,
                m.map_rate_0_99,
                m.map_rate_1,
            ]
            .iter()
            .map(|s| s.map_or(String::new(), |s| s.to_string())),
        );
        row
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn milestones_take_the_first_step_and_totals_add() {
        let mut o = Outcome::default();
        for (step, rate, deaths) in [(1, 0.4, 1), (2, 0.5, 0), (3, 0.95, 2), (4, 0.92, 0)] {
            o.update(&StepStats {
                step,
                map_rate: rate,
                deaths,
                ..StepStats::default()
            });
        }
        let m = &o.first_step_reaching;
        assert_eq!((m.map_rate_0_5, m.map_rate_0_9), (Some(2), Some(3)));
        assert_eq!((m.map_rate_0_99, m.map_rate_1), (None, None));
        assert_eq!(o.totals.deaths, 3);
        assert_eq!(o.final_metrics.map_rate, 0.92);
        let row = o.row();
        assert_eq!(row.len(), outcome_columns().len());
        assert_eq!(outcome_columns()[..2], ["map_rate", "mean_energy"]);
        assert_eq!(row[0], "0.92");
        assert_eq!(row[13..], ["2", "3", "", ""]);
    }
}
