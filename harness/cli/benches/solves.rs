//! Solves per second per core: the full core through its register path,
//! and where the time goes.
//!
//! `cargo bench -p ivisnav --bench solves` (one thread, so "per core"):
//! 1. the full top `ivisnav_top` (N = 6) behind the AXI4-Lite master with the
//!    protocol monitor, driven by the ARM-side driver: the register writes,
//!    START, the STATUS polls, the 27 result reads, CYCLES and PASSES, on
//!    the register images of the first bench-top samples;
//!    1b. the same images back to back (`Estimator::run_images`), and 1c.
//!    so on the profile-guided build (`ModelOptions::pgo`);
//! 2. the same number of clock cycles of the same top with an idle bus, i.e.
//!    Verilator's evaluation alone, and its share of (1);
//! 3. the datapath-only top `ivisnav_core` driven on its wide ports
//!    (`ivisnav_core_flat`; no
//!    register traffic), for comparison;
//! 4. the driver with the bit-true model (`ModelDevice`, no Verilator);
//! 5. the driver over a bus that answers at once (the driver's own cost).
//!
//! `IVISNAV_BENCH_SAMPLES` (default 300) sets the number of images.

use std::time::Instant;

use ivisnav_model::bus::RegisterBus;
use ivisnav_model::core_model::{CoreInput, CoreParams};
use ivisnav_model::csvio::{self, InputSet};
use ivisnav_model::driver::Estimator;
use ivisnav_model::model_device::ModelDevice;
use ivisnav_model::quantize;
use ivisnav_model::regs::{self, Config0, Config1, State};
use ivisnav_model::sensor::DEFAULT_F0_HZ;
use ivisnav_sim::axil::{AxiConfig, AxiLiteMaster};
use ivisnav_sim::{Model, ModelOptions};

#[path = "../../sim/tests/common/mod.rs"]
mod common;

/// A bus that answers ID, CONFIG0, CONFIG1 and STATUS (always DONE), returns the
/// running sum of the writes for every other read, and keeps that sum (so
/// the traffic cannot be optimized away).
struct NullBus(u32);

impl RegisterBus for NullBus {
    type Error = std::convert::Infallible;
    fn read32(&mut self, addr: u32) -> Result<u32, Self::Error> {
        Ok(match std::hint::black_box(addr) {
            regs::ID => regs::ID_VALUE,
            regs::CONFIG0 => Config0 {
                n: 6,
                iters: 3,
                in_frac: 31,
                x_frac: 35,
            }
            .to_word(),
            regs::CONFIG1 => Config1 {
                g_frac: 44,
                a_frac: 41,
                res_frac: 76,
                iters_max: 23,
            }
            .to_word(),
            regs::STATUS => State::Done as u32,
            _ => self.0,
        })
    }
    fn write32(&mut self, addr: u32, value: u32) -> Result<(), Self::Error> {
        self.0 = self
            .0
            .wrapping_add(std::hint::black_box(addr) ^ std::hint::black_box(value));
        Ok(())
    }
}

fn images(k: usize) -> Vec<CoreInput> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let set = match csvio::read_input(&root.join("vectors/benchtop.csv")) {
        Ok(InputSet::Sensor(s)) => s,
        other => panic!("vectors/benchtop.csv: {other:?}"),
    };
    set.iter()
        .take(k)
        .map(|(_, m)| {
            let p = m.to_problem(DEFAULT_F0_HZ).expect("valid sample");
            quantize::quantize(&p, 6).expect("quantizes").input
        })
        .collect()
}

fn open_top() -> Estimator<AxiLiteMaster> {
    open_top_with(false)
}

fn open_top_with(pgo: bool) -> Estimator<AxiLiteMaster> {
    let opts = ModelOptions {
        clock: "S_AXI_ACLK".into(),
        pgo,
        ..ModelOptions::default()
    };
    let model = Model::with_options("ivisnav_top", &opts).expect("ivisnav_top");
    let mut m = AxiLiteMaster::new(model, AxiConfig::default()).expect("AXI master");
    m.reset(4).expect("reset");
    Estimator::new(m).expect("identify the core")
}

fn main() {
    let k: usize = std::env::var("IVISNAV_BENCH_SAMPLES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let imgs = images(k);
    let n = imgs.len() as f64;
    println!(
        "solves per second per core: N = 6, {} bench-top register images, one thread",
        imgs.len()
    );

    // 1. full top through the register path
    let mut est = open_top();
    for img in imgs.iter().take(5) {
        est.run_image(img).expect("warm-up run");
    }
    let c0 = est.bus().stats().cycles;
    let t = Instant::now();
    let mut core_cycles = 0u64;
    for img in &imgs {
        let raw = est.run_image(img).expect("run");
        core_cycles += u64::from(raw.cycles);
    }
    let full = t.elapsed().as_secs_f64();
    let bus_cycles = est.bus().stats().cycles - c0;
    let per_solve_cycles = bus_cycles as f64 / n;
    println!(
        "full top ivisnav_top, AXI4-Lite + driver: {:>9.1} solves/s ({:.3} ms/solve, {:.0} clock cycles/solve: {:.0} START..DONE, {:.0} register traffic)",
        n / full,
        1e3 * full / n,
        per_solve_cycles,
        core_cycles as f64 / n,
        per_solve_cycles - core_cycles as f64 / n
    );

    // 1b. the same images back to back (Estimator::run_images: the next
    // image written and the last results read while a run computes)
    let mut est = open_top();
    est.run_images(&imgs[..imgs.len().min(5)])
        .expect("warm-up runs");
    let c0 = est.bus().stats().cycles;
    let t = Instant::now();
    let runs = est.run_images(&imgs).expect("run_images");
    let b2b = t.elapsed().as_secs_f64();
    let b2b_cycles = est.bus().stats().cycles - c0;
    let b2b_core: u64 = runs.iter().map(|r| u64::from(r.cycles)).sum();
    println!(
        "full top, back to back (run_images):     {:>9.1} solves/s ({:.3} ms/solve, {:.0} clock cycles/solve: {:.0} START..DONE)",
        n / b2b,
        1e3 * b2b / n,
        b2b_cycles as f64 / n,
        b2b_core as f64 / n
    );

    // 1c. back to back on the profile-guided build (ModelOptions::pgo;
    // IVISNAV_BENCH_PGO=0 skips it)
    let mut pgo_rate = f64::NAN;
    if std::env::var("IVISNAV_BENCH_PGO").as_deref() != Ok("0") {
        let mut est = open_top_with(true);
        est.run_images(&imgs[..imgs.len().min(5)])
            .expect("warm-up runs");
        let t = Instant::now();
        let runs_pgo = est.run_images(&imgs).expect("run_images");
        let pgo = t.elapsed().as_secs_f64();
        assert_eq!(
            runs_pgo, runs,
            "the PGO build's runs differ from the plain build's"
        );
        pgo_rate = n / pgo;
        println!(
            "full top, back to back, PGO build:       {:>9.1} solves/s ({:.3} ms/solve)",
            n / pgo,
            1e3 * pgo / n
        );
    }

    // 2. Verilator's evaluation of the same number of cycles, bus idle
    let mut idle = open_top();
    let t = Instant::now();
    idle.bus()
        .model_mut()
        .ticks(u32::try_from(bus_cycles).unwrap_or(u32::MAX))
        .expect("ticks");
    let eval = t.elapsed().as_secs_f64();
    println!(
        "  Verilator evaluation of those cycles alone: {:.3} ms/solve = {:.1} % of the solve ({:.0} ns/cycle)",
        1e3 * eval / n,
        100.0 * eval / full,
        1e9 * eval / bus_cycles as f64
    );

    // 3. datapath only, wide ports
    let mut core = common::Core::new("ivisnav_core", 6, None);
    for img in imgs.iter().take(5) {
        core.run(img);
    }
    let t = Instant::now();
    let mut dp_cycles = 0u64;
    for img in &imgs {
        dp_cycles += core.run(img).1;
    }
    let dp = t.elapsed().as_secs_f64();
    println!(
        "datapath only ivisnav_core, wide ports:   {:>9.1} solves/s ({:.3} ms/solve, {:.0} cycles/solve); full top / datapath = {:.2}",
        n / dp,
        1e3 * dp / n,
        dp_cycles as f64 / n,
        full / dp
    );

    // 4. driver + bit-true model
    let mut me = Estimator::new(ModelDevice::new(CoreParams::default())).expect("model device");
    let reps = 5;
    let t = Instant::now();
    for _ in 0..reps {
        for img in &imgs {
            std::hint::black_box(me.run_image(img).expect("model run"));
        }
    }
    let md = t.elapsed().as_secs_f64() / reps as f64;
    println!(
        "driver + bit-true model (no Verilator):   {:>9.0} solves/s",
        n / md
    );

    // 5. driver alone
    let mut ne = Estimator::new(NullBus(0)).expect("null bus");
    let reps = 200;
    let t = Instant::now();
    for _ in 0..reps {
        for img in &imgs {
            std::hint::black_box(ne.run_image(std::hint::black_box(img)).expect("null run"));
        }
    }
    let nd = t.elapsed().as_secs_f64() / reps as f64;
    println!(
        "driver over a null bus:                   {:>9.0} solves/s = {:.3} % of the full-top solve",
        n / nd,
        100.0 * nd / full
    );
    println!("target: 20000 solves/s per core");
    // one line for ci/speed-table.sh
    println!(
        "speed: full={:.1} b2b={:.1} pgo={:.1} b2b_cycles={:.1} eval_ns={:.0} datapath={:.1} dp_cycles={:.1}",
        n / full,
        n / b2b,
        pgo_rate,
        b2b_cycles as f64 / n,
        1e9 * eval / bus_cycles as f64,
        n / dp,
        dp_cycles as f64 / n
    );
}
