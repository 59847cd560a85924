//! The core's rank test, the inverse's certificate (CERT; docs/numerics.md,
//! "The core", step 4b), on the bit-true model: the shipped test
//! (`core_model::certified`, the 1-norm bound of `|I - P~ A_img|_1`)
//! beside the Frobenius norm `|I - P A|_F` it was first studied with (A
//! the core's own fixed-point normal matrix and P its binary32 inverse as
//! the refinement uses it, `P_fx`, the product formed exactly as the MAC
//! array would).
//!
//! Why it is sound: when `|I - P A| < 1`, `P A = I - (I - P A)` is
//! invertible, so A is; and for a singular A every P gives
//! `|I - P A|_2 >= 1` (`P A` is singular, so `I - P A` has the eigenvalue
//! 1). So a test "SINGULAR unless `|I - P A|_F < 1`" can never pass a
//! singular A, whatever binary32 did, and it does not depend on a
//! threshold. It is also what classical refinement needs to converge
//! (its error shrinks by `I - P A` each pass).
//!
//! Printed per family and decade of kappa = cond(A') of the register image
//! (the ill-conditioned, paper-like and weight-spread families, N = 6):
//! the cases, the shipped core's outcome (solved / ILL_COND or UNCERT / no answer: SINGULAR or a breakdown),
//! how many took the certificate step and passed it, and how many have
//! `|I - P A|_F` below 1, 1/2 and 1/4 (with P from a factorization whose
//! pivot threshold is lowered to 2^-40, so that the binary32
//! factorization runs wherever its pivots stay positive); then the
//! rank-deficient family (N = 6 and 8 builds): how many runs took the
//! certificate step, how many passed it (the soundness check: 0 on images
//! that float64 finds rank deficient), and how many left no flag without
//! it; and the smallest S = 8 q_P + A_FRAC of a certified run; and on how
//! many rank-deficient runs the Newton step's P' was used
//! (`core_model::run_steps`), and how many of them left no flag (0).
//!
//! `cargo run --release -p ivisnav-model --example inverse_certificate [-- CASES [RANKDEF]]`
//! (defaults 3000 per family and 30000 rank-deficient).
use ivisnav_model::cases::{self, CaseFamily};
use ivisnav_model::core_model::{self, CoreInput, CoreParams};
use ivisnav_model::quantize;
use ivisnav_model::reference;

/// `|I - P A|_F` of the core's fixed-point A and `P_fx` (as a real
/// number: the 36 entries are exact integers, converted to f64 for the
/// norm), or None when binary32's factorization fails (a pivot not above
/// 2^-40 a_kk) or P is not finite.
#[allow(clippy::needless_range_loop)] // (i, j, l) index P, A and I alike
fn certificate(p: &CoreParams, inp: &CoreInput) -> Option<f64> {
    let ne = core_model::normal_equations(p, inp);
    let a = ne.a;
    let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
    let f = core_model::ldl_factors(&af, (2f32).powi(-40).to_bits());
    if f.verdict.singular {
        return None;
    }
    let (pm, sing) = core_model::inverse_from_factors(&f);
    if sing.singular {
        return None;
    }
    let (q_p, pfx) = core_model::p_fixed(&pm, p.x_fmt())?;
    // P = P_fx 2^(-8 q_P), A = A_raw 2^-(A_FRAC + s): (P A) 2^(8 q_P +
    // A_FRAC + s) is an exact integer, and so is I at that scale
    let shift = 8 * q_p + ne.fmt(p).frac;
    if !(0..=120).contains(&shift) {
        return None;
    }
    let one = 1i128 << shift;
    let mut sum = 0.0f64;
    for i in 0..6 {
        for j in 0..6 {
            let mut pa = 0i128;
            for l in 0..6 {
                pa += pfx[core_model::tri_index(i, l)] * a[l][j];
            }
            let r = if i == j { one - pa } else { -pa };
            let v = r as f64 / one as f64;
            sum += v * v;
        }
    }
    Some(sum.sqrt())
}

#[derive(Default, Clone, Copy)]
struct Decade {
    cases: u32,
    solved: u32,
    ill: u32,
    singular: u32,
    cert: u32,
    certified: u32,
    failed: u32,
    below1: u32,
    below_half: u32,
    below_quarter: u32,
}

/// S = 8 q_P + A_FRAC + s of the core's P (None when P is not finite).
fn s_of(p: &CoreParams, inp: &CoreInput) -> Option<i32> {
    let ne = core_model::normal_equations(p, inp);
    let (pm, _) = core_model::ldl_inverse(&core_model::a_binary32(&ne.a_eng, p.a_fmt()));
    let (q_p, _) = core_model::p_fixed(&pm, p.x_fmt())?;
    Some(8 * q_p + ne.fmt(p).frac)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let per_family: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(3000);
    let rankdef: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(30000);
    let p = CoreParams::default();
    let mut min_s = i32::MAX;
    for fam in [
        CaseFamily::IllConditioned,
        CaseFamily::PaperLike,
        CaseFamily::WeightSpread,
    ] {
        let mut t = [Decade::default(); 14];
        for k in 0..per_family {
            let g = cases::generate(cases::case_seed(31, k), fam, 6);
            let Ok(s) = quantize::quantize(&g.problem, 6) else {
                continue;
            };
            let qp = cases::quantized_problem(&s.input);
            let kappa = reference::condition(&qp).map_or(f64::INFINITY, |c| c.raw);
            let d = if kappa.is_finite() {
                (kappa.log10().floor() as i64).clamp(0, 13) as usize
            } else {
                13
            };
            let e = &mut t[d];
            e.cases += 1;
            let out = core_model::run(&p, &s.input);
            if out.flags.no_answer() {
                e.singular += 1;
            } else if out.flags.ill_conditioned || out.flags.overflow || out.flags.uncertified {
                e.ill += 1;
            } else {
                e.solved += 1;
            }
            e.cert += u32::from(out.flags.cert);
            if out.flags.cert && !out.flags.singular && !out.flags.uncertified {
                e.certified += 1;
                if let Some(sv) = s_of(&p, &s.input) {
                    min_s = min_s.min(sv);
                }
            }
            match certificate(&p, &s.input) {
                None => e.failed += 1,
                Some(r) => {
                    e.below1 += u32::from(r < 1.0);
                    e.below_half += u32::from(r < 0.5);
                    e.below_quarter += u32::from(r < 0.25);
                }
            }
        }
        println!("{fam}: kappa  cases  solved/flagged/no_answer  CERT run/passed  binary32 fails  |I-PA|_F < 1  < 1/2  < 1/4");
        for (d, e) in t.iter().enumerate() {
            if e.cases == 0 {
                continue;
            }
            println!(
                "  1e{d:<3} {:>6} {:>10}/{}/{} {:>10}/{} {:>15} {:>14} {:>6} {:>6}",
                e.cases,
                e.solved,
                e.ill,
                e.singular,
                e.cert,
                e.certified,
                e.failed,
                e.below1,
                e.below_half,
                e.below_quarter,
            );
        }
    }
    println!("smallest S of a certified run: {min_s}");
    // soundness: rank-deficient images
    let p8 = CoreParams {
        n: 8,
        ..CoreParams::default()
    };
    let (mut total, mut cert, mut passed, mut passed_deficient, mut unflagged) =
        (0u64, 0u64, 0u64, 0u64, 0u64);
    // failed certificates: proved rank deficient (SINGULAR), or UNCERT
    let (mut proved, mut uncert) = (0u64, 0u64);
    // runs whose Newton step was usable (P' used), and how many of them
    // left no flag (the soundness check: 0)
    let (mut stepped, mut stepped_clean, mut stepped_sing) = (0u64, 0u64, 0u64);
    for k in 0..rankdef {
        let g = cases::generate(cases::case_seed(21, k), CaseFamily::RankDeficient, 8);
        let pp = if g.problem.h.nrows() > 6 { p8 } else { p };
        let Ok(s) = quantize::quantize(&g.problem, pp.n) else {
            continue;
        };
        total += 1;
        let (out, used) = core_model::run_steps(&pp, &s.input, core_model::PIVOT_REL);
        stepped += u64::from(used);
        stepped_clean += u64::from(used && !out.flags.any());
        stepped_sing += u64::from(used && out.flags.singular);
        if out.flags.cert {
            cert += 1;
            if out.flags.singular {
                proved += 1;
            } else if out.flags.uncertified {
                uncert += 1;
            } else {
                passed += 1;
                let c = reference::condition(&cases::quantized_problem(&s.input))
                    .map_or(f64::INFINITY, |c| c.raw);
                passed_deficient += u64::from(c.is_nan() || c >= reference::MAX_COND);
            }
        } else if !out.flags.any() {
            unflagged += 1;
        }
    }
    println!(
        "rank_deficient: {total} images, CERT on {cert}, passed {passed} (of them rank deficient in float64: {passed_deficient}), failed and proved rank deficient (SINGULAR) {proved}, failed and UNCERT {uncert}, no flag without CERT: {unflagged}"
    );
    println!("  the Newton step's P' used on {stepped} runs: {stepped_sing} of them SINGULAR (the rank proof with P'), {stepped_clean} left no flag");
}
