//! Flyer plate: symmetric 304 steel impact at 300 m/s, 1-D, strength and
//! damage on; the VISAR trace of the target's free surface against the HEL
//! precursor, the plateau at the impact speed and the spall pull-back.

use crate::common::{assert_passed, check};
use crate::verification::run_quick;
use shatter_validation::Check;
use std::path::PathBuf;

/// The quick flyer-plate run, shared by the tests below (one run, ~20 s).
fn quick_run() -> &'static (PathBuf, Vec<Check>) {
    static RUN: std::sync::OnceLock<(PathBuf, Vec<Check>)> = std::sync::OnceLock::new();
    RUN.get_or_init(|| run_quick("flyer_plate", "quick", &[]))
}

/// Precursor amplitude 2 u_HEL within 10 %, plateau at the impact speed within 3 %,
/// energy within 1 %; the case as run states impact_velocity, and the spall strength
/// from the pull-back is reported as a figure (finite) beside the checks.
#[test]
fn flyer_plate_precursor_plateau_and_energy() {
    let (dir, checks) = quick_run();
    let summary = shatter_validation::read_summary(&dir).unwrap();
    assert_eq!(summary.validation_number("impact_velocity"), Some(300.0));
    assert_eq!(check(&checks, "flyer.precursor_velocity").tolerance, 0.1);
    assert_eq!(check(&checks, "flyer.plateau_velocity").tolerance, 0.03);
    assert_eq!(check(&checks, "energy.relative_error").reference, 0.01);
    assert_passed(&checks, "flyer.precursor_velocity");
    assert_passed(&checks, "flyer.plateau_velocity");
    assert_passed(&checks, "energy.relative_error");
    let spall = check(&checks, "flyer.spall_strength");
    assert!(
        spall.value.is_finite(),
        "spall strength not measured: {spall:?}"
    );
    assert_eq!(spall.kind, shatter_validation::CheckKind::Report);
}

/// Precursor arrival d_t/c_l within 2 %: the smeared elastic front leads by O(dx),
/// 4.2 % at nx = 300, 2.3 % at 600, 1.4 % at the quick nx = 1200.
#[test]
fn flyer_plate_precursor_arrives_at_thickness_over_c_l() {
    let (_, checks) = quick_run();
    assert_eq!(check(&checks, "flyer.precursor_arrival").tolerance, 0.02);
    assert_passed(&checks, "flyer.precursor_arrival");
}

/// With damage on the target spalls: the pull-back is followed by the spall signal's
/// rebound. With the Benz-Asphaug sequence (~ln N flaws per node, D capped by
/// n_act/n_tot) it did not: the free surface fell from 295 to 14 m/s and stayed (a
/// rebound of 1.1 m/s). With one node-local flaw per node, the case's seeding, the
/// free surface pulls back and rebounds by ~80 m/s (σ_spall ≈ 1.6 GPa at nx = 1200).
#[test]
fn flyer_plate_target_spalls() {
    let (_, checks) = quick_run();
    assert_passed(&checks, "flyer.spall_rebound");
}

/// The 2-D plane-strain variant (a strip between two mirror planes) reproduces the
/// uniaxial-strain run at the same dx = 10 µm: its own precursor amplitude, plateau,
/// spall rebound and energy checks pass, and up to the pull-back (t ≤ 1.3 µs) its
/// free-surface trace matches the 1-D one within 3 % of the impact speed RMS, with the
/// arrival (5 % of peak) within two VISAR samples (10 ns). After the pull-back the two
/// differ by their flaws (node-local draws keyed by position, 1-D and 2-D positions
/// differ): the spall strengths are reported, not compared.
#[test]
fn flyer_plate_2d_strip_reproduces_the_uniaxial_run() {
    let (dir_2d, checks) = run_quick("flyer_plate_2d", "quick", &[]);
    for name in [
        "flyer.precursor_velocity",
        "flyer.plateau_velocity",
        "flyer.spall_rebound",
        "energy.relative_error",
    ] {
        assert_passed(&checks, name);
    }
    let (dir_1d, _) = run_quick("flyer_plate", "nx600", &["resolution.nx=600"]);
    let trace = |dir: &std::path::Path| {
        let (time, velocity) =
            shatter_validation::verification::flyer_plate_trace(dir).expect("VISAR trace written");
        let keep = time.iter().take_while(|&&s| s <= 1.3e-6).count();
        (time[..keep].to_vec(), velocity[..keep].to_vec())
    };
    let ((t1, v1), (t2, v2)) = (trace(&dir_1d), trace(&dir_2d));
    let (rms, peak, _) =
        shatter_validation::visar::differences(&t2, &v2, &t1, &v1, 0.0).expect("traces overlap");
    assert!(
        rms < 0.03 * 300.0,
        "2-D against 1-D trace: RMS {rms:.2} m/s (peak {peak:.1} m/s) over t ≤ 1.3 µs"
    );
    let arrival =
        |t: &[f64], v: &[f64]| shatter_validation::visar::arrival_time(t, v, 0.05).unwrap();
    let lag = arrival(&t2, &v2) - arrival(&t1, &v1);
    assert!(
        lag.abs() <= 10e-9,
        "2-D arrival minus 1-D arrival: {lag:.3e} s"
    );
}
