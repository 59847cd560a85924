//! RTL binary32 units against their oracles, bit for bit and flag for flag.
//!
//! The bench (one operand stream into every unit of `rtl/tb/fp_units_tb.v`,
//! SoftFloat, the pure-Rust model and exact integer oracles) is
//! `ivisnav_sim::fpcheck`, shared with `ivisnav fuzz-fp`.
//!
//! Knobs: `IVISNAV_FP_VECTORS` (random vectors after the directed ones;
//! default 40,000), `IVISNAV_FP_SEED` (default 1). A mismatch report names
//! the unit, the vector index, the operands, the expected and actual bits,
//! and the seed to replay. Throughput is printed (see with `--nocapture`).

use std::time::Instant;

use ivisnav_model::fpvec::FpStream;
use ivisnav_sim::fpcheck::{self, FpBench, FpOutcome};
use ivisnav_sim::Model;

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Fails with the kept failures (each followed by `suffix`) unless the run
/// had none.
fn assert_clean(out: &FpOutcome, suffix: &str) {
    let lines: Vec<String> = out.kept.iter().map(|f| format!("{f}{suffix}")).collect();
    assert!(
        out.failures == 0,
        "{} mismatches (first {}):\n{}",
        out.failures,
        lines.len(),
        lines.join("\n")
    );
}

#[test]
fn fp_units_match_oracles() {
    let seed = env_u64("IVISNAV_FP_SEED", 1);
    let random = env_u64("IVISNAV_FP_VECTORS", 40_000);
    let mut bench = FpBench::new(Model::new(fpcheck::TOP).expect("fp_units_tb model"))
        .expect("fp_units_tb ports");
    let start = Instant::now();
    let out = bench
        .run(FpStream::new(seed, random), 0, |_| {})
        .expect("simulation");
    let n = out.vectors;
    let rate = n as f64 / start.elapsed().as_secs_f64();
    eprintln!(
        "fp units: {n} vectors per unit ({} directed), seed {seed}, {rate:.0} vectors/s",
        FpStream::directed_len()
    );
    assert_clean(&out, &format!(" (replay: IVISNAV_FP_SEED={seed})"));
    assert!(n >= 20_000, "campaign too small: {n} vectors");
}

/// Spot values of the shared oracles (1 + 2 = 3, 1 * 2 = 2).
#[test]
fn oracles_give_known_values() {
    use ivisnav_model::fpvec::FpVector;
    let v = FpVector {
        a: 0x3F80_0000,
        b: 0x4000_0000,
        fix: 0,
    };
    let (add, _) = fpcheck::expect(fpcheck::Kind::Add, &v, 0);
    let (mul, _) = fpcheck::expect(fpcheck::Kind::Mul, &v, 0);
    assert_eq!(add.0, 0x4040_0000); // 1 + 2 = 3
    assert_eq!(mul.0, 0x4000_0000); // 1 * 2 = 2
    assert_ne!(add, mul);
}

/// Every significand through every divider as the engine uses it, the
/// reciprocal 1 / b: b = 1.m for all 2^23 fractions m, against SoftFloat
/// (the quotient's bits depend on the significands only; exponents and
/// special values are in the directed and random sets above). The stream
/// drives the other units too, with the same oracles.
#[test]
fn every_reciprocal_significand_matches_softfloat() {
    use ivisnav_model::fpvec::FpVector;
    let mut bench = FpBench::new(Model::new(fpcheck::TOP).expect("fp_units_tb model"))
        .expect("fp_units_tb ports");
    let start = Instant::now();
    let sweep = (0..1u32 << 23).map(|m| FpVector {
        a: 0x3F80_0000,
        b: 0x3F80_0000 | m,
        fix: u64::from(m),
    });
    let out = bench.run(sweep, 0, |_| {}).expect("simulation");
    eprintln!(
        "fp units: reciprocal sweep, {} significands in {:.1} s",
        out.vectors,
        start.elapsed().as_secs_f64()
    );
    assert_clean(&out, "");
    assert_eq!(out.vectors, 1 << 23);
}
