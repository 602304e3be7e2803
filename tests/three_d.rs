//! 3-D cases through the case layer and the command line: the tensile rod of
//! cases/tensile_rod_3d.toml runs from `shatter run`, keeps its energy budget, writes
//! the 3-D record (z, vz, the six deviatoric stresses, fragments and probes with z)
//! and gives the same bytes at one and two threads; without damage, the rod keeps the
//! symmetries of its square cross-section.

use crate::common::{case_file, scratch};
use shatter_validation::record::{read_snapshot, read_summary, read_time_series_csv};
use std::path::Path;
use std::process::Command;

/// `shatter --threads N run tensile_rod_3d --tier quick --out DIR --quiet`, which
/// must finish with its checks passed.
fn run_rod_from_the_command_line(dir: &Path, threads: usize) {
    let output = Command::new(env!("CARGO_BIN_EXE_shatter"))
        .args(["--threads", &threads.to_string(), "run"])
        .arg(case_file("tensile_rod_3d"))
        .args(["--tier", "quick", "--quiet", "--out"])
        .arg(dir)
        .output()
        .expect("shatter runs");
    assert!(
        output.status.success(),
        "the 3-D rod runs and passes its checks at {threads} threads: {}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

/// The files of a run's record other than summary.json (which holds the wall time,
/// the thread count and the paths), by name.
fn record_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().is_some_and(|n| n != "summary.json"))
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&p).unwrap())
        })
        .collect();
    files.sort();
    files
}

/// The quick 3-D rod (32 x 8 x 8 nodes, 500 µs, flaws and damage on) from the
/// command line: its record is 3-D throughout; its energy budget
/// |E(t) - E(0) - W_held| / E_scale stays below 1.5e-4 at every history row (measured
/// 4.7e-5 at worst, in the first 5 µs as the grips start to work, and 9.0e-6 at the
/// end, the rod broken in three; the tolerance is three times the worst, where a
/// lost term of the held grips' work or of a 3-D force shows at the size of the
/// budget); and one and two threads write the same bytes.
#[test]
fn three_d_rod_runs_from_the_command_line_keeps_energy_and_is_thread_independent() {
    let root = scratch("three_d_rod_threads");
    let (one, two) = (root.join("threads1"), root.join("threads2"));
    run_rod_from_the_command_line(&one, 1);
    run_rod_from_the_command_line(&two, 2);

    let summary = read_summary(&one).unwrap();
    assert_eq!(summary.dimension, 3);
    assert_eq!(summary.n_particles, 32 * 8 * 8);
    assert!(summary.completed());
    let energy = summary.energy.relative_error;
    let worst = summary.monitor.max_energy_error;
    assert!(
        energy.abs() <= worst && worst < 1.5e-4,
        "energy error {energy:.2e} at the end, {worst:.2e} at worst (tolerance 1.5e-4)"
    );
    // The node-local flaws: one per node, seeded from each node's 3-D cell.
    assert_eq!(summary.n_flaws, Some(2048));
    let cell = 0.00625f64.powi(3);
    let volume = summary.flaw_volume.unwrap();
    assert!(
        (volume / (2048.0 * cell) - 1.0).abs() < 1e-12,
        "flaw volume {volume:e} m³ is the rod's, 2048 cells of (6.25 mm)³"
    );

    let last = summary.snapshots.last().unwrap();
    let snap = read_snapshot(one.join(&last.file)).unwrap();
    for column in [
        "x", "y", "z", "vx", "vy", "vz", "damage", "sxx", "syy", "szz", "sxy", "sxz", "syz",
    ] {
        assert!(
            snap.column(column).is_some(),
            "snapshot has {column}: {:?}",
            snap.columns
        );
    }
    // The deviatoric stress is traceless: S_zz = -(S_xx + S_yy) to round-off.
    let (sxx, syy, szz) = (
        snap.column("sxx").unwrap(),
        snap.column("syy").unwrap(),
        snap.column("szz").unwrap(),
    );
    let scale = sxx.iter().chain(syy).fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(scale > 0.0, "the stretched rod carries stress");
    for i in 0..sxx.len() {
        assert!(
            (sxx[i] + syy[i] + szz[i]).abs() <= 1e-9 * scale,
            "node {i}: trace {:e} of S (scale {scale:e})",
            sxx[i] + syy[i] + szz[i]
        );
    }
    let fragments = read_time_series_csv(one.join(summary.fragments.as_deref().unwrap())).unwrap();
    for column in ["mass", "x", "y", "z", "vx", "vy", "vz", "xmin", "xmax"] {
        assert!(
            fragments.column(column).is_some(),
            "fragments have {column}"
        );
    }
    let rod_mass = 7900.0 * 0.2 * 0.05 * 0.05;
    let fragment_mass: f64 = fragments.column("mass").unwrap().iter().sum();
    assert!(
        fragment_mass <= rod_mass * (1.0 + 1e-12),
        "fragments hold {fragment_mass} kg of the rod's {rod_mass} kg"
    );
    let history = read_time_series_csv(one.join("history.csv")).unwrap();
    assert!(
        history.column("middle_vz").is_some(),
        "{:?}",
        history.columns
    );

    let (a, b) = (record_files(&one), record_files(&two));
    assert_eq!(
        a.iter().map(|f| &f.0).collect::<Vec<_>>(),
        b.iter().map(|f| &f.0).collect::<Vec<_>>(),
        "the same files at one and two threads"
    );
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name} differs between one and two threads");
    }
}

/// The rod without damage for 100 µs: its lattice, velocity field and grips are
/// symmetric under y → -y, z → -z, x → -x (with v_x → -v_x) and the exchange of y and
/// z (the cross-section is square), so every node must sit at its images' mirrored
/// positions and carry their mirrored stresses. Measured over the 100 µs (the rod
/// stretched by 1 mm, |S| up to 2.6e8 Pa): positions agree to 8e-17 m, the round-off
/// of a coordinate, and stresses to 1.9e-13 of the largest. The tolerances, 1e-13 of
/// the rod's length (240 times the measured) and 1e-11 of the largest stress (50
/// times), leave room for round-off from the images' different summation orders,
/// while an axis handled unlike the others (a z term missing, two stress columns
/// swapped) breaks the symmetry at the size of the field itself.
#[test]
fn three_d_rod_without_damage_keeps_the_symmetries_of_its_cross_section() {
    let case = shatter::load::load_case(
        &case_file("tensile_rod_3d"),
        Some("quick"),
        &[
            r#"physics.packages=["hydro", "deviatoric_stress", "plasticity", "artificial_viscosity", "artificial_stress"]"#.into(),
            "time.end=100e-6".into(),
            "time.snapshots=[0.0]".into(),
        ],
    )
    .expect("the rod loads without damage");
    let dir = scratch("three_d_rod_symmetry");
    let outcome = shatter::runner::run_case(&case, &dir, &Default::default())
        .expect("the rod writes its record");
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    let summary = read_summary(&dir).unwrap();
    let first = read_snapshot(dir.join(&summary.snapshots[0].file)).unwrap();
    let last = read_snapshot(dir.join(&summary.snapshots.last().unwrap().file)).unwrap();
    // Columns by node id.
    let by_id = |s: &shatter_validation::record::Snapshot, name: &str| {
        let (id, v) = (s.column("id").unwrap(), s.column(name).unwrap());
        let mut out = vec![0.0; v.len()];
        for k in 0..v.len() {
            out[id[k] as usize] = v[k];
        }
        out
    };
    let x0: Vec<[f64; 3]> = {
        let (x, y, z) = (by_id(&first, "x"), by_id(&first, "y"), by_id(&first, "z"));
        (0..x.len()).map(|i| [x[i], y[i], z[i]]).collect()
    };
    let n = x0.len();
    let dx = 0.00625;
    // The node that starts at `p`, on the lattice of cell centres.
    let key = |p: [f64; 3]| p.map(|c| (c / (0.5 * dx)).round() as i64);
    let index: std::collections::HashMap<[i64; 3], usize> =
        (0..n).map(|i| (key(x0[i]), i)).collect();
    let image = |i: usize, f: &dyn Fn([f64; 3]) -> [f64; 3]| -> usize {
        *index
            .get(&key(f(x0[i])))
            .unwrap_or_else(|| panic!("node {i} at {:?} has no image", x0[i]))
    };
    let col = |name: &str| by_id(&last, name);
    let (x, y, z) = (col("x"), col("y"), col("z"));
    let (sxx, syy, szz) = (col("sxx"), col("syy"), col("szz"));
    let (sxy, sxz, syz) = (col("sxy"), col("sxz"), col("syz"));
    let stress_scale = sxx.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(
        stress_scale > 1e6,
        "the rod is stressed: {stress_scale:e} Pa"
    );
    let (tol_x, tol_s) = (1e-13 * 0.2, 1e-11 * stress_scale);
    // Each symmetry: the map of initial positions, and what it does to a node's
    // position and stress (xx, yy, zz, xy, xz, yz).
    type Map = fn([f64; 3]) -> [f64; 3];
    let symmetries: [(&str, Map, Map, [f64; 6], [usize; 6]); 4] = [
        (
            "y -> -y",
            |p| [p[0], -p[1], p[2]],
            |p| [p[0], -p[1], p[2]],
            [1.0, 1.0, 1.0, -1.0, 1.0, -1.0],
            [0, 1, 2, 3, 4, 5],
        ),
        (
            "z -> -z",
            |p| [p[0], p[1], -p[2]],
            |p| [p[0], p[1], -p[2]],
            [1.0, 1.0, 1.0, 1.0, -1.0, -1.0],
            [0, 1, 2, 3, 4, 5],
        ),
        (
            "x -> -x",
            |p| [-p[0], p[1], p[2]],
            |p| [-p[0], p[1], p[2]],
            [1.0, 1.0, 1.0, -1.0, -1.0, 1.0],
            [0, 1, 2, 3, 4, 5],
        ),
        (
            "y <-> z",
            |p| [p[0], p[2], p[1]],
            |p| [p[0], p[2], p[1]],
            [1.0; 6],
            [0, 2, 1, 4, 3, 5],
        ),
    ];
    let stress = |i: usize| [sxx[i], syy[i], szz[i], sxy[i], sxz[i], syz[i]];
    for (name, initial, position, sign, order) in symmetries {
        let (mut worst_x, mut worst_s) = (0.0f64, 0.0f64);
        for i in 0..n {
            let j = image(i, &initial);
            let mapped = position([x[i], y[i], z[i]]);
            for (a, b) in mapped.iter().zip([x[j], y[j], z[j]]) {
                worst_x = worst_x.max((a - b).abs());
            }
            let (si, sj) = (stress(i), stress(j));
            for c in 0..6 {
                worst_s = worst_s.max((sign[c] * si[order[c]] - sj[c]).abs());
            }
        }
        assert!(
            worst_x <= tol_x && worst_s <= tol_s,
            "{name}: positions differ by {worst_x:e} m (tolerance {tol_x:e}), stresses by \
             {worst_s:e} Pa (tolerance {tol_s:e})"
        );
    }
}
