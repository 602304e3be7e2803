//! Materials: an equation of state and a strength model, each by kind.

use serde::{Deserialize, Serialize};

/// A material: an equation of state and a strength model.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    #[serde(default)]
    pub description: String,
    /// Where the numbers come from.
    #[serde(default)]
    pub source: String,
    pub eos: EosSpec,
    #[serde(default)]
    pub strength: StrengthSpec,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum EosSpec {
    IdealGas { gamma: f64 },
    Linear { rho0: f64, bulk_modulus: f64 },
    MieGruneisen(MieGruneisenSpec),
}

/// A Mie-Grüneisen EOS in Steinberg's form: the Us-up fit (C0, S1, S2, S3), the
/// Grüneisen γ0 with its volume correction b, the bounds on η = ρ/ρ0 inside which the
/// fit is used and an optional pressure floor.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MieGruneisenSpec {
    /// Reference density ρ0 (kg/m³).
    pub rho0: f64,
    /// Bulk sound speed C0 (m/s).
    pub c0: f64,
    /// Linear Us-up slope S1.
    pub s1: f64,
    /// Quadratic coefficient S2.
    #[serde(default)]
    pub s2: f64,
    /// Cubic coefficient S3.
    #[serde(default)]
    pub s3: f64,
    /// Grüneisen coefficient γ0.
    pub gamma0: f64,
    /// First-order volume correction b to γ0.
    #[serde(default)]
    pub b: f64,
    /// Lower bound on η = ρ/ρ0 of the fit.
    #[serde(default = "default_eta_min")]
    pub eta_min: f64,
    /// Upper bound on η = ρ/ρ0 of the fit.
    #[serde(default = "default_eta_max")]
    pub eta_max: f64,
    /// Pressure floor (Pa): the material cavitates below it (none when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_pressure: Option<f64>,
}

fn default_eta_min() -> f64 {
    0.5
}
fn default_eta_max() -> f64 {
    1.5
}

#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum StrengthSpec {
    #[default]
    None,
    Elastic {
        shear_modulus: f64,
    },
    ElasticPlastic {
        shear_modulus: f64,
        yield_stress: f64,
    },
    SteinbergGuinan {
        g0: f64,
        /// 1/Pa
        a: f64,
        /// 1/K
        b: f64,
        y0: f64,
        y_max: f64,
        beta: f64,
        n: f64,
        #[serde(default)]
        initial_plastic_strain: f64,
        tm0: f64,
        melt_a: f64,
        /// kg/mol, for c_v = 3R/A_w.
        atomic_weight: f64,
    },
}
