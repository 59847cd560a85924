//! A second binary32 factorization on the first one's congruence (a study,
//! not the RTL; after S. M. Rump's inversion of extremely ill-conditioned
//! matrices, where the product of an approximate inverse and A, formed
//! accurately, is inverted again in working precision).
//!
//! For the runs whose pivot or variance compare failed: the engine's own
//! `M = L^-1` (`core_model::ldl_factors`, binary32, unit lower
//! triangular), `B = M A M^T` (about D, the pivots: float64 here, exact
//! on the MAC array), `Q` = the engine's LDL^T inverse of B in binary32
//! (`core_model::ldl_inverse`, the same order and screen), and the inverse
//! `X = M^T Q M`. Then `I - X A = M^T (I - Q B) M^-T`, so `|I - Q B|_1 <
//! 1` certifies B, hence A, nonsingular (M is unit triangular), and a
//! refinement with X contracts the error `M^-T e` by `|I - Q B|_1` a
//! pass. `MODE=pap` forms `P~ A P~` instead of B and refines with `P~ Q
//! P~`: no gain, since `P~ A P~` is about `A^-1`, as ill-conditioned as A.
//!
//! Per family and decade: images, runs with a failed compare and a finite
//! P~, clean as built among them, Q finite, `|I - Q B|_1 < 1` (float64,
//! no margins: an upper count), and those whose refinement `x += M^T (Q (M
//! r))` (r exact as RES forms it, the products in float64, dx rounded to
//! the x format) is within 1e-6 of the register image's float64 solution
//! after 2, 3 and 4 passes, and after 4 passes within 1e-6 of the core's
//! own fixed-point normal equations' solution (what any refinement on the
//! core's A converges to); then the largest `|I - Q B|_1` certified.
//!
//! `cargo run --release -p ivisnav-model --example two_level_inverse [--
//! CASES [N]]` (default 3000 per family, N = 6).
use ivisnav_model::cases;
use ivisnav_model::core_model;
use ivisnav_model::reference;
use ivisnav_model::tri::tri_index;
use nalgebra::{Matrix6, Vector6};

fn sym(p: &[u32; 21]) -> Matrix6<f64> {
    Matrix6::from_fn(|i, j| f64::from(f32::from_bits(p[tri_index(i.min(j), i.max(j))])))
}

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    let xfmt = p.x_fmt();
    let pap = std::env::var("MODE").is_ok_and(|v| v == "pap");
    println!(
        "N = {}, {}",
        p.n,
        if pap { "P~ A P~" } else { "B = M A M^T" }
    );
    for fam in cases::STUDY_FAMILIES {
        let mut t = [[0u32; 9]; 14];
        let mut worst = [0f64; 14];
        for im in cases::study_images(fam, p.n, cases_n) {
            let d = im.decade();
            t[d][0] += 1;
            let ne = core_model::normal_equations(&p, &im.input);
            let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
            let (pm, verdict) = core_model::ldl_inverse(&af);
            if verdict.nonpositive || !verdict.singular || core_model::p_e_max(&pm) == 0xFF {
                continue;
            }
            t[d][1] += 1;
            let built = core_model::run(&p, &im.input);
            let Ok(rq) = reference::solve(&im.image) else {
                continue;
            };
            let bx = built.x.map(|b| f64::from(f32::from_bits(b)));
            t[d][2] += u32::from(!built.flags.any() && cases::normwise(&bx, &rq.x) <= 1e-6);
            let afrac = ne.fmt(&p).frac;
            let a = Matrix6::from_fn(|i, j| ne.a[i][j] as f64 * 2f64.powi(-afrac));
            let f = core_model::ldl_factors(&af, core_model::PIVOT_REL);
            let lm = Matrix6::from_fn(|i, j| match i.cmp(&j) {
                std::cmp::Ordering::Equal => 1.0,
                std::cmp::Ordering::Greater => f64::from(f32::from_bits(f.m[i][j])),
                std::cmp::Ordering::Less => 0.0,
            });
            let (right, left) = if pap {
                (sym(&pm), sym(&pm))
            } else {
                (lm, lm.transpose())
            };
            let b = right * a * left;
            // B's lower triangle in binary32, the engine's input
            let mut bf = [[0u32; 6]; 6];
            for i in 0..6 {
                for j in 0..=i {
                    bf[i][j] = (b[(i, j)] as f32).to_bits();
                }
            }
            let (qm, qv) = core_model::ldl_inverse(&bf);
            if qv.nonpositive || core_model::p_e_max(&qm) == 0xFF {
                continue;
            }
            t[d][3] += 1;
            let q = sym(&qm);
            let e = Matrix6::identity() - q * b;
            let n1 = (0..6)
                .map(|c| (0..6).map(|r| e[(r, c)].abs()).sum::<f64>())
                .fold(0f64, f64::max);
            if n1 >= 1.0 {
                continue;
            }
            t[d][4] += 1;
            worst[d] = worst[d].max(n1);
            // the core's own normal equations, in register units
            let am = Matrix6::from_fn(|i, j| ne.a[i][j] as f64);
            let bv = Vector6::from_fn(|i, _| ne.b[i] as f64);
            let own = am.lu().solve(&bv);
            let mut x = [0i128; 6];
            for pass in 0..4 {
                let r = core_model::residual(&ne.a, &ne.b, &x, xfmt);
                let rv = Vector6::from_fn(|j, _| r[j] as f64 * 2f64.powi(-(afrac + xfmt.frac)));
                let dx = left * (q * (right * rv));
                for j in 0..6 {
                    x[j] += (dx[j] * 2f64.powi(xfmt.frac)).round() as i128;
                }
                let xf = x.map(|v| xfmt.to_f64(v));
                if pass >= 1 {
                    t[d][4 + pass] += u32::from(cases::normwise(&xf, &rq.x) <= 1e-6);
                }
                if pass == 3 {
                    t[d][8] += u32::from(own.is_some_and(|o| cases::normwise(&xf, &o) <= 1e-6));
                }
            }
        }
        println!("{fam}: decade [images, failed compare, clean as built, Q finite, certified, within 1e-6 after 2, 3, 4 passes, of the core's own after 4]  worst |I - QB|_1 certified");
        for (d, e) in t.iter().enumerate() {
            if e[0] > 0 {
                println!("  1e{d} {e:?} {:.2e}", worst[d]);
            }
        }
    }
}
