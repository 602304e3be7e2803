//! Colliding rubber rings (cases/rings.toml, PySPH's rings.py set-up): the speed
//! comparison case of BENCHMARKS.md. Acceptance: the rings bounce apart without
//! fracture or clumping, and total energy is kept within 1 %.

use crate::verification::run_quick;

/// Column `name` of history.csv.
fn column(history: &str, name: &str) -> Vec<f64> {
    let mut lines = history.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column `{name}` in {header:?}"));
    lines
        .map(|l| l.split(',').nth(k).expect("field").parse().expect("number"))
        .collect()
}

#[test]
fn rubber_rings_bounce_apart_keeping_energy() {
    let (dir, _checks) = run_quick("rings", "quick", &[]);
    let history = std::fs::read_to_string(dir.join("history.csv")).expect("history written");
    let (left, right) = (column(&history, "left_vx"), column(&history, "right_vx"));
    // They start towards each other at ±237.9 m/s and end moving apart.
    assert!(
        left[0] > 200.0 && right[0] < -200.0,
        "{} {}",
        left[0],
        right[0]
    );
    let (l, r) = (*left.last().unwrap(), *right.last().unwrap());
    assert!(
        l < 0.0 && r > 0.0,
        "rings still approach at the end: {l} {r} m/s"
    );
    let error = column(&history, "energy_error");
    let worst = error.iter().cloned().fold(0.0, f64::max);
    assert!(worst < 0.01, "energy error {worst:.3e} above 1 %");
    // No clumping (tensile instability) and no fracture: no pair closer than 0.3 of
    // the lattice spacing (1 mm at the quick tier; 0.51 mm is the closest seen), and
    // no particle left behind.
    let closest = column(&history, "min_pair_distance")
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    assert!(closest > 0.3e-3, "closest pair {closest:.3e} m: clumping");
    let snapshot = std::fs::read_dir(&dir)
        .expect("run dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().contains("snapshot_"))
        .max()
        .expect("a snapshot");
    let text = std::fs::read_to_string(&snapshot).expect("snapshot");
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let (kx, kvx) = (
        header.iter().position(|h| *h == "x").unwrap(),
        header.iter().position(|h| *h == "vx").unwrap(),
    );
    // Every particle of each ring moves with its ring: none left flying inwards.
    for row in rows {
        let f: Vec<f64> = row.split(',').map(|v| v.parse().unwrap_or(0.0)).collect();
        let (x, vx) = (f[kx], f[kvx]);
        assert!(
            x * vx > -1e-9 || vx.abs() < 100.0,
            "particle at x = {x} moves at {vx}"
        );
    }
}
