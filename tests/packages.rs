//! A package reaches case files and the record through the solver's registry alone:
//! `body_force`, which the cases crate does not name anywhere, run from a case file
//! with its parameter table, and its work counted in the energy budget.

use crate::common::{assert_finished, case_file, scratch};
use shatter_cases::spec::{PackageName, PackageTable};
use std::process::Command;

/// The cantilever plate under gravity for its first 20 ms: g does work of the order
/// of the plate's whole energy, and the budget, which counts it as external work,
/// still closes within the case's own bound (`energy.relative_error`, 1e-3; without
/// g's work the error would be the work itself, a fifth of the energy). The record
/// carries the package's table as the case gave it.
#[test]
fn a_package_known_only_to_the_solver_runs_from_a_case_file_and_its_work_is_counted() {
    let out = scratch("packages-body-force").join("plate");
    let o = Command::new(env!("CARGO_BIN_EXE_shatter"))
        .arg("run")
        .arg(case_file("oscillating_plate"))
        .arg("--out")
        .arg(&out)
        .arg("--quiet")
        .args([
            "--set",
            "time.end=0.02",
            "--set",
            r#"physics.packages=["hydro", "deviatoric_stress", "artificial_viscosity", "artificial_stress", "velocity_gradient_correction", "body_force"]"#,
            "--set",
            "physics.body_force.acceleration=[0.0, -9.81, 0.0]",
        ])
        .output()
        .unwrap();
    // The plate's period gate cannot pass on a fiftieth of its run; its record is whole.
    assert_finished(&o);
    let summary = shatter_validation::read_summary(&out).unwrap();
    assert!(summary.completed(), "{:?}", summary.outcome);
    let e = &summary.energy;
    assert!(
        e.boundary_work.abs() > 0.1 * e.scale,
        "g does work that matters: W = {} of {}",
        e.boundary_work,
        e.scale
    );
    assert!(
        e.relative_error.abs() < 1e-3,
        "the budget with g's work closes: {}",
        e.relative_error
    );
    let table = &summary.case_spec.physics.parameters[&PackageTable(PackageName::BodyForce)];
    assert_eq!(
        table
            .get("acceleration")
            .and_then(|a| a.as_array())
            .map(|a| a.len()),
        Some(3),
        "{table:?}"
    );
}
