//! What a run records beside the energy history: the snapshots' formats and the probes.

use super::RegionSpec;
use serde::{Deserialize, Serialize};

/// What a run records beside the energy history: probes and the snapshots' formats.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    #[serde(default)]
    pub probes: Vec<ProbeSpec>,
    /// The files of each snapshot: `csv` (the text table), `parquet` (the same columns,
    /// typed) and `vtk` (a `.vtu` per snapshot and a `.pvd` series for ParaView and
    /// VisIt). The checks and the report read Parquet when it is written, else CSV, so
    /// the list holds at least one of the two.
    #[serde(
        default = "default_formats",
        skip_serializing_if = "is_default_formats"
    )]
    pub formats: Vec<OutputFormat>,
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            probes: Vec::new(),
            formats: default_formats(),
        }
    }
}

fn default_formats() -> Vec<OutputFormat> {
    vec![OutputFormat::Csv]
}

fn is_default_formats(formats: &Vec<OutputFormat>) -> bool {
    *formats == default_formats()
}

impl OutputSpec {
    /// Whether the snapshots are written as `format`.
    pub fn writes(&self, format: OutputFormat) -> bool {
        self.formats.contains(&format)
    }
}

/// A file format of the snapshots (see [`OutputSpec::formats`]).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum OutputFormat {
    Csv,
    Vtk,
    Parquet,
}

/// A probe: the mass-weighted mean velocity of the particles that start inside
/// `region`, recorded in the time history as `<name>_vx`, `<name>_vy` (and `<name>_vz`
/// in 3-D) and, for the
/// chosen component, as the VISAR-like trace `visar_<name>.csv` (time, velocity).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    pub name: String,
    pub region: RegionSpec,
    /// The velocity written to `visar_<name>.csv`: "x", "y", "z" (3-D) or "radial"
    /// (about the origin in the x-y plane; in 3-D about the z axis).
    #[serde(default)]
    pub component: ProbeComponentName,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ProbeComponentName {
    #[default]
    X,
    Y,
    Z,
    Radial,
}
