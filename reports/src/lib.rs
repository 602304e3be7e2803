//! PNG plots and the self-contained HTML report of shatter runs.
//!
//! This crate computes no physics: every function renders data it is handed as
//! plain slices and small structs, so it depends on neither the solver nor the
//! validation crates.
//!
//! * [`field_map`]: particle pseudocolour maps with a colour bar
//!   ([`render_field_map`]).
//! * [`charts`]: line charts, cumulative fragment-mass curves, histograms with
//!   an expectation, convergence plots and work-precision diagrams.
//! * [`html`]: a dependency-free HTML report ([`Report`]) that references the
//!   PNGs by relative path.
//!
//! Every plot function writes one PNG to the path it is given (parent folders
//! are created), returns [`ReportError`] naming that file on failure and never
//! panics on empty or non-finite input. Fonts are embedded (DejaVu Sans), so
//! rendering needs no system fonts.

pub mod charts;
pub mod field_map;
mod format;
pub mod html;
mod style;
mod ticks;

use std::path::{Path, PathBuf};

pub use charts::{
    ChartSpec, LegendPosition, Scale, Series, SeriesStyle, convergence_plot,
    histogram_with_expectation, line_chart, loglog_cumulative_mass, work_precision,
};
pub use field_map::{Colormap, FieldMap, LengthUnit, render_field_map};
pub use format::fmt_sig;
pub use html::{CheckRow, Report, escape};

/// What a written PNG holds: its size and how much of it is not background.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PngStats {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Pixels whose colour differs from the top-left pixel (the background).
    pub non_background: u64,
}

/// Decodes the PNG at `path` and counts its non-background pixels, so a test can
/// tell a drawn figure from a blank or truncated file without golden images.
pub fn png_stats(path: impl AsRef<Path>) -> Result<PngStats, ReportError> {
    let path = path.as_ref();
    let img = image::open(path)
        .map_err(|e| ReportError::invalid(path, format!("not a readable PNG: {e}")))?
        .to_rgb8();
    let background = *img.get_pixel(0, 0);
    Ok(PngStats {
        width: img.width(),
        height: img.height(),
        non_background: img.pixels().filter(|p| **p != background).count() as u64,
    })
}

/// Default figure size in pixels (width, height).
pub const DEFAULT_SIZE: (u32, u32) = (1000, 800);

/// Why a plot or report could not be written. Every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Nothing drawable was given (empty slices, or only non-finite values /
    /// non-positive values on a log axis).
    #[error("{}: nothing to plot: {what}", path.display())]
    EmptyData {
        /// The file that was to be written.
        path: PathBuf,
        /// Which input was empty.
        what: String,
    },
    /// Inputs are inconsistent (mismatched lengths, bad range, wrong extension…).
    #[error("{}: invalid input: {reason}", path.display())]
    InvalidInput {
        /// The file that was to be written.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// plotters failed while drawing or encoding the image.
    #[error("{}: drawing failed: {message}", path.display())]
    Drawing {
        /// The file that was to be written.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
    /// Creating the folder or writing the file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file that was to be written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
}

impl ReportError {
    pub(crate) fn empty(path: &Path, what: impl Into<String>) -> Self {
        Self::EmptyData {
            path: path.to_path_buf(),
            what: what.into(),
        }
    }

    pub(crate) fn invalid(path: &Path, reason: impl Into<String>) -> Self {
        Self::InvalidInput {
            path: path.to_path_buf(),
            reason: reason.into(),
        }
    }

    pub(crate) fn drawing(path: &Path, err: impl std::fmt::Display) -> Self {
        Self::Drawing {
            path: path.to_path_buf(),
            message: err.to_string(),
        }
    }

    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
