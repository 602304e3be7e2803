//! The time-step votes of the packages after an evaluation: the Courant step, the
//! viscous step and the acceleration step, each package's smallest.

use super::reductions::first_smallest_each;
use crate::physics::{
    Derivative, Physics, Response, TimeStepVote, artificial_viscosity as viscosity, hydro,
};
use crate::state::{FREE, ParticleState};

/// The smallest time step any package asks for at state `s`. Each package's smallest
/// dt (first particle among equals) replaces the vote if strictly smaller: what
/// one-particle-at-a-time loops would choose. The three packages are scanned in one
/// pass.
pub(crate) fn vote<const D: usize>(
    physics: &Physics,
    s: &ParticleState<D>,
    response: &[Response],
    derivatives: &[Derivative<D>],
) -> TimeStepVote {
    let [courant, viscous, acceleration] = first_smallest_each(s.len(), |i| {
        let viscous = physics
            .packages
            .artificial_viscosity
            .as_ref()
            .and_then(|av| {
                (derivatives[i].max_mu > 0.0).then(|| {
                    viscosity::viscous_dt(
                        av,
                        physics.cfl,
                        s.smoothing_length[i],
                        response[i].sound_speed,
                        derivatives[i].max_mu,
                    )
                })
            });
        let acceleration = if s.motion[i] != FREE {
            None
        } else {
            let a = derivatives[i].acceleration.norm();
            // Monaghan (1992): dt ≤ 0.25 √(h/|a|).
            (a > 0.0).then(|| 0.25 * (s.smoothing_length[i] / a).sqrt())
        };
        [
            Some(hydro::courant_dt(physics, s, response, i)),
            viscous,
            acceleration,
        ]
    });
    let (dt, particle) = courant.unwrap_or((f64::INFINITY, 0));
    let mut vote = TimeStepVote {
        dt,
        package: "hydro",
        particle,
    };
    for (best, package) in [
        (viscous, "artificial_viscosity"),
        (acceleration, "acceleration"),
    ] {
        if let Some((dt, particle)) = best.filter(|&(dt, _)| dt < vote.dt) {
            vote = TimeStepVote {
                dt,
                package,
                particle,
            };
        }
    }
    vote
}
