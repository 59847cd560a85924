//! The full-rank runs of the model's families from kappa 1e5 on, per
//! decade of kappa = cond(A') of the register image and outcome (solved,
//! ILL_COND or OVERFLOW, UNCERT alone, no answer: SINGULAR or a breakdown; images the float64
//! reference finds rank deficient are left out), classified by the spectral radius
//! rho of the refinement's iteration matrix `I - P~ A` (P~ = P_fx
//! 2^(-8 q_P) the block fixed-point inverse, A the core's own A at the run's
//! A shift; in float64, from the exact integers): rho < 0.5, < 0.9, < 1,
//! at least 1, or no finite P. With `TRACE=1` it also prints, for each
//! ILL_COND run with rho < 0.9, the bit length of the largest correction of 24
//! unguarded passes (docs/design-log.md, "The step guard").
//!
//! `cargo run --release -p ivisnav-model --example refine_study [-- CASES [N]]`
//! (default 3000 per family, N = 6).
use ivisnav_model::cases;
use ivisnav_model::core_model;
use ivisnav_model::reference;
use nalgebra::Matrix6;

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    let n = p.n;
    for fam in cases::STUDY_FAMILIES {
        // per decade: [rho<0.5, <0.9, <1, >=1, no P] x outcome class
        let mut t = vec![[[0u32; 5]; 4]; 14];
        for im in cases::study_images(fam, n, cases_n) {
            let (k, s, qp, kappa) = (im.index, &im, &im.image, im.kappa);
            // full rank: the reference solves the image
            if reference::solve(qp).is_err() {
                continue;
            }
            if !kappa.is_finite() {
                continue;
            }
            let d = s.decade();
            if d < 5 {
                continue;
            }
            let out = core_model::run(&p, &s.input);
            let f = out.flags;
            let class = if f.no_answer() {
                3
            } else if f.ill_conditioned || f.overflow {
                1
            } else if f.uncertified {
                2
            } else {
                0
            };
            let ne = core_model::normal_equations(&p, &s.input);
            let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
            let (pm, _v) = core_model::ldl_inverse_with(&af, (2f32).powi(-40).to_bits());
            let bucket = match core_model::p_fixed(&pm, p.x_fmt()) {
                None => 4,
                Some((q_p, pfx)) => {
                    let sh = 8 * q_p + ne.fmt(&p).frac;
                    let pmat = Matrix6::from_fn(|i, j| {
                        pfx[core_model::tri_index(i.min(j), i.max(j))] as f64
                    });
                    let amat = Matrix6::from_fn(|i, j| ne.a[i][j] as f64);
                    let m = Matrix6::identity() - pmat * amat * (2f64).powi(-sh);
                    let rho = m
                        .complex_eigenvalues()
                        .iter()
                        .map(|z| z.norm())
                        .fold(0f64, f64::max);
                    if !rho.is_finite() {
                        4
                    } else if rho < 0.5 {
                        0
                    } else if rho < 0.9 {
                        1
                    } else if rho < 1.0 {
                        2
                    } else {
                        3
                    }
                }
            };
            t[d][class][bucket] += 1;
            if class == 1 && bucket <= 1 && std::env::var("TRACE").is_ok() {
                let Some(q) = core_model::p_fixed(&out.p, p.x_fmt()) else {
                    continue;
                };
                let xfmt = p.x_fmt();
                let afmt = ne.fmt(&p);
                let mut x = [0i128; 6];
                let mut tr = vec![];
                for _ in 0..24 {
                    let r = core_model::residual(&ne.a, &ne.b, &x, xfmt);
                    let (q_r, rb) = core_model::residual_block(&r);
                    let (dx, _) = core_model::correction(&q.1, q.0, &rb, q_r, afmt, xfmt);
                    let m = dx.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
                    tr.push(core_model::bit_len(m));
                    for j in 0..6 {
                        x[j] += dx[j];
                    }
                }
                let xm = x.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
                println!(
                    "{fam} 1e{d} k={k} passes={} Lx={} Lm: {:?}",
                    out.passes,
                    core_model::bit_len(xm),
                    tr
                );
            }
        }
        println!(
            "{fam}: rows solved/ill (or overflow)/uncert/no answer (SINGULAR or a breakdown); cols rho<0.5, <0.9, <1, >=1, no finite P"
        );
        for (d, e) in t.iter().enumerate() {
            if e.iter().all(|r| r.iter().all(|&v| v == 0)) {
                continue;
            }
            println!(
                "  1e{d}: solved {:?} ill {:?} uncert {:?} no_answer {:?}",
                e[0], e[1], e[2], e[3]
            );
        }
    }
}
