//! Neighbour lists with a skin (Verlet lists): built with every pair within support
//! plus a margin, and kept until the particles have moved, or their h grown, by more
//! than the margin allows.

use crate::boundary::Ghost;
use crate::neighbours::{NeighbourList, find_neighbours_with_skin_into};
use crate::pair_view::PairView;
use crate::tensor::Vector;
use rayon::prelude::*;

/// Skin of the neighbour lists, as a fraction of the largest support.
const SKIN: f64 = 0.1;

/// The lists, and what they were built from: the positions and smoothing lengths
/// (owners, then ghosts), the ghosts, and the skin.
#[derive(Clone, Debug, Default)]
pub(crate) struct VerletList<const D: usize> {
    neighbours: NeighbourList,
    built: bool,
    owners: usize,
    ghosts: Vec<Ghost>,
    position: Vec<Vector<D>>,
    smoothing_length: Vec<f64>,
    skin: f64,
}

impl<const D: usize> VerletList<D> {
    pub(crate) fn neighbours(&self) -> &NeighbourList {
        &self.neighbours
    }

    /// Rebuilds the lists of `owners` owners and their `ghosts` from the view's
    /// positions and smoothing lengths unless the lists still hold every pair within
    /// support.
    pub(crate) fn update(
        &mut self,
        owners: usize,
        ghosts: &[Ghost],
        view: &PairView<D>,
        extent: f64,
    ) {
        if self.still_valid(owners, ghosts, view, extent) {
            return;
        }
        let total = owners + ghosts.len();
        let h_max = view.smoothing_length[..total]
            .iter()
            .cloned()
            .fold(0.0, f64::max);
        let skin = SKIN * extent * h_max;
        find_neighbours_with_skin_into(
            &mut self.neighbours,
            &view.position[..total],
            &view.smoothing_length[..total],
            owners,
            extent,
            skin,
        );
        self.record(owners, ghosts.to_vec(), view, total, skin);
    }

    /// A pair missing from the lists was at least `extent · max(h_i, h_j) + skin` apart
    /// when they were built; it is still outside the current support if twice the
    /// largest displacement plus `extent` times the largest growth of h is below the
    /// skin. The same ghosts (same sources, same planes) are needed: a mirror image
    /// moves as its source does.
    fn still_valid(
        &self,
        owners: usize,
        ghosts: &[Ghost],
        view: &PairView<D>,
        extent: f64,
    ) -> bool {
        let total = owners + ghosts.len();
        if !self.built || self.owners != owners || self.ghosts != ghosts {
            return false;
        }
        // A NaN anywhere must force a rebuild: max that keeps NaN.
        let keep_nan_max = |a: f64, b: f64| if a.is_nan() || a >= b { a } else { b };
        let (moved2, grown) = (0..total)
            .into_par_iter()
            .with_min_len(4096)
            .map(|i| {
                let moved2 = (view.position[i] - self.position[i]).norm_squared();
                let grown = (view.smoothing_length[i] - self.smoothing_length[i]).max(0.0);
                let grown = if view.smoothing_length[i].is_nan() {
                    f64::NAN
                } else {
                    grown
                };
                (moved2, grown)
            })
            .reduce(
                || (0.0, 0.0),
                |a, b| (keep_nan_max(a.0, b.0), keep_nan_max(a.1, b.1)),
            );
        // 1 % of the skin spare for the rounding of the search's comparisons.
        2.0 * moved2.sqrt() + extent * grown <= 0.99 * self.skin
    }

    fn record(
        &mut self,
        owners: usize,
        ghosts: Vec<Ghost>,
        view: &PairView<D>,
        total: usize,
        skin: f64,
    ) {
        self.built = true;
        self.owners = owners;
        self.ghosts = ghosts;
        self.position.clear();
        self.position.extend_from_slice(&view.position[..total]);
        self.smoothing_length.clear();
        self.smoothing_length
            .extend_from_slice(&view.smoothing_length[..total]);
        self.skin = skin;
    }
}
