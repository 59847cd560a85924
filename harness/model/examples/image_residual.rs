//! The next step for the in-core range (docs/design-log.md, "The core's
//! range: adaptive refinement"), measured on the model, not built: the
//! refinement's residual formed from the register image, `r = H^T W (y - H
//! x)`, in place of `b - A x` from the 48-bit A and b. Everything else is
//! the shipped core's (binary32 P, block-fixed correction, guard,
//! convergence test, pass limit). The image residual is formed as the
//! array would: `e = (y << X_FRAC) - H x` exact, rounded half up to 48
//! significant bits (a block scale, as r_blk), `f = W e_blk` exact, rounded
//! the same way, `r = H^T f_blk` exact, then brought to the A residual's
//! fraction (A_FRAC + X_FRAC) so that the same correction stage takes it.
//!
//! Prints, per family and decade of kappa = cond(A') of the register
//! image, for the shipped residual and the image residual: clean runs,
//! flagged runs, the largest passes, and the worst normwise error of a
//! clean run against the float64 solution of the register image.
//!
//! `cargo run --release -p ivisnav-model --example image_residual [-- CASES]`

// Index loops mirror the documented sums (e_i, f_i, r_j).
#![allow(clippy::needless_range_loop)]

use ivisnav_model::cases::{self, CaseFamily};
use ivisnav_model::core_model::{self, CoreInput, CoreParams};
use ivisnav_model::fixed;
use ivisnav_model::quantize;
use ivisnav_model::reference;

/// `v` rounded half up to at most `bits` significant bits: (shift, value).
fn block(v: &[i128], bits: i32) -> (u32, Vec<i128>) {
    let len = v
        .iter()
        .map(|&a| 128 - (a ^ (a >> 127)).leading_zeros() as i32)
        .max()
        .unwrap_or(0);
    let s = (len - bits).max(0) as u32;
    (
        s,
        v.iter().map(|&a| core_model::round_half_up(a, s)).collect(),
    )
}

/// The image residual in the A residual's format (fraction A_FRAC + X_FRAC).
fn image_residual(p: &CoreParams, inp: &CoreInput, x: &[i128; 6], a_frac: i32) -> [i128; 6] {
    let n = p.n;
    let xf = p.x_fmt().frac as u32;
    let wij = |i: usize, k: usize| i128::from(if i <= k { inp.w[i][k] } else { inp.w[k][i] });
    // e: fraction 31 + X_FRAC
    let e: Vec<i128> = (0..n)
        .map(|i| {
            let mut acc = i128::from(inp.y[i]) << xf;
            for j in 0..6 {
                acc -= i128::from(inp.h[i][j]) * x[j];
            }
            acc
        })
        .collect();
    let (s1, eb) = block(&e, 48);
    // f: fraction 62 + X_FRAC - s1
    let f: Vec<i128> = (0..n)
        .map(|i| (0..n).map(|k| wij(i, k) * eb[k]).sum())
        .collect();
    let (s2, fb) = block(&f, 48);
    // r: fraction 93 + X_FRAC - s1 - s2
    let frac = 93 + xf as i32 - s1 as i32 - s2 as i32;
    let want = a_frac + p.x_fmt().frac;
    let mut r = [0i128; 6];
    for (j, rj) in r.iter_mut().enumerate() {
        let acc: i128 = (0..n).map(|i| i128::from(inp.h[i][j]) * fb[i]).sum();
        let d = frac - want;
        *rj = if d >= 0 {
            core_model::round_half_up(acc, d as u32)
        } else {
            acc << (-d)
        };
    }
    r
}

/// The shipped refinement with the residual from `image` or from A and b.
fn run(p: &CoreParams, inp: &CoreInput, image: bool) -> Option<([f64; 6], usize)> {
    let ne = core_model::normal_equations(p, inp);
    let (a, b) = (&ne.a, &ne.b);
    let (xfmt, afmt) = (p.x_fmt(), ne.fmt(p));
    let (pm, sing) = core_model::ldl_inverse(&core_model::a_binary32(&ne.a_eng, p.a_fmt()));
    if sing.singular {
        return None;
    }
    let (q_p, pfx) = core_model::p_fixed(&pm, xfmt)?;
    let mut x = [0i128; 6];
    let mut prev = 0u128;
    let mut passes = 0;
    for pass in 0..p.max_iters {
        let r = if image {
            image_residual(p, inp, &x, afmt.frac)
        } else {
            core_model::residual(a, b, &x, xfmt)
        };
        let (q_r, rb) = core_model::residual_block(&r);
        let (dx, ovf) = core_model::correction(&pfx, q_p, &rb, q_r, afmt, xfmt);
        if ovf {
            return None;
        }
        let m = dx.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        let xm = x.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        if pass > 0 && core_model::step_refused(prev, m, xm) {
            return None;
        }
        for j in 0..6 {
            x[j] = (x[j] + dx[j]).clamp(xfmt.min_raw(), xfmt.max_raw());
        }
        passes += 1;
        let slow = pass > 0 && core_model::step_slow(prev, m, xm);
        if pass + 1 >= p.iters && !slow && core_model::converged(prev, m, xm) {
            let xo = x.map(|v| f64::from(f32::from_bits(fixed::fix_to_f32(v, xfmt).0)));
            return Some((xo, passes));
        }
        prev = m;
    }
    None
}

fn main() {
    let cases_n: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    let p = CoreParams::default();
    for fam in [
        CaseFamily::IllConditioned,
        CaseFamily::PaperLike,
        CaseFamily::WeightSpread,
    ] {
        // [decade][residual]: clean, flagged, max passes, worst error
        let mut t = [[(0u32, 0u32, 0usize, 0f64); 2]; 10];
        for k in 0..cases_n {
            let g = cases::generate(cases::case_seed(31, k), fam, 6);
            let Ok(s) = quantize::quantize(&g.problem, 6) else {
                continue;
            };
            let qp = cases::quantized_problem(&s.input);
            let Ok(rq) = reference::solve(&qp) else {
                continue;
            };
            let d = (rq.cond.log10().floor() as i64).clamp(0, 9) as usize;
            for (which, image) in [false, true].into_iter().enumerate() {
                let e = &mut t[d][which];
                match run(&p, &s.input, image) {
                    Some((x, passes)) => {
                        e.0 += 1;
                        e.2 = e.2.max(passes);
                        let den = rq.x.amax();
                        let num = (0..6).fold(0f64, |m, j| m.max((x[j] - rq.x[j]).abs()));
                        e.3 = e.3.max(num / den);
                    }
                    None => e.1 += 1,
                }
            }
        }
        println!("{fam}: kappa  | b - A x: clean  flagged  passes  worst error | image: clean  flagged  passes  worst error");
        for (d, row) in t.iter().enumerate() {
            if row[0].0 + row[0].1 == 0 {
                continue;
            }
            let [a, b] = row;
            println!(
                "  1e{d}  | {:>6} {:>8} {:>7} {:>12.2e} | {:>6} {:>8} {:>7} {:>12.2e}",
                a.0, a.1, a.2, a.3, b.0, b.1, b.2, b.3
            );
        }
    }
}
