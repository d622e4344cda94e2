//! The lineage plot of `marsim lineage`, as SVG and PNG via plotters: time
//! along x, each founding lineage a band as high as its number of agents
//! (stacked, so the bands fill the group), and each copy a branch, a thin
//! line from the band the dead agent left to the band it joined.

use std::path::Path;

use anyhow::Result;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::genealogy::Genealogy;
use crate::reproduction::{FONT, font, plot_error as err};

/// Most x samples of the bands.
const SAMPLES: usize = 800;
/// Most lineages drawn with a colour of their own; the rest share grey.
const COLOURED: usize = 24;
/// Most copies drawn as branches (evenly chosen among those that change
/// lineage).
const BRANCHES: usize = 400;
/// The legend's width, in pixels, right of the plot.
const LEGEND: u32 = 250;
/// The colour of the lineages not drawn on their own.
const OTHERS: RGBColor = RGBColor(200, 200, 200);

/// The bands' data: sample steps and each band's size at each. Bands are
/// the shown lineages, then one for the rest, so memory goes with the
/// samples, not with the number of founders.
struct Bands {
    steps: Vec<u64>,
    /// `sizes[s][b]`: band b's agents at sample s (band `shown.len()` is
    /// the rest).
    sizes: Vec<Vec<u32>>,
    /// The lineages drawn, largest first by agent-steps.
    shown: Vec<usize>,
    /// Each lineage's band.
    band: Vec<usize>,
    /// Each copy that changed lineage: (step, from, to).
    copies: Vec<(u64, u32, u32)>,
    surviving: usize,
}

fn bands(g: &Genealogy) -> Bands {
    let n = g.agents;
    let span = g.end.saturating_sub(g.start).max(1);
    let stride = span.div_ceil(SAMPLES as u64).max(1);
    let steps: Vec<u64> = (g.start..=g.end)
        .step_by(stride as usize)
        .chain([g.end])
        .collect();
    // First pass: each lineage's agent-steps, from its changes of size.
    let (mut size, mut since, mut weight) = (vec![1u32; n], vec![g.start; n], vec![0u64; n]);
    let l = g.replay(|step, l, changed| {
        for &k in changed {
            let k = k as usize;
            weight[k] += u64::from(size[k]) * (step - since[k]);
            (size[k], since[k]) = (l.sizes()[k], step);
        }
    });
    for k in 0..n {
        weight[k] += u64::from(size[k]) * (g.end.max(since[k]) - since[k]);
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| weight[b].cmp(&weight[a]).then(a.cmp(&b)));
    let shown: Vec<usize> = order.into_iter().take(COLOURED).collect();
    let mut band = vec![shown.len(); n];
    for (b, &k) in shown.iter().enumerate() {
        band[k] = b;
    }
    // Second pass: the bands' sizes at every sample.
    let mut current = vec![0u32; shown.len() + 1];
    for &b in &band {
        current[b] += 1;
    }
    size.fill(1);
    let mut sizes: Vec<Vec<u32>> = Vec::with_capacity(steps.len());
    let sample_until = |t: u64, current: &[u32], sizes: &mut Vec<Vec<u32>>| {
        while sizes.len() < steps.len() && steps[sizes.len()] < t {
            sizes.push(current.to_vec());
        }
    };
    g.replay(|step, l, changed| {
        sample_until(step, &current, &mut sizes);
        for &k in changed {
            let k = k as usize;
            current[band[k]] = current[band[k]] + l.sizes()[k] - size[k];
            size[k] = l.sizes()[k];
        }
    });
    sample_until(u64::MAX, &current, &mut sizes);
    // A copy within its own band draws no branch.
    let copies = l
        .copies()
        .iter()
        .filter(|c| band[c.from as usize] != band[c.to as usize])
        .map(|c| (c.step, c.from, c.to))
        .collect();
    Bands {
        steps,
        sizes,
        shown,
        band,
        copies,
        surviving: l.surviving(),
    }
}

/// Writes `lineages.svg` and `lineages.png` into `dir`, each whole.
pub fn write(dir: &Path, g: &Genealogy) -> Result<()> {
    font()?;
    let b = bands(g);
    for ext in ["svg", "png"] {
        let path = dir.join(format!("lineages.{ext}"));
        // The image encoder goes by the extension, so the hidden name keeps it.
        let tmp = dir.join(format!(".lineages.tmp-{}.{ext}", std::process::id()));
        let drawn = if ext == "svg" {
            draw(
                &SVGBackend::new(&tmp, (1100, 560)).into_drawing_area(),
                g,
                &b,
            )
        } else {
            draw(
                &BitMapBackend::new(&tmp, (1100, 560)).into_drawing_area(),
                g,
                &b,
            )
        };
        if let Err(e) = drawn.and_then(|()| Ok(std::fs::rename(&tmp, &path)?)) {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
    }
    Ok(())
}

/// Tableau's ten colours, then two more: the largest lineages' colours,
/// each far from the others.
const PALETTE: [RGBColor; 12] = [
    RGBColor(78, 121, 167),
    RGBColor(242, 142, 43),
    RGBColor(225, 87, 89),
    RGBColor(118, 183, 178),
    RGBColor(89, 161, 79),
    RGBColor(237, 201, 72),
    RGBColor(176, 122, 161),
    RGBColor(255, 157, 167),
    RGBColor(156, 117, 95),
    RGBColor(186, 176, 172),
    RGBColor(31, 119, 180),
    RGBColor(148, 103, 189),
];

/// The colour of the lineage drawn `rank`-th largest: one lineage, one
/// colour, for the whole plot.
fn colour(rank: usize) -> RGBColor {
    if let Some(&c) = PALETTE.get(rank) {
        return c;
    }
    let h = (rank as f64 * 0.618_034).fract();
    let l = if rank % 2 == 0 { 0.45 } else { 0.65 };
    let (r, g, b) = HSLColor(h, 0.6, l).rgb();
    RGBColor(r, g, b)
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, g: &Genealogy, b: &Bands) -> Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(err)?;
    let title = format!(
        "Lineages of group evolution: {} founders, {} surviving at step {}",
        g.agents, b.surviving, g.end
    );
    let root = root.titled(&title, (FONT, 22)).map_err(err)?;
    let (plot, side) = root.split_horizontally(root.dim_in_pixel().0.saturating_sub(LEGEND));
    legend(&side, g, b)?;
    // Whole agents: at most one tick per agent.
    let y_ticks = g.agents.clamp(1, 10) + 1;
    let mut chart = ChartBuilder::on(&plot)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(29 + 9 * g.agents.max(1).ilog10())
        .build_cartesian_2d(
            g.start as f64..g.end.max(g.start + 1) as f64,
            0.0..g.agents as f64,
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("step")
        .y_desc("agents, by founding lineage")
        .x_label_formatter(&|x| format!("{x:.0}"))
        .y_labels(y_ticks)
        .y_label_formatter(&|y| format!("{y:.0}"))
        .label_style((FONT, 14))
        .draw()
        .map_err(err)?;
    // Stacked from the bottom: the shown lineages, then the rest in grey.
    let bands = b.shown.len() + usize::from(b.shown.len() < g.agents);
    let mut base = vec![0.0; b.steps.len()];
    // Each band's centre at each sample, for the branches.
    let mut centre = Vec::with_capacity(bands);
    for k in 0..bands {
        let top: Vec<f64> = base
            .iter()
            .zip(&b.sizes)
            .map(|(lo, s)| lo + f64::from(s[k]))
            .collect();
        let mut outline: Vec<(f64, f64)> = b
            .steps
            .iter()
            .zip(&top)
            .map(|(&t, &y)| (t as f64, y))
            .collect();
        outline.extend(
            b.steps
                .iter()
                .zip(&base)
                .rev()
                .map(|(&t, &y)| (t as f64, y)),
        );
        let fill = if k < b.shown.len() { colour(k) } else { OTHERS };
        chart
            .draw_series(std::iter::once(Polygon::new(
                outline,
                fill.mix(0.85).filled(),
            )))
            .map_err(err)?;
        centre.push(
            base.iter()
                .zip(&top)
                .map(|(lo, hi)| (lo + hi) / 2.0)
                .collect::<Vec<f64>>(),
        );
        base = top;
    }
    let every = b.copies.len().div_ceil(BRANCHES).max(1);
    let at = |t: u64| b.steps.partition_point(|&s| s < t).min(b.steps.len() - 1);
    let branches = b.copies.iter().step_by(every).map(|&(t, from, to)| {
        let s = at(t);
        let (y0, y1) = (
            centre[b.band[from as usize]][s.saturating_sub(1)],
            centre[b.band[to as usize]][s],
        );
        PathElement::new(
            vec![(t as f64, y0), (t as f64, y1)],
            BLACK.mix(0.35).stroke_width(1),
        )
    });
    chart.draw_series(branches).map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The legend: each lineage drawn on its own, top band first, with its
/// agents at the end, then "others" with how many lineages it holds.
fn legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, g: &Genealogy, b: &Bands) -> Result<()>
where
    DB::ErrorType: 'static,
{
    // Band k's most agents at any sample, and at the end.
    let size = |k: usize| {
        let peak = b.sizes.iter().map(|s| s[k]).max().unwrap_or(0);
        let end = b.sizes.last().map_or(0, |s| s[k]);
        format!("most {peak}, end {end}")
    };
    let mut rows: Vec<(RGBColor, String)> = b
        .shown
        .iter()
        .enumerate()
        .map(|(k, &f)| (colour(k), format!("agent {f}'s: {}", size(k))))
        .collect();
    let others = g.agents - b.shown.len();
    if others > 0 {
        let label = format!("{others} others: {}", size(b.shown.len()));
        rows.push((OTHERS, label));
    }
    // Top band first, as the bands stack.
    rows.reverse();
    let style = TextStyle::from((FONT, 13).into_font()).color(&BLACK);
    let line = 19;
    area.draw(&Text::new(
        "lineage (founder): agents",
        (8, 20),
        style.clone(),
    ))
    .map_err(err)?;
    for (i, (fill, label)) in rows.iter().enumerate() {
        let y = 44 + i as i32 * line;
        area.draw(&Rectangle::new(
            [(8, y), (24, y + 12)],
            fill.mix(0.85).filled(),
        ))
        .map_err(err)?;
        area.draw(&Text::new(label.as_str(), (30, y), style.clone()))
            .map_err(err)?;
    }
    Ok(())
}
