//! The time integrator (kick-drift-kick leapfrog with one derivative evaluation per
//! step, as in Phantom: Price et al. 2018, PASA 35:e031) and the stability monitor.

use crate::boundary::{self, Ghost};
use crate::geometry::Geometry;
use crate::neighbours::{NeighbourList, find_neighbours_with_skin_into};
use crate::pair_view::PairView;
use crate::physics::{self, Derivative, Physics, Response, TimeStepVote, hydro, stress, viscosity};
use crate::scene::{DensityUpdate, Scene};
use crate::state::ParticleState;
use crate::tensor::{Tensor, Vector};
use rayon::prelude::*;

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

/// A limit crossed in `Warn` mode.
#[derive(Clone, Debug, PartialEq)]
pub struct MonitorWarning {
    pub kind: &'static str,
    pub first: String,
    pub count: u64,
}

/// Energy of the particles and the work boundaries have done on them (J, per unit
/// depth in 2-D and per unit area in 1-D).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EnergyBudget {
    pub kinetic: f64,
    pub internal: f64,
    pub boundary_work: f64,
}

impl EnergyBudget {
    pub fn total(&self) -> f64 {
        self.kinetic + self.internal
    }
}

/// A running simulation.
pub struct Simulation<const D: usize> {
    pub state: ParticleState<D>,
    /// The scene, its particles moved into `state` (`scene.particles` is empty).
    pub scene: Scene<D>,
    pub physics: Physics,
    pub time: f64,
    pub step: u64,
    /// Work done on the particles by prescribed motions since the start.
    pub boundary_work: f64,
    /// The vote that set the last time step.
    pub last_vote: TimeStepVote,
    pub initial_dt: f64,
    derivatives: Vec<Derivative<D>>,
    response: Vec<Response>,
    view: PairView<D>,
    predicted: ParticleState<D>,
    neighbours: NeighbourList,
    /// What the neighbour lists were built from: they hold every pair within support
    /// until the particles have moved (or their h grown) by more than the skin allows.
    list_basis: ListBasis<D>,
    /// Pairs within support at the last evaluation.
    pairs_within_support: usize,
    /// Per material: where the strength model can skip its melt curve.
    melt_floors: Vec<Option<crate::material::MeltFloor>>,
    next_dt: TimeStepVote,
    boundary_power: f64,
    initial_energy: f64,
    max_kinetic: f64,
    /// Largest smoothing length allowed: twice the largest initial one.
    h_cap: f64,
    /// Axisymmetric geometry: the smallest radius any 1/r is taken at (m).
    axis_floor: f64,
    /// Warnings of the stability monitor in `Warn` mode: the first message of each
    /// kind and how often that kind occurred.
    pub warnings: Vec<MonitorWarning>,
    /// Particle-steps whose density was clamped to the EOS bounds
    /// (`MonitorOptions::clamp_density`).
    pub density_clamps: u64,
}

impl<const D: usize> Simulation<D> {
    /// Sets up the run and evaluates the initial derivatives.
    pub fn new(scene: Scene<D>) -> Result<Self, SolverError> {
        if D == 1
            && scene
                .motions
                .iter()
                .any(|m| matches!(m, crate::scene::Motion::RigidRotation { .. }))
        {
            return Err(SolverError::Scene(
                "a rigid rotation needs at least two dimensions".into(),
            ));
        }
        for (i, &m) in scene.particles.material.iter().enumerate() {
            if m as usize >= scene.materials.len() {
                return Err(SolverError::Scene(format!(
                    "particle {i} has material {m}, but the scene has {}",
                    scene.materials.len()
                )));
            }
        }
        if scene
            .packages
            .iter()
            .any(|p| matches!(p, crate::scene::Package::TensileDamage(_)))
        {
            match &scene.flaws {
                Some(f) if f.start.len() == scene.particles.len() + 1 => {}
                _ => {
                    return Err(SolverError::Scene(
                        "the tensile_damage package needs flaws for every particle".into(),
                    ));
                }
            }
        }
        let mut scene = scene;
        if scene.geometry == Geometry::Axisymmetric {
            check_axisymmetric_scene(&mut scene)?;
        }
        let mut physics = Physics::from_packages(
            &scene.packages,
            scene.kernel,
            scene.h_over_spacing,
            scene.cfl,
        );
        physics.axisymmetric = scene.geometry == Geometry::Axisymmetric;
        // The state starts as the scene's particles: moved, not copied (a third copy
        // of every field besides `state` and `predicted` is 120 B per particle in 2-D).
        let state = std::mem::take(&mut scene.particles);
        let scene_h_max = state.smoothing_length.iter().cloned().fold(0.0, f64::max);
        let scene_h_min = state
            .smoothing_length
            .iter()
            .cloned()
            .fold(f64::INFINITY, f64::min);
        let mut sim = Simulation {
            predicted: state.clone(),
            state,
            scene,
            physics,
            time: 0.0,
            step: 0,
            boundary_work: 0.0,
            last_vote: TimeStepVote {
                dt: 0.0,
                package: "none",
                particle: 0,
            },
            initial_dt: 0.0,
            derivatives: Vec::new(),
            response: Vec::new(),
            view: PairView::default(),
            neighbours: NeighbourList::default(),
            list_basis: ListBasis::default(),
            pairs_within_support: 0,
            melt_floors: Vec::new(),
            next_dt: TimeStepVote {
                dt: 0.0,
                package: "none",
                particle: 0,
            },
            boundary_power: 0.0,
            initial_energy: 0.0,
            max_kinetic: 0.0,
            h_cap: 2.0 * scene_h_max,
            axis_floor: crate::geometry::AXIS_FLOOR * scene_h_min,
            warnings: Vec::new(),
            density_clamps: 0,
        };
        sim.melt_floors = sim
            .scene
            .materials
            .iter()
            .map(|m| m.strength.melt_floor())
            .collect();
        let mut current = std::mem::take(&mut sim.state);
        sim.evaluate(&mut current, false);
        sim.state = current;
        sim.boundary_power = sim.held_power(&sim.state);
        sim.initial_dt = sim.next_dt.dt;
        let e = sim.energy();
        sim.initial_energy = e.total();
        sim.max_kinetic = e.kinetic;
        sim.check_finite(&sim.state)?;
        Ok(sim)
    }

    /// The time step the next call to `step` will take (before capping).
    pub fn proposed_dt(&self) -> f64 {
        self.next_dt.dt
    }

    pub fn energy(&self) -> EnergyBudget {
        let s = &self.state;
        let [kinetic, internal] = ordered_sum(s.len(), |i| {
            [
                0.5 * s.mass[i] * s.velocity[i].norm_squared(),
                s.mass[i] * s.specific_internal_energy[i],
            ]
        });
        EnergyBudget {
            kinetic,
            internal,
            boundary_work: self.boundary_work,
        }
    }

    /// Neighbours per particle, averaged over the last evaluation.
    pub fn mean_neighbours(&self) -> f64 {
        self.pairs_within_support as f64 / self.state.len().max(1) as f64
    }

    /// The last evaluated velocity gradients, pressures etc. (for outputs).
    pub fn pressure(&self) -> Vec<f64> {
        self.response.iter().map(|r| r.pressure).collect()
    }

    /// Advances one step of at most `dt_max`.
    pub fn step(&mut self, dt_max: f64) -> Result<f64, SolverError> {
        let vote = self.next_dt.clone();
        let dt = vote.dt.min(dt_max);
        let floor = self.scene.monitor.min_dt_fraction * self.initial_dt;
        if dt < floor && dt < dt_max {
            let p = vote.particle;
            return self
                .flag(SolverError::TimeStepCollapse {
                    step: self.step,
                    time: self.time,
                    dt,
                    floor,
                    package: vote.package,
                    particle: self.state.id[p],
                    position: self.state.position[p].iter().cloned().collect(),
                })
                .map(|_| 0.0)
                .and_then(|_| self.advance(vote, dt));
        }
        self.advance(vote, dt)
    }

    fn advance(&mut self, vote: TimeStepVote, dt: f64) -> Result<f64, SolverError> {
        let half = 0.5 * dt;
        let physics = self.physics.clone();
        let motions = self.scene.motions.clone();
        let continuity = physics.density == DensityUpdate::Continuity;

        // Kick to the half step, drift to the full step, and predict the full-step
        // state (the kicked state plus half a step of the same rates), in one pass
        // over chunks of particles: the passes are bound by memory traffic. The
        // fields that do not change are copied into the prediction's own buffers in
        // the same pass (seven small parallel copies of their own cost more on two
        // threads than on one).
        let mut pred = std::mem::take(&mut self.predicted);
        {
            let s = &mut self.state;
            let d = &self.derivatives;
            let strength = physics.strength;
            pred.resize(s.len());
            s.chunks_mut(PASS_CHUNK)
                .into_par_iter()
                .zip(pred.chunks_mut(PASS_CHUNK))
                .zip(d.par_chunks(PASS_CHUNK))
                .for_each(|((s, p), d)| {
                    p.mass.copy_from_slice(s.mass);
                    p.plastic_strain.copy_from_slice(s.plastic_strain);
                    p.damage.copy_from_slice(s.damage);
                    p.material.copy_from_slice(s.material);
                    p.motion.copy_from_slice(s.motion);
                    p.id.copy_from_slice(s.id);
                    p.smoothing_length.copy_from_slice(s.smoothing_length);
                    let (x, v, rho, e, sd, m) = (
                        s.position,
                        s.velocity,
                        s.density,
                        s.specific_internal_energy,
                        s.deviatoric_stress,
                        &*s.motion,
                    );
                    let (px, pv, prho, pe, psd) = (
                        p.position,
                        p.velocity,
                        p.density,
                        p.specific_internal_energy,
                        p.deviatoric_stress,
                    );
                    for k in 0..x.len() {
                        let d = &d[k];
                        let free = m[k] == crate::state::FREE;
                        if free {
                            v[k] += d.acceleration * half;
                            x[k] += (v[k] + d.xsph) * dt;
                        } else {
                            let motion = &motions[m[k] as usize];
                            x[k] = boundary::prescribed_drift(motion, &x[k], dt);
                            v[k] = boundary::prescribed_velocity(motion, &x[k]);
                        }
                        if continuity {
                            rho[k] += d.density_rate * half;
                        }
                        e[k] += d.energy_rate * half;
                        if strength {
                            sd[k] += d.stress_rate * half;
                        }
                        px[k] = x[k];
                        pv[k] = if free {
                            v[k] + d.acceleration * half
                        } else {
                            v[k]
                        };
                        prho[k] = if continuity {
                            rho[k] + d.density_rate * half
                        } else {
                            rho[k]
                        };
                        pe[k] = e[k] + d.energy_rate * half;
                        psd[k] = if strength {
                            sd[k] + d.stress_rate * half
                        } else {
                            sd[k]
                        };
                    }
                });
        }
        // With the continuity equation the density is final here, so the material
        // response computed with the plasticity is the one the evaluation needs.
        let mut response = std::mem::take(&mut self.response);
        let reuse = !matches!(physics.density, DensityUpdate::Summation);
        self.clamp_density(&mut pred);
        self.finalise(&mut pred, reuse.then_some(&mut response), None);
        self.response = response;
        self.evaluate(&mut pred, reuse);

        // Second kick with the new derivatives.
        {
            let s = &mut self.state;
            let d = &self.derivatives;
            let strength = physics.strength;
            (
                s.velocity.par_chunks_mut(PASS_CHUNK),
                s.density.par_chunks_mut(PASS_CHUNK),
                s.specific_internal_energy.par_chunks_mut(PASS_CHUNK),
                s.deviatoric_stress.par_chunks_mut(PASS_CHUNK),
                s.motion.par_chunks(PASS_CHUNK),
                d.par_chunks(PASS_CHUNK),
                pred.density.par_chunks(PASS_CHUNK),
            )
                .into_par_iter()
                .for_each(|(v, rho, e, sd, m, d, rho_pred)| {
                    for k in 0..v.len() {
                        let d = &d[k];
                        if m[k] == crate::state::FREE {
                            v[k] += d.acceleration * half;
                        }
                        if continuity {
                            rho[k] += d.density_rate * half;
                        } else {
                            rho[k] = rho_pred[k];
                        }
                        e[k] += d.energy_rate * half;
                        if strength {
                            sd[k] += d.stress_rate * half;
                        }
                    }
                });
        }
        let mut s = std::mem::take(&mut self.state);
        self.density_clamps += self.clamp_density(&mut s);
        self.finalise(&mut s, None, Some(dt));
        let power = self.held_power(&s);
        self.boundary_work += half * (self.boundary_power + power);
        self.boundary_power = power;
        self.state = s;
        self.predicted = pred;
        self.time += dt;
        self.step += 1;
        self.last_vote = TimeStepVote { dt, ..vote };
        self.check_state()?;
        Ok(dt)
    }

    /// Power delivered by prescribed motions: the SPH force on a held particle is
    /// discarded, so -Σ_held m a·v flows in through the boundary.
    fn held_power(&self, s: &ParticleState<D>) -> f64 {
        let [p] = ordered_sum(s.len(), |i| {
            if s.motion[i] != crate::state::FREE {
                [-s.mass[i] * self.derivatives[i].acceleration.dot(&s.velocity[i])]
            } else {
                [0.0]
            }
        });
        p
    }

    /// Plasticity, smoothing length and (given `damage_dt`) damage growth after an
    /// update, in one pass over the particles that evaluates the EOS and the strength
    /// model once per particle. With `response` it also stores the material response
    /// at the finalised state, which `evaluate` then reuses (the shear modulus does not
    /// depend on the plastic strain; the stored yield stress is the one before this
    /// update's radial return).
    fn finalise(
        &self,
        s: &mut ParticleState<D>,
        response: Option<&mut Vec<Response>>,
        damage_dt: Option<f64>,
    ) {
        let physics = &self.physics;
        let materials = &self.scene.materials;
        let plastic = physics.strength && physics.plasticity;
        let strength = physics.strength;
        let damage = match (damage_dt, physics.damage, self.scene.flaws.as_ref()) {
            (Some(dt), Some(options), Some(flaws)) => Some((dt, options, flaws)),
            _ => None,
        };
        let want_response = response.is_some();
        let need_material = want_response || plastic || damage.is_some();
        // The sound speed costs two more EOS calls (Mie-Grüneisen): only when used.
        let need_sound_speed = want_response || damage.is_some();
        let extent = physics.kernel.extent();
        let eta = physics.h_over_spacing;
        let inv_d = 1.0 / D as f64;
        let h_cap = self.h_cap;
        let axisymmetric = physics.axisymmetric;
        let floor = self.axis_floor;
        let two_pi = 2.0 * std::f64::consts::PI;
        let ParticleState {
            position,
            mass,
            density,
            specific_internal_energy: energy,
            smoothing_length,
            deviatoric_stress,
            plastic_strain,
            damage: damage_field,
            material,
            id,
            ..
        } = s;
        let (position, mass, density, energy, material, id) =
            (&*position, &*mass, &*density, &*energy, &*material, &*id);
        let work = |i: usize, sd: &mut Tensor<D>, ep: &mut f64, h: &mut f64, dmg: &mut f64| {
            let mat = &materials[material[i] as usize];
            let rho = density[i];
            let e = energy[i];
            let (p, c2, g, y) = if need_material {
                let (p, c2) = if need_sound_speed {
                    mat.eos.pressure_and_sound_speed2(rho, e)
                } else {
                    (mat.eos.pressure(rho, e), 0.0)
                };
                let floor = self.melt_floors[material[i] as usize];
                let (g, y) = mat.strength.modulus_and_yield_above(rho, e, p, *ep, floor);
                (p, c2, g, y)
            } else {
                (0.0, 0.0, 0.0, 0.0)
            };
            if plastic {
                *ep += stress::radial_return(sd, y, g);
            }
            // Material with no shear modulus (melted, or a fluid) carries no deviator.
            if strength && !mat.strength.has_shear() {
                *sd = Tensor::<D>::zeros();
            }
            *h = if axisymmetric {
                // h from the lattice cell area A = m/(2π r ρ), not from the ring volume.
                let area = mass[i] / (two_pi * position[i][0].max(floor) * rho);
                (eta * area.sqrt()).min(h_cap)
            } else {
                let v = mass[i] / rho;
                let from_density = eta
                    * match D {
                        1 => v,
                        2 => v.sqrt(),
                        _ => v.powf(inv_d),
                    };
                // A node on a crack face loses its neighbours and its density falls
                // without bound: uncapped, its h would reach across the body and the
                // cell size (set by the largest h) would make the search O(N²).
                from_density.min(h_cap)
            };
            if let Some((dt, options, flaws)) = damage {
                *dmg = grown_damage(
                    *dmg, &options, flaws, extent, dt, rho, p, c2, g, sd, *ep, *h, id[i],
                );
            }
            Response {
                pressure: p,
                sound_speed: c2.sqrt(),
                shear_modulus: g,
                yield_stress: y,
            }
        };
        let fields = deviatoric_stress
            .par_iter_mut()
            .zip(plastic_strain.par_iter_mut())
            .zip(smoothing_length.par_iter_mut())
            .zip(damage_field.par_iter_mut())
            .with_min_len(512);
        match response {
            Some(out) => {
                out.resize(density.len(), Response::default());
                fields
                    .zip(out.par_iter_mut())
                    .enumerate()
                    .for_each(|(i, ((((sd, ep), h), dmg), r))| *r = work(i, sd, ep, h, dmg));
            }
            None => fields.enumerate().for_each(|(i, (((sd, ep), h), dmg))| {
                work(i, sd, ep, h, dmg);
            }),
        }
    }

    /// Evaluates all derivatives at state `s` (density is replaced by its summed value
    /// in summation mode) and the time-step votes that follow.
    /// With `response_ready` the material response of `s` is already in `self.response`.
    fn evaluate(&mut self, s: &mut ParticleState<D>, response_ready: bool) {
        let n = s.len();
        let extent = self.physics.kernel.extent();
        let ghosts: Vec<Ghost> = boundary::make_ghosts(
            &self.scene.mirrors,
            &s.position,
            &s.smoothing_length,
            extent,
        );
        let total = n + ghosts.len();
        self.view.resize(total);
        // Positions, h and mass of ghosts are needed for the neighbour search and the
        // summed density; the rest is mirrored after the material pre-pass. The
        // density is the view's once it is final (`fill_owner_view`, after summation).
        {
            let v = &mut self.view;
            (
                v.position[..n].par_chunks_mut(PASS_CHUNK),
                v.smoothing_length[..n].par_chunks_mut(PASS_CHUNK),
                v.mass[..n].par_chunks_mut(PASS_CHUNK),
                v.velocity[..n].par_chunks_mut(PASS_CHUNK),
            )
                .into_par_iter()
                .zip((
                    s.position.par_chunks(PASS_CHUNK),
                    s.smoothing_length.par_chunks(PASS_CHUNK),
                    s.mass.par_chunks(PASS_CHUNK),
                    s.velocity.par_chunks(PASS_CHUNK),
                ))
                .for_each(|((x, h, m, u), (sx, sh, sm, su))| {
                    x.copy_from_slice(sx);
                    h.copy_from_slice(sh);
                    m.copy_from_slice(sm);
                    u.copy_from_slice(su);
                });
        }
        boundary::mirror_into_view(&self.scene.mirrors, &ghosts, n, &mut self.view);
        if !self.list_basis.still_valid(n, &ghosts, &self.view, extent) {
            let h_max = self.view.smoothing_length[..total]
                .iter()
                .cloned()
                .fold(0.0, f64::max);
            let skin = SKIN * extent * h_max;
            find_neighbours_with_skin_into(
                &mut self.neighbours,
                &self.view.position[..total],
                &self.view.smoothing_length[..total],
                n,
                extent,
                skin,
            );
            self.list_basis
                .record(n, ghosts.clone(), &self.view, total, skin);
        }
        if self.physics.density == DensityUpdate::Summation {
            let summed =
                physics::summation_density(self.physics.kernel, &self.view, &self.neighbours, n);
            for (i, (rho, omega)) in summed.into_iter().enumerate() {
                s.density[i] = rho;
                self.view.grad_h[i] = omega;
            }
        }
        if !response_ready {
            physics::material_response_into(
                s,
                &s.density,
                &self.scene.materials,
                &mut self.response,
            );
        }
        physics::fill_owner_view(&self.physics, s, &s.density, &self.response, &mut self.view);
        let axisymmetric = self.physics.axisymmetric;
        if axisymmetric {
            crate::geometry::owners_to_ring_view(&mut self.view, n, self.axis_floor);
        }
        boundary::mirror_into_view(&self.scene.mirrors, &ghosts, n, &mut self.view);
        if axisymmetric {
            crate::geometry::continue_ghosts_across_axis(&mut self.view, n);
        }
        let mut derivs = std::mem::take(&mut self.derivatives);
        let (physics, response, floor) = (&self.physics, &self.response, self.axis_floor);
        let damaged_continuity = physics.damage.is_some();
        let pairs_within_support = std::sync::atomic::AtomicUsize::new(0);
        // The per-particle terms that follow from the pair sums: the hoop terms of the
        // axisymmetric geometry, the density rate of damaged nodes and the Jaumann
        // stress rate.
        let finish = |first: usize, chunk: &mut [Derivative<D>]| {
            let mut pairs = 0;
            for (k, d) in chunk.iter_mut().enumerate() {
                let i = first + k;
                pairs += d.neighbours as usize;
                if axisymmetric {
                    let r = s.position[i][0].max(floor);
                    let rho = s.density[i];
                    let hoop_strain_rate = s.velocity[i][0] / r;
                    let hoop_stress =
                        hydro::out_of_plane_stress(physics, s, i, response[i].pressure);
                    // Hoop force and hoop work: they cancel in the energy particle by
                    // particle.
                    d.acceleration[0] -= hoop_stress / (rho * r);
                    d.energy_rate += hoop_stress * hoop_strain_rate / rho;
                    // The pair loop's rate is that of η' = rρ; the (corrected) gradient
                    // with the hoop rate is exact for the linear fields near the axis.
                    d.density_rate = -rho
                        * (d.velocity_gradient.trace() + d.interface_divergence + hoop_strain_rate);
                    if physics.strength {
                        let g = response[i].shear_modulus;
                        d.stress_rate = if g > 0.0 {
                            stress::jaumann_stress_rate_with_hoop(
                                &d.velocity_gradient,
                                &s.deviatoric_stress[i],
                                g,
                                hoop_strain_rate,
                            )
                        } else {
                            Tensor::<D>::zeros()
                        };
                    }
                } else {
                    if damaged_continuity && s.damage[i] >= 1.0 {
                        // A failed node (D = 1) is crack material, bonded to nothing: as
                        // at a material interface, it keeps its own density scale,
                        // ρ_i ∇·v (Spheral's form, that of the (r, z) branch above),
                        // rather than Σ_j m_j v_ij·∇W_ij, which is set by the
                        // neighbours' densities and, once the failed node's density is
                        // far below theirs, takes more than its density in one step (a
                        // failed grip node among separating failed neighbours fell to a
                        // negative density, docs/fragmentation-study.md). ρ_i ∇·v only
                        // scales the density, so it never crosses zero while
                        // |∇·v| dt / 2 < 1, which the Courant step keeps. Partly
                        // damaged nodes still carry (1 - D) of their bonds and keep the
                        // continuum form (switching them too broke the flyer strip's
                        // energy budget; measured in docs/fragmentation-study.md).
                        let rho = s.density[i];
                        d.density_rate =
                            -rho * (d.velocity_gradient.trace() + d.interface_divergence);
                    }
                    if physics.strength {
                        let g = response[i].shear_modulus;
                        d.stress_rate = if g > 0.0 {
                            stress::jaumann_stress_rate(
                                &d.velocity_gradient,
                                &s.deviatoric_stress[i],
                                g,
                            )
                        } else {
                            Tensor::<D>::zeros()
                        };
                    }
                }
            }
            // An integer sum: the same in any order.
            pairs_within_support.fetch_add(pairs, std::sync::atomic::Ordering::Relaxed);
        };
        physics::pair_loop_into(
            physics,
            &mut self.view,
            &self.neighbours,
            n,
            &mut derivs,
            finish,
        );
        self.pairs_within_support = pairs_within_support.into_inner();
        self.derivatives = derivs;
        self.next_dt = self.time_step_votes(s);
    }

    fn time_step_votes(&self, s: &ParticleState<D>) -> TimeStepVote {
        // Each package's smallest dt (first particle among equals) replaces the vote
        // if strictly smaller: what the one-particle-at-a-time loops chose. The three
        // packages are scanned in one pass.
        let (physics, response, derivatives) = (&self.physics, &self.response, &self.derivatives);
        let [courant, viscous, acceleration] = first_smallest_each(s.len(), |i| {
            let viscous = physics.viscosity.as_ref().and_then(|av| {
                (derivatives[i].max_mu > 0.0).then(|| {
                    viscosity::viscous_dt(
                        av,
                        physics.cfl,
                        s.smoothing_length[i],
                        response[i].sound_speed,
                        derivatives[i].max_mu,
                    )
                })
            });
            let acceleration = if s.motion[i] != crate::state::FREE {
                None
            } else {
                let a = derivatives[i].acceleration.norm();
                // Monaghan (1992): dt ≤ 0.25 √(h/|a|).
                (a > 0.0).then(|| 0.25 * (s.smoothing_length[i] / a).sqrt())
            };
            [
                Some(hydro::courant_dt(physics, s, response, i)),
                viscous,
                acceleration,
            ]
        });
        let (dt, particle) = courant.unwrap_or((f64::INFINITY, 0));
        let mut vote = TimeStepVote {
            dt,
            package: "hydro",
            particle,
        };
        for (best, package) in [
            (viscous, "artificial_viscosity"),
            (acceleration, "acceleration"),
        ] {
            if let Some((dt, particle)) = best.filter(|&(dt, _)| dt < vote.dt) {
                vote = TimeStepVote {
                    dt,
                    package,
                    particle,
                };
            }
        }
        vote
    }

    /// In `Stop` mode returns the error; in `Warn` mode records it and goes on.
    fn flag(&mut self, e: SolverError) -> Result<(), SolverError> {
        match self.scene.monitor.action {
            crate::scene::MonitorAction::Stop => Err(e),
            crate::scene::MonitorAction::Warn => {
                let kind = e.kind();
                match self.warnings.iter_mut().find(|w| w.kind == kind) {
                    Some(w) => w.count += 1,
                    None => self.warnings.push(MonitorWarning {
                        kind,
                        first: e.to_string(),
                        count: 1,
                    }),
                }
                Ok(())
            }
        }
    }

    /// Holds every free particle's ρ/ρ0 in its EOS's bounds when the scene asks for
    /// it; returns how many were moved.
    fn clamp_density(&self, s: &mut ParticleState<D>) -> u64 {
        if !self.scene.monitor.clamp_density {
            return 0;
        }
        let materials = &self.scene.materials;
        s.density
            .par_iter_mut()
            .zip(s.material.par_iter().zip(s.damage.par_iter()))
            .with_min_len(4096)
            .map(|(rho, (&m, &damage))| {
                let eos = &materials[m as usize].eos;
                let (Some((lo, hi)), Some(rho0)) =
                    (eos.compression_bounds(), eos.reference_density())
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

    /// After a step: non-finite fields (an error at once), then the energy drift and
    /// the EOS density bounds (errors or warnings as the monitor says). The state is
    /// scanned once for both kinds of bad particle.
    fn check_state(&mut self) -> Result<(), SolverError> {
        let bounds = self.scene.monitor.check_density_bounds && !self.scene.monitor.clamp_density;
        let (non_finite, outside) = self.first_bad_particles(&self.state, bounds);
        if let Some(i) = non_finite {
            self.check_particle(&self.state, i)?;
        }
        let e = self.energy();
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
        if drift > self.scene.monitor.max_energy_drift {
            self.flag(SolverError::EnergyDrift {
                step: self.step,
                time: self.time,
                drift,
                limit: self.scene.monitor.max_energy_drift,
            })?;
        }
        if let Some(i) = outside {
            let s = &self.state;
            let mat = &self.scene.materials[s.material[i] as usize];
            if let Some(e) = self.outside_bounds(s, i) {
                self.flag(SolverError::OutsideEosBounds {
                    step: self.step,
                    time: self.time,
                    particle: s.id[i],
                    ratio: e.0,
                    min: e.1,
                    max: e.2,
                    position: s.position[i].iter().cloned().collect(),
                    material: mat.name.clone(),
                })?;
            }
        }
        Ok(())
    }

    /// (ρ/ρ0, η_min, η_max) of particle `i` if it is outside its EOS's bounds.
    fn outside_bounds(&self, s: &ParticleState<D>, i: usize) -> Option<(f64, f64, f64)> {
        let mat = &self.scene.materials[s.material[i] as usize];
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
    fn first_bad_particles(
        &self,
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
                    range.clone().find(|&i| self.check_particle(s, i).is_err())
                };
                let outside = if bounds {
                    range.clone().find(|&i| self.outside_bounds(s, i).is_some())
                } else {
                    None
                };
                (non_finite, outside)
            })
            .reduce(|| (None, None), |a, b| (first(a.0, b.0), first(a.1, b.1)))
    }

    fn check_finite(&self, s: &ParticleState<D>) -> Result<(), SolverError> {
        match self.first_bad_particles(s, false).0 {
            Some(i) => self.check_particle(s, i),
            None => Ok(()),
        }
    }

    fn check_particle(&self, s: &ParticleState<D>, i: usize) -> Result<(), SolverError> {
        let fail = |i: usize, field: &'static str, value: f64| SolverError::NonFinite {
            step: self.step,
            time: self.time,
            particle: s.id[i],
            field,
            value,
            position: s.position[i].iter().cloned().collect(),
            material: self.scene.materials[s.material[i] as usize].name.clone(),
        };
        let vector_bad = |v: &Vector<D>| v.iter().find(|x| !x.is_finite()).cloned();
        if let Some(x) = vector_bad(&s.position[i]) {
            return Err(fail(i, "position", x));
        }
        if let Some(x) = vector_bad(&s.velocity[i]) {
            return Err(fail(i, "velocity", x));
        }
        for (field, value) in [
            ("density", s.density[i]),
            ("specific_internal_energy", s.specific_internal_energy[i]),
            ("smoothing_length", s.smoothing_length[i]),
        ] {
            if !value.is_finite() {
                return Err(fail(i, field, value));
            }
        }
        if let Some(x) = s.deviatoric_stress[i].iter().find(|x| !x.is_finite()) {
            return Err(fail(i, "deviatoric_stress", *x));
        }
        if !(s.density[i] > 0.0) {
            return Err(fail(i, "density", s.density[i]));
        }
        Ok(())
    }
}

/// For each of N votes, the smallest finite `dt(i)[k]` and the first particle that has
/// it (None where no particle votes), over fixed chunks in parallel; the same choice
/// as a loop replacing its vote when strictly smaller.
fn first_smallest_each<const N: usize>(
    n: usize,
    dt: impl Fn(usize) -> [Option<f64>; N] + Sync,
) -> [Option<(f64, usize)>; N] {
    // (∞, ·) is "no vote": a vote must be finite, and a chunk scanned in index order
    // keeps the first of equals by replacing only on strictly smaller.
    let best = (0..n.div_ceil(PASS_CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut best = [(f64::INFINITY, usize::MAX); N];
            for i in c * PASS_CHUNK..((c + 1) * PASS_CHUNK).min(n) {
                for (b, d) in best.iter_mut().zip(dt(i)) {
                    if let Some(d) = d.filter(|&d| d < b.0) {
                        *b = (d, i);
                    }
                }
            }
            best
        })
        .reduce(
            || [(f64::INFINITY, usize::MAX); N],
            |mut a, b| {
                for (x, y) in a.iter_mut().zip(b) {
                    if y.0 < x.0 || (y.0 == x.0 && y.1 < x.1) {
                        *x = y;
                    }
                }
                a
            },
        );
    best.map(|(dt, i)| (dt < f64::INFINITY).then_some((dt, i)))
}

/// A node's damage after `dt` of growth from its activated flaws, at density `rho`,
/// EOS pressure `p` and squared sound speed `c2`, shear modulus `g`, (undamaged)
/// deviator `sdev`, plastic strain `plastic` and smoothing length `h`.
#[allow(clippy::too_many_arguments)]
#[inline]
fn grown_damage<const D: usize>(
    d: f64,
    options: &crate::damage::DamageOptions,
    flaws: &crate::flaws::Flaws,
    extent: f64,
    dt: f64,
    rho: f64,
    p: f64,
    c2: f64,
    g: f64,
    sdev: &Tensor<D>,
    plastic: f64,
    h: f64,
    id: u32,
) -> f64 {
    let bulk = rho * c2;
    let young = crate::damage::young_modulus(bulk, g);
    if young <= 0.0 {
        return d;
    }
    // Undamaged stress: the state keeps S and the EOS pressure unreduced.
    let sigma = sdev - Tensor::<D>::identity() * p;
    let (szz, mult) = crate::tensor::out_of_plane_deviator(sdev);
    let out_of_plane = if mult > 0.0 {
        szz - p
    } else {
        f64::NEG_INFINITY
    };
    let tension = crate::damage::max_principal_stress(&sigma, out_of_plane);
    let strain = match options.failure_strain {
        crate::damage::FailureStrain::Stress => tension / young,
        crate::damage::FailureStrain::PseudoPlastic if tension > 0.0 => tension / young + plastic,
        crate::damage::FailureStrain::PseudoPlastic => tension / young,
    };
    let thresholds = flaws.of(id as usize);
    let n_active = crate::damage::active_flaws(thresholds, strain);
    let c_l = ((bulk + 4.0 / 3.0 * g) / rho).sqrt();
    let crack_speed = options.crack_speed_fraction * c_l;
    let radius = match options.growth_radius {
        crate::damage::GrowthRadius::KernelExtent => extent * h,
        crate::damage::GrowthRadius::SmoothingLength => h,
        crate::damage::GrowthRadius::ActiveFlawSpacing => {
            let w = options
                .weibull
                .as_ref()
                .expect("the scene builder gives the Weibull law with active_flaw_spacing");
            // The density k ε^m counts every active flaw: the rate is c_g/R_s, not
            // n_act c_g/R_s.
            let rate = crack_speed / crate::damage::active_flaw_radius(w, strain);
            return crate::damage::grow_at_rate(d, n_active, thresholds.len(), rate, dt);
        }
    };
    crate::damage::grow(d, n_active, thresholds.len(), crack_speed, radius, dt)
}

/// Particles per work item of the integrator's passes and scans. Small enough that
/// the calling thread takes over most of a pass when the other worker is slow to
/// wake (BENCHMARKS.md has the measured thread scaling).
const PASS_CHUNK: usize = 512;

/// Particles per partial sum of `ordered_sum`: fixed, because the partition is part
/// of the result.
const SUM_CHUNK: usize = 2048;

/// Σ_i term(i) of each of N quantities over 0..n, summed in fixed chunks of SUM_CHUNK
/// and then over the chunks in order: the same additions at any thread count, so a
/// reported energy does not depend on it.
fn ordered_sum<const N: usize>(n: usize, term: impl Fn(usize) -> [f64; N] + Sync) -> [f64; N] {
    let partial: Vec<[f64; N]> = (0..n.div_ceil(SUM_CHUNK))
        .into_par_iter()
        .map(|c| {
            let mut sum = [0.0; N];
            for i in c * SUM_CHUNK..((c + 1) * SUM_CHUNK).min(n) {
                for (s, t) in sum.iter_mut().zip(term(i)) {
                    *s += t;
                }
            }
            sum
        })
        .collect();
    let mut total = [0.0; N];
    for p in partial {
        for (s, t) in total.iter_mut().zip(p) {
            *s += t;
        }
    }
    total
}

/// Skin of the neighbour lists, as a fraction of the largest support.
const SKIN: f64 = 0.1;

/// Positions and smoothing lengths (owners, then ghosts) the neighbour lists were
/// built from, the ghosts, and the skin.
#[derive(Clone, Debug, Default)]
struct ListBasis<const D: usize> {
    built: bool,
    owners: usize,
    ghosts: Vec<Ghost>,
    position: Vec<Vector<D>>,
    smoothing_length: Vec<f64>,
    skin: f64,
}

impl<const D: usize> ListBasis<D> {
    /// A pair missing from the lists was at least `extent · max(h_i, h_j) + skin` apart
    /// when they were built; it is still outside the current support if twice the
    /// largest displacement plus `extent` times the largest growth of h is below the
    /// skin. The same ghosts (same sources, same planes) are needed: a mirror image
    /// moves as its source does.
    fn still_valid(
        &self,
        owners: usize,
        ghosts: &[Ghost],
        view: &PairView<D>,
        extent: f64,
    ) -> bool {
        let total = owners + ghosts.len();
        if !self.built || self.owners != owners || self.ghosts != ghosts {
            return false;
        }
        // A NaN anywhere must force a rebuild: max that keeps NaN.
        let keep_nan_max = |a: f64, b: f64| if a.is_nan() || a >= b { a } else { b };
        let (moved2, grown) = (0..total)
            .into_par_iter()
            .with_min_len(4096)
            .map(|i| {
                let moved2 = (view.position[i] - self.position[i]).norm_squared();
                let grown = (view.smoothing_length[i] - self.smoothing_length[i]).max(0.0);
                let grown = if view.smoothing_length[i].is_nan() {
                    f64::NAN
                } else {
                    grown
                };
                (moved2, grown)
            })
            .reduce(
                || (0.0, 0.0),
                |a, b| (keep_nan_max(a.0, b.0), keep_nan_max(a.1, b.1)),
            );
        // 1 % of the skin spare for the rounding of the search's comparisons.
        2.0 * moved2.sqrt() + extent * grown <= 0.99 * self.skin
    }

    fn record(
        &mut self,
        owners: usize,
        ghosts: Vec<Ghost>,
        view: &PairView<D>,
        total: usize,
        skin: f64,
    ) {
        self.built = true;
        self.owners = owners;
        self.ghosts = ghosts;
        self.position.clear();
        self.position.extend_from_slice(&view.position[..total]);
        self.smoothing_length.clear();
        self.smoothing_length
            .extend_from_slice(&view.smoothing_length[..total]);
        self.skin = skin;
    }
}

/// Refuses what the axisymmetric formulation does not cover and adds the axis mirror.
fn check_axisymmetric_scene<const D: usize>(scene: &mut Scene<D>) -> Result<(), SolverError> {
    let refuse = |m: &str| Err(SolverError::Scene(format!("axisymmetric geometry: {m}")));
    if D != 2 {
        return refuse("needs two dimensions (x = r, y = z)");
    }
    for pkg in &scene.packages {
        match pkg {
            crate::scene::Package::Hydro {
                density: DensityUpdate::Summation,
            } => return refuse("summed density is not implemented; use the continuity equation"),
            crate::scene::Package::Xsph { .. } => return refuse("XSPH is not implemented"),
            _ => {}
        }
    }
    if let Some(i) = scene.particles.position.iter().position(|x| !(x[0] > 0.0)) {
        return refuse(&format!(
            "particle {i} is at r = {} (every node needs r > 0)",
            scene.particles.position[i][0]
        ));
    }
    let axis = crate::scene::MirrorPlane {
        point: Vector::<D>::zeros(),
        normal: Vector::<D>::from_fn(|k, _| if k == 0 { 1.0 } else { 0.0 }),
    };
    for m in &scene.mirrors {
        // Only planes z = const are symmetries of a body of revolution besides the axis.
        let is_axis = *m == axis;
        if !is_axis && m.normal[0] != 0.0 {
            return refuse("a mirror plane must be the axis r = 0 or a plane z = const");
        }
    }
    if !scene.mirrors.contains(&axis) {
        scene.mirrors.push(axis);
    }
    Ok(())
}

impl<const D: usize> Simulation<D> {
    pub(crate) fn integrator_state(&self) -> (TimeStepVote, f64) {
        (self.next_dt.clone(), self.boundary_power)
    }

    pub(crate) fn derivatives_slice(&self) -> &[Derivative<D>] {
        &self.derivatives
    }

    pub(crate) fn set_integrator_state(
        &mut self,
        derivatives: Vec<Derivative<D>>,
        next_dt: TimeStepVote,
        power: f64,
    ) {
        self.derivatives = derivatives;
        self.next_dt = next_dt;
        self.boundary_power = power;
    }

    /// Smallest distance between two particles (ghosts excluded) at the last
    /// evaluation: the tensile-instability clumping monitor.
    pub fn min_pair_distance(&self) -> f64 {
        let n = self.state.len();
        (0..n)
            .into_par_iter()
            .map(|i| {
                let (xi, hi) = (self.view.position[i], self.view.smoothing_length[i]);
                let extent = self.physics.kernel.extent();
                self.neighbours
                    .of(i)
                    .iter()
                    .filter(|&&j| (j as usize) < n)
                    .filter_map(|&j| {
                        let j = j as usize;
                        let r2 = (xi - self.view.position[j]).norm_squared();
                        let support = extent * hi.max(self.view.smoothing_length[j]);
                        (r2 < support * support).then(|| r2.sqrt())
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .reduce(|| f64::INFINITY, f64::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::Kernel;
    use crate::material::{Eos, Material, Strength};
    use crate::scene::{DensityUpdate, MonitorOptions, Package};

    fn gas(n: usize) -> Scene<1> {
        let mut p = ParticleState::<1>::default();
        for i in 0..n {
            p.push(
                Vector::<1>::new(i as f64 * 0.01),
                Vector::<1>::zeros(),
                0.01,
                1.0,
                2.5,
                0.013,
                0,
            );
        }
        Scene {
            particles: p,
            materials: vec![Material {
                name: "gas".into(),
                eos: Eos::IdealGas { gamma: 1.4 },
                strength: Strength::None,
            }],
            packages: vec![Package::Hydro {
                density: DensityUpdate::Continuity,
            }],
            kernel: Kernel::CubicSpline,
            h_over_spacing: 1.3,
            cfl: 0.3,
            motions: vec![],
            mirrors: vec![],
            monitor: MonitorOptions::default(),
            flaws: None,
            geometry: Default::default(),
        }
    }

    /// Two elastic blocks, steel below y = 0 and aluminium above, 6 rows each at 1 mm,
    /// `columns` wide, the aluminium moving at `velocity`. `confined`: between mirror
    /// planes at y = ±6 mm, both compressed to 0.8 GPa (ρ/ρ0 = 1.005 and 1.0105).
    fn two_blocks(velocity: [f64; 2], sliding: bool, columns: usize, confined: bool) -> Scene<2> {
        let dx = 1e-3;
        let mut p = ParticleState::<2>::default();
        let squeeze = |k: f64| if confined { 1.0 + 0.8e9 / k } else { 1.0 };
        for (material, rho0, bulk, y0, v) in [
            (0u16, 7900.0, 160e9, -6.0, [0.0, 0.0]),
            (1, 2700.0, 76e9, 0.0, velocity),
        ] {
            for i in 0..columns {
                for j in 0..6 {
                    let x = Vector::<2>::new((i as f64 + 0.5) * dx, (y0 + j as f64 + 0.5) * dx);
                    let v = Vector::<2>::new(v[0], v[1]);
                    let rho = rho0 * squeeze(bulk);
                    p.push(x, v, rho0 * dx * dx, rho, 0.0, 1.3 * dx, material);
                }
            }
        }
        let solid = |name: &str, rho0: f64, bulk: f64, shear: f64| Material {
            name: name.into(),
            eos: Eos::Linear {
                rho0,
                bulk_modulus: bulk,
            },
            strength: Strength::Elastic {
                shear_modulus: shear,
            },
        };
        let mut packages = vec![
            Package::Hydro {
                density: DensityUpdate::Continuity,
            },
            Package::DeviatoricStress,
            Package::ArtificialViscosity(Default::default()),
        ];
        if sliding {
            packages.push(Package::SlidingInterfaces);
        }
        let mirrors = if confined {
            vec![
                crate::scene::MirrorPlane {
                    point: Vector::<2>::new(0.0, -6.0 * dx),
                    normal: Vector::<2>::new(0.0, 1.0),
                },
                crate::scene::MirrorPlane {
                    point: Vector::<2>::new(0.0, 6.0 * dx),
                    normal: Vector::<2>::new(0.0, -1.0),
                },
            ]
        } else {
            vec![]
        };
        Scene {
            particles: p,
            materials: vec![
                solid("steel", 7900.0, 160e9, 77e9),
                solid("aluminium", 2700.0, 76e9, 26e9),
            ],
            packages,
            kernel: Kernel::CubicSpline,
            h_over_spacing: 1.3,
            cfl: 0.3,
            motions: vec![],
            mirrors,
            monitor: MonitorOptions::default(),
            flaws: None,
            geometry: Default::default(),
        }
    }

    /// Mean velocity of the nodes of material `m` with x in `band` (m), and the
    /// smallest distance between nodes of the two materials, over the spacing.
    fn blocks_state(sim: &Simulation<2>, m: u16, band: (f64, f64)) -> (Vector<2>, f64) {
        let s = &sim.state;
        let (mut mv, mut mass) = (Vector::<2>::zeros(), 0.0);
        let mut closest = f64::INFINITY;
        for i in 0..s.len() {
            if s.material[i] == m {
                if (band.0..band.1).contains(&s.position[i][0]) {
                    mv += s.velocity[i] * s.mass[i];
                    mass += s.mass[i];
                }
                for j in 0..s.len() {
                    if s.material[j] != m {
                        closest = closest.min((s.position[i] - s.position[j]).norm());
                    }
                }
            }
        }
        (mv / mass, closest / 1e-3)
    }

    #[test]
    fn a_sliding_interface_under_pressure_keeps_the_slip_and_a_bonded_one_drags() {
        // Aluminium slides at 100 m/s over steel, both held at 0.8 GPa between
        // mirrors, 120 mm long; over 10 µs (one spacing of slip) the end releases
        // reach 45 mm in from each end, so the middle 30 mm are measured. Bonded, the
        // pair viscosity and the shear stress drag the aluminium past the common
        // speed of the two blocks (25 m/s; measured -9 m/s, the steel at +38); sliding,
        // only pressure and the viscosity of the normal approach cross, and the
        // aluminium keeps 97.1 m/s: the 3 % is the friction of one lattice passing
        // another (the pressure pairs rise and fall with the lattice phase and the
        // viscosity damps the normal jiggle they make). The interface's normal
        // motion (-3.3, +2.3 m/s) is the same without slip: the start-up transient
        // of the density jump.
        let run = |sliding: bool| {
            let mut sim = Simulation::new(two_blocks([100.0, 0.0], sliding, 120, true)).unwrap();
            while sim.time < 10e-6 {
                sim.step(10e-6 - sim.time).unwrap();
            }
            (
                blocks_state(&sim, 1, (0.045, 0.075)).0,
                blocks_state(&sim, 0, (0.045, 0.075)).0,
            )
        };
        let (aluminium, steel) = run(true);
        assert!(
            aluminium[0] > 95.0 && steel[0].abs() < 0.5,
            "sliding: aluminium at {aluminium:?}, steel at {steel:?} m/s"
        );
        let (aluminium, steel) = run(false);
        assert!(
            aluminium[0] < 50.0 && steel[0] > 10.0,
            "bonded: aluminium at {aluminium:?}, steel at {steel:?} m/s"
        );
    }

    #[test]
    fn a_sliding_interface_holds_a_normal_impact_and_conserves_momentum() {
        // The aluminium block strikes the steel at 200 m/s: the interface must hold
        // (nodes of the two materials stay over half a spacing apart) and the pair
        // forces are equal and opposite, so total momentum is kept to rounding.
        let mut sim = Simulation::new(two_blocks([0.0, -200.0], true, 20, false)).unwrap();
        let momentum = |sim: &Simulation<2>| {
            let s = &sim.state;
            (0..s.len()).fold(Vector::<2>::zeros(), |p, i| p + s.velocity[i] * s.mass[i])
        };
        let p0 = momentum(&sim);
        let mut closest = f64::INFINITY;
        while sim.time < 3e-6 {
            sim.step(3e-6 - sim.time).unwrap();
            closest = closest.min(blocks_state(&sim, 1, (0.0, 1.0)).1);
        }
        let p1 = momentum(&sim);
        let scale = 2700.0 * 120e-6 * 200.0;
        assert!((p1 - p0).norm() < 1e-9 * scale, "momentum {p0:?} -> {p1:?}");
        assert!(closest > 0.5, "closest approach {closest:.3} spacings");
        // The impact went through the interface: the steel moves down.
        assert!(blocks_state(&sim, 0, (0.0, 1.0)).0[1] < -1.0);
    }

    /// A node starts to damage exactly when its local strain σ_t/E passes its weakest
    /// flaw, and then at d(D^(1/3))/dt = c_g/h (hydrostatic tension σ: σ_t = σ in and
    /// out of the plane).
    #[test]
    fn damage_starts_when_the_strain_passes_the_weakest_flaw() {
        let options = crate::damage::DamageOptions::default();
        let threshold = 2e-3;
        let flaws = crate::flaws::Flaws {
            start: vec![0, 2],
            thresholds: vec![threshold, 5e-3],
        };
        let (rho, c2, g, h, dt) = (7900.0, 4570.0f64.powi(2), 77e9, 2e-3, 1e-8);
        let bulk = rho * c2;
        let young = crate::damage::young_modulus(bulk, g);
        let sdev = Tensor::<2>::zeros();
        let at = |strain: f64| {
            let p = -strain * young;
            grown_damage(
                0.0, &options, &flaws, 2.0, dt, rho, p, c2, g, &sdev, 0.0, h, 0,
            )
        };
        assert_eq!(at(threshold * (1.0 - 1e-9)), 0.0, "below its weakest flaw");
        let d = at(threshold * (1.0 + 1e-9));
        let c_l = ((bulk + 4.0 / 3.0 * g) / rho).sqrt();
        let expected = (dt * 0.4 * c_l / h).powi(3);
        assert!((d / expected - 1.0).abs() < 1e-12, "{d} against {expected}");
        // Capped at one active flaw of two: D ≤ ½.
        let mut d = 0.0;
        for _ in 0..10_000 {
            let p = -3e-3 * young;
            d = grown_damage(
                d, &options, &flaws, 2.0, dt, rho, p, c2, g, &sdev, 0.0, h, 0,
            );
        }
        assert!((d - 0.5).abs() < 1e-12, "{d}");
    }

    /// A failed node whose density has fallen far below its failed neighbours'
    /// while they separate from it: its density rate must be ρ_i ∇·v, a fraction of
    /// its own density, not Σ_j m_j v_ij·∇W_ij, which is set by the neighbours'
    /// densities and took a failed grip node of the 400x100 rod through zero in one
    /// step. The body expands uniformly, v = a x, so ∇·v = 2a (exact for the SPH
    /// gradient on the lattice's interior up to the kernel's sum error).
    #[test]
    fn a_failed_node_far_below_its_neighbours_density_keeps_a_positive_density() {
        let (dx, n, a) = (1e-3, 11usize, 2e4);
        let centre = n * n / 2;
        let mut p = ParticleState::<2>::default();
        for i in 0..n {
            for j in 0..n {
                let x = Vector::<2>::new(
                    (i as f64 - (n / 2) as f64) * dx,
                    (j as f64 - (n / 2) as f64) * dx,
                );
                p.push(x, x * a, 7900.0 * dx * dx, 7900.0, 0.0, 1.3 * dx, 0);
            }
        }
        p.density[centre] = 10.0;
        p.damage.iter_mut().for_each(|d| *d = 1.0);
        let scene = Scene {
            particles: p,
            materials: vec![Material {
                name: "steel".into(),
                eos: Eos::Linear {
                    rho0: 7900.0,
                    bulk_modulus: 160e9,
                },
                strength: Strength::Elastic {
                    shear_modulus: 77e9,
                },
            }],
            packages: vec![
                Package::Hydro {
                    density: DensityUpdate::Continuity,
                },
                Package::DeviatoricStress,
                Package::TensileDamage(crate::damage::DamageOptions::default()),
            ],
            kernel: Kernel::CubicSpline,
            h_over_spacing: 1.3,
            cfl: 0.3,
            motions: vec![],
            mirrors: vec![],
            monitor: MonitorOptions {
                check_density_bounds: false,
                ..MonitorOptions::default()
            },
            flaws: Some(crate::flaws::Flaws {
                start: (0..=(n * n) as u32).collect(),
                thresholds: vec![1e-3; n * n],
            }),
            geometry: Default::default(),
        };
        let mut sim = Simulation::new(scene).unwrap();
        let at = |sim: &Simulation<2>| {
            let k = sim.state.id.iter().position(|&id| id as usize == centre);
            k.expect("the centre node")
        };
        let rate = sim.derivatives_slice()[at(&sim)].density_rate;
        let expected = -10.0 * 2.0 * a;
        assert!(
            (rate / expected - 1.0).abs() < 0.05,
            "density rate {rate} kg/m³/s against -ρ_i ∇·v = {expected}"
        );
        for _ in 0..20 {
            sim.step(f64::INFINITY).unwrap();
            let rho = sim.state.density[at(&sim)];
            assert!(rho > 0.0 && rho < 10.0, "the failed node's density {rho}");
        }
    }

    #[test]
    fn a_nan_stops_the_run_naming_step_particle_and_field() {
        let mut scene = gas(50);
        scene.particles.velocity[17][0] = f64::NAN;
        // The NaN is caught before the first step, at set-up.
        match Simulation::new(scene) {
            Err(SolverError::NonFinite {
                particle,
                field,
                step,
                ..
            }) => {
                assert_eq!((particle, step), (17, 0));
                assert!(field == "velocity" || field == "position", "{field}");
            }
            other => panic!("expected a NonFinite error, got {:?}", other.map(|_| ())),
        }
        let mut sim = Simulation::new(gas(50)).unwrap();
        sim.step(f64::INFINITY).unwrap();
        sim.state.specific_internal_energy[5] = f64::INFINITY;
        let err = sim.step(f64::INFINITY).unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("step 2") && text.contains("particle") && text.contains("field"),
            "{text}"
        );
    }

    #[test]
    fn the_chunked_scan_finds_the_first_bad_particle_and_only_bad_ones() {
        // Over three chunks of the scan: values whose sum overflows are finite and
        // pass; of two bad particles in different chunks the first in index order is
        // named, whichever worker scans its chunk first.
        let n = 2 * PASS_CHUNK + 100;
        let sim = Simulation::new(gas(n)).unwrap();
        let mut s = sim.state.clone();
        s.specific_internal_energy[3] = 1e308;
        s.specific_internal_energy[4] = 1e308;
        assert_eq!(sim.first_bad_particles(&s, false), (None, None));
        s.velocity[2 * PASS_CHUNK + 7][0] = f64::NEG_INFINITY;
        s.density[PASS_CHUNK + 11] = -1.0;
        assert_eq!(sim.first_bad_particles(&s, false).0, Some(PASS_CHUNK + 11));
        s.smoothing_length[PASS_CHUNK - 1] = f64::NAN;
        assert_eq!(sim.first_bad_particles(&s, false).0, Some(PASS_CHUNK - 1));
    }
}
