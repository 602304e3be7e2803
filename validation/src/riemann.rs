//! Exact Riemann solver for the ideal-gas shock tube.
//!
//! Source: E. F. Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*,
//! 3rd ed., Springer 2009, chapter 4 (pressure functions eq. 4.6-4.8, initial guess
//! §4.3.2, sampling §4.5). The ideal-gas EOS is p = (γ - 1) ρ e.

/// Primitive state of an ideal gas: density (kg/m³), velocity (m/s), pressure (Pa).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GasState {
    /// Density.
    pub rho: f64,
    /// Velocity.
    pub u: f64,
    /// Pressure.
    pub p: f64,
}

impl GasState {
    /// New state from density, velocity and pressure.
    pub fn new(rho: f64, u: f64, p: f64) -> Self {
        Self { rho, u, p }
    }

    /// Sound speed a = √(γ p / ρ).
    pub fn sound_speed(&self, gamma: f64) -> f64 {
        (gamma * self.p / self.rho).sqrt()
    }

    /// Specific internal energy e = p / ((γ - 1) ρ).
    pub fn internal_energy(&self, gamma: f64) -> f64 {
        self.p / ((gamma - 1.0) * self.rho)
    }
}

/// Toro eq. 4.6/4.7: f_K(p) and its derivative, shock branch for p > p_K, rarefaction
/// branch otherwise.
fn pressure_function(p: f64, s: &GasState, gamma: f64) -> (f64, f64) {
    let a = s.sound_speed(gamma);
    if p > s.p {
        let big_a = 2.0 / ((gamma + 1.0) * s.rho);
        let big_b = (gamma - 1.0) / (gamma + 1.0) * s.p;
        let q = (big_a / (p + big_b)).sqrt();
        ((p - s.p) * q, q * (1.0 - 0.5 * (p - s.p) / (big_b + p)))
    } else {
        let pr = p / s.p;
        (
            2.0 * a / (gamma - 1.0) * (pr.powf((gamma - 1.0) / (2.0 * gamma)) - 1.0),
            pr.powf(-(gamma + 1.0) / (2.0 * gamma)) / (s.rho * a),
        )
    }
}

/// Toro §9.5.1 adaptive initial guess (PVRS, two-rarefaction or two-shock).
fn initial_guess(l: &GasState, r: &GasState, gamma: f64) -> f64 {
    let (al, ar) = (l.sound_speed(gamma), r.sound_speed(gamma));
    let p_pv = 0.5 * (l.p + r.p) - 0.125 * (r.u - l.u) * (l.rho + r.rho) * (al + ar);
    let p_pv = p_pv.max(0.0);
    let (p_min, p_max) = (l.p.min(r.p), l.p.max(r.p));
    if p_max / p_min < 2.0 && (p_min..=p_max).contains(&p_pv) {
        p_pv
    } else if p_pv < p_min {
        let z = (gamma - 1.0) / (2.0 * gamma);
        let num = al + ar - 0.5 * (gamma - 1.0) * (r.u - l.u);
        (num / (al / l.p.powf(z) + ar / r.p.powf(z))).powf(1.0 / z)
    } else {
        let gk = |s: &GasState| {
            (2.0 / ((gamma + 1.0) * s.rho) / ((gamma - 1.0) / (gamma + 1.0) * s.p + p_pv)).sqrt()
        };
        let (gl, gr) = (gk(l), gk(r));
        ((gl * l.p + gr * r.p - (r.u - l.u)) / (gl + gr)).max(1e-6 * p_min)
    }
}

/// Star-region pressure and velocity `(p_star, u_star)` of the ideal-gas Riemann
/// problem, by Newton iteration on f_L(p) + f_R(p) + Δu = 0 (Toro eq. 4.5, 4.9).
///
/// # Panics
/// If the data generate vacuum (Toro eq. 4.40: (2/(γ-1))(a_L + a_R) ≤ u_R - u_L) or the
/// iteration does not converge.
pub fn sod_star(left: GasState, right: GasState, gamma: f64) -> (f64, f64) {
    let (al, ar) = (left.sound_speed(gamma), right.sound_speed(gamma));
    assert!(
        2.0 / (gamma - 1.0) * (al + ar) > right.u - left.u,
        "Riemann data generate vacuum"
    );
    let du = right.u - left.u;
    let floor = 1e-14 * left.p.min(right.p);
    let mut p = initial_guess(&left, &right, gamma).max(floor);
    for _ in 0..200 {
        let (fl, dfl) = pressure_function(p, &left, gamma);
        let (fr, dfr) = pressure_function(p, &right, gamma);
        let p_new = (p - (fl + fr + du) / (dfl + dfr)).max(floor);
        let change = 2.0 * (p_new - p).abs() / (p_new + p);
        p = p_new;
        if change < 1e-14 {
            let (fl, _) = pressure_function(p, &left, gamma);
            let (fr, _) = pressure_function(p, &right, gamma);
            return (p, 0.5 * (left.u + right.u) + 0.5 * (fr - fl));
        }
    }
    panic!("exact Riemann solver did not converge");
}

/// Exact solution at position `x` and time `t` for a diaphragm at `x0` separating
/// `left` (x < x0) and `right` at t = 0 (Toro §4.5, Fig. 4.14). For t ≤ 0 the initial
/// data are returned.
pub fn sample(left: GasState, right: GasState, gamma: f64, x0: f64, t: f64, x: f64) -> GasState {
    if t <= 0.0 {
        return if x < x0 { left } else { right };
    }
    let (p_star, u_star) = sod_star(left, right, gamma);
    let s = (x - x0) / t;
    let g1 = (gamma - 1.0) / (gamma + 1.0);
    if s <= u_star {
        let a = left.sound_speed(gamma);
        if p_star > left.p {
            // Left shock, Toro eq. 4.50, 4.52.
            let pr = p_star / left.p;
            let speed = left.u
                - a * ((gamma + 1.0) / (2.0 * gamma) * pr + (gamma - 1.0) / (2.0 * gamma)).sqrt();
            if s <= speed {
                left
            } else {
                GasState::new(left.rho * (pr + g1) / (g1 * pr + 1.0), u_star, p_star)
            }
        } else {
            // Left rarefaction, Toro eq. 4.53-4.56.
            let a_star = a * (p_star / left.p).powf((gamma - 1.0) / (2.0 * gamma));
            if s <= left.u - a {
                left
            } else if s >= u_star - a_star {
                GasState::new(
                    left.rho * (p_star / left.p).powf(1.0 / gamma),
                    u_star,
                    p_star,
                )
            } else {
                let c = 2.0 / (gamma + 1.0) + g1 / a * (left.u - s);
                GasState::new(
                    left.rho * c.powf(2.0 / (gamma - 1.0)),
                    2.0 / (gamma + 1.0) * (a + 0.5 * (gamma - 1.0) * left.u + s),
                    left.p * c.powf(2.0 * gamma / (gamma - 1.0)),
                )
            }
        }
    } else {
        let a = right.sound_speed(gamma);
        if p_star > right.p {
            // Right shock, Toro eq. 4.57, 4.59.
            let pr = p_star / right.p;
            let speed = right.u
                + a * ((gamma + 1.0) / (2.0 * gamma) * pr + (gamma - 1.0) / (2.0 * gamma)).sqrt();
            if s >= speed {
                right
            } else {
                GasState::new(right.rho * (pr + g1) / (g1 * pr + 1.0), u_star, p_star)
            }
        } else {
            // Right rarefaction, Toro eq. 4.60-4.63.
            let a_star = a * (p_star / right.p).powf((gamma - 1.0) / (2.0 * gamma));
            if s >= right.u + a {
                right
            } else if s <= u_star + a_star {
                GasState::new(
                    right.rho * (p_star / right.p).powf(1.0 / gamma),
                    u_star,
                    p_star,
                )
            } else {
                let c = 2.0 / (gamma + 1.0) - g1 / a * (right.u - s);
                GasState::new(
                    right.rho * c.powf(2.0 / (gamma - 1.0)),
                    2.0 / (gamma + 1.0) * (-a + 0.5 * (gamma - 1.0) * right.u + s),
                    right.p * c.powf(2.0 * gamma / (gamma - 1.0)),
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const GAMMA: f64 = 1.4;

    fn sod() -> (GasState, GasState) {
        (GasState::new(1.0, 0.0, 1.0), GasState::new(0.125, 0.0, 0.1))
    }

    /// Star density on each side, sampled just either side of the contact.
    fn star_densities(l: GasState, r: GasState) -> (f64, f64) {
        let (_, u) = sod_star(l, r, GAMMA);
        let t = 1e-3;
        let eps = 1e-9;
        (
            sample(l, r, GAMMA, 0.0, t, (u - eps) * t).rho,
            sample(l, r, GAMMA, 0.0, t, (u + eps) * t).rho,
        )
    }

    /// Toro Table 4.3 (exact star values), tests 1-5: (left, right, p*, u*, ρ*L, ρ*R).
    /// Toro prints 5-6 significant figures; tolerances allow for that rounding.
    #[test]
    fn toro_table_4_3() {
        // Left (ρ, u, p), right (ρ, u, p), p*, u*, ρ*L, ρ*R: one test per row.
        #[rustfmt::skip]
        let cases: [[f64; 10]; 5] = [
            [1.0,     0.0,     1.0,     0.125,   0.0,      0.1,     0.30313, 0.92745,  0.42632, 0.26557],
            [1.0,     -2.0,    0.4,     1.0,     2.0,      0.4,     0.00189, 0.0,      0.02185, 0.02185],
            [1.0,     0.0,     1000.0,  1.0,     0.0,      0.01,    460.894, 19.5975,  0.57506, 5.99924],
            [1.0,     0.0,     0.01,    1.0,     0.0,      100.0,   46.0950, -6.19633, 5.99242, 0.57511],
            [5.99924, 19.5975, 460.894, 5.99242, -6.19633, 46.0950, 1691.64, 8.68975,  14.2823, 31.0426],
        ];
        for [l0, l1, l2, r0, r1, r2, p, u, rl, rr] in cases {
            let l = GasState::new(l0, l1, l2);
            let r = GasState::new(r0, r1, r2);
            let (ps, us) = sod_star(l, r, GAMMA);
            assert_relative_eq!(ps, p, max_relative = 3e-3);
            assert!((us - u).abs() <= 1e-4 * (1.0 + u.abs()), "u* {us} vs {u}");
            let (dl, dr) = star_densities(l, r);
            assert_relative_eq!(dl, rl, max_relative = 3e-4);
            assert_relative_eq!(dr, rr, max_relative = 3e-4);
        }
    }

    #[test]
    fn sod_star_values_tight() {
        let (l, r) = sod();
        let (p, u) = sod_star(l, r, GAMMA);
        assert_relative_eq!(p, 0.30313, max_relative = 2e-5);
        assert_relative_eq!(u, 0.92745, max_relative = 2e-5);
        let (dl, dr) = star_densities(l, r);
        assert_relative_eq!(dl, 0.42632, max_relative = 2e-5);
        assert_relative_eq!(dr, 0.26557, max_relative = 2e-5);
    }

    #[test]
    fn sod_profile_regions() {
        let (l, r) = sod();
        let (x0, t) = (0.5, 0.25);
        // Head of the fan at x0 - a_L t = 0.2042; shock at x0 + 1.7522 t = 0.938.
        assert_eq!(sample(l, r, GAMMA, x0, t, 0.19), l);
        assert_eq!(sample(l, r, GAMMA, x0, t, 0.95), r);
        assert_relative_eq!(
            sample(l, r, GAMMA, x0, t, 0.6).rho,
            0.42632,
            max_relative = 2e-5
        );
        assert_relative_eq!(
            sample(l, r, GAMMA, x0, t, 0.9).rho,
            0.26557,
            max_relative = 2e-5
        );
        assert_relative_eq!(
            sample(l, r, GAMMA, x0, t, 0.9).u,
            0.92745,
            max_relative = 2e-5
        );
        // Shock position: just behind is star, just ahead is right state.
        let xs = x0 + 1.75216 * t;
        assert_eq!(sample(l, r, GAMMA, x0, t, xs + 1e-4), r);
        assert_ne!(sample(l, r, GAMMA, x0, t, xs - 1e-4), r);
        // Fan is continuous at its tail.
        let tail = x0 + (0.92745 - (GAMMA * 0.30313 / 0.42632f64).sqrt()) * t;
        let a = sample(l, r, GAMMA, x0, t, tail - 1e-6).rho;
        assert_relative_eq!(a, 0.42632, max_relative = 1e-4);
    }

    /// Integral conservation over [0, 1] before waves reach the ends: mass and energy
    /// constant, momentum grows at p(0) - p(1) = 0.9 (Euler equations in flux form).
    #[test]
    fn sod_conserves_integrals() {
        let (l, r) = sod();
        let t = 0.2;
        let n = 200_000;
        let dx = 1.0 / n as f64;
        let (mut mass, mut mom, mut energy) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let s = sample(l, r, GAMMA, 0.5, t, (i as f64 + 0.5) * dx);
            mass += s.rho * dx;
            mom += s.rho * s.u * dx;
            energy += (s.p / (GAMMA - 1.0) + 0.5 * s.rho * s.u * s.u) * dx;
        }
        assert_relative_eq!(mass, 0.5625, max_relative = 1e-5);
        assert_relative_eq!(mom, 0.9 * t, max_relative = 1e-4);
        assert_relative_eq!(energy, 1.375, max_relative = 1e-5);
    }
}
