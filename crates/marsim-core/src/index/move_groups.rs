//! The move phase in parallel, to the bit (Figure 4, "move"; see
//! [`crate::model::motion`]).
//!
//! Moves are applied one agent at a time in move order, and an agent's move
//! reads the current positions of the agents near it. Two agents whose
//! step-start positions lie farther apart than [`reach`] can never read
//! each other's position in one step (each moves at most `speed`, and a move
//! looks `2·radius + speed` around its end), so their moves commute. Agents
//! linked by chains of nearer pairs form a group; groups are independent, and
//! moving each group's members in move order, groups side by side, gives
//! exactly the sequential result. Most agents of a sparse swarm have no
//! other within reach at all: they skip the grouping and move in runs. Not
//! a mechanism of the paper: it is what lets the move phase use every core
//! without changing a bit.

use rayon::prelude::*;

use crate::index::spatial::Grid;
use crate::model::geometry::Vec2;
use crate::model::motion::order::Stride;

/// How far apart (step-start positions) two agents' moves may touch: the
/// look-around of a move's end, `2·radius + speed`, plus the move, `speed`,
/// with a hair of slack for rounding.
pub fn reach(stride: Stride) -> f64 {
    (2.0 * stride.radius + 2.0 * stride.speed) * (1.0 + 1e-6)
}

/// Where the move phase finds the agents near each one.
#[derive(Clone, Copy, Debug)]
pub enum Near<'a> {
    /// The step-start positions, indexed in cells of at least
    /// `2·radius + speed`.
    Grid(&'a Grid),
    /// What sensing found.
    Sensed(Sensed<'a>),
}

/// Agents per [`Listed`] chunk: sensing's work item.
pub const LIST_CHUNK: usize = 256;

/// The close lists (see [`crate::model::perception::perceive`]) of a chunk
/// of [`LIST_CHUNK`] agents, one after another, as sensing writes them for
/// the move to read in sequence (a big swarm's perceptions do not stay in
/// cache).
#[derive(Clone, Debug)]
pub struct Listed {
    /// Where each agent's list starts in `items`, and after them where the
    /// last one ends (CSR offsets: agent `k`'s list is
    /// `offsets[k]..offsets[k + 1]`, with no test for the first).
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl Default for Listed {
    /// No list.
    fn default() -> Self {
        Self {
            offsets: vec![0],
            items: Vec::new(),
        }
    }
}

impl Listed {
    /// Empties it, keeping its allocations.
    pub fn clear(&mut self) {
        self.offsets.truncate(1);
        self.items.clear();
    }

    /// Appends the next agent's list, as sensing does ([`Listed::open`],
    /// then [`Listed::seal`]), for the tests.
    #[cfg(test)]
    pub fn push(&mut self, close: &[u32]) {
        self.open().extend_from_slice(close);
        self.seal();
        assert_eq!(self.last(), close);
    }

    /// Where the next agent's list goes: appended to this, then
    /// [`Listed::seal`]ed (sensing writes it in place, not copied).
    pub fn open(&mut self) -> &mut Vec<u32> {
        &mut self.items
    }

    /// Ends the next agent's list, appended since the last.
    #[inline]
    pub fn seal(&mut self) {
        self.offsets.push(self.items.len() as u32);
    }

    /// The list sealed last (read only where wanted: a swarm whose move
    /// does not group its agents spares its two checks an agent).
    #[inline]
    pub fn last(&self) -> &[u32] {
        self.list(self.offsets.len() - 2)
    }

    /// The chunks of `lists` (agent 0 first), for the tests.
    #[cfg(test)]
    pub fn chunks_of(lists: &[Vec<u32>]) -> Vec<Self> {
        lists
            .chunks(LIST_CHUNK)
            .map(|chunk| {
                let mut l = Self::default();
                chunk.iter().for_each(|c| l.push(c));
                l
            })
            .collect()
    }

    /// The `k`-th agent's list.
    #[inline]
    fn list(&self, k: usize) -> &[u32] {
        &self.items[self.offsets[k] as usize..self.offsets[k + 1] as usize]
    }
}

/// What sensing found of the agents within [`reach`] of each other at the
/// step's start.
#[derive(Clone, Copy, Debug)]
pub struct Sensed<'a> {
    /// Each agent's others (see [`crate::model::perception::perceive`]), in
    /// chunks of [`LIST_CHUNK`] agents.
    pub lists: &'a [Listed],
    /// The pairs of those lists, each once as [`lower_pairs`] gives them, in
    /// runs of any order, if `paired`.
    pub pairs: &'a [Vec<(u32, u32)>],
    /// Whether sensing listed the pairs (see
    /// [`crate::model::motion::MoveScratch::wants_pairs`]).
    pub paired: bool,
}

impl Near<'_> {
    /// Whether the pairs the grouping reads are at hand: always in the
    /// grid, in what sensing found only if it listed them.
    pub fn paired(&self) -> bool {
        match self {
            Near::Grid(_) => true,
            Near::Sensed(s) => s.paired,
        }
    }
}

impl Sensed<'_> {
    /// Agent `i`'s others, as sensing listed them.
    #[inline(always)]
    pub fn close_to(&self, i: usize) -> &[u32] {
        self.lists[i / LIST_CHUNK].list(i % LIST_CHUNK)
    }
}

/// The pairs `(i, j)` of agent `i`'s list `close` with `j < i`: every pair
/// within reach once, when each agent's list is given.
pub fn lower_pairs(i: usize, close: &[u32]) -> impl Iterator<Item = (u32, u32)> + '_ {
    close
        .iter()
        .filter(move |&&j| (j as usize) < i)
        .map(move |&j| (i as u32, j))
}

/// The agents cut into groups whose moves cannot touch: members in move
/// order, group after group (by the move rank of their first member); then
/// the agents with no other within reach, in runs of `LONE_RUN` (they
/// touch nobody, so a run moves as separate groups would).
#[derive(Clone, Debug, Default)]
pub struct MoveGroups {
    /// Union-find parents, then each agent's group root.
    parent: Vec<u32>,
    /// Each group's members, in move order, as CSR arrays.
    pub starts: Vec<u32>,
    /// The members of every group, group after group.
    pub members: Vec<u32>,
    /// Where each agent sits in `members`.
    pub slot: Vec<u32>,
    count: Vec<u32>,
    /// Whether each agent has another within reach.
    paired: Vec<bool>,
    /// The agents with another within reach, and those without, ascending.
    with_others: Vec<u32>,
    alone: Vec<u32>,
}

impl MoveGroups {
    /// Groups the agents at `pos` (their neighbours found by `near`, from
    /// the same positions) for a step whose moves start at agent `first`.
    pub fn build(&mut self, first: usize, pos: &[Vec2], near: Near, stride: Stride) {
        let n = pos.len();
        self.parent.clear();
        self.parent.extend(0..n as u32);
        let r = reach(stride);
        // The pairs within reach: gathered by sensing, or found in parallel
        // from the grid (its queries are the work); the groups do not
        // depend on their order.
        let found: Vec<Vec<(u32, u32)>>;
        let pairs = match near {
            Near::Sensed(s) => s.pairs,
            Near::Grid(g) => {
                let pairs_of = |c: usize, chunk: &[Vec2]| {
                    let mut out = Vec::new();
                    for (k, &p) in chunk.iter().enumerate() {
                        let i = c * PAIR_CHUNK + k;
                        g.for_each_point_near(p, r, |j, q| {
                            if (j as usize) < i && (q - p).length_squared() < r * r {
                                out.push((i as u32, j));
                            }
                        });
                    }
                    out
                };
                found = pos
                    .par_chunks(PAIR_CHUNK)
                    .enumerate()
                    .map(|(c, chunk)| pairs_of(c, chunk))
                    .collect();
                &found
            }
        };
        self.paired.clear();
        self.paired.resize(n, false);
        for &(i, j) in pairs.iter().flatten() {
            self.union(i, j);
            self.paired[i as usize] = true;
            self.paired[j as usize] = true;
        }
        // The agents with others and those without, each ascending,
        // written without a branch (which of the two is as good as random).
        self.with_others.resize(n, 0);
        self.alone.resize(n, 0);
        let (mut w, mut a) = (0, 0);
        for (i, &p) in self.paired.iter().enumerate() {
            self.with_others[w] = i as u32;
            self.alone[a] = i as u32;
            w += usize::from(p);
            a += usize::from(!p);
        }
        self.with_others.truncate(w);
        self.alone.truncate(a);
        // Each group's size, then its members in move order.
        self.count.clear();
        self.count.resize(n + 1, 0);
        for k in 0..self.with_others.len() {
            let i = self.with_others[k] as usize;
            let root = self.find(i as u32);
            self.parent[i] = root;
            self.count[root as usize] += 1;
        }
        self.starts.clear();
        self.starts.push(0);
        self.members.clear();
        self.members.resize(n, 0);
        self.slot.clear();
        self.slot.resize(n, 0);
        // A group's place is that of its first member in move order; the
        // roots' counts become their groups' next free slots. Move order
        // runs from `first` to the end, then from 0.
        let mut next = 0u32;
        let (before, after) = (self.with_others)
            .split_at(self.with_others.partition_point(|&i| (i as usize) < first));
        for &i in after.iter().chain(before) {
            let i = i as usize;
            let root = self.parent[i] as usize;
            if self.slot_is_unset(root) {
                let size = self.count[root];
                self.count[root] = next | HIGH;
                next += size;
                self.starts.push(next);
            }
            let s = self.count[root] & !HIGH;
            self.count[root] += 1;
            self.members[s as usize] = i as u32;
            self.slot[i] = s;
        }
        // Agents with no other within reach touch nobody: in any order, a
        // run of them moves as one group would, so they go in runs.
        for (k, &i) in self.alone.iter().enumerate() {
            if k % LONE_RUN == 0 && next > *self.starts.last().unwrap_or(&0) {
                self.starts.push(next);
            }
            self.members[next as usize] = i;
            self.slot[i as usize] = next;
            next += 1;
        }
        if next > *self.starts.last().unwrap_or(&0) {
            self.starts.push(next);
        }
    }

    /// All `n` agents in one group, in move order from `first`: the plain
    /// sequential move phase (for swarms too small to gain from groups, and
    /// to test the grouping against).
    pub fn one(&mut self, first: usize, n: usize) {
        self.parent.clear();
        self.parent.resize(n, 0);
        self.starts.clear();
        self.starts.extend([0, n as u32]);
        self.members.clear();
        self.members
            .extend(crate::model::motion::order::move_order(first, n).map(|i| i as u32));
        self.slot.clear();
        self.slot.resize(n, 0);
        for (s, &i) in self.members.iter().enumerate() {
            self.slot[i as usize] = s as u32;
        }
    }

    fn slot_is_unset(&self, root: usize) -> bool {
        self.count[root] & HIGH == 0
    }

    /// Number of groups.
    pub fn len(&self) -> usize {
        self.starts.len() - 1
    }

    /// The group agent `i` is in (its root's id).
    #[cfg(test)]
    pub fn group_of(&self, i: usize) -> u32 {
        self.parent[i]
    }

    fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let up = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = up;
            x = up;
        }
        x
    }

    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        // The lower id becomes the root, so roots do not depend on the
        // order in which pairs are met.
        match ra.cmp(&rb) {
            std::cmp::Ordering::Less => self.parent[rb as usize] = ra,
            std::cmp::Ordering::Greater => self.parent[ra as usize] = rb,
            std::cmp::Ordering::Equal => {}
        }
    }
}

/// Agents whose pairs one task finds.
const PAIR_CHUNK: usize = 1024;

/// Agents with no other within reach moved by one task, one after another.
const LONE_RUN: usize = 16;

/// Marks a root's count as already turned into its group's next slot.
const HIGH: u32 = 1 << 31;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::OnBlock;

    #[test]
    fn listed_chunks_give_every_agent_its_own_list() {
        // Three chunks and a part, lists of 0 to 4 others, some empty.
        let n = 3 * LIST_CHUNK + 7;
        let lists: Vec<Vec<u32>> = (0..n)
            .map(|i| (0..i % 5).map(|k| ((i * 31 + k * 7) % n) as u32).collect())
            .collect();
        let chunks = Listed::chunks_of(&lists);
        assert_eq!(chunks.len(), 4);
        let sensed = Sensed {
            lists: &chunks,
            pairs: &[],
            paired: false,
        };
        for (i, want) in lists.iter().enumerate() {
            assert_eq!(sensed.close_to(i), &want[..], "agent {i}");
        }
    }

    #[test]
    fn near_agents_share_a_group_in_move_order() {
        // Reach is 2·1 + 2·1 = 4: 0–1 (3 apart) and 1–2 (3.5) chain up;
        // 3 is 10 away from all.
        let pos = [
            Vec2::new(10.0, 10.0),
            Vec2::new(13.0, 10.0),
            Vec2::new(16.5, 10.0),
            Vec2::new(30.0, 10.0),
        ];
        let mut grid = Grid::new(50.0, 50.0, 4.0);
        grid.rebuild_points(&pos);
        let stride = Stride {
            speed: 1.0,
            radius: 1.0,
            on_block: OnBlock::Slide,
        };
        let mut g = MoveGroups::default();
        // Moves start at agent 2: order 2, 3, 0, 1.
        g.build(2, &pos, Near::Grid(&grid), stride);
        // Sensing's lists of the others within reach give the same groups.
        let lists = [vec![1], vec![0, 2], vec![1], vec![]];
        let pairs = [lists
            .iter()
            .enumerate()
            .flat_map(|(i, close)| lower_pairs(i, close))
            .collect()];
        assert_eq!(pairs[0], vec![(1, 0), (2, 1)]);
        let mut listed = MoveGroups::default();
        let chunks = Listed::chunks_of(&lists);
        let near = Near::Sensed(Sensed {
            lists: &chunks,
            pairs: &pairs,
            paired: true,
        });
        listed.build(2, &pos, near, stride);
        assert_eq!((&listed.starts, &listed.members), (&g.starts, &g.members));
        assert_eq!(g.len(), 2);
        assert_eq!(g.starts, vec![0, 3, 4]);
        assert_eq!(g.members, vec![2, 0, 1, 3]);
        assert_eq!(g.slot, vec![1, 2, 0, 3]);
        assert_eq!(g.group_of(2), g.group_of(0));
        assert_ne!(g.group_of(3), g.group_of(0));
    }
}
