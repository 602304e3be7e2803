//! The velocity-gradient correction package: the velocity gradient multiplied by the
//! inverse of the renormalisation matrix M_i = -Σ V_j r_ij ⊗ ∇W_ij (Randles &
//! Libersky 1996), exact for linear fields.

use super::PhysicsPackage;
use crate::tensor::{Tensor, determinant};

/// The renormalised velocity gradient (its pair sum is in the fused pair loop).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct VelocityGradientCorrection {}

impl PhysicsPackage for VelocityGradientCorrection {
    const NAME: &'static str = "velocity_gradient_correction";
}

/// L = L_raw M⁻¹ where M is well conditioned (det(M) above 1 % of its lattice value
/// of 1 in each direction); elsewhere (free corners, isolated particles) L_raw.
#[inline]
pub fn corrected_gradient<const D: usize>(raw: &Tensor<D>, m: &Tensor<D>) -> Tensor<D> {
    if determinant(m).abs() > 1e-2 {
        if let Some(inv) = m.try_inverse() {
            return raw * inv;
        }
    }
    *raw
}

