//! The `ivisnav` command's library: everything the subcommands share.
//!
//! - [`backend`]: the RTL or bit-true model behind one register bus;
//! - [`plots`]: PNG figures of a bench-top run (the paper's figures);
//! - [`synth`]: the Yosys synthesis report (resources and logic depth).

pub mod backend;
pub mod plots;
pub mod synth;
