//! A sound rank test for the core, studied on the bit-true model (issue 18,
//! not built): `|I - P A|_F < 1`, with A the core's own fixed-point normal
//! matrix and P its binary32 inverse as the refinement uses it (`P_fx`),
//! the product formed exactly as the MAC array would.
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
//! the cases, the core's outcome today (solved / ILL_COND / SINGULAR), and
//! how many have `|I - P A|_F` below 1, 1/2 and 1/4 (with P from a
//! factorization whose pivot threshold is lowered to 2^-40, so that the
//! binary32 factorization runs wherever its pivots stay positive); then the
//! rank-deficient family (N = 6 and 8 builds): how many would pass the
//! certificate (the soundness check: it must be 0).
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
    let (a, _) = core_model::normal_equations(p, inp);
    let af = core_model::a_binary32(&a, p.a_fmt());
    let f = core_model::ldl_factors(&af, (2f32).powi(-40).to_bits());
    if f.verdict.singular {
        return None;
    }
    let (pm, sing) = core_model::inverse_from_factors(&f);
    if sing.singular {
        return None;
    }
    let (q_p, pfx) = core_model::p_fixed(&pm, p.x_fmt())?;
    // P = P_fx 2^(-8 q_P), A = A_raw 2^-A_FRAC: (P A) 2^(8 q_P + A_FRAC) is
    // an exact integer, and so is I at that scale
    let shift = 8 * q_p + p.a_fmt().frac;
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
    failed: u32,
    below1: u32,
    below_half: u32,
    below_quarter: u32,
    /// SINGULAR today, but certified (|I - P A|_F < 1).
    singular_certified: u32,
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let per_family: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(3000);
    let rankdef: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(30000);
    let p = CoreParams::default();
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
            if out.flags.singular {
                e.singular += 1;
            } else if out.flags.ill_conditioned || out.flags.overflow {
                e.ill += 1;
            } else {
                e.solved += 1;
            }
            match certificate(&p, &s.input) {
                None => e.failed += 1,
                Some(r) => {
                    e.below1 += u32::from(r < 1.0);
                    e.below_half += u32::from(r < 0.5);
                    e.below_quarter += u32::from(r < 0.25);
                    e.singular_certified += u32::from(out.flags.singular && r < 1.0);
                }
            }
        }
        println!("{fam}: kappa  cases  solved/ILL_COND/SINGULAR today  binary32 fails  |I-PA|_F < 1  < 1/2  < 1/4  SINGULAR today but < 1");
        for (d, e) in t.iter().enumerate() {
            if e.cases == 0 {
                continue;
            }
            println!(
                "  1e{d:<3} {:>6} {:>10}/{}/{} {:>15} {:>14} {:>6} {:>6} {:>8}",
                e.cases,
                e.solved,
                e.ill,
                e.singular,
                e.failed,
                e.below1,
                e.below_half,
                e.below_quarter,
                e.singular_certified
            );
        }
    }
    // soundness: rank-deficient images
    let p8 = CoreParams {
        n: 8,
        ..CoreParams::default()
    };
    let (mut total, mut certified, mut failed) = (0u64, 0u64, 0u64);
    let mut min_r = f64::INFINITY;
    for k in 0..rankdef {
        let g = cases::generate(cases::case_seed(21, k), CaseFamily::RankDeficient, 8);
        let pp = if g.problem.h.nrows() > 6 { p8 } else { p };
        let Ok(s) = quantize::quantize(&g.problem, pp.n) else {
            continue;
        };
        total += 1;
        match certificate(&pp, &s.input) {
            None => failed += 1,
            Some(r) => {
                min_r = min_r.min(r);
                certified += u64::from(r < 1.0);
            }
        }
    }
    println!(
        "rank_deficient: {total} images, binary32 fails on {failed}, certified (|I-PA|_F < 1): {certified}, smallest |I-PA|_F of the others: {min_r:.3e}"
    );
}
