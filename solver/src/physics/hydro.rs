//! The hydro package: continuity (or summed) density, momentum and energy with the
//! EOS pressure; the total stress that the momentum and energy equations use, and the
//! Courant time step on the longitudinal sound speed.

use super::{Evaluated, Packages, Physics, PhysicsPackage, Response, Setting};
use crate::geometry::Geometry;
use crate::state::ParticleState;
use crate::tensor::Tensor;

/// How density is obtained.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(rename_all = "snake_case")
)]
pub enum DensityUpdate {
    /// Integrate dρ/dt = Σ m_j v_ij·∇W_ij (free surfaces need no correction).
    #[default]
    Continuity,
    /// ρ_i = Σ m_j W_ij each evaluation (gas dynamics).
    Summation,
}

/// Continuity (or summed density), momentum and energy with the EOS pressure.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct Hydro {
    pub density: DensityUpdate,
}

impl PhysicsPackage for Hydro {
    const NAME: &'static str = "hydro";

    /// The Courant step on the longitudinal sound speed.
    #[inline]
    fn time_step<const D: usize>(&self, at: &Evaluated<'_, D>, i: usize) -> Option<f64> {
        Some(courant_dt(at.cfl, at.state, at.response, i))
    }

    fn refusal(&self, setting: &Setting<'_>, _: &Packages) -> Option<String> {
        (setting.geometry == Geometry::Axisymmetric && self.density == DensityUpdate::Summation)
            .then(|| {
                "axisymmetric geometry: summed density is not implemented; use the continuity equation"
                    .into()
            })
    }
}

/// The pressure that damaged material carries: compression in full, tension reduced by
/// the intact fraction `intact` = 1 - D.
#[inline]
fn damaged_pressure(pressure: f64, intact: f64) -> f64 {
    if pressure < 0.0 {
        intact * pressure
    } else {
        pressure
    }
}

/// σ = -P I + (1 - D) S, with tension also reduced by (1 - D): fully damaged
/// material carries no shear and no tension (Benz & Asphaug 1994; docs/physics.md §3).
#[inline]
pub fn total_stress<const D: usize>(
    physics: &Physics,
    state: &ParticleState<D>,
    i: usize,
    pressure: f64,
) -> Tensor<D> {
    let intact = 1.0 - state.damage[i];
    let mut sigma = Tensor::<D>::identity() * (-damaged_pressure(pressure, intact));
    if physics.strength() {
        sigma += state.deviatoric_stress[i] * intact;
    }
    sigma
}

/// The part of `total_stress` that damage reduces, (1 - D)(S - min(P, 0) I): what
/// pair-wise damage coupling scales further by the pair's factor.
#[inline]
pub fn damaged_stress<const D: usize>(
    physics: &Physics,
    state: &ParticleState<D>,
    i: usize,
    pressure: f64,
) -> Tensor<D> {
    let intact = 1.0 - state.damage[i];
    let mut reduced = Tensor::<D>::identity() * (-pressure.min(0.0));
    if physics.strength() {
        reduced += state.deviatoric_stress[i];
    }
    reduced * intact
}

/// The out-of-plane (hoop) component of `total_stress`: σ_θθ = -P + (1 - D) S_θθ.
#[inline]
pub fn out_of_plane_stress<const D: usize>(
    physics: &Physics,
    state: &ParticleState<D>,
    i: usize,
    pressure: f64,
) -> f64 {
    let intact = 1.0 - state.damage[i];
    let p = damaged_pressure(pressure, intact);
    let deviator = if physics.strength() {
        crate::tensor::out_of_plane_deviator(&state.deviatoric_stress[i]).0 * intact
    } else {
        0.0
    };
    deviator - p
}

/// Longitudinal sound speed c_l² = c² + (4/3) G/ρ.
#[inline]
pub fn longitudinal_sound_speed(response: &Response, density: f64) -> f64 {
    (response.sound_speed * response.sound_speed + 4.0 / 3.0 * response.shear_modulus / density)
        .sqrt()
}

/// Courant time step dt = C h / (c_l + |v|) of particle `i`.
#[inline]
pub fn courant_dt<const D: usize>(
    cfl: f64,
    state: &ParticleState<D>,
    response: &[Response],
    i: usize,
) -> f64 {
    let c = longitudinal_sound_speed(&response[i], state.density[i]) + state.velocity[i].norm();
    cfl * state.smoothing_length[i] / c
}
