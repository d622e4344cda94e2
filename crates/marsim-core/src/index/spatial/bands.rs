//! Filing many points in a [`Grid`] on several threads: the grid's rows cut
//! into bands, each band counted and filled by its own task. Not a mechanism
//! of the paper: the agents' grid is rebuilt every step (Figure 4's sensing
//! reads it), and for a big swarm its counting sort was the largest
//! sequential part of a step.
//!
//! The result is [`Grid::rebuild_points`]' to the bit: a band holds a run of
//! whole cells, so its items form one contiguous run of `items`, and each
//! task files its points in the same order as the sequential sort (ids
//! ascending within a cell).

use rayon::prelude::*;

use super::Grid;
use crate::model::geometry::Vec2;

/// Points whose cells one task works out.
const CHUNK: usize = 4096;

/// From this many points, filing in bands pays: from the swarm size at
/// which `marsim run` keeps the other workers awake (measured on preset 2
/// tiled, 2 threads: 10 000 agents, 18 → 15 ns per agent; 100 000, 36 →
/// 22; and with the workers awake, 1000 agents 2–6 % faster steps, with the
/// map's marks beside the move from the same size).
const BANDED: usize = crate::index::awake::AGENTS_TO_SHARE;

impl Grid {
    /// [`Grid::rebuild_points`], on every worker of rayon's pool when there
    /// are many points (the same grid either way).
    pub fn rebuild_points_par(&mut self, points: &[Vec2]) {
        let bands = if points.len() < BANDED {
            1
        } else {
            rayon::current_num_threads()
        };
        self.rebuild_points_in_bands(points, bands);
    }

    /// [`Grid::rebuild_points`], the rows cut into `bands` bands filed side
    /// by side (one band: the sequential sort itself).
    pub fn rebuild_points_in_bands(&mut self, points: &[Vec2], bands: usize) {
        let bands = bands.clamp(1, self.ny);
        if bands == 1 {
            return self.rebuild_points(points);
        }
        let (nx, cells) = (self.nx, self.nx * self.ny);
        // Each point's cell, into the grid's buffer (taken out meanwhile).
        let mut filed = std::mem::take(&mut self.item_cell);
        filed.resize(points.len(), 0);
        let grid = &*self;
        filed
            .par_chunks_mut(CHUNK)
            .zip(points.par_chunks(CHUNK))
            .for_each(|(cs, ps)| {
                for (c, &p) in cs.iter_mut().zip(ps) {
                    let (cx, cy) = grid.cell_of(p);
                    *c = (cy * nx + cx) as u32;
                }
            });
        // Band b holds rows [b·ny/bands, (b + 1)·ny/bands).
        let first_cell = |b: usize| b * self.ny / bands * nx;
        let mut starts: Vec<(usize, &mut [u32])> = Vec::with_capacity(bands);
        let mut rest = &mut self.starts[..cells];
        for b in 0..bands {
            let (band, tail) = rest.split_at_mut(first_cell(b + 1) - first_cell(b));
            starts.push((first_cell(b), band));
            rest = tail;
        }
        let cell_of = &filed[..];
        // Each band's cell ends, counted from the band's own start.
        let totals: Vec<u32> = starts
            .par_iter_mut()
            .map(|(lo, band)| {
                band.fill(0);
                for &c in cell_of {
                    if let Some(s) = band.get_mut((c as usize).wrapping_sub(*lo)) {
                        *s += 1;
                    }
                }
                let mut end = 0;
                for s in band.iter_mut() {
                    end += *s;
                    *s = end;
                }
                end
            })
            .collect();
        self.items.resize(points.len(), 0);
        self.item_pos.resize(points.len(), Vec2::ZERO);
        let mut runs = Vec::with_capacity(bands);
        let (mut items, mut pos) = (&mut self.items[..], &mut self.item_pos[..]);
        for &t in &totals {
            let (ib, it) = items.split_at_mut(t as usize);
            let (pb, pt) = pos.split_at_mut(t as usize);
            runs.push((ib, pb));
            (items, pos) = (it, pt);
        }
        let offsets = totals.iter().scan(0, |sum, &t| {
            *sum += t;
            Some(*sum - t)
        });
        // Filling each band from the back, as the sequential sort does.
        starts
            .into_par_iter()
            .zip(runs)
            .zip(offsets.collect::<Vec<u32>>())
            .for_each(|(((lo, band), (items, pos)), offset)| {
                for (i, &c) in cell_of.iter().enumerate().rev() {
                    if let Some(s) = band.get_mut((c as usize).wrapping_sub(lo)) {
                        *s -= 1;
                        items[*s as usize] = i as u32;
                        pos[*s as usize] = points[i];
                    }
                }
                band.iter_mut().for_each(|s| *s += offset);
            });
        self.starts[cells] = points.len() as u32;
        self.item_cell = filed;
        self.points_filed = true;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Any number of bands files the points as the sequential sort does:
        /// the same cells, items and positions, to the bit.
        #[test]
        fn bands_file_as_the_sequential_sort(
            pts in prop::collection::vec((-5.0f64..55.0, -5.0f64..35.0), 0..400),
            cell in 0.5f64..12.0,
            bands in 1usize..6,
        ) {
            let pts: Vec<Vec2> = pts.into_iter().map(|(x, y)| Vec2::new(x, y)).collect();
            let mut one = Grid::new(50.0, 30.0, cell);
            one.rebuild_points(&pts);
            let mut banded = Grid::new(50.0, 30.0, cell);
            // Filed twice, so stale counts of the first filing must not show.
            banded.rebuild_points_in_bands(&pts[..pts.len() / 2], bands);
            banded.rebuild_points_in_bands(&pts, bands);
            prop_assert_eq!(&banded.starts, &one.starts);
            prop_assert_eq!(&banded.items, &one.items);
            prop_assert_eq!(&banded.item_pos, &one.item_pos);
        }
    }
}
