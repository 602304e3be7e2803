//! The fragment table of a damage run's snapshot: its file and its columns.

use super::snapshot;

/// The fragment table of snapshot `k`: one row per fragment, heaviest first.
pub fn fragments_file(k: usize) -> String {
    format!("fragments_{k:03}.csv")
}

/// The fragment's index, the one the snapshot's [`snapshot::FRAGMENT`] column holds.
pub const INDEX: &str = snapshot::FRAGMENT;
/// The fragment's mass (kg, per unit depth in 2-D).
pub const MASS: &str = snapshot::MASS;
/// How many nodes the fragment holds.
pub const NODES: &str = "nodes";
/// The centre of mass, per axis (the snapshot's position names).
pub const CENTRE: [&str; 3] = snapshot::POSITION;
/// The mean velocity, per axis (the snapshot's velocity names).
pub const VELOCITY: [&str; 3] = snapshot::VELOCITY;
/// The smallest x any of the fragment's nodes has (m).
pub const XMIN: &str = "xmin";
/// The largest x any of the fragment's nodes has (m).
pub const XMAX: &str = "xmax";

/// The columns of a `dimension`-D run's fragment table, in order.
pub fn fragment_columns(dimension: usize) -> Vec<&'static str> {
    let mut cols = vec![INDEX, MASS, NODES];
    cols.extend_from_slice(&CENTRE[..dimension]);
    cols.extend_from_slice(&VELOCITY[..dimension]);
    cols.extend_from_slice(&[XMIN, XMAX]);
    cols
}
