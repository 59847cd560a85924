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

/// The fused multiply-add model against SoftFloat's `f32_mulAdd`, on the
/// same stream with the addend of `fpvec::fma_addend` (odd vectors negate
/// the addend, as the engine's subtract form does), with every addend
/// family's outcomes counted so that none is vacuous.
#[test]
fn fma_model_matches_softfloat() {
    let seed = env_u64("IVISNAV_FP_SEED", 1);
    let n = env_u64("IVISNAV_FP_VECTORS", 300_000);
    let mut failures = Vec::new();
    let (mut zeros, mut uf, mut of, mut nv, mut cancel) = (0u64, 0u64, 0u64, 0u64, 0u64);
    for (i, v) in FpStream::new(seed, n).enumerate() {
        let c = ivisnav_model::fpvec::fma_addend(&v) ^ if i % 2 == 1 { 0x8000_0000 } else { 0 };
        let got = fp32::fma(v.a, v.b, c);
        let want = sf::fma(v.a, v.b, c);
        if want.0 & 0x7FFF_FFFF == 0 {
            zeros += 1;
        }
        uf += u64::from(want.1.contains(Flags::UF));
        of += u64::from(want.1.contains(Flags::OF));
        nv += u64::from(want.1.contains(Flags::NV));
        // the result is far below the product: at least 8 bits cancelled
        let (p, _) = fp32::mul(v.a, v.b);
        let exp = |x: u32| ((x >> 23) & 0xFF) as i32;
        if want.0 & 0x7FFF_FFFF != 0 && exp(p) > 0 && exp(p) < 255 && exp(want.0) + 8 < exp(p) {
            cancel += 1;
        }
        if got != want && failures.len() < 20 {
            failures.push(format!(
                "fma #{i}: a={:08x} b={:08x} c={c:08x} model={:08x} {:?} softfloat={:08x} {:?}",
                v.a, v.b, got.0, got.1, want.0, want.1
            ));
        }
    }
    assert!(
        failures.is_empty(),
        "{} mismatches (seed {seed}, replay with IVISNAV_FP_SEED={seed}):\n{}",
        failures.len(),
        failures.join("\n")
    );
    println!("fma: zeros {zeros}, UF {uf}, OF {of}, NV {nv}, cancellation by 8+ binades {cancel}");
    for (what, k) in [
        ("zero", zeros),
        ("UF", uf),
        ("OF", of),
        ("NV", nv),
        ("cancellation", cancel),
    ] {
        assert!(k > 100, "fma stream reached {what} only {k} times");
    }
}
