//! The agent inspector: what one agent sensed and decided in the last step
//! (its eight sonar readings, the four steering angles of eq (2), the fuzzy
//! rules that fired for ΔS_col), its gains, its energy and fitness
//! history, and its genealogy (section 3.3): its ancestry chain of copies
//! and its founding lineage among those left.

use eframe::egui;
use egui_plot::{Bar, BarChart, Legend, Line, Plot, PlotPoints};
use marsim_core::model::sonar::Echo;

use crate::session::Session;

/// Text lines describing agent `i`, shared by the window and the tests.
pub fn describe(s: &Session, i: usize) -> Vec<String> {
    let w = s.world();
    let a = w.agents();
    let mut out = vec![
        format!(
            "energy {:.2}   fitness {:.2}   G_fp {:.3}   G_col {:.3}",
            a.energy[i], a.fitness[i], a.g_fp[i], a.g_col[i]
        ),
        format!(
            "deaths {}   copied from {}",
            a.deaths[i],
            a.parent[i].map_or("no one".to_string(), |p| format!("agent {p}"))
        ),
        lineage_line(s, i),
        ancestry_line(s, i),
    ];
    let Some(p) = w.perceptions().get(i) else {
        out.push("no step taken yet".into());
        return out;
    };
    let sonars: Vec<String> = (0..p.scan.dist.len())
        .map(|k| {
            let what = match p.scan.echo(k) {
                Echo::Nothing => "-".to_string(),
                Echo::Wall { .. } => "wall".to_string(),
                Echo::Agent(j) => format!("agent {j}"),
            };
            format!("{k}: {:.2} ({what})", p.scan.dist[k])
        })
        .collect();
    out.push(format!("sonars (0 = leftmost): {}", sonars.join(", ")));
    let deg = |r: f64| r.to_degrees();
    out.push(format!(
        "ΔS_fp {:+.1}°   ΔS_col {:+.1}°   ΔS_wall {:+.1}°   ΔS_sp {:+.1}°   θ {:.1}°",
        deg(p.angles.fp),
        deg(p.angles.col),
        deg(p.angles.wall),
        deg(p.angles.sp),
        deg(p.theta)
    ));
    let fired: Vec<String> = (w.fuzzy(i).unwrap_or_default().fired.iter())
        .filter(|f| f.2 > 0.0)
        .map(|(d, dir, strength)| {
            format!("distance term {d} × direction term {dir}: {strength:.2}")
        })
        .collect();
    out.push(if fired.is_empty() {
        "fuzzy rules: none fired (no neighbour in range)".into()
    } else {
        format!("fuzzy rules fired: {}", fired.join("; "))
    });
    out
}

/// Agent `i`'s founding lineage and its size, among those left.
fn lineage_line(s: &Session, i: usize) -> String {
    let l = &s.lineages;
    if i >= l.sizes().len() {
        return String::new();
    }
    let k = l.lineage_of(i) as usize;
    format!(
        "lineage of agent {k}: {} of {} agents   founding lineages left {} of {}",
        l.sizes()[k],
        l.sizes().len(),
        l.surviving(),
        l.sizes().len()
    )
}

/// Agent `i`'s ancestry: whom it copied at which step, and so on back.
fn ancestry_line(s: &Session, i: usize) -> String {
    if i >= s.lineages.sizes().len() {
        return String::new();
    }
    let chain = s.lineages.ancestry(i);
    if chain.is_empty() {
        return "ancestry: a founder, never copied".into();
    }
    let links: Vec<String> = chain
        .iter()
        .map(|(step, p)| match p {
            Some(p) => format!("agent {p} (step {step})"),
            None => format!("the initial gains (step {step})"),
        })
        .collect();
    format!("ancestry: copied {}", links.join(" ← "))
}

/// The lineages' sizes now, largest first, as a bar each.
fn lineage_view(ui: &mut egui::Ui, s: &Session, i: usize) {
    let l = &s.lineages;
    if i >= l.sizes().len() {
        return;
    }
    let mine = l.lineage_of(i) as usize;
    let mut live: Vec<(usize, u32)> = l
        .sizes()
        .iter()
        .copied()
        .enumerate()
        .filter(|x| x.1 > 0)
        .collect();
    live.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    let bars: Vec<Bar> = live
        .iter()
        .take(30)
        .enumerate()
        .map(|(x, &(k, n))| {
            let bar = Bar::new(x as f64, f64::from(n)).name(format!("lineage of agent {k}"));
            if k == mine {
                bar.fill(egui::Color32::from_rgb(20, 60, 220))
            } else {
                bar
            }
        })
        .collect();
    Plot::new(("lineages", i))
        .height(90.0)
        .allow_scroll(false)
        .show_axes([false, true])
        .show(ui, |p| {
            p.bar_chart(BarChart::new("agents per lineage (its own in blue)", bars))
        });
}

/// The inspector window for agent `i`; `open` turns false when closed.
pub fn window(ctx: &egui::Context, s: &Session, i: usize, open: &mut bool) {
    egui::Window::new(format!("Agent {i}"))
        .open(open)
        .default_width(460.0)
        .show(ctx, |ui| {
            for line in describe(s, i) {
                ui.label(line);
            }
            lineage_view(ui, s, i);
            let t = &s.traces;
            if t.per_agent() {
                Plot::new(("agent history", i))
                    .height(150.0)
                    .legend(Legend::default())
                    .allow_scroll(false)
                    .show(ui, |p| {
                        p.line(Line::new(
                            "energy",
                            PlotPoints::from(t.series(&t.energy, i)),
                        ));
                        p.line(Line::new(
                            "fitness",
                            PlotPoints::from(t.series(&t.fitness, i)),
                        ));
                    });
            } else {
                let h = &t.watched;
                ui.label(format!(
                    "history since it was selected (step {})",
                    h.first().map_or(s.step_count(), |p| p[0] as u64)
                ));
                Plot::new(("agent history", i))
                    .height(150.0)
                    .legend(Legend::default())
                    .allow_scroll(false)
                    .show(ui, |p| {
                        let e: Vec<[f64; 2]> = h.iter().map(|r| [r[0], r[1]]).collect();
                        let f: Vec<[f64; 2]> = h.iter().map(|r| [r[0], r[2]]).collect();
                        p.line(Line::new("energy", PlotPoints::from(e)));
                        p.line(Line::new("fitness", PlotPoints::from(f)));
                    });
            }
        });
}
