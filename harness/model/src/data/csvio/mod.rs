//! Readers and writers for the documented CSV formats (see
//! `vectors/README.md`): sensor-level and problem-level inputs, truth, and
//! estimates (outputs).
//!
//! Readers find columns by header name (any order; unknown extra columns
//! are ignored, except that a problem-level file's `w1`, `w2`, ... are its
//! full weight matrix), detect the format from the header, and report malformed
//! input as a [`CsvError`] naming the file, the 1-based line as in the file,
//! the column (name and 1-based index) and what is wrong. Writers format
//! every float with Rust's shortest round-trip exponent form (`{:e}`, e.g.
//! `-1.25e-3`), so a value read back is bit-identical and the text is
//! reproducible. File writers are atomic: they write a temporary file in
//! the target's directory and rename it over the target.
//!
//! The parts:
//! - this file: the documented headers ([`SENSOR_COLUMNS`],
//!   [`PROBLEM_COLUMNS`], [`ESTIMATE_COLUMNS`], [`TRUTH_COLUMNS`]) and the
//!   parsed data ([`InputSet`], [`TruthRow`], [`EstimateRow`],
//!   [`EstimateSet`]);
//! - `error.rs`: the detected [`Format`], the [`Column`] at fault, what is
//!   wrong ([`CsvErrorKind`]) and the located [`CsvError`];
//! - `read.rs`: [`detect_format`], the header-mapped table, the grouping of
//!   rows into samples and the readers ([`read_input`], [`read_truth`],
//!   [`read_estimates`] and their `_str` forms);
//! - `write.rs`: [`fmt_f64`], the string writers ([`sensor_csv_string`],
//!   ...) and the atomic file writers ([`write_atomic`], [`write_sensor`],
//!   ...);
//! - `tests.rs`: the unit tests.

mod error;
mod read;
mod write;

pub use error::{Column, CsvError, CsvErrorKind, Format};
pub use read::{
    detect_format, read_estimates, read_estimates_str, read_input, read_input_str, read_truth,
    read_truth_str,
};
pub use write::{
    estimates_csv_string, fmt_f64, problem_csv_string, sensor_csv_string, truth_csv_string,
    write_atomic, write_estimates, write_problem, write_sensor, write_truth,
};

use crate::sensor::{Measurements, Problem};
use nalgebra::Vector6;

/// Sensor-level header.
pub const SENSOR_COLUMNS: [&str; 10] = [
    "sample", "beacon", "rhat_x", "rhat_y", "rhat_z", "rho_x", "rho_y", "rho_z", "dphi", "sigma",
];
/// Problem-level header. A full weight matrix adds the columns `w1` ..
/// `wK` ([`PROBLEM_W_PREFIX`]): row i of a sample then leaves `sigma` empty
/// and gives `W[i][j]` in `w(j+1)` for the sample's N rows (in file order),
/// the cells beyond N empty.
pub const PROBLEM_COLUMNS: [&str; 10] = [
    "sample", "row", "h1", "h2", "h3", "h4", "h5", "h6", "y", "sigma",
];
/// The prefix of the problem-level weight columns `w1`, `w2`, ...
pub const PROBLEM_W_PREFIX: &str = "w";
/// The first columns of an estimates (output) file; more may follow.
pub const ESTIMATE_COLUMNS: [&str; 8] = ["sample", "vx", "vy", "vz", "wx", "wy", "wz", "status"];
/// Truth header.
pub const TRUTH_COLUMNS: [&str; 8] = ["sample", "t", "vx", "vy", "vz", "wx", "wy", "wz"];

const STATE_COLUMNS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

/// Parsed inputs, in file order, with their sample ids.
#[derive(Debug, Clone, PartialEq)]
pub enum InputSet {
    /// A sensor-level file: `(sample id, measurements)` per sample.
    Sensor(Vec<(u64, Measurements)>),
    /// A problem-level file: `(sample id, problem)` per sample.
    Problem(Vec<(u64, Problem)>),
}

impl InputSet {
    /// Number of samples.
    pub fn len(&self) -> usize {
        match self {
            InputSet::Sensor(v) => v.len(),
            InputSet::Problem(v) => v.len(),
        }
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One row of a truth file.
#[derive(Debug, Clone, PartialEq)]
pub struct TruthRow {
    /// Sample id (`sample` column).
    pub sample: u64,
    /// Time, s.
    pub t: f64,
    /// `[vx, vy, vz, wx, wy, wz]`, m/s and rad/s.
    pub x: Vector6<f64>,
}

/// One row of an estimates file.
#[derive(Debug, Clone, PartialEq)]
pub struct EstimateRow {
    /// Sample id (`sample` column).
    pub sample: u64,
    /// `[vx, vy, vz, wx, wy, wz]`; may be non-finite when `status` says so.
    pub x: Vector6<f64>,
    /// Free text without commas or quotes (e.g. `ok`, `singular`).
    pub status: String,
    /// The values of the extra columns, already formatted.
    pub extra: Vec<String>,
}

/// A parsed estimates file.
#[derive(Debug, Clone, PartialEq)]
pub struct EstimateSet {
    /// Names of the columns after `status`, in file order.
    pub extra_columns: Vec<String>,
    /// The data rows, in file order.
    pub rows: Vec<EstimateRow>,
}

#[cfg(test)]
mod tests;
