//! The RTL tops the harness can simulate, and which one runs a given N.
//!
//! This table is the one list of Verilated tops: [`crate::cache`] builds an
//! entry the first time a [`crate::Model`] asks for it, and every test,
//! command and bench picks its top through [`Top::find`], [`full_top`] or
//! [`datapath_top`]. [`RTL_DIRS`] is the one list of RTL library folders.

/// RTL library folders searched for modules (relative to the repo root);
/// every module lives in a file named after it.
pub const RTL_DIRS: &[&str] = &["rtl/common", "rtl/fp", "rtl/core", "rtl/tb"];

/// One Verilated model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Top {
    /// The name the harness asks for, and the C++ prefix (`V<name>`).
    pub name: &'static str,
    /// The Verilog module at the top.
    pub module: &'static str,
    /// The file that holds `module`, relative to the repo root.
    pub file: &'static str,
    /// Parameter overrides (`-G<name>=<value>`).
    pub params: &'static [(&'static str, &'static str)],
    /// Extra Verilator flags.
    pub flags: &'static [&'static str],
    /// C++ optimization of the generated code: make variables of
    /// verilated.mk ([`CXX_SIM`] or [`CXX_QUICK`]).
    pub cxx_opt: &'static [&'static str],
}

/// For tops that simulate many cycles: the fastest simulation measured
/// (the defaults of verilated.mk are -Os). -O3 on the evaluation code gave
/// 1636 solves/s through the full top against 1372 at -O2, and 4170 against
/// 3220 for the datapath; `-march=native` and `--threads 2` were slower
/// (docs/architecture.md, "Simulation speed").
pub const CXX_SIM: &[&str] = &["OPT_FAST=-O3", "OPT_GLOBAL=-O2", "OPT_SLOW=-O1"];

/// For a top whose C++ is large and whose runs are short: the coverage
/// build is 25 MB of C++; at -O1 it compiles in 60 s instead of about 170 s
/// and runs `tests/coverage.rs` in 2.3 s (at -O0: 47 s and 20 s).
pub const CXX_QUICK: &[&str] = &["OPT_FAST=-O1", "OPT_GLOBAL=-O1", "OPT_SLOW=-O0"];

/// Randomized initial state (`RandReset::Random` at run time): every
/// variable the RTL does not reset starts from the model's seed, and X
/// assignments take unique values.
const XRAND: &[&str] = &["--x-assign", "unique", "--x-initial", "unique"];

const fn top(
    name: &'static str,
    module: &'static str,
    file: &'static str,
    params: &'static [(&'static str, &'static str)],
    flags: &'static [&'static str],
) -> Top {
    Top {
        name,
        module,
        file,
        params,
        flags,
        cxx_opt: CXX_SIM,
    }
}

/// Every top, in the order `Model::tops` lists them.
pub const TOPS: &[Top] = &[
    top(
        "fp_units_tb",
        "fp_units_tb",
        "rtl/tb/fp_units_tb.v",
        &[],
        &[],
    ),
    top("fpe", "fpe", "rtl/core/fpe.v", &[], &[]),
    // the engine with core_m_fixed (MC) reading its M after INV
    // (tests/fpe.rs)
    top("fpe_mc_tb", "fpe_mc_tb", "rtl/tb/fpe_mc_tb.v", &[], &[]),
    top(
        "ivisnav_core",
        "ivisnav_core_flat",
        "rtl/tb/ivisnav_core_flat.v",
        &[],
        &[],
    ),
    top(
        "ivisnav_core_n8",
        "ivisnav_core_flat",
        "rtl/tb/ivisnav_core_flat.v",
        &[("N", "8")],
        &[],
    ),
    // ITERS = 2 (the convergence test from the second pass on) and
    // ITERS_MAX = 4: the pass counts are parameters of the core, so second
    // values are built and tested (tests/core_iters.rs), the small limit
    // so that ill-conditioned images reach it
    top(
        "ivisnav_core_i2",
        "ivisnav_core_flat",
        "rtl/tb/ivisnav_core_flat.v",
        &[("ITERS", "2"), ("ITERS_MAX", "4")],
        &[],
    ),
    top("regs_tb", "regs_tb", "rtl/tb/regs_tb.v", &[], &[]),
    top(
        "regs_tb_n8",
        "regs_tb",
        "rtl/tb/regs_tb.v",
        &[("N", "8")],
        &[],
    ),
    top(
        "ivisnav_top",
        "ivisnav_top",
        "rtl/core/ivisnav_top.v",
        &[],
        &[],
    ),
    top(
        "ivisnav_top_n8",
        "ivisnav_top",
        "rtl/core/ivisnav_top.v",
        &[("N", "8")],
        &[],
    ),
    top(
        "ivisnav_top_xrand",
        "ivisnav_top",
        "rtl/core/ivisnav_top.v",
        &[],
        XRAND,
    ),
    // Coverage build (`ivisnav coverage`): line and toggle coverage points,
    // read out with Model::write_coverage. N = 6 only.
    Top {
        cxx_opt: CXX_QUICK,
        ..top(
            "ivisnav_top_cov",
            "ivisnav_top",
            "rtl/core/ivisnav_top.v",
            &[],
            &["--coverage-line", "--coverage-toggle"],
        )
    },
    top(
        "sim_probe_xrand",
        "sim_probe_tb",
        "rtl/tb/sim_probe_tb.v",
        &[],
        XRAND,
    ),
    top(
        "sim_probe_tb",
        "sim_probe_tb",
        "rtl/tb/sim_probe_tb.v",
        &[],
        &[],
    ),
];

impl Top {
    /// The top called `name`.
    pub fn find(name: &str) -> Option<&'static Top> {
        TOPS.iter().find(|t| t.name == name)
    }

    /// The rows N this top is built for (its `N` override, else the RTL's
    /// default of 6).
    pub fn n(&self) -> usize {
        self.params
            .iter()
            .find(|(k, _)| *k == "N")
            .and_then(|(_, v)| v.parse().ok())
            .unwrap_or(6)
    }
}

/// The row counts the RTL is built for, smallest first.
pub const BUILD_NS: &[usize] = &[6, 8];

/// The build N that runs `n` beacons: the smallest build with at least `n`
/// rows (the driver pads a smaller problem with zero-weight rows, which
/// leaves its solution unchanged), or `None` above the largest.
pub fn build_n(n: usize) -> Option<usize> {
    if n < BUILD_NS[0] {
        return None;
    }
    BUILD_NS.iter().copied().find(|&b| b >= n)
}

/// The full top (AXI4-Lite, register file, datapath) that runs `n`
/// beacons: `ivisnav_top` for 6, `ivisnav_top_n8` for 7 and 8.
pub fn full_top(n: usize) -> Option<&'static str> {
    match build_n(n)? {
        6 => Some("ivisnav_top"),
        _ => Some("ivisnav_top_n8"),
    }
}

/// The datapath-only top that runs `n` beacons: `ivisnav_core` for 6,
/// `ivisnav_core_n8` for 7 and 8.
pub fn datapath_top(n: usize) -> Option<&'static str> {
    match build_n(n)? {
        6 => Some("ivisnav_core"),
        _ => Some("ivisnav_core_n8"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_n_picks_a_top_built_for_at_least_n_rows() {
        for n in 0..12 {
            for pick in [full_top(n), datapath_top(n)] {
                match pick {
                    Some(name) => {
                        let t = Top::find(name).expect("picked top is in the table");
                        assert!(t.n() >= n && n >= 6, "N = {n}: {name} has {} rows", t.n());
                    }
                    None => assert!(!(6..=8).contains(&n), "N = {n} has no top"),
                }
            }
        }
        assert_eq!(full_top(7), Some("ivisnav_top_n8"));
        assert_eq!(datapath_top(7), Some("ivisnav_core_n8"));
    }

    #[test]
    fn names_are_unique_and_files_exist() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        for (i, t) in TOPS.iter().enumerate() {
            assert!(TOPS[..i].iter().all(|u| u.name != t.name), "{}", t.name);
            assert!(root.join(t.file).is_file(), "{}: {}", t.name, t.file);
            assert!(
                RTL_DIRS.iter().any(|d| t.file.starts_with(d)),
                "{} is outside RTL_DIRS",
                t.file
            );
        }
        for d in RTL_DIRS {
            assert!(root.join(d).is_dir(), "{d}");
        }
    }
}
