//! Random core cases and their checks: the one copy shared by the property
//! test `harness/sim/tests/core_proptest.rs` and the `ivisnav fuzz` campaign.
//!
//! It owns:
//! - the six case families ([`CaseFamily`]) and [`generate`], which draws a
//!   problem of at most `nmax` rows from one of them;
//! - the campaign seed derivation ([`case_seed`], [`case_family`],
//!   [`case_wide_build`]): case `i` of a campaign with seed `S` depends on
//!   `(S, i)` only;
//! - the error bound of docs/numerics.md ("Error bounds"), [`error_bound`];
//! - [`check`]: RTL register image against the bit-true model (bit for bit),
//!   no NaN, zero outputs and a documented flag word when there is no
//!   answer (SINGULAR, checked against float64's cond_2, or a breakdown), a
//!   flag on rank-deficient cases, and
//!   the estimate against the f64 reference of the quantized register image
//!   within the bound. It returns what happened ([`Outcome`]) or why the case
//!   failed ([`CheckFailure`]);
//! - the range studies' draws and measures (`examples/`): [`study_images`],
//!   [`study_args`], [`study_arg`], [`normwise`].

use crate::core_model::{self, CoreInput, CoreOutput, CoreParams};
use crate::fp32;
use crate::generators::{self, rng, Generated};
use crate::reference;
use crate::sensor::Problem;
use rand::Rng;

/// A family of random cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CaseFamily {
    /// [`generators::well_spread`]: equilibrated cond at most 1e4.
    WellSpread,
    /// [`generators::ill_conditioned`] with cond from 1e1 to 1e8.
    IllConditioned,
    /// [`generators::random_rank_deficient`]: must raise a flag.
    RankDeficient,
    /// Full scale and overflowing: cond 1e8 and a large rate in the weak
    /// direction (y times 1e3). (In practice nearly always flagged, ILL_COND
    /// or a breakdown: cond 1e8 is far beyond the 2^19 threshold.)
    FullScale,
    /// [`generators::weight_spread`]: weights spread over 2 to 8 decades,
    /// the precise beacons nearly blind to one state component. Held to the
    /// bound like the others: the driver's power-of-two row scaling keeps
    /// H^T W H in the fixed-point range (without it, 1593 of 2647 solved
    /// cases of a 20,000-case campaign were above the bound, the worst by
    /// 7e5).
    WeightSpread,
    /// [`generators::paper_like`]: the paper's bench geometry (Table I
    /// directions with a jitter, lever arms of 0.1 to 0.5 m), cond_eq from
    /// about 1e2 to beyond 1e8, so many cases are flagged.
    PaperLike,
}

impl CaseFamily {
    /// All families, in index order.
    pub const ALL: [CaseFamily; 6] = [
        CaseFamily::WellSpread,
        CaseFamily::IllConditioned,
        CaseFamily::RankDeficient,
        CaseFamily::FullScale,
        CaseFamily::WeightSpread,
        CaseFamily::PaperLike,
    ];

    /// The family of an index 0..6 (the proptest's `family` draw).
    pub fn from_index(i: u8) -> Option<CaseFamily> {
        CaseFamily::ALL.get(usize::from(i)).copied()
    }

    /// Index 0..6.
    pub fn index(self) -> u8 {
        self as u8
    }

    /// Lower-case name, as in file names and reports.
    pub fn name(self) -> &'static str {
        match self {
            CaseFamily::WellSpread => "well_spread",
            CaseFamily::IllConditioned => "ill_conditioned",
            CaseFamily::RankDeficient => "rank_deficient",
            CaseFamily::FullScale => "full_scale",
            CaseFamily::WeightSpread => "weight_spread",
            CaseFamily::PaperLike => "paper_like",
        }
    }

    /// The family of a name from [`CaseFamily::name`].
    pub fn from_name(s: &str) -> Option<CaseFamily> {
        CaseFamily::ALL.into_iter().find(|f| f.name() == s)
    }
}

impl std::fmt::Display for CaseFamily {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A problem of at most `nmax` rows (and at least 6) from `family`, drawn
/// from `seed` (draws with more rows are discarded and redrawn).
pub fn generate(seed: u64, family: CaseFamily, nmax: usize) -> Generated {
    generate_rows(seed, family, 6, nmax)
}

/// A problem with `min_rows..=max_rows` rows (clamped to the generators'
/// 6..=12) from `family`, drawn from `seed`; draws outside the range are
/// discarded and redrawn.
pub fn generate_rows(seed: u64, family: CaseFamily, min_rows: usize, max_rows: usize) -> Generated {
    let hi = max_rows.clamp(6, 12);
    let lo = min_rows.clamp(6, hi);
    let mut r = rng(seed);
    loop {
        let g = match family {
            CaseFamily::WellSpread => generators::well_spread(&mut r),
            CaseFamily::IllConditioned => {
                let lc: f64 = 1.0 + 7.0 * (seed % 1000) as f64 / 1000.0;
                generators::ill_conditioned(&mut r, 10f64.powf(lc))
            }
            CaseFamily::RankDeficient => generators::random_rank_deficient(&mut r),
            CaseFamily::FullScale => {
                let mut g = generators::ill_conditioned(&mut r, 1e8);
                g.problem.y *= 1e3;
                g
            }
            CaseFamily::WeightSpread => generators::weight_spread(&mut r),
            CaseFamily::PaperLike => {
                let n = r.gen_range(lo..=hi);
                generators::paper_like(&mut r, n)
            }
        };
        if (lo..=hi).contains(&g.problem.n()) {
            return g;
        }
    }
}

/// splitmix64's output function: a bijective 64-bit mix.
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of case `index` of a campaign with seed `campaign_seed`.
pub fn case_seed(campaign_seed: u64, index: u64) -> u64 {
    mix64(mix64(campaign_seed) ^ index)
}

/// The family of a case, from its seed (uniform over the six).
pub fn case_family(case_seed: u64) -> CaseFamily {
    let k = CaseFamily::ALL.len() as u64;
    CaseFamily::ALL[(mix64(case_seed ^ 0xFA17) % k) as usize]
}

/// Whether a case runs on the N = 8 build (`ivisnav_top_n8`, with 7 or 8
/// rows) rather than the N = 6 build (`ivisnav_top`, 6 rows): half of the
/// cases, from the case seed. The row count alone then names the build,
/// as `ivisnav solve` picks it.
pub fn case_wide_build(case_seed: u64) -> bool {
    mix64(case_seed ^ 0xB17D) & 1 == 1
}

/// The correlation of a case's full weight matrix, from the case seed: one
/// case in four has `W = Sigma^-1` with `Sigma_ij = sigma_i sigma_j
/// rho^|i - j|` ([`generators::with_correlated_weights`]), rho in [0.2,
/// 0.9); the others keep their family's diagonal W. The core then takes
/// P1's full path (N^2 terms per row).
pub fn case_full_w(case_seed: u64) -> Option<f64> {
    let z = mix64(case_seed ^ 0xC0_77E1);
    (z & 3 == 0).then(|| 0.2 + 0.7 * ((z >> 11) as f64 / (1u64 << 53) as f64))
}

/// The problem that a register image encodes exactly, without its
/// zero-weight rows ([`crate::quantize::weighted_register_problem`]).
pub fn quantized_problem(inp: &CoreInput) -> Problem {
    crate::quantize::weighted_register_problem(inp)
}

/// The three full-rank families of the range studies (`examples/`:
/// adaptive_range, guard_study, refine_study, krylov_study, cert_norms),
/// in the order they print them.
pub const STUDY_FAMILIES: [CaseFamily; 3] = [
    CaseFamily::IllConditioned,
    CaseFamily::PaperLike,
    CaseFamily::WeightSpread,
];

/// The campaign seed of the range studies' draws.
pub const STUDY_SEED: u64 = 31;

/// One register image of a range study: the k-th draw of a family, as the
/// driver quantizes it for an `n`-beacon build.
#[derive(Clone, Debug)]
pub struct StudyImage {
    /// The draw's index k.
    pub index: u64,
    /// The register contents.
    pub input: CoreInput,
    /// The register image as a problem (the reference's input).
    pub image: Problem,
    /// kappa = cond(A') of the register image (infinite when the
    /// reference finds none).
    pub kappa: f64,
}

impl StudyImage {
    /// The decade of kappa, `floor(log10 kappa)` clamped to 0..=13 (13 also
    /// for an infinite kappa).
    pub fn decade(&self) -> usize {
        if self.kappa.is_finite() {
            (self.kappa.log10().floor() as i64).clamp(0, 13) as usize
        } else {
            13
        }
    }
}

/// The range studies' command line, `[CASES [N [ITERS_MAX]]]`: the draws
/// per family (`default_cases` when absent or not a number) and the core's
/// parameters for an N-beacon build (N = 6 when absent; ITERS_MAX the
/// default's when absent: a larger one models a cheaper Newton step, whose
/// runs get `ITERS_MAX - NEWTON_PASSES` passes).
pub fn study_args(default_cases: u64) -> (u64, CoreParams) {
    let arg = |i: usize| std::env::args().nth(i).and_then(|s| s.parse::<u64>().ok());
    let n = arg(2).map_or(6, |v| v as usize);
    let d = CoreParams::default();
    let p = CoreParams {
        n,
        max_iters: arg(3).map_or(d.max_iters, |v| v as usize),
        ..d
    };
    (arg(1).unwrap_or(default_cases), p)
}

/// The range studies' argument `i` past `[CASES [N [ITERS_MAX]]]` (i = 4,
/// 5, ...: what each example documents), or `default` when it is absent or
/// not a number.
pub fn study_arg(i: usize, default: usize) -> usize {
    std::env::args()
        .nth(i)
        .and_then(|s| s.parse::<usize>().ok())
        .unwrap_or(default)
}

/// The range studies' error measure, normwise: `max_j |x_j - r_j| / max_j
/// |r_j|` of an estimate x against a reference solution r (the register
/// image's float64 solution, or that of the core's own (A, b)).
pub fn normwise(x: &[f64; 6], r: &nalgebra::Vector6<f64>) -> f64 {
    (0..6).fold(0f64, |m, j| m.max((x[j] - r[j]).abs())) / r.amax()
}

/// The first `count` draws of `family` (seeds `case_seed(STUDY_SEED, k)`)
/// that the driver quantizes for an `n`-beacon build; the draws it refuses
/// are skipped.
pub fn study_images(family: CaseFamily, n: usize, count: u64) -> impl Iterator<Item = StudyImage> {
    (0..count).filter_map(move |k| {
        let g = generate(case_seed(STUDY_SEED, k), family, n);
        let s = crate::quantize::quantize(&g.problem, n).ok()?;
        let image = quantized_problem(&s.input);
        let kappa = reference::condition(&image).map_or(f64::INFINITY, |c| c.raw);
        Some(StudyImage {
            index: k,
            input: s.input,
            image,
            kappa,
        })
    })
}

/// binary32's unit roundoff 2^-24.
pub const U32: f64 = 1.0 / 16_777_216.0;

/// The normwise relative error bound of docs/numerics.md against the f64
/// solution of the quantized register image, in the scaled coordinates,
/// for a clean run that applied `passes` passes:
/// `2^-22 + c + kappa 2^-32` (binary32 output rounding, the refinement's
/// remaining error c, the fixed LSB of A and b), with
/// - `c = min(64 (kappa 2^-24)^passes, 2^-20)` while `kappa 2^-24 <= 1/4`:
///   the contraction over the passes applied, or the convergence test's
///   reach, whichever is smaller (a clean run passed the test);
/// - `c = 2^-20` for `1/4 < kappa 2^-24 <= 4`, where the contraction is
///   not assured and only the convergence test speaks: it stops when the
///   last correction is below `2^-20 max|x|` or the next one, predicted
///   from the last two, below `2^-24 max|x|`;
/// - `None` beyond (only the bits and flags are checked there; the
///   driver's precision test covers the estimate end to end).
pub fn error_bound(kappa: f64, passes: usize) -> Option<f64> {
    let ku = kappa * U32;
    if ku.is_nan() || ku > 4.0 {
        return None;
    }
    let reach = 2f64.powi(-20);
    let contraction = if ku <= 0.25 {
        (64.0 * ku.powi(passes as i32)).min(reach)
    } else {
        reach
    };
    Some(2f64.powi(-22) + contraction + kappa * 2f64.powi(-32))
}

/// What a passing case did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// The driver refuses the problem (e.g. W = 0): nothing ran.
    NotRun,
    /// Solved with no flag, within the bound.
    Solved {
        /// Normwise relative error against the reference.
        error: f64,
        /// The bound it is within.
        bound: f64,
        /// cond(A') of the quantized image.
        kappa: f64,
    },
    /// Solved with no flag; kappa beyond refinement's reach or no f64
    /// reference, so only the bits and flags were checked.
    Unbounded,
    /// SINGULAR (proved numerically rank deficient), outputs zero.
    Singular,
    /// UNCERT without CERT (binary32's factorization broke down), outputs
    /// zero.
    Breakdown,
    /// OVERFLOW raised.
    Overflow,
    /// ILL_CONDITIONED raised (a refinement step refused).
    IllConditioned,
    /// UNCERT raised (the certificate failed, rank deficiency not proved).
    Uncertified,
    /// A rank-deficient case whose quantized image is numerically full rank
    /// in f64 (cond < 1e14), solved without a flag.
    QuantizedFullRank,
}

impl Outcome {
    /// Lower-case name for reports and files.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::NotRun => "not_run",
            Outcome::Solved { .. } => "solved",
            Outcome::Unbounded => "unbounded",
            Outcome::Singular => "singular",
            Outcome::Breakdown => "breakdown",
            Outcome::Overflow => "overflow",
            Outcome::IllConditioned => "ill_conditioned",
            Outcome::Uncertified => "uncertified",
            Outcome::QuantizedFullRank => "quantized_full_rank",
        }
    }
}

/// Why a case failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckFailure {
    /// The RTL's register image differs from the bit-true model's.
    #[error("RTL and model differ in {count} register(s); first: {first}")]
    Mismatch {
        /// Number of differing registers (x, P words, flags, passes).
        count: usize,
        /// The first difference, e.g. `x[0]: rtl 0x3f800000, model 0x3f800001`.
        first: String,
    },
    /// The CYCLES register differs from the model's latency.
    #[error("CYCLES: rtl {rtl}, model {model}")]
    Cycles {
        /// What the RTL counted.
        rtl: u64,
        /// `core_model::latency + START_TO_PULSE`.
        model: u64,
    },
    /// A NaN in x or P.
    #[error("NaN in the outputs")]
    NaN,
    /// More passes than the build's limit ITERS_MAX (or, when the run
    /// raised no flag, fewer than ITERS).
    #[error("{passes} passes, outside the build's {min}..={max}")]
    Passes {
        /// PASSES of the run.
        passes: usize,
        /// ITERS.
        min: usize,
        /// ITERS_MAX.
        max: usize,
    },
    /// SINGULAR, or UNCERT without CERT, with nonzero x or P.
    #[error("SINGULAR or UNCERT without CERT, but x or P not zero")]
    NoAnswerNotZero,
    /// A run with no answer whose flag word or PASSES break the documented
    /// combinations: SINGULAR only with CERT and without UNCERT, and
    /// neither SINGULAR nor a breakdown with OVERFLOW, ILL_COND or a pass.
    #[error("no answer, but the flags or PASSES are not a documented combination: {flags:?}, PASSES {passes}")]
    NoAnswerFlags {
        /// The run's flags.
        flags: core_model::CoreFlags,
        /// Its PASSES.
        passes: usize,
    },
    /// A breakdown on an image whose equilibrated condition number float64
    /// puts below 2^21, where docs/numerics.md says binary32's
    /// factorization does not break down.
    #[error("a breakdown (UNCERT without CERT), but float64's equilibrated cond_2 of the quantized image is {cond:.3e}, below 2^21")]
    EarlyBreakdown {
        /// float64's cond_2 of the quantized image's Jacobi-equilibrated
        /// normal matrix.
        cond: f64,
    },
    /// SINGULAR on an image that float64 finds better conditioned than the
    /// rank proof allows (`cond_2 >= 2^RANK_T`): an unsound proof.
    #[error("SINGULAR, but float64's cond_2 of the quantized image is {cond:.3e}, below the rank proof's bound 2^RANK_T (core_model::RANK_T)")]
    FalseSingular {
        /// float64's cond_2 of the quantized image's normal matrix.
        cond: f64,
    },
    /// A rank-deficient case solved without a flag.
    #[error("rank-deficient case solved without a flag (cond of the quantized image {cond:.3e})")]
    Unflagged {
        /// cond(A') of the quantized image (or NaN).
        cond: f64,
    },
    /// The estimate is outside the bound.
    #[error("error {error:.3e} above bound {bound:.3e} (kappa {kappa:.2e})")]
    Bound {
        /// Normwise relative error.
        error: f64,
        /// The bound.
        bound: f64,
        /// cond(A').
        kappa: f64,
    },
}

impl CheckFailure {
    /// Short lower-case kind, for reports and file names.
    pub fn kind(&self) -> &'static str {
        match self {
            CheckFailure::Mismatch { .. } => "mismatch",
            CheckFailure::Cycles { .. } => "cycles",
            CheckFailure::NaN => "nan",
            CheckFailure::Passes { .. } => "passes",
            CheckFailure::NoAnswerNotZero => "no_answer_not_zero",
            CheckFailure::FalseSingular { .. } => "false_singular",
            CheckFailure::NoAnswerFlags { .. } => "no_answer_flags",
            CheckFailure::EarlyBreakdown { .. } => "early_breakdown",
            CheckFailure::Unflagged { .. } => "unflagged",
            CheckFailure::Bound { .. } => "bound",
        }
    }
}

/// Compares two register images; the differing registers' descriptions.
pub fn differences(got: &CoreOutput, want: &CoreOutput) -> Vec<String> {
    let mut d = Vec::new();
    for j in 0..6 {
        if got.x[j] != want.x[j] {
            d.push(format!(
                "x[{j}]: rtl {:#010x}, model {:#010x}",
                got.x[j], want.x[j]
            ));
        }
    }
    for k in 0..21 {
        if got.p[k] != want.p[k] {
            d.push(format!(
                "p[{k}]: rtl {:#010x}, model {:#010x}",
                got.p[k], want.p[k]
            ));
        }
    }
    if got.flags != want.flags {
        d.push(format!(
            "flags: rtl {:?}, model {:?}",
            got.flags, want.flags
        ));
    }
    if got.passes != want.passes {
        d.push(format!("passes: rtl {}, model {}", got.passes, want.passes));
    }
    d
}

/// The expected CYCLES register value for an input image and the model's
/// output for it.
pub fn expected_cycles(
    params: &CoreParams,
    inp: &CoreInput,
    want: &CoreOutput,
    inv_len: usize,
) -> u64 {
    core_model::latency(params, inp, want, inv_len) + u64::from(core_model::START_TO_PULSE)
}

/// Checks one case: `got` is what the RTL produced for the register image
/// `input`, `want` what the bit-true model produces for it
/// (`core_model::run(params, input)`).
pub fn check(
    params: &CoreParams,
    family: CaseFamily,
    input: &CoreInput,
    got: &CoreOutput,
    want: &CoreOutput,
) -> Result<Outcome, CheckFailure> {
    let diffs = differences(got, want);
    if let Some(first) = diffs.first() {
        return Err(CheckFailure::Mismatch {
            count: diffs.len(),
            first: first.clone(),
        });
    }
    let nan = |v: &u32| fp32::is_nan(*v);
    if got.x.iter().any(nan) || got.p.iter().any(nan) {
        return Err(CheckFailure::NaN);
    }
    let (min, max) = (params.iters, params.max_iters.max(params.iters));
    if got.passes > max || (!got.flags.any() && got.passes < min) {
        return Err(CheckFailure::Passes {
            passes: got.passes,
            min,
            max,
        });
    }
    if got.flags.no_answer() {
        if got.x != [0; 6] || got.p != [0; 21] {
            return Err(CheckFailure::NoAnswerNotZero);
        }
        let f = got.flags;
        if got.passes != 0
            || f.overflow
            || f.ill_conditioned
            || (f.singular && (!f.cert || f.uncertified))
        {
            return Err(CheckFailure::NoAnswerFlags {
                flags: f,
                passes: got.passes,
            });
        }
        let cond = reference::condition(&quantized_problem(input));
        if !f.singular {
            // the pivots: d_k / a_kk >= 1 / cond_2 of the equilibrated
            // matrix in exact arithmetic, so no pivot reaches zero below
            // 2^21 (docs/numerics.md, "The core"). That is the documented
            // claim this tests; binary32's rounding is not bounded here,
            // the 1 % is a margin, not derived
            let eq = cond.as_ref().map_or(f64::INFINITY, |c| c.equilibrated);
            if eq < 0.99 * 2f64.powi(21) {
                return Err(CheckFailure::EarlyBreakdown { cond: eq });
            }
            return Ok(Outcome::Breakdown);
        }
        // the proof: lambda_min <= 2^-RANK_T A_cc <= 2^-RANK_T lambda_max,
        // so cond_2 >= 2^RANK_T; float64's cond_2 of an image that close
        // to singular is off by about cond 2^-52 relative (1 % is margin)
        let raw = cond.as_ref().map_or(f64::INFINITY, |c| c.raw);
        if raw < 0.99 * 2f64.powi(core_model::RANK_T) {
            return Err(CheckFailure::FalseSingular { cond: raw });
        }
        return Ok(Outcome::Singular);
    }
    if family == CaseFamily::RankDeficient {
        // rank deficient before quantization: unless the quantized register
        // image is numerically full rank in f64 (cond < 1e14), the core must
        // raise a flag rather than return a silent answer
        let cond = reference::condition(&quantized_problem(input))
            .map(|c| c.raw)
            .unwrap_or(f64::NAN);
        if got.flags.overflow {
            return Ok(Outcome::Overflow);
        }
        if got.flags.ill_conditioned {
            return Ok(Outcome::IllConditioned);
        }
        if got.flags.uncertified {
            return Ok(Outcome::Uncertified);
        }
        if cond < reference::MAX_COND {
            return Ok(Outcome::QuantizedFullRank);
        }
        return Err(CheckFailure::Unflagged { cond });
    }
    if got.flags.overflow {
        return Ok(Outcome::Overflow);
    }
    if got.flags.ill_conditioned {
        return Ok(Outcome::IllConditioned);
    }
    if got.flags.uncertified {
        return Ok(Outcome::Uncertified);
    }
    let Ok(rq) = reference::solve(&quantized_problem(input)) else {
        return Ok(Outcome::Unbounded);
    };
    let kappa = rq.cond;
    let Some(bound) = error_bound(kappa, got.passes) else {
        return Ok(Outcome::Unbounded);
    };
    let x = got.x.map(|b| f64::from(f32::from_bits(b)));
    let den = rq.x.iter().fold(0f64, |m, v| m.max(v.abs()));
    let num = (0..6).fold(0f64, |m, j| m.max((x[j] - rq.x[j]).abs()));
    // x = 0 exactly (y = 0) must come out exactly 0 (docs/numerics.md)
    let error = match (den == 0.0, num == 0.0) {
        (true, true) => 0.0,
        (true, false) => f64::INFINITY,
        (false, _) => num / den,
    };
    if error.is_nan() || error > bound {
        return Err(CheckFailure::Bound {
            error,
            bound,
            kappa,
        });
    }
    Ok(Outcome::Solved {
        error,
        bound,
        kappa,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quantize;

    #[test]
    fn seeds_are_spread_and_deterministic() {
        let a: Vec<u64> = (0..1000).map(|i| case_seed(7, i)).collect();
        let mut s = a.clone();
        s.sort_unstable();
        s.dedup();
        assert_eq!(s.len(), 1000);
        assert_eq!(case_seed(7, 3), a[3]);
        assert_ne!(case_seed(8, 3), a[3]);
        let mut fam = [0usize; CaseFamily::ALL.len()];
        let mut wide = 0;
        for &c in &a {
            fam[case_family(c).index() as usize] += 1;
            wide += usize::from(case_wide_build(c));
        }
        // 1000 draws: 166.7 expected per family (binomial std 11.8; the
        // bounds are 5 std out), 500 wide (std 15.8)
        assert!(fam.iter().all(|&f| (107..227).contains(&f)), "{fam:?}");
        assert!((420..580).contains(&wide), "{wide}");
    }

    #[test]
    fn family_names_round_trip() {
        for f in CaseFamily::ALL {
            assert_eq!(CaseFamily::from_name(f.name()), Some(f));
            assert_eq!(CaseFamily::from_index(f.index()), Some(f));
        }
        assert_eq!(CaseFamily::from_index(6), None);
    }

    #[test]
    fn bound_matches_the_documented_formula() {
        let b = error_bound(1e3, 3).expect("in reach");
        let want = 2f64.powi(-22) + 64.0 * (1e3 * U32).powi(3) + 1e3 * 2f64.powi(-32);
        assert_eq!(b, want);
        // the convergence test's reach caps the contraction term
        let b = error_bound(3e6, 3).expect("in reach");
        assert_eq!(b, 2f64.powi(-22) + 2f64.powi(-20) + 3e6 * 2f64.powi(-32));
        let b = error_bound(1e7, 9).expect("converged");
        assert_eq!(b, 2f64.powi(-22) + 2f64.powi(-20) + 1e7 * 2f64.powi(-32));
        assert!(error_bound(4.01 / U32, 30).is_none());
        assert!(error_bound(f64::NAN, 3).is_none());
    }

    #[test]
    fn model_against_itself_passes_and_a_flipped_bit_fails() {
        let params = CoreParams::default();
        for family in CaseFamily::ALL {
            for seed in 0..8 {
                let g = generate(seed, family, 6);
                assert_eq!(g.problem.n(), 6);
                let Ok(s) = quantize::quantize(&g.problem, 6) else {
                    continue;
                };
                let want = core_model::run(&params, &s.input);
                let out = check(&params, family, &s.input, &want, &want);
                assert!(out.is_ok(), "{family} seed {seed}: {out:?}");
                let mut bad = want.clone();
                bad.p[20] ^= 1;
                let e = check(&params, family, &s.input, &bad, &want);
                assert!(
                    matches!(e, Err(CheckFailure::Mismatch { count: 1, .. })),
                    "{e:?}"
                );
            }
        }
    }

    #[test]
    fn padded_images_keep_their_bound() {
        // a 6-row problem on the N = 8 build: two zero-weight padding rows
        let params = CoreParams {
            n: 8,
            ..CoreParams::default()
        };
        let g = generate(3, CaseFamily::WellSpread, 6);
        let s = quantize::quantize(&g.problem, 8).expect("quantize");
        assert_eq!(s.input.y.len(), 8);
        let q = quantized_problem(&s.input);
        assert_eq!(q.n(), 6);
        assert!(reference::solve(&q).is_ok());
        let want = core_model::run(&params, &s.input);
        let out = check(&params, CaseFamily::WellSpread, &s.input, &want, &want);
        assert!(matches!(out, Ok(Outcome::Solved { .. })), "{out:?}");
    }

    #[test]
    fn a_breakdown_is_checked_for_zeros_and_its_flag_word() {
        let params = CoreParams::default();
        // H = 0: A = 0, the first pivot is not positive
        let inp = CoreInput {
            h: vec![[0; 6]; 6],
            w: (0..6)
                .map(|i| (0..6).map(|j| if i == j { 1 << 30 } else { 0 }).collect())
                .collect(),
            y: vec![1 << 20; 6],
        };
        let want = core_model::run(&params, &inp);
        assert!(want.flags.breakdown(), "{:?}", want.flags);
        let fam = CaseFamily::RankDeficient;
        assert_eq!(
            check(&params, fam, &inp, &want, &want),
            Ok(Outcome::Breakdown)
        );
        // each broken invariant is caught (got = want, so only the rule speaks)
        let mut bad = want.clone();
        bad.passes = 1;
        assert!(matches!(
            check(&params, fam, &inp, &bad, &bad),
            Err(CheckFailure::NoAnswerFlags { .. })
        ));
        let mut bad = want.clone();
        bad.flags.singular = true;
        assert!(matches!(
            check(&params, fam, &inp, &bad, &bad),
            Err(CheckFailure::NoAnswerFlags { .. })
        ));
        let mut bad = want.clone();
        bad.x[0] = 1;
        assert_eq!(
            check(&params, fam, &inp, &bad, &bad),
            Err(CheckFailure::NoAnswerNotZero)
        );
        // SINGULAR with CERT on a well-conditioned image: an unsound proof
        let g = generate(3, CaseFamily::WellSpread, 6);
        let s = quantize::quantize(&g.problem, 6).expect("quantize");
        let mut bad = core_model::run(&params, &s.input);
        bad.x = [0; 6];
        bad.p = [0; 21];
        bad.passes = 0;
        bad.flags = core_model::CoreFlags {
            singular: true,
            cert: true,
            ..Default::default()
        };
        assert!(matches!(
            check(&params, CaseFamily::WellSpread, &s.input, &bad, &bad),
            Err(CheckFailure::FalseSingular { .. })
        ));
        // a breakdown of the same well-conditioned image: below 2^21
        bad.flags = core_model::CoreFlags {
            uncertified: true,
            ..Default::default()
        };
        assert!(matches!(
            check(&params, CaseFamily::WellSpread, &s.input, &bad, &bad),
            Err(CheckFailure::EarlyBreakdown { .. })
        ));
    }

    #[test]
    fn a_wrong_estimate_breaks_the_bound() {
        let params = CoreParams::default();
        let g = generate(3, CaseFamily::WellSpread, 6);
        let s = quantize::quantize(&g.problem, 6).expect("quantize");
        let want = core_model::run(&params, &s.input);
        assert!(!want.flags.singular);
        let mut off = want.clone();
        // x[j] off by 1e-3 relative on the largest component
        let j = (0..6)
            .max_by(|&a, &b| {
                f32::from_bits(want.x[a])
                    .abs()
                    .total_cmp(&f32::from_bits(want.x[b]).abs())
            })
            .unwrap_or(0);
        off.x[j] = (f32::from_bits(want.x[j]) * 1.001).to_bits();
        let e = check(&params, CaseFamily::WellSpread, &s.input, &off, &off);
        assert!(matches!(e, Err(CheckFailure::Bound { .. })), "{e:?}");
    }
}
