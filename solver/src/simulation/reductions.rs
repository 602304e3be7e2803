//! Parallel passes and reductions over the particles in fixed chunks: the partition
//! does not depend on the thread count, so neither does any result.

use rayon::prelude::*;

/// Particles per work item of the integrator's passes and scans. Small enough that
/// the calling thread takes over most of a pass when the other worker is slow to
/// wake (BENCHMARKS.md has the measured thread scaling).
pub(crate) const PASS_CHUNK: usize = 512;

/// Particles per partial sum of `ordered_sum`: fixed, because the partition is part
/// of the result.
const SUM_CHUNK: usize = 2048;

/// Σ_i term(i) of each of N quantities over 0..n, summed in fixed chunks of SUM_CHUNK
/// and then over the chunks in order: the same additions at any thread count, so a
/// reported energy does not depend on it. Inline, so that `term` is inlined into the
/// loop of the caller's codegen unit.
#[inline]
pub(crate) fn ordered_sum<const N: usize>(
    n: usize,
    term: impl Fn(usize) -> [f64; N] + Sync,
) -> [f64; N] {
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

/// For each of N votes, the smallest finite `dt(i)[k]` and the first particle that has
/// it (None where no particle votes), over fixed chunks in parallel; the same choice
/// as a loop replacing its vote when strictly smaller. Inline, as `ordered_sum`.
#[inline]
pub(crate) fn first_smallest_each<const N: usize>(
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
