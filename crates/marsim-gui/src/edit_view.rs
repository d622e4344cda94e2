//! The window's Edit mode: the scenario editor drawn over the field, with
//! its tools (add an obstacle vertex by vertex, place food, move, delete),
//! undo and redo, the live validation message beside the field, and TOML
//! files to save and open. An invalid layout cannot be run.

use std::path::PathBuf;

use eframe::egui::{self, Color32, Pos2, Rect, Sense, Stroke, Vec2};
use marsim_core::Config;

use crate::editor::Editor;
use crate::files::Opened;

/// What a click does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Tool {
    /// Adds a vertex to the obstacle being drawn.
    Obstacle,
    /// Places a food point.
    Food,
    /// Drags a vertex, a food point or the start region.
    Move,
    /// Removes a vertex (a triangle's whole obstacle), a food point, or the
    /// obstacle clicked inside.
    Delete,
}

/// What is being dragged.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Handle {
    Vertex(usize, usize),
    Food(usize),
    Start,
}

/// What the editor asks of the window.
pub enum Action {
    /// Run this configuration (a valid layout).
    Run(Box<Config>),
    /// Leave the editor, keeping the run as it was.
    Leave,
    /// Open a scenario TOML (the file named, or the browser's picker).
    Open,
}

/// The editor and its view.
pub struct EditView {
    pub editor: Editor,
    pub tool: Tool,
    /// The TOML file Save and Open use.
    pub file: String,
    pub status: String,
    drag: Option<(Handle, Pos2)>,
    /// Field → screen: origin (screen), scale, field size.
    frame: (Pos2, f32, [f64; 2]),
}

/// Screen points within which a click takes a vertex or a food point.
const PICK: f32 = 8.0;

impl EditView {
    /// Edits the field of `cfg`.
    pub fn new(cfg: &Config) -> Self {
        Self {
            editor: Editor::new(cfg),
            tool: Tool::Obstacle,
            file: "marsim-export/layout.toml".into(),
            status: String::new(),
            drag: None,
            frame: (Pos2::ZERO, 1.0, [cfg.field.width, cfg.field.height]),
        }
    }

    /// Takes an opened scenario file (or why it could not be read).
    pub fn opened(&mut self, file: Result<Opened, String>) {
        self.status =
            match file.and_then(|(name, b)| self.editor.open_bytes(&name, &b).map(|()| name)) {
                Ok(name) => format!("opened {name}"),
                Err(e) => e,
            };
    }

    /// Where field point `p` was drawn in the last frame.
    pub fn to_screen(&self, p: [f64; 2]) -> Pos2 {
        let (o, s, [_, h]) = self.frame;
        Pos2::new(o.x + p[0] as f32 * s, o.y + (h - p[1]) as f32 * s)
    }

    fn to_field(&self, q: Pos2) -> [f64; 2] {
        let (o, s, [_, h]) = self.frame;
        [f64::from((q.x - o.x) / s), h - f64::from((q.y - o.y) / s)]
    }

    /// The editor's controls and field; returns what the window must do.
    pub fn show(&mut self, ui: &mut egui::Ui) -> Option<Action> {
        let mut action = None;
        ui.horizontal_wrapped(|ui| {
            for (t, name) in [
                (Tool::Obstacle, "add obstacle vertices"),
                (Tool::Food, "place food"),
                (Tool::Move, "move"),
                (Tool::Delete, "delete"),
            ] {
                ui.radio_value(&mut self.tool, t, name);
            }
            let e = &mut self.editor;
            if ui
                .add_enabled(e.open.len() >= 3, egui::Button::new("close obstacle"))
                .clicked()
                || ui.input(|i| i.key_pressed(egui::Key::Enter)) && e.open.len() >= 3
            {
                e.close_obstacle();
            }
            if ui.button("Undo").clicked() {
                e.undo();
            }
            if ui.button("Redo").clicked() {
                e.redo();
            }
            ui.separator();
            if ui
                .add_enabled(e.is_valid(), egui::Button::new("Run this layout"))
                .clicked()
            {
                action = Some(Action::Run(Box::new(e.config())));
            }
            if ui.button("Leave editor").clicked() {
                action = Some(Action::Leave);
            }
        });
        ui.horizontal(|ui| {
            let label = ui.label("file");
            ui.add(egui::TextEdit::singleline(&mut self.file).desired_width(260.0))
                .labelled_by(label.id);
            let path = PathBuf::from(&self.file);
            if ui.button("Save TOML").clicked() {
                self.status = match self.editor.save(&path) {
                    Ok(()) => format!("wrote {}", path.display()),
                    Err(e) => e,
                };
            }
            if ui.button("Open TOML").clicked() {
                action = Some(Action::Open);
            }
            ui.label(&self.status);
        });
        match &self.editor.problem {
            Some(p) => ui.colored_label(Color32::from_rgb(200, 40, 40), format!("cannot run: {p}")),
            None => ui.colored_label(Color32::from_rgb(30, 140, 60), "layout OK"),
        };
        self.field(ui);
        action
    }

    fn field(&mut self, ui: &mut egui::Ui) {
        let (resp, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
        let r = resp.rect;
        let [w, h] = self.frame.2;
        let s = (r.width() / w as f32).min(r.height() / h as f32) * 0.96;
        let origin = r.center() - Vec2::new(w as f32, h as f32) * (s / 2.0);
        self.frame = (origin, s, [w, h]);
        self.input(&resp);
        let painter = painter.with_clip_rect(r);
        let to = |p: [f64; 2]| self.to_screen(p);
        painter.rect_stroke(
            Rect::from_two_pos(to([0.0, 0.0]), to([w, h])),
            0.0,
            Stroke::new(2.0, Color32::BLACK),
            egui::StrokeKind::Middle,
        );
        let d = &self.editor.draft;
        let st = d.start;
        painter.rect_filled(
            Rect::from_two_pos(to(st.min), to(st.max)),
            0.0,
            Color32::from_rgba_unmultiplied(60, 170, 90, 50),
        );
        for ob in &d.obstacles {
            let pts: Vec<Pos2> = ob.iter().map(|&p| to(p)).collect();
            painter.add(egui::Shape::closed_line(
                pts.clone(),
                Stroke::new(2.0, Color32::BLACK),
            ));
            for q in pts {
                painter.rect_filled(
                    Rect::from_center_size(q, Vec2::splat(6.0)),
                    0.0,
                    Color32::DARK_GRAY,
                );
            }
        }
        let open: Vec<Pos2> = self.editor.open.iter().map(|&p| to(p)).collect();
        painter.add(egui::Shape::line(
            open.clone(),
            Stroke::new(2.0, Color32::from_rgb(20, 60, 220)),
        ));
        for q in open {
            painter.circle_filled(q, 4.0, Color32::from_rgb(20, 60, 220));
        }
        for &f in &d.food {
            painter.circle_filled(to(f), 6.0, Color32::from_rgb(255, 165, 0));
        }
    }

    /// The handle nearest to `q` on screen, within [`PICK`].
    fn pick(&self, q: Pos2) -> Option<Handle> {
        let d = &self.editor.draft;
        let near = |p: [f64; 2]| self.to_screen(p).distance(q);
        let vertex = d
            .obstacles
            .iter()
            .enumerate()
            .flat_map(|(o, ob)| ob.iter().enumerate().map(move |(v, &p)| (o, v, p)))
            .map(|(o, v, p)| (near(p), Handle::Vertex(o, v)));
        let food = d
            .food
            .iter()
            .enumerate()
            .map(|(k, &p)| (near(p), Handle::Food(k)));
        vertex
            .chain(food)
            .filter(|(dist, _)| *dist <= PICK)
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, h)| h)
    }

    fn input(&mut self, resp: &egui::Response) {
        if self.tool == Tool::Move {
            // From where the button went down, not where the drag was
            // recognised (a few points further).
            let origin = resp.ctx.input(|i| i.pointer.press_origin());
            if resp.drag_started()
                && let Some(q) = origin.or(resp.interact_pointer_pos())
            {
                let [x, y] = self.to_field(q);
                let st = self.editor.draft.start;
                let in_start =
                    (st.min[0]..=st.max[0]).contains(&x) && (st.min[1]..=st.max[1]).contains(&y);
                self.drag = self
                    .pick(q)
                    .or(in_start.then_some(Handle::Start))
                    .map(|h| (h, q));
            }
            if resp.drag_stopped()
                && let (Some((h, from)), Some(to)) = (self.drag.take(), resp.interact_pointer_pos())
            {
                let p = self.to_field(to);
                let [fx, fy] = self.to_field(from);
                match h {
                    Handle::Vertex(o, v) => self.editor.move_vertex(o, v, p),
                    Handle::Food(k) => self.editor.move_food(k, p),
                    Handle::Start => self.editor.move_start(p[0] - fx, p[1] - fy),
                }
            }
            return;
        }
        let Some(q) = resp
            .clicked()
            .then(|| resp.interact_pointer_pos())
            .flatten()
        else {
            return;
        };
        let p = self.to_field(q);
        match self.tool {
            Tool::Obstacle => self.editor.add_vertex(p),
            Tool::Food => self.editor.add_food(p),
            Tool::Delete => match self.pick(q) {
                Some(Handle::Vertex(o, v)) => self.editor.delete_vertex(o, v),
                Some(Handle::Food(k)) => self.editor.delete_food(k),
                _ => {
                    let inside = self.editor.draft.obstacles.iter().position(|ob| {
                        let poly: Vec<marsim_core::model::geometry::Vec2> = ob
                            .iter()
                            .map(|v| marsim_core::model::geometry::Vec2::new(v[0], v[1]))
                            .collect();
                        marsim_core::model::geometry::point_in_polygon(
                            marsim_core::model::geometry::Vec2::new(p[0], p[1]),
                            &poly,
                        )
                    });
                    if let Some(o) = inside {
                        self.editor.delete_obstacle(o);
                    }
                }
            },
            Tool::Move => {}
        }
    }
}
