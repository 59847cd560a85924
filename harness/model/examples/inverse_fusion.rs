//! Why the LDL^T inverse fuses each multiply with the add or subtract that
//! consumes it (docs/numerics.md, step 4): compares the inverse's quality as
//! a preconditioner, the refinement's contraction factor `||I - P A||_inf`
//! (A the binary32 matrix the engine receives, P its computed inverse, both
//! evaluated in f64), between `core_model::ldl_inverse` and the previous
//! order, which rounded each product before the add or subtract (kept here
//! as the reference for the comparison only). Problems: the
//! ill-conditioned generator family at cond(A') from 1e1 to 1e7.
//!
//! `cargo run --release -p ivisnav-model --example inverse_fusion [-- CASES]`

use ivisnav_model::core_model::{self, tri_index, CoreParams, ONE, PIVOT_REL};
use ivisnav_model::{fp32, generators, quantize};
use rand::SeedableRng;

/// The inverse with separately rounded products (the order before the
/// fused multiply-add): `a - l a` as `sub(a, mul(l, a))`, sums as
/// `add(s, mul(m, w))`.
fn separate_inverse(a_in: &[[u32; 6]; 6]) -> ([u32; 21], bool) {
    let mul = |x: u32, y: u32| fp32::mul(x, y).0;
    let add = |x: u32, y: u32| fp32::add(x, y).0;
    let sub = |x: u32, y: u32| fp32::sub(x, y).0;
    let gt = core_model::fp32_gt;
    let mut a = *a_in;
    let mut l = [[0u32; 6]; 6];
    let mut inv = [0u32; 6];
    let mut t = [0u32; 6];
    let mut singular = false;
    for k in 0..6 {
        t[k] = mul(a_in[k][k], PIVOT_REL);
        singular |= !gt(a[k][k], t[k]);
        inv[k] = fp32::div(ONE, a[k][k]).0;
        for i in k + 1..6 {
            l[i][k] = mul(a[i][k], inv[k]);
        }
        for j in k + 1..6 {
            for i in j..6 {
                let prod = if i == k + 1 && j == k + 1 {
                    mul(mul(a[i][k], a[i][k]), inv[k])
                } else {
                    mul(l[i][k], a[j][k])
                };
                a[i][j] = sub(a[i][j], prod);
            }
        }
    }
    let mut m = [[0u32; 6]; 6];
    for j in 0..6 {
        for i in j + 1..6 {
            let mut s = l[i][j];
            for k in j + 1..i {
                s = add(s, mul(l[i][k], m[k][j]));
            }
            m[i][j] = s ^ 0x8000_0000;
        }
    }
    let mut w = [[0u32; 6]; 6];
    for j in 0..6 {
        for k in j + 1..6 {
            w[k][j] = mul(m[k][j], inv[k]);
        }
    }
    let mut p = [0u32; 21];
    for i in 0..6 {
        for j in i..6 {
            let mut s = if i == j { inv[j] } else { w[j][i] };
            for k in j + 1..6 {
                s = add(s, mul(m[k][i], w[k][j]));
            }
            p[tri_index(i, j)] = s;
        }
    }
    (p, singular)
}

/// `||I - P A||_inf` in f64.
fn contraction(af: &[[u32; 6]; 6], p: &[u32; 21]) -> f64 {
    let a = |i: usize, j: usize| f64::from(f32::from_bits(af[i.max(j)][i.min(j)]));
    let pm = |i: usize, j: usize| f64::from(f32::from_bits(p[tri_index(i.min(j), i.max(j))]));
    (0..6)
        .map(|i| {
            (0..6)
                .map(|j| {
                    let e = if i == j { 1.0 } else { 0.0 };
                    (e - (0..6).map(|k| pm(i, k) * a(k, j)).sum::<f64>()).abs()
                })
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

fn main() {
    let cases: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3000);
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    // per decade of the target condition number: sum of ln(contraction)
    // fused, separate, count
    let mut per = [(0f64, 0f64, 0usize); 7];
    let mut ratios = Vec::new();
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
        let ne = core_model::normal_equations(&params, &s.input);
        let af = core_model::a_binary32(&ne.a_eng, params.a_fmt());
        let (pf, sf) = core_model::ldl_inverse(&af);
        let (ps, ss) = separate_inverse(&af);
        if sf.singular || ss {
            continue;
        }
        let (cf, cs) = (contraction(&af, &pf), contraction(&af, &ps));
        let d = (target.log10().floor() as usize).min(6);
        per[d].0 += cf.ln();
        per[d].1 += cs.ln();
        per[d].2 += 1;
        ratios.push(cf / cs);
    }
    println!("decade  cases  geomean ||I - P A||: fused  separate  ratio");
    for (d, (f, s, k)) in per.iter().enumerate() {
        if *k > 0 {
            let (gf, gs) = ((f / *k as f64).exp(), (s / *k as f64).exp());
            println!("1e{d}    {k:5}  {gf:27.3e}  {gs:8.3e}  {:.3}", gf / gs);
        }
    }
    ratios.sort_by(f64::total_cmp);
    if !ratios.is_empty() {
        let at = |q: usize| ratios[(ratios.len() - 1) * q / 100];
        println!(
            "per case fused / separate: 10th percentile {:.3}, median {:.3}, 90th percentile {:.3} ({} cases)",
            at(10),
            at(50),
            at(90),
            ratios.len()
        );
    }
}
