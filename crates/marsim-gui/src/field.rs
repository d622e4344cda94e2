//! The field area (section 4.1, upper left): walls pink while unsearched
//! and black once searched, the 3×3 areas with their non-search rates
//! (Figure 2), food points sized by the energy left, and agents as oriented
//! markers coloured by energy. Zoom with the wheel, pan by dragging, click
//! an agent to inspect it.

use std::collections::VecDeque;

use eframe::egui::{self, Align2, Color32, FontId, Pos2, Rect, Sense, Stroke, Vec2};
use marsim_core::World;
use marsim_core::model::geometry::Vec2 as V;

use crate::batch::{Batch, runs};

/// The paper's colours: pink for unsearched wall, black for searched.
pub const PINK: Color32 = Color32::from_rgb(255, 105, 180);
pub const WALL: Color32 = Color32::BLACK;
/// Points kept per trail.
const TRAIL: usize = 300;
/// Largest group whose sonar rays and D_c circles are all drawn, and whose
/// agents are drawn one shape each, outlined; bigger swarms are batched.
const DRAW_ALL_MAX: usize = 300;
/// Most wall segments drawn one shape per piece; more are batched.
const FINE_SEGMENTS: usize = 400;
/// Narrowest area, in screen points, whose non-search rate is written in it.
const LABEL_MIN_WIDTH: f32 = 40.0;

/// How the field is shown.
pub struct FieldView {
    /// 1 = the whole field fits.
    pub zoom: f32,
    /// Field point at the view's centre (None: the field's centre).
    pub centre: Option<V>,
    pub sonar: bool,
    pub danger: bool,
    pub trails: bool,
    pub areas: bool,
    /// Where the field was last drawn, in screen points.
    pub last_rect: Rect,
    trail: Vec<VecDeque<V>>,
    last_step: u64,
}

impl Default for FieldView {
    fn default() -> Self {
        Self {
            zoom: 1.0,
            centre: None,
            sonar: false,
            danger: false,
            trails: false,
            areas: true,
            last_rect: Rect::NOTHING,
            trail: Vec::new(),
            last_step: 0,
        }
    }
}

/// Field coordinates to screen and back.
struct Frame {
    origin: Pos2,
    scale: f32,
    centre: V,
}

impl Frame {
    fn to_screen(&self, p: V) -> Pos2 {
        Pos2::new(
            self.origin.x + ((p.x - self.centre.x) as f32) * self.scale,
            self.origin.y - ((p.y - self.centre.y) as f32) * self.scale,
        )
    }

    fn to_field(&self, p: Pos2) -> V {
        V::new(
            self.centre.x + f64::from((p.x - self.origin.x) / self.scale),
            self.centre.y - f64::from((p.y - self.origin.y) / self.scale),
        )
    }
}

/// Colour of an agent with `energy` of `e_max`: red when starving, green
/// when full.
pub fn energy_colour(energy: f64, e_max: f64) -> Color32 {
    let t = (energy / e_max).clamp(0.0, 1.0) as f32;
    Color32::from_rgb(
        (220.0 * (1.0 - t) + 30.0 * t) as u8,
        (40.0 * (1.0 - t) + 170.0 * t) as u8,
        60,
    )
}

impl FieldView {
    /// The field fitted into `rect` at the current zoom and centre.
    fn frame(&self, rect: Rect, w: &World) -> Frame {
        let (fw, fh) = (w.arena().width(), w.arena().height());
        let fit = (rect.width() / fw as f32).min(rect.height() / fh as f32) * 0.96;
        Frame {
            origin: rect.center(),
            scale: fit * self.zoom,
            centre: self.centre.unwrap_or(V::new(fw / 2.0, fh / 2.0)),
        }
    }

    /// Forgets the trails (after a restart).
    pub fn reset(&mut self) {
        self.trail.clear();
        self.last_step = 0;
    }

    /// Adds the agents' positions to their trails (once per step shown).
    pub fn follow(&mut self, w: &World) {
        if !self.trails || w.step_count() == self.last_step {
            return;
        }
        self.last_step = w.step_count();
        let pos = &w.agents().pos;
        self.trail.resize_with(pos.len(), VecDeque::new);
        for (t, p) in self.trail.iter_mut().zip(pos) {
            if t.len() == TRAIL {
                t.pop_front();
            }
            t.push_back(*p);
        }
    }

    /// Draws the field into the rest of `ui`; returns the agent clicked.
    /// `sensed` holds where each agent sensed from (for its sonar rays).
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        w: &World,
        sensed: &[(V, f64)],
        selected: Option<usize>,
    ) -> Option<usize> {
        let (resp, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
        let rect = resp.rect;
        self.last_rect = rect;
        // No background of its own: the window's clear colour shows through,
        // which saves filling the field's pixels a second time.
        let before = self.frame(rect, w);
        let centre = before.centre;
        if resp.hovered() {
            let scroll = ui.input(|i| i.raw_scroll_delta.y + 120.0 * (i.zoom_delta() - 1.0));
            if scroll != 0.0 {
                let at = ui
                    .input(|i| i.pointer.hover_pos())
                    .map(|p| before.to_field(p));
                let z = (self.zoom * (1.0 + scroll * 0.002)).clamp(0.2, 500.0);
                if let Some(at) = at {
                    // Keep the point under the pointer still.
                    let k = f64::from(self.zoom / z);
                    self.centre = Some(at + (centre - at) * k);
                }
                self.zoom = z;
            }
        }
        if resp.dragged() {
            let d = resp.drag_delta();
            let c = self.centre.unwrap_or(centre);
            self.centre = Some(
                c + V::new(
                    -f64::from(d.x / before.scale),
                    f64::from(d.y / before.scale),
                ),
            );
        }
        if resp.double_clicked() {
            self.zoom = 1.0;
            self.centre = None;
        }
        let frame = self.frame(rect, w);
        let painter = painter.with_clip_rect(rect);
        if self.areas {
            self.draw_areas(&painter, &frame, w);
        }
        // Big swarms and tiled fields: one mesh, level of detail.
        let fine = w.agents().len() <= DRAW_ALL_MAX && w.arena().segments().len() <= FINE_SEGMENTS;
        let mut batch = (!fine).then(|| Batch::new(rect));
        draw_walls(&painter, batch.as_mut(), &frame, w);
        self.draw_food(&painter, batch.as_mut(), &frame, w);
        self.draw_agents(&painter, batch.as_mut(), &frame, w, sensed, selected);
        if let Some(b) = batch {
            b.paint(&painter);
        }
        if let Some(i) = selected.filter(|_| !fine) {
            draw_agent(&painter, &frame, w, i, true);
        }
        let clicked = resp
            .clicked()
            .then(|| resp.interact_pointer_pos())
            .flatten();
        clicked.and_then(|p| pick(w, frame.to_field(p), 6.0 / f64::from(frame.scale)))
    }

    fn draw_areas(&self, painter: &egui::Painter, f: &Frame, w: &World) {
        let map = w.map();
        let (nx, ny) = map.areas();
        let (aw, ah) = (
            w.arena().width() / nx as f64,
            w.arena().height() / ny as f64,
        );
        let grid = Stroke::new(1.0, Color32::from_gray(200));
        for i in 1..nx {
            let x = aw * i as f64;
            painter.line_segment(
                [
                    f.to_screen(V::new(x, 0.0)),
                    f.to_screen(V::new(x, ah * ny as f64)),
                ],
                grid,
            );
        }
        for j in 1..ny {
            let y = ah * j as f64;
            painter.line_segment(
                [
                    f.to_screen(V::new(0.0, y)),
                    f.to_screen(V::new(aw * nx as f64, y)),
                ],
                grid,
            );
        }
        if (aw as f32) * f.scale < LABEL_MIN_WIDTH {
            return;
        }
        for a in 0..nx * ny {
            let corner = V::new(aw * (a % nx) as f64, ah * (a / nx + 1) as f64);
            painter.text(
                f.to_screen(corner) + Vec2::new(4.0, 3.0),
                Align2::LEFT_TOP,
                format!("{:.2}", map.area_rate(a)),
                FontId::proportional(13.0),
                Color32::from_gray(120),
            );
        }
    }

    fn draw_food(&self, painter: &egui::Painter, batch: Option<&mut Batch>, f: &Frame, w: &World) {
        let full = w.config().food.energy.max(1e-9);
        let colour = Color32::from_rgb(255, 165, 0);
        let radii = w.food().points().iter().map(|p| {
            let r = (w.config().food.radius * (p.energy / full).clamp(0.05, 1.0).sqrt()).max(0.3);
            (f.to_screen(p.pos), (r as f32 * f.scale).max(2.0))
        });
        match batch {
            Some(b) => radii.for_each(|(c, r)| b.diamond(c, r, colour)),
            None => radii.for_each(|(c, r)| {
                painter.circle_filled(c, r, colour);
            }),
        }
    }

    fn draw_agents(
        &self,
        painter: &egui::Painter,
        mut batch: Option<&mut Batch>,
        f: &Frame,
        w: &World,
        sensed: &[(V, f64)],
        selected: Option<usize>,
    ) {
        let a = w.agents();
        let cfg = w.config();
        if self.trails {
            for t in &self.trail {
                let pts: Vec<Pos2> = t.iter().map(|p| f.to_screen(*p)).collect();
                painter.add(egui::Shape::line(
                    pts,
                    Stroke::new(1.0, Color32::from_rgb(150, 170, 230)),
                ));
            }
        }
        let all = a.len() <= DRAW_ALL_MAX;
        for i in 0..a.len() {
            let show = all || selected == Some(i);
            let c = f.to_screen(a.pos[i]);
            if self.danger && show {
                painter.circle_stroke(
                    c,
                    cfg.collision.danger_radius as f32 * f.scale,
                    Stroke::new(1.0, Color32::from_rgb(230, 150, 150)),
                );
            }
            if self.sonar && show {
                self.draw_sonar(painter, f, w, sensed, i);
            }
            match batch.as_deref_mut() {
                Some(b) => b.triangle(
                    agent_triangle(f, w, i),
                    energy_colour(a.energy[i], cfg.energy.e_max),
                ),
                None => draw_agent(painter, f, w, i, selected == Some(i)),
            }
        }
    }

    fn draw_sonar(
        &self,
        painter: &egui::Painter,
        f: &Frame,
        w: &World,
        sensed: &[(V, f64)],
        i: usize,
    ) {
        let (Some(p), Some(&(pos, heading))) = (w.perceptions().get(i), sensed.get(i)) else {
            return;
        };
        let cfg = w.config();
        let offsets = marsim_core::model::sonar::sonar_offsets(cfg.sonar.spacing_deg);
        for (k, o) in offsets.iter().enumerate() {
            let dir = marsim_core::model::geometry::unit(heading + o.angle);
            let from = pos + dir * cfg.agents.radius;
            let to = from + dir * p.scan.dist[k];
            let hit = p.scan.dist[k] < cfg.sonar.range;
            let col = if hit {
                Color32::from_rgb(0, 150, 200)
            } else {
                Color32::from_rgba_unmultiplied(0, 150, 200, 60)
            };
            painter.line_segment([f.to_screen(from), f.to_screen(to)], Stroke::new(1.0, col));
        }
    }
}

/// Agent `i`'s marker: a triangle pointing along its heading.
fn agent_triangle(f: &Frame, w: &World, i: usize) -> [Pos2; 3] {
    let a = w.agents();
    let c = f.to_screen(a.pos[i]);
    let h = a.heading[i];
    let (s, co) = (h.sin() as f32, h.cos() as f32);
    let fwd = Vec2::new(co, -s);
    let side = Vec2::new(s, co);
    let size = (w.config().agents.radius as f32 * f.scale).max(3.0);
    [
        c + fwd * size * 1.6,
        c - fwd * size + side * size,
        c - fwd * size - side * size,
    ]
}

/// Agent `i`'s marker as a shape of its own, outlined (blue when selected).
fn draw_agent(painter: &egui::Painter, f: &Frame, w: &World, i: usize, selected: bool) {
    let stroke = if selected {
        Stroke::new(2.0, Color32::from_rgb(20, 60, 220))
    } else {
        Stroke::new(0.5, Color32::BLACK)
    };
    let e = w.agents().energy[i];
    painter.add(egui::Shape::convex_polygon(
        agent_triangle(f, w, i).to_vec(),
        energy_colour(e, w.config().energy.e_max),
        stroke,
    ));
}

/// Walls, each stretch of equal colour pink (unsearched) or black (searched)
/// by its search points, drawn as one stroke.
fn draw_walls(painter: &egui::Painter, mut batch: Option<&mut Batch>, f: &Frame, w: &World) {
    let map = w.map();
    let searched = map.searched();
    let width = (0.35 * f.scale).clamp(1.5, 4.0);
    for (s, seg) in w.arena().segments().iter().enumerate() {
        let range = map.segment_points(s as u32);
        let n = range.len().max(1);
        let at = |k: usize| f.to_screen(seg.a + (seg.b - seg.a) * (k as f64 / n as f64));
        for (run, done) in runs(&searched[range]) {
            let col = if done { WALL } else { PINK };
            let (a, b) = (at(run.start), at(run.end));
            match batch.as_deref_mut() {
                Some(bt) => bt.line(a, b, width, col),
                None => {
                    painter.line_segment([a, b], Stroke::new(width, col));
                }
            }
        }
    }
}

/// The agent nearest `p` within `tol` field units.
pub fn pick(w: &World, p: V, tol: f64) -> Option<usize> {
    let a = w.agents();
    let reach = tol + w.config().agents.radius;
    (0..a.len())
        .map(|i| (i, a.pos[i].distance(p)))
        .filter(|&(_, d)| d <= reach)
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .map(|(i, _)| i)
}

/// Where agent `i` is drawn, for tests that click it.
pub fn agent_screen_pos(w: &World, i: usize, view: &FieldView) -> Pos2 {
    view.frame(view.last_rect, w).to_screen(w.agents().pos[i])
}
