//! The double-precision weighted least-squares reference ("golden model").
//!
//! This module owns the f64 solution of `x = (H^T W H)^-1 H^T W y` and its
//! covariance `P = (H^T W H)^-1`. [`solve`] uses a Cholesky factorisation of
//! `A = H^T W H`; [`solve_qr`] solves the whitened problem `sqrt(W) H x =
//! sqrt(W) y` with Householder QR, which never forms `A`. [`solve`] runs both
//! and refuses to answer when they disagree by more than the rounding-error
//! bound [`agreement_tolerance`], so it never returns a silent garbage answer.
//!
//! `sqrt(W)` is `diag(sqrt(w_ii))` for a diagonal `W` and `L^T` for a full
//! one, where `W = L L^T` (Cholesky); in both cases `A = Ht^T Ht` with
//! `Ht = sqrt(W) H`.
//!
//! Condition numbers come from the singular values of `Ht`:
//! `cond(A) = (s_max / s_min)^2`, which is accurate even when `A` is too
//! ill-conditioned to factor. The *equilibrated* condition number is that of
//! `D^-1/2 A D^-1/2`, `D = diag(A)` (unit-norm columns of `Ht`); it does not
//! depend on the units of the six states, and it is the one that governs the
//! accuracy of a Cholesky solve (van der Sluis); it is reported, but it is
//! not a rank test: a column that is pure rounding noise (e.g. a moment
//! `rho x r` that cancels to 1e-17) is scaled up to unit norm and looks
//! well conditioned. Problems are rejected as rank deficient when the *raw*
//! condition number exceeds [`MAX_COND`] (states in SI units: m/s, rad/s,
//! lever arms in m), or the equilibrated one does.

use crate::sensor::{ModelError, Problem};
use nalgebra::{DMatrix, DVector, Matrix6, Vector6};

/// Largest accepted condition number of `H^T W H` (raw and equilibrated). In f64 an
/// exactly rank-deficient `H` gives a computed `s_min / s_max` of order
/// `eps = 2.2e-16`, i.e. `cond(A) >= ~1e31`; the computed `A` itself has
/// eigenvalue errors of `~N eps |A|`, so its condition number cannot be
/// trusted past `~1e15`. 1e14 keeps an order of magnitude of margin on both.
pub const MAX_COND: f64 = 1e14;

/// Errors of the reference solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RefError {
    /// The problem fails [`Problem::validate`]; the model error.
    #[error("invalid problem: {0}")]
    Invalid(#[from] ModelError),
    /// A full (non-diagonal) `W` has no Cholesky factor, so it cannot be
    /// whitened.
    #[error("the weight matrix is not positive definite")]
    WeightNotPositiveDefinite,
    /// The raw or equilibrated condition number of `H^T W H` is above
    /// [`MAX_COND`] (or NaN), or QR of the whitened `H` is singular.
    #[error(
        "H^T W H is rank deficient or too ill-conditioned: cond = {cond:e} (equilibrated \
         {cond_equilibrated:e}), limit {MAX_COND:e}; numerical rank {rank} of 6"
    )]
    RankDeficient {
        /// `cond_2(H^T W H)` (raw units); `inf` when QR failed.
        cond: f64,
        /// Condition number after Jacobi equilibration; `inf` when QR failed.
        cond_equilibrated: f64,
        /// Numerical rank of `sqrt(W) H`, at most 5.
        rank: usize,
    },
    /// The Cholesky factorisation of `H^T W H` failed in f64.
    #[error("the Cholesky factorisation of H^T W H failed (not positive definite in f64)")]
    CholeskyFailed,
    /// The solution, `P` or the singular values of `sqrt(W) H` are not finite.
    #[error("the solution is not finite")]
    NonFiniteResult,
    /// The Cholesky and QR solutions differ by more than
    /// [`agreement_tolerance`].
    #[error("Cholesky and QR solutions differ by {diff:e}, more than the rounding bound {tol:e}")]
    CrossCheckFailed {
        /// `|x_chol - x_qr|_2`.
        diff: f64,
        /// The bound from [`agreement_tolerance`].
        tol: f64,
    },
}

/// Condition numbers of `H^T W H`.
#[derive(Debug, Clone, PartialEq)]
pub struct Condition {
    /// `cond_2(H^T W H)`; `inf` when `H` has a zero singular value.
    pub raw: f64,
    /// `cond_2(D^-1/2 A D^-1/2)`, `D = diag(A)`; `inf` for a zero column.
    pub equilibrated: f64,
    /// Singular values of `sqrt(W) H`, descending.
    pub singular_values: Vector6<f64>,
    /// Number of singular values above `s_max * 1e-7` (i.e. of eigenvalues of
    /// `A` above `lambda_max / MAX_COND`).
    pub rank: usize,
}

/// The reference solution of one problem.
#[derive(Debug, Clone, PartialEq)]
pub struct RefSolution {
    /// `[vx, vy, vz, wx, wy, wz]`.
    pub x: Vector6<f64>,
    /// `(H^T W H)^-1`.
    pub p: Matrix6<f64>,
    /// `cond_2(H^T W H)` (raw units).
    pub cond: f64,
    /// Condition number after Jacobi equilibration.
    pub cond_equilibrated: f64,
    /// Weighted residual `(y - H x)^T W (y - H x)`.
    pub chi2: f64,
}

impl RefSolution {
    /// Standard deviations `sqrt(diag(P))`.
    pub fn sigma(&self) -> Vector6<f64> {
        Vector6::from_iterator((0..6).map(|i| self.p[(i, i)].sqrt()))
    }
}

/// The whitened problem `(sqrt(W) H, sqrt(W) y)`.
pub fn whiten(p: &Problem) -> Result<(DMatrix<f64>, DVector<f64>), RefError> {
    p.validate()?;
    if p.is_diagonal() {
        let n = p.n();
        let mut ht = p.h.clone();
        let mut yt = p.y.clone();
        for i in 0..n {
            let s = p.w[(i, i)].sqrt();
            for j in 0..6 {
                ht[(i, j)] *= s;
            }
            yt[i] *= s;
        }
        Ok((ht, yt))
    } else {
        let chol =
            p.w.clone()
                .cholesky()
                .ok_or(RefError::WeightNotPositiveDefinite)?;
        let lt = chol.l().transpose();
        Ok((&lt * &p.h, &lt * &p.y))
    }
}

fn sorted_singular_values(m: DMatrix<f64>) -> Result<Vector6<f64>, RefError> {
    let sv = m.svd(false, false).singular_values;
    let mut s: Vec<f64> = sv.iter().copied().collect();
    if s.len() != 6 || s.iter().any(|v| !v.is_finite()) {
        return Err(RefError::NonFiniteResult);
    }
    s.sort_by(|a, b| b.total_cmp(a));
    Ok(Vector6::from_column_slice(&s))
}

fn cond_from(s: &Vector6<f64>) -> f64 {
    if s[5] <= 0.0 {
        f64::INFINITY
    } else {
        let r = s[0] / s[5];
        r * r
    }
}

/// The equilibrated condition number from the whitened H: that of `Ht`
/// with unit-norm columns (infinite for a zero column).
fn equilibrated_whitened(ht: &DMatrix<f64>) -> Result<f64, RefError> {
    let mut scaled = ht.clone();
    for j in 0..6 {
        let norm = scaled.column(j).norm();
        if norm > 0.0 {
            scaled.column_mut(j).scale_mut(1.0 / norm);
        } else {
            return Ok(f64::INFINITY);
        }
    }
    Ok(cond_from(&sorted_singular_values(scaled)?))
}

fn condition_whitened(ht: &DMatrix<f64>) -> Result<Condition, RefError> {
    condition_from(ht, equilibrated_whitened(ht)?)
}

/// [`Condition`] of `Ht` whose equilibrated number is known: the raw
/// number and the rank from `Ht`'s own singular values.
fn condition_from(ht: &DMatrix<f64>, equilibrated: f64) -> Result<Condition, RefError> {
    let singular_values = sorted_singular_values(ht.clone())?;
    let raw = cond_from(&singular_values);
    let cut = singular_values[0] * MAX_COND.sqrt().recip();
    let rank = singular_values.iter().filter(|&&v| v > cut).count();
    Ok(Condition {
        raw,
        equilibrated,
        singular_values,
        rank,
    })
}

/// Condition numbers of `H^T W H` (raw and equilibrated) from the singular
/// values of `sqrt(W) H`. Does not fail for rank-deficient problems (it
/// returns a huge or infinite condition number); fails for invalid input.
pub fn condition(p: &Problem) -> Result<Condition, RefError> {
    let (ht, _) = whiten(p)?;
    condition_whitened(&ht)
}

/// [`condition`], when its equilibrated number is at most `max_equilibrated`
/// (`None` otherwise, NaN included), the same values bit for bit; the raw
/// number's decomposition is made only then. For a generator's rejection
/// test on the equilibrated number.
pub fn condition_within(p: &Problem, max_equilibrated: f64) -> Result<Option<Condition>, RefError> {
    let (ht, _) = whiten(p)?;
    let equilibrated = equilibrated_whitened(&ht)?;
    if equilibrated.is_nan() || equilibrated > max_equilibrated {
        return Ok(None);
    }
    condition_from(&ht, equilibrated).map(Some)
}

/// `(A, b) = (H^T W H, H^T W y)`, formed from the whitened problem and
/// symmetrised.
pub fn normal_equations(p: &Problem) -> Result<(Matrix6<f64>, Vector6<f64>), RefError> {
    let (ht, yt) = whiten(p)?;
    Ok(normal_from_whitened(&ht, &yt))
}

fn normal_from_whitened(ht: &DMatrix<f64>, yt: &DVector<f64>) -> (Matrix6<f64>, Vector6<f64>) {
    let a = ht.transpose() * ht;
    let b = ht.transpose() * yt;
    let a = Matrix6::from_fn(|i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    (a, Vector6::from_column_slice(b.as_slice()))
}

fn check_rank(c: &Condition) -> Result<(), RefError> {
    // Written so that NaN is rejected too.
    let ok = c.raw <= MAX_COND && c.equilibrated <= MAX_COND;
    if !ok {
        return Err(RefError::RankDeficient {
            cond: c.raw,
            cond_equilibrated: c.equilibrated,
            rank: c.rank.min(5),
        });
    }
    Ok(())
}

/// Rounding-error bound on `|x_chol - x_qr|_2` for a problem with `n` rows.
///
/// Forming `A = Ht^T Ht` and `b = Ht^T yt` and factoring `A` are backward
/// stable: `(A + dA) x = b + db` with `|dA| <~ n eps |A|`, `|db| <~ n eps
/// |Ht| |yt|`. Hence `|dx| <~ |A^-1| (|dA| |x| + |db|) = n eps cond(A)
/// (|x| + |yt| / s_max)`. QR of `Ht` has an error of the same order or
/// smaller (`cond(Ht) + cond(Ht)^2 |r| / (|Ht| |x|)`). The factor 64 covers
/// the norm-equivalence constants (`sqrt(6)`, `sqrt(n)`) and both solvers'
/// errors; the bound is used with the raw condition number, which is never
/// below the one that governs the errors by more than a factor 6.
pub fn agreement_tolerance(n: usize, cond: f64, x_norm: f64, yt_norm: f64, s_max: f64) -> f64 {
    64.0 * n as f64 * f64::EPSILON * cond * (x_norm + yt_norm / s_max)
}

/// Solve with QR of the whitened problem. Rejects rank-deficient problems
/// with the same rule as [`solve`].
pub fn solve_qr(p: &Problem) -> Result<Vector6<f64>, RefError> {
    let (ht, yt) = whiten(p)?;
    let c = condition_whitened(&ht)?;
    check_rank(&c)?;
    qr_whitened(ht, &yt)
}

fn qr_whitened(ht: DMatrix<f64>, yt: &DVector<f64>) -> Result<Vector6<f64>, RefError> {
    let qr = ht.qr();
    let q = qr.q();
    let r = qr.r();
    let qty = q.transpose() * yt;
    let x = r
        .solve_upper_triangular(&qty)
        .ok_or(RefError::RankDeficient {
            cond: f64::INFINITY,
            cond_equilibrated: f64::INFINITY,
            rank: 5,
        })?;
    if x.iter().any(|v| !v.is_finite()) {
        return Err(RefError::NonFiniteResult);
    }
    Ok(Vector6::from_column_slice(x.as_slice()))
}

/// Solve via Cholesky of `H^T W H`, cross-checked against [`solve_qr`].
///
/// Fails with [`RefError::Invalid`] for malformed or non-finite input,
/// [`RefError::RankDeficient`] when the raw or equilibrated condition number
/// is above [`MAX_COND`], [`RefError::CholeskyFailed`] when `A` is not positive
/// definite in f64, and [`RefError::CrossCheckFailed`] when the two solvers
/// disagree beyond [`agreement_tolerance`].
pub fn solve(p: &Problem) -> Result<RefSolution, RefError> {
    let (ht, yt) = whiten(p)?;
    let c = condition_whitened(&ht)?;
    check_rank(&c)?;
    let (a, b) = normal_from_whitened(&ht, &yt);
    let chol = a.cholesky().ok_or(RefError::CholeskyFailed)?;
    let x = chol.solve(&b);
    let pm = chol.inverse();
    let pm = Matrix6::from_fn(|i, j| 0.5 * (pm[(i, j)] + pm[(j, i)]));
    if x.iter().chain(pm.iter()).any(|v| !v.is_finite()) {
        return Err(RefError::NonFiniteResult);
    }
    let x_qr = qr_whitened(ht.clone(), &yt)?;
    let diff = (x - x_qr).norm();
    let tol = agreement_tolerance(p.n(), c.raw, x.norm(), yt.norm(), c.singular_values[0]);
    if diff.is_nan() || diff > tol {
        return Err(RefError::CrossCheckFailed { diff, tol });
    }
    let xd = DVector::from_column_slice(x.as_slice());
    let r = &yt - &ht * xd;
    Ok(RefSolution {
        x,
        p: pm,
        cond: c.raw,
        cond_equilibrated: c.equilibrated,
        chi2: r.norm_squared(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensor::h_row;
    use nalgebra::Vector3;

    fn geometry_problem(offset: f64) -> Problem {
        geometry_problem_dz(offset, 0.02)
    }

    fn geometry_problem_dz(offset: f64, dz: f64) -> Problem {
        // Six beams in a pinwheel: mounts on a ring of radius `offset`, beams
        // rotated 30 deg from radial; y from a known x, sigma 1e-3.
        let x = [0.1, -0.2, 0.05, 0.3, -0.1, 0.2];
        let mut rows = Vec::new();
        let mut y = Vec::new();
        for i in 0..6 {
            let a = i as f64 * std::f64::consts::PI / 3.0;
            let b = a + 0.5;
            let r = Vector3::new(b.cos(), b.sin(), 0.3 + 0.05 * i as f64).normalize();
            let mount = Vector3::new(offset * a.cos(), offset * a.sin(), dz * i as f64);
            let rc = Vector3::new(0.0, 0.0, 1.0);
            let rho = mount + r * 1.5 - rc;
            let row = h_row(&r, &rho);
            y.push(row.iter().zip(x.iter()).map(|(p, q)| p * q).sum());
            rows.push(row);
        }
        Problem::from_rows(&rows, &y, &[1e-3; 6]).expect("valid")
    }

    #[test]
    fn recovers_exact_solution() {
        let p = geometry_problem(0.2);
        let s = solve(&p).expect("solvable");
        let x = Vector6::new(0.1, -0.2, 0.05, 0.3, -0.1, 0.2);
        // Noise-free, square system: error ~ cond(A) eps |x| with cond ~1e4.
        assert!((s.x - x).norm() < 1e-10, "{}", s.x - x);
        assert!(s.cond >= s.cond_equilibrated / 6.0);
        assert!(s.chi2 < 1e-12);
        // P A = I.
        let (a, _) = normal_equations(&p).expect("valid");
        // |P A - I| <~ n eps cond(A) (Cholesky inverse), with margin 64.
        let bound = 64.0 * 6.0 * f64::EPSILON * s.cond;
        assert!(
            (s.p * a - Matrix6::identity()).amax() < bound,
            "bound {bound}"
        );
        let xq = solve_qr(&p).expect("solvable");
        assert!((xq - s.x).norm() < 1e-10);
    }

    #[test]
    fn concurrent_beams_are_rank_three() {
        // All beams from one point: rho_i x r_i = (mount - r_c) x r_i is a
        // linear function of r_i, so H has rank 3.
        let p = geometry_problem_dz(0.0, 0.0);
        let c = condition(&p).expect("valid");
        let e = solve(&p).unwrap_err();
        assert!(matches!(e, RefError::RankDeficient { .. }), "{e}");
        assert!(c.raw > 1e28, "{}", c.raw);
        // The computed rank counts s_i > 1e-7 s_max; the three true zeros
        // come out at ~1e-16 s_max.
        assert_eq!(c.rank, 3);
        assert!(matches!(solve_qr(&p), Err(RefError::RankDeficient { .. })));
    }

    #[test]
    fn beams_meeting_one_axis_are_rank_five() {
        // Mounts on the z axis at different heights: every beam meets the z
        // axis, which is also the axis through r_c, so a rotation about it
        // moves no beam's hit point along the beam: w_z is unobservable. The
        // w_z column is rounding noise (~1e-17), which equilibration would
        // scale up to look well conditioned; the raw test catches it.
        let p = geometry_problem_dz(0.0, 0.02);
        let c = condition(&p).expect("valid");
        assert_eq!(c.rank, 5);
        assert!(c.raw > 1e28, "{}", c.raw);
        assert!(matches!(
            solve(&p),
            Err(RefError::RankDeficient { rank: 5, .. })
        ));
    }

    #[test]
    fn rejects_non_finite_and_bad_weights() {
        let mut p = geometry_problem(0.2);
        p.y[3] = f64::NAN;
        assert!(matches!(
            solve(&p),
            Err(RefError::Invalid(ModelError::NonFinite { .. }))
        ));
        let mut p = geometry_problem(0.2);
        p.h[(2, 4)] = f64::INFINITY;
        assert!(matches!(solve(&p), Err(RefError::Invalid(_))));
        let mut p = geometry_problem(0.2);
        p.w[(0, 1)] = 1e7;
        p.w[(1, 0)] = 1e7;
        assert_eq!(solve(&p), Err(RefError::WeightNotPositiveDefinite));
        let mut p = geometry_problem(0.2);
        p.w[(0, 1)] = 1.0;
        assert!(matches!(
            solve(&p),
            Err(RefError::Invalid(ModelError::WeightNotSymmetric { .. }))
        ));
        let mut p = geometry_problem(0.2);
        p.h = p.h.columns(0, 5).into_owned();
        assert!(matches!(
            solve(&p),
            Err(RefError::Invalid(ModelError::DimensionMismatch { .. }))
        ));
    }

    #[test]
    fn zero_column_is_rank_deficient() {
        let mut p = geometry_problem(0.2);
        p.h.column_mut(4).fill(0.0);
        let c = condition(&p).expect("valid");
        assert!(c.raw.is_infinite() || c.raw > 1e30);
        assert!(c.equilibrated.is_infinite());
        assert!(matches!(solve(&p), Err(RefError::RankDeficient { .. })));
    }

    #[test]
    fn full_weight_matches_equivalent_diagonal() {
        // The full-W (Cholesky whitening) path with a 1e-9 correlation must
        // agree with the diagonal path: noise-free y gives the same x under
        // any weighting, and P moves by O(1e-9).
        let p = geometry_problem(0.2);
        let s0 = solve(&p).expect("solvable");
        let mut q = p.clone();
        q.w[(0, 1)] = 1e-9 * q.w[(0, 0)];
        q.w[(1, 0)] = q.w[(0, 1)];
        assert!(!q.is_diagonal());
        let s1 = solve(&q).expect("solvable");
        // Noise-free y: every consistent weighting returns the same x.
        assert!((s1.x - s0.x).norm() < 1e-10);
        assert!((s1.p - s0.p).amax() < 1e-6 * s0.p.amax());
    }
    #[test]
    fn full_weight_equals_whitened_identity_problem() {
        // With W = Sigma^-1 and Sigma = L L^T, the weighted problem equals
        // the unweighted one in (L^-1 H, L^-1 y): same x and P. Both paths
        // are backward stable; for this cond ~1e4 problem they agree to
        // ~1e-12 relative (bound 1e-9).
        let base = geometry_problem(0.2);
        let n = base.n();
        // A correlated, well-conditioned Sigma (m/s)^2.
        let g = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 5) as f64 * 1e-4);
        let sigma = &g * g.transpose() + DMatrix::identity(n, n) * 1e-6;
        let chol = sigma.clone().cholesky().expect("spd");
        let mut y = base.y.clone();
        y[0] += 2e-3;
        y[3] -= 1e-3;
        let full = Problem {
            h: base.h.clone(),
            y: y.clone(),
            w: chol.inverse(),
        };
        let full = Problem {
            w: (&full.w + full.w.transpose()) * 0.5,
            ..full
        };
        let l = chol.l();
        let hw = l.solve_lower_triangular(&base.h).expect("invertible");
        let yw = l.solve_lower_triangular(&y).expect("invertible");
        let white = Problem {
            h: hw,
            y: yw,
            w: DMatrix::identity(n, n),
        };
        let a = solve(&full).expect("solvable");
        let b = solve(&white).expect("solvable");
        assert!((a.x - b.x).norm() < 1e-9 * b.x.norm(), "{} vs {}", a.x, b.x);
        assert!((a.p - b.p).amax() < 1e-9 * b.p.amax());
        assert!((a.chi2 - b.chi2).abs() < 1e-9 * b.chi2.max(1.0));
        assert!((a.cond / b.cond - 1.0).abs() < 1e-6);
    }
}
