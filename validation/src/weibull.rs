//! Checks of Weibull flaw seeding (W. Benz & E. Asphaug, "Impact simulations with
//! fracture. I. Method and tests", Icarus 107 (1994) 98-116, and Comput. Phys. Commun.
//! 87 (1995) 253-265; docs/physics.md §3).
//!
//! Flaws j = 1, 2, ... get thresholds ε_j = (j/(kV))^(1/m), so that the number of flaws
//! with threshold ≤ ε is N(ε) = k V ε^m; each is given to a node chosen uniformly at
//! random until every node holds at least one.

use crate::roots::bisect;
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// Largest deviation max_j |j - k V ε_(j)^m| of the sorted thresholds ε_(1) ≤ ε_(2) ≤ …
/// from the Weibull count law N(ε) = k V ε^m. The Benz-Asphaug sequence obeys the law
/// exactly, so anything above round-off (and certainly above 1) means flaws were lost,
/// duplicated or mis-scaled. 0 for an empty list.
pub fn count_law_max_deviation(thresholds: &[f64], k: f64, volume: f64, m: f64) -> f64 {
    let mut eps = thresholds.to_vec();
    eps.sort_by(f64::total_cmp);
    eps.iter()
        .enumerate()
        .map(|(i, e)| ((i + 1) as f64 - k * volume * e.powf(m)).abs())
        .fold(0.0, f64::max)
}

/// Kolmogorov distribution tail Q_KS(λ) = P(√n D_n > λ) as n → ∞:
/// Q = 2 Σ_{j≥1} (-1)^{j-1} exp(-2 j² λ²) for λ ≥ 1.18, and the Jacobi-transformed
/// Q = 1 - (√(2π)/λ) Σ_{j≥1} exp(-(2j-1)² π² / (8 λ²)) below, where the first series
/// converges slowly (Press et al., Numerical Recipes, 3rd ed., §6.14.12).
pub fn kolmogorov_q(lambda: f64) -> f64 {
    if lambda <= 0.0 {
        1.0
    } else if lambda < 1.18 {
        1.0 - kolmogorov_cdf_small(lambda)
    } else {
        kolmogorov_q_large(lambda)
    }
}

fn kolmogorov_cdf_small(lambda: f64) -> f64 {
    let y = (-std::f64::consts::PI.powi(2) / (8.0 * lambda * lambda)).exp();
    let sum: f64 = (1..=20).map(|j: i32| y.powi((2 * j - 1).pow(2))).sum();
    (2.0 * std::f64::consts::PI).sqrt() / lambda * sum
}

fn kolmogorov_q_large(lambda: f64) -> f64 {
    let sum: f64 = (1..=100)
        .map(|j: i32| {
            let sign = if j % 2 == 1 { 1.0 } else { -1.0 };
            sign * (-2.0 * f64::from(j * j) * lambda * lambda).exp()
        })
        .sum();
    (2.0 * sum).clamp(0.0, 1.0)
}

/// One-sample Kolmogorov-Smirnov test of `thresholds` against the truncated power law
/// F(ε) = (ε/ε_max)^m on [0, ε_max] (the distribution of Benz-Asphaug thresholds below
/// ε_max). Returns (D, p): D = sup |F_n - F|, and p from the asymptotic Kolmogorov
/// distribution with Stephens' small-sample correction λ = (√n + 0.12 + 0.11/√n) D
/// (M. A. Stephens, J. R. Stat. Soc. B 32 (1970) 115; Numerical Recipes §14.3.3).
/// (NaN, NaN) for an empty sample.
pub fn ks_test_power_law(thresholds: &[f64], eps_max: f64, m: f64) -> (f64, f64) {
    if thresholds.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mut eps = thresholds.to_vec();
    eps.sort_by(f64::total_cmp);
    let n = eps.len() as f64;
    let d = eps
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let f = (e / eps_max).clamp(0.0, 1.0).powf(m);
            ((i + 1) as f64 / n - f).max(f - i as f64 / n)
        })
        .fold(0.0, f64::max);
    let sn = n.sqrt();
    (d, kolmogorov_q((sn + 0.12 + 0.11 / sn) * d))
}

/// λ of the zero-truncated Poisson distribution with mean `mean`: the root of
/// λ/(1 - e^(-λ)) = mean. 0 for mean ≤ 1 (the degenerate distribution at 1).
pub fn zero_truncated_poisson_lambda(mean: f64) -> f64 {
    if mean <= 1.0 {
        return 0.0;
    }
    // g(λ) = λ/(1-e^-λ) rises from 1 at λ → 0 and g(mean) > mean, so [0+, mean] brackets.
    let g = |l: f64| l / -(-l).exp_m1() - mean;
    bisect(g, 1e-300, mean).expect("zero-truncated Poisson mean bracketed")
}

/// Expected histogram of flaws per node: element c is the expected number of nodes
/// holding c flaws (element 0 is 0), when `n_flaws` = T flaws went to `n_nodes` = N
/// nodes uniformly at random, stopping at the first full coverage.
///
/// Derivation: the T-th flaw is the one that lands on the last empty node, so that node
/// holds exactly 1, and the first T - 1 flaws are multinomial over the other N - 1
/// nodes conditioned on each of them getting at least one. A multinomial is a set of
/// independent Poisson(λ) counts conditioned on their sum; conditioning also on
/// "≥ 1 each" makes them independent zero-truncated Poisson(λ) counts conditioned on
/// the sum, for any λ. With λ chosen so that the zero-truncated mean
/// λ/(1 - e^(-λ)) equals (T - 1)/(N - 1), the sum condition becomes irrelevant for the
/// histogram as N → ∞ (equivalence of ensembles; error O(1/N)). Hence
/// E(n_c) ≈ (N - 1) λ^c e^(-λ)/(c! (1 - e^(-λ))) + [c = 1]. The histogram sums to N and
/// its first moment to T (to the truncation of the tail at 1e-9 nodes).
///
/// # Panics
/// If `n_flaws < n_nodes`.
pub fn flaws_per_node_expected(n_nodes: usize, n_flaws: usize) -> Vec<f64> {
    assert!(
        n_flaws >= n_nodes,
        "fewer flaws than nodes cannot cover every node"
    );
    if n_nodes == 0 {
        return Vec::new();
    }
    let mut out = vec![0.0, 1.0];
    let others = (n_nodes - 1) as f64;
    if n_nodes == 1 || n_flaws == n_nodes {
        out[1] = n_nodes as f64;
        return out;
    }
    let lambda = zero_truncated_poisson_lambda((n_flaws - 1) as f64 / others);
    let max_count = n_flaws - n_nodes + 1;
    // p_1 = λ e^-λ/(1 - e^-λ) = λ/(e^λ - 1); p_{c+1} = p_c λ/(c + 1).
    let mut p = lambda / lambda.exp_m1();
    out[1] += others * p;
    for c in 2..=max_count {
        p *= lambda / c as f64;
        if (c as f64) > lambda && others * p < 1e-9 {
            break;
        }
        out.push(others * p);
    }
    out
}

/// Pearson χ² goodness-of-fit test, bins pooled from the low end until each pooled bin
/// expects at least `min_expected` (a remainder joins the last pooled bin); the shorter
/// slice is padded with zeros. Returns (χ², degrees of freedom = pooled bins - 1, p).
/// p is NaN with no degree of freedom left. Counts are f64 so that any histogram fits.
pub fn chi_square_test(observed: &[f64], expected: &[f64], min_expected: f64) -> (f64, usize, f64) {
    chi_square_test_with_constraints(observed, expected, min_expected, 0)
}

/// [`chi_square_test`] with `extra_constraints` further degrees of freedom removed, one
/// per parameter fitted to the data or moment fixed by it. For
/// [`flaws_per_node_expected`] use 1: the total T fixes the histogram's first moment.
pub fn chi_square_test_with_constraints(
    observed: &[f64],
    expected: &[f64],
    min_expected: f64,
    extra_constraints: usize,
) -> (f64, usize, f64) {
    let n = observed.len().max(expected.len());
    let get = |s: &[f64], i: usize| s.get(i).copied().unwrap_or(0.0);
    let mut bins: Vec<(f64, f64)> = Vec::new();
    let (mut o, mut e) = (0.0, 0.0);
    for i in 0..n {
        o += get(observed, i);
        e += get(expected, i);
        if e >= min_expected {
            bins.push((o, e));
            (o, e) = (0.0, 0.0);
        }
    }
    if o != 0.0 || e != 0.0 {
        match bins.last_mut() {
            Some(last) => {
                last.0 += o;
                last.1 += e;
            }
            None => bins.push((o, e)),
        }
    }
    let stat: f64 = bins
        .iter()
        .map(|&(o, e)| {
            if e > 0.0 {
                (o - e).powi(2) / e
            } else if o == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        })
        .sum();
    let dof = bins.len().saturating_sub(1 + extra_constraints);
    let p = if dof == 0 {
        f64::NAN
    } else {
        ChiSquared::new(dof as f64).map_or(f64::NAN, |d| d.sf(stat))
    };
    (stat, dof, p)
}

/// Standard deviation of the coupon-collector total, π N/√6 for large N (the
/// number of draws to cover N nodes is N(ln N + G) with G Gumbel-distributed;
/// Erdős & Rényi 1961): about 12 % of the mean at N = 40 000, so a single seeding's
/// total is not expected within a few per cent of N·H_N.
pub fn coupon_collector_std(n: usize) -> f64 {
    std::f64::consts::PI * n as f64 / 6f64.sqrt()
}

/// Expected number of uniform draws to cover all `n` nodes (coupon collector):
/// n H_n ≈ n ln n + γ n + 1/2 (e.g. Feller, An Introduction to Probability Theory,
/// vol. 1, §IX.3).
pub fn coupon_collector_expected_total(n: usize) -> f64 {
    // Summed from the small terms up for accuracy.
    n as f64 * (1..=n).rev().map(|i| 1.0 / i as f64).sum::<f64>()
}

/// Each node's weakest flaw (its lowest activation strain), by node id, from the
/// `node` and `threshold` columns of a run's flaw table.
pub fn weakest_flaw_per_node(
    nodes: &[f64],
    thresholds: &[f64],
) -> std::collections::BTreeMap<u64, f64> {
    let mut weakest = std::collections::BTreeMap::new();
    for (&n, &t) in nodes.iter().zip(thresholds) {
        let e = weakest.entry(n as u64).or_insert(f64::INFINITY);
        *e = f64::min(*e, t);
    }
    weakest
}

/// The weakest flaws of the nodes failed (D = 1) in a snapshot's `id` and `damage`
/// columns, in snapshot order; nodes without flaws are left out.
pub fn weakest_flaws_of_failed(
    ids: &[f64],
    damage: &[f64],
    weakest: &std::collections::BTreeMap<u64, f64>,
) -> Vec<f64> {
    ids.iter()
        .zip(damage)
        .filter(|(_, d)| **d >= 1.0)
        .filter_map(|(id, _)| weakest.get(&(*id as u64)).copied())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// 64-bit LCG (Knuth's MMIX constants), top 53 bits as a uniform in [0, 1).
    struct Lcg(u64);
    impl Lcg {
        fn uniform(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    const K: f64 = 8.8e10;
    const M: f64 = 2.63;
    const VOL: f64 = 0.2 * 0.05 * 1e-3;

    /// Benz-Asphaug seeding of `n` nodes: per-node threshold lists and the total count.
    fn seed(n: usize, rng: &mut Lcg, pick: impl Fn(f64) -> usize) -> (Vec<Vec<f64>>, usize) {
        let mut nodes = vec![Vec::new(); n];
        let (mut empty, mut j) = (n, 0usize);
        while empty > 0 {
            j += 1;
            let node = pick(rng.uniform()).min(n - 1);
            if nodes[node].is_empty() {
                empty -= 1;
            }
            nodes[node].push((j as f64 / (K * VOL)).powf(1.0 / M));
        }
        (nodes, j)
    }

    fn histogram(nodes: &[Vec<f64>]) -> Vec<f64> {
        let mut h = vec![0.0; nodes.iter().map(Vec::len).max().unwrap_or(0) + 1];
        for n in nodes {
            h[n.len()] += 1.0;
        }
        h
    }

    #[test]
    fn count_law_exact_for_benz_asphaug_sequence() {
        let n = 2000;
        let (nodes, total) = seed(n, &mut Lcg(42), |u| (u * n as f64) as usize);
        let all: Vec<f64> = nodes.concat();
        assert_eq!(all.len(), total);
        assert!(count_law_max_deviation(&all, K, VOL, M) <= 1.0);
        // 1 % too large thresholds break the law by about T (1.01^m - 1) ≫ 1.
        let scaled: Vec<f64> = all.iter().map(|e| e * 1.01).collect();
        assert!(count_law_max_deviation(&scaled, K, VOL, M) > 100.0);
        // One flaw lost: every later rank shifts by one.
        assert!(count_law_max_deviation(&all[1..], K, VOL, M) >= 0.999);
        // Total close to the coupon-collector mean n H_n (sd ≈ π n/√6).
        let sd = std::f64::consts::PI * n as f64 / 6f64.sqrt();
        assert!((total as f64 - coupon_collector_expected_total(n)).abs() < 4.0 * sd);
    }

    #[test]
    fn kolmogorov_distribution_values() {
        // Critical values of the Kolmogorov distribution (Smirnov 1948 table):
        // Q(1.2238) = 0.10, Q(1.3581) = 0.05, Q(1.6276) = 0.01; median 0.8276.
        assert_relative_eq!(kolmogorov_q(1.2238), 0.10, max_relative = 1e-3);
        assert_relative_eq!(kolmogorov_q(1.3581), 0.05, max_relative = 1e-3);
        assert_relative_eq!(kolmogorov_q(1.6276), 0.01, max_relative = 1e-3);
        assert_relative_eq!(kolmogorov_q(0.8276), 0.50, max_relative = 1e-3);
        assert_eq!(kolmogorov_q(0.0), 1.0);
        assert!(kolmogorov_q(0.1) > 1.0 - 1e-12);
        // Both series agree where they are switched.
        assert_relative_eq!(
            1.0 - kolmogorov_cdf_small(1.18),
            kolmogorov_q_large(1.18),
            epsilon = 1e-12
        );
    }

    #[test]
    fn ks_accepts_exact_quantiles_and_rejects_wrong_exponent() {
        let n = 16_000;
        let eps: Vec<f64> = (1..=n)
            .map(|j| (j as f64 / (K * VOL)).powf(1.0 / M))
            .collect();
        let eps_max = eps[n - 1];
        let (d, p) = ks_test_power_law(&eps, eps_max, M);
        assert_relative_eq!(d, 1.0 / n as f64, max_relative = 1e-9);
        assert!(p > 0.9);
        // Quantiles of a law with exponent 1.1 m, tested against m.
        let wrong: Vec<f64> = (1..=n)
            .map(|j| eps_max * ((j as f64 - 0.5) / n as f64).powf(1.0 / (1.1 * M)))
            .collect();
        let (d, p) = ks_test_power_law(&wrong, eps_max, M);
        assert!(d > 0.02, "D = {d}");
        assert!(p < 1e-3);
        // A random sample from the right law is accepted.
        let mut rng = Lcg(7);
        let random: Vec<f64> = (0..n)
            .map(|_| eps_max * rng.uniform().powf(1.0 / M))
            .collect();
        assert!(ks_test_power_law(&random, eps_max, M).1 > 0.01);
        assert!(ks_test_power_law(&[], eps_max, M).0.is_nan());
    }

    #[test]
    fn zero_truncated_lambda() {
        // λ = 2: mean 2/(1 - e^-2) = 2.313035.
        assert_relative_eq!(
            zero_truncated_poisson_lambda(2.0 / (1.0 - (-2f64).exp())),
            2.0,
            max_relative = 1e-12
        );
        assert_eq!(zero_truncated_poisson_lambda(1.0), 0.0);
        // Near 1 the mean is 1 + λ/2 + O(λ²).
        assert_relative_eq!(
            zero_truncated_poisson_lambda(1.0 + 5e-4),
            1e-3,
            max_relative = 1e-3
        );
    }

    #[test]
    fn expected_histogram_moments() {
        let (n, t) = (2000, 16_500);
        let e = flaws_per_node_expected(n, t);
        assert_eq!(e[0], 0.0);
        assert_relative_eq!(e.iter().sum::<f64>(), n as f64, max_relative = 1e-9);
        let first: f64 = e.iter().enumerate().map(|(c, v)| c as f64 * v).sum();
        assert_relative_eq!(first, t as f64, max_relative = 1e-9);
        assert_eq!(flaws_per_node_expected(5, 5), vec![0.0, 5.0]);
        assert_eq!(flaws_per_node_expected(1, 1), vec![0.0, 1.0]);
    }

    #[test]
    fn chi_square_hand_values() {
        // (10-20)²/20 + 0 + (30-20)²/20 = 10 with 2 dof: p = e^-5.
        let (s, dof, p) = chi_square_test(&[10.0, 20.0, 30.0], &[20.0; 3], 5.0);
        assert_relative_eq!(s, 10.0, epsilon = 1e-12);
        assert_eq!(dof, 2);
        assert_relative_eq!(p, (-5f64).exp(), max_relative = 1e-9);
        // Pooling at 5: (5,5), (10,11), (12+1+2, 10+2+2) → χ² = 1/11 + 1/14, 2 dof.
        let (s, dof, p) = chi_square_test(
            &[2.0, 3.0, 10.0, 12.0, 1.0, 2.0],
            &[1.0, 4.0, 11.0, 10.0, 2.0, 2.0],
            5.0,
        );
        assert_relative_eq!(s, 1.0 / 11.0 + 1.0 / 14.0, epsilon = 1e-12);
        assert_eq!(dof, 2);
        assert_relative_eq!(p, (-s / 2.0).exp(), max_relative = 1e-9);
        let (s, _, p) = chi_square_test(&[7.0, 9.0], &[7.0, 9.0], 5.0);
        assert_eq!(s, 0.0);
        assert_relative_eq!(p, 1.0);
        assert!(chi_square_test(&[7.0], &[7.0], 5.0).2.is_nan());
    }

    #[test]
    fn flaws_per_node_matches_simulation_and_rejects_bias() {
        let n = 3000;
        let (nodes, total) = seed(n, &mut Lcg(2024), |u| (u * n as f64) as usize);
        let expected = flaws_per_node_expected(n, total);
        let (_, dof, p) = chi_square_test_with_constraints(&histogram(&nodes), &expected, 5.0, 1);
        assert!(dof >= 10, "dof {dof}");
        assert!(p > 1e-3, "uniform assignment rejected, p = {p}");
        // Non-uniform node choice (density ∝ x^-1/6) spreads the counts.
        let (nodes, total) = seed(n, &mut Lcg(2024), |u| (u.powf(1.2) * n as f64) as usize);
        let expected = flaws_per_node_expected(n, total);
        let (_, _, p) = chi_square_test_with_constraints(&histogram(&nodes), &expected, 5.0, 1);
        assert!(p < 1e-6, "biased assignment accepted, p = {p}");
    }

    #[test]
    fn coupon_collector_values() {
        assert_eq!(coupon_collector_expected_total(1), 1.0);
        assert_relative_eq!(coupon_collector_expected_total(2), 3.0, epsilon = 1e-12);
        // 10 H_10 = 10 · 7381/2520.
        assert_relative_eq!(
            coupon_collector_expected_total(10),
            73810.0 / 2520.0,
            epsilon = 1e-12
        );
        let n = 1_000_000.0f64;
        let asym = n * n.ln() + 0.577_215_664_901_532_9 * n + 0.5;
        assert_relative_eq!(
            coupon_collector_expected_total(1_000_000),
            asym,
            max_relative = 1e-10
        );
    }
}
