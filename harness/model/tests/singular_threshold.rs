//! The shipped relative pivot threshold, 2^-19, and the adaptive
//! refinement (docs/numerics.md, "The core"), held to what their analysis
//! and the sweeps (`cargo run --release -p ivisnav-model --example
//! rank_escape`, `--example adaptive_range`) promise, on the bit-true
//! model:
//! - every rank-deficient problem raises a flag (SINGULAR, a breakdown,
//!   or UNCERT);
//! - every ill-conditioned problem with kappa = cond(A') < 1e6 (the
//!   register image's) is solved, with no flag, within the error bound;
//! - between 1e6 and 2^26 either outcome, an unflagged one within the
//!   bound (`cases::check`);
//! - every one with kappa > 2^26 (kappa 2^-24 > 4) raises a flag, unless
//!   the certificate proved its inverse contractive (CERT, no flag).
//!
//! `PROPTEST_CASES` is not used; `IVISNAV_THRESHOLD_CASES` raises the count
//! (default 3000 per family).

use ivisnav_model::cases::{self, CaseFamily, Outcome};
use ivisnav_model::core_model::{self, CoreParams};
use ivisnav_model::{quantize, reference};

fn count() -> u64 {
    std::env::var("IVISNAV_THRESHOLD_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3000)
}

fn params_for(rows: usize) -> CoreParams {
    CoreParams {
        n: if rows > 6 { 8 } else { 6 },
        ..CoreParams::default()
    }
}

#[test]
fn rank_deficient_problems_are_all_flagged() {
    let mut flagged = 0;
    for k in 0..count() {
        let g = cases::generate(cases::case_seed(21, k), CaseFamily::RankDeficient, 8);
        let params = params_for(g.problem.h.nrows());
        let Ok(s) = quantize::quantize(&g.problem, params.n) else {
            continue;
        };
        let out = core_model::run(&params, &s.input);
        match cases::check(&params, CaseFamily::RankDeficient, &s.input, &out, &out) {
            Ok(Outcome::QuantizedFullRank) => {}
            Ok(_) => flagged += 1,
            Err(e) => panic!("rank-deficient case {k}: {e}"),
        }
    }
    eprintln!("singular_threshold: {flagged} rank-deficient problems, all flagged");
    assert!(flagged > 0);
}

#[test]
fn kappa_below_1e6_is_solved_and_above_2_26_is_flagged() {
    let (mut solved, mut flagged, mut between, mut certified) = (0, 0, 0, 0);
    for k in 0..count() {
        let g = cases::generate(cases::case_seed(22, k), CaseFamily::IllConditioned, 8);
        let params = params_for(g.problem.h.nrows());
        let Ok(s) = quantize::quantize(&g.problem, params.n) else {
            continue;
        };
        let Ok(c) = reference::condition(&cases::quantized_problem(&s.input)) else {
            continue;
        };
        let out = core_model::run(&params, &s.input);
        let res = cases::check(&params, CaseFamily::IllConditioned, &s.input, &out, &out);
        let res = res.unwrap_or_else(|e| panic!("case {k} (kappa {:.3e}): {e}", c.raw));
        if c.raw < 1e6 {
            assert!(
                matches!(res, Outcome::Solved { .. }),
                "case {k}: kappa {:.3e} < 1e6 gave {res:?}",
                c.raw
            );
            solved += 1;
        } else if c.raw > 2f64.powi(26) {
            // no binary32 inverse is assured to contract there: a run
            // with no flag is one whose inverse the certificate proved
            // contractive (|I - P~ A|_1 < 1), so its refinement converges
            let flag = matches!(
                res,
                Outcome::Singular
                    | Outcome::Breakdown
                    | Outcome::IllConditioned
                    | Outcome::Overflow
                    | Outcome::Uncertified
            );
            assert!(
                flag || out.flags.cert,
                "case {k}: kappa {:.3e} > 2^26 gave {res:?} without the certificate",
                c.raw
            );
            if flag {
                flagged += 1;
            } else {
                certified += 1;
            }
        } else {
            between += 1;
        }
    }
    eprintln!(
        "singular_threshold: kappa < 1e6: {solved} solved; 1e6..2^26: {between} (either); > 2^26: {flagged} flagged, {certified} certified and solved"
    );
    assert!(solved > 0 && flagged > 0);
}
