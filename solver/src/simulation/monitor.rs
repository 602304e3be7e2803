//! The stability monitor: non-finite fields, the energy drift and the EOS density
//! bounds after every step, the optional density clamp, and the warnings recorded in
//! `Warn` mode.

use super::energy::EnergyBudget;
use super::error::SolverError;
use super::reductions::PASS_CHUNK;
use crate::scene::{MonitorAction, Scene};
use crate::state::ParticleState;
use crate::tensor::Vector;
use rayon::prelude::*;

/// A limit crossed in `Warn` mode.
#[derive(Clone, Debug, PartialEq)]
pub struct MonitorWarning {
    pub kind: &'static str,
    pub first: String,
    pub count: u64,
}

/// What the monitor measures the energy drift against: the initial total energy and
/// the largest kinetic energy so far (the scale when both the initial energy and the
/// boundary work are zero).
pub(crate) struct Monitor {
    initial_energy: f64,
    max_kinetic: f64,
}

impl Monitor {
    pub(crate) fn new(initial: EnergyBudget) -> Self {
        Monitor {
            initial_energy: initial.total(),
            max_kinetic: initial.kinetic,
        }
    }

    /// After step `step` at time `time`: a non-finite field is an error at once; then
    /// the energy drift and the EOS density bounds, the limits crossed in that order,
    /// for the caller to flag as the monitor's action says. The state is scanned once
    /// for both kinds of bad particle.
    pub(crate) fn inspect<const D: usize>(
        &mut self,
        scene: &Scene<D>,
        s: &ParticleState<D>,
        boundary_work: f64,
        step: u64,
        time: f64,
    ) -> Result<Vec<SolverError>, SolverError> {
        let options = &scene.monitor;
        let bounds = options.check_density_bounds && !options.clamp_density;
        let (non_finite, outside) = first_bad_particles(scene, s, bounds);
        if let Some(i) = non_finite {
            check_particle(scene, s, i, step, time)?;
        }
        let mut crossed = Vec::new();
        let e = EnergyBudget::of(s, boundary_work);
        self.max_kinetic = self.max_kinetic.max(e.kinetic);
        let scale = {
            let s = self.initial_energy.abs().max(e.boundary_work.abs());
            if s > 0.0 {
                s
            } else {
                self.max_kinetic.max(f64::MIN_POSITIVE)
            }
        };
        let drift = (e.total() - self.initial_energy - e.boundary_work).abs() / scale;
        if drift > options.max_energy_drift {
            crossed.push(SolverError::EnergyDrift {
                step,
                time,
                drift,
                limit: options.max_energy_drift,
            });
        }
        if let Some(i) = outside {
            let mat = &scene.materials[s.material[i] as usize];
            if let Some(e) = outside_bounds(scene, s, i) {
                crossed.push(SolverError::OutsideEosBounds {
                    step,
                    time,
                    particle: s.id[i],
                    ratio: e.0,
                    min: e.1,
                    max: e.2,
                    position: s.position[i].iter().cloned().collect(),
                    material: mat.name.clone(),
                });
            }
        }
        Ok(crossed)
    }
}

/// In `Stop` mode returns the error; in `Warn` mode records it in `warnings` (the
/// first message of each kind and how often that kind occurred) and goes on.
pub(crate) fn flag(
    action: MonitorAction,
    warnings: &mut Vec<MonitorWarning>,
    e: SolverError,
) -> Result<(), SolverError> {
    match action {
        MonitorAction::Stop => Err(e),
        MonitorAction::Warn => {
            let kind = e.kind();
            match warnings.iter_mut().find(|w| w.kind == kind) {
                Some(w) => w.count += 1,
                None => warnings.push(MonitorWarning {
                    kind,
                    first: e.to_string(),
                    count: 1,
                }),
            }
            Ok(())
        }
    }
}

/// Holds every free particle's ρ/ρ0 in its EOS's bounds when the scene asks for it;
/// returns how many were moved.
pub(crate) fn clamp_density<const D: usize>(scene: &Scene<D>, s: &mut ParticleState<D>) -> u64 {
    if !scene.monitor.clamp_density {
        return 0;
    }
    let materials = &scene.materials;
    s.density
        .par_iter_mut()
        .zip(s.material.par_iter().zip(s.damage.par_iter()))
        .with_min_len(4096)
        .map(|(rho, (&m, &damage))| {
            let eos = &materials[m as usize].eos;
            let (Some((lo, hi)), Some(rho0)) = (eos.compression_bounds(), eos.reference_density())
            else {
                return 0;
            };
            // Damaged material opening a crack carries no tension: its density may
            // fall freely, as the monitor allows (the EOS clamps η for the pressure).
            if *rho < lo * rho0 && damage >= 0.5 {
                return 0;
            }
            let held = rho.clamp(lo * rho0, hi * rho0);
            if held != *rho {
                *rho = held;
                1
            } else {
                0
            }
        })
        .sum()
}

/// The error of the first particle (in index order) with a non-finite field or a
/// non-positive density, if any.
pub(crate) fn check_finite<const D: usize>(
    scene: &Scene<D>,
    s: &ParticleState<D>,
    step: u64,
    time: f64,
) -> Result<(), SolverError> {
    match first_bad_particles(scene, s, false).0 {
        Some(i) => check_particle(scene, s, i, step, time),
        None => Ok(()),
    }
}

/// (ρ/ρ0, η_min, η_max) of particle `i` if it is outside its EOS's bounds.
fn outside_bounds<const D: usize>(
    scene: &Scene<D>,
    s: &ParticleState<D>,
    i: usize,
) -> Option<(f64, f64, f64)> {
    let mat = &scene.materials[s.material[i] as usize];
    let (lo, hi) = mat.eos.compression_bounds()?;
    let ratio = s.density[i] / mat.eos.reference_density()?;
    // Damaged material opens cracks: its density falls without limit while its
    // tension is gone, so only intact material is held to η_min.
    let too_low = ratio < lo && s.damage[i] < 0.5;
    (too_low || ratio > hi).then_some((ratio, lo, hi))
}

/// The first particle (in index order) with a non-finite field or a non-positive
/// density, and (with `bounds`) the first outside its EOS's density bounds, over
/// fixed chunks in parallel. A chunk whose fields sum to a finite number with
/// every density positive holds no non-finite value (NaN and ±∞ propagate through
/// a sum); only the rare chunk that fails the test is checked field by field.
pub(crate) fn first_bad_particles<const D: usize>(
    scene: &Scene<D>,
    s: &ParticleState<D>,
    bounds: bool,
) -> (Option<usize>, Option<usize>) {
    let n = s.len();
    let first = |a: Option<usize>, b: Option<usize>| match (a, b) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, y) => x.or(y),
    };
    (0..n.div_ceil(PASS_CHUNK))
        .into_par_iter()
        .map(|c| {
            let range = c * PASS_CHUNK..((c + 1) * PASS_CHUNK).min(n);
            let mut sum = 0.0;
            let mut min_density = f64::INFINITY;
            for i in range.clone() {
                sum += s.position[i].sum()
                    + s.velocity[i].sum()
                    + s.specific_internal_energy[i]
                    + s.smoothing_length[i]
                    + s.deviatoric_stress[i].sum()
                    + s.density[i];
                min_density = min_density.min(s.density[i]);
            }
            let non_finite = if sum.is_finite() && min_density > 0.0 {
                None
            } else {
                range.clone().find(|&i| bad_field(s, i).is_some())
            };
            let outside = if bounds {
                range
                    .clone()
                    .find(|&i| outside_bounds(scene, s, i).is_some())
            } else {
                None
            };
            (non_finite, outside)
        })
        .reduce(|| (None, None), |a, b| (first(a.0, b.0), first(a.1, b.1)))
}

/// The first non-finite field of particle `i` and its value, or a non-positive
/// density.
fn bad_field<const D: usize>(s: &ParticleState<D>, i: usize) -> Option<(&'static str, f64)> {
    let vector_bad = |v: &Vector<D>| v.iter().find(|x| !x.is_finite()).cloned();
    if let Some(x) = vector_bad(&s.position[i]) {
        return Some(("position", x));
    }
    if let Some(x) = vector_bad(&s.velocity[i]) {
        return Some(("velocity", x));
    }
    for (field, value) in [
        ("density", s.density[i]),
        ("specific_internal_energy", s.specific_internal_energy[i]),
        ("smoothing_length", s.smoothing_length[i]),
    ] {
        if !value.is_finite() {
            return Some((field, value));
        }
    }
    if let Some(x) = s.deviatoric_stress[i].iter().find(|x| !x.is_finite()) {
        return Some(("deviatoric_stress", *x));
    }
    if !(s.density[i] > 0.0) {
        return Some(("density", s.density[i]));
    }
    None
}

/// The error naming particle `i`'s bad field, if it has one.
fn check_particle<const D: usize>(
    scene: &Scene<D>,
    s: &ParticleState<D>,
    i: usize,
    step: u64,
    time: f64,
) -> Result<(), SolverError> {
    match bad_field(s, i) {
        Some((field, value)) => Err(SolverError::NonFinite {
            step,
            time,
            particle: s.id[i],
            field,
            value,
            position: s.position[i].iter().cloned().collect(),
            material: scene.materials[s.material[i] as usize].name.clone(),
        }),
        None => Ok(()),
    }
}
