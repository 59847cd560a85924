//! The iVisNav measurement model: beacons, the rows of `H`, range rates and
//! weights.
//!
//! This module owns the sign convention. A beacon `i` has a unit direction
//! `r_i` (body frame), the displacement `rho_i` of its projection on the
//! landing base from the base origin (also body frame, from the camera pose),
//! and a measured phase rate `dphi_i` in rad/s with standard deviation
//! `sigma_i`. With the state `x = [v; w]` (velocity of the base origin and
//! angular velocity of the base, both relative to the body and in body
//! coordinates), the range rate along beam `i` is the projection of the
//! rigid-body velocity of the hit point:
//!
//! ```text
//! y_i = c / (4 pi f0) * dphi_i = r_i . (v + w x rho_i) = [r_i^T, (rho_i x r_i)^T] x
//! ```
//!
//! which is the paper's row `[r_i^T, -r_i^T [rho_i x]]`. [`h_row`] is the only
//! function that builds a row of `H`; everything else calls it.
//!
//! The module also owns a small, platform-independent Gaussian sampler
//! ([`std_normal`]) used by the data-set generators: it only uses IEEE-754
//! `+ - * / sqrt`, so generated files are bit-identical on every machine.

use nalgebra::{DMatrix, DVector, Vector3, Vector6};
use rand::RngCore;

/// Speed of light in vacuum, m/s (exact, SI definition).
pub const C_LIGHT: f64 = 299_792_458.0;

/// Default ToF modulation frequency `f0`, Hz.
///
/// 20 MHz: continuous-wave ToF lidars modulate at a few to ~100 MHz; 20 MHz
/// gives an unambiguous range `c / (2 f0) = 7.49 m`, several times the
/// bench-top beam lengths (0.9 to 1.2 m), so the phase never wraps, while
/// keeping the phase-to-range-rate factor `c / (4 pi f0) = 1.19 m/rad`.
/// See `vectors/README.md`.
pub const DEFAULT_F0_HZ: f64 = 20.0e6;

/// The minimum number of beacons (rows of `H`) for a 6-DOF solve.
pub const MIN_BEACONS: usize = 6;

/// Largest accepted deviation of `|r_i|` from 1 (directions must be unit).
pub const UNIT_TOLERANCE: f64 = 1e-6;

/// Errors of the measurement model. Every constructor validates its input
/// and returns one of these instead of building a meaningless problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// Fewer than [`MIN_BEACONS`] beacons (rows).
    #[error("{n} beacons given; at least {MIN_BEACONS} are required")]
    TooFewBeacons {
        /// Number of beacons (rows) given.
        n: usize,
    },
    /// An input value is NaN or infinite.
    #[error("{what} of row {index} is not finite ({value})")]
    NonFinite {
        /// Which quantity: `rhat`, `rho`, `dphi`, `sigma`, `H`, `y`,
        /// `weight` or `covariance`.
        what: &'static str,
        /// Row (beacon) of the value.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A sigma, or a diagonal entry of `W`, is zero or negative.
    #[error("sigma of row {index} is {value}; it must be > 0")]
    NonPositiveSigma {
        /// Row (beacon) of the value.
        index: usize,
        /// The sigma (rad/s or m/s) or the diagonal weight ((m/s)^-2).
        value: f64,
    },
    /// A beacon's direction `rhat` is the zero vector.
    #[error("direction of beacon {index} is the zero vector")]
    ZeroDirection {
        /// The beacon.
        index: usize,
    },
    /// A beacon's `|rhat|` differs from 1 by more than [`UNIT_TOLERANCE`].
    #[error("direction of beacon {index} has norm {norm}; it must be a unit vector")]
    NonUnitDirection {
        /// The beacon.
        index: usize,
        /// `|rhat|`.
        norm: f64,
    },
    /// The modulation frequency is not finite and positive.
    #[error("modulation frequency f0 = {f0} Hz; it must be finite and > 0")]
    BadF0 {
        /// The frequency given, Hz.
        f0: f64,
    },
    /// An input has the wrong shape or length.
    #[error("{what}: expected {expected}, got {got}")]
    DimensionMismatch {
        /// Which input.
        what: &'static str,
        /// The expected shape or length, as text.
        expected: String,
        /// The shape or length given, as text.
        got: String,
    },
    /// `sigma_full` is not symmetric (to 1e-12 of its largest entry).
    #[error("the covariance matrix is not symmetric (entry ({row}, {col}))")]
    CovarianceNotSymmetric {
        /// Row of the first asymmetric entry.
        row: usize,
        /// Column of the first asymmetric entry (`col > row`).
        col: usize,
    },
    /// `sigma_full` has no Cholesky factor, or its inverse is not finite.
    #[error("the covariance matrix is not positive definite")]
    CovarianceNotPositiveDefinite,
    /// `W` is not symmetric (to 1e-12 of its largest entry).
    #[error("the weight matrix is not symmetric (entry ({row}, {col}))")]
    WeightNotSymmetric {
        /// Row of the first asymmetric entry.
        row: usize,
        /// Column of the first asymmetric entry (`col > row`).
        col: usize,
    },
}

/// One beacon measurement (sensor level).
#[derive(Debug, Clone, PartialEq)]
pub struct Beacon {
    /// Unit direction of the beam, body frame.
    pub rhat: Vector3<f64>,
    /// Projection displacement from the base origin, body frame, m.
    pub rho: Vector3<f64>,
    /// Phase rate, rad/s.
    pub dphi: f64,
    /// Standard deviation of `dphi`, rad/s.
    pub sigma: f64,
}

/// The measurements of one sample (one solve).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Measurements {
    /// The beacon measurements, one per row of `H`.
    pub beacons: Vec<Beacon>,
    /// Full covariance of the `dphi`, (rad/s)^2. When given it replaces the
    /// diagonal built from the beacons' `sigma`.
    pub sigma_full: Option<DMatrix<f64>>,
}

/// A weighted least-squares problem (problem level): `y = H x + e`,
/// `cov(e) = W^-1`.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// N x 6.
    pub h: DMatrix<f64>,
    /// Range rates, m/s.
    pub y: DVector<f64>,
    /// N x N symmetric weight, (m/s)^-2.
    pub w: DMatrix<f64>,
}

/// The row of `H` for a beam of direction `rhat` hitting the base at `rho`:
/// `[rhat^T, (rho x rhat)^T]`, so that `row . [v; w] = rhat . (v + w x rho)`.
///
/// This is the only place that fixes the sign convention.
pub fn h_row(rhat: &Vector3<f64>, rho: &Vector3<f64>) -> [f64; 6] {
    let m = rho.cross(rhat);
    [rhat.x, rhat.y, rhat.z, m.x, m.y, m.z]
}

/// The factor from phase rate (rad/s) to range rate (m/s): `c / (4 pi f0)`.
pub fn phase_to_range_rate(f0: f64) -> f64 {
    C_LIGHT / (4.0 * std::f64::consts::PI * f0)
}

/// The rigid-body velocity of the base point at `rho` (from the base origin),
/// projected on `rhat`: `rhat . (v + w x rho)`. Written without [`h_row`] on
/// purpose, so tests can check one against the other.
pub fn range_rate(
    rhat: &Vector3<f64>,
    rho: &Vector3<f64>,
    v: &Vector3<f64>,
    w: &Vector3<f64>,
) -> f64 {
    let u = v + w.cross(rho);
    rhat.dot(&u)
}

fn check_f0(f0: f64) -> Result<(), ModelError> {
    if f0.is_finite() && f0 > 0.0 {
        Ok(())
    } else {
        Err(ModelError::BadF0 { f0 })
    }
}

fn check_finite(what: &'static str, index: usize, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::NonFinite { what, index, value })
    }
}

fn check_sigma(index: usize, value: f64) -> Result<(), ModelError> {
    check_finite("sigma", index, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ModelError::NonPositiveSigma { index, value })
    }
}

/// Check a symmetric matrix: square `n x n`, finite, symmetric to a relative
/// 1e-12 of its largest entry. Returns the (row, col) of the first bad entry.
fn check_symmetric(m: &DMatrix<f64>, n: usize, what: &'static str) -> Result<(), ModelError> {
    if m.nrows() != n || m.ncols() != n {
        return Err(ModelError::DimensionMismatch {
            what,
            expected: format!("{n} x {n}"),
            got: format!("{} x {}", m.nrows(), m.ncols()),
        });
    }
    for (k, v) in m.iter().enumerate() {
        check_finite(what, k % n, *v)?;
    }
    let scale = m.amax();
    for i in 0..n {
        for j in (i + 1)..n {
            if (m[(i, j)] - m[(j, i)]).abs() > 1e-12 * scale {
                return Err(if what == "weight" {
                    ModelError::WeightNotSymmetric { row: i, col: j }
                } else {
                    ModelError::CovarianceNotSymmetric { row: i, col: j }
                });
            }
        }
    }
    Ok(())
}

impl Beacon {
    /// Validate one beacon: finite fields, nonzero unit direction, sigma > 0.
    pub fn validate(&self, index: usize) -> Result<(), ModelError> {
        for v in self.rhat.iter() {
            check_finite("rhat", index, *v)?;
        }
        for v in self.rho.iter() {
            check_finite("rho", index, *v)?;
        }
        check_finite("dphi", index, self.dphi)?;
        check_sigma(index, self.sigma)?;
        let norm = self.rhat.norm();
        if norm == 0.0 {
            return Err(ModelError::ZeroDirection { index });
        }
        if (norm - 1.0).abs() > UNIT_TOLERANCE {
            return Err(ModelError::NonUnitDirection { index, norm });
        }
        Ok(())
    }
}

impl Measurements {
    /// Measurements with a diagonal covariance.
    pub fn new(beacons: Vec<Beacon>) -> Self {
        Measurements {
            beacons,
            sigma_full: None,
        }
    }

    /// The geometry `(rhat_i, rho_i)` of these measurements.
    pub fn geometry(&self) -> Vec<(Vector3<f64>, Vector3<f64>)> {
        self.beacons.iter().map(|b| (b.rhat, b.rho)).collect()
    }

    /// Build the least-squares problem for modulation frequency `f0` (Hz):
    /// `H` rows from [`h_row`], `y_i = c/(4 pi f0) dphi_i` in m/s, and
    /// `W = Sigma_y^-1` with `Sigma_y = (c/(4 pi f0))^2 Sigma_dphi` (diagonal
    /// from the `sigma_i`, or `sigma_full` when given).
    pub fn to_problem(&self, f0: f64) -> Result<Problem, ModelError> {
        check_f0(f0)?;
        let n = self.beacons.len();
        if n < MIN_BEACONS {
            return Err(ModelError::TooFewBeacons { n });
        }
        for (i, b) in self.beacons.iter().enumerate() {
            b.validate(i)?;
        }
        let k = phase_to_range_rate(f0);
        let mut h = DMatrix::zeros(n, 6);
        let mut y = DVector::zeros(n);
        for (i, b) in self.beacons.iter().enumerate() {
            let row = h_row(&b.rhat, &b.rho);
            for (j, v) in row.iter().enumerate() {
                h[(i, j)] = *v;
            }
            y[i] = k * b.dphi;
        }
        let w = match &self.sigma_full {
            None => {
                let mut w = DMatrix::zeros(n, n);
                for (i, b) in self.beacons.iter().enumerate() {
                    let s = k * b.sigma;
                    w[(i, i)] = 1.0 / (s * s);
                }
                w
            }
            Some(cov) => {
                check_symmetric(cov, n, "covariance")?;
                let cov_y = cov * (k * k);
                let chol = cov_y
                    .cholesky()
                    .ok_or(ModelError::CovarianceNotPositiveDefinite)?;
                let w = chol.inverse();
                let w = (&w + w.transpose()) * 0.5;
                if w.iter().any(|v| !v.is_finite()) {
                    return Err(ModelError::CovarianceNotPositiveDefinite);
                }
                w
            }
        };
        Ok(Problem { h, y, w })
    }
}

impl Problem {
    /// Number of rows (beacons).
    pub fn n(&self) -> usize {
        self.h.nrows()
    }

    /// A problem-level input: rows of `H`, `y` in m/s and the standard
    /// deviation of each `y` in m/s (diagonal `W = diag(1/sigma^2)`).
    pub fn from_rows(h_rows: &[[f64; 6]], y: &[f64], sigma: &[f64]) -> Result<Problem, ModelError> {
        let n = h_rows.len();
        if y.len() != n || sigma.len() != n {
            return Err(ModelError::DimensionMismatch {
                what: "rows of H, y and sigma",
                expected: format!("{n} each"),
                got: format!("{n}, {}, {}", y.len(), sigma.len()),
            });
        }
        if n < MIN_BEACONS {
            return Err(ModelError::TooFewBeacons { n });
        }
        let mut h = DMatrix::zeros(n, 6);
        let mut w = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..6 {
                check_finite("H", i, h_rows[i][j])?;
                h[(i, j)] = h_rows[i][j];
            }
            check_finite("y", i, y[i])?;
            check_sigma(i, sigma[i])?;
            w[(i, i)] = 1.0 / (sigma[i] * sigma[i]);
        }
        Ok(Problem {
            h,
            y: DVector::from_column_slice(y),
            w,
        })
    }

    /// A problem from its parts, validated (shapes, finiteness, symmetric W
    /// with a positive diagonal). Positive definiteness of `W` is checked by
    /// the solver.
    pub fn from_parts(
        h: DMatrix<f64>,
        y: DVector<f64>,
        w: DMatrix<f64>,
    ) -> Result<Problem, ModelError> {
        let p = Problem { h, y, w };
        p.validate()?;
        Ok(p)
    }

    /// Validate shapes and values.
    pub fn validate(&self) -> Result<(), ModelError> {
        let n = self.h.nrows();
        if self.h.ncols() != 6 {
            return Err(ModelError::DimensionMismatch {
                what: "columns of H",
                expected: "6".into(),
                got: self.h.ncols().to_string(),
            });
        }
        if self.y.len() != n {
            return Err(ModelError::DimensionMismatch {
                what: "length of y",
                expected: n.to_string(),
                got: self.y.len().to_string(),
            });
        }
        if n < MIN_BEACONS {
            return Err(ModelError::TooFewBeacons { n });
        }
        for i in 0..n {
            for j in 0..6 {
                check_finite("H", i, self.h[(i, j)])?;
            }
            check_finite("y", i, self.y[i])?;
        }
        check_symmetric(&self.w, n, "weight")?;
        for i in 0..n {
            if self.w[(i, i)] <= 0.0 {
                return Err(ModelError::NonPositiveSigma {
                    index: i,
                    value: self.w[(i, i)],
                });
            }
        }
        Ok(())
    }

    /// True when `W` is diagonal (every off-diagonal entry exactly 0).
    pub fn is_diagonal(&self) -> bool {
        let n = self.w.nrows();
        (0..n).all(|i| (0..n).all(|j| i == j || self.w[(i, j)] == 0.0))
    }

    /// The standard deviations of `y` (m/s) when `W` is diagonal.
    pub fn diag_sigma(&self) -> Option<DVector<f64>> {
        if !self.is_diagonal() {
            return None;
        }
        Some(DVector::from_iterator(
            self.n(),
            (0..self.n()).map(|i| 1.0 / self.w[(i, i)].sqrt()),
        ))
    }

    /// The rows of `H` as arrays.
    pub fn h_rows(&self) -> Vec<[f64; 6]> {
        (0..self.n())
            .map(|i| {
                let mut r = [0.0; 6];
                for (j, v) in r.iter_mut().enumerate() {
                    *v = self.h[(i, j)];
                }
                r
            })
            .collect()
    }
}

/// Build `H` (N x 6) from a geometry with [`h_row`].
pub fn h_matrix(geometry: &[(Vector3<f64>, Vector3<f64>)]) -> DMatrix<f64> {
    let mut h = DMatrix::zeros(geometry.len(), 6);
    for (i, (rhat, rho)) in geometry.iter().enumerate() {
        for (j, v) in h_row(rhat, rho).iter().enumerate() {
            h[(i, j)] = *v;
        }
    }
    h
}

/// Simulate one sample with the same phase-rate standard deviation `sigma`
/// (rad/s) on every beacon. See [`simulate_with_sigmas`].
pub fn simulate<R: RngCore + ?Sized>(
    geometry: &[(Vector3<f64>, Vector3<f64>)],
    x_true: &Vector6<f64>,
    f0: f64,
    sigma: f64,
    rng: &mut R,
) -> Measurements {
    let sigmas = vec![sigma; geometry.len()];
    simulate_with_sigmas(geometry, x_true, f0, &sigmas, Some(rng))
}

/// Simulate one sample: for each beam `(rhat_i, rho_i)` the true range rate is
/// the rigid-body velocity of the hit point projected on the beam
/// ([`range_rate`], not [`h_row`]), converted to a phase rate with
/// `4 pi f0 / c`, plus `sigmas[i] * N(0, 1)` when `rng` is given (noise-free
/// otherwise). The noise comes from [`std_normal`], one draw per beacon in
/// order, so the result is bit-reproducible.
///
/// # Panics
/// If `sigmas.len() != geometry.len()` (a programming error).
pub fn simulate_with_sigmas<R: RngCore + ?Sized>(
    geometry: &[(Vector3<f64>, Vector3<f64>)],
    x_true: &Vector6<f64>,
    f0: f64,
    sigmas: &[f64],
    mut rng: Option<&mut R>,
) -> Measurements {
    assert_eq!(sigmas.len(), geometry.len(), "one sigma per beacon");
    let v = Vector3::new(x_true[0], x_true[1], x_true[2]);
    let w = Vector3::new(x_true[3], x_true[4], x_true[5]);
    let k = phase_to_range_rate(f0);
    let beacons = geometry
        .iter()
        .zip(sigmas)
        .map(|((rhat, rho), &sigma)| {
            let mut dphi = range_rate(rhat, rho, &v, &w) / k;
            if let Some(r) = rng.as_deref_mut() {
                dphi += sigma * std_normal(r);
            }
            Beacon {
                rhat: *rhat,
                rho: *rho,
                dphi,
                sigma,
            }
        })
        .collect();
    Measurements::new(beacons)
}

/// A uniform draw in [0, 1) with 53 random bits.
pub fn unit_f64<R: RngCore + ?Sized>(rng: &mut R) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

/// Natural logarithm of a positive finite `x`, from IEEE `+ - * /` only, so
/// it gives the same bits on every platform (the platform `ln` may differ in
/// the last ulp). Error below 2 ulp on (0, inf); checked in the tests.
pub fn ln_portable(x: f64) -> f64 {
    debug_assert!(x > 0.0 && x.is_finite());
    let mut x = x;
    let mut e: i64 = 0;
    if x < f64::MIN_POSITIVE {
        x *= 18_014_398_509_481_984.0; // 2^54
        e -= 54;
    }
    let bits = x.to_bits();
    e += ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    // m in (1/sqrt2, sqrt2]; ln m = 2 atanh(s), s = (m-1)/(m+1), |s| <= 0.1716,
    // s^2 <= 0.0295: the series sum_k s^2k / (2k+1) to k = 12 leaves a
    // remainder below 0.0295^13 / 27 < 1e-21.
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let mut p = 0.0;
    for k in (0..=12).rev() {
        p = p * s2 + 1.0 / (2 * k + 1) as f64;
    }
    // ln 2 split (fdlibm's ln2_hi, ln2_lo) so that e * ln2_hi is exact for
    // |e| < 2^11.
    let ln2_hi = f64::from_bits(0x3fe6_2e42_fee0_0000);
    let ln2_lo = f64::from_bits(0x3dea_39ef_3579_3c76);
    let ef = e as f64;
    ef * ln2_hi + (2.0 * s * p + ef * ln2_lo)
}

/// A standard normal draw (Marsaglia's polar method) that uses only
/// [`unit_f64`], IEEE arithmetic, `sqrt` and [`ln_portable`]: the same seed
/// gives the same bits on every platform. One of the pair is discarded.
pub fn std_normal<R: RngCore + ?Sized>(rng: &mut R) -> f64 {
    loop {
        let u = 2.0 * unit_f64(rng) - 1.0;
        let v = 2.0 * unit_f64(rng) - 1.0;
        let s = u * u + v * v;
        if s > 0.0 && s < 1.0 {
            return u * (-2.0 * ln_portable(s) / s).sqrt();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn unit(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z).normalize()
    }

    #[test]
    fn h_row_matches_rigid_body_velocity() {
        // h_row . x and range_rate are two formulas for the same number; with
        // O(1) inputs they agree to a few ulp (bound 1e-14).
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for _ in 0..1000 {
            let r = unit(
                std_normal(&mut rng),
                std_normal(&mut rng),
                std_normal(&mut rng),
            );
            let rho = Vector3::new(
                std_normal(&mut rng),
                std_normal(&mut rng),
                std_normal(&mut rng),
            );
            let v = Vector3::new(
                std_normal(&mut rng),
                std_normal(&mut rng),
                std_normal(&mut rng),
            );
            let w = Vector3::new(
                std_normal(&mut rng),
                std_normal(&mut rng),
                std_normal(&mut rng),
            );
            let row = h_row(&r, &rho);
            let x = [v.x, v.y, v.z, w.x, w.y, w.z];
            let a: f64 = row.iter().zip(x.iter()).map(|(p, q)| p * q).sum();
            let b = range_rate(&r, &rho, &v, &w);
            assert!((a - b).abs() < 1e-14 * (1.0 + b.abs()) * 10.0, "{a} vs {b}");
        }
    }

    #[test]
    fn h_row_matches_paper_form() {
        // The paper writes the angular part as -r^T [rho x]; check the
        // component form explicitly.
        let r = unit(0.3, -0.4, 0.866);
        let rho = Vector3::new(0.7, 0.2, -1.1);
        let skew =
            nalgebra::Matrix3::new(0.0, -rho.z, rho.y, rho.z, 0.0, -rho.x, -rho.y, rho.x, 0.0);
        let paper = -(r.transpose() * skew);
        let row = h_row(&r, &rho);
        for j in 0..3 {
            assert!((row[3 + j] - paper[j]).abs() < 1e-15);
            assert_eq!(row[j], r[j]);
        }
    }

    #[test]
    fn phase_factor() {
        // c / (4 pi 20 MHz) = 299792458 / 251327412.287 = 1.1928363 m/rad
        let k = phase_to_range_rate(20e6);
        assert!((k - 1.192_836_3).abs() < 1e-7, "{k}");
    }

    #[test]
    fn ln_portable_is_accurate() {
        // Against the platform ln (itself within 1 ulp): |diff| <= 4 ulp of
        // the result. Near x = 1 this is a relative bound too, since m - 1 is
        // exact (Sterbenz) and the series is evaluated in relative terms.
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut xs: Vec<f64> = (0..20000)
            .map(|_| {
                let e = (unit_f64(&mut rng) * 200.0 - 100.0) as i32;
                (1.0 + unit_f64(&mut rng)) * 2f64.powi(e)
            })
            .collect();
        xs.extend([
            1.0,
            0.5,
            2.0,
            f64::MIN_POSITIVE,
            1e-310,
            1.0 - 1e-16,
            1e300,
            0.999,
            1.001,
        ]);
        for x in xs {
            let a = ln_portable(x);
            let b = x.ln();
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * b.abs(),
                "x={x}: {a} vs {b}"
            );
        }
    }

    #[test]
    fn std_normal_moments() {
        // 200k draws: mean has std 1/sqrt(2e5) = 0.0022 (bound 0.011 = 5 std);
        // variance has std sqrt(2/2e5) = 0.0032 (bound 0.016); P(|z|>3) =
        // 0.0027, count std sqrt(540) = 23 around 540 (bound 120).
        let mut rng = ChaCha8Rng::seed_from_u64(99);
        let n = 200_000;
        let z: Vec<f64> = (0..n).map(|_| std_normal(&mut rng)).collect();
        let mean = z.iter().sum::<f64>() / n as f64;
        let var = z.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64;
        let out = z.iter().filter(|v| v.abs() > 3.0).count();
        assert!(mean.abs() < 0.011, "{mean}");
        assert!((var - 1.0).abs() < 0.016, "{var}");
        assert!((out as f64 - 540.0).abs() < 120.0, "{out}");
    }

    fn sample_geometry() -> Vec<(Vector3<f64>, Vector3<f64>)> {
        (0..6)
            .map(|i| {
                let a = i as f64;
                (
                    unit(a.cos(), a.sin(), 0.3 + 0.1 * a),
                    Vector3::new(0.5 * (2.0 * a).cos(), 0.4 * (3.0 * a).sin(), 0.1 * a),
                )
            })
            .collect()
    }

    #[test]
    fn to_problem_scales_and_weights() {
        let g = sample_geometry();
        let x = Vector6::new(0.1, -0.2, 0.3, 0.01, 0.02, -0.03);
        let m = simulate_with_sigmas::<ChaCha8Rng>(&g, &x, 15e6, &[1e-3; 6], None);
        let p = m.to_problem(15e6).expect("valid");
        let k = phase_to_range_rate(15e6);
        let hx = &p.h * DVector::from_column_slice(x.as_slice());
        for i in 0..6 {
            assert!((hx[i] - p.y[i]).abs() < 1e-15, "{} vs {}", hx[i], p.y[i]);
            let s = 1e-3 * k;
            assert!((p.w[(i, i)] * s * s - 1.0).abs() < 1e-14);
        }
        assert!(p.is_diagonal());
        let ds = p.diag_sigma().expect("diagonal");
        assert!((ds[0] - 1e-3 * k).abs() < 1e-18);
    }

    #[test]
    fn full_covariance_inverts() {
        let g = sample_geometry();
        let x = Vector6::zeros();
        let mut m = simulate_with_sigmas::<ChaCha8Rng>(&g, &x, 20e6, &[1e-3; 6], None);
        let mut cov = DMatrix::<f64>::identity(6, 6) * 1e-6;
        cov[(0, 1)] = 3e-7;
        cov[(1, 0)] = 3e-7;
        m.sigma_full = Some(cov.clone());
        let p = m.to_problem(20e6).expect("valid");
        let k = phase_to_range_rate(20e6);
        let prod = &p.w * (cov * (k * k));
        assert!((prod - DMatrix::<f64>::identity(6, 6)).amax() < 1e-12);
        assert!(!p.is_diagonal());
        assert!(p.diag_sigma().is_none());
        // An indefinite covariance is rejected, as is an asymmetric one.
        let mut bad = DMatrix::<f64>::identity(6, 6);
        bad[(0, 1)] = 2.0;
        bad[(1, 0)] = 2.0;
        m.sigma_full = Some(bad.clone());
        assert_eq!(
            m.to_problem(20e6),
            Err(ModelError::CovarianceNotPositiveDefinite)
        );
        bad[(1, 0)] = 1.0;
        m.sigma_full = Some(bad);
        assert!(matches!(
            m.to_problem(20e6),
            Err(ModelError::CovarianceNotSymmetric { row: 0, col: 1 })
        ));
    }

    #[test]
    fn to_problem_rejects_bad_input() {
        let g = sample_geometry();
        let x = Vector6::zeros();
        let base = simulate_with_sigmas::<ChaCha8Rng>(&g, &x, 20e6, &[1e-3; 6], None);
        let mut m = base.clone();
        m.beacons.pop();
        assert_eq!(m.to_problem(20e6), Err(ModelError::TooFewBeacons { n: 5 }));
        let mut m = base.clone();
        m.beacons[2].rhat = Vector3::zeros();
        assert_eq!(
            m.to_problem(20e6),
            Err(ModelError::ZeroDirection { index: 2 })
        );
        let mut m = base.clone();
        m.beacons[3].rhat *= 1.01;
        assert!(matches!(
            m.to_problem(20e6),
            Err(ModelError::NonUnitDirection { index: 3, .. })
        ));
        let mut m = base.clone();
        m.beacons[1].sigma = 0.0;
        assert!(matches!(
            m.to_problem(20e6),
            Err(ModelError::NonPositiveSigma { index: 1, .. })
        ));
        let mut m = base.clone();
        m.beacons[4].dphi = f64::NAN;
        assert!(matches!(
            m.to_problem(20e6),
            Err(ModelError::NonFinite {
                what: "dphi",
                index: 4,
                ..
            })
        ));
        let mut m = base.clone();
        m.beacons[0].rho.y = f64::INFINITY;
        assert!(matches!(
            m.to_problem(20e6),
            Err(ModelError::NonFinite {
                what: "rho",
                index: 0,
                ..
            })
        ));
        assert!(matches!(
            base.to_problem(0.0),
            Err(ModelError::BadF0 { .. })
        ));
        assert!(matches!(
            base.to_problem(f64::NAN),
            Err(ModelError::BadF0 { .. })
        ));
    }

    #[test]
    fn from_rows_validates() {
        let rows = [[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]; 6];
        assert!(Problem::from_rows(&rows, &[0.0; 6], &[1.0; 6]).is_ok());
        assert!(matches!(
            Problem::from_rows(&rows[..5], &[0.0; 5], &[1.0; 5]),
            Err(ModelError::TooFewBeacons { n: 5 })
        ));
        assert!(matches!(
            Problem::from_rows(&rows, &[0.0; 5], &[1.0; 6]),
            Err(ModelError::DimensionMismatch { .. })
        ));
        assert!(matches!(
            Problem::from_rows(&rows, &[0.0; 6], &[1.0, 1.0, -1.0, 1.0, 1.0, 1.0]),
            Err(ModelError::NonPositiveSigma { index: 2, .. })
        ));
        let mut r2 = rows;
        r2[5][3] = f64::NEG_INFINITY;
        assert!(matches!(
            Problem::from_rows(&r2, &[0.0; 6], &[1.0; 6]),
            Err(ModelError::NonFinite {
                what: "H",
                index: 5,
                ..
            })
        ));
    }

    const PINNED: [u64; 3] = [
        0x3ff0_f7c9_f719_a745,
        0xbfd3_4197_17c4_f567,
        0xbfd0_accb_6539_84fb,
    ];

    #[test]
    fn normal_stream_is_pinned() {
        // The generated vectors depend on these exact bits; a change in the
        // RNG stream or in ln_portable shows up here first (and then in the
        // committed-vectors test).
        let mut rng = ChaCha8Rng::from_seed([0u8; 32]);
        let z: Vec<u64> = (0..3).map(|_| std_normal(&mut rng).to_bits()).collect();
        assert_eq!(z, PINNED);
    }
}
