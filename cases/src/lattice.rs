//! Lattice points of the case's shapes, in one, two or three dimensions. A point is
//! `[x, y, z]`, the coordinates beyond the case's dimension 0.

use crate::spec::{CaseSpec, CylinderSpec, KernelName, ShapeSpec};
use shatter_solver::Kernel;

/// The lattice spacing (dx, dy) of a case's resolution.
pub fn base_spacing(spec: &CaseSpec) -> (f64, f64) {
    let [dx, dy, _] = spacing(spec);
    (dx, dy)
}

/// The lattice spacing (dx, dy, dz) of a case's resolution: a count with its extent
/// gives that axis's spacing; an axis without both takes dx.
pub fn spacing(spec: &CaseSpec) -> [f64; 3] {
    let r = &spec.resolution;
    let dx = r.length / r.nx as f64;
    let along = |n: Option<usize>, extent: Option<f64>| match (n, extent) {
        (Some(n), Some(e)) => e / n as f64,
        _ => dx,
    };
    [dx, along(r.ny, r.height), along(r.nz, r.depth)]
}

/// The dimension of a shape: a line 1, a rectangle or box its number of components
/// (2 or 3), the disks 2, a cylinder 3.
pub fn shape_dimension(shape: &ShapeSpec) -> usize {
    match shape {
        ShapeSpec::Line { .. } => 1,
        ShapeSpec::Rectangle { min, .. } => min.len(),
        ShapeSpec::Disk { .. } | ShapeSpec::Quadrant { .. } | ShapeSpec::Annulus { .. } => 2,
        ShapeSpec::Cylinder { .. } => 3,
    }
}

/// Cells of `step` filling [min, max] along one axis: their count and exact size.
fn cells(min: f64, max: f64, step: f64) -> (usize, f64) {
    let n = ((max - min) / step).round().max(1.0) as usize;
    (n, (max - min) / n as f64)
}

/// Lattice points of a shape: cell centres of a regular grid, the grid anchored at
/// the shape's lower corner (rectangles, boxes, lines), its centre (disks) or its
/// axis (cylinders). Points run x fastest, then y, then z (a cylinder: the
/// cross-section fastest, then along its axis).
pub fn lattice(shape: &ShapeSpec, [dx, dy, dz]: [f64; 3]) -> Vec<[f64; 3]> {
    let mut pts = Vec::new();
    match shape {
        &ShapeSpec::Line { min, max } => {
            let (n, step) = cells(min, max, dx);
            pts.extend((0..n).map(|i| [min + (i as f64 + 0.5) * step, 0.0, 0.0]));
        }
        ShapeSpec::Rectangle { min, max } => {
            let (nx, sx) = cells(min[0], max[0], dx);
            let (ny, sy) = cells(min[1], max[1], dy);
            let (nz, sz, z0) = match (min.get(2), max.get(2)) {
                (Some(&lo), Some(&hi)) => {
                    let (n, s) = cells(lo, hi, dz);
                    (n, s, lo)
                }
                _ => (1, 0.0, 0.0),
            };
            for k in 0..nz {
                let z = if min.len() == 3 {
                    z0 + (k as f64 + 0.5) * sz
                } else {
                    0.0
                };
                for j in 0..ny {
                    for i in 0..nx {
                        pts.push([
                            min[0] + (i as f64 + 0.5) * sx,
                            min[1] + (j as f64 + 0.5) * sy,
                            z,
                        ]);
                    }
                }
            }
        }
        &ShapeSpec::Disk { centre, radius } | &ShapeSpec::Quadrant { centre, radius } => {
            let quadrant = matches!(shape, ShapeSpec::Quadrant { .. });
            let n = (radius / dx).ceil() as i64 + 1;
            for j in -n..n {
                for i in -n..n {
                    let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy);
                    if quadrant && (x < 0.0 || y < 0.0) {
                        continue;
                    }
                    if x * x + y * y <= radius * radius {
                        pts.push([centre[0] + x, centre[1] + y, 0.0]);
                    }
                }
            }
        }
        &ShapeSpec::Annulus {
            centre,
            inner,
            outer,
        } => {
            let n = (outer / dx).ceil() as i64 + 1;
            for j in -n..n {
                for i in -n..n {
                    let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy);
                    let r2 = x * x + y * y;
                    if inner * inner <= r2 && r2 < outer * outer {
                        pts.push([centre[0] + x, centre[1] + y, 0.0]);
                    }
                }
            }
        }
        ShapeSpec::Cylinder(CylinderSpec {
            base,
            axis,
            radius,
            length,
            quarter,
        }) => {
            // (a, b) span the cross-section in axis order, c runs along the axis.
            let c = axis.index();
            let (a, b) = axis.across();
            let d = [dx, dy, dz];
            let (na, nb) = (
                (radius / d[a]).ceil() as i64 + 1,
                (radius / d[b]).ceil() as i64 + 1,
            );
            let (lo_a, lo_b) = if *quarter { (0, 0) } else { (-na, -nb) };
            let (nc, sc) = cells(0.0, *length, d[c]);
            for k in 0..nc {
                for j in lo_b..nb {
                    for i in lo_a..na {
                        let (u, v) = ((i as f64 + 0.5) * d[a], (j as f64 + 0.5) * d[b]);
                        if u * u + v * v > radius * radius {
                            continue;
                        }
                        let mut p = [base[0], base[1], base[2]];
                        p[a] += u;
                        p[b] += v;
                        p[c] += (k as f64 + 0.5) * sc;
                        pts.push(p);
                    }
                }
            }
        }
    }
    pts
}

/// Whether any lattice point of `shape` lies in the box [lo, hi] (the axes `lo`
/// gives): exact for lattices up to a million points, and for larger ones (which
/// only a mistyped resolution gives, and which would take minutes to list) whether
/// the box meets the shape's bounding box `(bmin, bmax)`.
pub fn lattice_touches(
    shape: &ShapeSpec,
    spacing: [f64; 3],
    lo: &[f64],
    hi: &[f64],
    (bmin, bmax): ([f64; 3], [f64; 3]),
) -> bool {
    let axes = lo.len().min(hi.len()).min(3);
    let inside = |p: &[f64; 3]| (0..axes).all(|d| p[d] >= lo[d] && p[d] <= hi[d]);
    let dim = shape_dimension(shape);
    let mut count = (bmax[0] - bmin[0]) / spacing[0];
    for d in 1..dim {
        count *= (bmax[d] - bmin[d]) / spacing[d];
    }
    if count.is_finite() && count <= 1e6 {
        lattice(shape, spacing).iter().any(inside)
    } else {
        (0..axes).all(|d| lo[d] <= bmax[d] && hi[d] >= bmin[d])
    }
}

/// Whether `p` lies in `shape` by the test its lattice uses to keep a cell centre,
/// strictly inside the faces a lattice's cell centres never reach (a rectangle's or
/// line's ends, a quadrant's or quarter cylinder's mirror planes, a cylinder's ends).
pub fn shape_contains(shape: &ShapeSpec, p: &[f64; 3]) -> bool {
    match shape {
        &ShapeSpec::Line { min, max } => p[0] > min && p[0] < max,
        ShapeSpec::Rectangle { min, max } => {
            (0..min.len().min(max.len()).min(3)).all(|d| p[d] > min[d] && p[d] < max[d])
        }
        &ShapeSpec::Disk { centre, radius } | &ShapeSpec::Quadrant { centre, radius } => {
            let (x, y) = (p[0] - centre[0], p[1] - centre[1]);
            let quadrant = matches!(shape, ShapeSpec::Quadrant { .. });
            (!quadrant || (x > 0.0 && y > 0.0)) && x * x + y * y <= radius * radius
        }
        &ShapeSpec::Annulus {
            centre,
            inner,
            outer,
        } => {
            let (x, y) = (p[0] - centre[0], p[1] - centre[1]);
            let r2 = x * x + y * y;
            inner * inner <= r2 && r2 < outer * outer
        }
        ShapeSpec::Cylinder(CylinderSpec {
            base,
            axis,
            radius,
            length,
            quarter,
        }) => {
            let c = axis.index();
            let (a, b) = axis.across();
            let (u, v, w) = (p[a] - base[a], p[b] - base[b], p[c] - base[c]);
            (!quarter || (u > 0.0 && v > 0.0))
                && u * u + v * v <= radius * radius
                && w > 0.0
                && w < *length
        }
    }
}

/// Most draws of one point's offset before it keeps its lattice position: a lattice
/// point inside the shape lands inside it with odds of about one half or better, so
/// 64 rejections in a row do not happen in practice.
const JITTER_DRAWS: usize = 64;

/// Moves each point of `shape`'s lattice by a uniform random offset in ±amplitude
/// along each of the first `dim` axes, drawn again while the moved point falls outside
/// the shape (rejection, not clipping: no points pile up on the boundary, and none
/// crosses a mirror plane that bounds the shape). Point k's offsets come from its own
/// ChaCha8 stream (`seed`, stream k), drawn x, then y, then z, so the lattice depends
/// on neither the thread count nor the other bodies. A zero amplitude leaves every
/// point as it is, bit for bit.
pub fn jitter_points(
    points: &mut [[f64; 3]],
    shape: &ShapeSpec,
    amplitude: [f64; 3],
    dim: usize,
    seed: u64,
) {
    use rand::{RngExt, SeedableRng};
    let dim = dim.min(3);
    if amplitude[..dim].iter().all(|&a| a == 0.0) {
        return;
    }
    for (k, p) in points.iter_mut().enumerate() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(k as u64);
        for _ in 0..JITTER_DRAWS {
            let mut q = *p;
            for d in 0..dim {
                q[d] += amplitude[d] * (2.0 * rng.random::<f64>() - 1.0);
            }
            if shape_contains(shape, &q) {
                *p = q;
                break;
            }
        }
    }
}

/// V Σ_j W(r_j, h) over an infinite lattice of spacing `s` (its first `dim` axes),
/// h = η V^(1/D): the factor by which summed density overestimates a uniform
/// lattice's.
pub fn lattice_kernel_sum(spec: &CaseSpec, dim: usize, s: [f64; 3]) -> f64 {
    let kernel = match spec.numerics.kernel {
        KernelName::CubicSpline => Kernel::CubicSpline,
        KernelName::WendlandC4 => Kernel::WendlandC4,
    };
    let [sx, sy, sz] = s;
    let volume = match dim {
        1 => sx,
        2 => sx * sy,
        _ => sx * sy * sz,
    };
    let h = spec.numerics.h_over_spacing * volume.powf(1.0 / dim as f64);
    let finest = if dim == 3 {
        sx.min(sy).min(sz)
    } else {
        sx.min(sy)
    };
    let reach = (kernel.extent() * h / finest).ceil() as i64 + 1;
    let span = |axis: usize| if dim > axis { -reach..=reach } else { 0..=0 };
    let mut sum = 0.0;
    for i in -reach..=reach {
        for j in span(1) {
            if dim == 3 {
                for k in span(2) {
                    let r = ((i as f64 * sx).powi(2)
                        + (j as f64 * sy).powi(2)
                        + (k as f64 * sz).powi(2))
                    .sqrt();
                    sum += kernel.value(r, h, dim);
                }
            } else {
                let r = ((i as f64 * sx).powi(2) + (j as f64 * sy).powi(2)).sqrt();
                sum += kernel.value(r, h, dim);
            }
        }
    }
    volume * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(text: &str) -> ShapeSpec {
        toml::from_str(text).expect("a shape")
    }

    /// A box fills its cells once each, x fastest, all inside it; "box" and
    /// "rectangle" are the same shape.
    #[test]
    fn a_box_is_filled_cell_by_cell() {
        let b = shape("kind = \"box\"\nmin = [0.0, -1.0, 2.0]\nmax = [4.0, 1.0, 5.0]");
        assert_eq!(
            b,
            shape("kind = \"rectangle\"\nmin = [0.0, -1.0, 2.0]\nmax = [4.0, 1.0, 5.0]")
        );
        assert_eq!(shape_dimension(&b), 3);
        let pts = lattice(&b, [1.0, 0.5, 1.0]);
        assert_eq!(pts.len(), 4 * 4 * 3);
        assert_eq!(pts[0], [0.5, -0.75, 2.5]);
        assert_eq!(pts[1], [1.5, -0.75, 2.5]);
        assert_eq!(pts[4], [0.5, -0.25, 2.5]);
        assert_eq!(*pts.last().unwrap(), [3.5, 0.75, 4.5]);
        let mut seen: Vec<[i64; 3]> = pts
            .iter()
            .map(|p| p.map(|c| (4.0 * c).round() as i64))
            .collect();
        seen.sort();
        seen.dedup();
        assert_eq!(seen.len(), pts.len(), "no cell twice");
    }

    /// A cylinder's cells are those whose centres lie within the radius: the quarter
    /// is the part at non-negative cross-section coordinates, a full cylinder four of
    /// them, and the axis may be any of x, y, z.
    #[test]
    fn cylinders_along_each_axis_hold_the_cells_within_the_radius() {
        let quarter_z = shape(
            "kind = \"cylinder\"\nbase = [0.0, 0.0, 0.0]\nradius = 6.0\nlength = 40.0\nquarter = true",
        );
        let pts = lattice(&quarter_z, [1.0; 3]);
        // Cells (i + 1/2, j + 1/2) with i, j ≥ 0 inside r = 6: 28 columns of 40.
        let columns = (0..6)
            .flat_map(|i| (0..6).map(move |j| (i, j)))
            .filter(|&(i, j)| {
                let (x, y) = (i as f64 + 0.5, j as f64 + 0.5);
                x * x + y * y <= 36.0
            })
            .count();
        assert_eq!(columns, 28);
        assert_eq!(pts.len(), columns * 40);
        assert!(
            pts.iter()
                .all(|p| p[0] > 0.0 && p[1] > 0.0 && p[2] > 0.0 && p[2] < 40.0)
        );
        let full_x = shape(
            "kind = \"cylinder\"\nbase = [1.0, 0.0, 0.0]\naxis = \"x\"\nradius = 6.0\nlength = 40.0",
        );
        // The full cylinder is the quarter mirrored into four quadrants: exactly four
        // times its nodes.
        let full = lattice(&full_x, [1.0; 3]);
        assert_eq!(full.len(), 4 * pts.len());
        assert!(
            full.iter()
                .all(|p| p[0] > 1.0 && p[0] < 41.0 && p[1].hypot(p[2]) <= 6.0)
        );
        assert_eq!(shape_dimension(&full_x), 3);
    }

    /// The third spacing comes from nz and depth, or is dx.
    #[test]
    fn the_z_spacing_is_depth_over_nz_or_dx() {
        let mut spec: CaseSpec = toml::from_str(
            r#"
            bodies = []
            [case]
            name = "c"
            dimension = 3
            description = ""
            verifies = ""
            [time]
            end = 1.0
            [resolution]
            nx = 10
            length = 1.0
            [physics]
            packages = ["hydro"]
            "#,
        )
        .unwrap();
        assert_eq!(spacing(&spec), [0.1, 0.1, 0.1]);
        spec.resolution.nz = Some(4);
        spec.resolution.depth = Some(0.2);
        assert_eq!(spacing(&spec), [0.1, 0.1, 0.05]);
    }

    /// Jitter moves each of the case's axes, and only those, by at most its amplitude.
    #[test]
    fn jitter_moves_the_axes_of_the_dimension() {
        let all = ShapeSpec::Rectangle {
            min: vec![-1.0; 3],
            max: vec![1.0; 3],
        };
        let mut two = vec![[0.0; 3]; 50];
        let mut three = two.clone();
        jitter_points(&mut two, &all, [0.1, 0.2, 0.3], 2, 7);
        jitter_points(&mut three, &all, [0.1, 0.2, 0.3], 3, 7);
        assert!(two.iter().all(|p| p[2] == 0.0));
        for (a, b) in two.iter().zip(&three) {
            assert_eq!((a[0], a[1]), (b[0], b[1]), "x, y drawn first in both");
            assert!(b[2].abs() <= 0.3);
        }
        assert!(three.iter().any(|p| p[2] != 0.0));
    }

    /// The tensile disk's quadrant lattice at 20 nodes across the radius.
    fn quadrant() -> (ShapeSpec, [f64; 3], Vec<[f64; 3]>) {
        let q = shape("kind = \"quadrant\"\ncentre = [0.0, 0.0]\nradius = 0.1");
        let s = [0.005, 0.005, 0.005];
        let pts = lattice(&q, s);
        (q, s, pts)
    }

    /// A zero amplitude keeps the lattice bit for bit.
    #[test]
    fn zero_jitter_keeps_the_lattice_exactly() {
        let (q, s, pts) = quadrant();
        let mut moved = pts.clone();
        jitter_points(&mut moved, &q, [0.0; 3], 2, 3);
        let bits =
            |v: &[[f64; 3]]| -> Vec<[u64; 3]> { v.iter().map(|p| p.map(f64::to_bits)).collect() };
        assert_eq!(bits(&moved), bits(&pts));
        assert_eq!(
            bits(&lattice(&q, s)),
            bits(&pts),
            "the lattice is deterministic"
        );
    }

    /// Jitter moves every point by at most its amplitude per axis, keeps every point
    /// inside the quadrant (off its mirror planes, within its rim), moves nearly all of
    /// them, and repeats for a seed and changes with it.
    #[test]
    fn jitter_stays_within_the_amplitude_and_the_shape() {
        let (q, s, pts) = quadrant();
        let j = 0.3;
        let amp = [j * s[0], j * s[1], j * s[2]];
        let jittered = |seed| {
            let mut p = pts.clone();
            jitter_points(&mut p, &q, amp, 2, seed);
            p
        };
        let a = jittered(1);
        assert_eq!(a.len(), pts.len());
        for (p, o) in a.iter().zip(&pts) {
            assert!((p[0] - o[0]).abs() <= amp[0] && (p[1] - o[1]).abs() <= amp[1]);
            assert_eq!(p[2], 0.0);
            assert!(
                p[0] > 0.0 && p[1] > 0.0,
                "on the body's side of both mirrors"
            );
            assert!(p[0].hypot(p[1]) <= 0.1, "within the rim: {p:?}");
            assert!(shape_contains(&q, p));
        }
        let moved = a.iter().zip(&pts).filter(|(p, o)| p != o).count();
        assert_eq!(moved, pts.len(), "every point moves");
        assert_eq!(a, jittered(1), "the same seed gives the same lattice");
        let b = jittered(2);
        let same = a.iter().zip(&b).filter(|(p, o)| p == o).count();
        assert_eq!(same, 0, "another seed moves every point elsewhere");
    }

    /// Every shape's lattice points pass its containment test, so rejection never
    /// refuses a point's own lattice position.
    #[test]
    fn every_lattice_point_is_inside_its_shape() {
        let shapes = [
            "kind = \"line\"\nmin = 0.0\nmax = 1.0",
            "kind = \"rectangle\"\nmin = [0.0, -1.0]\nmax = [4.0, 1.0]",
            "kind = \"box\"\nmin = [0.0, -1.0, 2.0]\nmax = [4.0, 1.0, 5.0]",
            "kind = \"disk\"\ncentre = [1.0, 2.0]\nradius = 3.0",
            "kind = \"quadrant\"\ncentre = [1.0, 2.0]\nradius = 3.0",
            "kind = \"annulus\"\ncentre = [0.0, 0.0]\ninner = 1.0\nouter = 3.0",
            "kind = \"cylinder\"\nbase = [0.0, 0.0, 0.0]\nradius = 3.0\nlength = 4.0\nquarter = true",
            "kind = \"cylinder\"\nbase = [1.0, 0.0, 0.0]\naxis = \"x\"\nradius = 3.0\nlength = 4.0",
        ];
        for text in shapes {
            let s = shape(text);
            let pts = lattice(&s, [0.25; 3]);
            assert!(!pts.is_empty(), "{text}");
            assert!(pts.iter().all(|p| shape_contains(&s, p)), "{text}");
        }
    }
}
