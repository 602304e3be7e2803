//! The nightly job: every case at its full tier (ladders rung by rung), resumable,
//! with a report and a history table of every metric over past nights.

use crate::analysis::check_run;
use crate::io::{WriteError, write_atomic};
use crate::ladder::rungs;
use crate::runner::{RunOptions, git_commit, run_case};
use crate::suite::catalogue;
use shatter_cases::{CaseError, load_case};
use std::path::{Path, PathBuf};

/// Which cases and tier a nightly runs.
#[derive(Clone, Debug)]
pub struct NightlyOptions {
    /// Case names to run (all of the catalogue when empty).
    pub cases: Vec<String>,
    pub tier: String,
    pub progress: bool,
    /// Checkpoint interval of each run, in minutes of wall time.
    pub checkpoint_minutes: f64,
}

/// What a nightly did.
#[derive(Clone, Debug, Default)]
pub struct NightlyOutcome {
    pub run_dirs: Vec<PathBuf>,
    /// Runs already complete from an earlier call, not redone.
    pub skipped: usize,
    pub ran: usize,
    pub failed_checks: usize,
    pub passed_checks: usize,
}

#[derive(Debug, thiserror::Error)]
pub enum NightlyError {
    #[error(transparent)]
    Case(#[from] CaseError),
    #[error(transparent)]
    Write(#[from] WriteError),
    #[error("{0}")]
    Run(String),
}

/// A run directory holds a finished run of exactly this case (as resolved).
fn is_complete(dir: &Path, resolved: &str) -> bool {
    let same_case = std::fs::read_to_string(dir.join("case.toml")).is_ok_and(|t| t == resolved);
    let completed = std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|s| s["outcome"] == "completed" && !dir.join("checkpoint.bin").exists());
    same_case && completed
}

/// Runs (or resumes) the nightly into `out`: `out/<case>/<rung>` per run,
/// `out/history.csv`, and the report in `out/report`.
pub fn run_nightly(out: &Path, options: &NightlyOptions) -> Result<NightlyOutcome, NightlyError> {
    let mut plan: Vec<(PathBuf, String, Vec<String>, Option<String>)> = Vec::new();
    for path in catalogue() {
        let case = load_case(&path, None, &[])?;
        let name = case.spec.case.name.clone();
        if !options.cases.is_empty() && !options.cases.contains(&name) {
            continue;
        }
        if case.spec.ladder.is_some() {
            for r in rungs(&path, &options.tier)? {
                plan.push((
                    path.clone(),
                    format!("{name}/{}", r.label),
                    r.overrides,
                    None,
                ));
            }
        } else {
            plan.push((
                path.clone(),
                format!("{name}/{}", options.tier),
                Vec::new(),
                Some(options.tier.clone()),
            ));
        }
    }
    let mut outcome = NightlyOutcome::default();
    let total = plan.len();
    for (k, (path, label, overrides, tier)) in plan.into_iter().enumerate() {
        let case = load_case(&path, tier.as_deref(), &overrides)?;
        let dir = out.join(&label);
        let resolved = toml::to_string(&case.spec).unwrap_or_default();
        if is_complete(&dir, &resolved) {
            eprintln!("[{}/{total}] {label}: done in an earlier call", k + 1);
            outcome.skipped += 1;
        } else {
            let resuming = dir.join("checkpoint.bin").exists();
            eprintln!(
                "[{}/{total}] {label}{}",
                k + 1,
                if resuming { " (resuming)" } else { "" }
            );
            let run_options = RunOptions {
                progress: options.progress,
                checkpoint_every_steps: None,
                checkpoint_every_minutes: Some(options.checkpoint_minutes),
                resume: true,
            };
            run_case(&case, &dir, &run_options)
                .map_err(|e| NightlyError::Run(format!("{label}: {e}")))?;
            outcome.ran += 1;
        }
        match check_run(&dir) {
            Ok(checks) => {
                outcome.passed_checks += checks.iter().filter(|c| c.passed).count();
                outcome.failed_checks += checks.iter().filter(|c| !c.passed).count();
            }
            Err(_) => outcome.failed_checks += 1,
        }
        outcome.run_dirs.push(dir);
    }
    append_history(out, &outcome.run_dirs)?;
    Ok(outcome)
}

/// Appends this night's rows to `out/history.csv` (long format: night, commit, run,
/// metric, value), replacing rows of the same night and run so a resumed nightly
/// does not count a run twice.
fn append_history(out: &Path, run_dirs: &[PathBuf]) -> Result<(), WriteError> {
    let night = crate::report::utc_now()
        .chars()
        .take(10)
        .collect::<String>();
    let commit = git_commit().unwrap_or_else(|| "unknown".into());
    let path = out.join("history.csv");
    let header = "night,commit,run,metric,value";
    let mut rows: Vec<String> = std::fs::read_to_string(&path)
        .map(|t| t.lines().skip(1).map(str::to_string).collect())
        .unwrap_or_default();
    let mut fresh = Vec::new();
    for dir in run_dirs {
        let run = dir.strip_prefix(out).unwrap_or(dir).display().to_string();
        let Ok(summary) = shatter_validation::read_summary(dir) else {
            continue;
        };
        rows.retain(|r| !r.starts_with(&format!("{night},{commit},{run},")));
        let mut metric =
            |name: &str, value: f64| fresh.push(format!("{night},{commit},{run},{name},{value:e}"));
        metric("wall_seconds", summary.wall_seconds);
        metric(
            "particle_steps_per_second_per_core",
            summary.particle_steps_per_second / summary.threads.max(1) as f64,
        );
        metric("n_particles", summary.n_particles as f64);
        if let Some(e) = summary
            .extra
            .get("energy")
            .and_then(|e| e["relative_error"].as_f64())
        {
            metric("energy_relative_error", e);
        }
        for c in &summary.checks {
            metric(&c.name, c.value);
        }
    }
    rows.extend(fresh);
    let mut text = String::from(header);
    text.push('\n');
    for r in rows {
        text.push_str(&r);
        text.push('\n');
    }
    std::fs::create_dir_all(out).map_err(|source| WriteError {
        path: out.to_path_buf(),
        source,
    })?;
    write_atomic(&path, text.as_bytes())
}
