//! Tests of the Yosys report: parsing captured Yosys 0.23 output, the
//! missing-binary error, and (when yosys is installed) an end-to-end run.

use std::path::{Path, PathBuf};
use std::process::Command;

use ivisnav::synth::{
    format_table, parse_inferred_latches, parse_log, parse_loops, parse_ltp, parse_stat, run_yosys,
    yosys_script, SynthError, SynthOptions,
};

/// `stat` after `synth_xilinx -family xc7 -flatten -noiopad -top fp32_mul` (Yosys 0.23).
const STAT_FP32_MUL: &str = "
3. Printing statistics.

=== fp32_mul ===

   Number of wires:                189
   Number of wire bits:           1068
   Number of public wires:          35
   Number of public wire bits:     346
   Number of memories:               0
   Number of memory bits:            0
   Number of processes:              0
   Number of cells:                322
     BUFG                            1
     CARRY4                         16
     DSP48E1                         2
     FDRE                          105
     FDSE                            9
     INV                             2
     LUT2                           49
     LUT3                           46
     LUT4                            2
     LUT5                           11
     LUT6                           47
     MUXF7                          22
     MUXF8                          10

";

/// `stat` of a module with distributed RAM (64x8 and 32x16), a 1Kx32 block
/// RAM and, added by hand, the other LUTRAM and memory types.
const STAT_MEMS: &str = "
3. Printing statistics.

=== mems ===

   Number of wires:                 19
   Number of wire bits:            345
   Number of public wires:          11
   Number of public wire bits:     125
   Number of memories:               0
   Number of memory bits:            0
   Number of processes:              0
   Number of cells:                 17
     BUFG                            1
     FDCE                            3
     FDPE                            1
     RAM128X1D                       1
     RAM32M                          2
     RAM32X1D                        1
     RAM64M                          3
     RAM64X1S                        1
     RAMB18E1                        3
     RAMB36E1                        1
     SRLC32E                         2

";

/// An unflattened design: the hierarchy totals come last.
const STAT_HIER: &str = "
=== sub ===

   Number of wires:                  2
   Number of cells:                  1
     LUT1                            7

=== ptop ===

   Number of wires:                  4
   Number of cells:                  8
     FDRE                            7
     sub                             1

=== design hierarchy ===

   ptop                              1
     sub                             1

   Number of wires:                  6
   Number of cells:                  8
     FDRE                            7
     LUT1                            7

";

/// A design with a combinational loop and a latch: `proc_dlatch`, the
/// `check` inside `synth_xilinx`, the final `stat`, and `ltp`.
const LOG_LOOPY: &str = "
2.4.8. Executing PROC_DLATCH pass (convert process syncs to latches).
No latch inferred for signal `\\loopy.\\m' from process `\\loopy.$proc$t.v:9$5'.
Latch inferred for signal `\\loopy.\\l' from process `\\loopy.$proc$t.v:7$3': $auto$proc_dlatch.cc:427:proc_dlatch$1578

2.9. Executing CHECK pass (checking for obvious problems).
Checking module loopy...
Warning: found logic loop in module loopy:
    cell $and$t.v:3$1 ($and)
    cell $or$t.v:4$2 ($or)
    wire \\w1
    wire \\w2
Found and reported 1 problems.

==IVISNAV:STAT==
3. Printing statistics.

=== loopy ===

   Number of wires:                  7
   Number of wire bits:              7
   Number of public wires:           7
   Number of public wire bits:       7
   Number of memories:               0
   Number of memory bits:            0
   Number of processes:              0
   Number of cells:                  3
     LDCE                            1
     LUT2                            1
     LUT3                            1

==IVISNAV:CHECK==
4. Executing CHECK pass (checking for obvious problems).
Checking module loopy...
Found and reported 0 problems.

==IVISNAV:LTP==
5. Executing LTP pass (find longest path).
Warning: Detected loop at \\w1 in loopy
Warning: Detected loop at \\w1 in loopy

Longest topological path in loopy (length=2):
    0: \\b
    1: \\w1 (via $abc$2154$auto$blifparse.cc:525:parse_blif$2157)
    2: \\y (via $abc$2154$auto$blifparse.cc:525:parse_blif$2156)
==IVISNAV:END==

End of script.
";

/// `ltp -noff <selection>` on fp32_mul after synth_xilinx (abridged names).
const LTP_FP32_MUL: &str = "
5. Executing LTP pass (find longest path).

Longest topological path in fp32_mul (length=13):
    0: \\s2_prod [21]
    1: $techmap3533$abc$3251.A [2] (via $abc$3251$3361)
    2: $techmap3534$abc$3251.A [0] (via $abc$3251$3360)
    3: $auto$alumacc.cc:485:replace_alu$1827.X [0] (via $abc$3251$3368)
    4: $auto$alumacc.cc:485:replace_alu$1827.CO [3] (via slice[0].genblk1.carry4)
    5: $auto$alumacc.cc:485:replace_alu$1827.CO [7] (via slice[1].genblk1.carry4)
    6: $auto$alumacc.cc:485:replace_alu$1827.CO [11] (via slice[2].genblk1.carry4)
    7: $auto$alumacc.cc:485:replace_alu$1827.CO [15] (via slice[3].genblk1.carry4)
    8: $auto$alumacc.cc:485:replace_alu$1827.CO [19] (via slice[4].genblk1.carry4)
    9: $auto$alumacc.cc:485:replace_alu$1827.CO [23] (via slice[5].genblk1.carry4)
   10: \\r_sig [24] (via slice[6].genblk1.carry4)
   11: $techmap3509$abc$3251.A [3] (via $abc$3251$3265.mux8)
   12: \\r_huge (via $abc$3251$3260)
   13: $auto$xilinx_dffopt.cc:347:execute$3712 (via $auto$xilinx_dffopt.cc:341:execute$3711)

End of script. Logfile hash: 4e5d5bd237
";

#[test]
fn stat_fp32_mul_counts() {
    let c = parse_stat(STAT_FP32_MUL).expect("parses");
    // LUT2..LUT6 and the two INV.
    assert_eq!(c.lut(), 49 + 46 + 2 + 11 + 47 + 2);
    assert_eq!(c.lut(), 157);
    assert_eq!(c.ff(), 114);
    assert_eq!(c.dsp(), 2);
    assert_eq!(c.get("CARRY4"), 16);
    assert_eq!(c.get("MUXF7"), 22);
    assert_eq!(c.lutram(), 0);
    assert_eq!(c.bram(), 0.0);
    assert_eq!(c.latches(), 0);
    assert_eq!(c.cells.len(), 13);
}

#[test]
fn stat_memories_weights() {
    let c = parse_stat(STAT_MEMS).expect("parses");
    // RAM128X1D 4, RAM32M 2 x 4, RAM32X1D 2, RAM64M 3 x 4, RAM64X1S 1, SRLC32E 2 x 1.
    assert_eq!(c.lutram(), 4 + 8 + 2 + 12 + 1 + 2);
    assert_eq!(c.bram(), 1.0 + 1.5);
    assert_eq!(c.ff(), 4);
    assert_eq!(c.lut(), 0);
}

#[test]
fn stat_hierarchy_uses_totals() {
    let c = parse_stat(STAT_HIER).expect("parses");
    assert_eq!(c.lut(), 7);
    assert_eq!(c.ff(), 7);
    assert_eq!(c.get("sub"), 0);
}

#[test]
fn stat_garbage_is_a_parse_error() {
    assert!(matches!(
        parse_stat("nothing here"),
        Err(SynthError::Parse(_))
    ));
    assert!(matches!(
        parse_stat("\n=== m ===\n   Number of wires: 3\n"),
        Err(SynthError::Parse(_))
    ));
}

#[test]
fn ltp_depth_and_endpoints() {
    let d = parse_ltp(LTP_FP32_MUL).expect("a path");
    assert_eq!(d.levels, 13);
    assert_eq!(d.path.len(), 14);
    assert_eq!(d.start, "\\s2_prod [21]");
    assert_eq!(d.end, "$auto$xilinx_dffopt.cc:347:execute$3712");
    assert_eq!(d.module, "fp32_mul");
    assert!(parse_ltp("no path printed").is_none());
}

/// A design kept hierarchical: one path per module; the longest is kept.
const LTP_HIER: &str = "
Longest topological path in $paramod\\lzc\\WIDTH=s32'00000000000000000000000000011011 (length=7):
    0: \\i_x [3]
    7: \\o_count [1] (via $abc$1$2)
Longest topological path in fp32_div (length=24):
    0: \\s_rem [1]
   24: \\s_q [0] (via $abc$3$4)
Longest topological path in top (length=24):
    0: \\a
   24: \\b (via $abc$5$6)
Longest topological path in fp32_mul (length=14):
    0: \\s2_prod [21]
";

#[test]
fn ltp_keeps_the_longest_module_path() {
    let d = parse_ltp(LTP_HIER).expect("a path");
    assert_eq!(d.levels, 24);
    assert_eq!(d.module, "fp32_div");
    assert_eq!(
        (d.start.as_str(), d.end.as_str()),
        ("\\s_rem [1]", "\\s_q [0]")
    );
    assert_eq!(d.path.len(), 2);
}

#[test]
fn loops_and_latches_are_found() {
    let loops = parse_loops(LOG_LOOPY);
    assert_eq!(loops.len(), 2, "{loops:?}");
    assert_eq!(
        loops[0],
        "module loopy: cell $and$t.v:3$1 ($and), cell $or$t.v:4$2 ($or), wire \\w1, wire \\w2"
    );
    assert_eq!(loops[1], "ltp: loop at \\w1 in loopy");
    assert_eq!(parse_inferred_latches(LOG_LOOPY), vec!["\\loopy.\\l"]);

    let r = parse_log("loopy", &[], LOG_LOOPY).expect("parses");
    assert_eq!(r.lut, 2);
    assert_eq!(r.latch_cells, 1);
    assert_eq!(r.latches, vec!["\\loopy.\\l", "1 x LDCE cell"]);
    assert_eq!(r.loops.len(), 2);
    assert_eq!(r.depth.as_ref().map(|d| d.levels), Some(2));
    assert_eq!(r.depth.as_ref().map(|d| d.end.as_str()), Some("\\y"));
    let t = format_table(&r);
    assert!(t.contains("latches: 2"), "{t}");
    assert!(t.contains("combinational loops: 2"), "{t}");
}

#[test]
fn clean_log_reports_none() {
    let log = format!("==IVISNAV:STAT=={STAT_FP32_MUL}==IVISNAV:CHECK==\nFound and reported 0 problems.\n==IVISNAV:LTP=={LTP_FP32_MUL}==IVISNAV:END==\n");
    let r = parse_log("fp32_mul", &[("N".into(), "8".into())], &log).expect("parses");
    assert_eq!(
        (r.lut, r.ff, r.dsp, r.carry4, r.muxf),
        (157, 114, 2, 16, 32)
    );
    assert!(r.latches.is_empty());
    assert!(r.loops.is_empty());
    assert_eq!(r.depth.as_ref().map(|d| d.levels), Some(13));
    let t = format_table(&r);
    assert!(t.contains("fp32_mul (N=8)"), "{t}");
    assert!(t.contains("latches: none"), "{t}");
    assert!(t.contains("combinational loops: none"), "{t}");
    assert!(t.contains("13 levels"), "{t}");
    // Resource rows: name, available, used, %, paper, paper %.
    let row = |name: &str| -> Vec<String> {
        t.lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("no {name} row in\n{t}"))
            .split_whitespace()
            .map(String::from)
            .collect()
    };
    assert_eq!(
        row("LUT"),
        ["LUT", "53200", "157", "0.30", "35488", "66.71"]
    );
    assert_eq!(
        row("LUTRAM"),
        ["LUTRAM", "17400", "0", "0.00", "1555", "8.94"]
    );
    assert_eq!(row("FF"), ["FF", "106400", "114", "0.11", "14968", "14.07"]);
    assert_eq!(
        row("BRAM"),
        ["BRAM", "140.0", "0.0", "0.00", "12.5", "8.93"]
    );
    assert_eq!(row("DSP"), ["DSP", "220", "2", "0.91", "120", "54.55"]);
    assert_eq!(row("CARRY4"), ["CARRY4", "13300", "16", "0.12", "-", "-"]);
}

#[test]
fn missing_stat_marker_is_an_error() {
    assert!(matches!(
        parse_log("x", &[], "ERROR: nothing"),
        Err(SynthError::Parse(_))
    ));
}

fn rtl_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../rtl")
}

#[test]
fn yosys_missing_is_reported() {
    let opts = SynthOptions {
        top: "fp32_mul".into(),
        rtl_root: rtl_root(),
        yosys: PathBuf::from("/nonexistent/bin/yosys-0.23"),
        ..SynthOptions::default()
    };
    let err = run_yosys(&opts).expect_err("no such binary");
    assert!(matches!(err, SynthError::YosysMissing { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains("yosys not found"), "{msg}");
    assert!(msg.contains("apt-get install yosys"), "{msg}");
}

#[test]
fn script_shape_and_argument_checks() {
    let mut opts = SynthOptions {
        top: "ivisnav_core".into(),
        params: vec![("N".into(), "6".into()), ("ITERS".into(), "3".into())],
        ..SynthOptions::default()
    };
    let s = yosys_script(&opts, &[PathBuf::from("core/a.v"), PathBuf::from("fp/b.v")]).unwrap();
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines[0], "read_verilog -sv -Icore -Ifp core/a.v fp/b.v");
    assert_eq!(lines[1], "chparam -set N 6 -set ITERS 3 ivisnav_core");
    assert_eq!(
        lines[2],
        "synth_xilinx -family xc7 -flatten -noiopad -top ivisnav_core"
    );
    assert!(s.contains("\nstat\n") && s.contains("\ncheck\n") && s.contains("\nltp -noff "));

    opts.params = vec![("N".into(), "6; shell rm -rf /".into())];
    assert!(matches!(
        yosys_script(&opts, &[]),
        Err(SynthError::BadArgument { .. })
    ));
    opts.params.clear();
    opts.top = "top; stat".into();
    assert!(matches!(
        yosys_script(&opts, &[]),
        Err(SynthError::BadArgument { .. })
    ));
}

#[test]
fn no_sources_is_an_error() {
    let d = tempfile::tempdir().unwrap();
    for sub in ["common", "fp", "core"] {
        std::fs::create_dir(d.path().join(sub)).unwrap();
    }
    let opts = SynthOptions {
        rtl_root: d.path().to_path_buf(),
        ..SynthOptions::default()
    };
    assert!(matches!(
        run_yosys(&opts),
        Err(SynthError::NoSources { .. })
    ));
    let opts = SynthOptions {
        rtl_root: d.path().join("absent"),
        ..SynthOptions::default()
    };
    assert!(matches!(run_yosys(&opts), Err(SynthError::Io { .. })));
}

fn have_yosys() -> bool {
    Command::new("yosys").arg("-V").output().is_ok()
}

#[test]
fn end_to_end_fp32_mul() {
    if !have_yosys() {
        eprintln!("yosys not installed: skipping the end-to-end run");
        return;
    }
    let d = tempfile::tempdir().unwrap();
    let log = d.path().join("yosys.log");
    let opts = SynthOptions {
        top: "fp32_mul".into(),
        rtl_root: rtl_root(),
        log: Some(log.clone()),
        ..SynthOptions::default()
    };
    let r = run_yosys(&opts).expect("synthesizes");
    eprintln!("{}", format_table(&r));
    assert_eq!(r.dsp, 2);
    assert_eq!(r.cells.get("DSP48E1"), Some(&2));
    assert!(r.latches.is_empty(), "{:?}", r.latches);
    assert!(r.loops.is_empty(), "{:?}", r.loops);
    assert!(r.lut > 50 && r.lut < 1000, "lut {}", r.lut);
    assert!(r.ff > 50 && r.ff < 500, "ff {}", r.ff);
    assert_eq!(r.lutram, 0);
    assert_eq!(r.bram, 0.0);
    let depth = r.depth.expect("ltp path");
    assert!(depth.levels >= 3 && depth.levels < 40, "{depth:?}");
    let text = std::fs::read_to_string(&log).expect("log written");
    assert!(text.contains("Printing statistics"));
}

#[test]
fn end_to_end_bad_parameter_fails() {
    if !have_yosys() {
        eprintln!("yosys not installed: skipping");
        return;
    }
    let opts = SynthOptions {
        top: "fp32_mul".into(),
        params: vec![("NO_SUCH_PARAM".into(), "1".into())],
        rtl_root: rtl_root(),
        ..SynthOptions::default()
    };
    let err = run_yosys(&opts).expect_err("unknown parameter");
    match err {
        SynthError::YosysFailed { tail, .. } => assert!(tail.contains("NO_SUCH_PARAM"), "{tail}"),
        e => panic!("unexpected {e:?}"),
    }
}

/// The full core at N = 6: several minutes single-threaded, so ignored by
/// default (`cargo test --release -p ivisnav --test synth -- --ignored --nocapture`).
#[test]
#[ignore]
fn end_to_end_ivisnav_core_n6() {
    let opts = SynthOptions {
        top: "ivisnav_core".into(),
        params: vec![("N".into(), "6".into())],
        rtl_root: rtl_root(),
        log: std::env::var_os("IVISNAV_SYNTH_LOG").map(PathBuf::from),
        ..SynthOptions::default()
    };
    let r = run_yosys(&opts).expect("synthesizes");
    println!("{}", format_table(&r));
    if let Some(d) = &r.depth {
        for step in &d.path {
            println!("  {step}");
        }
    }
    assert!(r.latches.is_empty(), "{:?}", r.latches);
    assert!(r.loops.is_empty(), "{:?}", r.loops);
    assert!(r.dsp > 0);
}

/// Issue 6: the top has no latches and no combinational loops, checked by
/// Yosys `synth_xilinx -family xc7` up to its coarse stage (where both
/// are final; see `SynthOptions::structure_only`). About 35 s (the full
/// flow, `ivisnav synth`, takes 3 to 8 minutes with the resource report).
#[test]
fn ivisnav_top_has_no_latches_or_loops() {
    if !have_yosys() {
        eprintln!("yosys not installed: skipping (ci/setup.sh installs it)");
        return;
    }
    let opts = SynthOptions {
        top: "ivisnav_top".into(),
        rtl_root: rtl_root(),
        structure_only: true,
        ..SynthOptions::default()
    };
    let r = run_yosys(&opts).expect("synthesizes");
    eprint!("{}", ivisnav::synth::format_structure(&r));
    assert!(r.latches.is_empty(), "latches: {:?}", r.latches);
    assert!(r.loops.is_empty(), "loops: {:?}", r.loops);
    // the netlist really was read: the MAC array's and the engine's DSPs
    // are mapped before the coarse stage (flip-flops are still generic cells):
    // 7 lanes x 6 partial products (2 x 3 pieces of the 48 x 48 product,
    // rtl/core/mac_pe.v), 3 x 2 for the engine's binary32 multiplier and
    // two fused multiply-adds (24 x 24 significands)
    assert_eq!(r.dsp, 7 * 6 + 3 * 2, "DSP48E1 count");
}

/// The structural check does find a latch and a loop (a module with both,
/// in a scratch rtl/ tree).
#[test]
fn structural_check_finds_a_latch_and_a_loop() {
    if !have_yosys() {
        eprintln!("yosys not installed: skipping");
        return;
    }
    let d = tempfile::tempdir().expect("tmp");
    for sub in ["common", "fp", "core"] {
        std::fs::create_dir(d.path().join(sub)).expect("mkdir");
    }
    std::fs::write(
        d.path().join("core/bad.v"),
        "module bad(input wire en, input wire d, input wire a, output reg q, output wire y);\n\
         always @(*) if (en) q = d;\n\
         wire t;\n\
         assign t = a ^ y;\n\
         assign y = ~t;\n\
         endmodule\n",
    )
    .expect("write");
    let opts = SynthOptions {
        top: "bad".into(),
        rtl_root: d.path().to_path_buf(),
        structure_only: true,
        ..SynthOptions::default()
    };
    let r = run_yosys(&opts).expect("synthesizes");
    assert!(
        !r.latches.is_empty(),
        "{}",
        ivisnav::synth::format_structure(&r)
    );
    assert!(
        !r.loops.is_empty(),
        "{}",
        ivisnav::synth::format_structure(&r)
    );
}

/// The timing estimate of a block (abc9 + sta) against the 5 ns budget.
fn timing_of(top: &str, params: &[(&str, &str)]) -> ivisnav::synth::TimingReport {
    let opts = SynthOptions {
        top: top.into(),
        params: params
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        rtl_root: rtl_root(),
        ..SynthOptions::default()
    };
    let r = ivisnav::synth::run_timing(&opts, ivisnav::synth::LOGIC_BUDGET_PS).expect("estimate");
    eprintln!("{}", ivisnav::synth::format_timing(&r));
    // a real path: from a register's clock (the BUFG and a clock-to-output
    // come first), and more than a register's worth of delay
    assert!(r.path.len() >= 3, "{:?}", r.path);
    assert!(r.worst_ps > 1000, "{}", r.worst_ps);
    assert_eq!(r.path[0].arrival_ps, r.worst_ps);
    r
}

/// The binary32 units and the MAC element, as the core instantiates them,
/// each within the logic budget of 100 MHz (5 ns of cell delay, half the
/// period; the estimate's terms: src/synth/timing.rs). The full top, the
/// MAC array, the engine and the register file run in the nightly workflow
/// (`ivisnav synth --timing --blocks`, about 3 minutes).
#[test]
fn timing_of_the_fp_units_and_the_mac_element_is_within_the_budget() {
    if !have_yosys() {
        eprintln!("yosys not installed: skipping");
        return;
    }
    // one Yosys per block, side by side (each is single-threaded)
    let reports: Vec<(&str, ivisnav::synth::TimingReport)> = std::thread::scope(|sc| {
        let handles: Vec<_> = ivisnav::synth::TIMING_BLOCKS
            .iter()
            .filter(|(t, _)| {
                t.starts_with("fp32_")
                    || t.starts_with("fix2")
                    || t.starts_with("fp2")
                    || *t == "mac_pe"
            })
            .map(|(top, params)| (*top, sc.spawn(move || timing_of(top, params))))
            .collect();
        handles
            .into_iter()
            .map(|(top, h)| (top, h.join().expect("estimate thread")))
            .collect()
    });
    assert_eq!(reports.len(), 6);
    for (top, r) in reports {
        assert!(
            r.within_budget() && r.over_budget == (0.0, 0.0),
            "{top}: {} ps over the {} ps budget, through {:?} ({:?})",
            r.worst_ps,
            r.budget_ps,
            r.source_lines(),
            r.signals()
        );
    }
}
