//! Tick positions and labels of linear and logarithmic axes, and the map of a value
//! to its plotted coordinate.

use crate::format::{power_label, superscript, tick_label, typographic_minus};

pub(crate) fn to_plot(log: bool, v: f64) -> f64 {
    if log { v.log10() } else { v }
}

pub(crate) fn plot_value(log: bool, v: f64) -> Option<f64> {
    if !v.is_finite() || (log && v <= 0.0) {
        None
    } else {
        Some(to_plot(log, v))
    }
}

pub(crate) type Ticks = (Vec<f64>, Vec<f64>, Vec<(f64, String)>);

/// "Nice" linear ticks (1, 2, 2.5, 5 × 10ⁿ steps), about `target` of them.
pub(crate) fn linear_ticks(lo: f64, hi: f64, target: f64) -> Ticks {
    let raw = (hi - lo) / target;
    let e = raw.log10().floor();
    let mag = 10f64.powf(e);
    let f = raw / mag;
    let (m, extra) = if f < 1.5 {
        (1.0, 0)
    } else if f < 2.25 {
        (2.0, 0)
    } else if f < 3.5 {
        (2.5, 1)
    } else if f < 7.5 {
        (5.0, 0)
    } else {
        (10.0, 0)
    };
    let step = m * mag;
    let e_step = step.log10().floor() as i32;
    let k0 = (lo / step - 1e-9).ceil() as i64;
    let k1 = (hi / step + 1e-9).floor() as i64;
    let major: Vec<f64> = (k0..=k1).map(|k| k as f64 * step).collect();
    let minor_step = if m == 2.0 { step / 4.0 } else { step / 5.0 };
    let j0 = (lo / minor_step).ceil() as i64;
    let j1 = (hi / minor_step).floor() as i64;
    let minor: Vec<f64> = (j0..=j1).map(|j| j as f64 * minor_step).collect();

    let max_abs = major.iter().fold(0f64, |a, v| a.max(v.abs()));
    let e_max = if max_abs > 0.0 {
        max_abs.log10().floor() as i32
    } else {
        0
    };
    let plain = (-3..4).contains(&e_max) && e_step >= -5;
    let labels = major
        .iter()
        .map(|&v| {
            let text = if v.abs() < step * 1e-6 {
                "0".to_string()
            } else if plain {
                let decimals = (extra - e_step).max(0) as usize;
                typographic_minus(format!("{v:.decimals$}"))
            } else {
                // One exponent for the whole axis, fixed decimals: 0.25×10⁹ …
                let decimals = (e_max - e_step + extra).max(0) as usize;
                let m = v / 10f64.powi(e_max);
                typographic_minus(format!("{m:.decimals$}×10{}", superscript(e_max)))
            };
            (v, text)
        })
        .collect();
    (major, minor, labels)
}

/// Ticks of a log axis, `lo`/`hi` being base-10 logarithms.
pub(crate) fn log_ticks(lo: f64, hi: f64) -> Ticks {
    let kmin = (lo - 1e-9).ceil() as i64;
    let kmax = (hi + 1e-9).floor() as i64;
    let n = kmax - kmin + 1;
    let inside = |p: f64| p >= lo - 1e-9 && p <= hi + 1e-9;
    if n >= 3 {
        let stride = ((n as f64) / 8.0).ceil().max(1.0) as i64;
        let major: Vec<f64> = (kmin..=kmax)
            .filter(|k| k.rem_euclid(stride) == 0)
            .map(|k| k as f64)
            .collect();
        let minor: Vec<f64> = if stride == 1 {
            (lo.floor() as i64..=hi.ceil() as i64)
                .flat_map(|k| (2..=9).map(move |m| k as f64 + (m as f64).log10()))
                .filter(|&p| inside(p))
                .collect()
        } else {
            (kmin..=kmax)
                .filter(|k| k.rem_euclid(stride) != 0)
                .map(|k| k as f64)
                .collect()
        };
        let labels = major
            .iter()
            .map(|&p| (p, format!("10{}", superscript(p as i32))))
            .collect();
        return (major, minor, labels);
    }
    let candidates = |mults: &'static [f64]| {
        (lo.floor() as i64..=hi.ceil() as i64)
            .flat_map(move |k| mults.iter().map(move |m| (k, *m)))
            .filter(|&(k, m)| inside(k as f64 + m.log10()))
            .collect::<Vec<_>>()
    };
    let nice = candidates(&[1.0, 2.0, 5.0]);
    if nice.len() >= 2 {
        let major: Vec<f64> = nice.iter().map(|&(k, m)| k as f64 + m.log10()).collect();
        // Plain numbers between 0.01 and 1000, otherwise m×10ⁿ throughout.
        let plain = nice.iter().all(|&(k, _)| (-2..3).contains(&k));
        let labels = nice
            .iter()
            .map(|&(k, m)| {
                let text = if plain {
                    tick_label(m * 10f64.powi(k as i32), 1)
                } else {
                    power_label(m, k as i32)
                };
                (k as f64 + m.log10(), text)
            })
            .collect();
        let minor = candidates(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0])
            .iter()
            .map(|&(k, m)| k as f64 + m.log10())
            .collect();
        return (major, minor, labels);
    }
    // Less than a factor 2.5: linear ticks in data space.
    let (a, b) = (10f64.powf(lo), 10f64.powf(hi));
    let (maj, _, lab) = linear_ticks(a, b, 4.0);
    let major = maj
        .iter()
        .filter(|v| **v > 0.0)
        .map(|v| v.log10())
        .collect();
    let labels = lab
        .into_iter()
        .filter(|(v, _)| *v > 0.0)
        .map(|(v, s)| (v.log10(), s))
        .collect();
    (major, Vec::new(), labels)
}
