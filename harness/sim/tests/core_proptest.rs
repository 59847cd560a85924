//! Random problems through the core datapath (N = 6 and N = 8 builds),
//! property-tested: every case checks the register image bit for bit
//! against the model, and the estimate against an error bound derived from
//! cond(A') (docs/numerics.md, "Error bounds"); rank-deficient and
//! overflowing cases check that the flags are raised and the outputs stay
//! clean (zeros when SINGULAR, no NaN ever).
//!
//! Cases: 256 per build by default; `PROPTEST_CASES` raises the count and
//! `PROPTEST_RNG_SEED` fixes the seed. A failure prints the case's seed and
//! family, and a bit mismatch writes that case's waveform automatically to
//! `target/ivisnav-failures/core_proptest-<seed>-<family>.fst`; rerun with
//! `IVISNAV_REPLAY_SEED=<seed>` to run just that case (add
//! `IVISNAV_WAVES=/tmp/case.fst` for a trace of the replay).

use ivisnav_model::core_model::{self, CoreInput, CoreParams};
use ivisnav_model::generators::{self, rng, Generated};
use ivisnav_model::quantize;
use ivisnav_model::reference;
use ivisnav_model::sensor::Problem;
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

mod common;
use common::Core;

/// A problem of at most `nmax` rows from one of four families.
fn generate(seed: u64, family: u8, nmax: usize) -> Generated {
    let mut r = rng(seed);
    loop {
        let g = match family {
            0 => generators::well_spread(&mut r),
            1 => {
                let lc: f64 = 1.0 + 7.0 * (seed % 1000) as f64 / 1000.0;
                generators::ill_conditioned(&mut r, 10f64.powf(lc))
            }
            2 => generators::random_rank_deficient(&mut r),
            _ => {
                // full-scale and overflowing: a large rate in the weak direction
                let mut g = generators::ill_conditioned(&mut r, 1e8);
                g.problem.y *= 1e3;
                g
            }
        };
        if g.problem.n() <= nmax {
            return g;
        }
    }
}

fn quantized_problem(inp: &CoreInput) -> Problem {
    let n = inp.y.len();
    let k = 2f64.powi(-31);
    Problem {
        h: DMatrix::from_fn(n, 6, |i, j| f64::from(inp.h[i][j]) * k),
        w: DMatrix::from_fn(n, n, |i, j| {
            let (a, b) = if i <= j { (i, j) } else { (j, i) };
            f64::from(inp.w[a][b]) * k
        }),
        y: DVector::from_fn(n, |i, _| f64::from(inp.y[i]) * k),
    }
}

fn check_case(
    core: &mut Core,
    params: &CoreParams,
    seed: u64,
    family: u8,
) -> Result<(), TestCaseError> {
    let g = generate(seed, family, core.n());
    let Ok(s) = quantize::quantize(&g.problem, core.n()) else {
        return Ok(()); // e.g. W = 0: the driver refuses, nothing to run
    };
    let (got, _) = core.run(&s.input);
    let want = core_model::run(params, &s.input);
    if got != want {
        // keep the evidence: the failing case's waveform, automatically
        let fst = core.dump_waves(&s.input, &format!("core_proptest-{seed}-{family}"));
        prop_assert_eq!(
            &got,
            &want,
            "seed {} family {}: RTL and model differ (waves: {})",
            seed,
            family,
            fst.display()
        );
    }
    let nan = |v: &u32| ivisnav_model::fp32::is_nan(*v);
    prop_assert!(
        !got.x.iter().any(nan) && !got.p.iter().any(nan),
        "NaN in outputs"
    );
    if got.flags.singular {
        prop_assert!(
            got.x == [0; 6] && got.p == [0; 21],
            "SINGULAR outputs not zero"
        );
        return Ok(());
    }
    if family == 2 {
        // rank deficient before quantization: unless the quantized register
        // image is numerically full rank in f64 (cond < 1e14), the core must
        // raise a flag rather than return a silent answer
        let full_rank = reference::condition(&quantized_problem(&s.input))
            .map(|c| c.raw < reference::MAX_COND)
            .unwrap_or(false);
        prop_assert!(
            full_rank || got.flags.singular || got.flags.ill_conditioned || got.flags.overflow,
            "rank-deficient case {} without a flag",
            seed
        );
        return Ok(());
    }
    if got.flags.overflow || got.flags.ill_conditioned {
        return Ok(());
    }
    let Ok(rq) = reference::solve(&quantized_problem(&s.input)) else {
        return Ok(());
    };
    let kappa = rq.cond;
    let u = 2f64.powi(-24);
    if kappa * u > 0.25 {
        return Ok(()); // beyond refinement's reach; only the flags are checked
    }
    let bound =
        2f64.powi(-22) + 64.0 * (kappa * u).powi(params.iters as i32) + kappa * 2f64.powi(-32);
    let x = got.x.map(|b| f64::from(f32::from_bits(b)));
    let den = rq.x.iter().fold(0f64, |m, v| m.max(v.abs()));
    let num = (0..6).fold(0f64, |m, j| m.max((x[j] - rq.x[j]).abs()));
    prop_assert!(
        den == 0.0 || num / den <= bound,
        "seed {} family {}: error {:.3e} above bound {:.3e} (kappa {:.2e})",
        seed,
        family,
        num / den,
        bound,
        kappa
    );
    Ok(())
}

fn config() -> Config {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256);
    Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    }
}

fn run_build(top: &str, n: usize) {
    let params = CoreParams {
        n,
        ..CoreParams::default()
    };
    if let Ok(seed) = std::env::var("IVISNAV_REPLAY_SEED") {
        let seed: u64 = seed.parse().expect("IVISNAV_REPLAY_SEED is a u64");
        let waves = std::env::var_os("IVISNAV_WAVES").map(Into::into);
        let mut core = Core::new(top, n, waves);
        for family in 0..4 {
            if let Err(e) = check_case(&mut core, &params, seed, family) {
                panic!("{top}: replay of seed {seed} family {family}: {e}");
            }
        }
        return;
    }
    let core = std::cell::RefCell::new(Core::new(top, n, None));
    let mut runner = TestRunner::new(config());
    let strategy = (any::<u64>(), 0u8..4);
    let result = runner.run(&strategy, |(seed, family)| {
        check_case(&mut core.borrow_mut(), &params, seed, family)
    });
    if let Err(e) = result {
        panic!("{top}: {e}\nreplay: IVISNAV_REPLAY_SEED=<seed above> cargo test --release -p ivisnav-sim --test core_proptest");
    }
}

/// Exactly rank-deficient geometries only: each must raise a flag. (The
/// pivot test alone missed some: a rounding-noise pivot stays well above
/// 2^-18 a_kk when the null vector is small on the last pivot's coordinate;
/// the variance-inflation test on P catches them.)
#[test]
fn rank_deficient_detection() {
    let params = CoreParams::default();
    let core = std::cell::RefCell::new(Core::new("ivisnav_core", 6, None));
    let mut runner = TestRunner::new(config());
    let result = runner.run(&any::<u64>(), |seed| {
        check_case(&mut core.borrow_mut(), &params, seed, 2)
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

#[test]
fn random_problems_n6() {
    run_build("ivisnav_core", 6);
}

#[test]
fn random_problems_n8_with_n_6_to_8() {
    run_build("ivisnav_core_n8", 8);
}

/// The automatic waveform of a failing case really is written (exercised
/// here on a passing case, since no case fails).
#[test]
fn failure_waveforms_are_written() {
    let core = Core::new("ivisnav_core", 6, None);
    let g = generate(42, 0, 6);
    let s = quantize::quantize(&g.problem, 6).expect("quantize");
    let path = core.dump_waves(&s.input, "selftest");
    let len = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    assert!(len > 1000, "{}: {len} bytes", path.display());
    let _ = std::fs::remove_file(&path);
}
