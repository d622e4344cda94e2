//! The scenario editor's model: a draft of the field (section 4.1's
//! obstacles, food points and start region) edited step by step, with undo
//! and redo, and checked live by the same `Config::validate` as every run.
//! No drawing here: `edit_view.rs` draws it and turns clicks into these
//! edits.

use std::path::Path;

use marsim_core::Config;
use marsim_core::config::{Obstacle, Rect};

/// What can be edited.
#[derive(Clone, Debug, PartialEq)]
pub struct Draft {
    /// The obstacles' vertices.
    pub obstacles: Vec<Vec<[f64; 2]>>,
    /// The food points.
    pub food: Vec<[f64; 2]>,
    /// The start region.
    pub start: Rect,
}

/// A draft with its history and the configuration around it.
pub struct Editor {
    base: Config,
    /// The layout as edited so far.
    pub draft: Draft,
    /// The obstacle being drawn, vertex by vertex.
    pub open: Vec<[f64; 2]>,
    undo: Vec<Draft>,
    redo: Vec<Draft>,
    /// Why the draft cannot run (`None`: it can).
    pub problem: Option<String>,
}

/// Most undo steps kept.
const HISTORY: usize = 500;

impl Editor {
    /// Edits the field of `cfg` (its other keys are kept as they are).
    pub fn new(cfg: &Config) -> Self {
        let draft = Draft {
            obstacles: cfg
                .field
                .obstacles
                .iter()
                .map(|o| o.vertices.clone())
                .collect(),
            food: cfg.food.positions.clone(),
            start: cfg.field.start_region,
        };
        let mut e = Self {
            base: cfg.clone(),
            draft,
            open: Vec::new(),
            undo: Vec::new(),
            redo: Vec::new(),
            problem: None,
        };
        e.check();
        e
    }

    /// The configuration of the draft.
    pub fn config(&self) -> Config {
        let mut cfg = self.base.clone();
        cfg.field.obstacles = self
            .draft
            .obstacles
            .iter()
            .map(|v| Obstacle {
                vertices: v.clone(),
            })
            .collect();
        cfg.food.positions = self.draft.food.clone();
        cfg.field.start_region = self.draft.start;
        cfg
    }

    /// Validates the draft, as a run would: `problem` says why it can't run.
    pub fn check(&mut self) {
        self.problem = self.config().validate().err().map(|e| e.to_string());
    }

    /// Whether the draft can run.
    pub fn is_valid(&self) -> bool {
        self.problem.is_none()
    }

    /// Makes one edit, undoably, and checks the result.
    fn edit(&mut self, f: impl FnOnce(&mut Draft)) {
        let before = self.draft.clone();
        f(&mut self.draft);
        if self.draft != before {
            self.undo.push(before);
            if self.undo.len() > HISTORY {
                self.undo.remove(0);
            }
            self.redo.clear();
            self.check();
        }
    }

    /// Adds a vertex to the obstacle being drawn.
    pub fn add_vertex(&mut self, p: [f64; 2]) {
        self.open.push(p);
    }

    /// Closes the obstacle being drawn (three vertices or more) into the
    /// draft; returns whether there was one.
    pub fn close_obstacle(&mut self) -> bool {
        if self.open.len() < 3 {
            return false;
        }
        let poly = std::mem::take(&mut self.open);
        self.edit(|d| d.obstacles.push(poly));
        true
    }

    /// Places a food point.
    pub fn add_food(&mut self, p: [f64; 2]) {
        self.edit(|d| d.food.push(p));
    }

    /// Moves vertex `v` of obstacle `o` to `p`.
    pub fn move_vertex(&mut self, o: usize, v: usize, p: [f64; 2]) {
        self.edit(|d| {
            if let Some(q) = d.obstacles.get_mut(o).and_then(|ob| ob.get_mut(v)) {
                *q = p;
            }
        });
    }

    /// Deletes vertex `v` of obstacle `o`; a triangle loses the obstacle.
    pub fn delete_vertex(&mut self, o: usize, v: usize) {
        self.edit(|d| match d.obstacles.get_mut(o) {
            Some(ob) if ob.len() > 3 && v < ob.len() => {
                ob.remove(v);
            }
            Some(_) => {
                d.obstacles.remove(o);
            }
            None => {}
        });
    }

    /// Deletes obstacle `o`.
    pub fn delete_obstacle(&mut self, o: usize) {
        self.edit(|d| {
            if o < d.obstacles.len() {
                d.obstacles.remove(o);
            }
        });
    }

    /// Moves food point `k` to `p`.
    pub fn move_food(&mut self, k: usize, p: [f64; 2]) {
        self.edit(|d| {
            if let Some(q) = d.food.get_mut(k) {
                *q = p;
            }
        });
    }

    /// Removes food point `k`.
    pub fn delete_food(&mut self, k: usize) {
        self.edit(|d| {
            if k < d.food.len() {
                d.food.remove(k);
            }
        });
    }

    /// Moves the start region by `(dx, dy)`.
    pub fn move_start(&mut self, dx: f64, dy: f64) {
        self.edit(|d| {
            d.start.min = [d.start.min[0] + dx, d.start.min[1] + dy];
            d.start.max = [d.start.max[0] + dx, d.start.max[1] + dy];
        });
    }

    /// Undoes the last edit; returns whether there was one.
    pub fn undo(&mut self) -> bool {
        let Some(d) = self.undo.pop() else {
            return false;
        };
        self.redo.push(std::mem::replace(&mut self.draft, d));
        self.check();
        true
    }

    /// Redoes the last undone edit; returns whether there was one.
    pub fn redo(&mut self) -> bool {
        let Some(d) = self.redo.pop() else {
            return false;
        };
        self.undo.push(std::mem::replace(&mut self.draft, d));
        self.check();
        true
    }

    /// Writes the draft's whole configuration as TOML (what `marsim run
    /// --config` takes), whole; refused while the draft cannot run.
    pub fn save(&self, path: &Path) -> Result<(), String> {
        if let Some(p) = &self.problem {
            return Err(format!("not saved: this layout cannot run: {p}"));
        }
        let text = self.config().to_toml().map_err(|e| e.to_string())?;
        crate::export::write_atomic(path, text.as_bytes()).map_err(|e| e.to_string())
    }

    /// Opens a configuration file: its field becomes the draft (undoably),
    /// its other keys the ones kept around it.
    pub fn open_file(&mut self, path: &Path) -> Result<(), String> {
        let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        self.open_bytes(&path.display().to_string(), &bytes)
    }

    /// [`Editor::open_file`] of a file's bytes (from the browser's picker),
    /// `name` heading an error.
    pub fn open_bytes(&mut self, name: &str, bytes: &[u8]) -> Result<(), String> {
        let text = std::str::from_utf8(bytes).map_err(|_| format!("{name}: not UTF-8 text"))?;
        let cfg = Config::from_toml(text).map_err(|e| format!("{name}: {e}"))?;
        let next = Self::new(&cfg);
        self.base = next.base;
        self.open.clear();
        self.edit(|d| *d = next.draft);
        self.check();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use marsim_core::config::preset;

    fn editor() -> Editor {
        Editor::new(&preset("2").expect("preset 2"))
    }

    #[test]
    fn edits_undo_and_redo_in_order() {
        let mut e = editor();
        let start = e.draft.clone();
        let (w, h) = (e.config().field.width, e.config().field.height);
        e.add_food([0.9 * w, 0.1 * h]);
        e.move_start(1.0, 0.0);
        assert_eq!(e.draft.food.len(), start.food.len() + 1);
        assert!(e.undo());
        assert_eq!(e.draft.start, start.start);
        assert!(e.undo());
        assert_eq!(e.draft, start);
        assert!(!e.undo());
        assert!(e.redo() && e.redo() && !e.redo());
        assert_eq!(e.draft.start.min[0], start.start.min[0] + 1.0);
        // A new edit forgets what was undone.
        e.undo();
        e.delete_food(0);
        assert!(!e.redo());
    }

    #[test]
    fn a_polygon_needs_three_vertices_and_a_triangle_loses_no_vertex() {
        let mut e = editor();
        let n = e.draft.obstacles.len();
        e.add_vertex([5.0, 5.0]);
        e.add_vertex([9.0, 5.0]);
        assert!(!e.close_obstacle(), "two vertices make no obstacle");
        e.add_vertex([7.0, 9.0]);
        assert!(e.close_obstacle());
        assert_eq!(e.draft.obstacles.len(), n + 1);
        e.delete_vertex(n, 0);
        assert_eq!(
            e.draft.obstacles.len(),
            n,
            "a triangle without a vertex is gone"
        );
    }

    #[test]
    fn an_overlapping_obstacle_is_a_problem_until_undone() {
        let mut e = editor();
        assert!(e.is_valid(), "{:?}", e.problem);
        let first = e.draft.obstacles[0].clone();
        for v in &first {
            e.add_vertex([v[0] + 0.5, v[1] + 0.5]);
        }
        e.close_obstacle();
        let p = e.problem.clone().expect("overlap refused");
        assert!(p.contains("field.obstacles"), "{p}");
        assert!(e.save(Path::new("/nonexistent/x.toml")).is_err());
        e.undo();
        assert!(e.is_valid());
    }
}
