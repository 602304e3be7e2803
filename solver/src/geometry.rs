//! The geometry a 2-D run stands for: planar (plane strain, per unit depth) or
//! axisymmetric (r, z) with x = r ≥ 0 and y = z.
//!
//! Axisymmetric SPH follows the area-weighted formulation of García-Senz, Relaño,
//! Cabezón & Bravo (2009, MNRAS 392:346): with the ring density η = 2π r ρ and the
//! particle (ring) mass m = 2π r ρ A, the planar SPH of η and of r σ gives
//! (1/ρr) ∇·(r σ); the hoop terms are added explicitly:
//!
//!   a_r = (1/ρr) [∇·(r σ)]_r − σ_θθ/(ρ r),   a_z = (1/ρr) [∇·(r σ)]_z,
//!   de/dt = (planar pair term of r σ) + σ_θθ v_r/(ρ r),
//!   dρ/dt = −ρ (∂v_r/∂r + ∂v_z/∂z + v_r/r),   ε̇_θθ = v_r/r.
//!
//! GS09 write it for a pressure; with σ = −P I + S the same divergence identity
//! [∇·σ]_r = (1/r)[∇·(r σ)]_r − σ_θθ/r carries the deviator. Momentum and energy
//! pair terms are the planar ones with the weights μ = m/2π and η' = r ρ, so their
//! exchange is exact pair by pair, and the hoop force and hoop work cancel particle
//! by particle: total energy is conserved to round-off.
//!
//! The axis: mirror ghosts across r = 0 continue η' = rρ and r σ as the odd
//! functions of r they are (a ghost at −r carries −μ and −η'), so Σ μ_j ∇W_ij
//! estimates ∇η' = ρ ê_r across the axis instead of the kink of |r|ρ; the viscosity
//! uses |μ_j| (a ghost must repel its source). Every 1/r uses r no smaller than
//! `AXIS_FLOOR` times the smallest initial h (a lattice never puts a node closer
//! than half a spacing, about 0.4 h, so the floor only catches a node driven onto
//! the axis).

use crate::pair_view::PairView;

/// Which geometry a scene's coordinates stand for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Geometry {
    /// Cartesian: 1-D uniaxial strain, 2-D plane strain.
    #[default]
    Planar,
    /// 2-D axisymmetric: x = r ≥ 0, y = z, masses are rings (kg).
    Axisymmetric,
}

/// Smallest radius (in units of the smallest initial h) any 1/r is taken at.
pub const AXIS_FLOOR: f64 = 0.05;

/// The planar view of the owners turned into the area-weighted one: μ = m/2π,
/// η' = r ρ, σ/ρ² → r σ/η'² = σ/(ρ² r) (and the artificial and damaged stress alike).
pub fn owners_to_ring_view<const D: usize>(view: &mut PairView<D>, n_owners: usize, floor: f64) {
    let inv_two_pi = 1.0 / (2.0 * std::f64::consts::PI);
    for i in 0..n_owners {
        let r = view.position[i][0].max(floor);
        view.mass[i] *= inv_two_pi;
        view.density[i] *= r;
        view.stress_over_rho2[i] /= r;
        view.artificial_stress[i] /= r;
        if let Some(c) = view.contact_pressure_over_rho2.get_mut(i) {
            *c /= r;
        }
        if let Some(t) = view.damaged_stress_over_rho2.get_mut(i) {
            *t /= r;
        }
    }
}

/// Gives ghosts on the far side of the axis the odd continuation of the ring
/// fields: a mirrored copy keeps its source's sign, so the sign is flipped where it
/// disagrees with the side of the axis the ghost is on.
pub fn continue_ghosts_across_axis<const D: usize>(view: &mut PairView<D>, n_owners: usize) {
    for k in n_owners..view.position.len() {
        if (view.position[k][0] < 0.0) != (view.density[k] < 0.0) {
            view.mass[k] = -view.mass[k];
            view.density[k] = -view.density[k];
            view.stress_over_rho2[k] = -view.stress_over_rho2[k];
            view.artificial_stress[k] = -view.artificial_stress[k];
            if let Some(c) = view.contact_pressure_over_rho2.get_mut(k) {
                *c = -*c;
            }
            if let Some(t) = view.damaged_stress_over_rho2.get_mut(k) {
                *t = -*t;
            }
        }
    }
}
