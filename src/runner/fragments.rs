//! The fragments of a damage run's snapshot: found in the solver's state and
//! written as the snapshot's fragment table.

use crate::io::{CsvTable, WriteError};
use shatter_solver::Simulation;
use shatter_solver::fragments::Fragment;
use std::path::Path;

/// Fragments (friends-of-friends over nodes below the damage threshold) of the
/// current state, heaviest first, and each node's fragment index (by state index).
/// `breakable[m]` says whether material `m` can be part of a fragment.
pub(super) fn fragments_of<const D: usize>(
    sim: &Simulation<D>,
    breakable: &[bool],
) -> (Vec<Fragment>, Vec<Option<u32>>) {
    use shatter_solver::fragments::{DEFAULT_DAMAGE_THRESHOLD, find_fragments, linking_length};
    let s = &sim.state;
    // Nodes of other materials count as fully damaged: never in a fragment.
    let damage: Vec<f64> = (0..s.len())
        .map(|i| {
            if breakable
                .get(s.material[i] as usize)
                .copied()
                .unwrap_or(true)
            {
                s.damage[i]
            } else {
                1.0
            }
        })
        .collect();
    find_fragments(
        &s.position,
        &s.velocity,
        &s.mass,
        &s.smoothing_length,
        &damage,
        &s.id,
        DEFAULT_DAMAGE_THRESHOLD,
        linking_length(&sim.physics),
    )
}

/// The fragment table: one row per fragment, heaviest first, in the columns of
/// [`shatter_validation::record::fragments`].
pub(super) fn write_fragments<const D: usize>(
    fragments: &[Fragment],
    path: &Path,
) -> Result<(), WriteError> {
    let mut t = CsvTable::new(&shatter_validation::record::fragment_columns(D));
    for (k, f) in fragments.iter().enumerate() {
        let mut row = vec![k as f64, f.mass, f.nodes as f64];
        row.extend_from_slice(&f.centre_of_mass);
        row.extend_from_slice(&f.velocity);
        row.extend_from_slice(&[f.axis_extent.0, f.axis_extent.1]);
        t.row(&row);
    }
    t.write(path)
}
