//! One recorded run as the report reads it: its summary, its checks (recorded, or computed now) and whether its record is whole.

use crate::snapshot::read_recorded;
use shatter_validation::verification::analyse_with;
use shatter_validation::{Check, RunSummary, read_summary};
use std::path::{Path, PathBuf};

/// One run as the report sees it.
pub(super) struct Run {
    pub(super) dir: PathBuf,
    pub(super) label: String,
    pub(super) summary: Option<RunSummary>,
    pub(super) checks: Vec<Check>,
    pub(super) error: Option<String>,
    /// The record's first file that does not match its manifest, and how.
    pub(super) damaged: Option<String>,
}

/// The checks of a run: those its summary recorded or, for a record never checked,
/// the acceptance checks computed now (not written back).
pub(super) fn load_run(dir: &Path) -> (Option<RunSummary>, Vec<Check>, Option<String>) {
    let summary = match read_summary(dir) {
        Ok(s) => s,
        Err(e) => return (None, Vec::new(), Some(e.to_string())),
    };
    if !summary.checks.is_empty() {
        let checks = summary.checks.clone();
        return (Some(summary), checks, None);
    }
    match analyse_with(dir, &read_recorded) {
        Ok(c) => (Some(summary), c, None),
        Err(e) => (Some(summary), Vec::new(), Some(e.to_string())),
    }
}

pub(super) fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}
