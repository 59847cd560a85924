//! The Verilator bridge itself: several tops in one process, port handles,
//! clock counting, 64-bit ports, FST waves, and `$stop` / `$fatal` coming
//! back as errors instead of killing the process.

use ivisnav_sim::{Model, ModelOptions, SimError};

#[test]
fn lists_every_top() {
    let tops = Model::tops();
    assert!(tops.iter().any(|t| t == "fp_units_tb"), "{tops:?}");
    assert!(tops.iter().any(|t| t == "sim_probe_tb"), "{tops:?}");
}

#[test]
fn counts_cycles_and_moves_64_bit_values() {
    let mut m = Model::new("sim_probe_tb").expect("model");
    let rst = m.input("rst").expect("rst");
    let wide = m.input("i_wide").expect("i_wide");
    let count = m.port("o_count").expect("o_count");
    let owide = m.port("o_wide").expect("o_wide");
    m.set(rst, 1);
    m.tick().expect("tick");
    m.set(rst, 0);
    m.ticks(41).expect("ticks");
    assert_eq!(m.get(count), 41);
    assert_eq!(m.cycles(), 42);
    m.set(wide, 0xDEAD_BEEF_0123_4567);
    m.tick().expect("tick");
    assert_eq!(m.get(owide), 0xDEAD_BEEF_0123_4567);
    // two instances of two tops coexist
    let other = Model::new("fp_units_tb").expect("second top");
    assert_eq!(other.top(), "fp_units_tb");
}

#[test]
fn stop_and_fatal_are_errors_not_aborts() {
    for port in ["i_stop", "i_fatal"] {
        let mut m = Model::new("sim_probe_tb").expect("model");
        let p = m.input(port).expect(port);
        m.ticks(3).expect("clean ticks");
        m.set(p, 1);
        match m.tick() {
            Err(SimError::Simulation { cycles, .. }) => assert_eq!(cycles, 4),
            other => panic!("{port}: expected a simulation error, got {other:?}"),
        }
    }
}

#[test]
fn writes_an_fst_trace() {
    let path = std::env::temp_dir().join(format!("ivisnav-probe-{}.fst", std::process::id()));
    let opts = ModelOptions {
        waves: Some(path.clone()),
        ..ModelOptions::default()
    };
    {
        let mut m = Model::with_options("sim_probe_tb", &opts).expect("model");
        m.ticks(100).expect("ticks");
        m.close_waves();
    }
    let bytes = std::fs::read(&path).expect("trace written");
    // FST files start with a header block (type 0) of 329 bytes
    assert!(bytes.len() > 329, "trace too short: {} bytes", bytes.len());
    assert_eq!(bytes[0], 0, "not an FST header block");
    let _ = std::fs::remove_file(&path);
}

#[test]
fn unwritable_trace_path_is_an_error() {
    let opts = ModelOptions {
        waves: Some("/nonexistent-dir/x.fst".into()),
        ..ModelOptions::default()
    };
    assert!(matches!(
        Model::with_options("sim_probe_tb", &opts),
        Err(SimError::Trace { .. })
    ));
}

#[test]
fn random_initial_state_follows_the_seed() {
    use ivisnav_sim::RandReset;
    // o_wide has no reset: its value before the first edge is the initial
    // state, which --x-initial unique + randReset(2) draws from the seed
    let first = |seed: u32, rr: RandReset, top: &str| {
        let opts = ModelOptions {
            rand_reset: rr,
            seed,
            ..ModelOptions::default()
        };
        let m = Model::with_options(top, &opts).expect("model");
        m.get(m.port("o_wide").expect("o_wide"))
    };
    let a = first(1, RandReset::Random, "sim_probe_xrand");
    let b = first(2, RandReset::Random, "sim_probe_xrand");
    assert_ne!(a, b, "different seeds must give different initial states");
    assert_eq!(
        a,
        first(1, RandReset::Random, "sim_probe_xrand"),
        "same seed, same state"
    );
    assert_eq!(first(1, RandReset::Zeros, "sim_probe_xrand"), 0);
}
