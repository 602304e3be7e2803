//! Scene files for shatter: the typed TOML schema, the material library, `--set`
//! overrides and tiers, and the generators that turn a case into particles.
//!
//! Data flows case file → [`load_case`] (a [`LoadedCase`]: the validated [`CaseSpec`]
//! and its materials) → [`build_scene`] (the solver's `Scene`). Modules:
//!
//! * [`spec`]: the typed case file (serde; unknown keys refused), including the
//!   ladder (rungs, sweep, seeds) and the quick-suite variants;
//! * [`load`]: reading a case, tiers, `--set` overrides, variants ([`load_variant`]),
//!   the material library;
//! * [`checks`]: every check of a value's range and of the sections' consistency
//!   (bad input is one [`CaseError`] naming file, key and allowed values);
//! * [`dimensions`]: what 1-D, 2-D, (r, z) and 3-D allow;
//! * [`lattice`], [`build`]: particles on a lattice per body shape, boundaries,
//!   loading and the Weibull flaws (their volume per node);
//! * [`error`]: the one error type, with the line of the offending key.
//!
//! The `[validation]` table is kept as written: the verification case it names (the
//! validation crate's `verification` modules) reads its keys and the reference files
//! they name.

pub mod build;
pub mod checks;
pub mod dimensions;
pub mod error;
pub mod lattice;
pub mod load;
pub mod spec;

pub use build::build_scene;
pub use error::CaseError;
pub use load::{
    LoadedCase, SpecCheck, default_case_dir, load_case, load_case_with, load_variant,
    load_variant_with,
};
pub use spec::CaseSpec;
