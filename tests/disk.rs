//! Tensile disk: a 304 steel quadrant expanding at v_r = v0 r/R, mirrors
//! on x = 0 and y = 0, quick tier n_r = 50.

use crate::common::{assert_passed, check};
use crate::verification::run_quick;

/// Mirror symmetry about the diagonal (mean radial velocity within 3 standard errors
/// of the scatter between angular sectors; the fragment counts per octant reported), no
/// particle past a mirror, the rim turning around by 25 µs on both axes, energy within 1 %.
#[test]
fn tensile_disk_symmetry_mirrors_turnaround_and_energy() {
    let (_, checks) = run_quick("tensile_disk", "quick", &[]);
    assert_eq!(check(&checks, "energy.relative_error").reference, 0.01);
    for name in [
        "disk.min_coordinate",
        "disk.octant_radial_velocity_difference",
        "disk.rim_x_min_radial_velocity",
        "disk.rim_y_min_radial_velocity",
        "energy.relative_error",
    ] {
        assert_passed(&checks, name);
    }
}

/// The fragment masses are reported against Grady-Kipp at the areal rate of a
/// uniformly expanding disk, dA/(A dt) = 2 v0/R = 2000 s⁻¹, with c_l of the run's own
/// steel: the reference size is the hand value 2.003 cm of docs/physics.md §4 (the rod's
/// 8.12 cm at 100 s⁻¹ scaled by 20^(-m/(m+3))), within 0.5 %, and the mass per unit
/// depth ρ0 L². The fragments hold no more than the quadrant's mass.
#[test]
fn tensile_disk_fragments_are_reported_against_grady_kipp_at_the_areal_rate() {
    let (dir, _) = run_quick("tensile_disk", "grady-kipp", &[]);
    let d = shatter_validation::verification::disk_fragments(&dir).unwrap();
    let (v0, radius) = (100.0, 0.1);
    assert_eq!(d.strain_rate, 2.0 * v0 / radius);
    let rho0 = 7900.0;
    let size = 0.02003;
    assert!(
        (d.expected_size / size - 1.0).abs() < 5e-3,
        "{} m against the hand value {size} m",
        d.expected_size
    );
    assert!((d.expected_mass / (rho0 * size * size) - 1.0).abs() < 1e-2);
    let quadrant_mass = rho0 * std::f64::consts::FRAC_PI_4 * radius * radius;
    let held: f64 = d.masses.iter().sum();
    assert!(
        held <= quadrant_mass * 1.01,
        "fragments hold {held} kg/m of {quadrant_mass}"
    );
    assert!(d.large_fragments >= 1 && d.mean_mass > 0.0);
}
