//! The second factorization on `B = M A M^T` (docs/design-log.md, "The
//! second factorization as the next build computes it"): the next build's
//! method for a run whose pivot or variance compare failed, in the core's
//! own number formats, rounding for rounding, so that the RTL stages can be
//! checked against it one at a time as they are built. The RTL does not
//! run it yet; [`super::run`] is the core as built, [`run_two_level`] the
//! core with this method in place of the Newton step.
//!
//! With `M = L^-1` the engine's own binary32 factor (unit lower
//! triangular), `B = M A M^T` is about D, the pivots, and well conditioned
//! where A is not; `Q` is the engine's binary32 LDL^T inverse of B, and `X =
//! M^T Q M` the inverse the passes apply. `|I - Q B_img|_1 < 1` certifies
//! `B_img = M A_img M^T`, hence `A_img` (M is exactly unit triangular), and
//! each pass contracts the error `M^-T e` by that norm.
//!
//! The steps ([`second_factorization`]):
//! 1. `M_fx` ([`m_fixed`]): M's triangle with its unit diagonal as P_fx's
//!    block fixed point (`core_model::p_fixed` on the upper triangle of
//!    `M^T`), `M = M_fx 2^-Sm`, `Sm = 8 q_M`;
//! 2. `T = -A M^T` ([`b_columns`]): column c is RES with b = 0 and M_fx's
//!    row c as its vector, `t = -A m_c` exact, then its block `(q_t[c],
//!    t_blk)` (`residual_block`);
//! 3. `B = -M T`, column c: `u_j = -sum_{l <= j} M_fx[j][l] t_blk[l]`
//!    exact (MV with M_fx as a lower-triangular matrix, its sign not
//!    flipped: `0 - M t`), then its block `(q_b[c], b_blk[.][c])`: column c
//!    of B is `b_blk 2^e_c`, `e_c = 8 (q_b[c] + q_t[c]) - F - 2 Sm` (F =
//!    A_FRAC + s + A_EXT, the run's A fraction);
//! 4. B to binary32 ([`b_binary32`]): word (i, j), j <= i, from column j,
//!    `b_blk[i][j] 2^e_j` rounded to nearest even (fix2fp, then the
//!    column's exponent; an adjusted exponent <= 0 is a zero of the sign,
//!    one >= 255 makes the method unusable), the engine's input for INV;
//! 5. `Q` = INV on that B ([`super::ldl_inverse`]; its compares' verdict is
//!    not used, a pivot or `q_j` not above +0 or a Q not finite makes the
//!    method unusable), `(q_Q, Q_fx)` its block fixed point (`p_fixed`);
//! 6. the certificate ([`column_bounds`]), 7. the passes ([`refine`]).
//!
//! The run ([`run_two_level`]): a run whose compares pass, or that broke
//! down, is the built one (with `boost`, a breakdown instead gets the
//! boosted factorization's M, `ldl_factors_boosted`, and the method as
//! below). After a failed compare CERT is raised and the method runs;
//! certified, its passes give x; otherwise (or unusable) the rank proof on
//! P~ decides: SINGULAR, or UNCERT and the built passes with P~.

use super::{
    inverse_from_factors, ldl_factors, ldl_factors_boosted, ldl_inverse, p_e_max, p_fixed,
    pass_limit, rank_deficient, residual, residual_block, run_from_inverse, scale_dx, step_refused,
    step_slow, tri_index, CoreFlags, CoreInput, CoreOutput, CoreParams, LdlFactors,
    NormalEquations, CERT_LSB, CERT_S_MAX, ONE, PIVOT_REL,
};
use crate::fixed::{self, FixFormat};

/// The passes' limit with the second factorization: three passes (the
/// convergence test's own minimum at ITERS = 3) converged for every clean
/// run measured (`examples/two_level_range`), and at about 52 cycles a
/// pass five keep the counted latency within 710 (docs/design-log.md,
/// "The second factorization in hardware: the plan").
pub const TL_PASSES_MAX: usize = 5;

/// The second factorization's words, as the datapath would hold them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TwoLevel {
    /// `Sm = 8 q_M`: `M = M_fx 2^-Sm`.
    pub sm: i32,
    /// `M_fx[i][j]`, lower triangle with the diagonal `2^Sm`, zero above.
    pub m: [[i128; 6]; 6],
    /// The block exponents of T's columns.
    pub q_t: [i32; 6],
    /// The block exponents of B's columns.
    pub q_b: [i32; 6],
    /// `b_blk[j][c]`: column c of B is `b_blk[.][c] 2^e[c]`.
    pub b: [[i128; 6]; 6],
    /// The columns' exponents `e_c`.
    pub e: [i32; 6],
    /// B's lower triangle in binary32 (the engine's input).
    pub bf: [[u32; 6]; 6],
    /// Q, the engine's inverse of B (upper triangle, binary32).
    pub qm: [u32; 21],
    /// `q_Q`: `Q = Q_fx 2^(-8 q_Q)`.
    pub q_q: i32,
    /// `Q_fx`, upper triangle.
    pub qfx: [i128; 21],
}

/// Step 1: M's lower triangle with its unit diagonal as block fixed
/// point at P_fx's scale rule (on the upper triangle of M^T, word
/// tri(j, i) = M_ij), in the x format. Returns `(q_M, M_fx)` (M_fx lower,
/// zero above the diagonal), or None when an entry of M is not finite.
pub fn m_fixed(f: &LdlFactors, xfmt: FixFormat) -> Option<(i32, [[i128; 6]; 6])> {
    let mut tri = [0u32; 21];
    for i in 0..6 {
        for j in 0..=i {
            tri[tri_index(j, i)] = if i == j { ONE } else { f.m[i][j] };
        }
    }
    let (q_m, mtri) = p_fixed(&tri, xfmt)?;
    let mut m = [[0i128; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            m[i][j] = mtri[tri_index(j, i)];
        }
    }
    Some((q_m, m))
}

/// Steps 2 and 3: T's and B's columns and their block exponents. Returns
/// `(q_t, q_b, b_blk)` with `b_blk[j][c]` column c of B at its block.
pub fn b_columns(
    ne: &NormalEquations,
    m: &[[i128; 6]; 6],
    xfmt: FixFormat,
) -> ([i32; 6], [i32; 6], [[i128; 6]; 6]) {
    let (mut q_t, mut q_b) = ([0i32; 6], [0i32; 6]);
    let mut b = [[0i128; 6]; 6];
    for c in 0..6 {
        // RES with b = 0 and M_fx's row c as the vector: t = -A m_c
        let t = residual(&ne.a, &[0; 6], &m[c], xfmt);
        let (qt, t_blk) = residual_block(&t);
        // MV with M_fx lower triangular, the sign not flipped: u_j = 0 -
        // sum_{l <= j} M_jl t_l
        let u: [i128; 6] =
            std::array::from_fn(|j| -(0..=j).map(|l| m[j][l] * t_blk[l]).sum::<i128>());
        let (qb, b_blk) = residual_block(&u);
        q_t[c] = qt;
        q_b[c] = qb;
        for j in 0..6 {
            b[j][c] = b_blk[j];
        }
    }
    (q_t, q_b, b)
}

/// Column c's exponent: column c of B is `b_blk[.][c] 2^e_c`.
pub fn b_exponent(p: &CoreParams, ne: &NormalEquations, sm: i32, q_t: i32, q_b: i32) -> i32 {
    8 * (q_b + q_t) - ne.fmt(p).frac - 2 * sm
}

/// Step 4: B's lower triangle in binary32 from B's columns, word (i, j)
/// (j <= i) from column j: `b_blk[i][j] 2^e_j` rounded to nearest even,
/// a zero (of its sign) below binary32's normal range; None when a word
/// overflows it.
pub fn b_binary32(b: &[[i128; 6]; 6], e: &[i32; 6]) -> Option<[[u32; 6]; 6]> {
    let mut bf = [[0u32; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            let (v, _) = fixed::fix_to_f32(b[i][j], FixFormat::new(48, -e[j]));
            if (v >> 23) & 0xFF == 0xFF {
                return None;
            }
            bf[i][j] = v;
        }
    }
    Some(bf)
}

/// Steps 1 to 5 from the engine's factors `f` of A: None when the method
/// is unusable (M or Q not finite, a word of B beyond binary32, or INV on
/// B with a pivot or `q_j` not above +0).
pub fn second_factorization(
    p: &CoreParams,
    ne: &NormalEquations,
    f: &LdlFactors,
) -> Option<TwoLevel> {
    let xfmt = p.x_fmt();
    let (q_m, m) = m_fixed(f, xfmt)?;
    let sm = 8 * q_m;
    let (q_t, q_b, b) = b_columns(ne, &m, xfmt);
    let e: [i32; 6] = std::array::from_fn(|c| b_exponent(p, ne, sm, q_t[c], q_b[c]));
    let bf = b_binary32(&b, &e)?;
    let (qm, verdict) = ldl_inverse(&bf);
    if verdict.nonpositive {
        return None;
    }
    let (q_q, qfx) = p_fixed(&qm, xfmt)?;
    Some(TwoLevel {
        sm,
        m,
        q_t,
        q_b,
        b,
        e,
        bf,
        qm,
        q_q,
        qfx,
    })
}

/// Bit length of `v - 1` for v >= 1: the exponent of the least power of
/// two at or above v (0 for v = 1).
fn pow2_exp(v: u128) -> i32 {
    debug_assert!(v >= 1);
    128 - (v - 1).leading_zeros() as i32
}

/// `ceil(coef 2^(exp - CERT_LSB))`, saturating far above any limit.
fn lsb_units(coef: u128, exp: i32) -> u128 {
    let d = exp - CERT_LSB as i32;
    if coef == 0 {
        0
    } else if d >= 0 {
        if d >= 100 {
            u128::MAX >> 8
        } else {
            coef << d
        }
    } else if -d >= 120 {
        1
    } else {
        let s = (-d) as u32;
        (coef + (1u128 << s) - 1) >> s
    }
}

/// Step 6, the certificate `|I - Q~ B_img|_1 < 1` with `Q~ = Q_fx
/// 2^(-8 q_Q)`: per column c, `S_c = 8 q_Q - e_c` (2^S_c is 1 in the units
/// of `C_jc = sum_l Q_fx[j][l] b_blk[l][c]`, exact, so `C = Q~ B 2^S_c`),
/// `r_jc = C_jc - (j == c ? 2^S_c : 0)` and, as the built certificate
/// bounds them, `e_jc = (h ^ sign) + 1`, `h = r_jc >> CERT_LSB`; the margin
/// for `B - B_img`, in units of `2^CERT_LSB`, rounded up, is the sum of
/// - T's rounding through M: `2^(ka - 1 - 8 q_b[c])`,
/// - A's distance from the image through M on both sides: `d2 2^(ka + kr_c
///   - 1 - 8 (q_b[c] + q_t[c]))`,
/// - B's rounding: `2^(kb - 1)` (when `q_b[c] > 0`; T's when `q_t[c] > 0`),
///
/// with `q_l = sum_j |Q_fx[j][l]|`, `R_l = sum_k |M_fx[l][k]|`, `2^ka >=
/// sum_l q_l R_l`, `2^kb >= sum_l q_l`, `2^kr_c >= R_c` the least such
/// powers of two and `d2 = 1 + ceil(N 2^s / 2^(A_INT - G_INT))` (>= 2 delta,
/// `delta` the built certificate's bound on `|A - A_img|` in LSB of A, [`a_err_d2`]).
/// Returns the six sums `m_c + sum_j e_jc` and their limits `2^(S_c -
/// CERT_LSB)`, or None when some `S_c` is outside `CERT_LSB..=CERT_S_MAX`.
pub fn column_bounds(
    p: &CoreParams,
    ne: &NormalEquations,
    tl: &TwoLevel,
) -> Option<([u128; 6], [u128; 6])> {
    column_bounds_with(p, ne, tl, a_err_d2(p, ne.shift))
}

/// `d2 = 1 + ceil(N 2^(s + A_EXT) / 2^(A_INT - G_INT))` at A shift `s`:
/// twice the built certificate's `delta` (LSB of A at fraction A_FRAC + s
/// + A_EXT), rounded up (`cert_k`).
pub fn a_err_d2(p: &CoreParams, shift: u32) -> u128 {
    let sh = p.a_int() - p.g_int();
    1 + ((p.n as u128) << (shift + super::A_EXT)).div_ceil(1u128 << sh)
}

/// [`column_bounds`] with the bound `d2 / 2` LSB of A on `|A - A_img|` given
/// (a study of other roundings of A: `examples/two_level_range`, EXACTG).
pub fn column_bounds_with(
    _p: &CoreParams,
    _ne: &NormalEquations,
    tl: &TwoLevel,
    d2: u128,
) -> Option<([u128; 6], [u128; 6])> {
    let qabs = |j: usize, l: usize| tl.qfx[tri_index(j.min(l), j.max(l))].unsigned_abs();
    let q_col: [u128; 6] = std::array::from_fn(|l| (0..6).map(|j| qabs(j, l)).sum());
    let r_row: [u128; 6] = std::array::from_fn(|l| (0..6).map(|k| tl.m[l][k].unsigned_abs()).sum());
    let ka = pow2_exp((0..6).map(|l| q_col[l] * r_row[l]).sum::<u128>().max(1));
    let kb = pow2_exp(q_col.iter().sum::<u128>().max(1));
    let (mut sums, mut limits) = ([0u128; 6], [0u128; 6]);
    for c in 0..6 {
        let s = 8 * tl.q_q - tl.e[c];
        if s < CERT_LSB as i32 || s > CERT_S_MAX {
            return None;
        }
        let kr = pow2_exp(r_row[c]);
        let mut acc = lsb_units(1, ka + kr - 1 - 8 * (tl.q_b[c] + tl.q_t[c])) * d2;
        if tl.q_t[c] > 0 {
            acc += lsb_units(1, ka - 1 - 8 * tl.q_b[c]);
        }
        if tl.q_b[c] > 0 {
            acc += lsb_units(1, kb - 1);
        }
        for j in 0..6 {
            let cjc: i128 = (0..6)
                .map(|l| tl.qfx[tri_index(j.min(l), j.max(l))] * tl.b[l][c])
                .sum();
            let r = if j == c { cjc - (1i128 << s) } else { cjc };
            let h = r >> CERT_LSB;
            acc += ((h ^ (h >> 127)) + 1) as u128;
        }
        sums[c] = acc;
        limits[c] = 1u128 << (s - CERT_LSB as i32);
    }
    Some((sums, limits))
}

/// The certificate holds: every column's sum below its limit.
pub fn certified(p: &CoreParams, ne: &NormalEquations, tl: &TwoLevel) -> bool {
    column_bounds(p, ne, tl).is_some_and(|(s, l)| s.iter().zip(&l).all(|(v, m)| v < m))
}

/// Step 7, the passes from x = 0: r exact (RES), `(q_r, r_blk)`, `u =
/// M_fx r_blk` exact, `(q_u, u_blk)`, `w = Q_fx u_blk`, `(q_w, w_blk)`, `z =
/// M_fx^T w_blk`, and `dx = sat(rhu(z 2^-sh))` in the x format with `sh =
/// 2 Sm + F - 8 (q_r + q_u + q_w - q_Q)`; then the built step guard,
/// update and convergence test as in [`super::refine`], at least
/// `p.iters` passes and at most `limit`. Raises OVERFLOW and
/// ILL_CONDITIONED in `flags`; returns the passes applied.
pub fn refine(
    p: &CoreParams,
    ne: &NormalEquations,
    tl: &TwoLevel,
    limit: usize,
    x: &mut [i128; 6],
    flags: &mut CoreFlags,
) -> usize {
    let xfmt = p.x_fmt();
    let f_a = ne.fmt(p).frac;
    let q = |j: usize, l: usize| tl.qfx[tri_index(j.min(l), j.max(l))];
    let mut prev_max = 0u128;
    let mut passes = 0;
    for pass in 0..limit.max(p.iters) {
        let r = residual(&ne.a, &ne.b, x, xfmt);
        let (q_r, r_blk) = residual_block(&r);
        let u: [i128; 6] = std::array::from_fn(|j| (0..=j).map(|l| tl.m[j][l] * r_blk[l]).sum());
        let (q_u, u_blk) = residual_block(&u);
        let w: [i128; 6] = std::array::from_fn(|j| (0..6).map(|l| q(j, l) * u_blk[l]).sum());
        let (q_w, w_blk) = residual_block(&w);
        let z: [i128; 6] = std::array::from_fn(|j| (j..6).map(|l| tl.m[l][j] * w_blk[l]).sum());
        let sh = 2 * tl.sm + f_a - 8 * (q_r + q_u + q_w - tl.q_q);
        let mut dx = [0i128; 6];
        for j in 0..6 {
            let (v, sat) = scale_dx(z[j], sh, xfmt);
            flags.overflow |= sat;
            dx[j] = v;
        }
        let this_max = dx.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        let x_max = x.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        if pass > 0 && step_refused(prev_max, this_max, x_max) {
            flags.ill_conditioned = true;
            break;
        }
        for j in 0..6 {
            let s = x[j] + dx[j];
            if s > xfmt.max_raw() || s < xfmt.min_raw() {
                flags.overflow = true;
            }
            x[j] = s.clamp(xfmt.min_raw(), xfmt.max_raw());
        }
        passes += 1;
        let slow = pass > 0 && step_slow(prev_max, this_max, x_max);
        if pass + 1 >= p.iters && !slow && super::converged(prev_max, this_max, x_max) {
            break;
        }
        if pass + 1 >= limit.max(p.iters) {
            flags.ill_conditioned = true;
        }
        prev_max = this_max;
    }
    passes
}

/// What a run with the second factorization ends with, beside its output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Path {
    /// The compares passed: the built run.
    Plain,
    /// A breakdown without the method (UNCERT without CERT).
    Breakdown,
    /// The method ran and its certificate held: x from its passes.
    Certified,
    /// The method was unusable or its certificate failed: the rank proof
    /// and, unproved, the built passes with P~.
    Fallback,
}

/// The core's run with the second factorization in place of the Newton
/// step (see the module header); `boost` gives a breakdown the boosted
/// factorization's M. Returns the output and the path taken.
pub fn run_two_level(p: &CoreParams, inp: &CoreInput, boost: bool) -> (CoreOutput, Path) {
    let xfmt = p.x_fmt();
    let ne = super::normal_equations(p, inp);
    let af = super::a_binary32(&ne.a_eng, p.a_fmt());
    let f = ldl_factors(&af, PIVOT_REL);
    let (pm, verdict) = inverse_from_factors(&f);
    let breakdown = verdict.nonpositive || p_e_max(&pm) == 0xFF;
    if !verdict.singular && !breakdown {
        return (run_from_inverse(p, &ne, &pm, verdict).0, Path::Plain);
    }
    let certified_run = |f: &LdlFactors, pm: [u32; 21]| {
        let tl = second_factorization(p, &ne, f).filter(|tl| certified(p, &ne, tl))?;
        let mut flags = CoreFlags {
            cert: true,
            ..CoreFlags::default()
        };
        let mut x = [0i128; 6];
        let passes = refine(p, &ne, &tl, TL_PASSES_MAX, &mut x, &mut flags);
        Some(CoreOutput {
            x: x.map(|v| fixed::fix_to_f32(v, xfmt).0),
            p: pm,
            flags,
            passes,
        })
    };
    if breakdown {
        let boosted = if boost {
            ldl_factors_boosted(&af, PIVOT_REL).and_then(|(fb, _)| {
                let (pb, _) = inverse_from_factors(&fb);
                certified_run(&fb, if p_e_max(&pb) == 0xFF { [0; 21] } else { pb })
            })
        } else {
            None
        };
        return match boosted {
            Some(out) => (out, Path::Certified),
            None => (run_from_inverse(p, &ne, &pm, verdict).0, Path::Breakdown),
        };
    }
    if let Some(out) = certified_run(&f, pm) {
        return (out, Path::Certified);
    }
    // unusable or not certified: the rank proof on P~, else UNCERT and the
    // built passes with P~
    let mut flags = CoreFlags {
        cert: true,
        ..CoreFlags::default()
    };
    let (q_p, pfx) = p_fixed(&pm, xfmt).expect("P~ finite: not a breakdown");
    if rank_deficient(p, &ne, &pm, &pfx) {
        flags.singular = true;
        let out = CoreOutput {
            x: [0; 6],
            p: [0; 21],
            flags,
            passes: 0,
        };
        return (out, Path::Fallback);
    }
    flags.uncertified = true;
    let limits = CoreParams {
        max_iters: pass_limit(p, &flags),
        ..*p
    };
    let mut x = [0i128; 6];
    let passes = super::refine(&limits, &ne, (q_p, &pfx), &mut x, 0, 0, &mut flags);
    let out = CoreOutput {
        x: x.map(|v| fixed::fix_to_f32(v, xfmt).0),
        p: pm,
        flags,
        passes,
    };
    (out, Path::Fallback)
}

#[cfg(test)]
mod tests {
    use super::super::cert_k;
    use super::*;
    use crate::cases;
    use crate::reference;

    /// `cert_k`'s delta and this module's d2 are the same bound: d2 is 2
    /// delta rounded up, and `cert_k 2^A_EXT >= 36 delta`.
    #[test]
    fn d2_bounds_twice_delta() {
        for n in [6usize, 8, 16] {
            let p = CoreParams {
                n,
                ..CoreParams::default()
            };
            for s in 0..=super::super::A_SHIFT_MAX {
                let sh = p.a_int() - p.g_int();
                let d2 = a_err_d2(&p, s) as f64;
                let e = (s + super::super::A_EXT) as i32;
                let delta = 0.5 + n as f64 * 2f64.powi(e - sh as i32 - 1);
                assert!(d2 >= 2.0 * delta && d2 < 2.0 * delta + 1.0);
                // the built certificate's factor bounds the same delta
                let k = cert_k(&p, s) as f64 * f64::from(1u32 << super::super::A_EXT);
                assert!(k >= 36.0 * delta, "n {n} s {s}");
            }
        }
    }

    /// M_fx is M = L^-1 at its scale (unit diagonal exactly 2^Sm), and B's
    /// binary32 words are within binary32's rounding (and the blocks') of
    /// the float64 `M A M^T` from those words.
    #[test]
    fn b_is_m_a_m_transposed() {
        let p = CoreParams::default();
        let mut seen = 0;
        for im in cases::study_images(cases::STUDY_FAMILIES[0], 6, 40) {
            let ne = super::super::normal_equations(&p, &im.input);
            let af = super::super::a_binary32(&ne.a_eng, p.a_fmt());
            let f = ldl_factors(&af, PIVOT_REL);
            let Some(tl) = second_factorization(&p, &ne, &f) else {
                continue;
            };
            seen += 1;
            let fa = ne.fmt(&p).frac;
            let mv = |i: usize, j: usize| tl.m[i][j] as f64 * 2f64.powi(-tl.sm);
            for i in 0..6 {
                assert_eq!(tl.m[i][i], 1i128 << tl.sm);
                for j in i + 1..6 {
                    assert_eq!(tl.m[i][j], 0);
                }
            }
            let av = |i: usize, j: usize| ne.a[i][j] as f64 * 2f64.powi(-fa);
            let bmax = (0..6)
                .flat_map(|i| (0..=i).map(move |j| (i, j)))
                .map(|(i, j)| f64::from(f32::from_bits(tl.bf[i][j])).abs())
                .fold(0f64, f64::max);
            for i in 0..6 {
                for j in 0..=i {
                    let exact: f64 = (0..6)
                        .flat_map(|k| (0..6).map(move |l| (k, l)))
                        .map(|(k, l)| mv(i, k) * av(k, l) * mv(j, l))
                        .sum();
                    let got = f64::from(f32::from_bits(tl.bf[i][j]));
                    assert!(
                        (got - exact).abs() <= 2f64.powi(-23) * exact.abs() + 1e-9 * bmax,
                        "B[{i}][{j}] {got} vs {exact}"
                    );
                }
            }
        }
        assert!(seen >= 30, "only {seen} usable");
    }

    /// Soundness: no rank-deficient image is certified (the method given to
    /// every one with a usable second factorization, whatever its compares
    /// and boosted where it broke down), and every run ends flagged.
    #[test]
    fn rank_deficient_images_are_never_certified() {
        let p = CoreParams::default();
        let (mut tried, mut n) = (0, 0);
        for k in 0..20_000u64 {
            let g = cases::generate(cases::case_seed(21, k), cases::CaseFamily::RankDeficient, 6);
            let Ok(s) = crate::quantize::quantize(&g.problem, 6) else {
                continue;
            };
            n += 1;
            let ne = super::super::normal_equations(&p, &s.input);
            let af = super::super::a_binary32(&ne.a_eng, p.a_fmt());
            let f = match ldl_factors_boosted(&af, PIVOT_REL) {
                Some((f, _)) => f,
                None => continue,
            };
            if let Some(tl) = second_factorization(&p, &ne, &f) {
                tried += 1;
                assert!(!certified(&p, &ne, &tl), "case {k} certified");
            }
            let (out, _) = run_two_level(&p, &s.input, true);
            assert!(out.flags.any(), "case {k} unflagged");
        }
        // (a floor on what the draw exercises: 3000 of these draws gave 584
        // usable second factorizations, the floor is that rate with room)
        assert!(n >= 19_000 && tried >= 3000, "{n} images, {tried} tried");
    }

    /// The method's purpose: in the 1e7 decade of cond_eq every failed-
    /// compare run of the ill-conditioned family (200 images) is certified
    /// and within 1e-6 of the image's float64 solution, unflagged but for
    /// CERT (the built core leaves about a fifth of them flagged or beyond
    /// 1e-6, docs/numerics.md).
    #[test]
    fn the_1e7_decade_is_certified_and_clean() {
        let p = CoreParams::default();
        let (mut runs, mut clean) = (0, 0);
        for im in cases::study_images(cases::STUDY_FAMILIES[0], 6, 1500) {
            if im.decade() != 7 {
                continue;
            }
            let (out, path) = run_two_level(&p, &im.input, true);
            if path == Path::Plain {
                continue;
            }
            runs += 1;
            let rq = reference::solve(&im.image).expect("full rank");
            let x = out.x.map(|b| f64::from(f32::from_bits(b)));
            let e = cases::normwise(&x, &rq.x);
            let f = out.flags;
            if path == Path::Certified && !f.singular && !f.uncertified && !f.ill_conditioned {
                assert!(!f.overflow);
                assert!(e <= 1e-6, "error {e:.3e}");
                clean += 1;
            }
        }
        assert!(runs >= 100, "only {runs} runs");
        assert_eq!(clean, runs, "{clean} of {runs} clean");
    }
}
