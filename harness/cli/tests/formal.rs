//! The AXI4-Lite register file's formal properties (`ivisnav::formal`):
//! proved at N = 6 (and N = 8, nightly), every cover point reached, and two broken
//! copies of the RTL caught, so that the proof is not vacuous and the
//! properties can fail. Needs Yosys (and the `yosys-abc` it ships), which
//! `ci/setup.sh` installs; without it the tests say so and pass, except
//! under CI (`CI` set), where a missing tool fails them.

use std::path::{Path, PathBuf};

use ivisnav::formal::{self, CoverReport, FormalOptions, Verdict};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn regs_source() -> PathBuf {
    root().join("rtl/core/ivisnav_regs.v")
}

/// True when Yosys and ABC can run; under CI their absence is an error.
fn have_tools() -> bool {
    let ok = ["yosys", "yosys-abc"].iter().all(|t| {
        std::process::Command::new(t)
            .arg(if *t == "yosys" { "-V" } else { "-h" })
            .output()
            .is_ok()
    });
    if !ok {
        assert!(
            std::env::var_os("CI").is_none(),
            "yosys / yosys-abc missing under CI (ci/setup.sh installs yosys)"
        );
        eprintln!("yosys not installed: skipping (ci/setup.sh installs it)");
    }
    ok
}

fn options(source: PathBuf, n: usize, work: &Path) -> FormalOptions {
    FormalOptions {
        source,
        params: vec![("N".into(), n.to_string())],
        work: work.to_path_buf(),
        ..FormalOptions::default()
    }
}

fn prove_at(n: usize) {
    if !have_tools() {
        return;
    }
    let work = tempfile::tempdir().expect("temp dir");
    let v = formal::prove(&options(regs_source(), n, work.path())).expect("formal run");
    assert_eq!(v, Verdict::Proved, "N = {n}");
}

#[test]
fn regs_properties_hold_at_n6() {
    prove_at(6);
}

/// About 100 s (the N = 6 proof about 45 s), so it runs in the nightly
/// workflow (`ci/github-nightly-fuzz.yml`, `-- --include-ignored`) and not
/// in every `cargo test`; the simulation tests cover N = 8 there.
#[test]
#[ignore = "nightly: cargo test --release -p ivisnav --test formal -- --include-ignored"]
fn regs_properties_hold_at_n8() {
    prove_at(8);
}

/// Every cover point has a trace: the assumptions leave back-to-back
/// writes and reads, full holding registers under backpressure and a run
/// to DONE with its interrupt all possible. The bound is the longest of
/// them, a run with the interrupt: reset, the CTRL write, COMPUTE, DONE,
/// plus the frames ABC counts for the registered check (5 found), with
/// room to spare.
#[test]
fn regs_cover_points_are_reached() {
    if !have_tools() {
        return;
    }
    let work = tempfile::tempdir().expect("temp dir");
    let r = formal::cover(&options(regs_source(), 6, work.path())).expect("formal run");
    let src = std::fs::read_to_string(regs_source()).expect("read source");
    let covers = src.matches("cover(").count();
    assert!(covers >= 4, "cover points in the source: {covers}");
    assert_eq!(r.total, covers, "{r:?}");
    assert!(r.missed().is_empty(), "not reached: {:?}", r.missed());
}

/// A copy of the register file with `old` replaced by `new` (each must
/// occur exactly once, so that a change of the RTL shows here).
fn mutant(dir: &Path, old: &str, new: &str) -> PathBuf {
    let src = std::fs::read_to_string(regs_source()).expect("read source");
    assert_eq!(src.matches(old).count(), 1, "mutation site `{old}`");
    let p = dir.join("ivisnav_regs.v");
    std::fs::write(&p, src.replacen(old, new, 1)).expect("write mutant");
    p
}

fn assert_caught(old: &str, new: &str) {
    if !have_tools() {
        return;
    }
    let work = tempfile::tempdir().expect("temp dir");
    let src = mutant(work.path(), old, new);
    // both failures need at most a reset, one request and a cycle or two
    // of backpressure or COMPUTE (`ivisnav formal --source` on each copy,
    // pdr: frames 4 and 5); 12 frames are ample
    match formal::bounded(&options(src, 6, work.path()), 12).expect("formal run") {
        Verdict::Failed { witness, .. } => {
            assert!(witness.exists(), "counterexample {}", witness.display())
        }
        Verdict::Proved => panic!("mutant `{new}` was not caught"),
    }
}

/// BVALID dropped without BREADY: a write response lost under
/// backpressure (AXI A3.2.1).
#[test]
fn a_lost_write_response_is_caught() {
    assert_caught(
        "        else if (S_AXI_BREADY)\n            S_AXI_BVALID <= 1'b0;",
        "        else\n            S_AXI_BVALID <= 1'b0;",
    );
}

/// An input register written while the datapath runs.
#[test]
fn an_input_write_while_busy_is_caught() {
    assert_caught(
        "wire        wr_store = wr_go && wr_input && !busy;",
        "wire        wr_store = wr_go && wr_input;",
    );
}

#[test]
fn abc_outputs_are_parsed() {
    let w = Path::new("w.aiw");
    assert_eq!(
        formal::parse_pdr(
            "Invariant F[3] : 5986 clauses\nProperty proved.  Time = 1 sec\n",
            w
        ),
        Some(Verdict::Proved)
    );
    assert_eq!(
        formal::parse_pdr(
            "Output 7 of miter \"/tmp/f/regs\" was asserted in frame 12.  Time =     0.07 sec\n",
            w
        ),
        Some(Verdict::Failed {
            output: 7,
            frame: 12,
            witness: w.to_path_buf()
        })
    );
    assert_eq!(formal::parse_pdr("Reached timeout\n", w), None);
    // bmc3's failure line has the same shape
    assert_eq!(
        formal::parse_pdr(
            "Output 9 of miter \"m\" was asserted in frame 4. Time =     0.19 sec\n",
            w
        ),
        Some(Verdict::Failed {
            output: 9,
            frame: 4,
            witness: w.to_path_buf()
        })
    );
    let bmc = "\u{1b}[1;37m/tmp/f/cover :\u{1b}[0m i/o = 1048/    3  lat =  103  and = 775\n\
               Output 0 was asserted in frame  5 (solved 1 out of 3 outputs).\n\
               Output 2 was asserted in frame 11 (solved 2 out of 3 outputs).\n";
    let r = formal::parse_bmc_all(bmc).expect("parsed");
    assert_eq!(
        r,
        CoverReport {
            total: 3,
            reached: vec![(0, 5), (2, 11)]
        }
    );
    assert_eq!(r.missed(), vec![1]);
    assert_eq!(formal::parse_bmc_all("no statistics"), None);
}

/// A path Yosys cannot take as an argument is refused before Yosys runs.
#[test]
fn a_path_with_a_blank_is_refused() {
    let work = tempfile::tempdir().expect("temp dir");
    let opts = FormalOptions {
        source: PathBuf::from("my rtl/ivisnav_regs.v"),
        work: work.path().to_path_buf(),
        ..FormalOptions::default()
    };
    let e = formal::prove(&opts).expect_err("refused");
    assert!(e.to_string().contains("my rtl/ivisnav_regs.v"), "{e}");
}
