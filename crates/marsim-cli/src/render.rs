//! The field as a picture, headless (issue 35): what the window draws, with
//! no display or GPU, through plotters' bitmap backend. Walls in stretches
//! pink (unsearched) or black (searched) by their search points, obstacles
//! light grey, food points orange with an area that shrinks with their
//! energy, and each agent a triangle pointing along its heading, coloured
//! by self-energy from red (none) to green (E_max): the window's palette
//! (`marsim_gui::field`). Python's `World.render` and `_repr_png_`, the RL
//! env's frames, `replay --video` and the reproduction report's
//! `field.png` draw with it.

use anyhow::Result;
use marsim_core::World;
use marsim_core::model::geometry::Vec2;
use marsim_core::record::lineage::Lineages;
use plotters::prelude::*;

/// Unsearched wall, as the window draws it.
pub const PINK: RGBColor = RGBColor(255, 105, 180);
/// Food points.
pub const FOOD: RGBColor = RGBColor(255, 165, 0);
/// Obstacles' fill.
pub const OBSTACLE: RGBColor = RGBColor(235, 235, 235);

/// An RGB picture, row after row from the top, 3 bytes a pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<u8>,
}

/// The colour of an agent with self-energy `energy` of `e_max` (the window's
/// `energy_colour`).
pub fn energy_colour(energy: f64, e_max: f64) -> RGBColor {
    let t = (energy / e_max).clamp(0.0, 1.0);
    RGBColor(
        (220.0 * (1.0 - t) + 30.0 * t) as u8,
        (40.0 * (1.0 - t) + 170.0 * t) as u8,
        60,
    )
}

/// Largest side of a picture, in pixels.
pub const MAX_SIDE: u32 = 8192;

/// What a picture of the field shows, read off a world: the plain data the
/// drawing needs, so that a field kept for later (the report's snapshots)
/// draws with the same code as a live one.
#[derive(Clone, Debug, Default)]
pub struct Scene {
    /// The field's size, in field units.
    pub width: f64,
    pub height: f64,
    /// The step the scene was read at.
    pub step: u64,
    /// The map's rate then (the share of searched points).
    pub map_rate: f64,
    pub obstacles: Vec<Vec<Vec2>>,
    /// Stretches of wall, from a search point's run to the next: ends, and
    /// whether they are searched.
    pub walls: Vec<(Vec2, Vec2, bool)>,
    /// Food points: centre and radius (the area shrinks with the energy left).
    pub food: Vec<(Vec2, f64)>,
    /// Agents: centre, facing (a unit vector) and colour by self-energy.
    pub agents: Vec<(Vec2, Vec2, RGBColor)>,
    /// The agents' radius, in field units.
    pub agent_radius: f64,
}

/// How the agents are coloured.
#[derive(Clone, Copy, Debug)]
pub enum Colouring<'a> {
    /// By self-energy, red (none) to green (E_max): the window's colours.
    Energy,
    /// By founding lineage (eq (10)'s copies followed back to a first
    /// agent), one colour of [`LINEAGE_COLOURS`] per founder.
    Lineage(&'a Lineages),
}

/// The lineages' colours, by founder index (round the list): twelve hues
/// apart from the walls' pink and black and the food's orange.
pub const LINEAGE_COLOURS: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(127, 127, 127),
    RGBColor(214, 39, 40),
    RGBColor(0, 90, 50),
    RGBColor(90, 60, 150),
    RGBColor(0, 70, 140),
    RGBColor(160, 110, 30),
];

/// The colour of lineage `founder`.
pub fn lineage_colour(founder: u32) -> RGBColor {
    LINEAGE_COLOURS[founder as usize % LINEAGE_COLOURS.len()]
}

impl Scene {
    /// What `w` shows now, agents coloured by self-energy.
    pub fn of(w: &World) -> Self {
        Self::coloured(w, Colouring::Energy)
    }

    /// What `w` shows now, agents coloured by `colouring`.
    pub fn coloured(w: &World, colouring: Colouring) -> Self {
        let map = w.map();
        let searched = map.searched();
        let mut walls = Vec::new();
        for (s, seg) in w.arena().segments().iter().enumerate() {
            let range = map.segment_points(s as u32);
            let n = range.len().max(1) as f64;
            let at = |k: usize| seg.a + (seg.b - seg.a) * (k as f64 / n);
            let mut start = 0;
            for run in searched[range].chunk_by(|a, b| a == b) {
                let end = start + run.len();
                walls.push((at(start), at(end), run[0]));
                start = end;
            }
        }
        let cfg = w.config();
        let full = cfg.food.energy.max(1e-9);
        let food = w
            .food()
            .points()
            .iter()
            .map(|f| {
                let r = cfg.food.radius * (f.energy / full).clamp(0.05, 1.0).sqrt();
                (f.pos, r.max(0.3))
            })
            .collect();
        let a = w.agents();
        let agents = (0..a.len())
            .map(|i| {
                let colour = match colouring {
                    Colouring::Lineage(l) if i < l.sizes().len() => lineage_colour(l.lineage_of(i)),
                    _ => energy_colour(a.energy[i], cfg.energy.e_max),
                };
                (a.pos[i], a.facing[i], colour)
            })
            .collect();
        Self {
            width: w.arena().width(),
            height: w.arena().height(),
            step: w.step_count(),
            map_rate: map.rate(),
            obstacles: w.arena().obstacles().to_vec(),
            walls,
            food,
            agents,
            agent_radius: cfg.agents.radius,
        }
    }
}

/// `w` now, `width` pixels wide (8 to [`MAX_SIDE`]), as tall as the
/// field's proportions make it.
pub fn render(w: &World, width: u32) -> Result<Picture> {
    render_coloured(w, width, Colouring::Energy)
}

/// [`render`], the agents coloured by `colouring`.
pub fn render_coloured(w: &World, width: u32, colouring: Colouring) -> Result<Picture> {
    if !(8..=MAX_SIDE).contains(&width) {
        return Err(crate::error::input(format!(
            "invalid value for `width`: {width} (allowed: a whole number from 8 to {MAX_SIDE})"
        )));
    }
    let scene = Scene::coloured(w, colouring);
    let scale = f64::from(width) / scene.width;
    let height = ((scene.height * scale).round() as u32).clamp(8, MAX_SIDE);
    let mut rgb = vec![255u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, (width, height)).into_drawing_area();
        draw(&root, &scene, scale, scale).map_err(crate::reproduction::plot_error)?;
        root.present().map_err(crate::reproduction::plot_error)?;
    }
    Ok(Picture { width, height, rgb })
}

/// Draws `scene` on `area`, the field's origin at the area's lower left
/// corner, `sx` and `sy` pixels a field unit across and up.
pub fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    scene: &Scene,
    sx: f64,
    sy: f64,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let px = |p: Vec2| {
        (
            (p.x * sx).round() as i32,
            ((scene.height - p.y) * sy).round() as i32,
        )
    };
    let scale = sx.min(sy);
    for o in &scene.obstacles {
        let ring: Vec<(i32, i32)> = o.iter().map(|&p| px(p)).collect();
        area.draw(&Polygon::new(ring, OBSTACLE.filled()))?;
    }
    let stroke = (0.35 * scale).clamp(1.5, 4.0).round() as u32;
    for &(a, b, searched) in &scene.walls {
        let col = if searched { BLACK } else { PINK };
        area.draw(&PathElement::new(
            vec![px(a), px(b)],
            col.stroke_width(stroke),
        ))?;
    }
    for &(c, r) in &scene.food {
        let r = ((r * scale).round() as i32).max(2);
        area.draw(&Circle::new(px(c), r, FOOD.filled()))?;
    }
    let size = (scene.agent_radius * scale).max(3.0);
    for &(c, f, colour) in &scene.agents {
        let side = Vec2::new(-f.y, f.x);
        let corner = |along: f64, across: f64| px(c + (f * along + side * across) * (size / scale));
        let tri = vec![corner(1.6, 0.0), corner(-1.0, 1.0), corner(-1.0, -1.0)];
        area.draw(&Polygon::new(tri.clone(), colour.filled()))?;
        let mut ring = tri.clone();
        ring.push(tri[0]);
        area.draw(&PathElement::new(ring, BLACK.stroke_width(1)))?;
    }
    Ok(())
}

/// `p` as PNG bytes.
pub fn png(p: &Picture) -> Result<Vec<u8>> {
    let img = image::RgbImage::from_raw(p.width, p.height, p.rgb.clone()).ok_or_else(|| {
        anyhow::anyhow!(
            "a picture of {}×{} with {} bytes",
            p.width,
            p.height,
            p.rgb.len()
        )
    })?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png)?;
    Ok(out.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pixels of exactly `c`.
    fn count(p: &Picture, c: RGBColor) -> usize {
        p.rgb
            .chunks_exact(3)
            .filter(|x| x[0] == c.0 && x[1] == c.1 && x[2] == c.2)
            .count()
    }

    #[test]
    fn a_fresh_field_shows_pink_walls_food_and_agents_in_the_palette() {
        let mut w = World::new(marsim_core::config::preset("2").unwrap()).unwrap();
        let p = render(&w, 600).unwrap();
        // 110 × 110: a square picture.
        assert_eq!((p.width, p.height, p.rgb.len()), (600, 600, 600 * 600 * 3));
        assert!(count(&p, PINK) > 2000, "pink walls: {}", count(&p, PINK));
        assert!(count(&p, FOOD) > 50, "food: {}", count(&p, FOOD));
        // Agents start at E_max: green.
        let full = energy_colour(200.0, 200.0);
        assert!(count(&p, full) > 20 * 20, "agents: {}", count(&p, full));
        assert!(
            count(&p, BLACK) < count(&p, PINK),
            "hardly a wall searched yet"
        );
        for _ in 0..400 {
            w.step();
        }
        let later = render(&w, 600).unwrap();
        assert!(
            count(&later, BLACK) > count(&p, BLACK) + 500,
            "searched walls turn black"
        );
        assert_eq!(&png(&later).unwrap()[1..4], b"PNG");
    }

    #[test]
    fn agents_coloured_by_lineage_take_their_founders_colour() {
        let mut cfg = marsim_core::config::preset("2").unwrap();
        cfg.energy.loss_per_step = 1.5; // deaths, so eq (10) copies
        let mut w = World::new(cfg).unwrap();
        let mut lineages = Lineages::new(w.agents().len());
        for _ in 0..400 {
            w.step();
            lineages.record(w.deaths());
        }
        let scene = Scene::coloured(&w, Colouring::Lineage(&lineages));
        for (i, &(_, _, c)) in scene.agents.iter().enumerate() {
            assert_eq!(c, lineage_colour(lineages.lineage_of(i)), "agent {i}");
        }
        let left = lineages.sizes().iter().filter(|&&n| n > 0).count();
        assert!(
            left < w.agents().len(),
            "some lineages died out: {left} left"
        );
        let p = render_coloured(&w, 300, Colouring::Lineage(&lineages)).unwrap();
        let founder = (0..w.agents().len())
            .max_by_key(|&k| lineages.sizes()[k])
            .unwrap();
        assert!(
            count(&p, lineage_colour(founder as u32)) > 20,
            "the largest lineage shows"
        );
        assert_eq!(
            count(&p, energy_colour(200.0, 200.0)),
            0,
            "no energy colours"
        );
    }

    #[test]
    fn a_bad_width_is_refused_by_name() {
        let w = World::new(marsim_core::config::preset("2").unwrap()).unwrap();
        let e = render(&w, 3).unwrap_err().to_string();
        assert!(
            e.contains("`width`: 3 (allowed: a whole number from 8 to 8192)"),
            "{e}"
        );
    }
}
