//! The regression of `ivisnav coverage`: the bench on the coverage build
//! (estimator, model comparison, FSM probes), the random case families and
//! the AXI and control corner cases. The list of what runs is in the header
//! of the parent module.
//!
//! This file holds the [`Bench`] (the estimator over the coverage top and
//! its register-level helpers), the random case images and
//! [`run_regression`]; the corner cases themselves are in [`corners`].

use std::sync::{Arc, Mutex};

use ivisnav_model::cases::{self, CaseFamily};
use ivisnav_model::core_model::{self, CoreInput, CoreOutput, CoreParams};
use ivisnav_model::driver::{DriverError, Estimator, RawRun};
use ivisnav_model::generators::{self, rng, Generated};
use ivisnav_model::quantize;
use ivisnav_model::regs::{self, ctrl, status, State};
use ivisnav_model::sensor::Measurements;
use ivisnav_sim::axil::{AxiConfig, AxiError, AxiLiteMaster, Backpressure, Resp, WriteOrder};
use ivisnav_sim::{Model, ModelOptions, Port, SimError};

use super::{CoverageError, CoverageOptions, RunStats, COVERAGE_N, COVERAGE_TOP};
use crate::fsm::{Recorder, REGS, SEQUENCER};

mod corners;
use corners::{
    aresetn_in_each_state, backpressure, busy, interrupt, map_reads, map_writes, soft_resets,
    start_without_data, strobes,
};

/// The two FSM recorders the cycle hook feeds.
#[derive(Debug, Default)]
struct Probes {
    seq: Recorder,
    regs: Recorder,
}

/// The bench: the estimator over the coverage top, the model's parameters
/// and program lengths, and what has been found so far.
struct Bench {
    est: Estimator<AxiLiteMaster>,
    params: CoreParams,
    inv_len: usize,
    state: Port,
    irq: Port,
    stats: RunStats,
}

type Check = Result<(), String>;

fn axi(e: AxiError) -> String {
    e.to_string()
}

fn drv(e: DriverError<AxiError>) -> String {
    e.to_string()
}

/// splitmix64 of (seed, i): the seed of random case `i`.
fn case_seed(seed: u64, i: u64) -> u64 {
    let mut z = seed
        .wrapping_add(i.wrapping_mul(0x9E37_79B9_7F4A_7C15))
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The random families, in the order the cases cycle through them. The
/// first five are generator problems put into the registers by the driver's
/// scaling ([`quantize::quantize`]); the driver scales so that x fits, so
/// `raw_overflow` writes register images directly: a random H (of full
/// rank almost surely) divided by 2^k (k = 9..16), W = diag(2^31 - 1), y at
/// full scale,
/// so that x outgrows the 12 integer bits of the x format for most k
/// (OVERFLOW, and refused refinement steps: ILL_COND).
pub const FAMILIES: [&str; 7] = [
    "well_spread",
    "ill_conditioned",
    "near_concurrent",
    "rank_deficient",
    "full_scale",
    "raw_overflow",
    "weight_spread",
];

/// The register image of random case `seed` of family `family` (index into
/// [`FAMILIES`]); `None` when the driver cannot quantize the problem.
fn case_image(seed: u64, family: usize) -> Option<CoreInput> {
    if family == 5 {
        let n = COVERAGE_N;
        let mut st = seed;
        let mut word = || {
            st = case_seed(st, 1);
            (st >> 32) as u32 as i32
        };
        let k = 9 + (seed % 8) as u32;
        let h = (0..n)
            .map(|_| core::array::from_fn(|_| word() >> k))
            .collect();
        let w = (0..n)
            .map(|i| (0..n).map(|j| if i == j { i32::MAX } else { 0 }).collect())
            .collect();
        let y = (0..n).map(|_| word()).collect();
        return Some(CoreInput { h, w, y });
    }
    let g = generate(seed, family, COVERAGE_N);
    quantize::quantize(&g.problem, COVERAGE_N)
        .ok()
        .map(|s| s.input)
}

/// Random problem of family `family` (index into [`FAMILIES`]) with at most
/// `nmax` rows: the fuzz campaign's families ([`cases::generate`]) and
/// near-concurrent beams.
fn generate(seed: u64, family: usize, nmax: usize) -> Generated {
    let f = match family {
        0 => CaseFamily::WellSpread,
        1 => CaseFamily::IllConditioned,
        3 => CaseFamily::RankDeficient,
        4 => CaseFamily::FullScale,
        6 => CaseFamily::WeightSpread,
        _ => {
            let mut r = rng(seed);
            loop {
                let lc = 2.0 + 5.0 * (seed % 1000) as f64 / 1000.0;
                let g = generators::near_concurrent(&mut r, 10f64.powf(lc));
                if g.problem.n() <= nmax {
                    return g;
                }
            }
        }
    };
    cases::generate(seed, f, nmax)
}

/// A register image with every word distinct and nonzero (H, W upper, y).
fn pattern_image(n: usize, salt: u32) -> CoreInput {
    let v = |k: u32| (k.wrapping_mul(0x9E37_79B9) ^ salt) | 1;
    CoreInput {
        h: (0..n)
            .map(|i| core::array::from_fn(|j| v((6 * i + j) as u32) as i32))
            .collect(),
        w: (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| v((100 + 16 * i + j) as u32) as i32)
                    .collect()
            })
            .collect(),
        y: (0..n).map(|i| v(300 + i as u32) as i32).collect(),
    }
}

impl Bench {
    fn bus(&mut self) -> &mut AxiLiteMaster {
        self.est.bus()
    }

    fn fail(&mut self, what: String) {
        self.stats.failures.push(what);
    }

    /// The model's output for an image and the CYCLES value it implies.
    fn expected(&self, inp: &CoreInput) -> (CoreOutput, u32) {
        let want = core_model::run(&self.params, inp);
        let lat = core_model::latency(&self.params, inp, &want, self.inv_len) as u32
            + core_model::START_TO_PULSE;
        (want, lat)
    }

    /// Compares a finished run with the model; records the outcome.
    fn compare(&mut self, what: &str, inp: &CoreInput, raw: &RawRun) -> Check {
        let (want, lat) = self.expected(inp);
        self.stats.compared += 1;
        *self
            .stats
            .outcomes
            .entry(raw.out.flags.status())
            .or_insert(0) += 1;
        if raw.out != want {
            return Err(format!(
                "{what}: RTL register image differs from the bit-true model (got {:?}, want {:?})",
                raw.out, want
            ));
        }
        if raw.cycles != lat {
            return Err(format!(
                "{what}: CYCLES = {}, the model's latency gives {lat}",
                raw.cycles
            ));
        }
        Ok(())
    }

    /// Writes, starts, waits and compares one image.
    fn run_image(&mut self, what: &str, inp: &CoreInput) -> Check {
        let raw = self.est.run_image(inp).map_err(drv)?;
        self.compare(what, inp, &raw)
    }

    /// Runs a check; a failure is recorded and the bench reset so the next
    /// check starts clean.
    fn check(&mut self, name: &str, f: impl FnOnce(&mut Bench) -> Check) {
        self.stats.checks += 1;
        if let Err(e) = f(self) {
            self.fail(format!("{name}: {e}"));
            let m = self.bus();
            m.set_backpressure(Backpressure::NONE);
            m.set_order(WriteOrder::Together);
            if let Err(e) = m.reset(4) {
                self.fail(format!("{name}: reset after the failure: {e}"));
            }
        }
    }

    fn status(&mut self) -> Result<u32, String> {
        self.bus().read32(regs::STATUS).map_err(axi)
    }

    /// The datapath sequencer state (after the last edge).
    fn seq_state(&mut self) -> u8 {
        let port = self.state;
        self.bus().model().get(port) as u8
    }

    fn irq_level(&mut self) -> bool {
        let port = self.irq;
        self.bus().model().get(port) != 0
    }

    /// Waits for DONE (polling STATUS); returns the STATUS value.
    fn wait_done(&mut self) -> Result<u32, String> {
        for _ in 0..5000 {
            let st = self.status()?;
            if State::from_status(st) == State::Done {
                return Ok(st);
            }
        }
        Err("no DONE after 5000 STATUS polls".into())
    }

    /// Reads x, P, the flags, PASSES and CYCLES of a finished run.
    fn read_results(&mut self, st: u32) -> Result<RawRun, String> {
        let m = self.bus();
        let mut x = [0u32; 6];
        for (j, v) in x.iter_mut().enumerate() {
            *v = m.read32(regs::x_addr(j)).map_err(axi)?;
        }
        let mut p = [0u32; 21];
        for (k, v) in p.iter_mut().enumerate() {
            *v = m.read32(regs::p_addr(k)).map_err(axi)?;
        }
        let cycles = m.read32(regs::CYCLES).map_err(axi)?;
        let passes = m.read32(regs::PASSES).map_err(axi)? as usize;
        Ok(RawRun {
            out: CoreOutput {
                x,
                p,
                flags: status::flags(st),
                passes,
            },
            cycles,
        })
    }

    /// After a reset: STATUS, CYCLES, PASSES, x, P and the inputs read 0,
    /// the datapath is IDLE and stays so (no stale DONE), and CTRL reads
    /// `ctrl_after`.
    fn expect_clean(&mut self, what: &str, ctrl_after: u32) -> Check {
        let n = self.params.n;
        for r in regs::all(n) {
            let a = r.addr();
            let (v, resp) = self.bus().read32_resp(a).map_err(axi)?;
            let want = match a {
                regs::ID => regs::ID_VALUE,
                regs::CONFIG0 | regs::CONFIG1 | regs::CONFIG2 => v,
                regs::CTRL => ctrl_after,
                _ => 0,
            };
            if resp != Resp::Okay || v != want {
                return Err(format!(
                    "{what}: 0x{a:03X} reads {v:#010x} {resp}, want {want:#010x} OKAY"
                ));
            }
        }
        self.bus().idle(700).map_err(axi)?;
        let st = self.status()?;
        if st != 0 || self.seq_state() != 0 {
            return Err(format!(
                "{what}: STATUS {st:#x}, datapath state {} 700 cycles later (want IDLE, IDLE)",
                self.seq_state()
            ));
        }
        Ok(())
    }

    /// Writes `inp`, starts and runs until the datapath is in state
    /// `target` (an edge is about to be taken in it); false if the run
    /// ended first.
    fn start_until(&mut self, inp: &CoreInput, target: u8) -> Result<bool, String> {
        self.est.write_image(inp).map_err(drv)?;
        self.bus().write32(regs::CTRL, ctrl::START).map_err(axi)?;
        // the sequence of states is fixed for an image: no STATUS polls
        // here (they take cycles, and UPD and ADD last one cycle)
        for _ in 0..2000 {
            if self.seq_state() == target {
                return Ok(true);
            }
            self.bus().idle(1).map_err(axi)?;
        }
        Ok(false)
    }
}

/// What [`run_regression`] leaves: the counts, the two FSM recorders and
/// the master with the coverage counters of its model.
pub(super) struct Regression {
    pub(super) stats: RunStats,
    pub(super) seq: Recorder,
    pub(super) regs: Recorder,
    pub(super) master: AxiLiteMaster,
    pub(super) seconds: f64,
}

/// Runs the whole regression (see the header of [`super`]) on a new model
/// of the coverage build.
pub(super) fn run_regression(
    opts: &CoverageOptions,
    samples: &[(u64, Measurements)],
) -> Result<Regression, CoverageError> {
    let sim = |e: String| CoverageError::Sim(e);
    let progs = ivisnav_model::fpe::programs().map_err(|e| sim(e.to_string()))?;
    let model = Model::with_options(
        COVERAGE_TOP,
        &ModelOptions {
            clock: "S_AXI_ACLK".to_string(),
            ..ModelOptions::default()
        },
    )
    .map_err(|e: SimError| sim(e.to_string()))?;
    let mut master = AxiLiteMaster::new(model, AxiConfig::default()).map_err(|e| sim(axi(e)))?;
    let state = master
        .model()
        .port(SEQUENCER.port)
        .map_err(|e| sim(e.to_string()))?;
    let rstate = master
        .model()
        .port(REGS.port)
        .map_err(|e| sim(e.to_string()))?;
    let irq = master
        .model()
        .port("o_irq")
        .map_err(|e| sim(e.to_string()))?;
    let probes = Arc::new(Mutex::new(Probes::default()));
    let p2 = Arc::clone(&probes);
    master.set_cycle_hook(Some(Box::new(move |m: &Model| {
        let edge = m.cycles().saturating_sub(1);
        let mut p = p2.lock().unwrap_or_else(|e| e.into_inner());
        p.seq.sample(edge, m.get(state) as u8);
        p.regs.sample(edge, m.get(rstate) as u8);
    })));
    master.reset(4).map_err(|e| sim(axi(e)))?;
    let est = Estimator::new(master).map_err(|e| sim(drv(e)))?;
    let params = est.params();
    if params.n != COVERAGE_N {
        return Err(sim(format!(
            "{COVERAGE_TOP} reports N = {}, expected {COVERAGE_N}",
            params.n
        )));
    }
    let t0 = std::time::Instant::now();
    let mut b = Bench {
        est,
        params,
        inv_len: progs[0].len(),
        state,
        irq,
        stats: RunStats::default(),
    };

    // 1. bench-top samples
    for (id, m) in samples {
        let what = format!("bench-top sample {id}");
        let res = m
            .to_problem(opts.f0)
            .map_err(|e| e.to_string())
            .and_then(|p| quantize::quantize(&p, COVERAGE_N).map_err(|e| e.to_string()));
        match res {
            Ok(s) => {
                if let Err(e) = b.run_image(&what, &s.input) {
                    b.fail(e);
                }
            }
            Err(e) => b.fail(format!("{what}: {e}")),
        }
        b.stats.benchtop += 1;
    }

    // 2. random cases, and the directed breakdown, refused-step, certified
    // and proved-singular images
    let mut normal: Vec<CoreInput> = Vec::new();
    for i in 0..opts.cases {
        let family = i % FAMILIES.len();
        let seed = case_seed(opts.seed, i as u64);
        let Some(inp) = case_image(seed, family) else {
            b.stats.skipped += 1;
            continue;
        };
        let what = format!("random case {i} ({}, seed {seed})", FAMILIES[family]);
        if let Err(e) = b.run_image(&what, &inp) {
            b.fail(e);
        }
        if family == 0 && normal.len() < 3 {
            normal.push(inp);
        }
        b.stats.random += 1;
    }
    // images that run clean (all states, 3 passes) for the corner cases
    let mut k = 0u64;
    while normal.len() < 3 && k < 1000 {
        let g = generate(case_seed(opts.seed ^ 0x5EED, k), 0, COVERAGE_N);
        k += 1;
        if let Ok(s) = quantize::quantize(&g.problem, COVERAGE_N) {
            if core_model::run(&params, &s.input).flags == core_model::CoreFlags::default() {
                normal.push(s.input);
            }
        }
    }
    normal.retain(|inp| core_model::run(&params, inp).flags == core_model::CoreFlags::default());
    let Some(clean) = normal.first().cloned() else {
        return Err(sim("no clean random image for the corner cases".into()));
    };
    b.check("directed breakdown image (H = 0)", |b| {
        let mut inp = pattern_image(COVERAGE_N, 0x51);
        for row in inp.h.iter_mut() {
            *row = [0; 6];
        }
        if !b.expected(&inp).0.flags.breakdown() {
            return Err("the model does not call H = 0 a breakdown".into());
        }
        b.run_image("H = 0", &inp)
    });
    b.check("directed refused refinement step (x overflows)", |b| {
        // the first raw_overflow image the model gives ILL_COND for
        let params = b.params;
        let found = (0..2000u64).find_map(|k| {
            let inp = case_image(case_seed(0x1CE, k), 5)?;
            core_model::run(&params, &inp)
                .flags
                .ill_conditioned
                .then_some(inp)
        });
        match found {
            Some(inp) => b.run_image("refused step", &inp),
            None => Err("no raw image with a refused step in 2000 draws".into()),
        }
    });
    // an image whose inverse the certificate proves (CERT, then pass 0):
    // the first ill-conditioned one the model certifies
    let certified = (0..4000u64).find_map(|k| {
        let inp = case_image(case_seed(0xCE27, k), 1)?;
        let f = core_model::run(&params, &inp).flags;
        (f.cert && !f.singular && !f.uncertified).then_some(inp)
    });
    b.check(
        "directed certified image (CERT, no flag)",
        |b| match &certified {
            Some(inp) => b.run_image("certified", inp),
            None => Err("no certified ill-conditioned image in 4000 draws".into()),
        },
    );
    // an image the rank proof shows rank deficient (SINGULAR, with CERT):
    // the first rank-deficient one the model proves
    let proved = (0..4000u64).find_map(|k| {
        let inp = case_image(case_seed(0x5106, k), 3)?;
        core_model::run(&params, &inp).flags.singular.then_some(inp)
    });
    b.check(
        "directed proved rank deficiency (SINGULAR, CERT)",
        |b| match &proved {
            Some(inp) => b.run_image("proved singular", inp),
            None => Err("no rank-deficient image proved in 4000 draws".into()),
        },
    );

    // 3. AXI and control corner cases
    b.check("address map: reads", map_reads);
    b.check("address map: refused writes", map_writes);
    b.check("partial strobes, W mirror, CTRL lanes", strobes);
    b.check("input writes and START during COMPUTE", |b| busy(b, &clean));
    b.check("START without new data", |b| start_without_data(b, &clean));
    b.check("interrupt", interrupt);
    b.check("backpressure, random AW/W order, bursts", |b| {
        backpressure(b, &normal)
    });
    b.check("SOFT_RESET mid-run", |b| soft_resets(b, &clean));
    b.check("ARESETN in each datapath state", |b| {
        aresetn_in_each_state(b, &clean, certified.as_ref())
    });

    let seconds = t0.elapsed().as_secs_f64();
    b.stats.cycles = b.bus().stats().cycles;
    let mut master = b.est.into_bus();
    master.set_cycle_hook(None);
    let (seq, regs) = {
        let mut p = probes.lock().unwrap_or_else(|e| e.into_inner());
        (std::mem::take(&mut p.seq), std::mem::take(&mut p.regs))
    };
    Ok(Regression {
        stats: b.stats,
        seq,
        regs,
        master,
        seconds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case_seeds_are_distinct_and_reproducible() {
        let a: Vec<u64> = (0..100).map(|i| case_seed(1, i)).collect();
        let mut b = a.clone();
        b.sort();
        b.dedup();
        assert_eq!(b.len(), 100);
        assert_eq!(a[7], case_seed(1, 7));
        assert_ne!(case_seed(1, 7), case_seed(2, 7));
    }

    #[test]
    fn raw_images_are_full_scale_and_deterministic() {
        let a = case_image(11, 5).expect("raw");
        assert_eq!(Some(&a), case_image(11, 5).as_ref());
        assert_ne!(Some(&a), case_image(12, 5).as_ref());
        assert!(a.w.iter().enumerate().all(|(i, r)| r[i] == i32::MAX));
        // H divided by 2^k, k = 9 + 11 % 8 = 12
        assert!(a.h.iter().flatten().all(|v| v.unsigned_abs() < 1 << 19));
    }
}
