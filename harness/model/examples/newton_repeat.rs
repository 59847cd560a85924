//! Repeated Newton steps (a study, not the RTL): after a failed pivot or
//! variance compare, up to K rounds of the Newton step
//! (`core_model::newton_inverse`, each round's P' held to the first
//! round's bound `u + 1`) and the certificate, until one certifies; a
//! failed last round takes the rank proof (SINGULAR, or UNCERT and two
//! passes fewer). Each round is charged STEP + CERT_CYCLES cycles, and the
//! refinement after it gets the passes that keep the longest run of the
//! core before the step's columns read P_fx (one 276-cycle step, 8
//! passes after it, 23 cycles a pass; within 2 cycles of the longest run
//! as built).
//! Per family and decade of kappa: images, clean (no flag and within 1e-6
//! of the register image's float64 solution), failed certificates,
//! ILL_COND or OVERFLOW, no answer, runs with more than one round. With K
//! = 1 and STEP = 276 it reproduces `adaptive_range`'s clean counts of the
//! core before the step's columns read P_fx; K = 1, STEP = 159 is the core
//! as built.
//!
//! `cargo run --release -p ivisnav-model --example newton_repeat [-- CASES
//! [N [ITERS_MAX [K [STEP]]]]]` (default 3000 per family, N = 6, 20, K = 1,
//! STEP = 159).
use ivisnav_model::cases;
use ivisnav_model::core_model::{self, CoreFlags, CoreParams};
use ivisnav_model::reference;

fn main() {
    let arg = |i: usize, d: i64| {
        std::env::args()
            .nth(i)
            .and_then(|s| s.parse::<i64>().ok())
            .unwrap_or(d)
    };
    let (cases_n, p) = cases::study_args(3000);
    let kmax = arg(4, 1) as usize;
    let step = arg(5, 159);
    // the extra cycles of the longest run before the step's columns read
    // P_fx: one step (276) + CERT - 4 (pass 0's MV at once), and 8 passes
    let budget: i64 = 276 + core_model::CERT_CYCLES as i64 - 4 + 8 * 23;
    println!("K = {kmax}, step {step} cycles, budget {budget}");
    for fam in cases::STUDY_FAMILIES {
        let mut t = [[0u32; 6]; 14]; // cases, clean, cert-fail, ill, noanswer, rounds>1
        for im in cases::study_images(fam, p.n, cases_n) {
            let d = im.decade();
            t[d][0] += 1;
            let ne = core_model::normal_equations(&p, &im.input);
            let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
            let (pm, verdict) = core_model::ldl_inverse(&af);
            let mut flags = CoreFlags::default();
            if verdict.nonpositive {
                t[d][4] += 1;
                continue;
            }
            let Some((q_p, mut pfx)) = core_model::p_fixed(&pm, p.x_fmt()) else {
                t[d][4] += 1;
                continue;
            };
            let mut limit = p.max_iters;
            if verdict.singular {
                flags.cert = true;
                let e0 = core_model::p_e_max(&pm);
                let u0 = core_model::p_bound(e0, q_p);
                let mut ok = false;
                let mut rounds = 0;
                for _ in 0..kmax {
                    rounds += 1;
                    // an unusable step keeps P (P~ in the first round, whose
                    // bound is u0), and the round's certificate is on it
                    let e_max = match core_model::newton_inverse(&p, &ne, q_p, &pfx, u0) {
                        Some(p2) => {
                            pfx = p2;
                            e0 + 1
                        }
                        None if rounds == 1 => e0,
                        None => e0 + 1,
                    };
                    if core_model::certified(&p, &ne, q_p, &pfx, e_max) {
                        ok = true;
                        break;
                    }
                }
                if rounds > 1 {
                    t[d][5] += 1;
                }
                let extra = rounds as i64 * (step + core_model::CERT_CYCLES as i64) - 4;
                let l = ((budget - extra) / 23).max(0) as usize;
                limit = l.max(p.iters);
                if !ok {
                    t[d][2] += 1;
                    if core_model::rank_deficient(&p, &ne, &pm, &pfx) {
                        t[d][4] += 1;
                        continue;
                    }
                    flags.uncertified = true;
                    limit = limit.saturating_sub(2).max(p.iters);
                }
            }
            let lp = CoreParams {
                max_iters: limit,
                ..p
            };
            let mut x = [0i128; 6];
            core_model::refine(&lp, &ne, (q_p, &pfx), &mut x, 0, 0, &mut flags);
            if flags.ill_conditioned || flags.overflow {
                t[d][3] += 1;
            }
            if flags.any() {
                continue;
            }
            let out_x = x.map(|v| ivisnav_model::fixed::fix_to_f32(v, p.x_fmt()).0);
            let xf = out_x.map(|b| f64::from(f32::from_bits(b)));
            if let Ok(rq) = reference::solve(&im.image) {
                if cases::normwise(&xf, &rq.x) <= 1e-6 {
                    t[d][1] += 1;
                }
            }
        }
        println!("{fam}: decade cases clean certfail ill noanswer multi-round");
        for (d, e) in t.iter().enumerate() {
            if e[0] > 0 {
                println!("  1e{d} {:?}", e);
            }
        }
    }
}
