//! Struct-of-arrays particle state.

use crate::tensor::{Tensor, Vector};

/// Per-particle fields, one vector per field, all in SI units. In 2-D planar runs
/// extensive quantities are per unit depth (mass in kg/m), in 1-D per unit area.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ParticleState<const D: usize> {
    pub position: Vec<Vector<D>>,
    pub velocity: Vec<Vector<D>>,
    pub mass: Vec<f64>,
    pub density: Vec<f64>,
    pub specific_internal_energy: Vec<f64>,
    pub smoothing_length: Vec<f64>,
    /// In-plane block of the trace-free deviatoric stress; the out-of-plane part follows
    /// from `tensor::out_of_plane_deviator`.
    pub deviatoric_stress: Vec<Tensor<D>>,
    /// Equivalent plastic strain.
    pub plastic_strain: Vec<f64>,
    /// Scalar tensile damage D ∈ [0, 1].
    pub damage: Vec<f64>,
    pub material: Vec<u16>,
    /// Index of the boundary motion that prescribes the velocity, or `FREE`.
    pub motion: Vec<u16>,
    /// Creation index, kept through any reordering: outputs are written in this order.
    pub id: Vec<u32>,
}

/// `motion` value of a particle whose velocity is not prescribed.
pub const FREE: u16 = u16::MAX;

impl<const D: usize> ParticleState<D> {
    pub fn len(&self) -> usize {
        self.position.len()
    }

    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Appends one particle at rest with zero stress.
    #[allow(clippy::too_many_arguments)]
    pub fn push(
        &mut self,
        position: Vector<D>,
        velocity: Vector<D>,
        mass: f64,
        density: f64,
        energy: f64,
        h: f64,
        material: u16,
    ) {
        self.id.push(self.position.len() as u32);
        self.position.push(position);
        self.velocity.push(velocity);
        self.mass.push(mass);
        self.density.push(density);
        self.specific_internal_energy.push(energy);
        self.smoothing_length.push(h);
        self.deviatoric_stress.push(Tensor::<D>::zeros());
        self.plastic_strain.push(0.0);
        self.damage.push(0.0);
        self.material.push(material);
        self.motion.push(FREE);
    }

    pub fn is_held(&self, i: usize) -> bool {
        self.motion[i] != FREE
    }
}
