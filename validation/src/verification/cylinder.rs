//! The breathing cylinder (axisymmetric) against its Bessel-root period.

use super::{AcceptanceError, Record, Verification};
use crate::check::Check;
use crate::metrics::period_from_all_crossings;
use crate::record::{history, read_csv_snapshot, snapshot};
use serde::Deserialize;
use std::path::Path;

/// The `[validation]` keys of `kind = "cylinder_breathing"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Radius of the cylinder (m).
    pub radius: f64,
    /// The surface probe whose radial velocity is timed.
    pub probe: String,
    /// Relative bound on the period.
    #[serde(default = "period_tolerance")]
    pub period_tolerance: f64,
    /// Bound on the energy budget's relative error.
    pub energy_tolerance: Option<f64>,
}

fn period_tolerance() -> f64 {
    0.03
}

impl Verification for Params {
    fn checks(&self, rec: &Record) -> Result<Vec<Check>, AcceptanceError> {
        let (period, reference) = period_pair(rec, self)?;
        let [min_r] = rec.minima_over_snapshots([snapshot::X])?;
        Ok(vec![
            Check::within_relative("cylinder.period", period, reference, self.period_tolerance)
            .with_note("surface radial-velocity period (s) against the root of x J0 = (1-2ν)/(1-ν) J1")
            .with_reason("measured discretisation error -0.33 / -0.21 / -0.16 % at 10 / 20 / 40 across; no basis yet for the margin above it"),
            Check::at_least("cylinder.min_radius", min_r, 0.0)
                .bound()
                .with_note("smallest r (m) of any node in any snapshot"),
        ])
    }

    fn energy_tolerance(&self) -> Option<f64> {
        self.energy_tolerance
    }
}

/// The breathing cylinder's measured period (s) and the Bessel-root reference.
pub fn cylinder_periods(run_dir: &Path) -> Result<(f64, f64), AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let params = rec.params::<Params>()?;
    period_pair(&rec, &params)
}

fn period_pair(rec: &Record, params: &Params) -> Result<(f64, f64), AcceptanceError> {
    let (rho, bulk) = rec.linear_eos(0)?;
    let shear = rec
        .shear_modulus(0)
        .ok_or_else(|| rec.missing("material/strength/shear_modulus"))?;
    let reference = crate::cylinder::breathing_mode_period(bulk, shear, rho, params.radius);
    let h = rec.history()?;
    let t = rec.column(&h, history::TIME)?;
    let vr = rec.column(&h, &format!("{}_vx", params.probe))?;
    let period = period_from_all_crossings(t, vr).unwrap_or(f64::NAN);
    Ok((period, reference))
}
