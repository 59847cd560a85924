//! Bit-true model of the core's IEEE-754 binary32 units.
//!
//! The arithmetic, as documented in `docs/numerics.md`:
//! - round to nearest, ties to even;
//! - input flush-to-zero: an operand whose exponent field is 0 (zero or
//!   subnormal) is read as a zero of the same sign;
//! - output flush-to-zero: a nonzero result whose magnitude, rounded to 24
//!   significant bits with an unbounded exponent, is below 2^-126 is
//!   returned as a zero of the result's sign and raises [`Flags::UF`];
//! - every NaN result is the canonical quiet NaN [`QNAN`];
//! - [`Flags::NV`] on a signalling-NaN operand, inf - inf, 0 * inf, 0/0 and
//!   inf/inf; [`Flags::DZ`] on finite nonzero / zero; [`Flags::OF`] when
//!   finite operands round to an infinity.
//!
//! The model is written from those rules, not from the RTL: each operation is
//! carried out in binary64, where the exact result of a binary32 add,
//! multiply or divide is rounded once to 53 bits. Rounding that value again
//! to 24 bits gives the correctly rounded binary32 result, because
//! 53 >= 2*24 + 2 makes the double rounding innocuous (Figueroa, 1995). The
//! unbounded-exponent rounding of tiny results is obtained by scaling by
//! 2^128 (exact in binary64) before the narrowing.

use std::fmt;
use std::ops::{BitOr, BitOrAssign};

/// The canonical quiet NaN produced by every unit.
pub const QNAN: u32 = 0x7FC0_0000;
/// Smallest positive normal binary32, 2^-126.
pub const MIN_NORMAL: u32 = 0x0080_0000;
/// Largest finite binary32.
pub const MAX_FINITE: u32 = 0x7F7F_FFFF;

/// binary32 1.0.
pub const ONE: u32 = 0x3F80_0000;

/// Exception flags, in the RTL's `o_flags` bit order `{NV, DZ, OF, UF}`.
#[derive(Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct Flags(pub u8);

impl Flags {
    /// No flag.
    pub const NONE: Flags = Flags(0);
    /// Invalid operation (bit 3).
    pub const NV: Flags = Flags(8);
    /// Divide by zero (bit 2).
    pub const DZ: Flags = Flags(4);
    /// Overflow (bit 1).
    pub const OF: Flags = Flags(2);
    /// Underflow: a nonzero result was flushed to zero (bit 0).
    pub const UF: Flags = Flags(1);

    /// The raw 4-bit value as the RTL presents it.
    pub fn bits(self) -> u8 {
        self.0
    }
    /// True if every flag of `other` is set in `self`.
    pub fn contains(self, other: Flags) -> bool {
        self.0 & other.0 == other.0
    }
}

impl BitOr for Flags {
    type Output = Flags;
    fn bitor(self, rhs: Flags) -> Flags {
        Flags(self.0 | rhs.0)
    }
}

impl BitOrAssign for Flags {
    fn bitor_assign(&mut self, rhs: Flags) {
        self.0 |= rhs.0;
    }
}

impl fmt::Debug for Flags {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names = [(8, "NV"), (4, "DZ"), (2, "OF"), (1, "UF")];
        let set: Vec<&str> = names
            .iter()
            .filter(|(b, _)| self.0 & b != 0)
            .map(|(_, n)| *n)
            .collect();
        if set.is_empty() {
            write!(f, "-")
        } else {
            write!(f, "{}", set.join("|"))
        }
    }
}

/// True for any NaN encoding.
pub fn is_nan(x: u32) -> bool {
    (x & 0x7F80_0000) == 0x7F80_0000 && (x & 0x007F_FFFF) != 0
}

/// True for a signalling NaN (quiet bit clear).
pub fn is_snan(x: u32) -> bool {
    is_nan(x) && (x & 0x0040_0000) == 0
}

/// True for +-inf.
pub fn is_inf(x: u32) -> bool {
    (x & 0x7FFF_FFFF) == 0x7F80_0000
}

/// True for a zero or subnormal encoding (read as zero by the units).
pub fn is_zero_ftz(x: u32) -> bool {
    (x & 0x7F80_0000) == 0
}

/// True for a subnormal encoding.
pub fn is_subnormal(x: u32) -> bool {
    (x & 0x7F80_0000) == 0 && (x & 0x007F_FFFF) != 0
}

/// Input flush-to-zero: subnormals become zeros of the same sign.
pub fn ftz(x: u32) -> u32 {
    if is_zero_ftz(x) {
        x & 0x8000_0000
    } else {
        x
    }
}

/// The value of an encoding after input flush-to-zero, as f64 (exact).
fn value(x: u32) -> f64 {
    f64::from(f32::from_bits(ftz(x)))
}

/// Rounds a binary64 value (the once-rounded exact result) to binary32 with
/// the output flush-to-zero rule. `finite_ops` says the operands were finite,
/// so an infinite result is an overflow.
fn narrow(r: f64, finite_ops: bool) -> (u32, Flags) {
    const SCALE: f64 = 340_282_366_920_938_463_463_374_607_431_768_211_456.0; // 2^128
    if r == 0.0 {
        return ((r as f32).to_bits(), Flags::NONE);
    }
    if r.abs() < 1.0e-30 {
        // Near or below 2^-126 (about 1.18e-38): round with an unbounded
        // exponent by working 128 binades higher, where binary32 is normal.
        let t = (r * SCALE) as f32;
        if f64::from(t).abs() < 4.0 {
            // below 2^-126 * 2^128 = 4 after rounding: flush
            let sign = if r < 0.0 { 0x8000_0000 } else { 0 };
            return (sign, Flags::UF);
        }
        let v = f64::from(t) / SCALE; // exact: t has 24 bits, result is normal
        return ((v as f32).to_bits(), Flags::NONE);
    }
    let f = r as f32;
    if f.is_infinite() && finite_ops {
        return (f.to_bits(), Flags::OF);
    }
    (f.to_bits(), Flags::NONE)
}

/// Shared NaN handling: Some(result) if an operand is a NaN.
fn nan_in(a: u32, b: u32) -> Option<(u32, Flags)> {
    if is_nan(a) || is_nan(b) {
        let nv = if is_snan(a) || is_snan(b) {
            Flags::NV
        } else {
            Flags::NONE
        };
        Some((QNAN, nv))
    } else {
        None
    }
}

/// `a + b`.
pub fn add(a: u32, b: u32) -> (u32, Flags) {
    if let Some(r) = nan_in(a, b) {
        return r;
    }
    if is_inf(a) && is_inf(b) && ((a ^ b) & 0x8000_0000) != 0 {
        return (QNAN, Flags::NV);
    }
    if is_inf(a) {
        return (a, Flags::NONE);
    }
    if is_inf(b) {
        return (b, Flags::NONE);
    }
    narrow(value(a) + value(b), true)
}

/// `a - b` (the adder with its subtract input set).
pub fn sub(a: u32, b: u32) -> (u32, Flags) {
    if is_nan(b) {
        // negation must not turn the NaN check into something else
        return add(a, b);
    }
    add(a, b ^ 0x8000_0000)
}

/// `a * b`.
pub fn mul(a: u32, b: u32) -> (u32, Flags) {
    if let Some(r) = nan_in(a, b) {
        return r;
    }
    let sign = (a ^ b) & 0x8000_0000;
    let (az, bz) = (is_zero_ftz(a), is_zero_ftz(b));
    if (is_inf(a) && bz) || (is_inf(b) && az) {
        return (QNAN, Flags::NV);
    }
    if is_inf(a) || is_inf(b) {
        return (sign | 0x7F80_0000, Flags::NONE);
    }
    if az || bz {
        return (sign, Flags::NONE);
    }
    narrow(value(a) * value(b), true)
}

/// `a / b`.
pub fn div(a: u32, b: u32) -> (u32, Flags) {
    if let Some(r) = nan_in(a, b) {
        return r;
    }
    let sign = (a ^ b) & 0x8000_0000;
    let (az, bz) = (is_zero_ftz(a), is_zero_ftz(b));
    if (az && bz) || (is_inf(a) && is_inf(b)) {
        return (QNAN, Flags::NV);
    }
    if is_inf(a) {
        return (sign | 0x7F80_0000, Flags::NONE);
    }
    if bz {
        return (sign | 0x7F80_0000, Flags::DZ);
    }
    if az || is_inf(b) {
        return (sign, Flags::NONE);
    }
    narrow(value(a) / value(b), true)
}

/// `a * b + c`, fused: the exact value of the product plus the addend,
/// rounded once (the flush-to-zero, NaN and flag rules above). Special
/// operands: a NaN operand or `0 * inf` gives [`QNAN`] (NV on a signalling
/// NaN or on `0 * inf`); an infinite product plus an infinite addend of the
/// other sign gives [`QNAN`] with NV; otherwise an infinite product or
/// addend is the result. A zero product (after input flush) gives `c`
/// itself, or for a zero `c` the sum of two zeros: -0 if both are negative,
/// else +0. An exact cancellation gives +0.
///
/// The finite case is carried out on integers, independently of binary64:
/// the product is exact in 48 bits, and a term whose magnitude is below
/// 2^-3 of the other's last bit (so below a quarter of the result's
/// rounding step) is replaced by a one at 2^-4 of that bit, which rounds
/// the same way; what is left spans at most 48 + 24 + 4 bits and is summed
/// exactly in an i128, then rounded to 24 bits with an unbounded exponent.
pub fn fma(a: u32, b: u32, c: u32) -> (u32, Flags) {
    const SIGN: u32 = 0x8000_0000;
    let (az, bz, cz) = (is_zero_ftz(a), is_zero_ftz(b), is_zero_ftz(c));
    let sp = (a ^ b) & SIGN;
    let sc = c & SIGN;
    let inv_mul = (is_inf(a) && bz) || (is_inf(b) && az);
    if is_nan(a) || is_nan(b) || is_nan(c) || inv_mul {
        let nv = is_snan(a) || is_snan(b) || is_snan(c) || inv_mul;
        return (QNAN, if nv { Flags::NV } else { Flags::NONE });
    }
    let p_inf = is_inf(a) || is_inf(b);
    if p_inf {
        if is_inf(c) && sc != sp {
            return (QNAN, Flags::NV);
        }
        return (sp | 0x7F80_0000, Flags::NONE);
    }
    if is_inf(c) {
        return (c, Flags::NONE);
    }
    if az || bz {
        if cz {
            return (sp & sc, Flags::NONE);
        }
        return (c, Flags::NONE);
    }
    // finite nonzero product; c finite (possibly zero)
    let sig = |x: u32| u128::from((x & 0x007F_FFFF) | 0x0080_0000);
    let bexp = |x: u32| i32::try_from((x >> 23) & 0xFF).unwrap_or(0);
    // each term is (sign, integer magnitude, exponent of its last bit)
    let mut p = (sp != 0, sig(a) * sig(b), bexp(a) + bexp(b) - 300);
    let mut q = if cz {
        (false, 0u128, p.2)
    } else {
        (sc != 0, sig(c), bexp(c) - 150)
    };
    let top = |t: (bool, u128, i32)| t.2 + 127 - t.1.leading_zeros() as i32; // msb exponent
    if q.1 != 0 {
        if top(q) < p.2 - 3 {
            q = (q.0, 1, p.2 - 4);
        } else if top(p) < q.2 - 3 {
            p = (p.0, 1, q.2 - 4);
        }
    }
    let lo = p.2.min(q.2);
    let term = |t: (bool, u128, i32)| {
        let m = (t.1 << (t.2 - lo)) as i128;
        if t.0 {
            -m
        } else {
            m
        }
    };
    let s = term(p) + term(q);
    if s == 0 {
        return (0, Flags::NONE);
    }
    let sign = if s < 0 { SIGN } else { 0 };
    let m = s.unsigned_abs();
    let msb = 127 - m.leading_zeros() as i32;
    // 24-bit significand, rounded to nearest even; value = sig * 2^(e - 150)
    let (mut sig24, mut e) = if msb > 23 {
        let sh = (msb - 23) as u32;
        let q24 = m >> sh;
        let rem = m & ((1u128 << sh) - 1);
        let half = 1u128 << (sh - 1);
        let up = rem > half || (rem == half && q24 & 1 == 1);
        (q24 + u128::from(up), lo + sh as i32 + 150)
    } else {
        (m << (23 - msb) as u32, lo - (23 - msb) + 150)
    };
    if sig24 == 1 << 24 {
        sig24 >>= 1;
        e += 1;
    }
    if e <= 0 {
        return (sign, Flags::UF);
    }
    if e >= 255 {
        return (sign | 0x7F80_0000, Flags::OF);
    }
    let frac = u32::try_from(sig24 & 0x007F_FFFF).unwrap_or(0);
    (sign | ((e as u32) << 23) | frac, Flags::NONE)
}

/// Convenience: the f32 value of a result encoding.
pub fn to_f32(x: u32) -> f32 {
    f32::from_bits(x)
}

/// binary32 `x > y` with the units' FTZ input rule; false if either is NaN.
pub fn gt(x: u32, y: u32) -> bool {
    if is_nan(x) || is_nan(y) {
        return false;
    }
    let key = |v: u32| -> i64 {
        let v = ftz(v);
        let mag = i64::from(v & 0x7FFF_FFFF);
        if v & 0x8000_0000 != 0 {
            -mag
        } else {
            mag
        }
    };
    key(x) > key(y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(x: f32) -> u32 {
        x.to_bits()
    }

    #[test]
    fn basics() {
        assert_eq!(add(b(1.0), b(2.0)), (b(3.0), Flags::NONE));
        assert_eq!(sub(b(1.0), b(1.0)), (0, Flags::NONE));
        assert_eq!(add(0x8000_0000, 0x8000_0000), (0x8000_0000, Flags::NONE));
        assert_eq!(mul(b(-2.0), b(3.0)), (b(-6.0), Flags::NONE));
        assert_eq!(div(b(1.0), b(3.0)), (b(1.0 / 3.0), Flags::NONE));
        assert_eq!(div(b(1.0), 0), (0x7F80_0000, Flags::DZ));
        assert_eq!(div(0, 0), (QNAN, Flags::NV));
        assert_eq!(mul(MAX_FINITE, b(2.0)), (0x7F80_0000, Flags::OF));
    }

    #[test]
    fn flush_rules() {
        // subnormal input reads as zero
        assert_eq!(add(0x0000_0001, 0), (0, Flags::NONE));
        assert_eq!(mul(0x8000_0001, b(1.0)), (0x8000_0000, Flags::NONE));
        // min normal * 0.5 is tiny: flushed, UF
        assert_eq!(mul(MIN_NORMAL, b(0.5)), (0, Flags::UF));
        // (2^-126)(1 - 2^-24) rounds to 2^-126 at 24 bits: not tiny
        let just_below = f64::from(f32::from_bits(MIN_NORMAL)) * (1.0 - 2f64.powi(-25));
        assert_eq!(narrow(just_below, true), (MIN_NORMAL, Flags::NONE));
        // (2^-126)(1 - 2^-24): tiny after rounding (24-bit value 2^-126 - 2^-150)
        let below = f64::from(f32::from_bits(MIN_NORMAL)) * (1.0 - 2f64.powi(-24));
        assert_eq!(narrow(below, true), (0, Flags::UF));
    }
}
