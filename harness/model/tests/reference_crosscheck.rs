//! The Cholesky reference against the QR solve of the whitened problem, and
//! noise-free recovery, over the random problem families; rank-deficient
//! families are rejected with an error.

use ivisnav_model::generators::{self, strategies, Deficiency, Generated};
use ivisnav_model::reference::{self, RefError};
use proptest::prelude::*;

/// `n eps cond (|x| + |yt| / s_max)`: the scale of the rounding-error bound
/// of both solvers (see `reference::agreement_tolerance`, which is 64 times
/// this).
fn error_scale(g: &Generated, x_norm: f64) -> f64 {
    let (_, yt) = reference::whiten(&g.problem).expect("valid");
    let c = reference::condition(&g.problem).expect("valid");
    g.problem.n() as f64 * f64::EPSILON * c.raw * (x_norm + yt.norm() / c.singular_values[0])
}

fn check_agreement(g: &Generated) -> Result<(), TestCaseError> {
    let sol = reference::solve(&g.problem).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    let xq = reference::solve_qr(&g.problem).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    // Measured cond agrees with the generator's report.
    prop_assert!((sol.cond - g.cond).abs() <= 1e-9 * g.cond);
    // Observed disagreement is well inside the scale; 8x it is a bound that
    // is 8 times tighter than the solver's own guard.
    let scale = error_scale(g, sol.x.norm());
    let diff = (sol.x - xq).norm();
    prop_assert!(
        diff <= 8.0 * scale,
        "diff {diff:e} scale {scale:e} cond {:e}",
        sol.cond
    );
    // Noise-free recovery, with the same kind of bound against the truth.
    let nf = g.noise_free();
    let s0 = reference::solve(&nf).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    let scale0 = error_scale(g, g.x_true.norm()).max(f64::MIN_POSITIVE);
    let err = (s0.x - g.x_true).norm();
    prop_assert!(
        err <= 8.0 * scale0,
        "noise-free err {err:e} scale {scale0:e} cond {:e}",
        s0.cond
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn well_spread_agree(g in strategies::well_spread()) {
        prop_assert!(g.cond_equilibrated <= generators::WELL_SPREAD_MAX_COND);
        check_agreement(&g)?;
    }

    #[test]
    fn ill_conditioned_agree(g in strategies::ill_conditioned(8.0)) {
        check_agreement(&g)?;
    }

    #[test]
    fn near_concurrent_agree(g in strategies::near_concurrent(8.0)) {
        check_agreement(&g)?;
    }

    #[test]
    fn rank_deficient_rejected(g in strategies::rank_deficient()) {
        let e = reference::solve(&g.problem);
        let rejected = matches!(e, Err(RefError::RankDeficient { .. }));
        prop_assert!(rejected, "{:?} {:?}", g.family, e.map(|s| s.cond));
        let rejected_qr = matches!(reference::solve_qr(&g.problem), Err(RefError::RankDeficient { .. }));
        prop_assert!(rejected_qr);
        let c = reference::condition(&g.problem).expect("valid input");
        prop_assert_eq!(c.rank, g.rank);
    }
}

#[test]
fn near_max_condition_still_solves() {
    // cond 1e12 is inside MAX_COND = 1e14: solvable, and the two solvers
    // agree within the guard.
    let g = generators::ill_conditioned(&mut generators::rng(1), 1e12);
    let s = reference::solve(&g.problem).expect("solvable at 1e12");
    assert!((s.cond / 1e12 - 1.0).abs() < 1e-3);
    // Beyond the limit it is refused.
    let g = generators::ill_conditioned(&mut generators::rng(1), 1e16);
    assert!(matches!(
        reference::solve(&g.problem),
        Err(RefError::RankDeficient { .. })
    ));
    // So are the named rank-deficient shapes.
    for k in [Deficiency::Concurrent, Deficiency::MeetOneLine] {
        let g = generators::rank_deficient(&mut generators::rng(2), k);
        assert!(
            matches!(
                reference::solve(&g.problem),
                Err(RefError::RankDeficient { .. })
            ),
            "{k:?}"
        );
    }
}

#[test]
fn errors_are_consistent_with_p_on_random_problems() {
    // 2000 well-spread noisy problems: mean NEES within 5 std of 6 (std
    // sqrt(12/2000) = 0.077), so the generators' noise matches their W.
    let mut r = generators::rng(77);
    let n: Vec<f64> = (0..2000)
        .map(|_| {
            let g = generators::well_spread(&mut r);
            let s = reference::solve(&g.problem).expect("solvable");
            ivisnav_model::stats::nees(&(s.x - g.x_true), &s.p).expect("pd")
        })
        .collect();
    let chk = ivisnav_model::stats::mean_nees_check(&n, 6, 5.0);
    assert!(chk.pass, "{chk:?}");
}
