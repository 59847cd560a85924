//! The driver over the paper-like and spread-weight families, per decade of
//! cond_eq (the Jacobi-equilibrated condition number of H^T W H), on the
//! bit-true model behind the register bus (`ModelDevice`; the RTL is bit
//! for bit the model: harness/sim/tests/core_proptest.rs runs the same
//! families through it).
//!
//! What it asserts (docs/numerics.md, "The processor-side fallback"):
//! - no full-rank problem (one float64 solves: `reference::solve` is `Ok`)
//!   comes back `Singular`, and none is lost to another error;
//! - an estimate of the fallback (`Solver::Ps`) is the reference's
//!   solution, and comes only after a run flag;
//! - an estimate of the core (`Solver::Core`) comes from a run with no flag,
//!   and is within 1e-3 standard deviations of float64 on the original
//!   problem on every channel (the end-to-end target), and within
//!   the driver's a-posteriori bound `driver::error_in_sigmas`.
//!
//! It prints the table the issue asks for: per decade, the share the core
//! solved, the worst normwise error of x against float64 on the original
//! problem, and the worst |x_j - x_f64,j| / sigma_j. Run it with
//! `cargo test --release -p ivisnav-model --test fallback_range --
//! --nocapture`; `IVISNAV_FALLBACK_CASES=2000` for the figure of the note
//! (default 300 per family), `IVISNAV_FALLBACK_CSV=FILE` to also write the
//! problems as a problem-level CSV for `ivisnav solve --input FILE`.

use std::collections::BTreeMap;

use ivisnav_model::cases::{self, CaseFamily};
use ivisnav_model::core_model::CoreParams;
use ivisnav_model::csvio;
use ivisnav_model::driver::{error_in_sigmas, DriverError, Estimator, Solver, MAX_CORE_RUNS};
use ivisnav_model::model_device::ModelDevice;
use ivisnav_model::reference;

#[derive(Default)]
struct Decade {
    cases: u32,
    core: u32,
    ps: u32,
    singular: u32,
    worst_norm: f64,
    worst_sigma: f64,
    refined: u32,
    worst_p: f64,
    worst_p_bound: f64,
}

#[test]
fn no_full_rank_problem_is_refused() {
    let per_family: u64 = std::env::var("IVISNAV_FALLBACK_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    let n = 8;
    let mut est = Estimator::new(ModelDevice::new(CoreParams {
        n,
        ..CoreParams::default()
    }))
    .expect("driver");
    let mut table: BTreeMap<(CaseFamily, i32), Decade> = BTreeMap::new();
    let mut csv = Vec::new();
    for family in [CaseFamily::PaperLike, CaseFamily::WeightSpread] {
        for i in 0..per_family {
            let seed = cases::case_seed(0xFA11, i) ^ u64::from(family.index());
            let g = cases::generate_rows(seed, family, 6, n);
            let p = &g.problem;
            let what = format!("{family} #{i} (seed {seed:#x})");
            let cond = reference::condition(p).expect("valid problem").equilibrated;
            let decade = if cond.is_finite() {
                cond.log10().floor() as i32
            } else {
                99
            };
            let d = table.entry((family, decade)).or_default();
            d.cases += 1;
            let reference = reference::solve(p);
            match (est.estimate_problem(p), &reference) {
                (Ok(e), Ok(r)) => {
                    // SINGULAR, OVERFLOW, ILL_COND or UNCERT
                    let flagged = e.raw.out.flags.any();
                    match e.solver {
                        Solver::Core => {
                            assert!(!flagged, "{what}: a core estimate after a flag");
                            d.core += 1;
                            d.refined += u32::from(e.core_runs > 1);
                        }
                        Solver::Ps => {
                            assert!(
                                flagged || e.core_runs == MAX_CORE_RUNS,
                                "{what}: the fallback without a flag or refinement (cond {cond:.2e}, runs {}, passes {}, p_bound {:e})",
                                e.core_runs, e.raw.out.passes, e.p_bound
                            );
                            assert_eq!((e.x, e.p), (r.x, r.p), "{what}");
                            d.ps += 1;
                        }
                    }
                    let norm = (e.x - r.x).norm() / r.x.norm().max(f64::MIN_POSITIVE);
                    let sig = r.sigma();
                    let by_sigma = (0..6)
                        .map(|j| (e.x[j] - r.x[j]).abs() / sig[j])
                        .fold(0.0, f64::max);
                    // the driver's a-posteriori bound, with the exact P:
                    // Cauchy-Schwarz bounds the distance of e.x, and of the
                    // reference's own x, from the least-squares solution;
                    // the triangle inequality adds them. Both are evaluated
                    // in f64: the residual of row i is off by at most about
                    // N eps (|y_i| + sum_j |H_ij x_j|), sqrt(W_ii) times
                    // that in sigmas, and sqrt(N) rows add up (the floor)
                    let bound = error_in_sigmas(p, &e.x, &r.p) + error_in_sigmas(p, &r.x, &r.p);
                    let nf = p.n() as f64;
                    let floor = (0..p.n())
                        .map(|i| {
                            let hx: f64 = (0..6).map(|j| (p.h[(i, j)] * r.x[j]).abs()).sum();
                            nf * f64::EPSILON * (p.y[i].abs() + hx) * p.w[(i, i)].sqrt()
                        })
                        .fold(0.0, f64::max)
                        * nf.sqrt();
                    assert!(
                        by_sigma <= bound * (1.0 + 1e-6) + floor,
                        "{what}: {by_sigma:e} sigma, bound {bound:e} + floor {floor:e}"
                    );
                    // the end-to-end target of the issue: 1e-3 sigma on
                    // every channel (the driver refines to INPUT_SIGMA_TOL
                    // by the core's P, whose error is about kappa 2^-24)
                    assert!(by_sigma <= 1e-3, "{what}: {by_sigma:e} sigma off");
                    // P against float64's, within the driver's bound plus
                    // the reference's own error (its Cholesky inverse:
                    // about n eps cond(A) relative, 64 n eps cond here)
                    let spec = |m: nalgebra::Matrix6<f64>| m.singular_values().max();
                    let p_err = spec(e.p - r.p) / spec(e.p);
                    let allowance = 64.0 * 6.0 * f64::EPSILON * r.cond;
                    assert!(
                        p_err <= e.p_bound * (1.0 + 1e-6) + allowance,
                        "{what}: P off by {p_err:e}, bound {:e} + {allowance:e}",
                        e.p_bound
                    );
                    d.worst_p = d.worst_p.max(p_err);
                    d.worst_p_bound = d.worst_p_bound.max(e.p_bound);
                    d.worst_norm = d.worst_norm.max(norm);
                    d.worst_sigma = d.worst_sigma.max(by_sigma);
                }
                (Err(DriverError::Singular { .. }), Err(_)) => d.singular += 1,
                (got, r) => panic!(
                    "{what}: cond_eq {cond:.2e}: driver {got:?}, reference {:?}",
                    r.as_ref().map(|r| r.x)
                ),
            }
            csv.push((csv.len() as u64, p.clone()));
        }
    }
    println!(
        "family         cond_eq  cases  core  refined    ps  singular  worst |dx|/|x|  worst |dx_j|/sigma_j  worst |dP|/|P|  worst P bound"
    );
    for ((family, dec), d) in &table {
        println!(
            "{:<14} 1e{dec:<5} {:>5} {:>5} {:>8} {:>5} {:>9} {:>15.3e} {:>21.3e} {:>15.3e} {:>14.3e}",
            family.name(),
            d.cases,
            d.core,
            d.refined,
            d.ps,
            d.singular,
            d.worst_norm,
            d.worst_sigma,
            d.worst_p,
            d.worst_p_bound
        );
    }
    let total: u32 = table.values().map(|d| d.cases).sum();
    assert_eq!(u64::from(total), 2 * per_family);
    if let Some(path) = std::env::var_os("IVISNAV_FALLBACK_CSV") {
        csvio::write_problem(std::path::Path::new(&path), &csv).expect("write the CSV");
    }
}
