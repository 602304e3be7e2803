//! Numerical stability on hard cases (robustness issue): the Noh implosion, the
//! tensile instability of a stretched bar with and without artificial stress, a
//! disordered (jittered) start of Sod and the elastic plate, and high-rate impact.
//! Each runs at the quick tier here; the nightly job runs the full tiers.
//! Tolerances were fixed before the runs; a gate that fails for a solver reason is
//! kept, ignored, with what it measured.

use crate::common::{assert_passed, check};
use crate::common::{case_file, scratch};
use shatter::analysis::check_run;
use shatter::load::load_case;
use shatter::runner::{RunOptions, run_case};
use shatter_validation::Check;
use shatter_validation::verification::{clumping_analysis, noh_analysis, robustness_checks};
use std::path::PathBuf;

/// Runs `case` at the quick tier with `overrides`; the run may be stopped by the
/// monitor (the record says so). Returns the directory and its checks.
fn run(case: &str, tag: &str, overrides: &[&str]) -> (PathBuf, Vec<Check>) {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let loaded =
        load_case(&case_file(case), Some("quick"), &overrides).expect("shipped case loads");
    let dir = scratch(&format!("hard-{case}-{tag}"));
    run_case(&loaded, &dir, &RunOptions::default()).expect("run writes its record");
    let checks = check_run(&dir).expect("record can be checked");
    (dir, checks)
}

/// Every check passed, and there was at least one gate or bound to pass.
fn assert_all_passed(checks: &[Check]) {
    assert!(
        checks
            .iter()
            .any(|c| c.kind != shatter_validation::CheckKind::Report),
        "no gate or bound to pass: {checks:?}"
    );
    let failed: Vec<String> = checks
        .iter()
        .filter(|c| !c.passed)
        .map(|c| format!("{} = {} (ref {}; {})", c.name, c.value, c.reference, c.note))
        .collect();
    assert!(failed.is_empty(), "failed: {failed:#?}");
}

/// Noh (1987), 2-D cylindrical, γ = 5/3, at t = 0.6: post-shock density within 10 %
/// of 16 over r ∈ [0.05, 0.15], shock radius within 5 % of t/3 = 0.2, energy to
/// 1e-2; the wall-heating deficit at r < 0.03 is reported. Measured at nx = 100:
/// 15.36 (-4.0 %), 0.2059 (+3.0 %), deficit 22 %, energy 3.8e-4.
#[test]
fn noh_post_shock_density_and_shock_speed() {
    let (dir, checks) = run("noh", "quick", &[]);
    assert_eq!(check(&checks, "noh.post_shock_density").reference, 16.0);
    assert_eq!(check(&checks, "noh.post_shock_density").tolerance, 0.1);
    assert_eq!(check(&checks, "noh.shock_radius").tolerance, 0.05);
    assert_all_passed(&checks);
    let a = noh_analysis(&dir).unwrap();
    assert!((a.problem.shock_speed() - 1.0 / 3.0).abs() < 1e-12);
    // The deficit is reported with its note.
    let wall = check(&checks, "noh.wall_heating_density_deficit");
    assert!(wall.value.is_finite() && wall.note.contains("wall-heating"));
    eprintln!(
        "noh: ρ2 = {:.3}, r_s = {:.4} (speed {:.4}), wall ρ = {:.3} (deficit {:.1} %)",
        a.post_shock_density,
        a.shock_radius,
        a.shock_radius / a.time,
        a.wall_density,
        100.0 * wall.value
    );
}

const NO_ARTIFICIAL_STRESS: &str =
    r#"physics.packages=["hydro","deviatoric_stress","artificial_viscosity"]"#;

/// Tensile instability: the elastic bar stretched to 20 % strain without artificial
/// stress clumps: the smallest pair distance falls below half the spacing (measured
/// 0.002 at the case's h = 1.5 dx; 10 % of the particles end with a neighbour closer
/// than half the spacing).
#[test]
fn stretched_bar_without_artificial_stress_is_flagged() {
    let (dir, checks) = run("stretched_bar", "no-as", &[NO_ARTIFICIAL_STRESS]);
    let c = check(&checks, "clumping.min_pair_distance_over_spacing");
    assert_eq!(c.reference, 0.5);
    assert!(
        c.value < 0.5,
        "without artificial stress the bar should clump: min pair distance / spacing {}",
        c.value
    );
    assert_passed(&checks, "energy.relative_error");
    let h = clumping_analysis(&dir).unwrap();
    assert_eq!(
        h.histogram.iter().map(|b| b.1).sum::<usize>(),
        1000,
        "every particle in the histogram"
    );
    eprintln!("no AS: {h:?}");
}

/// ... and with artificial stress (ε = 0.3, n = 4) it stays above half the spacing
/// (measured 0.74 at 20 % strain; at h = 1.3 dx it fell to 0.37 in the last 0.2 % of
/// the stretch, see cases/stretched_bar.toml).
#[test]
fn stretched_bar_with_artificial_stress_passes() {
    let (dir, checks) = run("stretched_bar", "as", &[]);
    eprintln!("AS: {:?}", clumping_analysis(&dir).unwrap());
    assert_all_passed(&checks);
}

/// Disordered start: Sod from lattices jittered by ±10 % of their spacing keeps its
/// L1 density error within the case's tolerance (5e-3; measured 4.86e-3 against
/// 3.5e-3 ordered), and the jittered lattice is the same on 1 and 2 threads.
#[test]
fn sod_from_a_jittered_lattice_stays_within_tolerance() {
    let jitter = [
        "bodies.0.jitter=0.1",
        "bodies.1.jitter=0.1",
        "bodies.0.seed=1",
        "bodies.1.seed=2",
    ];
    let (dir, checks) = run("sod", "jitter", &jitter);
    assert_eq!(check(&checks, "sod.l1_density_error").reference, 5e-3);
    assert_passed(&checks, "sod.l1_density_error");
    // The first snapshot is the end one: compare the jittered start instead.
    let overrides: Vec<String> = jitter
        .iter()
        .map(|s| s.to_string())
        .chain(["time.end=0.002".to_string()])
        .collect();
    let loaded = load_case(&case_file("sod"), Some("quick"), &overrides).unwrap();
    let mut files = Vec::new();
    for threads in [1, 2] {
        let d = scratch(&format!("hard-sod-jitter-threads{threads}"));
        let outcome = crate::common::run_on_threads(&loaded, &d, threads);
        let last = outcome.summary.snapshots.last().unwrap();
        files.push(std::fs::read(d.join(&last.file)).unwrap());
    }
    assert!(
        files[0] == files[1],
        "jittered Sod differs between 1 and 2 threads"
    );
    assert!(dir.join("summary.json").exists());
}

/// Disordered start: the elastic plate from a ±10 % jittered lattice keeps no
/// clumping (min pair distance / spacing ≥ 0.5) and energy to 1e-3. Run at the
/// coarsest rung of the quick ladder (nx = 55, 5 particles across): at nx = 110 the
/// run takes 72 s on the CI machine (measured there: 0.75 and 8.5e-7). The period
/// gate is open (see verification.rs) and not asserted here.
#[test]
fn oscillating_plate_from_a_jittered_lattice_keeps_no_clumping_and_energy() {
    let (_, checks) = run(
        "oscillating_plate",
        "jitter",
        &["resolution.nx=55", "bodies.0.jitter=0.1", "bodies.0.seed=1"],
    );
    assert_eq!(check(&checks, "energy.relative_error").reference, 1e-3);
    assert_passed(&checks, "plate.min_pair_distance_over_spacing");
    assert_passed(&checks, "energy.relative_error");
}

/// High-rate impact: Lexan at 2 km/s into a 6 mm steel plate, 3 µs: completes, no
/// monitor warning, dt above the floor, energy within 2 %, no NaN, and densities
/// held at the EOS bounds in under 1 % of particle-steps (the case clamps them, as
/// Spheral's node lists do: the Lexan corner jet has no tensile failure model; with
/// the monitor acting instead it stopped the run at 0.43 µs with ρ = 0.49 ρ0).
/// Measured: energy 2.7e-4, dt ≥ 0.65 of the first, 0.12 % of particle-steps clamped.
#[test]
fn lexan_impact_at_2_km_per_s_runs_to_its_end_time() {
    let (dir, checks) = run("lexan_impact", "quick", &[]);
    assert_all_passed(&checks);
    assert_all_passed(&robustness_checks(&dir, 0.02).unwrap());
}

/// High-rate tensile rod: v0 = 300 m/s (strain rate 3000 /s) to 500 µs at 100x25:
/// completes, no monitor warning, dt above the floor, energy within 2 %, no NaN.
#[test]
fn tensile_rod_at_300_m_per_s_runs_to_its_end_time() {
    let (dir, checks) = run("tensile_rod", "v300", &["loading.v0=300"]);
    assert!(
        !checks.iter().any(|c| c.name == "run.reached_end_time"),
        "the monitor stopped the run: {checks:?}"
    );
    let robust = robustness_checks(&dir, 0.02).unwrap();
    assert_all_passed(&robust);
}
