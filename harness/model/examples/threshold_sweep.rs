//! The relative pivot threshold swept from 2^-18 to 2^-22 on the shipped
//! adaptive refinement (docs/numerics.md, "The core"): runs the bit-true
//! model over rank-deficient problems (which must all be flagged) and
//! ill-conditioned ones (kappa = cond(A') of the register image from 1e4 to
//! 1e8), and prints, per threshold, how many rank-deficient cases escape
//! the flag, and per decade of kappa how many are solved within the error
//! bound, refused or stopped at the pass limit (ILL_CONDITIONED), flagged
//! without an answer (SINGULAR or a breakdown), or solved outside the bound (a failure). The threshold's
//! choice on a larger sample, with the pivot and variance thresholds
//! apart: `examples/rank_escape.rs`.
//!
//! `cargo run --release -p ivisnav-model --example threshold_sweep [-- CASES]`

use ivisnav_model::cases::{self, CaseFamily, Outcome};
use ivisnav_model::core_model::{self, CoreParams};
use ivisnav_model::quantize;

fn main() {
    let cases_n: u64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(3000);
    let taus = [18, 19, 20, 21, 22];
    let tiny = |tau: i32| (2f32).powi(-tau).to_bits();
    let p6 = CoreParams::default();
    let p8 = CoreParams {
        n: 8,
        ..CoreParams::default()
    };
    // rank-deficient: every case must carry a flag
    let mut escaped = [0u32; 5];
    let mut rd_total = 0u32;
    for k in 0..cases_n {
        let g = cases::generate(cases::case_seed(11, k), CaseFamily::RankDeficient, 8);
        let params = if g.problem.h.nrows() > 6 { p8 } else { p6 };
        let Ok(s) = quantize::quantize(&g.problem, params.n) else {
            continue;
        };
        rd_total += 1;
        for (t, &tau) in taus.iter().enumerate() {
            let out = core_model::run_with(&params, &s.input, tiny(tau));
            if let Err(e) = cases::check(&params, CaseFamily::RankDeficient, &s.input, &out, &out) {
                escaped[t] += 1;
                if escaped[t] <= 3 {
                    eprintln!("tau {tau}: rank-deficient case {k} unflagged: {e}");
                }
            }
        }
    }
    println!("rank-deficient: {rd_total} cases (N = 6 and 8 builds)");
    for (t, &tau) in taus.iter().enumerate() {
        println!("  threshold 2^-{tau}: {} unflagged", escaped[t]);
    }
    // ill-conditioned: outcome per decade of kappa
    // [tau][decade 4..8][solved, ill, no answer (SINGULAR or a breakdown), overflow, unbounded, failed]
    let mut tally = [[[0u32; 6]; 5]; 5];
    let mut worst_unbounded = [(0f64, 0f64); 5];
    for k in 0..cases_n {
        let g = cases::generate(cases::case_seed(12, k), CaseFamily::IllConditioned, 8);
        let params = if g.problem.h.nrows() > 6 { p8 } else { p6 };
        let Ok(s) = quantize::quantize(&g.problem, params.n) else {
            continue;
        };
        let Ok(c) = ivisnav_model::reference::condition(&cases::quantized_problem(&s.input)) else {
            continue;
        };
        let dec = c.raw.log10().floor() as i32;
        if !(4..=8).contains(&dec) {
            continue;
        }
        let d = (dec - 4) as usize;
        for (t, &tau) in taus.iter().enumerate() {
            let out = core_model::run_with(&params, &s.input, tiny(tau));
            let slot = match cases::check(&params, CaseFamily::IllConditioned, &s.input, &out, &out)
            {
                Ok(Outcome::Solved { .. }) => 0,
                Ok(Outcome::IllConditioned) => 1,
                Ok(Outcome::Singular | Outcome::Breakdown) => 2,
                Ok(Outcome::Overflow) => 3,
                Ok(_) => {
                    // unflagged beyond the bound's reach: measure the error
                    if let Ok(rq) =
                        ivisnav_model::reference::solve(&cases::quantized_problem(&s.input))
                    {
                        let x = out.x.map(|b| f64::from(f32::from_bits(b)));
                        let den = rq.x.iter().fold(0f64, |m, v| m.max(v.abs()));
                        let num = (0..6).fold(0f64, |m, j| m.max((x[j] - rq.x[j]).abs()));
                        let e = num / den;
                        if e > worst_unbounded[t].0 {
                            worst_unbounded[t] = (e, c.raw);
                        }
                    }
                    4
                }
                Err(e) => {
                    eprintln!(
                        "tau {tau}: ill-conditioned case {k} (kappa {:.2e}): {e}",
                        c.raw
                    );
                    5
                }
            };
            tally[t][d][slot] += 1;
        }
    }
    println!("ill-conditioned, per decade of kappa: solved / ill_cond / no answer / overflow / unbounded / FAILED");
    for (t, &tau) in taus.iter().enumerate() {
        let row: Vec<String> = (0..5)
            .map(|d| {
                let v = tally[t][d];
                format!(
                    "1e{}: {}/{}/{}/{}/{}/{}",
                    d + 4,
                    v[0],
                    v[1],
                    v[2],
                    v[3],
                    v[4],
                    v[5]
                )
            })
            .collect();
        println!("  2^-{tau}: {}", row.join("  "));
        println!(
            "    worst unflagged beyond the bound: error {:.2e} at kappa {:.2e}",
            worst_unbounded[t].0, worst_unbounded[t].1
        );
    }
}
