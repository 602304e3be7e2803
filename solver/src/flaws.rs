//! Weibull flaw seeding for the Grady-Kipp / Benz-Asphaug tensile damage model
//! (Benz & Asphaug 1994, Icarus 107:98; 1995, Comput. Phys. Commun. 87:253).
//!
//! The Weibull law n(ε) = k ε^m gives the number of flaws per unit volume that
//! activate at a tensile strain below ε. Both seedings below are independent of
//! the node order and of the thread count: randomness is tied to a position key
//! ([`position_key`]), never to an array index.

use crate::tensor::Vector;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// Weibull flaw distribution n(ε) = k ε^m.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Weibull {
    /// Flaws per m³ (per m² in 2-D, per m in 1-D: per unit of node "volume").
    pub k: f64,
    /// Weibull modulus (dimensionless).
    pub m: f64,
}

/// How activation thresholds are distributed over the nodes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlawSeeding {
    /// Benz & Asphaug (1995 §3.3): the j-th weakest flaw of the whole body has
    /// ε_j = (j/(kV))^(1/m) and goes to a uniformly random node, until every node
    /// holds at least one flaw (≈ N ln N flaws in all).
    BenzAsphaug,
    /// Per-node flaws (Owen; Spheral): node i draws `flaws_per_node` thresholds
    /// from the Weibull law restricted to its own volume V_i, ε ≤ ε_max,i with
    /// k V_i ε_max,i^m = n_f.
    NodeLocal { flaws_per_node: u32 },
}

/// Activation strains per node, compressed rows: node i's are
/// `thresholds[start[i]..start[i+1]]`, sorted ascending.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Flaws {
    pub start: Vec<u32>,
    pub thresholds: Vec<f64>,
}

impl Flaws {
    /// Node i's activation strains, ascending.
    #[inline]
    pub fn of(&self, i: usize) -> &[f64] {
        &self.thresholds[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// Number of flaws over all nodes.
    #[inline]
    pub fn total(&self) -> usize {
        self.thresholds.len()
    }

    /// Number of nodes.
    #[inline]
    pub fn nodes(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// Node i's lowest activation strain (+∞ if it has no flaw).
    #[inline]
    pub fn weakest(&self, i: usize) -> f64 {
        self.of(i).first().copied().unwrap_or(f64::INFINITY)
    }
}

/// Bits per axis of [`position_key`]: 21 in 3-D, 32 in 1-D and 2-D.
const fn key_bits(d: usize) -> u32 {
    let b = 64 / if d == 0 { 1 } else { d };
    if b > 32 { 32 } else { b as u32 }
}

/// Morton (Z-order) key of `x` quantised on a grid of cell size `cell` anchored
/// at `origin` (e.g. the bounding-box corner and a tenth of the particle
/// spacing). Bit b of axis a goes to bit b·D + a; each axis keeps
/// `min(32, 64/D)` bits (21 in 3-D) and coordinates outside the range clamp.
pub fn position_key<const D: usize>(x: &Vector<D>, origin: &Vector<D>, cell: f64) -> u64 {
    assert!(cell > 0.0, "position_key: cell size must be positive");
    let bits = key_bits(D);
    let max_q = (1u64 << bits) - 1;
    let mut key = 0u64;
    for a in 0..D {
        let q = ((x[a] - origin[a]) / cell).floor();
        // NaN and negatives clamp to 0, overflow to the top cell.
        let q = if q.is_nan() || q <= 0.0 {
            0
        } else if q >= max_q as f64 {
            max_q
        } else {
            q as u64
        };
        for b in 0..bits {
            let pos = b as usize * D + a;
            if pos < 64 {
                key |= ((q >> b) & 1) << pos;
            }
        }
    }
    key
}

/// SplitMix64 finaliser (Steele, Lea & Flood 2014), used to derive per-node seeds.
#[inline]
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Seeds flaws on nodes of the given `volumes` (m³) and position `keys`
/// (see [`position_key`]). Nodes with equal keys are ordered by volume then
/// index (Benz-Asphaug) or receive identical flaws (node-local): give distinct
/// keys for full order independence.
pub fn seed_flaws(
    volumes: &[f64],
    keys: &[u64],
    weibull: &Weibull,
    seeding: &FlawSeeding,
    seed: u64,
) -> Flaws {
    assert_eq!(volumes.len(), keys.len(), "seed_flaws: one key per node");
    assert!(
        weibull.k > 0.0 && weibull.m > 0.0,
        "seed_flaws: Weibull k and m must be positive"
    );
    assert!(
        volumes.iter().all(|&v| v > 0.0 && v.is_finite()),
        "seed_flaws: volumes must be positive and finite"
    );
    let n = volumes.len();
    if n == 0 {
        return Flaws {
            start: vec![0],
            thresholds: Vec::new(),
        };
    }
    match *seeding {
        FlawSeeding::BenzAsphaug => benz_asphaug(volumes, keys, weibull, seed),
        FlawSeeding::NodeLocal { flaws_per_node } => {
            node_local(volumes, keys, weibull, flaws_per_node, seed)
        }
    }
}

fn benz_asphaug(volumes: &[f64], keys: &[u64], w: &Weibull, seed: u64) -> Flaws {
    let n = volumes.len();
    assert!(n < u32::MAX as usize, "seed_flaws: too many nodes");
    // Rank nodes by key so that the random choices do not depend on the order.
    let mut by_key: Vec<u32> = (0..n as u32).collect();
    by_key.sort_unstable_by(|&a, &b| {
        let (a, b) = (a as usize, b as usize);
        keys[a]
            .cmp(&keys[b])
            .then(volumes[a].total_cmp(&volumes[b]))
            .then(a.cmp(&b))
    });
    // Sum in key order too, for a bitwise order-independent V.
    let total_volume: f64 = by_key.iter().map(|&i| volumes[i as usize]).sum();

    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut owner: Vec<u32> = Vec::with_capacity(n * (1 + (n as f64).ln().ceil() as usize));
    let mut count = vec![0u32; n];
    let mut uncovered = n;
    while uncovered > 0 {
        let node = by_key[rng.random_range(0..n)];
        let c = &mut count[node as usize];
        if *c == 0 {
            uncovered -= 1;
        }
        *c = c.checked_add(1).expect("seed_flaws: flaw count overflow");
        owner.push(node);
    }
    assert!(
        owner.len() < u32::MAX as usize,
        "seed_flaws: too many flaws"
    );

    let mut start = Vec::with_capacity(n + 1);
    start.push(0u32);
    for &c in &count {
        start.push(start.last().unwrap() + c);
    }
    // Flaw j (1-based) has ε_j = (j/(kV))^(1/m); filling in j order keeps each
    // node's list ascending.
    let inv_m = 1.0 / w.m;
    let kv = w.k * total_volume;
    let mut fill: Vec<u32> = start[..n].to_vec();
    let mut thresholds = vec![0.0; owner.len()];
    for (j0, &node) in owner.iter().enumerate() {
        let eps = ((j0 + 1) as f64 / kv).powf(inv_m);
        let slot = &mut fill[node as usize];
        thresholds[*slot as usize] = eps;
        *slot += 1;
    }
    Flaws { start, thresholds }
}

fn node_local(volumes: &[f64], keys: &[u64], w: &Weibull, n_f: u32, seed: u64) -> Flaws {
    assert!(n_f >= 1, "seed_flaws: flaws_per_node must be at least 1");
    let n = volumes.len();
    assert!(
        (n as u64) * (n_f as u64) < u32::MAX as u64,
        "seed_flaws: too many flaws"
    );
    let inv_m = 1.0 / w.m;
    let base = splitmix64(seed);
    let mut thresholds = vec![0.0; n * n_f as usize];
    thresholds
        .par_chunks_mut(n_f as usize)
        .zip(volumes.par_iter().zip(keys.par_iter()))
        .for_each(|(out, (&v, &key))| {
            let eps_max = node_local_max_strain(v, w, n_f);
            let mut rng = ChaCha8Rng::seed_from_u64(splitmix64(base ^ key));
            for e in out.iter_mut() {
                // u ∈ (0, 1]: P(ε' < ε) = (ε/ε_max)^m, the Weibull law below ε_max.
                let u = 1.0 - rng.random::<f64>();
                *e = eps_max * u.powf(inv_m);
            }
            out.sort_unstable_by(f64::total_cmp);
        });
    let start = (0..=n as u32).map(|i| i * n_f).collect();
    Flaws { start, thresholds }
}

/// ε_max,i = (n_f/(k V_i))^(1/m) of the node-local seeding.
pub fn node_local_max_strain(volume: f64, weibull: &Weibull, flaws_per_node: u32) -> f64 {
    (flaws_per_node as f64 / (weibull.k * volume)).powf(1.0 / weibull.m)
}

#[cfg(test)]
mod tests {
    use super::*;

    const W: Weibull = Weibull { k: 1e20, m: 9.0 };

    /// A jittered 2-D lattice of `nx × ny` nodes with volumes varying by ±30 %.
    fn lattice(nx: usize, ny: usize, seed: u64) -> (Vec<f64>, Vec<u64>) {
        let dx = 1e-3;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let origin = Vector::<2>::zeros();
        let mut vols = Vec::new();
        let mut keys = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let x = Vector::<2>::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                keys.push(position_key(&x, &origin, 0.1 * dx));
                vols.push(dx * dx * rng.random_range(0.7..1.3));
            }
        }
        (vols, keys)
    }

    fn harmonic(n: usize) -> f64 {
        (1..=n).map(|j| 1.0 / j as f64).sum()
    }

    #[test]
    fn benz_asphaug_reproduces_the_count_law() {
        let (v, k) = lattice(30, 20, 1);
        let f = seed_flaws(&v, &k, &W, &FlawSeeding::BenzAsphaug, 7);
        let total_v: f64 = v.iter().sum();
        let mut all = f.thresholds.clone();
        all.sort_unstable_by(f64::total_cmp);
        let worst = all
            .iter()
            .enumerate()
            .map(|(j0, &e)| ((j0 + 1) as f64 - W.k * total_v * e.powf(W.m)).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-6, "count law violated by {worst}");
        for i in 0..v.len() {
            let l = f.of(i);
            assert!(!l.is_empty(), "node {i} has no flaw");
            assert!(l.windows(2).all(|p| p[0] <= p[1]), "node {i} unsorted");
            assert_eq!(f.weakest(i), l[0]);
        }
        assert_eq!(f.nodes(), v.len());
    }

    #[test]
    fn benz_asphaug_total_follows_the_coupon_collector() {
        // E[total] = N H_N, Var ≈ π² N²/6; the mean of `s` runs is within 4σ/√s.
        let (v, k) = lattice(25, 40, 2);
        let n = v.len();
        let s = 16;
        let mean = (0..s)
            .map(|seed| seed_flaws(&v, &k, &W, &FlawSeeding::BenzAsphaug, seed).total() as f64)
            .sum::<f64>()
            / s as f64;
        let expected = n as f64 * harmonic(n);
        let sigma = std::f64::consts::PI * n as f64 / 6f64.sqrt() / (s as f64).sqrt();
        assert!(
            (mean - expected).abs() < 4.0 * sigma,
            "mean total {mean}, expected {expected} ± {sigma}"
        );
        // A single run as well, against the single-run σ.
        let one = seed_flaws(&v, &k, &W, &FlawSeeding::BenzAsphaug, 99).total() as f64;
        assert!((one - expected).abs() < 4.0 * sigma * (s as f64).sqrt());
    }

    fn permuted(v: &[f64], k: &[u64], seed: u64) -> (Vec<usize>, Vec<f64>, Vec<u64>) {
        let mut perm: Vec<usize> = (0..v.len()).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        for i in (1..perm.len()).rev() {
            perm.swap(i, rng.random_range(0..=i));
        }
        let pv = perm.iter().map(|&p| v[p]).collect();
        let pk = perm.iter().map(|&p| k[p]).collect();
        (perm, pv, pk)
    }

    fn order_independent(seeding: FlawSeeding) {
        let (v, k) = lattice(20, 15, 3);
        let f = seed_flaws(&v, &k, &W, &seeding, 11);
        let (perm, pv, pk) = permuted(&v, &k, 5);
        let g = seed_flaws(&pv, &pk, &W, &seeding, 11);
        assert_eq!(f.total(), g.total());
        for (new, &old) in perm.iter().enumerate() {
            assert_eq!(f.of(old), g.of(new), "node {old} differs after permutation");
        }
        let other = seed_flaws(&v, &k, &W, &seeding, 12);
        let same = (0..v.len()).filter(|&i| f.of(i) == other.of(i)).count();
        assert!(same < v.len() / 10, "seeds 11 and 12 agree on {same} nodes");
    }

    #[test]
    fn benz_asphaug_is_independent_of_node_order_and_depends_on_seed() {
        order_independent(FlawSeeding::BenzAsphaug);
    }

    #[test]
    fn node_local_is_independent_of_node_order_and_depends_on_seed() {
        order_independent(FlawSeeding::NodeLocal { flaws_per_node: 5 });
    }

    #[test]
    fn node_local_counts_bounds_and_distribution() {
        let (v, k) = lattice(40, 25, 4);
        let n_f = 6;
        let f = seed_flaws(
            &v,
            &k,
            &W,
            &FlawSeeding::NodeLocal {
                flaws_per_node: n_f,
            },
            3,
        );
        let mut u = Vec::new();
        for (i, &vol) in v.iter().enumerate() {
            let l = f.of(i);
            assert_eq!(l.len(), n_f as usize);
            assert!(l.windows(2).all(|p| p[0] <= p[1]));
            let eps_max = node_local_max_strain(vol, &W, n_f);
            assert!(l.iter().all(|&e| e > 0.0 && e <= eps_max * (1.0 + 1e-12)));
            u.extend(l.iter().map(|&e| (e / eps_max).powf(W.m)));
        }
        u.sort_unstable_by(f64::total_cmp);
        let n = u.len() as f64;
        let ks = u
            .iter()
            .enumerate()
            .map(|(i, &x)| (x - i as f64 / n).abs().max(((i + 1) as f64 / n - x).abs()))
            .fold(0.0, f64::max);
        assert!(ks < 1.63 / n.sqrt(), "KS statistic {ks} over {n} flaws");
    }

    #[test]
    fn position_keys_are_distinct_and_monotone_along_an_axis() {
        let origin = Vector::<3>::zeros();
        let dx = 0.01;
        let mut keys = Vec::new();
        for i in 0..12 {
            for j in 0..12 {
                for l in 0..12 {
                    let x = Vector::<3>::new(i as f64, j as f64, l as f64) * dx;
                    keys.push(position_key(&x, &origin, 0.1 * dx));
                }
            }
        }
        let mut sorted = keys.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), keys.len(), "duplicate keys on a lattice");
        for a in 0..3 {
            let along: Vec<u64> = (0..200)
                .map(|s| {
                    let mut x = Vector::<3>::from_element(0.37);
                    x[a] = s as f64 * 0.013;
                    position_key(&x, &origin, 0.1 * dx)
                })
                .collect();
            assert!(
                along.windows(2).all(|p| p[0] < p[1]),
                "axis {a} not monotone"
            );
        }
        // 1-D and 2-D use more bits per axis and stay distinct.
        let o1 = Vector::<1>::zeros();
        let k1: Vec<u64> = (0..1000)
            .map(|i| position_key(&Vector::<1>::new(i as f64 * dx), &o1, 0.1 * dx))
            .collect();
        assert!(k1.windows(2).all(|p| p[0] < p[1]));
    }
}
