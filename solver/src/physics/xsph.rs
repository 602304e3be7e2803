//! The XSPH package: particles advected with their velocity smoothed over their
//! neighbours, v + ε Σ_j m_j (v_j - v_i) W_ij / ρ̄_ij (Monaghan 1989). Its pair sum is
//! in the fused pair loop; the drift uses it.

use super::{Packages, PhysicsPackage, Setting};
use crate::geometry::Geometry;

/// XSPH smoothing of the advection velocity, with ε.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct Xsph {
    pub epsilon: f64,
}

impl Default for Xsph {
    fn default() -> Self {
        Xsph { epsilon: 0.5 }
    }
}

impl PhysicsPackage for Xsph {
    const NAME: &'static str = "xsph";

    fn refusal(&self, setting: &Setting<'_>, _: &Packages) -> Option<String> {
        (setting.geometry == Geometry::Axisymmetric)
            .then(|| "axisymmetric geometry: XSPH is not implemented".into())
    }
}
