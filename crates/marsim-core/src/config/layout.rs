//! Validation of the field's geometry (section 4.1): obstacles are simple
//! polygons inside the field and apart from each other, food points lie
//! outside every obstacle, and the regions lie inside the field.

use super::validate::{count, limits};
use super::{Config, ConfigError, Rect};
use crate::model::geometry::{
    Segment, Vec2, point_in_polygon, polygon_area, polygon_edges, polygon_self_intersects,
};

fn point_in_field(key: &str, p: [f64; 2], w: f64, h: f64) -> Result<(), ConfigError> {
    let inside =
        p.iter().all(|c| c.is_finite()) && p[0] > 0.0 && p[0] < w && p[1] > 0.0 && p[1] < h;
    if inside {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            key,
            format!("{p:?}"),
            format!(
                "a point strictly inside the field (0, field.width = {w}) × (0, field.height = {h})"
            ),
        ))
    }
}

fn rect_in_field(key: &str, r: &Rect, w: f64, h: f64) -> Result<(), ConfigError> {
    let ok = r.min.iter().chain(&r.max).all(|c| c.is_finite())
        && r.min[0] >= 0.0
        && r.min[1] >= 0.0
        && r.max[0] <= w
        && r.max[1] <= h
        && r.min[0] < r.max[0]
        && r.min[1] < r.max[1];
    if ok {
        Ok(())
    } else {
        Err(ConfigError::invalid(
            key,
            format!("min = {:?}, max = {:?}", r.min, r.max),
            format!("min < max, both within [0, field.width = {w}] × [0, field.height = {h}]"),
        ))
    }
}

impl Config {
    pub(super) fn validate_layout(&self) -> Result<(), ConfigError> {
        let f = &self.field;
        let (w, h) = (f.width, f.height);
        rect_in_field("field.start_region", &f.start_region, w, h)?;
        if let Some(r) = &self.food.respawn_region {
            rect_in_field("food.respawn_region", r, w, h)?;
        }
        count("field.obstacles", f.obstacles.len(), 0, limits::OBSTACLES)?;
        let total: usize = f.obstacles.iter().map(|o| o.vertices.len()).sum();
        if total > limits::VERTICES {
            return Err(ConfigError::invalid(
                "field.obstacles",
                format!("{total} vertices"),
                format!("at most {} vertices in all", limits::VERTICES),
            ));
        }
        let mut polys: Vec<Vec<Vec2>> = Vec::with_capacity(f.obstacles.len());
        let mut perimeter = 0.0;
        for (i, o) in f.obstacles.iter().enumerate() {
            let key = format!("field.obstacles[{i}].vertices");
            if o.vertices.len() < 3 {
                return Err(ConfigError::invalid(
                    key,
                    format!("{} vertices", o.vertices.len()),
                    "at least 3 vertices",
                ));
            }
            for (j, v) in o.vertices.iter().enumerate() {
                point_in_field(&format!("{key}[{j}]"), *v, w, h)?;
            }
            let poly: Vec<Vec2> = o.vertices.iter().map(|v| Vec2::new(v[0], v[1])).collect();
            if polygon_self_intersects(&poly) || polygon_area(&poly).abs() <= 0.0 {
                return Err(ConfigError::invalid(
                    key,
                    format!("{:?}", o.vertices),
                    "a simple polygon: no edge may cross or touch another",
                ));
            }
            for (k, other) in polys.iter().enumerate() {
                if polygons_overlap(&poly, other) {
                    return Err(ConfigError::invalid(
                        format!("field.obstacles[{i}]"),
                        format!("{:?}", o.vertices),
                        format!("an obstacle that does not touch or overlap field.obstacles[{k}]"),
                    ));
                }
            }
            perimeter += polygon_edges(&poly).map(|e| e.length()).sum::<f64>();
            polys.push(poly);
        }
        // Every tile's walls, and the outer walls of the whole field.
        let [tx, ty] = f.tiles.map(|t| t as f64);
        let perimeter = tx * ty * perimeter + 2.0 * (tx * w + ty * h);
        let points = perimeter / self.map.spacing;
        if points > limits::SEARCH_POINTS {
            return Err(ConfigError::invalid(
                "map.spacing",
                self.map.spacing,
                format!(
                    "at least {} here: wall length / spacing must stay ≤ {:e} search points",
                    perimeter / limits::SEARCH_POINTS,
                    limits::SEARCH_POINTS
                ),
            ));
        }
        count(
            "food.positions",
            self.food.positions.len(),
            1,
            limits::FOOD_POINTS / (f.tiles[0] * f.tiles[1]),
        )?;
        for (i, p) in self.food.positions.iter().enumerate() {
            let key = format!("food.positions[{i}]");
            point_in_field(&key, *p, w, h)?;
            let v = Vec2::new(p[0], p[1]);
            if let Some(k) = polys.iter().position(|poly| {
                point_in_polygon(v, poly) || polygon_edges(poly).any(|e| e.distance_to(v) == 0.0)
            }) {
                return Err(ConfigError::invalid(
                    key,
                    format!("{p:?}"),
                    format!("a point outside every obstacle; it lies in field.obstacles[{k}]"),
                ));
            }
        }
        Ok(())
    }
}

/// Whether two simple polygons touch or one contains the other.
fn polygons_overlap(a: &[Vec2], b: &[Vec2]) -> bool {
    let bbox = |p: &[Vec2]| {
        p.iter().fold(
            (Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), v| (lo.min(*v), hi.max(*v)),
        )
    };
    let (alo, ahi) = bbox(a);
    let (blo, bhi) = bbox(b);
    if alo.x > bhi.x || blo.x > ahi.x || alo.y > bhi.y || blo.y > ahi.y {
        return false;
    }
    let edges_b: Vec<Segment> = polygon_edges(b).collect();
    polygon_edges(a).any(|e| edges_b.iter().any(|f| e.intersects(f)))
        || point_in_polygon(a[0], b)
        || point_in_polygon(b[0], a)
}

#[cfg(test)]
mod tests {
    use crate::config::Obstacle;
    use crate::config::validate::key_of;

    #[test]
    fn rejects_bad_geometry() {
        let mut c = crate::config::pre_calibration();
        c.field.obstacles.push(Obstacle {
            vertices: vec![[1.0, 1.0], [2.0, 2.0]],
        });
        assert_eq!(key_of(&c), "field.obstacles[5].vertices");
        let mut c = crate::config::pre_calibration();
        c.field.obstacles[0].vertices[0] = [150.0, 50.0];
        assert_eq!(key_of(&c), "field.obstacles[0].vertices[0]");
        let mut c = crate::config::pre_calibration();
        c.field.obstacles[0].vertices =
            vec![[10.0, 10.0], [20.0, 20.0], [20.0, 10.0], [10.0, 20.0]];
        assert_eq!(key_of(&c), "field.obstacles[0].vertices");
        let mut c = crate::config::pre_calibration();
        c.food.positions[1] = [30.0, 60.0];
        let e = c.validate().unwrap_err().to_string();
        assert!(
            e.contains("food.positions[1]") && e.contains("obstacles[0]"),
            "{e}"
        );
        let mut c = crate::config::pre_calibration();
        let o = c.field.obstacles[0].clone();
        c.field.obstacles.push(o);
        assert_eq!(key_of(&c), "field.obstacles[5]");
        let mut c = crate::config::pre_calibration();
        c.collision.rules.pop();
        assert_eq!(key_of(&c), "collision.rules");
        let mut c = crate::config::pre_calibration();
        c.map.spacing = 1e-6;
        assert_eq!(key_of(&c), "map.spacing");
    }
}
