//! The bench's cost per simulated cycle of the full top (N = 6, the plain
//! build, not PGO), for `ci/sim-profile.sh`: runs `ivisnav_top` either idle
//! or on bench-top images back to back (`Estimator::run_images`), so that a
//! count of executed instructions (valgrind) between two run lengths gives
//! the instructions per simulated cycle, a figure that does not move with
//! the machine's load as wall-clock time does. Back to back, the count
//! holds the Verilated model's evaluation and the harness's own work per
//! cycle (the AXI master, its protocol monitor, the driver), as a campaign
//! pays them.
//!
//! `cargo run --release -p ivisnav-sim --example sim_cost -- b2b IMAGES`
//! runs IMAGES bench-top images (vectors/benchtop.csv) back to back;
//! `... -- idle CYCLES` clocks the idle top. Both print the cycles run and
//! the wall-clock rate.
use std::error::Error;
use std::time::Instant;

use ivisnav_model::csvio::{self, InputSet};
use ivisnav_model::driver::Estimator;
use ivisnav_model::quantize;
use ivisnav_model::sensor::DEFAULT_F0_HZ;
use ivisnav_sim::axil::{AxiConfig, AxiLiteMaster};
use ivisnav_sim::{cache, Model, ModelOptions};

/// Images read and quantized in every back-to-back run (ci/sim-profile.sh
/// counts 20 and 220).
const PREPARED: usize = 220;

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: sim_cost (b2b IMAGES | idle CYCLES)";
    let (mode, count) = match (args.get(1), args.get(2).map(|a| a.parse::<u32>())) {
        (Some(m), Some(Ok(n))) if m == "b2b" || m == "idle" => (m.as_str(), n),
        _ => return Err(usage.into()),
    };
    let opts = ModelOptions {
        clock: "S_AXI_ACLK".into(),
        ..ModelOptions::default()
    };
    let model = Model::with_options("ivisnav_top", &opts)?;
    let mut bus = AxiLiteMaster::new(model, AxiConfig::default())?;
    bus.reset(4)?;
    if mode == "idle" {
        let t = Instant::now();
        bus.model_mut().ticks(count)?;
        let s = t.elapsed().as_secs_f64();
        println!(
            "idle: {count} cycles, {:.0} ns/cycle",
            s * 1e9 / f64::from(count.max(1))
        );
        return Ok(());
    }
    let path = cache::repo_root().join("vectors/benchtop.csv");
    let InputSet::Sensor(set) = csvio::read_input(&path)? else {
        return Err(format!("{}: not a sensor CSV", path.display()).into());
    };
    // the same PREPARED images are read and quantized whatever the count,
    // so that this work cancels between two counts of one build
    let mut images = Vec::new();
    for (_, m) in set.iter().take(PREPARED.max(count as usize)) {
        images.push(quantize::quantize(&m.to_problem(DEFAULT_F0_HZ)?, 6)?.input);
    }
    images.truncate(count as usize);
    let mut est = Estimator::new(bus)?;
    let c0 = est.bus().stats().cycles;
    let t = Instant::now();
    let runs = est.run_images(&images)?;
    let s = t.elapsed().as_secs_f64();
    let cycles = est.bus().stats().cycles - c0;
    println!(
        "b2b: {} runs, {cycles} cycles, {:.0} solves/s, {:.0} ns/cycle",
        runs.len(),
        runs.len() as f64 / s,
        s * 1e9 / cycles.max(1) as f64
    );
    Ok(())
}
