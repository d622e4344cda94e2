//! The figures' shared style (the reproduction's plots, the gains' bands
//! and the lineage plot): the built-in font, the condition colours, the
//! one drawing error, and how a band of seeds is drawn.

use anyhow::{Result, anyhow};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::stats::Band;

/// The condition colours: #1 blue, #2 green, #3 red.
pub(crate) const COLOURS: [RGBColor; 3] = [
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
];
/// The font family every figure uses.
pub(crate) const FONT: &str = "sans-serif";

/// Registers the font the figures use (Hack, shipped inside the binary).
pub(crate) fn font() -> Result<()> {
    plotters::style::register_font(FONT, FontStyle::Normal, epaint_default_fonts::HACK_REGULAR)
        .map_err(|_| anyhow!("the built-in plot font did not load"))
}

/// A plotting library's error, said as ours.
pub(crate) fn err<E: std::fmt::Debug>(e: E) -> anyhow::Error {
    anyhow!("drawing a plot: {e:?}")
}

/// The x-y chart of a band figure.
pub(crate) type BandChart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// One band on `chart`: its interquartile range filled, its median drawn
/// over it in `colour`, and `label` in the legend.
pub(crate) fn draw_band<DB: DrawingBackend>(
    chart: &mut BandChart<'_, DB>,
    b: &[(f64, Band)],
    colour: RGBColor,
    label: String,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let mut outline: Vec<(f64, f64)> = b.iter().map(|p| (p.0, p.1.q75)).collect();
    outline.extend(b.iter().rev().map(|p| (p.0, p.1.q25)));
    chart
        .draw_series(std::iter::once(Polygon::new(
            outline,
            colour.mix(0.18).filled(),
        )))
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(
            b.iter().map(|p| (p.0, p.1.median)),
            colour.stroke_width(2),
        ))
        .map_err(err)?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3)));
    Ok(())
}
