//! The energy history of a run: its file and its columns.

use super::snapshot;

/// The energy time series of every run, one row per history interval.
pub const HISTORY_FILE: &str = "history.csv";

/// Simulation time (s).
pub const TIME: &str = "time";
/// Kinetic energy (J).
pub const KINETIC: &str = "kinetic";
/// Internal energy (J).
pub const INTERNAL: &str = "internal";
/// Work the boundaries did on the particles (J).
pub const BOUNDARY_WORK: &str = "boundary_work";
/// Total energy (J).
pub const TOTAL: &str = "total";
/// (E - E_0 - W_boundary) / scale.
pub const ENERGY_ERROR: &str = "energy_error";
/// The time step taken (s).
pub const DT: &str = "dt";
/// The smallest distance between two particles (m).
pub const MIN_PAIR_DISTANCE: &str = "min_pair_distance";

/// The first columns of every run's `history.csv`, in order (probe velocities follow:
/// [`probe_columns`]).
pub const HISTORY_COLUMNS: [&str; 8] = [
    TIME,
    KINETIC,
    INTERNAL,
    BOUNDARY_WORK,
    TOTAL,
    ENERGY_ERROR,
    DT,
    MIN_PAIR_DISTANCE,
];

/// The history's columns of probe `probe` in a `dimension`-D run: its mass-weighted
/// mean velocity per axis, `<probe>_vx`, `<probe>_vy`, ...
pub fn probe_columns(probe: &str, dimension: usize) -> Vec<String> {
    snapshot::VELOCITY[..dimension]
        .iter()
        .map(|c| format!("{probe}_{c}"))
        .collect()
}
