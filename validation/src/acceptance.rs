//! Acceptance checks of each verification case, computed from a run's record (its
//! summary, snapshots and histories) against the references of this crate.
//!
//! The case file's `[validation]` table names the reference (`kind`) and its
//! parameters; material parameters are read from the record's `materials`.

use crate::check::{Check, CheckKind};
use crate::metrics::{front_position, l1_error, period_from_all_crossings};
use crate::piston::{MieGruneisen, PistonProblem};
use crate::plate::plate_period;
use crate::record::{
    RecordError, RunSummary, Snapshot, SnapshotReader, read_csv_snapshot, read_summary,
    read_time_series_csv,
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
    read_snapshot: SnapshotReader<'a>,
}

impl<'a> Record<'a> {
    /// The record of `dir`, verified against its manifest before any file is read.
    fn open(dir: &'a Path, read_snapshot: SnapshotReader<'a>) -> Result<Self, RecordError> {
        let summary = read_summary(dir)?;
        crate::manifest::verify_record(dir, &summary)?;
        Ok(Record {
            dir,
            summary,
            read_snapshot,
        })
    }

    /// The fragment table of the run's last snapshot.
    fn fragments(&self) -> Result<Snapshot, AcceptanceError> {
        let file = self
            .summary
            .extra
            .get("fragments")
            .and_then(Value::as_str)
            .ok_or_else(|| self.missing("a fragments file in the summary"))?;
        Ok(read_time_series_csv(self.dir.join(file))?)
    }

    /// The run's base lattice spacing (m).
    fn spacing(&self) -> Result<f64, AcceptanceError> {
        self.summary
            .extra
            .get("spacing")
            .and_then(Value::as_f64)
            .ok_or_else(|| self.missing("spacing"))
    }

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
        Ok((s.time, (self.read_snapshot)(self.dir, s)?))
    }

    /// The smallest value of each of `columns` over every snapshot (no node through a
    /// wall or across the axis at any time, not only at the end).
    fn minima_over_snapshots<const N: usize>(
        &self,
        columns: [&str; N],
    ) -> Result<[f64; N], AcceptanceError> {
        let mut minima = [f64::INFINITY; N];
        for k in 0..self.summary.snapshots.len() {
            let (_, snap) = self.snapshot(k)?;
            for (m, name) in minima.iter_mut().zip(columns) {
                *m = self.column(&snap, name)?.iter().cloned().fold(*m, f64::min);
            }
        }
        Ok(minima)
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
    analyse_with(run_dir, &read_csv_snapshot)
}

/// [`analyse`], reading the snapshots with `read_snapshot` (the program passes one
/// that reads a snapshot's Parquet table when the run wrote it).
pub fn analyse_with(
    run_dir: &Path,
    read_snapshot: SnapshotReader,
) -> Result<Vec<Check>, AcceptanceError> {
    let rec = Record::open(run_dir, read_snapshot)?;
    let Ok(validation) = rec.spec("/validation").cloned() else {
        return Ok(Vec::new());
    };
    let mut checks = Vec::new();
    if rec.summary.extra.get("outcome").and_then(Value::as_str) == Some("failed") {
        checks.push(
            Check::at_least("run.reached_end_time", 0.0, 1.0)
                .bound()
                .with_note("the stability monitor stopped the run"),
        );
        return Ok(checks);
    }
    match validation.get("kind").and_then(Value::as_str) {
        Some("sod") => checks.extend(sod(&rec, &validation)?),
        Some("piston") => checks.extend(piston(&rec, &validation)?),
        Some("plate") => checks.extend(plate(&rec, &validation)?),
        Some("cylinder_breathing") => checks.extend(cylinder_breathing(&rec, &validation)?),
        Some("spinning") => checks.extend(spinning(&rec, &validation)?),
        Some("tensile_rod") => checks.extend(tensile_rod(&rec, &validation)?),
        Some("flyer_plate") => checks.extend(flyer_plate(&rec, &validation)?),
        Some("tensile_disk") => checks.extend(tensile_disk(&rec, &validation)?),
        Some("noh") => checks.extend(noh(&rec, &validation)?),
        Some("taylor_anvil") => checks.extend(taylor_anvil(&rec, &validation)?),
        Some("expanding_tube") => checks.extend(expanding_tube(&rec, &validation)?),
        Some("clumping") => checks.extend(clumping(&rec, &validation)?),
        Some("robustness") => checks.extend(robustness(&rec, &validation)?),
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
                .bound()
                .with_note("|E(t) - E(0) - W_boundary| / E_scale")
                .with_reason("the budget closes exactly in continuous time: the bound caps the time integration's error (level and measured value in the case file)"),
        );
    }
    if let Some(open) = validation.get("open").and_then(Value::as_object) {
        for (name, why) in open {
            let Some(c) = checks.iter_mut().find(|c| &c.name == name) else {
                return Err(rec.missing(format!(
                    "the check `{name}` that validation.open names (this run has {})",
                    checks
                        .iter()
                        .map(|c| c.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            };
            open_gate(c, why.as_str().unwrap_or(""));
        }
    }
    Ok(checks)
}

/// Turns a gate the case file declares open (a known failure under study, with its
/// reason) into a figure: it no longer fails the run, and its note says what the gate
/// would have said, so the open gate is shown with its numbers, never counted passed.
fn open_gate(c: &mut Check, why: &str) {
    let verdict = if c.passed { "would pass" } else { "would FAIL" };
    c.note = format!(
        "open gate: {why}. {} (the gate's tolerance: {})",
        c.note, c.reason
    );
    c.reason = format!("OPEN GATE, {verdict} within its tolerance {}", c.tolerance);
    c.kind = CheckKind::Report;
    c.passed = true;
}

/// Sod: L1 density error against the exact Riemann solution (Toro 2009, ch. 4).
pub fn sod_l1_error(run_dir: &Path) -> Result<f64, AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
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
            .with_note("mean |ρ - ρ_exact| over the window (kg/m³)")
            .with_reason("regression bound on one run: measured 6.7e-3 / 3.5e-3 / 1.8e-3 at nx = 400 / 800 / 1600, order 0.95 (the order is gated in tests/verification.rs)"),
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
    let reason = "measured discretisation error at nx = 500 / 1000 / 2000: precursor +1.6 / +0.75 / +0.38 % (order 1.1), plastic shock -0.87 / -0.55 / -0.29 %; the tolerance covers the coarsest rung";
    Ok(vec![
        Check::within_relative("piston.precursor_position", precursor, precursor_ref, tol)
            .with_note(format!(
                "elastic precursor (m) at t = {t:.3e} s, Rankine-Hugoniot speed {:.1} m/s",
                solution.precursor_speed
            ))
            .with_reason(reason),
        Check::within_relative("piston.plastic_shock_position", plastic, plastic_ref, tol)
            .with_note(format!(
                "plastic shock (m), Rankine-Hugoniot speed {:.1} m/s",
                solution.plastic_shock_speed
            ))
            .with_reason(reason),
    ])
}

/// The plate's tip period (s) in a run and the thin-plate period it is compared with.
pub fn plate_periods(run_dir: &Path) -> Result<(f64, f64), AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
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
    let spacing = rec.spacing()?;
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
        .with_note("tip period (s) of one run against thin-plate theory (Gray et al. 2001); the error is O(dx/H)")
        .with_reason("one run's O(h/H) free-surface error: +13.7 % at 10 across, order ~1 over 7 / 10 / 14 across; the ladder's dx → 0 limit (+3.2 %) is gated at 5 % in tests/verification.rs"),
        Check::at_least(
            "plate.min_pair_distance_over_spacing",
            min_pair / spacing,
            0.5,
        )
            .bound()
        .with_note("tensile clumping monitor"),
    ])
}

/// The breathing cylinder's measured period (s) and the Bessel-root reference.
pub fn cylinder_periods(run_dir: &Path) -> Result<(f64, f64), AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let validation = rec.spec("/validation")?.clone();
    cylinder_period_pair(&rec, &validation)
}

fn cylinder_period_pair(rec: &Record, validation: &Value) -> Result<(f64, f64), AcceptanceError> {
    let m = rec.material_of_body(0)?;
    let get = |p: &str| {
        m.pointer(p)
            .and_then(Value::as_f64)
            .ok_or_else(|| rec.missing(format!("material{p}")))
    };
    let (bulk, rho, shear) = (
        get("/eos/bulk_modulus")?,
        get("/eos/rho0")?,
        get("/strength/shear_modulus")?,
    );
    let radius = num(validation, "radius").ok_or_else(|| rec.missing("validation.radius"))?;
    let reference = crate::cylinder::breathing_mode_period(bulk, shear, rho, radius);
    let probe = validation
        .get("probe")
        .and_then(Value::as_str)
        .ok_or_else(|| rec.missing("validation.probe"))?;
    let h = rec.history()?;
    let t = rec.column(&h, "time")?;
    let vr = rec.column(&h, &format!("{probe}_vx"))?;
    let period = period_from_all_crossings(t, vr).unwrap_or(f64::NAN);
    Ok((period, reference))
}

fn cylinder_breathing(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let (period, reference) = cylinder_period_pair(rec, validation)?;
    let [min_r] = rec.minima_over_snapshots(["x"])?;
    Ok(vec![
        Check::within_relative(
            "cylinder.period",
            period,
            reference,
            num(validation, "period_tolerance").unwrap_or(0.03),
        )
        .with_note("surface radial-velocity period (s) against the root of x J0 = (1-2ν)/(1-ν) J1")
        .with_reason("measured discretisation error -0.33 / -0.21 / -0.16 % at 10 / 20 / 40 across; no basis yet for the margin above it"),
        Check::at_least("cylinder.min_radius", min_r, 0.0)
            .bound()
            .with_note("smallest r (m) of any node in any snapshot"),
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
        .with_note(format!("over {:.3} rad of rotation", angle))
        .with_reason("no measured basis yet for 1e-3: exact rotation keeps |S| (Jaumann rate), measured 2e-10 at the quick tier"),
        Check::at_most("spinning.max_principal_axis_lag", worst_axis, 1e-3)
            .with_note("radians, principal axis against the body's rotation")
            .with_reason("no measured basis yet for 1e-3 rad: exact rotation turns the axes with the body, measured 2e-7 rad at the quick tier"),
    ])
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
    let validation = rec.spec("/validation")?.clone();
    rod_fragment_stats(&rec, &validation)
}

fn rod_fragment_stats(rec: &Record, validation: &Value) -> Result<RodFragments, AcceptanceError> {
    let table = rec.fragments()?;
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
        pieces: big.len(),
        length_over_pieces: rod_length / big.len().max(1) as f64,
        area_size: (rod_length * rec.spec_f64("/resolution/height")? / big.len().max(1) as f64)
            .sqrt(),
        mean_length,
        expected_size,
        expected_breaks: crate::grady_kipp::expected_breaks(rod_length, expected_size),
        masses,
    })
}

/// A run's flaws.csv with the flaw volume (m³) and the Weibull k, m it was seeded with.
fn flaw_table(rec: &Record) -> Result<(Snapshot, f64, f64, f64), AcceptanceError> {
    let table = read_time_series_csv(rec.dir.join("flaws.csv"))?;
    let volume = rec
        .summary
        .extra
        .get("flaw_volume")
        .and_then(Value::as_f64)
        .ok_or_else(|| rec.missing("flaw_volume"))?;
    Ok((
        table,
        volume,
        rec.spec_f64("/damage/weibull_k")?,
        rec.spec_f64("/damage/weibull_m")?,
    ))
}

/// Weibull statistics of a run's seeded flaws (flaws.csv): the count-law deviation
/// (Benz-Asphaug sequence: exact to rounding), the chi-square p-value of the
/// flaws-per-node histogram against random assignment stopped at full coverage, and
/// the total against the coupon-collector expectation N·H_N.
pub fn flaw_statistics(run_dir: &Path) -> Result<(f64, f64, f64, f64), AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let (table, volume, k, m) = flaw_table(&rec)?;
    let node = rec.column(&table, "node")?;
    let thresholds = rec.column(&table, "threshold")?;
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
    let thresholds = rec.column(&table, "threshold")?;
    let n_f = rec.spec_f64("/damage/flaws_per_node")?;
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
    let table = read_time_series_csv(rec.dir.join("flaws.csv"))?;
    let nodes = rec.column(&table, "node")?;
    let thresholds = rec.column(&table, "threshold")?;
    let weakest = crate::weibull::weakest_flaw_per_node(nodes, thresholds);
    let mut all: Vec<f64> = weakest.values().copied().collect();
    if all.is_empty() {
        return Ok(None);
    }
    all.sort_by(f64::total_cmp);
    let median = all[all.len() / 2];
    let (_, snap) = rec.snapshot(0)?;
    let failed = crate::weibull::weakest_flaws_of_failed(
        rec.column(&snap, "id")?,
        rec.column(&snap, "damage")?,
        &weakest,
    );
    if failed.is_empty() {
        return Ok(None);
    }
    let below = failed.iter().filter(|&&t| t < median).count();
    Ok(Some((below as f64 / failed.len() as f64, failed.len())))
}

fn tensile_rod(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let f = rod_fragment_stats(rec, validation)?;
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
    if rec.spec("/damage/seeding")?.as_str() == Some("node_local") {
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

/// The exact Riemann solution the Sod check compares with, at the time of the run's
/// last snapshot: `(t, states at xs)`. Built from the record exactly as the L1 check
/// builds it (bodies 0 and 1 as the left and right states, body 0's γ, the
/// `validation.diaphragm` position).
pub fn sod_reference_profile(
    run_dir: &Path,
    xs: &[f64],
) -> Result<(f64, Vec<GasState>), AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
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
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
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

/// Extent along x (m) of body `body`'s shape: a line's [min, max] or a rectangle's x.
fn body_x_extent(rec: &Record, body: usize) -> Result<(f64, f64), AcceptanceError> {
    let shape = rec.spec(&format!("/bodies/{body}/shape"))?;
    let x = |k: &str| {
        shape
            .get(k)
            .and_then(|v| v.as_f64().or_else(|| v.get(0).and_then(Value::as_f64)))
            .ok_or_else(|| rec.missing(format!("bodies.{body}.shape.{k} of a line or rectangle")))
    };
    Ok((x("min")?, x("max")?))
}

/// A VISAR trace `visar_<probe>.csv` of the run: (times, velocities).
fn visar_trace(rec: &Record, probe: &str) -> Result<(Vec<f64>, Vec<f64>), AcceptanceError> {
    let table = read_time_series_csv(rec.dir.join(format!("visar_{probe}.csv")))?;
    Ok((
        rec.column(&table, "time")?.to_vec(),
        rec.column(&table, "velocity")?.to_vec(),
    ))
}

/// The flyer-plate references of a run and what its VISAR trace shows.
#[derive(Clone, Debug, PartialEq)]
pub struct FlyerPlate {
    /// Impact speed (m/s): flyer (body 0) minus target (body 1) velocity.
    pub impact_velocity: f64,
    /// Longitudinal speed c_l (m/s) of the target at ρ0, G0.
    pub c_l: f64,
    /// σ_HEL (Pa) of the target from its G0, Y0.
    pub hel_stress: f64,
    /// Precursor free-surface velocity 2 u_HEL (m/s).
    pub precursor_reference: f64,
    /// Precursor arrival d_t/c_l (s).
    pub arrival_reference: f64,
    /// Plateau reference v (m/s).
    pub plateau_reference: f64,
    /// First time the trace reaches u_HEL, half the precursor (s).
    pub arrival: f64,
    /// Mean trace over the precursor window (m/s).
    pub precursor: f64,
    /// Mean trace over the plateau window (m/s).
    pub plateau: f64,
    /// Peak shock stress ρ0 U_s u_p (Pa), U_s = C0 + S1 u_p, u_p = v/2.
    pub peak_stress: f64,
    /// The pull-back after the plateau, if the trace releases.
    pub pull_back: Option<crate::flyer::PullBack>,
    /// ½ ρ0 C0 Δu_fs (Pa).
    pub spall_strength: f64,
    /// Plastic wave arrival at the free surface d_t/U_s (s).
    pub plastic_arrival: f64,
    /// Pulse length d_f/U_s + d_f/c_l (s): the plateau lasts this long before release.
    pub pulse: f64,
}

impl FlyerPlate {
    /// The idealised two-wave free-surface trace on `times`, up to the release: 0, then
    /// 2 u_HEL from d_t/c_l, then the plateau from d_t/U_s until the flyer's elastic
    /// release reaches the free surface, d_f/U_s + d_f/c_l + d_t/c_l (the release and the
    /// spall after it are not part of the idealisation; the trace stops there).
    pub fn idealised_trace(&self, times: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let end = self.pulse + self.arrival_reference;
        times
            .iter()
            .take_while(|&&t| t <= end)
            .map(|&t| {
                let v = if t < self.arrival_reference {
                    0.0
                } else if t < self.plastic_arrival {
                    self.precursor_reference
                } else {
                    self.plateau_reference
                };
                (t, v)
            })
            .unzip()
    }

    /// The simulated trace against [`FlyerPlate::idealised_trace`] with the VISAR trace
    /// metric (shift within ±5 % of the arrival, arrival at half the precursor's share).
    pub fn compare_with_idealised(
        &self,
        times: &[f64],
        velocities: &[f64],
    ) -> Option<crate::visar::TraceComparison> {
        let (rt, rv) = self.idealised_trace(times);
        let window = 0.05 * self.arrival_reference;
        crate::visar::compare_traces(
            (times, velocities),
            (&rt, &rv),
            (-window, window),
            0.5 * self.precursor_reference / self.plateau_reference,
        )
    }
}

/// The flyer plate's VISAR trace (times, velocities) of the run in `run_dir`.
pub fn flyer_plate_trace(run_dir: &Path) -> Result<(Vec<f64>, Vec<f64>), AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let probe = rec
        .spec("/validation/probe")?
        .as_str()
        .ok_or_else(|| rec.missing("validation.probe"))?
        .to_string();
    visar_trace(&rec, &probe)
}

/// The flyer-plate references and measurements of the run in `run_dir`.
pub fn flyer_plate_analysis(run_dir: &Path) -> Result<FlyerPlate, AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let validation = rec.spec("/validation")?.clone();
    flyer_analysis(&rec, &validation)
}

fn flyer_analysis(rec: &Record, validation: &Value) -> Result<FlyerPlate, AcceptanceError> {
    use crate::flyer::*;
    let velocity = |b: usize| {
        rec.spec(&format!("/bodies/{b}/velocity/0"))
            .ok()
            .and_then(Value::as_f64)
            .unwrap_or(0.0)
    };
    let impact_velocity = velocity(0) - velocity(1);
    let (f0, f1) = body_x_extent(rec, 0)?;
    let (t0, t1) = body_x_extent(rec, 1)?;
    let (flyer, target) = (f1 - f0, t1 - t0);
    let m = rec.material_of_body(1)?;
    let g = |p: &str| m.pointer(p).and_then(Value::as_f64);
    let need =
        |v: Option<f64>, what: &str| v.ok_or_else(|| rec.missing(format!("material {what}")));
    let rho0 = need(g("/eos/rho0"), "rho0")?;
    let c0 = need(g("/eos/c0"), "c0")?;
    let s1 = need(g("/eos/s1"), "s1")?;
    let shear = need(g("/strength/g0").or(g("/strength/shear_modulus")), "g0")?;
    let yield_stress = need(g("/strength/y0").or(g("/strength/yield_stress")), "y0")?;
    let bulk = rho0 * c0 * c0;
    let c_l = crate::grady_kipp::longitudinal_speed(bulk, shear, rho0);
    let hel = hel_stress(bulk, shear, yield_stress);
    let u_hel = hel_particle_velocity(hel, rho0, c_l);
    let precursor_reference = precursor_free_surface_velocity(u_hel);
    let arrival_reference = precursor_arrival_time(target, c_l);
    let plateau_reference = symmetric_free_surface_plateau(impact_velocity);
    let u_p = symmetric_particle_velocity(impact_velocity);
    let u_s = shock_speed(c0, s1, u_p);
    let probe = validation
        .get("probe")
        .and_then(Value::as_str)
        .ok_or_else(|| rec.missing("validation.probe"))?;
    let (t, v) = visar_trace(rec, probe)?;
    let arrival = first_crossing_or_nan(&t, &v, u_hel);
    // Windows from the references: the precursor between its arrival and the plastic
    // wave's (d_t/U_s); the plateau over the pulse, τ = d_f/U_s + d_f/c_l long.
    let plastic = target / u_s;
    let gap = plastic - arrival_reference;
    let precursor = crate::visar::window_mean(
        &t,
        &v,
        arrival_reference + 0.2 * gap,
        arrival_reference + 0.35 * gap,
    )
    .unwrap_or(f64::NAN);
    let tau = flyer / u_s + flyer / c_l;
    let window = (plastic + 0.2 * tau, plastic + 0.6 * tau);
    let plateau = crate::visar::window_mean(&t, &v, window.0, window.1).unwrap_or(f64::NAN);
    let pull_back = pull_back(&t, &v, window);
    let spall_strength = pull_back.map_or(f64::NAN, |p| spall_strength(rho0, c0, p.depth));
    Ok(FlyerPlate {
        impact_velocity,
        c_l,
        hel_stress: hel,
        precursor_reference,
        arrival_reference,
        plateau_reference,
        arrival,
        precursor,
        plateau,
        peak_stress: rho0 * u_s * u_p,
        pull_back,
        spall_strength,
        plastic_arrival: plastic,
        pulse: tau,
    })
}

fn first_crossing_or_nan(t: &[f64], v: &[f64], level: f64) -> f64 {
    crate::visar::first_crossing(t, v, level).unwrap_or(f64::NAN)
}

fn flyer_plate(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let f = flyer_analysis(rec, validation)?;
    let tol = |k: &str, d: f64| num(validation, k).unwrap_or(d);
    let mut checks = vec![
        Check::within_relative(
            "flyer.precursor_arrival",
            f.arrival,
            f.arrival_reference,
            tol("arrival_tolerance", 0.02),
        )
        .with_note(format!(
            "time (s) the free surface reaches u_HEL against d_t/c_l, c_l = {:.1} m/s",
            f.c_l
        ))
        .with_reason("the smeared front arrives O(dx) early: 1-D 4.2 / 2.3 / 1.4 % at nx = 300 / 600 / 1200, the 2-D strip 3.2 % at 600; the case file's tier sets the tolerance for its nx"),
        Check::within_relative(
            "flyer.precursor_velocity",
            f.precursor,
            f.precursor_reference,
            tol("precursor_tolerance", 0.1),
        )
        .with_note(format!(
            "free-surface velocity (m/s) behind the precursor against 2 u_HEL, σ_HEL = {:.4} GPa",
            f.hel_stress * 1e-9
        ))
        .with_reason("no measured basis yet: the window reads +11 % at nx = 300 (the plastic wave's foot lifts it), +1 % at 600"),
        Check::within_relative(
            "flyer.plateau_velocity",
            f.plateau,
            f.plateau_reference,
            tol("plateau_tolerance", 0.03),
        )
        .with_note("free-surface plateau (m/s) against the impact speed (symmetric impact)")
        .with_reason("no measured basis yet: measured -1.7 % at both quick tiers, no ladder"),
    ];
    let damage_on = rec
        .spec("/physics/packages")?
        .as_array()
        .is_some_and(|p| p.iter().any(|x| x == "tensile_damage"));
    if damage_on {
        let (depth, rebound) = f
            .pull_back
            .map_or((f64::NAN, f64::NAN), |p| (p.depth, p.rebound));
        checks.push(
            Check::at_least("flyer.spall_rebound", rebound, 0.1 * depth)
            .bound().with_note(format!(
                "rise (m/s) after the pull-back's minimum, the spall signal: at least 10 % of the pull-back {depth:.1} m/s"
            )),
        );
        checks.push(
            Check::report("flyer.spall_strength", f.spall_strength, f.peak_stress).with_note(
                "½ ρ0 C0 Δu_fs (Pa, Novikov et al. 1966), beside the peak shock stress ρ0 U_s u_p; no measured 304 spall strength is in the data yet, so a figure, not a gate",
            ),
        );
    }
    Ok(checks)
}

/// Octant statistics and fragments of a tensile-disk run's last snapshot.
#[derive(Clone, Debug, PartialEq)]
pub struct DiskFragments {
    /// Fragments (by centre of mass) below and above the diagonal; one within half a
    /// spacing of it counts half in each.
    pub octant_counts: (f64, f64),
    /// Mass-weighted mean radial velocity (m/s) of all material below and above.
    pub octant_radial_velocity: (f64, f64),
    /// Standard error (m/s) of their difference, from the scatter of the mean radial
    /// velocities of equal angular sectors (four to an octant) about their octant's mean.
    pub radial_velocity_noise: f64,
    /// Masses of all fragments (kg per unit depth), heaviest first.
    pub masses: Vec<f64>,
    /// Fragments holding ≥ 1 % of the quadrant's mass.
    pub large_fragments: usize,
    /// Mean mass of those (kg/m).
    pub mean_mass: f64,
    /// Areal strain rate 2 v0/R (1/s).
    pub strain_rate: f64,
    /// Grady-Kipp size L at that rate (m).
    pub expected_size: f64,
    /// ρ0 L² (kg/m): the expected fragment mass per unit depth.
    pub expected_mass: f64,
    /// Quadrant area / L²: the expected number of fragments.
    pub expected_count: f64,
    /// Which way the cracks run through the failed nodes of the last snapshot, at
    /// their initial positions.
    pub cracks: crate::cracks::CrackOrientation,
}

/// Fragments and octant statistics of the tensile-disk run in `run_dir`.
pub fn disk_fragments(run_dir: &Path) -> Result<DiskFragments, AcceptanceError> {
    disk_fragments_with(run_dir, &read_csv_snapshot)
}

/// [`disk_fragments`], reading the snapshots with `read_snapshot`.
pub fn disk_fragments_with(
    run_dir: &Path,
    read_snapshot: SnapshotReader,
) -> Result<DiskFragments, AcceptanceError> {
    let rec = Record::open(run_dir, read_snapshot)?;
    let validation = rec.spec("/validation")?.clone();
    if validation.get("kind").and_then(Value::as_str) != Some("tensile_disk") {
        return Err(rec.missing("a tensile_disk validation block"));
    }
    disk_stats(&rec, &validation)
}

fn disk_stats(rec: &Record, validation: &Value) -> Result<DiskFragments, AcceptanceError> {
    let table = rec.fragments()?;
    let masses = rec.column(&table, "mass")?.to_vec();
    let (fx, fy) = (rec.column(&table, "x")?, rec.column(&table, "y")?);
    let spacing = rec.spacing()?;
    let mut counts = (0.0, 0.0);
    for i in 0..masses.len() {
        // Within half a spacing of the diagonal counts as on it.
        let d = fy[i] - fx[i];
        if d.abs() < 0.5 * spacing * std::f64::consts::SQRT_2 {
            counts.0 += 0.5;
            counts.1 += 0.5;
        } else if d < 0.0 {
            counts.0 += 1.0;
        } else {
            counts.1 += 1.0;
        }
    }
    let (_, snap) = rec.snapshot(0)?;
    let x = rec.column(&snap, "x")?;
    let y = rec.column(&snap, "y")?;
    let vx = rec.column(&snap, "vx")?;
    let vy = rec.column(&snap, "vy")?;
    let mass = rec.column(&snap, "mass")?;
    let radius = num(validation, "radius").ok_or_else(|| rec.missing("validation.radius"))?;
    let n = x.len();
    let r: Vec<f64> = (0..n).map(|i| x[i].hypot(y[i])).collect();
    let vr: Vec<f64> = (0..n)
        .map(|i| {
            if r[i] > 0.0 {
                (vx[i] * x[i] + vy[i] * y[i]) / r[i]
            } else {
                0.0
            }
        })
        .collect();
    // Noise from the scatter between equal angular sectors, SECTORS_PER_OCTANT to an
    // octant: fragments make neighbouring nodes' velocities move together, so a
    // per-node standard error would count one fragment's motion hundreds of times.
    // Every sector has the same radial extent, so the r-dependence of v_r is common.
    const SECTORS_PER_OCTANT: usize = 4;
    let ns = 2 * SECTORS_PER_OCTANT;
    let (mut sm, mut smv) = (vec![0.0; ns], vec![0.0; ns]);
    for i in 0..n {
        let angle = y[i].atan2(x[i]).clamp(0.0, std::f64::consts::FRAC_PI_2);
        let s = ((angle / std::f64::consts::FRAC_PI_2 * ns as f64) as usize).min(ns - 1);
        sm[s] += mass[i];
        smv[s] += mass[i] * vr[i];
    }
    let sector_mean: Vec<f64> = (0..ns).map(|s| smv[s] / sm[s]).collect();
    let octant = |half: &[f64], masses: &[f64]| {
        let m: f64 = masses.iter().sum();
        let mean = half.iter().zip(masses).map(|(v, w)| v * w).sum::<f64>() / m;
        let squares = half.iter().map(|v| (v - mean).powi(2)).sum::<f64>();
        (mean, squares)
    };
    // Sector 0 touches y = 0 (below the diagonal), sector ns - 1 touches x = 0.
    let below = octant(
        &sector_mean[..SECTORS_PER_OCTANT],
        &sm[..SECTORS_PER_OCTANT],
    );
    let above = octant(
        &sector_mean[SECTORS_PER_OCTANT..],
        &sm[SECTORS_PER_OCTANT..],
    );
    // Pooled sector variance (2K - 2 degrees of freedom); the difference of two means
    // of K sectors each has variance 2 s² / K.
    let k = SECTORS_PER_OCTANT as f64;
    let pooled = (below.1 + above.1) / (2.0 * k - 2.0);
    let noise = (2.0 * pooled / k).sqrt();
    let total: f64 = masses.iter().sum();
    let large: Vec<f64> = masses
        .iter()
        .cloned()
        .filter(|&m| m >= 0.01 * total)
        .collect();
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
    let cracks = disk_cracks(rec, &snap, spacing)?;
    let v0 = rec.spec_f64("/loading/v0")?;
    // A uniformly expanding disk, v_r = v0 r/R: dA/A dt = 2 v0/R.
    let strain_rate = 2.0 * v0 / radius;
    let size = crate::grady_kipp::grady_kipp_fragment_size(c_l, k, wm, strain_rate);
    Ok(DiskFragments {
        octant_counts: counts,
        octant_radial_velocity: (below.0, above.0),
        radial_velocity_noise: noise,
        large_fragments: large.len(),
        mean_mass: large.iter().sum::<f64>() / large.len().max(1) as f64,
        masses,
        strain_rate,
        expected_size: size,
        expected_mass: rho0 * size * size,
        expected_count: 0.25 * std::f64::consts::PI * radius * radius / (size * size),
        cracks,
    })
}

/// The crack orientation of the disk: the nodes failed (D = 1) in the last snapshot
/// `last`, placed at their positions in the first, neighbourhoods of two spacings
/// (the nearest two rings of lattice neighbours), radii from the disk's centre.
fn disk_cracks(
    rec: &Record,
    last: &Snapshot,
    spacing: f64,
) -> Result<crate::cracks::CrackOrientation, AcceptanceError> {
    let first = rec
        .snapshot(rec.summary.snapshots.len().saturating_sub(1))?
        .1;
    let (x, y, ids) = (
        rec.column(&first, "x")?,
        rec.column(&first, "y")?,
        rec.column(&first, "id")?,
    );
    let failed =
        crate::cracks::failed_by_id(ids, rec.column(last, "id")?, rec.column(last, "damage")?);
    Ok(crate::cracks::crack_orientation(
        x,
        y,
        &failed,
        (0.0, 0.0),
        crate::cracks::NEIGHBOURHOOD_SPACINGS * spacing,
    ))
}

fn tensile_disk(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let d = disk_stats(rec, validation)?;
    // No particle past either mirror, in any snapshot.
    let mut lowest = f64::INFINITY;
    for s in &rec.summary.snapshots {
        let snap = (rec.read_snapshot)(rec.dir, s)?;
        for c in ["x", "y"] {
            lowest = rec.column(&snap, c)?.iter().cloned().fold(lowest, f64::min);
        }
    }
    let (n0, n1) = d.octant_counts;
    let (v0, v1) = d.octant_radial_velocity;
    let mut checks = vec![
        Check::at_least("disk.min_coordinate", lowest, 0.0)
            .bound()
            .with_note("smallest x or y (m) of any particle in any snapshot: mirrors at x = 0, y = 0"),
        Check::report("disk.octant_fragment_difference", n0 - n1, 0.0).with_note(format!(
            "fragments below minus above the diagonal ({n0} - {n1}); with a few fragments a 3σ Poisson band admits any split, so a figure, not a gate"
        )),
        Check::within_absolute(
            "disk.octant_radial_velocity_difference",
            v0 - v1,
            0.0,
            3.0 * d.radial_velocity_noise,
        )
        .bound()
        .with_note(format!(
            "mean radial velocity (m/s) below minus above the diagonal ({v0:.3} - {v1:.3}), within 3 standard errors of the sector scatter"
        )),
        Check::report("disk.radial_crack_fraction", d.cracks.radial_fraction, 0.5).with_note(format!(
            "of the {} failed nodes with a crack direction ({} failed), the fraction whose crack runs within 45° of the radius, at the nodes' initial positions; ½ for cracks of random direction, 1 for the radial cracks from the rim of Grady & Kipp's picture",
            d.cracks.oriented, d.cracks.failed
        )),
    ];
    for probe in validation
        .get("rim_probes")
        .and_then(Value::as_array)
        .into_iter()
        .flatten()
        .filter_map(Value::as_str)
    {
        let (_, v) = visar_trace(rec, probe)?;
        let lowest = v.iter().cloned().fold(f64::INFINITY, f64::min);
        let first = v.first().cloned().unwrap_or(f64::NAN);
        let turned = if first > 0.0 { lowest } else { f64::NAN };
        checks.push(
            Check::at_most(format!("disk.{probe}_min_radial_velocity"), turned, 0.0)
            .bound().with_note(
                "lowest radial velocity (m/s) of the rim probe: it starts outward and turns around",
            ),
        );
    }
    Ok(checks)
}

/// The recovered shape of a Taylor-anvil run against Johnson & Cook (1983).
#[derive(Clone, Debug, PartialEq)]
pub struct TaylorResult {
    /// Impact speed of the run (m/s).
    pub impact_speed: f64,
    /// Final length and impact-face diameter (m) of the last snapshot.
    pub final_length: f64,
    /// Impact-face diameter (m).
    pub final_face_diameter: f64,
    /// Kinetic energy of the last history sample over the initial one: the rod is at
    /// rest when this is small.
    pub residual_kinetic_fraction: f64,
    /// The experiment at this speed, if there is one.
    pub shot: Option<crate::taylor::TaylorShot>,
}

/// Final shape of the Taylor-anvil run in `run_dir`.
pub fn taylor_result(run_dir: &Path) -> Result<TaylorResult, AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let validation = rec.spec("/validation")?.clone();
    taylor_stats(&rec, &validation)
}

fn taylor_stats(rec: &Record, validation: &Value) -> Result<TaylorResult, AcceptanceError> {
    let speed = rec.spec_f64("/loading/v0")?;
    let wall = num(validation, "wall").ok_or_else(|| rec.missing("validation.wall"))?;
    let spacing = rec.spacing()?;
    let (_, snap) = rec.snapshot(0)?;
    let (length, face) = crate::taylor::rod_shape(
        rec.column(&snap, "x")?,
        rec.column(&snap, "y")?,
        wall,
        spacing,
    );
    let h = rec.history()?;
    let kinetic = rec.column(&h, "kinetic")?;
    let residual = match (kinetic.first(), kinetic.last()) {
        (Some(&k0), Some(&k1)) if k0 > 0.0 => k1 / k0,
        _ => f64::NAN,
    };
    Ok(TaylorResult {
        impact_speed: speed.abs(),
        final_length: length,
        final_face_diameter: face,
        residual_kinetic_fraction: residual,
        shot: crate::taylor::shot_at(speed),
    })
}

fn taylor_anvil(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let t = taylor_stats(rec, validation)?;
    let wall = num(validation, "wall").ok_or_else(|| rec.missing("validation.wall"))?;
    let at_rest = num(validation, "rest_kinetic_fraction").unwrap_or(0.01);
    // No node through the wall or across the axis, in any snapshot.
    let [min_r, min_z] = rec.minima_over_snapshots(["x", "y"])?;
    let mut checks = vec![
        Check::at_most(
            "taylor.residual_kinetic_fraction",
            t.residual_kinetic_fraction,
            at_rest,
        )
        .bound()
        .with_note("kinetic energy at the end over the impact's: the rod has come to rest"),
        Check::at_least("taylor.min_radius", min_r, 0.0)
            .bound()
            .with_note("smallest r (m) of any node in any snapshot: none across the axis"),
        Check::at_least("taylor.min_height", min_z - wall, 0.0)
            .bound()
            .with_note("smallest height (m) above the wall of any node in any snapshot"),
    ];
    let Some(shot) = t.shot else {
        return Err(rec.missing(format!(
            "a Johnson & Cook (1983) shot at {} m/s (130, 146 or 190)",
            t.impact_speed
        )));
    };
    let tol = num(validation, "length_tolerance").unwrap_or(0.05);
    checks.push(
        Check::within_relative(
            "taylor.final_length",
            t.final_length,
            shot.final_length,
            tol,
        )
        .with_note(format!(
            "final length (m) against Johnson & Cook (1983) at {} m/s",
            shot.impact_speed
        ))
        .with_reason("no measured basis yet: the data's scatter is not in the repository (one rod per speed); measured +4.2 / +4.9 % at 130 / 146 m/s (24 across), 190 m/s gated on the ladder's limit (+4.3 %)"),
    );
    let rho0 = rec
        .material_of_body(0)?
        .pointer("/eos/rho0")
        .and_then(Value::as_f64)
        .ok_or_else(|| rec.missing("material/eos/rho0"))?;
    let flow = |length: f64| {
        crate::taylor::taylor_flow_stress(
            rho0,
            shot.impact_speed,
            crate::taylor::ROD_LENGTH,
            length,
        )
    };
    let (run_flow, data_flow) = (flow(t.final_length), flow(shot.final_length));
    checks.push(
        Check::report("taylor.effective_flow_stress", run_flow, data_flow).with_note(format!(
            "Taylor (1948) Y = ρ0 v²/(2 ln(L0/L_f)) (Pa) of the run's length against the same of Johnson & Cook's at {} m/s: {:+.1} %, the flow stress the length error stands for",
            shot.impact_speed,
            100.0 * (run_flow / data_flow - 1.0)
        )),
    );
    let dtol = num(validation, "diameter_tolerance").unwrap_or(0.1);
    checks.push(
        Check::within_relative(
            "taylor.final_face_diameter",
            t.final_face_diameter,
            shot.final_face_diameter,
            dtol,
        )
        .with_note(format!(
            "impact-face diameter (m) against Johnson & Cook (1983) at {} m/s",
            shot.impact_speed
        ))
        .with_reason("no measured basis yet: the data's scatter is not in the repository; measured +3.0 / +0.5 / -8.3 % at 130 / 146 / 190 m/s (24 across), not yet converging at 190 m/s"),
    );
    Ok(checks)
}

/// One VISAR probe of an expanding-tube run against its experimental trace.
#[derive(Clone, Debug, PartialEq)]
pub struct TubeProbe {
    /// Probe name (visar_<name>.csv).
    pub name: String,
    /// The experiment's trace file.
    pub reference: String,
    /// Peak radial velocity (m/s) of the simulation over the interval the experiment
    /// recorded (after the shift common to all probes; the whole run if the traces do
    /// not overlap):
    /// the VISAR record stops when the tube breaks up, so later motion has no
    /// counterpart to be compared with.
    pub peak: f64,
    /// Peak radial velocity (m/s) of the simulation over the whole run.
    pub run_peak: f64,
    /// Peak of the experimental trace (m/s).
    pub reference_peak: f64,
    /// The trace metric (the shift common to all probes, RMS, peak and arrival
    /// differences), if every probe's traces overlap at some shift in the window.
    pub comparison: Option<crate::visar::TraceComparison>,
}

/// An expanding-tube run against Vogler et al. (2003).
#[derive(Clone, Debug, PartialEq)]
pub struct TubeAnalysis {
    /// Probes in the order of `validation.probes`.
    pub probes: Vec<TubeProbe>,
    /// Pairs of probes whose simulated peaks are ordered unlike the experiment's.
    pub order_mismatches: usize,
    /// Masses (kg) of the tube's fragments in the last snapshot, heaviest first. In
    /// (r, z) each fragment is a ring.
    pub fragment_masses: Vec<f64>,
    /// Recovered fragment masses (kg) of shot LLNL-2, heaviest first.
    pub reference_fragment_masses: Vec<f64>,
    /// Smallest distance between nodes of different materials in the last snapshot,
    /// over the initial spacing: interpenetrating interfaces bring it towards 0.
    pub min_interface_distance: f64,
}

/// Closest two nodes of different materials may come, over the initial spacing,
/// before the interface counts as interpenetrated: a quarter spacing.
pub const MIN_INTERFACE_DISTANCE: f64 = 0.25;

/// The shift window (s) the trace metric searches: the experiments' time origin is
/// arbitrary (Spheral's comparison used -14.5 µs).
pub const TUBE_SHIFT_WINDOW: (f64, f64) = (-40e-6, 20e-6);

/// Probe traces and fragments of the expanding-tube run in `run_dir`.
pub fn tube_analysis(run_dir: &Path) -> Result<TubeAnalysis, AcceptanceError> {
    tube_analysis_with(run_dir, &read_csv_snapshot)
}

/// [`tube_analysis`], reading the snapshots with `read_snapshot`.
pub fn tube_analysis_with(
    run_dir: &Path,
    read_snapshot: SnapshotReader,
) -> Result<TubeAnalysis, AcceptanceError> {
    let rec = Record::open(run_dir, read_snapshot)?;
    let validation = rec.spec("/validation")?.clone();
    tube_stats(&rec, &validation)
}

fn strings(v: &Value, key: &str) -> Vec<String> {
    v.get(key)
        .and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(Value::as_str)
                .map(str::to_string)
                .collect()
        })
        .unwrap_or_default()
}

fn tube_stats(rec: &Record, validation: &Value) -> Result<TubeAnalysis, AcceptanceError> {
    let names = strings(validation, "probes");
    let files = strings(validation, "references");
    if names.is_empty() || names.len() != files.len() {
        return Err(rec.missing("validation.probes and validation.references, one file per probe"));
    }
    let max = |v: &[f64]| v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let mut traces = Vec::new();
    for (name, file) in names.iter().zip(&files) {
        let (t, v) = visar_trace(rec, name)?;
        let reference = crate::reference::read_visar_trace(file)
            .map_err(|e| rec.missing(format!("the reference trace of probe {name}: {e}")))?;
        let (rt, rv): (Vec<f64>, Vec<f64>) = reference.into_iter().unzip();
        traces.push((t, v, rt, rv));
    }
    // One time shift for all probes: the record's time origin is one unknown.
    let pairs: Vec<_> = traces
        .iter()
        .map(|(t, v, rt, rv)| ((&t[..], &v[..]), (&rt[..], &rv[..])))
        .collect();
    let comparisons = crate::visar::compare_trace_set(&pairs, TUBE_SHIFT_WINDOW, 0.5)
        .unwrap_or_else(|| vec![None; pairs.len()]);
    let mut probes = Vec::new();
    for (((name, file), (t, v, rt, rv)), comparison) in
        names.iter().zip(&files).zip(&traces).zip(comparisons)
    {
        let peak = match (&comparison, rt.first(), rt.last()) {
            (Some(c), Some(&t0), Some(&t1)) => {
                let recorded: Vec<f64> = t
                    .iter()
                    .zip(v)
                    .filter(|&(&ti, _)| (t0..=t1).contains(&(ti + c.shift)))
                    .map(|(_, &vi)| vi)
                    .collect();
                if recorded.is_empty() {
                    max(v)
                } else {
                    max(&recorded)
                }
            }
            _ => max(v),
        };
        probes.push(TubeProbe {
            name: name.clone(),
            reference: file.clone(),
            peak,
            run_peak: max(v),
            reference_peak: max(rv),
            comparison,
        });
    }
    let mut order_mismatches = 0;
    for i in 0..probes.len() {
        for j in i + 1..probes.len() {
            let sim = probes[i].peak.total_cmp(&probes[j].peak);
            let exp = probes[i]
                .reference_peak
                .total_cmp(&probes[j].reference_peak);
            if sim != exp {
                order_mismatches += 1;
            }
        }
    }
    let fragment_masses = match rec.fragments() {
        Ok(table) => rec.column(&table, "mass")?.to_vec(),
        Err(_) => Vec::new(),
    };
    let reference_fragment_masses = match validation.get("fragment_masses").and_then(Value::as_str)
    {
        Some(file) => crate::reference::read_fragment_masses(file)
            .map_err(|e| rec.missing(format!("the recovered fragment masses: {e}")))?,
        None => Vec::new(),
    };
    let spacing = rec.spacing()?;
    let (_, snap) = rec.snapshot(0)?;
    let (x, y, material) = (
        rec.column(&snap, "x")?,
        rec.column(&snap, "y")?,
        rec.column(&snap, "material")?,
    );
    let mut closest = f64::INFINITY;
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            if material[i] != material[j] {
                closest = closest.min((x[i] - x[j]).hypot(y[i] - y[j]));
            }
        }
    }
    Ok(TubeAnalysis {
        probes,
        order_mismatches,
        fragment_masses,
        reference_fragment_masses,
        min_interface_distance: closest / spacing,
    })
}

fn expanding_tube(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let t = tube_stats(rec, validation)?;
    let tol = num(validation, "peak_tolerance").unwrap_or(0.25);
    let mut checks = Vec::new();
    for p in &t.probes {
        let note = match &p.comparison {
            Some(c) => format!(
                "peak radial velocity (m/s) of probe {} over the experiment's record ({}); shift common to all probes {:.2} µs, RMS {:.0} m/s, arrival {:+.2} µs; {:.0} m/s by the end of the run",
                p.name,
                p.reference.rsplit('/').next().unwrap_or(&p.reference),
                c.shift * 1e6,
                c.rms_difference,
                c.arrival_difference * 1e6,
                p.run_peak
            ),
            None => format!(
                "peak radial velocity (m/s) of probe {}: no overlap with the experiment",
                p.name
            ),
        };
        checks.push(
            Check::within_relative(
                format!("tube.peak_velocity_{}", p.name),
                p.peak,
                p.reference_peak,
                tol,
            )
            .with_note(note)
            .with_reason("no measured basis yet: one record per probe (no shot-to-shot scatter) and the peaks rise with resolution (A, B +27 / +35 % at 24 across)"),
        );
        if let Some(c) = &p.comparison {
            checks.push(
                Check::report(format!("tube.rms_difference_{}", p.name), c.rms_difference, 0.0)
                    .with_note("RMS velocity difference (m/s) against the record after the common shift, over their overlap"),
            );
            checks.push(
                Check::report(
                    format!("tube.arrival_difference_{}", p.name),
                    c.arrival_difference,
                    0.0,
                )
                .with_note(
                    "arrival (s) of the run at half its peak minus the record's, before the shift",
                ),
            );
        }
    }
    checks.push(clamped_fraction_check(rec));
    checks.push(
        Check::at_least(
            "tube.min_interface_distance_over_spacing",
            t.min_interface_distance,
            MIN_INTERFACE_DISTANCE,
        )
        .bound()
        .with_note("closest nodes of different materials at the end, over the initial spacing"),
    );
    let order: Vec<String> = t
        .probes
        .iter()
        .map(|p| format!("{} {:.0}/{:.0}", p.name, p.peak, p.reference_peak))
        .collect();
    checks.push(
        Check::at_most("tube.probe_order_mismatches", t.order_mismatches as f64, 0.0).with_note(format!(
            "probe pairs whose peaks are ordered unlike the experiment's (simulated/experiment m/s: {})",
            order.join(", ")
        ))
        .with_reason("the experiment's order of the peaks, exact"),
    );
    Ok(checks)
}

/// What a Noh run shows against the exact solution (Noh 1987, see [`crate::noh`]).
#[derive(Clone, Debug, PartialEq)]
pub struct NohAnalysis {
    /// Time of the last snapshot (s).
    pub time: f64,
    /// The exact solution's parameters.
    pub problem: crate::noh::Noh,
    /// Radially binned density of the last snapshot.
    pub profile: Vec<crate::noh::RadialBin>,
    /// Outermost radius (m) where the binned density falls through the mid value
    /// between ρ2 and the exact pre-shock density at the shock.
    pub shock_radius: f64,
    /// Mean density over `post_shock_window` (kg/m³).
    pub post_shock_density: f64,
    /// Mean density within `wall_radius` of the origin (kg/m³).
    pub wall_density: f64,
}

/// The Noh analysis of the run in `run_dir`.
pub fn noh_analysis(run_dir: &Path) -> Result<NohAnalysis, AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let validation = rec.spec("/validation")?.clone();
    noh_stats(&rec, &validation)
}

fn pair(v: &Value, key: &str) -> Option<(f64, f64)> {
    let a = v.get(key)?.as_array()?;
    Some((a.first()?.as_f64()?, a.get(1)?.as_f64()?))
}

fn noh_stats(rec: &Record, validation: &Value) -> Result<NohAnalysis, AcceptanceError> {
    let gamma = rec
        .material_of_body(0)?
        .pointer("/eos/gamma")
        .and_then(Value::as_f64)
        .ok_or_else(|| rec.missing("an ideal-gas γ for body 0"))?;
    let problem = crate::noh::Noh {
        gamma,
        rho0: rec.spec_f64("/bodies/0/density")?,
        speed: rec.spec_f64("/loading/speed")?,
        dimension: rec.summary.dimension,
    };
    let spacing = rec.spacing()?;
    let (t, snap) = rec.snapshot(0)?;
    let x = rec.column(&snap, "x")?;
    let zeros = vec![0.0; x.len()];
    let y = snap.column("y").unwrap_or(&zeros);
    let rho = rec.column(&snap, "rho")?;
    let width = num(validation, "bin_width").unwrap_or(0.5 * spacing);
    let profile = crate::noh::radial_profile(x, y, rho, width);
    let rs = problem.shock_radius(t);
    let level = 0.5 * (problem.post_shock_density() + problem.pre_shock_density(rs, t));
    let shock_radius = crate::noh::outermost_fall(&profile, level).unwrap_or(f64::NAN);
    let (r0, r1) = pair(validation, "post_shock_window").unwrap_or((0.25 * rs, 0.75 * rs));
    let post_shock_density = crate::noh::annulus_mean(x, y, rho, r0, r1).unwrap_or(f64::NAN);
    let wall = num(validation, "wall_radius").unwrap_or(0.15 * rs);
    let wall_density = crate::noh::annulus_mean(x, y, rho, 0.0, wall).unwrap_or(f64::NAN);
    Ok(NohAnalysis {
        time: t,
        problem,
        profile,
        shock_radius,
        post_shock_density,
        wall_density,
    })
}

fn noh(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let a = noh_stats(rec, validation)?;
    let rho2 = a.problem.post_shock_density();
    let rs = a.problem.shock_radius(a.time);
    let tol = |k: &str, d: f64| num(validation, k).unwrap_or(d);
    let (r0, r1) = pair(validation, "post_shock_window").unwrap_or((0.25 * rs, 0.75 * rs));
    let deficit = 1.0 - a.wall_density / rho2;
    Ok(vec![
        Check::within_relative(
            "noh.post_shock_density",
            a.post_shock_density,
            rho2,
            tol("density_tolerance", 0.1),
        )
        .with_note(format!(
            "mean ρ over r ∈ [{r0}, {r1}] against ρ0((γ+1)/(γ-1))^d (Noh 1987)"
        ))
        .with_reason("set before any run from standard SPH's noisy plateau near 16 (Frontiere, Raskin & Owen 2017); no measured ladder yet"),
        Check::within_relative(
            "noh.shock_radius",
            a.shock_radius,
            rs,
            tol("shock_tolerance", 0.05),
        )
        .with_note(format!(
            "radius (m) where the binned ρ falls through the mid value at t = {:.3} s: shock speed {:.4} against (γ-1)u/2 = {:.4}",
            a.time,
            a.shock_radius / a.time,
            a.problem.shock_speed()
        ))
        .with_reason("one initial spacing at nx = 100, the shock placed to about a smoothing length (Frontiere, Raskin & Owen 2017); no measured ladder yet"),
        Check::report("noh.wall_heating_density_deficit", deficit, 0.0).with_note(format!(
            "1 - ρ/ρ2 of the mean density {:.3} within r = {} (the wall-heating error at the origin, known to standard SPH; 0 would be none)",
            a.wall_density,
            tol("wall_radius", 0.15 * rs)
        )),
    ])
}

/// Tensile clumping of a run: the smallest pair distance over time and the
/// nearest-neighbour distances at the end, in units of the initial spacing.
#[derive(Clone, Debug, PartialEq)]
pub struct Clumping {
    /// min over the history of min_pair_distance / spacing.
    pub min_over_time: f64,
    /// Time (s) of that minimum.
    pub time_of_min: f64,
    /// Histogram of each particle's nearest-neighbour distance / spacing in the last
    /// snapshot: `(lower edge, count)` for bins of width `HISTOGRAM_BIN`, the last
    /// bin holding everything from its edge up (including particles with no
    /// neighbour within 2 spacings).
    pub histogram: Vec<(f64, usize)>,
    /// Fraction of the particles whose nearest neighbour is closer than half the
    /// spacing at the end.
    pub fraction_below_half: f64,
}

/// Width of a [`Clumping::histogram`] bin, in units of the spacing.
pub const HISTOGRAM_BIN: f64 = 0.1;
/// Bins of [`Clumping::histogram`]: [0, 0.1), ..., [1.9, 2.0), [2.0, ∞).
pub const HISTOGRAM_BINS: usize = 21;

/// Nearest-neighbour distance of each point (∞ if none within `reach`), by a cell
/// grid of size `reach`.
pub fn nearest_neighbour_distances(x: &[f64], y: &[f64], reach: f64) -> Vec<f64> {
    use std::collections::HashMap;
    let cell = |i: usize| ((x[i] / reach).floor() as i64, (y[i] / reach).floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for i in 0..x.len() {
        grid.entry(cell(i)).or_default().push(i);
    }
    (0..x.len())
        .map(|i| {
            let (cx, cy) = cell(i);
            let mut best = f64::INFINITY;
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for &j in grid.get(&(cx + dx, cy + dy)).into_iter().flatten() {
                        if j != i {
                            let d = (x[i] - x[j]).hypot(y[i] - y[j]);
                            if d <= reach {
                                best = best.min(d);
                            }
                        }
                    }
                }
            }
            best
        })
        .collect()
}

/// The clumping record of the run in `run_dir`.
pub fn clumping_analysis(run_dir: &Path) -> Result<Clumping, AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    clumping_stats(&rec)
}

fn clumping_stats(rec: &Record) -> Result<Clumping, AcceptanceError> {
    let spacing = rec.spacing()?;
    let h = rec.history()?;
    let t = rec.column(&h, "time")?;
    let d = rec.column(&h, "min_pair_distance")?;
    let (mut min_over_time, mut time_of_min) = (f64::INFINITY, f64::NAN);
    for (&ti, &di) in t.iter().zip(d) {
        // A NaN distance is the worst case, not one to skip.
        if di.is_nan() || di / spacing < min_over_time {
            min_over_time = if di.is_nan() { f64::NAN } else { di / spacing };
            time_of_min = ti;
            if di.is_nan() {
                break;
            }
        }
    }
    let (_, snap) = rec.snapshot(0)?;
    let x = rec.column(&snap, "x")?;
    let zeros = vec![0.0; x.len()];
    let y = snap.column("y").unwrap_or(&zeros);
    let nn = nearest_neighbour_distances(x, y, 2.0 * spacing);
    let mut counts = vec![0usize; HISTOGRAM_BINS];
    for &r in &nn {
        let k = ((r / spacing) / HISTOGRAM_BIN) as usize;
        counts[k.min(HISTOGRAM_BINS - 1)] += 1;
    }
    let below = nn.iter().filter(|&&r| r < 0.5 * spacing).count();
    Ok(Clumping {
        min_over_time,
        time_of_min,
        histogram: counts
            .into_iter()
            .enumerate()
            .map(|(k, c)| (k as f64 * HISTOGRAM_BIN, c))
            .collect(),
        fraction_below_half: below as f64 / nn.len().max(1) as f64,
    })
}

fn clumping(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    let c = clumping_stats(rec)?;
    let threshold = num(validation, "clumping_threshold").unwrap_or(0.5);
    let histogram: Vec<String> = c
        .histogram
        .iter()
        .map(|(lo, n)| format!("{lo:.1}:{n}"))
        .collect();
    Ok(vec![
        Check::at_least("clumping.min_pair_distance_over_spacing", c.min_over_time, threshold)
            .bound()
            .with_note(format!(
                "smallest pair distance / initial spacing over the run (at t = {:.4e} s); below {threshold} flags tensile clumping",
                c.time_of_min
            )),
        Check::at_most("clumping.fraction_nearest_below_half_spacing", c.fraction_below_half, 0.01)
            .bound()
            .with_note(format!(
                "particles whose nearest neighbour at the end is closer than half the spacing; histogram of nearest distance / spacing (lower edge:count) {}",
                histogram.join(" ")
            )),
    ])
}

/// Stability of a hard run from its record: completed (the caller's
/// `run.reached_end_time` covers a stopped run), no monitor warnings, the smallest
/// time step above the monitor's floor, the energy budget closed within
/// `energy_tolerance` at every history row, and no non-finite value in the last
/// snapshot.
pub fn robustness_checks(
    run_dir: &Path,
    energy_tolerance: f64,
) -> Result<Vec<Check>, AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    robustness_of(&rec, energy_tolerance)
}

fn robustness_of(rec: &Record, energy_tolerance: f64) -> Result<Vec<Check>, AcceptanceError> {
    let extra = &rec.summary.extra;
    let monitor = extra
        .get("monitor")
        .ok_or_else(|| rec.missing("monitor in the summary"))?;
    let completed = extra.get("outcome").and_then(Value::as_str) == Some("completed");
    let warnings = monitor
        .get("warnings")
        .and_then(Value::as_array)
        .map_or(f64::NAN, |w| w.len() as f64);
    let min_dt = num(monitor, "min_dt_over_initial").unwrap_or(f64::NAN);
    let floor = rec.spec_f64("/numerics/min_dt_fraction").unwrap_or(1e-4);
    let max_err = num(monitor, "max_energy_error").unwrap_or(f64::NAN);
    let (_, snap) = rec.snapshot(0)?;
    let non_finite = snap
        .data
        .iter()
        .flatten()
        .filter(|v| !v.is_finite())
        .count();
    Ok(vec![
        Check::at_least("run.completed", if completed { 1.0 } else { 0.0 }, 1.0)
            .bound()
            .with_note("outcome `completed`: the run reached its end time"),
        Check::at_most("monitor.warnings", warnings, 0.0)
            .bound()
            .with_note("kinds of stability-monitor warning raised"),
        Check::at_least("monitor.min_dt_over_initial", min_dt, floor)
            .bound()
            .with_note(
                "smallest physics time step over the first; the floor is numerics.min_dt_fraction",
            ),
        Check::at_most("monitor.max_energy_error", max_err, energy_tolerance)
            .bound()
            .with_note("largest |E(t) - E(0) - W_boundary| / E_scale over the history"),
        Check::at_most("snapshot.non_finite_values", non_finite as f64, 0.0)
            .bound()
            .with_note("NaN or infinite entries in the last snapshot"),
        clamped_fraction_check(rec),
    ])
}

/// A case that clamps density to its EOS bounds (numerics.density_bounds = "clamp")
/// is trusted only while the clamp is rare.
fn clamped_fraction_check(rec: &Record) -> Check {
    let clamps = rec
        .summary
        .extra
        .get("monitor")
        .and_then(|m| num(m, "density_clamps"))
        .unwrap_or(0.0);
    let particle_steps = (rec.summary.n_particles * rec.summary.steps.max(1)) as f64;
    Check::at_most(
        "monitor.clamped_fraction",
        clamps / particle_steps,
        MAX_CLAMPED_FRACTION,
    )
    .bound()
    .with_note(format!(
        "particle-steps with density held at an EOS bound ({clamps} of {particle_steps})"
    ))
}

/// Largest fraction of particle-steps a trusted run may spend with its density held
/// at an EOS bound.
pub const MAX_CLAMPED_FRACTION: f64 = 0.01;

fn robustness(rec: &Record, validation: &Value) -> Result<Vec<Check>, AcceptanceError> {
    robustness_of(rec, num(validation, "max_energy_error").unwrap_or(0.02))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 300 m/s steel-like impact: the idealised trace steps 0 → 2u_HEL → plateau at
    /// the reference times and stops at the release, and the trace metric of the
    /// idealisation against itself is zero.
    #[test]
    fn idealised_flyer_trace_has_its_two_waves_and_compares_to_zero() {
        let f = FlyerPlate {
            impact_velocity: 300.0,
            c_l: 5800.0,
            hel_stress: 0.6e9,
            precursor_reference: 26.0,
            arrival_reference: 4e-3 / 5800.0,
            plateau_reference: 300.0,
            arrival: f64::NAN,
            precursor: f64::NAN,
            plateau: f64::NAN,
            peak_stress: f64::NAN,
            pull_back: None,
            spall_strength: f64::NAN,
            plastic_arrival: 4e-3 / 4800.0,
            pulse: 2e-3 / 4800.0 + 2e-3 / 5800.0,
        };
        let times: Vec<f64> = (0..600).map(|k| k as f64 * 5e-9).collect();
        let (t, v) = f.idealised_trace(&times);
        let end = f.pulse + f.arrival_reference;
        assert!(*t.last().unwrap() <= end && end - t.last().unwrap() < 5e-9);
        let at = |s: f64| v[t.iter().position(|&x| x >= s).unwrap()];
        assert_eq!(at(0.5 * f.arrival_reference), 0.0);
        assert_eq!(at(0.5 * (f.arrival_reference + f.plastic_arrival)), 26.0);
        assert_eq!(at(f.plastic_arrival + 1e-8), 300.0);
        let c = f.compare_with_idealised(&t, &v).unwrap();
        assert!(
            c.rms_difference < 1e-12 && c.arrival_difference.abs() < 1e-15,
            "{c:?}"
        );
    }
}
