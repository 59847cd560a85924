//! Parsing the Yosys log of a script written by
//! [`yosys_script`](super::yosys_script): the cell counts of `stat`
//! ([`CellCounts`]), the latches and combinational loops, the longest path
//! of `ltp` ([`LogicDepth`]), and the whole log into a [`SynthReport`]
//! ([`parse_log`]).

use std::collections::BTreeMap;

use super::{SynthError, SynthReport, MARK_CHECK, MARK_END, MARK_LTP, MARK_STAT};

/// The longest register-to-register logic path, the timing proxy.
///
/// Computed by Yosys's `ltp` (longest topological path) on the flattened,
/// mapped netlist, over the selection [`LTP_SELECTION`]: every cell except
/// `FD*` flip-flops, `LD*` latches, block RAMs, FIFOs, `DSP48E1`s and `SRL*`
/// shift registers (whose output is a storage bit), so the path starts at
/// a register output, a block RAM, DSP or SRL output or a top-level input,
/// and ends at a register input, a block RAM, DSP or SRL input or a
/// top-level output. `levels` is the number of cells on it: each LUT, each
/// `CARRY4`, each `MUXF7`/`MUXF8`, each distributed-RAM cell and each
/// `INV`/`BUFG` counts as one level. If Yosys prints one path per module
/// (a design kept hierarchical by `keep_hierarchy`), the longest is kept.
///
/// What it does not capture: routing delay (often half of a 7-series path);
/// real cell delays (a `CARRY4` hop is ~0.1 ns against ~0.5 ns for a LUT
/// plus its net, so a long carry chain reads as many levels yet is fast, and
/// a `MUXF7`/`MUXF8` stage is cheaper than a LUT); the internal timing of a
/// DSP48E1 (treated as a register boundary, which holds only when its
/// A/B/M/P registers are used, as in this design's pipelined units) and of
/// block RAMs (clock-to-out of an unregistered output is ~2 ns); fan-out;
/// clock skew and uncertainty; multicycle or false paths. A distributed RAM
/// (`RAM32M`, `RAM64M`, ...) is treated as combinational, which is right for
/// its asynchronous read (address to data out) but also admits its
/// write-data to data-out arc, which is really through a storage bit. Paths
/// that cross a kept module boundary are cut there. It is a topological
/// count for comparing designs, not a timing analysis.
///
/// [`LTP_SELECTION`]: super::LTP_SELECTION
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LogicDepth {
    /// The module the path is in (the top, once flattened).
    pub module: String,
    /// Cells on the longest path.
    pub levels: u32,
    /// The net the path starts from.
    pub start: String,
    /// The net the path ends at.
    pub end: String,
    /// Every net on the path, with the cell that drives it after the first,
    /// as Yosys prints them.
    pub path: Vec<String>,
}

/// The resource counts of one `stat` output.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CellCounts {
    /// Cell type to count.
    pub cells: BTreeMap<String, u64>,
}

impl CellCounts {
    /// The count of one cell type (0 if absent).
    pub fn get(&self, ty: &str) -> u64 {
        self.cells.get(ty).copied().unwrap_or(0)
    }

    fn sum(&self, types: &[&str]) -> u64 {
        types.iter().map(|t| self.get(t)).sum()
    }

    /// LUT1..LUT6 and INV (a LUT1 on 7-series).
    pub fn lut(&self) -> u64 {
        self.sum(&["LUT1", "LUT2", "LUT3", "LUT4", "LUT5", "LUT6", "INV"])
    }

    /// LUT sites used as memory.
    pub fn lutram(&self) -> u64 {
        self.sum(&["RAM32X1S", "RAM64X1S", "SRL16E", "SRLC16E", "SRLC32E"])
            + 2 * self.sum(&["RAM32X1D", "RAM64X1D", "RAM128X1S"])
            + 4 * self.sum(&["RAM32M", "RAM64M", "RAM128X1D", "RAM256X1S"])
    }

    /// Flip-flops.
    pub fn ff(&self) -> u64 {
        self.sum(&["FDRE", "FDSE", "FDCE", "FDPE"])
    }

    /// Block RAM in 36 Kb tiles.
    pub fn bram(&self) -> f64 {
        self.sum(&["RAMB36E1", "FIFO36E1"]) as f64
            + 0.5 * self.sum(&["RAMB18E1", "FIFO18E1"]) as f64
    }

    /// DSP48E1.
    pub fn dsp(&self) -> u64 {
        self.get("DSP48E1")
    }

    /// Latch cells: `LDCE`, `LDPE` and Yosys's internal latch types.
    pub fn latches(&self) -> u64 {
        self.cells
            .iter()
            .filter(|(t, _)| is_latch_type(t))
            .map(|(_, n)| n)
            .sum()
    }
}

fn is_latch_type(t: &str) -> bool {
    matches!(t, "LDCE" | "LDPE" | "$dlatch" | "$adlatch" | "$dlatchsr")
        || t.starts_with("$_DLATCH_")
        || t.starts_with("$_DLATCHSR_")
}

/// Parses the cell list of a Yosys `stat` output. With several module
/// sections (an unflattened design), the last one is used: the
/// `design hierarchy` totals when Yosys prints them.
pub fn parse_stat(text: &str) -> Result<CellCounts, SynthError> {
    let sections: Vec<&str> = text.split("\n===").collect();
    if sections.len() < 2 {
        return Err(SynthError::Parse(
            "no `=== module ===` section in the stat output".into(),
        ));
    }
    let last = sections[sections.len() - 1];
    let mut lines = last.lines();
    let mut seen_cells = false;
    for line in lines.by_ref() {
        if line.trim_start().starts_with("Number of cells:") {
            seen_cells = true;
            break;
        }
    }
    if !seen_cells {
        return Err(SynthError::Parse(
            "no `Number of cells:` line in the stat output".into(),
        ));
    }
    let mut cells = BTreeMap::new();
    for line in lines {
        let mut it = line.split_whitespace();
        let (Some(ty), Some(n), None) = (it.next(), it.next(), it.next()) else {
            break;
        };
        let Ok(n) = n.parse::<u64>() else {
            break;
        };
        *cells.entry(ty.to_string()).or_insert(0) += n;
    }
    Ok(CellCounts { cells })
}

/// Finds the combinational loops in a Yosys log: every `check` warning
/// `found logic loop in module M:` (with the cells and wires listed under it)
/// and every `ltp` warning `Detected loop at W in M`. Duplicates are dropped.
pub fn parse_loops(text: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut push = |s: String| {
        if !out.contains(&s) {
            out.push(s);
        }
    };
    let lines: Vec<&str> = text.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i].trim();
        if let Some(rest) = l.strip_prefix("Warning: found logic loop in module ") {
            let module = rest.trim_end_matches(':');
            let mut parts = Vec::new();
            let mut k = i + 1;
            while k < lines.len() && lines[k].starts_with("    ") {
                parts.push(lines[k].trim().to_string());
                k += 1;
            }
            push(format!("module {module}: {}", parts.join(", ")));
            i = k;
            continue;
        }
        if let Some(rest) = l.strip_prefix("Warning: Detected loop at ") {
            push(format!("ltp: loop at {rest}"));
        }
        i += 1;
    }
    out
}

/// The signals Yosys inferred latches for (`Latch inferred for signal ...`
/// lines of `proc_dlatch`).
pub fn parse_inferred_latches(text: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for l in text.lines() {
        if let Some(rest) = l.trim().strip_prefix("Latch inferred for signal ") {
            let sig = rest.split(" from process").next().unwrap_or(rest);
            let sig = sig.trim().trim_start_matches('`').trim_end_matches('\'');
            let s = sig.to_string();
            if !out.contains(&s) {
                out.push(s);
            }
        }
    }
    out
}

/// Parses `ltp` output: of the `Longest topological path in M
/// (length=N):` blocks (one per module), the longest; the first of equals.
pub fn parse_ltp(text: &str) -> Option<LogicDepth> {
    const HEAD: &str = "Longest topological path in ";
    let lines: Vec<&str> = text.lines().collect();
    let mut best: Option<LogicDepth> = None;
    for (i, l) in lines.iter().enumerate() {
        let Some(rest) = l.trim_start().strip_prefix(HEAD) else {
            continue;
        };
        let Some((module, len)) = rest.rsplit_once(" (length=") else {
            continue;
        };
        let Some(Ok(levels)) = len.split(')').next().map(|n| n.trim().parse::<u32>()) else {
            continue;
        };
        let mut path = Vec::new();
        for l in &lines[i + 1..] {
            let Some((idx, step)) = l.trim().split_once(": ") else {
                break;
            };
            if idx.parse::<u32>().is_err() {
                break;
            }
            path.push(step.to_string());
        }
        if best.as_ref().is_some_and(|b| b.levels >= levels) {
            continue;
        }
        let net = |s: &String| s.split(" (via ").next().unwrap_or(s).to_string();
        best = Some(LogicDepth {
            module: module.to_string(),
            levels,
            start: path.first().map(net).unwrap_or_default(),
            end: path.last().map(net).unwrap_or_default(),
            path,
        });
    }
    best
}

/// The text between `from` and the next marker (or the end).
fn section<'a>(log: &'a str, from: &str) -> Option<&'a str> {
    let start = log.find(from)? + from.len();
    let rest = &log[start..];
    let end = [MARK_STAT, MARK_CHECK, MARK_LTP, MARK_END]
        .iter()
        .filter_map(|m| rest.find(m))
        .min()
        .unwrap_or(rest.len());
    Some(&rest[..end])
}

/// Parses the whole log of a script written by
/// [`yosys_script`](super::yosys_script).
pub fn parse_log(
    top: &str,
    params: &[(String, String)],
    log: &str,
) -> Result<SynthReport, SynthError> {
    let stat = section(log, MARK_STAT)
        .ok_or_else(|| SynthError::Parse(format!("no {MARK_STAT} marker (stat not reached)")))?;
    let counts = parse_stat(stat)?;
    let depth = section(log, MARK_LTP).and_then(parse_ltp);
    let mut latches = parse_inferred_latches(log);
    for (t, n) in &counts.cells {
        if is_latch_type(t) {
            latches.push(format!("{n} x {t} cell"));
        }
    }
    Ok(SynthReport {
        top: top.to_string(),
        params: params.to_vec(),
        lut: counts.lut(),
        lutram: counts.lutram(),
        ff: counts.ff(),
        bram: counts.bram(),
        dsp: counts.dsp(),
        carry4: counts.get("CARRY4"),
        muxf: counts.get("MUXF7") + counts.get("MUXF8"),
        latch_cells: counts.latches(),
        latches,
        loops: parse_loops(log),
        depth,
        cells: counts.cells,
    })
}
