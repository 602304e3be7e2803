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
    IdealGas {
        gamma: f64,
    },
    Linear {
        rho0: f64,
        bulk_modulus: f64,
    },
    MieGruneisen {
        rho0: f64,
        c0: f64,
        s1: f64,
        #[serde(default)]
        s2: f64,
        #[serde(default)]
        s3: f64,
        gamma0: f64,
        #[serde(default)]
        b: f64,
        #[serde(default = "default_eta_min")]
        eta_min: f64,
        #[serde(default = "default_eta_max")]
        eta_max: f64,
        /// Pressure floor (Pa): the material cavitates below it (none when absent).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        min_pressure: Option<f64>,
    },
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
