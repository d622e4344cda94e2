//! The graph areas (section 4.1): a bar graph of each agent's self-energy,
//! G_col and G_fp (upper right), and a time-scale graph of each agent's
//! fitness and the map creation rate (lower side). Past
//! [`PER_AGENT_MAX`] agents both switch to min/quartiles/max summaries,
//! so they stay readable at a thousand agents.

use eframe::egui::{self, Color32};
use egui_plot::{Bar, BarChart, BoxElem, BoxPlot, BoxSpread, Legend, Line, Plot, PlotPoints};
use marsim_core::World;

use crate::session::Session;
use crate::traces::{PER_AGENT_MAX, Spread};

const ENERGY: Color32 = Color32::from_rgb(60, 160, 80);
const GCOL: Color32 = Color32::from_rgb(200, 90, 60);
const GFP: Color32 = Color32::from_rgb(70, 110, 210);
const MAP: Color32 = Color32::from_rgb(40, 40, 40);

/// Self-energy (as a share of E_max), G_col and G_fp (as shares of their
/// maxima) of each agent, or their spreads for a large group.
pub fn bars(ui: &mut egui::Ui, w: &World, height: f32) {
    let a = w.agents();
    let cfg = w.config();
    let e_max = cfg.energy.e_max;
    let (fp_max, col_max) = (
        cfg.learning.g_fpmax.max(1e-9),
        cfg.learning.g_colmax.max(1e-9),
    );
    let quantities: [(&str, Color32, Vec<f64>); 3] = [
        (
            "energy / E_max",
            ENERGY,
            a.energy.iter().map(|e| e / e_max).collect(),
        ),
        (
            "G_col / G_colmax",
            GCOL,
            a.g_col.iter().map(|g| g / col_max).collect(),
        ),
        (
            "G_fp / G_fpmax",
            GFP,
            a.g_fp.iter().map(|g| g / fp_max).collect(),
        ),
    ];
    let plot = Plot::new("bars")
        .height(height)
        .legend(Legend::default())
        .include_y(0.0)
        .include_y(1.0)
        .allow_scroll(false)
        .x_axis_label(if a.len() <= PER_AGENT_MAX {
            "agent"
        } else {
            "quantity"
        });
    plot.show(ui, |p| {
        if a.len() <= PER_AGENT_MAX {
            for (k, (name, col, v)) in quantities.into_iter().enumerate() {
                let bars = v
                    .iter()
                    .enumerate()
                    .map(|(i, &y)| Bar::new(i as f64 + (k as f64 - 1.0) * 0.27, y).width(0.25))
                    .collect();
                p.bar_chart(BarChart::new(name, bars).color(col));
            }
        } else {
            for (k, (name, col, v)) in quantities.into_iter().enumerate() {
                let s = Spread::of(&v);
                let spread = BoxSpread::new(s.min, s.q25, s.median, s.q75, s.max);
                let elem = BoxElem::new(k as f64, spread)
                    .fill(col.gamma_multiply(0.4))
                    .stroke(egui::Stroke::new(1.5, col));
                p.box_plot(BoxPlot::new(name, vec![elem]).color(col));
            }
        }
    });
}

/// Fitness of each agent (or its spread) and the map creation rate
/// (×100, on the same axis) against the step. Gives the steps the x axis
/// shows.
pub fn timeline(ui: &mut egui::Ui, s: &Session, selected: Option<usize>, height: f32) -> [f64; 2] {
    let t = &s.traces;
    // The x axis starts at the step the traces start from (0 for a new
    // run, even before its first step), not in negative steps.
    let from = t
        .steps
        .first()
        .map_or(s.step_count() as f64, |&x| (x - 1.0).max(0.0));
    let plot = Plot::new("timeline")
        .height(height)
        .legend(Legend::default())
        .include_x(from)
        .include_x(from + 10.0)
        .set_margin_fraction(egui::Vec2::new(0.0, 0.05))
        .include_y(0.0)
        .x_axis_label("step")
        .allow_scroll(false);
    let shown = plot.show(ui, |p| {
        let map: Vec<[f64; 2]> = t
            .steps
            .iter()
            .zip(&t.map_rate)
            .map(|(&x, &m)| [x, 100.0 * m])
            .collect();
        p.line(
            Line::new("map creation rate × 100", PlotPoints::from(thin(map)))
                .color(MAP)
                .width(2.5),
        );
        if t.per_agent() {
            let n = s.world().agents().len();
            for k in 0..n {
                let pts = t.series(&t.fitness, k);
                let width = if selected == Some(k) { 2.5 } else { 1.0 };
                let col = hue(k, n);
                p.line(
                    Line::new("fitness of each agent", PlotPoints::from(thin(pts)))
                        .color(col)
                        .width(width),
                );
            }
        } else {
            let bands: [Band; 5] = [
                ("fitness max", |s| s.max, 0.5, 1.0),
                ("fitness q75", |s| s.q75, 0.8, 1.0),
                ("fitness median", |s| s.median, 1.0, 2.0),
                ("fitness q25", |s| s.q25, 0.8, 1.0),
                ("fitness min", |s| s.min, 0.5, 1.0),
            ];
            for (name, f, shade, width) in bands {
                let pts: Vec<[f64; 2]> = t
                    .steps
                    .iter()
                    .zip(&t.fitness_spread)
                    .map(|(&x, sp)| [x, f(sp)])
                    .collect();
                p.line(
                    Line::new(name, PlotPoints::from(thin(pts)))
                        .color(GFP.gamma_multiply(shade))
                        .width(width),
                );
            }
        }
    });
    let b = shown.transform.bounds();
    [b.min()[0], b.max()[0]]
}

/// A band line: name, which quantile, shade and width.
type Band = (&'static str, fn(&Spread) -> f64, f32, f32);

/// Most points drawn per line: enough for the plot's width, few enough that
/// twenty lines cost little to draw.
const DRAWN: usize = 500;

/// Every k-th point of `pts` (and the last), so at most about [`DRAWN`].
fn thin(pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let k = pts.len().div_ceil(DRAWN).max(1);
    if k == 1 {
        return pts;
    }
    let last = pts.last().copied();
    let mut out: Vec<[f64; 2]> = pts.into_iter().step_by(k).collect();
    if let Some(l) = last
        && out.last() != Some(&l)
    {
        out.push(l);
    }
    out
}

/// A colour per agent, spread round the hue circle.
pub fn hue(k: usize, n: usize) -> Color32 {
    let h = k as f32 / n.max(1) as f32;
    egui::ecolor::Hsva::new(h, 0.75, 0.8, 1.0).into()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_ends_and_bounds_the_count() {
        let pts: Vec<[f64; 2]> = (0..2048).map(|i| [i as f64, 0.0]).collect();
        let t = thin(pts.clone());
        assert!(t.len() <= DRAWN + 1, "{}", t.len());
        assert_eq!(t[0], pts[0]);
        assert_eq!(t.last(), pts.last());
        assert_eq!(thin(pts[..10].to_vec()), pts[..10].to_vec());
    }
}
