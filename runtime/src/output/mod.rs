//! The results of a simulation run in an output folder: a time-series CSV, a
//! JSON summary, small CSV tables and plots (PNG + SVG).
//!
//! Everything here is written so that an interrupted run leaves valid files:
//!
//! - `timeseries.csv` ([`TimeSeriesWriter`], in `timeseries`) gets its header
//!   when created and each row as one complete line in a single `write` call,
//!   straight to the file. A crash keeps every row written so far, each
//!   complete. [`read_time_series`] drops a last line without its newline,
//!   which only an interrupted write (power loss) can leave.
//! - every other file — `summary.json` ([`write_summary`],
//!   [`write_json_atomic`]), tables ([`write_csv_atomic`]) and the plots —
//!   goes through the one atomic writer of `files` ([`write_atomic`]): to a
//!   temporary file first, renamed into place, so a reader sees the old file
//!   or the new one, never half of one.
//!
//! A command starts by removing from its folder every file a flexbeam
//! command writes there ([`remove_known_files`], the names of
//! [`KNOWN_FILES`] and their temporary files), so a folder never mixes the
//! results of two runs; any other file is left alone.
//!
//! Numbers are printed as the shortest decimal that parses back to the same
//! `f64` ([`format_number`]), so reading a CSV back reproduces the run's
//! values exactly.
//!
//! Plots (`plot`) are drawn with plotters using the `ab_glyph` font backend
//! and the DejaVu Sans font shipped in `runtime/assets/` (embedded in the
//! binary), so text renders on a machine without system fonts.
//!
//! This module only stores and draws results; it computes no mechanics and
//! chooses no columns: callers name them.

mod files;
mod plot;
#[cfg(test)]
mod testing;
mod timeseries;

pub use files::{
    KNOWN_FILES, remove_known_files, write_atomic, write_csv_atomic, write_json_atomic,
    write_summary,
};
pub(crate) use plot::{FONT, register_font};
pub use plot::{Panel, PlotFiles, plot_time_series, plot_time_series_data, plot_xy};
pub use timeseries::{TimeSeriesWriter, format_number, read_time_series};

use std::io;
use std::path::PathBuf;

/// File name of the time series inside an output folder.
pub const TIMESERIES_FILE: &str = "timeseries.csv";
/// File name of the run summary inside an output folder.
pub const SUMMARY_FILE: &str = "summary.json";
/// File name of the time series' column descriptions (unit, frame,
/// meaning of each column) inside an output folder.
pub const COLUMNS_FILE: &str = "columns.json";
/// Name of the time column, the shared horizontal axis of
/// [`plot_time_series`].
pub const TIME_COLUMN: &str = "t";

/// Errors while writing or reading output files. Each names the file.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Creating, writing, renaming or reading a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error.
        source: io::Error,
    },
    /// Serializing a JSON value failed.
    #[error("{}: {source}", path.display())]
    Json {
        /// The JSON file.
        path: PathBuf,
        /// The underlying error.
        source: serde_json::Error,
    },
    /// A time-series file is not valid CSV (for example a row with the wrong
    /// number of fields).
    #[error("{}: {source}", path.display())]
    Csv {
        /// The CSV file.
        path: PathBuf,
        /// The underlying error.
        source: csv::Error,
    },
    /// A field of a time-series file is not a number.
    #[error("{}, line {line}, column `{column}`: `{text}` is not a number", path.display())]
    Number {
        /// The CSV file.
        path: PathBuf,
        /// Line number, starting at 1 for the header.
        line: u64,
        /// Column name.
        column: String,
        /// The field as found.
        text: String,
    },
    /// A row given to [`TimeSeriesWriter::write_row`] has the wrong length.
    #[error("{}: row has {found} values, the file has {expected} columns", path.display())]
    RowLength {
        /// The CSV file.
        path: PathBuf,
        /// Number of columns of the file.
        expected: usize,
        /// Number of values given.
        found: usize,
    },
    /// A column list is unusable: empty, or with a repeated name.
    #[error("{}: {reason}", path.display())]
    Columns {
        /// The CSV file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A plot asks for a column the data does not have.
    #[error("{}: no column `{column}` in the data", path.display())]
    MissingColumn {
        /// The plot being drawn.
        path: PathBuf,
        /// The column asked for.
        column: String,
    },
    /// plotters failed to draw or encode a plot.
    #[error("{}: cannot draw plot: {message}", path.display())]
    Plot {
        /// The plot file.
        path: PathBuf,
        /// plotters' error, as text.
        message: String,
    },
}
