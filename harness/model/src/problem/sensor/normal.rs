//! The platform-independent Gaussian sampler of the data-set generators:
//! uniform draws ([`unit_f64`]), a portable natural logarithm
//! ([`ln_portable`]) and standard normal draws ([`std_normal`]), from IEEE
//! `+ - * / sqrt` only, so the same seed gives the same bits everywhere.

use rand::RngCore;

/// A uniform draw in [0, 1) with 53 random bits.
pub fn unit_f64<R: RngCore + ?Sized>(rng: &mut R) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

/// Natural logarithm of a positive finite `x`, from IEEE `+ - * /` only, so
/// it gives the same bits on every platform (the platform `ln` may differ in
/// the last ulp). Error below 2 ulp on (0, inf); checked in the tests.
pub fn ln_portable(x: f64) -> f64 {
    debug_assert!(x > 0.0 && x.is_finite());
    let mut x = x;
    let mut e: i64 = 0;
    if x < f64::MIN_POSITIVE {
        x *= 18_014_398_509_481_984.0; // 2^54
        e -= 54;
    }
    let bits = x.to_bits();
    e += ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    // m in (1/sqrt2, sqrt2]; ln m = 2 atanh(s), s = (m-1)/(m+1), |s| <= 0.1716,
    // s^2 <= 0.0295: the series sum_k s^2k / (2k+1) to k = 12 leaves a
    // remainder below 0.0295^13 / 27 < 1e-21.
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let mut p = 0.0;
    for k in (0..=12).rev() {
        p = p * s2 + 1.0 / (2 * k + 1) as f64;
    }
    // ln 2 split (fdlibm's ln2_hi, ln2_lo) so that e * ln2_hi is exact for
    // |e| < 2^11.
    let ln2_hi = f64::from_bits(0x3fe6_2e42_fee0_0000);
    let ln2_lo = f64::from_bits(0x3dea_39ef_3579_3c76);
    let ef = e as f64;
    ef * ln2_hi + (2.0 * s * p + ef * ln2_lo)
}

/// A standard normal draw (Marsaglia's polar method) that uses only
/// [`unit_f64`], IEEE arithmetic, `sqrt` and [`ln_portable`]: the same seed
/// gives the same bits on every platform. One of the pair is discarded.
pub fn std_normal<R: RngCore + ?Sized>(rng: &mut R) -> f64 {
    loop {
        let u = 2.0 * unit_f64(rng) - 1.0;
        let v = 2.0 * unit_f64(rng) - 1.0;
        let s = u * u + v * v;
        if s > 0.0 && s < 1.0 {
            return u * (-2.0 * ln_portable(s) / s).sqrt();
        }
    }
}
