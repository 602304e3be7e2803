//! Taylor anvil: an OFHC copper rod (L0 25.4 mm, D0 7.62 mm, Steinberg-Guinan)
//! onto a rigid wall, axisymmetric, quick tier 24 nodes across the radius, against the
//! recovered rods of Johnson & Cook (1983).

use crate::common::{assert_passed, check};
use crate::verification::run_quick;

/// The rod at rest, no node through the wall or across the axis, energy kept.
fn assert_rod_came_to_rest(checks: &[shatter_validation::Check]) {
    for name in [
        "taylor.residual_kinetic_fraction",
        "taylor.min_radius",
        "taylor.min_height",
        "energy.relative_error",
    ] {
        assert_passed(checks, name);
    }
}

fn taylor_at(speed: f64) -> Vec<shatter_validation::Check> {
    let set = format!("loading.v0={speed}");
    let (_, checks) = run_quick("taylor_anvil", &format!("v{speed}"), &[&set]);
    assert_rod_came_to_rest(&checks);
    checks
}

/// 130 and 146 m/s: final length within 5 % of Johnson & Cook's (measured +4.2 and
/// +4.9 % at nx = 24), the rod at rest (kinetic energy < 1 % of the impact's), no node
/// through the wall or across the axis, energy within 1 %. The face diameter is
/// reported (within 10 %: measured +3.0 and +0.5 %).
#[test]
fn taylor_rod_final_length_matches_johnson_cook_at_130_and_146_m_per_s() {
    for speed in [130.0, 146.0] {
        let checks = taylor_at(speed);
        let c = check(&checks, "taylor.final_length");
        assert_eq!(c.tolerance, 0.05);
        assert_passed(&checks, "taylor.final_length");
        assert_passed(&checks, "taylor.final_face_diameter");
    }
}

/// The 190 m/s rod on the case's quick ladder: per rung the spacing, the final-length
/// check and the face-diameter check; every rung has come to rest.
fn ladder_at_190() -> (
    [f64; 3],
    [shatter_validation::Check; 3],
    [shatter_validation::Check; 3],
) {
    let loaded =
        shatter::load::load_case(&crate::common::case_file("taylor_anvil"), None, &[]).unwrap();
    let ladder = loaded.spec.ladder.expect("the Taylor case has a ladder");
    assert_eq!(ladder.keys, ["resolution.nx"]);
    let rungs: Vec<i64> = ladder
        .quick
        .iter()
        .map(|r| r[0].as_integer().expect("nx is an integer"))
        .collect();
    assert_eq!(
        rungs.len(),
        3,
        "three rungs for a Richardson limit: {rungs:?}"
    );
    let mut hs = [0.0; 3];
    let mut lengths = Vec::new();
    let mut faces = Vec::new();
    for (k, nx) in rungs.iter().enumerate() {
        let set = [format!("resolution.nx={nx}"), "loading.v0=190".to_string()];
        let (dir, checks) = run_quick("taylor_anvil", &format!("v190-nx{nx}"), &[&set[0], &set[1]]);
        assert_rod_came_to_rest(&checks);
        let summary = shatter_validation::record::read_summary(&dir).unwrap();
        hs[k] = summary.spacing;
        lengths.push(check(&checks, "taylor.final_length").clone());
        faces.push(check(&checks, "taylor.final_face_diameter").clone());
    }
    (hs, lengths.try_into().unwrap(), faces.try_into().unwrap())
}

/// 190 m/s: the gate, final length within 5 % of Johnson & Cook, on the rod
/// extrapolated to zero spacing from the case's quick ladder (nx = 12 / 24 / 48), as
/// the oscillating plate's period is: a single run carries a discretisation error
/// that falls only at order ~0.65 (+10.0 / +8.0 / +6.6 % at 12 / 24 / 48; +5.8 % at
/// 96), so the 24-across rod alone (+8.0 %) measures the resolution, not the model.
/// Measured: limit 16.91 mm, +4.3 %, order 0.64 (from 24 / 48 / 96: 16.92 mm, +4.4 %,
/// order 0.66). The lengths must fall with resolution at an order of at least 0.5
/// (an asymptotic range, not a limit of something else), and every rung must come to
/// rest with no node through the wall or across the axis and energy within 1 %. The
/// face diameter's gate of the same kind is the open test below.
#[test]
fn taylor_rod_at_190_m_per_s_extrapolates_to_johnson_cook() {
    let (hs, length_checks, _) = ladder_at_190();
    let lengths = length_checks.each_ref().map(|c| c.value);
    let reference = length_checks[0].reference;
    assert!(length_checks.iter().all(|c| c.tolerance == 0.05));
    assert_eq!(reference, 16.21e-3, "Johnson & Cook (1983) at 190 m/s");
    assert!(
        lengths.windows(2).all(|w| w[1] < w[0]),
        "lengths must fall with resolution: {lengths:?}"
    );
    let (limit, order) = shatter_validation::richardson_extrapolation(hs, lengths)
        .unwrap_or_else(|| panic!("lengths {lengths:?} at {hs:?} are not in the asymptotic range"));
    assert!(
        order >= 0.5,
        "observed order {order:.2} below 0.5 (lengths {lengths:?})"
    );
    assert!(
        (limit / reference - 1.0).abs() < 0.05,
        "extrapolated length {:.3} mm (order {order:.2}) vs {:.2} mm; runs {lengths:?}",
        limit * 1e3,
        reference * 1e3
    );
}

/// 190 m/s: the impact-face diameter gated as the length is, on the quick ladder's
/// Richardson limit, within the case's diameter tolerance of Johnson & Cook. Open:
/// the quick ladder's diameters approach the data but their differences do not yet
/// shrink, so there is no asymptotic order to extrapolate with (numbers in the
/// ignore message and in cases/taylor_anvil.toml).
#[test]
#[ignore = "open: 190 m/s face diameter 11.71 / 12.43 / 13.13 mm at 12 / 24 / 48 across against 13.56 (-13.7 / -8.3 / -3.1 %; 13.56 mm at 96): the differences 0.72 and 0.70 mm do not shrink (order 0.04 < 0.5), so the quick ladder has no Richardson limit; 24 / 48 / 96 give order 0.70 and 14.25 mm (+5.1 %), a nightly-scale ladder (96 across is 31 min on two threads)"]
fn taylor_rod_face_diameter_at_190_m_per_s_extrapolates_to_johnson_cook() {
    let (hs, _, face_checks) = ladder_at_190();
    let faces = face_checks.each_ref().map(|c| c.value);
    let (reference, tolerance) = (face_checks[0].reference, face_checks[0].tolerance);
    assert_eq!(reference, 13.56e-3, "Johnson & Cook (1983) at 190 m/s");
    assert!(
        faces.windows(2).all(|w| w[1] > w[0]),
        "face diameters must grow with resolution: {faces:?}"
    );
    let (limit, order) = shatter_validation::richardson_extrapolation(hs, faces)
        .unwrap_or_else(|| panic!("diameters {faces:?} at {hs:?} are not in the asymptotic range"));
    assert!(
        order >= 0.5,
        "observed order {order:.2} below 0.5 (diameters {faces:?})"
    );
    assert!(
        (limit / reference - 1.0).abs() < tolerance,
        "extrapolated face diameter {:.3} mm (order {order:.2}) vs {:.2} mm; runs {faces:?}",
        limit * 1e3,
        reference * 1e3
    );
}

/// The deformed outer surface: for each initial row of the lattice (row k at height
/// (k + 1/2) Δp), the final (r, z) of the node that started on the outer surface in
/// that row, at r0 = R - Δp/2 (in 3-D, the one of them on the mirror plane y = 0).
fn outer_surface(
    initial: &[(f64, f64)],
    last: &[(f64, f64)],
    radius: f64,
    dx: f64,
) -> Vec<(f64, f64)> {
    let mut rows: Vec<(usize, (f64, f64))> = initial
        .iter()
        .zip(last)
        .filter(|((r0, _), _)| (r0 - (radius - 0.5 * dx)).abs() < 0.25 * dx)
        .map(|(&(_, z0), &end)| ((z0 / dx).floor() as usize, end))
        .collect();
    rows.sort_by_key(|&(k, _)| k);
    rows.into_iter().map(|(_, end)| end).collect()
}

/// The axisymmetric formulation under large plastic strain against the same code in
/// 3-D: the 190 m/s rod at 12 nodes across the radius, once in (r, z) and once as the
/// 3-D quarter rod of cases/taylor_anvil_3d.toml (mirrors x = 0, y = 0 and the wall
/// z = 0; the same material, kernel, h/Δp, viscosity and end time, asserted below;
/// 8960 nodes, about 2 min on two threads).
/// Final length within 3 % (measured 17.84 mm axisymmetric, 17.46 mm 3-D: +2.2 %; at
/// 24 across 17.50 and 17.20 mm, +1.7 %: the gap closes with resolution); the final
/// radius of the node that started on the outer surface of each row within 6 % of R
/// for rows that started 2 mm or more above the wall (measured at most 4.4 %, 2.3 %
/// along the middle of the rod) and 12 % in the lip below (measured 9.1 %). A rod
/// without the hoop terms, a plane-strain slab of width 2R, is 4.4 % longer than the
/// 3-D rod and its face spreads to 23 mm against 12.4. The axisymmetric rod is the
/// stiffer of the two at equal spacing, as 2-D SPH is against 3-D in plane strain too
/// (the slab: 18.22 against 17.57 mm) and with no axis (a hollow rod: 2.2 %): a
/// property of the 2-D discretisation at this spacing, not of the hoop terms.
#[test]
fn axisymmetric_taylor_rod_matches_the_three_dimensional_rod() {
    let overrides = ["loading.v0=190".to_string(), "resolution.nx=12".to_string()];
    let (dir, checks) = run_quick(
        "taylor_anvil",
        "axisym-vs-3d",
        &[&overrides[0], &overrides[1]],
    );
    assert_passed(&checks, "taylor.min_radius");
    // (x, y, z) by node id of a snapshot of `dir` (z = 0 in (r, z)).
    let read = |dir: &std::path::Path, file: &str| {
        let t = shatter_validation::record::read_snapshot(dir.join(file)).unwrap();
        let (x, y, id) = (
            t.column("x").unwrap(),
            t.column("y").unwrap(),
            t.column("id").unwrap(),
        );
        let z = t.column("z");
        let mut by_id = vec![[0.0; 3]; x.len()];
        for k in 0..x.len() {
            by_id[id[k] as usize] = [x[k], y[k], z.map_or(0.0, |z| z[k])];
        }
        by_id
    };
    let first_and_last = |dir: &std::path::Path| {
        let summary = shatter_validation::record::read_summary(dir).unwrap();
        assert_eq!(summary.snapshots[0].time, 0.0);
        (
            read(dir, &summary.snapshots[0].file),
            read(dir, &summary.snapshots.last().unwrap().file),
        )
    };
    let (axi_initial, axi_last) = first_and_last(&dir);
    let axi_initial: Vec<(f64, f64)> = axi_initial.iter().map(|p| (p[0], p[1])).collect();
    let axi_last: Vec<(f64, f64)> = axi_last.iter().map(|p| (p[0], p[1])).collect();

    let loaded = shatter::load::load_case(
        &crate::common::case_file("taylor_anvil"),
        Some("quick"),
        &overrides,
    )
    .unwrap();
    let (dx, _) = shatter_cases::build::base_spacing(&loaded.spec);
    let shatter_cases::spec::ShapeSpec::Rectangle { max, .. } = &loaded.spec.bodies[0].shape else {
        panic!("the rod is a rectangle in (r, z)");
    };
    let (radius, length) = (max[0], max[1]);

    // The 3-D quarter rod at its base resolution, set up as the axisymmetric one.
    let solid_case =
        shatter::load::load_case(&crate::common::case_file("taylor_anvil_3d"), None, &[]).unwrap();
    let (a, b) = (&loaded.spec, &solid_case.spec);
    assert_eq!(b.case.dimension, 3);
    assert_eq!(shatter_cases::build::base_spacing(b).0, dx, "12 across");
    assert_eq!(solid_case.materials, loaded.materials);
    assert_eq!(b.physics, a.physics);
    assert_eq!(b.numerics, a.numerics);
    assert_eq!(b.time.end, a.time.end);
    assert_eq!(b.bodies[0].density, a.bodies[0].density);
    let normals: Vec<Vec<f64>> = b
        .boundaries
        .iter()
        .map(|m| match m {
            shatter_cases::spec::BoundarySpec::Mirror { point, normal } => {
                assert_eq!(point, &[0.0; 3], "the planes pass through the origin");
                normal.clone()
            }
            _ => panic!("the 3-D rod has mirrors only: {m:?}"),
        })
        .collect();
    assert_eq!(
        normals,
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        "the symmetry planes x = 0, y = 0 and the wall z = 0"
    );
    let Some(shatter_cases::spec::LoadingSpec::Uniform { v0, .. }) = b.loading else {
        panic!("the 3-D rod is fired at the wall");
    };
    assert_eq!(v0, 190.0);
    let shatter_cases::spec::ShapeSpec::Cylinder(shatter_cases::spec::CylinderSpec {
        radius: r3,
        length: l3,
        ..
    }) = b.bodies[0].shape
    else {
        panic!("the 3-D rod is a cylinder");
    };
    assert_eq!((r3, l3), (radius, length));
    let solid_dir = crate::common::scratch("taylor_anvil_3d-axisym-vs-3d");
    let outcome = shatter::runner::run_case(
        &solid_case,
        &solid_dir,
        &shatter::runner::RunOptions::default(),
    )
    .expect("the 3-D rod writes its record");
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    assert_eq!(outcome.summary.n_particles, 8960);
    let rows = (length / dx).round() as usize;
    let (initial3, last3) = first_and_last(&solid_dir);
    // (r0, z0) of the nodes on the plane y = 0's first row of cells, and of no other.
    let on_plane: Vec<bool> = initial3.iter().map(|p| p[1] < dx).collect();
    let solid_initial: Vec<(f64, f64)> =
        initial3.iter().map(|p| (p[0].hypot(p[1]), p[2])).collect();
    let solid_last: Vec<(f64, f64)> = last3.iter().map(|p| (p[0].hypot(p[1]), p[2])).collect();
    let keep = |v: &[(f64, f64)]| -> Vec<(f64, f64)> {
        v.iter()
            .zip(&on_plane)
            .filter(|&(_, &k)| k)
            .map(|(&p, _)| p)
            .collect()
    };
    let axi = outer_surface(&axi_initial, &axi_last, radius, dx);
    let solid = outer_surface(&keep(&solid_initial), &keep(&solid_last), radius, dx);
    assert_eq!(axi.len(), rows);
    assert_eq!(solid.len(), rows);
    let (axi_length, _) = shatter_validation::taylor::rod_shape(
        &axi_last.iter().map(|p| p.0).collect::<Vec<_>>(),
        &axi_last.iter().map(|p| p.1).collect::<Vec<_>>(),
        0.0,
        dx,
    );
    let (solid_length, _) = shatter_validation::taylor::rod_shape(
        &solid_last.iter().map(|p| p.0).collect::<Vec<_>>(),
        &solid_last.iter().map(|p| p.1).collect::<Vec<_>>(),
        0.0,
        dx,
    );
    let length_gap = axi_length / solid_length - 1.0;
    assert!(
        length_gap.abs() < 0.03,
        "final length {:.3} mm axisymmetric vs {:.3} mm 3-D ({:+.1} %)",
        axi_length * 1e3,
        solid_length * 1e3,
        100.0 * length_gap
    );
    for (k, (a, b)) in axi.iter().zip(&solid).enumerate() {
        let initial_height = (k as f64 + 0.5) * dx;
        let tolerance = if initial_height < 2e-3 { 0.12 } else { 0.06 };
        let gap = (a.0 - b.0) / radius;
        assert!(
            gap.abs() < tolerance,
            "row {k} (from z = {:.2} mm): outer radius {:.3} mm axisymmetric vs {:.3} mm 3-D, \
             {:+.1} % of R (tolerance {:.0} %)",
            initial_height * 1e3,
            a.0 * 1e3,
            b.0 * 1e3,
            100.0 * gap,
            100.0 * tolerance
        );
    }
}
