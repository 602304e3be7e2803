//! The check tables of a report: one row per check with its verdict, and the
//! summaries of a set of checks (the counts by kind, the verdict line).

use super::escape;
use crate::format::fmt_sig;
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// One verification/validation check: a computed `value` against a
/// `reference` with a `tolerance` (whose meaning, absolute or relative, is the
/// caller's; it is displayed as given), and whether it `passed`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckRow {
    /// Test case, e.g. "taylor_bar".
    pub case: String,
    /// Quantity checked, ideally with its unit, e.g. "final length (mm)".
    pub name: String,
    /// "gate" (against a reference), "bound" (a stability or sanity limit) or
    /// "report" (a figure without a verdict).
    #[serde(default = "gate")]
    pub kind: String,
    /// Computed value.
    pub value: f64,
    /// Reference (analytic or experimental) value.
    pub reference: f64,
    /// Tolerance, as used by the check.
    pub tolerance: f64,
    /// Verdict.
    pub passed: bool,
    /// Remark shown in the table (source of the reference, units, meaning of
    /// the tolerance); may be empty.
    #[serde(default)]
    pub note: String,
    /// Why the tolerance is what it is (a gate's is shown in its own column); may
    /// be empty.
    #[serde(default)]
    pub reason: String,
}

fn gate() -> String {
    "gate".into()
}

/// Appends the table of `rows` titled `title` to `h`, under its verdict line.
pub(super) fn write_check_table(h: &mut String, title: &str, rows: &[CheckRow]) {
    let e = escape;
    if !title.is_empty() {
        let _ = writeln!(h, "<h3>{}</h3>", e(title));
    }
    let refs: Vec<&CheckRow> = rows.iter().collect();
    h.push_str(&summary_verdict(&refs, ""));
    let with_reason = rows
        .iter()
        .any(|r| r.kind == "gate" || !r.reason.is_empty());
    h.push_str(
        "<table class=\"checks\">\n<thead><tr><th scope=\"col\">Case</th>\
             <th scope=\"col\">Check</th><th scope=\"col\">Kind</th><th scope=\"col\">Value</th>\
             <th scope=\"col\">Reference</th><th scope=\"col\">Tolerance</th>\
             <th scope=\"col\">Result</th>",
    );
    if with_reason {
        h.push_str("<th scope=\"col\">Reason for the tolerance</th>");
    }
    h.push_str("<th scope=\"col\">Note</th></tr></thead>\n<tbody>\n");
    for r in rows {
        let (class, verdict) = if r.kind == "report" {
            ("report", "REPORTED")
        } else if r.passed {
            ("pass", "PASS")
        } else {
            ("fail", "FAIL")
        };
        let _ = write!(
            h,
            "<tr class=\"{class}\"><td>{}</td><td>{}</td><td>{}</td><td class=\"num\">{}</td>\
                 <td class=\"num\">{}</td><td class=\"num\">{}</td>\
                 <td class=\"verdict\">{verdict}</td>",
            e(&r.case),
            e(&r.name),
            e(&r.kind),
            e(&fmt_sig(r.value, 4)),
            e(&fmt_sig(r.reference, 4)),
            e(&fmt_sig(r.tolerance, 4)),
        );
        if with_reason {
            // A gate without a reason says so rather than leaving a blank.
            let reason = if r.reason.is_empty() && r.kind == "gate" {
                "none recorded"
            } else {
                &r.reason
            };
            let _ = write!(h, "<td class=\"reason\">{}</td>", e(reason));
        }
        let _ = writeln!(h, "<td class=\"note\">{}</td></tr>", e(&r.note));
    }
    h.push_str("</tbody>\n</table>\n");
}

/// "N gates passed (F failed), M bounds held (B broken), K figures reported".
pub(super) fn kinds_line(rows: &[&CheckRow]) -> String {
    let count = |kind: &str, passed: bool| {
        rows.iter()
            .filter(|r| r.kind == kind && (kind == "report" || r.passed == passed))
            .count()
    };
    let mut line = format!("{} gates passed", count("gate", true));
    let gates_failed = count("gate", false);
    if gates_failed > 0 {
        let _ = write!(line, " ({gates_failed} failed)");
    }
    let _ = write!(line, ", {} bounds held", count("bound", true));
    let bounds_broken = count("bound", false);
    if bounds_broken > 0 {
        let _ = write!(line, " ({bounds_broken} broken)");
    }
    let _ = write!(line, ", {} figures reported", count("report", true));
    format!("<p class=\"kinds\">{}</p>\n", escape(&line))
}

/// The verdict line of `rows`: all passed, or how many failed and which, after
/// `prefix` when it is not empty.
pub(super) fn summary_verdict(rows: &[&CheckRow], prefix: &str) -> String {
    let total = rows.len();
    let failed: Vec<&&CheckRow> = rows.iter().filter(|r| !r.passed).collect();
    let lead = if prefix.is_empty() {
        String::new()
    } else {
        format!("{prefix}: ")
    };
    if total == 0 {
        return format!("<p class=\"summary pass\">{}no checks</p>\n", escape(&lead));
    }
    if failed.is_empty() {
        return format!(
            "<p class=\"summary pass\">{}{total} of {total} passed</p>\n",
            escape(&lead)
        );
    }
    let mut names: Vec<String> = failed
        .iter()
        .take(8)
        .map(|r| escape(&format!("{} / {}", r.case, r.name)))
        .collect();
    if failed.len() > 8 {
        names.push(format!("and {} more", failed.len() - 8));
    }
    format!(
        "<p class=\"summary fail\">{}{} of {total} passed, {} FAILED: {}</p>\n",
        escape(&lead),
        total - failed.len(),
        failed.len(),
        names.join("; ")
    )
}
