//! The energy budget: kinetic and internal energy of the particles, and the power
//! delivered from outside: by prescribed motions through the boundary and by the
//! packages' external forces.

use super::reductions::ordered_sum;
use crate::physics::{Derivative, Physics};
use crate::state::{FREE, ParticleState};

/// Energy of the particles and the work done on them from outside, by boundaries and
/// external forces (J, per unit depth in 2-D and per unit area in 1-D).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyBudget {
    pub kinetic: f64,
    pub internal: f64,
    pub boundary_work: f64,
}

impl EnergyBudget {
    /// The particles' energies at state `s`, beside the boundary work done so far.
    pub(crate) fn of<const D: usize>(s: &ParticleState<D>, boundary_work: f64) -> Self {
        let [kinetic, internal] = ordered_sum(s.len(), |i| {
            [
                0.5 * s.mass[i] * s.velocity[i].norm_squared(),
                s.mass[i] * s.specific_internal_energy[i],
            ]
        });
        EnergyBudget {
            kinetic,
            internal,
            boundary_work,
        }
    }

    pub fn total(&self) -> f64 {
        self.kinetic + self.internal
    }
}

/// Power delivered by prescribed motions: the SPH force on a held particle is
/// discarded, so -Σ_held m a·v flows in through the boundary.
pub(crate) fn held_power<const D: usize>(
    s: &ParticleState<D>,
    derivatives: &[Derivative<D>],
) -> f64 {
    let [p] = ordered_sum(s.len(), |i| {
        if s.motion[i] != FREE {
            [-s.mass[i] * derivatives[i].acceleration.dot(&s.velocity[i])]
        } else {
            [0.0]
        }
    });
    p
}

/// Power delivered from outside: by prescribed motions (`held_power`) and by the
/// active packages' external forces.
pub(crate) fn external_power<const D: usize>(
    physics: &Physics,
    s: &ParticleState<D>,
    derivatives: &[Derivative<D>],
) -> f64 {
    let held = held_power(s, derivatives);
    match physics.packages.external_power(s) {
        Some(p) => held + p,
        None => held,
    }
}
