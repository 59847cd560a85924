//! Study for the in-core range beyond cond 1e7 (issue 18, item 2): GMRES-IR
//! preconditioned by the core's own block fixed-point inverse P~, against
//! the classical refinement the core runs (docs/numerics.md, step 5).
//!
//! Per family and decade of kappa = cond(A') of the register image, on
//! every image whose binary32 factorization gives a finite P (the core's
//! pivot and variance compares are not applied: this is the method alone):
//! - `classical`: the refinement as built, at most ITERS_MAX passes
//!   (`core_model::refine`), converged with no ILL_COND or OVERFLOW;
//! - `gmres64 k`: k outer steps of GMRES-IR: the exact residual r = b - A x
//!   (`core_model::residual`, as RES forms it), then left-preconditioned
//!   GMRES on `P~ A z = P~ r` with 6 Arnoldi steps (the whole space: exact
//!   in exact arithmetic) in float64 (modified Gram-Schmidt, Givens
//!   rotations), `x += z` rounded to the x format;
//! - `gmres32 k`: the same with the Krylov scalars in binary32 (every
//!   product `P~ (A v)` and inner product formed in float64 and rounded to
//!   binary32, where the MAC array would form it exactly and round once;
//!   the updates, norms and rotations in binary32, as the engine would).
//!
//! A run counts as solved when x is within 1e-6 normwise of the float64
//! solution of the register image (the in-core target). The cost
//! of one GMRES-IR outer step is about 7 products `A v` and 7 `P~ w` (one
//! residual, six Arnoldi steps) and 28 inner products (21 for the
//! orthogonalization, 7 norms), against one product of each per classical
//! pass.
//!
//! `cargo run --release -p ivisnav-model --example krylov_study [-- CASES [N]]`
//! (default 3000 per family, N = 6).
use ivisnav_model::cases;
use ivisnav_model::core_model::{self, CoreFlags, CoreParams, NormalEquations};
use ivisnav_model::reference;
use nalgebra::{Matrix6, Vector6};
use std::collections::BTreeMap;

/// Working precision of the Krylov scalars.
#[derive(Clone, Copy)]
enum Prec {
    F64,
    F32,
}

impl Prec {
    fn r(self, v: f64) -> f64 {
        match self {
            Prec::F64 => v,
            Prec::F32 => f64::from(v as f32),
        }
    }
}

/// One GMRES solve of `M A z = M r` (6 Arnoldi steps at most), in `prec`.
fn gmres(m: &Matrix6<f64>, a: &Matrix6<f64>, r: &Vector6<f64>, prec: Prec) -> Vector6<f64> {
    let rd = |v: Vector6<f64>| v.map(|e| prec.r(e));
    let dot = |u: &Vector6<f64>, v: &Vector6<f64>| prec.r(u.dot(v));
    let w0 = rd(m * r);
    let beta = prec.r(dot(&w0, &w0).sqrt());
    if beta == 0.0 {
        return Vector6::zeros();
    }
    let mut v: Vec<Vector6<f64>> = vec![rd(w0 / beta)];
    let mut h = [[0f64; 6]; 7]; // h[i][j], i row, j column
    let (mut cs, mut sn) = ([0f64; 6], [0f64; 6]);
    let mut g = [0f64; 7];
    g[0] = beta;
    let mut k = 0;
    for j in 0..6 {
        let mut w = rd(m * (a * v[j]));
        for (i, vi) in v.iter().enumerate() {
            h[i][j] = dot(&w, vi);
            w = rd(w - vi * h[i][j]);
        }
        let hw = prec.r(dot(&w, &w).sqrt());
        h[j + 1][j] = hw;
        // the rotations so far, then this column's
        for i in 0..j {
            let t = prec.r(cs[i] * h[i][j] + sn[i] * h[i + 1][j]);
            h[i + 1][j] = prec.r(-sn[i] * h[i][j] + cs[i] * h[i + 1][j]);
            h[i][j] = t;
        }
        let den = prec.r((h[j][j] * h[j][j] + h[j + 1][j] * h[j + 1][j]).sqrt());
        if den == 0.0 {
            break;
        }
        cs[j] = prec.r(h[j][j] / den);
        sn[j] = prec.r(h[j + 1][j] / den);
        h[j][j] = den;
        h[j + 1][j] = 0.0;
        g[j + 1] = prec.r(-sn[j] * g[j]);
        g[j] = prec.r(cs[j] * g[j]);
        k = j + 1;
        if j < 5 {
            if hw == 0.0 {
                break;
            }
            v.push(rd(w / hw));
        }
    }
    // back substitution on the k x k triangle
    let mut y = [0f64; 6];
    for i in (0..k).rev() {
        let mut s = g[i];
        for (l, yl) in y.iter().enumerate().take(k).skip(i + 1) {
            s = prec.r(s - h[i][l] * yl);
        }
        y[i] = prec.r(s / h[i][i]);
    }
    let mut z = Vector6::zeros();
    for (i, vi) in v.iter().enumerate().take(k) {
        z = rd(z + vi * y[i]);
    }
    z
}

/// GMRES-IR from x = 0: the normwise error against `xs` after each of
/// `outer` steps.
fn gmres_ir(
    p: &CoreParams,
    ne: &NormalEquations,
    m: &Matrix6<f64>,
    xs: &Vector6<f64>,
    outer: usize,
    prec: Prec,
) -> Vec<f64> {
    let (xfmt, afmt) = (p.x_fmt(), ne.fmt(p));
    let af = Matrix6::from_fn(|i, j| ne.a[i][j] as f64 * (2f64).powi(-afmt.frac));
    let mut x = [0i128; 6];
    let mut errs = Vec::new();
    for _ in 0..outer {
        let r = core_model::residual(&ne.a, &ne.b, &x, xfmt);
        let rf = Vector6::from_fn(|i, _| r[i] as f64 * (2f64).powi(-(afmt.frac + xfmt.frac)));
        let z = gmres(m, &af, &rf, prec);
        for j in 0..6 {
            let d = (z[j] * (2f64).powi(xfmt.frac)).round();
            if d.is_finite() {
                x[j] = (x[j] + d as i128).clamp(xfmt.min_raw(), xfmt.max_raw());
            }
        }
        let xr = Vector6::from_fn(|i, _| x[i] as f64 * (2f64).powi(-xfmt.frac));
        errs.push((xr - xs).amax() / xs.amax());
    }
    errs
}

const OUTER: usize = 3;

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    let n = p.n;
    // decade -> [cases, no P, classical, gmres64 1..OUTER, gmres32 1..OUTER]
    let mut sums: BTreeMap<usize, Vec<u32>> = BTreeMap::new();
    for fam in cases::STUDY_FAMILIES {
        for im in cases::study_images(fam, n, cases_n) {
            let (s, qp, kappa) = (&im, &im.image, im.kappa);
            let Ok(rq) = reference::solve(qp) else {
                continue;
            };
            if !kappa.is_finite() || kappa < 1e6 {
                continue;
            }
            let d = s.decade();
            let row = sums.entry(d).or_insert_with(|| vec![0; 3 + 2 * OUTER]);
            row[0] += 1;
            let ne = core_model::normal_equations(&p, &s.input);
            let pf = core_model::block_inverse(&p, &ne);
            let Some((q_p, pfx)) = pf else {
                row[1] += 1;
                continue;
            };
            let xs = rq.x;
            // classical, as built
            let mut x = [0i128; 6];
            let mut flags = CoreFlags::default();
            core_model::refine(&p, &ne, (q_p, &pfx), &mut x, 0, 0, &mut flags);
            let xr = Vector6::from_fn(|i, _| x[i] as f64 * (2f64).powi(-p.x_fmt().frac));
            if !flags.ill_conditioned && !flags.overflow && (xr - xs).amax() / xs.amax() <= 1e-6 {
                row[2] += 1;
            }
            let m = Matrix6::from_fn(|i, j| {
                pfx[core_model::tri_index(i.min(j), i.max(j))] as f64 * (2f64).powi(-8 * q_p)
            });
            for (pi, prec) in [Prec::F64, Prec::F32].into_iter().enumerate() {
                let errs = gmres_ir(&p, &ne, &m, &xs, OUTER, prec);
                for o in 0..OUTER {
                    if errs[o] <= 1e-6 {
                        row[3 + pi * OUTER + o] += 1;
                    }
                }
            }
        }
    }
    println!("N = {n}, the three families' sums, kappa from 1e6; solved = within 1e-6 of the image's float64 solution");
    println!("decade  cases  noP  classical  gmres64 k=1..{OUTER}  gmres32 k=1..{OUTER}");
    for (d, r) in &sums {
        println!(
            "  1e{d:<3} {:>6} {:>4} {:>9}  {:?}  {:?}",
            r[0],
            r[1],
            r[2],
            &r[3..3 + OUTER],
            &r[3 + OUTER..]
        );
    }
}
