//! The readers: [`detect_format`], the table a CSV text is parsed into
//! (header map, records with their line numbers, typed and validated field
//! access), the grouping of input rows into samples (contiguity, row count,
//! unique indices) and the public readers of the input, truth and estimates
//! files.

use super::{
    Column, CsvError, CsvErrorKind, EstimateRow, EstimateSet, Format, InputSet, TruthRow,
    ESTIMATE_COLUMNS, PROBLEM_COLUMNS, PROBLEM_W_PREFIX, SENSOR_COLUMNS, STATE_COLUMNS,
    TRUTH_COLUMNS,
};
use crate::sensor::{Beacon, Measurements, Problem, MIN_BEACONS, UNIT_TOLERANCE};
use nalgebra::{DMatrix, DVector, Vector3, Vector6};
use std::collections::HashMap;
use std::path::Path;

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

    /// True when the record has no text in column `name` (or no such
    /// column).
    fn is_empty_cell(&self, rec: &csv::StringRecord, name: &str) -> bool {
        let idx = self.cols.get(name).copied().unwrap_or(usize::MAX);
        rec.get(idx).is_none_or(|t| t.trim().is_empty())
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

/// One problem-level line: H's row, y, sigma (diagonal form) or the
/// weight cells `w1..wK` (full form), and its line number.
struct ProblemRow {
    h: [f64; 6],
    y: f64,
    sigma: Option<f64>,
    w: Vec<Option<f64>>,
    line: u64,
}

/// The weight columns `w1` .. `wK` of the header (K = 0 without them; the
/// run stops at the first missing index).
fn weight_columns(t: &Table) -> Vec<String> {
    (1..)
        .map(|j| format!("{PROBLEM_W_PREFIX}{j}"))
        .take_while(|c| t.cols.contains_key(c.as_str()))
        .collect()
}

fn read_problem(t: &Table) -> Result<InputSet, CsvError> {
    let mut g: Grouper<ProblemRow> = Grouper::new();
    const H: [&str; 6] = ["h1", "h2", "h3", "h4", "h5", "h6"];
    let wcols = weight_columns(t);
    for (line, rec) in &t.records {
        let line = *line;
        let sample = t.u64(line, rec, "sample")?;
        let row = t.u64(line, rec, "row")?;
        let mut h = [0.0; 6];
        for (j, name) in H.iter().enumerate() {
            h[j] = t.f64(line, rec, name)?;
        }
        let y = t.f64(line, rec, "y")?;
        let mut w = Vec::with_capacity(wcols.len());
        for c in &wcols {
            w.push(if t.is_empty_cell(rec, c) {
                None
            } else {
                Some(t.f64(line, rec, c)?)
            });
        }
        let full = w.iter().any(Option::is_some);
        if !full && !wcols.is_empty() && t.is_empty_cell(rec, "sigma") {
            return Err(t.err(
                line,
                "sigma",
                CsvErrorKind::Weights("a row needs sigma or the w cells of a full W".into()),
            ));
        }
        let sigma = if full {
            if !t.is_empty_cell(rec, "sigma") {
                return Err(t.err(
                    line,
                    "sigma",
                    CsvErrorKind::Weights(
                        "a row gives either sigma or the w cells of a full W, not both".into(),
                    ),
                ));
            }
            None
        } else {
            Some(t.sigma(line, rec)?)
        };
        g.push(
            t,
            line,
            sample,
            ("row", row),
            ProblemRow {
                h,
                y,
                sigma,
                w,
                line,
            },
        )?;
    }
    let mut out = Vec::new();
    for (s, rows) in g.finish(t)? {
        let first = rows.first().map_or(0, |r| r.line);
        let n = rows.len();
        let h: Vec<[f64; 6]> = rows.iter().map(|r| r.h).collect();
        let y: Vec<f64> = rows.iter().map(|r| r.y).collect();
        let to_err = |e: crate::sensor::ModelError| CsvError {
            file: t.file.clone(),
            line: first,
            column: None,
            kind: CsvErrorKind::Parse(format!("sample {s}: {e}")),
        };
        let p = if rows[0].sigma.is_some() {
            if let Some(r) = rows.iter().find(|r| r.sigma.is_none()) {
                return Err(t.err(
                    r.line,
                    "sigma",
                    CsvErrorKind::Weights(format!(
                        "sample {s} gives sigma on line {first} and a full W's row here"
                    )),
                ));
            }
            let sigma: Vec<f64> = rows.iter().filter_map(|r| r.sigma).collect();
            // Every field was validated above, so this cannot fail; map the
            // error anyway rather than unwrap.
            Problem::from_rows(&h, &y, &sigma).map_err(to_err)?
        } else {
            if n > wcols.len() {
                let c = format!("{PROBLEM_W_PREFIX}{}", wcols.len() + 1);
                return Err(CsvError {
                    file: t.file.clone(),
                    line: first,
                    column: None,
                    kind: CsvErrorKind::Weights(format!(
                        "sample {s} has {n} rows but the header has no column {c}"
                    )),
                });
            }
            let mut w = DMatrix::zeros(n, n);
            for (i, r) in rows.iter().enumerate() {
                if r.sigma.is_some() {
                    return Err(t.err(
                        r.line,
                        "sigma",
                        CsvErrorKind::Weights(format!(
                            "sample {s} gives a full W's row on line {first} and sigma here"
                        )),
                    ));
                }
                for (j, c) in wcols.iter().enumerate() {
                    match (j < n, r.w[j]) {
                        (true, Some(v)) => w[(i, j)] = v,
                        (true, None) => {
                            return Err(t.err(r.line, c, CsvErrorKind::MissingField));
                        }
                        (false, Some(_)) => {
                            return Err(t.err(
                                r.line,
                                c,
                                CsvErrorKind::Weights(format!(
                                    "sample {s} has {n} rows: {c} must be empty"
                                )),
                            ));
                        }
                        (false, None) => {}
                    }
                }
            }
            // W as the core and the f64 reference will both see it: exactly
            // symmetric (the core reads the upper triangle only), with a
            // positive diagonal; each fault located at its cell
            for (i, r) in rows.iter().enumerate() {
                if w[(i, i)] <= 0.0 {
                    return Err(t.err(
                        r.line,
                        &format!("{PROBLEM_W_PREFIX}{}", i + 1),
                        CsvErrorKind::Weights(format!(
                            "the diagonal weight W[{i}][{i}] = {} is not positive",
                            w[(i, i)]
                        )),
                    ));
                }
                for j in 0..i {
                    if w[(i, j)] != w[(j, i)] {
                        return Err(t.err(
                            r.line,
                            &format!("{PROBLEM_W_PREFIX}{}", j + 1),
                            CsvErrorKind::Weights(format!(
                                "W is not symmetric: W[{i}][{j}] = {} here, W[{j}][{i}] = {} on line {}",
                                w[(i, j)],
                                w[(j, i)],
                                rows[j].line
                            )),
                        ));
                    }
                }
            }
            let h = DMatrix::from_fn(n, 6, |i, j| h[i][j]);
            Problem::from_parts(h, DVector::from_column_slice(&y), w).map_err(to_err)?
        };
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
