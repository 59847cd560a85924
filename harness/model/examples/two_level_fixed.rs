//! The second factorization on `B = M A M^T` (`examples/two_level_inverse`)
//! in the core's own number formats (a study, not the RTL): what the MAC
//! array, BLK, DXS and the engine would compute, rounding for rounding,
//! with the certificate's margin for B's rounding. For the runs whose
//! pivot or variance compare failed:
//! 1. `M_fx`: the engine's binary32 `M = L^-1` (unit diagonal) as block
//!    fixed point, `M = M_fx 2^-Sm` with `Sm = 8 q_M` chosen as P_fx's
//!    scale is (`core_model::p_fixed` on M's triangle);
//! 2. `T = A M^T` column by column, the residual's product with b = 0 and
//!    the vector `M_fx`'s row c: exact, then its block `(q_t, t_blk)`
//!    (`core_model::residual_block`);
//! 3. `B = M T`: `B_int[j][c] = sum_l M_fx[j][l] t_blk[l][c]`, exact; the
//!    21 lower words to one format of fraction K (the largest below
//!    2^46, rounded half up), the engine's input `fix2fp(B_fx)`;
//! 4. `Q` = the engine's inverse of B (`core_model::ldl_inverse`, its
//!    screen's verdict ignored: the certificate decides), `(q_Q, Q_fx)` =
//!    its block fixed point (`core_model::p_fixed`);
//! 5. the certificate: `C = Q_fx B_fx` exactly (B's full computed
//!    columns), and `max_c sum_j |I - C|_jc + m_c < 1` with `m_c` the
//!    bound of `|Q| |B_used - M A_img M^T|` in column c (t's rounding
//!    through M, B's rounding, and A's own distance from the register
//!    image's `A_img = H^T W H`, `delta` LSB per entry as the built
//!    certificate bounds it, through M on both sides), float64 here,
//!    slightly inflated;
//! 6. passes: r exact (RES), `(q_r, r_blk)`, `u = M_fx r_blk` exact, its
//!    block, `w = Q_fx u_blk`, its block, `z = M_fx^T w_blk`, and `dx =
//!    sat(rhu(z 2^-sh))` in the x format with `sh = 2 Sm + F - 8 (q_r +
//!    q_u + q_w - q_Q)`; the built guard and convergence test
//!    (`core_model::step_refused`, `step_slow`, `converged`), at least
//!    ITERS passes, at most LIMIT.
//!
//! Per family and decade: images, failed-compare runs with a finite P~,
//! clean as built, certified, clean (certified, converged unflagged,
//! within 1e-6 of the register image's float64 solution), the largest
//! passes of a clean run, the worst certificate sum, and the worst error of
//! a clean run against the image.
//!
//! `HWMARGIN=1`: the certificate's margin from two scalars, as hardware
//! would form it (`alpha (t_err_c + a_err R_c) + beta b_err`, alpha and
//! beta dot products of |Q|'s column sums with |M|'s row sums and with 1,
//! rounded up to powers of two); `HWMARGIN=2`: a cruder one, `36 max|Q|
//! (R t_err + b_err + R^2 a_err)` with `R = |M|_inf`. `CAP=c`: runs with `max_j X_jj a_jj >=
//! 2^c` are flagged (a lower bound of cond(A') within a factor N^2).
//!
//! `BOOST=1`: the breakdowns instead (no P~ today), each with the boosted
//! factorization's M (`core_model::ldl_factors_boosted`); with RANKDEF the
//! rank-deficient images likewise.
//!
//! `[RANKDEF=K] cargo run --release -p ivisnav-model --example
//! two_level_fixed [-- CASES [N [LIMIT]]]` (RANKDEF: K rank-deficient
//! images instead, every one with a positive factorization given the
//! second one whatever its compares, none of which may be certified) (default 3000 per family, N = 6, LIMIT 7: about
//! 710 cycles at about 50 a pass, design-log.md).
use ivisnav_model::cases;
use ivisnav_model::core_model::{self, CoreParams, NormalEquations};
use ivisnav_model::fixed::{self, FixFormat};
use ivisnav_model::reference;
use ivisnav_model::tri::tri_index;

/// `v 2^e` as float64 (v up to about 2^100).
fn val(v: i128, e: i32) -> f64 {
    v as f64 * 2f64.powi(e)
}

/// `round_half_up(v 2^e)` for any e (an exact shift when e >= 0).
fn scale(v: i128, e: i32) -> i128 {
    if e >= 0 {
        v << e
    } else {
        core_model::round_half_up(v, (-e) as u32)
    }
}

struct TwoLevel {
    /// M_fx[i][j] (full, zero above the diagonal).
    m: [[i128; 6]; 6],
    sm: i32,
    q_q: i32,
    qfx: [i128; 21],
    /// the certificate's largest column sum, margin included
    cert: f64,
}

/// `BOOST=1` (see the header).
fn boost() -> bool {
    std::env::var("BOOST").is_ok_and(|v| v == "1")
}

fn build(p: &CoreParams, ne: &NormalEquations) -> Option<TwoLevel> {
    let f_a = ne.fmt(p).frac;
    let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
    // BOOST=1: a breakdown's factorization with its non-positive pivots
    // replaced by their thresholds (`ldl_factors_boosted`), so that it has
    // an M too
    let f = if boost() {
        core_model::ldl_factors_boosted(&af, core_model::PIVOT_REL)?.0
    } else {
        core_model::ldl_factors(&af, core_model::PIVOT_REL)
    };
    if f.verdict.nonpositive && !boost() {
        return None;
    }
    // 1. M's lower triangle (unit diagonal), transposed into a triangle for
    // p_fixed's scale rule
    let mut tri = [0u32; 21];
    for i in 0..6 {
        for j in 0..=i {
            tri[tri_index(j, i)] = if i == j { 0x3F80_0000 } else { f.m[i][j] };
        }
    }
    let (q_m, mtri) = core_model::p_fixed(&tri, p.x_fmt())?;
    let sm = 8 * q_m;
    let mut m = [[0i128; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            m[i][j] = mtri[tri_index(j, i)];
        }
    }
    // 2. T = A M^T, column c: A times M's row c, exact; its block
    let mut t_blk = [[0i128; 6]; 6];
    let mut q_t = [0i32; 6];
    for c in 0..6 {
        let t: [i128; 6] = std::array::from_fn(|j| (0..6).map(|l| ne.a[j][l] * m[c][l]).sum());
        let (q, blk) = core_model::residual_block(&t);
        q_t[c] = q;
        for j in 0..6 {
            t_blk[j][c] = blk[j];
        }
    }
    // 3. B = M T (values B_int 2^(8 q_t[c] - F - 2 Sm)), one format of
    // fraction K for the 48-bit words
    let b_int: [[i128; 6]; 6] = std::array::from_fn(|j| {
        std::array::from_fn(|c| (0..6).map(|l| m[j][l] * t_blk[l][c]).sum())
    });
    let e_col = |c: usize| 8 * q_t[c] - f_a - 2 * sm;
    let bmax = (0..6)
        .flat_map(|j| (0..6).map(move |c| (j, c)))
        .map(|(j, c)| val(b_int[j][c], e_col(c)).abs())
        .fold(0f64, f64::max);
    if bmax == 0.0 {
        return None;
    }
    let k = 45 - bmax.log2().floor() as i32;
    let b_fx: [[i128; 6]; 6] =
        std::array::from_fn(|j| std::array::from_fn(|c| scale(b_int[j][c], e_col(c) + k)));
    let bfmt = FixFormat::new(48, k);
    let mut bf = [[0u32; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            bf[i][j] = fixed::fix_to_f32(b_fx[i][j], bfmt).0;
        }
    }
    // 4. Q and its block fixed point
    let (qm, qv) = core_model::ldl_inverse(&bf);
    if qv.nonpositive {
        return None;
    }
    let (q_q, qfx) = core_model::p_fixed(&qm, p.x_fmt())?;
    // 5. the certificate: C = Q_fx B_fx (value 2^(-8 q_Q - K)), and the
    // margin |Q| |dB| with dB from t's rounding through M and B's rounding
    let qv_ = |j: usize, l: usize| val(qfx[tri_index(j.min(l), j.max(l))], -8 * q_q);
    // HWMARGIN=1: the margin from two scalars, as hardware would form it:
    // with R_l = sum_k |M_lk| and q_l = sum_j |Q_jl|, the column sum of
    // |Q| dB is exactly alpha (t_err_c + a_err R_c) + beta b_err, alpha =
    // sum_l q_l R_l, beta = sum_l q_l; alpha, beta and R_c rounded up to
    // a power of two (at most twice the exact margin).
    // HWMARGIN=2: cruder, 36 max|Q| (R t_err + b_err + R^2 a_err) with R
    // = |M|_inf, powers of two.
    let hw = std::env::var("HWMARGIN")
        .ok()
        .and_then(|v| v.parse::<u32>().ok())
        .unwrap_or(0);
    let pow2_up = |v: f64| {
        if v > 0.0 {
            2f64.powi(v.log2().ceil() as i32)
        } else {
            0.0
        }
    };
    let r_row: [f64; 6] =
        std::array::from_fn(|l| (0..6).map(|kk| val(m[l][kk], -sm).abs()).sum::<f64>());
    let q_col: [f64; 6] = std::array::from_fn(|l| (0..6).map(|j| qv_(j, l).abs()).sum::<f64>());
    let alpha = pow2_up((0..6).map(|l| q_col[l] * r_row[l]).sum::<f64>());
    let beta = pow2_up(q_col.iter().sum::<f64>());
    let r_inf = pow2_up(r_row.iter().copied().fold(0f64, f64::max));
    let q_max = pow2_up(
        qfx.iter()
            .map(|&v| val(v, -8 * q_q).abs())
            .fold(0f64, f64::max),
    );
    let mut worst = 0f64;
    for c in 0..6 {
        let t_err = if q_t[c] > 0 {
            2f64.powi(8 * q_t[c] - 1 - f_a - sm)
        } else {
            0.0
        };
        let b_err = if e_col(c) + k < 0 {
            2f64.powi(-k - 1)
        } else {
            0.0
        };
        // |A - A_img| <= delta LSB of A per entry (docs/numerics.md, "The
        // certificate"): through M on both sides, |M| delta |M^T|
        let row1 = |l: usize| (0..6).map(|kk| val(m[l][kk], -sm).abs()).sum::<f64>();
        let delta = 0.5 + p.n as f64 * 2f64.powi(f_a - (47 - p.g_int() as i32) - 1);
        let a_err = delta * 2f64.powi(-f_a);
        let db: [f64; 6] =
            std::array::from_fn(|l| row1(l) * t_err + b_err + row1(l) * a_err * row1(c));
        let hw_margin = match hw {
            1 => alpha * (t_err + a_err * pow2_up(r_row[c])) + beta * b_err,
            _ => 36.0 * q_max * (r_inf * t_err + b_err + r_inf * r_inf * a_err),
        };
        let mut sum = if hw > 0 { hw_margin } else { 0.0 };
        for j in 0..6 {
            let cjc: i128 = (0..6)
                .map(|l| qfx[tri_index(j.min(l), j.max(l))] * b_fx[l][c])
                .sum();
            let cv = val(cjc, -8 * q_q - k);
            let delta = if j == c { 1.0 } else { 0.0 };
            let margin: f64 = (0..6).map(|l| qv_(j, l).abs() * db[l]).sum();
            sum += (delta - cv).abs() + if hw > 0 { 0.0 } else { margin * (1.0 + 1e-9) };
        }
        worst = worst.max(sum);
    }
    Some(TwoLevel {
        m,
        sm,
        q_q,
        qfx,
        cert: worst,
    })
}

/// `max_j X_jj a_jj` with `X = M^T Q M` (float64 from the fixed-point
/// words): a lower bound of cond(A') within a factor N^2 of it, for SPD A.
fn vmax(p: &CoreParams, ne: &NormalEquations, tl: &TwoLevel) -> f64 {
    let f_a = ne.fmt(p).frac;
    let mv = |i: usize, j: usize| val(tl.m[i][j], -tl.sm);
    let qv = |i: usize, j: usize| val(tl.qfx[tri_index(i.min(j), i.max(j))], -8 * tl.q_q);
    (0..6)
        .map(|j| {
            let xjj: f64 = (0..6)
                .flat_map(|k| (0..6).map(move |l| (k, l)))
                .map(|(k, l)| mv(k, j) * qv(k, l) * mv(l, j))
                .sum();
            xjj * val(ne.a[j][j], -f_a)
        })
        .fold(0f64, f64::max)
}

/// The passes; returns x, whether a flag was raised (ILL_COND or
/// OVERFLOW), and the passes applied.
fn refine(
    p: &CoreParams,
    ne: &NormalEquations,
    tl: &TwoLevel,
    limit: usize,
) -> ([i128; 6], bool, usize) {
    let xfmt = p.x_fmt();
    let f_a = ne.fmt(p).frac;
    let mut x = [0i128; 6];
    let mut prev_max = 0u128;
    let mut flagged = false;
    let mut passes = 0;
    for pass in 0..limit {
        let r = core_model::residual(&ne.a, &ne.b, &x, xfmt);
        let (q_r, r_blk) = core_model::residual_block(&r);
        let u: [i128; 6] = std::array::from_fn(|j| (0..6).map(|l| tl.m[j][l] * r_blk[l]).sum());
        let (q_u, u_blk) = core_model::residual_block(&u);
        let w: [i128; 6] = std::array::from_fn(|j| {
            (0..6)
                .map(|l| tl.qfx[tri_index(j.min(l), j.max(l))] * u_blk[l])
                .sum()
        });
        let (q_w, w_blk) = core_model::residual_block(&w);
        let z: [i128; 6] = std::array::from_fn(|j| (0..6).map(|l| tl.m[l][j] * w_blk[l]).sum());
        let sh = 2 * tl.sm + f_a - 8 * (q_r + q_u + q_w - tl.q_q);
        let mut dx = [0i128; 6];
        for j in 0..6 {
            let (v, sat) = core_model::scale_dx(z[j], sh, xfmt);
            flagged |= sat;
            dx[j] = v;
        }
        let this_max = dx.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        let x_max = x.iter().map(|v| v.unsigned_abs()).max().unwrap_or(0);
        if pass > 0 && core_model::step_refused(prev_max, this_max, x_max) {
            return (x, true, passes);
        }
        for j in 0..6 {
            let s = x[j] + dx[j];
            flagged |= s > xfmt.max_raw() || s < xfmt.min_raw();
            x[j] = s.clamp(xfmt.min_raw(), xfmt.max_raw());
        }
        passes += 1;
        let slow = pass > 0 && core_model::step_slow(prev_max, this_max, x_max);
        if pass + 1 >= p.iters && !slow && core_model::converged(prev_max, this_max, x_max) {
            return (x, flagged, passes);
        }
        prev_max = this_max;
    }
    (x, true, passes)
}

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    // argument 3 is this study's pass limit, not ITERS_MAX
    let limit = cases::study_arg(3, 7);
    let p = CoreParams {
        max_iters: CoreParams::default().max_iters,
        ..p
    };
    let cap = std::env::var("CAP")
        .ok()
        .and_then(|v| v.parse::<i32>().ok());
    println!("N = {}, pass limit {limit}, cap {cap:?}", p.n);
    // soundness: RANKDEF=K rank-deficient images (N = 6 and 8 builds, as
    // `inverse_certificate` draws them); none may be certified
    if let Some(kk) = std::env::var("RANKDEF")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        let (mut total, mut took, mut certified) = (0u64, 0u64, 0u64);
        let mut hist = [0u64; 21];
        let mut vh = [0u64; 64];
        for k in 0..kk {
            let g = cases::generate(cases::case_seed(21, k), cases::CaseFamily::RankDeficient, 8);
            let pp = CoreParams {
                n: if g.problem.h.nrows() > 6 { 8 } else { 6 },
                ..p
            };
            let Ok(s) = ivisnav_model::quantize::quantize(&g.problem, pp.n) else {
                continue;
            };
            total += 1;
            let ne = core_model::normal_equations(&pp, &s.input);
            let Some(tl) = build(&pp, &ne) else {
                continue;
            };
            took += 1;
            if tl.cert < 1.0 {
                certified += 1;
                let c = reference::condition(&cases::quantized_problem(&s.input))
                    .map_or(f64::INFINITY, |c| c.equilibrated);
                let d = if c.is_finite() {
                    (c.log10().floor() as i64).clamp(0, 19) as usize
                } else {
                    20
                };
                hist[d] += 1;
                let v = vmax(&pp, &ne, &tl);
                vh[(v.log2().floor() as i64).clamp(0, 63) as usize] += 1;
            }
        }
        println!("rank-deficient: {total} images, a second factorization on {took}, certified {certified}");
        println!("  certified per decade of the image's cond_eq (20: none found): {hist:?}");
        println!("  certified per bit length of max_j X_jj a_jj: {vh:?}");
        return;
    }
    for fam in cases::STUDY_FAMILIES {
        let mut t = [[0u32; 8]; 14];
        let mut worst_cert = [0f64; 14];
        let mut worst_err = [0f64; 14];
        for im in cases::study_images(fam, p.n, cases_n) {
            let d = im.decade();
            t[d][0] += 1;
            let ne = core_model::normal_equations(&p, &im.input);
            let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
            let (pm, verdict) = core_model::ldl_inverse(&af);
            // BOOST=1: the breakdowns only (a pivot or q_j not positive, or
            // P not finite), each given a boosted factorization's M
            let breakdown = verdict.nonpositive || core_model::p_e_max(&pm) == 0xFF;
            if boost() {
                if !breakdown {
                    continue;
                }
            } else if breakdown || !verdict.singular {
                continue;
            }
            t[d][1] += 1;
            let Ok(rq) = reference::solve(&im.image) else {
                continue;
            };
            let built = core_model::run(&p, &im.input);
            let bx = built.x.map(|b| f64::from(f32::from_bits(b)));
            t[d][2] += u32::from(!built.flags.any() && cases::normwise(&bx, &rq.x) <= 1e-6);
            let Some(tl) = build(&p, &ne) else {
                continue;
            };
            if tl.cert >= 1.0 {
                continue;
            }
            t[d][3] += 1;
            worst_cert[d] = worst_cert[d].max(tl.cert);
            let (x, flagged, passes) = refine(&p, &ne, &tl, limit);
            let xf = x.map(|v| p.x_fmt().to_f64(v));
            let e = cases::normwise(&xf, &rq.x);
            // CAP=c: a run with max_j X_jj a_jj >= 2^c is flagged (the
            // conditioning the core calls clean), counted apart: capped,
            // and certified, uncapped, converged but beyond 1e-6
            let capped = cap.is_some_and(|c| vmax(&p, &ne, &tl) >= 2f64.powi(c));
            t[d][6] += u32::from(capped);
            t[d][7] += u32::from(!capped && !flagged && e > 1e-6);
            if !flagged && !capped && e <= 1e-6 {
                t[d][4] += 1;
                t[d][5] = t[d][5].max(passes as u32);
                worst_err[d] = worst_err[d].max(e);
            }
        }
        println!("{fam}: decade [images, failed compare, clean as built, certified, clean, max passes, capped, beyond 1e-6 unflagged]  worst certificate sum  worst clean error");
        for (d, e) in t.iter().enumerate() {
            if e[0] > 0 {
                println!("  1e{d} {e:?} {:.2e} {:.2e}", worst_cert[d], worst_err[d]);
            }
        }
    }
}
