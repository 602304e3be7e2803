//! Cell-linked-list neighbour search.
//!
//! Each particle gets a sorted list of the partners within the larger of the two
//! supports, `extent · max(h_i, h_j)` (grad-h SPH uses each particle's own h) (compressed rows: `start[i]..start[i+1]` in `list`).
//! The lists depend only on positions and smoothing lengths, never on the thread
//! count, so every per-particle sum over them is bit-reproducible.

use crate::tensor::Vector;
use rayon::prelude::*;

/// Neighbour lists of the first `n_owners` particles among all `positions`
/// (owners first, then ghosts that only appear as partners).
#[derive(Clone, Debug, Default)]
pub struct NeighbourList {
    pub start: Vec<u32>,
    pub list: Vec<u32>,
}

impl NeighbourList {
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.list[self.start[i] as usize..self.start[i + 1] as usize]
    }

    pub fn total_pairs(&self) -> usize {
        self.list.len()
    }
}

/// A uniform grid of cells over the bounding box, particles sorted by cell.
struct CellGrid<const D: usize> {
    origin: Vector<D>,
    cell_size: f64,
    dims: [usize; D],
    cell_start: Vec<u32>,
    sorted: Vec<u32>,
}

impl<const D: usize> CellGrid<D> {
    fn new(positions: &[Vector<D>], min_cell_size: f64) -> Self {
        let mut lo = Vector::<D>::from_element(f64::INFINITY);
        let mut hi = Vector::<D>::from_element(f64::NEG_INFINITY);
        for p in positions {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        // A sparse cloud (fragments flying apart) must not allocate a huge grid:
        // coarsen the cells until there are at most a few per particle.
        let budget = 4 * positions.len() + 64;
        let mut cell_size = min_cell_size;
        let dims = loop {
            let dims: [usize; D] =
                std::array::from_fn(|k| (((hi[k] - lo[k]) / cell_size).floor() as usize) + 1);
            if dims.iter().product::<usize>() <= budget {
                break dims;
            }
            cell_size *= 1.5;
        };
        let n_cells: usize = dims.iter().product();
        let cell_of = |p: &Vector<D>| -> usize {
            let mut idx = 0;
            for k in (0..D).rev() {
                let c = (((p[k] - lo[k]) / cell_size) as usize).min(dims[k] - 1);
                idx = idx * dims[k] + c;
            }
            idx
        };
        let cells: Vec<u32> = positions.par_iter().map(|p| cell_of(p) as u32).collect();
        // Counting sort keeps particles of a cell in index order.
        let mut cell_start = vec![0u32; n_cells + 1];
        for &c in &cells {
            cell_start[c as usize + 1] += 1;
        }
        for c in 0..n_cells {
            cell_start[c + 1] += cell_start[c];
        }
        let mut fill = cell_start.clone();
        let mut sorted = vec![0u32; positions.len()];
        for (i, &c) in cells.iter().enumerate() {
            sorted[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        CellGrid {
            origin: lo,
            cell_size,
            dims,
            cell_start,
            sorted,
        }
    }

    fn coords(&self, p: &Vector<D>) -> [usize; D] {
        std::array::from_fn(|k| {
            (((p[k] - self.origin[k]) / self.cell_size) as usize).min(self.dims[k] - 1)
        })
    }

    /// Calls `f` for every particle in the 3^D block of cells around `p`, in a fixed order.
    fn for_each_near(&self, p: &Vector<D>, mut f: impl FnMut(u32)) {
        let c = self.coords(p);
        let mut lo = [0usize; D];
        let mut hi = [0usize; D];
        for k in 0..D {
            lo[k] = c[k].saturating_sub(1);
            hi[k] = (c[k] + 1).min(self.dims[k] - 1);
        }
        let mut cur = lo;
        loop {
            let mut idx = 0;
            for k in (0..D).rev() {
                idx = idx * self.dims[k] + cur[k];
            }
            let (a, b) = (
                self.cell_start[idx] as usize,
                self.cell_start[idx + 1] as usize,
            );
            for &j in &self.sorted[a..b] {
                f(j);
            }
            // Odometer over the block.
            let mut k = 0;
            loop {
                if k == D {
                    return;
                }
                if cur[k] < hi[k] {
                    cur[k] += 1;
                    break;
                }
                cur[k] = lo[k];
                k += 1;
            }
        }
    }
}

/// Builds the neighbour lists of particles `0..n_owners` among all `positions`.
pub fn find_neighbours<const D: usize>(
    positions: &[Vector<D>],
    smoothing_lengths: &[f64],
    n_owners: usize,
    extent: f64,
) -> NeighbourList {
    if positions.is_empty() {
        return NeighbourList {
            start: vec![0],
            list: Vec::new(),
        };
    }
    let h_max = smoothing_lengths.iter().cloned().fold(0.0, f64::max);
    let grid = CellGrid::new(positions, extent * h_max);
    let per_owner: Vec<Vec<u32>> = (0..n_owners)
        .into_par_iter()
        .map(|i| {
            let mut mine = Vec::with_capacity(32);
            let (xi, hi) = (positions[i], smoothing_lengths[i]);
            grid.for_each_near(&xi, |j| {
                let j_us = j as usize;
                if j_us == i {
                    return;
                }
                let support = extent * hi.max(smoothing_lengths[j_us]);
                if (positions[j_us] - xi).norm_squared() < support * support {
                    mine.push(j);
                }
            });
            mine.sort_unstable();
            mine
        })
        .collect();
    let mut start = Vec::with_capacity(n_owners + 1);
    start.push(0u32);
    let total: usize = per_owner.iter().map(Vec::len).sum();
    let mut list = Vec::with_capacity(total);
    for l in per_owner {
        list.extend_from_slice(&l);
        start.push(list.len() as u32);
    }
    NeighbourList { start, list }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn brute_force<const D: usize>(x: &[Vector<D>], h: &[f64], extent: f64, i: usize) -> Vec<u32> {
        (0..x.len())
            .filter(|&j| j != i && (x[j] - x[i]).norm() < extent * h[i].max(h[j]))
            .map(|j| j as u32)
            .collect()
    }

    fn random_cloud<const D: usize>(n: usize, seed: u64) -> (Vec<Vector<D>>, Vec<f64>) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let x = (0..n)
            .map(|_| Vector::<D>::from_fn(|_, _| rng.random_range(-1.0..1.0)))
            .collect();
        // Smoothing lengths varying by 4x exercise the h_max cell size.
        let h = (0..n).map(|_| rng.random_range(0.02..0.08)).collect();
        (x, h)
    }

    fn agrees_with_brute_force<const D: usize>(n: usize, seed: u64) {
        let (x, h) = random_cloud::<D>(n, seed);
        let owners = n * 3 / 4;
        let nl = find_neighbours(&x, &h, owners, 2.0);
        assert_eq!(nl.start.len(), owners + 1);
        for i in 0..owners {
            assert_eq!(
                nl.of(i),
                brute_force(&x, &h, 2.0, i).as_slice(),
                "particle {i}"
            );
        }
    }

    #[test]
    fn cell_list_matches_brute_force_on_random_clouds() {
        agrees_with_brute_force::<1>(400, 1);
        agrees_with_brute_force::<2>(3000, 2);
        agrees_with_brute_force::<3>(3000, 3);
    }

    #[test]
    fn sparse_clouds_do_not_blow_up_the_grid() {
        // Two particles far apart: the grid coarsens instead of allocating 1e12 cells.
        let x = vec![
            Vector::<2>::new(0.0, 0.0),
            Vector::<2>::new(1e6, 1e6),
            Vector::<2>::new(0.01, 0.0),
        ];
        let h = vec![0.01; 3];
        let nl = find_neighbours(&x, &h, 3, 2.0);
        assert_eq!(nl.of(0), &[2]);
        assert_eq!(nl.of(1), &[] as &[u32]);
    }
}
