//! Random problem families for property tests and fuzzing.
//!
//! Every generator is deterministic given a [`ChaCha8Rng`] and returns a
//! [`Generated`]: the problem (with noise drawn from its own `W`), the noise
//! free `y`, the true state, the geometry when the family has one, the
//! *measured* condition numbers of `H^T W H` (so test bounds can depend on
//! them) and the rank that the family has in exact arithmetic.
//!
//! Families:
//! - [`well_spread`]: random unit directions and lever arms, N from 6 to 12,
//!   redrawn until the equilibrated condition number is at most
//!   [`WELL_SPREAD_MAX_COND`].
//! - [`ill_conditioned`]: `sqrt(W) H = U S V^T` with random orthonormal `U`,
//!   `V` and singular values chosen so that `cond(H^T W H)` is the requested
//!   value (up to 1e8 and beyond) to about 1e-12 relative.
//! - [`near_concurrent`]: a physical ill-conditioned family: the beams start
//!   from mounts `c + eps m_i`, which tend to one point as `eps -> 0`
//!   (rank 3 in the limit); `eps` is found by bisection so that the
//!   condition number is within a factor [`NEAR_CONCURRENT_FACTOR`] of the
//!   target.
//! - [`rank_deficient`]: concurrent beams (rank 3), beams that all meet one
//!   line (rank 5: the rotation about that line is unobservable), only `k`
//!   distinct beams (rank `k`), or exact zero singular values (any rank).
//! - [`weight_spread`]: weights spread over 2 to 8 decades, the precise
//!   beacons nearly blind to one state component;
//! - [`paper_like`]: the paper's bench: its Table I directions with a
//!   jitter, lever arms of 0.1 to 0.5 m on a ring at two heights; not
//!   filtered by condition (cond_eq from about 1e2 to beyond 1e8);
//! - [`random_rates`]: states whose components span five decades, with
//!   exact zeros, positive and negative.
//!
//! [`strategies`] wraps them as proptest strategies (a strategy draws a seed;
//! shrinking moves the seed, which is as good as shrinking gets here).

use crate::reference;
use crate::sensor::{self, Beacon, Measurements, Problem};
use nalgebra::{DMatrix, DVector, Vector3, Vector6};
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// Largest equilibrated condition number of a [`well_spread`] problem.
pub const WELL_SPREAD_MAX_COND: f64 = 1e4;

/// [`near_concurrent`] hits its target condition number within this factor.
pub const NEAR_CONCURRENT_FACTOR: f64 = 1.5;

/// The RNG of a seed, for reproducing a generated case.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// How a rank-deficient problem is built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Deficiency {
    /// All beams from one point: rank 3.
    Concurrent,
    /// Every beam meets one common line: rank 5.
    MeetOneLine,
    /// Only `distinct` (1 to 5) different beams, each repeated: rank `distinct`.
    RepeatedBeams {
        /// Number of different beams, 1 to 5.
        distinct: usize,
    },
    /// `sqrt(W) H = U S V^T` with `6 - rank` exact zero singular values.
    Svd {
        /// Rank of `sqrt(W) H`, 0 to 5.
        rank: usize,
    },
}

/// The family a problem comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Family {
    /// [`well_spread`]: random geometry, equilibrated condition number at
    /// most [`WELL_SPREAD_MAX_COND`].
    WellSpread,
    /// [`ill_conditioned`]: singular values chosen for a target condition
    /// number.
    IllConditioned {
        /// Requested `cond(H^T W H)`.
        target_cond: f64,
    },
    /// [`near_concurrent`]: beams from mounts `c + eps m_i`.
    NearConcurrent {
        /// Requested `cond(H^T W H)`.
        target_cond: f64,
        /// Mount scale `eps` found by bisection.
        eps: f64,
    },
    /// [`rank_deficient`] of the given kind.
    RankDeficient(Deficiency),
    /// [`paper_like`]: Table I directions with a jitter, a ring of lever
    /// arms at two heights.
    PaperLike,
    /// [`weight_spread`]: weights spread by `10^spread`.
    WeightSpread {
        /// Decades `k` (in [2, 8)) by which the precise rows' weights are raised.
        spread: f64,
    },
}

/// A generated problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Generated {
    /// The family (and its parameters) the problem was drawn from.
    pub family: Family,
    /// `y = H x_true + e`, `e ~ N(0, W^-1)`.
    pub problem: Problem,
    /// `H x_true`.
    pub y_exact: DVector<f64>,
    /// True state `[vx, vy, vz, wx, wy, wz]`, m/s and rad/s.
    pub x_true: Vector6<f64>,
    /// `(rhat_i, rho_i)` for the geometric families.
    pub geometry: Option<Vec<(Vector3<f64>, Vector3<f64>)>>,
    /// Measured `cond_2(H^T W H)` (may be huge or infinite when rank deficient).
    pub cond: f64,
    /// Measured condition number after Jacobi equilibration.
    pub cond_equilibrated: f64,
    /// Rank of `H` in exact arithmetic.
    pub rank: usize,
}

impl Generated {
    /// The problem with the noise-free `y`.
    pub fn noise_free(&self) -> Problem {
        Problem {
            y: self.y_exact.clone(),
            ..self.problem.clone()
        }
    }

    /// Sensor-level measurements of a geometric problem at modulation
    /// frequency `f0` (`dphi = y / k`, `sigma = sigma_y / k`, `k = c / (4 pi
    /// f0)`); `None` for the non-geometric families.
    pub fn measurements(&self, f0: f64) -> Option<Measurements> {
        let g = self.geometry.as_ref()?;
        let sigma = self.problem.diag_sigma()?;
        let k = sensor::phase_to_range_rate(f0);
        Some(Measurements::new(
            g.iter()
                .enumerate()
                .map(|(i, (rhat, rho))| Beacon {
                    rhat: *rhat,
                    rho: *rho,
                    dphi: self.problem.y[i] / k,
                    sigma: sigma[i] / k,
                })
                .collect(),
        ))
    }
}

fn normal(rng: &mut ChaCha8Rng) -> f64 {
    rng.sample(StandardNormal)
}

fn unit_vector(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(normal(rng), normal(rng), normal(rng));
        let n = v.norm();
        if n > 1e-3 {
            return v / n;
        }
    }
}

fn log_uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    10f64.powf(rng.gen_range(lo.log10()..hi.log10()))
}

/// A random state: each component is 0 with probability 1/8, otherwise
/// `+-10^u`, `u` uniform in [-4, 1] (1e-4 to 10 in m/s or rad/s).
pub fn random_rates(rng: &mut ChaCha8Rng) -> Vector6<f64> {
    Vector6::from_fn(|_, _| {
        if rng.gen_range(0..8) == 0 {
            0.0
        } else {
            let m = 10f64.powf(rng.gen_range(-4.0..1.0));
            if rng.gen_bool(0.5) {
                m
            } else {
                -m
            }
        }
    })
}

/// Random per-row range-rate sigmas, log-uniform in [3e-4, 1e-2] m/s.
fn random_sigmas(rng: &mut ChaCha8Rng, n: usize) -> Vec<f64> {
    (0..n).map(|_| log_uniform(rng, 3e-4, 1e-2)).collect()
}

/// The problem of `H`, sigmas and a state, and its exact measurements
/// `H x`; draws the noise.
fn draw_problem(
    rng: &mut ChaCha8Rng,
    h: DMatrix<f64>,
    sigma: &[f64],
    x_true: &Vector6<f64>,
) -> (Problem, DVector<f64>) {
    let n = h.nrows();
    let y_exact = &h * DVector::from_column_slice(x_true.as_slice());
    let y = DVector::from_fn(n, |i, _| y_exact[i] + sigma[i] * normal(rng));
    let w = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            1.0 / (sigma[i] * sigma[i])
        } else {
            0.0
        }
    });
    (Problem { h, y, w }, y_exact)
}

/// Assemble a [`Generated`] from `H`, sigmas and a state; draws the noise.
fn finish(
    rng: &mut ChaCha8Rng,
    family: Family,
    h: DMatrix<f64>,
    sigma: &[f64],
    x_true: Vector6<f64>,
    geometry: Option<Vec<(Vector3<f64>, Vector3<f64>)>>,
    rank: usize,
) -> Generated {
    let (problem, y_exact) = draw_problem(rng, h, sigma, &x_true);
    let cond = reference::condition(&problem).ok();
    labelled(
        family,
        problem,
        y_exact,
        x_true,
        geometry,
        rank,
        cond.as_ref(),
    )
}

/// A [`Generated`] of a drawn problem and its condition numbers (NaN when
/// [`reference::condition`] failed: `None`).
fn labelled(
    family: Family,
    problem: Problem,
    y_exact: DVector<f64>,
    x_true: Vector6<f64>,
    geometry: Option<Vec<(Vector3<f64>, Vector3<f64>)>>,
    rank: usize,
    cond: Option<&reference::Condition>,
) -> Generated {
    let (cond, cond_equilibrated) = cond.map_or((f64::NAN, f64::NAN), |c| (c.raw, c.equilibrated));
    Generated {
        family,
        problem,
        y_exact,
        x_true,
        geometry,
        cond,
        cond_equilibrated,
        rank,
    }
}

/// A random beam geometry of `n` beams: unit directions, mounts within
/// 0.3 m of the body origin, beam lengths 0.5 to 3 m, base origin within
/// 1 m of (0, 0, 1.5).
pub fn random_geometry(rng: &mut ChaCha8Rng, n: usize) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    let rc = Vector3::new(0.0, 0.0, 1.5) + unit_vector(rng) * rng.gen_range(0.0..1.0);
    (0..n)
        .map(|_| {
            let r = unit_vector(rng);
            let p = unit_vector(rng) * rng.gen_range(0.0..0.3);
            let k = rng.gen_range(0.5..3.0);
            (r, p + r * k - rc)
        })
        .collect()
}

/// A well-spread problem: N uniform in 6..=12, [`random_geometry`], random
/// sigmas and [`random_rates`]; redrawn until the equilibrated condition
/// number is at most [`WELL_SPREAD_MAX_COND`].
pub fn well_spread(rng: &mut ChaCha8Rng) -> Generated {
    loop {
        let n = rng.gen_range(6..=12);
        let g = random_geometry(rng, n);
        let sigma = random_sigmas(rng, n);
        let x = random_rates(rng);
        let (problem, y_exact) = draw_problem(rng, sensor::h_matrix(&g), &sigma, &x);
        // Most draws are redrawn, on the equilibrated number alone: only a
        // draw it keeps pays for the raw one too. The draws kept are those
        // of forming both for every draw and keeping an equilibrated number
        // at most the limit (a failed condition, NaN, never was).
        if let Ok(Some(c)) = reference::condition_within(&problem, WELL_SPREAD_MAX_COND) {
            return labelled(
                Family::WellSpread,
                problem,
                y_exact,
                x,
                Some(g),
                6,
                Some(&c),
            );
        }
    }
}

/// Standard deviation of the jitter [`paper_like`] adds to each component
/// of a Table I direction before normalising it (about 1 degree).
pub const PAPER_LIKE_JITTER: f64 = 0.02;

/// A problem like the paper's bench (the geometry the issue that asked for
/// it measured): `n` beams (6 to 12; the bench has 6) along the Table I
/// directions ([`crate::benchtop::directions`], elevation about 0.13; beam
/// `i` takes direction `i mod 6`), each component jittered by
/// `N(0, PAPER_LIKE_JITTER^2)` and renormalised; lever arms
/// `rho_i` on a ring of radius uniform in [0.1, 0.5] m about the z axis at
/// uniform random azimuths, the odd beacons at one height and the even ones
/// at another (each uniform in [0.1, 0.5] m); random sigmas and
/// [`random_rates`]. The paper does not give rho_i, so they are drawn; many
/// of these problems are ill-conditioned (cond_eq up to 1e8 and beyond),
/// none is rank deficient in exact arithmetic.
pub fn paper_like(rng: &mut ChaCha8Rng, n: usize) -> Generated {
    assert!(
        (6..=12).contains(&n),
        "paper_like: n = {n} is outside 6..=12"
    );
    let radius = rng.gen_range(0.1..0.5);
    let heights = [rng.gen_range(0.1..0.5), rng.gen_range(0.1..0.5)];
    let dirs = crate::benchtop::directions();
    let g: Vec<(Vector3<f64>, Vector3<f64>)> = (0..n)
        .map(|i| {
            let d = dirs[i % 6];
            let j = Vector3::new(normal(rng), normal(rng), normal(rng)) * PAPER_LIKE_JITTER;
            let r = (d + j).normalize();
            let a = rng.gen_range(0.0..std::f64::consts::TAU);
            let rho = Vector3::new(radius * a.cos(), radius * a.sin(), heights[i % 2]);
            (r, rho)
        })
        .collect();
    let sigma = random_sigmas(rng, n);
    let x = random_rates(rng);
    finish(
        rng,
        Family::PaperLike,
        sensor::h_matrix(&g),
        &sigma,
        x,
        Some(g),
        6,
    )
}

/// A random `rows x cols` matrix with orthonormal columns (`rows >= cols`).
fn orthonormal(rng: &mut ChaCha8Rng, rows: usize, cols: usize) -> DMatrix<f64> {
    let g = DMatrix::from_fn(rows, cols, |_, _| normal(rng));
    let qr = g.qr();
    // Fix the signs so the distribution is Haar: Q diag(sign(diag R)).
    let mut q = qr.q();
    let r = qr.r();
    for j in 0..cols {
        if r[(j, j)] < 0.0 {
            q.column_mut(j).neg_mut();
        }
    }
    q
}

/// `H` with `sqrt(W) H = U diag(s) V^T`, for the given sigmas.
fn h_from_svd(rng: &mut ChaCha8Rng, sigma: &[f64], s: &[f64; 6]) -> DMatrix<f64> {
    let n = sigma.len();
    let u = orthonormal(rng, n, 6);
    let v = orthonormal(rng, 6, 6);
    let ht = u * DMatrix::from_diagonal(&DVector::from_column_slice(s)) * v.transpose();
    DMatrix::from_fn(n, 6, |i, j| sigma[i] * ht[(i, j)])
}

/// An ill-conditioned problem with `cond(H^T W H) = target_cond` (>= 1):
/// singular values of `sqrt(W) H` from 1e3 down to `1e3 / sqrt(target)`,
/// the four inner ones log-uniform in between. N uniform in 6..=12.
pub fn ill_conditioned(rng: &mut ChaCha8Rng, target_cond: f64) -> Generated {
    let n = rng.gen_range(6..=12);
    let sigma = random_sigmas(rng, n);
    let smax = 1e3;
    let smin = smax / target_cond.max(1.0).sqrt();
    let mut s = [smax, 0.0, 0.0, 0.0, 0.0, smin];
    let mut inner: Vec<f64> = (0..4)
        .map(|_| {
            if smin < smax {
                log_uniform(rng, smin, smax)
            } else {
                smax
            }
        })
        .collect();
    inner.sort_by(|a, b| b.total_cmp(a));
    s[1..5].copy_from_slice(&inner);
    let h = h_from_svd(rng, &sigma, &s);
    let x = random_rates(rng);
    finish(
        rng,
        Family::IllConditioned { target_cond },
        h,
        &sigma,
        x,
        None,
        6,
    )
}

/// A problem with a large spread of beacon weights: [`ill_conditioned`]
/// with cond 1 to 1e3, then 1 to N-1 of its rows get `10^k` times the
/// weight (k uniform in [2, 8)) while their entries in one column shrink by
/// `10^-(k/2 + u)`, u uniform in [0, 2): precise beacons nearly blind to one
/// state component, which only the imprecise ones see. y is redrawn from the
/// new H and weights. This is the regime where the driver's column balancing
/// leaves H^T W H far below its fixed-point format's range (and where
/// OVERFLOW can be reached through the driver).
pub fn weight_spread(rng: &mut ChaCha8Rng) -> Generated {
    let lc: f64 = rng.gen_range(0.0..3.0);
    let base = ill_conditioned(rng, 10f64.powf(lc));
    let n = base.problem.n();
    let mut h = base.problem.h.clone();
    let mut sigma: Vec<f64> = (0..n)
        .map(|i| 1.0 / base.problem.w[(i, i)].sqrt())
        .collect();
    let col = rng.gen_range(0..6);
    let k: f64 = rng.gen_range(2.0..8.0);
    let hi = rng.gen_range(1..n);
    for i in 0..hi {
        sigma[i] *= 10f64.powf(-k / 2.0);
        h[(i, col)] *= 10f64.powf(-k / 2.0 - rng.gen_range(0.0..2.0));
    }
    finish(
        rng,
        Family::WeightSpread { spread: k },
        h,
        &sigma,
        base.x_true,
        None,
        6,
    )
}

/// Beams from mounts `c + eps m_i` (|m_i| <= 0.3 m) along random directions,
/// hitting at 0.5 to 3 m.
fn concurrent_geometry(
    dirs: &[Vector3<f64>],
    offsets: &[Vector3<f64>],
    lengths: &[f64],
    c: &Vector3<f64>,
    rc: &Vector3<f64>,
    eps: f64,
) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    dirs.iter()
        .zip(offsets)
        .zip(lengths)
        .map(|((r, m), k)| (*r, c + m * eps + r * *k - rc))
        .collect()
}

/// A physically ill-conditioned problem: the beams start from mounts that
/// shrink towards one point. `eps` is bisected (in log scale, 1e-12 to 10)
/// until the measured condition number is within a factor
/// [`NEAR_CONCURRENT_FACTOR`] of `target_cond`; geometries that cannot reach
/// it are redrawn. Useful range: 1e4 to 1e12.
pub fn near_concurrent(rng: &mut ChaCha8Rng, target_cond: f64) -> Generated {
    loop {
        if let Some(g) = try_near_concurrent(rng, target_cond) {
            return g;
        }
    }
}

/// One draw of [`near_concurrent`]; `None` when the bisection cannot bring
/// the drawn geometry within the factor (e.g. even `eps = 10` is above the
/// target).
fn try_near_concurrent(rng: &mut ChaCha8Rng, target_cond: f64) -> Option<Generated> {
    let n = rng.gen_range(6..=12);
    let dirs: Vec<_> = (0..n).map(|_| unit_vector(rng)).collect();
    let offsets: Vec<_> = (0..n)
        .map(|_| unit_vector(rng) * rng.gen_range(0.1..0.3))
        .collect();
    let lengths: Vec<f64> = (0..n).map(|_| rng.gen_range(0.5..3.0)).collect();
    let c = unit_vector(rng) * 0.1;
    let rc = Vector3::new(0.0, 0.0, 1.5);
    let sigma = random_sigmas(rng, n);
    let x = random_rates(rng);
    let cond_of = |eps: f64| -> f64 {
        let g = concurrent_geometry(&dirs, &offsets, &lengths, &c, &rc, eps);
        let h = sensor::h_matrix(&g);
        let p = Problem {
            h,
            y: DVector::zeros(n),
            w: DMatrix::from_fn(n, n, |i, j| {
                if i == j {
                    1.0 / (sigma[i] * sigma[i])
                } else {
                    0.0
                }
            }),
        };
        reference::condition(&p).map_or(f64::INFINITY, |c| c.raw)
    };
    // cond grows like eps^-2 as eps -> 0: bisect log10(eps) in [-12, 1] on
    // log10(cond).
    let (mut lo, mut hi) = (-12.0f64, 1.0f64);
    let target = target_cond.log10();
    let mut eps = 10.0;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        eps = 10f64.powf(mid);
        let lc = cond_of(eps).log10();
        if (lc - target).abs() < NEAR_CONCURRENT_FACTOR.log10() * 0.5 {
            break;
        }
        if lc > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let g = concurrent_geometry(&dirs, &offsets, &lengths, &c, &rc, eps);
    let h = sensor::h_matrix(&g);
    let out = finish(
        rng,
        Family::NearConcurrent { target_cond, eps },
        h,
        &sigma,
        x,
        Some(g),
        6,
    );
    let ratio = out.cond / target_cond;
    (1.0 / NEAR_CONCURRENT_FACTOR..=NEAR_CONCURRENT_FACTOR)
        .contains(&ratio)
        .then_some(out)
}

/// A rank-deficient problem of the given kind. N uniform in 6..=12.
///
/// # Panics
/// For `RepeatedBeams { distinct }` outside 1..=5 or `Svd { rank }` outside
/// 0..=5 (programming errors).
pub fn rank_deficient(rng: &mut ChaCha8Rng, kind: Deficiency) -> Generated {
    let n = rng.gen_range(6..=12);
    let sigma = random_sigmas(rng, n);
    let x = random_rates(rng);
    let rc = Vector3::new(0.0, 0.0, 1.5);
    let family = Family::RankDeficient(kind);
    match kind {
        Deficiency::Concurrent => {
            let c = unit_vector(rng) * 0.2;
            let g: Vec<_> = (0..n)
                .map(|_| {
                    let r = unit_vector(rng);
                    (r, c + r * rng.gen_range(0.5..3.0) - rc)
                })
                .collect();
            finish(rng, family, sensor::h_matrix(&g), &sigma, x, Some(g), 3)
        }
        Deficiency::MeetOneLine => {
            let a = unit_vector(rng) * 0.5;
            let d = unit_vector(rng);
            let g: Vec<_> = (0..n)
                .map(|_| {
                    let r = unit_vector(rng);
                    let on_line = a + d * rng.gen_range(-1.0..1.0);
                    (r, on_line + r * rng.gen_range(0.5..3.0) - rc)
                })
                .collect();
            finish(rng, family, sensor::h_matrix(&g), &sigma, x, Some(g), 5)
        }
        Deficiency::RepeatedBeams { distinct } => {
            assert!((1..=5).contains(&distinct), "distinct beams must be 1..=5");
            let lines = random_geometry(rng, distinct);
            let g: Vec<_> = (0..n)
                .map(|i| {
                    // Each line at least once, then random ones; the hit
                    // point moves along the beam, which leaves the row of H
                    // unchanged in exact arithmetic.
                    let j = if i < distinct {
                        i
                    } else {
                        rng.gen_range(0..distinct)
                    };
                    let (r, rho) = lines[j];
                    (r, rho + r * rng.gen_range(-0.3..0.3))
                })
                .collect();
            finish(
                rng,
                family,
                sensor::h_matrix(&g),
                &sigma,
                x,
                Some(g),
                distinct,
            )
        }
        Deficiency::Svd { rank } => {
            assert!(rank <= 5, "rank must be 0..=5");
            let mut s = [0.0; 6];
            for (i, v) in s.iter_mut().enumerate().take(rank) {
                *v = 1e3 / (1.0 + i as f64);
            }
            let h = h_from_svd(rng, &sigma, &s);
            finish(rng, family, h, &sigma, x, None, rank)
        }
    }
}

/// A rank-deficient problem of a random kind.
pub fn random_rank_deficient(rng: &mut ChaCha8Rng) -> Generated {
    let kind = match rng.gen_range(0..4) {
        0 => Deficiency::Concurrent,
        1 => Deficiency::MeetOneLine,
        2 => Deficiency::RepeatedBeams {
            distinct: rng.gen_range(1..=5),
        },
        _ => Deficiency::Svd {
            rank: rng.gen_range(0..=5),
        },
    };
    rank_deficient(rng, kind)
}

/// The same problem with correlated measurement noise: `W = Sigma^-1` for
/// `Sigma_ij = sigma_i sigma_j rho^|i - j|` (AR(1) correlation between
/// neighbouring beams, `sigma_i = W_ii^-1/2` of the original), a full
/// (tridiagonal) weight matrix. Only W changes: it exercises the general-W
/// path of the core.
pub fn with_correlated_weights(g: &Generated, rho: f64) -> Generated {
    let n = g.problem.n();
    let sd: Vec<f64> = (0..n).map(|i| g.problem.w[(i, i)].sqrt().recip()).collect();
    let sigma = DMatrix::from_fn(n, n, |i, j| {
        sd[i] * sd[j] * rho.powi((i as i32 - j as i32).abs())
    });
    let w = sigma
        .try_inverse()
        .map(|m| DMatrix::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)])))
        .unwrap_or_else(|| g.problem.w.clone());
    let mut out = g.clone();
    out.problem.w = w;
    out
}

/// Proptest strategies over the generators.
pub mod strategies {
    use super::*;
    use proptest::prelude::*;

    /// [`super::well_spread`] from a random seed.
    pub fn well_spread() -> impl Strategy<Value = Generated> {
        any::<u64>().prop_map(|s| super::well_spread(&mut rng(s)))
    }

    /// [`super::ill_conditioned`] with `log10(cond)` uniform in
    /// `[0, max_log10_cond]`.
    pub fn ill_conditioned(max_log10_cond: f64) -> impl Strategy<Value = Generated> {
        (any::<u64>(), 0.0..=max_log10_cond)
            .prop_map(|(s, lc)| super::ill_conditioned(&mut rng(s), 10f64.powf(lc)))
    }

    /// [`super::near_concurrent`] with `log10(cond)` uniform in `[4, max]`.
    pub fn near_concurrent(max_log10_cond: f64) -> impl Strategy<Value = Generated> {
        (any::<u64>(), 4.0..=max_log10_cond.max(4.0))
            .prop_map(|(s, lc)| super::near_concurrent(&mut rng(s), 10f64.powf(lc)))
    }

    /// [`super::random_rank_deficient`].
    pub fn rank_deficient() -> impl Strategy<Value = Generated> {
        any::<u64>().prop_map(|s| super::random_rank_deficient(&mut rng(s)))
    }

    /// [`super::random_rates`].
    pub fn rates() -> impl Strategy<Value = Vector6<f64>> {
        any::<u64>().prop_map(|s| super::random_rates(&mut rng(s)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic() {
        let a = well_spread(&mut rng(5));
        let b = well_spread(&mut rng(5));
        assert_eq!(a, b);
        let c = ill_conditioned(&mut rng(5), 1e6);
        assert_eq!(c, ill_conditioned(&mut rng(5), 1e6));
    }

    #[test]
    fn ill_conditioned_hits_target() {
        // The singular values are exact up to rounding in U S V^T (errors
        // ~ eps s_max), so s_min is accurate to ~eps sqrt(cond) relative:
        // 1e-12 at cond 1e8. Bound 1e-6 leaves room for the row scaling.
        let mut r = rng(11);
        for lc in 0..=10 {
            let target = 10f64.powi(lc);
            let g = ill_conditioned(&mut r, target);
            assert!(
                ((g.cond - target) / target).abs() < 1e-6,
                "{} vs {target}",
                g.cond
            );
            assert!((6..=12).contains(&g.problem.n()));
        }
    }

    #[test]
    fn near_concurrent_hits_target() {
        let mut r = rng(12);
        for lc in [4.0, 6.0, 8.0, 10.0] {
            let target = 10f64.powf(lc);
            let g = near_concurrent(&mut r, target);
            let ratio = g.cond / target;
            assert!(
                (1.0 / NEAR_CONCURRENT_FACTOR..=NEAR_CONCURRENT_FACTOR).contains(&ratio),
                "target {target:e}, got {:e}",
                g.cond
            );
        }
    }

    #[test]
    fn rank_deficient_families_have_their_rank() {
        let mut r = rng(13);
        let kinds = [
            Deficiency::Concurrent,
            Deficiency::MeetOneLine,
            Deficiency::RepeatedBeams { distinct: 1 },
            Deficiency::RepeatedBeams { distinct: 4 },
            Deficiency::RepeatedBeams { distinct: 5 },
            Deficiency::Svd { rank: 0 },
            Deficiency::Svd { rank: 2 },
            Deficiency::Svd { rank: 5 },
        ];
        for _ in 0..20 {
            for k in kinds {
                let g = rank_deficient(&mut r, k);
                let c = reference::condition(&g.problem).expect("valid input");
                assert_eq!(c.rank, g.rank, "{k:?}: {:?}", c.singular_values);
                assert!(g.cond > reference::MAX_COND, "{k:?}: {}", g.cond);
            }
        }
    }

    #[test]
    fn rates_span_decades() {
        let mut r = rng(14);
        let all: Vec<f64> = (0..500)
            .flat_map(|_| random_rates(&mut r).iter().copied().collect::<Vec<_>>())
            .collect();
        let zeros = all.iter().filter(|v| **v == 0.0).count();
        let small = all
            .iter()
            .filter(|v| v.abs() > 0.0 && v.abs() < 1e-3)
            .count();
        let large = all.iter().filter(|v| v.abs() > 1.0).count();
        let neg = all.iter().filter(|v| **v < 0.0).count();
        // 3000 draws: expected 375 zeros, 525 below 1e-3 (1/5 of 7/8), 525
        // above 1, 1312 negative; each bound is > 8 binomial std away.
        assert!(zeros > 250 && zeros < 500, "{zeros}");
        assert!(small > 350, "{small}");
        assert!(large > 350, "{large}");
        assert!(neg > 1100 && neg < 1525, "{neg}");
    }

    #[test]
    fn geometric_measurements_round_trip() {
        let g = well_spread(&mut rng(15));
        let m = g.measurements(sensor::DEFAULT_F0_HZ).expect("geometric");
        let p = m.to_problem(sensor::DEFAULT_F0_HZ).expect("valid");
        assert!((&p.h - &g.problem.h).amax() == 0.0);
        assert!((&p.y - &g.problem.y).amax() < 1e-15 * g.problem.y.amax().max(1e-300) * 4.0);
        assert!(ill_conditioned(&mut rng(1), 10.0)
            .measurements(20e6)
            .is_none());
    }
}
