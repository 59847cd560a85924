//! The functional coverage of a campaign: every committed case's
//! [`ProblemSample`] into the [`groups::PROBLEM`] group of the project's
//! coverage model, in case order, and the files under `--out`.
//!
//! - `coverage.json`: model and counts ([`Coverage::write`], atomic),
//!   written before each checkpoint and at the end; `ivisnav coverage
//!   merge` adds the files of several shards;
//! - `coverage.txt`: the text report, at the end;
//! - `coverage.png`: the crosses as heat maps, at the end (a missing font
//!   is a warning, not an error: the JSON and the text are the record).
//!
//! `cases.csv` is the source of truth: its last five columns are the
//! features, and `--resume` rebuilds the coverage from the lines the
//! checkpoint covers ([`rebuild`]), so a campaign killed between the
//! coverage file and the checkpoint counts no case twice.

use std::path::Path;

use ivisnav_model::funcov::{groups, Coverage};

use super::{FuzzError, ProblemSample, FAILED};
use crate::campaign::{io_err, write_atomic};

/// The coverage file under `--out`.
pub const COVERAGE_JSON: &str = "coverage.json";
/// The text report under `--out`.
pub const COVERAGE_TXT: &str = "coverage.txt";
/// The heat maps under `--out`.
pub const COVERAGE_PNG: &str = "coverage.png";

/// The columns of `cases.csv` a sample is read from (0-based).
const FAMILY: usize = 2;
const ROWS: usize = 3;
const VERDICT: usize = 5;
const OUTCOME: usize = 6;
const COND_EQ: usize = 12;
const W: usize = 13;
const SPREAD: usize = 14;
const XMAG: usize = 15;
const PASSES: usize = 16;
const COLUMNS: usize = 17;

/// The column names of `cases.csv`, by index.
fn column_name(i: usize) -> &'static str {
    super::CASES_HEADER.split(',').nth(i).unwrap_or("?")
}

/// The sample that line `lineno` (1-based) of `path` records.
pub fn sample_of_line(path: &Path, lineno: usize, line: &str) -> Result<ProblemSample, FuzzError> {
    let f: Vec<&str> = line.split(',').collect();
    let bad = |column: usize, msg: String| FuzzError::Record {
        path: path.to_path_buf(),
        line: lineno,
        column: column + 1,
        field: column_name(column),
        msg,
    };
    if f.len() != COLUMNS {
        return Err(bad(
            f.len().min(COLUMNS - 1),
            format!("{} fields, expected {COLUMNS}", f.len()),
        ));
    }
    let num = |i: usize| -> Result<f64, FuzzError> {
        f[i].parse::<f64>()
            .map_err(|_| bad(i, format!("`{}` is not a number", f[i])))
    };
    let family = f[FAMILY];
    if !groups::FAMILIES.contains(&family) {
        return Err(bad(FAMILY, format!("unknown family `{family}`")));
    }
    let rows = f[ROWS]
        .parse::<usize>()
        .map_err(|_| bad(ROWS, format!("`{}` is not a row count", f[ROWS])))?;
    let w_full = match f[W] {
        "full" => true,
        "diag" => false,
        o => return Err(bad(W, format!("`{o}` is neither `diag` nor `full`"))),
    };
    let outcome = match f[VERDICT] {
        "ok" => f[OUTCOME].to_string(),
        "fail" => FAILED.to_string(),
        o => return Err(bad(VERDICT, format!("`{o}` is neither `ok` nor `fail`"))),
    };
    let passes = if f[PASSES].is_empty() {
        None
    } else {
        Some(
            f[PASSES]
                .parse::<usize>()
                .map_err(|_| bad(PASSES, format!("`{}` is not a count", f[PASSES])))?,
        )
    };
    Ok(ProblemSample {
        family: family.to_string(),
        rows,
        w_full,
        cond_eq: num(COND_EQ)?,
        spread: num(SPREAD)?,
        xmag: num(XMAG)?,
        outcome: Some(outcome),
        passes,
    })
}

/// The coverage of the case lines of `cases.csv` at `path` (after the
/// header).
pub fn rebuild(path: &Path) -> Result<Coverage, FuzzError> {
    let text = std::fs::read_to_string(path).map_err(|e| io_err(path, e))?;
    let mut cov = groups::coverage();
    for (i, line) in text.lines().enumerate().skip(1) {
        sample_of_line(path, i + 1, line)?.sample_into(&mut cov)?;
    }
    Ok(cov)
}

/// Writes `coverage.json` into `dir` (atomically).
pub fn write_json(dir: &Path, cov: &Coverage) -> Result<(), FuzzError> {
    cov.write(&dir.join(COVERAGE_JSON))?;
    Ok(())
}

/// Writes the three files into `dir`; a heat map that cannot be drawn (no
/// font) is reported on stderr and left out.
pub fn write_all(dir: &Path, cov: &Coverage) -> Result<(), FuzzError> {
    write_json(dir, cov)?;
    write_atomic(&dir.join(COVERAGE_TXT), &cov.report_text())?;
    if let Err(e) = crate::funcov_plot::write_cross_heatmaps(cov, &dir.join(COVERAGE_PNG)) {
        eprintln!("ivisnav: warning: no {COVERAGE_PNG}: {e}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const LINE: &str =
        "3,99,paper_like,7,ivisnav_top_n8,ok,solved,221,00ff,1e-7,1e-5,12,3.5e6,full,12.5,0.75,3";

    #[test]
    fn a_line_reads_back_as_its_sample() {
        let s = sample_of_line(Path::new("c.csv"), 2, LINE).expect("parses");
        assert_eq!(s.family, "paper_like");
        assert_eq!(s.rows, 7);
        assert!(s.w_full);
        assert_eq!(s.cond_eq, 3.5e6);
        assert_eq!(s.outcome.as_deref(), Some("solved"));
        assert_eq!(s.passes, Some(3));
        let failed = LINE.replace(",ok,solved,", ",fail,mismatch,");
        let s = sample_of_line(Path::new("c.csv"), 2, &failed).expect("parses");
        assert_eq!(s.outcome.as_deref(), Some(FAILED));
    }

    #[test]
    fn a_bad_field_is_named_by_line_and_column() {
        let e = sample_of_line(Path::new("c.csv"), 5, &LINE.replace(",full,", ",half,"))
            .expect_err("bad w");
        let m = e.to_string();
        assert!(m.contains("c.csv, line 5, column 14 (`w`)"), "{m}");
        let e = sample_of_line(Path::new("c.csv"), 5, "1,2,3").expect_err("short");
        assert!(e.to_string().contains("3 fields, expected 17"), "{e}");
        let e = sample_of_line(Path::new("c.csv"), 5, &LINE.replace(",3.5e6,", ",x,"))
            .expect_err("bad cond");
        assert!(e.to_string().contains("`cond_eq`"), "{e}");
    }
}
