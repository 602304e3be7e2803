//! A probe's VISAR trace: its file, its columns and its reader.

use super::{RecordError, read_columns};
use std::path::Path;

/// The columns of a probe's VISAR trace ([`visar_file`]), in order: time (s) and
/// the velocity the probe records (m/s).
pub const VISAR_COLUMNS: [&str; 2] = ["time", "velocity"];

/// The file of probe `probe`'s VISAR trace in a run directory.
pub fn visar_file(probe: &str) -> String {
    format!("visar_{probe}.csv")
}

/// Reads probe `probe`'s VISAR trace in `run_dir`: (times, velocities).
pub fn read_visar(run_dir: &Path, probe: &str) -> Result<(Vec<f64>, Vec<f64>), RecordError> {
    let [t, v] = read_columns(&run_dir.join(visar_file(probe)), VISAR_COLUMNS)?;
    Ok((t, v))
}
