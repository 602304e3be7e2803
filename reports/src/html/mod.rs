//! A self-contained HTML report: one file, inline CSS, no scripts, no external
//! assets. Images are referenced by a path relative to the HTML file (put the
//! PNGs in the same folder).
//!
//! ```
//! use shatter_reports::{CheckRow, Report};
//! let mut r = Report::new("Verification report");
//! r.provenance("commit", "abc1234")
//!     .section("Elastic wave")
//!     .text("Longitudinal wave in a bar; speed compared with √(E/ρ).")
//!     .check_table("Checks", &[CheckRow {
//!         case: "bar".into(), name: "wave speed (m/s)".into(),
//!         kind: "gate".into(), value: 5120.3, reference: 5100.0, tolerance: 0.02,
//!         passed: true, note: "relative tolerance".into(),
//!         reason: "measured error 0.4 % at 100 nodes, first order".into(),
//!     }])
//!     .image("Velocity at t = 20 µs", "bar_velocity.png");
//! let html = r.to_html();
//! assert!(html.contains("bar_velocity.png"));
//! ```

use std::fmt::Write as _;
use std::path::Path;

use crate::ReportError;

mod checks;

pub use checks::CheckRow;
use checks::{kinds_line, summary_verdict};

#[derive(Debug, Clone)]
enum Block {
    Section(String),
    Text(String),
    Image {
        caption: String,
        path: String,
        /// The title of the section the figure comes from, linked under it.
        link: Option<String>,
    },
    Table {
        title: String,
        headers: Vec<String>,
        rows: Vec<Vec<String>>,
    },
    Checks {
        title: String,
        rows: Vec<CheckRow>,
    },
}

/// Builder of an HTML report; blocks appear in the order they are added.
#[derive(Debug, Clone)]
pub struct Report {
    title: String,
    provenance: Vec<(String, String)>,
    blocks: Vec<Block>,
}

/// Escapes `&`, `<`, `>`, `"` and `'` for HTML text and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

const CSS: &str = "\
*{box-sizing:border-box}
body{margin:0;background:#fff;color:#1b1b1b;font:16px/1.55 system-ui,-apple-system,'Segoe UI',Roboto,'Helvetica Neue',Arial,'DejaVu Sans',sans-serif}
main{max-width:1100px;margin:0 auto;padding:2rem 1.5rem 4rem}
h1{font-size:1.9rem;margin:0 0 .8rem;line-height:1.25}
h2{font-size:1.4rem;margin:2.6rem 0 .8rem;padding-bottom:.2rem;border-bottom:1px solid #d8d8d8}
h3{font-size:1.1rem;margin:1.6rem 0 .4rem}
p{margin:.5rem 0;max-width:75ch}
nav ol{margin:.3rem 0 0;padding-left:1.6rem}
a{color:#1f5fa8}
table{border-collapse:collapse;margin:.4rem 0 1.2rem;font-size:.95rem}
th,td{border:1px solid #d0d4da;padding:.28rem .65rem;text-align:left;vertical-align:top}
thead th{background:#eef1f5;font-weight:600}
td.num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}
tr.pass td{background:#f0f9f0}
tr.fail td{background:#fdeeee}
td.verdict{font-weight:700;text-align:center}
td.note{font-size:.85rem;color:#333;min-width:24ch}
td.reason{font-size:.85rem;color:#1b1b1b;min-width:28ch}
tr.pass td.verdict{color:#1b6e20}
tr.fail td.verdict{color:#fff;background:#c62828}
tr.report td{background:#f4f6fa}
tr.report td.verdict{color:#455a80}
.kinds{margin:0 0 .6rem;color:#333}
.summary{display:inline-block;margin:.3rem 0 .6rem;padding:.35rem .8rem;border-radius:4px;font-weight:600}
.summary.pass{background:#e2f3e3;color:#1b5e20}
.summary.fail{background:#fbe0e0;color:#8e1b1b}
table.provenance th{background:#f6f7f9;font-weight:600;white-space:nowrap}
table.provenance td{font-family:ui-monospace,'DejaVu Sans Mono',Menlo,Consolas,monospace;font-size:.9rem;word-break:break-all}
figure{margin:1.6rem 0}
figure img{display:block;max-width:100%;height:auto;border:1px solid #e2e2e2}
figcaption{margin-top:.35rem;color:#404040;font-size:.95rem;max-width:75ch}
footer{margin-top:3rem;color:#777;font-size:.85rem}
@media print{main{max-width:none;padding:0}h2{break-after:avoid}figure,table{break-inside:avoid}}
";

fn is_number(s: &str) -> bool {
    let t = s.trim();
    !t.is_empty() && (t.parse::<f64>().is_ok() || t.trim_end_matches('%').parse::<f64>().is_ok())
}

impl Report {
    /// An empty report with a page title.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            provenance: Vec::new(),
            blocks: Vec::new(),
        }
    }

    /// Adds a provenance entry (commit, date, command line, machine, …),
    /// shown in a table under the title.
    pub fn provenance(&mut self, key: impl Into<String>, value: impl Into<String>) -> &mut Self {
        self.provenance.push((key.into(), value.into()));
        self
    }

    /// Starts a section (a level-2 heading, listed in the contents).
    pub fn section(&mut self, title: impl Into<String>) -> &mut Self {
        self.blocks.push(Block::Section(title.into()));
        self
    }

    /// Adds text; blank lines separate paragraphs. The text is escaped.
    pub fn text(&mut self, paragraph: impl Into<String>) -> &mut Self {
        self.blocks.push(Block::Text(paragraph.into()));
        self
    }

    /// Adds a numbered figure. `relative_path` is relative to the HTML file.
    pub fn image(
        &mut self,
        caption: impl Into<String>,
        relative_path: impl Into<String>,
    ) -> &mut Self {
        self.blocks.push(Block::Image {
            caption: caption.into(),
            path: relative_path.into(),
            link: None,
        });
        self
    }

    /// The title of the last section started, if any.
    pub fn last_section(&self) -> Option<&str> {
        self.blocks.iter().rev().find_map(|b| match b {
            Block::Section(t) => Some(t.as_str()),
            _ => None,
        })
    }

    /// Puts a section at the very front of the page, before everything added so far:
    /// `title`, the paragraph `text`, and `figures` as (caption, relative path, title
    /// of the section the figure is discussed in, linked under its caption). Being
    /// the page's first section it is drawn right under the verdict, before the
    /// provenance and the contents: the first screen shows the answers.
    pub fn lead_with(
        &mut self,
        title: impl Into<String>,
        text: impl Into<String>,
        figures: Vec<(String, String, Option<String>)>,
    ) -> &mut Self {
        let mut lead = vec![Block::Section(title.into()), Block::Text(text.into())];
        lead.extend(
            figures
                .into_iter()
                .map(|(caption, path, link)| Block::Image {
                    caption,
                    path,
                    link,
                }),
        );
        self.blocks.splice(0..0, lead);
        self
    }

    /// Adds a table of preformatted cells (use [`crate::fmt_sig`] for numbers);
    /// cells that parse as numbers are right-aligned.
    pub fn table<H, C, R>(
        &mut self,
        title: impl Into<String>,
        headers: &[H],
        rows: &[R],
    ) -> &mut Self
    where
        H: AsRef<str>,
        C: AsRef<str>,
        R: AsRef<[C]>,
    {
        self.blocks.push(Block::Table {
            title: title.into(),
            headers: headers.iter().map(|h| h.as_ref().to_string()).collect(),
            rows: rows
                .iter()
                .map(|r| r.as_ref().iter().map(|c| c.as_ref().to_string()).collect())
                .collect(),
        });
        self
    }

    /// Adds a table of checks with pass/fail colouring and a summary line
    /// (count, and the names of failed checks). Numbers get 4 significant
    /// digits. A table with a gate or a row with a reason has a Reason column.
    /// The page also opens with a summary over all check tables.
    pub fn check_table(&mut self, title: impl Into<String>, rows: &[CheckRow]) -> &mut Self {
        self.blocks.push(Block::Checks {
            title: title.into(),
            rows: rows.to_vec(),
        });
        self
    }

    /// The complete HTML page.
    pub fn to_html(&self) -> String {
        let mut h = String::new();
        let e = escape;
        let _ = write!(
            h,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <meta name=\"generator\" content=\"shatter-reports\">\n\
             <title>{}</title>\n<style>\n{CSS}</style>\n</head>\n<body>\n<main>\n<h1>{}</h1>\n",
            e(&self.title),
            e(&self.title)
        );

        let all: Vec<&CheckRow> = self
            .blocks
            .iter()
            .filter_map(|b| match b {
                Block::Checks { rows, .. } => Some(rows.iter()),
                _ => None,
            })
            .flatten()
            .collect();
        if !all.is_empty() {
            h.push_str(&kinds_line(&all));
            h.push_str(&summary_verdict(&all, "All checks of this report"));
        }

        // The page's first section (its verdict and check tables, when it opens
        // with them) comes right under the summary, before the provenance and the
        // contents, so the first screen shows the checks.
        let lead = match self.blocks.first() {
            Some(Block::Section(_)) => self.blocks[1..]
                .iter()
                .position(|b| matches!(b, Block::Section(_)))
                .map_or(self.blocks.len(), |k| k + 1),
            _ => 0,
        };
        let (mut sec, mut fig) = (0, 0);
        for b in &self.blocks[..lead] {
            self.render_block(&mut h, b, &mut sec, &mut fig);
        }

        if !self.provenance.is_empty() {
            h.push_str("<table class=\"provenance\">\n<tbody>\n");
            for (k, v) in &self.provenance {
                let _ = writeln!(
                    h,
                    "<tr><th scope=\"row\">{}</th><td>{}</td></tr>",
                    e(k),
                    e(v)
                );
            }
            h.push_str("</tbody>\n</table>\n");
        }

        let sections: Vec<&String> = self
            .blocks
            .iter()
            .filter_map(|b| match b {
                Block::Section(t) => Some(t),
                _ => None,
            })
            .collect();
        if sections.len() >= 2 {
            h.push_str("<nav>\n<h3>Contents</h3>\n<ol>\n");
            for (i, t) in sections.iter().enumerate() {
                let _ = writeln!(h, "<li><a href=\"#sec-{}\">{}</a></li>", i + 1, e(t));
            }
            h.push_str("</ol>\n</nav>\n");
        }

        for b in &self.blocks[lead..] {
            self.render_block(&mut h, b, &mut sec, &mut fig);
        }

        if !all.is_empty() {
            // Machine-readable copy of every check. `<`, `>` and `&` are
            // escaped as JSON unicode escapes so the text cannot end the
            // script element.
            let json = serde_json::to_string(&all)
                .unwrap_or_else(|_| "[]".into())
                .replace('<', "\\u003c")
                .replace('>', "\\u003e")
                .replace('&', "\\u0026");
            let _ = writeln!(
                h,
                "<script type=\"application/json\" id=\"shatter-checks\">{json}</script>"
            );
        }
        h.push_str("<footer>Generated by shatter-reports.</footer>\n</main>\n</body>\n</html>\n");
        h
    }

    /// Appends block `b` to `h`, numbering sections and figures as it goes.
    fn render_block(&self, h: &mut String, b: &Block, sec: &mut usize, fig: &mut usize) {
        let e = escape;
        match b {
            Block::Section(t) => {
                *sec += 1;
                let _ = writeln!(h, "<h2 id=\"sec-{sec}\">{}</h2>", e(t));
            }
            Block::Text(t) => {
                for p in t.split("\n\n").map(str::trim).filter(|p| !p.is_empty()) {
                    let _ = writeln!(h, "<p>{}</p>", e(p));
                }
            }
            Block::Image {
                caption,
                path,
                link,
            } => {
                *fig += 1;
                // The linked section's number: sections are numbered in page order.
                let target = link.as_ref().and_then(|t| {
                    self.blocks
                        .iter()
                        .filter(|b| matches!(b, Block::Section(_)))
                        .position(|b| matches!(b, Block::Section(s) if s == t))
                        .map(|k| (k + 1, t))
                });
                let more = target.map_or(String::new(), |(k, t)| {
                    format!(" <a href=\"#sec-{k}\">More in “{}”.</a>", e(t))
                });
                let _ = writeln!(
                    h,
                    "<figure id=\"fig-{fig}\">\n<img src=\"{}\" alt=\"{}\" loading=\"lazy\">\n\
                         <figcaption><strong>Figure {fig}.</strong> {}{more}</figcaption>\n</figure>",
                    e(path),
                    e(caption),
                    e(caption)
                );
            }
            Block::Table {
                title,
                headers,
                rows,
            } => {
                if !title.is_empty() {
                    let _ = writeln!(h, "<h3>{}</h3>", e(title));
                }
                h.push_str("<table>\n");
                if !headers.is_empty() {
                    h.push_str("<thead><tr>");
                    for c in headers {
                        let _ = write!(h, "<th scope=\"col\">{}</th>", e(c));
                    }
                    h.push_str("</tr></thead>\n");
                }
                h.push_str("<tbody>\n");
                for r in rows {
                    h.push_str("<tr>");
                    for c in r {
                        let class = if is_number(c) { " class=\"num\"" } else { "" };
                        let _ = write!(h, "<td{class}>{}</td>", e(c));
                    }
                    h.push_str("</tr>\n");
                }
                h.push_str("</tbody>\n</table>\n");
            }
            Block::Checks { title, rows } => {
                checks::write_check_table(h, title, rows);
            }
        }
    }

    /// Writes the page to `path` (parent folders are created).
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), ReportError> {
        let path = path.as_ref();
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| ReportError::io(parent, e))?;
        }
        std::fs::write(path, self.to_html()).map_err(|e| ReportError::io(path, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_everything() {
        assert_eq!(
            escape("<a href=\"x\">&'"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;"
        );
    }

    #[test]
    fn json_cannot_close_the_script() {
        let mut r = Report::new("t");
        r.check_table(
            "c",
            &[CheckRow {
                case: "</script><b>".into(),
                name: "n".into(),
                kind: "gate".into(),
                value: f64::NAN,
                reference: 1.0,
                tolerance: 0.1,
                passed: false,
                note: String::new(),
                reason: String::new(),
            }],
        );
        let html = r.to_html();
        assert!(!html.contains("</script><b>"));
        assert!(html.contains("0 of 1 passed, 1 FAILED"));
        assert!(html.contains("NaN"));
    }

    /// The lead section goes in front of everything added before it, above the
    /// provenance, and its figures link to the sections they came from.
    #[test]
    fn the_lead_section_comes_first_and_links_to_its_sources() {
        let mut r = Report::new("t");
        r.provenance("commit", "abc");
        r.section("Checks");
        r.text("the tables");
        r.section("Run rod");
        r.image("fragments", "rod.png");
        r.lead_with(
            "Headline results",
            "answers first",
            vec![("fragments".into(), "rod.png".into(), Some("Run rod".into()))],
        );
        let html = r.to_html();
        let at = |s: &str| html.find(s).unwrap_or_else(|| panic!("{s} missing"));
        let provenance = at("<table class=\"provenance\">");
        assert!(at("<h2 id=\"sec-1\">Headline results</h2>") < provenance);
        assert!(provenance < at(">Checks<"));
        assert_eq!(r.last_section(), Some("Run rod"));
        // Sections: 1 Headline results, 2 Checks, 3 Run rod.
        assert!(html.contains("<a href=\"#sec-3\">More in “Run rod”.</a>"));
        assert!(html.contains("<h2 id=\"sec-3\">Run rod</h2>"));
    }
}
