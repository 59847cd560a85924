//! Running a data set through a core: the bench-top job.
//!
//! [`run_set`] drives every sample through an [`Estimator`] (RTL or model
//! backend), checks each register image bit for bit against the bit-true
//! model, compares with the f64 reference and the truth, and returns the
//! figures that `ivisnav benchtop` prints ([`format_report`]).

use std::fmt::Write as _;

use nalgebra::{Matrix6, Vector6};

use crate::bus::RegisterBus;
use crate::core_model;
use crate::csvio::TruthRow;
use crate::driver::{DriverError, Estimator};
use crate::evaluate::{self, Metrics, SampleResult, CHANNELS};
use crate::quantize::{self, Scaled};
use crate::reference;
use crate::sensor::Measurements;

/// Why a run could not complete.
#[derive(Debug, thiserror::Error)]
pub enum BenchError<E: std::error::Error> {
    /// The driver or the bus failed.
    #[error("sample {sample}: {source}")]
    Driver {
        /// Sample number.
        sample: u64,
        /// The failure.
        source: DriverError<E>,
    },
    /// The f64 reference rejected a sample.
    #[error("sample {sample}: reference: {msg}")]
    Reference {
        /// Sample number.
        sample: u64,
        /// The reference's message.
        msg: String,
    },
    /// Truth and measurements do not line up.
    #[error("truth has {truth} rows, measurements {meas} samples")]
    TruthMismatch {
        /// Truth rows.
        truth: usize,
        /// Measurement samples.
        meas: usize,
    },
}

/// One sample's outcome.
#[derive(Debug, Clone)]
pub struct SampleRow {
    /// Sample number.
    pub sample: u64,
    /// The core's estimate, P and cycles.
    pub x: Vector6<f64>,
    /// Covariance.
    pub p: Matrix6<f64>,
    /// START to DONE cycles.
    pub cycles: u32,
    /// The f64 reference estimate.
    pub x_ref: Vector6<f64>,
    /// The truth.
    pub truth: Vector6<f64>,
    /// True when the core's register image equals the model's.
    pub bit_exact: bool,
}

/// The whole run.
#[derive(Debug, Clone)]
pub struct Report {
    /// Per-sample rows.
    pub rows: Vec<SampleRow>,
    /// Figures against the reference and the truth.
    pub metrics: Metrics,
    /// Samples whose register image differs from the bit-true model.
    pub mismatches: usize,
    /// Description of the first mismatch.
    pub first_mismatch: Option<String>,
    /// Smallest and largest START to DONE cycle counts.
    pub cycles: (u32, u32),
}

/// Runs every sample through the estimator.
pub fn run_set<B: RegisterBus>(
    est: &mut Estimator<B>,
    samples: &[(u64, Measurements)],
    truth: &[TruthRow],
    f0: f64,
) -> Result<Report, BenchError<B::Error>> {
    if truth.len() != samples.len() {
        return Err(BenchError::TruthMismatch {
            truth: truth.len(),
            meas: samples.len(),
        });
    }
    let params = est.params();
    let mut rows = Vec::with_capacity(samples.len());
    let mut results = Vec::with_capacity(samples.len());
    let mut mismatches = 0;
    let mut first_mismatch = None;
    let mut cycles = (u32::MAX, 0);
    // the problems, their float64 solutions and register images, then the
    // runs back to back (Estimator::estimate_scaled_many)
    let mut prepared = Vec::with_capacity(samples.len());
    for (id, meas) in samples {
        let drv = |source| BenchError::Driver {
            sample: *id,
            source,
        };
        let prob = meas.to_problem(f0).map_err(|e| drv(e.into()))?;
        let rs = reference::solve(&prob).map_err(|e| BenchError::Reference {
            sample: *id,
            msg: e.to_string(),
        })?;
        let s = quantize::quantize(&prob, params.n).map_err(|e| drv(e.into()))?;
        prepared.push((rs, s));
    }
    let scaled: Vec<Scaled> = prepared.iter().map(|(_, s)| s.clone()).collect();
    let first = samples.first().map_or(0, |(id, _)| *id);
    let estimates = est
        .estimate_scaled_many(&scaled)
        .map_err(|source| BenchError::Driver {
            sample: first,
            source,
        })?;
    for ((((id, _), t), (rs, s)), est_out) in
        samples.iter().zip(truth).zip(&prepared).zip(estimates)
    {
        let est_out = est_out.map_err(|source| BenchError::Driver {
            sample: *id,
            source,
        })?;
        let want = core_model::run(&params, &s.input);
        let bit_exact = est_out.raw.out == want;
        if !bit_exact {
            mismatches += 1;
            if first_mismatch.is_none() {
                first_mismatch = Some(format!(
                    "sample {id}: core {:08x?} flags {:?}, model {:08x?} flags {:?}",
                    est_out.raw.out.x, est_out.raw.out.flags, want.x, want.flags
                ));
            }
        }
        cycles = (cycles.0.min(est_out.cycles), cycles.1.max(est_out.cycles));
        results.push(SampleResult {
            sample: *id,
            x: est_out.x,
            p: est_out.p,
            x_ref: rs.x,
            p_ref: rs.p,
            truth: t.x,
        });
        rows.push(SampleRow {
            sample: *id,
            x: est_out.x,
            p: est_out.p,
            cycles: est_out.cycles,
            x_ref: rs.x,
            truth: t.x,
            bit_exact,
        });
    }
    Ok(Report {
        metrics: evaluate::evaluate(&results),
        rows,
        mismatches,
        first_mismatch,
        cycles,
    })
}

/// The report table printed by `ivisnav benchtop`.
pub fn format_report(r: &Report, clock_mhz: f64) -> String {
    let mut s = String::new();
    let m = &r.metrics;
    let _ = writeln!(s, "samples: {}", m.samples);
    let _ = writeln!(
        s,
        "channel  moving   max %err    mean %err   max |err|/sigma   in 3 sigma"
    );
    for (j, c) in m.channels.iter().enumerate() {
        let pct = |v: f64| {
            if c.moving > 0 {
                format!("{v:>10.3e}")
            } else {
                format!("{:>10}", "-")
            }
        };
        let _ = writeln!(
            s,
            "{:<7}  {:>6}  {}  {}   {:>14.3e}   {:>9.4}",
            CHANNELS[j],
            c.moving,
            pct(c.max_pct),
            pct(c.mean_pct),
            c.max_err_sigma,
            c.within_3sigma
        );
    }
    let _ = writeln!(
        s,
        "consistency: 3-sigma coverage {:.4} (expected {:.4} +- {:.4}) {}, mean NEES {:.3} (6 +- {:.3}) {}",
        m.coverage.fraction,
        m.coverage.expected,
        m.coverage.tol,
        if m.coverage.pass { "ok" } else { "FAIL" },
        m.nees.mean,
        m.nees.tol,
        if m.nees.pass { "ok" } else { "FAIL" }
    );
    let _ = writeln!(
        s,
        "core vs bit-true model: {} mismatches of {} samples",
        r.mismatches, m.samples
    );
    if let Some(f) = &r.first_mismatch {
        let _ = writeln!(s, "first mismatch: {f}");
    }
    let us = |c: u32| f64::from(c) / clock_mhz;
    let _ = writeln!(
        s,
        "latency: {}..{} cycles = {:.2}..{:.2} us at {clock_mhz} MHz (paper: 7.1 us)",
        r.cycles.0,
        r.cycles.1,
        us(r.cycles.0),
        us(r.cycles.1)
    );
    s
}
