//! Axisymmetric (r, z) geometry: the radial breathing
//! mode of a free elastic cylinder, uniform in z between two mirror planes.

use crate::common::{assert_passed, case_file, check};
use crate::verification::run_quick;
use shatter::load::load_case;

/// Lowest radial mode of a free cylinder at 20 nodes across the radius: period within
/// 3 % of the root of x J0(x) = (1-2ν)/(1-ν) J1(x) (measured -0.21 %; -0.33 % at 10
/// across, -0.16 % at 40), energy kept to 1e-3 (measured 1.8e-5), no node at r < 0.
#[test]
fn free_cylinder_breathes_at_the_bessel_root_period() {
    // The case's initial mode shape must be the mode the reference computes.
    let loaded = load_case(&case_file("cylinder_breathing"), Some("quick"), &[]).unwrap();
    let Some(shatter_cases::spec::LoadingSpec::RadialMode { root, .. }) = loaded.spec.loading
    else {
        panic!("cylinder_breathing starts from a radial_mode loading");
    };
    let m = &loaded.materials["elastic_steel"];
    let (k, g) = match (&m.eos, &m.strength) {
        (
            shatter_cases::spec::EosSpec::Linear { bulk_modulus, .. },
            shatter_cases::spec::StrengthSpec::Elastic { shear_modulus },
        ) => (*bulk_modulus, *shear_modulus),
        other => panic!("expected a linear elastic material, got {other:?}"),
    };
    let poisson = (3.0 * k - 2.0 * g) / (2.0 * (3.0 * k + g));
    let reference_root = shatter_validation::breathing_mode_root(poisson);
    assert!(
        (root / reference_root - 1.0).abs() < 1e-9,
        "case root {root} vs frequency equation {reference_root}"
    );

    let (dir, checks) = run_quick("cylinder_breathing", "quick", &[]);
    assert_eq!(check(&checks, "cylinder.period").tolerance, 0.03);
    assert_eq!(check(&checks, "energy.relative_error").reference, 1e-3);
    assert_passed(&checks, "cylinder.period");
    assert_passed(&checks, "cylinder.min_radius");
    assert_passed(&checks, "energy.relative_error");
    // Over the whole history, not only at the end: the leapfrog's in-step exchange.
    let history = shatter_validation::read_time_series_csv(dir.join("history.csv")).unwrap();
    let worst = history
        .column("energy_error")
        .unwrap()
        .iter()
        .fold(0.0f64, |a, e| a.max(e.abs()));
    assert!(worst < 1e-3, "energy error reached {worst:.2e}");
}

/// A planar case file is not changed by the new key: geometry defaults to planar and
/// is not written back into the recorded case.
#[test]
fn geometry_defaults_to_planar_and_stays_out_of_planar_records() {
    let loaded = load_case(&case_file("oscillating_plate"), Some("quick"), &[]).unwrap();
    assert!(loaded.spec.case.geometry.is_planar());
    let text = toml::to_string(&loaded.spec).unwrap();
    assert!(!text.contains("geometry"), "{text}");
}
