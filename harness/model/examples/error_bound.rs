//! An a-posteriori bound on a certified run's distance from the register
//! image's solution (a study, not the RTL): with `eta` the certificate's
//! bound on `|I - P A_img|_1` (`core_model::column_bounds`, P the inverse
//! the run refined with: P' after a usable Newton step) and `delta` LSB
//! of A per entry between A and `A_img` (`cert_k`'s delta, b's the same),
//! `|A_img^-1|_1 <= |P|_1 / (1 - eta)`, so the solution x_A of the core's
//! own (A, b) is within `|P|_1 / (1 - eta) 6 delta 2^-F (|x|_1 + 1)` of the
//! image's in the 1-norm, and the normwise (max-norm) error within 6 times
//! that relative to `|x|_1`. Per family and decade: clean runs with CERT,
//! those whose bound is above 1e-6 (a flag would take them), the largest
//! actual error of a clean CERT run against the image, and how many clean
//! CERT runs are beyond 1e-6 in fact, with and without a bound above
//! 1e-6 (the second count must be 0 for the bound to hold).
//!
//! `cargo run --release -p ivisnav-model --example error_bound [-- CASES
//! [N]]` (default 3000 per family, N = 6).
use ivisnav_model::cases;
use ivisnav_model::core_model;
use ivisnav_model::reference;
use ivisnav_model::tri::tri_index;

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    println!("N = {}", p.n);
    for fam in cases::STUDY_FAMILIES {
        let mut t = [[0u32; 4]; 14];
        let mut worst = [0f64; 14];
        let mut worst_bound = [0f64; 14];
        for im in cases::study_images(fam, p.n, cases_n) {
            let d = im.decade();
            let out = core_model::run(&p, &im.input);
            if out.flags.any() || !out.flags.cert {
                continue;
            }
            let Ok(rq) = reference::solve(&im.image) else {
                continue;
            };
            let ne = core_model::normal_equations(&p, &im.input);
            let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
            let (pm, _) = core_model::ldl_inverse(&af);
            let Some((q_p, mut pfx)) = core_model::p_fixed(&pm, p.x_fmt()) else {
                continue;
            };
            let mut e_max = core_model::p_e_max(&pm);
            if let Some(p2) =
                core_model::newton_inverse(&p, &ne, q_p, &pfx, core_model::p_bound(e_max, q_p))
            {
                pfx = p2;
                e_max += 1;
            }
            let Some((sums, limit)) = core_model::column_bounds(&p, &ne, q_p, &pfx, e_max) else {
                continue;
            };
            let eta = sums
                .iter()
                .map(|&v| v as f64 / limit as f64)
                .fold(0f64, f64::max);
            let f_a = ne.fmt(&p).frac;
            let p1 = (0..6)
                .map(|c| {
                    (0..6)
                        .map(|j| (pfx[tri_index(j.min(c), j.max(c))] as f64).abs())
                        .sum::<f64>()
                })
                .fold(0f64, f64::max)
                * 2f64.powi(-8 * q_p);
            let delta = core_model::cert_k(&p, ne.shift) as f64 / 36.0;
            let x = out.x.map(|b| f64::from(f32::from_bits(b)));
            let x1: f64 = x.iter().map(|v| v.abs()).sum();
            let xi = x.iter().fold(0f64, |m, v| m.max(v.abs()));
            let abs1 = p1 / (1.0 - eta) * 6.0 * delta * 2f64.powi(-f_a) * (x1 + 1.0);
            let bound = abs1 / xi;
            let e = cases::normwise(&x, &rq.x);
            t[d][0] += 1;
            t[d][1] += u32::from(bound > 1e-6);
            t[d][2] += u32::from(e > 1e-6 && bound > 1e-6);
            t[d][3] += u32::from(e > 1e-6 && bound <= 1e-6);
            worst[d] = worst[d].max(e);
            worst_bound[d] = worst_bound[d].max(bound);
        }
        println!("{fam}: decade [clean with CERT, bound > 1e-6, error > 1e-6 with the bound > 1e-6, error > 1e-6 with the bound <= 1e-6]  worst error  worst bound");
        for (d, e) in t.iter().enumerate() {
            if e[0] > 0 {
                println!("  1e{d} {e:?} {:.2e} {:.2e}", worst[d], worst_bound[d]);
            }
        }
    }
}
