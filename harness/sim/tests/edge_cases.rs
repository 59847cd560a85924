//! Numerical edge cases through the full RTL top (`ivisnav_top`, N = 6, and
//! `ivisnav_top_n8`), driven by the ARM-side driver over AXI4-Lite.
//!
//! Every run is checked the two ways of the project: the register image the
//! RTL returns equals the bit-true model's, and the outcome is the one
//! docs/numerics.md ("Edge cases") documents:
//! - the outputs are clean: never NaN; all zero when SINGULAR or a
//!   breakdown (UNCERT without CERT);
//! - by the condition number kappa = cond(A') of the register image (the
//!   matrix the core actually sees, after the driver's equilibration):
//!   kappa <= 2^16 must be solved, unflagged, within the error bound of
//!   docs/numerics.md; kappa > 2^26 (kappa u > 4: no binary32 inverse is
//!   assured to contract) must carry a flag, unless the certificate proved
//!   this one's inverse contractive (CERT); in between any flag may be
//!   raised, and
//!   an unflagged result must still be within the bound
//!   (`cases::error_bound`: the contraction over the passes applied while
//!   kappa u <= 1/4, the convergence test's reach up to kappa u = 4);
//! - the driver turns the flags into typed errors or a warning.
//!
//! The cases are the list of issue 6: rank-deficient geometries (duplicated
//! beacons, coplanar directions, all beams through the origin, concurrent
//! beams), zero and near-zero weights, near-singular matrices around the
//! SINGULAR threshold, register images at full scale and at the
//! accumulators' worst case, estimates that overflow the x format, all-zero
//! y, extreme (but valid) scalings, and non-finite inputs.
//!
//! Every register image run through `run_checked` is binned into the
//! problem covergroup (family `edge_case`; the condition number is that of
//! the image's weighted rows) and the tests together leave their coverage
//! as `target/funcov/edge_cases.json` (and `.txt`), rewritten after each
//! run.

use ivisnav_model::core_model::{self, CoreFlags, CoreInput, CoreOutput, CoreParams};
use ivisnav_model::driver::{DriverError, Estimate, Estimator, Solver, Warning};
use ivisnav_model::fp32::is_nan;
use ivisnav_model::funcov::groups::{self, ProblemSample, PROBLEM};
use ivisnav_model::funcov::Coverage;
use ivisnav_model::generators::{self, rng};
use ivisnav_model::quantize::{self, QuantizeError};
use ivisnav_model::reference;
use ivisnav_model::sensor::{self, Problem};
use ivisnav_sim::axil::{AxiConfig, AxiLiteMaster};
use nalgebra::{DMatrix, DVector, Vector3, Vector6};
use rand::Rng;

mod common;
use common::funcov_out;

type Est = Estimator<AxiLiteMaster>;

/// The edge cases' coverage so far, over every test of this file.
static COVERAGE: std::sync::Mutex<Option<Coverage>> = std::sync::Mutex::new(None);

/// Bins one run of `inp` into [`COVERAGE`], saves it, and returns how
/// often the run's outcome has been hit so far.
fn record(inp: &CoreInput, out: &CoreOutput) -> u64 {
    let mut s = ProblemSample::of(
        groups::EDGE_FAMILY,
        &quantize::weighted_register_problem(inp),
    );
    let name = match outcome(&out.flags) {
        Outcome::Solved => "solved",
        Outcome::IllConditioned => "ill_conditioned",
        Outcome::Uncertified => "uncertified",
        Outcome::Overflow => "overflow",
        Outcome::Singular => "singular",
        Outcome::Breakdown => "breakdown",
    };
    s.outcome = Some(name.to_string());
    s.passes = Some(out.passes);
    // (a test that panicked holding the lock left whole counts behind)
    let mut guard = COVERAGE.lock().unwrap_or_else(|e| e.into_inner());
    let cov = guard.get_or_insert_with(groups::coverage);
    s.sample_into(cov)
        .expect("an edge case's bins are in the model");
    funcov_out::save("edge_cases", cov);
    cov.count(PROBLEM, "outcome", name).unwrap_or(0)
}

fn open(top: &str) -> Est {
    let mut m = AxiLiteMaster::open(top, AxiConfig::default()).expect("open top");
    m.reset(4).expect("reset");
    Estimator::new(m).expect("identify the core")
}

fn params(est: &Est) -> CoreParams {
    est.params()
}

/// The outcome of one register image: RTL bits checked against the model,
/// outputs checked clean.
fn run_checked(est: &mut Est, inp: &CoreInput, what: &str) -> CoreOutput {
    let raw = est.run_image(inp).expect("run");
    let want = core_model::run(&params(est), inp);
    assert_eq!(raw.out, want, "{what}: RTL and model differ");
    let out = raw.out;
    assert!(
        !out.x.iter().any(|v| is_nan(*v)) && !out.p.iter().any(|v| is_nan(*v)),
        "{what}: NaN in the outputs: {out:?}"
    );
    if out.flags.no_answer() {
        assert!(
            out.x == [0; 6] && out.p == [0; 21],
            "{what}: SINGULAR or a breakdown, but outputs not zero: {out:?}"
        );
    }
    record(inp, &out);
    out
}

/// The normwise error bound of docs/numerics.md ("Error bounds") against
/// the f64 solution of the register image (binary32 output rounding,
/// refinement contraction over ITERS passes, the fixed LSB of A and b);
/// None where kappa u > 1/4, beyond refinement's reach.
fn error_bound(kappa: f64, iters: usize) -> Option<f64> {
    ivisnav_model::cases::error_bound(kappa, iters)
}

/// What a run came to, for the tallies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Outcome {
    Solved,
    IllConditioned,
    Uncertified,
    Overflow,
    Singular,
    Breakdown,
}

fn outcome(f: &CoreFlags) -> Outcome {
    if f.singular {
        Outcome::Singular
    } else if f.breakdown() {
        Outcome::Breakdown
    } else if f.overflow {
        Outcome::Overflow
    } else if f.ill_conditioned {
        Outcome::IllConditioned
    } else if f.uncertified {
        Outcome::Uncertified
    } else {
        Outcome::Solved
    }
}

/// kappa = cond_2(A') of the register image, from the f64 reference on
/// its weighted rows (infinite when the reference finds it singular).
fn kappa_of(inp: &CoreInput) -> f64 {
    reference::condition(&quantize::weighted_register_problem(inp))
        .map(|c| if c.raw.is_nan() { f64::INFINITY } else { c.raw })
        .unwrap_or(f64::INFINITY)
}

/// The f64 reference solution of the register image.
fn ref_x(inp: &CoreInput) -> Option<Vector6<f64>> {
    reference::solve(&quantize::weighted_register_problem(inp))
        .ok()
        .map(|r| r.x)
}

/// Checks the documented outcome for kappa (module header) and returns it.
fn check_by_kappa(est: &mut Est, inp: &CoreInput, what: &str) -> (Outcome, f64) {
    let out = run_checked(est, inp, what);
    let kappa = kappa_of(inp);
    let o = outcome(&out.flags);
    if kappa <= 2f64.powi(16) {
        assert_eq!(
            o,
            Outcome::Solved,
            "{what}: kappa {kappa:.3e} must be solved"
        );
    }
    // beyond 2^26 no binary32 inverse is assured to contract: a run with
    // no flag there is one whose inverse the certificate proved
    // contractive (CERT)
    if kappa > 4.0 * 2f64.powi(24) {
        assert!(
            o != Outcome::Solved || out.flags.cert,
            "{what}: kappa {kappa:.3e} returned without a flag or the certificate"
        );
    }
    if let (Outcome::Solved, Some(bound)) = (o, error_bound(kappa, out.passes)) {
        let rx = ref_x(inp).expect("A' positive definite below 2^22");
        let x = out.x.map(|b| f64::from(f32::from_bits(b)));
        let den = rx.amax();
        let num = (0..6).fold(0f64, |m, j| m.max((x[j] - rx[j]).abs()));
        assert!(
            den == 0.0 || num / den <= bound,
            "{what}: error {:.3e} above the bound {bound:.3e} (kappa {kappa:.3e})",
            num / den
        );
    }
    (o, kappa)
}

fn problem(g: &[(Vector3<f64>, Vector3<f64>)], sigma: f64, x: &Vector6<f64>) -> Problem {
    let h = sensor::h_matrix(g);
    let n = g.len();
    let y = &h * x;
    Problem {
        h,
        y,
        w: DMatrix::from_diagonal_element(n, n, 1.0 / (sigma * sigma)),
    }
}

fn rates() -> Vector6<f64> {
    Vector6::new(0.3, -0.2, 0.5, 0.05, -0.1, 0.2)
}

/// An exactly rank-deficient problem: no answer from the core, SINGULAR
/// (proved) or a breakdown (UNCERT without CERT), and the driver's error
/// names which.
fn expect_singular(est: &mut Est, p: &Problem, what: &str) {
    let s = quantize::quantize(p, params(est).n).expect("quantize");
    let out = run_checked(est, &s.input, what);
    assert!(
        out.flags.no_answer(),
        "{what}: neither SINGULAR nor a breakdown: {out:?}"
    );
    match (out.flags.singular, est.estimate_scaled(&s)) {
        (true, Err(DriverError::Singular { cycles }))
        | (false, Err(DriverError::Breakdown { cycles })) => {
            assert!(cycles > 0 && cycles <= 710)
        }
        (_, other) => panic!("{what}: driver returned {other:?}"),
    }
    // rank deficient in float64 as well: the fallback refuses it too
    match est.estimate_problem(p) {
        Err(DriverError::Singular { .. }) => {}
        other => panic!("{what}: driver with its float64 fallback returned {other:?}"),
    }
}

#[test]
fn rank_deficient_geometries_are_singular() {
    let mut est = open("ivisnav_top");
    let mut r = rng(601);
    for trial in 0..8 {
        // duplicated beacon: two identical rows leave rank 5
        let mut g = generators::random_geometry(&mut r, 6);
        g[5] = g[4];
        expect_singular(&mut est, &problem(&g, 1e-3, &rates()), "duplicated beacon");
        // coplanar directions (all horizontal): the v_z column is zero
        let g: Vec<_> = (0..6)
            .map(|_| {
                let a: f64 = r.gen_range(0.0..std::f64::consts::TAU);
                let rhat = Vector3::new(a.cos(), a.sin(), 0.0);
                let rho = Vector3::new(r.gen_range(-1.0..1.0), r.gen_range(-1.0..1.0), -1.5);
                (rhat, rho)
            })
            .collect();
        expect_singular(&mut est, &problem(&g, 1e-3, &rates()), "coplanar");
        // every projection displacement at the origin: the w columns are zero
        let g: Vec<_> = generators::random_geometry(&mut r, 6)
            .into_iter()
            .map(|(rhat, _)| (rhat, Vector3::zeros()))
            .collect();
        expect_singular(&mut est, &problem(&g, 1e-3, &rates()), "all-origin");
        // all beams through one point (rank 3 in exact arithmetic)
        let g = loop {
            let g = generators::rank_deficient(&mut r, generators::Deficiency::Concurrent);
            if g.problem.n() == 6 {
                break g;
            }
        };
        expect_singular(&mut est, &g.problem, &format!("concurrent #{trial}"));
    }
}

#[test]
fn zero_and_near_zero_weights() {
    let mut est = open("ivisnav_top");
    let mut r = rng(602);
    let base = loop {
        let g = generators::random_geometry(&mut r, 6);
        let p = problem(&g, 1e-3, &rates());
        if kappa_of(&quantize::quantize(&p, 6).expect("quantize").input) < 1e3 {
            break p;
        }
    };
    // W = 0: the driver refuses before any register is written
    let mut p = base.clone();
    p.w.fill(0.0);
    match est.estimate_problem(&p) {
        Err(DriverError::Quantize(QuantizeError::ZeroWeight)) => {}
        other => panic!("W = 0: {other:?}"),
    }
    // one beam of six weighted zero: rank 5
    let mut p = base.clone();
    p.w[(5, 5)] = 0.0;
    expect_singular(&mut est, &p, "one zero weight of six");
    let s0 = quantize::quantize(&p, 6).expect("quantize");
    // a weight 2^-80 of the largest: the driver's row scaling moves it into
    // H (the row by 2^-40, below the Q1.31 LSB, so H's row and y_5 quantize
    // to zero): the core computes exactly what it does for a zero weight
    let mut q = base.clone();
    q.w[(5, 5)] = base.w[(0, 0)] * 2f64.powi(-80);
    let s1 = quantize::quantize(&q, 6).expect("quantize");
    assert_eq!(s1.input.h[5], [0; 6], "the row of a 2^-80 weight");
    let a = run_checked(&mut est, &s0.input, "zero weight");
    let b = run_checked(&mut est, &s1.input, "2^-80 weight");
    assert_eq!(a, b, "a 2^-80 weight must act as a zero weight");
    // a sweep of small weights on one beam: kappa grows as the weight
    // shrinks, and the documented outcome holds at every step
    let mut tally = Vec::new();
    for k in 0..=18 {
        let mut q = base.clone();
        q.w[(5, 5)] = base.w[(0, 0)] * 10f64.powf(-0.5 * k as f64);
        let s = quantize::quantize(&q, 6).expect("quantize");
        let (o, kappa) = check_by_kappa(&mut est, &s.input, &format!("weight 1e-{}", k / 2));
        tally.push((k, kappa, o));
    }
    for (k, kappa, o) in &tally {
        println!("weight 10^-{:.1}: kappa {kappa:.3e} {o:?}", 0.5 * *k as f64);
    }
    // N = 8 build, two of eight beams weighted zero: solved as the six others
    let mut est8 = open("ivisnav_top_n8");
    let mut checked = 0;
    for trial in 0..6 {
        let g = generators::random_geometry(&mut r, 8);
        let mut p = problem(&g, 1e-3, &rates());
        p.w[(2, 2)] = 0.0;
        p.w[(6, 6)] = 0.0;
        let keep = [0usize, 1, 3, 4, 5, 7];
        let reduced = Problem {
            h: DMatrix::from_fn(6, 6, |i, j| p.h[(keep[i], j)]),
            y: DVector::from_fn(6, |i, _| p.y[keep[i]]),
            w: DMatrix::from_diagonal_element(6, 6, 1e6),
        };
        let Ok(rref) = reference::solve(&reduced) else {
            continue;
        };
        let s = quantize::quantize(&p, 8).expect("quantize");
        let (o, kappa) = check_by_kappa(&mut est8, &s.input, &format!("two zero weights #{trial}"));
        if o != Outcome::Solved {
            continue;
        }
        let e = est8.estimate_scaled(&s).expect("estimate");
        // against the reduced problem's solution: the bound above plus the
        // Q1.31 input quantization, kappa 2^-28 (docs/numerics.md)
        let err = (e.x - rref.x).amax() / rref.x.amax();
        let bound = error_bound(kappa, e.passes).expect("kappa in reach") + kappa * 2f64.powi(-28);
        assert!(
            err <= bound,
            "two zero weights #{trial}: {err:.3e} > {bound:.3e}"
        );
        checked += 1;
    }
    assert!(
        checked >= 3,
        "only {checked} of 6 two-zero-weight trials were solved"
    );
}

#[test]
fn near_singular_sweep_around_the_threshold() {
    let mut est = open("ivisnav_top_n8");
    let mut r = rng(603);
    // target raw conditions from 1e3 to 1e10 in half decades; kappa is
    // measured on the register image, which the driver has equilibrated
    let mut bins: std::collections::BTreeMap<i32, [u32; 7]> = Default::default();
    for step in 6..=20 {
        let target = 10f64.powf(0.5 * step as f64);
        let mut done = 0;
        while done < 6 {
            let g = generators::ill_conditioned(&mut r, target);
            if g.problem.n() > 8 {
                continue;
            }
            let s = quantize::quantize(&g.problem, 8).expect("quantize");
            let (o, kappa) = check_by_kappa(&mut est, &s.input, &format!("target {target:.1e}"));
            let decade = if kappa.is_finite() {
                kappa.log10().floor() as i32
            } else {
                99
            };
            bins.entry(decade).or_default()[o as usize] += 1;
            // the driver's mapping of the flags
            match (o, est.estimate_scaled(&s)) {
                (Outcome::Singular, Err(DriverError::Singular { .. })) => {}
                (Outcome::Breakdown, Err(DriverError::Breakdown { .. })) => {}
                (Outcome::Overflow, Err(DriverError::Overflow { .. })) => {}
                (Outcome::IllConditioned, Ok(e)) => assert!(!e.warnings.is_empty()),
                (Outcome::Uncertified, Ok(e)) => {
                    assert!(e.warnings.contains(&Warning::Uncertified))
                }
                (Outcome::Solved, Ok(e)) => assert!(e.warnings.is_empty()),
                (o, e) => panic!("outcome {o:?} but the driver returned {e:?}"),
            }
            // with the float64 fallback: what the core flags is solved on
            // the processor side, exactly as the reference solves it,
            // unless float64 finds it rank deficient
            let fell_back = o != Outcome::Solved;
            match (
                fell_back,
                reference::solve(&g.problem),
                est.estimate_problem(&g.problem),
            ) {
                (false, _, Ok(e)) => assert_eq!(e.solver, Solver::Core),
                (true, Ok(r), Ok(e)) => {
                    assert_eq!(e.solver, Solver::Ps);
                    assert_eq!((e.x, e.p), (r.x, r.p));
                    assert!(e.warnings.is_empty());
                    bins.entry(decade).or_default()[6] += 1;
                }
                (true, Err(_), Err(DriverError::Singular { .. })) => {}
                (_, r, e) => panic!("outcome {o:?}, reference {r:?}, driver {e:?}"),
            }
            done += 1;
        }
    }
    println!(
        "kappa decade: solved / ill-conditioned / uncertified / overflow / singular / breakdown / solved on the PS"
    );
    for (d, c) in &bins {
        println!("1e{d}: {c:?}");
    }
}

fn diag_image(n: usize, h: i32, w: i32, y: i32) -> CoreInput {
    CoreInput {
        h: (0..n)
            .map(|i| {
                let mut row = [0i32; 6];
                if i < 6 {
                    row[i] = h;
                }
                row
            })
            .collect(),
        w: (0..n)
            .map(|i| (0..n).map(|j| if i == j { w } else { 0 }).collect())
            .collect(),
        y: (0..n).map(|i| if i < 6 { y } else { 0 }).collect(),
    }
}

#[test]
fn full_scale_register_images() {
    let mut est = open("ivisnav_top");
    let one = 1f32.to_bits();
    // H = -I, W = (1 - 2^-31) I, y = -1, all at full scale: A and b are
    // exactly 1 - 2^-31 on the diagonal and x' = 1 exactly; P rounds to I
    let inp = diag_image(6, i32::MIN, i32::MAX, i32::MIN);
    let out = run_checked(&mut est, &inp, "full-scale diagonal");
    assert_eq!(outcome(&out.flags), Outcome::Solved);
    assert_eq!(out.x, [one; 6], "x' must be exactly 1");
    for i in 0..6 {
        for j in i..6 {
            // off the diagonal the LDL^T recurrences give 0 or -0 (m_ij = -s
            // of a zero sum, docs/numerics.md): equal as numbers
            let want = if i == j { 1.0 } else { 0.0 };
            let got = f32::from_bits(out.p[core_model::tri_index(i, j)]);
            assert_eq!(got, want, "P[{i}][{j}]");
        }
    }
    // the accumulators' worst case: every word -1. G = W [H|y] reaches
    // +N and A = H^T G reaches -N^2, the format limits' design points
    // (docs/numerics.md: |G| <= N, |A| <= N^2); the model's exact integers
    // show they fit, and the RTL (bit-equal) flags the negative pivot
    let p = params(&est);
    let all = CoreInput {
        h: vec![[i32::MIN; 6]; 6],
        w: vec![vec![i32::MIN; 6]; 6],
        y: vec![i32::MIN; 6],
    };
    let ne = core_model::normal_equations(&p, &all);
    let (a, b) = (ne.a, ne.b);
    assert_eq!(
        ne.shift, 0,
        "full-scale words leave no room for the A shift"
    );
    let n2 = 36i128 << ne.fmt(&p).frac;
    assert!(a.iter().flatten().all(|v| *v == -n2), "A = -N^2 exactly");
    assert!(b.iter().all(|v| *v == -n2), "b = -N^2 exactly");
    let out = run_checked(&mut est, &all, "all words -1");
    assert!(out.flags.breakdown(), "{:?}", out.flags);
    // W = +max everywhere: A = +N^2 (1 - 2^-31) J, rank one, positive
    let pos = CoreInput {
        w: vec![vec![i32::MAX; 6]; 6],
        ..all.clone()
    };
    let a = core_model::normal_equations(&p, &pos).a;
    let top = a[0][0];
    assert!(top > 0 && a.iter().flatten().all(|v| *v == top));
    assert!(run_checked(&mut est, &pos, "rank-one full scale")
        .flags
        .no_answer());
    // random images at full scale: H and y words drawn from the extremes and
    // from anywhere, W diagonally dominant with the largest diagonal
    let mut r = rng(604);
    let pick = |r: &mut rand_chacha::ChaCha8Rng| match r.gen_range(0..4) {
        0 => i32::MIN,
        1 => i32::MAX,
        _ => r.gen(),
    };
    let mut outcomes = [0u32; 6];
    for t in 0..60 {
        let inp = CoreInput {
            h: (0..6)
                .map(|_| std::array::from_fn(|_| pick(&mut r)))
                .collect(),
            w: (0..6)
                .map(|i| {
                    (0..6)
                        .map(|j| {
                            if i == j {
                                i32::MAX
                            } else {
                                r.gen_range(-(1 << 27)..(1 << 27))
                            }
                        })
                        .collect()
                })
                .collect(),
            y: (0..6).map(|_| pick(&mut r)).collect(),
        };
        let (o, _) = check_by_kappa(&mut est, &inp, &format!("random full scale #{t}"));
        outcomes[o as usize] += 1;
    }
    println!(
        "random full-scale images: solved/ill/uncert/overflow/singular/breakdown {outcomes:?}"
    );
}

/// Every A shift s (docs/numerics.md, "Operation order", step 2: the
/// refinement's A and b at fraction A_FRAC + s, s = min(6, max(0, 46 - L)))
/// through both tops: random register images whose W is scaled down by 0
/// to 9 bits (A is linear in W, so each bit is one step of s), diagonal
/// or with correlated off-diagonal weights, and, for the smallest shifts
/// (|A| near N^2), one column of H near the all -1 vector under weights
/// near the all-ones matrix (the other columns random), until each of s =
/// 0..6 has a run that refines (not SINGULAR or a breakdown: the engine and P do not
/// depend on s, the passes and the certificate do); each run bit-exact
/// against the model and checked by its condition number
/// (`check_by_kappa`).
#[test]
fn every_a_shift_through_the_rtl() {
    for top in ["ivisnav_top", "ivisnav_top_n8"] {
        let mut est = open(top);
        let p = params(&est);
        let n = p.n;
        let mut r = rng(609);
        let mut seen = [0u32; core_model::A_SHIFT_MAX as usize + 1];
        for t in 0..4000 {
            if seen.iter().all(|&c| c > 0) {
                break;
            }
            let aligned = r.gen_bool(0.25);
            let col: usize = r.gen_range(0..6);
            let h: Vec<[i32; 6]> = (0..n)
                .map(|_| {
                    let mut row = [(); 6].map(|_| r.gen::<i32>());
                    if aligned {
                        row[col] = i32::MIN + r.gen_range(0..1 << 28);
                    }
                    row
                })
                .collect();
            let y: Vec<i32> = (0..n).map(|_| r.gen::<i32>() >> 2).collect();
            let down: u32 = if aligned { 0 } else { r.gen_range(0..10) };
            let rho: f64 = if aligned {
                r.gen_range(0.9..0.999)
            } else if r.gen_bool(0.5) {
                0.0
            } else {
                r.gen_range(0.3..0.95)
            };
            let diag = (r.gen_range(0.5..1.0) * 2f64.powi(31)) as i64 >> down;
            let off = (rho * diag as f64) as i64;
            let w: Vec<Vec<i32>> = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|k| if i == k { diag } else { off } as i32)
                        .collect()
                })
                .collect();
            let inp = CoreInput { h, w, y };
            let sh = core_model::normal_equations(&p, &inp).shift as usize;
            if seen[sh] > 0 {
                continue;
            }
            let (o, _) =
                check_by_kappa(&mut est, &inp, &format!("{top}: A shift {sh} (trial {t})"));
            if o != Outcome::Singular && o != Outcome::Breakdown {
                seen[sh] += 1;
            }
        }
        assert!(
            seen.iter().all(|&c| c > 0),
            "{top}: A shifts reached {seen:?}"
        );
    }
}

#[test]
fn an_estimate_beyond_the_x_format_saturates_with_overflow() {
    let mut est = open("ivisnav_top");
    let p = params(&est);
    // x'_5 = y_5 / H_55 = 2^14, beyond the x format's 2^X_INT
    let mut inp = diag_image(6, i32::MIN, i32::MAX, i32::MIN);
    inp.h[5][5] = -(1 << 17); // -2^-14
    let out = run_checked(&mut est, &inp, "x beyond the format");
    assert!(out.flags.overflow && !out.flags.singular, "{:?}", out.flags);
    // (the coverage saw it: the fuzz families never reach this bin)
    let hits = {
        let guard = COVERAGE.lock().unwrap_or_else(|e| e.into_inner());
        guard
            .as_ref()
            .and_then(|c| {
                c.cross_count(PROBLEM, "family_x_outcome", groups::EDGE_FAMILY, "overflow")
            })
            .unwrap_or(0)
    };
    assert!(hits >= 1, "the overflow run is not in the coverage");
    let xmax = 2f64.powi(p.x_int as i32);
    let x5 = f64::from(f32::from_bits(out.x[5]));
    assert_eq!(x5, xmax, "x_5 clamps to the format's bound");
    assert_eq!(&out.x[..5], &[1f32.to_bits(); 5], "the other channels");
    let s = quantize::Scaled {
        input: inp.clone(),
        col_exp: [0; 6],
        w_exp: 0,
        y_exp: 0,
        exact: quantize::register_problem(&inp),
    };
    match est.estimate_scaled(&s) {
        Err(DriverError::Overflow { .. }) => {}
        other => panic!("driver: {other:?}"),
    }
    // the same problem handed to the driver as numbers: its column scaling
    // brings H_55 to full scale, and x_5 = 2^14 comes back exactly
    let prob = quantize::register_problem(&inp);
    let e = est.estimate_problem(&prob).expect("estimate");
    assert_eq!(e.x[5], 2f64.powi(14));
    assert!(e.x.iter().take(5).all(|v| *v == 1.0), "{:?}", e.x);
}

/// The core's refinement passes on `inp` (the model's steps 3-5 of
/// docs/numerics.md, pass by pass): whether the correction `dx = P_fx r`
/// of any pass saturated in the x format.
fn some_dx_saturates(p: &CoreParams, inp: &CoreInput) -> bool {
    let ne = core_model::normal_equations(p, inp);
    let (a, b) = (&ne.a, &ne.b);
    let (pm, singular) = core_model::ldl_inverse(&core_model::a_binary32(&ne.a_eng, p.a_fmt()));
    assert_eq!(
        singular,
        core_model::Verdict::default(),
        "a diagonal image with nonzero pivots"
    );
    let (q_p, pfx) = core_model::p_fixed(&pm, p.x_fmt()).expect("finite P");
    let xf = p.x_fmt();
    let (mut x, mut prev) = ([0i128; 6], 0u128);
    for pass in 0..p.iters {
        let r = core_model::residual(a, b, &x, xf);
        let (q_r, rblk) = core_model::residual_block(&r);
        let (dx, ovf) = core_model::correction(&pfx, q_p, &rblk, q_r, ne.fmt(p), xf);
        if ovf {
            return true;
        }
        let this = dx.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        let xmax = x.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        if pass > 0 && core_model::step_refused(prev, this, xmax) {
            break;
        }
        for j in 0..6 {
            x[j] = (x[j] + dx[j]).clamp(xf.min_raw(), xf.max_raw());
        }
        prev = this;
    }
    false
}

/// OVERFLOW has two sources in the core (docs/numerics.md, "Edge cases"):
/// a correction dx beyond the x format, and x + dx beyond it. This image
/// has the second alone: x'_5 = b_5 / A_55 lies just above the format's
/// bound 2^X_INT, and binary32's rounding of P_55 = 1/A_55 (below the exact
/// inverse) puts pass 0's x'_5 just under it, so pass 0's dx is within the
/// format and a later pass's x + dx is not (no pass's dx saturates,
/// which the test checks). The image is found on the model:
/// the first H_55 = -(2^17 + k) for which both hold, with y_5 one LSB
/// beyond 2^12 H_55 (y_5 / H_55 - 2^12 = 2^-31 / |H_55|, about 2^18 LSBs of
/// the x format; P_55's rounding moves pass 0 by up to 2^-24 of 2^12, 2^23
/// LSBs, either way; A_55's and b_5's rounding in the A format move the
/// exact solution by up to about 2^-13 relative, which is why some k give
/// no OVERFLOW at all). On this build k = 8. The RTL must agree with the
/// model bit for bit and clamp x'_5.
#[test]
fn x_plus_dx_beyond_the_x_format_raises_overflow() {
    let mut est = open("ivisnav_top");
    let p = params(&est);
    let bound = 1i64 << (31 + p.x_int); // 2^X_INT in Q1.31 units of y / H
    let inp = (0..4096)
        .find_map(|k: i64| {
            let h = -((1i64 << 17) + k);
            let mut inp = diag_image(6, i32::MIN, i32::MAX, i32::MIN);
            inp.h[5][5] = h as i32;
            // y_5 = 2^X_INT H_55 - 1 LSB: |y_5 / H_55| just above 2^X_INT
            let y = ((bound * h) >> 31) - 1;
            inp.y[5] = i32::try_from(y).ok()?;
            let out = core_model::run(&p, &inp);
            (out.flags.overflow && !some_dx_saturates(&p, &inp)).then_some(inp)
        })
        .expect("an H_55 whose P_55 rounds below 1/A_55");
    let out = run_checked(&mut est, &inp, "x + dx beyond the format");
    assert!(out.flags.overflow && !out.flags.singular, "{:?}", out.flags);
    let xmax = 2f64.powi(p.x_int as i32);
    assert_eq!(f64::from(f32::from_bits(out.x[5])), xmax, "x_5 clamps");
}

#[test]
fn all_zero_y_gives_exactly_zero() {
    let mut est = open("ivisnav_top");
    let mut r = rng(605);
    for t in 0..10 {
        let g = generators::random_geometry(&mut r, 6);
        let p = problem(&g, 1e-3, &rates());
        let base = est.estimate_problem(&p).expect("estimate");
        let mut z = p.clone();
        z.y.fill(0.0);
        let s = quantize::quantize(&z, 6).expect("quantize");
        let out = run_checked(&mut est, &s.input, &format!("y = 0 #{t}"));
        assert_eq!(out.x, [0u32; 6], "x must be +0.0 exactly");
        assert_eq!(out.p, base.raw.out.p, "P does not depend on y");
        let e = est.estimate_scaled(&s).expect("estimate");
        assert!(e.x.iter().all(|v| *v == 0.0) && e.warnings.is_empty());
    }
    // y = 0 on a singular geometry: no answer (SINGULAR or a breakdown), still zeros
    let g: Vec<_> = generators::random_geometry(&mut r, 6)
        .into_iter()
        .map(|(rhat, _)| (rhat, Vector3::zeros()))
        .collect();
    let mut p = problem(&g, 1e-3, &rates());
    p.y.fill(0.0);
    expect_singular(&mut est, &p, "y = 0, all-origin");
}

fn estimate(est: &mut Est, p: &Problem) -> Estimate {
    est.estimate_problem(p).expect("estimate")
}

#[test]
fn extreme_scalings_are_handled_exactly() {
    let mut est = open("ivisnav_top");
    // the core's first answer: the driver's refinement asks for a precision
    // in standard deviations, which these scalings change (W by 2^b and y
    // by 2^c change the signal-to-noise ratio), so it may refine one copy
    // and not another; what is tested here is the scaling's exactness
    est.sigma_tol = f64::INFINITY;
    let mut r = rng(606);
    for t in 0..12 {
        let g = generators::random_geometry(&mut r, 6);
        let base = problem(&g, r.gen_range(1e-4..1e-2), &rates());
        let e0 = estimate(&mut est, &base);
        // powers of two far outside any physical range: H's columns by
        // 2^a_j, W by 2^b, y by 2^c. The register image is the same, and
        // x_j scales by 2^(c - a_j), P_ij by 2^(-b - a_i - a_j), exactly.
        let a: [i32; 6] = std::array::from_fn(|_| r.gen_range(-200..=200));
        let b: i32 = r.gen_range(-500..=500);
        let c: i32 = r.gen_range(-300..=300);
        let mut p = base.clone();
        for (j, aj) in a.iter().enumerate() {
            for i in 0..6 {
                p.h[(i, j)] = quantize::scale2(p.h[(i, j)], *aj);
            }
        }
        p.w = p.w.map(|v| quantize::scale2(v, b));
        p.y = p.y.map(|v| quantize::scale2(v, c));
        let s0 = quantize::quantize(&base, 6).expect("quantize");
        let s1 = quantize::quantize(&p, 6).expect("quantize");
        assert_eq!(
            s0.input, s1.input,
            "#{t}: the register image must not change"
        );
        let e1 = estimate(&mut est, &p);
        for j in 0..6 {
            assert_eq!(e1.x[j], quantize::scale2(e0.x[j], c - a[j]), "#{t} x[{j}]");
            for i in 0..6 {
                assert_eq!(
                    e1.p[(i, j)],
                    quantize::scale2(e0.p[(i, j)], -b - a[i] - a[j]),
                    "#{t} P[{i}][{j}]"
                );
            }
        }
    }
    // subnormal and near-overflow magnitudes (not powers of two): the driver
    // terminates, and the estimate is the unscaled one's within rounding
    let g = generators::random_geometry(&mut r, 6);
    let base = problem(&g, 1e-3, &rates());
    let e0 = estimate(&mut est, &base);
    for (kw, ky) in [
        (1e-300, 1e-300),
        (1e300, 1e-10),
        (1e-310, 1.0),
        (1.0, 1e-315),
    ] {
        let mut p = base.clone();
        p.w *= kw / base.w[(0, 0)];
        p.y *= ky;
        let e = estimate(&mut est, &p);
        let err = (e.x / ky - e0.x).amax() / e0.x.amax();
        // y and W at these scales keep at least 20 significant bits of
        // their (already scaled) values (1e-315 is subnormal: 2^-1046, with
        // 28 bits left), so the register image changes by at most 2^-20
        // relative and the estimate by kappa 2^-20 (kappa < 1e3 here)
        assert!(
            err < 1e3 * 2f64.powi(-20),
            "W x {kw:e}, y x {ky:e}: {err:e}"
        );
    }
}

#[test]
fn non_finite_inputs_are_typed_errors() {
    let mut est = open("ivisnav_top");
    let mut r = rng(607);
    let g = generators::random_geometry(&mut r, 6);
    let base = problem(&g, 1e-3, &rates());
    let mut p = base.clone();
    p.h[(2, 4)] = f64::NAN;
    match est.estimate_problem(&p) {
        Err(DriverError::Quantize(QuantizeError::NonFinite {
            what: "H",
            row: 2,
            col: 4,
        })) => {}
        other => panic!("NaN in H: {other:?}"),
    }
    let mut p = base.clone();
    p.w[(1, 3)] = f64::INFINITY;
    assert!(matches!(
        est.estimate_problem(&p),
        Err(DriverError::Quantize(QuantizeError::NonFinite {
            what: "W",
            ..
        }))
    ));
    let mut p = base;
    p.y[5] = f64::NEG_INFINITY;
    assert!(matches!(
        est.estimate_problem(&p),
        Err(DriverError::Quantize(QuantizeError::NonFinite {
            what: "y",
            ..
        }))
    ));
    // a wrong N for the build is refused, naming both counts
    let g = generators::random_geometry(&mut r, 9);
    let p = problem(&g, 1e-3, &rates());
    match est.estimate_problem(&p) {
        Err(DriverError::Quantize(e @ QuantizeError::WrongN { got: 9, want: 6 })) => {
            assert!(e.to_string().contains("9 rows") && e.to_string().contains("N = 6"));
        }
        other => panic!("N = 9 on the N = 6 build: {other:?}"),
    }
}
