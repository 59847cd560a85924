//! RTL binary32 units against their oracles, bit for bit and flag for flag.
//!
//! One stream of operands drives every unit of `rtl/tb/fp_units_tb.v` at
//! once (one vector per cycle). Oracles:
//! - add/sub, mul, div: Berkeley SoftFloat with the project's FTZ rules
//!   (`softfloat_ref`), and the pure-Rust model (`fp32`) as a second opinion;
//! - fix2fp and fp2fix, at four parameter sets each: exact integer
//!   arithmetic (`fixed`).
//!
//! Knobs: `IVISNAV_FP_VECTORS` (random vectors after the directed ones;
//! default 40,000), `IVISNAV_FP_SEED` (default 1). A mismatch report names
//! the unit, the vector index, the operands, the expected and actual bits,
//! and the seed to replay. Throughput is printed (see with `--nocapture`).

use std::collections::VecDeque;
use std::time::Instant;

use ivisnav_model::fixed::{self, FixFormat};
use ivisnav_model::fp32::{self, Flags};
use ivisnav_model::fpvec::{FpStream, FpVector};
use ivisnav_model::softfloat_ref as sf;
use ivisnav_sim::{Model, Port};

fn env_u64(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

#[derive(Clone, Copy)]
enum Kind {
    Add,
    Mul,
    Div,
    ToFloat(FixFormat),
    ToFix(FixFormat),
}

struct Unit {
    name: &'static str,
    kind: Kind,
    valid: Port,
    result: Port,
    flags: Port,
    pending: VecDeque<(u64, FpVector, bool)>,
    checked: u64,
}

/// Expected (bits, flags) from the primary oracle, plus the model's answer
/// where a second implementation exists.
fn expect(kind: Kind, v: &FpVector, sub: bool) -> ((u64, u8), Option<(u64, u8)>) {
    let pack = |(r, f): (u32, Flags)| (u64::from(r), f.bits());
    match kind {
        Kind::Add if sub => (pack(sf::sub(v.a, v.b)), Some(pack(fp32::sub(v.a, v.b)))),
        Kind::Add => (pack(sf::add(v.a, v.b)), Some(pack(fp32::add(v.a, v.b)))),
        Kind::Mul => (pack(sf::mul(v.a, v.b)), Some(pack(fp32::mul(v.a, v.b)))),
        Kind::Div => (pack(sf::div(v.a, v.b)), Some(pack(fp32::div(v.a, v.b)))),
        Kind::ToFloat(fmt) => {
            let raw = fmt.sign_extend(u128::from(v.fix));
            (pack(fixed::fix_to_f32(raw, fmt)), None)
        }
        Kind::ToFix(fmt) => {
            let (raw, f) = fixed::f32_to_fix(v.a, fmt);
            ((fmt.to_bits(raw) as u64, f.bits()), None)
        }
    }
}

fn describe(kind: Kind, v: &FpVector, sub: bool) -> String {
    match kind {
        Kind::Add => format!(
            "a={:08x} {} b={:08x}",
            v.a,
            if sub { "-" } else { "+" },
            v.b
        ),
        Kind::Mul | Kind::Div => format!("a={:08x} b={:08x}", v.a, v.b),
        Kind::ToFloat(f) => format!("fix={:016x} (W={} F={})", v.fix, f.width, f.frac),
        Kind::ToFix(f) => format!("a={:08x} (W={} F={})", v.a, f.width, f.frac),
    }
}

fn run_campaign(seed: u64, random: u64) -> (u64, Vec<String>, f64) {
    let mut m = Model::new("fp_units_tb").expect("fp_units_tb model");
    let p = |m: &Model, n: &str| m.port(n).expect(n);
    let (rst, in_valid, a, b, sub, fix) = (
        p(&m, "rst"),
        p(&m, "in_valid"),
        p(&m, "a"),
        p(&m, "b"),
        p(&m, "sub"),
        p(&m, "fix"),
    );
    let spec: [(&'static str, Kind); 11] = [
        ("add", Kind::Add),
        ("mul", Kind::Mul),
        ("div", Kind::Div),
        ("x0", Kind::ToFloat(FixFormat::new(32, 16))),
        ("x1", Kind::ToFloat(FixFormat::new(64, 40))),
        ("x2", Kind::ToFloat(FixFormat::new(20, 0))),
        ("x3", Kind::ToFloat(FixFormat::new(32, 150))),
        ("f0", Kind::ToFix(FixFormat::new(32, 16))),
        ("f1", Kind::ToFix(FixFormat::new(64, 40))),
        ("f2", Kind::ToFix(FixFormat::new(16, 0))),
        ("f3", Kind::ToFix(FixFormat::new(32, 40))),
    ];
    let mut units: Vec<Unit> = spec
        .iter()
        .map(|&(name, kind)| Unit {
            name,
            kind,
            valid: p(&m, &format!("{name}_valid")),
            result: p(&m, &format!("{name}_result")),
            flags: p(&m, &format!("{name}_flags")),
            pending: VecDeque::new(),
            checked: 0,
        })
        .collect();

    m.set(rst, 1);
    m.ticks(3).expect("reset");
    m.set(rst, 0);

    let mut failures: Vec<String> = Vec::new();
    let check = |units: &mut Vec<Unit>, m: &Model, failures: &mut Vec<String>| {
        for u in units.iter_mut() {
            if m.get(u.valid) == 0 {
                continue;
            }
            let Some((idx, v, s)) = u.pending.pop_front() else {
                failures.push(format!("{}: output valid with nothing pending", u.name));
                continue;
            };
            u.checked += 1;
            let got = (m.get(u.result), m.get(u.flags) as u8);
            let (want, model) = expect(u.kind, &v, s);
            let bad_oracle = got != want;
            let bad_model = model.is_some_and(|w| w != got);
            if (bad_oracle || bad_model) && failures.len() < 40 {
                failures.push(format!(
                    "{} vector #{idx}: {} -> rtl {:x} flags {:?}, oracle {:x} flags {:?}{} \
                     (replay: IVISNAV_FP_SEED={seed})",
                    u.name,
                    describe(u.kind, &v, s),
                    got.0,
                    Flags(got.1),
                    want.0,
                    Flags(want.1),
                    model
                        .map(|w| format!(", model {:x} flags {:?}", w.0, Flags(w.1)))
                        .unwrap_or_default()
                ));
            }
        }
    };

    let start = Instant::now();
    let mut n = 0u64;
    for (idx, v) in FpStream::new(seed, random).enumerate() {
        let s = (idx & 1) == 1;
        m.set(in_valid, 1);
        m.set(a, u64::from(v.a));
        m.set(b, u64::from(v.b));
        m.set(sub, u64::from(s));
        m.set(fix, v.fix);
        for u in units.iter_mut() {
            u.pending.push_back((idx as u64, v, s));
        }
        m.tick().expect("tick");
        check(&mut units, &m, &mut failures);
        n += 1;
    }
    m.set(in_valid, 0);
    for _ in 0..32 {
        m.tick().expect("tick");
        check(&mut units, &m, &mut failures);
    }
    let rate = n as f64 / start.elapsed().as_secs_f64();
    for u in &units {
        if !u.pending.is_empty() {
            failures.push(format!(
                "{}: {} results never appeared",
                u.name,
                u.pending.len()
            ));
        }
        if u.checked != n {
            failures.push(format!("{}: checked {} of {n}", u.name, u.checked));
        }
    }
    (n, failures, rate)
}

#[test]
fn fp_units_match_oracles() {
    let seed = env_u64("IVISNAV_FP_SEED", 1);
    let random = env_u64("IVISNAV_FP_VECTORS", 40_000);
    let (n, failures, rate) = run_campaign(seed, random);
    eprintln!(
        "fp units: {n} vectors per unit ({} directed), seed {seed}, {rate:.0} vectors/s",
        FpStream::directed_len()
    );
    assert!(
        failures.is_empty(),
        "{} mismatches:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(n >= 20_000, "campaign too small: {n} vectors");
}
