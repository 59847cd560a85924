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
//!    format (the engine's A) and, at the run's A shift s, to fraction
//!    A_FRAC + s + A_EXT (the refinement's and the certificate's A and b:
//!    [`NormalEquations`]);
//! 3. `A` to binary32, then an LDL^T factorization and inverse in binary32
//!    (operation order given in [`ldl_inverse`]), with the pivot test
//!    `d_k > 2^-19 * a_kk` and the variance-inflation test: a pivot or
//!    `q_j` not positive, or P not finite, is a breakdown (UNCERT without
//!    CERT, no answer); a failed test
//!    alone takes the Newton step on P ([`newton_inverse`], `newton.rs`),
//!    then the certificate ([`certified`], `cert.rs`), which gives
//!    the passes below or, failed, the rank proof ([`rank_deficient`],
//!    `rank.rs`): SINGULAR, or UNCERT and the passes below;
//! 4. passes of `r = b - A x` (exact, wide fixed point), `r` to block fixed
//!    point, `dx = P r` exact on the array, `dx` to the 48-bit x format, and
//!    `x += dx` (saturating); the first pass starts from x = 0, so it is the
//!    plain binary32 solve, and the later ones are iterative refinement,
//!    guarded against divergence: at least `ITERS` passes, then until the
//!    convergence test holds or `ITERS_MAX` passes are made (else
//!    ILL_CONDITIONED);
//! 5. `x` to binary32.
//!
//! The parts: this file (the parameters and formats, the register images,
//! the normal equations, the fixed-point refinement and [`run`]), `ldl.rs`
//! (the binary32 inverse: [`ldl_inverse`] and its factors), `cert.rs` (the
//! certificate: [`certified`]), `rank.rs` (the rank proof after a failed
//! certificate: [`rank_deficient`]), `newton.rs` (the Newton step on P
//! after a failed compare: [`newton_inverse`]), `two_level.rs` (the
//! second factorization on `B = M A M^T`, the next build's method in place
//! of the Newton step, modelled for it and not yet in the RTL:
//! [`two_level::run_two_level`]), `timing.rs`
//! (the cycle count: [`latency`], [`nominal_latency`]) and `tests.rs` (the
//! unit tests).

// Index loops below (and in ldl.rs) mirror the documented formulas
// (a_ij, l_ik, ...).
#![allow(clippy::needless_range_loop)]

use crate::fixed::{self, FixFormat};

mod cert;
mod ldl;
mod newton;
mod rank;
mod timing;
pub mod two_level;

pub use crate::fpe::Verdict;
pub use cert::{cert_k, certified, column_bounds, p_bound, CERT_LSB, CERT_S_MAX};
pub use ldl::{
    inverse_from_factors, ldl_factors, ldl_factors_boosted, ldl_inverse, ldl_inverse_with,
    LdlFactors,
};
pub use newton::{newton_inverse, NEWTON_CYCLES, NEWTON_PASSES};
pub use rank::{diag_len, rank_deficient, rank_e_min, rank_terms, seed_row, RankTerms, RANK_T};
pub use timing::{
    latency, nominal_latency, w_is_diagonal, worst_over_nominal, CERT_CYCLES, PC_WAIT, RANK_CYCLES,
    START_TO_PULSE,
};

/// Width of the input registers (H, W, y): Q1.31.
pub const IN_FRAC: i32 = 31;
/// Width of the G, A, b and x words.
pub const WORD48: u32 = 48;
/// The refinement's A and b carry `A_EXT` more fraction bits than the
/// engine's A format and the run's A shift give (words of `WORD48 +
/// A_EXT` bits): A's rounding, not G's, is what limits the core's own
/// solution beyond cond 1e7 (docs/numerics.md, "Formats"). 52-bit words
/// still take three 17-bit pieces on the MAC element's b port.
pub const A_EXT: u32 = 4;
/// Width of the array's sums and of the residual (signed): `|A x| < 6
/// 2^(46.2 + A_EXT) 2^47` and the certificate's `|A P'_fx| < 6 2^(46.2 +
/// A_EXT) 2^47` with `2^S`, `S <= CERT_S_MAX`, fit with their sign.
pub const RES_W: u32 = 104;
// shared with the engine's programs (defined where the engine (fpe) can use them
// without importing this module)
pub use crate::fp32::{gt as fp32_gt, ONE};
pub use crate::fpe::PIVOT_REL;
pub use crate::tri::tri_index;

/// The datapath sequencer's states in code order: `S_<name>` of
/// `ivisnav_core.v` (generated into `rtl/core/core_states.vh`), the value of
/// the top's debug port `o_state`.
pub const SEQUENCER_STATES: [&str; 12] = [
    "IDLE", "P1", "P2", "INV", "RES", "BLK", "MV", "DXS", "UPD", "OUT", "CERT", "NCP",
];

/// Build-time parameters of the core (Verilog parameters of the top).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CoreParams {
    /// Number of beacons (rows of H), 6..=16.
    pub n: usize,
    /// Solve passes always made (CONFIG0's ITERS, 1..=`max_iters`): pass
    /// 0 is the binary32 solve, each further pass one step of iterative
    /// refinement. From pass `iters - 1` on, the run stops at the first
    /// pass that passes the convergence test ([`converged`]); on pass 0
    /// (x = 0 before it) that needs a correction of at most one LSB, so an
    /// ITERS = 1 build refines too, and one with ITERS_MAX = 1 flags
    /// nearly every run.
    pub iters: usize,
    /// The pass limit (CONFIG1's ITERS_MAX, >= `iters`): a run that has not
    /// converged after this many passes raises ILL_CONDITIONED.
    pub max_iters: usize,
    /// Integer bits of the x format (excluding the sign).
    pub x_int: u32,
}

impl Default for CoreParams {
    fn default() -> Self {
        CoreParams {
            n: 6,
            iters: 3,
            max_iters: MAX_ITERS,
            x_int: 12,
        }
    }
}

/// The default pass limit: a pass after the first costs 23 cycles, so at
/// N = 6 the longest run without CERT (a full W, a step refused on the last
/// of 20 passes) is CONFIG2 + 17 x 23 + 7 = 635 cycles, and with CERT (the
/// Newton step and the certificate, the limit 20 - NEWTON_PASSES = 13)
/// CONFIG2 + 10 x 23 + 7 + (NEWTON_CYCLES + CERT_CYCLES - 4) = 697, within
/// the paper's 710 ([`worst_over_nominal`]; docs/architecture.md, "Latency").
pub const MAX_ITERS: usize = 20;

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
    /// A and b format: 48 bits, fraction 47 - a_int (the engine's A; the
    /// refinement's A and b have s more fraction bits,
    /// [`NormalEquations::fmt`]).
    pub fn a_fmt(&self) -> FixFormat {
        FixFormat::new(WORD48, 47 - self.a_int() as i32)
    }
    /// x format: 48 bits, fraction 47 - x_int.
    pub fn x_fmt(&self) -> FixFormat {
        FixFormat::new(WORD48, 47 - self.x_int as i32)
    }
    /// Residual format at A shift 0: exact `b - A x`, fraction a_frac +
    /// A_EXT + x_frac (a run's is s more: CONFIG1's RES_FRAC is this one).
    pub fn r_fmt(&self) -> FixFormat {
        // |A x| < 6 2^(46.2 + A_EXT) 2^47, plus |b| << x_frac ([`RES_W`])
        FixFormat::new(RES_W, self.a_fmt().frac + A_EXT as i32 + self.x_fmt().frac)
    }
}

/// Status flags of a run (the STATUS register's run bits: four error
/// flags and CERT, which is information).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CoreFlags {
    /// The register image's normal matrix is numerically rank deficient,
    /// proved after a failed certificate (always with [`CoreFlags::cert`]:
    /// `lambda_min(A_img) <= 2^-RANK_T A_img,cc`, [`rank_deficient`]); x
    /// and P are zero.
    pub singular: bool,
    /// x or a correction saturated its fixed-point format.
    pub overflow: bool,
    /// The refinement did not converge: a step's correction grew (it was
    /// not applied), or `max_iters` passes did not pass the convergence
    /// test (read only after a step that halved the correction or lies at
    /// the noise floor). x is the
    /// last iterate and P the binary32
    /// inverse: the core's best answer, outside its error bound.
    pub ill_conditioned: bool,
    /// The certificate step ran: a pivot failed `d_k > 2^-19 a_kk` or a
    /// variance test `P_jj a_jj < 2^19` (A is near rank deficiency at
    /// binary32's resolution). Without SINGULAR or UNCERT, it proved the
    /// image's normal matrix nonsingular and the run refined as any other
    /// ([`certified`]). Not an error flag.
    pub cert: bool,
    /// UNCERT, beyond the core's precision, one of two runs:
    /// - with CERT: the certificate failed and the rank proof did not show
    ///   rank deficiency. The run refined as any other, from P; x and P are
    ///   the core's best answer, held to no bound;
    /// - without CERT: binary32's factorization broke down (a pivot or
    ///   `q_j` that is not positive, or a non-finite P entry; never for
    ///   cond(A') < 2^21): no answer, x and P are zero
    ///   ([`CoreFlags::breakdown`]).
    pub uncertified: bool,
}

impl CoreFlags {
    /// UNCERT without CERT: binary32's factorization broke down, and the
    /// run has no answer (x and P zero, no pass).
    pub fn breakdown(&self) -> bool {
        self.uncertified && !self.cert
    }

    /// The run has no answer: SINGULAR (proved rank deficient) or a
    /// breakdown ([`CoreFlags::breakdown`]); x and P are zero.
    pub fn no_answer(&self) -> bool {
        self.singular || self.breakdown()
    }

    /// Any run flag raised.
    pub fn any(&self) -> bool {
        self.singular || self.overflow || self.ill_conditioned || self.uncertified
    }

    /// The run's outcome as the lower-case status name of `ivisnav solve`
    /// (`ok`, `uncertified`, `ill_conditioned`, `overflow`, `breakdown`,
    /// `singular`; SINGULAR first, then a breakdown ([`Self::breakdown`]),
    /// UNCERT after ILL_COND).
    pub fn status(&self) -> &'static str {
        if self.singular {
            "singular"
        } else if self.breakdown() {
            "breakdown"
        } else if self.overflow {
            "overflow"
        } else if self.ill_conditioned {
            "ill_conditioned"
        } else if self.uncertified {
            "uncertified"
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

/// The largest A shift s ([`NormalEquations::shift`]): A and b keep up to
/// 6 more fraction bits than the A format when their words leave room (a
/// limit of 7 measured the same worst errors, docs/numerics.md; the RTL
/// stores SH_MAX + 1 bits below each word for it).
pub const A_SHIFT_MAX: u32 = 6;

/// Step 2's results: A and b at two roundings of the same exact sums
/// (docs/numerics.md, "Operation order", step 2).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NormalEquations {
    /// A rounded half up to the A format (fraction A_FRAC): the engine's
    /// input (step 3), 6x6 raw words.
    pub a_eng: [[i128; 6]; 6],
    /// The run's A shift `s = min(A_SHIFT_MAX, max(0, 46 - L))` (A_SHIFT_MAX = 6), with L
    /// the largest bit length of the A-format words of A and b (`L(v)` of
    /// `!v` for v < 0): the most fraction bits that still leave every word
    /// within 48 bits with a bit to spare.
    pub shift: u32,
    /// A rounded half up at fraction A_FRAC + s + A_EXT ([`A_EXT`]): the
    /// residual's and the certificate's A.
    pub a: [[i128; 6]; 6],
    /// b rounded half up at fraction A_FRAC + s + A_EXT.
    pub b: [i128; 6],
}

impl NormalEquations {
    /// The format of [`Self::a`] and [`Self::b`]: 48 + A_EXT bits,
    /// fraction A_FRAC + s + A_EXT.
    pub fn fmt(&self, p: &CoreParams) -> FixFormat {
        FixFormat::new(WORD48 + A_EXT, p.a_fmt().frac + (self.shift + A_EXT) as i32)
    }
}

/// Bit length of a two's complement value: that of v, or of !v for v < 0.
fn signed_len(v: i128) -> u32 {
    128 - (v ^ (v >> 127)).leading_zeros()
}

/// Stage 1 and 2: G = W [H | y], then A = H^T G_H and b = H^T g_y, exact
/// and rounded half-up: G to the G format, A for the engine to the A
/// format, and A and b for the refinement at the run's A shift.
pub fn normal_equations(p: &CoreParams, inp: &CoreInput) -> NormalEquations {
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
    // products H (31) x G (g_frac): the exact sums of [A | b]
    let a_shift = (IN_FRAC + p.g_fmt().frac - p.a_fmt().frac) as u32;
    let mut sums = [[0i128; 7]; 6];
    for (j, row) in sums.iter_mut().enumerate() {
        for (c, v) in row.iter_mut().enumerate() {
            *v = inp
                .h
                .iter()
                .zip(&g)
                .map(|(hi, gi)| i128::from(hi[j]) * gi[c])
                .sum();
        }
    }
    // [A | b] in the A format, whose words set the shift
    let words = sums.map(|row| row.map(|v| round_half_up(v, a_shift)));
    let len = words
        .iter()
        .flatten()
        .map(|&v| signed_len(v))
        .max()
        .unwrap_or(0);
    let shift = 46u32.saturating_sub(len).min(A_SHIFT_MAX);
    let fine = |v: i128| round_half_up(v, a_shift - shift - A_EXT);
    NormalEquations {
        a_eng: words.map(|row| [row[0], row[1], row[2], row[3], row[4], row[5]]),
        shift,
        a: sums.map(|row| [0, 1, 2, 3, 4, 5].map(|c| fine(row[c]))),
        b: sums.map(|row| fine(row[6])),
    }
}

/// The exact residual of a refinement pass, `r_j = b_j 2^X_FRAC - sum_l
/// A_jl x_l` (A and b at the run's A shift, [`NormalEquations`], x in
/// `xfmt`; step 5).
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
/// finite (`E_max = 255`): the core then reports a breakdown (UNCERT
/// without CERT).
pub fn p_fixed(p: &[u32; 21], xfmt: FixFormat) -> Option<(i32, [i128; 21])> {
    let e_max = p_e_max(p);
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

/// `E_max`, the largest biased exponent of P's 21 binary32 entries.
pub fn p_e_max(p: &[u32; 21]) -> i32 {
    p.iter()
        .map(|&v| ((v >> 23) & 0xFF) as i32)
        .max()
        .unwrap_or(0)
}

/// Step 5b: the residual as block fixed point. `L` is the largest bit
/// length of `r_j` (of `!r_j` when negative); `q_r = max(0, ceil((L - 46)
/// / 8))` and `r_blk_j = round_half_up(r_j, 8 q_r)`, so `|r_blk| <= 2^46`.
pub fn residual_block(r: &[i128; 6]) -> (i32, [i128; 6]) {
    let len = r.iter().map(|&v| signed_len(v) as i32).max().unwrap_or(0);
    let q_r = if len <= 46 { 0 } else { (len - 46 + 7) / 8 };
    (q_r, r.map(|v| round_half_up(v, 8 * q_r as u32)))
}

/// Step 5c: the correction `dx = P r` on the array, in the x format:
/// `acc_j = sum_l P_fx[j][l] r_blk_l` (exact), then
/// `dx_j = sat(round_half_up(acc_j 2^-sh))` with
/// `sh = F + 8 (q_P - q_r)`, F the fraction of A and b (`afmt`: A_FRAC + s + A_EXT,
/// [`NormalEquations::fmt`]); a left shift, exact, when `sh <= 0`.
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
        let (v, sat) = scale_dx(acc, sh, xfmt);
        ovf |= sat;
        *d = v;
    }
    (dx, ovf)
}

/// DXS's scaling of one sum: `sat(round_half_up(acc 2^-sh))` in the x
/// format (an exact left shift when `sh <= 0`), and whether it saturated.
pub fn scale_dx(acc: i128, sh: i32, xfmt: FixFormat) -> (i128, bool) {
    // |acc| < 2^(RES_W - 1): a right shift of RES_W or more rounds to 0
    let v = if sh >= 1 {
        if sh >= RES_W as i32 {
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
    if v > xfmt.max_raw() {
        (xfmt.max_raw(), true)
    } else if v < xfmt.min_raw() {
        (xfmt.min_raw(), true)
    } else {
        (v, false)
    }
}

/// The refinement guard: a step is refused when its largest correction
/// grew against the step before's and is still above the noise floor
/// `(max |x| >> 22) + 2` LSBs of the x format (the iteration diverges).
pub fn step_refused(prev_max: u128, this_max: u128, x_max: u128) -> bool {
    this_max > prev_max && this_max > noise_floor(x_max)
}

/// A slow step: it did not halve the largest correction of the step
/// before and is above the noise floor. It is applied, but it cannot end
/// the run: the convergence test ([`converged`]) is read only after a step
/// that is not slow, so the run stops only on a step whose correction
/// halved (or is at the noise floor), as the bound of docs/numerics.md
/// ("Error bounds") takes it.
pub fn step_slow(prev_max: u128, this_max: u128, x_max: u128) -> bool {
    2 * this_max > prev_max && this_max > noise_floor(x_max)
}

/// The guard's noise floor, `(max |x| >> 22) + 2` LSBs of the x format.
fn noise_floor(x_max: u128) -> u128 {
    (x_max >> 22) + 2
}

/// Bit length of a magnitude: `floor(log2 v) + 1`, 0 for 0.
pub fn bit_len(v: u128) -> u32 {
    128 - v.leading_zeros()
}

/// The convergence test after an applied pass (from pass `iters - 1` on),
/// on bit lengths only: with `Lm`, `Lp`, `Lx` the bit lengths of the
/// largest |dx| of this pass, of the pass before (0 on pass 0) and of the
/// largest |x| before the update, and `LF = max(Lx - 24, 2)`, the run has
/// converged when `Lm + 21 <= Lx` or `Lm <= 1` (this correction is below
/// `2^-20 max|x|`, or at most one LSB), or `2 Lm + 2 <= Lp + LF` (the next
/// correction predicted from the last two, `m^2 / p < 2^(2 Lm - Lp + 1)`,
/// is below `2^(LF - 1) <= 2^-24 max|x|`, or below one LSB).
pub fn converged(prev_max: u128, this_max: u128, x_max: u128) -> bool {
    let (lm, lp, lx) = (bit_len(this_max), bit_len(prev_max), bit_len(x_max));
    let lf = lx.saturating_sub(24).max(2);
    lm + 21 <= lx || lm <= 1 || 2 * lm + 2 <= lp + lf
}

/// Runs the whole core on one register image.
pub fn run(p: &CoreParams, inp: &CoreInput) -> CoreOutput {
    run_with(p, inp, PIVOT_REL)
}

/// [`run`] with the relative pivot threshold `tiny` in place of
/// [`PIVOT_REL`] (see [`ldl_inverse_with`]).
pub fn run_with(p: &CoreParams, inp: &CoreInput, tiny: u32) -> CoreOutput {
    run_steps(p, inp, tiny).0
}

/// The run: returns the output and whether the Newton step's P' was used
/// ([`newton_inverse`]).
pub fn run_steps(p: &CoreParams, inp: &CoreInput, tiny: u32) -> (CoreOutput, bool) {
    let ne = normal_equations(p, inp);
    let af = a_binary32(&ne.a_eng, p.a_fmt());
    let (pm, verdict) = ldl_inverse_with(&af, tiny);
    run_from_inverse(p, &ne, &pm, verdict)
}

/// The run from step 5 on, given the normal equations `ne`, binary32's
/// inverse `pm` and the compares' `verdict` (step 4): the breakdown, the
/// Newton step, the certificate and the rank proof after a failed compare,
/// and the refinement. [`run_steps`] calls it with the engine's inverse;
/// a study may give it another (`examples/boost_study.rs`: boosted
/// pivots). Returns the output and whether P' was used.
pub fn run_from_inverse(
    p: &CoreParams,
    ne: &NormalEquations,
    pm: &[u32; 21],
    verdict: Verdict,
) -> (CoreOutput, bool) {
    let xfmt = p.x_fmt();
    let mut flags = CoreFlags::default();
    let no_answer = |flags: CoreFlags| CoreOutput {
        x: [0; 6],
        p: [0; 21],
        flags,
        passes: 0,
    };
    // a pivot or q_j not positive, or P not finite: binary32 broke down,
    // which proves nothing about A's rank (UNCERT without CERT)
    let breakdown = CoreFlags {
        uncertified: true,
        ..flags
    };
    if verdict.nonpositive {
        return (no_answer(breakdown), false);
    }
    let Some((q_p, mut pfx)) = p_fixed(pm, xfmt) else {
        return (no_answer(breakdown), false);
    };
    let mut used = false;
    // a failed pivot or variance test: the Newton step (P' replaces P~
    // when usable; the pass limit gives its cycles back either way), then
    // the certificate decides; if it fails, the rank proof: SINGULAR, or
    // UNCERT and the passes as any run
    if verdict.singular {
        flags.cert = true;
        let mut e_max = p_e_max(pm);
        if let Some(p2) = newton_inverse(p, ne, q_p, &pfx, p_bound(e_max, q_p)) {
            (pfx, e_max, used) = (p2, e_max + 1, true);
        }
        if !certified(p, ne, q_p, &pfx, e_max) {
            if rank_deficient(p, ne, pm, &pfx) {
                let proved = CoreFlags {
                    singular: true,
                    ..flags
                };
                return (no_answer(proved), used);
            }
            flags.uncertified = true;
        }
    }
    let mut x = [0i128; 6];
    // the Newton step's cycles, and after UNCERT the rank proof's two
    // passes, count against the limit
    let limits = CoreParams {
        max_iters: pass_limit(p, &flags),
        ..*p
    };
    let passes = refine(&limits, ne, (q_p, &pfx), &mut x, 0, 0, &mut flags);
    let mut xo = [0u32; 6];
    for j in 0..6 {
        xo[j] = fixed::fix_to_f32(x[j], xfmt).0;
    }
    let out = CoreOutput {
        x: xo,
        p: *pm,
        flags,
        passes,
    };
    (out, used)
}

/// The pass limit of a run with these flags: `max(ITERS, L)` with L =
/// ITERS_MAX, or with CERT (the Newton step ran) `ITERS_MAX -
/// NEWTON_PASSES`, and after UNCERT two fewer again (the rank proof's two
/// passes count against it), so that with ITERS <= L - 2 no run is longer
/// than a certified one at the pass limit ([`worst_over_nominal`]). As in
/// the sequencer, UNCERT alone selects the last limit; a breakdown (UNCERT
/// without CERT) makes no pass, so its limit is never used.
pub fn pass_limit(p: &CoreParams, flags: &CoreFlags) -> usize {
    let l = if flags.cert || flags.uncertified {
        p.max_iters.saturating_sub(NEWTON_PASSES)
    } else {
        p.max_iters
    };
    if flags.uncertified {
        l.saturating_sub(2).max(p.iters)
    } else {
        l.max(p.iters)
    }
}

/// Steps 3 to 5's inverse for the refinement: binary32's LDL^T inverse of
/// the engine's A and its block fixed point (q_P, P_fx), or None when a
/// pivot or q_j is not above +0 or P is not finite (a breakdown: UNCERT without CERT).
/// The pivot and variance compares' verdict is not applied.
pub fn block_inverse(p: &CoreParams, ne: &NormalEquations) -> Option<(i32, [i128; 21])> {
    let (pm, verdict) = ldl_inverse(&a_binary32(&ne.a_eng, p.a_fmt()));
    if verdict.nonpositive {
        return None;
    }
    p_fixed(&pm, p.x_fmt())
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

/// Step 5's refinement passes from `first` on x (the x format): per pass
/// the exact residual, its block, the correction `P_fx r`, the guard (from
/// pass 1 on, against `prev_max`, the largest |dx| of the pass before:
/// [`step_refused`] stops the run, [`step_slow`] lets the step through but
/// not the test; for pass 0, x = 0 and nothing is compared), the saturating
/// update and, from pass `p.iters - 1` on, the convergence test
/// ([`converged`]) after a step that is not slow, which ends the run; pass
/// `p.max_iters - 1` is the last. `ne` gives A and b at the
/// run's A shift and `pq` is (q_P, P_fx). Raises OVERFLOW and ILL_CONDITIONED (a
/// refused step, or the last pass applied without convergence) in
/// `flags`; returns the passes applied.
pub fn refine(
    p: &CoreParams,
    ne: &NormalEquations,
    pq: (i32, &[i128; 21]),
    x: &mut [i128; 6],
    first: usize,
    mut prev_max: u128,
    flags: &mut CoreFlags,
) -> usize {
    let (a, b) = (&ne.a, &ne.b);
    let (q_p, pfx) = pq;
    let (afmt, xfmt) = (ne.fmt(p), p.x_fmt());
    let mut passes = 0;
    for pass in first..p.max_iters.max(p.iters) {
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
        passes += 1;
        let slow = pass > 0 && step_slow(prev_max, this_max, x_max);
        if pass + 1 >= p.iters && !slow && converged(prev_max, this_max, x_max) {
            break;
        }
        if pass + 1 >= p.max_iters {
            flags.ill_conditioned = true;
        }
        prev_max = this_max;
    }
    passes
}

#[cfg(test)]
mod tests;
