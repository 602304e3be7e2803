//! Tensile damage: the Weibull flaw statistics of the seeded rod, its
//! fragments against Grady-Kipp at 100x25, and their determinism.

use crate::common::{case_file, scratch};
use crate::verification::run_quick;
use shatter::load::load_case;

/// Benz-Asphaug seeding at 100x25: the count law holds to rounding, the flaws-per-node
/// histogram matches random assignment stopped at full coverage (χ² p > 0.01), and the
/// total is the coupon-collector N·H_N within 3σ (σ = πN/√6); for the rod's k, m and another pair.
#[test]
fn benz_asphaug_flaws_follow_the_weibull_law() {
    for (k, m, tag) in [("8.8e10", "2.63", "rod"), ("3.0e12", "5.0", "other")] {
        let (dir, _) = run_quick(
            "tensile_rod",
            &format!("weibull-{tag}"),
            &[
                "time.end=1e-7",
                "damage.seeding=\"benz_asphaug\"",
                &format!("damage.weibull_k={k}"),
                &format!("damage.weibull_m={m}"),
            ],
        );
        let (deviation, p, total, coupon) =
            shatter_validation::verification::flaw_statistics(&dir).unwrap();
        assert!(
            deviation <= 1.0,
            "{tag}: count law off by {deviation} flaws"
        );
        assert!(p > 0.01, "{tag}: flaws per node χ² p = {p}");
        assert!(
            (total - coupon).abs() < 3.0 * shatter_validation::weibull::coupon_collector_std(2500),
            "{tag}: {total} flaws against N·H_N = {coupon} (3σ)"
        );
    }
}

/// The rod's flaws are a population of the material, not of the lattice: summed over
/// the body, the number of flaws that activate below a strain ε is k V ε^m with V the
/// rod's area times the case's slab thickness, one V for the coarsest and the finest
/// rung of the ladder. Node-local seeding with one flaw per node draws that count
/// binomially, with a variance below the mean: each strain's count is within
/// 4 √(k V ε^m) of it. The strains lie below every node's largest threshold, where the
/// node-local law is exact. Seeding only: the scene is built, not run.
#[test]
fn rod_flaw_population_is_the_same_at_every_rung() {
    let strains = [0.01, 0.02, 0.03, 0.045];
    for (nx, ny) in [(100, 25), (400, 100)] {
        let loaded = load_case(
            &case_file("tensile_rod"),
            None,
            &[format!("resolution.nx={nx}"), format!("resolution.ny={ny}")],
        )
        .unwrap();
        let spec = &loaded.spec;
        let damage = spec.damage.clone().unwrap();
        let thickness = damage
            .thickness
            .expect("the rod states the slab thickness of its flaw volume");
        let height = spec.resolution.height.unwrap();
        let volume = spec.resolution.length * height * thickness;
        let scene = shatter_cases::build_scene::<2>(&loaded);
        let flaws = scene.flaws.as_ref().expect("the rod carries flaws");
        // Node-local: node i's law holds up to ε_max,i = (n_f/(k V_i))^(1/m); the
        // largest node volume gives the smallest ε_max.
        let largest = (0..scene.particles.len())
            .map(|i| scene.particles.mass[i] / scene.particles.density[i] * thickness)
            .fold(0.0, f64::max);
        let weibull = shatter_solver::flaws::Weibull {
            k: damage.weibull_k,
            m: damage.weibull_m,
        };
        let eps_max =
            shatter_solver::flaws::node_local_max_strain(largest, &weibull, damage.flaws_per_node);
        for &eps in &strains {
            assert!(
                eps < eps_max,
                "{nx}x{ny}: ε = {eps} above ε_max = {eps_max}"
            );
            let observed = flaws.thresholds.iter().filter(|&&t| t <= eps).count() as f64;
            let expected = damage.weibull_k * volume * eps.powf(damage.weibull_m);
            assert!(
                (observed - expected).abs() < 4.0 * expected.sqrt(),
                "{nx}x{ny}: {observed} flaws below ε = {eps}, k V ε^m = {expected:.1} (V = {volume:.3e} m³)"
            );
        }
    }
}

/// Node-local seeding: each node's thresholds are draws from the truncated power law
/// on [0, ε_max]; the KS p-value exceeds 0.01 for two (k, m) pairs, with the rod's one
/// flaw per node and with ten.
#[test]
fn node_local_flaws_pass_kolmogorov_smirnov() {
    for (k, m, n_f, tag) in [(8.8e10, 2.63, 1, "rod"), (3.0e12, 5.0, 10, "other")] {
        let (dir, _) = run_quick(
            "tensile_rod",
            &format!("nodelocal-{tag}"),
            &[
                "time.end=1e-7",
                "damage.seeding=\"node_local\"",
                &format!("damage.flaws_per_node={n_f}"),
                &format!("damage.weibull_k={k}"),
                &format!("damage.weibull_m={m}"),
            ],
        );
        // Equal lattice volumes: every node has the same ε_max = (n_f/(k V_i))^(1/m).
        let (p, total, expected) =
            shatter_validation::verification::node_local_flaw_statistics(&dir).unwrap();
        assert_eq!(total, expected, "{tag}: {n_f} flaws per node");
        assert!(p > 0.01, "{tag}: KS p = {p}");
    }
}

/// Rod at 100x25: v0 = 100 m/s breaks in more places than v0 = 10 m/s, the
/// runs stay finite, and the energy budget closes within 1 %.
#[test]
fn faster_rod_breaks_in_more_places_and_keeps_its_energy_budget() {
    let mut breaks = Vec::new();
    for v0 in [10, 100] {
        let (dir, _) = run_quick(
            "tensile_rod",
            &format!("v{v0}"),
            &[&format!("loading.v0={v0}")],
        );
        let summary = shatter_validation::read_summary(&dir).unwrap();
        let energy_error = summary.energy.relative_error;
        assert!(
            energy_error.abs() < 0.01,
            "v0 = {v0}: energy budget off by {energy_error:.3e}"
        );
        breaks.push(
            shatter_validation::verification::rod_fragments(&dir)
                .unwrap()
                .breaks,
        );
    }
    assert!(
        breaks[1] > breaks[0],
        "breaks at 10 and 100 m/s: {breaks:?}"
    );
}

/// The band: at 10 m/s the complete breaks lie in the Grady-Kipp band [2, 3]
/// widened by one, [1, 4] (Grady-Kipp itself: 1.46 for this steel). The measured
/// counts are in cases/tensile_rod.toml.
#[test]
fn slow_rod_breaks_within_the_grady_kipp_band() {
    let (dir, _) = run_quick("tensile_rod", "band-v10", &["loading.v0=10"]);
    let f = shatter_validation::verification::rod_fragments(&dir).unwrap();
    assert!(
        (1..=4).contains(&f.breaks),
        "{} breaks at 10 m/s (Grady-Kipp {:.2})",
        f.breaks,
        f.expected_breaks
    );
}

/// Same seed, 1 and 2 threads: identical fragment list (bit for bit).
#[test]
fn rod_fragments_are_identical_at_one_and_two_threads() {
    let loaded = load_case(
        &case_file("tensile_rod"),
        Some("quick"),
        &["time.end=6e-5".into(), "loading.v0=100".into()],
    )
    .unwrap();
    let mut lists = Vec::new();
    for threads in [1, 2] {
        let dir = scratch(&format!("rod-fragments-{threads}"));
        crate::common::run_on_threads(&loaded, &dir, threads);
        let summary = shatter_validation::read_summary(&dir).unwrap();
        let file = summary.fragments.clone().unwrap();
        lists.push(std::fs::read(dir.join(file)).unwrap());
    }
    assert!(
        lists[0] == lists[1],
        "fragment lists differ between 1 and 2 threads"
    );
}

/// `damage.held_flaws = false`: the grips' held nodes carry no flaws and every free
/// node keeps its one; by default the grips carry flaws like the rest.
#[test]
fn grips_without_flaws_leave_every_free_node_its_flaw() {
    for (held_flaws, overrides) in [
        (true, vec![]),
        (false, vec!["damage.held_flaws=false".to_string()]),
    ] {
        let loaded = load_case(&case_file("tensile_rod"), Some("quick"), &overrides).unwrap();
        let scene = shatter_cases::build_scene::<2>(&loaded);
        let flaws = scene.flaws.as_ref().expect("the rod carries flaws");
        let mut held = 0;
        for i in 0..scene.particles.len() {
            let is_held = scene.particles.motion[i] != shatter_solver::state::FREE;
            held += is_held as usize;
            let expected = if is_held && !held_flaws { 0 } else { 1 };
            assert_eq!(
                flaws.of(i).len(),
                expected,
                "node {i}, held {is_held}, held_flaws {held_flaws}"
            );
        }
        // 3 columns of 25 at each end at 100x25.
        assert_eq!(held, 2 * 3 * 25, "held nodes of the quick rod");
    }
}
