//! The `ivisnav` command's library: everything the subcommands share.
//!
//! - [`backend`]: the RTL or bit-true model behind one register bus;
//! - [`benchtop`]: `ivisnav benchtop`, the bench-top set through the core
//!   (report, per-sample CSV, plots);
//! - [`campaign`]: what both campaigns share (shards, errors, the model lock,
//!   the progress bar, the failure store, the checkpoint primitives);
//! - [`exit`]: the exit codes, one meaning each;
//! - [`coverage`]: `ivisnav coverage`, the regression on the coverage build
//!   (line, branch, toggle and FSM coverage, lcov output);
//! - [`formal`]: `ivisnav formal`, the proof of the AXI4-Lite register file's
//!   properties (Yosys and ABC's `pdr`) and its cover points;
//! - [`fsm`]: the top's two state machines, their legal transitions and a
//!   per-cycle recorder;
//! - [`fuzz`]: `ivisnav fuzz`, the sharded, resumable random campaign through
//!   the RTL; [`fuzz_fp`]: `ivisnav fuzz-fp`, the binary32 unit campaign;
//! - [`funcov_merge`]: `ivisnav coverage merge`, functional coverage of
//!   several runs in one report; [`funcov_plot`]: a PNG heat map of the
//!   crosses of a functional coverage;
//! - [`mutate`]: `ivisnav mutate`, single-site mutants of the RTL run
//!   against a fast selection and, for survivors, the full regression;
//! - [`plots`]: PNG figures of a bench-top run (the paper's figures);
//! - [`solve`]: `ivisnav solve`, estimates for every sample of a CSV;
//! - [`synth`]: `ivisnav synth`, the Yosys synthesis report (resources and
//!   logic depth) and the structural check;
//! - [`wave`]: `ivisnav wave`, one sample through the RTL with an FST trace.

pub mod backend;
pub mod benchtop;
pub mod campaign;
pub mod coverage;
pub mod exit;
pub mod formal;
pub mod fsm;
pub mod funcov_merge;
pub mod funcov_plot;
pub mod fuzz;
pub mod fuzz_fp;
pub mod mutate;
pub mod plots;
pub mod solve;
pub mod synth;
pub mod wave;
