//! What sensing and deciding leave for the rest of the step (Figure 4's
//! first boxes, "sense" and "decide"), and the work items that fill it in
//! parallel: each item is a run of agents with its outputs and its own
//! buffers, so an agent's result depends on the snapshot and itself alone
//! and the bits are the same on any number of threads.

use std::marker::PhantomData;

use rayon::prelude::*;

use crate::index::kept::Kept;
use crate::index::move_groups::{LIST_CHUNK, Listed, lower_pairs};
use crate::index::wall_ids::{Own, TileIds, WallIds};
use crate::model::perception::{Brief, Perception, Scratch, Snapshot, perceive};

/// Agents per parallel work item: below this, sensing stays on one thread.
/// Each item also lists its agents' close ones for the move.
pub(super) const PAR_CHUNK: usize = LIST_CHUNK;

/// The step's sensing: per agent, and per work item.
#[derive(Default)]
pub(super) struct Sensing {
    /// What each agent sensed and decided, if [`Sensing::keep`] (else
    /// none: no phase of the step reads them, only front ends do).
    pub perceptions: Vec<Perception>,
    /// Whether to keep the perceptions. Each is about 300 bytes, written
    /// for every agent every step: 3 MB a step at 10 000 agents, which
    /// pushes the field's indexes out of cache (a run that keeps none took
    /// 0.966 of the time there: docs/performance.md, 2026-12-25, early
    /// afternoon).
    pub keep: bool,
    /// Each agent's nearest answers, kept while they hold (not state: a
    /// resumed run finds them again).
    pub kept: Vec<Kept>,
    /// Each agent's chosen heading θ, by eq (2).
    pub theta: Vec<f64>,
    /// What the phases after the move read of each perception, in sequence.
    pub briefs: Vec<Brief>,
    /// How many search points each agent's echoes mark.
    pub new_points: Vec<u32>,
    /// Per work item, for the phases after sensing to read in sequence:
    /// the pairs of agents within the move's reach, each agent's close
    /// ones, and the points the agents' echoes mark (in agent order).
    pub close_pairs: Vec<Vec<(u32, u32)>>,
    /// Whether the last sensing listed `close_pairs` (only for a move
    /// that groups the agents).
    pub paired: bool,
    pub close_lists: Vec<Listed>,
    pub marks: Vec<Vec<u32>>,
    /// Per work item, the sonar's and searches' scratch space.
    scratch: Vec<Scratch>,
}

/// One work item: the agents from `first` on, what sensing writes for
/// each of them, and the item's own buffers.
struct WorkItem<'a> {
    first: usize,
    /// Where the perceptions are kept, if they are.
    perceptions: Option<&'a mut [Perception]>,
    kept: &'a mut [Kept],
    theta: &'a mut [f64],
    briefs: &'a mut [Brief],
    new_points: &'a mut [u32],
    scratch: &'a mut Scratch,
    close_pairs: &'a mut Vec<(u32, u32)>,
    /// Whether to list the pairs.
    paired: bool,
    close_list: &'a mut Listed,
    marks: &'a mut Vec<u32>,
}

impl Sensing {
    /// Room for `n` agents' headings and counts (what a step reads before
    /// the first sensing).
    pub fn new(n: usize) -> Self {
        Self {
            perceptions: Vec::with_capacity(n),
            keep: true,
            kept: Vec::with_capacity(n),
            theta: vec![0.0; n],
            briefs: Vec::with_capacity(n),
            new_points: vec![0; n],
            ..Self::default()
        }
    }

    /// Senses and decides for all `n` agents from `snap`, one work item of
    /// [`PAR_CHUNK`] agents at a time, the items in parallel. The pairs
    /// within the move's reach, the close lists and the marks are gathered
    /// here, where the perceptions are fresh in cache; so are θ, the brief
    /// the later phases read, and the count of new points. Each item keeps
    /// its buffers from step to step. The pairs are listed only if `paired`
    /// (the move groups the agents). A big tiled field's wall lists are
    /// read in place, in its tile kinds' ids; any other field's are the
    /// field's own.
    pub fn sense_and_decide(&mut self, snap: &Snapshot, n: usize, paired: bool) {
        if snap.arena.has_tile_lists() {
            self.sense_and_decide_as::<TileIds>(snap, n, paired);
        } else {
            self.sense_and_decide_as::<Own>(snap, n, paired);
        }
    }

    /// [`Sensing::sense_and_decide`] with the wall lists read as `W` names
    /// them (`Own`: the copies, on any field).
    pub(super) fn sense_and_decide_as<W: WallIds>(
        &mut self,
        snap: &Snapshot,
        n: usize,
        paired: bool,
    ) {
        self.paired = paired;
        let kept = if self.keep { n } else { 0 };
        self.perceptions.resize_with(kept, Perception::default);
        self.kept.resize(n, Kept::default());
        self.theta.resize(n, 0.0);
        self.briefs.resize(n, Brief::default());
        self.new_points.resize(n, 0);
        let items = n.div_ceil(PAR_CHUNK);
        self.scratch.resize_with(items, Scratch::default);
        self.close_pairs.resize_with(items, Vec::new);
        self.close_lists.resize_with(items, Listed::default);
        self.marks.resize_with(items, Vec::new);
        // One item (a swarm of at most PAR_CHUNK agents) is sensed here:
        // no list of items, no pool.
        if items == 1 {
            self.work_items()
                .for_each(|item| item.sense_and_decide::<W>(snap));
        } else {
            let list: Vec<WorkItem> = self.work_items().collect();
            list.into_par_iter()
                .for_each(|item| item.sense_and_decide::<W>(snap));
        }
    }

    /// The agents and the buffers cut into work items, in agent order.
    fn work_items(&mut self) -> impl Iterator<Item = WorkItem<'_>> {
        let keep = self.keep;
        let mut perceptions = self.perceptions.chunks_mut(PAR_CHUNK);
        let mut kept = self.kept.chunks_mut(PAR_CHUNK);
        let mut theta = self.theta.chunks_mut(PAR_CHUNK);
        let mut briefs = self.briefs.chunks_mut(PAR_CHUNK);
        let mut new_points = self.new_points.chunks_mut(PAR_CHUNK);
        let paired = self.paired;
        let buffers = (self.scratch.iter_mut())
            .zip(&mut self.close_pairs)
            .zip(&mut self.close_lists)
            .zip(&mut self.marks);
        buffers
            .enumerate()
            .map_while(move |(c, (((scratch, close_pairs), close_list), marks))| {
                Some(WorkItem {
                    first: c * PAR_CHUNK,
                    perceptions: if keep {
                        Some(perceptions.next()?)
                    } else {
                        None
                    },
                    kept: kept.next()?,
                    theta: theta.next()?,
                    briefs: briefs.next()?,
                    new_points: new_points.next()?,
                    scratch,
                    close_pairs,
                    paired,
                    close_list,
                    marks,
                })
            })
    }
}

impl crate::World {
    /// Whether sensing keeps each agent's [`Perception`] for
    /// [`World::perceptions`](crate::World::perceptions) and
    /// [`World::fuzzy`](crate::World::fuzzy): yes unless told otherwise.
    /// No phase of the step reads them, so a run that never asks (`marsim
    /// run`, `sweep`, `reproduce`) changes no bit without them and spares
    /// writing about 300 bytes an agent a step; `perceptions` is then
    /// empty. An observation or a step under outside control keeps them
    /// again, since it reads them.
    pub fn keep_perceptions(&mut self, keep: bool) {
        self.sensing.keep = keep;
    }

    /// [`World::sense`](crate::World::sense), the perceptions kept (sensing
    /// again if the last one kept none: the same results).
    pub(super) fn sense_kept(&mut self) {
        if !self.sensing.keep {
            self.sensing.keep = true;
            self.sensed = false;
        }
        self.sense();
    }
}

impl WorkItem<'_> {
    /// Each agent of the item perceives and decides, then hands on what the
    /// later phases read: its pairs and close list for the move, the points
    /// its echoes mark for the map, its θ and its brief.
    fn sense_and_decide<W: WallIds>(self, snap: &Snapshot) {
        self.close_pairs.clear();
        self.close_list.clear();
        self.marks.clear();
        crate::index::wide::arch().dispatch(SenseAll::<W>::new(self, snap));
    }
}

/// A work item's agents sensed in turn, for [`pulp::Arch::dispatch`], with
/// the wall lists' ids named as `W` names them.
struct SenseAll<'s, 'a, 'b, W> {
    item: WorkItem<'s>,
    snap: &'b Snapshot<'a>,
    ids: PhantomData<W>,
}

impl<'s, 'a, 'b, W> SenseAll<'s, 'a, 'b, W> {
    fn new(item: WorkItem<'s>, snap: &'b Snapshot<'a>) -> Self {
        Self {
            item,
            snap,
            ids: PhantomData,
        }
    }
}

impl<W: WallIds> pulp::WithSimd for SenseAll<'_, '_, '_, W> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) {
        let Self {
            item: mut w, snap, ..
        } = self;
        // Where a perception not kept is made, agent after agent.
        let mut spare = Perception::default();
        for k in 0..w.theta.len() {
            let out = match &mut w.perceptions {
                Some(kept) => &mut kept[k],
                None => &mut spare,
            };
            let i = w.first + k;
            let before = w.marks.len();
            let close = w.close_list.open();
            perceive::<S, W>(
                simd,
                snap,
                i,
                w.scratch,
                close,
                &mut w.kept[k],
                out,
                w.marks,
            );
            w.new_points[k] = (w.marks.len() - before) as u32;
            w.close_list.seal();
            if w.paired {
                w.close_pairs.extend(lower_pairs(i, w.close_list.last()));
            }
            w.theta[k] = out.theta;
            w.briefs[k] = Brief::of(out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::World;

    /// A world that keeps no perceptions steps to the same bits as one
    /// that keeps them, and shows none; an observation made of it is the
    /// kept world's, and keeps them from then on.
    #[test]
    fn perceptions_not_kept_change_no_bit() {
        let mut cfg = crate::config::preset("2").unwrap();
        cfg.set("field.tiles", "[4, 5]").unwrap();
        cfg.agents.count = 400;
        let (mut kept, mut not) = (World::new(cfg.clone()).unwrap(), World::new(cfg).unwrap());
        not.keep_perceptions(false);
        for _ in 0..60 {
            assert_eq!(kept.step(), not.step());
            assert_eq!(kept.new_points(), not.new_points());
        }
        assert_eq!(kept.digest(), not.digest());
        assert_eq!(kept.perceptions().len(), 400);
        assert!(not.perceptions().is_empty() && not.fuzzy(0).is_none());
        let size = 400 * crate::OBSERVATION;
        let (mut a, mut b) = (vec![0.0; size], vec![0.0; size]);
        kept.observe(&mut a);
        not.observe(&mut b);
        assert!(a == b, "the observations differ");
        assert_eq!(kept.perceptions(), not.perceptions());
        assert_eq!(kept.fuzzy(7), not.fuzzy(7));
        assert_eq!(kept.step(), not.step());
        assert_eq!(not.perceptions().len(), 400);
    }

    /// On a big tiled field, sensing that reads the tile lists in place
    /// perceives exactly what sensing from the copied lists does: the
    /// sonars' readings (which wall each met), the targets, the angles and
    /// θ, and the marks, the echoes' and the beams'.
    #[test]
    fn sensing_in_place_perceives_what_the_copies_do() {
        for marks in ["echo", "beam"] {
            let mut cfg = crate::config::preset("2").unwrap();
            cfg.set("field.tiles", "[20, 25]").unwrap();
            cfg.set("sonar.marks", marks).unwrap();
            cfg.agents.count = 10_000;
            let mut w = World::new(cfg).unwrap();
            assert!(w.arena.has_tile_lists(), "the field keeps tile lists");
            // Far enough for the agents to meet obstacles, which hide points.
            for _ in 0..20 {
                w.step();
            }
            let sensed = |w: &mut World, in_place: bool| {
                w.sense_and_decide_by(|s, snap, n, paired| {
                    if in_place {
                        s.sense_and_decide_as::<TileIds>(snap, n, paired)
                    } else {
                        s.sense_and_decide_as::<Own>(snap, n, paired)
                    }
                });
                let s = &w.sensing;
                (
                    s.perceptions.clone(),
                    s.marks.concat(),
                    s.new_points.clone(),
                )
            };
            let copied = sensed(&mut w, false);
            let in_place = sensed(&mut w, true);
            assert!(
                copied.0.iter().any(|p| p.scan.nearest_wall().is_some()),
                "{marks}: walls met"
            );
            assert!(!copied.1.is_empty(), "{marks}: points marked");
            assert!(copied == in_place, "{marks}: in place and copied differ");
        }
    }
}
