//! The driver's precision tests, in float64 on the processor side: how
//! far an estimate is from the least-squares solution in standard
//! deviations ([`error_in_sigmas`]), the covariance's residual and bound
//! ([`covariance_residual`]), and the core's covariance refined against
//! float64's normal matrix (Newton-Schulz, `refine_covariance`). The
//! [`crate::driver::Estimator`] uses them after each core run
//! (docs/numerics.md, "Refinement on the core" and "The covariance").

use nalgebra::{Matrix6, Vector6};

use crate::sensor::Problem;

/// How far `x` is from the least-squares solution of `p`, in standard
/// deviations: `sqrt(g^T P g)` with `g = H^T W (y - H x)` in f64 and `P`
/// the core's covariance. With `x_ls` the solution, `x - x_ls = -A^-1 g`,
/// and Cauchy-Schwarz in the `A^-1` inner product gives `|x_j - x_ls,j| <=
/// sqrt(P_jj) sqrt(g^T A^-1 g)` on every channel j: this is the bound, with
/// the core's P for A^-1 (binary32, relative error about kappa 2^-24). It
/// counts every source of error at once: the inputs' Q1.31 rounding, the
/// core's arithmetic, x's binary32 rounding.
pub fn error_in_sigmas(p: &Problem, x: &Vector6<f64>, pm: &Matrix6<f64>) -> f64 {
    let r = &p.y - &p.h * nalgebra::DVector::from_column_slice(x.as_slice());
    let g = p.h.transpose() * (&p.w * r);
    let g = Vector6::from_column_slice(g.as_slice());
    let q = (g.transpose() * pm * g)[(0, 0)];
    // NaN (a non-finite P or x) and a negative form (P not positive
    // definite) give no bound: NaN, which no test takes as precise
    if q >= 0.0 {
        q.sqrt()
    } else {
        f64::NAN
    }
}

/// `rho = |I - A P|_F`, with `A = H^T W H` of `p` formed in f64, when it
/// is below 1 (`None` when not, or not finite). Then, since `P - A^-1 =
/// A^-1 (A P - I)` and `|A^-1|_2 <= |P|_2 / (1 - rho)`, `|P - A^-1|_2 <=
/// rho / (1 - rho) |P|_2` (the Frobenius norm bounds the spectral one).
pub fn covariance_residual(p: &Problem, pm: &Matrix6<f64>) -> Option<f64> {
    residual_norm(&normal_matrix(p), pm)
}

/// `Estimate::p_bound` of `pm` for `p`: `rho / (1 - rho)` with rho of
/// [`covariance_residual`], infinite when P is not contractive.
pub(crate) fn covariance_bound(p: &Problem, pm: &Matrix6<f64>) -> f64 {
    covariance_residual(p, pm).map_or(f64::INFINITY, |r| r / (1.0 - r))
}

/// `A = H^T W H` of `p` in f64, symmetrised.
fn normal_matrix(p: &Problem) -> Matrix6<f64> {
    let a = p.h.transpose() * &p.w * &p.h;
    Matrix6::from_fn(|i, j| 0.5 * (a[(i, j)] + a[(j, i)]))
}

/// `|I - A P|_F` when below 1 (see [`covariance_residual`]).
fn residual_norm(a: &Matrix6<f64>, pm: &Matrix6<f64>) -> Option<f64> {
    let rho = (Matrix6::identity() - a * pm).norm();
    (rho < 1.0).then_some(rho)
}

/// The core's covariance `p_core` (register units) refined against the
/// scaled problem `e`'s `A = H^T W H` in f64 by Newton-Schulz steps
/// `P <- P + P (I - A P)`, each of which squares `I - A P`, until that is
/// below 1e-12 or stops shrinking (at most 8 steps). A core P that is not
/// contractive (`|I - A P|_F >= 1`: binary32's inverse of an A with
/// kappa 2^-24 near 1) is replaced by the float64 Cholesky inverse of the
/// same A first. Returns P and `rho = |I - A P|_F` (infinite when neither
/// is contractive, or A is not positive definite in f64: then P is the
/// core's, unrefined).
pub(crate) fn refine_covariance(e: &Problem, p_core: &Matrix6<f64>) -> (Matrix6<f64>, f64) {
    let a = normal_matrix(e);
    let (mut pm, mut rho) = match residual_norm(&a, p_core) {
        Some(r) => (*p_core, r),
        None => {
            let Some(inv) = a.cholesky().map(|c| c.inverse()) else {
                return (*p_core, f64::INFINITY);
            };
            let inv = Matrix6::from_fn(|i, j| 0.5 * (inv[(i, j)] + inv[(j, i)]));
            match residual_norm(&a, &inv) {
                Some(r) => (inv, r),
                None => return (*p_core, f64::INFINITY),
            }
        }
    };
    for _ in 0..8 {
        if rho < 1e-12 {
            break;
        }
        let next = pm + pm * (Matrix6::identity() - a * pm);
        let next = Matrix6::from_fn(|i, j| 0.5 * (next[(i, j)] + next[(j, i)]));
        match residual_norm(&a, &next) {
            Some(r) if r < rho => {
                pm = next;
                rho = r;
            }
            _ => break,
        }
    }
    (pm, rho)
}
