//! 1-D elastic-perfectly-plastic piston problem in uniaxial strain.
//!
//! Set-up of P.-H. Maire, R. Abgrall, J. Breil, R. Loubère & B. Rebourcet, "A nominally
//! second-order cell-centered Lagrangian scheme for simulating elastic-plastic flows on
//! two-dimensional unstructured grids", J. Comput. Phys. 235 (2013) 626-665: copper bar
//! at rest (x ≥ 0) driven by a piston at constant speed from x = 0. The solution is an
//! elastic precursor (state 0 → 1, bringing the material to yield) followed by a plastic
//! shock (state 1 → 2, the material at the piston speed). Both are computed here from
//! the Rankine-Hugoniot relations with the axial stress, independently of the solver.
//!
//! Sign conventions: pressure positive in compression; Cauchy axial stress
//! σ_xx = -P + S_xx; the "axial pressure" P_x = -σ_xx = P - S_xx. The specific internal
//! energy e is the total (thermal + elastic) energy that the hypoelastic energy equation
//! carries and the EOS is evaluated with.

use crate::roots::bisect;
use shatter_cases::spec::MieGruneisenSpec;

/// Mie-Grüneisen EOS in Steinberg's form, exactly as docs/physics.md §2 (after D. J.
/// Steinberg, "Equation of state and strength properties of selected materials",
/// UCRL-MA-106439, 1996). No density bounds are applied: the reference states stay
/// within a few per cent of ρ0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MieGruneisen {
    /// Reference density ρ0 (kg/m³).
    pub rho0: f64,
    /// Bulk sound speed C0 (m/s).
    pub c0: f64,
    /// Linear Hugoniot slope S1.
    pub s1: f64,
    /// Quadratic coefficient S2.
    pub s2: f64,
    /// Cubic coefficient S3.
    pub s3: f64,
    /// Grüneisen coefficient γ0.
    pub gamma0: f64,
    /// First-order volume correction b to γ0.
    pub b: f64,
}

impl From<&MieGruneisenSpec> for MieGruneisen {
    /// The EOS a case's material states, without the bounds on η and the pressure
    /// floor the solver applies.
    fn from(m: &MieGruneisenSpec) -> Self {
        MieGruneisen {
            rho0: m.rho0,
            c0: m.c0,
            s1: m.s1,
            s2: m.s2,
            s3: m.s3,
            gamma0: m.gamma0,
            b: m.b,
        }
    }
}

impl MieGruneisen {
    /// Pressure (Pa) at density `rho` and specific internal energy `e` (J/kg).
    pub fn pressure(&self, rho: f64, e: f64) -> f64 {
        self.pressure_at_zero_energy(rho) + self.energy_coefficient(rho) * e
    }

    /// P(ρ, e = 0): the ρ-only part of the EOS.
    pub fn pressure_at_zero_energy(&self, rho: f64) -> f64 {
        let mu = rho / self.rho0 - 1.0;
        let k0 = self.rho0 * self.c0 * self.c0;
        if mu > 0.0 {
            let d = 1.0
                - (self.s1 - 1.0) * mu
                - self.s2 * mu * mu / (mu + 1.0)
                - self.s3 * mu.powi(3) / ((mu + 1.0) * (mu + 1.0));
            k0 * mu * (1.0 + (1.0 - 0.5 * self.gamma0) * mu - 0.5 * self.b * mu * mu) / (d * d)
        } else {
            k0 * mu
        }
    }

    /// ∂P/∂e at constant ρ: (γ0 + bμ) ρ0 in compression, γ0 ρ0 in tension.
    pub fn energy_coefficient(&self, rho: f64) -> f64 {
        let mu = rho / self.rho0 - 1.0;
        if mu > 0.0 {
            (self.gamma0 + self.b * mu) * self.rho0
        } else {
            self.gamma0 * self.rho0
        }
    }
}

/// Piston problem data.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PistonProblem {
    /// Equation of state of the bar.
    pub eos: MieGruneisen,
    /// Shear modulus μ (Pa).
    pub shear_modulus: f64,
    /// Yield stress Y (Pa), perfectly plastic.
    pub yield_stress: f64,
    /// Piston speed (m/s), driving into the bar in +x.
    pub piston_velocity: f64,
}

impl PistonProblem {
    /// Maire et al. (2013) §6 copper piston: ρ0 8930, C0 3940, Γ0 2.0, s 1.49,
    /// μ 45 GPa, Y0 90 MPa, piston 20 m/s (also docs/physics.md §5).
    pub fn maire_copper() -> Self {
        Self {
            eos: MieGruneisen {
                rho0: 8930.0,
                c0: 3940.0,
                s1: 1.49,
                s2: 0.0,
                s3: 0.0,
                gamma0: 2.0,
                b: 0.0,
            },
            shear_modulus: 45e9,
            yield_stress: 90e6,
            piston_velocity: 20.0,
        }
    }

    /// Deviatoric axial stress in uniaxial elastic strain, S_xx = -(4/3) μ ln(ρ/ρ0):
    /// the Jaumann rate dS_xx/dt = 2μ(ε̇_xx - ε̇_xx/3) with ε̇_xx = -(1/ρ) dρ/dt, integrated.
    pub fn elastic_deviator(&self, rho: f64) -> f64 {
        -4.0 / 3.0 * self.shear_modulus * (rho / self.eos.rho0).ln()
    }

    /// Density at yield, where |S_xx| = 2Y/3 (von Mises in uniaxial strain):
    /// ρ1 = ρ0 exp(Y/(2μ)).
    pub fn yield_density(&self) -> f64 {
        self.eos.rho0 * (self.yield_stress / (2.0 * self.shear_modulus)).exp()
    }

    /// Energy behind a jump from `a` to density `rho` with axial deviator `sxx`: the
    /// Hugoniot e - e_a = ½(P_xa + P_x)(1/ρ_a - 1/ρ) solved in closed form, the EOS being
    /// linear in e.
    fn hugoniot_energy(&self, a: &PistonState, rho: f64, sxx: f64) -> f64 {
        let dv = 1.0 / a.rho - 1.0 / rho;
        let px_a = a.p - a.sxx;
        let p0 = self.eos.pressure_at_zero_energy(rho);
        let g = self.eos.energy_coefficient(rho);
        (a.e + 0.5 * (px_a + p0 - sxx) * dv) / (1.0 - 0.5 * g * dv)
    }

    /// Shock from state `a` (at rest in no frame in particular) to density `rho` with
    /// deviator `sxx`: returns the state behind and the shock speed (lab frame), from
    /// mass j = ρ_a(D - u_a) = ρ(D - u), momentum P_x - P_xa = j (u - u_a), and the
    /// Hugoniot energy; j² = (P_x - P_xa)/(1/ρ_a - 1/ρ).
    fn jump(&self, a: &PistonState, rho: f64, sxx: f64) -> (PistonState, f64) {
        let e = self.hugoniot_energy(a, rho, sxx);
        let p = self.eos.pressure(rho, e);
        let dv = 1.0 / a.rho - 1.0 / rho;
        let dpx = ((p - sxx) - (a.p - a.sxx)).max(0.0);
        let j = (dpx / dv).sqrt();
        let u = a.u + (dpx * dv).sqrt();
        (PistonState { rho, u, p, e, sxx }, a.u + j / a.rho)
    }

    /// Solve the two-wave problem.
    pub fn solve(&self) -> Result<PistonSolution, PistonError> {
        let eos = &self.eos;
        let initial = PistonState {
            rho: eos.rho0,
            u: 0.0,
            p: eos.pressure(eos.rho0, 0.0),
            e: 0.0,
            sxx: 0.0,
        };
        let rho1 = self.yield_density();
        let (precursor, precursor_speed) = self.jump(&initial, rho1, self.elastic_deviator(rho1));
        if self.piston_velocity <= precursor.u {
            return Err(PistonError::ElasticOnly {
                piston: self.piston_velocity,
                yield_velocity: precursor.u,
            });
        }
        // Behind the plastic shock the deviator sits on the yield surface.
        let sxx2 = -2.0 / 3.0 * self.yield_stress;
        let residual = |rho: f64| self.jump(&precursor, rho, sxx2).0.u - self.piston_velocity;
        // Bracket: the velocity jump is monotone in ρ2 on the Hugoniot; grow the upper
        // end until it overshoots the piston speed (bounded well before D → 0).
        let lo = rho1 * (1.0 + 1e-12);
        let mut hi = rho1 * 1.01;
        while residual(hi) < 0.0 {
            hi = rho1 + 2.0 * (hi - rho1);
            if hi > 1.5 * eos.rho0 {
                return Err(PistonError::NoBracket);
            }
        }
        let rho2 = bisect(residual, lo, hi).ok_or(PistonError::NoBracket)?;
        let (mut plastic, plastic_shock_speed) = self.jump(&precursor, rho2, sxx2);
        plastic.u = self.piston_velocity;
        Ok(PistonSolution {
            problem: *self,
            initial,
            precursor,
            plastic,
            precursor_speed,
            precursor_velocity: precursor.u,
            precursor_density: precursor.rho,
            precursor_pressure: precursor.p,
            plastic_shock_speed,
            plastic_density: plastic.rho,
            plastic_pressure: plastic.p,
            plastic_energy: plastic.e,
        })
    }
}

/// Why the piston problem has no two-wave solution.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum PistonError {
    /// The piston is too slow to yield the bar: a single elastic wave.
    #[error(
        "piston speed {piston} m/s does not exceed the yield particle velocity {yield_velocity} m/s"
    )]
    ElasticOnly {
        /// Piston speed.
        piston: f64,
        /// Particle velocity behind the elastic precursor.
        yield_velocity: f64,
    },
    /// No plastic density found below 1.5 ρ0.
    #[error("no bracket for the plastic shock density")]
    NoBracket,
}

/// A uniform state of the piston solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PistonState {
    /// Density (kg/m³).
    pub rho: f64,
    /// Particle velocity (m/s).
    pub u: f64,
    /// Pressure (Pa).
    pub p: f64,
    /// Specific internal energy (J/kg).
    pub e: f64,
    /// Deviatoric axial stress S_xx (Pa), negative in compression.
    pub sxx: f64,
}

/// Solution of the piston problem: initial state 0, precursor state 1, plastic state 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PistonSolution {
    /// The data this solves.
    pub problem: PistonProblem,
    /// State 0, ahead of the precursor.
    pub initial: PistonState,
    /// State 1, between the precursor and the plastic shock.
    pub precursor: PistonState,
    /// State 2, between the plastic shock and the piston.
    pub plastic: PistonState,
    /// Elastic precursor speed D_e (m/s, lab frame).
    pub precursor_speed: f64,
    /// Particle velocity u1 behind the precursor (m/s).
    pub precursor_velocity: f64,
    /// Density ρ1 behind the precursor (kg/m³).
    pub precursor_density: f64,
    /// Pressure P1 behind the precursor (Pa).
    pub precursor_pressure: f64,
    /// Plastic shock speed D_p (m/s, lab frame).
    pub plastic_shock_speed: f64,
    /// Density ρ2 behind the plastic shock (kg/m³).
    pub plastic_density: f64,
    /// Pressure P2 behind the plastic shock (Pa).
    pub plastic_pressure: f64,
    /// Specific internal energy e2 behind the plastic shock (J/kg).
    pub plastic_energy: f64,
}

impl PistonSolution {
    /// Positions `(precursor, plastic_shock)` at time `t` for a bar initially at x ≥ 0
    /// with the piston face at x = 0 at t = 0.
    pub fn front_positions(&self, t: f64) -> (f64, f64) {
        (self.precursor_speed * t, self.plastic_shock_speed * t)
    }

    /// State at Eulerian position `x` and time `t > 0`; `None` behind the piston face
    /// (x < u_p t), where there is no material.
    pub fn sample(&self, x: f64, t: f64) -> Option<PistonState> {
        let (xe, xp) = self.front_positions(t);
        if x < self.problem.piston_velocity * t {
            None
        } else if x < xp {
            Some(self.plastic)
        } else if x < xe {
            Some(self.precursor)
        } else {
            Some(self.initial)
        }
    }

    /// Relative Rankine-Hugoniot residuals [mass, momentum, energy] of the precursor
    /// and then of the plastic shock, plus the EOS residual of states 1 and 2: eight
    /// numbers that are all ≈ 0 for a consistent solution.
    pub fn rh_residuals(&self) -> [f64; 8] {
        let eos = &self.problem.eos;
        let jump = |a: &PistonState, b: &PistonState, d: f64| {
            let j = a.rho * (d - a.u);
            let (pxa, pxb) = (a.p - a.sxx, b.p - b.sxx);
            [
                (j - b.rho * (d - b.u)) / j,
                (pxb - pxa - j * (b.u - a.u)) / pxb,
                (b.e - a.e - 0.5 * (pxa + pxb) * (1.0 / a.rho - 1.0 / b.rho)) / b.e,
            ]
        };
        let e = jump(&self.initial, &self.precursor, self.precursor_speed);
        let p = jump(&self.precursor, &self.plastic, self.plastic_shock_speed);
        let eos_res = |s: &PistonState| (eos.pressure(s.rho, s.e) - s.p) / s.p;
        [
            e[0],
            e[1],
            e[2],
            p[0],
            p[1],
            p[2],
            eos_res(&self.precursor),
            eos_res(&self.plastic),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn solution() -> PistonSolution {
        PistonProblem::maire_copper().solve().unwrap()
    }

    #[test]
    fn eos_zero_at_reference_and_linear_in_tension() {
        let eos = PistonProblem::maire_copper().eos;
        assert_eq!(eos.pressure(8930.0, 0.0), 0.0);
        // Tension: P = ρ0 C0² μ + γ0 ρ0 e; μ = -0.01 → -1.386256e9 Pa + 2·8930·1000.
        let p = eos.pressure(8930.0 * 0.99, 1000.0);
        assert_relative_eq!(
            p,
            -8930.0 * 3940.0f64.powi(2) * 0.01 + 2.0 * 8930.0 * 1000.0,
            max_relative = 1e-12
        );
        // Compression hand value, μ = 0.01, e = 0, S1 = 1.49, γ0 = 2, b = 0:
        // P = 1.38626e11 · 0.01 · 1 / (1 - 0.0049)² = 1.399943e9 Pa.
        assert_relative_eq!(
            eos.pressure(8930.0 * 1.01, 0.0),
            1.399_943e9,
            max_relative = 1e-6
        );
    }

    #[test]
    fn precursor_at_longitudinal_speed_and_hel() {
        let s = solution();
        let rho0 = 8930.0;
        let k = rho0 * 3940.0f64.powi(2);
        let mu = 45e9;
        let c_l = ((k + 4.0 * mu / 3.0) / rho0).sqrt();
        assert_relative_eq!(c_l, 4716.2, max_relative = 1e-4);
        // Brief asks 1 %; the weak-shock value is 0.13 % above c_l.
        assert_relative_eq!(s.precursor_speed, c_l, max_relative = 0.005);
        // Hugoniot elastic limit in uniaxial strain, σ_HEL = Y (K + 4μ/3)/(2μ) = 198.6 MPa
        // (e.g. Meyers, Dynamic Behavior of Materials, 1994, §7.2), and u1 = σ_HEL/(ρ0 c_l).
        let hel = 90e6 * (k + 4.0 * mu / 3.0) / (2.0 * mu);
        let pxe = s.precursor.p - s.precursor.sxx;
        assert_relative_eq!(pxe, hel, max_relative = 0.01);
        assert_relative_eq!(s.precursor_velocity, 4.716, max_relative = 0.02);
        assert_relative_eq!(
            s.precursor_density,
            rho0 * (1e-3f64).exp(),
            max_relative = 1e-12
        );
        assert_relative_eq!(s.precursor.sxx, -60e6, max_relative = 1e-12);
    }

    #[test]
    fn plastic_shock_near_bulk_speed() {
        let s = solution();
        // Weak shock: relative to state 1, D - u1 ≈ C0 + s (u2 - u1), s = 1.49.
        let hand = 4.716 + 3940.0 + 1.49 * (20.0 - 4.716);
        assert!(s.plastic_shock_speed > 3940.0 + 1.49 * 4.716);
        // Brief asks 2 %; the Hugoniot value is 0.24 % above this estimate.
        assert_relative_eq!(s.plastic_shock_speed, hand, max_relative = 0.005);
        assert!(s.plastic_shock_speed < s.precursor_speed);
        // Acoustic estimate P_x2 ≈ P_x1 + ρ1 (D - u1)(u2 - u1) ≈ 198.6 + 8939·3963·15.28 Pa.
        let px2 = s.plastic_pressure + 60e6;
        assert_relative_eq!(px2, 198.6e6 + 8939.0 * 3963.0 * 15.284, max_relative = 0.01);
        assert!(s.plastic_density > s.precursor_density);
    }

    #[test]
    fn rankine_hugoniot_residuals_vanish() {
        for r in solution().rh_residuals() {
            assert!(r.abs() < 1e-9, "residual {r}");
        }
    }

    #[test]
    fn fronts_and_sampling() {
        let s = solution();
        let t = 1e-5;
        let (xe, xp) = s.front_positions(t);
        assert_relative_eq!(xe, s.precursor_speed * t);
        assert!(xp < xe);
        assert_eq!(s.sample(0.5 * (xp + xe), t), Some(s.precursor));
        assert_eq!(s.sample(xe * 1.01, t), Some(s.initial));
        assert_eq!(s.sample(0.5 * xp, t).unwrap().u, 20.0);
        assert_eq!(s.sample(-1e-9, t), None);
    }

    #[test]
    fn slow_piston_is_elastic_only() {
        let p = PistonProblem {
            piston_velocity: 2.0,
            ..PistonProblem::maire_copper()
        };
        assert!(matches!(p.solve(), Err(PistonError::ElasticOnly { .. })));
    }
}
