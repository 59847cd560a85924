//! Fixed-point formats and the bit-true fixed<->float conversions.
//!
//! A [`FixFormat`] is a signed two's complement word of `width` bits whose
//! value is `raw * 2^-frac`. The conversions follow `docs/numerics.md` and
//! are computed here with exact integer arithmetic (no floating point):
//! - [`fix_to_f32`]: round to nearest even; zero gives +0; a result below
//!   2^-126 after rounding flushes to a signed zero with UF; beyond the
//!   binary32 range gives +-inf with OF;
//! - [`f32_to_fix`]: round to nearest even of `x * 2^frac`; zero and
//!   subnormal inputs give 0; out-of-range values (and +-inf) saturate to the
//!   format's bounds with OF; NaN gives 0 with NV.

use crate::fp32::Flags;

/// A signed fixed-point format: `width` bits, `frac` of them fractional.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FixFormat {
    /// Total width in bits, 2..=128.
    pub width: u32,
    /// Fraction bits (value = raw * 2^-frac).
    pub frac: i32,
}

impl FixFormat {
    /// A format with `width` bits and `frac` fraction bits.
    pub const fn new(width: u32, frac: i32) -> FixFormat {
        FixFormat { width, frac }
    }
    /// Largest raw value, 2^(width-1) - 1.
    pub fn max_raw(&self) -> i128 {
        if self.width >= 128 {
            i128::MAX
        } else {
            (1i128 << (self.width - 1)) - 1
        }
    }
    /// Smallest raw value, -2^(width-1).
    pub fn min_raw(&self) -> i128 {
        if self.width >= 128 {
            i128::MIN
        } else {
            -(1i128 << (self.width - 1))
        }
    }
    /// Sign-extends the low `width` bits of `bits`.
    pub fn sign_extend(&self, bits: u128) -> i128 {
        let sh = 128 - self.width;
        ((bits << sh) as i128) >> sh
    }
    /// The low `width` bits of a raw value (its register image).
    pub fn to_bits(&self, raw: i128) -> u128 {
        if self.width >= 128 {
            raw as u128
        } else {
            (raw as u128) & ((1u128 << self.width) - 1)
        }
    }
    /// The real value of a raw word (exact for widths up to 53 bits).
    pub fn to_f64(&self, raw: i128) -> f64 {
        raw as f64 * 2f64.powi(-self.frac)
    }
}

/// Rounds `mag / 2^shift` to nearest, ties to even (exact integer arithmetic).
pub fn round_shift_rne(mag: u128, shift: u32) -> u128 {
    if shift == 0 {
        return mag;
    }
    if shift >= 128 {
        // mag < 2^128 <= 2^shift: the quotient is below 1; it rounds up only
        // when strictly above one half, which needs shift == 128 and mag > 2^127
        return u128::from(shift == 128 && mag > (1u128 << 127));
    }
    let q = mag >> shift;
    let rem = mag & ((1u128 << shift) - 1);
    let half = 1u128 << (shift - 1);
    if rem > half || (rem == half && (q & 1) == 1) {
        q + 1
    } else {
        q
    }
}

/// Fixed -> binary32: `raw * 2^-frac`, rounded to nearest even.
pub fn fix_to_f32(raw: i128, fmt: FixFormat) -> (u32, Flags) {
    if raw == 0 {
        return (0, Flags::NONE);
    }
    let sign: u32 = if raw < 0 { 0x8000_0000 } else { 0 };
    let mag = raw.unsigned_abs();
    let p = 127 - mag.leading_zeros() as i32; // index of the leading one
    let (mut sig, mut e) = if p <= 23 {
        (mag << (23 - p), p - fmt.frac)
    } else {
        (round_shift_rne(mag, (p - 23) as u32), p - fmt.frac)
    };
    if sig == 1 << 24 {
        sig >>= 1;
        e += 1;
    }
    let biased = e + 127;
    if biased >= 255 {
        return (sign | 0x7F80_0000, Flags::OF);
    }
    if biased <= 0 {
        return (sign, Flags::UF);
    }
    (
        sign | ((biased as u32) << 23) | (sig as u32 & 0x007F_FFFF),
        Flags::NONE,
    )
}

/// Binary32 -> fixed: `round(x * 2^frac)` to nearest even, saturating.
pub fn f32_to_fix(x: u32, fmt: FixFormat) -> (i128, Flags) {
    let neg = x & 0x8000_0000 != 0;
    let exp = ((x >> 23) & 0xFF) as i32;
    let man = x & 0x007F_FFFF;
    let sat = if neg { fmt.min_raw() } else { fmt.max_raw() };
    if exp == 0xFF {
        return if man != 0 {
            (0, Flags::NV)
        } else {
            (sat, Flags::OF)
        };
    }
    if exp == 0 {
        return (0, Flags::NONE);
    }
    let sig = u128::from(man | 0x0080_0000);
    // x * 2^frac = sig * 2^(exp - 150 + frac)
    let e2 = exp - 150 + fmt.frac;
    let mag: u128 = if e2 >= 0 {
        if e2 > 103 {
            // sig * 2^e2 >= 2^126 beyond any 2..=127-bit format's reach
            return (sat, Flags::OF);
        }
        sig << e2
    } else {
        round_shift_rne(sig, (-e2) as u32)
    };
    let limit = if neg {
        fmt.min_raw().unsigned_abs()
    } else {
        fmt.max_raw() as u128
    };
    if mag > limit {
        return (sat, Flags::OF);
    }
    let v = mag as i128;
    (if neg { -v } else { v }, Flags::NONE)
}

#[cfg(test)]
mod tests {
    use super::*;

    const Q16: FixFormat = FixFormat::new(32, 16);

    #[test]
    fn round_trip_simple() {
        assert_eq!(fix_to_f32(1 << 16, Q16), (1.0f32.to_bits(), Flags::NONE));
        assert_eq!(
            fix_to_f32(-(3 << 15), Q16),
            ((-1.5f32).to_bits(), Flags::NONE)
        );
        assert_eq!(f32_to_fix(1.5f32.to_bits(), Q16), (3 << 15, Flags::NONE));
        assert_eq!(
            f32_to_fix((-1.0f32).to_bits(), Q16),
            (-(1 << 16), Flags::NONE)
        );
    }

    #[test]
    fn rounding_ties_to_even() {
        // 2^25 + 1 needs 26 bits; 24-bit rounding: 2^25+1 -> tie? no: 2 ulps
        let f = FixFormat::new(32, 0);
        // 2^24 + 1 is a tie between 2^24 and 2^24 + 2: even is 2^24
        assert_eq!(fix_to_f32((1 << 24) + 1, f).0, 16_777_216f32.to_bits());
        // 2^24 + 3 is a tie between 2^24 + 2 and 2^24 + 4: even is 2^24 + 4
        assert_eq!(fix_to_f32((1 << 24) + 3, f).0, 16_777_220f32.to_bits());
        // 0.5 and 1.5 and 2.5 to integers
        assert_eq!(f32_to_fix(0.5f32.to_bits(), f).0, 0);
        assert_eq!(f32_to_fix(1.5f32.to_bits(), f).0, 2);
        assert_eq!(f32_to_fix(2.5f32.to_bits(), f).0, 2);
        assert_eq!(f32_to_fix((-2.5f32).to_bits(), f).0, -2);
    }

    #[test]
    fn saturation() {
        let f = FixFormat::new(16, 0);
        assert_eq!(f32_to_fix(32767.0f32.to_bits(), f), (32767, Flags::NONE));
        assert_eq!(f32_to_fix(32768.0f32.to_bits(), f), (32767, Flags::OF));
        assert_eq!(
            f32_to_fix((-32768.0f32).to_bits(), f),
            (-32768, Flags::NONE)
        );
        assert_eq!(f32_to_fix((-32769.0f32).to_bits(), f), (-32768, Flags::OF));
        assert_eq!(f32_to_fix(0x7F80_0000, f), (32767, Flags::OF));
        assert_eq!(f32_to_fix(0x7FC0_0000, f), (0, Flags::NV));
    }

    #[test]
    fn tiny_and_huge() {
        let f = FixFormat::new(32, 150);
        assert_eq!(fix_to_f32(1, f), (0, Flags::UF));
        assert_eq!(fix_to_f32(-(1 << 24), f), (0x8080_0000, Flags::NONE));
        assert_eq!(fix_to_f32(-(1 << 23), f), (0x8000_0000, Flags::UF));
    }
}
