//! The clean runs that end beyond 9e-7 of the core's own (A, b) solution
//! (a study): for each, its family, kappa, passes, and per pass the bit
//! lengths the convergence test reads (Lm, Lp, Lx) and which of its three
//! criteria held on the last one.
//!
//! `cargo run --release -p ivisnav-model --example stop_trace [-- CASES [N]]`
use ivisnav_model::cases;
use ivisnav_model::core_model::{self, CoreFlags, CoreParams};
use nalgebra::{Matrix6, Vector6};

fn main() {
    let (cases_n, p) = cases::study_args(30000);
    for fam in cases::STUDY_FAMILIES {
        for im in cases::study_images(fam, p.n, cases_n) {
            let out = core_model::run(&p, &im.input);
            if out.flags.any() {
                continue;
            }
            let ne = core_model::normal_equations(&p, &im.input);
            let am = Matrix6::from_fn(|i, j| ne.a[i][j] as f64);
            let bv = Vector6::from_fn(|i, _| ne.b[i] as f64);
            let Some(xs) = am.lu().solve(&bv) else {
                continue;
            };
            let x = out.x.map(|b| f64::from(f32::from_bits(b)));
            let e = cases::normwise(&x, &xs);
            if e <= 9e-7 {
                continue;
            }
            println!(
                "{fam} k {} kappa {:.2e} passes {} cert {} error vs own {e:.3e}",
                im.index, im.kappa, out.passes, out.flags.cert
            );
            // replay the refinement pass by pass
            let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
            let (pm, verdict) = core_model::ldl_inverse(&af);
            let Some((q_p, mut pfx)) = core_model::p_fixed(&pm, p.x_fmt()) else {
                continue;
            };
            let mut e_max = core_model::p_e_max(&pm);
            if verdict.singular {
                if let Some(p2) =
                    core_model::newton_inverse(&p, &ne, q_p, &pfx, core_model::p_bound(e_max, q_p))
                {
                    // P' is held to one bit more (run_from_inverse)
                    pfx = p2;
                    e_max += 1;
                }
            }
            if let Some((sums, limit)) = core_model::column_bounds(&p, &ne, q_p, &pfx, e_max) {
                let eta = sums
                    .iter()
                    .map(|&v| v as f64 / limit as f64)
                    .fold(0f64, f64::max);
                println!("  certificate's eta {eta:.3}");
            }
            let mut x = [0i128; 6];
            let mut prev = 0u128;
            for pass in 0..out.passes {
                let one = CoreParams {
                    iters: 1,
                    max_iters: 1,
                    ..p
                };
                let mut fl = CoreFlags::default();
                let x_before = x;
                core_model::refine(&one, &ne, (q_p, &pfx), &mut x, 0, 0, &mut fl);
                let dx: Vec<u128> = (0..6)
                    .map(|j| (x[j] - x_before[j]).unsigned_abs())
                    .collect();
                let m = *dx.iter().max().unwrap_or(&0);
                let xm = x_before.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
                let (lm, lp, lx) = (
                    core_model::bit_len(m),
                    core_model::bit_len(prev),
                    core_model::bit_len(xm),
                );
                let lf = lx.saturating_sub(24).max(2);
                println!(
                    "  pass {pass}: Lm {lm} Lp {lp} Lx {lx}  c1 {} c2 {} c3 {}",
                    lm + 21 <= lx,
                    lm <= 1,
                    2 * lm + 2 <= lp + lf
                );
                prev = m;
            }
        }
    }
}
