//! The binary32 unit bench: RTL units of `rtl/tb/fp_units_tb.v` against
//! their oracles, bit for bit and flag for flag. Shared by the test
//! `tests/fp_units.rs` and the `ivisnav fuzz-fp` campaign.
//!
//! One stream of operands drives every unit of the top at once (one vector
//! per cycle); each unit keeps a queue of the vectors in flight and checks
//! each result as its `*_valid` rises. Oracles:
//! - add/sub, mul, div and the fused multiply-add: Berkeley SoftFloat with
//!   the project's FTZ rules (`ivisnav_model::softfloat_ref`), and the
//!   pure-Rust model (`ivisnav_model::fp32`) as a second opinion;
//! - fix2fp and fp2fix, at four parameter sets each: exact integer
//!   arithmetic (`ivisnav_model::fixed`).
//!
//! Odd-indexed vectors drive the adder as a subtraction. After every vector
//! whose index is 2 modulo 5 comes an idle cycle with other operands on
//! the ports, so that the units' stage enables are exercised. The fused
//! multiply-add takes its addend from `fpvec::fma_addend` (port `c`); bit 0
//! of the index negates the addend and bit 1 the product, so the four sign
//! forms take turns.

use std::collections::VecDeque;
use std::fmt;

use ivisnav_model::fixed::{self, FixFormat};
use ivisnav_model::fp32::{self, Flags};
use ivisnav_model::fpvec::{self, FpVector};
use ivisnav_model::softfloat_ref as sf;

use crate::{Model, Port, SimError};

/// The name of the Verilated top this bench drives.
pub const TOP: &str = "fp_units_tb";

/// At most this many failures are kept per run (all are counted).
pub const MAX_KEPT: usize = 40;

/// What a unit computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// `fp32_add` (subtracts on odd vectors).
    Add,
    /// `fp32_mul`.
    Mul,
    /// `fp32_div`.
    Div,
    /// `fp32_fma` (addend and signs from the vector and its index).
    Fma,
    /// `fix2fp` at a format.
    ToFloat(FixFormat),
    /// `fp2fix` at a format.
    ToFix(FixFormat),
}

/// The unit instances of `fp_units_tb`: port prefix and kind.
pub const UNITS: [(&str, Kind); 16] = [
    ("add", Kind::Add),
    ("mul", Kind::Mul),
    ("div", Kind::Div),
    // the same divider at BITS_PER_STAGE = 3 (radix 2), and radix 4 at 4
    // (div4: the engine's reciprocal) and at 6 bits per stage
    ("div3", Kind::Div),
    ("div4", Kind::Div),
    ("div6", Kind::Div),
    // the fused multiply-add, latency 5 and (OPT_NORM_REG = 1) 6
    ("fma", Kind::Fma),
    ("fma6", Kind::Fma),
    ("x0", Kind::ToFloat(FixFormat::new(32, 16))),
    ("x1", Kind::ToFloat(FixFormat::new(64, 40))),
    ("x2", Kind::ToFloat(FixFormat::new(20, 0))),
    ("x3", Kind::ToFloat(FixFormat::new(32, 150))),
    ("f0", Kind::ToFix(FixFormat::new(32, 16))),
    ("f1", Kind::ToFix(FixFormat::new(64, 40))),
    ("f2", Kind::ToFix(FixFormat::new(16, 0))),
    ("f3", Kind::ToFix(FixFormat::new(32, 40))),
];

/// The fused multiply-add's operands for the vector of index `idx`, signs
/// applied: `(a, b, c, negate product, negate addend)`.
pub fn fma_operands(v: &FpVector, idx: u64) -> (u32, u32, u32, bool, bool) {
    (v.a, v.b, fpvec::fma_addend(v), idx & 2 != 0, idx & 1 != 0)
}

/// Expected `(bits, flags)` from the primary oracle, plus the model's answer
/// where a second implementation exists, for the vector of index `idx` (odd:
/// the adder subtracts).
pub fn expect(kind: Kind, v: &FpVector, idx: u64) -> ((u64, u8), Option<(u64, u8)>) {
    let pack = |(r, f): (u32, Flags)| (u64::from(r), f.bits());
    let sub = idx & 1 == 1;
    match kind {
        Kind::Add if sub => (pack(sf::sub(v.a, v.b)), Some(pack(fp32::sub(v.a, v.b)))),
        Kind::Add => (pack(sf::add(v.a, v.b)), Some(pack(fp32::add(v.a, v.b)))),
        Kind::Mul => (pack(sf::mul(v.a, v.b)), Some(pack(fp32::mul(v.a, v.b)))),
        Kind::Div => (pack(sf::div(v.a, v.b)), Some(pack(fp32::div(v.a, v.b)))),
        Kind::Fma => {
            let (a, b, c, np, nc) = fma_operands(v, idx);
            let (a, c) = (a ^ (u32::from(np) << 31), c ^ (u32::from(nc) << 31));
            (pack(sf::fma(a, b, c)), Some(pack(fp32::fma(a, b, c))))
        }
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

/// The operands of a vector as the unit sees them.
pub fn describe(kind: Kind, v: &FpVector, idx: u64) -> String {
    let sub = idx & 1 == 1;
    match kind {
        Kind::Add => format!(
            "a={:08x} {} b={:08x}",
            v.a,
            if sub { "-" } else { "+" },
            v.b
        ),
        Kind::Mul | Kind::Div => format!("a={:08x} b={:08x}", v.a, v.b),
        Kind::Fma => {
            let (a, b, c, np, nc) = fma_operands(v, idx);
            format!(
                "{}a={a:08x} * b={b:08x} {} c={c:08x}",
                if np { "-" } else { "" },
                if nc { "-" } else { "+" }
            )
        }
        Kind::ToFloat(f) => format!("fix={:016x} (W={} F={})", v.fix, f.width, f.frac),
        Kind::ToFix(f) => format!("a={:08x} (W={} F={})", v.a, f.width, f.frac),
    }
}

/// One failure of the bench.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FpFailure {
    /// A result differs from the oracle or the model.
    Mismatch {
        /// Unit port prefix (`add`, `x1`, ...).
        unit: &'static str,
        /// Index of the vector in its stream (plus the run's offset).
        index: u64,
        /// The operands ([`describe`]).
        operands: String,
        /// RTL `(bits, flags)`.
        rtl: (u64, u8),
        /// Oracle `(bits, flags)`.
        oracle: (u64, u8),
        /// Model `(bits, flags)` where there is one.
        model: Option<(u64, u8)>,
    },
    /// A unit raised `valid` with nothing in flight.
    Spurious {
        /// Unit.
        unit: &'static str,
    },
    /// Results that never appeared, or a count that does not add up.
    Missing {
        /// Unit.
        unit: &'static str,
        /// Results checked.
        checked: u64,
        /// Vectors sent.
        sent: u64,
    },
}

impl fmt::Display for FpFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FpFailure::Mismatch {
                unit,
                index,
                operands,
                rtl,
                oracle,
                model,
            } => {
                write!(
                    f,
                    "{unit} vector #{index}: {operands} -> rtl {:x} flags {:?}, oracle {:x} flags {:?}",
                    rtl.0,
                    Flags(rtl.1),
                    oracle.0,
                    Flags(oracle.1)
                )?;
                if let Some(m) = model {
                    write!(f, ", model {:x} flags {:?}", m.0, Flags(m.1))?;
                }
                Ok(())
            }
            FpFailure::Spurious { unit } => write!(f, "{unit}: output valid with nothing pending"),
            FpFailure::Missing {
                unit,
                checked,
                sent,
            } => write!(f, "{unit}: checked {checked} results of {sent} vectors"),
        }
    }
}

/// The result of one run of vectors.
#[derive(Debug, Clone, Default)]
pub struct FpOutcome {
    /// Vectors sent (each through every unit).
    pub vectors: u64,
    /// All failures counted.
    pub failures: u64,
    /// The first [`MAX_KEPT`] failures.
    pub kept: Vec<FpFailure>,
}

struct Unit {
    name: &'static str,
    kind: Kind,
    valid: Port,
    result: Port,
    flags: Port,
    pending: VecDeque<(u64, FpVector)>,
    checked: u64,
}

/// The bench: one `fp_units_tb` instance and its port handles.
pub struct FpBench {
    m: Model,
    rst: Port,
    in_valid: Port,
    a: Port,
    b: Port,
    sub: Port,
    fix: Port,
    c: Port,
    negp: Port,
    units: Vec<Unit>,
    inject: Option<u64>,
}

impl FpBench {
    /// Wraps a model of [`TOP`] (clocked on `clk`) and resets it.
    pub fn new(mut m: Model) -> Result<FpBench, SimError> {
        let rst = m.input("rst")?;
        let in_valid = m.input("in_valid")?;
        let a = m.input("a")?;
        let b = m.input("b")?;
        let sub = m.input("sub")?;
        let fix = m.input("fix")?;
        let c = m.input("c")?;
        let negp = m.input("negp")?;
        let mut units = Vec::with_capacity(UNITS.len());
        for &(name, kind) in &UNITS {
            units.push(Unit {
                name,
                kind,
                valid: m.port(&format!("{name}_valid"))?,
                result: m.port(&format!("{name}_result"))?,
                flags: m.port(&format!("{name}_flags"))?,
                pending: VecDeque::new(),
                checked: 0,
            });
        }
        m.set(rst, 1);
        m.ticks(3)?;
        m.set(rst, 0);
        Ok(FpBench {
            m,
            rst,
            in_valid,
            a,
            b,
            sub,
            fix,
            c,
            negp,
            units,
            inject: None,
        })
    }

    /// Self-test of the failure path: flip bit 0 of the adder's expected
    /// result for the vector of this index (None: no corruption).
    pub fn set_inject(&mut self, index: Option<u64>) {
        self.inject = index;
    }

    /// The model (e.g. to close its waveform).
    pub fn model_mut(&mut self) -> &mut Model {
        &mut self.m
    }

    fn check(&mut self, out: &mut FpOutcome) {
        let m = &self.m;
        let inject = self.inject;
        for u in self.units.iter_mut() {
            if m.get(u.valid) == 0 {
                continue;
            }
            let Some((index, v)) = u.pending.pop_front() else {
                out.failures += 1;
                if out.kept.len() < MAX_KEPT {
                    out.kept.push(FpFailure::Spurious { unit: u.name });
                }
                continue;
            };
            u.checked += 1;
            let got = (m.get(u.result), m.get(u.flags) as u8);
            let (mut want, model) = expect(u.kind, &v, index);
            if inject == Some(index) && u.kind == Kind::Add {
                want.0 ^= 1;
            }
            if got != want || model.is_some_and(|w| w != got) {
                out.failures += 1;
                if out.kept.len() < MAX_KEPT {
                    out.kept.push(FpFailure::Mismatch {
                        unit: u.name,
                        index,
                        operands: describe(u.kind, &v, index),
                        rtl: got,
                        oracle: want,
                        model,
                    });
                }
            }
        }
    }

    /// Runs `vectors` through every unit and drains the pipelines. Vector
    /// `k` of the iterator is reported as index `first_index + k` and is a
    /// subtraction for the adder when that index is odd. `progress` is
    /// called with the number of vectors sent so far every 4096 vectors.
    pub fn run<I: IntoIterator<Item = FpVector>>(
        &mut self,
        vectors: I,
        first_index: u64,
        mut progress: impl FnMut(u64),
    ) -> Result<FpOutcome, SimError> {
        let mut out = FpOutcome::default();
        for u in self.units.iter_mut() {
            u.checked = 0;
            u.pending.clear();
        }
        for (k, v) in vectors.into_iter().enumerate() {
            let idx = first_index + k as u64;
            let s = idx & 1 == 1;
            self.m.set(self.in_valid, 1);
            self.m.set(self.a, u64::from(v.a));
            self.m.set(self.b, u64::from(v.b));
            self.m.set(self.sub, u64::from(s));
            self.m.set(self.fix, v.fix);
            let (_, _, c, np, _) = fma_operands(&v, idx);
            self.m.set(self.c, u64::from(c));
            self.m.set(self.negp, u64::from(np));
            for u in self.units.iter_mut() {
                u.pending.push_back((idx, v));
            }
            self.m.tick()?;
            self.check(&mut out);
            if idx % 5 == 2 {
                // a bubble with other operands on the ports: every stage
                // must hold or pass on its vector, whatever the idle
                // inputs (the units' registers load behind valids only)
                self.m.set(self.in_valid, 0);
                self.m.set(self.a, u64::from(!v.a));
                self.m.set(self.b, u64::from(!v.b));
                self.m.set(self.c, u64::from(!c));
                self.m.set(self.fix, !v.fix);
                self.m.tick()?;
                self.check(&mut out);
            }
            out.vectors += 1;
            if out.vectors % 4096 == 0 {
                progress(out.vectors);
            }
        }
        self.m.set(self.in_valid, 0);
        for _ in 0..32 {
            self.m.tick()?;
            self.check(&mut out);
        }
        progress(out.vectors);
        for u in &self.units {
            if !u.pending.is_empty() || u.checked != out.vectors {
                out.failures += 1;
                if out.kept.len() < MAX_KEPT {
                    out.kept.push(FpFailure::Missing {
                        unit: u.name,
                        checked: u.checked,
                        sent: out.vectors,
                    });
                }
            }
        }
        Ok(out)
    }

    /// Holds reset for `cycles` cycles (pipelines emptied).
    pub fn reset(&mut self, cycles: u32) -> Result<(), SimError> {
        self.m.set(self.rst, 1);
        self.m.set(self.in_valid, 0);
        self.m.ticks(cycles.max(1))?;
        self.m.set(self.rst, 0);
        for u in self.units.iter_mut() {
            u.pending.clear();
            u.checked = 0;
        }
        Ok(())
    }
}
