//! The flaw table of a damage run: its file, its columns and its reader.

use super::{RecordError, read_columns};
use std::path::Path;

/// The flaw table of a damage run, one row per Weibull flaw: the node that carries
/// it and its activation strain.
pub const FLAWS_FILE: &str = "flaws.csv";
/// The columns of [`FLAWS_FILE`], in order.
pub const FLAW_COLUMNS: [&str; 2] = ["node", "threshold"];

/// A run's Weibull flaws, as [`FLAWS_FILE`] holds them.
#[derive(Clone, Debug, PartialEq)]
pub struct Flaws {
    /// The node of each flaw (an index of the initial particles).
    pub node: Vec<f64>,
    /// The activation strain of each flaw.
    pub threshold: Vec<f64>,
}

/// Reads a flaw table written with [`FLAW_COLUMNS`].
pub fn read_flaws(path: impl AsRef<Path>) -> Result<Flaws, RecordError> {
    let [node, threshold] = read_columns(path.as_ref(), FLAW_COLUMNS)?;
    Ok(Flaws { node, threshold })
}
