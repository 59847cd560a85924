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
    assert!(s.contains("latency: 599..599 cycles"), "{s}");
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
        Some("sample,vx,vy,vz,wx,wy,wz,status,cycles,sigma_vx,sigma_vy,sigma_vz,sigma_wx,sigma_wy,sigma_wz")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 3);
    for r in rows {
        let f: Vec<&str> = r.split(',').collect();
        assert_eq!(f[7], "ok");
        assert_eq!(f[8], "599");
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
    assert!(rows[0].contains(",ok,"), "{}", rows[0]);
    assert!(rows[1].contains(",singular,"), "{}", rows[1]);
}
