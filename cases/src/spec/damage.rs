//! Weibull flaws and the tensile damage model, for the `tensile_damage` package.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SeedingName {
    /// ε_j = (j/kV)^(1/m) assigned to random nodes until each has one (Benz & Asphaug).
    #[default]
    BenzAsphaug,
    /// Each node draws `flaws_per_node` flaws from its own volume (Owen).
    NodeLocal,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FailureStrainName {
    /// σ_t/E (Benz & Asphaug).
    #[default]
    Stress,
    /// σ_t/E plus the plastic strain while in tension (Spheral's pseudo-plastic strain).
    PseudoPlastic,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GrowthRadiusName {
    /// R_s = kernel extent · h (2h for the cubic spline; Spheral).
    KernelExtent,
    /// R_s = h (miluphcuda); the default (docs/fragmentation-study.md).
    #[default]
    SmoothingLength,
    /// R_s = (3 / (4π k ε^m))^(1/3), the half-spacing of the material's flaws active
    /// at the node's strain: independent of the node size.
    ActiveFlawSpacing,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CouplingName {
    /// Each node's stress carries its own damage only.
    #[default]
    None,
    /// Spheral's pair-max: a pair's damaged stress and velocity gradient scale by
    /// (1 - D_max)(1 - D_min) + D_min.
    PairMax,
}

impl CouplingName {
    fn is_none(&self) -> bool {
        *self == CouplingName::None
    }
}

/// Weibull flaws n(ε) = k ε^m per unit volume, and the crack-growth model.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DamageSpec {
    /// Weibull k (flaws per m³).
    pub weibull_k: f64,
    /// Weibull m.
    pub weibull_m: f64,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub seeding: SeedingName,
    #[serde(default = "default_flaws_per_node")]
    pub flaws_per_node: u32,
    /// Out-of-plane thickness (m) giving a plane-strain 2-D node its flaw volume
    /// (area · thickness); default the node spacing, so each node is a cube as in 3-D.
    /// Refused in 3-D and axisymmetric geometry, where a node's volume is its own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thickness: Option<f64>,
    #[serde(default)]
    pub failure_strain: FailureStrainName,
    #[serde(default)]
    pub growth_radius: GrowthRadiusName,
    #[serde(default = "default_crack_speed")]
    pub crack_speed_fraction: f64,
    /// How the damage of two nodes couples them in the pair loop. Left out of the
    /// written spec when `none`, so records of uncoupled runs read as before.
    #[serde(default, skip_serializing_if = "CouplingName::is_none")]
    pub coupling: CouplingName,
    /// Materials whose nodes carry flaws (all when empty): the expanding tube's steel
    /// breaks, its Lexan and anvil do not.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub materials: Vec<String>,
    /// Whether nodes of a held boundary carry flaws (the grips of a driven rod). With
    /// `false` they never damage, as in Spheral's tensile-rod scripts. Left out of the
    /// written spec when `true`.
    #[serde(default = "yes", skip_serializing_if = "is_yes")]
    pub held_flaws: bool,
}

fn yes() -> bool {
    true
}

fn is_yes(b: &bool) -> bool {
    *b
}

fn default_flaws_per_node() -> u32 {
    10
}
fn default_crack_speed() -> f64 {
    0.4
}
