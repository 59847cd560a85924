//! The certificate step (CERT; docs/numerics.md, "The certificate (CERT)")
//! through the core datapath (`ivisnav_core`, N = 6, and `ivisnav_core_n8`)
//! against the bit-true model: every register-image bit and the cycle
//! count, on the images that reach it, with each of its outcomes counted
//! and held to what it claims:
//! - near rank deficiency at binary32's resolution (ill-conditioned,
//!   paper-like and spread-weight problems from cond_eq 1e6 to 1e9): the
//!   certificate passes (CERT, then refinement as any run) or fails, and
//!   then the rank proof decides (docs/numerics.md, "The rank proof"):
//!   proved (CERT and SINGULAR) or not (CERT and UNCERT, then refinement
//!   as any run); a passed one's answer is checked by `cases::check`
//!   (within `cases::error_bound` where it applies);
//! - rank-deficient geometries: the certificate never passes on an image
//!   that float64 finds rank deficient (cond of the register image at or
//!   above `reference::MAX_COND`), whatever the run's later flags;
//! - a proof of rank deficiency holds: float64's cond_2 of the register
//!   image is at least 2^RANK_T (less 1 %, for float64's own error);
//! - every outcome (passed, proved, UNCERT), and proofs on the
//!   rank-deficient family, occur on both builds (the test fails if a
//!   generator change stops exercising them).
//!
//! `IVISNAV_CERT_CASES` sets the count per family and build (default 600).

use ivisnav_model::cases::{self, CaseFamily};
use ivisnav_model::core_model::{self, CoreParams};
use ivisnav_model::generators::{self, rng};
use ivisnav_model::{quantize, reference};

mod common;
use common::Core;

fn count() -> u64 {
    std::env::var("IVISNAV_CERT_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(600)
}

#[derive(Default, Debug)]
struct Tally {
    runs: u32,
    passed: u32,
    proved: u32,
    uncert: u32,
    rank_deficient_proved: u32,
    rank_deficient_uncert: u32,
    max_cycles: u64,
}

#[test]
fn certificate_outcomes_match_the_model_and_its_claims() {
    let inv_len = ivisnav_model::fpe::programs().expect("schedule")[0].len();
    for (top, n) in [("ivisnav_core", 6usize), ("ivisnav_core_n8", 8)] {
        let params = CoreParams {
            n,
            ..CoreParams::default()
        };
        let mut core = Core::new(top, n, None);
        let mut r = rng(18 + n as u64);
        let mut t = Tally::default();
        for k in 0..4 * count() {
            let (family, g) = match k % 4 {
                0 => {
                    let lc = 6.0 + 3.0 * (k / 4) as f64 / count() as f64;
                    let g = generators::ill_conditioned(&mut r, 10f64.powf(lc));
                    (CaseFamily::IllConditioned, g)
                }
                1 => (CaseFamily::PaperLike, generators::paper_like(&mut r, n)),
                2 => (CaseFamily::WeightSpread, generators::weight_spread(&mut r)),
                _ => (
                    CaseFamily::RankDeficient,
                    generators::random_rank_deficient(&mut r),
                ),
            };
            if g.problem.n() != n {
                continue;
            }
            let Ok(s) = quantize::quantize(&g.problem, n) else {
                continue;
            };
            let want = core_model::run(&params, &s.input);
            if !want.flags.cert {
                continue;
            }
            let (got, cycles) = core.run(&s.input);
            let what = format!("{top} case {k} ({family})");
            assert_eq!(got, want, "{what}: RTL and model differ");
            assert_eq!(
                cycles,
                core_model::latency(&params, &s.input, &want, inv_len),
                "{what}: latency model ({:?}, {} passes)",
                want.flags,
                want.passes
            );
            let outcome = cases::check(&params, family, &s.input, &got, &want)
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            t.runs += 1;
            t.max_cycles = t.max_cycles.max(cycles);
            let cond = || {
                reference::condition(&cases::quantized_problem(&s.input))
                    .map_or(f64::INFINITY, |c| c.raw)
            };
            if got.flags.singular {
                t.proved += 1;
                if family == CaseFamily::RankDeficient {
                    t.rank_deficient_proved += 1;
                }
                // the proof: lambda_min <= 2^-RANK_T A_cc <= 2^-RANK_T lambda_max
                let c = cond();
                assert!(
                    c.is_nan() || c >= 0.99 * (2f64).powi(core_model::RANK_T),
                    "{what}: proved rank deficient at cond {c:.3e}"
                );
            } else if got.flags.uncertified {
                t.uncert += 1;
                if family == CaseFamily::RankDeficient {
                    t.rank_deficient_uncert += 1;
                }
            } else {
                t.passed += 1;
                if family == CaseFamily::RankDeficient {
                    // a pass proves the image's normal matrix nonsingular:
                    // float64 must find the image of full rank
                    let cond = cond();
                    assert!(
                        cond < reference::MAX_COND,
                        "{what}: a rank-deficient image certified (cond {cond:.3e}, {outcome:?})"
                    );
                }
            }
        }
        eprintln!("core_cert: {top}: {t:?}");
        assert!(
            t.passed >= 10 && t.proved >= 10 && t.uncert >= 5 && t.rank_deficient_proved >= 5,
            "{top}: the certificate's outcomes are not all exercised: {t:?}"
        );
        // the longest run at N = 6 (docs/registers.md, "CYCLES and PASSES
        // of a run"): 706, within the paper's 710
        if n == 6 {
            assert!(t.max_cycles <= 706, "{top}: {} cycles", t.max_cycles);
        }
    }
}
