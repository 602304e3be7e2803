//! Plate-impact (flyer plate) references in uniaxial strain: the Hugoniot elastic
//! limit and the elastic precursor, the plateau of a symmetric impact, and the spall
//! strength from the free-surface pull-back.
//!
//! - HEL. In uniaxial strain (ε_yy = ε_zz = 0) linear elasticity gives
//!   σ_xx = (K + 4G/3) ε and σ_yy = σ_zz = (K - 2G/3) ε, so the von Mises condition
//!   |σ_xx - σ_yy| = Y is reached at ε_HEL = Y/(2G), where
//!   σ_HEL = (K + 4G/3)/(2G) · Y = (1 - ν)/(1 - 2ν) · Y
//!   (M. A. Meyers, *Dynamic Behavior of Materials*, Wiley 1994, §7.2; G. I. Kanel,
//!   S. V. Razorenov & V. E. Fortov, *Shock-Wave Phenomena and the Properties of
//!   Condensed Matter*, Springer 2004, §1.3).
//! - The elastic precursor runs at c_l = √((K + 4G/3)/ρ0) and carries the particle
//!   velocity u_HEL = σ_HEL/(ρ0 c_l) (momentum jump of a weak wave); a free surface
//!   doubles it: the VISAR sees 2 u_HEL, from t = thickness/c_l after impact.
//! - Symmetric impact (same material, flyer at v): by symmetry the interface moves at
//!   u_p = v/2; the free surface reflects the shock and moves at u_fs ≈ 2 u_p = v
//!   (the release isentrope mirrors the Hugoniot to first order; Walsh & Christian,
//!   Phys. Rev. 97 (1955) 1544).
//! - Spall strength from the pull-back Δu_fs (the drop from the plateau to the first
//!   minimum before the spall signal's rebound), in the acoustic approximation
//!   σ_spall = ½ ρ0 c_0 Δu_fs with c_0 the bulk sound speed (S. A. Novikov, I. I.
//!   Divnov & A. G. Ivanov, Fiz. Met. Metalloved. 21 (1966) 608; G. I. Kanel, Int. J.
//!   Fract. 163 (2010) 173, eq. 1, without its velocity-gradient correction).

use crate::visar::{first_crossing, window_mean};

/// Hugoniot elastic limit σ_HEL = (K + 4G/3)/(2G) · Y (Pa), uniaxial strain.
pub fn hel_stress(bulk_modulus: f64, shear_modulus: f64, yield_stress: f64) -> f64 {
    (bulk_modulus + 4.0 / 3.0 * shear_modulus) / (2.0 * shear_modulus) * yield_stress
}

/// Particle velocity behind the elastic precursor, u_HEL = σ_HEL/(ρ0 c_l) (m/s).
pub fn hel_particle_velocity(hel_stress: f64, density: f64, c_l: f64) -> f64 {
    hel_stress / (density * c_l)
}

/// Free-surface velocity of the elastic precursor, 2 u_HEL (m/s).
pub fn precursor_free_surface_velocity(u_hel: f64) -> f64 {
    2.0 * u_hel
}

/// Arrival of the elastic precursor at a free surface `thickness` (m) from the
/// impact face, thickness/c_l (s after impact).
pub fn precursor_arrival_time(thickness: f64, c_l: f64) -> f64 {
    thickness / c_l
}

/// Particle velocity in the target of a symmetric impact at `impact_velocity`: v/2.
pub fn symmetric_particle_velocity(impact_velocity: f64) -> f64 {
    0.5 * impact_velocity
}

/// Free-surface plateau of a symmetric impact, 2 u_p = v (m/s).
pub fn symmetric_free_surface_plateau(impact_velocity: f64) -> f64 {
    2.0 * symmetric_particle_velocity(impact_velocity)
}

/// Shock speed on the linear U_s-u_p Hugoniot, U_s = C0 + S1 u_p (m/s).
pub fn shock_speed(c0: f64, s1: f64, particle_velocity: f64) -> f64 {
    c0 + s1 * particle_velocity
}

/// Spall strength σ_spall = ½ ρ0 c_0 Δu_fs (Pa) from the pull-back Δu_fs (m/s).
pub fn spall_strength(density: f64, bulk_sound_speed: f64, pull_back: f64) -> f64 {
    0.5 * density * bulk_sound_speed * pull_back
}

/// The pull-back of a free-surface trace after its plateau.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PullBack {
    /// Mean plateau velocity (m/s) over the window given.
    pub plateau: f64,
    /// Time (s) the trace first falls below 95 % of the plateau after the window.
    pub release_time: f64,
    /// The first minimum after the release (m/s).
    pub minimum: f64,
    /// Its time (s).
    pub minimum_time: f64,
    /// Plateau minus minimum, Δu_fs (m/s).
    pub depth: f64,
    /// Largest rise above the minimum after it (m/s): the spall signal. Without
    /// spall the free surface stays near its minimum and this is small.
    pub rebound: f64,
}

/// The pull-back of `(times, values)` after a plateau measured over
/// [`plateau_window`.0, .1]: the first minimum after the release ends where the trace
/// has risen again by more than 10 % of the depth (or at the end of the trace).
pub fn pull_back(times: &[f64], values: &[f64], plateau_window: (f64, f64)) -> Option<PullBack> {
    let plateau = window_mean(times, values, plateau_window.0, plateau_window.1)?;
    let start = times.partition_point(|&t| t <= plateau_window.1);
    let after_t = &times[start..];
    let after_v: Vec<f64> = values[start..].iter().map(|v| -v).collect();
    let release_time = first_crossing(after_t, &after_v, -0.95 * plateau)?;
    let first = times.partition_point(|&t| t < release_time);
    let (mut minimum, mut minimum_at) = (values[first], first);
    for (i, &v) in values.iter().enumerate().skip(first) {
        if v < minimum {
            (minimum, minimum_at) = (v, i);
        } else if v - minimum > 0.1 * (plateau - minimum) {
            break;
        }
    }
    let rebound = values[minimum_at..]
        .iter()
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max)
        - minimum;
    Some(PullBack {
        plateau,
        release_time,
        minimum,
        minimum_time: times[minimum_at],
        depth: plateau - minimum,
        rebound,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grady_kipp::longitudinal_speed;
    use crate::piston::{MieGruneisen, PistonProblem};
    use approx::assert_relative_eq;

    // 304 stainless (Steinberg): ρ0 7900, C0 4570, G0 77 GPa, Y0 0.34 GPa.
    const RHO: f64 = 7900.0;
    const C0: f64 = 4570.0;
    const G: f64 = 77e9;
    const Y: f64 = 0.34e9;

    #[test]
    fn steel_hel_by_hand() {
        let k = RHO * C0 * C0; // 1.64987e11 Pa
        // (1.64987e11 + 1.02667e11) / 1.54e11 · 0.34e9 = 0.59092e9 Pa.
        let hel = hel_stress(k, G, Y);
        assert_relative_eq!(hel, 0.590_92e9, max_relative = 1e-4);
        // Same through Poisson's ratio ν = (3K - 2G)/(2(3K + G)) = 0.2999.
        let nu = (3.0 * k - 2.0 * G) / (2.0 * (3.0 * k + G));
        assert_relative_eq!(hel, (1.0 - nu) / (1.0 - 2.0 * nu) * Y, max_relative = 1e-12);
        let c_l = longitudinal_speed(k, G, RHO); // 5820.7 m/s
        let u = hel_particle_velocity(hel, RHO, c_l);
        // 0.59092e9 / (7900 · 5820.7) = 12.851 m/s; the VISAR sees 25.70 m/s.
        assert_relative_eq!(u, 12.851, max_relative = 1e-4);
        assert_relative_eq!(
            precursor_free_surface_velocity(u),
            25.70,
            max_relative = 1e-3
        );
        // 4 mm of steel: 4e-3 / 5820.7 = 0.6872 µs.
        assert_relative_eq!(
            precursor_arrival_time(4e-3, c_l),
            0.6872e-6,
            max_relative = 1e-4
        );
    }

    #[test]
    fn hel_agrees_with_the_rankine_hugoniot_precursor() {
        // The piston problem's elastic jump (finite strain, Mie-Grüneisen) gives the
        // same precursor to well under 1 %.
        let p = PistonProblem {
            eos: MieGruneisen {
                rho0: RHO,
                c0: C0,
                s1: 1.49,
                s2: 0.0,
                s3: 0.0,
                gamma0: 1.93,
                b: 0.5,
            },
            shear_modulus: G,
            yield_stress: Y,
            piston_velocity: 150.0,
        }
        .solve()
        .unwrap();
        let k = RHO * C0 * C0;
        let c_l = longitudinal_speed(k, G, RHO);
        let u = hel_particle_velocity(hel_stress(k, G, Y), RHO, c_l);
        assert_relative_eq!(p.precursor_velocity, u, max_relative = 0.01);
        assert_relative_eq!(p.precursor_speed, c_l, max_relative = 0.005);
    }

    #[test]
    fn symmetric_impact_and_spall_by_hand() {
        assert_eq!(symmetric_particle_velocity(300.0), 150.0);
        assert_eq!(symmetric_free_surface_plateau(300.0), 300.0);
        assert_relative_eq!(shock_speed(C0, 1.49, 150.0), 4793.5);
        // Δu = 67 m/s: ½ · 7900 · 4570 · 67 = 1.2094e9 Pa.
        assert_relative_eq!(
            spall_strength(RHO, C0, 67.0),
            1.209_45e9,
            max_relative = 1e-5
        );
    }

    #[test]
    fn pull_back_of_a_synthetic_trace() {
        // Plateau 300 m/s to 1.3 µs, linear drop to 230 at 1.6 µs, rebound to 270 at
        // 1.8 µs, then flat.
        let t: Vec<f64> = (0..600).map(|i| i as f64 * 5e-9).collect();
        let v: Vec<f64> = t
            .iter()
            .map(|&t| {
                let us = t * 1e6;
                if us < 1.3 {
                    300.0
                } else if us < 1.6 {
                    300.0 - 70.0 * (us - 1.3) / 0.3
                } else if us < 1.8 {
                    230.0 + 40.0 * (us - 1.6) / 0.2
                } else {
                    270.0
                }
            })
            .collect();
        let p = pull_back(&t, &v, (1.0e-6, 1.2e-6)).unwrap();
        assert_relative_eq!(p.plateau, 300.0, epsilon = 1e-9);
        assert_relative_eq!(p.minimum, 230.0, epsilon = 1e-6);
        assert_relative_eq!(p.minimum_time, 1.6e-6, epsilon = 3e-9);
        assert_relative_eq!(p.depth, 70.0, epsilon = 1e-6);
        assert_relative_eq!(p.rebound, 40.0, epsilon = 1e-6);
        // 95 % of 300 is reached 15/70 of the way down: 1.3 + 0.3 · 15/70 µs.
        assert_relative_eq!(
            p.release_time,
            1.3e-6 + 0.3e-6 * 15.0 / 70.0,
            epsilon = 1e-12
        );
    }
}
