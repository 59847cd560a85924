//! The `ivisnav` command end to end (assert_cmd): success paths and the
//! bad-input paths with their exit codes and messages.

use assert_cmd::Command;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn ivisnav() -> Command {
    let mut c = Command::cargo_bin("ivisnav").expect("binary");
    c.current_dir(root());
    c
}

fn inv() -> usize {
    ivisnav_model::fpe::programs().expect("schedule")[0].len()
}

/// CYCLES of a clean N = 6 run with a diagonal W (the bench-top's):
/// CONFIG2's full-W figure less the N^2 - N = 30 terms P1 skips, plus the
/// START write's cycle.
fn clean_diag_cycles() -> u64 {
    ivisnav_model::core_model::nominal_latency(&Default::default(), inv()) - 30 + 1
}

fn first_samples(k: usize) -> String {
    let text = std::fs::read_to_string(root().join("vectors/benchtop.csv")).expect("vectors");
    text.lines().take(1 + 6 * k).collect::<Vec<_>>().join("\n") + "\n"
}

#[test]
fn benchtop_on_the_model_backend_prints_the_report() {
    let out = ivisnav()
        .args(["benchtop", "--backend", "model"])
        .output()
        .expect("run");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(
        s.contains("core vs bit-true model: 0 mismatches of 2000 samples"),
        "{s}"
    );
    let lat = clean_diag_cycles();
    assert!(s.contains(&format!("latency: {lat}..{lat} cycles")), "{s}");
}

#[test]
fn solve_writes_the_documented_csv_atomically() {
    let dir = tempfile::tempdir().expect("tmp");
    let input = dir.path().join("in.csv");
    std::fs::write(&input, first_samples(3)).expect("write");
    let output = dir.path().join("out.csv");
    ivisnav()
        .args(["solve", "--backend", "rtl", "--input"])
        .arg(&input)
        .arg("--output")
        .arg(&output)
        .assert()
        .success();
    let text = std::fs::read_to_string(&output).expect("output");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("sample,vx,vy,vz,wx,wy,wz,status,solver,cycles,sigma_vx,sigma_vy,sigma_vz,sigma_wx,sigma_wy,sigma_wz,core_runs")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 3);
    for r in rows {
        let f: Vec<&str> = r.split(',').collect();
        assert_eq!(f[7], "ok");
        assert_eq!(f[8], "core", "a bench-top sample is the core's");
        assert_eq!(f[16], "1", "in one run: precise without refinement");
        let lat = clean_diag_cycles();
        assert_eq!(f[9], lat.to_string());
    }
    // nothing but the output was left in the directory
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .expect("dir")
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
}

#[test]
fn bad_input_names_file_line_and_column_and_exits_1() {
    let dir = tempfile::tempdir().expect("tmp");
    let input = dir.path().join("bad.csv");
    std::fs::write(
        &input,
        "sample,beacon,rhat_x,rhat_y,rhat_z,rho_x,rho_y,rho_z,dphi,sigma\n0,1,1,0,0,0,0,0,fast,1\n",
    )
    .expect("write");
    let output = dir.path().join("out.csv");
    let out = ivisnav()
        .args(["solve", "--backend", "model", "--input"])
        .arg(&input)
        .arg("--output")
        .arg(&output)
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.csv, line 2, column 9 (dphi): not a number"),
        "{err}"
    );
    assert!(!output.exists(), "no partial output");
}

#[test]
fn missing_file_and_unwritable_output_exit_1() {
    let out = ivisnav()
        .args([
            "solve",
            "--backend",
            "model",
            "--input",
            "/nonexistent/in.csv",
        ])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/in.csv"));
    let dir = tempfile::tempdir().expect("tmp");
    let input = dir.path().join("in.csv");
    std::fs::write(&input, first_samples(1)).expect("write");
    let out = ivisnav()
        .args(["solve", "--backend", "model", "--input"])
        .arg(&input)
        .args(["--output", "/nonexistent-dir/out.csv"])
        .output()
        .expect("run");
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn singular_samples_exit_2_with_every_row_written() {
    let dir = tempfile::tempdir().expect("tmp");
    let input = dir.path().join("p.csv");
    // problem-level: sample 0 fine (identity-like), sample 1 with a zero column
    let mut text = String::from("sample,row,h1,h2,h3,h4,h5,h6,y,sigma\n");
    for s in 0..2 {
        for r in 0..6 {
            let mut h = [0.0f64; 6];
            h[r] = 1.0;
            if s == 1 {
                h[5] = 0.0;
                if r == 5 {
                    h[0] = 0.5;
                }
            }
            let cols: Vec<String> = h.iter().map(|v| v.to_string()).collect();
            text += &format!("{s},{r},{},0.1,0.01\n", cols.join(","));
        }
    }
    std::fs::write(&input, text).expect("write");
    let output = dir.path().join("out.csv");
    let out = ivisnav()
        .args(["solve", "--backend", "model", "--input"])
        .arg(&input)
        .arg("--output")
        .arg(&output)
        .output()
        .expect("run");
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(&output).expect("output");
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 2);
    assert!(rows[0].contains(",ok,core,"), "{}", rows[0]);
    // rank deficient in float64 too: the fallback's refusal
    assert!(rows[1].contains(",singular,ps,"), "{}", rows[1]);
}

#[test]
fn full_rank_beyond_binary32_is_solved_on_the_ps() {
    let dir = tempfile::tempdir().expect("tmp");
    let input = dir.path().join("p.csv");
    // columns 0 and 1 nearly parallel (rows [1, 1] and [1, 1 + 1e-4]):
    // cond of the equilibrated normal matrix ~16 / d^2 = 1.6e9, full rank;
    // x = (1, ..., 1)
    let mut text = String::from(
        "sample,row,h1,h2,h3,h4,h5,h6,y,sigma
",
    );
    for r in 0..6 {
        let mut h = [0.0f64; 6];
        match r {
            0 => h[..2].copy_from_slice(&[1.0, 1.0]),
            1 => h[..2].copy_from_slice(&[1.0, 1.0001]),
            _ => h[r] = 1.0,
        }
        let y: f64 = h.iter().sum();
        let cols: Vec<String> = h.iter().map(|v| v.to_string()).collect();
        text += &format!("0,{r},{},{y},0.01\n", cols.join(","));
    }
    std::fs::write(&input, text).expect("write");
    let run = |extra: &[&str]| {
        let output = dir.path().join("out.csv");
        let out = ivisnav()
            .args(["solve", "--backend", "model", "--input"])
            .arg(&input)
            .arg("--output")
            .arg(&output)
            .args(extra)
            .output()
            .expect("run");
        let csv = std::fs::read_to_string(&output).expect("output");
        (
            out.status.code(),
            csv.lines().nth(1).expect("row").to_string(),
        )
    };
    let (code, row) = run(&[]);
    assert_eq!(code, Some(0), "{row}");
    let f: Vec<&str> = row.split(',').collect();
    assert_eq!((f[7], f[8]), ("ok", "ps"), "{row}");
    // float64 on the unquantized problem: x = 1 to its rounding, cond 1.6e9
    // times 2^-52 is 4e-7 at most
    for v in &f[1..7] {
        let v: f64 = v.parse().expect("number");
        assert!((v - 1.0).abs() < 1e-6, "{row}");
    }
    // without the fallback, the core's own flag
    let (code, row) = run(&["--no-fallback"]);
    let f: Vec<&str> = row.split(',').collect();
    assert_eq!(f[8], "core", "{row}");
    // (cond_eq 1.6e9 is below the rank proof's 2^33: never `singular`)
    assert!(
        (f[7] == "breakdown" && code == Some(2))
            || (matches!(f[7], "ill_conditioned" | "uncertified") && code == Some(0)),
        "{row}"
    );
}

/// Runs `solve` on `text` (named bad.csv) with an output path, and returns
/// the exit code, stderr, and whether anything besides the input was left.
fn solve_text(text: &str, backend: &str) -> (Option<i32>, String, Vec<String>) {
    let dir = tempfile::tempdir().expect("tmp");
    let input = dir.path().join("bad.csv");
    std::fs::write(&input, text).expect("write");
    let output = dir.path().join("out.csv");
    let out = ivisnav()
        .args(["solve", "--backend", backend, "--input"])
        .arg(&input)
        .arg("--output")
        .arg(&output)
        .output()
        .expect("run");
    let left: Vec<String> = std::fs::read_dir(dir.path())
        .expect("dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n != "bad.csv")
        .collect();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        left,
    )
}

fn set_field(lines: &mut [String], line: usize, col: usize, value: &str) {
    let mut f: Vec<String> = lines[line - 1].split(',').map(str::to_string).collect();
    f[col] = value.to_string();
    lines[line - 1] = f.join(",");
}

/// Every kind of malformed input (csvio's error kinds): exit 1, the message
/// names the file, the line and the column, and no output file is left.
#[test]
fn every_malformed_kind_exits_1_naming_the_place_with_no_output() {
    let good: Vec<String> = first_samples(2).lines().map(str::to_string).collect();
    type Mutate = fn(&mut Vec<String>);
    let cases: [(&str, Mutate, &str); 10] = [
        (
            "missing column",
            |l| {
                for s in l.iter_mut() {
                    let cut = s.rfind(',').expect("comma");
                    s.truncate(cut);
                }
            },
            "bad.csv, line 1, column 10 (sigma): missing column",
        ),
        (
            "missing field",
            |l| {
                let cut = l[2].rfind(',').expect("comma");
                l[2].truncate(cut);
            },
            "bad.csv, line 3, column 10 (sigma): missing value",
        ),
        (
            "not a number",
            |l| set_field(l, 2, 8, "fast"),
            "bad.csv, line 2, column 9 (dphi): not a number",
        ),
        (
            "not finite",
            |l| set_field(l, 4, 8, "inf"),
            "bad.csv, line 4, column 9 (dphi): not finite",
        ),
        (
            "sigma not positive",
            |l| set_field(l, 5, 9, "0"),
            "bad.csv, line 5, column 10 (sigma): sigma = 0",
        ),
        (
            "zero direction",
            |l| {
                for c in 2..5 {
                    set_field(l, 6, c, "0");
                }
            },
            "bad.csv, line 6, column 3 (rhat_x)",
        ),
        (
            "non-unit direction",
            |l| set_field(l, 3, 2, "0.95"),
            "bad.csv, line 3, column 3 (rhat_x)",
        ),
        (
            "too few rows",
            |l| {
                l.remove(6);
            },
            "bad.csv, line 2, column 1 (sample): sample 0 has 5 rows",
        ),
        (
            "non-contiguous sample",
            |l| {
                let again = l[1].clone();
                l.push(again);
            },
            "bad.csv, line 14, column 1 (sample): sample 0 appears again",
        ),
        (
            "unknown header",
            |l| l[0] = "foo,bar".into(),
            "bad.csv, line 1: unrecognised header",
        ),
    ];
    for (what, mutate, want) in cases {
        let mut lines = good.clone();
        mutate(&mut lines);
        let (code, err, left) = solve_text(&(lines.join("\n") + "\n"), "model");
        assert_eq!(code, Some(1), "{what}: {err}");
        assert!(err.contains(want), "{what}: expected `{want}` in: {err}");
        assert!(left.is_empty(), "{what}: left {left:?}");
    }
}

fn problem_level(rows: usize) -> String {
    let mut t = String::from("sample,row,h1,h2,h3,h4,h5,h6,y,sigma\n");
    for r in 0..rows {
        let mut h = [0.1f64; 6];
        h[r % 6] = 1.0;
        if r >= 6 {
            h[(r + 1) % 6] = -0.7;
        }
        let cols: Vec<String> = h.iter().map(|v| v.to_string()).collect();
        t += &format!("0,{r},{},0.1,0.01\n", cols.join(","));
    }
    t
}

/// A sample with more beacons than any RTL build takes is refused with the
/// builds named; one of 7 runs on the N = 8 build (padded with a zero-weight
/// row) with that build's latency.
#[test]
fn wrong_n_for_the_build_exits_1_and_7_rows_use_the_n8_build() {
    let (code, err, left) = solve_text(&problem_level(9), "rtl");
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("no RTL build for N = 9 beacons") && err.contains("N = 8"),
        "{err}"
    );
    assert!(left.is_empty(), "left {left:?}");
    let (code, err, _) = solve_text(&problem_level(17), "model");
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("N = 17"), "{err}");

    let dir = tempfile::tempdir().expect("tmp");
    let input = dir.path().join("p7.csv");
    std::fs::write(&input, problem_level(7)).expect("write");
    let out = ivisnav()
        .args(["solve", "--backend", "rtl", "--input"])
        .arg(&input)
        .output()
        .expect("run");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let row: Vec<&str> = text.lines().nth(1).expect("a row").split(',').collect();
    assert_eq!(row[7], "ok");
    // the model backend runs 7 rows on the same N = 8 build: same output
    let model = ivisnav()
        .args(["solve", "--backend", "model", "--input"])
        .arg(&input)
        .output()
        .expect("run");
    assert_eq!(String::from_utf8_lossy(&model.stdout), text, "model vs RTL");
    let n8 = ivisnav_model::core_model::CoreParams {
        n: 8,
        ..Default::default()
    };
    let progs = ivisnav_model::fpe::programs().expect("schedule");
    // a diagonal W (the sigma column): the N = 8 build's full-W latency
    // less the N^2 - N = 56 terms P1 skips, plus the START write's cycle
    let nominal = ivisnav_model::core_model::nominal_latency(&n8, progs[0].len()) - 56 + 1;
    assert_eq!(row[8], "core");
    assert_eq!(row[9], nominal.to_string(), "N = 8 build's CYCLES");
}

/// A missing input leaves no output file behind either.
#[test]
fn missing_input_leaves_no_output() {
    let dir = tempfile::tempdir().expect("tmp");
    let output = dir.path().join("out.csv");
    let out = ivisnav()
        .args(["solve", "--backend", "model", "--input"])
        .arg(dir.path().join("absent.csv"))
        .arg("--output")
        .arg(&output)
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("absent.csv"), "{err}");
    assert!(!output.exists());
}

/// `benchtop`'s bad inputs: a missing file and a problem-level file.
#[test]
fn benchtop_bad_inputs_exit_1() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = ivisnav()
        .args(["benchtop", "--backend", "model", "--input"])
        .arg(dir.path().join("absent.csv"))
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("absent.csv"));
    let p = dir.path().join("p.csv");
    std::fs::write(&p, problem_level(6)).expect("write");
    let out = ivisnav()
        .args(["benchtop", "--backend", "model", "--input"])
        .arg(&p)
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("benchtop needs sensor-level rows"), "{err}");
}

fn have_yosys() -> bool {
    std::process::Command::new("yosys")
        .arg("-V")
        .output()
        .is_ok()
}

/// `synth` end to end on a small unit: the Table II report, the structural
/// check, and an unknown top (exit 1, Yosys's error shown).
#[test]
fn synth_command_reports_checks_and_refuses_an_unknown_top() {
    if !have_yosys() {
        eprintln!("yosys not installed: skipping (ci/setup.sh installs it)");
        return;
    }
    let out = ivisnav()
        .args(["synth", "--top", "fp32_mul"])
        .output()
        .expect("run");
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{s}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        s.contains("DSP ") && s.contains("35488") && s.contains("latches: none"),
        "{s}"
    );
    let out = ivisnav()
        .args(["synth", "--top", "fp32_mul", "--check-only"])
        .output()
        .expect("run");
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{s}");
    assert!(
        s.contains("latches: none") && s.contains("combinational loops: none"),
        "{s}"
    );
    let out = ivisnav()
        .args(["synth", "--top", "no_such_module"])
        .output()
        .expect("run");
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("no_such_module"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
