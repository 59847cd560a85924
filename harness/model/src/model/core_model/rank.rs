//! After a failed certificate (docs/numerics.md, "The rank proof"): the
//! proof that the register image is numerically rank deficient
//! ([`rank_deficient`]), which decides between SINGULAR and UNCERT.
//!
//! For the exact image `A_img = H^T W H` (symmetric) and any z,
//! `lambda_min(A_img) <= z^T A_img z / z^T z` (the Rayleigh quotient),
//! with an error quadratic in z's angle to the null vector, so binary32's
//! inverse is a good enough source of z. What the core forms, with A and b
//! at the run's A shift s ([`rank_terms`]):
//! - the seed z = column c of P_fx ([`seed_row`]), by a pass whose
//!   residual is e_c (the value 1 in lane c, so q_r = 0 and r_blk = e_c)
//!   and whose correction has the shift sh = 0: dx = P_fx e_c exactly
//!   (|P_fx| < 2^46 fits the x format), and x = z;
//! - the test pass: the residual with b = 0, `r = -A z` (exact), its block
//!   `(q_r, r_blk)`, and the correction's product `acc = P_fx r_blk`,
//!   whose lane c is `z . r_blk` (P_fx is symmetric);
//! - `Q = z^T A z = -z . r <= -acc_c 2^(8 q_r) + 3 2^(Lz + 8 q_r)`, with
//!   `Lz` the bit length of `max |z|` (r's rounding to r_blk is at most
//!   half of `2^(8 q_r)` per entry) and `z^T z >= 2^(2 Lz - 2)`;
//! - `|A - A_img|_2 <= 6 delta` LSB (delta the certificate's per-entry
//!   bound, [`super::cert_k`]), so
//!   `lambda_min(A_img) <= Q / z^T z + 6 delta`;
//! - with `E = L(A_cc) - 1 - RANK_T` (`L(A_cc)` the bit length of A's
//!   diagonal word c, 0 unless it is positive, so `2^E <= 2^-RANK_T A_cc`),
//!   the run is proved numerically rank deficient when
//!   1. `-acc_c < 2^K`, `K = E + 2 Lz - 4 - 8 q_r`: the correction's
//!      scaling of `acc_c` at `sh = K - 48` (DXS) does not saturate
//!      negative (a result that fits means `-acc_c <= 2^(sh + 47) +
//!      2^(sh - 1) < 2^K`),
//!   2. `6 + 8 q_r <= E + Lz`, that is `Lz + 2 <= K`: the rounding term
//!      `3 2^Lz` is below `2^K` too, so `Q / z^T z < 2^(K + 1 + 8 q_r) /
//!      2^(2 Lz - 2) = 2^(E - 1)`, and
//!   3. `E >= rank_e_min(p, s)`: `7 delta <= 2^(E - 1)`.
//!
//!   Then `lambda_min(A_img) <= 2^(E - 1) + 2^(E - 1) - 2^-T delta <=
//!   2^-T (A_cc - delta) <= 2^-T A_img,cc <= 2^-T lambda_max(A_img)`, so,
//!   for a positive semidefinite W (then `A_img` is too),
//!   `cond_2(A_img) >= 2^RANK_T`.
//!
//! The statement holds whatever binary32 did: no image with a positive
//! semidefinite W and `cond_2(A_img) < 2^RANK_T` can pass. Measured
//! (`examples/inverse_certificate`) on 300,000 rank-deficient images:
//! 54,913 of the 59,437 that fail the certificate are proved (with the
//! Newton step's P').

use super::{residual, residual_block, scale_dx, tri_index, CoreParams, NormalEquations, A_EXT};

/// The rank proof's tolerance: SINGULAR after a failed certificate means
/// `lambda_min(A_img) <= 2^-RANK_T A_img,cc` for the seed's coordinate c.
/// Its floor is the image's own rounding: `6 delta` is about 2^-38 of
/// A's largest words at the largest A shift (docs/numerics.md).
pub const RANK_T: i32 = 33;

/// The seed's coordinate: the row of the first entry of P (upper triangle,
/// row-major, as [`super::p_fixed`] and PC order them) whose biased
/// exponent is E_max. For a P dominated by `v v^T / sigma`, that entry's
/// row and column both carry a large share of the null vector v.
pub fn seed_row(pm: &[u32; 21]) -> usize {
    let e_max = super::p_e_max(pm);
    let mut k = 0;
    for i in 0..6 {
        for _ in i..6 {
            if ((pm[k] >> 23) & 0xFF) as i32 == e_max {
                return i;
            }
            k += 1;
        }
    }
    0
}

/// The smallest `E` with `7 delta <= 2^(E - 1)` at A shift `shift`:
/// `delta = 1/2 + N 2^(shift + A_EXT - SH)` LSB of A (fraction A_FRAC + s
/// + A_EXT), `SH = A_INT - G_INT + 1`, so the condition is `7 (2^SH + 2 N
/// 2^(shift + A_EXT)) <= 2^(E + SH)` in integers.
pub fn rank_e_min(p: &CoreParams, shift: u32) -> i32 {
    let sh = p.a_int() - p.g_int() + 1;
    let need = 7 * ((1u64 << sh) + ((2 * p.n as u64) << (shift + A_EXT)));
    let mut e = 0i32;
    while (1u64 << (e as u32 + sh)) < need {
        e += 1;
    }
    e
}

/// The bit length of A's diagonal word c at the run's A shift, 0 unless
/// it is positive.
pub fn diag_len(ne: &NormalEquations, c: usize) -> i32 {
    let v = ne.a[c][c];
    if v > 0 {
        super::bit_len(v as u128) as i32
    } else {
        0
    }
}

/// What the rank proof's two passes form (the module's header).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RankTerms {
    /// The seed's coordinate ([`seed_row`]).
    pub c: usize,
    /// The seed z = column c of P_fx, as x-format words.
    pub z: [i128; 6],
    /// `Lz`, the bit length of `max |z|`.
    pub lz: i32,
    /// The test pass's exact residual `r = -A z`.
    pub r: [i128; 6],
    /// Its block exponent.
    pub q_r: i32,
    /// Lane c of `P_fx r_blk`: `z . r_blk`.
    pub acc_c: i128,
}

/// The seed pass and the test pass: `pm` is P (binary32) and `pfx` its
/// block fixed point.
pub fn rank_terms(
    p: &CoreParams,
    ne: &NormalEquations,
    pm: &[u32; 21],
    pfx: &[i128; 21],
) -> RankTerms {
    let xfmt = p.x_fmt();
    let c = seed_row(pm);
    // the seed pass: r = e_c, so q_r = 0 and r_blk = e_c, and DXS at sh =
    // 0 gives dx = P_fx e_c exactly (|P_fx| < 2^46 fits the x format); x
    // was 0, so x = z
    let z: [i128; 6] = std::array::from_fn(|j| pfx[tri_index(j.min(c), j.max(c))]);
    let lz = super::bit_len(z.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0)) as i32;
    // the test pass: r = -A z (b = 0), its block, and lane c of P_fx r_blk
    let r = residual(&ne.a, &[0; 6], &z, xfmt);
    let (q_r, rblk) = residual_block(&r);
    let acc_c = (0..6)
        .map(|l| pfx[tri_index(c.min(l), c.max(l))] * rblk[l])
        .sum();
    RankTerms {
        c,
        z,
        lz,
        r,
        q_r,
        acc_c,
    }
}

/// The rank proof of a run whose certificate failed: true when it shows
/// `lambda_min(A_img) <= 2^-RANK_T A_img,cc` (SINGULAR), false when it
/// does not (UNCERT). `pm` is P (binary32) and `pfx` its block fixed
/// point.
pub fn rank_deficient(
    p: &CoreParams,
    ne: &NormalEquations,
    pm: &[u32; 21],
    pfx: &[i128; 21],
) -> bool {
    let t = rank_terms(p, ne, pm, pfx);
    let e = diag_len(ne, t.c) - 1 - RANK_T;
    let k = e + 2 * t.lz - 4 - 8 * t.q_r;
    // condition 1: DXS's scaling of acc_c at sh = K - 48 does not saturate
    // negative
    let (_, sat) = scale_dx(t.acc_c, k - 48, p.x_fmt());
    let neg_sat = sat && t.acc_c < 0;
    !neg_sat && 6 + 8 * t.q_r <= e + t.lz && e >= rank_e_min(p, ne.shift)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_delta_condition_holds_at_e_min_and_not_below() {
        for n in [6usize, 8] {
            let p = CoreParams {
                n,
                ..CoreParams::default()
            };
            for s in 0..=super::super::A_SHIFT_MAX {
                let e = rank_e_min(&p, s);
                // delta = 1/2 + N 2^(s - SH) in f64 (exact: small powers of two)
                let sh = (p.a_int() - p.g_int() + 1) as i32;
                let delta = 0.5 + n as f64 * (2f64).powi((s + A_EXT) as i32 - sh);
                assert!(7.0 * delta <= (2f64).powi(e - 1), "n {n} s {s} e {e}");
                assert!(7.0 * delta > (2f64).powi(e - 2), "n {n} s {s} e {e}");
            }
        }
    }
}
