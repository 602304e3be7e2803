//! The sliding interfaces package: frictionless, separable contact between
//! materials. A pair of nodes of two materials exchanges only compressive pressure,
//! max(P, 0) (no deviatoric stress, no tension, no artificial stress), and the
//! artificial viscosity of its approach along the contact normal; the slip enters
//! neither node's velocity gradient, and the density rate counts only the normal
//! approach of the other body's swept volume. Without it, SPH bonds materials, and
//! nodes sliding past each other within the kernel support feel the viscosity of
//! every approaching pair as a drag and a push. The pair terms are in the fused pair
//! loop; the contact normals are here.

use super::PhysicsPackage;
use crate::kernel::Kernel;
use crate::neighbours::NeighbourList;
use crate::pair_view::PairView;
use crate::tensor::Vector;
use rayon::prelude::*;

/// Frictionless, separable contact between materials.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SlidingInterfaces {}

impl PhysicsPackage for SlidingInterfaces {
    const NAME: &'static str = "sliding_interfaces";
}

/// Interface normals of the owners that have a partner of another material: the
/// outward normal of the node's own body, g_i = -Σ_j V_j ∇_i W_ij over partners of
/// its own material (the gradient of its colour function), which points towards the
/// interface. Taken from the node's own material, which does not slip past it, the
/// normal stays put while the other lattice passes; one taken from the other
/// material tilts back and forth at the passing frequency and leaks slip into the
/// normal approach. Zero for nodes away from interfaces.
pub(super) fn interface_normals<const D: usize>(
    kernel: Kernel,
    view: &mut PairView<D>,
    neighbours: &NeighbourList,
    n_owners: usize,
) {
    let extent = kernel.extent();
    let mut normals = std::mem::take(&mut view.interface_normal);
    normals.resize(view.position.len(), Vector::<D>::zeros());
    let v = &*view;
    normals[..n_owners]
        .par_iter_mut()
        .with_min_len(512)
        .enumerate()
        .for_each(|(i, n)| {
            // (r, h̄) of a partner within the support.
            let within = |j: usize| {
                let r = (v.position[i] - v.position[j]).norm();
                let h = 0.5 * (v.smoothing_length[i] + v.smoothing_length[j]);
                (r > 0.0 && r < extent * h).then_some((r, h))
            };
            // Most nodes face no other material: one cheap scan settles them.
            let faces_another = neighbours
                .of(i)
                .iter()
                .any(|&j| v.material[j as usize] != v.material[i] && within(j as usize).is_some());
            let mut outward = Vector::<D>::zeros();
            if faces_another {
                for &j in neighbours.of(i) {
                    let j = j as usize;
                    if v.material[j] != v.material[i] {
                        continue;
                    }
                    let Some((r, h)) = within(j) else { continue };
                    let (_, dw) = kernel.value_and_derivative(r, h, D);
                    outward -= (v.position[i] - v.position[j]) * (v.volume[j].abs() * dw / r);
                }
            }
            *n = outward;
        });
    view.interface_normal = normals;
}
