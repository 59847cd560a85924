//! The driver's scaling and quantization (the paper's PS side, pure).
//!
//! The core's inputs are Q1.31 words, so every value must lie in [-1, 1).
//! Before quantizing, the driver scales by powers of two, which are exact
//! and are undone exactly on the outputs:
//! - each row i of H and y by 2^r_i and W by 2^-(r_i + r_k), which leaves
//!   the solution and P unchanged: `r_i = -floor((e_max - e_i) / 2)` with
//!   `e_i = floor(log2 W_ii)`, so that every diagonal weight lands within a
//!   factor 4 of the largest (power-of-two whitening: the rows then carry
//!   their weight in H, and H^T W H uses the fixed-point range even when the
//!   weights spread over many decades); a beacon of weight zero (its whole
//!   row of W zero) gets a zero row of H and y, which changes nothing;
//! - each column j of H by 2^c_j, so that max_i |H_ij| 2^c_j is in [0.5, 1)
//!   (this is the paper's own proposed fix for its near-zero-channel errors),
//!   then further down by 2^-k_j so that the diagonal of A = H^T W H is
//!   within a factor 4 of its smallest entry (Jacobi-like equilibration,
//!   which the core's relative pivot test relies on);
//! - W by 2^w, so that max |W_ij| 2^w is in [0.5, 1);
//! - y by 2^u, so that max |y_i| 2^u is in [0.5, 1) (u = 0 if y = 0).
//!
//! Then `H' = H D`, `W' = 2^w W`, `y' = 2^u y` with `D = diag(2^c_j)`, and
//! the core solves `x' = 2^u D^-1 x`, `P' = 2^-w D^-1 P D^-1`, so
//! `x_j = x'_j 2^(c_j - u)` and `P_ij = P'_ij 2^(w + c_i + c_j)`.
//!
//! Quantization is `round(v * 2^31)`, ties to even, clamped to
//! [-2^31, 2^31 - 1] (a value within 2^-32 of 1 becomes 1 - 2^-31).

use nalgebra::{Matrix6, Vector6};

use crate::core_model::{tri_index, CoreInput, CoreOutput};
use crate::sensor::Problem;

/// Why a problem cannot be quantized.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum QuantizeError {
    /// The core is built for a fixed N.
    #[error("problem has {got} rows but the core is built for N = {want} (6..=N rows accepted)")]
    WrongN {
        /// Rows of `H` in the problem.
        got: usize,
        /// The core's N.
        want: usize,
    },
    /// A value is NaN or infinite.
    #[error("{what} contains a non-finite value at ({row}, {col})")]
    NonFinite {
        /// Which input: `H`, `y` or `W`.
        what: &'static str,
        /// Row of the value.
        row: usize,
        /// Column of the value (0 for `y`).
        col: usize,
    },
    /// W is all zero.
    #[error("W is zero")]
    ZeroWeight,
}

/// A quantized problem and the scalings to undo.
#[derive(Clone, Debug, PartialEq)]
pub struct Scaled {
    /// The register image.
    pub input: CoreInput,
    /// Column exponents c_j of H.
    pub col_exp: [i32; 6],
    /// Exponent w of W.
    pub w_exp: i32,
    /// Exponent u of y.
    pub y_exp: i32,
    /// The scaled problem before rounding (register coordinates, every
    /// magnitude below 1): `H_ij 2^(r_i + c_j)`, `W_ik 2^(w - r_i - r_k)`,
    /// `y_i 2^(r_i + u)` (docs/numerics.md, "Driver scaling", steps 1 to 5;
    /// rows beyond the problem's are zero). The register image is its
    /// Q1.31 rounding; the driver's refinement computes residuals on it.
    pub exact: Problem,
}

/// `v * 2^e`, exact whenever the result is a normal number (also for
/// exponents beyond the +-1022 that `powi` alone can reach, as the extreme
/// scalings of subnormal or huge inputs need).
pub fn scale2(v: f64, e: i32) -> f64 {
    let (mut v, mut e) = (v, e);
    while e > 1000 {
        v *= 2f64.powi(1000);
        e -= 1000;
    }
    while e < -1000 {
        v *= 2f64.powi(-1000);
        e += 1000;
    }
    v * 2f64.powi(e)
}

/// The exponent e with m * 2^e in [0.5, 1), for finite m > 0 (subnormal m
/// included: e is then above 1022).
pub fn unit_exponent(m: f64) -> i32 {
    let mut e = -(m.log2().floor() as i32) - 1;
    while scale2(m, e) >= 1.0 {
        e -= 1;
    }
    while scale2(m, e) < 0.5 {
        e += 1;
    }
    e
}

/// `round(v * 2^31)` to nearest even, clamped to the Q1.31 range.
pub fn q31(v: f64) -> i32 {
    let r = (v * 2f64.powi(31)).round_ties_even();
    r.clamp(-2_147_483_648.0, 2_147_483_647.0) as i32
}

fn check_finite(what: &'static str, v: f64, row: usize, col: usize) -> Result<(), QuantizeError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(QuantizeError::NonFinite { what, row, col })
    }
}

/// The row scaling of the module header: `(R H, R^-1 W R^-1, R y)` with
/// `R = diag(2^r_i)`, the same least-squares problem (same x, same P).
/// Reads W's upper triangle (what the core reads) and returns W symmetric.
fn equilibrate_rows(p: &Problem) -> Problem {
    let n = p.h.nrows();
    let wu = |i: usize, k: usize| if i <= k { p.w[(i, k)] } else { p.w[(k, i)] };
    // floor(log2 W_ii) for the positive diagonal weights
    let e: Vec<Option<i32>> = (0..n)
        .map(|i| {
            let d = p.w[(i, i)];
            (d > 0.0).then(|| -unit_exponent(d) - 1)
        })
        .collect();
    let Some(emax) = e.iter().flatten().copied().max() else {
        return p.clone();
    };
    let unweighted = |i: usize| (0..n).all(|k| wu(i, k) == 0.0);
    let r: Vec<i32> = e
        .iter()
        .map(|ei| ei.map_or(0, |ei| -((emax - ei) / 2)))
        .collect();
    let h = nalgebra::DMatrix::from_fn(n, 6, |i, j| {
        if unweighted(i) {
            0.0
        } else {
            scale2(p.h[(i, j)], r[i])
        }
    });
    let y = nalgebra::DVector::from_fn(n, |i, _| {
        if unweighted(i) {
            0.0
        } else {
            scale2(p.y[i], r[i])
        }
    });
    let w = nalgebra::DMatrix::from_fn(n, n, |i, k| scale2(wu(i, k), -(r[i] + r[k])));
    // only an indefinite W (|W_ik| far above sqrt(W_ii W_kk)) could overflow;
    // the core then reports it, so leave such a W unscaled
    if w.iter().any(|v| !v.is_finite()) {
        return p.clone();
    }
    Problem { h, y, w }
}

/// Scales and quantizes a problem for a core built with `n` rows.
///
/// A problem with fewer rows (but at least 6) is padded with zero rows of H
/// and y and zero rows and columns of W: a beacon of weight zero changes
/// neither H^T W H nor H^T W y, so the padded problem has exactly the same
/// solution, and the core's registers are fully defined.
pub fn quantize(p: &Problem, n: usize) -> Result<Scaled, QuantizeError> {
    let rows = p.h.nrows();
    if rows > n || rows < 6 || p.y.len() != rows || p.w.nrows() != rows || p.w.ncols() != rows {
        return Err(QuantizeError::WrongN { got: rows, want: n });
    }
    if rows < n {
        let mut h = nalgebra::DMatrix::zeros(n, 6);
        h.view_mut((0, 0), (rows, 6)).copy_from(&p.h);
        let mut w = nalgebra::DMatrix::zeros(n, n);
        w.view_mut((0, 0), (rows, rows)).copy_from(&p.w);
        let mut y = nalgebra::DVector::zeros(n);
        y.rows_mut(0, rows).copy_from(&p.y);
        return quantize(&Problem { h, y, w }, n);
    }
    for i in 0..n {
        for j in 0..6 {
            check_finite("H", p.h[(i, j)], i, j)?;
        }
        check_finite("y", p.y[i], i, 0)?;
        for j in 0..n {
            check_finite("W", p.w[(i, j)], i, j)?;
        }
    }
    let rowed = equilibrate_rows(p);
    let p = &rowed;
    let mut col_exp = [0i32; 6];
    for (j, c) in col_exp.iter_mut().enumerate() {
        let m = (0..n).map(|i| p.h[(i, j)].abs()).fold(0.0, f64::max);
        *c = if m > 0.0 { unit_exponent(m) } else { 0 };
    }
    // Only the upper triangle of W is written; it is what the core reads.
    let wmax = (0..n)
        .flat_map(|i| (i..n).map(move |j| (i, j)))
        .map(|(i, j)| p.w[(i, j)].abs())
        .fold(0.0, f64::max);
    if wmax == 0.0 {
        return Err(QuantizeError::ZeroWeight);
    }
    let w_exp = unit_exponent(wmax);
    // Balance the diagonal of A' = H'^T W' H' (computed from the already
    // scaled H' and W', whose entries are below 1, so no overflow whatever
    // the input's scale): scale down (never up, so the Q1.31 range still
    // holds) every column whose diagonal entry exceeds the smallest by 4x or
    // more, by whole factors of 2 per factor of 4. With A's diagonal within a
    // factor 4, binary32 rounding noise in a pivot is ~n 2^-24 of its
    // diagonal, which the core's 2^-19 relative pivot test separates from
    // genuine pivots (docs/numerics.md).
    let diag: Vec<f64> = (0..6)
        .map(|j| {
            let mut acc = 0.0;
            for i in 0..n {
                let hij = scale2(p.h[(i, j)], col_exp[j]);
                for k in 0..n {
                    let (a, b) = if i <= k { (i, k) } else { (k, i) };
                    acc += hij * scale2(p.w[(a, b)], w_exp) * scale2(p.h[(k, j)], col_exp[j]);
                }
            }
            acc
        })
        .collect();
    let dmin = diag
        .iter()
        .copied()
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min);
    if dmin.is_finite() {
        for j in 0..6 {
            if diag[j] > 0.0 {
                let k = ((diag[j] / dmin).log2() / 2.0).floor() as i32;
                col_exp[j] -= k.max(0);
            }
        }
    }
    let ymax = p.y.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let y_exp = if ymax > 0.0 { unit_exponent(ymax) } else { 0 };

    let h = (0..n)
        .map(|i| {
            let mut row = [0i32; 6];
            for (j, r) in row.iter_mut().enumerate() {
                *r = q31(scale2(p.h[(i, j)], col_exp[j]));
            }
            row
        })
        .collect();
    let w = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let (a, b) = if i <= j { (i, j) } else { (j, i) };
                    q31(scale2(p.w[(a, b)], w_exp))
                })
                .collect()
        })
        .collect();
    let y = (0..n).map(|i| q31(scale2(p.y[i], y_exp))).collect();
    let exact = Problem {
        h: nalgebra::DMatrix::from_fn(n, 6, |i, j| scale2(p.h[(i, j)], col_exp[j])),
        w: nalgebra::DMatrix::from_fn(n, n, |i, k| {
            let (a, b) = if i <= k { (i, k) } else { (k, i) };
            scale2(p.w[(a, b)], w_exp)
        }),
        y: nalgebra::DVector::from_fn(n, |i, _| scale2(p.y[i], y_exp)),
    };
    Ok(Scaled {
        input: CoreInput { h, w, y },
        col_exp,
        w_exp,
        y_exp,
        exact,
    })
}

/// The least-squares problem a register image stands for: every Q1.31 word
/// as its value (W symmetric from its upper triangle). Its f64 solution is
/// what the core's error bounds are stated against (docs/numerics.md).
pub fn register_problem(inp: &CoreInput) -> Problem {
    let n = inp.y.len();
    let k = 2f64.powi(-31);
    Problem {
        h: nalgebra::DMatrix::from_fn(n, 6, |i, j| f64::from(inp.h[i][j]) * k),
        w: nalgebra::DMatrix::from_fn(n, n, |i, j| {
            let (a, b) = if i <= j { (i, j) } else { (j, i) };
            f64::from(inp.w[a][b]) * k
        }),
        y: nalgebra::DVector::from_fn(n, |i, _| f64::from(inp.y[i]) * k),
    }
}

/// [`register_problem`] without the rows whose weights are all zero (the
/// driver's padding, zero-weight beacons): such a row changes neither
/// H^T W H nor H^T W y, and the f64 reference needs a positive definite W.
pub fn weighted_register_problem(inp: &CoreInput) -> Problem {
    let p = register_problem(inp);
    let n = p.y.len();
    let rows: Vec<usize> = (0..n)
        .filter(|&i| (0..n).any(|j| p.w[(i, j)] != 0.0))
        .collect();
    let m = rows.len();
    Problem {
        h: nalgebra::DMatrix::from_fn(m, 6, |i, j| p.h[(rows[i], j)]),
        w: nalgebra::DMatrix::from_fn(m, m, |i, j| p.w[(rows[i], rows[j])]),
        y: nalgebra::DVector::from_fn(m, |i, _| p.y[rows[i]]),
    }
}

/// Undoes the scalings on the core's outputs (exact in f64).
pub fn unscale(s: &Scaled, out: &CoreOutput) -> (Vector6<f64>, Matrix6<f64>) {
    let mut x = Vector6::zeros();
    let mut p = Matrix6::zeros();
    for j in 0..6 {
        x[j] = scale2(f64::from(f32::from_bits(out.x[j])), s.col_exp[j] - s.y_exp);
    }
    for i in 0..6 {
        for j in 0..6 {
            p[(i, j)] = scale2(
                f64::from(f32::from_bits(out.p[tri_index(i, j)])),
                s.w_exp + s.col_exp[i] + s.col_exp[j],
            );
        }
    }
    (x, p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_exponents() {
        assert_eq!(unit_exponent(1.0), -1);
        assert_eq!(unit_exponent(0.5), 0);
        assert_eq!(unit_exponent(0.499), 1);
        assert_eq!(unit_exponent(3.0), -2);
        assert_eq!(unit_exponent(1e-300), 996);
    }

    #[test]
    fn q31_rounds_and_clamps() {
        assert_eq!(q31(0.5), 1 << 30);
        assert_eq!(q31(-1.0), i32::MIN);
        assert_eq!(q31(1.0 - 2f64.powi(-33)), i32::MAX);
        assert_eq!(q31(2f64.powi(-32)), 0); // tie to even
        assert_eq!(q31(3.0 * 2f64.powi(-32)), 2);
    }
}
