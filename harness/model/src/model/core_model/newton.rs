//! The Newton step on the block fixed-point inverse (docs/numerics.md,
//! "The Newton step"), which the core takes after a failed pivot or
//! variance compare, before the certificate ([`super::run_steps`]).
//!
//! The step: `P' = 2 P~ - P~ A P~`, formed column by column on the
//! refinement's own arithmetic, as the array, BLK and DXS form it:
//! - `v = P_fx e_c`, P~'s column c (its words, read as they are stored);
//! - a pass with b = 0 and v as the residual's vector: `r = -A v` exact
//!   ([`super::residual`]), its block
//!   ([`super::residual_block`]), `dx = sat(rhu(P_fx r_blk 2^-sh))` at the
//!   correction's shift `sh = F + 8 (q_P - q_r)` ([`super::correction`]):
//!   dx is `-P~ A v` in P_fx's units (x's units are v's);
//! - `P'_fx[j][c] = 2 v_j + dx_j` for the rows `j >= c` (the triangle that
//!   P_fx stores; the stored triangle is a symmetric matrix whatever the
//!   roundings did).
//!
//! For a symmetric A, `I - P' A = (I - P~ A)^2` in exact arithmetic, so the
//! certificate (sound for any P it is given) can show `|E^2|_1 < 1` where
//! it showed `|E|_1 < 1`, and the refinement contracts by `rho(E)^2` a
//! pass. (The core's A is symmetric only up to G's rounding, a few LSB;
//! docs/design-log.md, "The inverse refined on the array", measures what
//! that costs.) The step is used when no dx saturated and every `P'_fx`
//! word lies in `[-2^(u + 1), 2^(u + 1))` (u: `max|P_fx| < 2^u`, the
//! certificate's bound, so that its margin holds for P' at `u + 1`);
//! otherwise the run goes on with P~.

use super::{correction, residual, residual_block, tri_index, CoreParams, NormalEquations};

/// Cycles of the step, from INV's end to CERT's first cycle: column 0's
/// residual (its vector P_fx's column 0) starts once PC has written P_fx's
/// first steps (`PC_WAIT`), then takes its 10 cycles (6 terms and the sums
/// 3 later, in the cycle after which BLK comes; `matvec_mac`), BLK 1, MV
/// 10, DXS 8 and UPD 1; each later column is a pass of 23 as the refinement's (its residual
/// starts in the previous column's DXS: the vector does not depend on
/// it), and NCP writes P' over P_fx in 7 (3 words a cycle).
pub const NEWTON_CYCLES: u64 = super::PC_WAIT + (10 + 1 + 10 + 8 + 1) + 5 * 23 + 7;

/// The passes a run with the step gives back for its cycles:
/// `ceil(NEWTON_CYCLES / 23)`, 23 cycles a later pass, so that the longest
/// run stays within the paper's 710 cycles ([`super::worst_over_nominal`]:
/// 697 at N = 6).
pub const NEWTON_PASSES: usize = NEWTON_CYCLES.div_ceil(23) as usize;

/// The step on P~ = `(q_p, pfx)` with `u` its bound (`max|P_fx| < 2^u`):
/// `Some(P'_fx)` (the same q_P) when it is usable, as above, else `None`.
pub fn newton_inverse(
    p: &CoreParams,
    ne: &NormalEquations,
    q_p: i32,
    pfx: &[i128; 21],
    u: i32,
) -> Option<[i128; 21]> {
    let (afmt, xfmt) = (ne.fmt(p), p.x_fmt());
    let lim = 1i128 << (u + 1);
    let mut out = [0i128; 21];
    for c in 0..6 {
        let v: [i128; 6] = std::array::from_fn(|j| pfx[tri_index(j.min(c), j.max(c))]);
        let r = residual(&ne.a, &[0; 6], &v, xfmt);
        let (q_r, rblk) = residual_block(&r);
        let (dx, sat) = correction(pfx, q_p, &rblk, q_r, afmt, xfmt);
        if sat {
            return None;
        }
        for j in c..6 {
            let w = 2 * v[j] + dx[j];
            if w >= lim || w < -lim {
                return None;
            }
            out[tri_index(c, j)] = w;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::super::{p_e_max, p_fixed};
    use super::*;
    use crate::cases;

    /// The step squares E: on images whose compares fail, with A made
    /// symmetric (its lower triangle mirrored), `|I - P' A|_1 <= |I - P~
    /// A|_1^2 + t`. In exact arithmetic `I - P' A = E^2` for a symmetric A
    /// and `|E^2|_1 <= |E|_1^2`. (The core's A is not symmetric: `H^T
    /// round(W H)` differs from its transpose by a few LSB, G's rounding,
    /// and `P~ A P~` then is not symmetric either, so the stored triangle
    /// is not `2 P~ - P~ A P~`; docs/design-log.md measures what that costs.)
    /// The roundings make `P' = P'_exact + D` with, in P_fx's
    /// units, `|D_jc| <= 1/2 + 3 max|P_fx| 2^-sh_c` (DXS's rounding, and
    /// P_fx times r's rounding to its block, half a unit of `2^(8 q_r)` in
    /// each of 6 terms, scaled by DXS's `2^-sh`), so `t = 6 max|D|
    /// 2^(-8 q_P) |A|_1` bounds `|D A|_1`. And a rank-deficient image is never
    /// clean with the step (the certificate is sound for any P it is given).
    #[test]
    fn the_step_squares_the_error_and_certifies_no_rank_deficient_image() {
        let p = CoreParams::default();
        let norm = |ne: &NormalEquations, q: i32, pf: &[i128; 21]| {
            let s = 8 * q + ne.fmt(&p).frac;
            (0..6)
                .map(|c| {
                    (0..6)
                        .map(|j| {
                            let cjc: i128 = (0..6)
                                .map(|l| pf[tri_index(j.min(l), j.max(l))] * ne.a[l][c])
                                .sum();
                            let e = if j == c { cjc - (1i128 << s) } else { cjc };
                            (e as f64 * (2f64).powi(-s)).abs()
                        })
                        .sum::<f64>()
                })
                .fold(0f64, f64::max)
        };
        let mut squared = 0;
        for fam in [
            cases::CaseFamily::IllConditioned,
            cases::CaseFamily::WeightSpread,
        ] {
            for im in cases::study_images(fam, 6, 400) {
                let mut ne = super::super::normal_equations(&p, &im.input);
                for i in 0..6 {
                    for j in i + 1..6 {
                        ne.a[i][j] = ne.a[j][i];
                    }
                }
                let af = super::super::a_binary32(&ne.a_eng, p.a_fmt());
                let (pm, verdict) = super::super::ldl_inverse(&af);
                if verdict.nonpositive || !verdict.singular {
                    continue;
                }
                let Some((q, pf)) = p_fixed(&pm, p.x_fmt()) else {
                    continue;
                };
                let u = super::super::p_bound(p_e_max(&pm), q);
                let Some(p2) = newton_inverse(&p, &ne, q, &pf, u) else {
                    continue;
                };
                let (e1, e2) = (norm(&ne, q, &pf), norm(&ne, q, &p2));
                let f = ne.fmt(&p).frac;
                let pmax = pf.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0) as f64;
                let d = (0..6)
                    .map(|c| {
                        let v: [i128; 6] =
                            std::array::from_fn(|j| pf[tri_index(j.min(c), j.max(c))]);
                        let (q_r, _) = residual_block(&residual(&ne.a, &[0; 6], &v, p.x_fmt()));
                        0.5 + 3.0 * pmax * (2f64).powi(-(f + 8 * (q - q_r)))
                    })
                    .fold(0f64, f64::max);
                let a1 = (0..6)
                    .map(|c| (0..6).map(|l| (ne.a[l][c] as f64).abs()).sum::<f64>())
                    .fold(0f64, f64::max)
                    * (2f64).powi(-f);
                let t = 6.0 * d * (2f64).powi(-8 * q) * a1;
                assert!(e2 <= e1 * e1 + t, "k {}: {e1} -> {e2} (t {t:e})", im.index);
                squared += 1;
            }
        }
        assert!(squared >= 20, "only {squared} runs compared");
        let mut stepped = 0;
        for im in cases::study_images(cases::CaseFamily::RankDeficient, 6, 2000) {
            let (out, used) = super::super::run_steps(&p, &im.input, super::super::PIVOT_REL);
            assert!(
                out.flags.singular || out.flags.uncertified,
                "rank-deficient image {} clean with the step",
                im.index
            );
            stepped += usize::from(used);
        }
        eprintln!("{squared} runs squared, {stepped} rank-deficient runs with the step");
        assert!(
            stepped >= 100,
            "only {stepped} rank-deficient runs took the step"
        );
    }
}
