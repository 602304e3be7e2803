//! The rigidly spinning body: exact rotation keeps the deviatoric stress's norm and
//! turns its principal axes with the body (the Jaumann rate).

use super::{AcceptanceError, Record, Verification};
use crate::check::Check;
use crate::record::{Snapshot, snapshot};
use serde::Deserialize;

/// The `[validation]` keys of `kind = "spinning"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Angular velocity of the rotation (rad/s).
    pub omega: f64,
    /// Bound on the energy budget's relative error.
    pub energy_tolerance: Option<f64>,
}

impl Verification for Params {
    fn checks(&self, rec: &Record) -> Result<Vec<Check>, AcceptanceError> {
        let omega = self.omega;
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
                rec.column(s, snapshot::SXX)?.to_vec(),
                rec.column(s, snapshot::SYY)?.to_vec(),
                rec.column(s, snapshot::SXY)?.to_vec(),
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

    fn energy_tolerance(&self) -> Option<f64> {
        self.energy_tolerance
    }
}
