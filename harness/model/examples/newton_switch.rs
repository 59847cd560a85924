//! A switch to the Newton step for runs whose compares passed (a study,
//! not the RTL): a run with no failed pivot or variance compare refines
//! with binary32's P~ for at most KN passes; when it has not converged by
//! then, or a step is refused, it takes the Newton step and the
//! certificate as a failed compare does (`core_model::run_from_inverse`'s
//! path: P', CERT, the rank proof), and refines again from x = 0 with the
//! passes left of the built CERT run's limit (`13 - passes used`, at
//! least ITERS), so that it is no longer than the longest run built.
//! With KN = ITERS_MAX only a refused step switches, and only one early
//! enough that ITERS passes are left after the step (`used + 1 + ITERS <=
//! 13`).
//! Per family and decade of kappa: images, clean as built, clean with the
//! switch (no flag, within 1e-6 of the register image's float64 solution),
//! runs switched.
//!
//! `cargo run --release -p ivisnav-model --example newton_switch [-- CASES
//! [N [ITERS_MAX [KN]]]]` (default 3000 per family, N = 6, 20, KN = 6).
use ivisnav_model::cases;
use ivisnav_model::core_model::{self, CoreFlags, CoreParams};
use ivisnav_model::reference;

/// No flag, and x (binary32 words) within 1e-6 of the register image's
/// float64 solution.
fn clean(x: &[u32; 6], flags: &CoreFlags, image: &ivisnav_model::sensor::Problem) -> bool {
    if flags.any() {
        return false;
    }
    let xf = x.map(|b| f64::from(f32::from_bits(b)));
    reference::solve(image).is_ok_and(|rq| cases::normwise(&xf, &rq.x) <= 1e-6)
}

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    let kn = cases::study_arg(4, 6);
    let nmax = p.max_iters.saturating_sub(core_model::NEWTON_PASSES);
    println!("N = {}, KN = {kn}, limit after the Newton step {nmax}", p.n);
    for fam in cases::STUDY_FAMILIES {
        let mut t = [[0u32; 4]; 14];
        for im in cases::study_images(fam, p.n, cases_n) {
            let d = im.decade();
            t[d][0] += 1;
            let built = core_model::run(&p, &im.input);
            let built_clean = clean(&built.x, &built.flags, &im.image);
            t[d][1] += u32::from(built_clean);
            let ne = core_model::normal_equations(&p, &im.input);
            let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
            let (pm, verdict) = core_model::ldl_inverse(&af);
            if verdict.nonpositive || verdict.singular {
                t[d][2] += u32::from(built_clean);
                continue;
            }
            let Some((q_p, pfx)) = core_model::p_fixed(&pm, p.x_fmt()) else {
                continue;
            };
            let mut flags = CoreFlags::default();
            let mut x = [0i128; 6];
            let first = CoreParams { max_iters: kn, ..p };
            let used = core_model::refine(&first, &ne, (q_p, &pfx), &mut x, 0, 0, &mut flags);
            let refused = used < kn;
            // (KN = ITERS_MAX: only a refused step switches, and only one
            // early enough that ITERS passes are left after the step)
            let late = kn >= p.max_iters && (!refused || used + 1 + p.iters > nmax);
            if !flags.ill_conditioned || late {
                let xo = x.map(|v| ivisnav_model::fixed::fix_to_f32(v, p.x_fmt()).0);
                t[d][2] += u32::from(clean(&xo, &flags, &im.image));
                continue;
            }
            // the switch: the Newton step, the certificate, the rank proof
            t[d][3] += 1;
            let left = nmax
                .saturating_sub(used + usize::from(refused))
                .max(p.iters);
            let verdict = core_model::Verdict {
                singular: true,
                nonpositive: false,
            };
            let lp = CoreParams {
                max_iters: left + core_model::NEWTON_PASSES,
                ..p
            };
            let (out, _) = core_model::run_from_inverse(&lp, &ne, &pm, verdict);
            let ok = clean(&out.x, &out.flags, &im.image);
            t[d][2] += u32::from(ok);
        }
        println!("{fam}: decade [cases, clean as built, clean with the switch, switched]");
        for (d, e) in t.iter().enumerate() {
            if e[0] > 0 {
                println!("  1e{d} {e:?}");
            }
        }
    }
}
