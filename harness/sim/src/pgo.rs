//! Profile-guided builds of the simulation tops: the training workload.
//!
//! A model asked for with [`crate::ModelOptions::pgo`] is built twice by
//! [`crate::cache::ensure_pgo`]: instrumented, then optimized from the
//! profile of a training run on the instrumented build. This module owns
//! that run ([`train`]): for the full tops (`ivisnav_top`, at their N) the
//! driver runs [`TRAIN_IMAGES`] register images through the AXI4-Lite
//! master back to back and [`TRAIN_SINGLE`] of them one at a time; for the
//! datapath tops (`ivisnav_core_flat`) the same images on the wide ports. The
//! images are the first bench-top samples and an equal number of the six
//! case families (flagged runs, long refinements and full W among them),
//! so every path a campaign takes is in the profile.
//!
//! Only speed depends on the profile: both builds compile the same C++, and
//! the tests check a PGO model against the bit-true model like any other
//! (`tests/benchtop_rtl.rs`).

use std::path::Path;

use ivisnav_model::cases::{self, CaseFamily};
use ivisnav_model::core_model::CoreInput;
use ivisnav_model::csvio::{self, InputSet};
use ivisnav_model::driver::Estimator;
use ivisnav_model::quantize;
use ivisnav_model::sensor::DEFAULT_F0_HZ;

use crate::axil::{AxiConfig, AxiLiteMaster};
use crate::datapath::Datapath;
use crate::tops::Top;
use crate::{cache, Model, ModelOptions, SimError};

/// Images of the training run (half bench-top, half case families).
pub const TRAIN_IMAGES: usize = 300;

/// Of those, run again one at a time through the full top (the driver's
/// other path: STATUS polls, reads after DONE).
pub const TRAIN_SINGLE: usize = 60;

/// The workload's name, part of the PGO build's key: change it with the
/// workload, so that every PGO build retrains.
pub const WORKLOAD: &str = "pgo-v1: 150 bench-top images and 150 of the six case families at the top's N, back to back, then 60 one at a time";

/// Whether `top` has a training workload (the full and the datapath tops).
pub fn has_workload(top: &Top) -> bool {
    matches!(top.module, "ivisnav_top" | "ivisnav_core_flat")
}

fn sim_err(top: &Top, msg: impl std::fmt::Display) -> SimError {
    SimError::Simulation {
        top: top.name.to_string(),
        cycles: 0,
        msg: format!("profile training: {msg}"),
    }
}

/// The training images at `n` rows.
fn images(top: &Top, n: usize) -> Result<Vec<CoreInput>, SimError> {
    let path = cache::repo_root().join("vectors/benchtop.csv");
    let set = match csvio::read_input(&path) {
        Ok(InputSet::Sensor(s)) => s,
        Ok(_) => {
            return Err(sim_err(
                top,
                format!("{}: not a sensor CSV", path.display()),
            ))
        }
        Err(e) => return Err(sim_err(top, e)),
    };
    let half = TRAIN_IMAGES / 2;
    let mut out = Vec::with_capacity(TRAIN_IMAGES);
    for (_, m) in set.iter().take(half) {
        let p = m.to_problem(DEFAULT_F0_HZ).map_err(|e| sim_err(top, e))?;
        out.push(
            quantize::quantize(&p, n)
                .map_err(|e| sim_err(top, e))?
                .input,
        );
    }
    let mut i = 0u64;
    while out.len() < TRAIN_IMAGES && i < 4 * TRAIN_IMAGES as u64 {
        let family = CaseFamily::from_index((i % 6) as u8)
            .ok_or_else(|| sim_err(top, format!("no case family {}", i % 6)))?;
        let g = cases::generate(cases::case_seed(0x9600, i), family, n);
        if let Ok(s) = quantize::quantize(&g.problem, n) {
            out.push(s.input);
        }
        i += 1;
    }
    Ok(out)
}

/// Runs the training workload on the instrumented build `lib` of `top`,
/// then writes its profiles (next to its objects).
pub(crate) fn train(top: &Top, lib: &Path) -> Result<(), SimError> {
    let n = top.n();
    let imgs = images(top, n)?;
    match top.module {
        "ivisnav_top" => {
            let opts = ModelOptions {
                clock: "S_AXI_ACLK".into(),
                ..ModelOptions::default()
            };
            let model = Model::open_lib(lib, top.name, &opts)?;
            let mut m =
                AxiLiteMaster::new(model, AxiConfig::default()).map_err(|e| sim_err(top, e))?;
            m.reset(4).map_err(|e| sim_err(top, e))?;
            let mut est = Estimator::new(m).map_err(|e| sim_err(top, e))?;
            est.run_images(&imgs).map_err(|e| sim_err(top, e))?;
            for img in imgs.iter().take(TRAIN_SINGLE) {
                est.run_image(img).map_err(|e| sim_err(top, e))?;
            }
        }
        "ivisnav_core_flat" => {
            let opts = ModelOptions {
                clock: "i_clk".into(),
                ..ModelOptions::default()
            };
            let mut dp = Datapath::from_model(Model::open_lib(lib, top.name, &opts)?, n)?;
            for img in &imgs {
                dp.run(img)?;
            }
        }
        other => return Err(sim_err(top, format!("no workload for module {other}"))),
    }
    crate::ffi::dump_profile(&lib.to_string_lossy()).map_err(|e| sim_err(top, e.what()))
}
