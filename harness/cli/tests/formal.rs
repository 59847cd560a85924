//! The RTL's formal properties (`ivisnav::formal`), each proved, its cover
//! points reached (so the proof is not vacuous) and broken copies caught
//! (so the properties can fail):
//! - the AXI4-Lite register file, at N = 6 (and N = 8 and 16, nightly);
//! - the datapath's leading-zero counter `lzc`, at every width the units
//!   use and a few more;
//! - the multiply-accumulate element `mac_pe`, at three small operand and
//!   accumulator widths (its logic is the same at every width; the
//!   simulation benches run the 48 x 48 one);
//! - the divider `fp32_div`: a radix-4 quotient digit equals two radix-2
//!   steps.
//!
//! Needs Yosys (and the `yosys-abc` it ships), which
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

/// The largest N the register map is laid out for; about 11 minutes
/// (`ivisnav formal --n 16`: 663 s with another job on the machine), so
/// nightly only, like N = 8.
#[test]
#[ignore = "nightly: cargo test --release -p ivisnav --test formal -- --include-ignored"]
fn regs_properties_hold_at_n16() {
    prove_at(16);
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

/// A copy of `source` with `old` replaced by `new` (each must occur exactly
/// once, so that a change of the RTL shows here), under its own name in
/// `dir`.
fn mutant_of(source: &Path, dir: &Path, old: &str, new: &str) -> PathBuf {
    let src = std::fs::read_to_string(source).expect("read source");
    assert_eq!(src.matches(old).count(), 1, "mutation site `{old}`");
    let p = dir.join(source.file_name().expect("file name"));
    std::fs::write(&p, src.replacen(old, new, 1)).expect("write mutant");
    p
}

fn mutant(dir: &Path, old: &str, new: &str) -> PathBuf {
    mutant_of(&regs_source(), dir, old, new)
}

fn assert_caught(old: &str, new: &str) {
    assert_caught_in("ivisnav_regs.v", old, new);
}

/// `assert_caught` for a mutation in `file`, a part of the register block
/// under rtl/core/: the broken part sits beside a copy of ivisnav_regs.v in
/// the work directory, where the proof finds its submodules first.
fn assert_caught_in(file: &str, old: &str, new: &str) {
    if !have_tools() {
        return;
    }
    let work = tempfile::tempdir().expect("temp dir");
    let src = if file == "ivisnav_regs.v" {
        mutant(work.path(), old, new)
    } else {
        let part = regs_source().with_file_name(file);
        mutant_of(&part, work.path(), old, new);
        let top = work.path().join("ivisnav_regs.v");
        std::fs::copy(regs_source(), &top).expect("copy ivisnav_regs.v");
        top
    };
    // both failures need at most a reset, one request and a cycle or two
    // of backpressure or COMPUTE (`ivisnav formal --source` on each copy,
    // pdr: frames 4 and 5); 12 frames are ample
    let v = formal::bounded(&options(src, 6, work.path()), 12).expect("formal run");
    assert_failed(v, new);
}

/// The verdict on a broken copy: a failure, with its counterexample written.
fn assert_failed(v: Verdict, mutation: &str) {
    match v {
        Verdict::Failed { witness, .. } => {
            assert!(witness.exists(), "counterexample {}", witness.display())
        }
        Verdict::Proved => panic!("mutant `{mutation}` was not caught"),
    }
}

/// BVALID dropped without BREADY: a write response lost under
/// backpressure (AXI A3.2.1).
#[test]
fn a_lost_write_response_is_caught() {
    assert_caught_in(
        "regs_write_channel.v",
        "        else if (i_bready)\n            o_bvalid <= 1'b0;",
        "        else\n            o_bvalid <= 1'b0;",
    );
}

/// An input register written while the datapath runs.
#[test]
fn an_input_write_while_busy_is_caught() {
    assert_caught(
        "wire        wr_store = wr_go && wr_input && !in_lock;",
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

// ----------------------------------------------------------------------
// Datapath modules
// ----------------------------------------------------------------------

fn unit(source: &str, params: &[(&str, usize)], work: &Path) -> FormalOptions {
    let source = root().join(source);
    let top = formal::module_of(&source).expect("file stem");
    FormalOptions {
        source,
        top,
        params: params
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        work: work.to_path_buf(),
        ..FormalOptions::default()
    }
}

/// The proof of `source` at `params`, in a scratch directory.
fn prove_unit(source: &str, params: &[(&str, usize)]) -> Verdict {
    let work = tempfile::tempdir().expect("temp dir");
    formal::prove(&unit(source, params, work.path())).expect("formal run")
}

const LZC: &str = "rtl/common/lzc.v";
const MAC_PE: &str = "rtl/core/mac_pe.v";

/// `mac_pe`'s parameter sets: (AW, BW, ACCW, A_PIECE, B_PIECE). Square,
/// and lopsided both ways. The first and last split both operands into
/// pieces (2 x 2 partial products; the last has a top piece of b one bit
/// wide); the middle one multiplies in one piece. In the first, a partial
/// product is narrower than its row sum, so its sign extension counts. A
/// product is at most 2^(AW + BW - 2) in magnitude, so each ACCW holds
/// 2^(ACCW - AW - BW + 1) extreme products exactly; the proved property
/// (the sum modulo 2^ACCW) holds for longer sums too.
const MAC_SETS: [(usize, usize, usize, usize, usize); 3] =
    [(4, 4, 11, 2, 2), (3, 6, 10, 24, 17), (6, 2, 9, 4, 1)];

fn mac_params(set: (usize, usize, usize, usize, usize)) -> [(&'static str, usize); 5] {
    [
        ("AW", set.0),
        ("BW", set.1),
        ("ACCW", set.2),
        ("A_PIECE", set.3),
        ("B_PIECE", set.4),
    ]
}

/// The tree's count equals a scan from the MSB for every input: at the
/// widths the units instantiate (27 in `fp32_add`, 48 in `fix2fp`, 52 in
/// the rank seed, 76 in `fp32_fma`, 104 in the core's block scale; 100
/// before A_EXT) and at the edges of the padding (1, 2, 5, 32, 64: a power
/// of two pads a whole level).
#[test]
fn lzc_counts_as_a_scan_at_every_width() {
    if !have_tools() {
        return;
    }
    for w in [1, 2, 5, 27, 32, 48, 52, 64, 76, 100, 104] {
        assert_eq!(
            prove_unit(LZC, &[("WIDTH", w)]),
            Verdict::Proved,
            "WIDTH = {w}"
        );
    }
}

/// A tree node that forgets its MSB half's width when that half is all
/// zeros.
#[test]
fn a_broken_lzc_node_is_caught() {
    if !have_tools() {
        return;
    }
    assert_unit_caught(LZC, &[("WIDTH", 27)], "(c[2*I + 1] | HALF)", "c[2*I + 1]");
}

/// Every sum of every term stream is exact (modulo 2^ACCW) and comes out
/// exactly 4 edges after its last term, through gaps and resets.
#[test]
fn mac_pe_sums_are_exact() {
    if !have_tools() {
        return;
    }
    for set in MAC_SETS {
        let v = prove_unit(MAC_PE, &mac_params(set));
        assert_eq!(v, Verdict::Proved, "(AW, BW, ACCW) = {set:?}");
    }
}

/// A sum of three terms or more, and a sum after a reset that cut one
/// short, are reachable: reset, three terms, the 4-edge pipeline, and the
/// frames ABC counts for the registered check, well inside 16.
#[test]
fn mac_pe_cover_points_are_reached() {
    if !have_tools() {
        return;
    }
    let work = tempfile::tempdir().expect("temp dir");
    let r =
        formal::cover(&unit(MAC_PE, &mac_params(MAC_SETS[0]), work.path())).expect("formal run");
    assert_eq!(r.total, 2, "{r:?}");
    assert!(r.missed().is_empty(), "not reached: {:?}", r.missed());
}

/// `source` at `params` with `old` replaced by `new` fails its proof.
fn assert_unit_caught(source: &str, params: &[(&str, usize)], old: &str, new: &str) {
    let work = tempfile::tempdir().expect("temp dir");
    let mut opts = unit(source, params, work.path());
    opts.source = mutant_of(&opts.source, work.path(), old, new);
    assert_failed(formal::prove(&opts).expect("formal run"), new);
}

fn assert_mac_caught(old: &str, new: &str) {
    if !have_tools() {
        return;
    }
    assert_unit_caught(MAC_PE, &mac_params(MAC_SETS[0]), old, new);
}

/// Five broken copies: a partial product zero-extended instead of
/// sign-extended, the top piece of a taken as unsigned, the valid one
/// stage early, a sum that ignores i_first (it adds to the previous sum),
/// and a carry select that drops the lower part's carry.
#[test]
fn broken_mac_pes_are_caught() {
    assert_mac_caught(
        "x    = {{(RX-PPW){pp[PPW-1]}}, pp} << (EB * k);",
        "x    = {{(RX-PPW){1'b0}}, pp} << (EB * k);",
    );
    assert_mac_caught(
        "{{(PAW-TA){s0_a[AW-1]}}, s0_a[AW-1 -: TA]}",
        "{{(PAW-TA){1'b0}}, s0_a[AW-1 -: TA]}",
    );
    assert_mac_caught(
        "o_valid                   <= s2_v && s2_last;",
        "o_valid                   <= s1_v && s1_last;",
    );
    assert_mac_caught(
        "o_acc <= accumulate(s2_first ? {ACCW{1'b0}} : o_acc, s2_row);",
        "o_acc <= accumulate(o_acc, s2_row);",
    );
    assert_mac_caught(
        "accumulate = {lo[LO] ? hi1 : hi0, lo[LO-1:0]};",
        "accumulate = {hi0, lo[LO-1:0]};",
    );
}

const FP32_DIV: &str = "rtl/fp/fp32_div.v";

/// One radix-4 digit is two radix-2 steps, for every remainder and
/// divisor under the recurrence's invariant, which S0 establishes and a
/// step keeps (the FORMAL section of `fp32_div.v` spells out why that
/// makes every configuration's quotient the radix-2 one). Checked at the
/// engine's configuration (radix 4, 4 bits per stage), at 6 and at radix 2.
#[test]
fn fp32_div_radix4_digits_are_two_radix2_steps() {
    if !have_tools() {
        return;
    }
    for (bps, r4) in [(4, 1), (6, 1), (3, 0)] {
        let v = prove_unit(FP32_DIV, &[("BITS_PER_STAGE", bps), ("OPT_RADIX4", r4)]);
        assert_eq!(
            v,
            Verdict::Proved,
            "BITS_PER_STAGE = {bps}, OPT_RADIX4 = {r4}"
        );
    }
}

/// Broken digit selections: 3 d taken for 2 d (a digit of 3 where 2 is
/// right), the remainder not doubled after a digit of 1, and the compare
/// against 3 d dropped (never a digit of 3).
#[test]
fn broken_radix4_digits_are_caught() {
    if !have_tools() {
        return;
    }
    let p = [("BITS_PER_STAGE", 4), ("OPT_RADIX4", 1)];
    assert_unit_caught(
        FP32_DIV,
        &p,
        "d3 = {1'b0, t} - {1'b0, dv3};",
        "d3 = {1'b0, t} - {2'b00, dv, 1'b0};",
    );
    assert_unit_caught(
        FP32_DIV,
        &p,
        "r4_step = {d1[23:0], 1'b0, 2'd1};",
        "r4_step = {1'b0, d1[23:0], 2'd1};",
    );
    assert_unit_caught(
        FP32_DIV,
        &p,
        "if (!d3[26])      r4_step",
        "if (1'b0)         r4_step",
    );
}
