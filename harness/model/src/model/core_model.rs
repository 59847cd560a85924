//! Bit-true model of the full iVisNav core.
//!
//! [`run`] takes the exact register contents the driver writes (H, W, y as
//! Q1.31 words) and returns the exact contents the RTL produces (x and P as
//! binary32 bit patterns, and the status flags). It is written from the
//! arithmetic documented in `docs/numerics.md` ("The core"), with the
//! binary32 operations of [`crate::fp32`] and the conversions of
//! [`crate::fixed`]:
//!
//! 1. `G = W [H | y]`, exact products and sums, rounded half-up to the
//!    48-bit G format;
//! 2. `A = H^T G_H`, `b = H^T g_y`, exact, rounded half-up to the 48-bit A
//!    format;
//! 3. `A` to binary32, then an LDL^T factorization and inverse in binary32
//!    (operation order given in [`ldl_inverse`]), with the pivot test
//!    `d_k > 2^-18 * a_kk` (else SINGULAR);
//! 4. `ITERS` passes of `r = b - A x` (exact, wide fixed point), `r` to
//!    binary32, `dx = P r` in binary32, `dx` to the 48-bit x format, and
//!    `x += dx` (saturating); the first pass starts from x = 0, so it is the
//!    plain binary32 solve, and the later ones are iterative refinement,
//!    guarded against divergence (ILL_CONDITIONED);
//! 5. `x` to binary32.

// Index loops below mirror the documented formulas (a_ij, l_ik, ...).
#![allow(clippy::needless_range_loop)]

use crate::fixed::{self, FixFormat};
use crate::fp32;

/// Width of the input registers (H, W, y): Q1.31.
pub const IN_FRAC: i32 = 31;
/// Width of the G, A, b and x words.
pub const WORD48: u32 = 48;
// shared with the engine's programs (defined where fpe.rs can use them
// without importing this module)
pub use crate::fp32::{gt as fp32_gt, ONE};
pub use crate::fpe::PIVOT_REL;
pub use crate::tri::tri_index;

/// The datapath sequencer's states in code order: `S_<name>` of
/// `ivisnav_core.v` (generated into `rtl/core/core_states.vh`), the value of
/// the top's debug port `o_state`.
pub const SEQUENCER_STATES: [&str; 10] = [
    "IDLE", "P1", "P2", "INV", "RES", "BLK", "MV", "DXS", "UPD", "OUT",
];

/// Build-time parameters of the core (Verilog parameters of the top).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CoreParams {
    /// Number of beacons (rows of H), 6..=16.
    pub n: usize,
    /// Solve passes: 1 = plain binary32 solve, each further pass is one
    /// step of iterative refinement.
    pub iters: usize,
    /// Integer bits of the x format (excluding the sign).
    pub x_int: u32,
}

impl Default for CoreParams {
    fn default() -> Self {
        CoreParams {
            n: 6,
            iters: 3,
            x_int: 12,
        }
    }
}

/// ceil(log2(v + 1)): bits needed for magnitudes up to v.
fn bits_for(v: u64) -> u32 {
    64 - v.leading_zeros()
}

impl CoreParams {
    /// Integer bits of G (|G| <= N for Q1.31 inputs).
    pub fn g_int(&self) -> u32 {
        bits_for(self.n as u64)
    }
    /// G format: 48 bits, fraction 47 - g_int.
    pub fn g_fmt(&self) -> FixFormat {
        FixFormat::new(WORD48, 47 - self.g_int() as i32)
    }
    /// Integer bits of A and b (|A|, |b| <= N^2).
    pub fn a_int(&self) -> u32 {
        bits_for((self.n * self.n) as u64)
    }
    /// A and b format: 48 bits, fraction 47 - a_int.
    pub fn a_fmt(&self) -> FixFormat {
        FixFormat::new(WORD48, 47 - self.a_int() as i32)
    }
    /// x format: 48 bits, fraction 47 - x_int.
    pub fn x_fmt(&self) -> FixFormat {
        FixFormat::new(WORD48, 47 - self.x_int as i32)
    }
    /// Residual format: exact `b - A x`, fraction a_frac + x_frac.
    pub fn r_fmt(&self) -> FixFormat {
        // |A x| <= 6 * 2^47 * 2^47, plus |b| << x_frac: 96 + 3 + 1 bits
        FixFormat::new(2 * WORD48 + 4, self.a_fmt().frac + self.x_fmt().frac)
    }
}

/// Status flags of a run (the STATUS register's error bits).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CoreFlags {
    /// A pivot failed `d_k > 2^-18 a_kk`; x and P are zero.
    pub singular: bool,
    /// x or a correction saturated its fixed-point format.
    pub overflow: bool,
    /// A refinement step failed to contract; it was not applied.
    pub ill_conditioned: bool,
}

impl CoreFlags {
    /// The run's outcome as the lower-case status name of `ivisnav solve`
    /// (`ok`, `ill_conditioned`, `overflow`, `singular`; SINGULAR first).
    pub fn status(&self) -> &'static str {
        if self.singular {
            "singular"
        } else if self.overflow {
            "overflow"
        } else if self.ill_conditioned {
            "ill_conditioned"
        } else {
            "ok"
        }
    }
}

/// Register contents written by the driver.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CoreInput {
    /// H, N rows of 6 Q1.31 words.
    pub h: Vec<[i32; 6]>,
    /// W, N x N, symmetric; only the upper triangle (j >= i) is read.
    pub w: Vec<Vec<i32>>,
    /// y, N Q1.31 words.
    pub y: Vec<i32>,
}

/// Register contents produced by the core.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CoreOutput {
    /// x as binary32 bits.
    pub x: [u32; 6],
    /// P = A^-1 upper triangle, row-major (P00, P01, ..., P05, P11, ...).
    pub p: [u32; 21],
    /// Status flags.
    pub flags: CoreFlags,
    /// Solve passes completed (a refused refinement step is not counted).
    pub passes: usize,
}

/// Arithmetic shift right by `s` with rounding half up: floor(v/2^s + 1/2).
pub fn round_half_up(v: i128, s: u32) -> i128 {
    if s == 0 {
        v
    } else {
        (v + (1i128 << (s - 1))) >> s
    }
}

/// Stage 1 and 2: G = W [H | y], then A = H^T G_H and b = H^T g_y, exact
/// and rounded half-up. Returns (A as 6x6 symmetric raw words, b raw).
pub fn normal_equations(p: &CoreParams, inp: &CoreInput) -> ([[i128; 6]; 6], [i128; 6]) {
    let n = p.n;
    let wij = |i: usize, j: usize| -> i128 {
        if i <= j {
            i128::from(inp.w[i][j])
        } else {
            i128::from(inp.w[j][i])
        }
    };
    // products of two Q1.31 words carry 62 fraction bits
    let g_shift = (2 * IN_FRAC - p.g_fmt().frac) as u32;
    let mut g = vec![[0i128; 7]; n];
    for (i, gi) in g.iter_mut().enumerate() {
        for (c, gic) in gi.iter_mut().enumerate() {
            let mut acc: i128 = 0;
            for k in 0..n {
                let m = if c < 6 {
                    i128::from(inp.h[k][c])
                } else {
                    i128::from(inp.y[k])
                };
                acc += wij(i, k) * m;
            }
            *gic = round_half_up(acc, g_shift);
        }
    }
    // products H (31) x G (g_frac)
    let a_shift = (IN_FRAC + p.g_fmt().frac - p.a_fmt().frac) as u32;
    let mut a = [[0i128; 6]; 6];
    let mut b = [0i128; 6];
    for j in 0..6 {
        for c in 0..7 {
            let mut acc: i128 = 0;
            for (hi, gi) in inp.h.iter().zip(&g) {
                acc += i128::from(hi[j]) * gi[c];
            }
            let v = round_half_up(acc, a_shift);
            if c < 6 {
                a[j][c] = v;
            } else {
                b[j] = v;
            }
        }
    }
    (a, b)
}

/// The binary32 LDL^T inverse of a symmetric 6x6 (lower triangle of `a`
/// read). Returns P's upper triangle and whether a pivot failed.
///
/// Operation order (each line is one rounded binary32 operation; `fma(x,
/// y, z)` is `x y + z` rounded once, `fp32::fma`):
/// - for k = 0..6 (factorization, right-looking):
///   `t_k = a0_kk * 2^-18`; pivot test `d_k > t_k` where `d_k = a_kk`;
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
///   `t_j = a0_jj 2^-18`); SINGULAR if `!(q_j > P_jj)`. The scaling by
///   2^-18 is exact (a0_jj >= 2^-41 or 0), so this is `P_jj a0_jj >= 2^18`
///   with one rounding (of q_j, formed long before P_jj, so that only the
///   compare follows P). A pivot test alone misses rank deficiency whose
///   null vector is small on the last pivots' coordinates; P_jj a_jj >= 2^18
///   means binary32 cannot resolve coordinate j (it is at most cond(A)).
pub fn ldl_inverse(a_in: &[[u32; 6]; 6]) -> ([u32; 21], bool) {
    ldl_inverse_with(a_in, PIVOT_REL)
}

/// The factors of [`ldl_inverse_with`]'s order: L (strictly lower, `l[i][k]`
/// for i > k), M = L^-1 (strictly lower, unit diagonal implied), the pivots'
/// reciprocals, the pivot thresholds `t_k = a0_kk tiny` and the pivot test's
/// verdict (the variance-inflation test, which needs P, is not included).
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
    /// A pivot failed `d_k > t_k`.
    pub singular: bool,
}

/// The factorization and M = L^-1 of [`ldl_inverse_with`] (the first two
/// steps of its documented order), for callers that use the factors
/// themselves (`examples/x0_from_engine.rs`).
pub fn ldl_factors(a_in: &[[u32; 6]; 6], tiny: u32) -> LdlFactors {
    let mul = |x: u32, y: u32| fp32::mul(x, y).0;
    // one rounding: x * y + z, and z - x * y
    let fma = |x: u32, y: u32, z: u32| fp32::fma(x, y, z).0;
    let fms = |x: u32, y: u32, z: u32| fp32::fma(x ^ 0x8000_0000, y, z).0;
    let gt = |x: u32, y: u32| fp32_gt(x, y);
    let mut a = *a_in;
    let mut l = [[0u32; 6]; 6];
    let mut inv = [0u32; 6];
    let mut t = [0u32; 6];
    let mut singular = false;
    for k in 0..6 {
        t[k] = mul(a_in[k][k], tiny);
        if !gt(a[k][k], t[k]) {
            singular = true;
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
    LdlFactors {
        l,
        m,
        inv,
        t,
        singular,
    }
}

/// [`ldl_inverse`] with the relative threshold `tiny` (binary32) in place of
/// [`PIVOT_REL`]: what a core built with another threshold computes. For
/// studying the threshold (`examples/threshold_sweep.rs`); the RTL's is
/// fixed.
pub fn ldl_inverse_with(a_in: &[[u32; 6]; 6], tiny: u32) -> ([u32; 21], bool) {
    inverse_from_factors(&ldl_factors(a_in, tiny))
}

/// The rest of [`ldl_inverse_with`]'s order on its factors: w, P and the
/// variance-inflation test. Returns P's upper triangle and SINGULAR (the
/// pivot test's verdict or the variance test's).
pub fn inverse_from_factors(f: &LdlFactors) -> ([u32; 21], bool) {
    let mul = |x: u32, y: u32| fp32::mul(x, y).0;
    let fma = |x: u32, y: u32, z: u32| fp32::fma(x, y, z).0;
    let gt = |x: u32, y: u32| fp32_gt(x, y);
    let LdlFactors {
        m,
        inv,
        t,
        mut singular,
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
        if !gt(q, p[tri_index(j, j)]) {
            singular = true;
        }
    }
    (p, singular)
}

/// The exact residual of a refinement pass, `r_j = b_j 2^X_FRAC - sum_l
/// A_jl x_l` (A and b in the A format, x in `xfmt`; step 5).
pub fn residual(a: &[[i128; 6]; 6], b: &[i128; 6], x: &[i128; 6], xfmt: FixFormat) -> [i128; 6] {
    let mut r = [0i128; 6];
    for j in 0..6 {
        let mut acc = b[j] << xfmt.frac;
        for l in 0..6 {
            acc -= a[j][l] * x[l];
        }
        r[j] = acc;
    }
    r
}

/// Step 5a: P as block fixed point for the correction pass on the array.
/// The scale is byte-granular: `q_P = floor((172 - E_max) / 8)` with
/// `E_max` the largest biased exponent of the 21 entries, so that
/// `P_fx = round(P 2^(8 q_P))` (to nearest even, by `fp2fix` at the x
/// format on `P 2^(8 q_P - X_FRAC)`, an exact exponent change; entries
/// whose adjusted exponent would be <= 0 are 0, which is what rounding
/// gives) has `2^38 <= max |P_fx| < 2^46`. `None` when an entry is not
/// finite (`E_max = 255`): the core then reports SINGULAR.
pub fn p_fixed(p: &[u32; 21], xfmt: FixFormat) -> Option<(i32, [i128; 21])> {
    let e_max = p
        .iter()
        .map(|&v| ((v >> 23) & 0xFF) as i32)
        .max()
        .unwrap_or(0);
    if e_max == 0xFF {
        return None;
    }
    let q_p = (172 - e_max).div_euclid(8);
    let mut out = [0i128; 21];
    for (o, &v) in out.iter_mut().zip(p) {
        let e = ((v >> 23) & 0xFF) as i32;
        let e_adj = e + 8 * q_p - xfmt.frac;
        if e == 0 || e_adj <= 0 {
            continue;
        }
        let bits = (v & 0x807F_FFFF) | ((e_adj as u32) << 23);
        *o = fixed::f32_to_fix(bits, xfmt).0;
    }
    Some((q_p, out))
}

/// Step 5b: the residual as block fixed point. `L` is the largest bit
/// length of `r_j` (of `!r_j` when negative); `q_r = max(0, ceil((L - 46)
/// / 8))` and `r_blk_j = round_half_up(r_j, 8 q_r)`, so `|r_blk| <= 2^46`.
pub fn residual_block(r: &[i128; 6]) -> (i32, [i128; 6]) {
    let len = r
        .iter()
        .map(|&v| 128 - (v ^ (v >> 127)).leading_zeros() as i32)
        .max()
        .unwrap_or(0);
    let q_r = if len <= 46 { 0 } else { (len - 46 + 7) / 8 };
    (q_r, r.map(|v| round_half_up(v, 8 * q_r as u32)))
}

/// Step 5c: the correction `dx = P r` on the array, in the x format:
/// `acc_j = sum_l P_fx[j][l] r_blk_l` (exact), then
/// `dx_j = sat(round_half_up(acc_j 2^-sh))` with
/// `sh = A_FRAC + 8 (q_P - q_r)` (a left shift, exact, when `sh <= 0`).
/// Returns dx and whether any channel saturated.
pub fn correction(
    pfx: &[i128; 21],
    q_p: i32,
    rblk: &[i128; 6],
    q_r: i32,
    afmt: FixFormat,
    xfmt: FixFormat,
) -> ([i128; 6], bool) {
    let sh = afmt.frac + 8 * (q_p - q_r);
    let mut ovf = false;
    let mut dx = [0i128; 6];
    for (j, d) in dx.iter_mut().enumerate() {
        let acc: i128 = (0..6)
            .map(|l| pfx[tri_index(j.min(l), j.max(l))] * rblk[l])
            .sum();
        // |acc| < 2^95: a right shift of 97 or more rounds to 0
        let v = if sh >= 1 {
            if sh >= 100 {
                0
            } else {
                round_half_up(acc, sh as u32)
            }
        } else if acc == 0 {
            0
        } else {
            let bits = 128 - acc.unsigned_abs().leading_zeros() as i32;
            if bits - sh > 100 {
                // far beyond the 48-bit x format
                if acc > 0 {
                    i128::MAX
                } else {
                    i128::MIN
                }
            } else {
                acc << (-sh)
            }
        };
        *d = if v > xfmt.max_raw() {
            ovf = true;
            xfmt.max_raw()
        } else if v < xfmt.min_raw() {
            ovf = true;
            xfmt.min_raw()
        } else {
            v
        };
    }
    (dx, ovf)
}

/// The refinement guard: a step is refused when it did not halve the
/// largest correction and is still above the noise floor
/// `(max |x| >> 22) + 2` LSBs of the x format.
pub fn step_refused(prev_max: u128, this_max: u128, x_max: u128) -> bool {
    2 * this_max > prev_max && this_max > (x_max >> 22) + 2
}

/// Runs the whole core on one register image.
pub fn run(p: &CoreParams, inp: &CoreInput) -> CoreOutput {
    run_with(p, inp, PIVOT_REL)
}

/// [`run`] with the relative pivot threshold `tiny` in place of
/// [`PIVOT_REL`] (see [`ldl_inverse_with`]).
pub fn run_with(p: &CoreParams, inp: &CoreInput, tiny: u32) -> CoreOutput {
    let (a, b) = normal_equations(p, inp);
    let xfmt = p.x_fmt();
    let af = a_binary32(&a, p.a_fmt());
    let (pm, singular) = ldl_inverse_with(&af, tiny);
    let mut flags = CoreFlags {
        singular,
        ..CoreFlags::default()
    };
    if singular {
        return CoreOutput {
            x: [0; 6],
            p: [0; 21],
            flags,
            passes: 0,
        };
    }
    let Some((q_p, pfx)) = p_fixed(&pm, xfmt) else {
        flags.singular = true;
        return CoreOutput {
            x: [0; 6],
            p: [0; 21],
            flags,
            passes: 0,
        };
    };
    let mut x = [0i128; 6];
    let passes = refine(p, (&a, &b), (q_p, &pfx), &mut x, 0, 0, &mut flags);
    let mut xo = [0u32; 6];
    for j in 0..6 {
        xo[j] = fixed::fix_to_f32(x[j], xfmt).0;
    }
    CoreOutput {
        x: xo,
        p: pm,
        flags,
        passes,
    }
}

/// Step 3: A's lower triangle in binary32 (`fix2fp` of each word, `afmt`
/// the A format), the engine's input.
pub fn a_binary32(a: &[[i128; 6]; 6], afmt: FixFormat) -> [[u32; 6]; 6] {
    let mut af = [[0u32; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            af[i][j] = fixed::fix_to_f32(a[i][j], afmt).0;
        }
    }
    af
}

/// Step 5's refinement passes `first..p.iters` on x (the x format): per
/// pass the exact residual, its block, the correction `P_fx r`, the guard
/// (from pass 1 on, against `prev_max`, the largest |dx| of the pass
/// before; for pass 0, x = 0 and nothing is compared) and the saturating
/// update. `ab` is (A, b) in the A format and `pq` is (q_P, P_fx). Raises
/// OVERFLOW and ILL_CONDITIONED in `flags`; returns the passes applied.
pub fn refine(
    p: &CoreParams,
    ab: (&[[i128; 6]; 6], &[i128; 6]),
    pq: (i32, &[i128; 21]),
    x: &mut [i128; 6],
    first: usize,
    mut prev_max: u128,
    flags: &mut CoreFlags,
) -> usize {
    let (a, b) = ab;
    let (q_p, pfx) = pq;
    let (afmt, xfmt) = (p.a_fmt(), p.x_fmt());
    let mut passes = 0;
    for pass in first..p.iters {
        let r = residual(a, b, x, xfmt);
        let (q_r, rblk) = residual_block(&r);
        let (dx, ovf) = correction(pfx, q_p, &rblk, q_r, afmt, xfmt);
        if ovf {
            flags.overflow = true;
        }
        let this_max = dx.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        let x_max = x.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        if pass > 0 && step_refused(prev_max, this_max, x_max) {
            flags.ill_conditioned = true;
            break;
        }
        for j in 0..6 {
            let s = x[j] + dx[j];
            x[j] = if s > xfmt.max_raw() {
                flags.overflow = true;
                xfmt.max_raw()
            } else if s < xfmt.min_raw() {
                flags.overflow = true;
                xfmt.min_raw()
            } else {
                s
            };
        }
        prev_max = this_max;
        passes += 1;
    }
    passes
}

/// Cycles between the accepted START write and the datapath's START pulse:
/// the CYCLES register counts `latency + START_TO_PULSE` (docs/registers.md).
pub const START_TO_PULSE: u32 = 1;

/// True when W is diagonal as the core sees it: every word above the
/// diagonal (the upper triangle the core reads) is zero. P1 then issues one
/// term per row instead of N (the sums are the same, exactly).
pub fn w_is_diagonal(inp: &CoreInput) -> bool {
    let n = inp.y.len();
    (0..n).all(|i| (i + 1..n).all(|j| inp.w[i][j] == 0))
}

/// Cycles from the START pulse to the DONE pulse of `ivisnav_core` for the
/// input `inp` and a run that ended as `out` did (docs/architecture.md,
/// "Latency"): `1 + P1 + (6N + 4) + (10 - 35) + (INV + 3)` with P1 = N^2
/// terms (N for a diagonal W, [`w_is_diagonal`]): P2 issues right after
/// P1's last term, while G's last rows are still in the array (the array
/// takes each term into its operand registers in the cycle the sequencer
/// reads it, and its sums come 4 cycles after the last). A's conversions
/// overlap P2: the last load comes 10 cycles after P2 (the last row's 6
/// conversions, 3 cycles of conversion latency and the engine write), and
/// the engine starts with the first load, 35 cycles before the last
/// ([`crate::fpe::load_edge`]`(5, 5)`); INV's program takes INV + 3 cycles
/// from there. Then, unless SINGULAR:
/// - pass 0: `6 + 10 + 8 + 1`: PC converts P's 21 entries, three per
///   cycle from INV's last cycle on, and MV starts once its first three
///   steps are written (3 + 3; the rest is written while MV reads the
///   columns before them; pass 0's one-cycle RES and one-cycle BLK run
///   behind PC's first steps), then MV (6 terms + 3 + 1: `matvec_mac`
///   presents each term to the array's operand registers in the cycle it
///   is read), DXS (6 + 2, a three-stage shifter) and UPD (guard and
///   update);
/// - each later pass `3 + 1 + 10 + 8 + 1` (RES, BLK, MV, DXS, UPD), applied
///   or refused: its residual (6 terms + 3 + 1) starts in the previous
///   pass's DXS, 2 cycles in (term l reads x + dx_l in the cycle DXS's last
///   stage writes dx_l), so that RES waits 10 - (8 - 2) - 1 = 3;
///
/// and finally the output stage: 3 cycles after an applied last pass (its
/// 6 x conversions started in DXS, 2 cycles in, before UPD's verdict), 10
/// after SINGULAR or a refused step (6 conversions + 3 + 1); DONE comes
/// with the edge that writes the last x. INV is the
/// engine program length of [`crate::fpe::programs`].
pub fn latency(p: &CoreParams, inp: &CoreInput, out: &CoreOutput, inv_len: usize) -> u64 {
    let n = p.n as u64;
    let inv = inv_len as u64;
    let p1 = if w_is_diagonal(inp) { n } else { n * n };
    let last_load = crate::fpe::load_edge(5, 5) as u64;
    let mut c = 1 + p1 + (6 * n + 4) + 10 + (inv + 3) - last_load;
    if !out.flags.singular {
        let passes = out.passes as u64;
        c += 6 + 10 + 8 + 1; // pass 0 is always applied
        c += passes.saturating_sub(1) * (3 + 1 + 10 + 8 + 1);
        if out.flags.ill_conditioned {
            c += 3 + 1 + 10 + 8 + 1;
        }
    }
    let clean = !out.flags.singular && !out.flags.ill_conditioned;
    c + if clean { 3 } else { 10 }
}

/// The latency of a clean run (no flag) with a full (non-diagonal) W: the
/// CONFIG2 value. A diagonal W takes N^2 - N cycles less.
pub fn nominal_latency(p: &CoreParams, inv_len: usize) -> u64 {
    let clean = CoreOutput {
        x: [0; 6],
        p: [0; 21],
        flags: CoreFlags::default(),
        passes: p.iters,
    };
    let full = CoreInput {
        h: vec![[0; 6]; p.n],
        w: vec![vec![1; p.n]; p.n],
        y: vec![0; p.n],
    };
    latency(p, &full, &clean, inv_len)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// P_fx's documented range and rounding: for P entries over many
    /// binades, `2^38 <= max |P_fx| < 2^46` and every entry is within half
    /// an LSB of `P 2^(8 q_P)`.
    #[test]
    fn p_fixed_range_and_rounding() {
        let xfmt = CoreParams::default().x_fmt();
        let mut seed = 0x1234_5678_u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for _ in 0..2000 {
            let top = (next() % 120) as i32 - 60; // largest entry ~2^top
            let p: [u32; 21] = core::array::from_fn(|_| {
                let e = top - (next() % 40) as i32;
                let m = 1.0 + (next() % 1000) as f64 / 1000.0;
                let v = m * 2f64.powi(e) * if next() % 2 == 0 { 1.0 } else { -1.0 };
                (v as f32).to_bits()
            });
            let (q_p, pfx) = p_fixed(&p, xfmt).expect("finite");
            let max = pfx.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
            assert!((1 << 38..1 << 46).contains(&max), "max {max:#x} q_p {q_p}");
            for (k, &v) in p.iter().enumerate() {
                let exact = f64::from(f32::from_bits(v)) * 2f64.powi(8 * q_p);
                assert!(
                    (pfx[k] as f64 - exact).abs() <= 0.5,
                    "entry {k}: {} vs {exact}",
                    pfx[k]
                );
            }
        }
        // a non-finite entry has no scale
        let mut p = [ONE; 21];
        p[7] = 0x7F80_0000;
        assert!(p_fixed(&p, xfmt).is_none());
    }

    /// r_blk's documented range: `|r_blk| <= 2^46`, the scale is the
    /// smallest byte step that guarantees it from the bit length, and
    /// rounding is half up.
    #[test]
    fn residual_block_range() {
        for len in 0..99 {
            for v in [(1i128 << len) - 1, -(1i128 << len), 1i128 << len.min(97)] {
                let r = [v, 0, -3, 7, 0, 1];
                let (q, b) = residual_block(&r);
                assert!(b.iter().all(|x| x.unsigned_abs() <= 1 << 46), "len {len}");
                assert!((0..=7).contains(&q));
                if q > 0 {
                    // the rule goes by bit length: one byte step less would
                    // leave the largest at 2^46 or more
                    let big = r.iter().map(|x| x.unsigned_abs()).max().unwrap_or(0);
                    assert!(big >> (8 * (q - 1)) >= 1 << 46, "len {len} q {q}");
                }
                assert_eq!(b[0], round_half_up(v, 8 * q as u32));
            }
        }
    }

    /// The correction's shift in both directions, and its saturation.
    #[test]
    fn correction_shifts_and_saturates() {
        let p = CoreParams::default();
        let (afmt, xfmt) = (p.a_fmt(), p.x_fmt());
        let mut pfx = [0i128; 21];
        pfx[tri_index(0, 0)] = 1 << 40;
        pfx[tri_index(1, 1)] = 3;
        let rblk = [5, -(1 << 20), 0, 0, 0, 0];
        // q_p = q_r: sh = A_FRAC = 41; acc_0 = 5 2^40 rounds to 3 (2.5 up)
        let (dx, ovf) = correction(&pfx, 0, &rblk, 0, afmt, xfmt);
        assert_eq!((dx[0], dx[1], ovf), (3, 0, false));
        // sh = 41 - 48 = -7: left shift, exact: 5 2^40 2^7 saturates,
        // -3 2^20 2^7 does not
        let (dx, ovf) = correction(&pfx, 0, &rblk, 6, afmt, xfmt);
        assert_eq!(dx[0], xfmt.max_raw());
        assert_eq!(dx[1], -3 * (1 << 27));
        assert!(ovf);
        // sh far above the sum's width: zero
        let (dx, ovf) = correction(&pfx, 20, &rblk, 0, afmt, xfmt);
        assert_eq!((dx[0], dx[1], ovf), (0, 0, false));
    }

    #[test]
    fn formats_for_n6() {
        let p = CoreParams::default();
        assert_eq!(p.g_fmt().frac, 44);
        assert_eq!(p.a_fmt().frac, 41);
        assert_eq!(p.x_fmt().frac, 35);
        assert_eq!(p.r_fmt().frac, 76);
    }

    #[test]
    fn rounding_half_up() {
        assert_eq!(round_half_up(3, 1), 2);
        assert_eq!(round_half_up(-3, 1), -1);
        assert_eq!(round_half_up(5, 2), 1);
        assert_eq!(round_half_up(6, 2), 2);
    }

    #[test]
    fn identity_problem_solves_exactly() {
        // H = [I; 0], W = I/2 (0.5 = 2^30), y = 0.25 e_j: x = 0.25 per channel
        let params = CoreParams::default();
        let mut h = vec![[0i32; 6]; 6];
        for (i, row) in h.iter_mut().enumerate() {
            row[i] = 1 << 30; // 0.5
        }
        let w: Vec<Vec<i32>> = (0..6)
            .map(|i| (0..6).map(|j| if i == j { 1 << 30 } else { 0 }).collect())
            .collect();
        let y = vec![1 << 29; 6]; // 0.25
        let out = run(&params, &CoreInput { h, w, y });
        assert_eq!(out.flags, CoreFlags::default());
        // x = y / h = 0.5 exactly
        for v in out.x {
            assert_eq!(v, 0.5f32.to_bits());
        }
        // A = 0.125 I, P = 8 I
        assert_eq!(out.p[tri_index(0, 0)], 8.0f32.to_bits());
        assert_eq!(out.p[tri_index(0, 1)], 0);
    }

    #[test]
    fn zero_column_is_singular_with_zero_outputs() {
        let params = CoreParams::default();
        let mut h = vec![[1 << 29; 6]; 6];
        for (i, row) in h.iter_mut().enumerate() {
            row[i] = 1 << 30;
            row[5] = 0;
        }
        let w: Vec<Vec<i32>> = (0..6)
            .map(|i| (0..6).map(|j| if i == j { 1 << 30 } else { 0 }).collect())
            .collect();
        let out = run(
            &params,
            &CoreInput {
                h,
                w,
                y: vec![1 << 28; 6],
            },
        );
        assert!(out.flags.singular);
        assert_eq!(out.x, [0; 6]);
        assert_eq!(out.p, [0; 21]);
    }
}
