//! Noh's implosion against its exact post-shock state (Noh 1987).

use super::{AcceptanceError, Record, Verification};
use crate::check::Check;
use crate::record::{read_csv_snapshot, snapshot};
use serde::Deserialize;
use shatter_cases::spec::LoadingSpec;
use std::path::Path;

/// The `[validation]` keys of `kind = "noh"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Radii (m) the post-shock density is averaged over; default a quarter to three
    /// quarters of the exact shock radius.
    pub post_shock_window: Option<[f64; 2]>,
    /// Radius (m) of the wall-heating core; default 0.15 of the shock radius.
    pub wall_radius: Option<f64>,
    /// Width (m) of the radial bins; default half a spacing.
    pub bin_width: Option<f64>,
    /// Relative bound on the post-shock density.
    #[serde(default = "density_tolerance")]
    pub density_tolerance: f64,
    /// Relative bound on the shock radius.
    #[serde(default = "shock_tolerance")]
    pub shock_tolerance: f64,
    /// Bound on the energy budget's relative error.
    pub energy_tolerance: Option<f64>,
}

fn density_tolerance() -> f64 {
    0.1
}
fn shock_tolerance() -> f64 {
    0.05
}

impl Params {
    fn window(&self, rs: f64) -> (f64, f64) {
        self.post_shock_window
            .map_or((0.25 * rs, 0.75 * rs), |w| (w[0], w[1]))
    }
}

/// What a Noh run shows against the exact solution (Noh 1987, see [`crate::noh`]).
#[derive(Clone, Debug, PartialEq)]
pub struct NohAnalysis {
    /// Time of the last snapshot (s).
    pub time: f64,
    /// The exact solution's parameters.
    pub problem: crate::noh::Noh,
    /// Radially binned density of the last snapshot.
    pub profile: Vec<crate::noh::RadialBin>,
    /// Outermost radius (m) where the binned density falls through the mid value
    /// between ρ2 and the exact pre-shock density at the shock.
    pub shock_radius: f64,
    /// Mean density over `post_shock_window` (kg/m³).
    pub post_shock_density: f64,
    /// Mean density within `wall_radius` of the origin (kg/m³).
    pub wall_density: f64,
}

/// The Noh analysis of the run in `run_dir`.
pub fn noh_analysis(run_dir: &Path) -> Result<NohAnalysis, AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    let params = rec.params::<Params>()?;
    noh_stats(&rec, &params)
}

fn noh_stats(rec: &Record, params: &Params) -> Result<NohAnalysis, AcceptanceError> {
    let gamma = rec.gamma(0)?;
    let rho0 = rec
        .case()
        .bodies
        .first()
        .ok_or_else(|| rec.missing("case_spec/bodies/0"))?
        .density;
    let Some(LoadingSpec::RadialInflow { speed }) = rec.case().loading else {
        return Err(rec.missing("case_spec/loading/speed of a radial inflow"));
    };
    let problem = crate::noh::Noh {
        gamma,
        rho0,
        speed,
        dimension: rec.summary.dimension,
    };
    let spacing = rec.spacing();
    let (t, snap) = rec.snapshot(0)?;
    let x = rec.column(&snap, snapshot::X)?;
    let zeros = vec![0.0; x.len()];
    let y = snap.column(snapshot::Y).unwrap_or(&zeros);
    let rho = rec.column(&snap, snapshot::DENSITY)?;
    let width = params.bin_width.unwrap_or(0.5 * spacing);
    let profile = crate::noh::radial_profile(x, y, rho, width);
    let rs = problem.shock_radius(t);
    let level = 0.5 * (problem.post_shock_density() + problem.pre_shock_density(rs, t));
    let shock_radius = crate::noh::outermost_fall(&profile, level).unwrap_or(f64::NAN);
    let (r0, r1) = params.window(rs);
    let post_shock_density = crate::noh::annulus_mean(x, y, rho, r0, r1).unwrap_or(f64::NAN);
    let wall = params.wall_radius.unwrap_or(0.15 * rs);
    let wall_density = crate::noh::annulus_mean(x, y, rho, 0.0, wall).unwrap_or(f64::NAN);
    Ok(NohAnalysis {
        time: t,
        problem,
        profile,
        shock_radius,
        post_shock_density,
        wall_density,
    })
}

impl Verification for Params {
    fn checks(&self, rec: &Record) -> Result<Vec<Check>, AcceptanceError> {
        let a = noh_stats(rec, self)?;
        let rho2 = a.problem.post_shock_density();
        let rs = a.problem.shock_radius(a.time);
        let (r0, r1) = self.window(rs);
        let deficit = 1.0 - a.wall_density / rho2;
        Ok(vec![
        Check::within_relative(
            "noh.post_shock_density",
            a.post_shock_density,
            rho2,
            self.density_tolerance,
        )
        .with_note(format!(
            "mean ρ over r ∈ [{r0}, {r1}] against ρ0((γ+1)/(γ-1))^d (Noh 1987)"
        ))
        .with_reason("set before any run from standard SPH's noisy plateau near 16 (Frontiere, Raskin & Owen 2017); no measured ladder yet"),
        Check::within_relative(
            "noh.shock_radius",
            a.shock_radius,
            rs,
            self.shock_tolerance,
        )
        .with_note(format!(
            "radius (m) where the binned ρ falls through the mid value at t = {:.3} s: shock speed {:.4} against (γ-1)u/2 = {:.4}",
            a.time,
            a.shock_radius / a.time,
            a.problem.shock_speed()
        ))
        .with_reason("one initial spacing at nx = 100, the shock placed to about a smoothing length (Frontiere, Raskin & Owen 2017); no measured ladder yet"),
        Check::report("noh.wall_heating_density_deficit", deficit, 0.0).with_note(format!(
            "1 - ρ/ρ2 of the mean density {:.3} within r = {} (the wall-heating error at the origin, known to standard SPH; 0 would be none)",
            a.wall_density,
            self.wall_radius.unwrap_or(0.15 * rs)
        )),
    ])
    }

    fn energy_tolerance(&self) -> Option<f64> {
        self.energy_tolerance
    }
}
