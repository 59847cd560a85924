//! Shared test driver for the datapath-only top `ivisnav_core`
//! (`ivisnav_core_n8` for N = 8): load a register image on the wide input
//! ports, pulse start, wait for done, and read the outputs back, counting
//! cycles per sequencer state.

#![allow(dead_code)]

use ivisnav_model::core_model::{self, CoreInput, CoreOutput};
use ivisnav_sim::{Model, ModelOptions, Port};

/// One datapath instance.
pub struct Core {
    m: Model,
    top: String,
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
    /// Cycles spent in each sequencer state during the last run.
    pub phase_cycles: [u64; 16],
}

impl Core {
    /// A reset instance of `top` (N = `n`), with an FST trace if `waves`.
    pub fn new(top: &str, n: usize, waves: Option<std::path::PathBuf>) -> Core {
        let opts = ModelOptions {
            clock: "i_clk".into(),
            waves,
            ..ModelOptions::default()
        };
        let mut m = Model::with_options(top, &opts).expect("core model");
        let rst = m.input("i_reset").expect("i_reset");
        m.set(rst, 1);
        m.ticks(2).expect("reset");
        m.set(rst, 0);
        let p = |n: &str| m.port(n).expect(n);
        Core {
            start: p("i_start"),
            h: p("i_h_flat"),
            w: p("i_w_flat"),
            y: p("i_y_flat"),
            done: p("o_done"),
            x: p("o_x_flat"),
            p: p("o_p_flat"),
            flags: p("o_flags"),
            passes: p("o_passes"),
            state: p("o_state"),
            phase_cycles: [0; 16],
            m,
            top: top.to_string(),
            n,
        }
    }

    /// Replays `inp` on a fresh instance that writes an FST trace to
    /// `target/ivisnav-failures/<name>.fst`; returns the path.
    pub fn dump_waves(&self, inp: &CoreInput, name: &str) -> std::path::PathBuf {
        let dir =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/ivisnav-failures");
        let _ = std::fs::create_dir_all(&dir);
        let path = dir.join(format!("{name}.fst"));
        let mut fresh = Core::new(&self.top, self.n, Some(path.clone()));
        let _ = fresh.run(inp);
        fresh.m.close_waves();
        path
    }

    /// Beacon count of the build.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Runs one image; returns the outputs and the start-to-done cycles.
    pub fn run(&mut self, inp: &CoreInput) -> (CoreOutput, u64) {
        let n = self.n;
        let h: Vec<u32> = inp
            .h
            .iter()
            .flat_map(|r| r.iter().map(|&v| v as u32))
            .collect();
        let w: Vec<u32> = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                let (a, b) = if i <= j { (i, j) } else { (j, i) };
                inp.w[a][b] as u32
            })
            .collect();
        let y: Vec<u32> = inp.y.iter().map(|&v| v as u32).collect();
        self.m.set_wide(self.h, &h).expect("h");
        self.m.set_wide(self.w, &w).expect("w");
        self.m.set_wide(self.y, &y).expect("y");
        self.m.set(self.start, 1);
        self.m.tick().expect("tick");
        self.m.set(self.start, 0);
        let mut cycles = 1;
        self.phase_cycles = [0; 16];
        self.phase_cycles[self.m.get(self.state) as usize] += 1;
        while self.m.get(self.done) == 0 {
            self.m.tick().expect("tick");
            self.phase_cycles[self.m.get(self.state) as usize] += 1;
            cycles += 1;
            assert!(cycles < 5000, "core never finished");
        }
        let xw = self.m.get_wide(self.x);
        let pw = self.m.get_wide(self.p);
        let f = self.m.get(self.flags);
        let out = CoreOutput {
            x: core::array::from_fn(|j| xw[j]),
            p: core::array::from_fn(|k| pw[k]),
            flags: core_model::CoreFlags {
                singular: f & 1 != 0,
                overflow: f & 2 != 0,
                ill_conditioned: f & 4 != 0,
            },
            passes: self.m.get(self.passes) as usize,
        };
        (out, cycles)
    }
}
