//! A sound in-core proof of numerical rank deficiency, as studied on the
//! bit-true model before it was built (issue 18, item 1; docs/design-log.md,
//! "A rank proof from P's column"). The core's proof
//! (`core_model::rank_deficient`, docs/numerics.md, "The rank proof") is
//! this one at T = 33 with A's diagonal word c in place of max|A|; this
//! example keeps the study's form, at four tolerances, and the boosted
//! pivots that are not built.
//!
//! The proof. Take the seed z = column c of P_fx (c: the row of the first
//! entry, in P's row-major upper-triangle order, whose biased exponent is
//! E_max), as raw words of the x format. One residual pass with b = 0
//! gives r = -A z exactly (A at the run's A shift), its block r_blk at q_r,
//! and the correction's product `acc = P_fx r_blk`, whose lane c is
//! `z . r_blk` (P_fx is symmetric). The Rayleigh quotient bounds the
//! smallest eigenvalue of the exact, symmetric, positive semidefinite image
//! `A_exact = H^T W H` (in the same LSB):
//!
//!   lambda_min(A_exact) <= z^T A_exact z / z^T z
//!                       <= (Q_up / 2^(2 Lz - 2)) + 6 delta,
//!
//! with `Q_up = (max(-acc_c, 0) + 3 2^Lz) 2^(8 q_r)` (r's rounding to
//! r_blk moves `z . r` by at most `sum |z_l| 2^(8 q_r - 1)`, which is at
//! most `3 2^(Lz + 8 q_r)`), `Lz` the bit length of max |z| (so that
//! `z^T z >= 2^(2 Lz - 2)`), and `delta` the certificate's per-entry bound
//! on `|A - A_exact|` (so `|A - A_exact|_2 <= 6 delta`). The run is proved
//! numerically rank deficient at tolerance 2^-T when that bound is at most
//! `2^(LA - 1 - T) - delta 2^-T`, with LA the bit length of max |A| (A's
//! words only): that is at most `2^-T max |A_exact|`. A sufficient test in
//! small integers, with `E = LA - 1 - T`, is the three conditions
//! `L(max(-acc_c, 0)) <= E + 2 Lz - 4 - 8 q_r`, `6 + 8 q_r <= E + Lz` and
//! `7 delta <= 2^(E - 1)`.
//!
//! Because the Rayleigh quotient is an upper bound on lambda_min whatever
//! z is, no image with `lambda_min(A_exact) > 2^-T max|A_exact|` (so none
//! with cond_2(A_exact) < 2^T) can ever be proved rank deficient. Its
//! strength comes from z's quality: the quotient's error is quadratic in
//! z's angle to the null vector, so binary32's P is enough. On most
//! rank-deficient images the bound is 2^-37 to 2^-40 of max|A|, where its
//! floor is the image's own rounding (the 6 delta term), while the
//! residual ratio `|A z| / |z|` of the same seeds reaches 2^-28 at best
//! (both printed).
//!
//! Printed: per family and decade of kappa (cond(A') of the register
//! image), the runs with a failed compare and a finite P, and the smallest
//! `log2(bound / max|A|)`; then, over rank-deficient images on both
//! builds, how many the seed proves at T = 30, 33, 36 and 40, and a check
//! of every proof against float64's lambda_min of the register image.
//! For the runs with a pivot or q_j not above +0 (no P today), the same
//! with a boosted factorization (`boosted_inverse`): how many get a finite
//! P, how many of those are certified, and how many proved at T = 33.
//!
//! `cargo run --release -p ivisnav-model --example rank_proof [-- CASES [RANKDEF]]`
//! (defaults 3000 per family and 30000 rank-deficient).
use ivisnav_model::cases::{self, CaseFamily};
use ivisnav_model::core_model::{self, CoreInput, CoreParams};
use ivisnav_model::{quantize, reference};

fn slen(v: i128) -> i32 {
    (128 - (v ^ (v >> 127)).leading_zeros()) as i32
}

struct Seed {
    /// log2 of the proved bound on lambda_min over max|A| (real, for the table)
    rel: f64,
    /// log2 of |A z| / (|z| max|A|), the residual ratio's bound
    ratio: f64,
    /// the integer test's verdict per T in TS
    proved: [bool; 4],
    /// lambda_min / max|A| of the register image in float64
    f64_rel: f64,
}

const TS: [i32; 4] = [30, 33, 36, 40];

/// The seed's proof on a run whose compares failed and whose P is finite
/// (None otherwise).
fn seed(p: &CoreParams, inp: &CoreInput) -> Option<Seed> {
    let ne = core_model::normal_equations(p, inp);
    let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
    let (pm, verdict) = core_model::ldl_inverse(&af);
    if verdict.nonpositive || !verdict.singular {
        return None;
    }
    seed_from(p, inp, &ne, &pm)
}

/// The seed's proof with P given (the engine's, or a boosted one).
#[allow(clippy::needless_range_loop)]
fn seed_from(
    p: &CoreParams,
    inp: &CoreInput,
    ne: &core_model::NormalEquations,
    pm: &[u32; 21],
) -> Option<Seed> {
    let xfmt = p.x_fmt();
    let (_, pfx) = core_model::p_fixed(pm, xfmt)?;
    // the shipped proof's seed and test pass; only the bound differs
    let core_model::RankTerms {
        z,
        lz,
        r,
        q_r,
        acc_c,
        ..
    } = core_model::rank_terms(p, ne, pm, &pfx);
    let la = ne.a.iter().flatten().map(|&v| slen(v)).max().unwrap_or(0);
    let amax =
        ne.a.iter()
            .flatten()
            .map(|v| v.unsigned_abs())
            .max()
            .unwrap_or(0) as f64;
    let s = ne.shift as i32;
    let delta = 0.5 + (p.n as f64) * (2f64).powi(p.a_fmt().frac + s - p.g_fmt().frac - 1);
    // real-valued bound, for the table
    let q_up = ((-acc_c).max(0) as f64 + 3.0 * (2f64).powi(lz)) * (2f64).powi(8 * q_r);
    let bound = q_up / (2f64).powi(2 * lz - 2) + 6.0 * delta;
    let lq = slen((-acc_c).max(0));
    let mut proved = [false; 4];
    for (pi, &t) in TS.iter().enumerate() {
        let e = la - 1 - t;
        proved[pi] = lq <= e + 2 * lz - 4 - 8 * q_r
            && 6 + 8 * q_r <= e + lz
            && 7.0 * delta <= (2f64).powi(e - 1);
    }
    // |A z| in A's LSB times z's raw units: r's raw words (r = -A z exactly)
    let az = r.iter().map(|&v| (v as f64).powi(2)).sum::<f64>().sqrt();
    let zn = z.iter().map(|&v| (v as f64).powi(2)).sum::<f64>().sqrt();
    // float64: lambda_min of the register image's normal matrix over max|A|
    let qp = cases::quantized_problem(inp);
    let cond = reference::condition(&qp).ok()?;
    let sv = cond.singular_values;
    let f64_rel = (sv[5] * sv[5]) / (sv[0] * sv[0]);
    Some(Seed {
        rel: (bound / amax).log2(),
        ratio: (az / zn / amax).log2(),
        proved,
        f64_rel,
    })
}

/// The engine's factorization with boosted pivots
/// (`core_model::ldl_factors_boosted`), and its inverse.
fn boosted_inverse(af: &[[u32; 6]; 6]) -> Option<([u32; 21], bool)> {
    // the boost's threshold 2^-21: the screen's when this study was run and
    // quoted (docs/design-log.md, "A rank proof from P's column"); the
    // built screen is now fpe::PIVOT_REL, 2^-19
    let (f, boosted) = core_model::ldl_factors_boosted(af, (2f32).powi(-21).to_bits())?;
    let (pm, _) = core_model::inverse_from_factors(&f);
    Some((pm, boosted))
}

/// What a boosted factorization gives a run whose pivot is not positive
/// today: None when it is not such a run; else (P finite, certified,
/// the seed's proof at T = 33, that proof above float64's lambda_min).
fn boosted_run(p: &CoreParams, inp: &CoreInput) -> Option<(bool, bool, bool, bool)> {
    let ne = core_model::normal_equations(p, inp);
    let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
    let (_, verdict) = core_model::ldl_inverse(&af);
    if !verdict.nonpositive {
        return None;
    }
    let Some((pm, _)) = boosted_inverse(&af) else {
        return Some((false, false, false, false));
    };
    let Some((q_p, pfx)) = core_model::p_fixed(&pm, p.x_fmt()) else {
        return Some((false, false, false, false));
    };
    let cert = core_model::certified(p, &ne, q_p, &pfx, core_model::p_e_max(&pm));
    let sd = seed_from(p, inp, &ne, &pm);
    let proved = sd.as_ref().is_some_and(|sd| sd.proved[1]);
    let bad = sd.is_some_and(|sd| sd.proved[1] && sd.f64_rel > (2f64).powi(-33));
    Some((true, cert, proved, bad))
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let per_family: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(3000);
    let rankdef: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(30000);
    let p6 = CoreParams::default();
    let p8 = CoreParams {
        n: 8,
        ..CoreParams::default()
    };
    for fam in [
        CaseFamily::IllConditioned,
        CaseFamily::PaperLike,
        CaseFamily::WeightSpread,
    ] {
        let mut t: std::collections::BTreeMap<usize, (u32, f64, f64, [u32; 4])> =
            Default::default();
        // runs with a pivot not above +0: [runs, boosted P finite, certified, proved at 2^-33]
        let mut nb: std::collections::BTreeMap<usize, [u32; 4]> = Default::default();
        for k in 0..per_family {
            let g = cases::generate(cases::case_seed(31, k), fam, 6);
            let Ok(s) = quantize::quantize(&g.problem, 6) else {
                continue;
            };
            let qp = cases::quantized_problem(&s.input);
            let kappa = reference::condition(&qp).map_or(f64::INFINITY, |c| c.raw);
            let d = if kappa.is_finite() {
                (kappa.log10().floor() as i64).clamp(0, 19) as usize
            } else {
                19
            };
            if let Some((fin, cert, proved, _)) = boosted_run(&p6, &s.input) {
                let e = nb.entry(d).or_insert([0; 4]);
                e[0] += 1;
                e[1] += u32::from(fin);
                e[2] += u32::from(cert);
                e[3] += u32::from(proved);
            }
            if let Some(sd) = seed(&p6, &s.input) {
                let e = t
                    .entry(d)
                    .or_insert((0, f64::INFINITY, f64::INFINITY, [0; 4]));
                e.0 += 1;
                e.1 = e.1.min(sd.rel);
                e.2 = e.2.min(sd.ratio);
                for i in 0..4 {
                    e.3[i] += u32::from(sd.proved[i]);
                }
            }
        }
        println!("{fam}: kappa  failed-compare runs  min log2(RQ bound / max|A|)  min log2(|Az|/|z|/max|A|)  proved at T = 30/33/36/40");
        for (d, (n, rel, ratio, pr)) in t {
            println!("  1e{d:<3} {n:>6} {rel:>8.1} {ratio:>8.1}   {pr:?}");
        }
        println!("  boosted pivots (runs with a pivot not above +0 today): kappa  runs  P finite  certified  proved at T = 33");
        for (d, e) in nb {
            println!("  1e{d:<3} {:>6} {:>6} {:>6} {:>6}", e[0], e[1], e[2], e[3]);
        }
    }
    for (n, p) in [(6usize, p6), (8, p8)] {
        let (mut images, mut runs, mut proved, mut bad) = (0u32, 0u32, [0u32; 4], 0u32);
        let mut bst = [0u32; 4];
        // (bad counts the proofs above float64 of both the seeds and the boosted runs)
        let mut worst: f64 = f64::NEG_INFINITY;
        // runs by floor(-log2(bound / max|A|)), 20 .. 49
        let mut hist = [0u32; 60];
        let mut best_ratio: f64 = f64::INFINITY;
        for k in 0..rankdef {
            let g = cases::generate(cases::case_seed(21, k), CaseFamily::RankDeficient, n);
            if g.problem.h.nrows() != n {
                continue;
            }
            let Ok(s) = quantize::quantize(&g.problem, n) else {
                continue;
            };
            images += 1;
            if let Some((fin, cert, pr, wrong)) = boosted_run(&p, &s.input) {
                bad += u32::from(wrong);
                bst[0] += 1;
                bst[1] += u32::from(fin);
                bst[2] += u32::from(cert);
                bst[3] += u32::from(pr);
            }
            let Some(sd) = seed(&p, &s.input) else {
                continue;
            };
            runs += 1;
            hist[((-sd.rel).floor().clamp(0.0, 59.0)) as usize] += 1;
            best_ratio = best_ratio.min(sd.ratio);
            worst = worst.max(sd.rel);
            for i in 0..4 {
                if sd.proved[i] {
                    proved[i] += 1;
                    // float64's lambda_min of the image is at its own
                    // rounding level here; a proof above 2^-T of it would
                    // contradict the theorem
                    if sd.f64_rel > (2f64).powi(-TS[i]) {
                        bad += 1;
                    }
                }
            }
        }
        println!(
            "rank_deficient, N = {n}: {images} images, {runs} runs with a failed compare and a finite P; proved at T = 30/33/36/40: {proved:?}; largest log2(bound / max|A|) {worst:.1}; proofs above float64's lambda_min: {bad}"
        );
        println!(
            "  runs by floor(-log2(bound / max|A|)) from 20 to 49: {:?}",
            &hist[20..50]
        );
        println!(
            "  boosted pivots: {} images with a pivot not above +0, P finite for {}, certified {}, proved at T = 33 {}",
            bst[0], bst[1], bst[2], bst[3]
        );
        println!("  the residual ratio |A z| / (|z| max|A|) of the same seeds: at least 2^{best_ratio:.1}");
    }
}
