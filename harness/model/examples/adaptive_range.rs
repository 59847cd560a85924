//! The in-core range of the shipped core (pivot threshold 2^-19, at least
//! ITERS passes, then until the convergence test holds, at most ITERS_MAX;
//! docs/numerics.md, "The core"), measured on the bit-true model: per
//! family and decade of kappa = cond(A') of the register image, how many
//! images are solved with no flag, refused or stopped at the pass limit
//! (ILL_CONDITIONED), or without an answer (SINGULAR, or a breakdown: UNCERT
//! without CERT); the largest and mean passes; the largest
//! cycle count; and the worst normwise error of a clean run against two
//! references: the float64 solution of the register image, and that of the
//! core's own fixed-point normal equations (A, b as the core formed them:
//! what the refinement converges to); then how often each A shift s
//! (docs/numerics.md, "Operation order", step 2) was taken. The last two
//! columns split the flagged runs with an answer: ILL_COND at the pass
//! limit (in parentheses those with CERT: the Newton step ran) or on a
//! refused step (in parentheses those whose certificate passed), and
//! UNCERT with CERT (a failed certificate, whatever else is set); the
//! last, the clean runs more than 1e-6 from the image's solution.
//!
//! `[TINY=T] cargo run --release -p ivisnav-model --example adaptive_range [-- CASES [N [ITERS_MAX]]]`
//! (default 2000 per family, N = 6, ITERS_MAX 20; a larger ITERS_MAX models
//! a cheaper Newton step: its runs get ITERS_MAX - NEWTON_PASSES passes;
//! `TINY=T` models a core built with the pivot threshold 2^-T).

use ivisnav_model::cases;
use ivisnav_model::core_model;
use ivisnav_model::fpe;
use ivisnav_model::reference;
use nalgebra::{Matrix6, Vector6};

#[derive(Default, Clone, Copy)]
struct Decade {
    cases: u32,
    solved: u32,
    ill: u32,
    singular: u32,
    overflow: u32,
    uncert: u32,
    worst_uncert: f64,
    max_passes: usize,
    sum_passes: usize,
    max_cycles: u64,
    worst_image: f64,
    worst_own: f64,
    ill_limit: u32,
    limit_cert: u32,
    ill_refused: u32,
    refused_certified: u32,
    uncert_any: u32,
    beyond: u32,
}

fn main() {
    let (cases_n, p) = cases::study_args(2000);
    // TINY=T: the pivot threshold 2^-T in place of the built one (a core
    // built with another FPE_PIVOT_REL)
    let tiny = std::env::var("TINY")
        .ok()
        .and_then(|v| v.parse::<i32>().ok())
        .map_or(fpe::PIVOT_REL, |t| (2f32).powi(-t).to_bits());
    let n = p.n;
    let inv_len = fpe::programs()
        .ok()
        .and_then(|v| v.iter().find(|s| s.name == "inv").map(|s| s.len()))
        .unwrap_or(0);
    println!(
        "N = {n}, ITERS = {}, ITERS_MAX = {}, pivot threshold {:e}",
        p.iters,
        p.max_iters,
        f32::from_bits(tiny)
    );
    for fam in cases::STUDY_FAMILIES {
        let mut t = [Decade::default(); 14];
        let mut shifts = [0u32; core_model::A_SHIFT_MAX as usize + 1];
        for im in cases::study_images(fam, n, cases_n) {
            let (s, qp, d) = (&im, &im.image, im.decade());
            let e = &mut t[d];
            e.cases += 1;
            shifts[core_model::normal_equations(&p, &s.input).shift as usize] += 1;
            let out = core_model::run_with(&p, &s.input, tiny);
            let cycles = core_model::latency(&p, &s.input, &out, inv_len)
                + u64::from(core_model::START_TO_PULSE);
            e.max_cycles = e.max_cycles.max(cycles);
            let f = out.flags;
            if f.no_answer() {
                e.singular += 1;
                continue;
            }
            // what stops the flagged runs: the pass limit or a refused
            // step (ILL_COND), and a failed certificate (UNCERT, with or
            // without ILL_COND or OVERFLOW)
            e.uncert_any += u32::from(f.uncertified);
            if f.ill_conditioned {
                if out.passes >= core_model::pass_limit(&p, &f) {
                    e.ill_limit += 1;
                    e.limit_cert += u32::from(f.cert);
                } else {
                    e.ill_refused += 1;
                    e.refused_certified += u32::from(f.cert && !f.uncertified);
                }
            }
            if f.overflow {
                e.overflow += 1;
                continue;
            }
            if f.ill_conditioned {
                e.ill += 1;
                continue;
            }
            if f.uncertified {
                // the core's best estimate, held to no bound: how far it is
                e.uncert += 1;
                let x = out.x.map(|b| f64::from(f32::from_bits(b)));
                if let Ok(rq) = reference::solve(qp) {
                    e.worst_uncert = e.worst_uncert.max(cases::normwise(&x, &rq.x));
                }
                continue;
            }
            e.solved += 1;
            e.max_passes = e.max_passes.max(out.passes);
            e.sum_passes += out.passes;
            let x = out.x.map(|b| f64::from(f32::from_bits(b)));
            if let Ok(rq) = reference::solve(qp) {
                let err = cases::normwise(&x, &rq.x);
                e.worst_image = e.worst_image.max(err);
                e.beyond += u32::from(err > 1e-6);
            }
            // the core's own normal equations, in register units (x' = x
            // raw 2^-X_FRAC: A raw x_raw = b raw 2^X_FRAC)
            let ne = core_model::normal_equations(&p, &s.input);
            let (a, b) = (ne.a, ne.b);
            let am = Matrix6::from_fn(|i, j| a[i][j] as f64);
            let bv = Vector6::from_fn(|i, _| b[i] as f64);
            if let Some(xs) = am.lu().solve(&bv) {
                e.worst_own = e.worst_own.max(cases::normwise(&x, &xs));
            }
        }
        println!("{fam}: kappa  cases  solved  ill_cond  no_answer  overflow  passes (max, mean)  max CYCLES  worst error vs the image  vs the core's (A, b)  uncert  its worst error vs the image  ill: limit (CERT)/refused (certified)  UNCERT (any)  clean beyond 1e-6 of the image");
        for (d, e) in t.iter().enumerate() {
            if e.cases == 0 {
                continue;
            }
            println!(
                "  1e{d:<3} {:>6} {:>7} {:>9} {:>9} {:>9} {:>9} {:>8.1} {:>11} {:>25.2e} {:>21.2e} {:>7} {:>12.2e} {:>9}({})/{}({}) {:>12} {:>6}",
                e.cases,
                e.solved,
                e.ill,
                e.singular,
                e.overflow,
                e.max_passes,
                e.sum_passes as f64 / f64::from(e.solved.max(1)),
                e.max_cycles,
                e.worst_image,
                e.worst_own,
                e.uncert,
                e.worst_uncert,
                e.ill_limit,
                e.limit_cert,
                e.ill_refused,
                e.refused_certified,
                e.uncert_any,
                e.beyond
            );
        }
        println!("  A shift s = 0..{}: {shifts:?}", core_model::A_SHIFT_MAX);
    }
}
