//! Boosted pivots for the breakdowns, with the Newton step (a study, not
//! the RTL): every image the shipped core leaves without an answer because
//! binary32's factorization broke down (UNCERT without CERT) is factored
//! again with each pivot not above +0 replaced by its threshold `t_k = a0_kk
//! 2^-19` (the built screen's; `core_model::ldl_factors_boosted`, a
//! modified Cholesky), and
//! then taken through the shipped core's path for a failed compare: the
//! Newton step, the certificate, and after a failed certificate the rank
//! proof (SINGULAR) or UNCERT and the refinement. Per family it counts the
//! breakdowns and what the boosted run makes of them: a zero diagonal
//! (t_k = 0, nothing to boost with), P still not finite, certified (then
//! refined: clean within 1e-6 of the register image's float64 solution, or
//! flagged), proved rank deficient, or UNCERT. On the rank-deficient family
//! a certified run would be an unsound certificate (none may be), and
//! every proof is checked against float64's cond_2 of the image (a proof
//! below 2^33 would be unsound: `proved_below_2_33`).
//!
//! `cargo run --release -p ivisnav-model --example boost_study [-- CASES [N]]`
//! (default 3000 per family, N = 6).

use ivisnav_model::cases::{self, CaseFamily};
use ivisnav_model::core_model::{self, CoreParams};
use ivisnav_model::fpe;
use ivisnav_model::reference;

#[derive(Default, Debug)]
struct Tally {
    images: u32,
    breakdowns: u32,
    zero_diagonal: u32,
    not_finite: u32,
    certified: u32,
    clean: u32,
    proved: u32,
    proved_below_2_33: u32,
    uncert: u32,
}

/// The boosted run of one breakdown image, through the shipped core's
/// path after a failed compare (`core_model::run_from_inverse` with the
/// boosted inverse and a failed-compare verdict); updates `t`.
fn boosted(p: &CoreParams, inp: &core_model::CoreInput, t: &mut Tally) {
    let ne = core_model::normal_equations(p, inp);
    let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
    let Some((f, _)) = core_model::ldl_factors_boosted(&af, fpe::PIVOT_REL) else {
        t.zero_diagonal += 1;
        return;
    };
    let (pm, _) = core_model::inverse_from_factors(&f);
    // a boosted pivot fails its compare (it equals its threshold), so the
    // run takes the Newton step and the certificate
    let verdict = core_model::Verdict {
        singular: true,
        nonpositive: false,
    };
    let (out, _) = core_model::run_from_inverse(p, &ne, &pm, verdict);
    let image = cases::quantized_problem(inp);
    let f = out.flags;
    if f.breakdown() {
        t.not_finite += 1;
    } else if f.singular {
        t.proved += 1;
        // the proof says cond_2(A_img) >= 2^RANK_T: float64 must agree
        let c = reference::condition(&image).map_or(f64::INFINITY, |c| c.raw);
        if c < 0.99 * 2f64.powi(core_model::RANK_T) {
            t.proved_below_2_33 += 1;
        }
    } else if f.uncertified {
        t.uncert += 1;
    } else {
        t.certified += 1;
        let x = out.x.map(|b| f64::from(f32::from_bits(b)));
        if let (false, Ok(r)) = (f.any(), reference::solve(&image)) {
            let den = r.x.amax();
            let num = (0..6).fold(0f64, |m, j| m.max((x[j] - r.x[j]).abs()));
            if den > 0.0 && num / den <= 1e-6 {
                t.clean += 1;
            }
        }
    }
}

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    println!("N = {}, {} draws per family", p.n, cases_n);
    let families = cases::STUDY_FAMILIES
        .iter()
        .copied()
        .chain([CaseFamily::RankDeficient]);
    for fam in families {
        let mut t = Tally::default();
        for im in cases::study_images(fam, p.n, cases_n) {
            t.images += 1;
            let out = core_model::run(&p, &im.input);
            if !out.flags.breakdown() {
                continue;
            }
            t.breakdowns += 1;
            boosted(&p, &im.input, &mut t);
        }
        println!("{fam}: {t:?}");
    }
}
