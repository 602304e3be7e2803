//! The nightly job: every case at its full tier (ladders rung by rung), resumable,
//! with a report and a history table of every metric over past nights.

use crate::analysis::check_run;
use crate::integrity::{CHECKPOINT_FILE, Identity, identity_of_record, read_checkpoint};
use crate::io::WriteError;
use crate::ladder::rungs;
use crate::load::load_case;
use crate::provenance::git_commit;
use crate::runner::{RunOptions, run_case};
use crate::suite::catalogue;
use crate::table::{Cells, FloatFormat, Table, TableError, f64_column, read_parquet, str_column};
use shatter_cases::CaseError;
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

/// A run directory holds a finished, whole run of exactly this case: the identity of
/// its record (case as resolved, materials; the build aside, as a finished run mixes
/// none) is `identity`'s, and every file matches the record's manifest.
fn is_complete(dir: &Path, identity: &Identity) -> bool {
    let same_case = identity_of_record(dir)
        .is_some_and(|recorded| recorded.differences(identity, false).is_empty());
    let completed = shatter_validation::read_summary(dir).is_ok_and(|s| {
        s.completed()
            && !dir.join(CHECKPOINT_FILE).exists()
            && shatter_validation::verify_record(dir, &s).is_ok()
    });
    same_case && completed
}

/// Runs (or resumes) the nightly into `out`: `out/<case>/<rung>` per run,
/// `out/history.csv` and `out/history.parquet` (see [`append_history`]); the caller
/// writes the report.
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
    // Which run is next, one line each (also in a log when stderr is not a terminal);
    // nothing under --quiet.
    let say = |line: String| {
        if options.progress {
            eprintln!("{line}");
        }
    };
    for (k, (path, label, overrides, tier)) in plan.into_iter().enumerate() {
        let case = load_case(&path, tier.as_deref(), &overrides)?;
        let dir = out.join(&label);
        let identity = Identity::of(&case);
        if is_complete(&dir, &identity) {
            say(format!(
                "[{}/{total}] {label}: done in an earlier call",
                k + 1
            ));
            outcome.skipped += 1;
        } else {
            // A checkpoint of another case or build, or a damaged one, is not resumed:
            // the run starts afresh (the checkpoint is replaced at its first interval).
            let resume = match read_checkpoint(&dir, &identity) {
                Ok(Some(_)) => {
                    say(format!("[{}/{total}] {label} (resuming)", k + 1));
                    true
                }
                Ok(None) => {
                    say(format!("[{}/{total}] {label}", k + 1));
                    false
                }
                Err(refused) => {
                    // A refused checkpoint is said even under --quiet.
                    eprintln!(
                        "[{}/{total}] {label} (run afresh: {} {})",
                        k + 1,
                        refused.path.display(),
                        refused.reason
                    );
                    false
                }
            };
            let run_options = RunOptions {
                progress: options.progress,
                label: Some(format!("[{}/{total}] {label}", k + 1)),
                checkpoint_every_steps: None,
                checkpoint_every_minutes: Some(options.checkpoint_minutes),
                resume,
            };
            run_case(&case, &dir, &run_options)
                .map_err(|e| NightlyError::Run(format!("{label}: {e}")))?;
            outcome.ran += 1;
        }
        match check_run(&dir) {
            Ok(checks) => {
                outcome.passed_checks += checks
                    .iter()
                    .filter(|c| c.passed && c.kind != shatter_validation::CheckKind::Report)
                    .count();
                outcome.failed_checks += checks.iter().filter(|c| !c.passed).count();
            }
            Err(_) => outcome.failed_checks += 1,
        }
        outcome.run_dirs.push(dir);
    }
    let night = crate::provenance::utc_now()
        .chars()
        .take(10)
        .collect::<String>();
    let commit = git_commit().unwrap_or_else(|| "unknown".into());
    append_history(out, &outcome.run_dirs, &night, &commit)?;
    Ok(outcome)
}

/// The nightly history table beside the runs: `out/history.csv` and, with the same
/// rows, `out/history.parquet`.
pub const HISTORY_CSV: &str = "history.csv";
pub const HISTORY_PARQUET: &str = "history.parquet";

/// One row of the nightly history: one metric of one run on one night.
#[derive(Clone, Debug, PartialEq)]
pub struct HistoryRow {
    /// `YYYY-MM-DD` (UTC).
    pub night: String,
    pub commit: String,
    /// The run directory under the nightly's `--out`, e.g. `sod/800`.
    pub run: String,
    pub metric: String,
    pub value: f64,
}

/// The history as a table: night, commit, run, metric (strings), value (f64, printed
/// in the CSV as the shortest text that reads back to the same f64).
pub fn history_table(rows: &[HistoryRow]) -> Table {
    let text =
        |f: fn(&HistoryRow) -> &String| Cells::Text(rows.iter().map(|r| f(r).clone()).collect());
    let mut table = Table::default();
    table.push("night", text(|r| &r.night));
    table.push("commit", text(|r| &r.commit));
    table.push("run", text(|r| &r.run));
    table.push("metric", text(|r| &r.metric));
    table.push(
        "value",
        Cells::Float(
            rows.iter().map(|r| Some(r.value)).collect(),
            FloatFormat::Shortest,
        ),
    );
    table
}

/// The rows of a `history.csv` text; lines that are not five fields with a number
/// last are skipped.
pub fn parse_history_csv(text: &str) -> Vec<HistoryRow> {
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f.len() == 5).then_some(())?;
            Some(HistoryRow {
                night: f[0].to_string(),
                commit: f[1].to_string(),
                run: f[2].to_string(),
                metric: f[3].to_string(),
                value: f[4].parse().ok()?,
            })
        })
        .collect()
}

/// The rows of a `history.parquet` table, read with polars.
pub fn read_history_parquet(path: &Path) -> Result<Vec<HistoryRow>, TableError> {
    let df = read_parquet(path)?;
    let columns = || -> polars::prelude::PolarsResult<_> {
        Ok((
            str_column(&df, "night")?,
            str_column(&df, "commit")?,
            str_column(&df, "run")?,
            str_column(&df, "metric")?,
            f64_column(&df, "value")?,
        ))
    };
    let (night, commit, run, metric, value) = columns().map_err(|source| TableError::Polars {
        path: path.to_path_buf(),
        source,
    })?;
    Ok((0..df.height())
        .filter_map(|k| {
            Some(HistoryRow {
                night: night[k].clone()?,
                commit: commit[k].clone()?,
                run: run[k].clone()?,
                metric: metric[k].clone()?,
                value: value[k]?,
            })
        })
        .collect())
}

/// The nightly history whose CSV or Parquet file is `path`, and the file it was read
/// from: `history.parquet` beside it (through polars) when that exists and reads,
/// else `history.csv`; `None` when neither does.
pub fn read_history(path: &Path) -> Option<(PathBuf, Vec<HistoryRow>)> {
    let parquet = path.with_extension("parquet");
    if let Ok(rows) = read_history_parquet(&parquet) {
        return Some((parquet, rows));
    }
    let csv = path.with_extension("csv");
    let text = std::fs::read_to_string(&csv).ok()?;
    Some((csv, parse_history_csv(&text)))
}

/// Appends the rows of `night` (`YYYY-MM-DD`) at `commit` to `out/history.csv` and
/// `out/history.parquet` (long format: night, commit, run, metric, value), replacing
/// rows of the same night, commit and run so a resumed nightly does not count a run
/// twice. Both files are written atomically, the CSV first: it is the table read back
/// here (the Parquet one only when there is no CSV), so a kill between the two writes
/// leaves a Parquet table one night behind that the next call rewrites whole.
pub fn append_history(
    out: &Path,
    run_dirs: &[PathBuf],
    night: &str,
    commit: &str,
) -> Result<(), WriteError> {
    let csv = out.join(HISTORY_CSV);
    let parquet = out.join(HISTORY_PARQUET);
    let mut rows = match std::fs::read_to_string(&csv) {
        Ok(text) => parse_history_csv(&text),
        Err(_) => read_history_parquet(&parquet).unwrap_or_default(),
    };
    let mut fresh = Vec::new();
    for dir in run_dirs {
        let run = dir.strip_prefix(out).unwrap_or(dir).display().to_string();
        let Ok(summary) = shatter_validation::read_summary(dir) else {
            continue;
        };
        rows.retain(|r| !(r.night == night && r.commit == commit && r.run == run));
        let mut metric = |name: &str, value: f64| {
            fresh.push(HistoryRow {
                night: night.to_string(),
                commit: commit.to_string(),
                run: run.clone(),
                metric: name.to_string(),
                value,
            })
        };
        metric("wall_seconds", summary.wall_seconds);
        metric(
            "particle_steps_per_second_per_core",
            summary.particle_steps_per_second / summary.threads.max(1) as f64,
        );
        metric("n_particles", summary.n_particles as f64);
        metric("energy_relative_error", summary.energy.relative_error);
        for c in &summary.checks {
            metric(&c.name, c.value);
        }
    }
    rows.extend(fresh);
    std::fs::create_dir_all(out).map_err(|source| WriteError {
        path: out.to_path_buf(),
        source,
    })?;
    let table = history_table(&rows);
    table.write_csv(&csv)?;
    table.write_parquet(&parquet)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows() -> Vec<HistoryRow> {
        [
            ("2026-01-01", "sod/800", "wall_seconds", 0.217),
            ("2026-01-01", "sod/800", "sod.l1_density_error", 3.566952e-3),
            ("2026-01-02", "sod/800", "energy_relative_error", f64::NAN),
        ]
        .map(|(night, run, metric, value)| HistoryRow {
            night: night.into(),
            commit: "abc123".into(),
            run: run.into(),
            metric: metric.into(),
            value,
        })
        .to_vec()
    }

    fn same(a: &[HistoryRow], b: &[HistoryRow]) -> bool {
        a.len() == b.len()
            && a.iter().zip(b).all(|(x, y)| {
                (
                    x.night.as_str(),
                    x.commit.as_str(),
                    x.run.as_str(),
                    x.metric.as_str(),
                ) == (
                    y.night.as_str(),
                    y.commit.as_str(),
                    y.run.as_str(),
                    y.metric.as_str(),
                ) && (x.value.to_bits() == y.value.to_bits()
                    || (x.value.is_nan() && y.value.is_nan()))
            })
    }

    #[test]
    fn history_reads_back_the_same_rows_from_csv_and_parquet() {
        let table = history_table(&rows());
        assert!(same(&parse_history_csv(&table.to_csv()), &rows()));
        let dir = std::env::temp_dir()
            .join("shatter-lib-tests")
            .join("history");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        table.write_parquet(&dir.join(HISTORY_PARQUET)).unwrap();
        assert!(same(
            &read_history_parquet(&dir.join(HISTORY_PARQUET)).unwrap(),
            &rows()
        ));
    }

    /// A Parquet table that does not read (garbage, or cut short) is passed over for
    /// the CSV, without a panic.
    #[test]
    fn history_falls_back_to_the_csv_when_the_parquet_does_not_read() {
        let dir = std::env::temp_dir()
            .join("shatter-lib-tests")
            .join("history-bad");
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let table = history_table(&rows());
        table.write_csv(&dir.join(HISTORY_CSV)).unwrap();
        let csv = dir.join(HISTORY_CSV);
        assert_eq!(read_history(&csv).unwrap().0, csv, "no Parquet table yet");
        let bytes = table.to_parquet().unwrap();
        for bad in [&b"not parquet"[..], &bytes[..bytes.len() / 2], &bytes[8..]] {
            std::fs::write(dir.join(HISTORY_PARQUET), bad).unwrap();
            let (source, read) = read_history(&csv).unwrap();
            assert_eq!(source, csv);
            assert!(same(&read, &rows()));
        }
        std::fs::write(dir.join(HISTORY_PARQUET), &bytes).unwrap();
        let (source, read) = read_history(&csv).unwrap();
        assert_eq!(source, dir.join(HISTORY_PARQUET));
        assert!(same(&read, &rows()));
        assert!(read_history(&dir.join("missing/history.csv")).is_none());
    }
}
