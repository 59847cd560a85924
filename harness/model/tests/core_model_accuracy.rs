//! The bit-true core model against the f64 reference on random problems.
//!
//! Two yardsticks, both measured as a normwise error in the core's scaled
//! coordinates x' = 2^u D^-1 x (see `quantize`):
//! `e = max_j |x'_core - x'_ref| / max_j |x'_ref|`.
//! - against the f64 solution of the *quantized* register image: this is
//!   what the core's own arithmetic controls;
//! - against the f64 solution of the original problem: adds the sensitivity
//!   of the least-squares problem to the Q1.31 input quantization.
//!
//! Bounds (docs/numerics.md, "Error bounds"): with kappa = cond(A') and
//! u = 2^-24,
//! - core arithmetic: e <= 2^-22 + 64 (kappa u)^passes + kappa 2^-32.
//!   2^-22: the binary32 output (2^-24) with margin; (kappa u)^passes: the
//!   contraction of iterative refinement with a binary32 inverse; kappa
//!   2^-32: the residual is exact for the rounded A and b, whose fixed LSB
//!   (2^-41 for N = 6) is up to ~2^-34 relative to the actual size of A'
//!   entries (A' is bounded by N^2 but is often much smaller); measured
//!   worst here is about kappa 2^-34.2, so the bound has a factor-4 margin;
//! - input quantization adds kappa 2^-28 (noise-free y: the quantized system
//!   is inconsistent by ~2^-32 relative, amplified by kappa(H)^2 = kappa).

use ivisnav_model::core_model::{self, CoreParams};
use ivisnav_model::generators::{self, rng, Generated};
use ivisnav_model::quantize::{self, Scaled};
use ivisnav_model::reference;
use ivisnav_model::sensor::Problem;

/// The f64 problem that the register image represents exactly.
fn quantized_problem(s: &Scaled, _n: usize) -> Problem {
    quantize::register_problem(&s.input)
}

struct Case {
    e_quant: f64,
    e_orig: f64,
    kappa: f64,
    flagged: bool,
    no_answer: bool,
}

fn measure(g: &Generated, params: &CoreParams) -> Option<Case> {
    let p = g.noise_free();
    let s = quantize::quantize(&p, params.n).ok()?;
    let q = quantized_problem(&s, params.n);
    let rq = reference::solve(&q).ok()?;
    let ro = reference::solve(&p).ok()?;
    let out = core_model::run(params, &s.input);
    let x = out.x.map(|b| f64::from(f32::from_bits(b)));
    let (xo, _) = quantize::unscale(&s, &out);
    let mut num_q: f64 = 0.0;
    let mut num_o: f64 = 0.0;
    let mut den: f64 = 0.0;
    for j in 0..6 {
        num_q = num_q.max((x[j] - rq.x[j]).abs());
        den = den.max(rq.x[j].abs());
        let f = 2f64.powi(s.y_exp - s.col_exp[j]);
        num_o = num_o.max(((xo[j] - ro.x[j]) * f).abs());
    }
    Some(Case {
        e_quant: num_q / den,
        e_orig: num_o / den,
        kappa: rq.cond,
        flagged: out.flags.ill_conditioned || out.flags.no_answer() || out.flags.overflow,
        no_answer: out.flags.no_answer(),
    })
}

fn bound_core(kappa: f64, passes: usize) -> f64 {
    let u = 2f64.powi(-24);
    2f64.powi(-22) + 64.0 * (kappa * u).powi(passes as i32) + kappa * 2f64.powi(-32)
}

#[test]
fn model_meets_error_bounds() {
    let params = CoreParams::default();
    let mut r = rng(7);
    let mut checked = 0;
    let mut report = Vec::new();
    let mut worst = [0f64; 7];
    for case in 0..600 {
        let target = 10f64.powf(1.0 + 6.0 * (case as f64 / 600.0));
        let g = if case % 3 == 0 {
            generators::well_spread(&mut r)
        } else {
            generators::ill_conditioned(&mut r, target)
        };
        let params = CoreParams {
            n: g.problem.n(),
            ..params
        };
        let Some(c) = measure(&g, &params) else {
            continue;
        };
        if c.kappa * 2f64.powi(-24) > 0.25 {
            // beyond the contraction analysis (the convergence test's
            // regime is held to cases::error_bound by singular_threshold
            // and the campaigns): only the flag logic applies
            continue;
        }
        if c.no_answer && c.kappa >= 2f64.powi(20) {
            // no answer (a breakdown: SINGULAR needs cond_2 >= 2^33) is
            // possible once cond(A') nears 2^21 (docs/numerics.md, "The
            // core")
            continue;
        }
        checked += 1;
        let b = bound_core(c.kappa, params.iters);
        let bo = b + c.kappa * 2f64.powi(-28);
        let d = (c.kappa.log10().floor() as usize).min(6);
        worst[d] = worst[d].max(c.e_quant);
        if c.flagged || c.e_quant > b || c.e_orig > bo {
            report.push(format!(
                "case {case}: kappa {:.2e} e_quant {:.2e} (bound {b:.2e}) e_orig {:.2e} (bound {bo:.2e}) flagged {}",
                c.kappa, c.e_quant, c.e_orig, c.flagged
            ));
        }
    }
    eprintln!(
        "core model: {checked} cases, worst e_quant per decade of kappa from 1e0: {:?}",
        worst.map(|v| format!("{v:.1e}"))
    );
    assert!(checked > 300, "too few cases checked: {checked}");
    assert!(
        report.is_empty(),
        "{} cases out of bound:\n{}",
        report.len(),
        report.join("\n")
    );
}
