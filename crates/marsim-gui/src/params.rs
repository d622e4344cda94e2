//! The slider knobs (section 4.1: the user "can change almost parameters
//! in the simulation in real time"): one control per parameter, grouped as
//! in the configuration. Live keys act at once and are stamped; the rest
//! say "on Restart" and wait in the pending configuration.

use std::ops::RangeInclusive;

use eframe::egui;
use marsim_core::Config;
use marsim_core::record::live::is_live;

use crate::session::Session;

/// A number set by a slider.
pub struct Num {
    pub key: &'static str,
    pub label: &'static str,
    pub range: RangeInclusive<f64>,
    pub get: fn(&Config) -> f64,
    /// Whole numbers only.
    pub whole: bool,
}

/// One of a few named readings, set by a combo box.
pub struct Choice {
    pub key: &'static str,
    pub label: &'static str,
    pub options: &'static [&'static str],
}

/// One control.
pub enum Param {
    Num(Num),
    Choice(Choice),
}

const fn slider(
    key: &'static str,
    label: &'static str,
    range: (f64, f64),
    get: fn(&Config) -> f64,
    whole: bool,
) -> Param {
    Param::Num(Num {
        key,
        label,
        range: range.0..=range.1,
        get,
        whole,
    })
}

const fn num(
    key: &'static str,
    label: &'static str,
    lo: f64,
    hi: f64,
    get: fn(&Config) -> f64,
) -> Param {
    slider(key, label, (lo, hi), get, false)
}

const fn whole(
    key: &'static str,
    label: &'static str,
    lo: f64,
    hi: f64,
    get: fn(&Config) -> f64,
) -> Param {
    slider(key, label, (lo, hi), get, true)
}

const fn choice(key: &'static str, label: &'static str, options: &'static [&'static str]) -> Param {
    Param::Choice(Choice {
        key,
        label,
        options,
    })
}

/// Every control, by config section.
pub const GROUPS: &[(&str, &[Param])] = &[
    (
        "run",
        &[whole(
            "run.steps",
            "steps in the run",
            10.0,
            100_000.0,
            |c| c.run.steps as f64,
        )],
    ),
    (
        "steering",
        &[
            num("steering.g_sp", "G_sp map search gain", 0.0, 20.0, |c| {
                c.steering.g_sp
            }),
            num(
                "steering.g_wall",
                "G_wall wall avoidance gain",
                0.0,
                20.0,
                |c| c.steering.g_wall,
            ),
            num("steering.g_s", "G_s steering gain", 0.0, 3.0, |c| {
                c.steering.g_s
            }),
            num("steering.wall_r", "r of eq (1), rad", 0.0, 6.3, |c| {
                c.steering.wall_r
            }),
            choice(
                "steering.wall_sense",
                "ΔS_wall senses",
                &["walls", "objects"],
            ),
            choice(
                "steering.sp_angle",
                "ΔS_sp vector sum",
                &["unit_sum", "vector_sum", "full"],
            ),
        ],
    ),
    (
        "learning",
        &[
            num("learning.e_low", "E_low × E_max", 0.0, 1.0, |c| {
                c.learning.e_low
            }),
            num("learning.e_high", "E_high × E_max", 0.0, 1.0, |c| {
                c.learning.e_high
            }),
            num("learning.g_fpup", "G_fpup", 0.0, 2.0, |c| c.learning.g_fpup),
            num("learning.g_fpdown", "G_fpdown", 0.0, 0.5, |c| {
                c.learning.g_fpdown
            }),
            num("learning.g_colup", "G_colup", 0.0, 2.0, |c| {
                c.learning.g_colup
            }),
            num("learning.g_coldown", "G_coldown", 0.0, 1.0, |c| {
                c.learning.g_coldown
            }),
            num("learning.g_fpmax", "G_fpmax", 0.1, 20.0, |c| {
                c.learning.g_fpmax
            }),
            num("learning.g_colmax", "G_colmax", 0.1, 20.0, |c| {
                c.learning.g_colmax
            }),
            num("learning.g_fp", "G_fp at a restart", 0.0, 20.0, |c| {
                c.learning.g_fp
            }),
            num("learning.g_col", "G_col at a restart", 0.0, 20.0, |c| {
                c.learning.g_col
            }),
            choice(
                "learning.fp_rule",
                "eq (8) reading",
                &["three_band", "two_band"],
            ),
            choice(
                "learning.col_rule",
                "eq (9) signs",
                &["printed", "reversed"],
            ),
        ],
    ),
    (
        "energy",
        &[
            num("energy.loss_per_step", "ΔE_loss per step", 0.0, 5.0, |c| {
                c.energy.loss_per_step
            }),
            num("energy.e_max", "E_max", 10.0, 1000.0, |c| c.energy.e_max),
            num("energy.g_p", "G_p punishment gain", 0.0, 0.05, |c| {
                c.energy.g_p
            }),
            num("energy.e_spmax", "E_spmax map reward", 0.0, 20.0, |c| {
                c.energy.e_spmax
            }),
            choice(
                "energy.ca_reward",
                "eq (5) reward",
                &["band", "on_escape", "none"],
            ),
            choice(
                "energy.sp_reward",
                "eq (6) counts",
                &["per_step", "per_point"],
            ),
        ],
    ),
    (
        "food",
        &[
            num("food.e_reumax", "E_reumax per visit", 1.0, 200.0, |c| {
                c.food.e_reumax
            }),
            num(
                "food.energy",
                "energy of a new food point",
                1.0,
                2000.0,
                |c| c.food.energy,
            ),
            num("food.radius", "food point radius", 0.1, 5.0, |c| {
                c.food.radius
            }),
        ],
    ),
    (
        "collision",
        &[
            num(
                "collision.danger_radius",
                "D_c dangerous radius",
                0.5,
                5.0,
                |c| c.collision.danger_radius,
            ),
            num(
                "collision.perception_range",
                "perception range",
                1.0,
                30.0,
                |c| c.collision.perception_range,
            ),
            choice(
                "collision.nearest",
                "ΔS_col reacts to",
                &["in_range", "any_distance"],
            ),
        ],
    ),
    (
        "agents",
        &[
            num("agents.speed", "speed per step", 0.1, 3.0, |c| {
                c.agents.speed
            }),
            num(
                "agents.initial_energy",
                "energy at a (re)start",
                1.0,
                1000.0,
                |c| c.agents.initial_energy,
            ),
            choice("agents.on_block", "a blocked move", &["slide", "stop"]),
            whole("agents.count", "agents", 1.0, 2000.0, |c| {
                c.agents.count as f64
            }),
            num("agents.radius", "body radius", 0.2, 3.0, |c| {
                c.agents.radius
            }),
        ],
    ),
    (
        "sonar",
        &[
            num("sonar.spacing_deg", "sonar spacing, °", 1.0, 25.0, |c| {
                c.sonar.spacing_deg
            }),
            num("sonar.range", "S_lim sonar range", 1.0, 30.0, |c| {
                c.sonar.range
            }),
            choice("sonar.marks", "a sonar marks", &["echo", "beam"]),
            num("sonar.beam_deg", "beam half-width, °", 0.5, 30.0, |c| {
                c.sonar.beam_deg
            }),
            num(
                "sonar.mark_fraction",
                "marks up to × S_lim",
                0.05,
                1.0,
                |c| c.sonar.mark_fraction,
            ),
        ],
    ),
    (
        "evolution",
        &[
            choice(
                "evolution.select",
                "parent chosen by",
                &["fitness", "energy"],
            ),
            choice(
                "evolution.restart",
                "a dead agent restarts",
                &["in_place", "start_region", "anywhere"],
            ),
            choice(
                "evolution.fitness_weights",
                "eq (10) weights",
                &["linear", "uniform"],
            ),
            whole(
                "evolution.fitness_window",
                "fitness window, steps",
                1.0,
                100.0,
                |c| c.evolution.fitness_window as f64,
            ),
        ],
    ),
    (
        "map",
        &[
            choice(
                "map.sp_target",
                "ΔS_sp steers to",
                &[
                    "centre",
                    "centre_then_nearest",
                    "nearest",
                    "nearest_anywhere",
                ],
            ),
            choice("map.sp_area", "area chosen", &["highest", "weighted"]),
            num(
                "map.sp_distance_scale",
                "weighted: distance scale",
                0.1,
                10.0,
                |c| c.map.sp_distance_scale,
            ),
            num("map.spacing", "search point spacing", 0.5, 10.0, |c| {
                c.map.spacing
            }),
            whole("map.areas_x", "areas across", 1.0, 10.0, |c| {
                c.map.areas_x as f64
            }),
            whole("map.areas_y", "areas up", 1.0, 10.0, |c| {
                c.map.areas_y as f64
            }),
        ],
    ),
];

/// Draws every group; a refused value leaves a message in `status`.
pub fn panel(ui: &mut egui::Ui, s: &mut Session, status: &mut String) {
    for (name, params) in GROUPS {
        egui::CollapsingHeader::new(*name)
            .default_open(matches!(*name, "steering" | "learning"))
            .show(ui, |ui| {
                for p in *params {
                    control(ui, s, p, status);
                }
            });
    }
}

fn control(ui: &mut egui::Ui, s: &mut Session, p: &Param, status: &mut String) {
    let (key, label) = match p {
        Param::Num(n) => (n.key, n.label),
        Param::Choice(c) => (c.key, c.label),
    };
    let label = if is_live(key) {
        label.to_string()
    } else {
        format!("{label} (on Restart)")
    };
    let wanted = match p {
        Param::Num(n) => {
            let mut v = (n.get)(&s.pending);
            let slider = egui::Slider::new(&mut v, n.range.clone()).text(&label);
            let slider = if n.whole { slider.integer() } else { slider };
            ui.add(slider).changed().then(|| {
                if n.whole {
                    format!("{}", v.round() as i64)
                } else {
                    format!("{v:?}")
                }
            })
        }
        Param::Choice(c) => {
            let now = s
                .pending
                .get(key)
                .unwrap_or_default()
                .trim_matches('"')
                .to_string();
            let mut picked = None;
            egui::ComboBox::from_label(&label)
                .selected_text(&now)
                .show_ui(ui, |ui| {
                    for o in c.options {
                        if ui.selectable_label(now == *o, *o).clicked() && now != *o {
                            picked = Some(format!("\"{o}\""));
                        }
                    }
                });
            picked
        }
    };
    if let Some(value) = wanted {
        match s.set(key, &value) {
            Ok(true) => status.clear(),
            Ok(false) => *status = format!("{key} = {value} takes effect on Restart"),
            Err(e) => *status = e.to_string(),
        }
    }
}
