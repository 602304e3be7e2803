//! Fragment size against Grady-Kipp over resolution and seeds: the tensile rod's
//! ladder (cases/tensile_rod.toml, its quick rungs 100x25 and 200x50, three seeds)
//! at 10 and 100 m/s. The figure of a rung is the mean over its seeds of the rod's
//! length over its number of fragments holding ≥ 1 % of the mass (a rod that breaks
//! across its height has fragments of that length); the gate asks for 0.8-1.25 times
//! the Grady-Kipp size at every rung and at most 15 % change from one rung to the
//! next (the acceptance band of the fragmentation study, docs/fragmentation-study.md:
//! Grady-Kipp's is a mean-field estimate, and the seed-to-seed standard error of a
//! rung's mean is itself 5-12 % of it there).

use crate::common::scratch;
use shatter::ladder::{mean_and_standard_error, rungs, without_seed};
use shatter::load::load_case;
use shatter::runner::{RunOptions, run_case};
use std::path::PathBuf;

/// Band of the mean fragment length over the Grady-Kipp size.
const BAND: (f64, f64) = (0.8, 1.25);
/// Largest relative change of the mean fragment length between consecutive rungs.
const MAX_CHANGE: f64 = 0.15;

/// One rung at one speed: its label (without the seed), the fragment lengths of its
/// seeds (m) and the Grady-Kipp size (m).
struct RungResult {
    label: String,
    lengths: Vec<f64>,
    grady_kipp: f64,
}

/// Runs every quick rung and seed of the rod's ladder at the sweep value `v0` (m/s).
fn rod_ladder_at(v0: f64) -> Vec<RungResult> {
    let path: PathBuf = crate::common::case_file("tensile_rod");
    let mut out: Vec<RungResult> = Vec::new();
    for rung in rungs(&path, "quick").expect("the rod has a ladder") {
        let speed = rung
            .overrides
            .iter()
            .find_map(|o| o.strip_prefix("loading.v0="))
            .and_then(|v| v.parse::<f64>().ok());
        if speed != Some(v0) {
            continue;
        }
        let case = load_case(&path, None, &rung.overrides).expect("rung loads");
        let dir = scratch(&format!("fragmentation-{}", rung.label));
        let outcome = run_case(&case, &dir, &RunOptions::default()).expect("rung runs");
        assert!(
            outcome.failure.is_none(),
            "{}: {:?}",
            rung.label,
            outcome.failure
        );
        let f = shatter_validation::verification::rod_fragments(&dir).expect("fragments");
        let key = without_seed(&rung.label).to_string();
        match out.iter_mut().find(|r| r.label == key) {
            Some(r) => r.lengths.push(f.length_over_pieces),
            None => out.push(RungResult {
                label: key,
                lengths: vec![f.length_over_pieces],
                grady_kipp: f.expected_size,
            }),
        }
    }
    assert!(out.len() >= 2, "two rungs at least at v0 = {v0}");
    assert!(
        out.iter().all(|r| r.lengths.len() >= 3),
        "three seeds at least per rung"
    );
    out
}

/// The table the failure message shows, and the gate's verdict.
fn judge(results: &[RungResult]) -> (String, bool) {
    let mut table = String::new();
    let mut ok = true;
    let mut previous: Option<f64> = None;
    for r in results {
        let (mean, se) = mean_and_standard_error(&r.lengths);
        let ratio = mean / r.grady_kipp;
        let change = previous.map(|p| (mean - p) / p);
        let in_band = (BAND.0..=BAND.1).contains(&ratio);
        let steady = change.is_none_or(|c| c.abs() <= MAX_CHANGE);
        ok &= in_band && steady;
        table.push_str(&format!(
            "{}: L = {:.2} ± {:.2} cm over seeds {:?} cm, L/L_GK = {:.3} (band {:?}), change {}\n",
            r.label,
            100.0 * mean,
            100.0 * se,
            r.lengths
                .iter()
                .map(|l| (1000.0 * l).round() / 10.0)
                .collect::<Vec<_>>(),
            ratio,
            BAND,
            change.map_or("-".into(), |c| format!(
                "{:+.1} % (max {MAX_CHANGE})",
                100.0 * c
            )),
        ));
        previous = Some(mean);
    }
    // The measured table in the test output, passed or not.
    eprint!("{table}");
    (table, ok)
}

/// 10 m/s: Grady-Kipp 8.12 cm. Measured (docs/fragmentation-study.md): 8.89 ± 1.11 cm
/// at 100x25 and 10.00 ± 0 cm at 200x50 (1.09 and 1.23 L_GK, +12.5 %).
#[test]
fn slow_rod_fragment_length_holds_grady_kipp_over_rungs_and_seeds() {
    let (table, ok) = judge(&rod_ladder_at(10.0));
    assert!(ok, "rod at 10 m/s against Grady-Kipp:\n{table}");
}

/// 100 m/s: Grady-Kipp 2.77 cm. Every damage option of the study breaks the rod into
/// about twice as many pieces: with the case's options 1.40 ± 0.03 cm (0.50 L_GK) at
/// 100x25 and 1.47 ± 0.04 cm (0.53 L_GK) at 200x50; seed 1 at 400x100 gives 1.67 cm
/// (0.60 L_GK), the count still falling.
#[test]
#[ignore = "open: the rod at 100 m/s breaks into up to twice Grady-Kipp's count (20 cm/n = 0.50, 0.53 L_GK at 100x25, 200x50 over seeds 1-3; 0.66 ± 0.03 at 400x100) with every growth law, coupling and flaw volume measured; docs/fragmentation-study.md"]
fn fast_rod_fragment_length_holds_grady_kipp_over_rungs_and_seeds() {
    let (table, ok) = judge(&rod_ladder_at(100.0));
    assert!(ok, "rod at 100 m/s against Grady-Kipp:\n{table}");
}

/// The tensile disk at 100 m/s: the mean mass of the fragments holding ≥ 1 % of the
/// quadrant's mass within a factor 1.5 of Grady-Kipp's ρ0 L² at n_r = 100 and 200, and
/// within 25 % of each other. The strain rate is the areal one, dA/(A dt) = 2 v0/R:
/// the disk stretches equally in the radial and hoop directions, and Grady-Kipp's rate
/// is that of the volume the flaws sit in (docs/physics.md §4). Measured (seed 1, the
/// case's options): 18.6 kg/m at n_r = 100 (5.9 × GK), 3 fragments against 19.6, and
/// the count is set by 25 µs: run to 100 µs, n_r = 50 keeps 2 pieces from 25 µs on
/// and n_r = 100 keeps 3 (docs/fragmentation-study.md).
#[test]
#[ignore = "open: the disk breaks into 2-3 fragments ≥ 1 % where Grady-Kipp expects 19.6 (mean mass 5.5-8 × ρ0 L² at n_r = 50, 100; 18.7 × at n_r = 200), with every option measured; docs/fragmentation-study.md"]
fn disk_fragment_mass_holds_grady_kipp_at_two_resolutions() {
    let mut ratios = Vec::new();
    for n_r in [100, 200] {
        let path = crate::common::case_file("tensile_disk");
        let case = load_case(&path, None, &[format!("resolution.nx={n_r}")]).expect("disk loads");
        let dir = scratch(&format!("fragmentation-disk-{n_r}"));
        let outcome = run_case(&case, &dir, &RunOptions::default()).expect("disk runs");
        assert!(
            outcome.failure.is_none(),
            "n_r = {n_r}: {:?}",
            outcome.failure
        );
        let d = shatter_validation::verification::disk_fragments(&dir).expect("fragments");
        ratios.push((
            n_r,
            d.large_fragments,
            d.mean_mass,
            d.mean_mass / d.expected_mass,
        ));
    }
    let within = ratios.iter().all(|r| (1.0 / 1.5..=1.5).contains(&r.3));
    let steady = (ratios[1].2 / ratios[0].2 - 1.0).abs() <= 0.25;
    assert!(
        within && steady,
        "disk (n_r, fragments, mean mass kg/m, / GK): {ratios:?}"
    );
}
