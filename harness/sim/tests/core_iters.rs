//! The pass counts are parameters: the datapath built with ITERS = 2 (the
//! convergence test from the second pass on) and ITERS_MAX = 4
//! (`ivisnav_core_i2`) against the bit-true model at `iters = 2,
//! max_iters = 4`, bit for bit and cycle for cycle, with the error bound of
//! docs/numerics.md over the passes applied, on bench-top samples and on
//! every case family; the small limit makes ill-conditioned images end at
//! it (ILL_COND with the last iterate), a path the default build (ITERS =
//! 3, ITERS_MAX = 20, tested by `core_datapath.rs` and `core_proptest.rs`)
//! reaches only rarely.

use ivisnav_model::benchtop;
use ivisnav_model::cases::{self, CaseFamily};
use ivisnav_model::core_model::{self, CoreParams};
use ivisnav_model::quantize;
use ivisnav_model::sensor::DEFAULT_F0_HZ;

mod common;
use common::Core;

const TOP: &str = "ivisnav_core_i2";

fn inv_len() -> usize {
    ivisnav_model::fpe::programs().expect("schedule")[0].len()
}

#[test]
fn two_pass_build_matches_the_model() {
    let two = CoreParams {
        iters: 2,
        max_iters: 4,
        ..CoreParams::default()
    };
    let three = CoreParams::default();
    let mut core = Core::new(TOP, 6, None);

    // bench-top samples: bits, latency, and exactly one pass (one
    // refinement step: 3 + 1 + 10 + 8 + 1 = 23 cycles) fewer than ITERS = 3
    let set = benchtop::generate(benchtop::DEFAULT_SEED);
    let mut latency = 0;
    for (k, (id, meas)) in set.sensor_samples().iter().enumerate().step_by(40) {
        let prob = meas.to_problem(DEFAULT_F0_HZ).expect("problem");
        let s = quantize::quantize(&prob, 6).expect("quantize");
        let (got, cycles) = core.run(&s.input);
        let want = core_model::run(&two, &s.input);
        assert_eq!(
            got, want,
            "bench-top sample {id} (#{k}): RTL and model differ"
        );
        assert_eq!(got.passes, 2, "bench-top sample {id}: passes");
        assert_eq!(
            cycles,
            core_model::latency(&two, &s.input, &want, inv_len()),
            "bench-top sample {id}: latency model"
        );
        let full = core_model::run(&three, &s.input);
        assert_eq!(
            core_model::latency(&three, &s.input, &full, inv_len()),
            cycles + 23,
            "bench-top sample {id}: one pass fewer"
        );
        latency = latency.max(cycles);
    }
    eprintln!("core ITERS = 2: bench-top subset bit-exact, latency {latency} cycles");

    // every family, with the two-pass bound where it applies
    let mut counts = std::collections::BTreeMap::new();
    for i in 0..300 {
        let seed = cases::case_seed(0x1752, i);
        let family =
            CaseFamily::from_index((i % CaseFamily::ALL.len() as u64) as u8).expect("family");
        let g = cases::generate(seed, family, 6);
        let Ok(s) = quantize::quantize(&g.problem, 6) else {
            continue;
        };
        let (got, cycles) = core.run(&s.input);
        let want = core_model::run(&two, &s.input);
        let what = format!("case {i} ({}, seed {seed:#x})", family.name());
        let outcome = cases::check(&two, family, &s.input, &got, &want)
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(
            cycles,
            core_model::latency(&two, &s.input, &want, inv_len()),
            "{what}: latency model"
        );
        // `check` fails a case above its bound (CheckFailure::Bound)
        *counts.entry(outcome.name()).or_insert(0) += 1;
        if got.flags.ill_conditioned {
            let at_limit = got.passes == two.max_iters;
            *counts
                .entry(if at_limit {
                    "ill: pass limit"
                } else {
                    "ill: refused"
                })
                .or_insert(0) += 1;
        }
    }
    eprintln!("core ITERS = 2: outcomes {counts:?}");
    // not vacuous: the bound was applied to a good share of the 300 cases
    // (139 measured), and the no-answer path ran (SINGULAR or a breakdown)
    assert!(
        counts.get("solved").copied().unwrap_or(0) >= 100,
        "too few bounded cases: {counts:?}"
    );
    assert!(
        counts.get("singular").copied().unwrap_or(0)
            + counts.get("breakdown").copied().unwrap_or(0)
            > 0,
        "no singular or breakdown case: {counts:?}"
    );
    assert!(
        counts.get("ill: pass limit").copied().unwrap_or(0) > 0,
        "no run reached the pass limit: {counts:?}"
    );
}
