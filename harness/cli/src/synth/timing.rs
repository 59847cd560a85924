//! The static-timing estimate: Yosys's abc9 flow (`synth_xilinx -family
//! xc7 -flatten -abc9`, which maps with the cells' delay models) and its
//! `sta` on the mapped netlist with the Xilinx cells' `specify` delays.
//!
//! It gives the latest arrival time of any endpoint (in ps, from the clock
//! input through the BUFG and a register's clock-to-output, then the
//! logic), the path to it named at the RTL level (the source lines and the
//! RTL signals its cells and nets come from), and the share of endpoints
//! that arrive after the budget ([`LOGIC_BUDGET_PS`]), read from `sta`'s
//! arrival histogram (its bars are scaled to 60 marks for the fullest
//! bucket, so they give shares, not counts). It is an estimate and
//! not a sign-off: cell delays from Yosys's Xilinx models, no routing, no
//! placement, no setup time. On 7-series parts routing commonly adds as much
//! again as the logic, so the budget is half the 10 ns period.

use std::fmt::Write as _;
use std::path::PathBuf;

use super::run::{check_top_and_params, chparam_line, run_script, source_list};
use super::{SynthError, SynthOptions, MARK_END};

/// The logic budget at 100 MHz: half the period, the other half left for
/// routing (a documented parameter; `ivisnav synth --timing --budget-ns`).
pub const LOGIC_BUDGET_PS: u32 = 5000;

const MARK_STA: &str = "==IVISNAV:STA==";

/// One cell of the worst path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Step {
    /// Arrival at this cell's output, ps.
    pub arrival_ps: u32,
    /// The cell's name.
    pub cell: String,
    /// Its type and the arc taken (`CARRY4.CI->O`, `DSP48E1.CLK->P`).
    pub arc: String,
    /// The net on the arc's input pin (for a register's clock-to-output
    /// step, the clock).
    pub net: String,
}

/// The estimate for one top.
#[derive(Debug, Clone, PartialEq)]
pub struct TimingReport {
    /// The top module.
    pub top: String,
    /// The latest arrival, ps.
    pub worst_ps: u32,
    /// The path to it, endpoint first.
    pub path: Vec<Step>,
    /// The share of endpoints that arrive after the budget, at least and
    /// at most (from the arrival histogram: a bucket that straddles the
    /// budget counts only for the upper end).
    pub over_budget: (f64, f64),
    /// The budget, ps.
    pub budget_ps: u32,
}

impl TimingReport {
    /// The source lines the path's cells come from (`core/mac_pe.v:57`),
    /// in path order, endpoint first, each once.
    pub fn source_lines(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for s in &self.path {
            for text in [&s.cell, &s.net] {
                for r in source_refs(text) {
                    if !out.contains(&r) {
                        out.push(r);
                    }
                }
            }
        }
        out
    }

    /// The RTL signals on the path (public net names: `s1_a_sig [0]`,
    /// `u_core.u_array.g_pe[5].u_pe.s2_p [3]`), endpoint first, each once;
    /// the clock tree left out (the BUFG, the clock input, and the clock
    /// net that a register's clock-to-output step is driven from).
    pub fn signals(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for s in &self.path {
            let clocked = s.arc.contains(".C->") || s.arc.contains("CLK->");
            if clocked || s.arc.starts_with("BUFG") || s.arc == "<primary input>" {
                continue;
            }
            for text in [&s.net, &s.cell] {
                if let Some(name) = text.strip_prefix('\\') {
                    let name = name.to_string();
                    if !out.contains(&name) {
                        out.push(name);
                    }
                }
            }
        }
        out
    }

    /// Whether the worst arrival is within the budget.
    pub fn within_budget(&self) -> bool {
        self.worst_ps <= self.budget_ps
    }
}

/// `file.v:LINE` references in a Yosys name.
fn source_refs(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let b = text.as_bytes();
    let mut i = 0;
    while let Some(k) = text[i..].find(".v:") {
        let dot = i + k;
        let mut s = dot;
        while s > 0 && (b[s - 1].is_ascii_alphanumeric() || b[s - 1] == b'_' || b[s - 1] == b'/') {
            s -= 1;
        }
        let mut e = dot + 3;
        while e < b.len() && b[e].is_ascii_digit() {
            e += 1;
        }
        if e > dot + 3 && s < dot {
            out.push(text[s..e].to_string());
        }
        i = dot + 3;
    }
    out
}

/// The Yosys script of the estimate.
pub fn timing_script(opts: &SynthOptions, sources: &[PathBuf]) -> Result<String, SynthError> {
    check_top_and_params(opts)?;
    let mut s = String::new();
    let _ = writeln!(s, "read_verilog -sv -Icore -Ifp{}", source_list(sources)?);
    s.push_str(&chparam_line(opts));
    let _ = writeln!(
        s,
        "synth_xilinx -family xc7 -flatten -noiopad -abc9 -top {}",
        opts.top
    );
    let _ = writeln!(s, "log {MARK_STA}");
    s.push_str("read_verilog -lib -specify +/xilinx/cells_sim.v\nsta\n");
    let _ = writeln!(s, "log {MARK_END}");
    Ok(s)
}

/// Runs the estimate for `opts.top` against `budget_ps`.
pub fn run_timing(opts: &SynthOptions, budget_ps: u32) -> Result<TimingReport, SynthError> {
    let sources = super::run::rtl_sources(&opts.rtl_root)?;
    let script = timing_script(opts, &sources)?;
    let log = run_script(opts, &script)?;
    parse_sta(&opts.top, &log, budget_ps)
}

/// Reads `sta`'s report from a log.
pub fn parse_sta(top: &str, log: &str, budget_ps: u32) -> Result<TimingReport, SynthError> {
    let bad = |msg: &str| SynthError::Parse(format!("sta report of {top}: {msg}"));
    let section = log
        .split(MARK_STA)
        .nth(1)
        .and_then(|t| t.split(MARK_END).next())
        .ok_or_else(|| bad("no sta section in the log"))?;
    let head = format!("Latest arrival time in '{top}' is ");
    let start = section
        .find(&head)
        .ok_or_else(|| bad("no \"Latest arrival time\" line"))?;
    let rest = &section[start + head.len()..];
    let worst_ps: u32 = rest
        .split(':')
        .next()
        .and_then(|v| v.trim().parse().ok())
        .ok_or_else(|| bad("the latest arrival is not a number"))?;
    let mut path: Vec<Step> = Vec::new();
    for line in rest.lines().skip(1) {
        if line.trim().is_empty() {
            break;
        }
        let t = line.trim_start();
        let (num, tail) = t.split_once(' ').unwrap_or((t, ""));
        // a cell step is "<arrival> <cell> (<arc>)", or "<arrival>
        // (<unknown>)" for an endpoint the sta pass does not recognise (a
        // LUT-RAM port); any other line names the net of the step before
        let paren = if tail.starts_with('(') {
            Some(0)
        } else {
            tail.rfind(" (").map(|i| i + 1)
        };
        let open = paren.filter(|_| tail.ends_with(')'));
        match (num.parse::<u32>(), open) {
            (Ok(arrival_ps), Some(open)) => {
                path.push(Step {
                    arrival_ps,
                    cell: tail[..open].trim().to_string(),
                    arc: tail[open + 1..tail.len() - 1].to_string(),
                    net: String::new(),
                });
            }
            _ => {
                if let Some(last) = path.last_mut() {
                    if last.net.is_empty() {
                        last.net = t.trim().to_string();
                    }
                }
            }
        }
    }
    if path.is_empty() {
        return Err(bad("an empty path"));
    }
    let over_budget = parse_histogram(section, budget_ps);
    Ok(TimingReport {
        top: top.to_string(),
        worst_ps,
        path,
        over_budget,
        budget_ps,
    })
}

/// The share of endpoints after `budget_ps` from the arrival histogram:
/// (at least, at most). Its buckets `(hi, lo]` hold arrivals above `lo` up
/// to `hi`, their bars scaled so that the fullest has 60 marks (`*`, and a
/// `+` for a remainder), so a bucket's share is its marks over all marks
/// (a `+` counted as half a mark). A bucket with `lo >= budget_ps` is over
/// it; one with `lo < budget_ps < hi` counts for the upper end only.
pub fn parse_histogram(section: &str, budget_ps: u32) -> (f64, f64) {
    let (mut over, mut straddle, mut all) = (0.0f64, 0.0f64, 0.0f64);
    for l in section.lines() {
        let t = l.trim();
        let Some(body) = t.strip_prefix('(') else {
            continue;
        };
        let Some((range, bars)) = body.split_once("] |") else {
            continue;
        };
        let Some((hi, lo)) = range.split_once(',') else {
            continue;
        };
        let (Ok(hi), Ok(lo)) = (hi.trim().parse::<u32>(), lo.trim().parse::<u32>()) else {
            continue;
        };
        let marks = bars.chars().filter(|c| *c == '*').count() as f64
            + if bars.contains('+') { 0.5 } else { 0.0 };
        all += marks;
        if lo >= budget_ps {
            over += marks;
        } else if hi > budget_ps {
            straddle += marks;
        }
    }
    if all == 0.0 {
        return (0.0, 0.0);
    }
    (over / all, (over + straddle) / all)
}

/// The estimate as text.
pub fn format_timing(r: &TimingReport) -> String {
    let mut t = String::new();
    let ns = |ps: u32| f64::from(ps) / 1000.0;
    let _ = writeln!(
        t,
        "timing estimate of {} (Yosys abc9 + sta: cell delays only, no routing, no placement; not a sign-off)",
        r.top
    );
    let _ = writeln!(
        t,
        "worst arrival: {:.3} ns ({}), budget {:.3} ns of logic at 100 MHz",
        ns(r.worst_ps),
        if r.within_budget() { "within" } else { "OVER" },
        ns(r.budget_ps)
    );
    let (lo, hi) = r.over_budget;
    if lo == hi {
        let _ = writeln!(t, "share of endpoints over the budget: {:.1} %", 100.0 * lo);
    } else {
        let _ = writeln!(
            t,
            "share of endpoints over the budget: {:.1} % to {:.1} %",
            100.0 * lo,
            100.0 * hi
        );
    }
    let _ = writeln!(t, "path, RTL source lines: {}", r.source_lines().join(", "));
    let _ = writeln!(t, "path, RTL signals: {}", r.signals().join(", "));
    let _ = writeln!(t, "path (arrival ps, cell arc):");
    for s in &r.path {
        let _ = writeln!(t, "  {:>6}  {}", s.arrival_ps, s.arc);
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    const LOG: &str = "junk\n==IVISNAV:STA==\n5. Executing STA pass (static timing analysis).\n\
Latest arrival time in 'mac_pe' is 7055:\n\
    7055 $auto$ff.cc:266:slice$2530 (FDRE.D)\n\
           $auto$alumacc.cc:485:replace_alu$1897.Y [61]\n\
    3048 $mul$core/mac_pe.v:57$3.genblk1.sliceB[1].mul (DSP48E1.CLK->P)\n\
           $techmap9649$mul$core/mac_pe.v:57$3.mul.CLK\n\
      96 $auto$clkbufmap.cc:261:execute$9995 (BUFG.I->O)\n\
       0   \\i_clk (<primary input>)\n\n\
Arrival histogram:\n legend: * represents 1 endpoint(s)\n         + represents [1,1) endpoint(s)\n\
(  7100,   6740] |**+\n(  6740,   5000] |***+\n(  5000,   4800] |*+\n(  4800,   4000] |*****\n\
==IVISNAV:END==\n";

    /// Yosys 0.23 ends a path at an endpoint it has no timing for (a
    /// LUT-RAM port) with "<arrival> (<unknown>)" and a warning line.
    #[test]
    fn an_unknown_endpoint_is_a_step() {
        let log = "==IVISNAV:STA==\nLatest arrival time in 'top' is 5080:\n\
    5080 (<unknown>)\n\
Warning: Critical-path does not terminate in a recognised endpoint.\n\
           $abc$1$aiger$27477\n\
    5080 $auto$alumacc.cc:485:replace_alu$25371.carry4 (CARRY4.S->CO)\n\
           $abc$1$aiger$27462\n\
     399 $auto$ff.cc:266:slice$39553 (FDRE.C->Q)\n\
           \\u_core.i_clk\n\n==IVISNAV:END==\n";
        let r = parse_sta("top", log, 5000).expect("parsed");
        assert_eq!(r.worst_ps, 5080);
        assert_eq!(r.path.len(), 3);
        assert_eq!(
            (r.path[0].cell.as_str(), r.path[0].arc.as_str()),
            ("", "<unknown>")
        );
        assert_eq!(r.path[1].arc, "CARRY4.S->CO");
        assert_eq!(r.path[2].cell, "$auto$ff.cc:266:slice$39553");
    }

    #[test]
    fn the_report_is_read() {
        let r = parse_sta("mac_pe", LOG, 5000).expect("parsed");
        assert_eq!(r.worst_ps, 7055);
        assert_eq!(r.path.len(), 4);
        assert_eq!(r.path[1].arc, "DSP48E1.CLK->P");
        assert_eq!(
            r.path[0].net,
            "$auto$alumacc.cc:485:replace_alu$1897.Y [61]"
        );
        assert_eq!(r.source_lines(), ["core/mac_pe.v:57"]);
        // the clock tree is not a signal of the path
        assert!(r.signals().is_empty(), "{:?}", r.signals());
        // 2.5 + 3.5 of 12.5 marks over 5000 ps; the 4900 budget straddles
        // the (5000, 4800] bucket
        assert_eq!(r.over_budget, (6.0 / 12.5, 6.0 / 12.5));
        assert!(!r.within_budget());
        assert_eq!(
            parse_sta("mac_pe", LOG, 4900).expect("parsed").over_budget,
            (6.0 / 12.5, 7.5 / 12.5)
        );
        assert!(parse_sta("other", LOG, 5000).is_err());
    }

    #[test]
    fn shares_do_not_depend_on_the_scale() {
        let h =
            " legend: * represents 4 endpoint(s)\n(  9000,   6000] |**+\n(  6000,   0] |******\n";
        // the second bucket straddles 5000 ps
        assert_eq!(parse_histogram(h, 5000), (2.5 / 8.5, 1.0));
        assert_eq!(parse_histogram(h, 7000), (0.0, 2.5 / 8.5));
        assert_eq!(parse_histogram("", 5000), (0.0, 0.0));
    }
}
