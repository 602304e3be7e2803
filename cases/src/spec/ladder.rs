//! The resolutions, sweep values and seeds a convergence ladder runs.

use serde::{Deserialize, Serialize};

/// The resolutions a convergence ladder runs, as values of `keys`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LadderSpec {
    pub keys: Vec<String>,
    pub quick: Vec<Vec<toml::Value>>,
    pub full: Vec<Vec<toml::Value>>,
    /// A second parameter every rung is run at (e.g. the rod's two speeds).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sweep: Option<SweepSpec>,
    /// Seeds every rung (and sweep value) is run with, for statistics over the
    /// random flaws: the figure of a rung is then the mean over its seeds with the
    /// standard error.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seeds: Option<SeedsSpec>,
}

/// The seeds of a ladder, per tier, set through `key` (e.g. `damage.seed`).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SeedsSpec {
    pub key: String,
    pub quick: Vec<u64>,
    pub full: Vec<u64>,
}

/// Values of one key that a ladder repeats each rung for.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    pub key: String,
    pub values: Vec<toml::Value>,
}
