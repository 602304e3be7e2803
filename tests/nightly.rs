//! The nightly job: a second call redoes no finished run and adds no
//! duplicate history rows; the history is kept twice, as `history.csv` and as
//! `history.parquet` (polars) with the same rows, and the report reads the Parquet one.

use crate::common::scratch;
use polars::prelude::{DataType, ParquetReader, SerReader};
use std::path::{Path, PathBuf};
use std::process::Command;

fn nightly(out: &std::path::Path) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_shatter"))
        .args(["nightly", "--case", "sod", "--tier", "quick", "--out"])
        .arg(out)
        .output()
        .unwrap();
    String::from_utf8_lossy(&o.stdout).to_string()
}

/// The rows of `history.csv`, as its text fields and the parsed value.
fn csv_rows(out: &Path) -> Vec<([String; 4], f64)> {
    let text = std::fs::read_to_string(out.join("history.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("night,commit,run,metric,value"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 5, "{l}");
            (
                [f[0], f[1], f[2], f[3]].map(str::to_string),
                f[4].parse().unwrap(),
            )
        })
        .collect()
}

/// Reads `history.parquet` with polars and asserts it holds exactly the rows of
/// `history.csv`, in order, with typed columns (strings and f64) and the same f64
/// values bit for bit; returns the rows.
fn assert_parquet_matches_csv(out: &Path) -> Vec<([String; 4], f64)> {
    let csv = csv_rows(out);
    let file = std::fs::File::open(out.join("history.parquet")).unwrap();
    let df = ParquetReader::new(file).finish().unwrap();
    let names: Vec<String> = df.columns().iter().map(|c| c.name().to_string()).collect();
    assert_eq!(names, ["night", "commit", "run", "metric", "value"]);
    for c in &df.columns()[..4] {
        assert_eq!(c.dtype(), &DataType::String, "{}", c.name());
    }
    assert_eq!(df.columns()[4].dtype(), &DataType::Float64);
    assert_eq!(df.height(), csv.len(), "Parquet and CSV row counts");
    let text: Vec<Vec<Option<&str>>> = df.columns()[..4]
        .iter()
        .map(|c| c.str().unwrap().iter().collect())
        .collect();
    let values: Vec<Option<f64>> = df.column("value").unwrap().f64().unwrap().iter().collect();
    for (k, (fields, value)) in csv.iter().enumerate() {
        for (j, f) in fields.iter().enumerate() {
            assert_eq!(text[j][k], Some(f.as_str()), "row {k}, column {j}");
        }
        let v = values[k].unwrap_or_else(|| panic!("row {k}: null value"));
        assert!(
            v.to_bits() == value.to_bits() || (v.is_nan() && value.is_nan()),
            "row {k} {fields:?}: Parquet {v:e}, CSV {value:e}"
        );
    }
    csv
}

#[test]
fn nightly_resumes_without_redoing_finished_runs() {
    let out = scratch("nightly");
    let first = nightly(&out);
    assert!(
        first.contains("3 runs (3 run now, 0 done earlier)"),
        "{first}"
    );
    // The checks are recomputed into summary.json each call; the snapshot is the run.
    let summary = out.join("sod/800/snapshot_000.csv");
    let stamp = std::fs::metadata(&summary).unwrap().modified().unwrap();
    let history_rows = std::fs::read_to_string(out.join("history.csv"))
        .unwrap()
        .lines()
        .count();
    let second = nightly(&out);
    assert!(
        second.contains("3 runs (0 run now, 3 done earlier)"),
        "{second}"
    );
    assert_eq!(
        std::fs::metadata(&summary).unwrap().modified().unwrap(),
        stamp,
        "a finished run was redone"
    );
    let rows = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert_eq!(
        rows.lines().count(),
        history_rows,
        "the same night's rows were duplicated"
    );
    assert!(
        rows.lines()
            .any(|l| l.contains(",sod/1600,sod.l1_density_error,"))
    );
    assert!(out.join("report/index.html").exists());
    assert_eq!(assert_parquet_matches_csv(&out).len(), history_rows - 1);
}

/// Two nights of history: `history.parquet` read back with polars has the rows and
/// values of `history.csv` after each, and grows by exactly one night's rows (the
/// second night appended again replaces its rows). The report plots the history from
/// the Parquet table, and from the CSV when there is no Parquet table.
#[test]
fn nightly_history_parquet_matches_csv_over_two_nights() {
    let out = scratch("nightly-parquet");
    let first = nightly(&out);
    assert!(
        first.contains("3 runs (3 run now, 0 done earlier)"),
        "{first}"
    );
    let night_one = assert_parquet_matches_csv(&out);
    let nights = |rows: &[([String; 4], f64)]| {
        let mut n: Vec<String> = rows.iter().map(|r| r.0[0].clone()).collect();
        n.dedup();
        n
    };
    assert_eq!(nights(&night_one).len(), 1);
    let per_run = night_one.iter().filter(|r| r.0[2] == "sod/800").count();
    assert!(per_run >= 4, "sod/800 has {per_run} metrics");

    // The next night, same runs, another commit.
    let runs: Vec<PathBuf> = ["sod/400", "sod/800", "sod/1600"]
        .iter()
        .map(|r| out.join(r))
        .collect();
    for _ in 0..2 {
        shatter::nightly::append_history(&out, &runs, "2100-01-01", "next").unwrap();
        let both = assert_parquet_matches_csv(&out);
        assert_eq!(
            both.len(),
            2 * night_one.len(),
            "grows by one night of rows"
        );
        assert_eq!(&both[..night_one.len()], &night_one[..], "first night kept");
        assert_eq!(nights(&both)[1], "2100-01-01");
        assert!(both[night_one.len()..].iter().all(|r| r.0[1] == "next"));
    }

    let report = |name: &str| {
        shatter::report::write_report_with_history(
            &runs,
            &out.join(name),
            Some(&out.join("history.csv")),
        )
        .unwrap();
        std::fs::read_to_string(out.join(name).join("index.html")).unwrap()
    };
    let page = report("report-parquet");
    assert!(page.contains("History over nights"));
    assert!(page.contains("read from history.parquet"));
    assert!(
        out.join("report-parquet/history_sod_l1_density_error.png")
            .exists()
    );
    std::fs::remove_file(out.join("history.parquet")).unwrap();
    let page = report("report-csv");
    assert!(page.contains("read from history.csv"));
}

/// Progress goes to stderr only as lines when stderr is not a terminal: each run (here
/// the rungs of Sod's ladder) as `[k/N] case/rung` as it starts, never a bar (no
/// carriage returns or terminal escapes); under --quiet nothing at all.
#[test]
fn nightly_progress_is_lines_off_a_terminal_and_nothing_under_quiet() {
    let stderr_of = |out: &Path, extra: &[&str]| {
        let o = Command::new(env!("CARGO_BIN_EXE_shatter"))
            .args(["nightly", "--case", "sod", "--tier", "quick", "--out"])
            .arg(out)
            .args(extra)
            .output()
            .unwrap();
        // Exit 1 is a finished nightly with a failed gate.
        crate::common::assert_finished(&o);
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    let base = scratch("nightly-progress");
    let lines = stderr_of(&base.join("plain"), &[]);
    let runs: Vec<&str> = lines.lines().collect();
    assert!(!runs.is_empty(), "one line per run");
    for (k, line) in runs.iter().enumerate() {
        let prefix = format!("[{}/{}] sod/", k + 1, runs.len());
        assert!(line.starts_with(&prefix), "{line:?} starts with {prefix:?}");
    }
    assert!(
        !lines.contains('\r') && !lines.contains('\u{1b}'),
        "{lines:?}"
    );
    assert_eq!(stderr_of(&base.join("quiet"), &["--quiet"]), "");
}
