//! The tensile rod's fragments against Grady-Kipp (1985), and the Weibull statistics
//! of its seeded flaws (Benz & Asphaug 1994 or node-local).

use super::{AcceptanceError, Record, Verification};
use crate::check::Check;
use crate::record::{FLAWS_FILE, Flaws, fragments, read_csv_snapshot, read_flaws, snapshot};
use serde::Deserialize;
use shatter_cases::spec::SeedingName;
use std::path::Path;

/// The `[validation]` keys of `kind = "tensile_rod"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Length of the stretched rod between its grips (m).
    pub rod_length: f64,
    /// Bound on the energy budget's relative error.
    pub energy_tolerance: Option<f64>,
}

/// Fragment statistics of a tensile-rod run against Grady-Kipp.
#[derive(Clone, Debug, PartialEq)]
pub struct RodFragments {
    /// Fragments holding ≥ 1 % of the rod's mass, minus one.
    pub breaks: usize,
    /// Number of fragments holding ≥ 1 % of the rod's mass.
    pub pieces: usize,
    /// The rod's length over that number (m): the mean fragment length of a rod that
    /// breaks across its height only.
    pub length_over_pieces: f64,
    /// √(L_rod H / n) (m): the side of a square fragment when the rod's area is shared
    /// among its n fragments, the size to compare with Grady-Kipp's (isotropic) L
    /// where L is below the rod's height H and the rod breaks along its length too.
    pub area_size: f64,
    /// Mean axial extent (m) of those fragments.
    pub mean_length: f64,
    /// Grady-Kipp expected fragment size L(ε̇) (m).
    pub expected_size: f64,
    /// Grady-Kipp expected number of breaks across the rod, L_rod/L - 1.
    pub expected_breaks: f64,
    /// Masses of all fragments (kg per unit depth), heaviest first.
    pub masses: Vec<f64>,
}

/// Fragments of the last snapshot of a tensile-rod run, with the Grady-Kipp reference
/// from the run's own material (c_l at ρ0), Weibull k, m and strain rate 2 v0/L.
pub fn rod_fragments(run_dir: &Path) -> Result<RodFragments, AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let params = rec.params::<Params>()?;
    rod_fragment_stats(&rec, &params)
}

fn rod_fragment_stats(rec: &Record, params: &Params) -> Result<RodFragments, AcceptanceError> {
    let table = rec.fragments()?;
    let masses = rec.column(&table, fragments::MASS)?.to_vec();
    let xmin = rec.column(&table, fragments::XMIN)?.to_vec();
    let xmax = rec.column(&table, fragments::XMAX)?.to_vec();
    let total: f64 = masses.iter().sum();
    let big: Vec<usize> = (0..masses.len())
        .filter(|&i| masses[i] >= 0.01 * total)
        .collect();
    let mean_length = big.iter().map(|&i| xmax[i] - xmin[i]).sum::<f64>() / big.len().max(1) as f64;
    let eos = rec.mie_gruneisen(0)?;
    let (rho0, c0, g0) = (eos.rho0, eos.c0, rec.g0(0)?);
    let c_l = crate::grady_kipp::longitudinal_speed(rho0 * c0 * c0, g0, rho0);
    let damage = rec.damage()?;
    let (k, wm) = (damage.weibull_k, damage.weibull_m);
    let v0 = rec.loading_v0()?;
    let rod_length = params.rod_length;
    let height = rec
        .case()
        .resolution
        .height
        .ok_or_else(|| rec.missing("number at case_spec/resolution/height"))?;
    let rate = crate::grady_kipp::rod_strain_rate(v0, rod_length);
    let expected_size = crate::grady_kipp::grady_kipp_fragment_size(c_l, k, wm, rate);
    Ok(RodFragments {
        breaks: big.len().saturating_sub(1),
        pieces: big.len(),
        length_over_pieces: rod_length / big.len().max(1) as f64,
        area_size: (rod_length * height / big.len().max(1) as f64).sqrt(),
        mean_length,
        expected_size,
        expected_breaks: crate::grady_kipp::expected_breaks(rod_length, expected_size),
        masses,
    })
}

/// A run's flaws.csv with the flaw volume (m³) and the Weibull k, m it was seeded with.
fn flaw_table(rec: &Record) -> Result<(Flaws, f64, f64, f64), AcceptanceError> {
    let table = read_flaws(rec.dir.join(FLAWS_FILE))?;
    let volume = rec
        .summary
        .flaw_volume
        .ok_or_else(|| rec.missing("flaw_volume"))?;
    let damage = rec.damage()?;
    Ok((table, volume, damage.weibull_k, damage.weibull_m))
}

/// Weibull statistics of a run's seeded flaws (flaws.csv): the count-law deviation
/// (Benz-Asphaug sequence: exact to rounding), the chi-square p-value of the
/// flaws-per-node histogram against random assignment stopped at full coverage, and
/// the total against the coupon-collector expectation N·H_N.
pub fn flaw_statistics(run_dir: &Path) -> Result<(f64, f64, f64, f64), AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let (table, volume, k, m) = flaw_table(&rec)?;
    let (node, thresholds) = (&table.node, &table.threshold[..]);
    let deviation = crate::weibull::count_law_max_deviation(thresholds, k, volume, m);
    let n_nodes = rec.summary.n_particles as usize;
    let mut per_node = vec![0usize; n_nodes];
    for &i in node {
        per_node[i as usize] += 1;
    }
    let max_count = per_node.iter().cloned().max().unwrap_or(0);
    let mut observed = vec![0.0; max_count + 1];
    for &c in &per_node {
        observed[c] += 1.0;
    }
    let mut expected = crate::weibull::flaws_per_node_expected(n_nodes, thresholds.len());
    expected.resize(observed.len().max(expected.len()), 0.0);
    observed.resize(expected.len(), 0.0);
    let (_, _, p) = crate::weibull::chi_square_test_with_constraints(&observed, &expected, 5.0, 1);
    let coupon = crate::weibull::coupon_collector_expected_total(n_nodes);
    Ok((deviation, p, thresholds.len() as f64, coupon))
}

/// Weibull statistics of node-local flaws (flaws.csv): the KS p-value of the
/// thresholds against the truncated power law (ε/ε_max)^m, ε_max = (n_f/(k V_i))^(1/m)
/// with V_i the mean node volume (a lattice: all equal), and (total, n_f · N).
pub fn node_local_flaw_statistics(run_dir: &Path) -> Result<(f64, f64, f64), AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let (table, volume, k, m) = flaw_table(&rec)?;
    let thresholds = &table.threshold[..];
    let n_f = f64::from(rec.damage()?.flaws_per_node);
    let n_nodes = rec.summary.n_particles as f64;
    // The nodes that carry flaws (all, unless some materials or the held grips carry
    // none): n_f flaws each, sharing the recorded flaw volume.
    let flawed = thresholds.len() as f64 / n_f;
    let eps_max = (n_f / (k * volume / flawed)).powf(1.0 / m);
    let (_, p) = crate::weibull::ks_test_power_law(thresholds, eps_max, m);
    Ok((p, thresholds.len() as f64, n_f * n_nodes))
}

/// What the solver did with the flaws: among the nodes failed (D = 1) at the last
/// snapshot, the fraction whose weakest flaw lies below the median weakest flaw of all
/// nodes, and how many failed. Damage that grows from the flaws fails the weak nodes
/// first (the fraction is near 1); damage blind to them gives ½ within the binomial
/// noise ½/√n. `None` when no node has failed.
pub fn failed_node_flaw_selectivity(
    run_dir: &Path,
) -> Result<Option<(f64, usize)>, AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    failed_weak_fraction(&rec)
}

fn failed_weak_fraction(rec: &Record) -> Result<Option<(f64, usize)>, AcceptanceError> {
    let table = read_flaws(rec.dir.join(FLAWS_FILE))?;
    let weakest = crate::weibull::weakest_flaw_per_node(&table.node, &table.threshold);
    let mut all: Vec<f64> = weakest.values().copied().collect();
    if all.is_empty() {
        return Ok(None);
    }
    all.sort_by(f64::total_cmp);
    let median = all[all.len() / 2];
    let (_, snap) = rec.snapshot(0)?;
    let failed = crate::weibull::weakest_flaws_of_failed(
        rec.column(&snap, snapshot::ID)?,
        rec.column(&snap, snapshot::DAMAGE)?,
        &weakest,
    );
    if failed.is_empty() {
        return Ok(None);
    }
    let below = failed.iter().filter(|&&t| t < median).count();
    Ok(Some((below as f64 / failed.len() as f64, failed.len())))
}

impl Verification for Params {
    fn checks(&self, rec: &Record) -> Result<Vec<Check>, AcceptanceError> {
        let f = rod_fragment_stats(rec, self)?;
        let mut checks = vec![
        Check::within_absolute("rod.breaks", f.breaks as f64, f.expected_breaks, 1.0).with_note(
            "fragments ≥ 1 % of the rod's mass, minus one, against L_rod/L_GK - 1: an integer count within one break of Grady-Kipp's mean, so an unbroken rod fails wherever GK expects more than one break",
        )
        .with_reason("one break, the smallest step of an integer count; no measured scatter of the count yet"),
        Check::within_relative(
            "rod.mean_fragment_length",
            f.mean_length,
            f.expected_size,
            0.5,
        )
        .with_note("mean axial extent (m) against the Grady-Kipp size")
        .with_reason("no measured basis yet: Grady-Kipp's size is a mean-field estimate, 50 % is a factor-of-two band"),
        Check::report("rod.length_over_pieces", f.length_over_pieces, f.expected_size).with_note(
            "rod length over the fragments ≥ 1 % of its mass (m), against the Grady-Kipp size: one seed, so a figure; the gate on its mean over seeds and rungs is in tests/fragmentation.rs",
        ),
        Check::report("rod.area_size", f.area_size, f.expected_size).with_note(
            "√(rod area / fragments ≥ 1 % of its mass) (m), against the Grady-Kipp size: the fragment size of a rod that also breaks along its length (where L_GK is below its height); a figure",
        ),
    ];
        if let Some((fraction, n)) = failed_weak_fraction(rec)? {
            // One-sided binomial bound at 1 % for flaw-blind failure: ½ + 2.33·½/√n.
            let blind = 0.5 + 2.326 * 0.5 / (n as f64).sqrt();
            checks.push(
            Check::at_least("weibull.failed_nodes_weak_fraction", fraction, blind)
                .with_note(format!(
                    "of the {n} failed nodes, the fraction whose weakest flaw is below the median of all nodes': damage grown from the flaws fails the weak ones first, damage blind to them gives ½"
                ))
                .with_reason("the 1 % one-sided binomial bound of flaw-blind failure, ½ + 2.33·½/√n"),
        );
        }
        if rec.damage()?.seeding == SeedingName::NodeLocal {
            let (p, total, expected) = node_local_flaw_statistics(rec.dir)?;
            checks.extend([
            Check::at_least("weibull.threshold_ks_p", p, 0.01)
                .with_note("node-local thresholds against the truncated power law (ε/ε_max)^m")
                .with_reason("1 % significance: a correct seeding fails it for one seed in a hundred (the seed is fixed)"),
            Check::report("weibull.total_flaws", total, expected).with_note(
                "node-local: flaws_per_node per node by construction, so a figure, not a gate",
            ),
        ]);
            return Ok(checks);
        }
        let (deviation, p, total, coupon) = flaw_statistics(rec.dir)?;
        checks.extend([
        Check::report("weibull.count_law_max_deviation", deviation, 1.0).with_note(
            "max |j - kVε_j^m| over sorted thresholds: ε_j is drawn from j, so it holds by construction; a figure, not a gate",
        ),
        Check::at_least("weibull.flaws_per_node_chi2_p", p, 0.01)
            .with_note("against random assignment stopped at full coverage")
            .with_reason("1 % significance: a correct seeding fails it for one seed in a hundred (the seed is fixed)"),
        Check::within_absolute("weibull.total_flaws", total, coupon, 3.0 * crate::weibull::coupon_collector_std(rec.summary.n_particles as usize))
            .with_note("against N·H_N, within 3σ = 3πN/√6 (the total is Gumbel-distributed, σ/mean ≈ 1.28/ln N)")
            .with_reason("three standard deviations of the coupon-collector total"),
    ]);
        Ok(checks)
    }

    fn energy_tolerance(&self) -> Option<f64> {
        self.energy_tolerance
    }

    /// The fragment figures against Grady-Kipp, then the flaw statistics the checks
    /// computed for this seeding (node-local: KS p; Benz-Asphaug: count law, χ² p),
    /// with the flaw count.
    fn ladder_figures(&self, rec: &Record, checks: &[Check]) -> Vec<(String, f64)> {
        let mut figures = Vec::new();
        if let Ok(f) = rod_fragment_stats(rec, self) {
            figures.push(("breaks".into(), f.breaks as f64));
            figures.push(("pieces".into(), f.pieces as f64));
            figures.push(("length_over_pieces".into(), f.length_over_pieces));
            figures.push((
                "length_over_pieces_ratio".into(),
                f.length_over_pieces / f.expected_size,
            ));
            figures.push(("area_size_ratio".into(), f.area_size / f.expected_size));
            figures.push(("expected_breaks".into(), f.expected_breaks));
            figures.push(("mean_fragment_length".into(), f.mean_length));
            figures.push(("grady_kipp_size".into(), f.expected_size));
            figures.push(("size_ratio".into(), f.mean_length / f.expected_size));
        }
        for (check_name, figure) in [
            ("weibull.threshold_ks_p", "threshold_ks_p"),
            ("weibull.count_law_max_deviation", "count_law_deviation"),
            ("weibull.flaws_per_node_chi2_p", "flaws_per_node_chi2_p"),
            ("weibull.total_flaws", "flaws"),
        ] {
            if let Some(c) = checks.iter().find(|c| c.name == check_name) {
                figures.push((figure.into(), c.value));
            }
        }
        figures
    }
}
