//! Acceptance checks of each verification case, computed from a run's record (its
//! summary, snapshots and histories) against the references of this crate.
//!
//! The case file's `[validation]` table names the reference (`kind`) and its
//! parameters; material parameters are read from the record's `materials`.

use crate::check::Check;
use crate::metrics::{front_position, l1_error, period_from_all_crossings};
use crate::piston::{MieGruneisen, PistonProblem};
use crate::plate::plate_period;
use crate::record::{
    RecordError, RunSummary, Snapshot, read_snapshot, read_summary, read_time_series_csv,
};
use crate::riemann::{GasState, sample};
use serde_json::Value;
use std::path::Path;

/// Why a record could not be checked.
#[derive(Debug, thiserror::Error)]
pub enum AcceptanceError {
    /// The record could not be read.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// The record lacks something the reference needs.
    #[error("{run}: {what}")]
    Missing {
        /// Run directory.
        run: String,
        /// What is missing.
        what: String,
    },
}

struct Record<'a> {
    dir: &'a Path,
    summary: RunSummary,
}

impl Record<'_> {
    fn missing(&self, what: impl Into<String>) -> AcceptanceError {
        AcceptanceError::Missing {
            run: self.dir.display().to_string(),
            what: what.into(),
        }
    }

    fn spec(&self, pointer: &str) -> Result<&Value, AcceptanceError> {
        self.summary
            .extra
            .get("case_spec")
            .and_then(|s| s.pointer(pointer))
            .ok_or_else(|| self.missing(format!("case_spec{pointer}")))
    }

    fn spec_f64(&self, pointer: &str) -> Result<f64, AcceptanceError> {
        self.spec(pointer)?
            .as_f64()
            .ok_or_else(|| self.missing(format!("number at case_spec{pointer}")))
    }

    fn material_of_body(&self, body: usize) -> Result<&Value, AcceptanceError> {
        let name = self
            .spec(&format!("/bodies/{body}/material"))?
            .as_str()
            .unwrap_or_default()
            .to_string();
        self.summary
            .extra
            .get("materials")
            .and_then(|m| m.get(&name))
            .ok_or_else(|| self.missing(format!("materials.{name}")))
    }

    fn snapshot(&self, index_from_end: usize) -> Result<(f64, Snapshot), AcceptanceError> {
        let n = self.summary.snapshots.len();
        let s = self
            .summary
            .snapshots
            .get(
                n.checked_sub(1 + index_from_end)
                    .ok_or_else(|| self.missing("snapshots"))?,
            )
            .ok_or_else(|| self.missing("snapshots"))?;
        Ok((s.time, read_snapshot(self.dir.join(&s.file))?))
    }

    fn column<'s>(&self, snap: &'s Snapshot, name: &str) -> Result<&'s [f64], AcceptanceError> {
        snap.column(name)
            .ok_or_else(|| self.missing(format!("column `{name}`")))
    }

    fn history(&self) -> Result<Snapshot, AcceptanceError> {
        let file = self
            .summary
            .extra
            .get("history")
            .and_then(Value::as_str)
            .unwrap_or("history.csv");
        Ok(read_time_series_csv(self.dir.join(file))?)
    }
}

fn num(v: &Value, key: &str) -> Option<f64> {
    v.get(key).and_then(Value::as_f64)
}

/// The checks of the run recorded in `run_dir`, by the reference its case names.
/// A case with no `[validation]` table has no checks.
pub fn analyse(run_dir: &Path) -> Result<Vec<Check>, AcceptanceError> {
    let rec = Record {
        dir: run_dir,
        summary: read_summary(run_dir)?,
    };
    let Ok(validation) = rec.spec("/validation").cloned() else {
        return Ok(Vec::new());
    };
    let mut checks = Vec::new();
    if rec.summary.extra.get("outcome").and_then(Value::as_str) == Some("failed") {
        checks.push(
            Check::at_least("run.reached_end_time", 0.0, 1.0)
                .with_note("the stability monitor stopped the run"),
        );
        return Ok(checks);
    }
    match validation.get("kind").and_then(Value::as_str) {
        Some("sod") => checks.extend(sod(&rec, &validation)?),
        Some("piston") => checks.extend(piston(&rec, &validation)?),
        Some("plate") => checks.extend(plate(&rec, &validation)?),
        Some("spinning") => checks.extend(spinning(&rec, &validation)?),
        Some("tensile_rod") => checks.extend(tensile_rod(&rec, &validation)?),
        Some(other) => {
            return Err(rec.missing(format!("a reference for validation kind `{other}`")));
        }
        None => return Err(rec.missing("validation.kind")),
    }
    if let Some(tol) = num(&validation, "energy_tolerance") {
        let err = rec
            .summary
            .extra
            .get("energy")
            .and_then(|e| num(e, "relative_error"))
            .unwrap_or(f64::NAN);
        checks.push(
            Check::at_most("energy.relative_error", err.abs(), tol)
                .with_note("|E(t) - E(0) - W_boundary| / E_scale"),
        );
    }
    Ok(checks)
}

/// Sod: L1 density error against the exact Riemann solution (Toro 2009, ch. 4).
pub fn sod_l1_error(run_dir: &Path) -> Result<f64, AcceptanceError> {
    let rec = Record {
        dir: run_dir,
        summary: read_summary(run_dir)?,
    };
    let validation = rec.spec("/validation")?.clone();
    sod_error(&rec, &validation)
}

fn sod_error(rec: &Record, validation: &Value) -> Result<f64, AcceptanceError> {
    let gamma = rec
        .material_of_body(0)?
        .pointer("/eos/gamma")
        .and_then(Value::as_f64)
        .ok_or_else(|| rec.missing("an ideal-gas γ for body 0"))?;
    let state = |b: usize| -> Result<GasState, AcceptanceError> {
        Ok(GasState::new(
            rec.spec_f64(&format!("/bodies/{b}/density"))?,
            0.0,
            rec.spec_f64(&format!("/bodies/{b}/pressure"))?,
        ))
    };
    let (left, right) = (state(0)?, state(1)?);
    let x0 = num(validation, "diaphragm").ok_or_else(|| rec.missing("validation.diaphragm"))?;
    let window = validation
        .get("window")
        .and_then(Value::as_array)
        .map(|w| (w[0].as_f64().unwrap_or(0.0), w[1].as_f64().unwrap_or(1.0)))
        .unwrap_or((0.0, 1.0));
    let (t, snap) = rec.snapshot(0)?;
    let x = rec.column(&snap, "x")?;
    let rho = rec.column(&snap, "rho")?;
    l1_error(
        x,
        rho,
        |xi| sample(left, right, gamma, x0, t, xi).rho,
        window,
    )
    .ok_or_else(|| rec.missing("particles in the L1 window"))
}

fn sod(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let err = sod_error(rec, validation)?;
    let tol = num(validation, "l1_tolerance").unwrap_or(f64::INFINITY);
    Ok(vec![
        Check::at_most("sod.l1_density_error", err, tol)
            .with_note("mean |ρ - ρ_exact| over the window (kg/m³)"),
    ])
}

fn piston_problem(rec: &Record, validation: &Value) -> Result<PistonProblem, AcceptanceError> {
    let m = rec.material_of_body(0)?;
    let eos = m.get("eos").ok_or_else(|| rec.missing("materials.eos"))?;
    let strength = m
        .get("strength")
        .ok_or_else(|| rec.missing("materials.strength"))?;
    let g = |v: &Value, k: &str| {
        num(v, k).ok_or_else(|| rec.missing(format!("material parameter `{k}`")))
    };
    Ok(PistonProblem {
        eos: MieGruneisen {
            rho0: g(eos, "rho0")?,
            c0: g(eos, "c0")?,
            s1: g(eos, "s1")?,
            s2: num(eos, "s2").unwrap_or(0.0),
            s3: num(eos, "s3").unwrap_or(0.0),
            gamma0: g(eos, "gamma0")?,
            b: num(eos, "b").unwrap_or(0.0),
        },
        shear_modulus: g(strength, "shear_modulus")?,
        yield_stress: g(strength, "yield_stress")?,
        piston_velocity: num(validation, "piston_velocity")
            .ok_or_else(|| rec.missing("validation.piston_velocity"))?,
    })
}

fn piston(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let problem = piston_problem(rec, validation)?;
    let solution = problem
        .solve()
        .map_err(|e| rec.missing(format!("a Rankine-Hugoniot solution: {e:?}")))?;
    let (t, snap) = rec.snapshot(0)?;
    let x = rec.column(&snap, "x")?;
    let v = rec.column(&snap, "vx")?;
    let (precursor_ref, plastic_ref) = solution.front_positions(t);
    let u1 = solution.precursor_velocity;
    let u2 = problem.piston_velocity;
    // Each front sits where the velocity is half way through its jump.
    let precursor = front_position(x, v, 0.5 * u1).unwrap_or(f64::NAN);
    let plastic = front_position(x, v, 0.5 * (u1 + u2)).unwrap_or(f64::NAN);
    let tol = num(validation, "front_tolerance").unwrap_or(0.02);
    Ok(vec![
        Check::within_relative("piston.precursor_position", precursor, precursor_ref, tol)
            .with_note(format!(
                "elastic precursor (m) at t = {t:.3e} s, Rankine-Hugoniot speed {:.1} m/s",
                solution.precursor_speed
            )),
        Check::within_relative("piston.plastic_shock_position", plastic, plastic_ref, tol)
            .with_note(format!(
                "plastic shock (m), Rankine-Hugoniot speed {:.1} m/s",
                solution.plastic_shock_speed
            )),
    ])
}

/// The plate's tip period (s) in a run and the thin-plate period it is compared with.
pub fn plate_periods(run_dir: &Path) -> Result<(f64, f64), AcceptanceError> {
    let rec = Record {
        dir: run_dir,
        summary: read_summary(run_dir)?,
    };
    let validation = rec.spec("/validation")?.clone();
    plate_period_pair(&rec, &validation)
}

fn plate_period_pair(rec: &Record, validation: &Value) -> Result<(f64, f64), AcceptanceError> {
    let m = rec.material_of_body(0)?;
    let k = m
        .pointer("/eos/bulk_modulus")
        .and_then(Value::as_f64)
        .ok_or_else(|| rec.missing("bulk_modulus of a linear EOS"))?;
    let rho = m
        .pointer("/eos/rho0")
        .and_then(Value::as_f64)
        .ok_or_else(|| rec.missing("rho0"))?;
    let g = m
        .pointer("/strength/shear_modulus")
        .and_then(Value::as_f64)
        .ok_or_else(|| rec.missing("shear_modulus"))?;
    let young = 9.0 * k * g / (3.0 * k + g);
    let poisson = (3.0 * k - 2.0 * g) / (2.0 * (3.0 * k + g));
    let length = num(validation, "length").ok_or_else(|| rec.missing("validation.length"))?;
    let thickness =
        num(validation, "thickness").ok_or_else(|| rec.missing("validation.thickness"))?;
    let reference = plate_period(young, thickness, rho, poisson, length);
    let h = rec.history()?;
    let t = rec.column(&h, "time")?;
    let vy = rec.column(&h, "tip_vy")?;
    let period = period_from_all_crossings(t, vy).unwrap_or(f64::NAN);
    Ok((period, reference))
}

fn plate(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let (period, reference) = plate_period_pair(rec, validation)?;
    let h = rec.history()?;
    let spacing = rec
        .summary
        .extra
        .get("spacing")
        .and_then(Value::as_f64)
        .ok_or_else(|| rec.missing("spacing"))?;
    let min_pair = rec
        .column(&h, "min_pair_distance")?
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    Ok(vec![
        Check::within_relative(
            "plate.period",
            period,
            reference,
            num(validation, "period_tolerance").unwrap_or(0.05),
        )
        .with_note("tip period (s) of one run against thin-plate theory (Gray et al. 2001); the error is O(dx/H)"),
        Check::at_least(
            "plate.min_pair_distance_over_spacing",
            min_pair / spacing,
            0.5,
        )
        .with_note("tensile clumping monitor"),
    ])
}

fn spinning(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let omega = num(validation, "omega").ok_or_else(|| rec.missing("validation.omega"))?;
    let n = rec.summary.snapshots.len();
    if n < 2 {
        return Err(rec.missing("snapshots at the start and the end of the rotation"));
    }
    let (t1, end) = rec.snapshot(0)?;
    let (t0, start) = rec.snapshot(n.saturating_sub(1))?;
    let angle = omega * (t1 - t0);
    let (mut worst_norm, mut worst_axis) = (0.0f64, 0.0f64);
    let cols = |s: &Snapshot| -> Result<(Vec<f64>, Vec<f64>, Vec<f64>), AcceptanceError> {
        Ok((
            rec.column(s, "sxx")?.to_vec(),
            rec.column(s, "syy")?.to_vec(),
            rec.column(s, "sxy")?.to_vec(),
        ))
    };
    let (a_xx, a_yy, a_xy) = cols(&start)?;
    let (b_xx, b_yy, b_xy) = cols(&end)?;
    // Plane strain: the norm includes S_zz = -(S_xx + S_yy).
    let norm = |xx: f64, yy: f64, xy: f64| {
        (xx * xx + yy * yy + 2.0 * xy * xy + (xx + yy) * (xx + yy)).sqrt()
    };
    for i in 0..a_xx.len() {
        let n0 = norm(a_xx[i], a_yy[i], a_xy[i]);
        let n1 = norm(b_xx[i], b_yy[i], b_xy[i]);
        worst_norm = worst_norm.max((n1 / n0 - 1.0).abs());
        let axis0 = 0.5 * (2.0 * a_xy[i]).atan2(a_xx[i] - a_yy[i]);
        let axis1 = 0.5 * (2.0 * b_xy[i]).atan2(b_xx[i] - b_yy[i]);
        // Principal axes are defined modulo π.
        let d = (axis1 - axis0 - angle).rem_euclid(std::f64::consts::PI);
        worst_axis = worst_axis.max(d.min(std::f64::consts::PI - d));
    }
    Ok(vec![
        Check::at_most(
            "spinning.max_relative_change_of_stress_norm",
            worst_norm,
            1e-3,
        )
        .with_note(format!("over {:.3} rad of rotation", angle)),
        Check::at_most("spinning.max_principal_axis_lag", worst_axis, 1e-3)
            .with_note("radians, principal axis against the body's rotation"),
    ])
}

/// Fragment statistics of a tensile-rod run against Grady-Kipp.
#[derive(Clone, Debug, PartialEq)]
pub struct RodFragments {
    /// Fragments holding ≥ 1 % of the rod's mass, minus one.
    pub breaks: usize,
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
    let rec = Record {
        dir: run_dir,
        summary: read_summary(run_dir)?,
    };
    let validation = rec.spec("/validation")?.clone();
    rod_fragment_stats(&rec, &validation)
}

fn rod_fragment_stats(rec: &Record, validation: &Value) -> Result<RodFragments, AcceptanceError> {
    let file = rec
        .summary
        .extra
        .get("fragments")
        .and_then(Value::as_str)
        .ok_or_else(|| rec.missing("a fragments file in the summary"))?
        .to_string();
    let table = read_time_series_csv(rec.dir.join(file))?;
    let masses = rec.column(&table, "mass")?.to_vec();
    let xmin = rec.column(&table, "xmin")?.to_vec();
    let xmax = rec.column(&table, "xmax")?.to_vec();
    let total: f64 = masses.iter().sum();
    let big: Vec<usize> = (0..masses.len())
        .filter(|&i| masses[i] >= 0.01 * total)
        .collect();
    let mean_length = big.iter().map(|&i| xmax[i] - xmin[i]).sum::<f64>() / big.len().max(1) as f64;
    let m = rec.material_of_body(0)?;
    let g = |p: &str| {
        m.pointer(p)
            .and_then(Value::as_f64)
            .ok_or_else(|| rec.missing(format!("material {p}")))
    };
    let (rho0, c0, g0) = (g("/eos/rho0")?, g("/eos/c0")?, g("/strength/g0")?);
    let c_l = crate::grady_kipp::longitudinal_speed(rho0 * c0 * c0, g0, rho0);
    let (k, wm) = (
        rec.spec_f64("/damage/weibull_k")?,
        rec.spec_f64("/damage/weibull_m")?,
    );
    let v0 = rec.spec_f64("/loading/v0")?;
    let rod_length =
        num(validation, "rod_length").ok_or_else(|| rec.missing("validation.rod_length"))?;
    let rate = crate::grady_kipp::rod_strain_rate(v0, rod_length);
    let expected_size = crate::grady_kipp::grady_kipp_fragment_size(c_l, k, wm, rate);
    Ok(RodFragments {
        breaks: big.len().saturating_sub(1),
        mean_length,
        expected_size,
        expected_breaks: crate::grady_kipp::expected_breaks(rod_length, expected_size),
        masses,
    })
}

/// Weibull statistics of a run's seeded flaws (flaws.csv): the count-law deviation
/// (Benz-Asphaug sequence: exact to rounding), the chi-square p-value of the
/// flaws-per-node histogram against random assignment stopped at full coverage, and
/// the total against the coupon-collector expectation N·H_N.
pub fn flaw_statistics(run_dir: &Path) -> Result<(f64, f64, f64, f64), AcceptanceError> {
    let rec = Record {
        dir: run_dir,
        summary: read_summary(run_dir)?,
    };
    let table = read_time_series_csv(run_dir.join("flaws.csv"))?;
    let node = rec.column(&table, "node")?;
    let thresholds = rec.column(&table, "threshold")?;
    let volume = rec
        .summary
        .extra
        .get("flaw_volume")
        .and_then(Value::as_f64)
        .ok_or_else(|| rec.missing("flaw_volume"))?;
    let (k, m) = (
        rec.spec_f64("/damage/weibull_k")?,
        rec.spec_f64("/damage/weibull_m")?,
    );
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

fn tensile_rod(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let f = rod_fragment_stats(rec, validation)?;
    let (deviation, p, total, coupon) = flaw_statistics(rec.dir)?;
    Ok(vec![
        Check::within_absolute("rod.breaks", f.breaks as f64, f.expected_breaks, 1.5)
            .with_note("fragments ≥ 1 % of the rod's mass, minus one, against L_rod/L_GK - 1"),
        Check::within_relative(
            "rod.mean_fragment_length",
            f.mean_length,
            f.expected_size,
            0.5,
        )
        .with_note("mean axial extent (m) against the Grady-Kipp size"),
        Check::at_most("weibull.count_law_max_deviation", deviation, 1.0)
            .with_note("max |j - kVε_j^m| over sorted thresholds"),
        Check::at_least("weibull.flaws_per_node_chi2_p", p, 0.01)
            .with_note("against random assignment stopped at full coverage"),
        Check::within_relative("weibull.total_flaws", total, coupon, 0.1)
            .with_note("against N·H_N"),
    ])
}

/// The exact Riemann solution the Sod check compares with, at the time of the run's
/// last snapshot: `(t, states at xs)`. Built from the record exactly as the L1 check
/// builds it (bodies 0 and 1 as the left and right states, body 0's γ, the
/// `validation.diaphragm` position).
pub fn sod_reference_profile(
    run_dir: &Path,
    xs: &[f64],
) -> Result<(f64, Vec<GasState>), AcceptanceError> {
    let rec = Record {
        dir: run_dir,
        summary: read_summary(run_dir)?,
    };
    let validation = rec.spec("/validation")?.clone();
    let gamma = rec
        .material_of_body(0)?
        .pointer("/eos/gamma")
        .and_then(Value::as_f64)
        .ok_or_else(|| rec.missing("an ideal-gas γ for body 0"))?;
    let state = |b: usize| -> Result<GasState, AcceptanceError> {
        Ok(GasState::new(
            rec.spec_f64(&format!("/bodies/{b}/density"))?,
            0.0,
            rec.spec_f64(&format!("/bodies/{b}/pressure"))?,
        ))
    };
    let (left, right) = (state(0)?, state(1)?);
    let x0 = num(&validation, "diaphragm").ok_or_else(|| rec.missing("validation.diaphragm"))?;
    let t = rec
        .summary
        .snapshots
        .last()
        .ok_or_else(|| rec.missing("snapshots"))?
        .time;
    Ok((
        t,
        xs.iter()
            .map(|&x| sample(left, right, gamma, x0, t, x))
            .collect(),
    ))
}

/// The Rankine-Hugoniot piston solution the front checks compare with, at the time
/// of the run's last snapshot: `(t, solution)`; sample it with
/// [`crate::PistonSolution::sample`].
pub fn piston_reference(
    run_dir: &Path,
) -> Result<(f64, crate::piston::PistonSolution), AcceptanceError> {
    let rec = Record {
        dir: run_dir,
        summary: read_summary(run_dir)?,
    };
    let validation = rec.spec("/validation")?.clone();
    let problem = piston_problem(&rec, &validation)?;
    let solution = problem
        .solve()
        .map_err(|e| rec.missing(format!("a Rankine-Hugoniot solution: {e:?}")))?;
    let t = rec
        .summary
        .snapshots
        .last()
        .ok_or_else(|| rec.missing("snapshots"))?
        .time;
    Ok((t, solution))
}
