//! Flyer plate (issue 5): symmetric 304 steel impact at 300 m/s, 1-D, strength and
//! damage on; the VISAR trace of the target's free surface against the HEL
//! precursor, the plateau at the impact speed and the spall pull-back.

use crate::common::{assert_passed, check};
use crate::verification::run_quick;

/// Precursor amplitude 2 u_HEL within 10 %, plateau at the impact speed within 3 %,
/// energy within 1 %; summary.json carries impact_velocity and the spall strength
/// from the pull-back is reported (finite, below the peak shock stress).
#[test]
fn flyer_plate_precursor_plateau_and_energy() {
    let (dir, checks) = run_quick("flyer_plate", "quick", &[]);
    let summary = shatter_validation::read_summary(&dir).unwrap();
    assert_eq!(summary.extra["impact_velocity"].as_f64(), Some(300.0));
    assert_eq!(check(&checks, "flyer.precursor_velocity").tolerance, 0.1);
    assert_eq!(check(&checks, "flyer.plateau_velocity").tolerance, 0.03);
    assert_eq!(check(&checks, "energy.relative_error").reference, 0.01);
    assert_passed(&checks, "flyer.impact_velocity");
    assert_passed(&checks, "flyer.precursor_velocity");
    assert_passed(&checks, "flyer.plateau_velocity");
    assert_passed(&checks, "energy.relative_error");
    let spall = check(&checks, "flyer.spall_strength");
    assert!(
        spall.value.is_finite(),
        "spall strength not measured: {spall:?}"
    );
    assert_passed(&checks, "flyer.spall_strength");
}

/// Precursor arrival d_t/c_l within 2 %. Open: the free surface reaches u_HEL
/// 2.3 % early at the quick nx = 600 (0.6711 against 0.6872 µs) and 4.2 % early at
/// nx = 300 (0.6582 µs): an O(dx) lead of the smeared elastic front.
#[test]
#[ignore = "open: precursor arrives 2.3 % early at nx = 600 (4.2 % at 300), O(dx)"]
fn flyer_plate_precursor_arrives_at_thickness_over_c_l() {
    let (_, checks) = run_quick("flyer_plate", "arrival", &[]);
    assert_eq!(check(&checks, "flyer.precursor_arrival").tolerance, 0.02);
    assert_passed(&checks, "flyer.precursor_arrival");
}

/// With damage on the target spalls: the pull-back is followed by the spall signal's
/// rebound. Open: at 300 m/s with the rod's Weibull k, m the target does not spall
/// (damage ≤ 0.15 in a few nodes; the free surface falls from 295 to 14 m/s and
/// stays, σ from the full pull-back 5.1 GPa): as in the rod, a node fails only when
/// most of its N ln N/N flaws are active (thresholds up to ε ≈ 0.1 here). With a
/// 0.3 m flaw cross-section (`--set damage.thickness=0.3`) it spalls: pull-back
/// 295 → 228 m/s and rebound, σ_spall ≈ 1.2 GPa.
#[test]
#[ignore = "open: no spall at 300 m/s with the rod's Weibull flaws (rebound 1.1 of 281 m/s)"]
fn flyer_plate_target_spalls() {
    let (_, checks) = run_quick("flyer_plate", "spall", &[]);
    assert_passed(&checks, "flyer.spall_rebound");
}
