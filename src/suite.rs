//! The case catalogue and the quick suite: every verification case at its quick tier.

use crate::analysis::check_run;
use crate::load::{load_case, load_variant};
use crate::runner::{RunOptions, run_case};
use shatter_cases::{CaseError, LoadedCase, default_case_dir};
use shatter_validation::Check;
use std::path::{Path, PathBuf};

/// Case files shipped in cases/, in name order.
pub fn catalogue() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(default_case_dir())
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    files.retain(|p| {
        p.extension().is_some_and(|e| e == "toml")
            && p.file_name()
                .is_some_and(|n| n != "materials.toml" && n != "Cargo.toml")
    });
    files.sort();
    files
}

/// A case name (`sod`) or a path to a case file.
pub fn resolve_case_path(name_or_path: &str) -> PathBuf {
    let p = Path::new(name_or_path);
    if p.exists() || name_or_path.ends_with(".toml") {
        return p.to_path_buf();
    }
    default_case_dir().join(format!("{name_or_path}.toml"))
}

/// One case's outcome in a suite.
#[derive(Debug)]
pub struct SuiteEntry {
    pub case: String,
    pub dir: PathBuf,
    pub checks: Vec<Check>,
    pub error: Option<String>,
    pub wall_seconds: f64,
    pub n_particles: u64,
    pub particle_steps_per_second: f64,
}

/// Loads every catalogued case at `tier`, each followed by its variants (refusing the
/// suite if any case is bad).
pub fn load_catalogue(tier: &str) -> Result<Vec<LoadedCase>, CaseError> {
    let mut out = Vec::new();
    for p in catalogue() {
        let case = load_case(&p, Some(tier), &[])?;
        let names: Vec<String> = case.spec.variants.iter().map(|v| v.name.clone()).collect();
        out.push(case);
        for name in names {
            out.push(load_variant(&p, tier, &name)?);
        }
    }
    Ok(out)
}

/// Runs and checks `cases`, each into `out/<case name>`.
pub fn run_suite(cases: &[LoadedCase], out: &Path, progress: bool) -> Vec<SuiteEntry> {
    cases
        .iter()
        .map(|case| {
            let dir = out.join(case.label());
            let mut entry = SuiteEntry {
                case: case.label(),
                dir: dir.clone(),
                checks: Vec::new(),
                error: None,
                wall_seconds: 0.0,
                n_particles: 0,
                particle_steps_per_second: 0.0,
            };
            match run_case(
                case,
                &dir,
                &RunOptions {
                    progress,
                    ..Default::default()
                },
            ) {
                Ok(outcome) => {
                    entry.wall_seconds = outcome.summary.wall_seconds;
                    entry.n_particles = outcome.summary.n_particles;
                    entry.particle_steps_per_second = outcome.summary.particle_steps_per_second;
                    if let Some(f) = outcome.failure {
                        entry.error = Some(f.to_string());
                    }
                    match check_run(&dir) {
                        Ok(c) => entry.checks = c,
                        Err(e) => entry.error = Some(e.to_string()),
                    }
                }
                Err(e) => entry.error = Some(e.to_string()),
            }
            entry
        })
        .collect()
}

/// The table of checks, one line each, and the pass/fail count.
/// The table's word for a check's outcome: a report has none.
pub fn verdict(c: &Check) -> &'static str {
    match (c.kind, c.passed) {
        (shatter_validation::CheckKind::Report, _) => "reported",
        (_, true) => "pass",
        (_, false) => "FAIL",
    }
}

/// Checks of a suite by kind and verdict.
pub fn tally(entries: &[SuiteEntry]) -> shatter_validation::Tally {
    shatter_validation::Tally::of_checks(entries.iter().flat_map(|e| &e.checks))
}

/// The suite's table of checks, with the checks that passed and failed (gates and
/// bounds; reports have no verdict and count in neither). A check with a reason for
/// its tolerance has it on the line below.
pub fn format_table(entries: &[SuiteEntry]) -> (String, usize, usize) {
    let mut out = String::new();
    let (mut passed, mut failed) = (0, 0);
    out.push_str(&format!(
        "{:<20} {:<44} {:<6} {:>12} {:>12} {:>10}  {}\n",
        "case", "check", "kind", "value", "reference", "tolerance", "result"
    ));
    for e in entries {
        if let Some(err) = &e.error {
            out.push_str(&format!("{:<20} {:<44} {}\n", e.case, "run", err));
            // A stopped run also fails its `run.reached_end_time` check: count it once.
            if e.checks.is_empty() {
                failed += 1;
            }
        }
        for c in &e.checks {
            out.push_str(&format!(
                "{:<20} {:<44} {:<6} {:>12.5e} {:>12.5e} {:>10.3e}  {}\n",
                e.case,
                c.name,
                c.kind.label(),
                c.value,
                c.reference,
                c.tolerance,
                verdict(c)
            ));
            // The reason for a gate's tolerance on its own line, under the check's name.
            if !c.reason.is_empty() {
                out.push_str(&format!("{:<20}   reason: {}\n", "", c.reason));
            }
            match (c.kind, c.passed) {
                (shatter_validation::CheckKind::Report, _) => {}
                (_, true) => passed += 1,
                (_, false) => failed += 1,
            }
        }
    }
    (out, passed, failed)
}
