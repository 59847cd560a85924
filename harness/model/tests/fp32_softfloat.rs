//! The pure-Rust binary32 model against Berkeley SoftFloat, bit for bit and
//! flag for flag, over the directed vectors and a random stream.
//!
//! `IVISNAV_FP_VECTORS` sets the random count (default 300,000);
//! `IVISNAV_FP_SEED` the seed (default 1).

use ivisnav_model::fp32::{self, Flags};
use ivisnav_model::fpvec::FpStream;
use ivisnav_model::softfloat_ref as sf;

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

type Op = fn(u32, u32) -> (u32, Flags);

#[test]
fn model_matches_softfloat() {
    let seed = env_u64("IVISNAV_FP_SEED", 1);
    let n = env_u64("IVISNAV_FP_VECTORS", 300_000);
    let ops: [(&str, Op, Op); 4] = [
        ("add", fp32::add, sf::add),
        ("sub", fp32::sub, sf::sub),
        ("mul", fp32::mul, sf::mul),
        ("div", fp32::div, sf::div),
    ];
    let mut failures = Vec::new();
    let mut count = 0u64;
    // per op: how often the oracle raised NV, DZ, OF, UF (coverage check)
    let mut seen = [[0u64; 4]; 4];
    for (i, v) in FpStream::new(seed, n).enumerate() {
        count += 1;
        for (k, (name, model, oracle)) in ops.iter().enumerate() {
            let got = model(v.a, v.b);
            let want = oracle(v.a, v.b);
            for (j, f) in [Flags::NV, Flags::DZ, Flags::OF, Flags::UF]
                .iter()
                .enumerate()
            {
                if want.1.contains(*f) {
                    seen[k][j] += 1;
                }
            }
            if got != want && failures.len() < 20 {
                failures.push(format!(
                    "{name} #{i}: a={:08x} b={:08x} model={:08x} {:?} softfloat={:08x} {:?}",
                    v.a, v.b, got.0, got.1, want.0, want.1
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} mismatches (seed {seed}, replay with IVISNAV_FP_SEED={seed}):\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(count >= 20_000);
    // every exceptional path must have been exercised (DZ only by div)
    for (k, (name, _, _)) in ops.iter().enumerate() {
        for (j, fname) in ["NV", "DZ", "OF", "UF"].iter().enumerate() {
            let needed = j != 1 || *name == "div";
            assert!(
                !needed || seen[k][j] > 0,
                "{name}: no vector raised {fname}"
            );
        }
    }
}
