//! The hoop terms of the axisymmetric (r, z) geometry, added to an owner's
//! derivatives after the pair sums (the formulation is described in `geometry`).

use crate::physics::{Derivative, Physics, Response, hydro, stress};
use crate::state::ParticleState;
use crate::tensor::Tensor;

/// Completes owner `i`'s derivatives `d` in (r, z): the hoop force and hoop work,
/// the density rate with the hoop strain rate v_r/r, and the Jaumann stress rate
/// with the hoop strain. Every 1/r is taken at r no smaller than `axis_floor`.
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
    if physics.strength {
        let g = response[i].shear_modulus;
        d.stress_rate = if g > 0.0 {
            stress::jaumann_stress_rate_with_hoop(
                &d.velocity_gradient,
                &s.deviatoric_stress[i],
                g,
                hoop_strain_rate,
            )
        } else {
            Tensor::<D>::zeros()
        };
    }
}
