//! Analytic references, error metrics and acceptance checks for shatter's recorded
//! outputs.
//!
//! This crate knows nothing of the solver: it reads what a run recorded
//! ([`record`]) and compares it with references computed here from the literature
//! ([`riemann`], [`piston`], [`plate`], [`grady_kipp`], [`weibull`]) through the
//! [`metrics`] and the [`check`] records. SI units throughout.

pub mod check;
pub mod grady_kipp;
pub mod metrics;
pub mod piston;
pub mod plate;
pub mod record;
pub mod riemann;
mod roots;
pub mod weibull;

pub use check::Check;
pub use grady_kipp::{
    break_band, crack_growth_speed, expected_breaks, expected_fragments,
    grady_kipp_alpha, grady_kipp_fragment_size, longitudinal_speed, rod_strain_rate,
};
pub use metrics::{
    front_position, l1_error, observed_order, period_from_all_crossings,
    period_from_crossings, relative_error,
};
pub use piston::{MieGruneisen, PistonError, PistonProblem, PistonSolution, PistonState};
pub use plate::{
    cantilever_initial_velocity, cantilever_kl, cantilever_mode_shape, plate_angular_frequency,
    plate_period, CANTILEVER_KL,
};
pub use record::{
    read_snapshot, read_summary, read_time_series_csv, RecordError, RunSummary, Snapshot,
    SnapshotRef, TimeSeries,
};
pub use riemann::{sample, sod_star, GasState};
pub use weibull::{
    chi_square_test, chi_square_test_with_constraints, coupon_collector_expected_total,
    count_law_max_deviation, flaws_per_node_expected, kolmogorov_q, ks_test_power_law,
    zero_truncated_poisson_lambda,
};
