//! Which way the cracks run: the orientation of the lines of failed nodes.
//!
//! A crack through a plane body is a line of failed nodes. At each failed node the
//! offsets of the failed nodes around it (within a few spacings) spread along that
//! line; their principal axis is the crack's direction there. In an expanding disk,
//! cracks that run in from the rim are radial (Grady & Kipp's picture of a ring or
//! disk breaking into sectors); hoop cracks run round it. The positions used are the
//! reference (initial) ones, so the opening of a crack does not tilt its line.

/// The crack orientation of a body's failed nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct CrackOrientation {
    /// Nodes counted as failed.
    pub failed: usize,
    /// Failed nodes whose failed neighbourhood has a direction: at least two failed
    /// neighbours, spread at least twice as far along one axis as across it.
    pub oriented: usize,
    /// Of the oriented nodes, the fraction whose crack runs within 45° of the radius
    /// through the node (½ for cracks of random direction).
    pub radial_fraction: f64,
}

/// The neighbourhood radius, in lattice spacings, the checks and the report use: the
/// nearest two rings of lattice neighbours.
pub const NEIGHBOURHOOD_SPACINGS: f64 = 2.01;

/// Elongation the failed neighbourhood must show to have a direction: the larger
/// principal second moment at least this many times the smaller.
const LINE_ASPECT: f64 = 2.0;

/// The crack at one node.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CrackDirection {
    /// The node has not failed.
    Intact,
    /// Failed, with no direction: fewer than two failed neighbours, or a failed
    /// neighbourhood no longer along one axis than across it.
    Undirected,
    /// Failed on a crack within 45° of the radius through the node.
    Radial,
    /// Failed on a crack more than 45° from the radius (round the centre).
    Hoop,
}

/// Which nodes of a reference snapshot (its `ids`) have failed (D = 1) in a later one
/// (its `later_ids` and `later_damage`): the same node by id, whatever order the
/// snapshots list them in.
pub fn failed_by_id(ids: &[f64], later_ids: &[f64], later_damage: &[f64]) -> Vec<bool> {
    let failed: std::collections::HashSet<u64> = later_ids
        .iter()
        .zip(later_damage)
        .filter(|(_, d)| **d >= 1.0)
        .map(|(id, _)| *id as u64)
        .collect();
    ids.iter()
        .map(|id| failed.contains(&(*id as u64)))
        .collect()
}

/// The crack direction at every node: failed nodes (`failed[i]`) at reference
/// positions `(x[i], y[i])`, neighbourhoods of radius `radius`, radii drawn from
/// `centre`. Deterministic: neighbourhoods are summed in a fixed cell order.
pub fn crack_directions(
    x: &[f64],
    y: &[f64],
    failed: &[bool],
    centre: (f64, f64),
    radius: f64,
) -> Vec<CrackDirection> {
    let cell = |i: usize| {
        (
            (x[i] / radius).floor() as i64,
            (y[i] / radius).floor() as i64,
        )
    };
    let mut cells: std::collections::BTreeMap<(i64, i64), Vec<usize>> = Default::default();
    for i in (0..x.len()).filter(|&i| failed[i]) {
        cells.entry(cell(i)).or_default().push(i);
    }
    (0..x.len())
        .map(|i| {
            if !failed[i] {
                return CrackDirection::Intact;
            }
            let (cx, cy) = cell(i);
            let (mut n, mut sxx, mut sxy, mut syy) = (0usize, 0.0, 0.0, 0.0);
            for gx in cx - 1..=cx + 1 {
                for gy in cy - 1..=cy + 1 {
                    for &j in cells.get(&(gx, gy)).into_iter().flatten() {
                        let (dx, dy) = (x[j] - x[i], y[j] - y[i]);
                        if j == i || dx * dx + dy * dy > radius * radius {
                            continue;
                        }
                        n += 1;
                        sxx += dx * dx;
                        sxy += dx * dy;
                        syy += dy * dy;
                    }
                }
            }
            let mean = 0.5 * (sxx + syy);
            let spread = (0.25 * (sxx - syy).powi(2) + sxy * sxy).sqrt();
            if n < 2 || mean + spread < LINE_ASPECT * (mean - spread) {
                return CrackDirection::Undirected;
            }
            let axis = 0.5 * (2.0 * sxy).atan2(sxx - syy);
            let (rx, ry) = (x[i] - centre.0, y[i] - centre.1);
            let along =
                (axis.cos() * rx + axis.sin() * ry).abs() / rx.hypot(ry).max(f64::MIN_POSITIVE);
            if along >= std::f64::consts::FRAC_1_SQRT_2 {
                CrackDirection::Radial
            } else {
                CrackDirection::Hoop
            }
        })
        .collect()
}

/// The crack orientation of the failed nodes, summarised from [`crack_directions`].
pub fn crack_orientation(
    x: &[f64],
    y: &[f64],
    failed: &[bool],
    centre: (f64, f64),
    radius: f64,
) -> CrackOrientation {
    let directions = crack_directions(x, y, failed, centre, radius);
    let count = |d: CrackDirection| directions.iter().filter(|&&k| k == d).count();
    let (radial, hoop) = (count(CrackDirection::Radial), count(CrackDirection::Hoop));
    let oriented = radial + hoop;
    CrackOrientation {
        failed: oriented + count(CrackDirection::Undirected),
        oriented,
        radial_fraction: if oriented > 0 {
            radial as f64 / oriented as f64
        } else {
            f64::NAN
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quadrant lattice at spacing 1 with the failed nodes on the given lines.
    fn lattice(failed: impl Fn(f64, f64) -> bool) -> (Vec<f64>, Vec<f64>, Vec<bool>) {
        let (mut x, mut y, mut f) = (vec![], vec![], vec![]);
        for i in 0..60 {
            for j in 0..60 {
                let (a, b) = (i as f64 + 0.5, j as f64 + 0.5);
                if a.hypot(b) < 60.0 {
                    x.push(a);
                    y.push(b);
                    f.push(failed(a, b));
                }
            }
        }
        (x, y, f)
    }

    #[test]
    fn radial_lines_read_radial_and_hoop_arcs_do_not() {
        // Three radial cracks: the lattice nodes nearest the rays at 15°, 45° and 75°.
        let radial = lattice(|a, b| {
            [15f64, 45.0, 75.0].iter().any(|deg| {
                let t = deg.to_radians();
                (a * t.sin() - b * t.cos()).abs() < 0.5 && a.hypot(b) > 20.0
            })
        });
        let c = crack_orientation(&radial.0, &radial.1, &radial.2, (0.0, 0.0), 2.01);
        assert!(c.failed > 80, "{c:?}");
        assert!(c.oriented as f64 > 0.9 * c.failed as f64, "{c:?}");
        assert!(c.radial_fraction > 0.95, "{c:?}");
        // Two hoop cracks at r = 30 and 45.
        let hoop = lattice(|a, b| [30.0, 45.0].iter().any(|r| (a.hypot(b) - r).abs() < 0.5));
        let c = crack_orientation(&hoop.0, &hoop.1, &hoop.2, (0.0, 0.0), 2.01);
        assert!(c.oriented as f64 > 0.9 * c.failed as f64, "{c:?}");
        assert!(c.radial_fraction < 0.05, "{c:?}");
    }

    #[test]
    fn a_failed_patch_has_no_direction() {
        let patch = lattice(|a, b| (a - 30.0).abs() < 5.0 && (b - 30.0).abs() < 5.0);
        let c = crack_orientation(&patch.0, &patch.1, &patch.2, (0.0, 0.0), 2.01);
        assert_eq!(c.failed, 100);
        // Only the patch's edges and corners are elongated; its interior is not.
        assert!(c.oriented < 50, "{c:?}");
        let none = lattice(|_, _| false);
        let c = crack_orientation(&none.0, &none.1, &none.2, (0.0, 0.0), 2.01);
        assert_eq!((c.failed, c.oriented), (0, 0));
        assert!(c.radial_fraction.is_nan());
    }
}
