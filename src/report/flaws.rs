//! A damage run's Weibull flaws: the thresholds against the count law and the weakest flaws of the failed nodes.

use super::context::Ctx;
use super::run::Run;
use super::units::range;
use crate::snapshot::read_recorded;
use shatter_cases::spec::SeedingName;
use shatter_reports::{ChartSpec, Report, Scale, fmt_sig, histogram_with_expectation};
use shatter_validation::RunSummary;
use shatter_validation::record::snapshot as column;

/// `bins` logarithmic bins spanning [lo, hi] (0 < lo < hi), widened by 1e-9 at each
/// end so the extremes fall inside: their bins + 1 edges.
pub(super) fn log_bin_edges(lo: f64, hi: f64, bins: usize) -> Vec<f64> {
    let (a, b) = (lo * (1.0 - 1e-9), hi * (1.0 + 1e-9));
    (0..=bins)
        .map(|i| a * (b / a).powf(i as f64 / bins as f64))
        .collect()
}

/// How many of `values` fall in each bin of `edges` (the outermost bins take what
/// lies beyond them).
pub(super) fn bin_counts(values: &[f64], edges: &[f64]) -> Vec<f64> {
    let bins = edges.len() - 1;
    let mut counts = vec![0.0; bins];
    for &t in values {
        let i = edges.partition_point(|e| *e <= t).saturating_sub(1);
        counts[i.min(bins - 1)] += 1.0;
    }
    counts
}

pub(super) fn flaws(page: &mut Report, ctx: &mut Ctx, run: &Run, s: &RunSummary) {
    let Some(file) = &s.flaws else {
        return;
    };
    let table = match shatter_validation::read_flaws(run.dir.join(file)) {
        Ok(t) => t,
        Err(e) => {
            ctx.note_skip(page, format!("{}: {e}", run.label));
            return;
        }
    };
    let (node, thresholds) = (&table.node[..], &table.threshold[..]);
    let damage = s.case_spec.damage.as_ref();
    let k = damage.map(|d| d.weibull_k);
    let m = damage.map(|d| d.weibull_m);
    let volume = s.flaw_volume;
    if let (Some(k), Some(m), Some(v)) = (k, m, volume) {
        let (lo, hi) = range(thresholds);
        if lo > 0.0 && hi > lo {
            let edges = log_bin_edges(lo, hi, 24);
            let counts = bin_counts(thresholds, &edges);
            let law = |e: f64| k * v * e.powf(m);
            let expected: Vec<f64> = edges
                .windows(2)
                .enumerate()
                .map(|(i, w)| law(w[1]) - if i == 0 { 0.0 } else { law(w[0]) })
                .collect();
            let spec = ChartSpec::new(
                format!("{}: Weibull flaw activation thresholds", run.label),
                "activation threshold strain ε (–)",
                "flaws per bin",
            )
            .scales(Scale::Log, Scale::Log)
            .size(1000, 620);
            ctx.figure(
                page,
                spec.size,
                format!("{}_weibull_thresholds.png", run.label),
                format!(
                    "{}: histogram of the {} flaw thresholds (log bins) against the Weibull count \
                     law N(ε) = k V ε^m with k = {} m⁻³, m = {}, V = {} (the flaw volume \
                     recorded by the run): expected per bin N(ε_b) − N(ε_a).",
                    run.label,
                    thresholds.len(),
                    fmt_sig(k, 3),
                    fmt_sig(m, 3),
                    fmt_sig(v, 4)
                ),
                |p| histogram_with_expectation(p, &spec, &edges, &counts, &expected),
            );
        }
    }
    failed_node_thresholds(page, ctx, run, s, node, thresholds);
    let n_nodes = s.n_particles as usize;
    if n_nodes == 0 || thresholds.len() < n_nodes {
        return;
    }
    let mut per_node = vec![0usize; n_nodes];
    for &i in node {
        if let Some(c) = per_node.get_mut(i as usize) {
            *c += 1;
        }
    }
    let max_count = per_node.iter().copied().max().unwrap_or(0);
    let mut observed = vec![0.0; max_count + 1];
    for &c in &per_node {
        observed[c] += 1.0;
    }
    // Node-local seeding gives every node exactly flaws_per_node flaws; the Benz-Asphaug
    // sequence a zero-truncated Poisson count.
    let node_local = s
        .case_spec
        .damage
        .as_ref()
        .is_some_and(|d| d.seeding == SeedingName::NodeLocal);
    let mut expected = if node_local {
        let mut e = vec![0.0; max_count + 1];
        e[max_count] = n_nodes as f64;
        e
    } else {
        shatter_validation::flaws_per_node_expected(n_nodes, thresholds.len())
    };
    let len = observed.len().max(expected.len()).max(2);
    observed.resize(len, 0.0);
    expected.resize(len, 0.0);
    // Drop the far tail where fewer than 0.1 nodes are expected and none observed.
    let last = (1..len)
        .rev()
        .find(|&c| observed[c] > 0.0 || expected[c] >= 0.1)
        .unwrap_or(1);
    let len = (last + 2).min(len).max(2);
    observed.truncate(len);
    expected.truncate(len);
    // Counts c = 1, 2, …: one bin per count, centred on it (no node holds 0 flaws).
    let edges: Vec<f64> = (1..=len).map(|c| c as f64 - 0.5).collect();
    let spec = ChartSpec::new(
        format!("{}: flaws per node", run.label),
        "flaws held by a node c",
        "number of nodes",
    )
    .scales(Scale::Linear, Scale::Log)
    .size(1000, 620);
    let (obs, exp) = (observed[1..].to_vec(), expected[1..].to_vec());
    ctx.figure(
        page,
        spec.size,
        format!("{}_weibull_per_node.png", run.label),
        if node_local {
            format!(
                "{}: how many of the {n_nodes} nodes hold c flaws ({} flaws in all): node-local \
                 seeding draws exactly {max_count} per node from the node's own volume.",
                run.label,
                thresholds.len()
            )
        } else {
            format!(
                "{}: how many of the {n_nodes} nodes hold c flaws ({} flaws in all), against \
                 random assignment stopped when every node holds one (zero-truncated Poisson, \
                 weibull::flaws_per_node_expected).",
                run.label,
                thresholds.len()
            )
        },
        |p| histogram_with_expectation(p, &spec, &edges, &obs, &exp),
    );
}

/// The weakest flaw of each node that failed (D = 1 in the last snapshot) against
/// the weakest flaws of all flawed nodes, in log bins: damage grown from the flaws
/// fails the weak nodes first, so the failed nodes' histogram leans to the low
/// strains; failure blind to the flaws would follow the scaled histogram of all
/// nodes (the expectation drawn). The check `weibull.failed_nodes_weak_fraction`
/// gates the same data by the median.
pub(super) fn failed_node_thresholds(
    page: &mut Report,
    ctx: &mut Ctx,
    run: &Run,
    s: &RunSummary,
    node: &[f64],
    thresholds: &[f64],
) {
    let weakest = shatter_validation::weibull::weakest_flaw_per_node(node, thresholds);
    let Some(last) = s.snapshots.last() else {
        return;
    };
    let Ok(snap) = read_recorded(&run.dir, last) else {
        return;
    };
    let (Some(ids), Some(damage)) = (snap.column(column::ID), snap.column(column::DAMAGE)) else {
        return;
    };
    let failed = shatter_validation::weibull::weakest_flaws_of_failed(ids, damage, &weakest);
    let all: Vec<f64> = weakest.values().copied().collect();
    let (lo, hi) = range(&all);
    if failed.is_empty() || lo <= 0.0 || hi <= lo {
        return;
    }
    let edges = log_bin_edges(lo, hi, 20);
    let observed = bin_counts(&failed, &edges);
    let scale = failed.len() as f64 / all.len() as f64;
    let expected: Vec<f64> = bin_counts(&all, &edges).iter().map(|c| c * scale).collect();
    let spec = ChartSpec::new(
        format!("{}: weakest flaw of the failed nodes", run.label),
        "weakest activation threshold of a node ε (–)",
        "failed nodes per bin",
    )
    .scales(Scale::Log, Scale::Log)
    .size(1000, 620);
    ctx.figure(
        page,
        spec.size,
        format!("{}_failed_node_thresholds.png", run.label),
        format!(
            "{}: the weakest flaw of each of the {} nodes failed at the end (bars) against \
             the weakest flaws of all {} flawed nodes scaled to that number (what failure \
             blind to the flaws would give, the line): the failed nodes' excess at low \
             strains is the flaws at work.",
            run.label,
            failed.len(),
            all.len()
        ),
        |p| histogram_with_expectation(p, &spec, &edges, &observed, &expected),
    );
}
