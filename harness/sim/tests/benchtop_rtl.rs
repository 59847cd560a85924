//! The main regression: every sample of `vectors/benchtop.csv` through the
//! full RTL top (`ivisnav_top`: AXI4-Lite slave, register file, datapath),
//! driven by the ARM-side driver over the AXI4-Lite master.
//!
//! Checks (docs/numerics.md, "Error bounds"):
//! - every sample's register image (x, P, flags, passes) equals the bit-true
//!   model's: 0 mismatches;
//! - percent error on v_z and w_z against the f64 reference, on moving
//!   samples, <= 0.05 % (the paper: < 0.8 %);
//! - |x_rtl - x_f64| <= 0.01 sigma_j on every channel and sample;
//! - the RTL's errors against the truth pass the same 3-sigma coverage and
//!   NEES checks as the reference;
//! - START-to-DONE latency equals CONFIG2 less the N^2 - N terms a diagonal
//!   W skips, and is <= 710 cycles (the paper's
//!   7.1 us at 100 MHz).

use ivisnav_model::bench;
use ivisnav_model::benchtop;
use ivisnav_model::csvio;
use ivisnav_model::driver::Estimator;
use ivisnav_model::evaluate::CHANNELS;
use ivisnav_model::sensor::DEFAULT_F0_HZ;
use ivisnav_sim::axil::{AxiConfig, AxiLiteMaster};

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The bench-top samples, `vectors/benchtop.csv`.
fn benchtop_samples() -> Vec<(u64, ivisnav_model::sensor::Measurements)> {
    match csvio::read_input(&root().join("vectors/benchtop.csv")) {
        Ok(csvio::InputSet::Sensor(s)) => s,
        other => panic!("vectors/benchtop.csv: {other:?}"),
    }
}

#[test]
fn benchtop_through_the_rtl() {
    let samples = benchtop_samples();
    let truth = csvio::read_truth(&root().join("vectors/benchtop_truth.csv")).expect("truth");
    let mut m = AxiLiteMaster::open("ivisnav_top", AxiConfig::default()).expect("open top");
    m.reset(4).expect("reset");
    let mut est = Estimator::new(m).expect("identify the core");
    let start = std::time::Instant::now();
    let r = bench::run_set(&mut est, &samples, &truth, DEFAULT_F0_HZ).expect("run");
    let secs = start.elapsed().as_secs_f64();
    eprintln!("{}", bench::format_report(&r, 100.0));
    let st = est.bus().stats();
    eprintln!(
        "benchtop_rtl: {} samples in {secs:.2} s ({:.0} solves/s including register traffic; \
         {} cycles and {} + {} AXI writes + reads per solve, {:.2} M simulated cycles/s)",
        samples.len(),
        samples.len() as f64 / secs,
        st.cycles / samples.len() as u64,
        st.writes / samples.len() as u64,
        st.reads / samples.len() as u64,
        st.cycles as f64 / secs / 1e6
    );
    assert_eq!(samples.len(), benchtop::N_SAMPLES);
    assert_eq!(r.mismatches, 0, "{:?}", r.first_mismatch);
    for j in [2, 5] {
        let c = &r.metrics.channels[j];
        assert!(c.moving > 1000, "{}: too few moving samples", CHANNELS[j]);
        assert!(
            c.max_pct <= 0.05,
            "{}: max percent error {}",
            CHANNELS[j],
            c.max_pct
        );
    }
    for (j, c) in r.metrics.channels.iter().enumerate() {
        assert!(
            c.max_err_sigma <= 0.01,
            "{}: {} sigma",
            CHANNELS[j],
            c.max_err_sigma
        );
    }
    assert!(r.metrics.coverage.pass, "{:?}", r.metrics.coverage);
    assert!(r.metrics.nees.pass, "{:?}", r.metrics.nees);
    // every bench-top sample is a clean run with a diagonal W (independent
    // beams): one latency, CONFIG2 (the full-W figure) less the N^2 - N
    // terms P1 skips
    assert_eq!(
        r.cycles.0, r.cycles.1,
        "clean diagonal-W runs all take the same time"
    );
    let n = est.params().n as u32;
    assert_eq!(
        r.cycles.1,
        est.nominal_cycles - (n * n - n),
        "CYCLES vs CONFIG2 - (N^2 - N)"
    );
    assert!(
        r.cycles.1 <= 710,
        "latency {} cycles above the paper's 710",
        r.cycles.1
    );
    eprintln!(
        "benchtop_rtl: latency {} cycles = {:.2} us at 100 MHz",
        r.cycles.1,
        f64::from(r.cycles.1) / 100.0
    );
}

/// The N = 8 build of the full top: random problems with 6 to 8 beacons
/// (fewer rows are padded with zero weights by the driver) through AXI, each
/// register image equal to the model's, CYCLES equal to the latency model.
#[test]
fn n8_top_through_the_driver() {
    use ivisnav_model::core_model::{self, CoreParams};
    use ivisnav_model::generators::{self, rng};
    use ivisnav_model::quantize;
    let mut m = AxiLiteMaster::open("ivisnav_top_n8", AxiConfig::default()).expect("open top");
    m.reset(4).expect("reset");
    let mut est = Estimator::new(m).expect("identify the core");
    assert_eq!(est.params().n, 8);
    let params = CoreParams {
        n: 8,
        ..CoreParams::default()
    };
    let progs = ivisnav_model::fpe::programs().expect("schedule");
    let mut r = rng(88);
    let mut done = 0;
    while done < 40 {
        let g = generators::well_spread(&mut r);
        if g.problem.n() > 8 {
            continue;
        }
        let s = quantize::quantize(&g.problem, 8).expect("quantize");
        let raw = est.run_image(&s.input).expect("run");
        let want = core_model::run(&params, &s.input);
        assert_eq!(raw.out, want, "N = {} problem {done}", g.problem.n());
        let lat = core_model::latency(&params, &s.input, &want, progs[0].len()) as u32;
        assert_eq!(raw.cycles, lat + core_model::START_TO_PULSE);
        done += 1;
    }
}

/// No output may depend on a register that reset does not define: the top
/// built with `--x-assign unique --x-initial unique` and started from
/// several random initial states (Verilator randReset(2), distinct seeds)
/// gives the model's register images, bit for bit, on bench-top samples.
#[test]
fn random_initial_state_does_not_change_results() {
    use ivisnav_model::core_model::{self, CoreParams};
    use ivisnav_model::quantize;
    use ivisnav_sim::{Model, ModelOptions, RandReset};
    let samples = benchtop_samples();
    let params = CoreParams::default();
    for seed in [7u32, 1234, 987_654] {
        let opts = ModelOptions {
            clock: "S_AXI_ACLK".into(),
            rand_reset: RandReset::Random,
            seed,
            ..ModelOptions::default()
        };
        let model = Model::with_options("ivisnav_top_xrand", &opts).expect("xrand top");
        let mut m = AxiLiteMaster::new(model, AxiConfig::default()).expect("master");
        m.reset(4).expect("reset");
        let mut est = Estimator::new(m).expect("identify the core");
        for (id, meas) in samples.iter().step_by(100) {
            let prob = meas.to_problem(DEFAULT_F0_HZ).expect("problem");
            let s = quantize::quantize(&prob, 6).expect("quantize");
            let raw = est.run_image(&s.input).expect("run");
            assert_eq!(
                raw.out,
                core_model::run(&params, &s.input),
                "seed {seed} sample {id}"
            );
        }
    }
}

/// SOFT_RESET may come in any cycle of a run, and the next START may
/// follow it at once: the datapath is reset in the cycle after SOFT_RESET
/// (docs/registers.md, "Reset, soft reset"), so nothing of the interrupted
/// run may leak into the next one. For every cycle d of a run (START, d
/// idle cycles, SOFT_RESET, START at once on the cleared image, then the
/// bench-top image again), both runs give the model's register image and
/// CYCLES. A block whose reset were lost (an A conversion still in flight,
/// an engine start from the old walk) would show in the run that follows
/// at once, which the other tests, whose resets are followed by a whole
/// image write, never try.
#[test]
fn soft_reset_in_any_cycle_of_a_run_then_start_at_once() {
    use ivisnav_model::bus::RegisterBus;
    use ivisnav_model::core_model::{self, CoreInput, CoreParams};
    use ivisnav_model::quantize;
    use ivisnav_model::regs::{self, ctrl};
    let samples = benchtop_samples();
    let prob = samples[0].1.to_problem(DEFAULT_F0_HZ).expect("problem");
    let img = quantize::quantize(&prob, 6).expect("quantize").input;
    let zero = CoreInput {
        h: vec![[0; 6]; 6],
        w: vec![vec![0; 6]; 6],
        y: vec![0; 6],
    };
    let params = CoreParams::default();
    let inv_len = ivisnav_model::fpe::programs().expect("schedule")[0].len();
    let want_img = core_model::run(&params, &img);
    let want_zero = core_model::run(&params, &zero);
    let lat = |inp: &CoreInput, out: &core_model::CoreOutput| {
        core_model::latency(&params, inp, out, inv_len) as u32 + core_model::START_TO_PULSE
    };
    let mut m = AxiLiteMaster::open("ivisnav_top", AxiConfig::default()).expect("open top");
    m.reset(4).expect("reset");
    let mut est = Estimator::new(m).expect("identify the core");
    let run_len = lat(&img, &want_img);
    // (the CTRL writes go back to back, one a cycle, as one burst: START,
    // d idle cycles, then SOFT_RESET and START on consecutive edges; d = 0
    // puts all three on consecutive edges)
    for d in 0..run_len + 4 {
        let (start, soft) = ((regs::CTRL, ctrl::START), (regs::CTRL, ctrl::SOFT_RESET));
        est.write_image(&img).expect("write image");
        if d == 0 {
            RegisterBus::write_many(est.bus(), &[start, soft, start]).expect("CTRL writes");
        } else {
            RegisterBus::write_many(est.bus(), &[start]).expect("START");
            est.bus().idle(d).expect("idle");
            RegisterBus::write_many(est.bus(), &[soft, start]).expect("CTRL writes");
        }
        let raw = est.wait_and_read().expect("the run after SOFT_RESET");
        assert_eq!(raw.out, want_zero, "d = {d}: the run after SOFT_RESET");
        assert_eq!(raw.cycles, lat(&zero, &want_zero), "d = {d}: its CYCLES");
        let raw = est.run_image(&img).expect("the next run");
        assert_eq!(raw.out, want_img, "d = {d}: the image run after it");
        assert_eq!(raw.cycles, run_len, "d = {d}: its CYCLES");
    }
}

/// `Estimator::run_images` on slow buses (every channel paused at random):
/// the runs whose results a DONE replaced during their reads are made again
/// alone, the runs that end before INPUTS_FREE is seen are read in DONE,
/// and every run is still the model's, in order. The pause levels are
/// chosen so that the hidden and the repeated paths are both taken.
#[test]
fn run_images_survives_a_slow_bus() {
    use ivisnav_model::cases::{self, CaseFamily};
    use ivisnav_model::core_model::{self, CoreInput};
    use ivisnav_model::quantize;
    use ivisnav_sim::axil::Backpressure;
    let images: Vec<CoreInput> = (0..24)
        .filter_map(|i| {
            let family = CaseFamily::from_index((i % 6) as u8)?;
            let g = cases::generate(cases::case_seed(0x5B05, i), family, 6);
            quantize::quantize(&g.problem, 6).ok().map(|s| s.input)
        })
        .collect();
    let inv_len = ivisnav_model::fpe::programs().expect("schedule")[0].len();
    let mut total = ivisnav_model::driver::BatchCounts::default();
    for (pct, seed) in [(60u8, 1u64), (85, 2), (95, 3)] {
        let cfg = AxiConfig {
            seed,
            backpressure: Backpressure::uniform(pct),
            ..AxiConfig::default()
        };
        let mut m = AxiLiteMaster::open("ivisnav_top", cfg).expect("open top");
        m.reset(4).expect("reset");
        let mut est = Estimator::new(m).expect("identify the core");
        let params = est.params();
        let runs = est.run_images(&images).expect("run_images");
        assert_eq!(runs.len(), images.len(), "{pct} %");
        for (k, (inp, run)) in images.iter().zip(&runs).enumerate() {
            let want = core_model::run(&params, inp);
            assert_eq!(run.out, want, "{pct} %, image {k}: RTL and model differ");
            let lat = core_model::latency(&params, inp, &want, inv_len) as u32;
            assert_eq!(
                run.cycles,
                lat + core_model::START_TO_PULSE,
                "{pct} %, image {k}"
            );
        }
        let c = est.batch_counts();
        eprintln!("run_images at {pct} % pauses: {c:?}");
        assert_eq!(
            c.hidden + c.in_done + c.repeated,
            images.len() as u64,
            "{pct} %: {c:?}"
        );
        total.hidden += c.hidden;
        total.in_done += c.in_done;
        total.repeated += c.repeated;
    }
    // (the path that reads in DONE a run that ended before INPUTS_FREE was
    // seen is model_device's test: a device that completes at START)
    assert!(
        total.hidden > 0 && total.repeated > 0,
        "a path was not taken: {total:?}"
    );
}

/// The next image during the run (docs/registers.md, STATUS INPUTS_FREE):
/// `Estimator::run_images` writes image k + 1 while run k computes. Every
/// run equals the bit-true model's (bits and CYCLES), on a mix of the
/// bench-top images (diagonal W) and the case families (full W, breakdowns and SINGULAR,
/// many passes, ILL_COND among them), and the same images run one at a
/// time take more bus cycles per solve (the measured gain is printed).
#[test]
fn the_next_image_is_written_during_the_run() {
    use ivisnav_model::cases::{self, CaseFamily};
    use ivisnav_model::core_model::{self, CoreInput};
    use ivisnav_model::quantize;
    let mut images: Vec<CoreInput> = Vec::new();
    for (_, m) in benchtop_samples().iter().take(200) {
        let p = m.to_problem(DEFAULT_F0_HZ).expect("problem");
        images.push(quantize::quantize(&p, 6).expect("quantize").input);
    }
    for i in 0..200 {
        let family = CaseFamily::from_index((i % 6) as u8).expect("family");
        let g = cases::generate(cases::case_seed(0x1A6E, i), family, 6);
        if let Ok(s) = quantize::quantize(&g.problem, 6) {
            images.push(s.input);
        }
    }
    let open = || {
        let mut m = AxiLiteMaster::open("ivisnav_top", AxiConfig::default()).expect("open top");
        m.reset(4).expect("reset");
        Estimator::new(m).expect("identify the core")
    };
    let inv_len = ivisnav_model::fpe::programs().expect("schedule")[0].len();
    // pipelined
    let mut est = open();
    let params = est.params();
    let c0 = est.bus().stats().cycles;
    let runs = est.run_images(&images).expect("run_images");
    let piped = est.bus().stats().cycles - c0;
    assert_eq!(runs.len(), images.len());
    // on a bus without pauses every run but the last is read during the next
    let c = est.batch_counts();
    assert_eq!(
        (c.hidden, c.in_done, c.repeated),
        (images.len() as u64 - 1, 1, 0),
        "how the runs were read"
    );
    let mut flagged = 0;
    for (k, (inp, run)) in images.iter().zip(&runs).enumerate() {
        let want = core_model::run(&params, inp);
        assert_eq!(run.out, want, "image {k}: RTL and model differ");
        let lat = core_model::latency(&params, inp, &want, inv_len) as u32;
        assert_eq!(
            run.cycles,
            lat + core_model::START_TO_PULSE,
            "image {k}: CYCLES"
        );
        flagged += usize::from(want.flags.any());
    }
    assert!(flagged > 0, "no flagged run among the images");
    // one at a time, on a fresh top
    let mut est = open();
    let c0 = est.bus().stats().cycles;
    for (k, inp) in images.iter().enumerate() {
        let run = est.run_image(inp).expect("run_image");
        assert_eq!(
            run, runs[k],
            "image {k}: pipelined and one at a time differ"
        );
    }
    let single = est.bus().stats().cycles - c0;
    let n = images.len() as f64;
    eprintln!(
        "run_images: {} images ({flagged} flagged), {:.1} bus cycles per solve pipelined, {:.1} one at a time ({:.2} x)",
        images.len(),
        piped as f64 / n,
        single as f64 / n,
        single as f64 / piped as f64
    );
    assert!(
        piped < single,
        "pipelined {piped} cycles, one at a time {single}"
    );
}
