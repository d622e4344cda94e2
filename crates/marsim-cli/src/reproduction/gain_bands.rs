//! The model-health figure of issue 27: every agent's learned gains G_fp
//! and G_col (eqs (8)–(9)) over time, as the median and quartiles across
//! agents and seeds together, one panel per initial condition. A gain
//! pinned at a bound shows as a band collapsed onto 0 or its maximum.

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::Condition;
use super::stats::{Band, band};
use super::style::{FONT, draw_band, err};
use super::trace::GAINS_EVERY;

/// G_fp's colour (orange) and G_col's (purple).
const G_FP: RGBColor = RGBColor(230, 120, 20);
const G_COL: RGBColor = RGBColor(120, 60, 170);

/// The band across agents and seeds of one gain at each sampled step:
/// (step, band), from each run's samples of `agents` values a step.
pub fn pooled(c: &Condition, gain: fn(&super::RunData) -> &Vec<f32>) -> Vec<(f64, Band)> {
    let samples = c
        .runs
        .iter()
        .map(|r| gain(r).len() / r.agents.max(1))
        .min()
        .unwrap_or(0);
    (0..samples)
        .map(|k| {
            let xs: Vec<f64> = c
                .runs
                .iter()
                .flat_map(|r| {
                    let n = r.agents;
                    gain(r)[k * n..(k + 1) * n].iter().map(|&g| f64::from(g))
                })
                .collect();
            (((k as u64 + 1) * GAINS_EVERY) as f64, band(&xs))
        })
        .collect()
}

/// The top of a gains panel whose bands reach `max`: room above them for
/// the two-line legend in the upper right, which then covers no data (it
/// lay over #2's bands in the middle).
fn headroom(max: f64) -> f64 {
    max * 1.3
}

/// One panel per condition, each with G_fp's and G_col's bands.
pub fn gains_plot<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    conds: &[Condition],
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((1, conds.len().max(1)));
    for (area, c) in panels.iter().zip(conds) {
        let fp = pooled(c, |r| &r.trace.g_fp_samples);
        let col = pooled(c, |r| &r.trace.g_col_samples);
        let steps = fp.last().map_or(1.0, |p| p.0);
        let top = headroom(fp.iter().chain(&col).map(|p| p.1.q75).fold(1.0, f64::max));
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("#{}: G_fp and G_col across agents and seeds", c.name),
                (FONT, 17),
            )
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(40)
            .build_cartesian_2d(0.0..steps, 0.0..top)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("step (generation)")
            .x_label_formatter(&|x| format!("{x:.0}"))
            .label_style((FONT, 12))
            .draw()
            .map_err(err)?;
        for (name, colour, b) in [("G_fp", G_FP, &fp), ("G_col", G_COL, &col)] {
            draw_band(&mut chart, b, colour, format!("{name} (median, quartiles)"))?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 12))
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reproduction::{FieldSnapshot, RunData, Trace};

    fn run(agents: usize, g_fp: Vec<f32>) -> RunData {
        let mut trace = Trace::default();
        trace.g_fp_samples = g_fp;
        RunData {
            seed: 0,
            trace,
            outcome: Default::default(),
            agents,
            digest: String::new(),
            derived: Default::default(),
        }
    }

    #[test]
    fn the_legend_sits_above_the_bands() {
        // The legend's two lines take under a fifth of a 480-pixel panel.
        assert!(10.0 / headroom(10.0) <= 0.8);
    }

    #[test]
    fn bands_pool_agents_and_seeds_by_hand() {
        // Two seeds of two agents, two samples each: at the first sample
        // the pool is {0, 10, 2, 4} (median 3), at the second {1, 1, 1, 5}.
        let c = Condition {
            name: "1".into(),
            runs: vec![
                run(2, vec![0.0, 10.0, 1.0, 1.0]),
                run(2, vec![2.0, 4.0, 1.0, 5.0]),
            ],
            snapshot: FieldSnapshot::default(),
        };
        let b = pooled(&c, |r| &r.trace.g_fp_samples);
        assert_eq!(b.len(), 2);
        assert_eq!(b[0].0, GAINS_EVERY as f64);
        assert_eq!(b[0].1.median, 3.0);
        assert_eq!((b[1].1.q25, b[1].1.median, b[1].1.q75), (1.0, 1.0, 2.0));
    }
}
