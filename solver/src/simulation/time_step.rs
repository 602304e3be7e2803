//! The time-step vote after an evaluation: each package's smallest step (the Courant
//! step of hydro, the viscous step, ...) and the acceleration step.

use super::reductions::first_smallest_each;
use crate::physics::{Derivative, Evaluated, PackageName, Physics, Response, TimeStepVote};
use crate::state::{FREE, ParticleState};

/// The votes: one per package, in registry order, then the acceleration step.
const VOTES: usize = PackageName::ALL.len() + 1;

/// The smallest time step any package asks for at state `s`. Each vote's smallest
/// dt (first particle among equals) replaces the vote if strictly smaller, in
/// registry order and the acceleration step last: what one-particle-at-a-time loops
/// would choose. Every vote is scanned in one pass.
pub(crate) fn vote<const D: usize>(
    physics: &Physics,
    s: &ParticleState<D>,
    response: &[Response],
    derivatives: &[Derivative<D>],
) -> TimeStepVote {
    let at = Evaluated {
        cfl: physics.cfl,
        state: s,
        response,
        derivatives,
    };
    let best = first_smallest_each::<VOTES>(s.len(), |i| {
        let mut votes = [None; VOTES];
        votes[..VOTES - 1].copy_from_slice(&physics.packages.time_steps(&at, i));
        votes[VOTES - 1] = if s.motion[i] != FREE {
            None
        } else {
            let a = derivatives[i].acceleration.norm();
            // Monaghan (1992): dt ≤ 0.25 √(h/|a|).
            (a > 0.0).then(|| 0.25 * (s.smoothing_length[i] / a).sqrt())
        };
        votes
    });
    let mut vote = TimeStepVote {
        dt: f64::INFINITY,
        package: PackageName::Hydro.as_str(),
        particle: 0,
    };
    let names = PackageName::ALL.iter().map(|n| n.as_str());
    for (best, package) in best.into_iter().zip(names.chain(["acceleration"])) {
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
