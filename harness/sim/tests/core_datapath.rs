//! The core datapath (`rtl/core/ivisnav_core.v`, no bus) against the
//! bit-true model: every register-image bit of x, P, the flags and the pass
//! count, on the bench-top samples and on random problems at N = 6 and 8.

use ivisnav_model::benchtop;
use ivisnav_model::core_model::{self, CoreInput, CoreParams};
use ivisnav_model::generators::{self, rng};
use ivisnav_model::quantize;

mod common;
use common::Core;

fn inv_len() -> usize {
    ivisnav_model::fpe::programs().expect("schedule")[0].len()
}

fn check(core: &mut Core, params: &CoreParams, inp: &CoreInput, what: &str) -> u64 {
    let (got, cycles) = core.run(inp);
    let want = core_model::run(params, inp);
    assert_eq!(got, want, "{what}: RTL and model differ");
    assert_eq!(
        cycles,
        core_model::latency(params, inp, &want, inv_len()),
        "{what}: latency model"
    );
    cycles
}

#[test]
fn benchtop_samples_match_model() {
    let params = CoreParams::default();
    let mut core = Core::new("ivisnav_core", 6, None);
    let set = benchtop::generate(benchtop::DEFAULT_SEED);
    let samples = set.sensor_samples();
    let mut max_cycles = 0;
    for (k, (id, meas)) in samples.iter().enumerate().step_by(50) {
        let prob = meas
            .to_problem(ivisnav_model::sensor::DEFAULT_F0_HZ)
            .expect("problem");
        let s = quantize::quantize(&prob, 6).expect("quantize");
        let c = check(
            &mut core,
            &params,
            &s.input,
            &format!("bench-top sample {id} (#{k})"),
        );
        max_cycles = max_cycles.max(c);
    }
    let breakdown: Vec<String> = core_model::SEQUENCER_STATES
        .iter()
        .enumerate()
        .map(|(i, n)| format!("{n} {}", core.phase_cycles[i]))
        .collect();
    eprintln!(
        "core datapath: cycles per state (last sample): {}",
        breakdown.join(", ")
    );
    eprintln!("core datapath: bench-top subset bit-exact, latency {max_cycles} cycles");
    assert!(
        max_cycles <= 710,
        "latency {max_cycles} above the paper's 710"
    );
}

#[test]
fn random_problems_match_model_n6_and_n8() {
    for (top, n) in [("ivisnav_core", 6usize), ("ivisnav_core_n8", 8)] {
        let params = CoreParams {
            n,
            ..CoreParams::default()
        };
        let mut core = Core::new(top, n, None);
        let mut r = rng(11 + n as u64);
        let mut done = 0;
        let mut flagged = 0;
        let (mut diag, mut full) = (0, 0);
        for case in 0..400 {
            let g = match case % 4 {
                0 | 1 => generators::well_spread(&mut r),
                2 => generators::ill_conditioned(&mut r, 10f64.powf(2.0 + (case % 7) as f64)),
                _ => generators::random_rank_deficient(&mut r),
            };
            if g.problem.n() != n {
                continue;
            }
            // every other case with correlated noise: a full W, the
            // general P1 path (the generators' W is diagonal)
            let g = if case % 8 >= 4 {
                generators::with_correlated_weights(&g, 0.4)
            } else {
                g
            };
            let Ok(s) = quantize::quantize(&g.problem, n) else {
                continue;
            };
            let (got, cycles) = core.run(&s.input);
            let want = core_model::run(&params, &s.input);
            assert_eq!(
                got, want,
                "{top} case {case} ({:?}): RTL and model differ",
                g.family
            );
            assert_eq!(
                cycles,
                core_model::latency(&params, &s.input, &want, inv_len()),
                "{top} case {case}: latency model ({:?})",
                want.flags
            );
            if core_model::w_is_diagonal(&s.input) {
                diag += 1;
            } else {
                full += 1;
            }
            done += 1;
            flagged += usize::from(got.flags.no_answer() || got.flags.ill_conditioned);
        }
        eprintln!(
            "core datapath {top}: {done} random problems bit-exact ({flagged} flagged; W diagonal {diag}, full {full})"
        );
        assert!(done >= 20, "{top}: too few cases of N = {n}");
        assert!(
            diag >= 8 && full >= 8,
            "{top}: both P1 paths: {diag} / {full}"
        );
    }
}

/// The profile-guided build (`ModelOptions::pgo`: instrumented build,
/// training run, optimized build; harness/sim/src/pgo.rs) is the same
/// design: on images of every case family, bits and CYCLES equal the
/// bit-true model's and the plain build's. Nightly only (its two builds
/// cost `cargo test` about 45 s): the nightly workflow runs it on the
/// newest Verilator, and its fuzz shards run on the PGO builds of Debian's
/// (`--pgo on`), every case checked against the model.
#[test]
#[ignore = "nightly: cargo test --release -p ivisnav-sim --test core_datapath -- --include-ignored"]
fn pgo_build_matches_model() {
    use ivisnav_model::cases::{self, CaseFamily};
    use ivisnav_sim::datapath::Datapath;
    use ivisnav_sim::{Model, ModelOptions};
    let params = CoreParams::default();
    let opts = ModelOptions {
        clock: "i_clk".into(),
        pgo: true,
        ..ModelOptions::default()
    };
    let model = Model::with_options("ivisnav_core", &opts).expect("PGO build of ivisnav_core");
    let folder = model.library().parent().and_then(|d| d.file_name());
    assert_eq!(
        folder.map(|f| f.to_string_lossy().into_owned()).as_deref(),
        Some("ivisnav_core+pgo"),
        "not the PGO build: {}",
        model.library().display()
    );
    let mut pgo = Datapath::from_model(model, 6).expect("datapath");
    let mut plain = Datapath::new("ivisnav_core", 6, None).expect("plain build");
    let mut runs = 0;
    for i in 0..120u64 {
        let family = CaseFamily::from_index((i % 6) as u8).expect("family");
        let g = cases::generate(cases::case_seed(0x1760, i), family, 6);
        let Ok(s) = quantize::quantize(&g.problem, 6) else {
            continue;
        };
        let (out, cycles) = pgo.run(&s.input).expect("PGO run");
        let want = core_model::run(&params, &s.input);
        assert_eq!(out, want, "case {i}: PGO build and model differ");
        assert_eq!(
            cycles,
            core_model::latency(&params, &s.input, &want, inv_len()),
            "case {i}: latency"
        );
        assert_eq!(
            (out, cycles),
            plain.run(&s.input).expect("plain run"),
            "case {i}: PGO and plain builds differ"
        );
        runs += 1;
    }
    assert!(runs > 100, "only {runs} cases quantized");
}
