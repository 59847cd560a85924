//! The Yosys synthesis report of `ivisnav synth`: resources, latches,
//! combinational loops and a logic-depth timing proxy.
//!
//! [`run_yosys`] reads every `.v` file under `rtl/common`, `rtl/fp` and
//! `rtl/core` (including the generated ROM module `fpe_rom.v`), applies the
//! requested parameters to the top with `chparam -set`, runs
//! `synth_xilinx -family xc7 -flatten -noiopad`, then `stat`, `check` and the
//! logic-depth pass ([`LogicDepth`]), and parses the log
//! ([`parse_log`]). [`format_table`] prints the figures beside the paper's
//! Table II.
//!
//! `-flatten`: Yosys 0.23's `synth_xilinx` keeps the hierarchy unless told
//! otherwise; flattening optimizes across module boundaries as Vivado's
//! default `-flatten_hierarchy rebuilt` does, and `ltp` only follows paths
//! inside one module. `-noiopad`: the core sits behind the Zynq PS, not on
//! pads, so no IBUF/OBUF are inserted.
//!
//! # Cells counted
//!
//! | figure | cell types | weight |
//! |---|---|---|
//! | LUT | `LUT1`..`LUT6`, `INV` (a 7-series `INV` is a LUT1) | 1 each (Yosys does not pair two LUT5 into one LUT6 site as Vivado may, so this is an upper bound of LUT sites used as logic) |
//! | LUTRAM | `RAM32X1S`, `RAM64X1S`, `SRL16E`, `SRLC16E`, `SRLC32E` | 1 LUT |
//! | | `RAM32X1D`, `RAM64X1D`, `RAM128X1S` | 2 LUTs |
//! | | `RAM32M`, `RAM64M`, `RAM128X1D`, `RAM256X1S` | 4 LUTs |
//! | FF | `FDRE`, `FDSE`, `FDCE`, `FDPE` | 1 |
//! | BRAM | `RAMB36E1`, `FIFO36E1` | 1 (36 Kb tile) |
//! | | `RAMB18E1`, `FIFO18E1` | 0.5 |
//! | DSP | `DSP48E1` | 1 |
//! | CARRY4 | `CARRY4` | 1 |
//! | latches | `LDCE`, `LDPE`, `$dlatch`, `$adlatch`, `$dlatchsr`, `$_DLATCH_*`, `$_DLATCHSR_*` | 1 |
//!
//! LUTRAM is counted as Vivado's "LUT as Memory" (distributed RAM and shift
//! registers, in SLICEM LUT sites). Vivado's "Slice LUTs" total, the paper's
//! LUT figure, includes LUT as Memory; here LUT counts logic LUTs only, so the
//! figure comparable with the paper's LUT is LUT + LUTRAM.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Resources of the Zynq-7020 (xc7z020) fabric.
pub mod xc7z020 {
    /// Slice LUTs.
    pub const LUT: u64 = 53_200;
    /// LUTs usable as memory (SLICEM).
    pub const LUTRAM: u64 = 17_400;
    /// Slice registers.
    pub const FF: u64 = 106_400;
    /// 36 Kb block RAM tiles.
    pub const BRAM: f64 = 140.0;
    /// DSP48E1 slices.
    pub const DSP: u64 = 220;
    /// CARRY4 (one per slice).
    pub const CARRY4: u64 = 13_300;
}

/// The paper's Table II (Bhaskara, Sung and Majji, Zynq-7020, Vivado).
pub mod paper {
    /// LUT.
    pub const LUT: u64 = 35_488;
    /// LUTRAM.
    pub const LUTRAM: u64 = 1_555;
    /// FF.
    pub const FF: u64 = 14_968;
    /// BRAM (36 Kb tiles).
    pub const BRAM: f64 = 12.5;
    /// DSP.
    pub const DSP: u64 = 120;
}

/// Markers the generated script logs between its passes, so the parser can
/// find each pass's output whatever else synthesis printed.
const MARK_STAT: &str = "==IVISNAV:STAT==";
const MARK_CHECK: &str = "==IVISNAV:CHECK==";
const MARK_LTP: &str = "==IVISNAV:LTP==";
const MARK_END: &str = "==IVISNAV:END==";

/// The `ltp` selection: every cell except the register-like ones, which
/// thereby break paths. `ltp -noff` alone only skips Yosys's internal
/// `$dff`-style cells, not the Xilinx primitives `synth_xilinx` maps to (a
/// plain `ltp -noff` after `synth_xilinx` runs straight through `FDRE`s from
/// the clock net), hence the explicit selection.
///
/// Yosys selections are a stack: the six patterns are merged by five `%u`
/// and the union is inverted by `%n`.
pub const LTP_SELECTION: &str = "t:FD* t:LD* t:RAMB* t:FIFO* t:DSP48E1 t:SRL* %u %u %u %u %u %n";

/// What to synthesize.
#[derive(Debug, Clone)]
pub struct SynthOptions {
    /// Top module.
    pub top: String,
    /// Parameters of the top, `(name, value)`, applied with `chparam -set`.
    pub params: Vec<(String, String)>,
    /// The `rtl/` directory.
    pub rtl_root: PathBuf,
    /// The Yosys binary.
    pub yosys: PathBuf,
    /// Where to write the full Yosys log (also written when Yosys fails).
    pub log: Option<PathBuf>,
    /// Stop `synth_xilinx` before its coarse stage (`-run begin:coarse`:
    /// `begin`, `prepare` and `map_dsp` run): the structural check only.
    /// Both of its findings are final there:
    /// - latches come from `proc_dlatch` (in `prepare`): a latch shows as
    ///   `Latch inferred` in the log and as a `$dlatch`-type cell. Later
    ///   passes map such cells (LDCE / LDPE) but never create one;
    /// - combinational loops: `check` runs on the word-level netlist, where
    ///   each cell counts as depending on all of its input bits. That
    ///   over-approximates the bit-level dependencies, so a design with no
    ///   loop here has none after the coarse, memory, fine-grained and LUT
    ///   mapping passes, which only refine cells into acyclic pieces.
    ///
    /// The DSP48E1s are mapped by then (`map_dsp`), so their count is
    /// reported; LUT and FF counts and the logic depth are not final, and
    /// are not reported. About 35 s for `ivisnav_top` (the full flow,
    /// `ivisnav synth`, 3 to 8 minutes; memory mapping alone took
    /// 89 s in a `yosys -d` run through LUT mapping).
    pub structure_only: bool,
}

impl Default for SynthOptions {
    fn default() -> Self {
        Self {
            top: "ivisnav_top".into(),
            params: Vec::new(),
            rtl_root: PathBuf::from("rtl"),
            yosys: PathBuf::from("yosys"),
            log: None,
            structure_only: false,
        }
    }
}

/// Why synthesis or its report failed.
#[derive(Debug, thiserror::Error)]
pub enum SynthError {
    /// The Yosys binary was not found.
    #[error("yosys not found (tried `{}`); apt-get install yosys", path.display())]
    YosysMissing {
        /// The binary tried.
        path: PathBuf,
    },
    /// Yosys exited with an error.
    #[error("yosys failed ({status}):\n{tail}")]
    YosysFailed {
        /// Exit status.
        status: String,
        /// The ERROR lines, or the last lines of the log.
        tail: String,
    },
    /// No Verilog sources were found.
    #[error("no .v files under {}", dir.display())]
    NoSources {
        /// The `rtl/` directory searched.
        dir: PathBuf,
    },
    /// The top name or a parameter is not acceptable in a Yosys script.
    #[error("invalid {what} `{value}`: {why}")]
    BadArgument {
        /// Which argument.
        what: &'static str,
        /// Its value.
        value: String,
        /// Why.
        why: &'static str,
    },
    /// The log lacks an expected section.
    #[error("cannot parse the yosys log: {0}")]
    Parse(String),
    /// A file operation failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path concerned.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}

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

/// The parsed figures.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SynthReport {
    /// Top module.
    pub top: String,
    /// Parameters applied.
    pub params: Vec<(String, String)>,
    /// Every cell type of the final `stat` with its count.
    pub cells: BTreeMap<String, u64>,
    /// Logic LUTs (LUT1..LUT6 and INV).
    pub lut: u64,
    /// LUT sites used as memory (see the module doc for the weights).
    pub lutram: u64,
    /// Flip-flops.
    pub ff: u64,
    /// Block RAM, in 36 Kb tiles.
    pub bram: f64,
    /// DSP48E1 slices.
    pub dsp: u64,
    /// CARRY4 cells.
    pub carry4: u64,
    /// MUXF7 + MUXF8 cells.
    pub muxf: u64,
    /// Latch cells in the netlist.
    pub latch_cells: u64,
    /// Latches: the signals Yosys inferred latches for, and latch cell types
    /// found in the netlist.
    pub latches: Vec<String>,
    /// Combinational loops reported by `check` (the one `synth_xilinx` runs
    /// on the coarse netlist, and the final one) and by `ltp`.
    pub loops: Vec<String>,
    /// The timing proxy, if `ltp` printed a path.
    pub depth: Option<LogicDepth>,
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

/// Parses the whole log of a script written by [`yosys_script`].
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

fn check_ident(what: &'static str, s: &str) -> Result<(), SynthError> {
    let bad = |why| SynthError::BadArgument {
        what,
        value: s.to_string(),
        why,
    };
    let mut chars = s.chars();
    match chars.next() {
        Some(c) if c.is_ascii_alphabetic() || c == '_' => {}
        _ => return Err(bad("must start with a letter or `_`")),
    }
    if chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '$') {
        Ok(())
    } else {
        Err(bad("only letters, digits, `_` and `$` are allowed"))
    }
}

fn check_value(s: &str) -> Result<(), SynthError> {
    let ok = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_'+-.\"".contains(c));
    if ok {
        Ok(())
    } else {
        Err(SynthError::BadArgument {
            what: "parameter value",
            value: s.to_string(),
            why: "expected a number (e.g. 8, 32'd5) or a \"string\" without spaces",
        })
    }
}

/// The `.v` files under `rtl_root/{common,fp,core}`, relative to
/// `rtl_root`, sorted.
pub fn rtl_sources(rtl_root: &Path) -> Result<Vec<PathBuf>, SynthError> {
    let mut out = Vec::new();
    for sub in ["common", "fp", "core"] {
        let dir = rtl_root.join(sub);
        let rd = std::fs::read_dir(&dir).map_err(|source| SynthError::Io {
            path: dir.clone(),
            source,
        })?;
        let mut files = Vec::new();
        for e in rd {
            let e = e.map_err(|source| SynthError::Io {
                path: dir.clone(),
                source,
            })?;
            let p = e.path();
            if p.extension().is_some_and(|x| x == "v") && p.is_file() {
                if let Some(name) = p.file_name() {
                    files.push(Path::new(sub).join(name));
                }
            }
        }
        files.sort();
        out.extend(files);
    }
    if out.is_empty() {
        return Err(SynthError::NoSources {
            dir: rtl_root.to_path_buf(),
        });
    }
    Ok(out)
}

/// The Yosys script, to be run with `rtl_root` as the working directory
/// (sources are given relative to it).
///
/// `chparam` comes right after `read_verilog`, before any `hierarchy`: once
/// `hierarchy -top` has run, the unparameterized submodules are gone and
/// Yosys 0.23 cannot re-elaborate the top with new values. An unknown
/// parameter name is a Yosys error.
pub fn yosys_script(opts: &SynthOptions, sources: &[PathBuf]) -> Result<String, SynthError> {
    check_ident("top module", &opts.top)?;
    for (k, v) in &opts.params {
        check_ident("parameter name", k)?;
        check_value(v)?;
    }
    let mut s = String::new();
    let mut files = String::new();
    for f in sources {
        let f = f.to_str().ok_or_else(|| SynthError::BadArgument {
            what: "source path",
            value: f.display().to_string(),
            why: "not valid UTF-8",
        })?;
        if f.chars().any(|c| c.is_whitespace() || c == '"' || c == ';') {
            return Err(SynthError::BadArgument {
                what: "source path",
                value: f.to_string(),
                why: "contains whitespace, `\"` or `;`",
            });
        }
        files.push(' ');
        files.push_str(f);
    }
    let _ = writeln!(s, "read_verilog -sv -Icore -Ifp{files}");
    if !opts.params.is_empty() {
        let sets: Vec<String> = opts
            .params
            .iter()
            .map(|(k, v)| format!("-set {k} {v}"))
            .collect();
        let _ = writeln!(s, "chparam {} {}", sets.join(" "), opts.top);
    }
    let run = if opts.structure_only {
        " -run begin:coarse"
    } else {
        ""
    };
    let _ = writeln!(
        s,
        "synth_xilinx -family xc7 -flatten -noiopad -top {}{run}",
        opts.top
    );
    let _ = writeln!(s, "log {MARK_STAT}");
    let _ = writeln!(s, "stat");
    let _ = writeln!(s, "log {MARK_CHECK}");
    let _ = writeln!(s, "check");
    if !opts.structure_only {
        let _ = writeln!(s, "log {MARK_LTP}");
        let _ = writeln!(s, "ltp -noff {LTP_SELECTION}");
    }
    let _ = writeln!(s, "log {MARK_END}");
    Ok(s)
}

/// Runs Yosys on the RTL and parses its report.
pub fn run_yosys(opts: &SynthOptions) -> Result<SynthReport, SynthError> {
    let sources = rtl_sources(&opts.rtl_root)?;
    let script = yosys_script(opts, &sources)?;
    let script_file = tempfile::Builder::new()
        .prefix("ivisnav-synth-")
        .suffix(".ys")
        .tempfile()
        .map_err(|source| SynthError::Io {
            path: std::env::temp_dir(),
            source,
        })?;
    std::fs::write(script_file.path(), &script).map_err(|source| SynthError::Io {
        path: script_file.path().to_path_buf(),
        source,
    })?;
    let out = Command::new(&opts.yosys)
        .arg("-Q")
        .arg("-s")
        .arg(script_file.path())
        .current_dir(&opts.rtl_root)
        .output()
        .map_err(|source| {
            if source.kind() == std::io::ErrorKind::NotFound {
                SynthError::YosysMissing {
                    path: opts.yosys.clone(),
                }
            } else {
                SynthError::Io {
                    path: opts.yosys.clone(),
                    source,
                }
            }
        })?;
    let mut log = String::from_utf8_lossy(&out.stdout).into_owned();
    log.push_str(&String::from_utf8_lossy(&out.stderr));
    if let Some(p) = &opts.log {
        std::fs::write(p, &log).map_err(|source| SynthError::Io {
            path: p.clone(),
            source,
        })?;
    }
    if !out.status.success() {
        return Err(SynthError::YosysFailed {
            status: out.status.to_string(),
            tail: failure_tail(&log),
        });
    }
    parse_log(&opts.top, &opts.params, &log)
}

/// What to show of a failed tool's log: its ERROR lines, or else its last
/// 20 lines.
pub fn failure_tail(log: &str) -> String {
    let errors: Vec<&str> = log.lines().filter(|l| l.contains("ERROR")).collect();
    if errors.is_empty() {
        let lines: Vec<&str> = log.lines().collect();
        lines[lines.len().saturating_sub(20)..].join("\n")
    } else {
        errors.join("\n")
    }
}

/// The structural check's summary (see [`SynthOptions::structure_only`]).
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
