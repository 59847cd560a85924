//! The errors of the CSV readers and writers: the [`Format`] detected from
//! a header, the [`Column`] at fault, what is wrong ([`CsvErrorKind`]) and
//! the error with its location ([`CsvError`]).

use super::{ESTIMATE_COLUMNS, PROBLEM_COLUMNS, SENSOR_COLUMNS, TRUTH_COLUMNS};
use crate::sensor::{MIN_BEACONS, UNIT_TOLERANCE};
use std::fmt;

/// The file formats, as detected from a header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Sensor-level input ([`SENSOR_COLUMNS`]).
    Sensor,
    /// Problem-level input ([`PROBLEM_COLUMNS`]).
    Problem,
    /// Estimates output ([`ESTIMATE_COLUMNS`], then extra columns).
    Estimates,
    /// Truth ([`TRUTH_COLUMNS`]).
    Truth,
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Sensor => "sensor-level input",
            Format::Problem => "problem-level input",
            Format::Estimates => "estimates",
            Format::Truth => "truth",
        })
    }
}

/// A column of a file: 1-based index and header name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Column {
    /// 1-based index in the file (for a missing column, its position in the
    /// documented header).
    pub index: usize,
    /// Header name.
    pub name: String,
}

/// What is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvErrorKind {
    /// Reading or writing the file failed; the I/O error message.
    #[error("cannot read or write the file: {0}")]
    Io(String),
    /// The CSV reader rejected the text (or valid rows did not form a
    /// problem); the underlying message.
    #[error("malformed CSV: {0}")]
    Parse(String),
    /// The file has no header line.
    #[error("the file is empty (no header)")]
    Empty,
    /// The file has a header but no data rows.
    #[error("the file has a header but no data rows")]
    NoData,
    /// The header has the columns of none of the formats.
    #[error("unrecognised header `{header}`; expected one of: {}, {}, {} ..., {}",
        SENSOR_COLUMNS.join(","), PROBLEM_COLUMNS.join(","), ESTIMATE_COLUMNS.join(","), TRUTH_COLUMNS.join(","))]
    UnknownFormat {
        /// The header, comma-joined.
        header: String,
    },
    /// The header has columns of more than one format.
    #[error("header `{header}` mixes the columns of several formats")]
    AmbiguousFormat {
        /// The header, comma-joined.
        header: String,
    },
    /// The file's format is not one the reader accepts.
    #[error("this is a {found} file; a {expected} file is required")]
    WrongFormat {
        /// The (first) format the reader accepts.
        expected: Format,
        /// The format detected from the header.
        found: Format,
    },
    /// A column the detected format requires is not in the header.
    #[error("missing column (a {format} header needs {})", columns_of(*.format))]
    MissingColumn {
        /// The format detected from the header.
        format: Format,
    },
    /// Two header columns have the same name.
    #[error("duplicate column name")]
    DuplicateColumn,
    /// A row has too few fields, or a required field is empty.
    #[error("missing value (the row has too few fields or this field is empty)")]
    MissingField,
    /// A field does not parse as a float.
    #[error("not a number: `{text}`")]
    NotANumber {
        /// The field's text.
        text: String,
    },
    /// A field is NaN or infinite where a finite value is required.
    #[error("not finite: `{text}` (NaN and infinities are not allowed)")]
    NotFinite {
        /// The field's text.
        text: String,
    },
    /// A `sample`, `beacon` or `row` field is not a non-negative integer.
    #[error("not a non-negative integer: `{text}`")]
    NotAnInteger {
        /// The field's text.
        text: String,
    },
    /// A `sigma` field is zero or negative.
    #[error("sigma = {value}; it must be > 0")]
    NonPositiveSigma {
        /// The parsed sigma.
        value: f64,
    },
    /// A sensor-level row's direction `rhat` is the zero vector.
    #[error("the direction (rhat_x, rhat_y, rhat_z) is the zero vector")]
    ZeroDirection,
    /// A sensor-level row's `|rhat|` differs from 1 by more than
    /// [`UNIT_TOLERANCE`].
    #[error("the direction (rhat_x, rhat_y, rhat_z) has norm {norm}; it must be a unit vector (|norm - 1| <= {UNIT_TOLERANCE:e})")]
    NonUnitDirection {
        /// `|rhat|`.
        norm: f64,
    },
    /// An input sample has fewer than [`MIN_BEACONS`] rows.
    #[error("sample {sample} has {rows} rows (lines {first_line} to {last_line}); at least {MIN_BEACONS} are required")]
    TooFewRows {
        /// The sample id.
        sample: u64,
        /// Its number of rows.
        rows: usize,
        /// Line of its first row.
        first_line: u64,
        /// Line of its last row.
        last_line: u64,
    },
    /// An input sample's rows resume after the rows of another sample.
    #[error("sample {sample} appears again, but its rows ended at line {previous_line}; the rows of a sample must be contiguous")]
    NonContiguousSample {
        /// The sample id.
        sample: u64,
        /// Last line of the sample's earlier rows.
        previous_line: u64,
    },
    /// A `beacon` or `row` index appears twice within one input sample.
    #[error("index {index} appears twice in sample {sample} (first at line {previous_line})")]
    DuplicateIndex {
        /// The sample id.
        sample: u64,
        /// The repeated `beacon` or `row` index.
        index: u64,
        /// Line of the index's first occurrence.
        previous_line: u64,
    },
    /// A sample id appears twice in a truth or estimates file.
    #[error("sample {sample} appears twice (first at line {previous_line})")]
    DuplicateSample {
        /// The sample id.
        sample: u64,
        /// Line of its first occurrence.
        previous_line: u64,
    },
    /// A problem-level row's weights are inconsistent: both `sigma` and
    /// `w` cells, a `w` cell beyond the sample's rows, or a sample whose
    /// rows mix the two forms; the reason.
    #[error("weights: {0}")]
    Weights(String),
    /// A writer was given data its format cannot express (a non-diagonal
    /// `W`, a bad cell text, duplicate or missing extra columns); the reason.
    #[error("cannot be written in this format: {0}")]
    Unrepresentable(String),
}

fn columns_of(f: Format) -> String {
    match f {
        Format::Sensor => SENSOR_COLUMNS.join(","),
        Format::Problem => PROBLEM_COLUMNS.join(","),
        Format::Estimates => ESTIMATE_COLUMNS.join(",") + ",...",
        Format::Truth => TRUTH_COLUMNS.join(","),
    }
}

/// A CSV error with its location. `line` is 1-based as in the file (0 when
/// the error concerns the whole file); `column` is given when one column is
/// at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.render())]
pub struct CsvError {
    /// The file's name as given (a placeholder such as `<estimates output>`
    /// for the string writers).
    pub file: String,
    /// 1-based line in the file; 0 for the whole file.
    pub line: u64,
    /// The column at fault, when there is one.
    pub column: Option<Column>,
    /// What is wrong.
    pub kind: CsvErrorKind,
}

impl CsvError {
    fn render(&self) -> String {
        let mut s = self.file.clone();
        if self.line > 0 {
            s += &format!(", line {}", self.line);
        }
        if let Some(c) = &self.column {
            s += &format!(", column {} ({})", c.index, c.name);
        }
        s + ": " + &self.kind.to_string()
    }

    pub(super) fn whole(file: &str, kind: CsvErrorKind) -> Self {
        CsvError {
            file: file.to_string(),
            line: 0,
            column: None,
            kind,
        }
    }
}
