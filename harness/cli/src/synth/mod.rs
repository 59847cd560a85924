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
use std::path::PathBuf;
use std::process::ExitCode;

use crate::exit::{fail, Exit};

mod format;
mod parse;
mod run;
mod timing;

pub use format::{format_structure, format_table};
pub use parse::{
    parse_inferred_latches, parse_log, parse_loops, parse_ltp, parse_stat, CellCounts, LogicDepth,
};
pub use run::{failure_tail, rtl_sources, run_yosys, yosys_script, LTP_SELECTION};
pub use timing::{
    format_timing, parse_histogram, parse_sta, run_timing, timing_script, Step, TimingReport,
    LOGIC_BUDGET_PS,
};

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

// ----------------------------------------------------------------------
// the command
// ----------------------------------------------------------------------

/// The flags of `ivisnav synth`; [`command`] turns them into
/// [`SynthOptions`].
#[derive(Debug, Clone)]
pub struct SynthArgs {
    /// Top module.
    pub top: String,
    /// Beacon count N (parameter `N` of the top), if given.
    pub n: Option<usize>,
    /// The `rtl/` directory.
    pub rtl: PathBuf,
    /// Keep the Yosys log here.
    pub log: Option<PathBuf>,
    /// Only the structural check ([`SynthOptions::structure_only`]).
    pub check_only: bool,
    /// The static-timing estimate ([`run_timing`]) instead of the area.
    pub timing: bool,
    /// With `timing`: every block of [`TIMING_BLOCKS`] instead of `top`.
    pub blocks: bool,
    /// The logic budget, ns ([`LOGIC_BUDGET_PS`] by default).
    pub budget_ns: f64,
}

/// The major blocks `ivisnav synth --timing --blocks` estimates, with the
/// parameters the core instantiates them with where they differ from the
/// defaults: the binary32 units, a MAC element and the MAC array, the
/// engine and the register file.
pub const TIMING_BLOCKS: &[(&str, &[(&str, &str)])] = &[
    ("fp32_mul", &[]),
    ("fp32_fma", &[]),
    ("fp32_div", &[("BITS_PER_STAGE", "4"), ("OPT_RADIX4", "1")]),
    ("fix2fp", &[]),
    ("fp2fix", &[]),
    ("mac_pe", &[]),
    ("mac_array", &[]),
    ("fpe", &[]),
    ("ivisnav_regs", &[]),
];

/// `ivisnav synth`: runs Yosys and prints [`format_table`], or with
/// `--check-only` [`format_structure`]. Exit 0; 4 ([`Exit::Structure`])
/// when the check found a latch or a combinational loop; 1 when Yosys could
/// not run or its log not be parsed.
pub fn command(args: &SynthArgs) -> ExitCode {
    if args.timing {
        return timing_command(args);
    }
    let opts = SynthOptions {
        top: args.top.clone(),
        params: args
            .n
            .map(|n| vec![("N".to_string(), n.to_string())])
            .unwrap_or_default(),
        rtl_root: args.rtl.clone(),
        log: args.log.clone(),
        structure_only: args.check_only,
        ..SynthOptions::default()
    };
    match run_yosys(&opts) {
        Ok(r) if args.check_only => {
            print!("{}", format_structure(&r));
            if r.latches.is_empty() && r.loops.is_empty() {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(Exit::Structure)
            }
        }
        Ok(r) => {
            print!("{}", format_table(&r));
            ExitCode::SUCCESS
        }
        Err(e) => fail(e),
    }
}

/// `ivisnav synth --timing [--blocks]`: the estimate of the top, or of
/// every block, against the budget. Exit 0; 6 ([`Exit::OverBudget`]) when
/// one is over it; 1 when Yosys could not run.
fn timing_command(args: &SynthArgs) -> ExitCode {
    if !(args.budget_ns.is_finite() && args.budget_ns > 0.0) {
        return fail(format!(
            "--budget-ns {}: expected a positive number of ns",
            args.budget_ns
        ));
    }
    let budget_ps = (args.budget_ns * 1000.0).round() as u32;
    let tops: Vec<(String, Vec<(String, String)>)> = if args.blocks {
        TIMING_BLOCKS
            .iter()
            .map(|(t, p)| {
                (
                    t.to_string(),
                    p.iter()
                        .map(|(k, v)| (k.to_string(), v.to_string()))
                        .collect(),
                )
            })
            .collect()
    } else {
        let params = args
            .n
            .map(|n| vec![("N".to_string(), n.to_string())])
            .unwrap_or_default();
        vec![(args.top.clone(), params)]
    };
    let mut over = false;
    for (top, params) in tops {
        let opts = SynthOptions {
            top,
            params,
            rtl_root: args.rtl.clone(),
            log: args.log.clone(),
            ..SynthOptions::default()
        };
        match run_timing(&opts, budget_ps) {
            Ok(r) => {
                over |= !r.within_budget();
                print!("{}", format_timing(&r));
            }
            Err(e) => return fail(e),
        }
    }
    if over {
        ExitCode::from(Exit::OverBudget)
    } else {
        ExitCode::SUCCESS
    }
}
