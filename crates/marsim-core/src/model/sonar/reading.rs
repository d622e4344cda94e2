//! What the eight sonars read (section 3.2): each one's distance and what
//! it met, a wall (and where along it) or another agent. The scan's kernel
//! writes each echo as a tag in a vector lane; a reader decodes the echoes
//! it needs, when it needs them.

use super::SONARS;
use crate::index::wide::trunc_index;

/// What a sonar's ray met first.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Echo {
    /// Nothing within range.
    #[default]
    Nothing,
    /// Wall segment `segment`, at position `t ∈ [0, 1]` along it.
    Wall {
        /// The segment's index in the arena.
        segment: u32,
        /// Where along the segment.
        t: f64,
    },
    /// Another agent.
    Agent(u32),
}

/// One reading of all eight sonars.
///
/// Each echo is kept as the scan's kernel found it, a tag (−1: nothing; a
/// wall's id; an agent's id + 2³²) and where along a wall, and read as an
/// [`Echo`] on demand ([`Scan::echo`]): most readers want one kind of echo
/// of a few sonars, and building all eight `Echo`s cost every agent-step.
#[derive(Clone, Copy, Debug)]
pub struct Scan {
    /// Distance from the body's surface to the echo, or the range if none.
    pub dist: [f64; SONARS],
    pub(super) tag: [f64; SONARS],
    pub(super) t: [f64; SONARS],
}

impl Default for Scan {
    /// No echo at all, at distance 0.
    fn default() -> Self {
        Self {
            dist: [0.0; SONARS],
            tag: [NOTHING; SONARS],
            t: [0.0; SONARS],
        }
    }
}

impl PartialEq for Scan {
    /// The same distances and the same echoes (a tag's unused `t` aside).
    fn eq(&self, other: &Self) -> bool {
        self.dist == other.dist && self.echoes() == other.echoes()
    }
}

impl Scan {
    /// A scan of these distances and echoes.
    pub fn new(dist: [f64; SONARS], echo: [Echo; SONARS]) -> Self {
        let mut out = Self {
            dist,
            ..Self::default()
        };
        for (k, e) in echo.into_iter().enumerate() {
            (out.tag[k], out.t[k]) = match e {
                Echo::Nothing => (NOTHING, 0.0),
                Echo::Wall { segment, t } => (f64::from(segment), t),
                Echo::Agent(j) => (f64::from(j) + AGENT_TAG, 0.0),
            };
        }
        out
    }

    /// What sonar `k` met.
    #[inline]
    pub fn echo(&self, k: usize) -> Echo {
        match self.wall(k) {
            Some((segment, t)) => Echo::Wall { segment, t },
            None if self.tag[k] >= AGENT_TAG => Echo::Agent(tag_id(self.tag[k])),
            None => Echo::Nothing,
        }
    }

    /// What each sonar met.
    pub fn echoes(&self) -> [Echo; SONARS] {
        std::array::from_fn(|k| self.echo(k))
    }

    /// The wall sonar `k` met, and where along it, if it met one.
    #[inline]
    pub fn wall(&self, k: usize) -> Option<(u32, f64)> {
        let tag = self.tag[k];
        (0.0..AGENT_TAG)
            .contains(&tag)
            .then(|| (tag_id(tag), self.t[k]))
    }

    /// The sonar with the nearest echo accepted by `keep`, and its distance
    /// (El_min and Dist of eq (1)); the lowest number wins a tie.
    pub fn nearest(&self, keep: impl Fn(&Echo) -> bool) -> Option<(usize, f64)> {
        self.nearest_where(|k| keep(&self.echo(k)))
    }

    /// [`Scan::wall`] of each sonar whose reading is not beyond `limit`, in
    /// the sonars' order, in the lanes of `simd` for a caller already
    /// dispatched. The sonars are picked by one mask made without a branch:
    /// the tests in lanes, each sonar's bit summed where they pass (a sum
    /// of distinct powers of two, exact in any order).
    #[inline(always)]
    pub(crate) fn walls_within<S: pulp::Simd>(
        &self,
        simd: S,
        limit: f64,
    ) -> impl Iterator<Item = (u32, f64)> + '_ {
        let ((dist, odd), (tag, _)) = (S::as_simd_f64s(&self.dist), S::as_simd_f64s(&self.tag));
        let (bit, _) = S::as_simd_f64s(&SONAR_BITS);
        // Every lane width pulp offers divides eight.
        debug_assert!(odd.is_empty());
        let (zero, top, limit) = (
            simd.splat_f64s(0.0),
            simd.splat_f64s(AGENT_TAG),
            simd.splat_f64s(limit),
        );
        let mut sum = zero;
        for ((&d, &t), &b) in dist.iter().zip(tag).zip(bit) {
            let wall = simd.and_m64s(
                simd.greater_than_or_equal_f64s(t, zero),
                simd.less_than_f64s(t, top),
            );
            let within = simd.and_m64s(simd.less_than_or_equal_f64s(d, limit), wall);
            sum = simd.add_f64s(sum, simd.select_f64s(within, b, zero));
        }
        let mut bits = trunc_index(simd.reduce_sum_f64s(sum)) as u32;
        std::iter::from_fn(move || {
            (bits != 0).then(|| {
                // `bits` holds at most the eight sonars' bits, so the
                // modulo changes no index and spares two bounds checks.
                let k = bits.trailing_zeros() as usize % SONARS;
                bits &= bits - 1;
                (tag_id(self.tag[k]), self.t[k])
            })
        })
    }

    /// [`Scan::nearest`] of the walls alone.
    pub fn nearest_wall(&self) -> Option<(usize, f64)> {
        self.nearest_where(|k| self.wall(k).is_some())
    }

    /// [`Scan::nearest`] of any echo, wall or agent.
    pub fn nearest_object(&self) -> Option<(usize, f64)> {
        self.nearest_where(|k| self.tag[k] >= 0.0)
    }

    /// [`Scan::nearest_wall`] (`walls`) or [`Scan::nearest_object`] in the
    /// lanes of `simd`, for a caller already dispatched: the least reading
    /// of the echoes kept, by a minimum in lanes, then the first sonar that
    /// reads it, by a minimum of the sonars' numbers (a reading is never
    /// NaN). The same answer without a test per sonar.
    #[inline(always)]
    pub(crate) fn nearest_in<S: pulp::Simd>(&self, simd: S, walls: bool) -> Option<(usize, f64)> {
        let ((dist, odd), (tag, _)) = (S::as_simd_f64s(&self.dist), S::as_simd_f64s(&self.tag));
        let (number, _) = S::as_simd_f64s(&SONAR_NUMBERS);
        // Every lane width pulp offers divides eight.
        debug_assert!(odd.is_empty());
        // A wall's tag is below an agent's; any echo's is finite.
        let top = if walls { AGENT_TAG } else { f64::INFINITY };
        let (zero, below, none) = (
            simd.splat_f64s(0.0),
            simd.splat_f64s(top),
            simd.splat_f64s(f64::INFINITY),
        );
        let kept = |t| {
            simd.and_m64s(
                simd.greater_than_or_equal_f64s(t, zero),
                simd.less_than_f64s(t, below),
            )
        };
        let mut least = none;
        for (&d, &t) in dist.iter().zip(tag) {
            least = simd.min_f64s(least, simd.select_f64s(kept(t), d, none));
        }
        let least = simd.splat_f64s(simd.reduce_min_f64s(least));
        let mut first = simd.splat_f64s(SONARS as f64);
        for ((&d, &t), &n) in dist.iter().zip(tag).zip(number) {
            let at = simd.and_m64s(kept(t), simd.equal_f64s(d, least));
            first = simd.min_f64s(first, simd.select_f64s(at, n, first));
        }
        let k = trunc_index(simd.reduce_min_f64s(first));
        (k < SONARS).then(|| (k, self.dist[k]))
    }

    #[inline]
    fn nearest_where(&self, keep: impl Fn(usize) -> bool) -> Option<(usize, f64)> {
        (0..SONARS)
            .filter(|&i| keep(i))
            .fold(None, |best: Option<(usize, f64)>, i| match best {
                Some((_, d)) if d <= self.dist[i] => best,
                _ => Some((i, self.dist[i])),
            })
    }
}

/// Each sonar's number, as a reading's lane holds it.
const SONAR_NUMBERS: [f64; SONARS] = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];

/// Each sonar's bit of a mask, as a reading's lane holds it.
const SONAR_BITS: [f64; SONARS] = [1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0];

/// The tag of no echo (see [`Scan`]).
pub(super) const NOTHING: f64 = -1.0;

/// Added to an agent's id in a [`Scan`]'s tag: 2³², above every `u32` id, and
/// every sum exact in an `f64`.
pub(super) const AGENT_TAG: f64 = 4_294_967_296.0;

/// The id in a hit's tag (a wall's id, or an agent's id + [`AGENT_TAG`]):
/// a whole number below 2³³, which 2⁵² added leaves exact, as the low bits
/// of the sum's mantissa, whose low 32 are the id. Two instructions, where
/// a saturating cast takes eight.
#[inline]
fn tag_id(tag: f64) -> u32 {
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    debug_assert!(tag >= 0.0 && tag.fract() == 0.0 && tag < 2.0 * AGENT_TAG);
    (tag + TWO_52).to_bits() as u32
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A tag's id is read back exactly, for walls and agents, at the ends
    /// of the `u32` range.
    #[test]
    fn a_tags_id_reads_back() {
        for id in [
            0u32,
            1,
            2,
            12_345,
            (1 << 31) - 1,
            1 << 31,
            u32::MAX - 1,
            u32::MAX,
        ] {
            assert_eq!(tag_id(f64::from(id)), id);
            assert_eq!(tag_id(f64::from(id) + AGENT_TAG), id);
        }
    }

    fn an_echo() -> impl Strategy<Value = Echo> {
        prop_oneof![
            Just(Echo::Nothing),
            (any::<u32>(), 0.0f64..=1.0).prop_map(|(segment, t)| Echo::Wall { segment, t }),
            any::<u32>().prop_map(Echo::Agent),
        ]
    }

    proptest! {
        /// Echoes read back as they were written, and the nearest of one
        /// kind is the plain nearest of that kind.
        #[test]
        fn echoes_read_back(
            dist in prop::array::uniform8(prop_oneof![Just(1.0f64), 0.0f64..10.0]),
            echo in prop::array::uniform8(an_echo()),
        ) {
            let s = Scan::new(dist, echo);
            prop_assert_eq!(s.echoes(), echo);
            for (k, e) in echo.iter().enumerate() {
                let wall = match *e {
                    Echo::Wall { segment, t } => Some((segment, t)),
                    _ => None,
                };
                prop_assert_eq!(s.wall(k), wall);
            }
            prop_assert_eq!(s.nearest_wall(), s.nearest(|e| matches!(e, Echo::Wall { .. })));
            prop_assert_eq!(s.nearest_object(), s.nearest(|e| *e != Echo::Nothing));
        }

        /// The nearest wall or echo found in lanes is the one the test and
        /// fold per sonar find, in the widest lanes this CPU has and in one.
        #[test]
        fn nearest_in_lanes_is_the_folds(
            dist in prop::array::uniform8(prop_oneof![Just(1.0f64), Just(0.0), Just(-0.0), 0.0f64..10.0]),
            echo in prop::array::uniform8(an_echo()),
        ) {
            struct Both<'a>(&'a Scan);
            impl pulp::WithSimd for Both<'_> {
                type Output = [Option<(usize, f64)>; 2];
                fn with_simd<S: pulp::Simd>(self, simd: S) -> Self::Output {
                    [self.0.nearest_in(simd, true), self.0.nearest_in(simd, false)]
                }
            }
            let s = Scan::new(dist, echo);
            let plain = [s.nearest_wall(), s.nearest_object()];
            for arch in [pulp::Arch::Scalar, pulp::Arch::new()] {
                let lanes = arch.dispatch(Both(&s));
                prop_assert_eq!(lanes.map(|n| n.map(|(k, d)| (k, d.to_bits()))), plain.map(|n| n.map(|(k, d)| (k, d.to_bits()))));
            }
        }

        /// The walls within a limit, picked by mask, are those a test of
        /// each sonar in turn picks, in the same order.
        #[test]
        fn walls_within_are_each_sonars_test(
            dist in prop::array::uniform8(prop_oneof![Just(1.0f64), 0.0f64..10.0]),
            echo in prop::array::uniform8(an_echo()),
            limit in prop_oneof![Just(1.0f64), 0.0f64..10.0],
        ) {
            let s = Scan::new(dist, echo);
            let plain: Vec<_> = (0..SONARS)
                .filter(|&k| s.dist[k] <= limit)
                .filter_map(|k| s.wall(k))
                .collect();
            struct Within<'a>(&'a Scan, f64);
            impl pulp::WithSimd for Within<'_> {
                type Output = Vec<(u32, f64)>;
                fn with_simd<S: pulp::Simd>(self, simd: S) -> Self::Output {
                    self.0.walls_within(simd, self.1).collect()
                }
            }
            for arch in [pulp::Arch::Scalar, pulp::Arch::new()] {
                prop_assert_eq!(&arch.dispatch(Within(&s, limit)), &plain);
            }
        }
    }
}
