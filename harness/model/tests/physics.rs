//! The measurement model against an independent simulation of the rigid
//! motion: the range rate of each beam is the time derivative (central
//! difference) of the distance from the beacon's mount to the *material*
//! point of the plate under the beam, moved by the plate's translation and
//! rotation. No `h_row` and no `v + w x rho` formula is involved, so this
//! checks the sign convention of `H` and of the state.

use ivisnav_model::benchtop::{self, hits, plate_height, true_rates, N_SAMPLES, SAMPLE_RATE_HZ};
use ivisnav_model::reference;
use ivisnav_model::sensor::{phase_to_range_rate, Beacon, Measurements, DEFAULT_F0_HZ};
use nalgebra::{Matrix3, Vector3, Vector6};

/// Rotation by `theta` about +z (right-handed: +x towards +y).
fn rot_z(theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Rotation by angle |w| dt about w (Rodrigues).
fn rot(w: &Vector3<f64>, dt: f64) -> Matrix3<f64> {
    let th = w.norm() * dt;
    if th == 0.0 {
        return Matrix3::identity();
    }
    let k = w.normalize();
    let kx = Matrix3::new(0.0, -k.z, k.y, k.z, 0.0, -k.x, -k.y, k.x, 0.0);
    Matrix3::identity() + kx * th.sin() + kx * kx * (1.0 - th.cos())
}

/// Range rate of the material point `q` (at time 0, on a body whose origin
/// is `rc`) seen from `mount`, when the body moves with constant `v`, `w`:
/// `X(t) = rc + v t + R(w t) (q - rc)`.
fn fd_range_rate(
    mount: &Vector3<f64>,
    q: &Vector3<f64>,
    rc: &Vector3<f64>,
    v: &Vector3<f64>,
    w: &Vector3<f64>,
) -> f64 {
    // Central difference: truncation ~ dt^2 |d'''| / 6 (< 1e-12 m/s here),
    // rounding ~ eps |d| / dt = 2e-12 m/s for dt = 1e-4 s.
    let dt = 1e-4;
    let x = |t: f64| rc + v * t + rot(w, t) * (q - rc);
    ((x(dt) - mount).norm() - (x(-dt) - mount).norm()) / (2.0 * dt)
}

#[test]
fn rotation_helper_is_right_handed() {
    let r = rot(&Vector3::new(0.0, 0.0, 1.0), 0.3);
    assert!((r - rot_z(0.3)).amax() < 1e-15);
    let e = r * Vector3::x();
    assert!(e.y > 0.0);
}

fn measurements_from_motion(t: f64, x_true: &Vector6<f64>, f0: f64) -> Measurements {
    let h = plate_height(t);
    let rc = Vector3::new(0.0, 0.0, h);
    let v = Vector3::new(x_true[0], x_true[1], x_true[2]);
    let w = Vector3::new(x_true[3], x_true[4], x_true[5]);
    let k = phase_to_range_rate(f0);
    Measurements::new(
        hits(h)
            .iter()
            .map(|hit| Beacon {
                rhat: hit.rhat,
                rho: hit.rho,
                dphi: fd_range_rate(&hit.mount, &hit.q, &rc, &v, &w) / k,
                sigma: 1e-3,
            })
            .collect(),
    )
}

#[test]
fn benchtop_rates_are_recovered_from_rigid_motion() {
    // Finite-difference errors ~2e-12 m/s on y ~ 1e-2 m/s, amplified by
    // cond(A)^(1/2) ~ 60 (the square system's cond(H)) to ~1e-10 relative;
    // bound 1e-7 relative to |x|. A sign error in any column of H gives
    // O(1) errors.
    for i in (0..N_SAMPLES).step_by(50) {
        let t = i as f64 / SAMPLE_RATE_HZ;
        let x_true = true_rates(t);
        if x_true.norm() == 0.0 {
            continue;
        }
        let m = measurements_from_motion(t, &x_true, DEFAULT_F0_HZ);
        let sol = reference::solve(&m.to_problem(DEFAULT_F0_HZ).expect("valid")).expect("solvable");
        assert!(
            (sol.x - x_true).norm() < 1e-7 * x_true.norm(),
            "t={t}: {:?} vs {:?}",
            sol.x,
            x_true
        );
    }
}

#[test]
fn all_six_rates_are_recovered_from_rigid_motion() {
    // The same check with all six rates nonzero, on the bench-top geometry,
    // so the four channels that the manoeuvre leaves at zero are tested too.
    let x_true = Vector6::new(0.03, -0.02, 0.05, 0.1, -0.15, 0.2);
    let m = measurements_from_motion(0.5, &x_true, DEFAULT_F0_HZ);
    let sol = reference::solve(&m.to_problem(DEFAULT_F0_HZ).expect("valid")).expect("solvable");
    for c in 0..6 {
        assert!(
            (sol.x[c] - x_true[c]).abs() < 1e-7 * x_true.norm(),
            "channel {c}: {} vs {}",
            sol.x[c],
            x_true[c]
        );
    }
}

#[test]
fn generated_dphi_matches_rigid_motion() {
    // The committed data's noise-free phase rates equal the finite-difference
    // ones to the finite-difference accuracy (2e-12 m/s -> 2e-12 rad/s).
    let set = benchtop::generate_with(0, DEFAULT_F0_HZ, false);
    for s in set.samples.iter().step_by(97) {
        let m = measurements_from_motion(s.t, &s.truth, DEFAULT_F0_HZ);
        for (a, b) in s.measurements.beacons.iter().zip(&m.beacons) {
            assert!(
                (a.dphi - b.dphi).abs() < 1e-10,
                "t={}: {} vs {}",
                s.t,
                a.dphi,
                b.dphi
            );
        }
    }
}
