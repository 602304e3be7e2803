//! Damage growth at one node over one step: the local strain from the undamaged
//! stress, the flaws it activates, and the crack growth they drive.

use crate::damage::{self, DamageOptions, FailureStrain, GrowthRadius};
use crate::flaws::Flaws;
use crate::tensor::{self, Tensor};

/// What damage grows by over one step: the scene's damage law and flaws, the kernel
/// extent (for a growth radius of `extent · h`) and the step.
pub(crate) struct DamageGrowth<'a> {
    pub options: &'a DamageOptions,
    pub flaws: &'a Flaws,
    pub extent: f64,
    pub dt: f64,
}

/// A node's state that its damage grows from: density, EOS pressure and squared
/// sound speed, shear modulus, the (undamaged) deviator, plastic strain, smoothing
/// length, and its id (which names its flaws).
pub(crate) struct NodeLoad<'a, const D: usize> {
    pub density: f64,
    pub pressure: f64,
    pub sound_speed2: f64,
    pub shear_modulus: f64,
    pub deviator: &'a Tensor<D>,
    pub plastic_strain: f64,
    pub smoothing_length: f64,
    pub id: u32,
}

impl DamageGrowth<'_> {
    /// The node's damage `d` after the step.
    #[inline]
    pub(crate) fn grown<const D: usize>(&self, d: f64, node: &NodeLoad<'_, D>) -> f64 {
        let DamageGrowth {
            options,
            flaws,
            extent,
            dt,
        } = *self;
        let NodeLoad {
            density: rho,
            pressure: p,
            sound_speed2: c2,
            shear_modulus: g,
            deviator: sdev,
            plastic_strain: plastic,
            smoothing_length: h,
            id,
        } = *node;
        let bulk = rho * c2;
        let young = damage::young_modulus(bulk, g);
        if young <= 0.0 {
            return d;
        }
        // Undamaged stress: the state keeps S and the EOS pressure unreduced.
        let sigma = sdev - Tensor::<D>::identity() * p;
        let (szz, mult) = tensor::out_of_plane_deviator(sdev);
        let out_of_plane = if mult > 0.0 {
            szz - p
        } else {
            f64::NEG_INFINITY
        };
        let tension = damage::max_principal_stress(&sigma, out_of_plane);
        let strain = match options.failure_strain {
            FailureStrain::Stress => tension / young,
            FailureStrain::PseudoPlastic if tension > 0.0 => tension / young + plastic,
            FailureStrain::PseudoPlastic => tension / young,
        };
        let thresholds = flaws.of(id as usize);
        let n_active = damage::active_flaws(thresholds, strain);
        let c_l = ((bulk + 4.0 / 3.0 * g) / rho).sqrt();
        let crack_speed = options.crack_speed_fraction * c_l;
        let radius = match options.growth_radius {
            GrowthRadius::KernelExtent => extent * h,
            GrowthRadius::SmoothingLength => h,
            GrowthRadius::ActiveFlawSpacing => {
                let w = options
                    .weibull
                    .as_ref()
                    .expect("the scene builder gives the Weibull law with active_flaw_spacing");
                // The density k ε^m counts every active flaw: the rate is c_g/R_s, not
                // n_act c_g/R_s.
                let rate = crack_speed / damage::active_flaw_radius(w, strain);
                return damage::grow_at_rate(d, n_active, thresholds.len(), rate, dt);
            }
        };
        damage::grow(d, n_active, thresholds.len(), crack_speed, radius, dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A node starts to damage exactly when its local strain σ_t/E passes its weakest
    /// flaw, and then at d(D^(1/3))/dt = c_g/h (hydrostatic tension σ: σ_t = σ in and
    /// out of the plane).
    #[test]
    fn damage_starts_when_the_strain_passes_the_weakest_flaw() {
        let options = crate::damage::DamageOptions::default();
        let threshold = 2e-3;
        let flaws = crate::flaws::Flaws {
            start: vec![0, 2],
            thresholds: vec![threshold, 5e-3],
        };
        let (rho, c2, g, h, dt) = (7900.0, 4570.0f64.powi(2), 77e9, 2e-3, 1e-8);
        let bulk = rho * c2;
        let young = crate::damage::young_modulus(bulk, g);
        let sdev = Tensor::<2>::zeros();
        let growth = DamageGrowth {
            options: &options,
            flaws: &flaws,
            extent: 2.0,
            dt,
        };
        let node = |p: f64| NodeLoad {
            density: rho,
            pressure: p,
            sound_speed2: c2,
            shear_modulus: g,
            deviator: &sdev,
            plastic_strain: 0.0,
            smoothing_length: h,
            id: 0,
        };
        let at = |strain: f64| {
            let p = -strain * young;
            growth.grown(0.0, &node(p))
        };
        assert_eq!(at(threshold * (1.0 - 1e-9)), 0.0, "below its weakest flaw");
        let d = at(threshold * (1.0 + 1e-9));
        let c_l = ((bulk + 4.0 / 3.0 * g) / rho).sqrt();
        let expected = (dt * 0.4 * c_l / h).powi(3);
        assert!((d / expected - 1.0).abs() < 1e-12, "{d} against {expected}");
        // Capped at one active flaw of two: D ≤ ½.
        let mut d = 0.0;
        for _ in 0..10_000 {
            let p = -3e-3 * young;
            d = growth.grown(d, &node(p));
        }
        assert!((d - 0.5).abs() < 1e-12, "{d}");
    }
}
