//! Another screen threshold for the Newton step (a study): a run whose
//! compares pass at the built threshold (`core_model::PIVOT_REL`, 2^-19;
//! it was 2^-21 when this study chose it) but fail at 2^-T takes the
//! Newton step and the certificate as a failed compare does
//! (`core_model::run_from_inverse` with a `singular` verdict), so that its
//! refinement contracts by rho(E)^2 a pass (so T < 19, a threshold above
//! the built one, triggers runs; `adaptive_range` with `TINY=T` models a
//! core built at 2^-T outright, lower thresholds included). `SOFT=nocert`: the
//! certificate's verdict on such a run is ignored (no flag; not built, it
//! would need a STATUS bit to tell the run's path). `BASE=B`: the core
//! compared against is built at 2^-B (`BASE=21`: the core before the
//! screen moved, the comparison that chose 2^-19). Per family and decade of
//! kappa: images, clean as built, clean with the trigger, runs triggered,
//! runs clean as built and not with it, the largest CYCLES as built and
//! with it, and the mean CYCLES as built and with it.
//!
//! `[BASE=B] cargo run --release -p ivisnav-model --example soft_trigger [-- CASES
//! [N [ITERS_MAX [T]]]]` (default 3000 per family, N = 6, 20, T = 18).
use ivisnav_model::cases;
use ivisnav_model::core_model::{self, CoreFlags, CoreOutput};
use ivisnav_model::fpe;
use ivisnav_model::reference;

/// No flag, and x within 1e-6 of the register image's float64 solution.
fn clean(out: &CoreOutput, image: &ivisnav_model::sensor::Problem) -> bool {
    if out.flags.any() {
        return false;
    }
    let xf = out.x.map(|b| f64::from(f32::from_bits(b)));
    reference::solve(image).is_ok_and(|rq| cases::normwise(&xf, &rq.x) <= 1e-6)
}

/// The triggered run with the certificate's verdict ignored: P' when the
/// step is usable, the pass limit of a run with CERT, no flag from CERT.
fn soft_no_cert(
    p: &core_model::CoreParams,
    ne: &core_model::NormalEquations,
    pm: &[u32; 21],
) -> Option<CoreOutput> {
    let (q_p, mut pfx) = core_model::p_fixed(pm, p.x_fmt())?;
    let e_max = core_model::p_e_max(pm);
    if let Some(p2) = core_model::newton_inverse(p, ne, q_p, &pfx, core_model::p_bound(e_max, q_p))
    {
        pfx = p2;
    }
    let mut flags = CoreFlags {
        cert: true,
        ..CoreFlags::default()
    };
    let lp = core_model::CoreParams {
        max_iters: core_model::pass_limit(p, &flags),
        ..*p
    };
    let mut x = [0i128; 6];
    let passes = core_model::refine(&lp, ne, (q_p, &pfx), &mut x, 0, 0, &mut flags);
    Some(CoreOutput {
        x: x.map(|v| ivisnav_model::fixed::fix_to_f32(v, p.x_fmt()).0),
        p: *pm,
        flags,
        passes,
    })
}

fn main() {
    let (cases_n, p) = cases::study_args(3000);
    let t_exp = cases::study_arg(4, 18) as i32;
    // SOFT=nocert: a failed certificate of a triggered run raises no flag
    // (its compares passed) and its refinement uses P' when usable
    let ignore_cert = std::env::var("SOFT").is_ok_and(|v| v == "nocert");
    let tiny = (2f32).powi(-t_exp).to_bits();
    // BASE=B: the core compared against is built at 2^-B instead of
    // PIVOT_REL (BASE=21 reproduces the study that chose 2^-19)
    let base = std::env::var("BASE")
        .ok()
        .and_then(|v| v.parse::<i32>().ok())
        .map_or(core_model::PIVOT_REL, |b| (2f32).powi(-b).to_bits());
    let inv_len = fpe::programs()
        .ok()
        .and_then(|v| v.iter().find(|s| s.name == "inv").map(|s| s.len()))
        .unwrap_or(0);
    println!(
        "N = {}, ITERS_MAX = {}, soft threshold 2^-{t_exp}",
        p.n, p.max_iters
    );
    for fam in cases::STUDY_FAMILIES {
        let mut t = [[0u64; 9]; 14];
        for im in cases::study_images(fam, p.n, cases_n) {
            let d = im.decade();
            t[d][0] += 1;
            let built = core_model::run_with(&p, &im.input, base);
            let cyc = |o: &CoreOutput| {
                core_model::latency(&p, &im.input, o, inv_len)
                    + u64::from(core_model::START_TO_PULSE)
            };
            let built_clean = clean(&built, &im.image);
            t[d][1] += u64::from(built_clean);
            t[d][5] = t[d][5].max(cyc(&built));
            t[d][7] += cyc(&built);
            let ne = core_model::normal_equations(&p, &im.input);
            let af = core_model::a_binary32(&ne.a_eng, p.a_fmt());
            let (pm, hard) = core_model::ldl_inverse_with(&af, base);
            let (_, soft) = core_model::ldl_inverse_with(&af, tiny);
            let out = if !hard.nonpositive && !hard.singular && soft.singular {
                t[d][3] += 1;
                let v = core_model::Verdict {
                    singular: true,
                    nonpositive: false,
                };
                let full = core_model::run_from_inverse(&p, &ne, &pm, v).0;
                if ignore_cert {
                    soft_no_cert(&p, &ne, &pm).unwrap_or(full)
                } else {
                    full
                }
            } else {
                built.clone()
            };
            if built_clean && !clean(&out, &im.image) {
                println!(
                    "  lost: kappa {:.2e} built {} passes {} -> {} passes {}",
                    im.kappa,
                    built.flags.status(),
                    built.passes,
                    out.flags.status(),
                    out.passes
                );
            }
            let ok = clean(&out, &im.image);
            t[d][2] += u64::from(ok);
            t[d][4] += u64::from(built_clean && !ok);
            t[d][6] = t[d][6].max(cyc(&out));
            t[d][8] += cyc(&out);
        }
        println!("{fam}: decade [cases, clean built, clean soft, triggered, lost, max CYCLES built, soft], mean CYCLES built, soft");
        for (d, e) in t.iter().enumerate() {
            if e[0] > 0 {
                let mean = |k: usize| e[k] as f64 / e[0] as f64;
                println!("  1e{d} {:?} {:.1} {:.1}", &e[..7], mean(7), mean(8));
            }
        }
    }
}
