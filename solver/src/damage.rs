//! Benz-Asphaug / Grady-Kipp tensile damage (Benz & Asphaug 1994, Icarus 107:98;
//! Grady & Kipp 1980; docs/physics.md §3).
//!
//! Each node carries its sorted Weibull activation strains. The local strain is the
//! largest principal tensile stress of the undamaged material over Young's modulus;
//! with n_act of n_tot flaws active, d(D^(1/3))/dt = n_act c_g / R_s with
//! c_g = 0.4 c_l, capped by (n_act/n_tot)^(1/3). D never decreases. Damage acts on
//! the stress in `physics::hydro::total_stress`; with pair-max coupling the pair loop
//! further scales each pair's damaged stress by [`pair_max_factor`]. The package that
//! grows damage and its options are `physics::tensile_damage`.

use crate::tensor::{Tensor, symmetric_eigenvalues};

/// The pair-max coupling factor of two nodes of damage `di` and `dj`,
/// f = (1 - D_max)(1 - D_min) + D_min (Spheral, PairMaxDamageNodeCoupling.cc), in
/// [0, 1] and symmetric. An intact pair couples fully (1); a pair with one failed end
/// and one intact end not at all (0). Two failed nodes couple fully again: their own
/// stress already carries no tension or shear, and the factor lets them push on each
/// other as the crack closes.
#[inline]
pub fn pair_max_factor(di: f64, dj: f64) -> f64 {
    let (lo, hi) = if di <= dj { (di, dj) } else { (dj, di) };
    ((1.0 - hi) * (1.0 - lo) + lo).clamp(0.0, 1.0)
}

/// Largest principal value of a symmetric stress (tension positive), including the
/// out-of-plane normal stress of plane strain / uniaxial strain.
pub fn max_principal_stress<const D: usize>(sigma: &Tensor<D>, out_of_plane: f64) -> f64 {
    let vals = symmetric_eigenvalues(sigma);
    vals.iter().cloned().fold(out_of_plane, f64::max)
}

/// Young's modulus from bulk and shear moduli, E = 9KG/(3K + G).
#[inline]
pub fn young_modulus(bulk: f64, shear: f64) -> f64 {
    if bulk + shear <= 0.0 {
        0.0
    } else {
        9.0 * bulk * shear / (3.0 * bulk + shear)
    }
}

/// Number of flaws of a node activated at strain `strain` (thresholds sorted).
#[inline]
pub fn active_flaws(thresholds: &[f64], strain: f64) -> usize {
    thresholds.partition_point(|&t| t <= strain)
}

/// Advances a node's damage over `dt`: returns the new D.
#[inline]
pub fn grow(
    damage: f64,
    n_active: usize,
    n_total: usize,
    crack_speed: f64,
    radius: f64,
    dt: f64,
) -> f64 {
    if n_active == 0 || n_total == 0 || radius <= 0.0 {
        return damage;
    }
    let cap = (n_active as f64 / n_total as f64).cbrt();
    let root = damage.cbrt();
    if root >= cap {
        return damage;
    }
    let grown = (root + dt * n_active as f64 * crack_speed / radius).min(cap);
    grown.powi(3).clamp(damage, 1.0)
}

/// R_s = (3 / (4π k ε^m))^(1/3): the radius of the sphere owned by each flaw of the
/// Weibull law `w` active at strain `strain` (∞ at zero strain).
#[inline]
pub fn active_flaw_radius(w: &crate::flaws::Weibull, strain: f64) -> f64 {
    let density = w.k * strain.max(0.0).powf(w.m);
    if density > 0.0 {
        (3.0 / (4.0 * std::f64::consts::PI * density)).cbrt()
    } else {
        f64::INFINITY
    }
}

/// Advances a node's damage over `dt` at the rate d(D^(1/3))/dt = `rate` while at
/// least one of its flaws is active, capped by (n_active/n_total)^(1/3): returns the
/// new D.
#[inline]
pub fn grow_at_rate(damage: f64, n_active: usize, n_total: usize, rate: f64, dt: f64) -> f64 {
    if n_active == 0 || n_total == 0 || !(rate > 0.0) {
        return damage;
    }
    let cap = (n_active as f64 / n_total as f64).cbrt();
    let root = damage.cbrt();
    if root >= cap {
        return damage;
    }
    let grown = (root + dt * rate).min(cap);
    grown.powi(3).clamp(damage, 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn damage_grows_at_the_crack_speed_and_stops_at_the_active_fraction() {
        // One active flaw of four: D^(1/3) grows at c_g/R_s until (1/4)^(1/3).
        let (cg, rs) = (2000.0, 0.004);
        let d = grow(0.0, 1, 4, cg, rs, 1e-7);
        assert!((d.cbrt() - 1e-7 * cg / rs).abs() < 1e-12);
        let mut d = 0.0;
        for _ in 0..1000 {
            d = grow(d, 1, 4, cg, rs, 1e-7);
        }
        assert!((d - 0.25).abs() < 1e-12, "{d}");
        // All flaws active: full damage, never above 1, never decreasing.
        let full = grow(0.9, 4, 4, cg, rs, 1.0);
        assert_eq!(full, 1.0);
        assert_eq!(
            grow(0.5, 1, 4, cg, rs, 1e-7),
            0.5,
            "capped nodes keep their damage"
        );
    }

    #[test]
    fn active_flaw_radius_is_the_sphere_each_active_flaw_owns() {
        // k = 8.8e10 m^-3, m = 2.63 at ε = 5e-3: n = k ε^m = 7.80e4 m^-3 (by hand:
        // ln n = ln 8.8e10 + 2.63 ln 5e-3 = 25.2007 - 13.9344 = 11.2663), and
        // (4π/3) R³ n = 1 gives R = 14.6 mm.
        let w = crate::flaws::Weibull { k: 8.8e10, m: 2.63 };
        let n = 11.2663f64.exp();
        let r = active_flaw_radius(&w, 5e-3);
        assert!(
            (4.0 / 3.0 * std::f64::consts::PI * r.powi(3) * n - 1.0).abs() < 1e-3,
            "{r}"
        );
        assert!((r - 0.01459).abs() < 1e-4, "{r}");
        // Ten times the strain: m/3 decades smaller.
        let r10 = active_flaw_radius(&w, 5e-2);
        assert!((r / r10 - 10f64.powf(2.63 / 3.0)).abs() < 1e-9);
        assert_eq!(active_flaw_radius(&w, 0.0), f64::INFINITY);
        assert_eq!(active_flaw_radius(&w, -1.0), f64::INFINITY);
        // The rate form: D^(1/3) grows by rate·dt, no faster than the cap, never back.
        let d = grow_at_rate(0.0, 1, 1, 1e5, 1e-6);
        assert!((d.cbrt() - 0.1).abs() < 1e-12, "{d}");
        assert_eq!(
            grow_at_rate(0.0, 0, 1, 1e5, 1.0),
            0.0,
            "no active flaw, no growth"
        );
        assert_eq!(grow_at_rate(0.2, 1, 1, 1e5, 1.0), 1.0);
        assert_eq!(
            grow_at_rate(0.5, 1, 8, 1e5, 1.0),
            0.5,
            "capped at (1/8)^(1/3)³"
        );
    }

    #[test]
    fn pair_max_factor_matches_hand_values() {
        // (1 - D_max)(1 - D_min) + D_min, worked by hand.
        let cases = [
            (0.0, 0.0, 1.0),
            (1.0, 0.0, 0.0),
            (0.0, 1.0, 0.0),
            (0.5, 0.0, 0.5),
            (0.5, 0.5, 0.75),
            (0.2, 0.6, 0.52),
            (0.9, 0.1, 0.19),
            (1.0, 1.0, 1.0),
            (1.0, 0.25, 0.25),
        ];
        for (di, dj, f) in cases {
            let got = pair_max_factor(di, dj);
            assert!(
                (got - f).abs() < 1e-15,
                "f({di}, {dj}) = {got}, by hand {f}"
            );
            assert_eq!(got, pair_max_factor(dj, di), "symmetric in ({di}, {dj})");
        }
        // In [0, 1] everywhere, and never below the intact fraction of the more
        // damaged end.
        for a in 0..=20 {
            for b in 0..=20 {
                let (di, dj) = (a as f64 / 20.0, b as f64 / 20.0);
                let f = pair_max_factor(di, dj);
                assert!((0.0..=1.0).contains(&f));
                assert!(f >= 1.0 - di.max(dj) - 1e-15, "f({di}, {dj}) = {f}");
            }
        }
    }

    #[test]
    fn activation_counts_thresholds_at_or_below_the_strain() {
        let t = [1e-4, 2e-4, 5e-4];
        assert_eq!(active_flaws(&t, 0.0), 0);
        assert_eq!(active_flaws(&t, 2e-4), 2);
        assert_eq!(active_flaws(&t, 1.0), 3);
    }

    #[test]
    fn young_modulus_of_steel() {
        // K = ρ0 C0² = 7900·4570² = 165.0 GPa, G = 77 GPa: E = 9KG/(3K + G) = 199.9 GPa
        // (Poisson's ratio (3K - 2G)/(2(3K + G)) = 0.298, as for a steel).
        let e = young_modulus(7900.0 * 4570.0 * 4570.0, 77e9);
        assert!((e / 1e9 - 199.9).abs() < 0.1, "{e}");
    }

    #[test]
    fn principal_tension_includes_the_out_of_plane_stress() {
        let s = Tensor::<2>::new(-1.0, 0.0, 0.0, -2.0);
        assert_eq!(max_principal_stress(&s, 0.5), 0.5);
        assert_eq!(
            max_principal_stress(&Tensor::<2>::new(3.0, 0.0, 0.0, 1.0), 0.0),
            3.0
        );
    }
}
