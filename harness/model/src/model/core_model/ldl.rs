//! Step 3 of the core: the binary32 LDL^T factorization and inverse of A
//! in the engine's operation order ([`ldl_inverse`], [`ldl_factors`],
//! [`inverse_from_factors`]), with the pivot and variance-inflation tests.

use super::{tri_index, ONE, PIVOT_REL};
use crate::fp32;
use crate::fpe::Verdict;

/// The binary32 LDL^T inverse of a symmetric 6x6 (lower triangle of `a`
/// read). Returns P's upper triangle and the compares' verdict: a failed
/// pivot or variance test (`singular`), and a pivot or `q_j` that is not
/// positive (`nonpositive`, every compare's first operand against +0).
///
/// Operation order (each line is one rounded binary32 operation; `fma(x,
/// y, z)` is `x y + z` rounded once, `fp32::fma`):
/// - for k = 0..6 (factorization, right-looking):
///   `t_k = a0_kk * 2^-19`; pivot test `d_k > t_k` where `d_k = a_kk`;
///   `inv_k = 1 / d_k`; for i = k+1..6: `l_ik = a_ik * inv_k`;
///   for j = k+1..6, i = j..6: `a_ij = fma(-l_ik, a_jk, a_ij)`
///   (`a_jk` the value before this step's scaling, i.e. unchanged), except
///   the next pivot: `sq = a_k+1,k * a_k+1,k`,
///   `a_k+1,k+1 = fma(-sq, inv_k, a_k+1,k+1)`;
/// - for j = 0..6, i = j+1..5 (M = L^-1, unit lower):
///   `s = l_ij`; for k = j+1..i: `s = fma(l_ik, m_kj, s)`; `m_ij = -s`;
///   the last row, i = 5, in its own sign: `s = -l_5j`; for k = j+1..5:
///   `s = fma(-l_5k, m_kj, s)`; `m_5j = s` (the same value, except that an
///   exact-zero sum is +0 here where the rows above can give -0; the
///   engine then forms `w_5j = m_5j inv_5`, j < 4, as a plain multiply);
/// - for j = 0..6, k = j+1..6: `w_kj = m_kj * inv_k`;
/// - for i <= j (P = M^T D^-1 M): `s = (i == j ? inv_j : w_ji)`;
///   for k = j+1..6: `s = fma(m_ki, w_kj, s)`, except the last term,
///   k = 5: `s = fma(m_5i * m_5j, inv_5, s)` (the product formed before
///   `inv_5` is ready); `P_ij = s`;
/// - for j = 0..6 (variance inflation): `q_j = 1 / t_j` (the pivot test's
///   `t_j = a0_jj 2^-19`); the variance test `q_j > P_jj`. The scaling by
///   2^-19 is exact (a0_jj >= 2^-41 or 0), so this is `P_jj a0_jj >= 2^19`
///   with one rounding (of q_j, formed long before P_jj, so that only the
///   compare follows P). A pivot test alone misses rank deficiency whose
///   null vector is small on the last pivots' coordinates; P_jj a_jj >= 2^19
///   means binary32 cannot resolve coordinate j (it is at most cond(A)).
pub fn ldl_inverse(a_in: &[[u32; 6]; 6]) -> ([u32; 21], Verdict) {
    ldl_inverse_with(a_in, PIVOT_REL)
}

/// The factors of [`ldl_inverse_with`]'s order: L (strictly lower, `l[i][k]`
/// for i > k), M = L^-1 (strictly lower, unit diagonal implied), the pivots'
/// reciprocals, the pivot thresholds `t_k = a0_kk tiny` and the pivot tests'
/// verdict (the variance-inflation tests, which need P, are not included).
#[derive(Clone, Copy, Debug)]
pub struct LdlFactors {
    /// `l[i][k] = a_ik inv_k`, i > k.
    pub l: [[u32; 6]; 6],
    /// `m[i][j]`, i > j: M = L^-1.
    pub m: [[u32; 6]; 6],
    /// `inv[k] = 1 / d_k`.
    pub inv: [u32; 6],
    /// `t[k] = a0_kk tiny`.
    pub t: [u32; 6],
    /// The pivot compares `d_k > t_k`: a failed one (`singular`), a `d_k`
    /// not above +0 (`nonpositive`).
    pub verdict: Verdict,
}

/// The factorization and M = L^-1 of [`ldl_inverse_with`] (the first two
/// steps of its documented order), for callers that use the factors
/// themselves (`examples/x0_from_engine.rs`).
pub fn ldl_factors(a_in: &[[u32; 6]; 6], tiny: u32) -> LdlFactors {
    factors(a_in, tiny, false).0
}

/// [`ldl_factors`] with boosted pivots, for study (`examples/rank_proof`;
/// not in the RTL): a pivot that is not above +0 is replaced by its
/// threshold `t_k` before its reciprocal, as a modified Cholesky does.
/// Returns the factors and whether a pivot was boosted, or None when a
/// threshold is not above +0 either (a diagonal entry of A is zero).
/// Runs whose pivots are all positive get [`ldl_factors`]' bit for bit.
pub fn ldl_factors_boosted(a_in: &[[u32; 6]; 6], tiny: u32) -> Option<(LdlFactors, bool)> {
    let (f, boosted, ok) = factors(a_in, tiny, true);
    ok.then_some((f, boosted))
}

/// The factorization of [`ldl_factors`], its pivots boosted when `boost`
/// is set; returns the factors, whether a pivot was boosted, and false
/// when a pivot to boost had a threshold not above +0.
fn factors(a_in: &[[u32; 6]; 6], tiny: u32, boost: bool) -> (LdlFactors, bool, bool) {
    let mul = |x: u32, y: u32| fp32::mul(x, y).0;
    // one rounding: x * y + z, and z - x * y
    let fma = |x: u32, y: u32, z: u32| fp32::fma(x, y, z).0;
    let fms = |x: u32, y: u32, z: u32| fp32::fma(x ^ 0x8000_0000, y, z).0;
    let mut a = *a_in;
    let mut l = [[0u32; 6]; 6];
    let mut inv = [0u32; 6];
    let mut t = [0u32; 6];
    let mut verdict = Verdict::default();
    let (mut boosted, mut ok) = (false, true);
    for k in 0..6 {
        t[k] = mul(a_in[k][k], tiny);
        verdict.compare(a[k][k], t[k]);
        if boost && !fp32::gt(a[k][k], 0) {
            ok &= fp32::gt(t[k], 0);
            a[k][k] = t[k];
            boosted = true;
        }
        inv[k] = fp32::div(ONE, a[k][k]).0;
        for i in k + 1..6 {
            l[i][k] = mul(a[i][k], inv[k]);
        }
        for j in k + 1..6 {
            for i in j..6 {
                // the next pivot's update: a - (a_ik a_ik) inv_k, so that
                // the square is formed before inv_k is ready (the column
                // chain)
                a[i][j] = if i == k + 1 && j == k + 1 {
                    fms(mul(a[i][k], a[i][k]), inv[k], a[i][j])
                } else {
                    fms(l[i][k], a[j][k], a[i][j])
                };
            }
        }
    }
    let mut m = [[0u32; 6]; 6];
    for j in 0..6 {
        for i in j + 1..6 {
            m[i][j] = if i == 5 {
                // the last row in its own sign: s = -l_5j, then s - l_5k m_kj
                let mut s = l[5][j] ^ 0x8000_0000;
                for k in j + 1..5 {
                    s = fms(l[5][k], m[k][j], s);
                }
                s
            } else {
                let mut s = l[i][j];
                for k in j + 1..i {
                    s = fma(l[i][k], m[k][j], s);
                }
                s ^ 0x8000_0000
            };
        }
    }
    (
        LdlFactors {
            l,
            m,
            inv,
            t,
            verdict,
        },
        boosted,
        ok,
    )
}

/// [`ldl_inverse`] with the relative threshold `tiny` (binary32) in place of
/// [`PIVOT_REL`]: what a core built with another threshold computes. For
/// studying the threshold (`examples/threshold_sweep.rs`); the RTL's is
/// fixed.
pub fn ldl_inverse_with(a_in: &[[u32; 6]; 6], tiny: u32) -> ([u32; 21], Verdict) {
    inverse_from_factors(&ldl_factors(a_in, tiny))
}

/// The rest of [`ldl_inverse_with`]'s order on its factors: w, P and the
/// variance-inflation tests. Returns P's upper triangle and the verdict of
/// every compare (the pivot tests' and the variance tests').
pub fn inverse_from_factors(f: &LdlFactors) -> ([u32; 21], Verdict) {
    let mul = |x: u32, y: u32| fp32::mul(x, y).0;
    let fma = |x: u32, y: u32, z: u32| fp32::fma(x, y, z).0;
    let LdlFactors {
        m,
        inv,
        t,
        mut verdict,
        ..
    } = *f;
    let mut w = [[0u32; 6]; 6];
    for j in 0..6 {
        for k in j + 1..6 {
            w[k][j] = mul(m[k][j], inv[k]);
        }
    }
    let mut p = [0u32; 21];
    for i in 0..6 {
        for j in i..6 {
            let mut s = if i == j { inv[j] } else { w[j][i] };
            for k in j + 1..6 {
                // the last term as (m_5i m_5j) inv_5, so that only the
                // fused multiply-add follows the last reciprocal
                s = if k == 5 {
                    fma(mul(m[5][i], m[5][j]), inv[5], s)
                } else {
                    fma(m[k][i], w[k][j], s)
                };
            }
            p[tri_index(i, j)] = s;
        }
    }
    for j in 0..6 {
        let q = fp32::div(ONE, t[j]).0;
        verdict.compare(q, p[tri_index(j, j)]);
    }
    (p, verdict)
}
