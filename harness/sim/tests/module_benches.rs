//! Module test benches under Icarus Verilog (`iverilog -g2012`), each run
//! across parameter sets: the self-checking benches in `harness/sim/icarus/`
//! for the datapath stages that are not covered on their own by a Verilated
//! top (the register file's input words `regs_input_bank`, `matvec_mac` on `mac_array`, the array's element
//! `mac_pe`, the correction's scaling `core_dx_scale`, the iterate and
//! step guard `core_x_update`, the certificate's check `core_cert_check`,
//! [A | b]'s roundings and the A shift `core_row_store`, the rank proof's
//! seed `core_rank_seed`, the Newton step's words `core_newton_store`)
//! and the
//! leading-zero counter `lzc`. Each bench prints
//! "PASS <count>" or "FAIL ..."; a set that does not print PASS fails the
//! test with the bench's log. Skipped (with a message) when iverilog is not
//! installed; CI installs it. The RTL comes from `IVISNAV_ROOT` when it is
//! set (the benches themselves from this repository), so `ivisnav mutate
//! --full` runs them on its mutants.

use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Where the RTL under test is read from: `IVISNAV_ROOT` (a mutated copy,
/// `ivisnav mutate --full`), else the repository, as the Verilated tops.
fn rtl_root() -> PathBuf {
    ivisnav_sim::cache::repo_root()
}

fn have_iverilog() -> bool {
    if Command::new("iverilog").arg("-V").output().is_err() {
        eprintln!("iverilog not installed: skipping (CI installs it)");
        return false;
    }
    true
}

/// Compiles `harness/sim/icarus/<tb>.v` with the parameter overrides and
/// runs it; returns the bench's output.
fn run_bench(tb: &str, params: &[(&str, i64)]) -> String {
    let dir = std::env::temp_dir().join(format!(
        "ivisnav-{tb}-{}-{}",
        std::process::id(),
        params
            .iter()
            .map(|(k, v)| format!("{k}{v}"))
            .collect::<String>()
    ));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let mut cmd = Command::new("iverilog");
    cmd.args(["-g2012", "-o"]).arg(dir.join("tb.vvp"));
    for (k, v) in params {
        cmd.arg(format!("-P{tb}.{k}={v}"));
    }
    for d in ivisnav_sim::tops::RTL_DIRS {
        cmd.arg("-y")
            .arg(rtl_root().join(d))
            .arg(format!("-I{}", rtl_root().join(d).display()));
    }
    cmd.arg(root().join(format!("harness/sim/icarus/{tb}.v")));
    let out = cmd.output().expect("run iverilog");
    assert!(
        out.status.success(),
        "iverilog {tb} {params:?}:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new("vvp")
        .current_dir(&dir)
        .arg("tb.vvp")
        .output()
        .expect("run vvp");
    let _ = std::fs::remove_dir_all(&dir);
    String::from_utf8_lossy(&run.stdout).into_owned()
}

#[test]
fn regs_input_bank_across_parameter_sets() {
    if !have_iverilog() {
        return;
    }
    // the register file's N = 6 and 8 builds, N = 16 (the largest, W's
    // 136 words at the 8-bit address; fewer cycles, its sweeps being 7
    // times as long), and N = 7 (H's and y's depth 8 with one address
    // never written, W's 28 words in 32)
    for (n, seed, ops) in [
        (6, 1, 4000),
        (8, 2, 4000),
        (16, 3, 1000),
        (7, 4, 4000),
        (6, 5, 4000),
    ] {
        let log = run_bench(
            "regs_input_bank_tb",
            &[("N", n), ("SEED", seed), ("OPS", ops)],
        );
        eprintln!("regs_input_bank N={n} SEED={seed}: {}", log.trim());
        assert!(
            log.contains("PASS "),
            "regs_input_bank_tb N={n} SEED={seed}:\n{log}"
        );
    }
}

#[test]
fn matvec_mac_across_parameter_sets() {
    if !have_iverilog() {
        return;
    }
    // (ROWS, TERMS, LANES, MW, VW, ACCW): the core's residual (6 x 6 on the
    // 7-lane array, 52-bit words on the lanes and a 48-bit vector, 104-bit
    // sums), the 48-bit words before A_EXT, a square 8 x 8 on 8 lanes
    // with narrow words, and small odd shapes; ACCW holds TERMS products
    // plus the base (MW + VW + ceil(log2 TERMS) + 2 bits at least); the
    // core's combinational array port, and the registered one (OPT_ARR_REG)
    for (rows, terms, lanes, mw, vw, accw, seed, opt_reg) in [
        (6, 6, 7, 52, 48, 104, 1, 0),
        (6, 6, 7, 52, 48, 104, 5, 1),
        (6, 6, 7, 48, 48, 100, 6, 0),
        (8, 8, 8, 32, 24, 70, 2, 0),
        (3, 5, 4, 17, 13, 40, 3, 1),
        (2, 2, 2, 16, 16, 40, 4, 0),
    ] {
        let log = run_bench(
            "matvec_mac_tb",
            &[
                ("ROWS", rows),
                ("TERMS", terms),
                ("LANES", lanes),
                ("MW", mw),
                ("VW", vw),
                ("ACCW", accw),
                ("SEED", seed),
                ("OPT_ARR_REG", opt_reg),
            ],
        );
        eprintln!(
            "matvec_mac ROWS={rows} TERMS={terms} LANES={lanes} MW={mw} VW={vw} ACCW={accw} OPT_ARR_REG={opt_reg}: {}",
            log.trim()
        );
        assert!(
            log.contains("PASS "),
            "matvec_mac_tb {rows}x{terms}:\n{log}"
        );
    }
}

#[test]
fn lzc_across_widths() {
    if !have_iverilog() {
        return;
    }
    // the adder's normalizer (27), the converters' widths (fix2fp of A and
    // x: 48), the fused multiply-add's normalizer (76), the block scale of
    // the residual (BLK: 104, 100 before A_EXT), the rank seed's A word
    // (52), the smallest
    // widths, and widths one past and one short of a power of two (where
    // the tree's padding changes)
    for (width, seed) in [
        (1, 1),
        (2, 2),
        (5, 3),
        (15, 4),
        (16, 5),
        (17, 6),
        (27, 7),
        (48, 8),
        (76, 10),
        (100, 9),
        (52, 11),
        (104, 12),
    ] {
        let log = run_bench("lzc_tb", &[("WIDTH", width), ("SEED", seed)]);
        eprintln!("lzc WIDTH={width}: {}", log.trim());
        assert!(log.contains("PASS "), "lzc_tb WIDTH={width}:\n{log}");
    }
}

#[test]
fn mac_pe_across_parameter_sets() {
    if !have_iverilog() {
        return;
    }
    // (AW, BW, ACCW, MAXT, A_PIECE, B_PIECE): the core's element (48 x 52
    // into 104 bits, 2 x 3 partial products, the top piece of b 18 bits),
    // 48 x 48 into 100 bits, an asymmetric one, the
    // DSP48E1's native 25 x 18 (pieces of 24 and 17 bits and a top piece
    // of one bit each), a single-term sum whose accumulator is exactly the
    // product's width (the most negative squared is the largest product,
    // 2^(AW+BW-2)), and small pieces (4 x 3 of them, top pieces of 1 and 2
    // bits) against an odd accumulator split; ACCW holds MAXT such
    // products: AW + BW + ceil(log2 MAXT) bits
    for (aw, bw, accw, maxt, pa, pb, seed) in [
        (48, 52, 104, 8, 24, 17, 1),
        (48, 48, 100, 8, 24, 17, 6),
        (32, 48, 83, 8, 24, 17, 2),
        (25, 18, 46, 8, 24, 17, 3),
        (8, 5, 13, 1, 24, 17, 4),
        (13, 8, 25, 8, 4, 3, 5),
    ] {
        let log = run_bench(
            "mac_pe_tb",
            &[
                ("AW", aw),
                ("BW", bw),
                ("ACCW", accw),
                ("MAXT", maxt),
                ("A_PIECE", pa),
                ("B_PIECE", pb),
                ("SEED", seed),
            ],
        );
        eprintln!(
            "mac_pe AW={aw} BW={bw} ACCW={accw} MAXT={maxt} pieces {pa} x {pb}: {}",
            log.trim()
        );
        assert!(
            log.contains("PASS "),
            "mac_pe_tb AW={aw} BW={bw} ACCW={accw}:\n{log}"
        );
    }
}

#[test]
fn core_dx_scale_against_the_documented_rounding() {
    if !have_iverilog() {
        return;
    }
    // the core's accumulator (RES_W = 104 bits), and narrower ones (the
    // bench's ties need RW >= 35)
    let core = i64::from(ivisnav_model::core_model::RES_W);
    for (rw, seed) in [(core, 1), (core, 2), (100, 5), (64, 3), (40, 4)] {
        let log = run_bench("core_dx_scale_tb", &[("RW", rw), ("SEED", seed)]);
        eprintln!("core_dx_scale RW={rw}: {}", log.trim());
        assert!(log.contains("PASS "), "core_dx_scale_tb RW={rw}:\n{log}");
    }
}

#[test]
fn core_x_update_against_the_documented_guard() {
    if !have_iverilog() {
        return;
    }
    // three seeds: each run of the bench reaches the guard's edges (it
    // fails itself when it does not)
    for seed in [1, 2, 3] {
        let log = run_bench("core_x_update_tb", &[("SEED", seed)]);
        eprintln!("core_x_update SEED={seed}: {}", log.trim());
        assert!(
            log.contains("PASS "),
            "core_x_update_tb SEED={seed}:\n{log}"
        );
    }
}

#[test]
fn core_cert_check_against_the_documented_test() {
    if !have_iverilog() {
        return;
    }
    // the N = 6 and N = 8 builds' parameters, and a narrower datapath with
    // another granularity (the bench fails itself when its stimulus misses
    // a certified trial, a failed one, the boundary or S out of range)
    // (A_FRAC and the margin's factor of a build from the model: the
    // bench's CERT_KA + ceil(CERT_KG 2^s / 2^CERT_KG_SH), as the core sets
    // them, is core_model::cert_k at every A shift s)
    let build = |n: usize| {
        let p = ivisnav_model::core_model::CoreParams {
            n,
            ..Default::default()
        };
        let ext = ivisnav_model::core_model::A_EXT;
        let ka = 18u64.div_ceil(1 << ext);
        let (kg, sh) = (36 * n as u64, p.a_int() - p.g_int() + 1);
        for s in 0..=ivisnav_model::core_model::A_SHIFT_MAX {
            assert_eq!(
                ka + (kg << s).div_ceil(1 << sh),
                ivisnav_model::core_model::cert_k(&p, s),
                "N = {n}, s = {s}"
            );
        }
        vec![
            ("RW", i64::from(ivisnav_model::core_model::RES_W)),
            ("A_FRAC", i64::from(p.a_fmt().frac) + i64::from(ext)),
            ("A_EXT", i64::from(ext)),
            ("CERT_LSB", i64::from(ivisnav_model::core_model::CERT_LSB)),
            ("S_MAX", i64::from(ivisnav_model::core_model::CERT_S_MAX)),
            ("CERT_KA", ka as i64),
            ("CERT_KG", kg as i64),
            ("CERT_KG_SH", i64::from(sh)),
        ]
    };
    let with_seed = |mut v: Vec<(&'static str, i64)>, seed| {
        v.push(("SEED", seed));
        v
    };
    for (set, params) in [
        ("N = 6", with_seed(build(6), 1)),
        ("N = 8", with_seed(build(8), 2)),
        (
            "RW = 80",
            vec![
                ("RW", 80),
                ("A_FRAC", 41),
                ("A_EXT", 0),
                ("CERT_LSB", 30),
                ("S_MAX", 76),
                ("CERT_KA", 18),
                ("SEED", 3),
            ],
        ),
    ] {
        let log = run_bench("core_cert_check_tb", &params);
        eprintln!("core_cert_check {set}: {}", log.trim());
        assert!(log.contains("PASS "), "core_cert_check_tb {set}:\n{log}");
    }
}

#[test]
fn core_newton_store_against_the_documented_step() {
    if !have_iverilog() {
        return;
    }
    // the module has no parameters: two seeds (the bench fails itself when
    // its stimulus misses a bound, one past it, or a saturated dx)
    for seed in [1i64, 2] {
        let log = run_bench("core_newton_store_tb", &[("SEED", seed)]);
        eprintln!("core_newton_store SEED={seed}: {}", log.trim());
        assert!(
            log.contains("PASS "),
            "core_newton_store_tb SEED={seed}:\n{log}"
        );
    }
}

#[test]
fn core_rank_seed_against_the_documented_rule() {
    if !have_iverilog() {
        return;
    }
    // the core's word width (48 + A_EXT) and a 48-bit one, with two seeds
    // (the bench fails itself when its draws miss a seed row, or a zero or
    // negative diagonal)
    let wa = 48 + i64::from(ivisnav_model::core_model::A_EXT);
    for (seed, width) in [(1i64, wa), (2, wa), (3, 48)] {
        let log = run_bench("core_rank_seed_tb", &[("SEED", seed), ("WA", width)]);
        eprintln!("core_rank_seed SEED={seed} WA={width}: {}", log.trim());
        assert!(
            log.contains("PASS "),
            "core_rank_seed_tb SEED={seed} WA={width}:\n{log}"
        );
    }
}

#[test]
fn core_row_store_against_the_documented_roundings() {
    if !have_iverilog() {
        return;
    }
    // the N = 6 and N = 8 builds' shifts (G_SH = 62 - G_FRAC, A_SH = 31 +
    // G_FRAC - A_FRAC, from the model's formats), and a narrower datapath
    // with a smaller largest shift (the bench fails itself when its
    // trials miss a value of s)
    let build = |n: usize| {
        let p = ivisnav_model::core_model::CoreParams {
            n,
            ..Default::default()
        };
        let (g, a) = (p.g_fmt().frac, p.a_fmt().frac);
        vec![
            ("N", n as i64),
            ("G_SH", i64::from(62 - g)),
            ("A_SH", i64::from(31 + g - a)),
            ("SH_MAX", i64::from(ivisnav_model::core_model::A_SHIFT_MAX)),
            ("A_EXT", i64::from(ivisnav_model::core_model::A_EXT)),
        ]
    };
    for (set, mut params, seed) in [
        ("N = 6", build(6), 1),
        ("N = 8", build(8), 2),
        (
            "RW = 80, SH_MAX = 3, A_EXT = 0",
            vec![
                ("RW", 80),
                ("G_SH", 12),
                ("A_SH", 24),
                ("SH_MAX", 3),
                ("A_EXT", 0),
            ],
            3,
        ),
    ] {
        params.push(("SEED", seed));
        let log = run_bench("core_row_store_tb", &params);
        eprintln!("core_row_store {set}: {}", log.trim());
        assert!(log.contains("PASS "), "core_row_store_tb {set}:\n{log}");
    }
}
