//! Summed density: ρ from the kernel sum over the neighbours, with the grad-h factor.

use crate::kernel::Kernel;
use crate::neighbours::NeighbourList;
use crate::pair_view::PairView;
use rayon::prelude::*;

/// Summation density with each particle's own h, ρ_i = Σ_j m_j W(r_ij, h_i), and the
/// grad-h factor Ω_i = 1 + h_i/(D ρ_i) Σ_j m_j ∂W/∂h (Price 2012, J. Comput. Phys.
/// 231:759, eq. 95 with h ∝ ρ^(-1/D)).
pub fn summation_density<const D: usize>(
    kernel: Kernel,
    view: &PairView<D>,
    neighbours: &NeighbourList,
    n_owners: usize,
) -> Vec<(f64, f64)> {
    (0..n_owners)
        .into_par_iter()
        .map(|i| {
            let (xi, hi) = (view.position[i], view.smoothing_length[i]);
            let w0 = kernel.value(0.0, hi, D);
            let mut rho = view.mass[i] * w0;
            // ∂W/∂h = -(D W + r dW/dr)/h.
            let mut drho_dh = -view.mass[i] * D as f64 * w0 / hi;
            for &j in neighbours.of(i) {
                let j = j as usize;
                let r2 = (xi - view.position[j]).norm_squared();
                let support = kernel.extent() * hi.max(view.smoothing_length[j]);
                if !(r2 < support * support) {
                    continue;
                }
                let r = r2.sqrt();
                let (w, dw) = kernel.value_and_derivative(r, hi, D);
                rho += view.mass[j] * w;
                drho_dh -= view.mass[j] * (D as f64 * w + r * dw) / hi;
            }
            let omega = 1.0 + hi / (D as f64 * rho) * drho_dh;
            (rho, omega)
        })
        .collect()
}
