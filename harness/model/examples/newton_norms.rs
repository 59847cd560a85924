//! Norms of `E' = I - P' A` after the Newton step (a study for the
//! certificate, docs/numerics.md, "The certificate (CERT)"): on the runs
//! whose pivot or variance compare failed, per decade of kappa, how many
//! have `|E'|_1 < 1` (the built test's norm, its margin left out),
//! `|E'|_inf < 1`, either, `|E'|_1 |E'|_inf < 1` (which bounds `|E'|_2^2`),
//! `|E'|_2 < 1`, `rho(E') < 1`, and the built certificate
//! (`core_model::certified`). P' is the step's (P~ where it is not
//! usable), A the core's own at the run's A shift, E' in f64 from the
//! exact integers.
//!
//! `cargo run --release -p ivisnav-model --example newton_norms [-- CASES [N]]`
//! (default 3000 per family, N = 6).
use ivisnav_model::cases;
use ivisnav_model::core_model;
use nalgebra::Matrix6;

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    let mut t = [[0u32; 8]; 14];
    for fam in cases::STUDY_FAMILIES {
        for im in cases::study_images(fam, p.n, cases_n) {
            let d = im.decade();
            let ne = core_model::normal_equations(&p, &im.input);
            let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
            let (pm, verdict) = core_model::ldl_inverse(&af);
            if verdict.nonpositive || !verdict.singular {
                continue;
            }
            let Some((q, pf)) = core_model::p_fixed(&pm, p.x_fmt()) else {
                continue;
            };
            let e0 = core_model::p_e_max(&pm);
            let u = core_model::p_bound(e0, q);
            let (pf2, e2) = match core_model::newton_inverse(&p, &ne, q, &pf, u) {
                Some(v) => (v, e0 + 1),
                None => (pf, e0),
            };
            let s = 8 * q + ne.fmt(&p).frac;
            let tri = |j: usize, l: usize| ivisnav_model::tri::tri_index(j.min(l), j.max(l));
            let e = Matrix6::from_fn(|j, c| {
                let cjc: i128 = (0..6).map(|l| pf2[tri(j, l)] * ne.a[l][c]).sum();
                let r = if j == c { cjc - (1i128 << s) } else { cjc };
                r as f64 * (2f64).powi(-s)
            });
            let n1 = (0..6)
                .map(|c| (0..6).map(|r| e[(r, c)].abs()).sum::<f64>())
                .fold(0f64, f64::max);
            let ni = (0..6)
                .map(|r| (0..6).map(|c| e[(r, c)].abs()).sum::<f64>())
                .fold(0f64, f64::max);
            let n2 = e.singular_values().max();
            let rho = e
                .complex_eigenvalues()
                .iter()
                .map(|z| z.norm())
                .fold(0f64, f64::max);
            let row = &mut t[d];
            row[0] += 1;
            row[1] += u32::from(n1 < 1.0);
            row[2] += u32::from(ni < 1.0);
            row[3] += u32::from(n1 < 1.0 || ni < 1.0);
            row[4] += u32::from(n1 * ni < 1.0);
            row[5] += u32::from(n2 < 1.0);
            row[6] += u32::from(rho < 1.0);
            row[7] += u32::from(core_model::certified(&p, &ne, q, &pf2, e2));
        }
    }
    println!("decade: failed-compare runs, |E'|_1<1, |E'|_inf<1, either, |E'|_1|E'|_inf<1, |E'|_2<1, rho<1, built cert");
    for (d, r) in t.iter().enumerate() {
        if r[0] > 0 {
            println!("  1e{d} {:?}", r);
        }
    }
}
