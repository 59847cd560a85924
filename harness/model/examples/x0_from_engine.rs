//! The accuracy side of a latency step not yet built (docs/architecture.md,
//! "Where the remaining time goes": pass 0 from the engine). Today pass 0
//! is `x0 = P_fx b` on the MAC array; the alternative forms x0 in binary32
//! on the engine from the factors it already has, rounds it to the x
//! format, and lets the remaining ITERS - 1 passes refine it exactly as
//! now. This compares the two on the bit-true model's arithmetic:
//! - today: `core_model::run`;
//! - the alternative: the same normal equations, inverse, block P and
//!   passes 1.. (`core_model`'s own functions: `ldl_factors`,
//!   `inverse_from_factors`, `p_fixed`, `refine`), with pass 0 replaced by
//!   `z = M b` (`z_k = fma(m_kj, b_j, ...)` from `b_k`, j = 0..k),
//!   `c_k = inv_k z_k`, `x0_i = c_i + sum_k m_ki c_k` (k = i+1..6, the
//!   k = 5 term as `fma(m_5i z_5, inv_5, s)`), each line rounded once in
//!   binary32, then `f32_to_fix` to the x format.
//!
//! The error is the normwise error of the core tests (`core_model_accuracy`)
//! against the f64 solution of the quantized register image, per decade of
//! kappa = cond(A'); problems from the ill-conditioned generator family.
//!
//! `cargo run --release -p ivisnav-model --example x0_from_engine [-- CASES]`

// Index loops below mirror the documented formulas (z_k, x0_i, ...).
#![allow(clippy::needless_range_loop)]

use ivisnav_model::core_model::{self, CoreParams, PIVOT_REL};
use ivisnav_model::{fixed, fp32, generators, quantize, reference};
use rand::SeedableRng;

/// x with pass 0 formed in binary32 from the factors, and whether a flag
/// was raised (None if singular).
fn run_x0_engine(params: &CoreParams, input: &core_model::CoreInput) -> Option<([u32; 6], bool)> {
    let ne = core_model::normal_equations(params, input);
    let (afmt, xfmt) = (ne.fmt(params), params.x_fmt());
    let f = core_model::ldl_factors(
        &core_model::a_binary32(&ne.a_eng, params.a_fmt()),
        PIVOT_REL,
    );
    let (pm, singular) = core_model::inverse_from_factors(&f);
    if singular.singular {
        return None;
    }
    let (q_p, pfx) = core_model::p_fixed(&pm, xfmt)?;
    let mul = |x: u32, y: u32| fp32::mul(x, y).0;
    let fma = |x: u32, y: u32, z: u32| fp32::fma(x, y, z).0;
    let bf: Vec<u32> = ne.b.iter().map(|&v| fixed::fix_to_f32(v, afmt).0).collect();
    let mut z = [0u32; 6];
    for k in 0..6 {
        let mut s = bf[k];
        for j in 0..k {
            s = fma(f.m[k][j], bf[j], s);
        }
        z[k] = s;
    }
    let c: Vec<u32> = (0..6).map(|k| mul(f.inv[k], z[k])).collect();
    let mut flags = core_model::CoreFlags::default();
    let mut x = [0i128; 6];
    for i in 0..6 {
        let mut s = c[i];
        for k in i + 1..6 {
            s = if k == 5 {
                fma(mul(f.m[5][i], z[5]), f.inv[5], s)
            } else {
                fma(f.m[k][i], c[k], s)
            };
        }
        let (v, fl) = fixed::f32_to_fix(s, xfmt);
        flags.overflow |= fl.0 & (fp32::Flags::OF.0 | fp32::Flags::NV.0) != 0;
        x[i] = v;
    }
    // x0 is pass 0's correction: the guard of pass 1 compares against it
    let x0_max = x.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
    core_model::refine(params, &ne, (q_p, &pfx), &mut x, 1, x0_max, &mut flags);
    let xo = x.map(|v| fixed::fix_to_f32(v, xfmt).0);
    Some((xo, flags.overflow || flags.ill_conditioned))
}

/// Normwise error of binary32 `x` against `xr`, as in `core_model_accuracy`.
fn err(x: &[u32; 6], xr: &[f64]) -> f64 {
    let mut num: f64 = 0.0;
    let mut den: f64 = 0.0;
    for j in 0..6 {
        num = num.max((f64::from(f32::from_bits(x[j])) - xr[j]).abs());
        den = den.max(xr[j].abs());
    }
    num / den
}

fn main() {
    let cases: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3000);
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    // per decade of kappa: worst today, worst alternative, sum ln(today),
    // sum ln(alternative), count, flagged today, flagged alternative
    let mut per = [(0f64, 0f64, 0f64, 0f64, 0usize, 0usize, 0usize); 8];
    let mut same = 0usize;
    let mut total = 0usize;
    for case in 0..cases {
        let target = 10f64.powf(1.0 + 6.0 * ((case % 600) as f64 / 600.0));
        let g = generators::ill_conditioned(&mut r, target);
        let params = CoreParams {
            n: g.problem.n(),
            ..CoreParams::default()
        };
        let Ok(s) = quantize::quantize(&g.noise_free(), params.n) else {
            continue;
        };
        let Ok(rq) = reference::solve(&quantize::register_problem(&s.input)) else {
            continue;
        };
        let today = core_model::run(&params, &s.input);
        let Some((alt, alt_flag)) = run_x0_engine(&params, &s.input) else {
            continue;
        };
        if today.flags.no_answer() {
            continue;
        }
        let today_flag = today.flags.ill_conditioned || today.flags.overflow;
        let d = (rq.cond.log10().floor().max(0.0) as usize).min(7);
        let xr: Vec<f64> = rq.x.iter().copied().collect();
        let (et, ea) = (err(&today.x, &xr), err(&alt, &xr));
        let e = &mut per[d];
        e.5 += usize::from(today_flag);
        e.6 += usize::from(alt_flag);
        total += 1;
        same += usize::from(today.x == alt);
        if today_flag || alt_flag {
            continue;
        }
        e.0 = e.0.max(et);
        e.1 = e.1.max(ea);
        // a floor for exact solutions, so that the geometric mean is finite
        e.2 += et.max(1e-12).ln();
        e.3 += ea.max(1e-12).ln();
        e.4 += 1;
    }
    println!(
        "decade  cases   worst: x0 = P b   x0 from engine   geomean: x0 = P b   from engine   flagged (P b / engine)"
    );
    for (d, e) in per.iter().enumerate() {
        if e.4 + e.5 + e.6 > 0 {
            let k = e.4.max(1) as f64;
            println!(
                "1e{d}    {:5}   {:15.2e}   {:14.2e}   {:17.2e}   {:11.2e}   {} / {}",
                e.4,
                e.0,
                e.1,
                (e.2 / k).exp(),
                (e.3 / k).exp(),
                e.5,
                e.6
            );
        }
    }
    println!("x bit for bit the same in {same} of {total} solved problems");
}
