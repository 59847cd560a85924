//! Unit tests of the CSV module: format detection, reading in any column
//! order, bit-exact round trips of every format, and the reported errors.

use super::*;
use nalgebra::Vector3;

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
fn problem_round_trip_diagonal_and_full_w() {
    let rows = [[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]; 6];
    let p = Problem::from_rows(&rows, &[0.1; 6], &[0.5, 1.0, 2.0, 0.25, 3.0, 1e-3]).expect("valid");
    let text = problem_csv_string(&[(9, p.clone())]).expect("diagonal");
    // (diagonal samples only: the plain ten-column header)
    assert_eq!(
        text.lines().next(),
        Some(PROBLEM_COLUMNS.join(",").as_str())
    );
    let InputSet::Problem(v) = read_input_str("p", &text).expect("valid") else {
        panic!()
    };
    assert_eq!(v[0].0, 9);
    assert_eq!(v[0].1.h, p.h);
    assert_eq!(v[0].1.y, p.y);
    // 1/sigma^2 then 1/sqrt round trip: equal to within an ulp or two.
    assert!((&v[0].1.w - &p.w).amax() < 1e-15 * p.w.amax());
    // a full W beside a diagonal sample of 7 rows: w1..w6, bit for bit
    let mut q = p.clone();
    q.w[(0, 1)] = -0.3;
    q.w[(1, 0)] = -0.3;
    q.w[(5, 2)] = 1.0 / 3.0;
    q.w[(2, 5)] = 1.0 / 3.0;
    let rows7 = [[0.5, -1.0, 0.0, 2.0, 1e-7, 3.0]; 7];
    let d7 = Problem::from_rows(&rows7, &[0.2; 7], &[1.0; 7]).expect("valid");
    let text = problem_csv_string(&[(1, q.clone()), (2, d7.clone())]).expect("full W");
    let header = text.lines().next().unwrap_or_default();
    assert!(header.ends_with(",sigma,w1,w2,w3,w4,w5,w6"), "{header}");
    let InputSet::Problem(v) = read_input_str("p", &text).expect("valid") else {
        panic!()
    };
    assert_eq!((v[0].1.h.clone(), v[0].1.y.clone()), (q.h, q.y));
    assert_eq!(v[0].1.w, q.w, "W bit for bit");
    assert!(!v[0].1.is_diagonal());
    assert!(v[1].1.is_diagonal() && v[1].1.n() == 7);
    assert!((&v[1].1.w - &d7.w).amax() < 1e-15);
}

/// The lines of `problem_csv_string` for one full-W sample of 6 rows.
fn full_w_lines() -> Vec<String> {
    let rows = [[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]; 6];
    let mut p = Problem::from_rows(&rows, &[0.1; 6], &[1.0; 6]).expect("valid");
    p.w[(0, 1)] = 0.25;
    p.w[(1, 0)] = 0.25;
    let text = problem_csv_string(&[(4, p)]).expect("full W");
    text.lines().map(str::to_string).collect()
}

fn set_cell(lines: &mut [String], line: usize, col: usize, value: &str) {
    let mut f: Vec<String> = lines[line - 1].split(',').map(str::to_string).collect();
    f[col - 1] = value.to_string();
    lines[line - 1] = f.join(",");
}

#[test]
fn full_w_errors_are_located() {
    let read = |lines: &[String]| read_input_str("f.csv", &(lines.join("\n") + "\n"));
    assert!(read(&full_w_lines()).is_ok());
    // (columns: sigma 10, w1 11 .. w6 16; data lines 2..7)
    let mut l = full_w_lines();
    set_cell(&mut l, 3, 10, "0.5");
    let e = read(&l).expect_err("sigma and w on one row");
    assert_eq!(
        (e.line, e.column.as_ref().map(|c| c.index)),
        (3, Some(10)),
        "{e}"
    );
    assert!(matches!(e.kind, CsvErrorKind::Weights(_)), "{e}");
    let mut l = full_w_lines();
    set_cell(&mut l, 4, 13, "");
    let e = read(&l).expect_err("a missing w cell");
    assert_eq!(
        (e.line, e.column.as_ref().map(|c| c.name.as_str())),
        (4, Some("w3")),
        "{e}"
    );
    assert_eq!(e.kind, CsvErrorKind::MissingField, "{e}");
    // (row 3, line 5: W[3][1] = 0.7 against W[1][3] = 0 on line 3), also
    // for a difference far below any tolerance
    for v in ["0.7", "1e-300"] {
        let mut l = full_w_lines();
        set_cell(&mut l, 5, 12, v);
        let e = read(&l).expect_err("W not symmetric");
        assert_eq!(
            (e.line, e.column.as_ref().map(|c| c.name.as_str())),
            (5, Some("w2")),
            "{e}"
        );
        assert!(e.to_string().contains("on line 3"), "{e}");
    }
    let mut l = full_w_lines();
    set_cell(&mut l, 4, 13, "-1");
    let e = read(&l).expect_err("a negative diagonal weight");
    assert_eq!(
        (e.line, e.column.as_ref().map(|c| c.name.as_str())),
        (4, Some("w3")),
        "{e}"
    );
    assert!(matches!(e.kind, CsvErrorKind::Weights(_)), "{e}");
    // a row with neither form
    let mut l = full_w_lines();
    for c in 11..=16 {
        set_cell(&mut l, 6, c, "");
    }
    let e = read(&l).expect_err("no weights");
    assert_eq!(
        (e.line, e.column.as_ref().map(|c| c.index)),
        (6, Some(10)),
        "{e}"
    );
    assert!(matches!(e.kind, CsvErrorKind::Weights(_)), "{e}");
    // more rows than the header's w columns (w6 dropped from the header)
    let l: Vec<String> = full_w_lines()
        .iter()
        .map(|line| {
            line.rsplit_once(',')
                .map_or(line.clone(), |(a, _)| a.to_string())
        })
        .collect();
    let e = read(&l).expect_err("6 rows, w1..w5");
    assert!(e.to_string().contains("no column w6"), "{e}");
    let mut l = full_w_lines();
    set_cell(&mut l, 6, 15, "nan");
    let e = read(&l).expect_err("a NaN weight");
    assert_eq!(
        (e.line, e.column.as_ref().map(|c| c.index)),
        (6, Some(15)),
        "{e}"
    );
    // a diagonal row inside a full-W sample
    let mut l = full_w_lines();
    for c in 11..=16 {
        set_cell(&mut l, 7, c, "");
    }
    set_cell(&mut l, 7, 10, "1e0");
    let e = read(&l).expect_err("mixed forms");
    assert_eq!(
        (e.line, e.column.as_ref().map(|c| c.index)),
        (7, Some(10)),
        "{e}"
    );
    assert!(matches!(e.kind, CsvErrorKind::Weights(_)), "{e}");
    // a w cell beyond the sample's rows (a 7th column w7)
    let mut l = full_w_lines();
    l[0] += ",w7";
    for (i, line) in l.iter_mut().enumerate().skip(1) {
        line.push_str(if i == 2 { ",1" } else { "," });
    }
    let e = read(&l).expect_err("w7 for 6 rows");
    assert_eq!(
        (e.line, e.column.as_ref().map(|c| c.name.as_str())),
        (3, Some("w7")),
        "{e}"
    );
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
