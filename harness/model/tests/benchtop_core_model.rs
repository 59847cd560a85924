//! The whole bench-top set through the bit-true core model (the RTL is
//! bit-identical to it; `harness/sim/tests/benchtop_rtl.rs` runs the RTL),
//! against the f64 reference and the truth.
//!
//! Bounds:
//! - percent error on v_z, w_z (moving samples) <= 0.05% (issue target; the
//!   paper reached < 0.8%);
//! - |x_core - x_f64| <= 0.01 sigma_j on every channel;
//! - the 3-sigma coverage and mean NEES checks of the reference
//!   (`stats`, 4 standard deviations) pass for the core's errors too.

use ivisnav_model::benchtop;
use ivisnav_model::core_model::{self, CoreParams};
use ivisnav_model::evaluate::{self, SampleResult, CHANNELS};
use ivisnav_model::quantize;
use ivisnav_model::reference;
use ivisnav_model::sensor::DEFAULT_F0_HZ;

/// At the default three passes, and at two (the ITERS = 2 build, one
/// refinement step, 23 cycles less: `harness/sim/tests/core_iters.rs`).
#[test]
fn benchtop_through_the_model_meets_the_targets() {
    let x3 = benchtop_meets_the_targets(3);
    let x2 = benchtop_meets_the_targets(2);
    // how often the third pass changes nothing (its correction rounds to 0)
    let same = x3.iter().zip(&x2).filter(|(a, b)| a == b).count();
    eprintln!(
        "x after two passes equals x after three in {same} of {} samples",
        x3.len()
    );
}

/// Checks the targets at `iters` passes; returns each sample's x register
/// image.
fn benchtop_meets_the_targets(iters: usize) -> Vec<[u32; 6]> {
    let set = benchtop::generate(benchtop::DEFAULT_SEED);
    let params = CoreParams {
        iters,
        ..CoreParams::default()
    };
    let truth = set.truth_rows();
    let mut rows = Vec::new();
    let mut images = Vec::new();
    for ((id, meas), t) in set.sensor_samples().iter().zip(&truth) {
        let prob = meas.to_problem(DEFAULT_F0_HZ).expect("problem");
        let rs = reference::solve(&prob).expect("reference");
        let s = quantize::quantize(&prob, 6).expect("quantize");
        let out = core_model::run(&params, &s.input);
        assert_eq!(out.flags, core_model::CoreFlags::default(), "sample {id}");
        images.push(out.x);
        let (x, p) = quantize::unscale(&s, &out);
        rows.push(SampleResult {
            sample: *id,
            x,
            p,
            x_ref: rs.x,
            p_ref: rs.p,
            truth: t.x,
        });
    }
    let m = evaluate::evaluate(&rows);
    for (j, c) in m.channels.iter().enumerate() {
        eprintln!(
            "iters {iters} {:>2}: moving {:>4} max% {:.3e} mean% {:.3e} max|err|/sigma {:.3e} in3sigma {:.4}",
            CHANNELS[j], c.moving, c.max_pct, c.mean_pct, c.max_err_sigma, c.within_3sigma
        );
    }
    eprintln!(
        "coverage {:.4} (expected {:.4} +- {:.4}), mean NEES {:.3}, max P rel diff {:.2e}",
        m.coverage.fraction, m.coverage.expected, m.coverage.tol, m.nees.mean, m.max_p_rel
    );
    for j in [2, 5] {
        assert!(
            m.channels[j].moving > 1000,
            "{}: moving samples",
            CHANNELS[j]
        );
        assert!(
            m.channels[j].max_pct <= 0.05,
            "{}: {}%",
            CHANNELS[j],
            m.channels[j].max_pct
        );
    }
    for (j, c) in m.channels.iter().enumerate() {
        assert!(
            c.max_err_sigma <= 0.01,
            "{}: {} sigma",
            CHANNELS[j],
            c.max_err_sigma
        );
    }
    assert!(m.coverage.pass, "3-sigma coverage {:?}", m.coverage);
    assert!(m.nees.pass, "NEES {:?}", m.nees);
    images
}

#[test]
fn benchtop_through_driver_and_model_device() {
    use ivisnav_model::bench;
    use ivisnav_model::driver::Estimator;
    use ivisnav_model::model_device::ModelDevice;
    let set = benchtop::generate(benchtop::DEFAULT_SEED);
    let samples: Vec<_> = set.sensor_samples().into_iter().step_by(10).collect();
    let truth: Vec<_> = set.truth_rows().into_iter().step_by(10).collect();
    let mut est = Estimator::new(ModelDevice::new(CoreParams::default())).expect("driver");
    let r = bench::run_set(&mut est, &samples, &truth, DEFAULT_F0_HZ).expect("run");
    eprintln!("{}", bench::format_report(&r, 100.0));
    assert_eq!(r.mismatches, 0);
    // diagonal W: CONFIG2 (full W) less the N^2 - N terms P1 skips
    let n = est.params().n as u32;
    let diag = est.nominal_cycles - (n * n - n);
    assert_eq!(r.cycles, (diag, diag));
    for j in [2, 5] {
        assert!(r.metrics.channels[j].max_pct <= 0.05);
    }
}
