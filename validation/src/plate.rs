//! Thin cantilever plate: first bending mode.
//!
//! J. P. Gray, J. J. Monaghan & R. P. Swift, "SPH elastic dynamics", Comput. Methods
//! Appl. Mech. Engrg. 190 (2001) 6641-6662, §6.2: a plate clamped at x = 0, free at
//! x = L, thickness H, oscillating in its first mode with ω² = E H² k⁴ / (12 ρ (1-ν²))
//! (thin-plate theory, e.g. Landau & Lifshitz, Theory of Elasticity, §25), kL the first
//! root of cos kL cosh kL = -1.

use crate::roots::bisect;

/// First root of cos x cosh x = -1 (clamped-free beam), to double precision.
pub const CANTILEVER_KL: f64 = 1.875_104_068_711_961;

/// Computes the first root of cos x cosh x = -1 by bisection on [1.5, 2.5], written
/// as cos x + 1/cosh x = 0 (same roots, no overflow).
pub fn cantilever_kl() -> f64 {
    bisect(|x| x.cos() + 1.0 / x.cosh(), 1.5, 2.5).expect("root of cos x cosh x = -1 bracketed")
}

/// First-mode angular frequency ω (rad/s) of a cantilever plate of free length `length`,
/// thickness `thickness`, Young's modulus `young`, density `density` and Poisson ratio
/// `poisson`: ω² = E H² k⁴ / (12 ρ (1 - ν²)), k = 1.875104/L (Gray et al. 2001).
pub fn plate_angular_frequency(
    young: f64,
    thickness: f64,
    density: f64,
    poisson: f64,
    length: f64,
) -> f64 {
    let k = CANTILEVER_KL / length;
    (young * thickness * thickness * k.powi(4) / (12.0 * density * (1.0 - poisson * poisson)))
        .sqrt()
}

/// First-mode period 2π/ω (s); arguments as [`plate_angular_frequency`].
pub fn plate_period(young: f64, thickness: f64, density: f64, poisson: f64, length: f64) -> f64 {
    2.0 * std::f64::consts::PI / plate_angular_frequency(young, thickness, density, poisson, length)
}

/// First-mode shape of the clamped-free beam at `x` ∈ [0, L], normalised to 1 at the
/// free end: (M(cos kx - cosh kx) - N(sin kx - sinh kx))/Q with M = sin kL + sinh kL,
/// N = cos kL + cosh kL, Q = 2(cos kL sinh kL - sin kL cosh kL) (Gray et al. 2001).
pub fn cantilever_mode_shape(x: f64, length: f64) -> f64 {
    let kl = CANTILEVER_KL;
    let kx = kl * x / length;
    let m = kl.sin() + kl.sinh();
    let n = kl.cos() + kl.cosh();
    let q = 2.0 * (kl.cos() * kl.sinh() - kl.sin() * kl.cosh());
    (m * (kx.cos() - kx.cosh()) - n * (kx.sin() - kx.sinh())) / q
}

/// Gray et al.'s initial transverse velocity v_y(x) = V_f c · shape(x): `v_f` the
/// dimensionless amplitude, `c` the sound speed they scale it with (m/s).
pub fn cantilever_initial_velocity(x: f64, length: f64, v_f: f64, c: f64) -> f64 {
    v_f * c * cantilever_mode_shape(x, length)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn root_of_clamped_free_equation() {
        let r = cantilever_kl();
        assert_relative_eq!(r, 1.875104, epsilon = 1e-6);
        assert_relative_eq!(r, CANTILEVER_KL, epsilon = 1e-14);
        assert!((r.cos() * r.cosh() + 1.0).abs() < 1e-13);
    }

    /// Hand value: k = 9.37552 /m, k⁴ = 7726.5, E H² = 800, 12 ρ (1-ν²) = 10103.9,
    /// ω² = 611.76, ω = 24.734 rad/s, period 0.25403 s.
    #[test]
    fn gray_plate_frequency() {
        let w = plate_angular_frequency(2e6, 0.02, 1000.0, 0.3975, 0.2);
        assert_relative_eq!(w, 24.734, max_relative = 1e-4);
        assert_relative_eq!(
            plate_period(2e6, 0.02, 1000.0, 0.3975, 0.2),
            0.25403,
            max_relative = 1e-4
        );
    }

    #[test]
    fn mode_shape_boundary_conditions() {
        let l = 0.2;
        let d = 1e-4 * l;
        let f = |x: f64| cantilever_mode_shape(x, l);
        // Clamped end: zero displacement and slope (one-sided slope, O(d)).
        assert!(f(0.0).abs() < 1e-15);
        assert!(((f(d) - f(0.0)) / d).abs() < 1e-3);
        // Free end: normalised to 1, zero moment (w'') and shear (w''') at x = L,
        // relative to their clamped-end scale k²·O(1).
        assert_relative_eq!(f(l), 1.0, epsilon = 1e-12);
        let d = 1e-3 * l;
        let w2 = |x: f64| (f(x + d) - 2.0 * f(x) + f(x - d)) / (d * d);
        let k2 = (CANTILEVER_KL / l).powi(2);
        assert!(w2(l).abs() / k2 < 1e-3, "moment {}", w2(l) / k2);
        assert!(w2(0.0).abs() / k2 > 0.5);
        let w3 = (w2(l + d) - w2(l - d)) / (2.0 * d);
        assert!(w3.abs() / k2.powf(1.5) < 1e-3);
        // Monotone from clamp to tip.
        let mut prev = f(0.0);
        for i in 1..=100 {
            let v = f(l * i as f64 / 100.0);
            assert!(v > prev);
            prev = v;
        }
        assert_relative_eq!(
            cantilever_initial_velocity(l, l, 0.01, 50.0),
            0.5,
            max_relative = 1e-12
        );
    }
}
