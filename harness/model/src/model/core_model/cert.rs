//! Between the binary32 inverse and the refinement (docs/numerics.md,
//! "Operation order", steps 4 and 5): the inverse's certificate
//! ([`certified`]), the rank test of a run whose pivot or variance tests
//! flagged A.
//!
//! The test is `|I - A_img P~|_inf < 1`, where `P~ = P_fx 2^(-8 q_P)` is the
//! block fixed-point inverse the refinement uses and `A_img = H^T W H` the
//! exact normal matrix of the register image. When it holds, `A_img P~` is
//! invertible, so `A_img` is: the register image has full rank, whatever
//! binary32 did. For a singular `A_img` no matrix passes (`A_img P~` has
//! the eigenvalue 0, so `I - A_img P~` has the eigenvalue 1, and every
//! induced norm is at least 1). As `A_img` and `P~` are symmetric, it is
//! also `|I - P~ A_img|_1 < 1`, the refinement's contraction in the 1-norm
//! (the certificate's form before A and b had A_EXT more bits, when A's
//! words could be the array's broadcast operand).
//!
//! What the core forms (docs/numerics.md, "The certificate (CERT)"): with `A`
//! its normal matrix at the run's A shift s (fraction `F = A_FRAC + s +
//! A_EXT`, within `delta` LSB of `A_img` per entry, from the roundings of G
//! and A), `S = 8 q_P + F` and, per column c, the exact `C_jc = sum_l
//! A[j][l] P_fx[l][c]` (the residual's product on the array with P_fx's
//! column c as the vector, A's words on the lanes) and `r_jc = (j == c ?
//! 2^S : 0) - C_jc` (`(I - A P~)_jc 2^S`), summed per row j (the array's
//! lane j, over the six products):
//! - each `|r_jc|` bounded from above at a granularity of `2^CERT_LSB`:
//!   `h = r_jc >> CERT_LSB` (arithmetic), `e_jc = (h ^ sign) + 1` (h + 1
//!   for r >= 0, -h for r < 0), so `|r_jc| <= e_jc 2^CERT_LSB`;
//! - the margin for `A_img - A`: `|(A_img - A) P~|_inf <= 6 delta 2^-F
//!   |P~|_inf`, with `|P~|_inf <= 6 max|P_fx| 2^(-8 q_P)` and `max|P_fx| <=
//!   2^u`, `u = E_max - 126 + 8 q_P` (39..46): `m = CERT_K 2^(u - CERT_LSB
//!   + A_EXT)`, `CERT_K >= 36 delta 2^-A_EXT` ([`cert_k`]);
//! - certified when `CERT_LSB <= S <= CERT_S_MAX` and every row has `m +
//!   sum_c e_jc < 2^(S - CERT_LSB)`.
//!
//! Every step rounds towards a larger norm, so the test is sound: a pass
//! implies `|I - A_img P~|_inf < 1`.

use super::{tri_index, CoreParams, NormalEquations, A_EXT, A_SHIFT_MAX};

/// The granularity of the certificate's row sums: each `|r_jc|` is
/// bounded by a multiple of `2^CERT_LSB` (in `C`'s units, `2^-S` of 1),
/// which adds at most `6 2^(CERT_LSB - S)` to the norm: below 3e-6 for
/// every certified run measured (S >= 64, `examples/inverse_certificate`).
pub const CERT_LSB: u32 = 36 + A_EXT;

/// The largest `S` the certificate accepts: `2^S` and every `C_jc`
/// (`|C_jc| < 6 2^(46.2 + A_EXT) 2^47`) fit the sums' `RES_W` bits with
/// their sign.
pub const CERT_S_MAX: i32 = 96 + A_EXT as i32;

/// `CERT_K`, the margin's factor at A shift `shift`, in units of
/// `2^A_EXT`: `delta = 1/2 + N 2^(A_FRAC + s + A_EXT - G_FRAC - 1)` LSB of
/// A (of fraction `F = A_FRAC + s + A_EXT`) bounds `|A_ij - (H^T W
/// H)_ij|` (A's own rounding, half an LSB, and H^T times G's, N terms of
/// `|H| <= 1` times half an LSB of G), and `|(A_img - A) P~|_inf <= (6 delta
/// 2^-F) (6 max|P_fx| 2^(-8 q_P))`; `CERT_K = ceil(18 / 2^A_EXT) + ceil(36
/// N 2^s / 2^(A_INT - G_INT + 1)) >= 36 delta 2^-A_EXT`. At s = 0: 16 at
/// N = 6, 20 at N = 8 (A_EXT = 4). G's term doubles with each step of s
/// (the same absolute error in a finer LSB); A's own is 2.
pub fn cert_k(p: &CoreParams, shift: u32) -> u64 {
    assert!(shift <= A_SHIFT_MAX, "A shift {shift} above {A_SHIFT_MAX}");
    let n = p.n as u64;
    // A_FRAC - G_FRAC - 1 = G_INT - A_INT - 1 < 0: 36 N 2^s 2^-(A_INT - G_INT + 1)
    let sh = p.a_int() - p.g_int() + 1;
    18u64.div_ceil(1 << A_EXT) + ((36 * n) << shift).div_ceil(1 << sh)
}

/// `u = E_max - 126 + 8 q_P`, the bound `max|P_fx| < 2^u` of a block
/// fixed-point P whose largest binary32 exponent is `e_max` (39..46 for
/// the binary32 P; a Newton step's P' is held to `u + 1`).
pub fn p_bound(e_max: i32, q_p: i32) -> i32 {
    e_max - 126 + 8 * q_p
}

/// The certificate: true when `|I - A_img P~|_inf < 1` is shown by the
/// core's bound (above). `ne` gives A at the run's A shift, `q_p` and
/// `pfx` P's block fixed point ([`super::p_fixed`]) and `e_max` the
/// largest biased exponent of P's 21 binary32 entries.
pub fn certified(
    p: &CoreParams,
    ne: &NormalEquations,
    q_p: i32,
    pfx: &[i128; 21],
    e_max: i32,
) -> bool {
    column_bounds(p, ne, q_p, pfx, e_max)
        .is_some_and(|(sums, limit)| sums.iter().all(|&v| v < limit))
}

/// The certificate's six sums `m + sum_c e_jc`, one per row j of `2^S I -
/// A P_fx` (the array's lane j over CERT's six columns), and their limit
/// `2^(S - CERT_LSB)` (so `sums[j] / limit` bounds the absolute sum of row j
/// of `I - A_img P~` from above), or None when S is out of range.
pub fn column_bounds(
    p: &CoreParams,
    ne: &NormalEquations,
    q_p: i32,
    pfx: &[i128; 21],
    e_max: i32,
) -> Option<([u128; 6], u128)> {
    let a = &ne.a;
    let s = 8 * q_p + ne.fmt(p).frac;
    if s < CERT_LSB as i32 || s > CERT_S_MAX {
        return None;
    }
    let u = p_bound(e_max, q_p);
    // 39..46 for the binary32 P, one more for a Newton step's P
    debug_assert!((39..=47).contains(&u), "u = {u}");
    let margin = u128::from(cert_k(p, ne.shift)) << (u - CERT_LSB as i32 + A_EXT as i32);
    // row j's sum over the columns c of r = 2^S I - A P_fx (the array's
    // lane j across CERT's six products)
    let mut sums = [margin; 6];
    for (j, acc) in sums.iter_mut().enumerate() {
        for c in 0..6 {
            let cjc: i128 = (0..6).map(|l| a[j][l] * pfx[tri_index(l, c)]).sum();
            let r = if j == c { (1i128 << s) - cjc } else { -cjc };
            let h = r >> CERT_LSB;
            *acc += ((h ^ (h >> 127)) + 1) as u128;
        }
    }
    Some((sums, 1u128 << (s - CERT_LSB as i32)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cases::{self, CaseFamily};
    use crate::core_model::{
        a_binary32, ldl_inverse, normal_equations, p_e_max, p_fixed, CoreInput,
    };
    use crate::quantize;

    /// `|I - A_img P~|_inf` in f64, with `A_img = H^T W H` of the register
    /// words formed exactly (i128, in units of 2^-93) and `P~` exact, and
    /// the evaluation's error bound (64 eps times the largest column sum
    /// of `|P~| |A_img|`).
    fn image_norm(inp: &CoreInput, q_p: i32, pfx: &[i128; 21]) -> (f64, f64) {
        let n = inp.y.len();
        let w = |i: usize, k: usize| i128::from(if i <= k { inp.w[i][k] } else { inp.w[k][i] });
        let mut a = [[0i128; 6]; 6];
        for (j, row) in a.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                for i in 0..n {
                    for k in 0..n {
                        *v += i128::from(inp.h[i][j]) * w(i, k) * i128::from(inp.h[k][c]);
                    }
                }
            }
        }
        let scale = 2f64.powi(-8 * q_p - 93);
        let (mut norm, mut mag) = (0f64, 0f64);
        for j in 0..6 {
            let (mut col, mut col_mag) = (0f64, 0f64);
            for c in 0..6 {
                let terms = (0..6).map(|l| a[j][l] as f64 * pfx[tri_index(l, c)] as f64);
                let pa: f64 = terms.clone().sum::<f64>() * scale;
                col += (f64::from(u8::from(j == c)) - pa).abs();
                col_mag += terms.map(f64::abs).sum::<f64>() * scale;
            }
            norm = norm.max(col);
            mag = mag.max(col_mag);
        }
        (norm, 64.0 * f64::EPSILON * (mag + 6.0))
    }

    /// The margin's factor at the two builds, as docs/numerics.md states it
    /// (at least `36 delta 2^-A_EXT` and less than 2 above it; delta =
    /// 0.5 + 6 and 0.5 + 8 LSB at s = 0 and A_EXT = 4, G's part doubling
    /// with each step of the A shift s).
    #[test]
    fn the_margin_factor_bounds_36_delta() {
        for (n, delta_g, k0) in [(6, 0.375, 16), (8, 0.5, 20)] {
            let p = CoreParams {
                n,
                ..CoreParams::default()
            };
            assert_eq!(cert_k(&p, 0), k0, "N = {n}");
            for s in 0..=A_SHIFT_MAX {
                let delta = 0.5 + delta_g * f64::from(1u32 << (s + A_EXT));
                let k = cert_k(&p, s) as f64;
                let want = 36.0 * delta / f64::from(1u32 << A_EXT);
                assert!(
                    k >= want && k < want + 2.0,
                    "N = {n}, s = {s}: {k} for {want}"
                );
            }
        }
    }

    /// The bound is conservative: on every image whose inverse the core
    /// could scale, the certificate's bounded norm is at least the
    /// image's own `|I - A_img P~|_inf` (up to the f64 evaluation's error),
    /// so a pass means a norm below 1; and the test passes on many.
    #[test]
    fn the_bound_is_above_the_images_norm() {
        let p = CoreParams::default();
        let (mut checked, mut passed, mut tightest) = (0, 0, f64::INFINITY);
        for k in 0..3000 {
            let g = cases::generate(cases::case_seed(41, k), CaseFamily::IllConditioned, 6);
            let Ok(s) = quantize::quantize(&g.problem, 6) else {
                continue;
            };
            let ne = normal_equations(&p, &s.input);
            let (pm, v) = ldl_inverse(&a_binary32(&ne.a_eng, p.a_fmt()));
            if v.nonpositive {
                continue;
            }
            let Some((q_p, pfx)) = p_fixed(&pm, p.x_fmt()) else {
                continue;
            };
            let Some((sums, limit)) = column_bounds(&p, &ne, q_p, &pfx, p_e_max(&pm)) else {
                continue;
            };
            let bound = sums
                .iter()
                .map(|&v| v as f64 / limit as f64)
                .fold(0f64, f64::max);
            let (norm, tol) = image_norm(&s.input, q_p, &pfx);
            assert!(
                bound >= norm - tol,
                "case {k}: bound {bound:.12e} below the image's norm {norm:.12e} (tolerance {tol:.3e})"
            );
            checked += 1;
            passed += usize::from(certified(&p, &ne, q_p, &pfx, p_e_max(&pm)));
            tightest = tightest.min(bound - norm);
        }
        eprintln!(
            "cert: {checked} bounds checked, {passed} certified, tightest slack {tightest:.3e}"
        );
        assert!(
            checked > 2000 && passed > 2000,
            "{checked} checked, {passed} certified"
        );
    }
}
