//! Nearest answers kept from one step to the next while they provably still
//! hold. Not a mechanism of the paper: a shortcut that gives the same bits.
//!
//! Each step every agent asks nearest questions of section 3.2. Two of
//! them usually get the answer of the step before, because the agent moved
//! 1.1 and the candidates stayed or went away:
//! - the food point to steer to;
//! - the best area (the highest non-search rate).
//!
//! A [`Lease`] records where an answer was found (the anchor) and how far
//! the next candidate was (d₂). An agent at p with r = |p − anchor| finds
//! every other candidate q at least |q − anchor| − r ≥ d₂ − r away (the
//! triangle inequality). So while |p − answer| + r stays below d₂, less a
//! hair for rounding, the answer is strictly the nearest, and no tie rule
//! is involved. An agent walking straight to its answer keeps that sum at
//! d₁, the answer's distance from the anchor, and so keeps the lease all
//! the way; one walking past it, or away, spends it. (Until 2026-12-24 a
//! lease held only within (d₂ − d₁)/2 of the anchor, a bound the sum
//! implies: searched again in 43 % of the food questions and 22 % of the
//! area questions at 10 000 agents.)
//!
//! Two things end a lease early:
//! - the answer leaves the candidates (a food point emptied, an area no
//!   longer the best);
//! - a new candidate appears within d₂ of the anchor (only respawned food
//!   points can).
//!
//! Other candidates leaving only make d₂ larger. The owners of the
//! candidates check both before a kept answer is used; see
//! [`Food::nearest_kept`](crate::model::food::Food::nearest_kept) and
//! [`crate::model::map::SearchMap::search_target_kept`]. In debug builds each kept
//! answer is compared with a fresh search.
//!
//! The third question, the nearest unsearched point of the area, is asked
//! anew each step. Kept too (under the half-gap lease of before), it held
//! in 0–50 % of the steps on preset 2 tiled 20 × 25 with 10 000 agents
//! (points are 3 apart along a wall, so d₂ − d₁ is small), and finding d₂
//! cost what the kept steps saved.

use crate::config::{MapConfig, SpArea, SpTarget};
use crate::index::best_areas::BestAreas;
use crate::model::food::{Food, FoodId};
use crate::model::geometry::Vec2;
use crate::model::map::SearchMap;

/// Relative slack for rounding. A computed distance is within a few ulps
/// (about 1e-16 relative) of the true one; this is far wider.
const SLACK: f64 = 1e-9;

/// Where an answer holds: while the way from `anchor` to the agent and on
/// to the answer stays within `limit`, and nothing new appears within
/// `guard` of the anchor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lease {
    anchor: Vec2,
    limit: f64,
    guard: f64,
}

impl Lease {
    /// The lease of an answer found from `anchor` at distance `d1`, the next
    /// candidate at `d2` (infinite if there is none). `None` if the two are
    /// within rounding of a tie: such an answer is searched again next time.
    pub fn new(anchor: Vec2, d1: f64, d2: f64) -> Option<Self> {
        if d2 == f64::INFINITY {
            return Some(Self {
                anchor,
                limit: f64::INFINITY,
                guard: f64::INFINITY,
            });
        }
        let limit = d2 - SLACK * (1.0 + d2);
        (d1 < limit).then_some(Self {
            anchor,
            limit,
            guard: d2 * (1.0 + SLACK) + SLACK,
        })
    }

    /// Whether the answer at `answer` is still the nearest for an agent at
    /// `p`: |p − anchor| + |p − answer| within the limit.
    #[inline(always)]
    pub fn holds(&self, p: Vec2, answer: Vec2) -> bool {
        (p - self.anchor).length() + (p - answer).length() <= self.limit
    }

    /// Whether a candidate appearing at `q` leaves the answer standing:
    /// from anywhere within reach, it lies farther than the answer.
    #[inline(always)]
    pub fn survives(&self, q: Vec2) -> bool {
        (q - self.anchor).length() > self.guard
    }
}

/// A kept food point: [`Food::nearest_kept`](crate::model::food::Food::nearest_kept)'s answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeptFood {
    /// The food point excluded (the last visited) when it was found.
    pub except: Option<FoodId>,
    /// Its index in the food points.
    pub index: usize,
    /// Its identity: a respawned point at the same index is another one.
    pub id: FoodId,
    /// The food's respawn count when the lease was last checked.
    pub generation: u64,
    /// Where it holds.
    pub lease: Lease,
}

/// A kept best area.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeptArea {
    /// The highest non-search rate when it was found.
    pub level: f64,
    /// The area.
    pub area: usize,
    /// Where it holds.
    pub lease: Lease,
}

/// One agent's kept answers.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Kept {
    /// The food point steered to.
    pub food: Option<KeptFood>,
    /// The best area.
    pub area: Option<KeptArea>,
}

impl Food {
    /// [`Food::nearest_except`], kept in `kept` from step to step while it
    /// provably holds (see [`crate::index::kept`]).
    #[inline(always)]
    pub fn nearest_kept(
        &self,
        p: Vec2,
        except: Option<FoodId>,
        kept: &mut Option<KeptFood>,
    ) -> Option<usize> {
        if let Some(k) = kept.as_mut().filter(|k| self.still_holds(k, p, except)) {
            k.generation = self.placements().0;
            debug_assert_eq!(Some(k.index), self.nearest_except(p, except));
            return Some(k.index);
        }
        let (i, d1, d2) = self.nearest_two(p, except)?;
        let id = self.point(i as usize)?.id;
        *kept = Lease::new(p, d1, d2).map(|lease| KeptFood {
            except,
            index: i as usize,
            id,
            generation: self.placements().0,
            lease,
        });
        Some(i as usize)
    }

    /// Whether `k` is still the answer for an agent at `p`: the same point
    /// excluded, the agent within the lease, the point still there with
    /// energy, and no point placed since within the lease's guard.
    #[inline(always)]
    fn still_holds(&self, k: &KeptFood, p: Vec2, except: Option<FoodId>) -> bool {
        let (generation, appeared) = self.placements();
        let placed_since = match generation.wrapping_sub(k.generation) {
            0 => &[][..],
            1 => appeared,
            _ => return false,
        };
        let Some(f) = self.point(k.index) else {
            return false;
        };
        k.except == except
            && f.id == k.id
            && f.energy > 0.0
            && k.lease.holds(p, f.pos)
            && placed_since.iter().all(|&q| k.lease.survives(q))
    }
}

impl SearchMap {
    /// [`SearchMap::search_target`], with the best area kept in `kept` from
    /// step to step while it provably holds. With
    /// `sp_area = "weighted"` or `sp_target = "nearest_anywhere"` nothing is
    /// kept.
    #[inline(always)]
    pub fn search_target_kept(
        &self,
        p: Vec2,
        best: &BestAreas,
        m: &MapConfig,
        kept: &mut Kept,
    ) -> Option<Vec2> {
        if m.sp_area != SpArea::Highest || m.sp_target == SpTarget::NearestAnywhere {
            return self.search_target(p, best, m);
        }
        let (a, centre) = self.kept_area(p, best, &mut kept.area)?;
        let target = match m.sp_target {
            SpTarget::CentreThenNearest if self.in_area_at(p, centre) => {
                self.nearest_unsearched(p, a)
            }
            SpTarget::Nearest => self.nearest_unsearched(p, a),
            _ => Some(centre),
        };
        debug_assert_eq!(target, self.search_target(p, best, m));
        target
    }

    /// The nearest best area, and its centre (read once for the lease and
    /// the target). A kept one holds while the highest rate is the same
    /// and the area still has it: areas only lose unsearched points, so at
    /// the same level none can have joined the best.
    #[inline(always)]
    fn kept_area(
        &self,
        p: Vec2,
        best: &BestAreas,
        kept: &mut Option<KeptArea>,
    ) -> Option<(usize, Vec2)> {
        let level = best.level();
        if let Some(k) = *kept
            && k.level == level
            && self.area_rate(k.area) == level
        {
            let centre = self.area_centre(k.area);
            if k.lease.holds(p, centre) {
                return Some((k.area, centre));
            }
        }
        let (area, d1, d2) = best.nearest_two(p)?;
        *kept = Lease::new(p, d1, d2).map(|lease| KeptArea { level, area, lease });
        Some((area, self.area_centre(area)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::find_preset;
    use crate::model::arena::Arena;
    use crate::model::food::Food;
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn a_lease_holds_while_the_way_round_is_short() {
        // Answer 3 away at (3, 0), the next 7: it holds while
        // |p| + |p − (3, 0)| < 7, less a hair.
        let (l, a) = (
            Lease::new(Vec2::ZERO, 3.0, 7.0).unwrap(),
            Vec2::new(3.0, 0.0),
        );
        // All the way to the answer, and a little past it: 3.999 + 0.999.
        assert!(l.holds(Vec2::new(2.999, 0.0), a));
        assert!(l.holds(Vec2::new(3.999, 0.0), a));
        assert!(!l.holds(Vec2::new(5.0, 0.0), a));
        // Away from it, half the gap: 1.999 + 4.999, and 2 + 5.
        assert!(l.holds(Vec2::new(-1.999, 0.0), a));
        assert!(!l.holds(Vec2::new(-2.0, 0.0), a));
        // Sideways: at (1.5, 2), 2.5 + 2.5 = 5; at (1.5, 3), 3.35 + 3.35.
        assert!(l.holds(Vec2::new(1.5, 2.0), a));
        assert!(l.holds(Vec2::new(1.5, 3.0), a));
        assert!(!l.holds(Vec2::new(1.5, 3.2), a));
        // A new candidate must lie beyond d₂ = 7 of the anchor.
        assert!(l.survives(Vec2::new(0.0, 7.001)));
        assert!(!l.survives(Vec2::new(0.0, 7.0)));
        // A tie, or within rounding of one, gives no lease.
        assert_eq!(Lease::new(Vec2::ZERO, 3.0, 3.0), None);
        assert_eq!(Lease::new(Vec2::ZERO, 3.0, 3.0 + 1e-12), None);
        // A lone candidate holds anywhere, until another appears.
        let lone = Lease::new(Vec2::ZERO, 3.0, f64::INFINITY).unwrap();
        assert!(lone.holds(Vec2::splat(1e9), Vec2::splat(3.0)));
        assert!(!lone.survives(Vec2::splat(1e9)));
    }

    /// A walk of `steps` moves of up to `stride` over preset 2's field.
    fn walk(seed: u64, steps: usize, stride: f64) -> Vec<Vec2> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut p = Vec2::splat(110.0);
        (0..steps)
            .map(|_| {
                let d = Vec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
                p = (p + d * stride).clamp(Vec2::ZERO, Vec2::splat(220.0));
                p
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        /// Along any walk, with points drained and respawned and the
        /// excluded point changing, the kept food point is the fresh
        /// search's, and the lease does get used.
        #[test]
        fn kept_food_is_the_fresh_answer(seed in 0u64..1000, stride in 0.1f64..4.0) {
            let mut cfg = find_preset("2").unwrap().config();
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            cfg.food.positions = (0..12)
                .map(|_| [rng.random_range(5.0..215.0), rng.random_range(5.0..215.0)])
                .collect();
            let arena = Arena::new(&cfg.field, 10.0);
            let mut food = Food::new(&cfg.food, 220.0, 220.0);
            let (mut kept, mut except, mut held) = (None, None, 0);
            for (t, p) in walk(seed, 300, stride).into_iter().enumerate() {
                if t % 7 == 3 {
                    let k = rng.random_range(0..food.points().len());
                    food.take(k, f64::INFINITY);
                }
                if t % 11 == 5 {
                    except = Some(food.points()[rng.random_range(0..12)].id);
                }
                let region = |_| (Vec2::ZERO, Vec2::splat(220.0));
                food.respawn(&arena, region, 1.0, 100.0, &mut rng);
                let before: Option<KeptFood> = kept;
                let got = food.nearest_kept(p, except, &mut kept);
                prop_assert_eq!(got, food.nearest_except(p, except));
                held += usize::from(before.is_some_and(|b| kept.is_some_and(|k| k.lease == b.lease)));
            }
            prop_assert!(held > 0, "no lease ever held");
        }

        /// Along any walk, with points searched at random, the kept best
        /// area gives the fresh search's target, and the lease does get used.
        #[test]
        fn kept_area_is_the_fresh_answer(seed in 0u64..1000, stride in 0.1f64..4.0) {
            let cfg = find_preset("2").unwrap().config();
            let arena = Arena::new(&cfg.field, 10.0);
            let mut map = SearchMap::new(&arena, &cfg.map);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let (mut kept, mut held) = (Kept::default(), 0);
            for p in walk(seed, 300, stride) {
                for _ in 0..3 {
                    map.mark(rng.random_range(0..map.len() as u32));
                }
                let best = map.best_areas();
                let before = kept.area;
                for target in [SpTarget::Nearest, SpTarget::Centre] {
                    let m = MapConfig { sp_target: target, ..cfg.map.clone() };
                    let got = map.search_target_kept(p, &best, &m, &mut kept);
                    prop_assert_eq!(got, map.search_target(p, &best, &m));
                }
                held += usize::from(before.is_some_and(|b| kept.area == Some(b)));
            }
            prop_assert!(held > 0, "no lease ever held");
        }
    }
}
