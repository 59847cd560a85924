//! Malformed CSV input is rejected with an error naming the file, the line
//! (1-based, as in the file), the column (name and 1-based index) and what
//! is wrong: one test per kind of defect, for both input formats.

use ivisnav_model::csvio::{
    read_input, read_input_str, read_truth_str, CsvError, CsvErrorKind, InputSet, PROBLEM_COLUMNS,
    SENSOR_COLUMNS,
};

/// A valid sensor-level file: `samples` samples of 6 beacons.
fn sensor_lines(samples: usize) -> Vec<String> {
    let mut v = vec![SENSOR_COLUMNS.join(",")];
    for s in 0..samples {
        for b in 1..=6 {
            v.push(format!("{s},{b},0.6,0.8,0,0.1,0.2,0.{b},1.5e-2,7.5e-4"));
        }
    }
    v
}

/// A valid problem-level file.
fn problem_lines(samples: usize) -> Vec<String> {
    let mut v = vec![PROBLEM_COLUMNS.join(",")];
    for s in 0..samples {
        for r in 0..6 {
            v.push(format!("{s},{r},1,0,0,0,0.{r},0,0.01,1e-3"));
        }
    }
    v
}

fn text(lines: &[String]) -> String {
    lines.join("\n") + "\n"
}

/// Replace field `col` (0-based) of line `line` (1-based).
fn set_field(lines: &mut [String], line: usize, col: usize, value: &str) {
    let mut f: Vec<String> = lines[line - 1].split(',').map(str::to_string).collect();
    f[col] = value.to_string();
    lines[line - 1] = f.join(",");
}

fn err(name: &str, lines: &[String]) -> CsvError {
    match read_input_str(name, &text(lines)) {
        Ok(_) => panic!("{name}: accepted malformed input"),
        Err(e) => e,
    }
}

/// The message names file, line and column as documented.
fn assert_location(e: &CsvError, file: &str, line: u64, col: usize, name: &str) {
    let msg = e.to_string();
    assert_eq!(e.file, file, "{msg}");
    assert_eq!(e.line, line, "{msg}");
    let c = e
        .column
        .as_ref()
        .unwrap_or_else(|| panic!("no column: {msg}"));
    assert_eq!((c.index, c.name.as_str()), (col, name), "{msg}");
    assert!(msg.starts_with(file), "{msg}");
    assert!(msg.contains(&format!("line {line}")), "{msg}");
    assert!(msg.contains(&format!("column {col} ({name})")), "{msg}");
}

#[test]
fn valid_inputs_parse() {
    let InputSet::Sensor(s) = read_input_str("s.csv", &text(&sensor_lines(3))).expect("valid")
    else {
        panic!()
    };
    assert_eq!(s.len(), 3);
    let InputSet::Problem(p) = read_input_str("p.csv", &text(&problem_lines(2))).expect("valid")
    else {
        panic!()
    };
    assert_eq!(p.len(), 2);
}

#[test]
fn missing_column_in_header() {
    // Drop rho_y (documented position 7) from the header and every row.
    let lines: Vec<String> = sensor_lines(1)
        .iter()
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f.remove(6);
            f.join(",")
        })
        .collect();
    let e = err("nocol.csv", &lines);
    assert!(matches!(e.kind, CsvErrorKind::MissingColumn { .. }), "{e}");
    assert_location(&e, "nocol.csv", 1, 7, "rho_y");
    assert!(e.to_string().contains("missing column"), "{e}");
    // Problem level: no y column.
    let lines: Vec<String> = problem_lines(1)
        .iter()
        .map(|l| {
            let mut f: Vec<&str> = l.split(',').collect();
            f.remove(8);
            f.join(",")
        })
        .collect();
    let e = err("noy.csv", &lines);
    assert!(matches!(e.kind, CsvErrorKind::MissingColumn { .. }), "{e}");
    assert_location(&e, "noy.csv", 1, 9, "y");
}

#[test]
fn missing_field_in_a_row() {
    let mut lines = sensor_lines(2);
    // Line 9 loses its last two fields (dphi, sigma).
    let f: Vec<&str> = lines[8].split(',').collect();
    lines[8] = f[..8].join(",");
    let e = err("short.csv", &lines);
    assert_eq!(e.kind, CsvErrorKind::MissingField, "{e}");
    assert_location(&e, "short.csv", 9, 9, "dphi");
    // An empty field is missing too.
    let mut lines = problem_lines(1);
    set_field(&mut lines, 4, 5, "");
    let e = err("empty.csv", &lines);
    assert_eq!(e.kind, CsvErrorKind::MissingField, "{e}");
    assert_location(&e, "empty.csv", 4, 6, "h4");
}

#[test]
fn non_number() {
    let mut lines = sensor_lines(2);
    set_field(&mut lines, 10, 8, "fast");
    let e = err("nan.csv", &lines);
    assert_eq!(
        e.kind,
        CsvErrorKind::NotANumber {
            text: "fast".into()
        },
        "{e}"
    );
    assert_location(&e, "nan.csv", 10, 9, "dphi");
    assert!(e.to_string().contains("not a number: `fast`"), "{e}");
    let mut lines = problem_lines(1);
    set_field(&mut lines, 2, 2, "1.0.0");
    let e = err("p.csv", &lines);
    assert!(matches!(e.kind, CsvErrorKind::NotANumber { .. }), "{e}");
    assert_location(&e, "p.csv", 2, 3, "h1");
    // Integer columns.
    let mut lines = sensor_lines(1);
    set_field(&mut lines, 3, 0, "1.5");
    let e = err("s.csv", &lines);
    assert!(matches!(e.kind, CsvErrorKind::NotAnInteger { .. }), "{e}");
    assert_location(&e, "s.csv", 3, 1, "sample");
    let mut lines = problem_lines(1);
    set_field(&mut lines, 5, 1, "-1");
    let e = err("p.csv", &lines);
    assert!(matches!(e.kind, CsvErrorKind::NotAnInteger { .. }), "{e}");
    assert_location(&e, "p.csv", 5, 2, "row");
}

#[test]
fn nan_and_infinity() {
    for (bad, col, name) in [
        ("NaN", 3, "rhat_y"),
        ("nan", 5, "rho_x"),
        ("inf", 8, "dphi"),
        ("-Infinity", 7, "rho_z"),
        ("1e999", 9, "sigma"),
    ] {
        let mut lines = sensor_lines(1);
        set_field(&mut lines, 5, col, bad);
        let e = err("inf.csv", &lines);
        assert_eq!(e.kind, CsvErrorKind::NotFinite { text: bad.into() }, "{e}");
        assert_location(&e, "inf.csv", 5, col + 1, name);
        assert!(e.to_string().contains("not finite"), "{e}");
    }
    let mut lines = problem_lines(1);
    set_field(&mut lines, 7, 8, "NaN");
    let e = err("p.csv", &lines);
    assert!(matches!(e.kind, CsvErrorKind::NotFinite { .. }), "{e}");
    assert_location(&e, "p.csv", 7, 9, "y");
}

#[test]
fn sigma_not_positive() {
    for bad in ["0", "-7.5e-4", "-0"] {
        let mut lines = sensor_lines(2);
        set_field(&mut lines, 12, 9, bad);
        let e = err("sig.csv", &lines);
        assert!(
            matches!(e.kind, CsvErrorKind::NonPositiveSigma { .. }),
            "{e}"
        );
        assert_location(&e, "sig.csv", 12, 10, "sigma");
        assert!(e.to_string().contains("must be > 0"), "{e}");
    }
    let mut lines = problem_lines(1);
    set_field(&mut lines, 3, 9, "0.0");
    let e = err("p.csv", &lines);
    assert!(
        matches!(e.kind, CsvErrorKind::NonPositiveSigma { .. }),
        "{e}"
    );
    assert_location(&e, "p.csv", 3, 10, "sigma");
}

#[test]
fn zero_and_non_unit_direction() {
    let mut lines = sensor_lines(1);
    for c in 2..5 {
        set_field(&mut lines, 6, c, "0");
    }
    let e = err("zero.csv", &lines);
    assert_eq!(e.kind, CsvErrorKind::ZeroDirection, "{e}");
    assert_location(&e, "zero.csv", 6, 3, "rhat_x");
    assert!(e.to_string().contains("zero vector"), "{e}");
    // Table I as published (norm 1.0355 for beacon 2) is refused: the model
    // needs unit directions and silently normalising would hide a mistake.
    let mut lines = sensor_lines(1);
    set_field(&mut lines, 3, 2, "0.8927");
    set_field(&mut lines, 3, 3, "-0.5082");
    set_field(&mut lines, 3, 4, "0.1304");
    let e = err("unit.csv", &lines);
    assert!(
        matches!(e.kind, CsvErrorKind::NonUnitDirection { .. }),
        "{e}"
    );
    assert_location(&e, "unit.csv", 3, 3, "rhat_x");
}

#[test]
fn too_few_rows_in_a_sample() {
    // Sample 1 (lines 8 to 13) loses its last row: the error points at the
    // first row of the sample.
    let mut lines = sensor_lines(3);
    lines.remove(12);
    let e = err("few.csv", &lines);
    assert!(
        matches!(
            e.kind,
            CsvErrorKind::TooFewRows {
                sample: 1,
                rows: 5,
                first_line: 8,
                last_line: 12
            }
        ),
        "{e}"
    );
    assert_location(&e, "few.csv", 8, 1, "sample");
    assert!(e.to_string().contains("at least 6"), "{e}");
    // The last sample of a file is checked too.
    let mut lines = problem_lines(2);
    lines.pop();
    let e = err("p.csv", &lines);
    assert!(
        matches!(e.kind, CsvErrorKind::TooFewRows { sample: 1, .. }),
        "{e}"
    );
    assert_location(&e, "p.csv", 8, 1, "sample");
}

#[test]
fn non_contiguous_sample() {
    // Rows of sample 0, then 1, then sample 0 again at line 14.
    let mut lines = sensor_lines(3);
    for i in 14..=19 {
        set_field(&mut lines, i, 0, "0");
    }
    let e = err("split.csv", &lines);
    assert_eq!(
        e.kind,
        CsvErrorKind::NonContiguousSample {
            sample: 0,
            previous_line: 7
        },
        "{e}"
    );
    assert_location(&e, "split.csv", 14, 1, "sample");
    assert!(e.to_string().contains("contiguous"), "{e}");
    // Interleaved problem rows.
    let mut lines = problem_lines(2);
    lines.swap(6, 7);
    let e = err("p.csv", &lines);
    assert!(
        matches!(
            e.kind,
            CsvErrorKind::TooFewRows { .. } | CsvErrorKind::NonContiguousSample { .. }
        ),
        "{e}"
    );
    assert_eq!(e.line, 2, "{e}");
}

#[test]
fn unknown_header_and_real_file_name() {
    let e = read_input_str("x.csv", "a,b,c\n1,2,3\n").unwrap_err();
    assert!(matches!(e.kind, CsvErrorKind::UnknownFormat { .. }), "{e}");
    assert_eq!(e.line, 1);
    // Errors from a file carry its path.
    let dir = std::env::temp_dir().join(format!("ivisnav-csv-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("bad_input.csv");
    let mut lines = sensor_lines(1);
    set_field(&mut lines, 4, 8, "oops");
    std::fs::write(&path, text(&lines)).expect("write");
    let e = read_input(&path).unwrap_err();
    let shown = path.display().to_string();
    assert_location(&e, &shown, 4, 9, "dphi");
    let e = read_input(&dir.join("absent.csv")).unwrap_err();
    assert!(matches!(e.kind, CsvErrorKind::Io(_)), "{e}");
    std::fs::remove_dir_all(&dir).expect("cleanup");
}

#[test]
fn truth_errors_are_located() {
    let t = "sample,t,vx,vy,vz,wx,wy,wz\n0,0,0,0,0,0,0,0\n1,1e-3,0,0,x,0,0,0\n";
    let e = read_truth_str("truth.csv", t).unwrap_err();
    assert_location(&e, "truth.csv", 3, 5, "vz");
}
