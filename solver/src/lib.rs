//! shatter's SPH solver for elastic-plastic solids with tensile damage.
//!
//! Generic over the spatial dimension `D` (1-D uniaxial strain, 2-D plane strain or
//! axisymmetric (r, z); 3-D by the same code). The solver knows nothing of case files or reports: it is
//! given a [`scene::Scene`] and advanced by [`simulation::Simulation::step`].
//!
//! | module | what it holds |
//! |---|---|
//! | [`scene`] | what the solver is given: particles, materials, packages, boundaries, probes |
//! | [`state`] | the struct-of-arrays particle state |
//! | [`simulation`] | the step: integrator, material update, evaluator, time step, monitor, energy budget |
//! | [`physics`] | the physics packages, a file each, their registry and the fused pair loop |
//! | [`pair_view`] | the per-particle fields the pair loop reads for both partners |
//! | [`material`] | equations of state and strength models |
//! | [`damage`], [`flaws`] | Benz-Asphaug / Grady-Kipp damage laws; Weibull flaw seeding |
//! | [`kernel`], [`neighbours`] | smoothing kernels; the cell-list neighbour search |
//! | [`geometry`] | planar or axisymmetric (r, z), and the ring view of owners and ghosts |
//! | [`boundary`] | held-velocity sets, mirror planes and their ghosts, the rigid wall |
//! | [`probe`], [`fragments`] | VISAR-like probes; friends-of-friends fragments |
//! | [`checkpoint`] | the state a run needs to continue bit for bit |
//! | [`tensor`] | vectors and tensors of dimension D |
//!
//! Imports run one way: `simulation` uses `scene`, which uses `physics`, which uses
//! `pair_view` and the leaves below them (`material`, `kernel`, `tensor`, ...); no
//! module imports one above it.

pub mod boundary;
pub mod checkpoint;
pub mod damage;
pub mod flaws;
pub mod fragments;
pub mod geometry;
pub mod kernel;
pub mod material;
pub mod neighbours;
pub mod pair_view;
pub mod physics;
pub mod probe;
pub mod scene;
pub mod simulation;
pub mod state;
pub mod tensor;

pub use geometry::Geometry;
pub use kernel::Kernel;
pub use material::{Eos, Material, MieGruneisen, SteinbergGuinan, Strength};
pub use physics::artificial_stress::ArtificialStress;
pub use physics::artificial_viscosity::ArtificialViscosity;
pub use physics::hydro::{DensityUpdate, Hydro};
pub use physics::tensile_damage::TensileDamage;
pub use physics::{Package, PackageName, Packages, PhysicsPackage};
pub use scene::{MirrorPlane, MonitorOptions, Motion, Scene};
pub use simulation::{EnergyBudget, Simulation, SolverError};
pub use state::ParticleState;
pub use tensor::{Tensor, Vector};
