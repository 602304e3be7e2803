//! Why a run stopped early: the errors of the stability monitor and of a scene the
//! solver refuses.

/// Why a run stopped early.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SolverError {
    #[error(
        "step {step} (t = {time:.6e} s): field `{field}` of particle {particle} is {value} at position {position:?}, material {material}"
    )]
    NonFinite {
        step: u64,
        time: f64,
        particle: u32,
        field: &'static str,
        value: f64,
        position: Vec<f64>,
        material: String,
    },
    #[error(
        "step {step} (t = {time:.6e} s): time step {dt:.3e} s fell below {floor:.3e} s ({package} limit at particle {particle}, position {position:?})"
    )]
    TimeStepCollapse {
        step: u64,
        time: f64,
        dt: f64,
        floor: f64,
        package: &'static str,
        particle: u32,
        position: Vec<f64>,
    },
    #[error(
        "step {step} (t = {time:.6e} s): density of particle {particle} is {ratio:.4} ρ0, outside the EOS bounds [{min}, {max}] of material {material}, at position {position:?}"
    )]
    OutsideEosBounds {
        step: u64,
        time: f64,
        particle: u32,
        ratio: f64,
        min: f64,
        max: f64,
        position: Vec<f64>,
        material: String,
    },
    #[error(
        "step {step} (t = {time:.6e} s): energy drifted by {drift:.3e} of its scale, above the limit {limit:.1e} (|E - E0 - W_boundary| / E_scale)"
    )]
    EnergyDrift {
        step: u64,
        time: f64,
        drift: f64,
        limit: f64,
    },
    #[error("scene: {0}")]
    Scene(String),
}

impl SolverError {
    /// A short name of the failure, for tables and grouping.
    pub fn kind(&self) -> &'static str {
        match self {
            SolverError::NonFinite { .. } => "non_finite",
            SolverError::TimeStepCollapse { .. } => "time_step_collapse",
            SolverError::OutsideEosBounds { .. } => "outside_eos_bounds",
            SolverError::EnergyDrift { .. } => "energy_drift",
            SolverError::Scene(_) => "scene",
        }
    }
}
