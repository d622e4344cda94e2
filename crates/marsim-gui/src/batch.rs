//! The field's level of detail for big swarms and tiled fields: many small
//! shapes drawn as one untextured mesh, without the outlines and the
//! anti-aliasing fringe that egui adds to every shape of its own.
//!
//! With software GL (Mesa's llvmpipe, as under Xvfb), the cost of a frame is
//! the number of triangles set up plus the pixels they cover; one shape per
//! agent costs six triangles or more, a batched agent one. Shapes wholly
//! outside the view are left out, and a wall is drawn in [`runs`] of one
//! colour rather than piece by piece.

use eframe::egui::{self, Color32, Mesh, Pos2, Rect, Vec2};

/// One mesh, filled shape by shape, then painted at once.
pub struct Batch {
    mesh: Mesh,
    view: Rect,
}

impl Batch {
    /// An empty batch for shapes seen through `view` (screen points).
    pub fn new(view: Rect) -> Self {
        Self {
            mesh: Mesh::default(),
            view,
        }
    }

    /// Whether a shape around `c` of half-size `r` can be seen.
    fn visible(&self, c: Pos2, r: f32) -> bool {
        self.view.expand(r).contains(c)
    }

    /// A filled triangle; left out when it lies beyond the view.
    pub fn triangle(&mut self, p: [Pos2; 3], colour: Color32) {
        let bounds = Rect::from_points(&p);
        if !bounds.intersects(self.view) {
            return;
        }
        let m = &mut self.mesh;
        let base = m.vertices.len() as u32;
        for q in p {
            m.colored_vertex(q, colour);
        }
        m.add_triangle(base, base + 1, base + 2);
    }

    /// A filled square of half-size `r` at `c`, on its corner.
    pub fn diamond(&mut self, c: Pos2, r: f32, colour: Color32) {
        if !self.visible(c, r) {
            return;
        }
        let (dx, dy) = (Vec2::new(r, 0.0), Vec2::new(0.0, r));
        self.quad([c - dx, c - dy, c + dx, c + dy], colour);
    }

    /// A straight stroke from `a` to `b`, `width` points wide, square ends.
    pub fn line(&mut self, a: Pos2, b: Pos2, width: f32, colour: Color32) {
        if !Rect::from_two_pos(a, b).expand(width).intersects(self.view) {
            return;
        }
        let d = b - a;
        let len = d.length();
        if len <= f32::EPSILON {
            return self.diamond(a, width * 0.5, colour);
        }
        let n = Vec2::new(-d.y, d.x) * (0.5 * width / len);
        self.quad([a + n, b + n, b - n, a - n], colour);
    }

    fn quad(&mut self, p: [Pos2; 4], colour: Color32) {
        let m = &mut self.mesh;
        let base = m.vertices.len() as u32;
        for q in p {
            m.colored_vertex(q, colour);
        }
        m.add_triangle(base, base + 1, base + 2);
        m.add_triangle(base, base + 2, base + 3);
    }

    /// Triangles in the batch.
    #[cfg(test)]
    fn triangles(&self) -> usize {
        self.mesh.indices.len() / 3
    }

    /// Paints the batch as one shape.
    pub fn paint(self, painter: &egui::Painter) {
        if !self.mesh.is_empty() {
            painter.add(egui::Shape::mesh(self.mesh));
        }
    }
}

/// The stretches of equal `flags`, in order, each with its flag.
pub fn runs(flags: &[bool]) -> impl Iterator<Item = (std::ops::Range<usize>, bool)> + '_ {
    let mut start = 0;
    (1..=flags.len()).filter_map(move |k| {
        if k < flags.len() && flags[k] == flags[start] {
            return None;
        }
        let run = start..k;
        start = k;
        Some((run.clone(), flags[run.start]))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view() -> Rect {
        Rect::from_min_max(Pos2::new(0.0, 0.0), Pos2::new(100.0, 100.0))
    }

    #[test]
    fn shapes_beyond_the_view_are_left_out() {
        let mut b = Batch::new(view());
        b.diamond(Pos2::new(50.0, 50.0), 2.0, Color32::RED);
        b.diamond(Pos2::new(150.0, 50.0), 2.0, Color32::RED);
        // Half in: kept.
        b.diamond(Pos2::new(101.0, 50.0), 2.0, Color32::RED);
        b.triangle(
            [
                Pos2::new(-10.0, -10.0),
                Pos2::new(-5.0, -10.0),
                Pos2::new(-5.0, -5.0),
            ],
            Color32::RED,
        );
        b.line(
            Pos2::new(-50.0, 50.0),
            Pos2::new(200.0, 50.0),
            1.0,
            Color32::RED,
        );
        b.line(
            Pos2::new(-50.0, 150.0),
            Pos2::new(200.0, 150.0),
            1.0,
            Color32::RED,
        );
        // Two diamonds and the crossing line, two triangles each.
        assert_eq!(b.triangles(), 6);
    }

    #[test]
    fn a_line_is_a_quad_of_its_width() {
        let mut b = Batch::new(view());
        b.line(
            Pos2::new(10.0, 10.0),
            Pos2::new(30.0, 10.0),
            4.0,
            Color32::RED,
        );
        let ys: Vec<f32> = b.mesh.vertices.iter().map(|v| v.pos.y).collect();
        assert_eq!(ys, vec![12.0, 12.0, 8.0, 8.0]);
        let xs: Vec<f32> = b.mesh.vertices.iter().map(|v| v.pos.x).collect();
        assert_eq!(xs, vec![10.0, 30.0, 30.0, 10.0]);
    }

    #[test]
    fn walls_are_drawn_in_runs_of_one_colour() {
        let got: Vec<_> = runs(&[true, true, false, true, true, true]).collect();
        assert_eq!(got, vec![(0..2, true), (2..3, false), (3..6, true)]);
        assert_eq!(runs(&[false]).collect::<Vec<_>>(), vec![(0..1, false)]);
        assert_eq!(runs(&[]).count(), 0);
    }
}
