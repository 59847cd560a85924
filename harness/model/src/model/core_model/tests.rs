//! Unit tests of the core model: the fixed-point blocks of P and the
//! residual, the correction's shifts and saturation, the formats, rounding,
//! and whole runs (an exact solve, a singular input).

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
    assert_eq!(p.r_fmt().frac, 80);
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
fn zero_column_breaks_down_with_zero_outputs() {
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
    // a zero column: the last pivot is 0, binary32 breaks down (UNCERT
    // without CERT; a breakdown proves nothing of the rank)
    assert!(
        out.flags.breakdown() && !out.flags.singular,
        "{:?}",
        out.flags
    );
    assert_eq!(out.x, [0; 6]);
    assert_eq!(out.p, [0; 21]);
}

#[test]
fn the_guard_refuses_growth_and_slows_a_step_that_did_not_halve() {
    // x_max = 2^40: the noise floor is 2^18 + 2
    let (x, floor) = (1u128 << 40, (1u128 << 18) + 2);
    let prev = 1u128 << 30;
    // growth above the floor: refused (and slow)
    assert!(step_refused(prev, prev + 1, x) && step_slow(prev, prev + 1, x));
    // equal: kept, but slow
    assert!(!step_refused(prev, prev, x) && step_slow(prev, prev, x));
    // exactly half: neither; one more: slow
    assert!(!step_slow(prev, prev / 2, x));
    assert!(step_slow(prev, prev / 2 + 1, x) && !step_refused(prev, prev / 2 + 1, x));
    // at the floor nothing is refused or slow, one above it is
    let p2 = floor + 1;
    assert!(!step_refused(floor - 1, floor, x) && !step_slow(p2, floor, x));
    assert!(step_refused(floor, floor + 1, x) && step_slow(p2, floor + 1, x));
}

/// The longest-run bound is what the latency model gives the longest runs
/// of each kind: a certified run and an UNCERT one with a step refused on
/// their last pass, on the default build and on one whose pass limits
/// collapse to ITERS (ITERS = 2, ITERS_MAX = 4), where the UNCERT run is
/// the longer.
#[test]
fn the_longest_run_bound_covers_certified_and_uncert_runs() {
    let full = CoreInput {
        h: vec![[0; 6]; 6],
        w: vec![vec![1; 6]; 6],
        y: vec![0; 6],
    };
    for p in [
        CoreParams::default(),
        CoreParams {
            iters: 2,
            max_iters: 4,
            ..CoreParams::default()
        },
    ] {
        let inv_len = crate::fpe::programs().expect("programs")[0].len();
        let nominal = nominal_latency(&p, inv_len);
        let mut longest = 0;
        for uncertified in [false, true] {
            let flags = CoreFlags {
                cert: true,
                uncertified,
                ill_conditioned: true,
                ..CoreFlags::default()
            };
            // a step refused on the last pass: one pass fewer applied
            let out = CoreOutput {
                x: [0; 6],
                p: [0; 21],
                flags,
                passes: pass_limit(&p, &flags) - 1,
            };
            longest = longest.max(latency(&p, &full, &out, inv_len));
        }
        assert_eq!(longest, nominal + worst_over_nominal(&p, true), "{p:?}");
    }
}
