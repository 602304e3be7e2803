//! Records that cannot lie: a damaged checkpoint, a resume under another case, a
//! second run into a held folder and a report of a damaged record are each refused
//! or flagged, naming the file or the keys, on the 100×25 tensile rod cut short.

use crate::common::scratch;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

/// The rod at 100×25, 100 µs (about a thousand steps): a few seconds.
const ROD: [&str; 4] = ["run", "tensile_rod", "--set", "time.end=100e-6"];

fn shatter() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_shatter"));
    c.stdout(Stdio::piped()).stderr(Stdio::piped());
    c
}

fn rod(out: &Path, extra: &[&str]) -> Command {
    let mut c = shatter();
    c.args(ROD).args(["--quiet", "--out"]).arg(out).args(extra);
    c
}

/// Starts the rod writing a checkpoint every 20 steps and kills it (SIGKILL) once
/// one exists; returns the checkpoint's bytes.
fn interrupted_rod(out: &Path) -> Vec<u8> {
    let mut child = rod(out, &["--checkpoint-every", "20"]).spawn().unwrap();
    wait_for(&mut child, &out.join("checkpoint.bin"));
    let _ = child.kill();
    let _ = child.wait();
    std::fs::read(out.join("checkpoint.bin")).expect("a checkpoint before the kill")
}

/// Waits (at most 60 s) until `path` exists or `child` has ended.
fn wait_for(child: &mut Child, path: &Path) {
    let t0 = Instant::now();
    while !path.exists() && child.try_wait().unwrap().is_none() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "{path:?} never came"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Every file of `dir` but `except` with its bytes, to show nothing changed.
fn contents(dir: &Path, except: &[&str]) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| !except.iter().any(|x| p.ends_with(x)))
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    files.sort();
    files
}

/// `--resume` in `out` ends with snapshot, fragments and history byte-identical to
/// the rod run straight through (in `base/straight`).
fn resume_ends_like_the_straight_run(base: &Path, out: &Path) {
    let o = rod(out, &["--resume"]).output().unwrap();
    crate::common::assert_finished(&o);
    let straight = base.join("straight");
    let s = rod(&straight, &[]).output().unwrap();
    assert!(matches!(s.status.code(), Some(0 | 1)));
    for file in ["snapshot_000.csv", "fragments_000.csv", "history.csv"] {
        assert!(
            std::fs::read(out.join(file)).unwrap() == std::fs::read(straight.join(file)).unwrap(),
            "{file} differs after the resume"
        );
    }
}

/// The one line of a refusal: exit 2, `error: ...` alone on stderr, nothing on stdout.
fn refusal(out: &Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "exit 2 (not a panic): {stderr}");
    assert!(
        out.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    assert_eq!(stderr.lines().count(), 1, "one line: {stderr}");
    assert!(stderr.starts_with("error: "), "{stderr}");
    stderr.trim_end().to_string()
}

/// Bit flips and cuts at many positions of a real checkpoint: every one is refused
/// (in process: a few thousand; through `--resume`: header and payload positions,
/// each exit 2 naming checkpoint.bin, the folder left as it was), none accepted,
/// none panics.
#[test]
fn a_damaged_checkpoint_is_refused_at_every_position() {
    let out = scratch("records-corrupt").join("rod");
    let good = interrupted_rod(&out);
    assert!(shatter::integrity::decode(&good).is_ok());
    let bits = good.len() * 8;
    for k in 0..3000usize {
        let bit = (k * 7919 + k * k * 104_729) % bits;
        let mut bad = good.clone();
        bad[bit / 8] ^= 1 << (bit % 8);
        assert!(
            shatter::integrity::decode(&bad).is_err(),
            "bit {bit} flipped was accepted"
        );
    }
    for len in (0..good.len()).step_by(good.len() / 500) {
        assert!(
            shatter::integrity::decode(&good[..len]).is_err(),
            "cut to {len} bytes was accepted"
        );
    }

    // The killed run's lock file is left; the first resume takes it over, then
    // removes it when refused.
    let before = contents(&out, &[".shatter.lock", "checkpoint.bin"]);
    let resume = |bytes: &[u8]| {
        std::fs::write(out.join("checkpoint.bin"), bytes).unwrap();
        let o = rod(&out, &["--resume"]).output().unwrap();
        let line = refusal(&o);
        assert_eq!(std::fs::read(out.join("checkpoint.bin")).unwrap(), bytes);
        assert!(
            contents(&out, &[".shatter.lock", "checkpoint.bin"]) == before,
            "a refused resume wrote into the folder: {line}"
        );
        std::fs::write(out.join("checkpoint.bin"), &good).unwrap();
        line
    };
    let n = good.len();
    for byte in [0, 5, 9, 13, 17, 25, 30, 40, 200, n / 3, n / 2, n - 1] {
        let mut bad = good.clone();
        bad[byte] ^= 0x10;
        let line = resume(&bad);
        assert!(
            line.contains("checkpoint.bin is corrupt (checksum)"),
            "byte {byte}: {line}"
        );
    }
    // Twenty bits flipped across the file, as in the issue.
    let mut bad = good.clone();
    for k in 0..20 {
        bad[(k * n) / 20 + 3] ^= 1 << (k % 8);
    }
    assert!(resume(&bad).contains("checkpoint.bin is corrupt (checksum)"));
    for len in [0, 7, 31, 32, 100, n / 2, n - 1] {
        let line = resume(&good[..len]);
        assert!(
            line.contains("checkpoint.bin is corrupt (truncated"),
            "cut to {len}: {line}"
        );
    }
    let mut format_1 = b"SHATRUN1".to_vec();
    format_1.extend_from_slice(&good[32..]);
    let line = resume(&format_1);
    assert!(
        line.contains("checkpoint.bin is a checkpoint of format 1"),
        "{line}"
    );
    assert!(!out.join(".shatter.lock").exists());
}

/// A killed rod resumed under another `--set` of each class (loading, damage,
/// resolution, materials, physics) is refused naming the key with both values, and
/// the checkpoint is kept; resumed as it was written, it ends bit-identical to the
/// uninterrupted run.
#[test]
fn a_resume_under_another_case_is_refused_naming_the_keys() {
    let base = scratch("records-identity");
    let out = base.join("rod");
    let good = interrupted_rod(&out);
    for (set, names) in [
        ("loading.v0=100", "loading.v0 10 → 100"),
        ("damage.seed=2", "damage.seed 1 → 2"),
        ("resolution.nx=50", "resolution.nx 100 → 50"),
        (
            "bodies.0.material=\"tube_steel\"",
            "bodies.0.material steel_304 → tube_steel",
        ),
        (
            "physics.artificial_viscosity.alpha=1.5",
            "physics.artificial_viscosity.alpha 1 → 1.5",
        ),
    ] {
        let o = rod(&out, &["--resume", "--set", set]).output().unwrap();
        let line = refusal(&o);
        assert!(
            line.contains("checkpoint.bin was written for another case: ") && line.contains(names),
            "--set {set}: {line}"
        );
        if set.starts_with("bodies") {
            assert!(
                line.contains("materials."),
                "the materials differ too: {line}"
            );
        }
        assert_eq!(std::fs::read(out.join("checkpoint.bin")).unwrap(), good);
    }

    resume_ends_like_the_straight_run(&base, &out);
}

/// A second run into a folder a run holds is refused naming the holder's pid; once
/// the holder is killed its lock is taken over with a line saying so, and the lock
/// file is gone when that run ends.
#[test]
fn a_second_run_into_a_held_folder_is_refused() {
    let out = scratch("records-lock").join("rod");
    let mut first = rod(&out, &[]).spawn().unwrap();
    wait_for(&mut first, &out.join(".shatter.lock"));
    // The holder has written its pid once the lock file is not empty.
    let t0 = Instant::now();
    while std::fs::read_to_string(out.join(".shatter.lock")).map_or(true, |t| t.is_empty()) {
        assert!(t0.elapsed() < Duration::from_secs(30));
        std::thread::sleep(Duration::from_millis(5));
    }
    let o = rod(&out, &[]).output().unwrap();
    let alive = first.try_wait().unwrap().is_none();
    let line = refusal(&o);
    assert!(alive, "the first run ended before the second was tried");
    assert!(
        line.contains(&format!(
            "another shatter run (pid {}) is writing into this folder",
            first.id()
        )),
        "{line}"
    );
    let _ = first.kill();
    let _ = first.wait();
    assert!(
        out.join(".shatter.lock").exists(),
        "a killed run leaves its lock file"
    );

    let o = rod(&out, &["--set", "time.end=5e-6"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains(&format!(
            "taking over the lock left by pid {}, which no longer runs",
            first.id()
        )),
        "{stderr}"
    );
    assert!(matches!(o.status.code(), Some(0 | 1)), "{stderr}");
    assert!(
        !out.join(".shatter.lock").exists(),
        "the lock goes with the run"
    );
}

/// A record whose snapshot is cut short or whose history has a changed byte: the
/// report's verdict fails (`run.record_intact`), the terminal and the run's section
/// name the file, and the checks refuse to compute from it.
#[test]
fn a_report_of_a_damaged_record_says_it_is_incomplete() {
    let base = scratch("records-report");
    let run = base.join("sod");
    let o = shatter()
        .args(["run", "sod", "--quiet", "--out"])
        .arg(&run)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    let listed: Vec<&str> = summary["manifest"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["file"].as_str().unwrap())
        .collect();
    assert!(
        listed.contains(&"snapshot_000.csv") && listed.contains(&"history.csv"),
        "{listed:?}"
    );
    let report = |tag: &str| {
        shatter()
            .arg("report")
            .arg(&run)
            .arg("--out")
            .arg(base.join(tag))
            .output()
            .unwrap()
    };
    let whole = report("whole");
    let text = String::from_utf8_lossy(&whole.stdout);
    assert_eq!(whole.status.code(), Some(0), "{text}");
    assert!(
        text.contains(" 0 failed") && !text.contains("incomplete"),
        "{text}"
    );

    let snap = run.join("snapshot_000.csv");
    let bytes = std::fs::read(&snap).unwrap();
    std::fs::write(&snap, &bytes[..bytes.len() / 2]).unwrap();
    let cut = report("cut");
    let text = String::from_utf8_lossy(&cut.stdout);
    assert_eq!(cut.status.code(), Some(1), "{text}");
    assert!(text.contains(" 1 failed"), "{text}");
    assert!(
        text.contains(&format!(
            "record incomplete: sod: {} is truncated ({} of {} bytes)",
            snap.display(),
            bytes.len() / 2,
            bytes.len()
        )),
        "{text}"
    );
    let page = std::fs::read_to_string(base.join("cut/index.html")).unwrap();
    assert!(page.contains("run.record_intact"), "the verdict row");
    assert!(
        page.contains("The record is incomplete: ")
            && page.contains("snapshot_000.csv is truncated"),
        "the run's section names the file"
    );
    let e = shatter::analysis::check_run(&run).unwrap_err().to_string();
    assert!(e.contains("snapshot_000.csv is truncated"), "{e}");

    std::fs::write(&snap, &bytes).unwrap();
    let history = run.join("history.csv");
    let mut h = std::fs::read(&history).unwrap();
    let k = h.len() / 2;
    h[k] = if h[k] == b'1' { b'2' } else { b'1' };
    std::fs::write(&history, &h).unwrap();
    let flipped = report("flipped");
    let text = String::from_utf8_lossy(&flipped.stdout);
    assert_eq!(flipped.status.code(), Some(1), "{text}");
    assert!(text.contains("history.csv fails its checksum"), "{text}");
}

/// The nightly redoes a finished run whose folder now holds a record of another case
/// (the same identity as a resume's: case as run and materials) and one whose snapshot
/// fails its manifest, and leaves the whole one of the same case alone.
#[test]
fn the_nightly_redoes_a_run_of_another_case_or_a_damaged_one() {
    let out = scratch("records-nightly");
    let nightly = || {
        let o = shatter()
            .args(["nightly", "--case", "sod", "--tier", "quick", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        (
            String::from_utf8_lossy(&o.stdout).to_string(),
            String::from_utf8_lossy(&o.stderr).to_string(),
        )
    };
    let (first, _) = nightly();
    assert!(
        first.contains("3 runs (3 run now, 0 done earlier)"),
        "{first}"
    );
    let o = shatter()
        .args([
            "run",
            "sod",
            "--quiet",
            "--set",
            "resolution.nx=400",
            "--out",
        ])
        .arg(out.join("sod/800"))
        .output()
        .unwrap();
    // Exit 1: the bound of the 800-node run fails at 400 nodes; the record is whole.
    crate::common::assert_finished(&o);
    let snap = out.join("sod/1600/snapshot_000.csv");
    let bytes = std::fs::read(&snap).unwrap();
    std::fs::write(&snap, &bytes[..bytes.len() - 10]).unwrap();
    let (second, log) = nightly();
    assert!(
        second.contains("3 runs (2 run now, 1 done earlier)"),
        "{second}\n{log}"
    );
    assert!(log.contains("sod/400: done in an earlier call"), "{log}");
    assert_eq!(
        std::fs::read(&snap).unwrap(),
        bytes,
        "the damaged run was redone"
    );
    let case = std::fs::read_to_string(out.join("sod/800/case.toml")).unwrap();
    assert!(
        case.contains("nx = 800"),
        "the run of another case was redone: {case}"
    );
}

/// A kill while a checkpoint is being written leaves the previous checkpoint whole
/// beside the torn temporary file (checkpoints go to `checkpoint.bin.tmp` and are
/// renamed into place): `--resume` continues from the previous one and ends
/// byte-identical to the uninterrupted run.
#[test]
fn a_kill_during_a_checkpoint_write_keeps_the_previous_checkpoint() {
    let base = scratch("records-torn-write");
    let out = base.join("rod");
    let good = interrupted_rod(&out);
    // What a kill half-way through the next write leaves: half a checkpoint.
    std::fs::write(out.join("checkpoint.bin.tmp"), &good[..good.len() / 2]).unwrap();
    assert_eq!(std::fs::read(out.join("checkpoint.bin")).unwrap(), good);
    resume_ends_like_the_straight_run(&base, &out);
}
