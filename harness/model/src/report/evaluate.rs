//! Bench-top evaluation: how a core's estimates compare with the f64
//! reference and with the truth, per channel.
//!
//! Metrics (each per channel j = vx, vy, vz, wx, wy, wz):
//! - percent error against the f64 reference, the paper's equation 9,
//!   `100 |x_core - x_f64| / |x_f64|`, on the *moving* samples only (the true
//!   rate is at least half of its peak, [`crate::benchtop::is_moving`]);
//!   near-zero rates make the ratio meaningless, so the rule is explicit;
//! - `|x_core - x_f64| / sigma_j` with `sigma_j = sqrt(P_jj)` of the
//!   reference, on every sample;
//! - consistency with the truth: the fraction of `|x_core - x_true| <=
//!   3 sigma_j` and the mean NEES, as for the reference.

use nalgebra::{Matrix6, Vector6};

use crate::benchtop;
use crate::stats;

/// Per-sample inputs to the evaluation.
#[derive(Clone, Debug)]
pub struct SampleResult {
    /// Sample number.
    pub sample: u64,
    /// The core's estimate (unscaled).
    pub x: Vector6<f64>,
    /// The core's covariance (unscaled).
    pub p: Matrix6<f64>,
    /// The f64 reference estimate.
    pub x_ref: Vector6<f64>,
    /// The f64 reference covariance.
    pub p_ref: Matrix6<f64>,
    /// The true rates.
    pub truth: Vector6<f64>,
}

/// Per-channel figures.
#[derive(Clone, Copy, Debug, Default)]
pub struct Channel {
    /// Moving samples used for the percent error (0 for channels at rest).
    pub moving: usize,
    /// Maximum percent error on moving samples.
    pub max_pct: f64,
    /// Mean percent error on moving samples.
    pub mean_pct: f64,
    /// Maximum |x_core - x_f64| / sigma_j over all samples.
    pub max_err_sigma: f64,
    /// Fraction of samples with |x_core - x_true| <= 3 sigma_j.
    pub within_3sigma: f64,
}

/// The whole evaluation.
#[derive(Clone, Debug)]
pub struct Metrics {
    /// Per channel, in order vx, vy, vz, wx, wy, wz.
    pub channels: [Channel; 6],
    /// Samples evaluated.
    pub samples: usize,
    /// 3-sigma coverage check of the core's errors against the truth,
    /// pooled over channels (6 x samples trials).
    pub coverage: stats::CoverageCheck,
    /// Mean NEES check of the core's errors against the truth (P of the core).
    pub nees: stats::NeesCheck,
    /// Maximum relative difference between the core's P and the reference's
    /// (elementwise, relative to sqrt(P_ii P_jj)).
    pub max_p_rel: f64,
}

/// Channel names.
pub const CHANNELS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

/// Evaluates a set of results.
pub fn evaluate(rows: &[SampleResult]) -> Metrics {
    let mut ch = [Channel::default(); 6];
    let mut z = Vec::with_capacity(rows.len() * 6);
    let mut nees = Vec::with_capacity(rows.len());
    let mut inside = [0usize; 6];
    let mut max_p_rel: f64 = 0.0;
    for r in rows {
        for j in 0..6 {
            let sigma = r.p_ref[(j, j)].sqrt();
            let d = (r.x[j] - r.x_ref[j]).abs();
            ch[j].max_err_sigma = ch[j].max_err_sigma.max(d / sigma);
            if benchtop::is_moving(&r.truth, j) {
                let pct = stats::percent_error(r.x[j], r.x_ref[j]);
                ch[j].moving += 1;
                ch[j].max_pct = ch[j].max_pct.max(pct);
                ch[j].mean_pct += pct;
            }
            let zt = (r.x[j] - r.truth[j]) / r.p[(j, j)].sqrt();
            if zt.abs() <= 3.0 {
                inside[j] += 1;
            }
            z.push(zt);
            for k in 0..6 {
                let s = (r.p_ref[(j, j)] * r.p_ref[(k, k)]).sqrt();
                max_p_rel = max_p_rel.max((r.p[(j, k)] - r.p_ref[(j, k)]).abs() / s);
            }
        }
        nees.push(stats::nees(&(r.x - r.truth), &r.p).unwrap_or(f64::INFINITY));
    }
    for j in 0..6 {
        if ch[j].moving > 0 {
            ch[j].mean_pct /= ch[j].moving as f64;
        }
        ch[j].within_3sigma = inside[j] as f64 / rows.len().max(1) as f64;
    }
    Metrics {
        channels: ch,
        samples: rows.len(),
        coverage: stats::coverage_check(&z, 3.0, 4.0),
        nees: stats::mean_nees_check(&nees, 6, 4.0),
        max_p_rel,
    }
}
