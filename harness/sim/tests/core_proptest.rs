//! Random problems through the core datapath (N = 6 and N = 8 builds),
//! property-tested: every case checks the register image bit for bit
//! against the model, and the estimate against an error bound derived from
//! cond(A') (docs/numerics.md, "Error bounds"); rank-deficient and
//! overflowing cases check that the flags are raised and the outputs stay
//! clean (zeros when SINGULAR, no NaN ever). The families, the checks and
//! the bound live in `ivisnav_model::cases`, shared with `ivisnav fuzz`.
//!
//! Cases: 256 per build by default; `PROPTEST_CASES` raises the count and
//! `PROPTEST_RNG_SEED` fixes the seed. A failure prints the case's seed and
//! family, and a bit mismatch writes that case's waveform automatically to
//! `target/ivisnav-failures/core_proptest-<seed>-<family>.fst`; rerun with
//! `IVISNAV_REPLAY_SEED=<seed>` to run just that case (add
//! `IVISNAV_WAVES=/tmp/case.fst` for a trace of the replay).
//!
//! Every case that ran is binned into the problem covergroup
//! (`ivisnav_model::funcov::groups::PROBLEM`), and each test leaves its
//! coverage as `target/funcov/core_proptest_<test>.json` (and `.txt`) for
//! `ivisnav coverage merge`.

use ivisnav_model::cases::{self, CaseFamily, CheckFailure};
use ivisnav_model::core_model::{self, CoreParams};
use ivisnav_model::funcov::groups::{self, ProblemSample, PROBLEM};
use ivisnav_model::funcov::Coverage;
use ivisnav_model::quantize;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

mod common;
use common::{funcov_out, Core};

/// One case through the datapath, checked by the shared
/// [`ivisnav_model::cases::check`] (the same checks as `ivisnav fuzz`).
fn check_case(
    core: &mut Core,
    cov: &mut Coverage,
    params: &CoreParams,
    seed: u64,
    family: u8,
) -> Result<(), TestCaseError> {
    let family = CaseFamily::from_index(family).expect("family index in CaseFamily::ALL");
    let g = cases::generate(seed, family, core.n());
    let Ok(s) = quantize::quantize(&g.problem, core.n()) else {
        return Ok(()); // e.g. W = 0: the driver refuses, nothing to run
    };
    let (got, _) = core.run(&s.input);
    let want = core_model::run(params, &s.input);
    match cases::check(params, family, &s.input, &got, &want) {
        Ok(outcome) => {
            let mut sample = ProblemSample::of(family.name(), &g.problem);
            sample.outcome = Some(outcome.name().to_string());
            sample.passes = Some(got.passes);
            sample
                .sample_into(cov)
                .map_err(|e| TestCaseError::fail(format!("coverage: {e}")))
        }
        Err(e @ CheckFailure::Mismatch { .. }) => {
            // keep the evidence: the failing case's waveform, automatically
            let fst = core.dump_waves(
                &s.input,
                &format!("core_proptest-{seed}-{}", family.index()),
            );
            Err(TestCaseError::fail(format!(
                "seed {seed} family {family}: {e} (waves: {})",
                fst.display()
            )))
        }
        Err(e) => Err(TestCaseError::fail(format!(
            "seed {seed} family {family}: {e}"
        ))),
    }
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

/// Checks what the coverage of `test` records (every case that ran is in
/// it, each under a family the strategy draws), saves it, and returns it.
fn finish_coverage(test: &str, cov: &Coverage, families: &[CaseFamily]) {
    let samples = cov.samples(PROBLEM).unwrap_or(0);
    assert!(samples > 0, "{test}: no case binned");
    let by_family: u64 = families
        .iter()
        .map(|f| cov.count(PROBLEM, "family", f.name()).unwrap_or(0))
        .sum();
    assert_eq!(
        by_family, samples,
        "{test}: a case binned outside its family"
    );
    for f in families {
        assert!(
            cov.count(PROBLEM, "family", f.name()).unwrap_or(0) > 0,
            "{test}: family {} never ran",
            f.name()
        );
    }
    let path = funcov_out::save(&format!("core_proptest_{test}"), cov);
    eprintln!(
        "{test}: {samples} cases binned, problem group {} ({})",
        cov.group_summary(PROBLEM)
            .map(|s| s.to_string())
            .unwrap_or_default(),
        path.display()
    );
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
        let mut cov = groups::coverage();
        for family in 0..CaseFamily::ALL.len() as u8 {
            if let Err(e) = check_case(&mut core, &mut cov, &params, seed, family) {
                panic!("{top}: replay of seed {seed} family {family}: {e}");
            }
        }
        return;
    }
    let core = std::cell::RefCell::new(Core::new(top, n, None));
    let cov = std::cell::RefCell::new(groups::coverage());
    let mut runner = TestRunner::new(config());
    let strategy = (any::<u64>(), 0u8..CaseFamily::ALL.len() as u8);
    let result = runner.run(&strategy, |(seed, family)| {
        check_case(
            &mut core.borrow_mut(),
            &mut cov.borrow_mut(),
            &params,
            seed,
            family,
        )
    });
    if let Err(e) = result {
        panic!("{top}: {e}\nreplay: IVISNAV_REPLAY_SEED=<seed above> cargo test --release -p ivisnav-sim --test core_proptest");
    }
    finish_coverage(top, &cov.borrow(), &CaseFamily::ALL);
}

/// Exactly rank-deficient geometries only: each must raise a flag. (The
/// pivot test alone missed some: a rounding-noise pivot stays well above
/// 2^-19 a_kk when the null vector is small on the last pivot's coordinate;
/// the variance-inflation test on P catches them.)
#[test]
fn rank_deficient_detection() {
    let params = CoreParams::default();
    let core = std::cell::RefCell::new(Core::new("ivisnav_core", 6, None));
    let cov = std::cell::RefCell::new(groups::coverage());
    let mut runner = TestRunner::new(config());
    let result = runner.run(&any::<u64>(), |seed| {
        check_case(
            &mut core.borrow_mut(),
            &mut cov.borrow_mut(),
            &params,
            seed,
            2,
        )
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let cov = cov.borrow();
    let family = CaseFamily::from_index(2).expect("family 2");
    finish_coverage("rank_deficient", &cov, &[family]);
    // none came back as a plain solution: each raised a flag, or its
    // quantized image is numerically full rank (cases::check)
    let samples = cov.samples(PROBLEM).unwrap_or(0);
    let flagged: u64 = [
        "singular",
        "breakdown",
        "overflow",
        "ill_conditioned",
        "uncertified",
        "quantized_full_rank",
    ]
    .iter()
    .map(|o| cov.count(PROBLEM, "outcome", o).unwrap_or(0))
    .sum();
    assert_eq!(flagged, samples, "a rank-deficient case solved unflagged");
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
/// here on a passing case, since no case fails). It needs the datapath
/// top's traced build, which no other test in `cargo test` uses (its C++
/// took 37 s to compile in a fresh clone's CI, after Verilator's own run),
/// so it runs in the nightly workflow
/// (`ci/github-nightly-fuzz.yml`, the verilator-latest job, with the newest
/// Verilator: `-p ivisnav-sim -- --include-ignored`);
/// the full top's traced build and its waveforms are tested in every
/// `cargo test` (`harness/cli/tests/wave.rs`, and the fuzz campaign's
/// failure replay in `tests/fuzz.rs`).
#[test]
#[ignore = "nightly: cargo test --release -p ivisnav-sim --test core_proptest -- --include-ignored"]
fn failure_waveforms_are_written() {
    let core = Core::new("ivisnav_core", 6, None);
    let g = cases::generate(42, CaseFamily::WellSpread, 6);
    let s = quantize::quantize(&g.problem, 6).expect("quantize");
    let path = core.dump_waves(&s.input, "selftest");
    let len = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
    assert!(len > 1000, "{}: {len} bytes", path.display());
    let _ = std::fs::remove_file(&path);
}
