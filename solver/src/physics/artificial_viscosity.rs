//! The artificial viscosity package: Monaghan-Gingold viscosity (Monaghan & Gingold
//! 1983; Monaghan 1992) and the time step it allows.

use super::{Evaluated, PhysicsPackage};
use crate::tensor::Vector;

/// Monaghan-Gingold (1983) artificial viscosity.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct ArtificialViscosity {
    pub alpha: f64,
    pub beta: f64,
    /// η² in μ_ij = h v·r/(r² + η² h²): keeps μ finite for close pairs.
    pub eta2: f64,
}

impl Default for ArtificialViscosity {
    fn default() -> Self {
        ArtificialViscosity {
            alpha: 1.0,
            beta: 2.0,
            eta2: 0.01,
        }
    }
}

impl PhysicsPackage for ArtificialViscosity {
    const NAME: &'static str = "artificial_viscosity";

    /// The viscous step of a particle with approaching neighbours.
    #[inline]
    fn time_step<const D: usize>(&self, at: &Evaluated<'_, D>, i: usize) -> Option<f64> {
        let max_mu = at.derivatives[i].max_mu;
        (max_mu > 0.0).then(|| {
            viscous_dt(
                self,
                at.cfl,
                at.state.smoothing_length[i],
                at.response[i].sound_speed,
                max_mu,
            )
        })
    }
}

/// Π_ij = (-α c̄ μ + β μ²)/ρ̄ for approaching pairs, μ = h v_ij·r_ij/(r² + η²h²).
/// Returns (Π_ij, |μ_ij|).
#[inline]
pub fn monaghan_gingold<const D: usize>(
    av: &ArtificialViscosity,
    vij: &Vector<D>,
    rij: &Vector<D>,
    h: f64,
    mean_sound_speed: f64,
    mean_density: f64,
) -> (f64, f64) {
    let vr = vij.dot(rij);
    if vr >= 0.0 {
        return (0.0, 0.0);
    }
    let mu = h * vr / (rij.norm_squared() + av.eta2 * h * h);
    (
        (-av.alpha * mean_sound_speed * mu + av.beta * mu * mu) / mean_density,
        -mu,
    )
}

/// Viscous time-step limit dt = C h / (c + 0.6 (α c + β max μ)) (Monaghan 1992,
/// ARA&A 30:543, for a particle with approaching neighbours.
#[inline]
pub fn viscous_dt(
    av: &ArtificialViscosity,
    cfl: f64,
    h: f64,
    sound_speed: f64,
    max_mu: f64,
) -> f64 {
    cfl * h / (sound_speed + 0.6 * (av.alpha * sound_speed + av.beta * max_mu))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viscosity_acts_only_on_approaching_pairs() {
        let av = ArtificialViscosity::default();
        let r = Vector::<1>::new(0.01);
        let (pi_sep, _) = monaghan_gingold(&av, &Vector::<1>::new(1.0), &r, 0.01, 100.0, 1.0);
        assert_eq!(pi_sep, 0.0);
        // Approaching at 1 m/s, r = h: μ = -1/1.01, Π = (α c |μ| + β μ²)/ρ > 0.
        let (pi, mu) = monaghan_gingold(&av, &Vector::<1>::new(-1.0), &r, 0.01, 100.0, 1.0);
        let m = 1.0 / 1.01;
        assert!((mu - m).abs() < 1e-12);
        assert!((pi - (100.0 * m + 2.0 * m * m)).abs() < 1e-9);
    }
}
