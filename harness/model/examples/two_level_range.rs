//! The range of the core with the second factorization
//! (`core_model::two_level::run_two_level`, the next build's method in
//! place of the Newton step), against the core as built (`core_model::run`),
//! per family and decade of kappa: images; runs whose compares failed or
//! that broke down; clean as built; certified; clean (CERT alone, within
//! 1e-6 of the register image's float64 solution); the most passes of a
//! clean run; the worst error of a clean run; and unflagged runs beyond
//! 1e-6 (which a build must not have).
//!
//! `[BOOST=0] cargo run --release -p ivisnav-model --example two_level_range
//! [-- CASES [N]]` (default 3000 per family, N = 6; BOOST=0 leaves the
//! breakdowns as built). `RANKDEF=K`: K rank-deficient images instead (the
//! draws of `inverse_certificate`), none of which may be certified or end
//! unflagged. `EXACTG=1`: a study of a core whose G is not rounded (A
//! rounded once from the exact `H^T W [H | y]`, so within half an LSB of
//! the image: the certificate's d2 = 1), the method's runs only;
//! `EXACTG=2` likewise with A and b at 16 more fraction bits (words beyond
//! 48 bits: what a residual against the exact image would give);
//! `EXACTG=3` the same 16 bits with G rounded as built (`EXTRA=k`: k bits
//! instead of 16). `BOUND=1`: per
//! decade, the clean and the beyond-1e-6 runs per decade of the normwise
//! a-posteriori bound `|X|_inf 6 delta 2^-F (|x| + 1/6) / |x| / (1 - eta)`
//! (|X| from `|M^T| |Q| |M|`). `SHOW=1`: each unflagged run beyond 1e-6,
//! with its distance from the core's own (A, b) solution.
use ivisnav_model::cases;
use ivisnav_model::core_model::two_level::{self, Path};
use ivisnav_model::core_model::{self, CoreParams};
use ivisnav_model::reference;

/// The normal equations from an unrounded G: [A | b] rounded once from the
/// exact sums, at the built A shift rule (EXACTG).
fn exact_g(
    p: &CoreParams,
    inp: &core_model::CoreInput,
    extra: u32,
    round_g: bool,
) -> core_model::NormalEquations {
    let n = p.n;
    let w = |i: usize, j: usize| i128::from(if i <= j { inp.w[i][j] } else { inp.w[j][i] });
    let col = |k: usize, c: usize| i128::from(if c < 6 { inp.h[k][c] } else { inp.y[k] });
    // G at 62 fraction bits, [A | b] at 93
    // EXACTG=3: G rounded as built (to G_FRAC, back at 62 bits)
    let gsh = (62 - p.g_fmt().frac) as u32;
    let g: Vec<[i128; 7]> = (0..n)
        .map(|i| {
            std::array::from_fn(|c| {
                let v: i128 = (0..n).map(|k| w(i, k) * col(k, c)).sum();
                if round_g {
                    core_model::round_half_up(v, gsh) << gsh
                } else {
                    v
                }
            })
        })
        .collect();
    let sums: [[i128; 7]; 6] = std::array::from_fn(|j| {
        std::array::from_fn(|c| (0..n).map(|k| i128::from(inp.h[k][j]) * g[k][c]).sum())
    });
    let f0 = p.a_fmt().frac as u32;
    let words = sums.map(|r| r.map(|v| core_model::round_half_up(v, 93 - f0)));
    let len = words
        .iter()
        .flatten()
        .map(|&v| 128 - (v ^ (v >> 127)).leading_zeros())
        .max()
        .unwrap_or(0);
    let shift = 46u32.saturating_sub(len).min(core_model::A_SHIFT_MAX) + extra;
    let fine = |v: i128| core_model::round_half_up(v, 93 - f0 - shift);
    core_model::NormalEquations {
        a_eng: words.map(|r| std::array::from_fn(|c| r[c])),
        shift,
        a: sums.map(|r| std::array::from_fn(|c| fine(r[c]))),
        b: sums.map(|r| fine(r[6])),
    }
}

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    let boost = std::env::var("BOOST").map_or(true, |v| v != "0");
    let ev = std::env::var("EXACTG").unwrap_or_default();
    let exactg = ["1", "2", "3"].contains(&ev.as_str());
    let exact2 = ev == "2" || ev == "3";
    let exact3 = ev == "3";
    let bound = std::env::var("BOUND").is_ok_and(|v| v == "1");
    println!("N = {}, boost {boost}, exact G {exactg}", p.n);
    if let Some(kk) = std::env::var("RANKDEF")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        let (mut total, mut certified, mut singular, mut unflagged) = (0u64, 0u64, 0u64, 0u64);
        for k in 0..kk {
            let g = cases::generate(cases::case_seed(21, k), cases::CaseFamily::RankDeficient, 8);
            let pp = CoreParams {
                n: if g.problem.h.nrows() > 6 { 8 } else { 6 },
                ..p
            };
            let Ok(s) = ivisnav_model::quantize::quantize(&g.problem, pp.n) else {
                continue;
            };
            total += 1;
            let (out, path) = two_level::run_two_level(&pp, &s.input, boost);
            certified += u64::from(path == Path::Certified);
            singular += u64::from(out.flags.singular);
            unflagged += u64::from(!out.flags.any());
        }
        println!("rank-deficient: {total} images, certified {certified}, SINGULAR {singular}, unflagged {unflagged}");
        return;
    }
    for fam in cases::STUDY_FAMILIES {
        // [images, failed or broke down, clean as built, certified, clean,
        // max passes, unflagged beyond 1e-6]
        let mut t = [[0u32; 7]; 14];
        let mut worst = [0f64; 14];
        let mut bh = [[(0u32, 0u32); 20]; 14];
        for im in cases::study_images(fam, p.n, cases_n) {
            let d = im.decade();
            t[d][0] += 1;
            let Ok(rq) = reference::solve(&im.image) else {
                continue;
            };
            let err =
                |x: &[u32; 6]| cases::normwise(&x.map(|b| f64::from(f32::from_bits(b))), &rq.x);
            let built = core_model::run(&p, &im.input);
            let (out, path) = if exactg {
                let extra = std::env::var("EXTRA")
                    .ok()
                    .and_then(|v| v.parse().ok())
                    .unwrap_or(16);
                let ne = exact_g(&p, &im.input, if exact2 { extra } else { 0 }, exact3);
                let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
                let f = core_model::ldl_factors(&af, core_model::PIVOT_REL);
                let (pm, verdict) = core_model::inverse_from_factors(&f);
                if !verdict.singular && !verdict.nonpositive {
                    continue;
                }
                let f = if boost {
                    core_model::ldl_factors_boosted(&af, core_model::PIVOT_REL).map(|x| x.0)
                } else {
                    Some(f)
                };
                let tl = f.and_then(|f| two_level::second_factorization(&p, &ne, &f));
                let cert = tl.as_ref().is_some_and(|tl| {
                    two_level::column_bounds_with(&p, &ne, tl, 1)
                        .is_some_and(|(s, l)| s.iter().zip(&l).all(|(v, m)| v < m))
                });
                let mut flags = core_model::CoreFlags::default();
                let mut x = [0i128; 6];
                let mut passes = 0;
                if let (Some(tl), true) = (&tl, cert) {
                    passes = two_level::refine(
                        &p,
                        &ne,
                        tl,
                        two_level::TL_PASSES_MAX,
                        &mut x,
                        &mut flags,
                    );
                } else {
                    flags.uncertified = true;
                }
                flags.cert = true;
                let xo = x.map(|v| ivisnav_model::fixed::fix_to_f32(v, p.x_fmt()).0);
                let out = core_model::CoreOutput {
                    x: xo,
                    p: pm,
                    flags,
                    passes,
                };
                (
                    out,
                    if cert {
                        Path::Certified
                    } else {
                        Path::Fallback
                    },
                )
            } else {
                two_level::run_two_level(&p, &im.input, boost)
            };
            if path == Path::Plain {
                continue;
            }
            t[d][1] += 1;
            t[d][2] += u32::from(!built.flags.any() && err(&built.x) <= 1e-6);
            t[d][3] += u32::from(path == Path::Certified);
            let f = out.flags;
            let only_cert = !(f.singular || f.uncertified || f.ill_conditioned || f.overflow);
            let e = err(&out.x);
            if path == Path::Certified && only_cert && e <= 1e-6 {
                t[d][4] += 1;
                t[d][5] = t[d][5].max(out.passes as u32);
                worst[d] = worst[d].max(e);
            }
            t[d][6] += u32::from(only_cert && e > 1e-6);
            if only_cert && e > 1e-6 && std::env::var("SHOW").is_ok() {
                let xm = rq.x.iter().map(|v| v.abs()).fold(0f64, f64::max);
                let ne = core_model::normal_equations(&p, &im.input);
                let am = nalgebra::Matrix6::from_fn(|i, j| ne.a[i][j] as f64);
                let bv = nalgebra::Vector6::from_fn(|i, _| ne.b[i] as f64);
                let own = am.lu().solve(&bv).map_or(f64::NAN, |xs| {
                    cases::normwise(&out.x.map(|b| f64::from(f32::from_bits(b))), &xs)
                });
                println!(
                    "    beyond: 1e{d} k {} err {e:.2e} vs own {own:.2e} |x| {xm:.3e} passes {}",
                    im.index, out.passes
                );
            }
            // BOUND=1: the normwise a-posteriori bound on the distance of
            // the core's own solution from the image's, |X|_inf 6 delta
            // 2^-F (|x|_inf + 1/6) / |x|_inf / (1 - eta), with |X| from
            // |M^T| |Q| |M| (an upper bound of |M^T Q M|)
            if bound && path == Path::Certified && only_cert {
                let ne = core_model::normal_equations(&p, &im.input);
                let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
                let f = core_model::ldl_factors_boosted(&af, core_model::PIVOT_REL)
                    .map(|x| x.0)
                    .unwrap();
                let tl = two_level::second_factorization(&p, &ne, &f).unwrap();
                let (sums, lims) = two_level::column_bounds(&p, &ne, &tl).unwrap();
                let eta = (0..6)
                    .map(|c| sums[c] as f64 / lims[c] as f64)
                    .fold(0f64, f64::max);
                let mv = |i: usize, j: usize| (tl.m[i][j] as f64 * 2f64.powi(-tl.sm)).abs();
                let qv = |i: usize, j: usize| {
                    (tl.qfx[ivisnav_model::tri::tri_index(i.min(j), i.max(j))] as f64
                        * 2f64.powi(-8 * tl.q_q))
                    .abs()
                };
                let r1: [f64; 6] = std::array::from_fn(|k| (0..6).map(|l| mv(k, l)).sum());
                let r2: [f64; 6] = std::array::from_fn(|k| (0..6).map(|l| qv(k, l) * r1[l]).sum());
                let r3: [f64; 6] = std::array::from_fn(|j| (0..6).map(|k| mv(k, j) * r2[k]).sum());
                let xinf = r3.iter().copied().fold(0f64, f64::max);
                let fa = ne.fmt(&p).frac;
                let delta = two_level::a_err_d2(&p, ne.shift) as f64 / 2.0;
                let xo: [f64; 6] = out.x.map(|b| f64::from(f32::from_bits(b)));
                let xm = xo.iter().map(|v| v.abs()).fold(0f64, f64::max).max(1e-30);
                let bnd = xinf * 6.0 * delta * 2f64.powi(-fa) * (xm + 1.0 / 6.0) / xm / (1.0 - eta);
                let k = ((bnd.log10().floor() as i32) + 12).clamp(0, 19) as usize;
                if e <= 1e-6 {
                    bh[d][k].0 += 1;
                } else {
                    bh[d][k].1 += 1;
                }
            }
        }
        println!("{fam}: decade [images, failed compare or breakdown, clean as built, certified, clean, max passes, unflagged beyond 1e-6]  worst clean error");
        for (d, e) in t.iter().enumerate() {
            if e[0] > 0 {
                println!("  1e{d} {e:?} {:.2e}", worst[d]);
                if bound {
                    let v: Vec<String> = bh[d]
                        .iter()
                        .enumerate()
                        .filter(|(_, c)| c.0 + c.1 > 0)
                        .map(|(k, c)| format!("1e{}: {}/{}", k as i32 - 12, c.0, c.1))
                        .collect();
                    println!(
                        "     bound per decade (within 1e-6 / beyond): {}",
                        v.join(", ")
                    );
                }
            }
        }
    }
}
