//! `ivisnav coverage` end to end (assert_cmd): a small regression on the
//! coverage build writes an lcov file with a record per RTL file and a
//! summary with per-file line and toggle figures and full FSM coverage
//! (the directed cases reach every state and transition by construction);
//! a missing `verilator_coverage` and a bad bench-top CSV exit 1 before any
//! simulation.

use assert_cmd::Command;
use std::collections::BTreeMap;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn ivisnav() -> Command {
    let mut c = Command::cargo_bin("ivisnav").expect("binary");
    c.current_dir(root());
    c
}

/// "hit/total pct%" cells of a summary row.
fn cells(row: &str) -> Vec<(u64, u64)> {
    row.split_whitespace()
        .filter_map(|w| {
            let (a, b) = w.split_once('/')?;
            Some((a.parse().ok()?, b.parse().ok()?))
        })
        .collect()
}

#[test]
fn a_small_regression_writes_lcov_and_a_full_summary() {
    let dir = tempfile::tempdir().expect("tmp");
    let out = dir.path().join("cov");
    let res = ivisnav()
        .args(["coverage", "--cases", "12", "--benchtop", "4", "--out"])
        .arg(&out)
        .output()
        .expect("run");
    let stdout = String::from_utf8_lossy(&res.stdout).into_owned();
    assert!(
        res.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&res.stderr)
    );
    assert!(stdout.contains("regression: 4 bench-top samples, 12 random cases"));
    assert!(
        stdout.contains("core vs bit-true model and corner-case checks: 0 failures"),
        "{stdout}"
    );
    // clean runs, the directed breakdown (H = 0) and proved SINGULAR ones,
    // and the directed refused step (ILL_COND, which comes with OVERFLOW
    // for these images)
    let runs = stdout
        .lines()
        .find(|l| l.starts_with("datapath runs:"))
        .unwrap_or_else(|| panic!("no run line: {stdout}"));
    assert!(
        runs.contains("ok ") && runs.contains("breakdown ") && runs.contains("singular "),
        "{runs}"
    );
    assert!(
        runs.contains("overflow ") || runs.contains("ill_conditioned "),
        "{runs}"
    );

    // lcov: one SF record per RTL file of the top, each with DA lines
    let info = std::fs::read_to_string(out.join("coverage.info")).expect("info");
    let mut da: BTreeMap<String, usize> = BTreeMap::new();
    let mut cur = String::new();
    for l in info.lines() {
        if let Some(f) = l.strip_prefix("SF:") {
            cur = f.to_string();
            da.insert(cur.clone(), 0);
        } else if l.starts_with("DA:") {
            *da.get_mut(&cur).expect("DA inside SF") += 1;
        }
    }
    for f in [
        "rtl/core/ivisnav_top.v",
        "rtl/core/ivisnav_regs.v",
        "rtl/core/ivisnav_core.v",
        "rtl/core/core_sequencer.v",
        "rtl/core/mac_pe.v",
        "rtl/core/fpe.v",
        "rtl/fp/fp32_fma.v",
        "rtl/fp/fp32_div.v",
        "rtl/fp/fix2fp.v",
        "rtl/common/lzc.v",
    ] {
        assert!(da.get(f).is_some_and(|&n| n > 0), "{f}: {da:?}");
    }
    assert!(da.keys().all(|f| f.starts_with("rtl/")), "{da:?}");

    // the summary file is the printed summary plus the uncovered points
    let summary = std::fs::read_to_string(out.join("summary.txt")).expect("summary");
    assert!(
        summary.starts_with(&stdout),
        "summary.txt differs from stdout"
    );
    assert!(summary.contains("\nuncovered line and branch points:\n"));
    for f in ["rtl/core/ivisnav_regs.v", "rtl/core/core_sequencer.v"] {
        let row = stdout
            .lines()
            .find(|l| l.starts_with(f))
            .unwrap_or_else(|| panic!("no row for {f}: {stdout}"));
        let c = cells(row);
        assert_eq!(c.len(), 4, "line, branch, toggle, lcov lines: {row}");
        for (hit, total) in &c {
            assert!(hit <= total && *total > 0, "{row}");
        }
        // toggle: most bits of the register block and the datapath move
        let (hit, total) = c[2];
        assert!(hit * 2 > total, "{row}");
    }

    // FSMs: every state, transition and reset transition, none unexpected
    assert!(
        stdout.contains(
            "FSM datapath sequencer (rtl/core/core_sequencer.v, port o_state): states 12/12, transitions 16/16, reset transitions 10/10"
        ),
        "{stdout}"
    );
    assert!(
        stdout.contains(
            "FSM register block (rtl/core/ivisnav_regs.v, port o_regs_state): states 4/4, transitions 7/7, reset transitions 2/2"
        ),
        "{stdout}"
    );
    assert!(!stdout.contains("UNEXPECTED"), "{stdout}");
    assert!(out.join("coverage.dat").is_file());
}

#[test]
fn missing_verilator_coverage_is_a_clear_error() {
    let dir = tempfile::tempdir().expect("tmp");
    let res = ivisnav()
        .env("VERILATOR_COVERAGE", "/nonexistent/verilator_coverage")
        .args(["coverage", "--out"])
        .arg(dir.path().join("cov"))
        .output()
        .expect("run");
    let stderr = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot run `/nonexistent/verilator_coverage`")
            && stderr.contains("Debian's verilator package"),
        "{stderr}"
    );
    assert!(!dir.path().join("cov").exists(), "nothing written");
}

#[test]
fn bad_benchtop_csv_exits_1_with_line_and_column() {
    let dir = tempfile::tempdir().expect("tmp");
    let input = dir.path().join("bad.csv");
    std::fs::write(
        &input,
        "sample,beacon,rhat_x,rhat_y,rhat_z,rho_x,rho_y,rho_z,dphi,sigma\n0,1,1,0,0,0,0,0,zz,1\n",
    )
    .expect("write");
    let res = ivisnav()
        .args(["coverage", "--input"])
        .arg(&input)
        .arg("--out")
        .arg(dir.path().join("cov"))
        .output()
        .expect("run");
    let stderr = String::from_utf8_lossy(&res.stderr);
    assert_eq!(res.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("bad.csv, line 2, column 9 (dphi)"),
        "{stderr}"
    );
}
