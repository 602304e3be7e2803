//! Attaching the acceptance checks to a recorded run.

use crate::io::WriteError;
use crate::runner::write_summary;
use shatter_validation::verification::{AcceptanceError, analyse_with};
use shatter_validation::{Check, read_summary};
use std::path::Path;

#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    #[error(transparent)]
    Acceptance(#[from] AcceptanceError),
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Computes the run's checks from its record (its snapshots read from Parquet where
/// the run wrote it, else CSV) and writes them into its summary.json.
pub fn check_run(run_dir: &Path) -> Result<Vec<Check>, AnalysisError> {
    let checks = analyse_with(run_dir, &crate::snapshot::read_recorded)?;
    let mut summary = read_summary(run_dir).map_err(AcceptanceError::from)?;
    summary.checks = checks.clone();
    write_summary(run_dir, &summary)?;
    Ok(checks)
}
