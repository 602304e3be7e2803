//! The artificial stress package: artificial stress against the tensile instability
//! (Monaghan 2000; Gray, Monaghan & Swift 2001, CMAME 190:6641): R = -ε σ⁺ in the
//! principal frame, rotated back, so that particles under tension repel at close
//! range by f_ij^n (R_i + R_j).

use super::PhysicsPackage;
use crate::tensor::{Tensor, symmetric_eigen, symmetric_eigenvalues};

/// Gray, Monaghan & Swift (2001) artificial stress against the tensile instability.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct ArtificialStress {
    pub epsilon: f64,
    pub exponent: f64,
}

impl Default for ArtificialStress {
    fn default() -> Self {
        ArtificialStress {
            epsilon: 0.3,
            exponent: 4.0,
        }
    }
}

impl PhysicsPackage for ArtificialStress {
    const NAME: &'static str = "artificial_stress";
}

/// R for a particle of total stress σ (tension positive): R'_aa = -ε σ'_aa where
/// σ'_aa > 0, zero otherwise (the caller divides by ρ²).
pub fn repulsive_term<const D: usize>(a: &ArtificialStress, sigma: &Tensor<D>) -> Tensor<D> {
    // Under compression nothing is countered: the eigenvalues (bit for bit those of
    // the full decomposition) settle it without the eigenvectors' atan2 and sin/cos.
    let principal =
        symmetric_eigenvalues(sigma).map(|s| if s > 0.0 { -a.epsilon * s } else { 0.0 });
    if principal.iter().all(|&r| r == 0.0) {
        return Tensor::<D>::zeros();
    }
    if D == 2 {
        // Closed form, no atan2 or sin/cos: with h = (σxx - σyy)/2, b = σxy and
        // r = √(h² + b²), the projector on the first principal direction is
        // P1 = [(r + h), b; b, (r - h)]/(2r), and R = p2 I + (p1 - p2) P1.
        let (a, b, d) = (
            sigma[(0, 0)],
            0.5 * (sigma[(0, 1)] + sigma[(1, 0)]),
            sigma[(1, 1)],
        );
        let (p1, p2) = (principal[0], principal[1]);
        let half_diff = 0.5 * (a - d);
        let radius = (half_diff * half_diff + b * b).sqrt();
        let mut r = Tensor::<D>::identity() * p2;
        if radius > 0.0 {
            let k = (p1 - p2) / (2.0 * radius);
            r[(0, 0)] += k * (radius + half_diff);
            r[(1, 1)] += k * (radius - half_diff);
            r[(0, 1)] = k * b;
            r[(1, 0)] = k * b;
        }
        return r;
    }
    let (_, vecs) = symmetric_eigen(sigma);
    vecs * Tensor::<D>::from_diagonal(&principal) * vecs.transpose()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_tensile_principal_stresses_are_countered() {
        let a = ArtificialStress {
            epsilon: 0.3,
            exponent: 4.0,
        };
        // Principal stresses +2 (along (1,1)/√2) and -4 (along (1,-1)/√2).
        let sigma = Tensor::<2>::new(-1.0, 3.0, 3.0, -1.0);
        let r = repulsive_term(&a, &sigma);
        // R = -0.3·2 n nᵀ with n = (1,1)/√2.
        let expected = Tensor::<2>::new(-0.3, -0.3, -0.3, -0.3);
        assert!((r - expected).norm() < 1e-12, "{r}");
        assert_eq!(
            repulsive_term(&a, &Tensor::<2>::new(-1.0, 0.0, 0.0, -2.0)),
            Tensor::<2>::zeros()
        );
        // The closed form agrees with the decomposition, tension in one or both
        // directions, isotropic or nearly so, and on the axes.
        for sigma in [
            Tensor::<2>::new(3.0, 1.0, 1.0, 2.0),
            Tensor::<2>::new(2.0, 0.0, 0.0, 2.0),
            Tensor::<2>::new(2.0, 1e-12, 1e-12, 2.0),
            Tensor::<2>::new(5.0, 0.0, 0.0, -1.0),
            Tensor::<2>::new(-1.0, 0.0, 0.0, 5.0),
            Tensor::<2>::new(1e8, -4e7, -4e7, -3e8),
        ] {
            let (vals, vecs) = crate::tensor::symmetric_eigen(&sigma);
            let p = vals.map(|s| if s > 0.0 { -a.epsilon * s } else { 0.0 });
            let by_vectors = vecs * Tensor::<2>::from_diagonal(&p) * vecs.transpose();
            let closed = repulsive_term(&a, &sigma);
            assert!(
                (closed - by_vectors).norm() <= 1e-14 * sigma.norm(),
                "{sigma}: {closed} vs {by_vectors}"
            );
        }
    }
}
