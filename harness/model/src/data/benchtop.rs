//! The bench-top data set: geometry, manoeuvre, noise and the generator of
//! `vectors/benchtop.csv` and `vectors/benchtop_truth.csv`.
//!
//! The paper's bench-top experiment moves a projection plate along the
//! sensor's z axis and rotates it about z, seen by six beacons whose
//! calibrated directions are its Table I. This module rebuilds a physically
//! plausible version of it (all numbers are documented in
//! `vectors/README.md`):
//!
//! - **Body frame**: origin at the centre of the beacon mount ring, z along
//!   the ring axis, towards the plate.
//! - **Beacons**: the Table I directions, normalised (the published vectors
//!   have norms 0.9658 to 1.0355). The mounts sit on a ring of radius
//!   [`MOUNT_RING_RADIUS`] in the plane z = 0, each 60 degrees of azimuth
//!   away from its beam's azimuth, alternately behind and ahead (see
//!   [`MOUNTS`]), so the beams have moments about z and `w_z` is observable. With all beams from the origin,
//!   `rho_i x r_i = -r_c x r_i` and `H` would have rank 3; with radial beams
//!   from the ring (every beam meeting the z axis) `w_z` would be
//!   unobservable (rank 5).
//! - **Plate (landing base)**: the plane z = h(t), normal to z, with its
//!   origin `r_c = (0, 0, h)` on the body z axis; h(0) = [`PLATE_HEIGHT_0`].
//!   The beams rise at only 7.1 to 8.4 degrees, so they hit the plate at
//!   about 8 h from the axis: the plate is a disc of radius
//!   [`PLATE_RADIUS`]. Beam `i` hits at `q_i = p_i + k_i r_i`,
//!   `k_i = (h - p_iz) / r_iz`, and `rho_i = q_i - r_c` (so `rho_iz = 0`).
//! - **Manoeuvre**: `v = (0, 0, v_z(t))` (velocity of the plate origin) and
//!   `w = (0, 0, w_z(t))` (the plate spins about its own axis), both made of
//!   quintic smoothstep ramps between plateaus, of opposite signs so both
//!   signs are exercised; `v_z` integrates to zero, so the plate returns to
//!   h(0). The plate height, and hence every `rho_i`, follows the exact
//!   integral of `v_z`.
//! - **Measurements**: the Doppler-type range rate of the material point of
//!   the plate under each beam, `y_i = r_i . (v + w x rho_i)` (the paper's
//!   model; note that a plate spinning in its own plane does not change any
//!   geometric range, only this projected velocity), as a phase rate
//!   `dphi_i = y_i 4 pi f0 / c`, plus Gaussian noise of standard deviation
//!   `sigma_i`, proportional to the beam length ([`SIGMA_RANGE_RATE_1M`] at
//!   1 m).
//!
//! Everything is computed with IEEE `+ - * / sqrt` only (no `sin`, `cos`,
//! `exp` or platform `ln`), so the files are bit-identical on every machine.

use crate::csvio::{self, TruthRow};
use crate::sensor::{self, Measurements, DEFAULT_F0_HZ};
use nalgebra::{Vector3, Vector6};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The calibrated beam directions of the paper's Table I (not unit length).
pub const TABLE_I: [[f64; 3]; 6] = [
    [0.87264, 0.4977, 0.1367],
    [0.8927, -0.5082, 0.1304],
    [-0.0007, -0.9915, 0.1372],
    [-0.8586, -0.4957, 0.1391],
    [-0.8168, 0.4957, 0.1412],
    [0.0001, 0.9999, 0.1249],
];

/// Radius of the beacon mount ring, m.
pub const MOUNT_RING_RADIUS: f64 = 0.15;

const S60: f64 = 0.866_025_403_784_438_6; // sin 60 deg = sqrt(3)/2

/// Mount positions `p_i`, m: the corners of a regular hexagon of radius
/// 0.15 m in the plane z = 0, at azimuths -30, 30, -150, -90, 90, 150
/// degrees for beacons 1 to 6. Each mount is 60 degrees of azimuth away from
/// its beam's azimuth (about 30, -30, -90, -150, 150, 90 degrees),
/// alternately behind (odd beacons) and ahead (even beacons), so beams 1-2,
/// 3-4 and 5-6 cross in plan view. The alternation matters: six beams that
/// are copies of one another under the hexagon's rotation lie on one
/// hyperboloid (a regulus), whose lines span only 3 of the 6 dimensions of
/// `H`; a same-handed pinwheel gives cond(H^T W H) ~ 6e8.
pub const MOUNTS: [[f64; 3]; 6] = [
    [S60 * MOUNT_RING_RADIUS, -0.5 * MOUNT_RING_RADIUS, 0.0],
    [S60 * MOUNT_RING_RADIUS, 0.5 * MOUNT_RING_RADIUS, 0.0],
    [-S60 * MOUNT_RING_RADIUS, -0.5 * MOUNT_RING_RADIUS, 0.0],
    [0.0, -MOUNT_RING_RADIUS, 0.0],
    [0.0, MOUNT_RING_RADIUS, 0.0],
    [-S60 * MOUNT_RING_RADIUS, 0.5 * MOUNT_RING_RADIUS, 0.0],
];

/// Initial (and final) plate height above the mount plane, m.
pub const PLATE_HEIGHT_0: f64 = 0.12;

/// Radius of the plate disc, m (the beams hit it 0.90 to 1.34 m from the
/// axis over the manoeuvre).
pub const PLATE_RADIUS: f64 = 1.5;

/// Sample rate, Hz.
pub const SAMPLE_RATE_HZ: f64 = 1000.0;

/// Number of samples (2 s at 1 kHz).
pub const N_SAMPLES: usize = 2000;

/// Plateau speed of `v_z`, m/s.
pub const VZ_PEAK: f64 = 0.05;

/// Plateau rate of `w_z`, rad/s.
pub const WZ_PEAK: f64 = 0.2;

/// Range-rate noise standard deviation for a 1 m beam, m/s; beam `i` has
/// `sigma_y,i = SIGMA_RANGE_RATE_1M * k_i / (1 m)`.
pub const SIGMA_RANGE_RATE_1M: f64 = 1.0e-3;

/// The seed of the committed vectors.
pub const DEFAULT_SEED: u64 = 2021;

/// A sample "moves" in a channel when the true rate is at least this
/// fraction of the channel's peak (used for percentage errors).
pub const MOVING_FRACTION: f64 = 0.5;

/// A ramp of a piecewise profile: from `v0` at `t0` to `v1` at `t1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ramp {
    /// Start of the ramp, s.
    pub t0: f64,
    /// End of the ramp, s.
    pub t1: f64,
    /// Value at `t0` (m/s for `v_z`, rad/s for `w_z`).
    pub v0: f64,
    /// Value at `t1` (m/s for `v_z`, rad/s for `w_z`).
    pub v1: f64,
}

/// `v_z(t)`: 0, up to +V over [0.10, 0.30] s, down to -V over [0.80, 1.20],
/// back to 0 over [1.70, 1.90]. Integrates to zero.
pub const VZ_PROFILE: [Ramp; 3] = [
    Ramp {
        t0: 0.10,
        t1: 0.30,
        v0: 0.0,
        v1: VZ_PEAK,
    },
    Ramp {
        t0: 0.80,
        t1: 1.20,
        v0: VZ_PEAK,
        v1: -VZ_PEAK,
    },
    Ramp {
        t0: 1.70,
        t1: 1.90,
        v0: -VZ_PEAK,
        v1: 0.0,
    },
];

/// `w_z(t)`: 0, up to +W over [0.20, 0.50] s, down to -W over [1.00, 1.40],
/// back to 0 over [1.80, 1.95].
pub const WZ_PROFILE: [Ramp; 3] = [
    Ramp {
        t0: 0.20,
        t1: 0.50,
        v0: 0.0,
        v1: WZ_PEAK,
    },
    Ramp {
        t0: 1.00,
        t1: 1.40,
        v0: WZ_PEAK,
        v1: -WZ_PEAK,
    },
    Ramp {
        t0: 1.80,
        t1: 1.95,
        v0: -WZ_PEAK,
        v1: 0.0,
    },
];

/// Quintic smoothstep `6u^5 - 15u^4 + 10u^3` on [0, 1] (C2 at both ends).
pub fn smoothstep(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    u * u * u * (u * (6.0 * u - 15.0) + 10.0)
}

/// `int_0^u smoothstep = u^6 - 3u^5 + 5u^4 / 2`.
fn smoothstep_integral(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    let u4 = u * u * u * u;
    u4 * (u * (u - 3.0) + 2.5)
}

/// The value of a piecewise profile (ramps in time order, constant
/// between them, `ramps[0].v0` before the first).
pub fn profile(ramps: &[Ramp], t: f64) -> f64 {
    let mut v = ramps.first().map_or(0.0, |r| r.v0);
    for r in ramps {
        if t <= r.t0 {
            break;
        }
        v = r.v0 + (r.v1 - r.v0) * smoothstep((t - r.t0) / (r.t1 - r.t0));
    }
    v
}

/// The exact integral of a profile from 0 to `t` (ramps start after 0).
pub fn profile_integral(ramps: &[Ramp], t: f64) -> f64 {
    let mut acc = 0.0;
    let mut v = ramps.first().map_or(0.0, |r| r.v0);
    let mut last = 0.0;
    for r in ramps {
        if t <= r.t0 {
            break;
        }
        acc += v * (r.t0 - last);
        let d = r.t1 - r.t0;
        let u = (t - r.t0) / d;
        let te = t.min(r.t1);
        acc += r.v0 * (te - r.t0) + (r.v1 - r.v0) * d * smoothstep_integral(u);
        v = r.v1;
        last = r.t1;
        if t <= r.t1 {
            return acc;
        }
    }
    acc + v * (t - last)
}

/// The true state `[0, 0, v_z, 0, 0, w_z]` at time `t`.
pub fn true_rates(t: f64) -> Vector6<f64> {
    Vector6::new(
        0.0,
        0.0,
        profile(&VZ_PROFILE, t),
        0.0,
        0.0,
        profile(&WZ_PROFILE, t),
    )
}

/// Plate height at time `t`: `h(0) + int_0^t v_z`.
pub fn plate_height(t: f64) -> f64 {
    PLATE_HEIGHT_0 + profile_integral(&VZ_PROFILE, t)
}

/// The normalised Table I directions.
pub fn directions() -> [Vector3<f64>; 6] {
    TABLE_I.map(|d| Vector3::new(d[0], d[1], d[2]).normalize())
}

/// The mount positions as vectors.
pub fn mounts() -> [Vector3<f64>; 6] {
    MOUNTS.map(|p| Vector3::new(p[0], p[1], p[2]))
}

/// Where one beam hits the plate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Mount `p_i`, m.
    pub mount: Vector3<f64>,
    /// Unit direction `r_i`.
    pub rhat: Vector3<f64>,
    /// Beam length `k_i`, m.
    pub range: f64,
    /// Hit point `q_i`, m (body frame).
    pub q: Vector3<f64>,
    /// `rho_i = q_i - r_c`, m.
    pub rho: Vector3<f64>,
}

/// Beams from `mounts` along `dirs` hitting the plane z = `h`, whose origin
/// is `(0, 0, h)`. Every direction must point up (`r_z > 0`) and every
/// mount lie below `h`.
pub fn hits_on_plate(mounts: &[Vector3<f64>], dirs: &[Vector3<f64>], h: f64) -> Vec<Hit> {
    mounts
        .iter()
        .zip(dirs)
        .map(|(p, r)| {
            let range = (h - p.z) / r.z;
            let qx = p.x + range * r.x;
            let qy = p.y + range * r.y;
            Hit {
                mount: *p,
                rhat: *r,
                range,
                q: Vector3::new(qx, qy, h),
                rho: Vector3::new(qx, qy, 0.0),
            }
        })
        .collect()
}

/// The bench-top hits for plate height `h`.
pub fn hits(h: f64) -> Vec<Hit> {
    hits_on_plate(&mounts(), &directions(), h)
}

/// One sample of the data set.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchtopSample {
    /// Sample id, 0-based: `t = sample / SAMPLE_RATE_HZ`.
    pub sample: u64,
    /// Time, s.
    pub t: f64,
    /// Plate height h(t), m.
    pub plate_height: f64,
    /// The six beacon measurements (sensor level) of this sample.
    pub measurements: Measurements,
    /// True `[vx, vy, vz, wx, wy, wz]`.
    pub truth: Vector6<f64>,
}

/// The bench-top data set.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchtopSet {
    /// Seed of the noise RNG ([`rng_for_seed`]); unused when `noisy` is false.
    pub seed: u64,
    /// Modulation frequency used for `dphi`, Hz.
    pub f0: f64,
    /// Whether noise was added.
    pub noisy: bool,
    /// The [`N_SAMPLES`] samples, in time order.
    pub samples: Vec<BenchtopSample>,
}

/// The RNG of a seed: ChaCha8 keyed with the seed's little-endian bytes
/// (not `seed_from_u64`, whose expansion is not a documented stable format).
pub fn rng_for_seed(seed: u64) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    ChaCha8Rng::from_seed(key)
}

/// The committed data set: [`generate_with`] at [`DEFAULT_F0_HZ`] with noise.
pub fn generate(seed: u64) -> BenchtopSet {
    generate_with(seed, DEFAULT_F0_HZ, true)
}

/// Generate the data set for a seed and modulation frequency `f0` (Hz);
/// `noisy = false` gives exact phase rates (the seed is then unused).
pub fn generate_with(seed: u64, f0: f64, noisy: bool) -> BenchtopSet {
    let mut rng = rng_for_seed(seed);
    let k = sensor::phase_to_range_rate(f0);
    let samples = (0..N_SAMPLES)
        .map(|i| {
            let t = i as f64 / SAMPLE_RATE_HZ;
            let h = plate_height(t);
            let truth = true_rates(t);
            let hs = hits(h);
            let geometry: Vec<_> = hs.iter().map(|x| (x.rhat, x.rho)).collect();
            let sigmas: Vec<f64> = hs
                .iter()
                .map(|x| SIGMA_RANGE_RATE_1M * x.range / k)
                .collect();
            let rng_opt = if noisy { Some(&mut rng) } else { None };
            let measurements =
                sensor::simulate_with_sigmas(&geometry, &truth, f0, &sigmas, rng_opt);
            BenchtopSample {
                sample: i as u64,
                t,
                plate_height: h,
                measurements,
                truth,
            }
        })
        .collect();
    BenchtopSet {
        seed,
        f0,
        noisy,
        samples,
    }
}

/// Whether channel `c` (0..6) of a true state is "moving": `|x_c| >=
/// MOVING_FRACTION * peak` for the two excited channels; never for the
/// four that are zero.
pub fn is_moving(truth: &Vector6<f64>, c: usize) -> bool {
    match c {
        2 => truth[2].abs() >= MOVING_FRACTION * VZ_PEAK,
        5 => truth[5].abs() >= MOVING_FRACTION * WZ_PEAK,
        _ => false,
    }
}

impl BenchtopSet {
    /// `(sample, measurements)` pairs, as read back from the sensor CSV.
    pub fn sensor_samples(&self) -> Vec<(u64, Measurements)> {
        self.samples
            .iter()
            .map(|s| (s.sample, s.measurements.clone()))
            .collect()
    }

    /// Truth rows.
    pub fn truth_rows(&self) -> Vec<TruthRow> {
        self.samples
            .iter()
            .map(|s| TruthRow {
                sample: s.sample,
                t: s.t,
                x: s.truth,
            })
            .collect()
    }

    /// The exact text of `vectors/benchtop.csv`.
    pub fn sensor_csv(&self) -> String {
        csvio::sensor_csv_string(&self.sensor_samples())
    }

    /// The exact text of `vectors/benchtop_truth.csv`.
    pub fn truth_csv(&self) -> String {
        csvio::truth_csv_string(&self.truth_rows())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference;

    #[test]
    fn directions_are_normalised_table_i() {
        for (d, raw) in directions().iter().zip(TABLE_I.iter()) {
            assert!((d.norm() - 1.0).abs() < 1e-15);
            let r = Vector3::new(raw[0], raw[1], raw[2]);
            assert!((d - r / r.norm()).norm() < 1e-15);
            // Published norms are 0.9658 to 1.0355 (README): within 4% of 1.
            assert!((r.norm() - 1.0).abs() < 0.04, "{}", r.norm());
        }
    }

    #[test]
    fn profiles_are_smooth_and_integrate() {
        // Integral against a fine midpoint rule (error ~ dt^2 |v''| T / 24 <
        // 1e-12 for dt = 1e-5 s, |v''| < 0.05 * 5.8 / 0.2^2 = 7.2 m/s^3).
        let n = 200_000;
        let dt = 2.0 / n as f64;
        let mut acc = 0.0;
        for i in 0..n {
            let t = (i as f64 + 0.5) * dt;
            acc += profile(&VZ_PROFILE, t) * dt;
            if i % 1000 == 999 {
                let te = (i + 1) as f64 * dt;
                let exact = profile_integral(&VZ_PROFILE, te);
                assert!((acc - exact).abs() < 1e-10, "t={te}: {acc} vs {exact}");
            }
        }
        // The plate returns to h0 and stays between h0 and h0 + 0.7375 V.
        assert!((plate_height(2.0) - PLATE_HEIGHT_0).abs() < 1e-15);
        let hmax = (0..N_SAMPLES)
            .map(|i| plate_height(i as f64 / SAMPLE_RATE_HZ))
            .fold(0.0, f64::max);
        assert!(
            (hmax - (PLATE_HEIGHT_0 + 0.7375 * VZ_PEAK)).abs() < 1e-6,
            "{hmax}"
        );
        // Plateaus and zeros.
        assert_eq!(true_rates(0.5)[2], VZ_PEAK);
        assert_eq!(true_rates(1.5)[2], -VZ_PEAK);
        assert_eq!(true_rates(0.7)[5], WZ_PEAK);
        assert_eq!(true_rates(1.6)[5], -WZ_PEAK);
        assert_eq!(true_rates(0.05), Vector6::zeros());
        assert_eq!(true_rates(1.99), Vector6::zeros());
        // Continuity with zero slope at the ramp ends: over +-1e-6 s the
        // change is ~ v'' dt^2 / 2 < 7.2 * 1e-12 / 2 (values within 1e-15).
        for prof in [&VZ_PROFILE, &WZ_PROFILE] {
            for r in prof.iter() {
                for t in [r.t0, r.t1] {
                    let (a, b) = (profile(prof, t - 1e-6), profile(prof, t + 1e-6));
                    assert!((a - b).abs() < 1e-11, "t={t}: {a} vs {b}");
                }
            }
        }
    }

    #[test]
    fn hits_lie_on_the_plate() {
        for h in [PLATE_HEIGHT_0, PLATE_HEIGHT_0 + 0.7375 * VZ_PEAK] {
            for x in hits(h) {
                // q = p + k r exactly reaches z = h (to rounding).
                let q = x.mount + x.rhat * x.range;
                assert!((q - x.q).norm() < 1e-14);
                assert!(x.rho.xy().norm() < PLATE_RADIUS);
                assert!(x.range > 0.8 && x.range < 1.3, "{}", x.range);
            }
        }
    }

    #[test]
    fn geometry_is_full_rank() {
        // Condition numbers documented in vectors/README.md.
        let p = generate_with(0, DEFAULT_F0_HZ, false).samples[0]
            .measurements
            .to_problem(DEFAULT_F0_HZ)
            .expect("valid");
        let c = reference::condition(&p).expect("valid");
        assert_eq!(c.rank, 6);
        assert!(c.raw < 1e12, "{}", c.raw);
    }
}
