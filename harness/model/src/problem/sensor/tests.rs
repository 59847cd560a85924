//! Unit tests of the measurement model: the sign convention of [`h_row`]
//! against the rigid-body velocity and the paper's form, the phase factor,
//! the portable sampler, and building and validating problems.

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
    let skew = nalgebra::Matrix3::new(0.0, -rho.z, rho.y, rho.z, 0.0, -rho.x, -rho.y, rho.x, 0.0);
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
