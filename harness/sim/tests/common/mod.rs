//! Shared test driver for the datapath-only top `ivisnav_core`
//! (`ivisnav_core_n8` for N = 8): a thin wrapper of
//! `ivisnav_sim::datapath::Datapath` that panics on simulation errors and
//! writes failure waveforms under `target/ivisnav-failures/`.

#![allow(dead_code)]

use ivisnav_model::core_model::{CoreInput, CoreOutput};
use ivisnav_sim::datapath::Datapath;

pub mod axil_tb;
pub mod funcov_out;

/// One datapath instance.
pub struct Core {
    inner: Datapath,
    top: String,
    /// Cycles spent in each sequencer state during the last run.
    pub phase_cycles: [u64; 16],
}

impl Core {
    /// A reset instance of `top` (N = `n`), with an FST trace if `waves`.
    pub fn new(top: &str, n: usize, waves: Option<std::path::PathBuf>) -> Core {
        Core {
            inner: Datapath::new(top, n, waves).expect("core model"),
            top: top.to_string(),
            phase_cycles: [0; 16],
        }
    }

    /// Replays `inp` on a fresh instance that writes an FST trace to
    /// `target/ivisnav-failures/<name>.fst`; returns the path.
    pub fn dump_waves(&self, inp: &CoreInput, name: &str) -> std::path::PathBuf {
        let dir =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/ivisnav-failures");
        let _ = std::fs::create_dir_all(&dir);
        let path = dir.join(format!("{name}.fst"));
        let mut fresh = Core::new(&self.top, self.n(), Some(path.clone()));
        let _ = fresh.inner.run(inp);
        fresh.inner.close_waves();
        path
    }

    /// Beacon count of the build.
    pub fn n(&self) -> usize {
        self.inner.n()
    }

    /// Runs one image; returns the outputs and the start-to-done cycles.
    pub fn run(&mut self, inp: &CoreInput) -> (CoreOutput, u64) {
        let r = self.inner.run(inp).expect("core run");
        self.phase_cycles = self.inner.phase_cycles;
        r
    }
}
