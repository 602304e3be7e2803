//! Loading a case to run: the cases crate reads the file and checks every key and
//! value of the scene; the verification case its `[validation]` table names checks
//! that table's keys and resolves the reference data files it names.

use shatter_cases::{CaseError, LoadedCase};
use std::path::Path;

/// The case at `path` at `tier` (its overrides, then `set`), checked whole.
pub fn load_case(path: &Path, tier: Option<&str>, set: &[String]) -> Result<LoadedCase, CaseError> {
    shatter_cases::load_case_with(path, tier, set, &shatter_validation::verification::prepare)
}

/// The case at `path` at `tier` as its quick-suite variant `name`, checked whole.
pub fn load_variant(path: &Path, tier: &str, name: &str) -> Result<LoadedCase, CaseError> {
    shatter_cases::load_variant_with(path, tier, name, &shatter_validation::verification::prepare)
}
