//! How the screen's lower limit 2^-21 was found (docs/numerics.md, "The
//! core"; the built 2^-19 is set by the refinement's rate: `soft_trigger`): runs the bit-true model's factorization with a pivot threshold
//! 2^-piv and a variance-inflation threshold 2^var (the shipped core uses
//! one constant for both), then its adaptive refinement, over
//! rank-deficient problems (N = 6 and 8 builds), and prints for each pair
//! how many escape every flag, and how many are caught only by the
//! refinement (ILL_CONDITIONED); then, on the ill-conditioned,
//! paper-like and weight-spread families, the outcomes per decade of
//! kappa from 1e5 to 1e8 (solved / ILL_COND / SINGULAR).
//!
//! `cargo run --release -p ivisnav-model --example rank_escape [-- CASES]`
//! (default 30000; `COMBOS=21/21,22/22` picks the pairs).
use ivisnav_model::cases::{self, CaseFamily};
use ivisnav_model::core_model::{self, CoreFlags, CoreParams};
use ivisnav_model::quantize;

fn run(p: &CoreParams, inp: &core_model::CoreInput, piv: i32, var: i32) -> (CoreFlags, usize) {
    let ne = core_model::normal_equations(p, inp);
    let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
    let f = core_model::ldl_factors(&af, (2f32).powi(-piv).to_bits());
    let (pm, sing) = core_model::inverse_from_factors(&f);
    let mut flags = CoreFlags {
        singular: sing.singular,
        ..Default::default()
    };
    // variance test at its own threshold: P_jj a0_jj >= 2^var
    for j in 0..6 {
        let pjj = f64::from(f32::from_bits(pm[core_model::tri_index(j, j)]));
        let ajj = f64::from(f32::from_bits(af[j][j]));
        if pjj * ajj >= 2f64.powi(var) || pjj.is_nan() {
            flags.singular = true;
        }
    }
    if flags.singular {
        return (flags, 0);
    }
    let Some((q_p, pfx)) = core_model::p_fixed(&pm, p.x_fmt()) else {
        flags.singular = true;
        return (flags, 0);
    };
    let mut x = [0i128; 6];
    let n = core_model::refine(p, &ne, (q_p, &pfx), &mut x, 0, 0, &mut flags);
    (flags, n)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n_cases: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(30000);
    let combos: Vec<(i32, i32)> = std::env::var("COMBOS")
        .map(|v| {
            v.split(',')
                .map(|c| {
                    let (a, b) = c.split_once('/').unwrap();
                    (a.parse().unwrap(), b.parse().unwrap())
                })
                .collect()
        })
        .unwrap_or(vec![(22, 22), (21, 21), (20, 20), (18, 18)]);
    let p6 = CoreParams::default();
    let p8 = CoreParams {
        n: 8,
        ..CoreParams::default()
    };
    let mut esc = vec![0u32; combos.len()];
    let mut ill = vec![0u32; combos.len()];
    let mut total = 0;
    for k in 0..n_cases {
        let g = cases::generate(cases::case_seed(21, k), CaseFamily::RankDeficient, 8);
        let p = if g.problem.h.nrows() > 6 { p8 } else { p6 };
        let Ok(s) = quantize::quantize(&g.problem, p.n) else {
            continue;
        };
        total += 1;
        for (c, &(piv, var)) in combos.iter().enumerate() {
            let (f, _) = run(&p, &s.input, piv, var);
            if !f.any() {
                esc[c] += 1;
            } else if !f.singular {
                ill[c] += 1;
            }
        }
    }
    println!("rank-deficient: {total}");
    for (c, &(piv, var)) in combos.iter().enumerate() {
        println!(
            "  piv 2^-{piv} var 2^{var}: unflagged {}  ill/ovf {}",
            esc[c], ill[c]
        );
    }
    // full-rank: solved share per decade
    for fam in [
        CaseFamily::IllConditioned,
        CaseFamily::PaperLike,
        CaseFamily::WeightSpread,
    ] {
        let mut t = vec![[[0u32; 3]; 10]; combos.len()];
        for k in 0..n_cases / 3 {
            let g = cases::generate(cases::case_seed(22, k), fam, 6);
            let Ok(s) = quantize::quantize(&g.problem, 6) else {
                continue;
            };
            let Ok(cq) = ivisnav_model::reference::condition(&cases::quantized_problem(&s.input))
            else {
                continue;
            };
            let d = (cq.raw.log10().floor() as i64).clamp(0, 9) as usize;
            for (c, &(piv, var)) in combos.iter().enumerate() {
                let (f, _) = run(&p6, &s.input, piv, var);
                let slot = if f.singular {
                    2
                } else if f.any() {
                    1
                } else {
                    0
                };
                t[c][d][slot] += 1;
            }
        }
        println!("{fam:?}: per decade solved/ill/singular");
        for (c, &(piv, var)) in combos.iter().enumerate() {
            let row: Vec<String> = (5..9).map(|d| format!("1e{d}: {:?}", t[c][d])).collect();
            println!("  {piv}/{var}: {}", row.join("  "));
        }
    }
}
