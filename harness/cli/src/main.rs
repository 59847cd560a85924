//! `ivisnav`: the command-line front end of the iVisNav core harness.
//!
//! Subcommands: `benchtop` (the main job: the bench-top set through the RTL,
//! checked against the bit-true model and the f64 reference), `solve`
//! (estimates for a recorded CSV), `wave` (one sample with an FST trace),
//! `coverage` (the regression on the coverage build; `coverage merge`, the
//! functional coverage of several runs), `fuzz` and `fuzz-fp`
//! (random campaigns, `ivisnav::fuzz`; exit 3 when a case fails), `mutate`
//! (mutation testing of the RTL), `synth`
//! (Yosys resources and logic depth against the paper's Table II) and
//! `formal` (the properties of an RTL file's FORMAL section, proved: the
//! register file's AXI4-Lite rules by default).
//!
//! Exit codes: 0 success; 1 bad input or environment (the message names
//! file, line and column); 2 a sample was flagged singular, breakdown or overflow (all
//! rows are still written); 3 the RTL and the bit-true model disagree
//! (`coverage`: or a corner-case check failed); 4 `synth --check-only` found
//! a latch or a combinational loop; 5 `formal` found a failing property or
//! an unreached cover point.
//!
//! This file holds the flags and the dispatch only: each subcommand's
//! handler is in the library, `ivisnav::<subcommand>::command` (`run` for
//! the two campaigns).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use ivisnav::backend::Backend;
use ivisnav_model::sensor::DEFAULT_F0_HZ;

#[derive(Parser)]
#[command(
    name = "ivisnav",
    version,
    about = "iVisNav rate-estimation core: RTL harness"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run the bench-top set through the core; print per-channel figures.
    Benchtop {
        /// Sensor-level measurements.
        #[arg(long, default_value = "vectors/benchtop.csv")]
        input: PathBuf,
        /// True rates per sample.
        #[arg(long, default_value = "vectors/benchtop_truth.csv")]
        truth: PathBuf,
        /// Directory for the per-sample CSV and the plots.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Which core to run.
        #[arg(long, value_enum, default_value = "rtl")]
        backend: Backend,
        /// Clock for the latency in microseconds.
        #[arg(long, default_value_t = 100.0)]
        clock_mhz: f64,
        /// ToF modulation frequency, Hz.
        #[arg(long, default_value_t = DEFAULT_F0_HZ)]
        f0: f64,
    },
    /// Synthesize with Yosys (synth_xilinx -family xc7); print resources vs the paper.
    Synth {
        /// Top module.
        #[arg(long, default_value = "ivisnav_top")]
        top: String,
        /// Beacon count N (parameter of the top).
        #[arg(long)]
        n: Option<usize>,
        /// The rtl/ directory.
        #[arg(long, default_value = "rtl")]
        rtl: PathBuf,
        /// Keep the Yosys log here.
        #[arg(long)]
        log: Option<PathBuf>,
        /// Only check for latches and combinational loops (stops before the
        /// coarse stage, ~35 s for the top); exit 4 if any is found.
        #[arg(long)]
        check_only: bool,
        /// The static-timing estimate (abc9 + sta: cell delays, no routing)
        /// instead of the area; exit 6 if a path is over the budget.
        #[arg(long, conflicts_with = "check_only")]
        timing: bool,
        /// With --timing: every major block (fp units, MAC element and
        /// array, engine, register file) instead of --top.
        #[arg(long, requires = "timing")]
        blocks: bool,
        /// With --timing: the logic budget in ns (half the 10 ns period).
        #[arg(long, default_value_t = 5.0)]
        budget_ns: f64,
    },
    /// Prove the properties of an RTL file's FORMAL section (Yosys + ABC
    /// pdr) and reach its cover points; by default the AXI4-Lite register
    /// file's.
    Formal {
        /// Beacon count N (parameter of ivisnav_regs; short for --param N=..).
        #[arg(long)]
        n: Option<usize>,
        /// The source with the `ifdef FORMAL` section; its top is the module
        /// named after the file (rtl/common/lzc.v: lzc).
        #[arg(long, default_value = "rtl/core/ivisnav_regs.v")]
        source: PathBuf,
        /// A parameter of the top, NAME=VALUE (repeatable).
        #[arg(long = "param", value_name = "NAME=VALUE", value_parser = parse_param)]
        params: Vec<(String, String)>,
        /// Scripts, models, logs and counterexamples go here.
        #[arg(long, default_value = "out/formal")]
        out: PathBuf,
        /// Cycles within which every cover point must be reached.
        #[arg(long, default_value_t = 16)]
        cover_depth: usize,
    },
    /// Replay one sample through the RTL (full top) with an FST waveform.
    Wave {
        /// Input CSV, sensor-level or problem-level (detected from the header).
        #[arg(long)]
        input: PathBuf,
        /// The sample to replay (its `sample` id).
        #[arg(long)]
        sample: u64,
        /// The FST file to write (whole or not at all).
        #[arg(long)]
        out: PathBuf,
        /// ToF modulation frequency, Hz (sensor-level input).
        #[arg(long, default_value_t = DEFAULT_F0_HZ)]
        f0: f64,
    },
    /// Run the regression on the coverage build; write lcov and a summary.
    /// (`coverage merge DIR...`: add functional coverage files.)
    #[command(args_conflicts_with_subcommands = true)]
    Coverage {
        #[command(subcommand)]
        action: Option<CoverageCmd>,
        /// Output directory (coverage.dat, coverage.info, summary.txt).
        #[arg(long, default_value = "out/coverage")]
        out: PathBuf,
        /// Random cases (cycling through six families: five generator
        /// families and raw overflowing register images).
        #[arg(long, default_value_t = 500)]
        cases: usize,
        /// Bench-top samples to run (default: all).
        #[arg(long)]
        benchtop: Option<usize>,
        /// The bench-top set.
        #[arg(long, default_value = "vectors/benchtop.csv")]
        input: PathBuf,
        /// Seed of the random cases.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// ToF modulation frequency, Hz.
        #[arg(long, default_value_t = DEFAULT_F0_HZ)]
        f0: f64,
    },
    /// Random campaign through the RTL (sharded, resumable, failures saved).
    Fuzz(ivisnav::fuzz::FuzzArgs),
    /// Binary32 unit campaign: RTL units against SoftFloat (sharded).
    FuzzFp(ivisnav::fuzz_fp::FuzzFpArgs),
    /// Mutation testing: single-site mutants of the RTL against the
    /// regression; the score and the survivors (sharded, resumable).
    Mutate(ivisnav::mutate::MutateArgs),
    /// Estimate every sample of a CSV (sensor-level or problem-level).
    Solve {
        /// Input CSV (format detected from the header).
        #[arg(long)]
        input: PathBuf,
        /// Output CSV (written atomically); stdout when absent.
        #[arg(long)]
        output: Option<PathBuf>,
        /// ToF modulation frequency, Hz (sensor-level input).
        #[arg(long, default_value_t = DEFAULT_F0_HZ)]
        f0: f64,
        /// Which core to run.
        #[arg(long, value_enum, default_value = "rtl")]
        backend: Backend,
        /// Report the core's run flags (SINGULAR, ILL_COND, OVERFLOW,
        /// UNCERT, and a breakdown: UNCERT without CERT) as they are,
        /// without the processor-side float64 fallback (solver column
        /// always `core`).
        #[arg(long)]
        no_fallback: bool,
    },
}

#[derive(Subcommand)]
enum CoverageCmd {
    /// Merge the functional coverage of several runs (each DIR holds the
    /// coverage.json of an `ivisnav fuzz` or `fuzz-fp` run); write the
    /// merged coverage.json, coverage.txt, coverage.png; print the report.
    Merge(ivisnav::funcov_merge::MergeArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Fuzz(args) => ivisnav::fuzz::run(&args),
        Cmd::FuzzFp(args) => ivisnav::fuzz_fp::run(&args),
        Cmd::Mutate(args) => ivisnav::mutate::command(&args),
        Cmd::Wave {
            input,
            sample,
            out,
            f0,
        } => ivisnav::wave::command(&ivisnav::wave::WaveOptions {
            input,
            sample,
            out,
            f0,
        }),
        Cmd::Coverage {
            action: Some(CoverageCmd::Merge(args)),
            ..
        } => ivisnav::funcov_merge::command(&args),
        Cmd::Coverage {
            action: None,
            out,
            cases,
            benchtop,
            input,
            seed,
            f0,
        } => ivisnav::coverage::command(&ivisnav::coverage::CoverageOptions {
            out,
            cases,
            benchtop,
            input,
            seed,
            f0,
            tool: ivisnav::coverage::default_tool(),
        }),
        Cmd::Benchtop {
            input,
            truth,
            out,
            backend,
            clock_mhz,
            f0,
        } => ivisnav::benchtop::command(&ivisnav::benchtop::BenchtopOptions {
            input,
            truth,
            out,
            backend,
            clock_mhz,
            f0,
        }),
        Cmd::Solve {
            input,
            output,
            f0,
            backend,
            no_fallback,
        } => ivisnav::solve::command(&ivisnav::solve::SolveOptions {
            input,
            output,
            f0,
            backend,
            ps_fallback: !no_fallback,
        }),
        Cmd::Formal {
            n,
            source,
            params,
            out,
            cover_depth,
        } => ivisnav::formal::command(&ivisnav::formal::FormalArgs {
            n,
            source,
            params,
            out,
            cover_depth,
        }),
        Cmd::Synth {
            top,
            n,
            rtl,
            log,
            check_only,
            timing,
            blocks,
            budget_ns,
        } => ivisnav::synth::command(&ivisnav::synth::SynthArgs {
            top,
            n,
            rtl,
            log,
            check_only,
            timing,
            blocks,
            budget_ns,
        }),
    }
}

/// `NAME=VALUE` of `formal --param`.
fn parse_param(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.is_empty() && !v.is_empty() => Ok((k.to_string(), v.to_string())),
        _ => Err(format!("`{s}`: expected NAME=VALUE")),
    }
}
