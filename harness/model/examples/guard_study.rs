//! The refinement's step guard and where the convergence test is read
//! (docs/numerics.md, "The core", step 5, and "Why a step that did not
//! halve is applied"), measured on the bit-true model's arithmetic: three
//! variants of the refinement on the same P_fx, A and b, per family and
//! decade of kappa = cond(A') of the register image:
//! - `halve`: a step that did not halve the last correction (above the
//!   noise floor) is refused and ends the run (the guard before);
//! - `grow/any`: only a correction that grew is refused; the convergence
//!   test is read after every applied step;
//! - `grow/halving`: only a correction that grew is refused; the test is
//!   read only after a step that halved the last correction (as built,
//!   `core_model::refine`).
//!
//! Printed per variant: the runs that converged within ITERS_MAX passes
//! (before the certificate's and the rank proof's flags: this is the
//! refinement alone, on every image whose binary32 P is finite), the
//! worst normwise error of those against the float64 solution of the
//! register image, and the largest pass count; then the three families'
//! sums per decade.
//!
//! `cargo run --release -p ivisnav-model --example guard_study [-- CASES [N]]`
//! (default 3000 per family, N = 6).
use ivisnav_model::cases;
use ivisnav_model::core_model::{self, CoreParams, NormalEquations};
use ivisnav_model::{fixed, reference};
use std::collections::BTreeMap;

#[derive(Clone, Copy)]
enum Variant {
    Halve,
    GrowAny,
    GrowHalving,
}

const VARIANTS: [(Variant, &str); 3] = [
    (Variant::Halve, "halve"),
    (Variant::GrowAny, "grow/any"),
    (Variant::GrowHalving, "grow/halving"),
];

/// The refinement from x = 0 with the variant's guard and test; x and
/// whether it converged, and the passes applied.
fn refine(
    p: &CoreParams,
    ne: &NormalEquations,
    q_p: i32,
    pfx: &[i128; 21],
    v: Variant,
) -> ([i128; 6], bool, usize) {
    let (xfmt, afmt) = (p.x_fmt(), ne.fmt(p));
    let mut x = [0i128; 6];
    let mut prev = 0u128;
    for pass in 0..p.max_iters {
        let r = core_model::residual(&ne.a, &ne.b, &x, xfmt);
        let (q_r, rb) = core_model::residual_block(&r);
        let (dx, _) = core_model::correction(pfx, q_p, &rb, q_r, afmt, xfmt);
        let m = dx.iter().map(|d| d.unsigned_abs()).max().unwrap_or(0);
        let xm = x.iter().map(|d| d.unsigned_abs()).max().unwrap_or(0);
        let slow = pass > 0 && core_model::step_slow(prev, m, xm);
        let refused = match v {
            Variant::Halve => slow,
            Variant::GrowAny | Variant::GrowHalving => {
                pass > 0 && core_model::step_refused(prev, m, xm)
            }
        };
        if refused {
            return (x, false, pass);
        }
        for j in 0..6 {
            x[j] = (x[j] + dx[j]).clamp(xfmt.min_raw(), xfmt.max_raw());
        }
        let may_stop = match v {
            Variant::GrowHalving => !slow,
            Variant::Halve | Variant::GrowAny => true,
        };
        if pass + 1 >= p.iters && may_stop && core_model::converged(prev, m, xm) {
            return (x, true, pass + 1);
        }
        prev = m;
    }
    (x, false, p.max_iters)
}

#[derive(Default, Clone, Copy)]
struct Cell {
    cases: u32,
    converged: u32,
    worst: f64,
    max_passes: usize,
}

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    let n = p.n;
    let mut sums: BTreeMap<usize, [Cell; 3]> = BTreeMap::new();
    for fam in cases::STUDY_FAMILIES {
        let mut t: BTreeMap<usize, [Cell; 3]> = BTreeMap::new();
        for im in cases::study_images(fam, n, cases_n) {
            let (s, qp, kappa) = (&im, &im.image, im.kappa);
            let Ok(rq) = reference::solve(qp) else {
                continue;
            };
            if !kappa.is_finite() {
                continue;
            }
            let d = s.decade();
            let ne = core_model::normal_equations(&p, &s.input);
            let pf = core_model::block_inverse(&p, &ne);
            let row = t.entry(d).or_default();
            for (vi, &(v, _)) in VARIANTS.iter().enumerate() {
                let c = &mut row[vi];
                c.cases += 1;
                let Some((q_p, pfx)) = pf else {
                    continue;
                };
                let (x, ok, passes) = refine(&p, &ne, q_p, &pfx, v);
                if !ok {
                    continue;
                }
                c.converged += 1;
                c.max_passes = c.max_passes.max(passes);
                let err = (0..6).fold(0f64, |m, j| {
                    let xj = f64::from(f32::from_bits(fixed::fix_to_f32(x[j], p.x_fmt()).0));
                    m.max((xj - rq.x[j]).abs())
                }) / rq.x.amax();
                c.worst = c.worst.max(err);
            }
        }
        println!("{fam} (N = {n}): per decade, variant converged/cases worst-error max-passes");
        for (d, row) in &t {
            let cells: Vec<String> = row
                .iter()
                .zip(VARIANTS.iter())
                .map(|(c, (_, name))| {
                    format!(
                        "{name} {}/{} {:.1e} {}",
                        c.converged, c.cases, c.worst, c.max_passes
                    )
                })
                .collect();
            println!("  1e{d}: {}", cells.join(" | "));
            let s = sums.entry(*d).or_default();
            for (si, c) in s.iter_mut().zip(row.iter()) {
                si.cases += c.cases;
                si.converged += c.converged;
                si.worst = si.worst.max(c.worst);
                si.max_passes = si.max_passes.max(c.max_passes);
            }
        }
    }
    println!("the three families (N = {n}):");
    for (d, row) in &sums {
        let cells: Vec<String> = row
            .iter()
            .zip(VARIANTS.iter())
            .map(|(c, (_, name))| format!("{name} {}/{} {:.1e}", c.converged, c.cases, c.worst))
            .collect();
        println!("  1e{d}: {}", cells.join(" | "));
    }
}
