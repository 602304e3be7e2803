//! Tensile clumping of a stretched bar: the smallest pair distance over time and the
//! nearest-neighbour distances at the end.

use super::{AcceptanceError, Record, Verification};
use crate::check::Check;
use crate::record::{history, read_csv_snapshot, snapshot};
use serde::Deserialize;
use std::path::Path;

/// The `[validation]` keys of `kind = "clumping"`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// Smallest pair distance over the spacing below which the particles clump.
    #[serde(default = "clumping_threshold")]
    pub clumping_threshold: f64,
    /// Bound on the energy budget's relative error.
    pub energy_tolerance: Option<f64>,
}

fn clumping_threshold() -> f64 {
    0.5
}

/// Tensile clumping of a run: the smallest pair distance over time and the
/// nearest-neighbour distances at the end, in units of the initial spacing.
#[derive(Clone, Debug, PartialEq)]
pub struct Clumping {
    /// min over the history of min_pair_distance / spacing.
    pub min_over_time: f64,
    /// Time (s) of that minimum.
    pub time_of_min: f64,
    /// Histogram of each particle's nearest-neighbour distance / spacing in the last
    /// snapshot: `(lower edge, count)` for bins of width `HISTOGRAM_BIN`, the last
    /// bin holding everything from its edge up (including particles with no
    /// neighbour within 2 spacings).
    pub histogram: Vec<(f64, usize)>,
    /// Fraction of the particles whose nearest neighbour is closer than half the
    /// spacing at the end.
    pub fraction_below_half: f64,
}

/// Width of a [`Clumping::histogram`] bin, in units of the spacing.
pub const HISTOGRAM_BIN: f64 = 0.1;
/// Bins of [`Clumping::histogram`]: [0, 0.1), ..., [1.9, 2.0), [2.0, ∞).
pub const HISTOGRAM_BINS: usize = 21;

/// Nearest-neighbour distance of each point (∞ if none within `reach`), by a cell
/// grid of size `reach`.
pub fn nearest_neighbour_distances(x: &[f64], y: &[f64], reach: f64) -> Vec<f64> {
    use std::collections::HashMap;
    let cell = |i: usize| ((x[i] / reach).floor() as i64, (y[i] / reach).floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for i in 0..x.len() {
        grid.entry(cell(i)).or_default().push(i);
    }
    (0..x.len())
        .map(|i| {
            let (cx, cy) = cell(i);
            let mut best = f64::INFINITY;
            for dx in -1..=1 {
                for dy in -1..=1 {
                    for &j in grid.get(&(cx + dx, cy + dy)).into_iter().flatten() {
                        if j != i {
                            let d = (x[i] - x[j]).hypot(y[i] - y[j]);
                            if d <= reach {
                                best = best.min(d);
                            }
                        }
                    }
                }
            }
            best
        })
        .collect()
}

/// The clumping record of the run in `run_dir`.
pub fn clumping_analysis(run_dir: &Path) -> Result<Clumping, AcceptanceError> {
    let rec = Record::open(run_dir, &read_csv_snapshot)?;
    clumping_stats(&rec)
}

fn clumping_stats(rec: &Record) -> Result<Clumping, AcceptanceError> {
    let spacing = rec.spacing();
    let h = rec.history()?;
    let t = rec.column(&h, history::TIME)?;
    let d = rec.column(&h, history::MIN_PAIR_DISTANCE)?;
    let (mut min_over_time, mut time_of_min) = (f64::INFINITY, f64::NAN);
    for (&ti, &di) in t.iter().zip(d) {
        // A NaN distance is the worst case, not one to skip.
        if di.is_nan() || di / spacing < min_over_time {
            min_over_time = if di.is_nan() { f64::NAN } else { di / spacing };
            time_of_min = ti;
            if di.is_nan() {
                break;
            }
        }
    }
    let (_, snap) = rec.snapshot(0)?;
    let x = rec.column(&snap, snapshot::X)?;
    let zeros = vec![0.0; x.len()];
    let y = snap.column(snapshot::Y).unwrap_or(&zeros);
    let nn = nearest_neighbour_distances(x, y, 2.0 * spacing);
    let mut counts = vec![0usize; HISTOGRAM_BINS];
    for &r in &nn {
        let k = ((r / spacing) / HISTOGRAM_BIN) as usize;
        counts[k.min(HISTOGRAM_BINS - 1)] += 1;
    }
    let below = nn.iter().filter(|&&r| r < 0.5 * spacing).count();
    Ok(Clumping {
        min_over_time,
        time_of_min,
        histogram: counts
            .into_iter()
            .enumerate()
            .map(|(k, c)| (k as f64 * HISTOGRAM_BIN, c))
            .collect(),
        fraction_below_half: below as f64 / nn.len().max(1) as f64,
    })
}

impl Verification for Params {
    fn checks(&self, rec: &Record) -> Result<Vec<Check>, AcceptanceError> {
        let c = clumping_stats(rec)?;
        let threshold = self.clumping_threshold;
        let histogram: Vec<String> = c
            .histogram
            .iter()
            .map(|(lo, n)| format!("{lo:.1}:{n}"))
            .collect();
        Ok(vec![
        Check::at_least("clumping.min_pair_distance_over_spacing", c.min_over_time, threshold)
            .bound()
            .with_note(format!(
                "smallest pair distance / initial spacing over the run (at t = {:.4e} s); below {threshold} flags tensile clumping",
                c.time_of_min
            )),
        Check::at_most("clumping.fraction_nearest_below_half_spacing", c.fraction_below_half, 0.01)
            .bound()
            .with_note(format!(
                "particles whose nearest neighbour at the end is closer than half the spacing; histogram of nearest distance / spacing (lower edge:count) {}",
                histogram.join(" ")
            )),
    ])
    }

    fn energy_tolerance(&self) -> Option<f64> {
        self.energy_tolerance
    }
}
