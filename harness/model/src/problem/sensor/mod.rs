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
//!
//! The parts: this file (the constants, [`ModelError`], the measurement and
//! problem types, [`h_row`] and the simulators), `normal.rs` (the portable
//! sampler: [`unit_f64`], [`ln_portable`], [`std_normal`]) and `tests.rs`
//! (the unit tests).

mod normal;

pub use normal::{ln_portable, std_normal, unit_f64};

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

#[cfg(test)]
mod tests;
