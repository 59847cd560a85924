//! Statistical consistency of the f64 reference on the bench-top set: the
//! errors against truth agree with the covariance P (3-sigma coverage per
//! channel within a binomial tolerance, mean NEES within a chi-square
//! tolerance), and noise-free data is recovered to ~1e-12.
//!
//! The samples are independent (one noise draw per sample and beacon, one
//! memoryless solve per sample), so the statistics of `stats` apply; its
//! module documentation has the tolerance analysis. With 5-std bounds the
//! chance that a correct estimator fails any one check is below ~2e-4 (the
//! coverage count's Poisson tail), so a failure means a real inconsistency.

use ivisnav_model::benchtop::{self, is_moving, DEFAULT_SEED, N_SAMPLES};
use ivisnav_model::reference;
use ivisnav_model::sensor::DEFAULT_F0_HZ;
use ivisnav_model::stats::{coverage_check, mean_nees_check, nees, percent_error};
use nalgebra::{Matrix6, Vector6};

struct Run {
    err: Vec<Vector6<f64>>,
    p: Vec<Matrix6<f64>>,
    x: Vec<Vector6<f64>>,
    truth: Vec<Vector6<f64>>,
}

fn run(set: &benchtop::BenchtopSet) -> Run {
    let mut r = Run {
        err: vec![],
        p: vec![],
        x: vec![],
        truth: vec![],
    };
    for s in &set.samples {
        let prob = s.measurements.to_problem(set.f0).expect("valid");
        let sol = reference::solve(&prob).expect("solvable");
        r.err.push(sol.x - s.truth);
        r.p.push(sol.p);
        r.x.push(sol.x);
        r.truth.push(s.truth);
    }
    r
}

fn check_consistency(set: &benchtop::BenchtopSet) {
    let r = run(set);
    assert_eq!(r.err.len(), N_SAMPLES);
    let mut pooled = Vec::new();
    for c in 0..6 {
        let z: Vec<f64> = r
            .err
            .iter()
            .zip(&r.p)
            .map(|(e, p)| e[c] / p[(c, c)].sqrt())
            .collect();
        let chk = coverage_check(&z, 3.0, 5.0);
        assert!(chk.pass, "seed {} channel {c}: {chk:?}", set.seed);
        pooled.extend(z);
    }
    // Pooled over the six channels: the single-channel standard deviation
    // bounds the pooled one (see stats), so the same tolerance applies.
    let mut chk = coverage_check(&pooled, 3.0, 5.0);
    chk.std = (chk.expected * (1.0 - chk.expected) / N_SAMPLES as f64).sqrt();
    chk.tol = 5.0 * chk.std;
    assert!(
        (chk.fraction - chk.expected).abs() <= chk.tol,
        "seed {} pooled: {chk:?}",
        set.seed
    );
    let n: Vec<f64> = r
        .err
        .iter()
        .zip(&r.p)
        .map(|(e, p)| nees(e, p).expect("P positive definite"))
        .collect();
    let chk = mean_nees_check(&n, 6, 5.0);
    assert!(chk.pass, "seed {}: {chk:?}", set.seed);
}

#[test]
fn committed_set_is_consistent_with_p() {
    check_consistency(&benchtop::generate(DEFAULT_SEED));
}

#[test]
fn other_seeds_are_consistent_with_p() {
    for seed in [1, 2, 3] {
        check_consistency(&benchtop::generate(seed));
    }
}

#[test]
fn noise_free_recovers_truth() {
    // Forward error of a backward-stable solve: |dx| <~ n eps cond(A) |x|
    // with cond(A) ~ 4e3 here, i.e. ~5e-12 |x| in the worst case; in practice
    // the errors are far smaller. Componentwise on the moving channels
    // (|x_c| >= half the peak) the bound 1e-12 relative is what the issue
    // asks; the four zero channels must be below 1e-12 of |x| absolute.
    let set = benchtop::generate_with(DEFAULT_SEED, DEFAULT_F0_HZ, false);
    let mut worst_rel: f64 = 0.0;
    let mut worst_zero: f64 = 0.0;
    for s in &set.samples {
        let prob = s.measurements.to_problem(set.f0).expect("valid");
        let sol = reference::solve(&prob).expect("solvable");
        let xn = s.truth.norm();
        if xn == 0.0 {
            // y is exactly 0, so x must be exactly 0.
            assert_eq!(sol.x, Vector6::zeros(), "sample {}", s.sample);
            continue;
        }
        assert!(
            (sol.x - s.truth).norm() <= 1e-12 * xn,
            "sample {}: {:?} vs {:?}",
            s.sample,
            sol.x,
            s.truth
        );
        for c in 0..6 {
            let e = (sol.x[c] - s.truth[c]).abs();
            if is_moving(&s.truth, c) {
                worst_rel = worst_rel.max(e / s.truth[c].abs());
            } else if s.truth[c] == 0.0 {
                worst_zero = worst_zero.max(e / xn);
            }
        }
    }
    assert!(worst_rel <= 1e-12, "moving channels: {worst_rel:e}");
    assert!(worst_zero <= 1e-12, "zero channels: {worst_zero:e}");
}

#[test]
fn moving_samples_and_percent_errors() {
    // The noisy estimate on moving samples: the errors are noise, with
    // sigma(vz) ~ 2.7-3.6 mm/s against |vz| >= 25 mm/s and sigma(wz) ~
    // 2.9-3.8 mrad/s against |wz| >= 0.1 rad/s. The mean percentage error is
    // then about sqrt(2/pi) sigma / |x| averaged: ~6% for vz, ~1.5% for wz;
    // the bounds (15%, 4%) are >2x that and would catch a gain or sign bug.
    let set = benchtop::generate(DEFAULT_SEED);
    let r = run(&set);
    for (c, bound) in [(2, 15.0), (5, 4.0)] {
        let pe: Vec<f64> =
            r.x.iter()
                .zip(&r.truth)
                .filter(|(_, t)| is_moving(t, c))
                .map(|(x, t)| percent_error(x[c], t[c]))
                .collect();
        // Counts documented in vectors/README.md.
        assert!(pe.len() > 900, "channel {c}: {} moving samples", pe.len());
        let mean = pe.iter().sum::<f64>() / pe.len() as f64;
        assert!(mean < bound, "channel {c}: mean percentage error {mean}");
    }
}
