//! Faults: a killed run resumes from its checkpoint to the bit-identical
//! result, a kill never leaves a torn record file, and an unwritable output
//! directory is refused before the run starts.

use crate::common::scratch;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn shatter() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_shatter"));
    c.stdout(Stdio::null()).stderr(Stdio::piped());
    c
}

fn run_to_end(out: &Path, extra: &[&str]) {
    let status = shatter()
        .args(["run", "piston", "--quiet", "--out"])
        .arg(out)
        .args(extra)
        .status()
        .unwrap();
    assert!(
        status.success() || status.code() == Some(1),
        "run failed: {status}"
    );
}

/// Every record file present after a kill is whole: CSVs have a header and rows of
/// its width, JSON parses. (Temporary files of an interrupted write may remain.)
fn assert_untorn(dir: &Path) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if name.ends_with(".tmp") {
            continue;
        }
        if name.ends_with(".csv") {
            let text = std::fs::read_to_string(&path).unwrap();
            let mut lines = text.lines();
            let width = lines.next().expect("header").split(',').count();
            for (k, l) in lines.enumerate() {
                assert_eq!(l.split(',').count(), width, "{name}: row {k} is torn");
            }
            assert!(text.ends_with('\n'), "{name} is cut short");
        } else if name.ends_with(".json") {
            serde_json::from_str::<serde_json::Value>(&std::fs::read_to_string(&path).unwrap())
                .unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }
}

/// Kill a run (SIGKILL) at several moments; each time the files left are whole, and
/// the resumed run's final snapshot and history are bit-identical to an
/// uninterrupted run's.
#[test]
fn killed_run_resumes_to_the_identical_result_and_nothing_is_torn() {
    let base = scratch("faults-resume");
    let straight = base.join("straight");
    run_to_end(&straight, &[]);
    let interrupted = base.join("interrupted");
    for wait_ms in [300u64, 900, 1500] {
        let mut child = shatter()
            .args([
                "run",
                "piston",
                "--quiet",
                "--checkpoint-every",
                "150",
                "--resume",
                "--out",
            ])
            .arg(&interrupted)
            .spawn()
            .unwrap();
        // Wait until a checkpoint exists (or the run ends), then past `wait_ms`.
        let t0 = Instant::now();
        while t0.elapsed() < Duration::from_millis(wait_ms)
            || !interrupted.join("checkpoint.bin").exists()
        {
            if child.try_wait().unwrap().is_some() || t0.elapsed() > Duration::from_secs(60) {
                break;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = child.kill();
        let _ = child.wait();
        assert_untorn(&interrupted);
    }
    run_to_end(&interrupted, &["--resume"]);
    assert!(
        !interrupted.join("checkpoint.bin").exists(),
        "a finished run removes its checkpoint"
    );
    for file in ["snapshot_000.csv", "history.csv"] {
        let a = std::fs::read(straight.join(file)).unwrap();
        let b = std::fs::read(interrupted.join(file)).unwrap();
        assert!(a == b, "{file} differs after resume");
    }
}

/// An output path that cannot be created is refused with one clear line, exit 2,
/// before any work.
#[test]
fn unwritable_output_directory_is_refused_before_the_run() {
    let base = scratch("faults-unwritable");
    let blocker = base.join("a-file");
    std::fs::write(&blocker, b"not a directory").unwrap();
    let out = shatter()
        .args(["run", "piston", "--quiet", "--out"])
        .arg(blocker.join("run"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("error: cannot write") && stderr.contains("a-file"),
        "{stderr}"
    );
}

/// Runs the Sod case into `out` with the `--set` overrides `sets`: the process's
/// output and the summary.json it wrote.
fn run_sod(out: &Path, sets: &[&str]) -> (std::process::Output, serde_json::Value) {
    let mut command = shatter();
    command.args(["run", "sod", "--quiet"]);
    for set in sets {
        command.args(["--set", set]);
    }
    let output = command.arg("--out").arg(out).output().unwrap();
    let summary =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    (output, summary)
}

/// The stability monitor stops a run whose energy drifts past its limit, naming the
/// step and the drift, and records the outcome; in warn mode the run goes on and
/// the warning is recorded.
#[test]
fn energy_drift_stops_the_run_or_warns_by_option() {
    let base = scratch("faults-monitor");
    let stop = base.join("stop");
    let (out, summary) = run_sod(&stop, &["numerics.max_energy_drift=1e-14"]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("energy drifted") && stderr.contains("step "),
        "{stderr}"
    );
    assert_eq!(summary["outcome"], "failed");
    assert_eq!(summary["monitor"]["outcome"], "energy_drift");
    assert!(summary["time_reached"].as_f64().unwrap() < summary["end_time"].as_f64().unwrap());

    let warn = base.join("warn");
    let (out, summary) = run_sod(
        &warn,
        &[
            "numerics.max_energy_drift=1e-14",
            "numerics.monitor=\"warn\"",
        ],
    );
    assert_eq!(
        summary["outcome"],
        "completed",
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let warnings = summary["monitor"]["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1);
    assert_eq!(warnings[0]["kind"], "energy_drift");
    assert!(warnings[0]["count"].as_u64().unwrap() > 1);
}
