//! A sweep of cond_eq (the Jacobi-equilibrated condition number of
//! H^T W H) from 1e0 to 1e12 through the RTL (`ivisnav_top_n8`), on the
//! ill-conditioned family at half-decade targets of cond (1e0 to 1e14: the
//! equilibrated cond is at most the raw one) and on the paper-like
//! family.
//!
//! Every case is checked two ways:
//! - the register image: the RTL bit for bit against the bit-true model,
//!   then `cases::check` (clean outputs, and within the error bound of
//!   docs/numerics.md against the f64 solution of the image, or the
//!   documented flag);
//! - end to end: the driver on the RTL and on the model give the same
//!   estimate (every refinement run included, so those images are bit-exact
//!   too, and CYCLES is the latency model's); a full-rank problem (float64
//!   solves it) never comes back `Singular`, and a core estimate is within
//!   1e-3 standard deviations of float64 on the original problem on every
//!   channel (docs/numerics.md, "Refinement on the core").
//!
//! `cargo test --release -p ivisnav-sim --test cond_sweep -- --nocapture`
//! prints the outcomes and the largest CYCLES per decade.

use std::collections::BTreeMap;

use ivisnav_model::cases::{self, CaseFamily};
use ivisnav_model::core_model::{self, CoreParams};
use ivisnav_model::driver::{DriverError, Estimator, Solver};
use ivisnav_model::generators::{self, rng};
use ivisnav_model::model_device::ModelDevice;
use ivisnav_model::quantize;
use ivisnav_model::reference;
use ivisnav_model::sensor::Problem;
use ivisnav_sim::axil::{AxiConfig, AxiLiteMaster};

#[derive(Default)]
struct Decade {
    cases: u32,
    core: u32,
    refined: u32,
    ps: u32,
    singular: u32,
    worst_sigma: f64,
    max_cycles: u32,
    max_image_cycles: u32,
    max_passes: usize,
}

#[test]
fn cond_sweep_1e0_to_1e12_through_the_rtl() {
    let n = 8;
    let mut rtl = {
        let mut m = AxiLiteMaster::open("ivisnav_top_n8", AxiConfig::default()).expect("open top");
        m.reset(4).expect("reset");
        Estimator::new(m).expect("identify the core")
    };
    let params = rtl.params();
    assert_eq!(
        params,
        CoreParams {
            n,
            ..CoreParams::default()
        },
        "the N = 8 top's CONFIG0/1 against the model's defaults"
    );
    let mut model = Estimator::new(ModelDevice::new(params)).expect("model");
    let mut r = rng(0xC0DE);
    let mut cases_run: Vec<(String, CaseFamily, Problem)> = Vec::new();
    for step in 0..=28 {
        let target = 10f64.powf(0.5 * step as f64);
        let mut k = 0;
        while k < 4 {
            let g = generators::ill_conditioned(&mut r, target);
            if g.problem.n() <= n {
                cases_run.push((
                    format!("ill_conditioned target {target:.1e} #{k}"),
                    CaseFamily::IllConditioned,
                    g.problem,
                ));
                k += 1;
            }
        }
    }
    for k in 0..40 {
        let rows = 6 + k % 3;
        let g = generators::paper_like(&mut r, rows);
        cases_run.push((format!("paper_like #{k}"), CaseFamily::PaperLike, g.problem));
    }
    let mut table: BTreeMap<i32, Decade> = BTreeMap::new();
    for (what, family, p) in &cases_run {
        let cond = reference::condition(p).expect("valid").equilibrated;
        let decade = if cond.is_finite() {
            cond.log10().floor() as i32
        } else {
            99
        };
        let d = table.entry(decade).or_default();
        d.cases += 1;
        // the register image: bits, then the documented outcome
        let s = quantize::quantize(p, n).expect("quantize");
        let raw = rtl.run_image(&s.input).expect("run");
        let got = raw.out;
        let want = core_model::run(&params, &s.input);
        assert_eq!(got, want, "{what}: RTL and model differ");
        // the latency limits of docs/architecture.md ("Latency"): a
        // problem with cond_eq <= 1e4 stops after the ITERS passes (the
        // nominal CONFIG2 figure, less N^2 - N for a diagonal W), and no
        // run takes more than CONFIG2 + (ITERS_MAX - ITERS) 23 + 7 cycles,
        // and 71 more with CERT
        let full = u64::from(rtl.nominal_cycles);
        let diag = full - (n * n - n) as u64;
        let w_diag = core_model::w_is_diagonal(&s.input);
        if cond <= 1e4 && !got.flags.any() {
            assert_eq!(got.passes, params.iters, "{what}: cond_eq {cond:.2e}");
            assert_eq!(
                u64::from(raw.cycles),
                if w_diag { diag } else { full },
                "{what}: CYCLES"
            );
        }
        // the longest run of the build (core_model::worst_over_nominal: every
        // pass to the limit, the last refused; with CERT the Newton step
        // and the certificate, and the pass limit given back for them)
        let limit = full + core_model::worst_over_nominal(&params, got.flags.cert);
        assert!(
            u64::from(raw.cycles) <= limit,
            "{what}: {} cycles, above {limit}",
            raw.cycles
        );
        d.max_image_cycles = d.max_image_cycles.max(raw.cycles);
        d.max_passes = d.max_passes.max(got.passes);
        if let Err(e) = cases::check(&params, *family, &s.input, &got, &want) {
            panic!("{what}: {e}");
        }
        // end to end
        let e_rtl = rtl.estimate_problem(p);
        let e_model = model.estimate_problem(p);
        assert_eq!(
            format!("{e_rtl:?}"),
            format!("{e_model:?}"),
            "{what}: the driver on the RTL and on the model"
        );
        let reference = reference::solve(p);
        match (e_rtl, &reference) {
            (Ok(e), Ok(r)) => {
                let sig = r.sigma();
                let by_sigma = (0..6)
                    .map(|j| (e.x[j] - r.x[j]).abs() / sig[j])
                    .fold(0.0, f64::max);
                match e.solver {
                    Solver::Core => {
                        assert!(by_sigma <= 1e-3, "{what}: {by_sigma:e} sigma off");
                        d.core += 1;
                        d.refined += u32::from(e.core_runs > 1);
                        d.worst_sigma = d.worst_sigma.max(by_sigma);
                    }
                    Solver::Ps => {
                        assert_eq!(e.x, r.x, "{what}");
                        d.ps += 1;
                    }
                }
                d.max_cycles = d.max_cycles.max(e.cycles);
            }
            (Err(DriverError::Singular { .. }), Err(_)) => d.singular += 1,
            (got, r) => panic!(
                "{what}: cond_eq {cond:.2e}: driver {got:?}, reference {:?}",
                r.as_ref().map(|r| r.x)
            ),
        }
    }
    println!(
        "cond_eq  cases  core  refined  ps  singular  worst sigma (core)  max passes  max CYCLES (one run)  max cycles (estimate)"
    );
    for (dec, d) in &table {
        println!(
            "1e{dec:<6} {:>5} {:>5} {:>8} {:>3} {:>9} {:>19.3e} {:>11} {:>21} {:>22}",
            d.cases,
            d.core,
            d.refined,
            d.ps,
            d.singular,
            d.worst_sigma,
            d.max_passes,
            d.max_image_cycles,
            d.max_cycles
        );
    }
    // the sweep reaches both ends
    let lo = *table.keys().next().expect("cases");
    let hi = *table.keys().rfind(|k| **k < 99).expect("cases");
    assert!(lo <= 1 && hi >= 12, "cond_eq decades 1e{lo} .. 1e{hi}");
}
