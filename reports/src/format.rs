//! Number formatting shared by the HTML tables and the plot tick labels.

/// Formats `x` with `sig` significant digits (at least 1), trimming trailing
/// zeros after the decimal point.
///
/// Plain notation is used for magnitudes in `[1e-3, 1e5)`, scientific
/// notation (`1.235e-7`) outside it; `0` prints as `"0"`, and non-finite
/// values as `"NaN"`, `"inf"` or `"-inf"`.
///
/// ```
/// use shatter_reports::fmt_sig;
/// assert_eq!(fmt_sig(3.14159, 4), "3.142");
/// assert_eq!(fmt_sig(0.0, 4), "0");
/// assert_eq!(fmt_sig(1.5e-7, 4), "1.5e-7");
/// assert_eq!(fmt_sig(123456.0, 4), "1.235e5");
/// assert_eq!(fmt_sig(-0.012345, 4), "-0.01235");
/// assert_eq!(fmt_sig(12.0, 4), "12");
/// ```
pub fn fmt_sig(x: f64, sig: usize) -> String {
    if x.is_nan() {
        return "NaN".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return "0".into();
    }
    let sig = sig.max(1);
    let (mantissa, exp) = sci_parts(x, sig);
    if (-3..5).contains(&exp) {
        let decimals = (sig as i32 - 1 - exp).max(0) as usize;
        trim_zeros(&format!("{x:.decimals$}"))
    } else {
        format!("{mantissa}e{exp}")
    }
}

/// Splits `x` (finite, non-zero) into a trimmed mantissa string and a decimal
/// exponent, after rounding to `sig` significant digits.
pub(crate) fn sci_parts(x: f64, sig: usize) -> (String, i32) {
    let s = format!("{:.*e}", sig.max(1) - 1, x);
    let (m, e) = s
        .split_once('e')
        .expect("`{:e}` output always has an exponent");
    (
        trim_zeros(m),
        e.parse().expect("`{:e}` exponent is an integer"),
    )
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// Unicode superscript form of an integer, e.g. `-3` → `⁻³`.
pub(crate) fn superscript(n: i32) -> String {
    n.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            '0' => '⁰',
            '1' => '¹',
            '2' => '²',
            '3' => '³',
            '4' => '⁴',
            '5' => '⁵',
            '6' => '⁶',
            '7' => '⁷',
            '8' => '⁸',
            _ => '⁹',
        })
        .collect()
}

/// Replaces an ASCII hyphen-minus sign with the typographic minus (U+2212).
pub(crate) fn typographic_minus(s: String) -> String {
    match s.strip_prefix('-') {
        Some(rest) => format!("\u{2212}{rest}"),
        None => s,
    }
}

/// Tick label for a value that needs `sig` significant digits: plain for
/// magnitudes in `[1e-3, 1e4)`, otherwise `m×10ⁿ` (or `10ⁿ` when m = 1).
pub(crate) fn tick_label(v: f64, sig: usize) -> String {
    scientific_label(v, sig, |exp| {
        let decimals = (sig as i32 - 1 - exp).max(0) as usize;
        format!("{v:.decimals$}")
    })
}

/// Like [`tick_label`] with trailing zeros trimmed: `0.25`, `4`, `2.5×10⁻⁶`.
pub(crate) fn compact_label(v: f64, sig: usize) -> String {
    scientific_label(v, sig, |_| fmt_sig(v, sig))
}

/// `v` to `sig` significant digits: `plain(exponent)` for magnitudes in
/// `[1e-3, 1e4)`, otherwise `m×10ⁿ` (or `10ⁿ` when m = ±1), with typographic minus
/// signs.
fn scientific_label(v: f64, sig: usize, plain: impl FnOnce(i32) -> String) -> String {
    if v == 0.0 || !v.is_finite() {
        return fmt_sig(v, sig);
    }
    let (mantissa, exp) = sci_parts(v, sig);
    let s = if (-3..4).contains(&exp) {
        plain(exp)
    } else if mantissa == "1" {
        format!("10{}", superscript(exp))
    } else if mantissa == "-1" {
        format!("-10{}", superscript(exp))
    } else {
        format!("{mantissa}×10{}", superscript(exp))
    };
    typographic_minus(s)
}

/// `m×10ⁿ` (or `10ⁿ` when m = 1) for a value `m·10ⁿ`, m a small integer.
pub(crate) fn power_label(m: f64, n: i32) -> String {
    if m == 1.0 {
        format!("10{}", superscript(n))
    } else {
        format!("{m}×10{}", superscript(n))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmt_sig_cases() {
        assert_eq!(fmt_sig(0.0, 4), "0");
        assert_eq!(fmt_sig(-0.0, 4), "0");
        assert_eq!(fmt_sig(1.0, 4), "1");
        assert_eq!(fmt_sig(2.5, 4), "2.5");
        assert_eq!(fmt_sig(9999.5, 4), "10000");
        assert_eq!(fmt_sig(99999.0, 4), "1e5");
        assert_eq!(fmt_sig(12345.0, 4), "12345");
        assert_eq!(fmt_sig(0.001, 4), "0.001");
        assert_eq!(fmt_sig(0.00099999, 4), "0.001");
        assert_eq!(fmt_sig(0.000123456, 4), "1.235e-4");
        assert_eq!(fmt_sig(6.02214076e23, 4), "6.022e23");
        assert_eq!(fmt_sig(-2.0e-12, 4), "-2e-12");
        assert_eq!(fmt_sig(f64::NAN, 4), "NaN");
        assert_eq!(fmt_sig(f64::NEG_INFINITY, 4), "-inf");
        assert_eq!(fmt_sig(std::f64::consts::PI, 0), "3");
        assert_eq!(fmt_sig(f64::MIN_POSITIVE, 4), "2.225e-308");
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick_label(0.5, 1), "0.5");
        assert_eq!(tick_label(-0.25, 2), "\u{2212}0.25");
        assert_eq!(tick_label(1e-5, 1), "10⁻⁵");
        assert_eq!(tick_label(2.5e6, 2), "2.5×10⁶");
        assert_eq!(tick_label(1000.0, 1), "1000");
        assert_eq!(compact_label(0.25, 3), "0.25");
        assert_eq!(compact_label(4.0, 3), "4");
        assert_eq!(compact_label(-2.5e-6, 3), "\u{2212}2.5×10⁻⁶");
        assert_eq!(power_label(2.0, -3), "2×10⁻³");
    }
}
