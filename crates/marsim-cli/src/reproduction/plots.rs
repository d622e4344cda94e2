//! The reproduction's figures, as PNG and SVG via plotters: the map
//! creation rate and mean fitness against the step (median and
//! interquartile band over seeds), and a field snapshot per condition,
//! the analogues of the paper's Figures 5–7.

use std::path::Path;

use anyhow::Result;
use marsim_core::World;
use plotters::coord::Shift;
use plotters::prelude::*;
use rayon::prelude::*;

use super::Condition;
use super::stats::{Band, band};
use super::style::{COLOURS, FONT, draw_band, err, font};
use crate::render::{self, Scene};

/// The field kept for the snapshot figure: what the headless renderer
/// (`crate::render`, the window's palette) draws of it.
#[derive(Clone, Debug, Default)]
pub struct FieldSnapshot {
    pub scene: Scene,
}

impl FieldSnapshot {
    /// The state of `w` now.
    pub fn of(w: &World) -> Self {
        Self {
            scene: Scene::of(w),
        }
    }
}

/// Writes the `map_rate`, `fitness`, `g_fp`, `field` and `gains` figures,
/// each as PNG and SVG.
pub fn write_plots(dir: &Path, conds: &[Condition]) -> Result<()> {
    font()?;
    let series: [Series; 3] = [
        (
            "map_rate",
            "Map creation rate (median, interquartile band)",
            "map creation rate",
            |r: &super::RunData| &r.trace.map_rate,
        ),
        (
            "fitness",
            "Mean fitness of the group (median, interquartile band)",
            "mean fitness F_fit",
            |r: &super::RunData| &r.trace.mean_fitness,
        ),
        (
            "g_fp",
            "Mean food point gain G_fp (median, interquartile band)",
            "mean G_fp",
            |r: &super::RunData| &r.trace.mean_g_fp,
        ),
    ];
    // The ten files (a PNG and an SVG of each figure), drawn in parallel;
    // the first error in this order is reported.
    (0..10usize)
        .into_par_iter()
        .map(|job| {
            let (figure, svg) = (job / 2, job % 2 == 1);
            let one = series.get(figure);
            let (name, size) = match (one, figure) {
                (Some(f), _) => (f.0, (960, 540)),
                (None, 3) => ("field", (1500, 540)),
                (None, _) => ("gains", (1500, 480)),
            };
            let path = dir.join(format!("{name}.{}", if svg { "svg" } else { "png" }));
            if svg {
                draw(
                    &SVGBackend::new(&path, size).into_drawing_area(),
                    conds,
                    one,
                    figure,
                )
            } else {
                draw(
                    &BitMapBackend::new(&path, size).into_drawing_area(),
                    conds,
                    one,
                    figure,
                )
            }
        })
        .collect::<Vec<Result<()>>>()
        .into_iter()
        .collect()
}

/// One of the series figures (name, title, y label, the quantity), or
/// with `None` the field snapshots (figure 3) or the gains' bands (4), on
/// `root`.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    conds: &[Condition],
    series: Option<&Series>,
    figure: usize,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    match series {
        Some(&(_, title, ylabel, get)) => series_plot(root, conds, title, ylabel, get),
        None if figure == 3 => fields_plot(root, conds),
        None => super::gain_bands::gains_plot(root, conds),
    }
}

type Getter = fn(&super::RunData) -> &Vec<f64>;

/// A series figure: file name, title, y label and the quantity plotted.
type Series = (&'static str, &'static str, &'static str, Getter);

/// The y axis of a series figure whose bands span `lo..hi`, and where its
/// legend goes. A rate (data within [0, 1]) keeps its axis at [0, 1] and
/// its legend low on the right, below the curves, which rise toward their
/// end; anything else gets headroom above the data for the legend, so that
/// it covers no curve or band.
fn y_range(lo: f64, hi: f64) -> (f64, f64, SeriesLabelPosition) {
    if !(lo.is_finite() && hi > lo) {
        return (0.0, 1.0, SeriesLabelPosition::UpperRight);
    }
    if lo >= 0.0 && hi <= 1.0 {
        return (0.0, 1.0, SeriesLabelPosition::LowerRight);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + 6.0 * pad, SeriesLabelPosition::UpperRight)
}

fn series_plot<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    conds: &[Condition],
    title: &str,
    ylabel: &str,
    get: Getter,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let steps = conds
        .iter()
        .flat_map(|c| c.runs.first())
        .map(|r| get(r).len())
        .max()
        .unwrap_or(1);
    // One band per condition: (step, band), thinned to ≤ 600 points.
    let stride = steps.div_ceil(600).max(1);
    let bands: Vec<Vec<(f64, Band)>> = conds
        .iter()
        .map(|c| {
            (0..steps)
                .step_by(stride)
                .chain(std::iter::once(steps - 1))
                .map(|t| {
                    let xs: Vec<f64> = c
                        .runs
                        .iter()
                        .filter_map(|r| get(r).get(t).copied())
                        .collect();
                    ((t + 1) as f64, band(&xs))
                })
                .collect()
        })
        .collect();
    let (lo, hi) = bands
        .iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), b| {
            (lo.min(b.1.q25), hi.max(b.1.q75))
        });
    let (lo, hi, corner) = y_range(lo, hi);
    let mut chart = ChartBuilder::on(root)
        .caption(title, (FONT, 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..steps as f64, lo..hi)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("step (generation)")
        .y_desc(ylabel)
        .x_label_formatter(&|x| format!("{x:.0}"))
        .label_style((FONT, 14))
        .draw()
        .map_err(err)?;
    for (i, (c, b)) in conds.iter().zip(&bands).enumerate() {
        let label = format!("#{} ({} seeds)", c.name, c.runs.len());
        draw_band(&mut chart, b, COLOURS[i % COLOURS.len()], label)?;
    }
    chart
        .configure_series_labels()
        .position(corner)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font((FONT, 15))
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}

fn fields_plot<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, conds: &[Condition]) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((1, conds.len().max(1)));
    for (area, c) in panels.iter().zip(conds) {
        let f = &c.snapshot.scene;
        let caption = format!(
            "#{} seed {}: step {}, map {:.2}",
            c.name,
            c.runs.first().map_or(0, |r| r.seed),
            f.step,
            f.map_rate
        );
        let mut chart = ChartBuilder::on(area)
            .caption(caption, (FONT, 17))
            .margin(10)
            .x_label_area_size(25)
            .y_label_area_size(35)
            .build_cartesian_2d(0.0..f.width.max(1e-9), 0.0..f.height.max(1e-9))
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|y| format!("{y:.0}"))
            .label_style((FONT, 12))
            .draw()
            .map_err(err)?;
        let field = chart.plotting_area().strip_coord_spec();
        let (w, h) = field.dim_in_pixel();
        let (sx, sy) = (
            f64::from(w) / f.width.max(1e-9),
            f64::from(h) / f.height.max(1e-9),
        );
        render::draw(&field, f, sx, sy).map_err(err)?;
    }
    root.present().map_err(err)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::{FOOD, PINK, energy_colour};

    #[test]
    fn the_field_figure_draws_each_condition_with_the_renderers_palette() {
        // issue 35: field.png shares the headless renderer (the window's
        // palette): pink walls, orange food, agents coloured by energy.
        font().unwrap();
        let conds: Vec<Condition> = ["1", "2"]
            .iter()
            .map(|&n| {
                let w = World::new(marsim_core::config::preset(n).unwrap()).unwrap();
                Condition {
                    name: n.to_string(),
                    runs: Vec::new(),
                    snapshot: FieldSnapshot::of(&w),
                }
            })
            .collect();
        let (w, h) = (1200u32, 560u32);
        let mut rgb = vec![0u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut rgb, (w, h)).into_drawing_area();
            fields_plot(&root, &conds).unwrap();
        }
        let count = |c: RGBColor| {
            rgb.chunks_exact(3)
                .filter(|x| (x[0], x[1], x[2]) == (c.0, c.1, c.2))
                .count()
        };
        assert!(count(PINK) > 2 * 1000, "pink walls: {}", count(PINK));
        assert!(count(FOOD) > 2 * 20, "food: {}", count(FOOD));
        let full = energy_colour(200.0, 200.0);
        assert!(count(full) > 2 * 100, "agents at E_max: {}", count(full));
    }

    #[test]
    fn a_rate_keeps_its_axis_at_zero_to_one_and_others_get_headroom() {
        // issue 35: map_rate.png's axis ran to 1.3 for a rate in [0, 1].
        let (lo, hi, corner) = y_range(0.0, 0.98);
        assert_eq!((lo, hi), (0.0, 1.0));
        assert!(matches!(corner, SeriesLabelPosition::LowerRight));
        let (lo, hi, corner) = y_range(100.0, 200.0);
        assert_eq!((lo, hi), (95.0, 230.0));
        assert!(matches!(corner, SeriesLabelPosition::UpperRight));
    }
}
