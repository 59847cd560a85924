//! Study for the certificate (docs/numerics.md, "The certificate (CERT)"):
//! on the full-rank runs whose pivot or variance compare failed, how many
//! other sufficient conditions for `P~ A` to be invertible would hold where
//! the core's 1-norm test does not. With `E = I - P~ A` (P~ = P_fx
//! 2^(-8 q_P), A the core's own A at the run's A shift, in float64 from
//! the exact integers; the core's margin for `A_img - A` is left out, so
//! these are upper counts):
//! - `|E|_1 < 1`, the built test's norm (column sums);
//! - `|E|_inf < 1` (row sums);
//! - `|E^2|_1 < 1` (so rho(E) < 1);
//! - `rho(|E|) < 1`, the best any diagonal scaling `|D^-1 E D|_1` can show
//!   (Perron-Frobenius: the infimum over positive diagonal D is rho(|E|));
//! - `rho(E) < 1`, what a test on E alone can show at best;
//! - `|I - w P~ A|_1 < 1` for a step `w = 2^-m` (m = 1, 2), or for any of
//!   w = 1, 1/2, 1/4: `w P~ A` invertible makes A invertible for any
//!   `w != 0`, and the built certificate's hardware forms it with the
//!   identity at `2^(S + m)` in place of `2^S`;
//! - `min_w |I - w P~ A|_1 < 1` over every real w (a golden-section search
//!   of the convex function; the best any single step can show);
//! - with `Eh = I - P~ A / 2`: `|Eh^2|_1 < 1`, `|E^4|_1 < 1` and `|Eh^4|_1
//!   < 1` (powers: each column of `E^k` is k products on the array).
//!
//! The core's certificate itself (`core_model::certified`) is printed
//! beside them.
//!
//! `cargo run --release -p ivisnav-model --example cert_norms [-- CASES [N]]`
//! (default 3000 per family, N = 6).
use ivisnav_model::cases;
use ivisnav_model::core_model;
use ivisnav_model::reference;
use nalgebra::Matrix6;
use std::collections::BTreeMap;

fn norm1(m: &Matrix6<f64>) -> f64 {
    (0..6)
        .map(|c| (0..6).map(|r| m[(r, c)].abs()).sum::<f64>())
        .fold(0f64, f64::max)
}

fn rho(m: &Matrix6<f64>) -> f64 {
    m.complex_eigenvalues()
        .iter()
        .map(|z| z.norm())
        .fold(0f64, f64::max)
}

/// `min_w f(w)` for the convex `f(w) = |I - w P~ A|_1` on (0, 4): a
/// golden-section search.
fn best_step(f: &dyn Fn(f64) -> f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut lo, mut hi) = (0.0, 4.0);
    for _ in 0..80 {
        let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if f(a) < f(b) {
            hi = b;
        } else {
            lo = a;
        }
    }
    f((lo + hi) / 2.0)
}

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    let n = p.n;
    // decade -> [failed compares with a finite P, certified, |E|_1, |E|_inf,
    // |E^2|_1, rho(|E|), rho(E), w = 1/2, w = 1/4, any w of 1, 1/2, 1/4, best w]
    let mut t: BTreeMap<usize, [u32; 14]> = BTreeMap::new();
    for fam in cases::STUDY_FAMILIES {
        for im in cases::study_images(fam, n, cases_n) {
            let (s, qp, kappa) = (&im, &im.image, im.kappa);
            if !kappa.is_finite() || kappa < 1e6 || reference::solve(qp).is_err() {
                continue;
            }
            let d = s.decade();
            let ne = core_model::normal_equations(&p, &s.input);
            let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
            let (pm, verdict) = core_model::ldl_inverse(&af);
            if verdict.nonpositive || !verdict.singular {
                continue;
            }
            let Some((q_p, pfx)) = core_model::p_fixed(&pm, p.x_fmt()) else {
                continue;
            };
            let sh = 8 * q_p + ne.fmt(&p).frac;
            let pmat =
                Matrix6::from_fn(|i, j| pfx[core_model::tri_index(i.min(j), i.max(j))] as f64);
            let amat = Matrix6::from_fn(|i, j| ne.a[i][j] as f64);
            let pa = pmat * amat * (2f64).powi(-sh);
            let e = Matrix6::identity() - pa;
            let ew = |w: f64| norm1(&(Matrix6::identity() - pa * w));
            let eh = Matrix6::identity() - pa * 0.5;
            let row = t.entry(d).or_default();
            row[0] += 1;
            let tests = [
                core_model::certified(&p, &ne, q_p, &pfx, core_model::p_e_max(&pm)),
                norm1(&e) < 1.0,
                norm1(&e.transpose()) < 1.0,
                norm1(&(e * e)) < 1.0,
                rho(&e.abs()) < 1.0,
                rho(&e) < 1.0,
                ew(0.5) < 1.0,
                ew(0.25) < 1.0,
                [1.0, 0.5, 0.25].iter().any(|&w| ew(w) < 1.0),
                best_step(&ew) < 1.0,
                norm1(&(eh * eh)) < 1.0,
                norm1(&(e * e * e * e)) < 1.0,
                norm1(&(eh * eh * eh * eh)) < 1.0,
            ];
            for (i, ok) in tests.into_iter().enumerate() {
                row[1 + i] += u32::from(ok);
            }
        }
    }
    println!(
        "N = {n}, the three families' sums: full-rank runs with a failed compare and a finite P"
    );
    println!("decade  runs  certified  |E|_1<1  |E|_inf<1  |E^2|_1<1  rho(|E|)<1  rho(E)<1  w=1/2  w=1/4  any w  best w  |Eh^2|_1<1  |E^4|_1<1  |Eh^4|_1<1");
    for (d, r) in &t {
        println!(
            "  1e{d:<3} {:>5} {:>10} {:>8} {:>10} {:>10} {:>11} {:>9} {:>6} {:>6} {:>6} {:>7} {:>11} {:>10} {:>11}",
            r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], r[9], r[10], r[11], r[12], r[13]
        );
    }
}
