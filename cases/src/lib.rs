//! Scene files for shatter: the typed TOML schema, the material library, `--set`
//! overrides and tiers, and the generators that turn a case into particles.

pub mod build;
pub mod dimensions;
pub mod error;
pub mod lattice;
pub mod load;
pub mod spec;
pub mod validation;

pub use build::build_scene;
pub use error::CaseError;
pub use load::{LoadedCase, default_case_dir, load_case, load_variant};
pub use spec::CaseSpec;
