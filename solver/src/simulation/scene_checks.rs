//! What a scene must satisfy before it runs; an axisymmetric scene also gets its
//! axis mirror here.

use super::error::SolverError;
use crate::geometry::Geometry;
use crate::scene::{DensityUpdate, MirrorPlane, Motion, Package, Scene};
use crate::tensor::Vector;

/// Refuses a scene the solver cannot run (a rotation in 1-D, a particle of a
/// material the scene lacks, damage without flaws for every particle, what the
/// axisymmetric formulation does not cover) and adds the axis mirror of an
/// axisymmetric scene.
pub(crate) fn check_scene<const D: usize>(scene: &mut Scene<D>) -> Result<(), SolverError> {
    if D == 1
        && scene
            .motions
            .iter()
            .any(|m| matches!(m, Motion::RigidRotation { .. }))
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
        .any(|p| matches!(p, Package::TensileDamage(_)))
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
    if scene.geometry == Geometry::Axisymmetric {
        check_axisymmetric_scene(scene)?;
    }
    Ok(())
}

/// Refuses what the axisymmetric formulation does not cover and adds the axis mirror.
fn check_axisymmetric_scene<const D: usize>(scene: &mut Scene<D>) -> Result<(), SolverError> {
    let refuse = |m: &str| Err(SolverError::Scene(format!("axisymmetric geometry: {m}")));
    if D != 2 {
        return refuse("needs two dimensions (x = r, y = z)");
    }
    for pkg in &scene.packages {
        match pkg {
            Package::Hydro {
                density: DensityUpdate::Summation,
            } => return refuse("summed density is not implemented; use the continuity equation"),
            Package::Xsph { .. } => return refuse("XSPH is not implemented"),
            _ => {}
        }
    }
    if let Some(i) = scene.particles.position.iter().position(|x| !(x[0] > 0.0)) {
        return refuse(&format!(
            "particle {i} is at r = {} (every node needs r > 0)",
            scene.particles.position[i][0]
        ));
    }
    let axis = MirrorPlane {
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
