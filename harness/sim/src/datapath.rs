//! The datapath-only tops `ivisnav_core` (N = 6) and `ivisnav_core_n8`
//! (N = 8) driven on their wide ports (`rtl/tb/ivisnav_core_flat.v`:
//! `ivisnav_core` with its inputs' read port served from them), without the register file and the
//! bus: load a register image on `i_h_flat`, `i_w_flat` and `i_y_flat`,
//! pulse `i_start`, wait for `o_done`, read `o_x_flat`, `o_p_flat`,
//! `o_flags` and `o_passes` back, counting the cycles spent in each
//! sequencer state (`o_state`).
//!
//! Used by the datapath tests (through `tests/common`) and by `ivisnav fuzz
//! --top datapath`.

use std::path::PathBuf;

use ivisnav_model::core_model::{CoreInput, CoreOutput};
use ivisnav_model::regs::status;

use crate::{Model, ModelOptions, Port, SimError};

/// Clock cycles a run may take before it is reported as hung.
pub const MAX_CYCLES: u64 = 5000;

/// One datapath instance.
pub struct Datapath {
    m: Model,
    n: usize,
    start: Port,
    h: Port,
    w: Port,
    y: Port,
    done: Port,
    x: Port,
    p: Port,
    flags: Port,
    passes: Port,
    state: Port,
    reset: Port,
    /// Cycles spent in each sequencer state during the last run.
    pub phase_cycles: [u64; 16],
}

impl Datapath {
    /// A reset instance of `top` (built for `n` rows), with an FST trace to
    /// `waves` if given.
    pub fn new(top: &str, n: usize, waves: Option<PathBuf>) -> Result<Datapath, SimError> {
        let opts = ModelOptions {
            clock: "i_clk".into(),
            waves,
            ..ModelOptions::default()
        };
        Datapath::from_model(Model::with_options(top, &opts)?, n)
    }

    /// A reset instance on the model `m` of a datapath top (built for `n`
    /// rows, clocked on `i_clk`).
    pub fn from_model(m: Model, n: usize) -> Result<Datapath, SimError> {
        let p = |name: &str| m.port(name);
        let mut d = Datapath {
            start: m.input("i_start")?,
            h: p("i_h_flat")?,
            w: p("i_w_flat")?,
            y: p("i_y_flat")?,
            done: p("o_done")?,
            x: p("o_x_flat")?,
            p: p("o_p_flat")?,
            flags: p("o_flags")?,
            passes: p("o_passes")?,
            state: p("o_state")?,
            reset: m.input("i_reset")?,
            phase_cycles: [0; 16],
            m,
            n,
        };
        d.reset(2)?;
        Ok(d)
    }

    /// Holds `i_reset` for `cycles` cycles (at least one).
    pub fn reset(&mut self, cycles: u32) -> Result<(), SimError> {
        self.m.set(self.reset, 1);
        self.m.set(self.start, 0);
        self.m.ticks(cycles.max(1))?;
        self.m.set(self.reset, 0);
        Ok(())
    }

    /// Rows of the build.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The top's name.
    pub fn top(&self) -> &str {
        self.m.top()
    }

    /// Flushes and closes the waveform, if any.
    pub fn close_waves(&mut self) {
        self.m.close_waves();
    }

    fn hung(&self) -> SimError {
        SimError::Simulation {
            top: self.m.top().to_string(),
            cycles: self.m.cycles(),
            msg: format!("no o_done within {MAX_CYCLES} cycles of the start pulse"),
        }
    }

    /// Runs one image; returns the outputs and the start-to-done cycles
    /// (`core_model::latency`; the full top's CYCLES register counts one more).
    pub fn run(&mut self, inp: &CoreInput) -> Result<(CoreOutput, u64), SimError> {
        let n = self.n;
        let h: Vec<u32> = inp
            .h
            .iter()
            .take(n)
            .flat_map(|r| r.iter().map(|&v| v as u32))
            .collect();
        let w: Vec<u32> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                let (a, b) = if i <= j { (i, j) } else { (j, i) };
                inp.w.get(a).and_then(|r| r.get(b)).copied().unwrap_or(0) as u32
            })
            .collect();
        let y: Vec<u32> = inp.y.iter().take(n).map(|&v| v as u32).collect();
        self.m.set_wide(self.h, &h)?;
        self.m.set_wide(self.w, &w)?;
        self.m.set_wide(self.y, &y)?;
        self.m.set(self.start, 1);
        self.m.tick()?;
        self.m.set(self.start, 0);
        let mut cycles = 1;
        self.phase_cycles = [0; 16];
        self.phase_cycles[(self.m.get(self.state) & 15) as usize] += 1;
        while self.m.get(self.done) == 0 {
            self.m.tick()?;
            self.phase_cycles[(self.m.get(self.state) & 15) as usize] += 1;
            cycles += 1;
            if cycles >= MAX_CYCLES {
                return Err(self.hung());
            }
        }
        let xw = self.m.get_wide(self.x);
        let pw = self.m.get_wide(self.p);
        let f = self.m.get(self.flags);
        let word = |v: &[u32], k: usize| v.get(k).copied().unwrap_or(0);
        let out = CoreOutput {
            x: core::array::from_fn(|j| word(&xw, j)),
            p: core::array::from_fn(|k| word(&pw, k)),
            flags: status::flags((f as u32) << status::FLAGS_SHIFT),
            passes: self.m.get(self.passes) as usize,
        };
        Ok((out, cycles))
    }
}
