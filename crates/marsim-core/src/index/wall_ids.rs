//! How the ids in a wall list name the arena's segments: as they are (the
//! field's own lists, [`crate::index::wall_blocks`]), or shifted from a
//! tile kind's ids to a tile's ([`crate::index::tile_walls`]). Not a
//! mechanism of the paper, and never what is computed: either way a reader
//! meets the same segments in the same order as in a copied list of the
//! field's ids ([`crate::model::arena::Arena::segments_near`]).
//!
//! A move's wall test and sensing are each compiled once for each: a small
//! field's code is the one it always was, and a big tiled field reads its
//! tile lists in place instead of copying each (about 130 instructions a
//! move; 10 000 agents 0.956 of the time for the sonars', docs/performance.md,
//! 2026-12-25, later morning).

/// How a wall list's ids name segments.
pub(crate) trait WallIds: Copy {
    /// Whether a reader of these ids reads a tile kind's list in place
    /// ([`crate::model::arena::Arena::walls_listed`]).
    const IN_PLACE: bool;

    /// The ids of a list whose obstacles' ids are shifted by `shift` (0 for
    /// the field's own).
    fn shifted(shift: u32) -> Self;

    /// The segment that the listed id `listed` names.
    fn id(self, listed: u32) -> u32;
}

/// The field's own ids.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Own;

impl WallIds for Own {
    const IN_PLACE: bool = false;

    #[inline(always)]
    fn shifted(_: u32) -> Self {
        Own
    }

    #[inline(always)]
    fn id(self, listed: u32) -> u32 {
        listed
    }
}

/// A tile kind's ids, each obstacle's shifted by this much to the tile's
/// (the field's outer walls, the lowest ids, are not shifted).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Shifted(u32);

/// The field's outer walls: the first segments, the same in every tile.
pub(crate) const OUTER: u32 = 4;

impl WallIds for Shifted {
    const IN_PLACE: bool = true;

    #[inline(always)]
    fn shifted(shift: u32) -> Self {
        Self(shift)
    }

    #[inline(always)]
    fn id(self, listed: u32) -> u32 {
        if listed < OUTER {
            listed
        } else {
            listed.wrapping_add(self.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::arena::Arena;
    use crate::model::geometry::Vec2;
    use crate::model::tiling::Tiling;

    /// On a big tiled field, a list read in place names, in order, the
    /// segments the copied list holds, at both reaches and anywhere.
    #[test]
    fn a_list_in_place_names_the_copied_lists_segments() {
        let mut cfg = crate::config::preset("2").unwrap();
        cfg.field.tiles = [20, 25];
        let field = Tiling::new(&cfg).field(&cfg.field);
        let reach = cfg.sonar.range + cfg.agents.radius;
        let move_reach = cfg.agents.speed + cfg.agents.radius;
        let arena = Arena::new(&field, reach)
            .with_move_reach(move_reach)
            .with_tiles([20, 25], move_reach);
        let (mut copied, mut scratch) = (Vec::new(), Vec::new());
        let mut in_place = 0;
        for k in 0..4000 {
            // A walk over the whole field, edges and corners included.
            let p = Vec2::new(
                (k as f64 * 0.618_033_988_75).fract() * field.width,
                (k as f64 * 0.754_877_666_25).fract() * field.height,
            );
            for r in [reach, move_reach] {
                arena.segments_near(p, r, &mut copied);
                let (list, ids) = arena.walls_listed::<Shifted>(p, r, &mut scratch);
                // Read in place: the tile list itself, no copy made.
                let tile = arena.tile_list(p, r).map(|(l, _)| l.as_ptr());
                in_place += usize::from(tile == Some(list.as_ptr()));
                let named: Vec<u32> = list.iter().map(|&l| ids.id(l)).collect();
                assert_eq!(named, copied, "at {p:?}, reach {r}");
            }
        }
        // Every look-up of this field is in place, and none copies.
        assert_eq!(in_place, 8000);
        assert!(scratch.is_empty());
    }
}
