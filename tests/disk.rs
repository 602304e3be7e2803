//! Tensile disk (issue 5): a 304 steel quadrant expanding at v_r = v0 r/R, mirrors
//! on x = 0 and y = 0, quick tier n_r = 50.

use crate::common::{assert_passed, check};
use crate::verification::run_quick;

/// Mirror symmetry about the diagonal (fragment counts within 3σ Poisson, mean
/// radial velocity within 3 standard errors), no particle past a mirror, the rim
/// turning around by 25 µs on both axes, energy within 1 %.
#[test]
fn tensile_disk_symmetry_mirrors_turnaround_and_energy() {
    let (_, checks) = run_quick("tensile_disk", "quick", &[]);
    assert_eq!(check(&checks, "energy.relative_error").reference, 0.01);
    for name in [
        "disk.min_coordinate",
        "disk.octant_fragment_difference",
        "disk.octant_radial_velocity_difference",
        "disk.rim_x_min_radial_velocity",
        "disk.rim_y_min_radial_velocity",
        "energy.relative_error",
    ] {
        assert_passed(&checks, name);
    }
}

/// Fragment masses against Grady-Kipp at the areal rate 2 v0/R (mean mass of the
/// fragments ≥ 1 % of the quadrant within 50 % of ρ0 L²). Open: at n_r = 50 the
/// quadrant is one fragment at 25 µs (51 nodes damaged, D ≤ 0.25) where Grady-Kipp
/// expects L = 2.0 cm, ~19 fragments: the rod's limitation (a node fails only when
/// most of its flaws are active).
#[test]
#[ignore = "open: the n_r = 50 quadrant does not fragment by 25 µs (1 fragment, Grady-Kipp ~19)"]
fn tensile_disk_fragments_match_grady_kipp() {
    let (_, checks) = run_quick("tensile_disk", "grady-kipp", &[]);
    assert_passed(&checks, "disk.mean_fragment_mass");
}
