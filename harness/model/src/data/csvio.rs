//! Readers and writers for the documented CSV formats (see
//! `vectors/README.md`): sensor-level and problem-level inputs, truth, and
//! estimates (outputs).
//!
//! Readers find columns by header name (any order; unknown extra columns
//! are ignored), detect the format from the header, and report malformed
//! input as a [`CsvError`] naming the file, the 1-based line as in the file,
//! the column (name and 1-based index) and what is wrong. Writers format
//! every float with Rust's shortest round-trip exponent form (`{:e}`, e.g.
//! `-1.25e-3`), so a value read back is bit-identical and the text is
//! reproducible. File writers are atomic: they write a temporary file in
//! the target's directory and rename it over the target.

use crate::sensor::{Beacon, Measurements, Problem, MIN_BEACONS, UNIT_TOLERANCE};
use nalgebra::{Vector3, Vector6};
use std::collections::HashMap;
use std::fmt;
use std::path::Path;

/// Sensor-level header.
pub const SENSOR_COLUMNS: [&str; 10] = [
    "sample", "beacon", "rhat_x", "rhat_y", "rhat_z", "rho_x", "rho_y", "rho_z", "dphi", "sigma",
];
/// Problem-level header.
pub const PROBLEM_COLUMNS: [&str; 10] = [
    "sample", "row", "h1", "h2", "h3", "h4", "h5", "h6", "y", "sigma",
];
/// The first columns of an estimates (output) file; more may follow.
pub const ESTIMATE_COLUMNS: [&str; 8] = ["sample", "vx", "vy", "vz", "wx", "wy", "wz", "status"];
/// Truth header.
pub const TRUTH_COLUMNS: [&str; 8] = ["sample", "t", "vx", "vy", "vz", "wx", "wy", "wz"];

const STATE_COLUMNS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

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

    fn whole(file: &str, kind: CsvErrorKind) -> Self {
        CsvError {
            file: file.to_string(),
            line: 0,
            column: None,
            kind,
        }
    }
}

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

/// The float format of every writer: shortest round-trip, exponent form.
pub fn fmt_f64(x: f64) -> String {
    format!("{x:e}")
}

/// Detect the format of a header (a list of column names).
pub fn detect_format<S: AsRef<str>>(header: &[S]) -> Result<Format, CsvErrorKind> {
    let has = |n: &str| header.iter().any(|h| h.as_ref() == n);
    let joined = header
        .iter()
        .map(|h| h.as_ref())
        .collect::<Vec<_>>()
        .join(",");
    let sensor = [
        "beacon", "rhat_x", "rhat_y", "rhat_z", "rho_x", "rho_y", "rho_z", "dphi",
    ]
    .iter()
    .any(|n| has(n));
    let problem = ["row", "h1", "h2", "h3", "h4", "h5", "h6", "y"]
        .iter()
        .any(|n| has(n));
    let estimates = has("status");
    let truth = has("t") && !estimates;
    let found: Vec<Format> = [
        (sensor, Format::Sensor),
        (problem, Format::Problem),
        (estimates, Format::Estimates),
        (truth, Format::Truth),
    ]
    .iter()
    .filter(|(b, _)| *b)
    .map(|(_, f)| *f)
    .collect();
    match found.as_slice() {
        [f] => Ok(*f),
        [] => Err(CsvErrorKind::UnknownFormat { header: joined }),
        _ => Err(CsvErrorKind::AmbiguousFormat { header: joined }),
    }
}

/// A CSV text being read: header map and records with their line numbers.
struct Table {
    file: String,
    format: Format,
    /// name -> 0-based field index in the file.
    cols: HashMap<String, usize>,
    /// Header names in file order.
    header: Vec<String>,
    records: Vec<(u64, csv::StringRecord)>,
}

fn csv_error(file: &str, e: csv::Error) -> CsvError {
    let line = e.position().map_or(0, |p| p.line());
    CsvError {
        file: file.to_string(),
        line,
        column: None,
        kind: CsvErrorKind::Parse(e.to_string()),
    }
}

impl Table {
    fn parse(file: &str, text: &str) -> Result<Table, CsvError> {
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(text.as_bytes());
        let mut iter = rdr.records();
        let (header_line, header_rec) = match iter.next() {
            None => return Err(CsvError::whole(file, CsvErrorKind::Empty)),
            Some(r) => {
                let r = r.map_err(|e| csv_error(file, e))?;
                (r.position().map_or(1, |p| p.line()), r)
            }
        };
        let header: Vec<String> = header_rec.iter().map(str::to_string).collect();
        let mut cols = HashMap::new();
        for (i, h) in header.iter().enumerate() {
            if cols.insert(h.clone(), i).is_some() {
                return Err(CsvError {
                    file: file.to_string(),
                    line: header_line,
                    column: Some(Column {
                        index: i + 1,
                        name: h.clone(),
                    }),
                    kind: CsvErrorKind::DuplicateColumn,
                });
            }
        }
        let format = detect_format(&header).map_err(|kind| CsvError {
            file: file.to_string(),
            line: header_line,
            column: None,
            kind,
        })?;
        let mut records = Vec::new();
        for r in iter {
            let r = r.map_err(|e| csv_error(file, e))?;
            let line = r.position().map_or(0, |p| p.line());
            records.push((line, r));
        }
        let t = Table {
            file: file.to_string(),
            format,
            cols,
            header,
            records,
        };
        t.require(header_line)?;
        if t.records.is_empty() {
            return Err(CsvError {
                file: file.to_string(),
                line: header_line + 1,
                column: None,
                kind: CsvErrorKind::NoData,
            });
        }
        Ok(t)
    }

    fn required(&self) -> &'static [&'static str] {
        match self.format {
            Format::Sensor => &SENSOR_COLUMNS,
            Format::Problem => &PROBLEM_COLUMNS,
            Format::Estimates => &ESTIMATE_COLUMNS,
            Format::Truth => &TRUTH_COLUMNS,
        }
    }

    /// Every required column is present; a missing one is reported with its
    /// position in the documented header.
    fn require(&self, header_line: u64) -> Result<(), CsvError> {
        for (i, name) in self.required().iter().enumerate() {
            if !self.cols.contains_key(*name) {
                return Err(CsvError {
                    file: self.file.clone(),
                    line: header_line,
                    column: Some(Column {
                        index: i + 1,
                        name: name.to_string(),
                    }),
                    kind: CsvErrorKind::MissingColumn {
                        format: self.format,
                    },
                });
            }
        }
        Ok(())
    }

    fn column(&self, name: &str) -> Column {
        Column {
            index: self.cols.get(name).map_or(0, |i| i + 1),
            name: name.to_string(),
        }
    }

    fn err(&self, line: u64, name: &str, kind: CsvErrorKind) -> CsvError {
        CsvError {
            file: self.file.clone(),
            line,
            column: Some(self.column(name)),
            kind,
        }
    }

    fn text<'r>(
        &self,
        line: u64,
        rec: &'r csv::StringRecord,
        name: &str,
    ) -> Result<&'r str, CsvError> {
        let idx = self.cols.get(name).copied().unwrap_or(usize::MAX);
        match rec.get(idx) {
            Some(t) if !t.is_empty() => Ok(t),
            _ => Err(self.err(line, name, CsvErrorKind::MissingField)),
        }
    }

    /// A float that may be non-finite (estimates).
    fn any_f64(&self, line: u64, rec: &csv::StringRecord, name: &str) -> Result<f64, CsvError> {
        let t = self.text(line, rec, name)?;
        t.parse::<f64>()
            .map_err(|_| self.err(line, name, CsvErrorKind::NotANumber { text: t.into() }))
    }

    fn f64(&self, line: u64, rec: &csv::StringRecord, name: &str) -> Result<f64, CsvError> {
        let v = self.any_f64(line, rec, name)?;
        if v.is_finite() {
            Ok(v)
        } else {
            let t = self.text(line, rec, name)?;
            Err(self.err(line, name, CsvErrorKind::NotFinite { text: t.into() }))
        }
    }

    fn sigma(&self, line: u64, rec: &csv::StringRecord) -> Result<f64, CsvError> {
        let v = self.f64(line, rec, "sigma")?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(line, "sigma", CsvErrorKind::NonPositiveSigma { value: v }))
        }
    }

    fn u64(&self, line: u64, rec: &csv::StringRecord, name: &str) -> Result<u64, CsvError> {
        let t = self.text(line, rec, name)?;
        t.parse::<u64>()
            .map_err(|_| self.err(line, name, CsvErrorKind::NotAnInteger { text: t.into() }))
    }

    fn state(
        &self,
        line: u64,
        rec: &csv::StringRecord,
        finite: bool,
    ) -> Result<Vector6<f64>, CsvError> {
        let mut x = Vector6::zeros();
        for (i, name) in STATE_COLUMNS.iter().enumerate() {
            x[i] = if finite {
                self.f64(line, rec, name)?
            } else {
                self.any_f64(line, rec, name)?
            };
        }
        Ok(x)
    }
}

/// Groups contiguous rows by sample id and enforces contiguity, a minimum
/// row count and unique per-sample indices.
struct Grouper<T> {
    done: Vec<(u64, Vec<T>)>,
    /// sample -> last line of its (finished) group.
    seen: HashMap<u64, u64>,
    current: Option<Group<T>>,
}

struct Group<T> {
    sample: u64,
    first_line: u64,
    last_line: u64,
    rows: Vec<T>,
    /// index -> line
    indices: HashMap<u64, u64>,
}

impl<T> Grouper<T> {
    fn new() -> Self {
        Grouper {
            done: Vec::new(),
            seen: HashMap::new(),
            current: None,
        }
    }

    fn close(&mut self, t: &Table) -> Result<(), CsvError> {
        if let Some(g) = self.current.take() {
            if g.rows.len() < MIN_BEACONS {
                return Err(t.err(
                    g.first_line,
                    "sample",
                    CsvErrorKind::TooFewRows {
                        sample: g.sample,
                        rows: g.rows.len(),
                        first_line: g.first_line,
                        last_line: g.last_line,
                    },
                ));
            }
            self.seen.insert(g.sample, g.last_line);
            self.done.push((g.sample, g.rows));
        }
        Ok(())
    }

    fn push(
        &mut self,
        t: &Table,
        line: u64,
        sample: u64,
        index: (&str, u64),
        row: T,
    ) -> Result<(), CsvError> {
        if self.current.as_ref().map(|g| g.sample) != Some(sample) {
            self.close(t)?;
            if let Some(&previous_line) = self.seen.get(&sample) {
                return Err(t.err(
                    line,
                    "sample",
                    CsvErrorKind::NonContiguousSample {
                        sample,
                        previous_line,
                    },
                ));
            }
            self.current = Some(Group {
                sample,
                first_line: line,
                last_line: line,
                rows: Vec::new(),
                indices: HashMap::new(),
            });
        }
        if let Some(g) = self.current.as_mut() {
            if let Some(&previous_line) = g.indices.get(&index.1) {
                return Err(t.err(
                    line,
                    index.0,
                    CsvErrorKind::DuplicateIndex {
                        sample,
                        index: index.1,
                        previous_line,
                    },
                ));
            }
            g.indices.insert(index.1, line);
            g.last_line = line;
            g.rows.push(row);
        }
        Ok(())
    }

    fn finish(mut self, t: &Table) -> Result<Vec<(u64, Vec<T>)>, CsvError> {
        self.close(t)?;
        Ok(self.done)
    }
}

fn read_sensor(t: &Table) -> Result<InputSet, CsvError> {
    let mut g = Grouper::new();
    for (line, rec) in &t.records {
        let line = *line;
        let sample = t.u64(line, rec, "sample")?;
        let beacon = t.u64(line, rec, "beacon")?;
        let rhat = Vector3::new(
            t.f64(line, rec, "rhat_x")?,
            t.f64(line, rec, "rhat_y")?,
            t.f64(line, rec, "rhat_z")?,
        );
        let rho = Vector3::new(
            t.f64(line, rec, "rho_x")?,
            t.f64(line, rec, "rho_y")?,
            t.f64(line, rec, "rho_z")?,
        );
        let dphi = t.f64(line, rec, "dphi")?;
        let sigma = t.sigma(line, rec)?;
        let norm = rhat.norm();
        if norm == 0.0 {
            return Err(t.err(line, "rhat_x", CsvErrorKind::ZeroDirection));
        }
        if (norm - 1.0).abs() > UNIT_TOLERANCE {
            return Err(t.err(line, "rhat_x", CsvErrorKind::NonUnitDirection { norm }));
        }
        let b = Beacon {
            rhat,
            rho,
            dphi,
            sigma,
        };
        g.push(t, line, sample, ("beacon", beacon), b)?;
    }
    Ok(InputSet::Sensor(
        g.finish(t)?
            .into_iter()
            .map(|(s, beacons)| (s, Measurements::new(beacons)))
            .collect(),
    ))
}

fn read_problem(t: &Table) -> Result<InputSet, CsvError> {
    type Row = ([f64; 6], f64, f64, u64);
    let mut g: Grouper<Row> = Grouper::new();
    const H: [&str; 6] = ["h1", "h2", "h3", "h4", "h5", "h6"];
    for (line, rec) in &t.records {
        let line = *line;
        let sample = t.u64(line, rec, "sample")?;
        let row = t.u64(line, rec, "row")?;
        let mut h = [0.0; 6];
        for (j, name) in H.iter().enumerate() {
            h[j] = t.f64(line, rec, name)?;
        }
        let y = t.f64(line, rec, "y")?;
        let sigma = t.sigma(line, rec)?;
        g.push(t, line, sample, ("row", row), (h, y, sigma, line))?;
    }
    let mut out = Vec::new();
    for (s, rows) in g.finish(t)? {
        let h: Vec<[f64; 6]> = rows.iter().map(|r| r.0).collect();
        let y: Vec<f64> = rows.iter().map(|r| r.1).collect();
        let sigma: Vec<f64> = rows.iter().map(|r| r.2).collect();
        // Every field was validated above, so this cannot fail; map the
        // error anyway rather than unwrap.
        let p = Problem::from_rows(&h, &y, &sigma).map_err(|e| CsvError {
            file: t.file.clone(),
            line: rows.first().map_or(0, |r| r.3),
            column: None,
            kind: CsvErrorKind::Parse(e.to_string()),
        })?;
        out.push((s, p));
    }
    Ok(InputSet::Problem(out))
}

fn read_file(path: &Path) -> Result<String, CsvError> {
    std::fs::read_to_string(path)
        .map_err(|e| CsvError::whole(&path.display().to_string(), CsvErrorKind::Io(e.to_string())))
}

fn expect_format(t: &Table, wanted: &[Format]) -> Result<(), CsvError> {
    if wanted.contains(&t.format) {
        Ok(())
    } else {
        Err(CsvError {
            file: t.file.clone(),
            line: 1,
            column: None,
            kind: CsvErrorKind::WrongFormat {
                expected: wanted[0],
                found: t.format,
            },
        })
    }
}

/// Read a sensor-level or problem-level input file (format from the header).
pub fn read_input(path: &Path) -> Result<InputSet, CsvError> {
    let text = read_file(path)?;
    read_input_str(&path.display().to_string(), &text)
}

/// [`read_input`] on text; `name` is used in error messages.
pub fn read_input_str(name: &str, text: &str) -> Result<InputSet, CsvError> {
    let t = Table::parse(name, text)?;
    expect_format(&t, &[Format::Sensor, Format::Problem])?;
    match t.format {
        Format::Sensor => read_sensor(&t),
        _ => read_problem(&t),
    }
}

/// Read a truth file.
pub fn read_truth(path: &Path) -> Result<Vec<TruthRow>, CsvError> {
    let text = read_file(path)?;
    read_truth_str(&path.display().to_string(), &text)
}

/// [`read_truth`] on text.
pub fn read_truth_str(name: &str, text: &str) -> Result<Vec<TruthRow>, CsvError> {
    let t = Table::parse(name, text)?;
    expect_format(&t, &[Format::Truth])?;
    let mut seen = HashMap::new();
    let mut out = Vec::with_capacity(t.records.len());
    for (line, rec) in &t.records {
        let line = *line;
        let sample = t.u64(line, rec, "sample")?;
        if let Some(&previous_line) = seen.get(&sample) {
            return Err(t.err(
                line,
                "sample",
                CsvErrorKind::DuplicateSample {
                    sample,
                    previous_line,
                },
            ));
        }
        seen.insert(sample, line);
        out.push(TruthRow {
            sample,
            t: t.f64(line, rec, "t")?,
            x: t.state(line, rec, true)?,
        });
    }
    Ok(out)
}

/// Read an estimates file (header starting `sample,vx,...,status`).
pub fn read_estimates(path: &Path) -> Result<EstimateSet, CsvError> {
    let text = read_file(path)?;
    read_estimates_str(&path.display().to_string(), &text)
}

/// [`read_estimates`] on text. Estimates may be NaN or infinite (the status
/// column says why); they must still be numbers.
pub fn read_estimates_str(name: &str, text: &str) -> Result<EstimateSet, CsvError> {
    let t = Table::parse(name, text)?;
    expect_format(&t, &[Format::Estimates])?;
    let extra_columns: Vec<String> = t
        .header
        .iter()
        .filter(|h| !ESTIMATE_COLUMNS.contains(&h.as_str()))
        .cloned()
        .collect();
    let mut seen = HashMap::new();
    let mut rows = Vec::with_capacity(t.records.len());
    for (line, rec) in &t.records {
        let line = *line;
        let sample = t.u64(line, rec, "sample")?;
        if let Some(&previous_line) = seen.get(&sample) {
            return Err(t.err(
                line,
                "sample",
                CsvErrorKind::DuplicateSample {
                    sample,
                    previous_line,
                },
            ));
        }
        seen.insert(sample, line);
        let x = t.state(line, rec, false)?;
        let status = t.text(line, rec, "status")?.to_string();
        let mut extra = Vec::with_capacity(extra_columns.len());
        for c in &extra_columns {
            extra.push(t.text(line, rec, c)?.to_string());
        }
        rows.push(EstimateRow {
            sample,
            x,
            status,
            extra,
        });
    }
    Ok(EstimateSet {
        extra_columns,
        rows,
    })
}

fn push_row(s: &mut String, fields: &[String]) {
    s.push_str(&fields.join(","));
    s.push('\n');
}

/// Sensor-level CSV text. Beacons are numbered 1..N within each sample.
/// `sigma_full` cannot be expressed in this format and is ignored.
pub fn sensor_csv_string(samples: &[(u64, Measurements)]) -> String {
    let mut s = SENSOR_COLUMNS.join(",") + "\n";
    for (id, m) in samples {
        for (i, b) in m.beacons.iter().enumerate() {
            push_row(
                &mut s,
                &[
                    id.to_string(),
                    (i + 1).to_string(),
                    fmt_f64(b.rhat.x),
                    fmt_f64(b.rhat.y),
                    fmt_f64(b.rhat.z),
                    fmt_f64(b.rho.x),
                    fmt_f64(b.rho.y),
                    fmt_f64(b.rho.z),
                    fmt_f64(b.dphi),
                    fmt_f64(b.sigma),
                ],
            );
        }
    }
    s
}

/// Problem-level CSV text (rows numbered 0..N-1). Fails for a problem whose
/// `W` is not diagonal, which this format cannot express.
pub fn problem_csv_string(samples: &[(u64, Problem)]) -> Result<String, CsvError> {
    let mut s = PROBLEM_COLUMNS.join(",") + "\n";
    for (id, p) in samples {
        let sigma = p.diag_sigma().ok_or_else(|| {
            CsvError::whole(
                "<problem-level output>",
                CsvErrorKind::Unrepresentable(format!(
                    "sample {id} has a non-diagonal weight matrix"
                )),
            )
        })?;
        for i in 0..p.n() {
            let mut f = vec![id.to_string(), i.to_string()];
            f.extend((0..p.h.ncols()).map(|j| fmt_f64(p.h[(i, j)])));
            f.push(fmt_f64(p.y[i]));
            f.push(fmt_f64(sigma[i]));
            push_row(&mut s, &f);
        }
    }
    Ok(s)
}

/// Truth CSV text.
pub fn truth_csv_string(rows: &[TruthRow]) -> String {
    let mut s = TRUTH_COLUMNS.join(",") + "\n";
    for r in rows {
        let mut f = vec![r.sample.to_string(), fmt_f64(r.t)];
        f.extend(r.x.iter().map(|v| fmt_f64(*v)));
        push_row(&mut s, &f);
    }
    s
}

fn check_cell(what: &str, v: &str) -> Result<(), CsvError> {
    if v.is_empty() || v.contains([',', '"', '\n', '\r']) || v.trim() != v {
        return Err(CsvError::whole(
            "<estimates output>",
            CsvErrorKind::Unrepresentable(format!(
                "{what} `{v}` is empty or contains a comma, quote, newline or edge spaces"
            )),
        ));
    }
    Ok(())
}

/// Estimates CSV text: `sample,vx,vy,vz,wx,wy,wz,status` then
/// `header_extra`. Every row must have one value per extra column.
pub fn estimates_csv_string(
    header_extra: &[&str],
    rows: &[EstimateRow],
) -> Result<String, CsvError> {
    for h in header_extra {
        check_cell("column name", h)?;
        if ESTIMATE_COLUMNS.contains(h) || header_extra.iter().filter(|o| *o == h).count() > 1 {
            return Err(CsvError::whole(
                "<estimates output>",
                CsvErrorKind::Unrepresentable(format!("duplicate column `{h}`")),
            ));
        }
    }
    let mut s = ESTIMATE_COLUMNS.join(",");
    for h in header_extra {
        s.push(',');
        s.push_str(h);
    }
    s.push('\n');
    for r in rows {
        if r.extra.len() != header_extra.len() {
            return Err(CsvError::whole(
                "<estimates output>",
                CsvErrorKind::Unrepresentable(format!(
                    "sample {} has {} extra values for {} extra columns",
                    r.sample,
                    r.extra.len(),
                    header_extra.len()
                )),
            ));
        }
        check_cell("status", &r.status)?;
        let mut f = vec![r.sample.to_string()];
        f.extend(r.x.iter().map(|v| fmt_f64(*v)));
        f.push(r.status.clone());
        for e in &r.extra {
            check_cell("value", e)?;
            f.push(e.clone());
        }
        push_row(&mut s, &f);
    }
    Ok(s)
}

/// Write `text` to `path` atomically: a temporary file in the same
/// directory, flushed to disk, then renamed over `path`.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), CsvError> {
    use std::io::Write;
    let name = path.display().to_string();
    let io = |e: std::io::Error| CsvError::whole(&name, CsvErrorKind::Io(e.to_string()));
    let file_name = path
        .file_name()
        .ok_or_else(|| CsvError::whole(&name, CsvErrorKind::Io("not a file path".into())))?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// Write a sensor-level file atomically.
pub fn write_sensor(path: &Path, samples: &[(u64, Measurements)]) -> Result<(), CsvError> {
    write_atomic(path, &sensor_csv_string(samples))
}

/// Write a problem-level file atomically.
pub fn write_problem(path: &Path, samples: &[(u64, Problem)]) -> Result<(), CsvError> {
    let text = problem_csv_string(samples).map_err(|mut e| {
        e.file = path.display().to_string();
        e
    })?;
    write_atomic(path, &text)
}

/// Write a truth file atomically.
pub fn write_truth(path: &Path, rows: &[TruthRow]) -> Result<(), CsvError> {
    write_atomic(path, &truth_csv_string(rows))
}

/// Write an estimates file atomically.
pub fn write_estimates(
    path: &Path,
    header_extra: &[&str],
    rows: &[EstimateRow],
) -> Result<(), CsvError> {
    let text = estimates_csv_string(header_extra, rows).map_err(|mut e| {
        e.file = path.display().to_string();
        e
    })?;
    write_atomic(path, &text)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sensor_text(samples: usize, rows: usize) -> String {
        let mut s = SENSOR_COLUMNS.join(",") + "\n";
        for k in 0..samples {
            for b in 1..=rows {
                s += &format!("{k},{b},0.6,0.8,0,0.1,0.2,{b},0.5,1e-3\n");
            }
        }
        s
    }

    #[test]
    fn detects_formats() {
        assert_eq!(detect_format(&SENSOR_COLUMNS), Ok(Format::Sensor));
        assert_eq!(detect_format(&PROBLEM_COLUMNS), Ok(Format::Problem));
        assert_eq!(detect_format(&ESTIMATE_COLUMNS), Ok(Format::Estimates));
        assert_eq!(detect_format(&TRUTH_COLUMNS), Ok(Format::Truth));
        assert!(matches!(
            detect_format(&["a", "b"]),
            Err(CsvErrorKind::UnknownFormat { .. })
        ));
        assert!(matches!(
            detect_format(&["sample", "h1", "rhat_x"]),
            Err(CsvErrorKind::AmbiguousFormat { .. })
        ));
    }

    #[test]
    fn reads_sensor_rows_in_any_column_order() {
        let text = "sigma,dphi,rho_z,rho_y,rho_x,rhat_z,rhat_y,rhat_x,beacon,sample,extra\n"
            .to_string()
            + &(1..=6)
                .map(|b| format!("2e-3,0.25,1,2,3,0,0,1,{b},42,junk\n"))
                .collect::<String>();
        let set = read_input_str("t.csv", &text).expect("valid");
        let InputSet::Sensor(v) = set else {
            panic!("not sensor")
        };
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].0, 42);
        let b = &v[0].1.beacons[5];
        assert_eq!(b.rhat, Vector3::new(1.0, 0.0, 0.0));
        assert_eq!(b.rho, Vector3::new(3.0, 2.0, 1.0));
        assert_eq!((b.dphi, b.sigma), (0.25, 2e-3));
    }

    #[test]
    fn round_trips_bit_exact() {
        let text = sensor_text(3, 7);
        let InputSet::Sensor(v) = read_input_str("a", &text).expect("valid") else {
            panic!()
        };
        let again = sensor_csv_string(&v);
        let InputSet::Sensor(w) = read_input_str("b", &again).expect("valid") else {
            panic!()
        };
        assert_eq!(v, w);
        // Awkward values survive formatting and parsing.
        for x in [
            0.1,
            -1.0 / 3.0,
            1e-300,
            5e-324,
            1.7976931348623157e308,
            -0.0,
            6.02214076e23,
        ] {
            let back: f64 = fmt_f64(x).parse().expect("number");
            assert_eq!(back.to_bits(), x.to_bits(), "{x}");
        }
    }

    #[test]
    fn problem_round_trip_and_full_w_refused() {
        let rows = [[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]; 6];
        let p =
            Problem::from_rows(&rows, &[0.1; 6], &[0.5, 1.0, 2.0, 0.25, 3.0, 1e-3]).expect("valid");
        let text = problem_csv_string(&[(9, p.clone())]).expect("diagonal");
        let InputSet::Problem(v) = read_input_str("p", &text).expect("valid") else {
            panic!()
        };
        assert_eq!(v[0].0, 9);
        assert_eq!(v[0].1.h, p.h);
        assert_eq!(v[0].1.y, p.y);
        // 1/sigma^2 then 1/sqrt round trip: equal to within an ulp or two.
        assert!((&v[0].1.w - &p.w).amax() < 1e-15 * p.w.amax());
        let mut q = p;
        q.w[(0, 1)] = 1.0;
        q.w[(1, 0)] = 1.0;
        assert!(matches!(
            problem_csv_string(&[(0, q)]).map_err(|e| e.kind),
            Err(CsvErrorKind::Unrepresentable(_))
        ));
    }

    #[test]
    fn truth_and_estimates_round_trip() {
        let rows = vec![
            TruthRow {
                sample: 0,
                t: 0.0,
                x: Vector6::new(0.0, 0.0, 0.05, 0.0, 0.0, -0.2),
            },
            TruthRow {
                sample: 1,
                t: 1e-3,
                x: Vector6::repeat(1.0 / 3.0),
            },
        ];
        assert_eq!(
            read_truth_str("t", &truth_csv_string(&rows)).expect("valid"),
            rows
        );
        let est = vec![
            EstimateRow {
                sample: 0,
                x: Vector6::repeat(0.5),
                status: "ok".into(),
                extra: vec!["123".into(), "1e-3".into()],
            },
            EstimateRow {
                sample: 1,
                x: Vector6::repeat(f64::NAN),
                status: "singular".into(),
                extra: vec!["7".into(), "NaN".into()],
            },
        ];
        let text = estimates_csv_string(&["cycles", "sigma_vx"], &est).expect("valid");
        assert!(text.starts_with("sample,vx,vy,vz,wx,wy,wz,status,cycles,sigma_vx\n"));
        let back = read_estimates_str("e", &text).expect("valid");
        assert_eq!(back.extra_columns, vec!["cycles", "sigma_vx"]);
        assert_eq!(back.rows[0], est[0]);
        assert!(back.rows[1].x[0].is_nan());
        assert!(estimates_csv_string(&["cycles"], &est).is_err());
        assert!(estimates_csv_string(&["status"], &[]).is_err());
        let mut bad = est.clone();
        bad[0].status = "a,b".into();
        assert!(estimates_csv_string(&["cycles", "sigma_vx"], &bad).is_err());
    }

    #[test]
    fn wrong_format_is_reported() {
        let text = truth_csv_string(&[TruthRow {
            sample: 0,
            t: 0.0,
            x: Vector6::zeros(),
        }]);
        let e = read_input_str("truth.csv", &text).unwrap_err();
        assert!(
            matches!(
                e.kind,
                CsvErrorKind::WrongFormat {
                    found: Format::Truth,
                    ..
                }
            ),
            "{e}"
        );
        let e = read_truth_str("in.csv", &sensor_text(1, 6)).unwrap_err();
        assert!(
            matches!(
                e.kind,
                CsvErrorKind::WrongFormat {
                    found: Format::Sensor,
                    ..
                }
            ),
            "{e}"
        );
        assert_eq!(
            read_input_str("e.csv", "").unwrap_err().kind,
            CsvErrorKind::Empty
        );
        let e = read_input_str("h.csv", &(SENSOR_COLUMNS.join(",") + "\n")).unwrap_err();
        assert_eq!((e.kind, e.line), (CsvErrorKind::NoData, 2));
    }

    #[test]
    fn duplicates_are_reported() {
        let mut text = sensor_text(1, 6);
        text = text.replace("0,6,", "0,5,");
        let e = read_input_str("d.csv", &text).unwrap_err();
        assert_eq!(e.line, 7);
        assert!(
            matches!(
                e.kind,
                CsvErrorKind::DuplicateIndex {
                    index: 5,
                    previous_line: 6,
                    ..
                }
            ),
            "{e}"
        );
        let e = read_input_str("d.csv", "sample,sample,beacon\n").unwrap_err();
        assert_eq!(e.kind, CsvErrorKind::DuplicateColumn);
        assert_eq!(e.column.map(|c| c.index), Some(2));
    }

    #[test]
    fn atomic_write_replaces_and_leaves_no_temp() {
        let dir = std::env::temp_dir().join(format!("ivisnav-csvio-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join("out.csv");
        write_atomic(&path, "first\n").expect("write");
        write_estimates(
            &path,
            &[],
            &[EstimateRow {
                sample: 3,
                x: Vector6::zeros(),
                status: "ok".into(),
                extra: vec![],
            }],
        )
        .expect("write");
        let text = std::fs::read_to_string(&path).expect("read");
        assert_eq!(
            text,
            "sample,vx,vy,vz,wx,wy,wz,status\n3,0e0,0e0,0e0,0e0,0e0,0e0,ok\n"
        );
        let leftovers: Vec<_> = std::fs::read_dir(&dir)
            .expect("dir")
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name() != "out.csv")
            .collect();
        assert!(leftovers.is_empty());
        let e = write_atomic(&dir.join("no/such/dir/x.csv"), "x").unwrap_err();
        assert!(matches!(e.kind, CsvErrorKind::Io(_)));
        std::fs::remove_dir_all(&dir).expect("cleanup");
    }
}
