//! The hoop terms of the axisymmetric (r, z) geometry, added to an owner's
//! derivatives after the pair sums (the formulation is described in `geometry`).

use crate::physics::{Derivative, Physics, Response, hydro};
use crate::state::ParticleState;

/// Adds the hoop terms of (r, z) to owner `i`'s derivatives `d`: the hoop force and
/// hoop work, and the density rate with the hoop strain rate v_r/r (the deviatoric
/// stress package adds the hoop strain to its Jaumann rate). Every 1/r is taken at r
/// no smaller than `axis_floor`.
#[inline]
pub(crate) fn add_hoop_terms<const D: usize>(
    d: &mut Derivative<D>,
    physics: &Physics,
    s: &ParticleState<D>,
    response: &[Response],
    i: usize,
    axis_floor: f64,
) {
    let r = s.position[i][0].max(axis_floor);
    let rho = s.density[i];
    let hoop_strain_rate = s.velocity[i][0] / r;
    let hoop_stress = hydro::out_of_plane_stress(physics, s, i, response[i].pressure);
    // Hoop force and hoop work: they cancel in the energy particle by particle.
    d.acceleration[0] -= hoop_stress / (rho * r);
    d.energy_rate += hoop_stress * hoop_strain_rate / rho;
    // The pair loop's rate is that of η' = rρ; the (corrected) gradient with the
    // hoop rate is exact for the linear fields near the axis.
    d.density_rate =
        -rho * (d.velocity_gradient.trace() + d.interface_divergence + hoop_strain_rate);
}
