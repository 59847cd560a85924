//! Consistency statistics for estimates against truth: the fraction of
//! normalised errors inside `k` sigma (binomial tolerance) and the mean
//! normalised estimation error squared (NEES, chi-square tolerance).
//!
//! Both checks assume independent samples. In the bench-top set every sample
//! has its own noise draw and the estimator is memoryless (one least-squares
//! solve per sample), so the per-sample errors are independent.
//!
//! Tolerance analysis (normal approximations):
//! - *Coverage.* For one channel over `M` samples the count inside `k` sigma is
//!   Binomial(M, p), `p = erf(k / sqrt 2)` (0.9973 for k = 3), so the fraction
//!   has standard deviation `sqrt(p (1 - p) / M)` (0.00116 for M = 2000). A
//!   bound of `n_std` such deviations fails by chance with probability about
//!   `2 Phi(-n_std)` (6e-7 for 5); the count outside is closer to Poisson(5.4)
//!   than normal for M = 2000, whose upper tail at the 5-std bound (17
//!   outside) is still ~2e-4. Pooling the six channels of a sample gives the
//!   same expectation; since the channels of one sample are correlated, the
//!   pooled fraction's standard deviation is bounded by the single-channel
//!   one (perfect correlation), which is the tolerance used for it.
//! - *NEES.* With Gaussian noise and the true covariance, `e^T P^-1 e` is
//!   chi-square with 6 degrees of freedom: mean 6, variance 12. The mean of
//!   `M` independent values has standard deviation `sqrt(2 dof / M)` (0.077
//!   for M = 2000); its distribution (chi-square with `M dof` degrees, over
//!   `M`) has skewness `sqrt(8 / (M dof))` = 0.026, so the normal
//!   approximation holds well at 5 std.

use nalgebra::{Matrix6, Vector6};

/// `P(|Z| <= k)` for a standard normal `Z`, i.e. `erf(k / sqrt 2)`.
pub fn normal_coverage(k: f64) -> f64 {
    erf(k / std::f64::consts::SQRT_2)
}

/// The error function, to about 1e-15 absolute. Uses the positive-term
/// series `erf x = 2/sqrt(pi) e^(-x^2) sum_n 2^n x^(2n+1) / (2n+1)!!`, with
/// no cancellation; for `|x| >= 6`, `|erf x| = 1` to double precision.
pub fn erf(x: f64) -> f64 {
    if x.is_nan() {
        return f64::NAN;
    }
    let a = x.abs();
    if a >= 6.0 {
        return x.signum();
    }
    let mut term = a;
    let mut sum = a;
    let mut n = 0.0;
    while term > 1e-17 * sum {
        n += 1.0;
        term *= 2.0 * a * a / (2.0 * n + 1.0);
        sum += term;
    }
    let v = 2.0 / std::f64::consts::PI.sqrt() * (-a * a).exp() * sum;
    v.min(1.0).copysign(x)
}

/// Result of a coverage check.
#[derive(Debug, Clone, PartialEq)]
pub struct CoverageCheck {
    /// Number of values with `|z| <= k`.
    pub inside: usize,
    /// Number of values checked.
    pub total: usize,
    /// `inside / total` (NaN when `total` is 0).
    pub fraction: f64,
    /// `erf(k / sqrt 2)`.
    pub expected: f64,
    /// `sqrt(p (1 - p) / total)`.
    pub std: f64,
    /// `n_std * std`.
    pub tol: f64,
    /// `|fraction - expected| <= tol`.
    pub pass: bool,
}

/// Fraction of normalised errors `z` (error / sigma) with `|z| <= k`,
/// compared with `erf(k / sqrt 2)` within `n_std` binomial standard
/// deviations of `z.len()` independent trials.
pub fn coverage_check(z: &[f64], k: f64, n_std: f64) -> CoverageCheck {
    let total = z.len();
    let inside = z.iter().filter(|v| v.abs() <= k).count();
    let expected = normal_coverage(k);
    let fraction = if total == 0 {
        f64::NAN
    } else {
        inside as f64 / total as f64
    };
    let std = (expected * (1.0 - expected) / total as f64).sqrt();
    let tol = n_std * std;
    CoverageCheck {
        inside,
        total,
        fraction,
        expected,
        std,
        tol,
        pass: (fraction - expected).abs() <= tol,
    }
}

/// `e^T P^-1 e`, or `None` when `P` is not positive definite.
pub fn nees(e: &Vector6<f64>, p: &Matrix6<f64>) -> Option<f64> {
    let chol = p.cholesky()?;
    let s = chol.solve(e);
    Some(e.dot(&s))
}

/// Result of a mean-NEES check.
#[derive(Debug, Clone, PartialEq)]
pub struct NeesCheck {
    /// Mean of the NEES values.
    pub mean: f64,
    /// Number of NEES values `M`.
    pub samples: usize,
    /// Degrees of freedom (expected mean).
    pub dof: f64,
    /// `sqrt(2 dof / samples)`.
    pub std: f64,
    /// `n_std * std`.
    pub tol: f64,
    /// `|mean - dof| <= tol`.
    pub pass: bool,
}

/// Mean of NEES values against the chi-square mean `dof`, within `n_std`
/// standard deviations `sqrt(2 dof / M)`.
pub fn mean_nees_check(values: &[f64], dof: usize, n_std: f64) -> NeesCheck {
    let m = values.len();
    let mean = values.iter().sum::<f64>() / m as f64;
    let dof = dof as f64;
    let std = (2.0 * dof / m as f64).sqrt();
    let tol = n_std * std;
    NeesCheck {
        mean,
        samples: m,
        dof,
        std,
        tol,
        pass: (mean - dof).abs() <= tol,
    }
}

/// The paper's percentage error `|a - b| / |b| * 100` of `a` against the
/// reference `b`.
pub fn percent_error(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs() * 100.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sensor::std_normal;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn erf_values() {
        // Reference values (Abramowitz & Stegun table 7.1, more digits from
        // the closed forms): erf(1) = 0.8427007929497149,
        // P(|Z| <= 3) = 0.9973002039367398.
        assert!((erf(1.0) - 0.842_700_792_949_714_9).abs() < 1e-15);
        assert!((normal_coverage(3.0) - 0.997_300_203_936_739_8).abs() < 1e-15);
        assert!((normal_coverage(1.0) - 0.682_689_492_137_085_9).abs() < 1e-15);
        assert_eq!(erf(0.0), 0.0);
        assert!((erf(-0.5) + 0.520_499_877_813_046_5).abs() < 1e-15);
        assert_eq!(erf(7.0), 1.0);
    }

    #[test]
    fn checks_pass_on_gaussian_and_fail_on_inflated() {
        // 12000 standard normal draws pass both checks at 5 std; the same
        // draws scaled by 1.2 (a 20% overconfident P) fail both: coverage
        // drops to P(|Z| <= 2.5) = 0.9876 (tolerance 0.0024) and NEES rises
        // to 6 * 1.44 = 8.6 (tolerance 0.16).
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let z: Vec<f64> = (0..12_000).map(|_| std_normal(&mut rng)).collect();
        assert!(coverage_check(&z, 3.0, 5.0).pass);
        let zs: Vec<f64> = z.iter().map(|v| v * 1.2).collect();
        assert!(!coverage_check(&zs, 3.0, 5.0).pass);
        let p = Matrix6::identity();
        let nees_of = |z: &[f64]| -> Vec<f64> {
            z.chunks(6)
                .map(|c| nees(&Vector6::from_column_slice(c), &p).expect("pd"))
                .collect()
        };
        assert!(mean_nees_check(&nees_of(&z), 6, 5.0).pass);
        assert!(!mean_nees_check(&nees_of(&zs), 6, 5.0).pass);
        assert_eq!(nees(&Vector6::zeros(), &(-p)), None);
    }

    #[test]
    fn percent() {
        assert!((percent_error(1.01, 1.0) - 1.0).abs() < 1e-12);
    }
}
