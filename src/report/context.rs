//! The page being built: where figures go, which were skipped, and the first figure of each headline claim.

use shatter_reports::{Report, ReportError};
use std::path::{Path, PathBuf};

/// One PNG of the page.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Path inside the output folder.
    pub path: PathBuf,
    /// Size it was drawn at (width, height) in pixels.
    pub size: (u32, u32),
}

pub(super) struct Ctx {
    pub(super) out: PathBuf,
    pub(super) images: Vec<Figure>,
    pub(super) skipped: Vec<String>,
    /// The first figure drawn for each headline claim (its rank in
    /// [`headline_rank`]): caption, file, the section it was drawn in.
    pub(super) headlines: Vec<(usize, String, String, Option<String>)>,
}

/// The headline claims of the project, in the order the report leads with them, and
/// the figure file that shows each: fragment size against resolution beside
/// Grady-Kipp, the expanding tube's probes over the experiment, the Taylor rods
/// against Johnson & Cook (the length over a ladder, or one rod's outline), and error
/// against CPU time.
pub(super) fn headline_rank(file: &str) -> Option<usize> {
    if file.ends_with("_fragment_size_against_resolution.png") {
        Some(0)
    } else if file.ends_with("_visar_experiment.png") {
        Some(1)
    } else if file.starts_with("taylor")
        && (file.contains("final_length") || file.ends_with("_outline_against_johnson_cook.png"))
    {
        Some(2)
    } else if file.ends_with("_work_precision.png") {
        Some(3)
    } else {
        None
    }
}

impl Ctx {
    /// Adds the figure drawn by `draw` into `file`, or a note saying why it is missing.
    pub(super) fn figure(
        &mut self,
        page: &mut Report,
        size: (u32, u32),
        file: String,
        caption: String,
        draw: impl FnOnce(&Path) -> Result<(), ReportError>,
    ) {
        let path = self.out.join(&file);
        match draw(&path) {
            Ok(()) => {
                if let Some(rank) = headline_rank(&file) {
                    if !self.headlines.iter().any(|h| h.0 == rank) {
                        let section = page.last_section().map(String::from);
                        self.headlines
                            .push((rank, caption.clone(), file.clone(), section));
                    }
                }
                page.image(caption, file);
                self.images.push(Figure { path, size });
            }
            Err(e) => {
                let msg = format!("{file} not drawn: {e}");
                page.text(format!("(Figure not drawn: {e}.)"));
                self.skipped.push(msg);
            }
        }
    }

    pub(super) fn note_skip(&mut self, page: &mut Report, text: String) {
        page.text(text.clone());
        self.skipped.push(text);
    }
}
