//! The checks of a case against its dimension: the dimension itself, the component
//! counts of its points and vectors, the shapes and loadings each dimension has, the
//! options that exist in some dimensions only; and the shapes' bounding boxes.

use crate::error::{CaseError, line_of_key};
use crate::lattice::shape_dimension;
use crate::spec::*;
use std::path::Path;

/// The coordinates of each dimension, for messages.
fn axes(dim: usize) -> &'static str {
    match dim {
        1 => "[x]",
        2 => "[x, y]",
        _ => "[x, y, z]",
    }
}

/// A refusal of `key` with the line the file writes it on.
fn refuse(path: &Path, source: &str, key: &str, message: String) -> CaseError {
    CaseError::new(path, key, message).at_line(line_of_key(source, key))
}

/// `key` holds `v`, which must have one component per dimension.
pub fn components(
    path: &Path,
    source: &str,
    key: &str,
    v: &[f64],
    dim: usize,
) -> Result<(), CaseError> {
    if v.len() == dim {
        return Ok(());
    }
    Err(refuse(
        path,
        source,
        key,
        format!(
            "needs {dim} components {} in a {dim}-D case, got {} ({v:?})",
            axes(dim),
            v.len()
        ),
    ))
}

/// The case's dimension, the resolution's third axis, the loadings and options
/// that depend on the dimension. Runs before the other checks, so that each of those
/// can index the components its dimension has.
pub fn check_case(path: &Path, source: &str, spec: &CaseSpec) -> Result<(), CaseError> {
    let err = |key: &str, message: String| Err(refuse(path, source, key, message));
    let dim = spec.case.dimension;
    if !(1..=3).contains(&dim) {
        return err(
            "case.dimension",
            format!(
                "must be 1 (uniaxial strain), 2 (plane strain, or axisymmetric with case.geometry) or 3, got {dim}"
            ),
        );
    }
    let r = &spec.resolution;
    if dim < 3 {
        for (key, given) in [
            ("resolution.nz", r.nz.is_some()),
            ("resolution.depth", r.depth.is_some()),
        ] {
            if given {
                return err(
                    key,
                    format!(
                        "is the z axis of a 3-D case; a {dim}-D case has nx, length{}",
                        if dim == 2 { ", ny and height" } else { "" }
                    ),
                );
            }
        }
    }
    if r.nz == Some(0) {
        return err(
            "resolution.nz",
            "must be a whole number of particles ≥ 1, got 0".into(),
        );
    }
    if let Some(d) = r.depth {
        if !(d > 0.0 && d.is_finite()) {
            return err(
                "resolution.depth",
                format!("must be a positive length in metres, got {d}"),
            );
        }
    }
    if let Some(loading) = &spec.loading {
        if dim == 3 {
            let kind = match loading {
                LoadingSpec::CantileverMode { .. } => Some("cantilever_mode"),
                LoadingSpec::RigidRotation { .. } => Some("rigid_rotation"),
                LoadingSpec::RadialMode { .. } => Some("radial_mode"),
                _ => None,
            };
            if let Some(kind) = kind {
                return err(
                    "loading.kind",
                    format!(
                        "\"{kind}\" is a 2-D loading; in 3-D: \"axial_stretch\", \"uniform\", \"radial_expansion\" or \"radial_inflow\""
                    ),
                );
            }
        }
        if let LoadingSpec::Uniform { direction, .. } = loading {
            components(path, source, "loading.direction", direction, dim)?;
        }
    }
    if dim == 3 && spec.damage.as_ref().is_some_and(|d| d.thickness.is_some()) {
        return err(
            "damage.thickness",
            "is the out-of-plane thickness of a plane-strain 2-D node; in 3-D a node's flaw volume is its own cell's: remove it".into(),
        );
    }
    for (k, probe) in spec.output.probes.iter().enumerate() {
        if probe.component == ProbeComponentName::Z && dim != 3 {
            return err(
                &format!("output.probes.{k}.component"),
                format!("\"z\" needs a 3-D case; in {dim}-D: \"x\", \"y\" or \"radial\""),
            );
        }
    }
    Ok(())
}

/// Body `k`'s shape: component counts, a shape of the case's dimension, positive
/// extents.
pub fn check_shape(
    path: &Path,
    source: &str,
    spec: &CaseSpec,
    k: usize,
    shape: &ShapeSpec,
) -> Result<(), CaseError> {
    let dim = spec.case.dimension;
    let key = |f: &str| format!("bodies.{k}.{f}");
    let err = |key: &str, message: String| Err(refuse(path, source, key, message));
    let positive = |f: &str, value: f64, what: &str| {
        if value > 0.0 && value.is_finite() {
            Ok(())
        } else {
            err(&key(f), format!("must be a positive {what}, got {value}"))
        }
    };
    match shape {
        &ShapeSpec::Line { min, max } => {
            if max <= min {
                return err(
                    &key("shape"),
                    format!("a line needs max > min, got [{min}, {max}]"),
                );
            }
        }
        ShapeSpec::Rectangle { min, max } => {
            for (f, v) in [("shape.min", min), ("shape.max", max)] {
                if dim >= 2 {
                    components(path, source, &key(f), v, dim)?;
                } else if !(2..=3).contains(&v.len()) {
                    return err(
                        &key(f),
                        format!(
                            "needs 2 components [x, y] (a rectangle) or 3 [x, y, z] (a box), got {}",
                            v.len()
                        ),
                    );
                }
            }
            if min.len() != max.len() {
                return err(
                    &key("shape.max"),
                    format!("has {} components, min has {}", max.len(), min.len()),
                );
            }
            if (0..min.len()).any(|d| max[d] <= min[d]) {
                let which = if min.len() == 3 {
                    "x, y and z"
                } else {
                    "x and y"
                };
                return err(
                    &key("shape"),
                    format!("a rectangle needs max > min in {which}, got {min:?}..{max:?}"),
                );
            }
        }
        &ShapeSpec::Disk { radius, .. } | &ShapeSpec::Quadrant { radius, .. } => {
            positive("shape.radius", radius, "radius in metres")?;
        }
        &ShapeSpec::Annulus { inner, outer, .. } => {
            positive("shape.outer", outer, "radius in metres")?;
            if !(inner >= 0.0 && inner < outer) {
                return err(
                    &key("shape"),
                    format!("an annulus needs 0 <= inner < outer, got {inner}, {outer}"),
                );
            }
        }
        ShapeSpec::Cylinder(c) => {
            if dim == 3 {
                components(path, source, &key("shape.base"), &c.base, 3)?;
            }
            positive("shape.radius", c.radius, "radius in metres")?;
            positive("shape.length", c.length, "length in metres")?;
        }
    }
    let shape_dim = shape_dimension(shape);
    if shape_dim != dim {
        return err(
            &key("shape"),
            format!(
                "is a {shape_dim}-D shape in a {dim}-D case: use \"line\" in 1-D, \"rectangle\", \"disk\" or \"quadrant\" in 2-D, \"box\" or \"cylinder\" in 3-D"
            ),
        );
    }
    Ok(())
}

/// The bounding box of a shape (coordinates beyond its dimension 0).
pub fn bbox(s: &ShapeSpec) -> ([f64; 3], [f64; 3]) {
    let pad = |v: &[f64]| {
        let mut p = [0.0; 3];
        for (d, x) in v.iter().take(3).enumerate() {
            p[d] = *x;
        }
        p
    };
    match s {
        &ShapeSpec::Line { min, max } => ([min, 0.0, 0.0], [max, 0.0, 0.0]),
        ShapeSpec::Rectangle { min, max } => (pad(min), pad(max)),
        &ShapeSpec::Disk { centre, radius } => (
            [centre[0] - radius, centre[1] - radius, 0.0],
            [centre[0] + radius, centre[1] + radius, 0.0],
        ),
        &ShapeSpec::Quadrant { centre, radius } => (
            [centre[0], centre[1], 0.0],
            [centre[0] + radius, centre[1] + radius, 0.0],
        ),
        &ShapeSpec::Annulus { centre, outer, .. } => (
            [centre[0] - outer, centre[1] - outer, 0.0],
            [centre[0] + outer, centre[1] + outer, 0.0],
        ),
        ShapeSpec::Cylinder(c) => {
            let (mut lo, mut hi) = (pad(&c.base), pad(&c.base));
            for d in 0..3 {
                if d == c.axis.index() {
                    hi[d] += c.length;
                } else {
                    if !c.quarter {
                        lo[d] -= c.radius;
                    }
                    hi[d] += c.radius;
                }
            }
            (lo, hi)
        }
    }
}

/// A box as the messages write it: `[x0, x1]` in 1-D, `[x0, y0]..[x1, y1]` in 2-D,
/// `[x0, y0, z0]..[x1, y1, z1]` in 3-D.
fn show(lo: [f64; 3], hi: [f64; 3], dim: usize) -> String {
    match dim {
        1 => format!("[{}, {}]", lo[0], hi[0]),
        2 => format!("{:?}..{:?}", [lo[0], lo[1]], [hi[0], hi[1]]),
        _ => format!("{lo:?}..{hi:?}"),
    }
}

/// The box around every body, for messages.
pub fn extent(spec: &CaseSpec) -> String {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for b in &spec.bodies {
        let (l, h) = bbox(&b.shape);
        for d in 0..3 {
            lo[d] = lo[d].min(l[d]);
            hi[d] = hi[d].max(h[d]);
        }
    }
    show(lo, hi, spec.case.dimension.clamp(1, 3))
}

/// Bounding boxes of two shapes, and their overlap if it has positive measure (a
/// conservative test: shapes whose boxes only touch are accepted).
pub fn overlap_box(a: &ShapeSpec, b: &ShapeSpec) -> Option<String> {
    let (alo, ahi) = bbox(a);
    let (blo, bhi) = bbox(b);
    let dim = shape_dimension(a).clamp(1, 3);
    let mut lo = [0.0; 3];
    let mut hi = [0.0; 3];
    for d in 0..3 {
        lo[d] = alo[d].max(blo[d]);
        hi[d] = ahi[d].min(bhi[d]);
    }
    let overlaps = (0..dim).all(|d| hi[d] > lo[d]);
    overlaps.then(|| show(lo, hi, dim))
}
