//! The oscillating plate (a cantilever) against thin-plate theory (Gray, Monaghan &
//! Swift 2001).

use super::{AcceptanceError, Record, Verification};
use crate::check::Check;
use crate::metrics::period_from_all_crossings;
use crate::plate::plate_period;
use crate::record::{history, read_csv_snapshot};
use serde::Deserialize;
use std::path::Path;

/// The `[validation]` keys of `kind = "plate"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Free length of the plate (m).
    pub length: f64,
    /// Thickness of the plate (m).
    pub thickness: f64,
    /// Relative bound on the tip period.
    #[serde(default = "period_tolerance")]
    pub period_tolerance: f64,
    /// Bound on the energy budget's relative error.
    pub energy_tolerance: Option<f64>,
}

fn period_tolerance() -> f64 {
    0.05
}

impl Verification for Params {
    fn checks(&self, rec: &Record) -> Result<Vec<Check>, AcceptanceError> {
        let (period, reference) = period_pair(rec, self)?;
        let h = rec.history()?;
        let spacing = rec.spacing();
        let min_pair = rec
            .column(&h, history::MIN_PAIR_DISTANCE)?
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        Ok(vec![
            Check::within_relative("plate.period", period, reference, self.period_tolerance)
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

    fn energy_tolerance(&self) -> Option<f64> {
        self.energy_tolerance
    }
}

/// The plate's tip period (s) in a run and the thin-plate period it is compared with.
pub fn plate_periods(run_dir: &Path) -> Result<(f64, f64), AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let params = rec.params::<Params>()?;
    period_pair(&rec, &params)
}

fn period_pair(rec: &Record, params: &Params) -> Result<(f64, f64), AcceptanceError> {
    let (rho, k) = rec.linear_eos(0)?;
    let g = rec
        .shear_modulus(0)
        .ok_or_else(|| rec.missing("shear_modulus"))?;
    let young = 9.0 * k * g / (3.0 * k + g);
    let poisson = (3.0 * k - 2.0 * g) / (2.0 * (3.0 * k + g));
    let reference = plate_period(young, params.thickness, rho, poisson, params.length);
    let h = rec.history()?;
    let t = rec.column(&h, history::TIME)?;
    let vy = rec.column(&h, "tip_vy")?;
    let period = period_from_all_crossings(t, vy).unwrap_or(f64::NAN);
    Ok((period, reference))
}
