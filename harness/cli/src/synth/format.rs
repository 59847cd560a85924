//! The printed reports: the structural check's summary
//! ([`format_structure`]) and the resource table beside the xc7z020 and
//! the paper's Table II ([`format_table`]).

use std::fmt::Write as _;

use super::{paper, xc7z020, SynthReport};

/// The structural check's summary (see
/// [`SynthOptions::structure_only`](super::SynthOptions::structure_only)).
pub fn format_structure(r: &SynthReport) -> String {
    let mut s = String::new();
    let list = |v: &[String]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join("; ")
        }
    };
    let _ = writeln!(
        s,
        "Yosys synth_xilinx -family xc7 -flatten of {} up to its coarse stage (structural check)",
        r.top
    );
    let _ = writeln!(s, "latches: {}", list(&r.latches));
    let _ = writeln!(s, "combinational loops: {}", list(&r.loops));
    let _ = writeln!(s, "DSP48E1: {}", r.dsp);
    s
}

fn pct(used: f64, avail: f64) -> String {
    format!("{:.2}", 100.0 * used / avail)
}

/// The report as a table beside the paper's Table II (xc7z020).
pub fn format_table(r: &SynthReport) -> String {
    let mut s = String::new();
    let params = if r.params.is_empty() {
        String::new()
    } else {
        let p: Vec<String> = r.params.iter().map(|(k, v)| format!("{k}={v}")).collect();
        format!(" ({})", p.join(", "))
    };
    let _ = writeln!(
        s,
        "Yosys synth_xilinx -family xc7 -flatten of {}{params}, against the xc7z020 and the paper's Table II",
        r.top
    );
    let _ = writeln!(
        s,
        "{:<8} {:>10} {:>10} {:>8} {:>10} {:>8}",
        "resource", "available", "used", "%", "paper", "paper %"
    );
    let rows: [(&str, f64, f64, Option<f64>, bool); 6] = [
        (
            "LUT",
            xc7z020::LUT as f64,
            r.lut as f64,
            Some(paper::LUT as f64),
            false,
        ),
        (
            "LUTRAM",
            xc7z020::LUTRAM as f64,
            r.lutram as f64,
            Some(paper::LUTRAM as f64),
            false,
        ),
        (
            "FF",
            xc7z020::FF as f64,
            r.ff as f64,
            Some(paper::FF as f64),
            false,
        ),
        ("BRAM", xc7z020::BRAM, r.bram, Some(paper::BRAM), true),
        (
            "DSP",
            xc7z020::DSP as f64,
            r.dsp as f64,
            Some(paper::DSP as f64),
            false,
        ),
        (
            "CARRY4",
            xc7z020::CARRY4 as f64,
            r.carry4 as f64,
            None,
            false,
        ),
    ];
    for (name, avail, used, pap, frac) in rows {
        let num = |v: f64| {
            if frac {
                format!("{v:.1}")
            } else {
                format!("{v:.0}")
            }
        };
        let (pv, pp) = match pap {
            Some(p) => (num(p), pct(p, avail)),
            None => ("-".into(), "-".into()),
        };
        let _ = writeln!(
            s,
            "{:<8} {:>10} {:>10} {:>8} {:>10} {:>8}",
            name,
            num(avail),
            num(used),
            pct(used, avail),
            pv,
            pp
        );
    }
    let _ = writeln!(
        s,
        "(LUT is logic LUTs only; Vivado's LUT, the paper's, includes LUTRAM: LUT + LUTRAM = {})",
        r.lut + r.lutram
    );
    if r.latches.is_empty() {
        let _ = writeln!(s, "latches: none");
    } else {
        let _ = writeln!(s, "latches: {}", r.latches.len());
        for l in &r.latches {
            let _ = writeln!(s, "  {l}");
        }
    }
    if r.loops.is_empty() {
        let _ = writeln!(s, "combinational loops: none");
    } else {
        let _ = writeln!(s, "combinational loops: {}", r.loops.len());
        for l in &r.loops {
            let _ = writeln!(s, "  {l}");
        }
    }
    match &r.depth {
        Some(d) => {
            let _ = writeln!(
                s,
                "logic depth (timing proxy, cells between registers incl. CARRY4 and MUXF7/8): {} levels in {}, from {} to {}",
                d.levels, d.module, d.start, d.end
            );
        }
        None => {
            let _ = writeln!(s, "logic depth: not reported by ltp");
        }
    }
    s
}
