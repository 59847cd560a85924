//! Boosted pivots for the breakdowns, with the Newton step (a study, not
//! the RTL): every image the shipped core leaves without an answer because
//! binary32's factorization broke down (UNCERT without CERT) is factored
//! again with each pivot not above +0 replaced by its threshold `t_k = a0_kk
//! 2^-21` (`core_model::ldl_factors_boosted`, a modified Cholesky), and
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
use ivisnav_model::core_model::{self, CoreFlags, CoreParams};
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

/// The boosted run of one breakdown image; updates `t`.
fn boosted(p: &CoreParams, inp: &core_model::CoreInput, t: &mut Tally) {
    let ne = core_model::normal_equations(p, inp);
    let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
    let Some((f, _)) = core_model::ldl_factors_boosted(&af, fpe::PIVOT_REL) else {
        t.zero_diagonal += 1;
        return;
    };
    let (pm, _) = core_model::inverse_from_factors(&f);
    let Some((q_p, mut pfx)) = core_model::p_fixed(&pm, p.x_fmt()) else {
        t.not_finite += 1;
        return;
    };
    let mut e_max = core_model::p_e_max(&pm);
    if let Some(p2) = core_model::newton_inverse(p, &ne, q_p, &pfx, core_model::p_bound(e_max, q_p))
    {
        (pfx, e_max) = (p2, e_max + 1);
    }
    if core_model::certified(p, &ne, q_p, &pfx, e_max) {
        t.certified += 1;
        let mut flags = CoreFlags {
            cert: true,
            ..CoreFlags::default()
        };
        let limits = CoreParams {
            max_iters: core_model::pass_limit(p, &flags),
            ..*p
        };
        let mut x = [0i128; 6];
        core_model::refine(&limits, &ne, (q_p, &pfx), &mut x, 0, 0, &mut flags);
        let xo: Vec<f64> = x
            .iter()
            .map(|&v| {
                f64::from(f32::from_bits(
                    ivisnav_model::fixed::fix_to_f32(v, p.x_fmt()).0,
                ))
            })
            .collect();
        let image = cases::quantized_problem(inp);
        if let (false, Ok(r)) = (flags.any(), reference::solve(&image)) {
            let den = r.x.amax();
            let num = (0..6).fold(0f64, |m, j| m.max((xo[j] - r.x[j]).abs()));
            if den > 0.0 && num / den <= 1e-6 {
                t.clean += 1;
            }
        }
    } else if core_model::rank_deficient(p, &ne, &pm, &pfx) {
        t.proved += 1;
        // the proof says cond_2(A_img) >= 2^RANK_T: float64 must agree
        let c =
            reference::condition(&cases::quantized_problem(inp)).map_or(f64::INFINITY, |c| c.raw);
        if c < 0.99 * 2f64.powi(core_model::RANK_T) {
            t.proved_below_2_33 += 1;
        }
    } else {
        t.uncert += 1;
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
