//! The core datapath (`rtl/core/ivisnav_core.v`, no bus) against the
//! bit-true model: every register-image bit of x, P, the flags and the pass
//! count, on the bench-top samples and on random problems at N = 6 and 8.

use ivisnav_model::benchtop;
use ivisnav_model::core_model::{self, CoreInput, CoreOutput, CoreParams};
use ivisnav_model::generators::{self, rng};
use ivisnav_model::quantize;
use ivisnav_sim::{Model, ModelOptions, Port};

struct Core {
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
    /// cycles spent in each sequencer state during the last run
    phase_cycles: [u64; 16],
}

impl Core {
    fn new(top: &str, n: usize) -> Core {
        let opts = ModelOptions {
            clock: "i_clk".into(),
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
            n,
        }
    }

    /// Runs one image; returns the outputs and the start-to-done cycles.
    fn run(&mut self, inp: &CoreInput) -> (CoreOutput, u64) {
        let n = self.n;
        let h: Vec<u32> = inp
            .h
            .iter()
            .flat_map(|r| r.iter().map(|&v| v as u32))
            .collect();
        let mut w = vec![0u32; n * n];
        for i in 0..n {
            for j in 0..n {
                let (a, b) = if i <= j { (i, j) } else { (j, i) };
                w[n * i + j] = inp.w[a][b] as u32;
            }
        }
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

fn lens() -> (usize, usize) {
    let progs = ivisnav_model::fpe::programs().expect("schedule");
    (progs[0].len(), progs[1].len())
}

fn check(core: &mut Core, params: &CoreParams, inp: &CoreInput, what: &str) -> u64 {
    let (got, cycles) = core.run(inp);
    let want = core_model::run(params, inp);
    assert_eq!(got, want, "{what}: RTL and model differ");
    let (inv, sol) = lens();
    assert_eq!(
        cycles,
        core_model::latency(params, &want, inv, sol),
        "{what}: latency model"
    );
    cycles
}

#[test]
fn benchtop_samples_match_model() {
    let params = CoreParams::default();
    let mut core = Core::new("ivisnav_core", 6);
    let set = benchtop::generate(benchtop::DEFAULT_SEED);
    let samples = set.sensor_samples();
    let mut max_cycles = 0;
    for (k, (id, meas)) in samples.iter().enumerate().step_by(50) {
        let prob = meas
            .to_problem(ivisnav_model::sensor::DEFAULT_F0_HZ)
            .expect("problem");
        let s = quantize::quantize(&prob, 6).expect("quantize");
        let c = check(
            &mut core,
            &params,
            &s.input,
            &format!("bench-top sample {id} (#{k})"),
        );
        max_cycles = max_cycles.max(c);
    }
    const NAMES: [&str; 12] = [
        "IDLE", "P1", "P2", "CA", "INV", "RES", "CR", "SOL", "DX", "UPD", "ADD", "OUT",
    ];
    let breakdown: Vec<String> = NAMES
        .iter()
        .enumerate()
        .map(|(i, n)| format!("{n} {}", core.phase_cycles[i]))
        .collect();
    eprintln!(
        "core datapath: cycles per state (last sample): {}",
        breakdown.join(", ")
    );
    eprintln!("core datapath: bench-top subset bit-exact, latency {max_cycles} cycles");
    assert!(
        max_cycles <= 710,
        "latency {max_cycles} above the paper's 710"
    );
}

#[test]
fn random_problems_match_model_n6_and_n8() {
    for (top, n) in [("ivisnav_core", 6usize), ("ivisnav_core_n8", 8)] {
        let params = CoreParams {
            n,
            ..CoreParams::default()
        };
        let mut core = Core::new(top, n);
        let mut r = rng(11 + n as u64);
        let mut done = 0;
        let mut flagged = 0;
        for case in 0..400 {
            let g = match case % 4 {
                0 | 1 => generators::well_spread(&mut r),
                2 => generators::ill_conditioned(&mut r, 10f64.powf(2.0 + (case % 7) as f64)),
                _ => generators::random_rank_deficient(&mut r),
            };
            if g.problem.n() != n {
                continue;
            }
            let Ok(s) = quantize::quantize(&g.problem, n) else {
                continue;
            };
            let (got, _) = core.run(&s.input);
            let want = core_model::run(&params, &s.input);
            assert_eq!(
                got, want,
                "{top} case {case} ({:?}): RTL and model differ",
                g.family
            );
            done += 1;
            flagged += usize::from(got.flags.singular || got.flags.ill_conditioned);
        }
        eprintln!("core datapath {top}: {done} random problems bit-exact ({flagged} flagged)");
        assert!(done >= 20, "{top}: too few cases of N = {n}");
    }
}
