//! The writers: the float format [`fmt_f64`], the string writers of the
//! four formats and the atomic file writers ([`write_atomic`] and its
//! per-format callers).

use super::{
    CsvError, CsvErrorKind, EstimateRow, TruthRow, ESTIMATE_COLUMNS, PROBLEM_COLUMNS,
    PROBLEM_W_PREFIX, SENSOR_COLUMNS, TRUTH_COLUMNS,
};
use crate::sensor::{Measurements, Problem};
use std::path::Path;

/// The float format of every writer: shortest round-trip, exponent form.
pub fn fmt_f64(x: f64) -> String {
    format!("{x:e}")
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

/// Problem-level CSV text (rows numbered 0..N-1). A diagonal `W` is
/// written as `sigma`; when some sample's `W` is not diagonal, the header
/// gains `w1` .. `wK` (K the largest such sample's N) and those samples
/// give W's rows there, with `sigma` empty. A file of diagonal samples only
/// is the plain ten-column format.
pub fn problem_csv_string(samples: &[(u64, Problem)]) -> Result<String, CsvError> {
    let k = samples
        .iter()
        .filter(|(_, p)| !p.is_diagonal())
        .map(|(_, p)| p.n())
        .max()
        .unwrap_or(0);
    let mut header: Vec<String> = PROBLEM_COLUMNS.iter().map(|c| c.to_string()).collect();
    header.extend((1..=k).map(|j| format!("{PROBLEM_W_PREFIX}{j}")));
    let mut s = header.join(",") + "\n";
    for (id, p) in samples {
        if p.w.nrows() != p.n() || p.w.ncols() != p.n() {
            return Err(CsvError::whole(
                "<problem-level output>",
                CsvErrorKind::Unrepresentable(format!(
                    "sample {id}: W is {} x {} for {} rows",
                    p.w.nrows(),
                    p.w.ncols(),
                    p.n()
                )),
            ));
        }
        let sigma = p.diag_sigma();
        for i in 0..p.n() {
            let mut f = vec![id.to_string(), i.to_string()];
            f.extend((0..p.h.ncols()).map(|j| fmt_f64(p.h[(i, j)])));
            f.push(fmt_f64(p.y[i]));
            match &sigma {
                Some(sd) => {
                    f.push(fmt_f64(sd[i]));
                    f.extend((0..k).map(|_| String::new()));
                }
                None => {
                    f.push(String::new());
                    f.extend((0..k).map(|j| {
                        if j < p.n() {
                            fmt_f64(p.w[(i, j)])
                        } else {
                            String::new()
                        }
                    }));
                }
            }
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
