//! The physics packages and the pair loop that evaluates them together.
//!
//! Each package lives in its own file with its per-particle and per-pair terms and
//! its time-step vote. An evaluation runs one pre-pass over the owners (`owners`:
//! material response and the owner part of the pair view), one pair loop over the
//! neighbour lists (`pair_loop`: every term of every active package fused, so the
//! kernel is evaluated once per pair) and the per-particle terms that follow from the
//! sums. Sums run over each particle's sorted neighbour list, so results are
//! identical at any thread count.

pub mod artificial_stress;
pub mod hydro;
mod owners;
mod pair_loop;
pub mod stress;
mod summation;
pub mod viscosity;

pub use owners::{fill_owner_view, material_response, material_response_into, par_copy};
pub use pair_loop::{pair_loop, pair_loop_into};
pub use summation::summation_density;

use crate::kernel::Kernel;
use crate::scene::{ArtificialStress, ArtificialViscosity, DensityUpdate, Package};
use crate::tensor::{Tensor, Vector};

/// The packages of a scene, resolved into switches for the pair loop.
#[derive(Clone, Debug)]
pub struct Physics {
    pub kernel: Kernel,
    pub density: DensityUpdate,
    pub strength: bool,
    pub plasticity: bool,
    pub viscosity: Option<ArtificialViscosity>,
    pub artificial_stress: Option<ArtificialStress>,
    pub xsph: Option<f64>,
    pub gradient_correction: bool,
    pub damage: Option<crate::damage::DamageOptions>,
    pub h_over_spacing: f64,
    pub cfl: f64,
    /// Area-weighted (r, z) pair view (see `geometry`); set from the scene.
    pub axisymmetric: bool,
    /// Pairs of two materials exchange compressive pressure only (`Package::SlidingInterfaces`).
    pub sliding_interfaces: bool,
}

impl Physics {
    /// Whether the pair loop couples the damage of the two nodes (pair-max).
    #[inline]
    pub fn pair_max_coupling(&self) -> bool {
        matches!(
            self.damage,
            Some(crate::damage::DamageOptions {
                coupling: crate::damage::DamageCoupling::PairMax,
                ..
            })
        )
    }

    pub fn from_packages(
        packages: &[Package],
        kernel: Kernel,
        h_over_spacing: f64,
        cfl: f64,
    ) -> Self {
        let mut p = Physics {
            kernel,
            density: DensityUpdate::Continuity,
            strength: false,
            plasticity: false,
            viscosity: None,
            artificial_stress: None,
            xsph: None,
            gradient_correction: false,
            damage: None,
            h_over_spacing,
            cfl,
            axisymmetric: false,
            sliding_interfaces: false,
        };
        for pkg in packages {
            match pkg {
                Package::Hydro { density } => p.density = *density,
                Package::DeviatoricStress => p.strength = true,
                Package::Plasticity => p.plasticity = true,
                Package::ArtificialViscosity(av) => p.viscosity = Some(*av),
                Package::ArtificialStress(s) => p.artificial_stress = Some(*s),
                Package::Xsph { epsilon } => p.xsph = Some(*epsilon),
                Package::VelocityGradientCorrection => p.gradient_correction = true,
                Package::TensileDamage(options) => p.damage = Some(*options),
                Package::SlidingInterfaces => p.sliding_interfaces = true,
            }
        }
        p
    }
}
/// Material response of one owner particle at the evaluated state.
#[derive(Clone, Copy, Debug, Default)]
pub struct Response {
    pub pressure: f64,
    pub sound_speed: f64,
    pub shear_modulus: f64,
    pub yield_stress: f64,
}

/// Time derivatives of one owner particle, and what it says about the time step.
#[derive(Clone, Copy, Debug)]
pub struct Derivative<const D: usize> {
    pub acceleration: Vector<D>,
    pub density_rate: f64,
    pub energy_rate: f64,
    pub stress_rate: Tensor<D>,
    pub velocity_gradient: Tensor<D>,
    /// XSPH correction to the advection velocity.
    pub xsph: Vector<D>,
    /// Largest viscous μ_ij over the neighbours (for the viscous time step).
    pub max_mu: f64,
    pub neighbours: u32,
    /// -Σ V_j v_ij·∇W over partners of another material (sliding interfaces): their
    /// part of ∇·v, which `velocity_gradient` leaves out.
    pub interface_divergence: f64,
}

impl<const D: usize> Default for Derivative<D> {
    // Called once per owner by the pair loop, which lives in another module: inline,
    // so that each codegen unit holds its own copy.
    #[inline]
    fn default() -> Self {
        Derivative {
            acceleration: Vector::<D>::zeros(),
            density_rate: 0.0,
            energy_rate: 0.0,
            stress_rate: Tensor::<D>::zeros(),
            velocity_gradient: Tensor::<D>::zeros(),
            xsph: Vector::<D>::zeros(),
            max_mu: 0.0,
            neighbours: 0,
            interface_divergence: 0.0,
        }
    }
}

/// The smallest time step asked for, by whom and for which particle.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeStepVote {
    pub dt: f64,
    pub package: &'static str,
    pub particle: usize,
}
