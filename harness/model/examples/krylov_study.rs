//! Study for the in-core range beyond cond 1e7 (issue 18, item 2): GMRES-IR
//! and PCG-IR preconditioned by the core's own block fixed-point inverse
//! P~, and Newton-Schulz steps on P~, against the classical refinement the
//! core runs (docs/numerics.md, step 5).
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
//! - `pcg32 k`: PCG-IR in binary32 ([`pcg_ir`]): solved at iteration k, and
//!   with a stop on a small step, the iterations it took;
//! - Newton-Schulz steps on P~ (`newton_step`, the arithmetic of
//!   `core_model::newton_inverse`, re-blocked), each followed by the
//!   certificate and the classical refinement with the new P and the pass
//!   limit less 6 passes a step; "clean" asks for the certificate where the
//!   compares failed, as the core does; beside it the core's clean runs as
//!   built (`core_model::run`).
//!
//! With `SYM=1` in the environment, A's upper triangle is replaced by its
//! mirrored lower one first (the core's A is not symmetric by a few LSB:
//! G's rounding), for every column; with `SYM=avg`, both triangles by the
//! average of the two, rounded half up (within half an LSB more of
//! `A_img` than A is: the certificate's margin would need that half LSB,
//! which this study leaves out).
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

/// One Newton-Schulz step on the inverse, `P' = 2 P~ - P~ A P~`, on the
/// array's arithmetic: per column c, `v = P_fx e_c` (P~'s column, exact),
/// `w = A v` exact (a residual with b = 0, as RES forms it), its block
/// (`residual_block`, as BLK), `u = P_fx w_blk` exact (as MV), and `P'_c =
/// 2 v - u 2^-(F + 8 q_P - 8 q_r)` rounded half up in P_fx's units (as DXS
/// rounds); the lower triangle is kept (column c's rows j >= c), then
/// re-blocked by bytes so that `2^38 <= max|P'_fx| < 2^46`. In exact
/// arithmetic `I - P' A = (I - P~ A)^2`. Returns (q, P'_fx, E_max) with
/// E_max the biased binary32 exponent that the certificate's margin reads
/// (`max|P'_fx| < 2^(E_max - 126 + 8 q)`), or None when P' is not usable.
fn newton_step(
    p: &CoreParams,
    ne: &NormalEquations,
    q_p: i32,
    pfx: &[i128; 21],
) -> Option<(i32, [i128; 21], i32)> {
    let f = ne.fmt(p).frac;
    let zero = [0i128; 6];
    let mut out = [0i128; 21];
    for c in 0..6 {
        let v: [i128; 6] = std::array::from_fn(|j| pfx[core_model::tri_index(j.min(c), j.max(c))]);
        // -A v: the residual with b = 0, x = v (xfmt's shift of b is moot)
        let w = core_model::residual(&ne.a, &zero, &v, p.x_fmt());
        let (q_r, wb) = core_model::residual_block(&w);
        let sh = (f + 8 * q_p - 8 * q_r) as u32;
        for j in c..6 {
            let u: i128 = (0..6)
                .map(|l| pfx[core_model::tri_index(j.min(l), j.max(l))] * wb[l])
                .sum();
            // w = -A v, so P~ A v = -u
            out[core_model::tri_index(c, j)] = 2 * v[j] + core_model::round_half_up(u, sh);
        }
    }
    let len = out
        .iter()
        .map(|v| 128 - v.unsigned_abs().leading_zeros())
        .max()? as i32;
    let mut q = q_p;
    if len > 46 {
        let k = ((len - 46 + 7) / 8) as u32;
        q -= k as i32;
        out = out.map(|v| core_model::round_half_up(v, 8 * k));
    } else if len < 39 {
        return None;
    }
    let len = out
        .iter()
        .map(|v| 128 - v.unsigned_abs().leading_zeros())
        .max()? as i32;
    Some((q, out, len + 126 - 8 * q))
}

/// PCG-IR's iteration counts reported (solved within k iterations).
const PCG_K: [usize; 6] = [4, 6, 8, 10, 12, 16];

/// PCG-IR's stop: a step at most `2^-PCG_STOP` of max|x|.
const PCG_STOP: u32 = 22;

/// PCG on `A x = b` preconditioned by `M`, with the exact residual
/// recomputed every iteration (`core_model::residual`, as RES forms it) in
/// place of the recurrence: per iteration `z = M r`, `rho = r . z`, `d = z +
/// (rho / rho_prev) d`, `q = A d` (a product on the array), `alpha = rho /
/// (d . q)`, `x += alpha d` rounded to the x format. Products and inner
/// products are rounded once to `prec` (the array forms them exactly), the
/// scalars and `d`'s update are in `prec`. Returns, after each of `iters`
/// iterations, the normwise error against `xs` and whether the step was
/// small (`max|dx| <= 2^-PCG_STOP max|x|` in the x format's integers).
fn pcg_ir(
    p: &CoreParams,
    ne: &NormalEquations,
    m: &Matrix6<f64>,
    xs: &Vector6<f64>,
    iters: usize,
    prec: Prec,
) -> Vec<(f64, bool)> {
    let (xfmt, afmt) = (p.x_fmt(), ne.fmt(p));
    let af = Matrix6::from_fn(|i, j| ne.a[i][j] as f64 * (2f64).powi(-afmt.frac));
    let rd = |v: Vector6<f64>| v.map(|e| prec.r(e));
    let dot = |u: &Vector6<f64>, v: &Vector6<f64>| prec.r(u.dot(v));
    let mut x = [0i128; 6];
    let mut d = Vector6::zeros();
    let mut rho_prev = 0f64;
    let mut errs = Vec::new();
    for it in 0..iters {
        let r = core_model::residual(&ne.a, &ne.b, &x, xfmt);
        let rf = rd(Vector6::from_fn(|i, _| {
            r[i] as f64 * (2f64).powi(-(afmt.frac + xfmt.frac))
        }));
        let z = rd(m * rf);
        let rho = dot(&rf, &z);
        d = if it == 0 || rho_prev == 0.0 {
            z
        } else {
            rd(z + d * prec.r(rho / rho_prev))
        };
        let q = rd(af * d);
        let dq = dot(&d, &q);
        let mut step_max = 0u128;
        if dq > 0.0 && rho.is_finite() {
            let alpha = prec.r(rho / dq);
            for j in 0..6 {
                let s = (prec.r(alpha * d[j]) * (2f64).powi(xfmt.frac)).round();
                if s.is_finite() {
                    x[j] = (x[j] + s as i128).clamp(xfmt.min_raw(), xfmt.max_raw());
                    step_max = step_max.max(s.abs() as u128);
                }
            }
        }
        rho_prev = rho;
        let xr = Vector6::from_fn(|i, _| x[i] as f64 * (2f64).powi(-xfmt.frac));
        let x_max = x.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        errs.push(((xr - xs).amax() / xs.amax(), step_max << PCG_STOP <= x_max));
    }
    errs
}

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    let n = p.n;
    // decade -> [cases, no P, classical, gmres64 1..OUTER, gmres32 1..OUTER]
    let mut sums: BTreeMap<usize, Vec<u32>> = BTreeMap::new();
    // decade -> [PCG-IR stopped and solved, most iterations, their sum, stopped not solved]
    let mut stops: BTreeMap<usize, [u32; 4]> = BTreeMap::new();
    // decade -> per Newton step (1, 2): [certified, solved by classical,
    // solved and (certified or compares passed)], then the core's clean runs today
    let mut newton: BTreeMap<usize, [u32; 7]> = BTreeMap::new();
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
            let row = sums
                .entry(d)
                .or_insert_with(|| vec![0; 3 + 2 * OUTER + PCG_K.len()]);
            let nrow = newton.entry(d).or_insert_with(|| [0u32; 7]);
            row[0] += 1;
            let mut ne = core_model::normal_equations(&p, &s.input);
            if let Some(sym) = std::env::var_os("SYM") {
                let avg = sym == "avg";
                for i in 0..6 {
                    for j in i + 1..6 {
                        let v = if avg {
                            core_model::round_half_up(ne.a[i][j] + ne.a[j][i], 1)
                        } else {
                            ne.a[j][i]
                        };
                        ne.a[i][j] = v;
                        ne.a[j][i] = v;
                    }
                }
            }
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
            // Newton-Schulz steps on P~, then the certificate and the
            // classical refinement with P' (the pass limit less about 6
            // passes a step: one pass's products per column)
            let compare_failed =
                core_model::ldl_inverse(&core_model::a_binary32(&ne.a_eng, p.a_fmt()))
                    .1
                    .singular;
            let out = core_model::run(&p, &s.input);
            let xo = Vector6::from_fn(|i, _| f64::from(f32::from_bits(out.x[i])));
            let clean = !out.flags.any() && (xo - xs).amax() / xs.amax() <= 1e-6;
            nrow[6] += u32::from(clean);
            let (mut q, mut pf) = (q_p, pfx);
            for (k, limit) in [(0usize, p.max_iters - 6), (1, p.max_iters - 12)] {
                let Some((q2, p2, e2)) = newton_step(&p, &ne, q, &pf) else {
                    break;
                };
                (q, pf) = (q2, p2);
                let cert = core_model::certified(&p, &ne, q, &pf, e2);
                let lim = CoreParams {
                    max_iters: limit,
                    ..p
                };
                let mut x = [0i128; 6];
                let mut flags = CoreFlags::default();
                core_model::refine(&lim, &ne, (q, &pf), &mut x, 0, 0, &mut flags);
                let xr = Vector6::from_fn(|i, _| x[i] as f64 * (2f64).powi(-p.x_fmt().frac));
                let ok = !flags.ill_conditioned
                    && !flags.overflow
                    && (xr - xs).amax() / xs.amax() <= 1e-6;
                nrow[3 * k] += u32::from(cert);
                nrow[3 * k + 1] += u32::from(ok);
                nrow[3 * k + 2] += u32::from(ok && (cert || !compare_failed));
            }
            // PCG-IR in binary32: solved within k iterations (the error
            // at iteration k, not the best so far: a run stops at its test)
            let errs = pcg_ir(&p, &ne, &m, &xs, PCG_K[PCG_K.len() - 1], Prec::F32);
            for (i, &k) in PCG_K.iter().enumerate() {
                if errs[k - 1].0 <= 1e-6 {
                    row[3 + 2 * OUTER + i] += 1;
                }
            }
            // with the stop (at most the last of PCG_K): solved, iterations
            let stop = errs.iter().position(|e| e.1).unwrap_or(errs.len() - 1);
            let st = stops.entry(d).or_insert_with(|| [0u32; 4]);
            if errs[stop].1 && errs[stop].0 <= 1e-6 {
                st[0] += 1;
                st[1] = st[1].max(stop as u32 + 1);
                st[2] += stop as u32 + 1;
            } else if errs[stop].1 {
                st[3] += 1;
            }
        }
    }
    println!("N = {n}, the three families' sums, kappa from 1e6; solved = within 1e-6 of the image's float64 solution");
    println!("decade  cases  noP  classical  gmres64 k=1..{OUTER}  gmres32 k=1..{OUTER}  pcg32 k={PCG_K:?}");
    for (d, r) in &sums {
        println!(
            "  1e{d:<3} {:>6} {:>4} {:>9}  {:?}  {:?}  {:?}",
            r[0],
            r[1],
            r[2],
            &r[3..3 + OUTER],
            &r[3 + OUTER..3 + 2 * OUTER],
            &r[3 + 2 * OUTER..]
        );
    }
    println!(
        "PCG-IR with its stop (a step <= 2^-{PCG_STOP} max|x|, at most {} iterations):",
        PCG_K[PCG_K.len() - 1]
    );
    println!("decade  stopped+solved  most iters  mean iters  stopped, not solved");
    for (d, st) in &stops {
        let mean = if st[0] > 0 {
            f64::from(st[2]) / f64::from(st[0])
        } else {
            0.0
        };
        println!(
            "  1e{d:<3} {:>14} {:>11} {:>11.2} {:>20}",
            st[0], st[1], mean, st[3]
        );
    }
    println!("Newton-Schulz steps on P~ (1: limit ITERS_MAX - 6, 2: ITERS_MAX - 12), [certified, classical solved, clean]:");
    for (d, r) in &newton {
        println!(
            "  1e{d:<3} step 1 {:?}  step 2 {:?}  clean today {}",
            &r[..3],
            &r[3..6],
            r[6]
        );
    }
}
