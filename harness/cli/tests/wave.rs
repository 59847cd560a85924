//! `ivisnav wave` end to end (assert_cmd): a bench-top sample and an N = 8
//! problem-level sample traced to valid FST files, and the bad-input paths
//! (sample out of range, malformed CSV, unwritable output), which exit 1 and
//! leave no file behind.

use assert_cmd::Command;
use std::path::{Path, PathBuf};

use ivisnav_model::csvio;
use ivisnav_model::generators::{self, rng};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn ivisnav() -> Command {
    let mut c = Command::cargo_bin("ivisnav").expect("binary");
    c.current_dir(root());
    c
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn be64(b: &[u8], at: usize) -> u64 {
    u64::from_be_bytes(b[at..at + 8].try_into().expect("8 bytes"))
}

/// Checks the FST header block (fstapi's layout: block type 0, section
/// length 329, start and end time, the endianness test double e, ...,
/// the timescale exponent at byte 73) and returns the end time.
fn fst_end_time(path: &Path) -> u64 {
    let b = std::fs::read(path).expect("fst");
    assert!(
        b.len() > 1000,
        "{} is only {} bytes",
        path.display(),
        b.len()
    );
    assert_eq!(b[0], 0, "FST_BL_HDR");
    assert_eq!(be64(&b, 1), 329, "header section length");
    let e = f64::from_le_bytes(b[25..33].try_into().expect("8 bytes"));
    assert_eq!(e, std::f64::consts::E, "endianness test value");
    assert_eq!(b[73] as i8, -12, "timescale 1 ps");
    assert_eq!(be64(&b, 9), 0, "start time");
    be64(&b, 17)
}

/// `key` followed by a number in `text`.
fn number_after(text: &str, key: &str) -> u64 {
    let i = text
        .find(key)
        .unwrap_or_else(|| panic!("`{key}` in {text}"))
        + key.len();
    text[i..]
        .chars()
        .take_while(|c| c.is_ascii_digit())
        .collect::<String>()
        .parse()
        .unwrap_or_else(|_| panic!("number after `{key}` in {text}"))
}

#[test]
fn a_benchtop_sample_is_traced_whole() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("s17.fst");
    let res = ivisnav()
        .args(["wave", "--input", "vectors/benchtop.csv", "--sample", "17"])
        .arg("--out")
        .arg(&out)
        .output()
        .expect("run");
    let stdout = String::from_utf8_lossy(&res.stdout);
    assert!(
        res.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&res.stderr)
    );
    assert!(stdout.contains("sample 17 (row 18 of 2000), N = 6, through ivisnav_top\n"));
    assert!(stdout.contains("status: ok (3 solve passes)"), "{stdout}");
    // the START -> DONE span seen on the register block's FSM is the
    // CYCLES register: the full-W nominal (CONFIG2) less the N^2 - N terms
    // P1 skips for the bench-top's diagonal W
    let progs = ivisnav_model::fpe::programs().expect("schedule");
    let lat =
        ivisnav_model::core_model::nominal_latency(&Default::default(), progs[0].len()) - 30 + 1;
    assert!(
        stdout.contains(&format!(": {lat} cycles (CYCLES register: {lat})")),
        "{stdout}"
    );
    let start = number_after(&stdout, "START accepted at edge ");
    let done = number_after(&stdout, "DONE at edge ");
    assert_eq!(done - start, lat);
    assert_eq!(number_after(&stdout, "(t = "), 10 * start + 10);
    // the trace covers the whole session and was closed properly
    let end = fst_end_time(&out);
    assert_eq!(end, number_after(&stdout, "t = 0.."), "{stdout}");
    assert!(end > 10 * done, "trace ends at {end}, DONE at edge {done}");
    assert_eq!(names(dir.path()), ["s17.fst"], "no temporary left");
}

/// It needs the N = 8 top's traced build, which no other test in `cargo
/// test` uses (its C++ took 43 s to compile in a fresh clone's CI, after
/// Verilator's own run), so it runs in the nightly workflow
/// (`ci/github-nightly-fuzz.yml`, the verilator-latest job, with the newest
/// Verilator: `--test wave -- --include-ignored`); the N = 6 waveform tests
/// above run in every `cargo test`, and the choice of the N = 8 top for 7
/// or 8 rows (`ivisnav_sim::tops::full_top`) has a unit test of its own
/// there.
#[test]
#[ignore = "nightly: cargo test --release -p ivisnav --test wave -- --include-ignored"]
fn an_n8_problem_level_sample_runs_on_the_n8_top() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut r = rng(8);
    let p = loop {
        let g = generators::well_spread(&mut r);
        if g.problem.n() == 8 {
            break g.problem;
        }
    };
    let input = dir.path().join("p.csv");
    let text = csvio::problem_csv_string(&[(5, p.clone()), (9, p)]).expect("csv");
    std::fs::write(&input, text).expect("write");
    let out = dir.path().join("p9.fst");
    let res = ivisnav()
        .args(["wave", "--sample", "9", "--input"])
        .arg(&input)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("run");
    let stdout = String::from_utf8_lossy(&res.stdout);
    assert!(
        res.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&res.stderr)
    );
    assert!(
        stdout.contains("sample 9 (row 2 of 2), N = 8, through ivisnav_top_n8"),
        "{stdout}"
    );
    let start = number_after(&stdout, "START accepted at edge ");
    let done = number_after(&stdout, "DONE at edge ");
    assert_eq!(done - start, number_after(&stdout, "(CYCLES register: "));
    assert!(fst_end_time(&out) > 10 * done);
}

fn fails_with(args: &[&str], out: &Path, want: &[&str]) {
    let res = ivisnav()
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .expect("run");
    let stderr = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(1), "{stderr}");
    for w in want {
        assert!(stderr.contains(w), "`{w}` not in: {stderr}");
    }
    assert!(!out.is_file(), "{} was written", out.display());
}

#[test]
fn out_of_range_sample_exits_1_and_says_how_many() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("w.fst");
    let args = [
        "wave",
        "--input",
        "vectors/benchtop.csv",
        "--sample",
        "2000",
    ];
    fails_with(
        &args,
        &out,
        &[
            "sample 2000 is out of range",
            "2000 samples",
            "ids 0..=1999",
        ],
    );
    assert!(names(dir.path()).is_empty());
}

#[test]
fn malformed_csv_exits_1_with_line_and_column() {
    let dir = tempfile::tempdir().expect("tmp");
    let input = dir.path().join("bad.csv");
    let text = std::fs::read_to_string(root().join("vectors/benchtop.csv")).expect("vectors");
    let mut lines: Vec<String> = text.lines().take(13).map(String::from).collect();
    let mut f: Vec<&str> = lines[8].split(',').collect();
    f[8] = "1.0.0";
    lines[8] = f.join(",");
    std::fs::write(&input, lines.join("\n") + "\n").expect("write");
    let out = dir.path().join("w.fst");
    let input = input.to_string_lossy().into_owned();
    fails_with(
        &["wave", "--input", &input, "--sample", "1"],
        &out,
        &["bad.csv, line 9, column 9 (dphi)"],
    );
    assert_eq!(names(dir.path()), ["bad.csv"]);
}

#[test]
fn unwritable_output_exits_1() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("missing").join("w.fst");
    fails_with(
        &["wave", "--input", "vectors/benchtop.csv", "--sample", "0"],
        &out,
        &["cannot write", "no directory"],
    );
    // a directory is not a file
    fails_with(
        &["wave", "--input", "vectors/benchtop.csv", "--sample", "0"],
        dir.path(),
        &["is a directory"],
    );
    assert!(names(dir.path()).is_empty());
}
