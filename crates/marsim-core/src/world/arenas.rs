//! The walls of a field built once and shared by every world of that field
//! in a process: a `VecEnv`'s worlds, a sweep's runs, a checkpoint resumed
//! beside its original. Not a mechanism of the paper. An [`Arena`] is never
//! changed once built and is a pure function of what it is built from, so
//! sharing one changes no bit; what it saves is memory and cache: 64 worlds
//! of one layout stepped in turn read one copy of its walls, not 64, each
//! evicted by the others before its next step.

use std::sync::{Arc, Mutex, PoisonError, Weak};

use crate::config::FieldConfig;
use crate::model::arena::Arena;
use crate::model::geometry::Vec2;

/// What an arena is built from, as bits (so that `0.0` and `-0.0`, which
/// compare equal, are two keys): the field's size, the sonars' reach and the
/// move's, then each obstacle's vertex count and coordinates.
type Key = Vec<u64>;

fn key(field: &FieldConfig, reach: f64, move_reach: f64) -> Key {
    let mut k = vec![field.width, field.height, reach, move_reach]
        .into_iter()
        .map(f64::to_bits)
        .collect::<Vec<_>>();
    for o in &field.obstacles {
        k.push(o.vertices.len() as u64);
        k.extend(o.vertices.iter().flatten().map(|v| v.to_bits()));
    }
    k
}

/// The arenas alive somewhere in the process, by key; an entry whose arena
/// every world has dropped is removed at the next look-up.
static SHARED: Mutex<Vec<(Key, Weak<Arena>)>> = Mutex::new(Vec::new());

/// The arena of `field`, made of `tiles` tiles of `tile` in size, with the sonars' `reach`
/// and the move's `move_reach`: one already alive for the same, or a new
/// one.
pub(super) fn arena_of(
    field: &FieldConfig,
    (tiles, tile): ([usize; 2], Vec2),
    reach: f64,
    move_reach: f64,
) -> Arc<Arena> {
    let mut key = key(field, reach, move_reach);
    key.extend(tiles.map(|t| t as u64));
    key.extend([tile.x, tile.y].map(f64::to_bits));
    // A panic elsewhere while the list was held leaves it whole: every
    // entry is pushed complete.
    let mut shared = SHARED.lock().unwrap_or_else(PoisonError::into_inner);
    shared.retain(|(_, arena)| arena.strong_count() > 0);
    let alive = shared.iter().find(|(k, _)| *k == key);
    if let Some(arena) = alive.and_then(|(_, arena)| arena.upgrade()) {
        return arena;
    }
    let arena = Arc::new(
        Arena::new(field, reach)
            .with_move_reach(move_reach)
            .with_tiles(tiles, tile, move_reach),
    );
    shared.push((key, Arc::downgrade(&arena)));
    arena
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Obstacle;

    fn arena_of_tile(field: &FieldConfig, reach: f64, move_reach: f64) -> Arc<Arena> {
        let tile = Vec2::new(field.width, field.height);
        arena_of(field, ([1, 1], tile), reach, move_reach)
    }

    fn field(x: f64) -> FieldConfig {
        let mut f = crate::config::Config::default().field;
        f.obstacles = vec![Obstacle {
            vertices: vec![[x, 10.0], [x + 5.0, 10.0], [x + 5.0, 15.0]],
        }];
        f
    }

    /// The same field and reaches share one arena while it lives; any other
    /// field, reach or sign of a zero gets its own, and a dropped arena is
    /// built again.
    #[test]
    fn one_arena_per_field_and_reaches() {
        let a = arena_of_tile(&field(20.0), 10.0, 2.0);
        let b = arena_of_tile(&field(20.0), 10.0, 2.0);
        assert!(Arc::ptr_eq(&a, &b));
        for other in [
            arena_of_tile(&field(21.0), 10.0, 2.0),
            arena_of_tile(&field(20.0), 11.0, 2.0),
            arena_of_tile(&field(20.0), 10.0, 3.0),
        ] {
            assert!(!Arc::ptr_eq(&a, &other));
        }
        let (zero, minus_zero) = (
            arena_of_tile(&field(0.0), 10.0, 2.0),
            arena_of_tile(&field(-0.0), 10.0, 2.0),
        );
        assert!(!Arc::ptr_eq(&zero, &minus_zero));
        let weak = Arc::downgrade(&a);
        drop((a, b));
        assert_eq!(weak.strong_count(), 0);
        let again = arena_of_tile(&field(20.0), 10.0, 2.0);
        assert_eq!(
            again.segments().len(),
            Arena::new(&field(20.0), 10.0).segments().len()
        );
    }

    /// Two worlds of one configuration read one arena; a world of another
    /// field its own.
    #[test]
    fn worlds_of_one_field_share_its_walls() {
        use crate::World;
        let cfg = crate::config::Config::default();
        let (a, b) = (World::new(cfg.clone()), World::new(cfg.clone()));
        let (a, b) = (a.expect("default world"), b.expect("default world"));
        assert!(std::ptr::eq(a.arena(), b.arena()));
        let mut other = cfg;
        other.field.width += 1.0;
        let c = World::new(other).expect("a wider world");
        assert!(!std::ptr::eq(a.arena(), c.arena()));
    }
}
