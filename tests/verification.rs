//! Verification cases against analytic references (issue: foundation). Each runs
//! the shipped case file at its quick tier and asserts the reference with the
//! tolerance the issue states.

use crate::common::{case_file, scratch};
use shatter::analysis::check_run;
use shatter::runner::{RunOptions, run_case};
use shatter_cases::load_case;
use shatter_validation::Check;
use std::path::PathBuf;

/// Runs `case` at the quick tier with `overrides` into a scratch directory and
/// returns the directory and its checks.
pub fn run_quick(case: &str, tag: &str, overrides: &[&str]) -> (PathBuf, Vec<Check>) {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let loaded =
        load_case(&case_file(case), Some("quick"), &overrides).expect("shipped case loads");
    let dir = scratch(&format!("{case}-{tag}"));
    let outcome = run_case(&loaded, &dir, &RunOptions::default()).expect("run writes its record");
    assert!(outcome.failure.is_none(), "{case}: {:?}", outcome.failure);
    let checks = check_run(&dir).expect("record can be checked");
    (dir, checks)
}

fn check<'a>(checks: &'a [Check], name: &str) -> &'a Check {
    checks
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("no check `{name}` in {checks:?}"))
}

fn assert_passed(checks: &[Check], name: &str) {
    let c = check(checks, name);
    assert!(
        c.passed,
        "{name}: value {} against reference {} (tolerance {})",
        c.value, c.reference, c.tolerance
    );
}

/// Sod: the L1 density error against the exact Riemann solution falls at an
/// observed order of at least 0.8 over three resolutions (issue 2, case 1).
#[test]
fn sod_density_error_converges_at_first_order() {
    let mut hs = Vec::new();
    let mut errors = Vec::new();
    for nx in [400, 800, 1600] {
        let (dir, _) = run_quick("sod", &format!("nx{nx}"), &[&format!("resolution.nx={nx}")]);
        let err = shatter_validation::acceptance::sod_l1_error(&dir).unwrap();
        hs.push(1.0 / nx as f64);
        errors.push(err);
    }
    let order = shatter_validation::observed_order(&hs, &errors);
    assert!(
        errors.windows(2).all(|w| w[1] < w[0]),
        "L1 errors must fall with resolution: {errors:?}"
    );
    assert!(
        order >= 0.8,
        "observed order {order:.3} < 0.8 (errors {errors:?})"
    );
}

/// Piston: elastic precursor and plastic shock within 2 % of the Rankine-Hugoniot
/// positions at 150 µs; energy conserved to 1e-3 apart from the piston's work
/// (issue 2, cases 2 and 5).
#[test]
fn piston_fronts_match_rankine_hugoniot_and_energy_is_accounted() {
    let (_, checks) = run_quick("piston", "quick", &[]);
    for c in &checks {
        assert_eq!(
            c.tolerance,
            if c.name.starts_with("energy") {
                1e-3
            } else {
                0.02
            },
            "{}",
            c.name
        );
    }
    assert_passed(&checks, "piston.precursor_position");
    assert_passed(&checks, "piston.plastic_shock_position");
    assert_passed(&checks, "energy.relative_error");
}

/// Oscillating plate: tip period within 5 % of thin-plate theory, no clumping
/// (smallest pair distance above half the spacing), energy to 1e-3 (cases 3 and 5).
#[test]
fn oscillating_plate_period_clumping_and_energy() {
    let (_, checks) = run_quick("oscillating_plate", "quick", &[]);
    assert_eq!(check(&checks, "plate.period").tolerance, 0.05);
    assert_passed(&checks, "plate.period");
    assert_passed(&checks, "plate.min_pair_distance_over_spacing");
    assert_eq!(check(&checks, "energy.relative_error").tolerance, 1e-3);
    assert_passed(&checks, "energy.relative_error");
}

/// A pre-stressed body in rigid rotation: |S| conserved to 1e-3 and principal axes
/// turning with the body over a quarter turn (case 4; fails without the Jaumann
/// spin terms, e.g. with Spheral's pre-2026 sym(ΩS + SΩ) = 0).
#[test]
fn spinning_body_stress_turns_with_the_body() {
    let (_, checks) = run_quick("spinning_body", "quick", &[]);
    assert_passed(&checks, "spinning.max_relative_change_of_stress_norm");
    assert_passed(&checks, "spinning.max_principal_axis_lag");
}

/// Determinism: the same case gives bit-identical snapshots on 1 and 2 threads.
#[test]
fn snapshots_are_bit_identical_at_one_and_two_threads() {
    for (case, end) in [
        ("oscillating_plate", "time.end=0.004"),
        ("piston", "time.end=2e-5"),
        ("sod", "time.end=0.02"),
    ] {
        let loaded = load_case(&case_file(case), Some("quick"), &[end.to_string()]).unwrap();
        let mut files = Vec::new();
        for threads in [1, 2] {
            let dir = scratch(&format!("determinism-{case}-{threads}"));
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let outcome = pool
                .install(|| run_case(&loaded, &dir, &RunOptions::default()))
                .unwrap();
            assert_eq!(outcome.summary.threads as usize, threads);
            let last = outcome.summary.snapshots.last().unwrap();
            files.push(std::fs::read(dir.join(&last.file)).unwrap());
        }
        assert!(
            files[0] == files[1],
            "{case}: snapshots differ between 1 and 2 threads"
        );
    }
}
