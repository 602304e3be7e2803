//! The typed case file. Unknown keys are refused; units are SI throughout.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    pub case: CaseInfo,
    pub time: TimeSpec,
    pub resolution: ResolutionSpec,
    #[serde(default)]
    pub numerics: NumericsSpec,
    pub physics: PhysicsSpec,
    /// Materials defined in the case itself, beside the library's.
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialSpec>,
    pub bodies: Vec<BodySpec>,
    #[serde(default)]
    pub boundaries: Vec<BoundarySpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loading: Option<LoadingSpec>,
    #[serde(default)]
    pub output: OutputSpec,
    /// Weibull flaws and the damage model, for the `tensile_damage` package.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damage: Option<DamageSpec>,
    /// Overrides (dotted key → value) applied for each tier, e.g. `[tiers.quick]`.
    #[serde(default)]
    pub tiers: BTreeMap<String, toml::Table>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ladder: Option<LadderSpec>,
    /// Which analytic or experimental reference the harness compares this case with.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<toml::Table>,
    /// Further runs of this case in the quick suite, each with its own overrides.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub variants: Vec<VariantSpec>,
}

/// A run of a case in the quick suite beside the case itself: the case at its quick
/// tier with `set` applied, recorded as `<case>_<name>`, with the gates in `open`
/// shown as open (check name → reason; see `[validation] open`).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct VariantSpec {
    pub name: String,
    #[serde(default)]
    pub description: String,
    #[serde(default)]
    pub set: BTreeMap<String, toml::Value>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub open: BTreeMap<String, String>,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CaseInfo {
    pub name: String,
    /// 1 (uniaxial strain), 2 (plane strain, or axisymmetric with `geometry`) or 3.
    pub dimension: usize,
    /// "planar" (default) or "axisymmetric" (2-D: x = r ≥ 0, y = z; the axis mirror
    /// at r = 0 is implied; masses are rings 2π r ρ A).
    #[serde(default, skip_serializing_if = "GeometryName::is_planar")]
    pub geometry: GeometryName,
    pub description: String,
    /// What the case verifies, one line for the catalogue.
    pub verifies: String,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GeometryName {
    #[default]
    Planar,
    Axisymmetric,
}

impl GeometryName {
    pub fn is_planar(&self) -> bool {
        *self == GeometryName::Planar
    }
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// End time (s).
    pub end: f64,
    /// Snapshot times (s); the end time is always included.
    #[serde(default)]
    pub snapshots: Vec<f64>,
    /// Interval between rows of the time histories (s); default end/200.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub history_interval: Option<f64>,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ResolutionSpec {
    /// Particles across `length` along x.
    pub nx: usize,
    /// Particles across `height` along y (2-D, 3-D); default: the x spacing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ny: Option<usize>,
    /// Particles across `depth` along z (3-D); default: the x spacing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nz: Option<usize>,
    /// Length (m) that `nx` particles span.
    pub length: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// Extent (m) that `nz` particles span along z (3-D).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<f64>,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum KernelName {
    CubicSpline,
    WendlandC4,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct NumericsSpec {
    #[serde(default = "default_kernel")]
    pub kernel: KernelName,
    /// η in h = η (m/ρ)^(1/D).
    #[serde(default = "default_eta")]
    pub h_over_spacing: f64,
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Stop the run when dt falls below this fraction of the first dt.
    #[serde(default = "default_min_dt")]
    pub min_dt_fraction: f64,
    /// Stop the run when |E - E0 - W| exceeds this fraction of the energy scale.
    #[serde(default = "default_max_drift")]
    pub max_energy_drift: f64,
    /// What the stability monitor does at a crossed limit (NaN always stops).
    #[serde(default)]
    pub monitor: MonitorName,
    /// What happens when ρ/ρ0 leaves a material's EOS bounds: the monitor acts
    /// ("monitor"), or the density is held at the bound ("clamp", Spheral's
    /// rhoMin/rhoMax) and the clamped particle-steps are counted in summary.json.
    #[serde(default)]
    pub density_bounds: DensityBoundsName,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DensityBoundsName {
    #[default]
    Monitor,
    Clamp,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum MonitorName {
    #[default]
    Stop,
    Warn,
}

fn default_max_drift() -> f64 {
    0.05
}

fn default_kernel() -> KernelName {
    KernelName::CubicSpline
}
fn default_eta() -> f64 {
    1.3
}
fn default_cfl() -> f64 {
    0.3
}
fn default_min_dt() -> f64 {
    1e-4
}

impl Default for NumericsSpec {
    fn default() -> Self {
        NumericsSpec {
            kernel: default_kernel(),
            h_over_spacing: default_eta(),
            cfl: default_cfl(),
            min_dt_fraction: default_min_dt(),
            max_energy_drift: default_max_drift(),
            monitor: MonitorName::Stop,
            density_bounds: DensityBoundsName::Monitor,
        }
    }
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum PackageName {
    Hydro,
    DeviatoricStress,
    Plasticity,
    ArtificialViscosity,
    ArtificialStress,
    Xsph,
    VelocityGradientCorrection,
    TensileDamage,
    SlidingInterfaces,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum DensityName {
    Continuity,
    Summation,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PhysicsSpec {
    pub packages: Vec<PackageName>,
    #[serde(default = "default_density")]
    pub density: DensityName,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub artificial_viscosity: Option<ViscositySpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub artificial_stress: Option<ArtificialStressSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub xsph: Option<XsphSpec>,
}

fn default_density() -> DensityName {
    DensityName::Continuity
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ViscositySpec {
    pub alpha: f64,
    pub beta: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ArtificialStressSpec {
    pub epsilon: f64,
    pub exponent: f64,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct XsphSpec {
    pub epsilon: f64,
}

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

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    Line {
        min: f64,
        max: f64,
    },
    /// An axis-aligned rectangle (2-D: [x, y]) or box (3-D: [x, y, z]); "box" is
    /// the same shape.
    #[serde(alias = "box")]
    Rectangle {
        min: Vec<f64>,
        max: Vec<f64>,
    },
    Disk {
        centre: [f64; 2],
        radius: f64,
    },
    /// The x ≥ 0, y ≥ 0 quarter of a disk around `centre`.
    Quadrant {
        centre: [f64; 2],
        radius: f64,
    },
    /// A ring around `centre`: inner ≤ r < outer.
    Annulus {
        centre: [f64; 2],
        inner: f64,
        outer: f64,
    },
    /// A solid cylinder (3-D) of `radius` whose axis runs along `axis` from `base` for
    /// `length`; with `quarter`, only the part where both cross-section coordinates are
    /// at least the base's (a quarter rod between two mirror planes).
    Cylinder {
        base: Vec<f64>,
        #[serde(default)]
        axis: AxisName,
        radius: f64,
        length: f64,
        #[serde(default, skip_serializing_if = "std::ops::Not::not")]
        quarter: bool,
    },
}

/// A Cartesian axis.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum AxisName {
    X,
    Y,
    #[default]
    Z,
}

impl AxisName {
    /// Index of the axis (x = 0).
    pub fn index(self) -> usize {
        match self {
            AxisName::X => 0,
            AxisName::Y => 1,
            AxisName::Z => 2,
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub name: String,
    pub material: String,
    pub shape: ShapeSpec,
    pub density: f64,
    /// Specific internal energy (J/kg); or give `pressure` for an ideal gas.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub specific_internal_energy: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure: Option<f64>,
    /// Uniform initial velocity (m/s), added to the case's loading field.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity: Option<Vec<f64>>,
    /// Lattice spacing in units of the resolution's (8 gives equal-mass particles
    /// across a density jump of 8 in 1-D).
    #[serde(default = "one")]
    pub spacing_factor: f64,
    /// Initial in-plane deviatoric stress [S_xx, S_yy, S_xy] (Pa), 2-D only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_deviatoric_stress: Option<[f64; 3]>,
    /// Random displacement of each lattice point, uniform in ±`jitter` times the
    /// body's spacing along each axis (0.1 = ±10 %); a disordered start.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jitter: Option<f64>,
    /// Seed of the jitter's random stream (with the particle's index in the body:
    /// the same lattice at any thread count).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Radial clearance, in spacings of the body's lattice (the resolution's spacing
    /// times `spacing_factor`, the unit the load-time range check uses), taken off the
    /// outer radius of an axisymmetric rectangle (a projectile that slides into a
    /// bore). SPH nodes on
    /// either side of a sliding interface within the kernel support feel the
    /// viscosity of the passing pairs as a drag and a push: a gap of the order of the
    /// support keeps them apart until the body expands into it, and vanishes with dx.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub radial_clearance: Option<f64>,
}

fn one() -> f64 {
    1.0
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    pub min: Vec<f64>,
    pub max: Vec<f64>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum HeldMotion {
    /// Constant velocity: `velocity`, or each particle's initial velocity.
    #[default]
    Constant,
    /// The loading's rigid rotation.
    RigidRotation,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum BoundarySpec {
    /// Particles inside `region` have a prescribed velocity.
    Held {
        region: RegionSpec,
        #[serde(default)]
        motion: HeldMotion,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        velocity: Option<Vec<f64>>,
    },
    /// A reflecting plane through `point` with `normal` pointing into the material.
    Mirror { point: Vec<f64>, normal: Vec<f64> },
}

/// A velocity field laid over every body at t = 0.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum LoadingSpec {
    /// v = (v0 x / half_length, 0, 0): a rod stretched from its centre at x = 0.
    AxialStretch { v0: f64, half_length: f64 },
    /// v = v0 x / radius about the origin (in 3-D a spherical expansion).
    RadialExpansion { v0: f64, radius: f64 },
    /// v = v0 · direction/|direction| everywhere: a body fired at a wall (Taylor 1948).
    /// `direction` has one component per dimension.
    Uniform { v0: f64, direction: Vec<f64> },
    /// v = -speed x/|x|: a uniform-speed inflow towards the origin (Noh 1987).
    RadialInflow { speed: f64 },
    /// The first cantilever mode of Gray, Monaghan & Swift (2001): v_y = amplitude ·
    /// [M(cos kx' - cosh kx') - N(sin kx' - sinh kx')]/Q, x' = x - clamp_x, kL = 1.875.
    CantileverMode {
        amplitude: f64,
        length: f64,
        clamp_x: f64,
    },
    /// Rigid rotation at `omega` (rad/s) about `centre`.
    RigidRotation { omega: f64, centre: [f64; 2] },
    /// The radial mode of a free cylinder about the axis x = 0 (axisymmetric):
    /// v_r = amplitude · J1(root · r/radius)/J1(root), v_z = 0; `root` the mode's
    /// root of x J0(x) = (1 - 2ν)/(1 - ν) J1(x).
    RadialMode {
        amplitude: f64,
        radius: f64,
        root: f64,
    },
}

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
