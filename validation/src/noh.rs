//! The Noh (1987) implosion: a cold ideal gas (γ, density ρ0, p = 0) flowing
//! towards the origin at uniform speed u stagnates behind an outgoing shock.
//! W. F. Noh, J. Comput. Phys. 72 (1987) 78-120, §4; for the planar (d = 1),
//! cylindrical (d = 2) and spherical (d = 3) cases:
//!
//! - shock speed D = (γ - 1) u / 2, so the shock sits at r_s = D t;
//! - post-shock: ρ2 = ρ0 ((γ + 1)/(γ - 1))^d, at rest, e2 = u²/2, p2 = (γ - 1) ρ2 e2;
//! - pre-shock (r > r_s): ρ = ρ0 (1 + u t / r)^(d - 1), velocity -u r̂, p = 0.
//!
//! For γ = 5/3 in 2-D: ρ2 = 16 ρ0, D = u/3, ρ = ρ0 (1 + u t/r) ahead of the shock.
//! Numerical solutions show "wall heating" (Noh 1987, §2): an entropy error at the
//! origin that leaves the density there below ρ2.

/// The Noh problem in `d` dimensions (1 planar, 2 cylindrical, 3 spherical).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Noh {
    /// Ratio of specific heats.
    pub gamma: f64,
    /// Initial density (kg/m³).
    pub rho0: f64,
    /// Inflow speed (m/s, towards the origin).
    pub speed: f64,
    /// Geometry: 1, 2 or 3.
    pub dimension: u32,
}

/// Density, radial velocity and pressure at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NohState {
    /// Density (kg/m³).
    pub rho: f64,
    /// Radial velocity (m/s; negative inwards).
    pub radial_velocity: f64,
    /// Pressure (Pa).
    pub p: f64,
}

impl Noh {
    /// Shock speed D = (γ - 1) u / 2 (m/s).
    pub fn shock_speed(&self) -> f64 {
        0.5 * (self.gamma - 1.0) * self.speed
    }

    /// Shock radius D t (m) at time t.
    pub fn shock_radius(&self, t: f64) -> f64 {
        self.shock_speed() * t
    }

    /// Post-shock density ρ0 ((γ + 1)/(γ - 1))^d.
    pub fn post_shock_density(&self) -> f64 {
        self.rho0 * ((self.gamma + 1.0) / (self.gamma - 1.0)).powi(self.dimension as i32)
    }

    /// Post-shock pressure (γ - 1) ρ2 u²/2.
    pub fn post_shock_pressure(&self) -> f64 {
        (self.gamma - 1.0) * self.post_shock_density() * 0.5 * self.speed * self.speed
    }

    /// Pre-shock density ρ0 (1 + u t / r)^(d - 1) at radius r > 0.
    pub fn pre_shock_density(&self, r: f64, t: f64) -> f64 {
        self.rho0 * (1.0 + self.speed * t / r).powi(self.dimension as i32 - 1)
    }

    /// The exact state at radius r and time t.
    pub fn sample(&self, r: f64, t: f64) -> NohState {
        if r <= self.shock_radius(t) {
            NohState {
                rho: self.post_shock_density(),
                radial_velocity: 0.0,
                p: self.post_shock_pressure(),
            }
        } else {
            NohState {
                rho: self.pre_shock_density(r, t),
                radial_velocity: -self.speed,
                p: 0.0,
            }
        }
    }
}

/// One radial bin of a particle profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadialBin {
    /// Centre of the bin (m).
    pub r: f64,
    /// Mean value of the particles in the bin.
    pub mean: f64,
    /// Number of particles in the bin.
    pub count: usize,
}

/// Bins of width `width` from r = 0 holding the particle mean of `values`, where
/// r = √(x² + y²); empty bins are left out.
pub fn radial_profile(x: &[f64], y: &[f64], values: &[f64], width: f64) -> Vec<RadialBin> {
    assert!(x.len() == y.len() && x.len() == values.len());
    assert!(width > 0.0);
    let mut sums: Vec<(f64, usize)> = Vec::new();
    for i in 0..x.len() {
        let r = x[i].hypot(y[i]);
        if !r.is_finite() || !values[i].is_finite() {
            continue;
        }
        let k = (r / width) as usize;
        if k >= sums.len() {
            sums.resize(k + 1, (0.0, 0));
        }
        sums[k].0 += values[i];
        sums[k].1 += 1;
    }
    sums.iter()
        .enumerate()
        .filter(|(_, s)| s.1 > 0)
        .map(|(k, s)| RadialBin {
            r: (k as f64 + 0.5) * width,
            mean: s.0 / s.1 as f64,
            count: s.1,
        })
        .collect()
}

/// The outermost radius where a profile falls through `level` going outwards,
/// linearly interpolated between bin centres: the shock of an imploding flow, found
/// from outside so that the wall-heating dip at the centre does not matter.
pub fn outermost_fall(profile: &[RadialBin], level: f64) -> Option<f64> {
    profile.windows(2).rev().find_map(|w| {
        let (a, b) = (w[0], w[1]);
        (a.mean >= level && b.mean < level)
            .then(|| a.r + (b.r - a.r) * (a.mean - level) / (a.mean - b.mean))
    })
}

/// Particle mean of `values` over r ∈ [r0, r1]; `None` if no particle lies inside.
pub fn annulus_mean(x: &[f64], y: &[f64], values: &[f64], r0: f64, r1: f64) -> Option<f64> {
    let (s, n) = (0..x.len())
        .filter(|&i| (r0..=r1).contains(&x[i].hypot(y[i])))
        .fold((0.0, 0usize), |(s, n), i| (s + values[i], n + 1));
    (n > 0).then(|| s / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cylindrical() -> Noh {
        Noh {
            gamma: 5.0 / 3.0,
            rho0: 1.0,
            speed: 1.0,
            dimension: 2,
        }
    }

    #[test]
    fn noh_1987_cylindrical_values() {
        let n = cylindrical();
        assert!((n.post_shock_density() - 16.0).abs() < 1e-12);
        assert!((n.shock_speed() - 1.0 / 3.0).abs() < 1e-15);
        assert!((n.shock_radius(0.6) - 0.2).abs() < 1e-15);
        assert!((n.post_shock_pressure() - 16.0 / 3.0).abs() < 1e-12);
        // Just ahead of the shock, ρ = 1 + t/r = 4.
        assert!((n.pre_shock_density(0.2, 0.6) - 4.0).abs() < 1e-12);
        assert_eq!(n.sample(0.1, 0.6).radial_velocity, 0.0);
        assert_eq!(n.sample(0.3, 0.6).radial_velocity, -1.0);
        // Planar: ρ2 = 4, uniform pre-shock; spherical: 64.
        let planar = Noh { dimension: 1, ..n };
        assert!((planar.post_shock_density() - 4.0).abs() < 1e-12);
        assert_eq!(planar.pre_shock_density(0.3, 0.6), 1.0);
        assert!((Noh { dimension: 3, ..n }.post_shock_density() - 64.0).abs() < 1e-12);
    }

    /// Mass conservation, per radian in 2-D: ∫ρ r dr over [0, R] at time t is the
    /// initial mass within R + u t, ρ0 (R + u t)²/2, for any R ≥ r_s.
    #[test]
    fn exact_solution_conserves_mass() {
        let n = cylindrical();
        let (t, big_r) = (0.6, 0.5);
        let m = 200_000;
        let dr = big_r / m as f64;
        let mass: f64 = (0..m)
            .map(|k| {
                let r = (k as f64 + 0.5) * dr;
                n.sample(r, t).rho * r * dr
            })
            .sum();
        let expected = 0.5 * (big_r + t).powi(2);
        assert!((mass / expected - 1.0).abs() < 1e-4, "{mass} vs {expected}");
    }

    #[test]
    fn profile_and_shock_from_particles() {
        let n = cylindrical();
        let t = 0.6;
        let (mut x, mut y, mut rho) = (Vec::new(), Vec::new(), Vec::new());
        for i in 0..400 {
            for j in 0..400 {
                let (px, py) = ((i as f64 + 0.5) * 1e-3, (j as f64 + 0.5) * 1e-3);
                x.push(px);
                y.push(py);
                rho.push(n.sample(px.hypot(py), t).rho);
            }
        }
        let prof = radial_profile(&x, &y, &rho, 0.005);
        let rs = outermost_fall(&prof, 10.0).unwrap();
        assert!((rs - 0.2).abs() < 0.005, "{rs}");
        let post = annulus_mean(&x, &y, &rho, 0.05, 0.15).unwrap();
        assert_eq!(post, 16.0);
        assert!(annulus_mean(&x, &y, &rho, 2.0, 3.0).is_none());
        assert!(outermost_fall(&prof, 100.0).is_none());
    }
}
