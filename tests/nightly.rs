//! The nightly job (issue 4): a second call redoes no finished run and adds no
//! duplicate history rows.

use crate::common::scratch;
use std::process::Command;

fn nightly(out: &std::path::Path) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_shatter"))
        .args(["nightly", "--case", "sod", "--tier", "quick", "--out"])
        .arg(out)
        .output()
        .unwrap();
    String::from_utf8_lossy(&o.stdout).to_string()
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
}
