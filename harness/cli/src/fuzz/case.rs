//! One case of `ivisnav fuzz`: what `(S, i)` determines ([`CaseSpec`]),
//! the Verilated top it runs on, its run and checks, and its record line.

use super::*;

/// Which Verilated tops a campaign runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum TopKind {
    /// The full core behind AXI4-Lite (`ivisnav_top`, `ivisnav_top_n8`),
    /// driven through the register map by the driver.
    Full,
    /// The datapath alone on wide ports (`ivisnav_core`, `ivisnav_core_n8`:
    /// `rtl/tb/ivisnav_core_flat.v`).
    Datapath,
}

impl TopKind {
    /// As on the command line.
    pub fn name(self) -> &'static str {
        match self {
            TopKind::Full => "full",
            TopKind::Datapath => "datapath",
        }
    }

    pub(super) fn from_name(s: &str) -> Option<TopKind> {
        [TopKind::Full, TopKind::Datapath]
            .into_iter()
            .find(|k| k.name() == s)
    }

    /// The Verilated top of this kind for a build's N ([`tops::full_top`],
    /// [`tops::datapath_top`]). A case's build N is 6 or 8 by construction;
    /// another would name no top, and opening it would fail with
    /// `SimError::UnknownTop`.
    pub fn top(self, n: usize) -> &'static str {
        let pick = match self {
            TopKind::Full => tops::full_top,
            TopKind::Datapath => tops::datapath_top,
        };
        pick(n).unwrap_or("no-top-for-this-n")
    }
}

/// A case before it runs: what `(S, i)` determines.
#[derive(Debug, Clone)]
pub struct CaseSpec {
    /// Campaign index.
    pub index: u64,
    /// `cases::case_seed(S, index)`.
    pub seed: u64,
    /// The family.
    pub family: CaseFamily,
    /// N of the build (6 or 8).
    pub build_n: usize,
    /// The correlation of a full W (`cases::case_full_w`), or None for
    /// the family's diagonal W.
    pub full_w: Option<f64>,
}

impl CaseSpec {
    /// Case `index` of the campaign with seed `campaign_seed`.
    pub fn new(campaign_seed: u64, index: u64) -> CaseSpec {
        let seed = cases::case_seed(campaign_seed, index);
        CaseSpec {
            index,
            seed,
            family: cases::case_family(seed),
            build_n: if cases::case_wide_build(seed) { 8 } else { 6 },
            full_w: cases::case_full_w(seed),
        }
    }
}

/// The problem of a case, as its CSV reads back, and its register image.
pub(super) struct Prepared {
    pub(super) csv: String,
    pub(super) rows: usize,
    pub(super) scaled: Option<Scaled>,
    /// Its features for the functional coverage (no outcome yet).
    pub(super) sample: ProblemSample,
}

pub(super) fn prepare(spec: &CaseSpec) -> Result<Prepared, String> {
    let (lo, hi) = if spec.build_n == 6 { (6, 6) } else { (7, 8) };
    let mut g = cases::generate_rows(spec.seed, spec.family, lo, hi);
    // (the correlation is applied to the family's diagonal W)
    if let Some(rho) = spec.full_w {
        g = ivisnav_model::generators::with_correlated_weights(&g, rho);
    }
    let csv = csvio::problem_csv_string(&[(spec.index, g.problem)]).map_err(|e| e.to_string())?;
    let problem: Problem = match csvio::read_input_str("<case>", &csv) {
        Ok(InputSet::Problem(mut v)) if v.len() == 1 => v.remove(0).1,
        Ok(_) => return Err("the case CSV does not read back as one problem".into()),
        Err(e) => return Err(format!("the case CSV does not read back: {e}")),
    };
    let rows = problem.n();
    let scaled = quantize::quantize(&problem, spec.build_n).ok();
    let sample = ProblemSample::of(spec.family.name(), &problem);
    Ok(Prepared {
        csv,
        rows,
        scaled,
        sample,
    })
}

/// The `outcome` bin of a case that failed a check.
pub const FAILED: &str = "failed";

/// Why a case failed.
#[derive(Debug, Clone)]
pub enum CaseFailure {
    /// A check of `cases::check` (or CYCLES).
    Check(CheckFailure),
    /// The simulation or the bus failed (`$stop`, an assertion, an AXI
    /// protocol violation, a timeout, a bus error).
    Rtl(String),
}

impl CaseFailure {
    /// Short kind for files and counts.
    pub fn kind(&self) -> &'static str {
        match self {
            CaseFailure::Check(c) => c.kind(),
            CaseFailure::Rtl(_) => "rtl_error",
        }
    }
}

impl fmt::Display for CaseFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CaseFailure::Check(c) => c.fmt(f),
            CaseFailure::Rtl(m) => write!(f, "RTL: {m}"),
        }
    }
}

/// The record of one case.
#[derive(Debug, Clone)]
pub struct CaseRecord {
    /// What it was.
    pub spec: CaseSpec,
    /// Rows of its problem.
    pub rows: usize,
    /// Passed (with what outcome) or failed.
    pub verdict: Result<Outcome, CaseFailure>,
    /// CYCLES read back.
    pub cycles: Option<u32>,
    /// Digest of the register image read back (x, P, flags, passes, CYCLES).
    pub digest: Option<u64>,
    /// The kind of top it ran on.
    pub kind: TopKind,
    /// What it adds to the functional coverage ([`groups::PROBLEM`]):
    /// its features, its outcome (`failed` for a failed check) and PASSES.
    pub sample: ProblemSample,
}

impl CaseRecord {
    /// The line of `cases.csv`.
    pub fn line(&self) -> String {
        let f = |v: Option<f64>| v.map(csvio::fmt_f64).unwrap_or_default();
        let (verdict, outcome, e, b, k) = match &self.verdict {
            Ok(o) => {
                let (e, b, k) = match o {
                    Outcome::Solved {
                        error,
                        bound,
                        kappa,
                    } => (Some(*error), Some(*bound), Some(*kappa)),
                    _ => (None, None, None),
                };
                ("ok", o.name(), e, b, k)
            }
            Err(fl) => {
                let (e, b, k) = match fl {
                    CaseFailure::Check(CheckFailure::Bound {
                        error,
                        bound,
                        kappa,
                    }) => (Some(*error), Some(*bound), Some(*kappa)),
                    _ => (None, None, None),
                };
                ("fail", fl.kind(), e, b, k)
            }
        };
        let c = &self.sample;
        format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            self.spec.index,
            self.spec.seed,
            self.spec.family,
            self.rows,
            self.kind.top(self.spec.build_n),
            verdict,
            outcome,
            self.cycles.map(|c| c.to_string()).unwrap_or_default(),
            self.digest.map(|d| format!("{d:016x}")).unwrap_or_default(),
            f(e),
            f(b),
            f(k),
            csvio::fmt_f64(c.cond_eq),
            if c.w_full { "full" } else { "diag" },
            csvio::fmt_f64(c.spread),
            csvio::fmt_f64(c.xmag),
            c.passes.map(|p| p.to_string()).unwrap_or_default(),
        )
    }
}

/// Header of `cases.csv`.
pub const CASES_HEADER: &str = "index,case_seed,family,rows,top,verdict,outcome,cycles,digest,error,bound,kappa,cond_eq,w,spread,xmag,passes";

pub(super) fn digest(out: &CoreOutput, cycles: u32) -> u64 {
    // FNV-1a over the words read back
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |w: u32| {
        for b in w.to_le_bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    };
    out.x.iter().for_each(|&w| eat(w));
    out.p.iter().for_each(|&w| eat(w));
    // every run bit (SINGULAR, OVERFLOW, ILL_COND, CERT, UNCERT), as
    // STATUS holds them
    eat(ivisnav_model::regs::status::run_bits(&out.flags));
    eat(out.passes as u32);
    eat(cycles);
    h
}

/// One build's RTL: the driver over the AXI master of a full top, or the
/// datapath alone.
pub(super) struct RtlCore {
    pub(super) dut: Dut,
    pub(super) params: CoreParams,
    /// No reset before a case (the default; not with `--reset-each`).
    pub(super) back_to_back: bool,
    /// Runs through the RTL and the wall-clock time spent in them (the
    /// image writes, the runs and the result reads) since the last
    /// [`RtlCore::take_rtl_time`].
    pub(super) rtl_time: RtlTime,
}

/// Runs through the RTL and their wall-clock time.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct RtlTime {
    pub(super) runs: u64,
    pub(super) nanos: u64,
}

impl RtlTime {
    fn add(&mut self, runs: usize, since: Instant) {
        self.runs += runs as u64;
        self.nanos += u64::try_from(since.elapsed().as_nanos()).unwrap_or(u64::MAX);
    }
}

pub(super) enum Dut {
    Full(Box<Estimator<AxiLiteMaster>>),
    Datapath(Box<Datapath>),
}

/// Opens the top of `kind` for N = `n` (`pgo`: its profile-guided build,
/// unless waves are asked for).
pub(super) fn open_rtl(
    kind: TopKind,
    n: usize,
    waves: Option<PathBuf>,
    pgo: bool,
) -> Result<RtlCore, String> {
    let top = kind.top(n);
    if kind == TopKind::Datapath {
        let dp = {
            let _guard = MODEL_LOCK.lock().unwrap_or_else(|p| p.into_inner());
            let opts = ModelOptions {
                waves,
                clock: "i_clk".to_string(),
                pgo,
                ..ModelOptions::default()
            };
            Model::with_options(top, &opts)
                .and_then(|m| Datapath::from_model(m, n))
                .map_err(|e| format!("cannot open RTL top {top}: {e}"))?
        };
        return Ok(RtlCore {
            dut: Dut::Datapath(Box::new(dp)),
            params: CoreParams {
                n,
                ..CoreParams::default()
            },
            back_to_back: false,
            rtl_time: RtlTime::default(),
        });
    }
    let opts = ModelOptions {
        waves,
        clock: "S_AXI_ACLK".to_string(),
        pgo,
        ..ModelOptions::default()
    };
    let model = {
        let _guard = MODEL_LOCK.lock().unwrap_or_else(|p| p.into_inner());
        Model::with_options(top, &opts).map_err(|e| format!("cannot open RTL top {top}: {e}"))?
    };
    let mut m = AxiLiteMaster::new(model, AxiConfig::default())
        .map_err(|e| format!("cannot open RTL top {top}: {e}"))?;
    m.reset(4).map_err(|e| format!("reset of {top}: {e}"))?;
    let est = Estimator::new(m).map_err(|e| format!("cannot identify the core {top}: {e}"))?;
    let params = est.params();
    if params.n != n {
        return Err(format!("{top} reports N = {}, expected {n}", params.n));
    }
    Ok(RtlCore {
        dut: Dut::Full(Box::new(est)),
        params,
        back_to_back: false,
        rtl_time: RtlTime::default(),
    })
}

impl RtlCore {
    /// The runs and time counted since the last call.
    pub(super) fn take_rtl_time(&mut self) -> RtlTime {
        std::mem::take(&mut self.rtl_time)
    }

    pub(super) fn close_waves(&mut self) {
        match &mut self.dut {
            Dut::Full(est) => est.bus().model_mut().close_waves(),
            Dut::Datapath(dp) => dp.close_waves(),
        }
    }

    /// The expected start-to-done count: the full top's CYCLES register
    /// counts the cycle from the START write to the datapath's start pulse.
    pub(super) fn expected_cycles(
        &self,
        inp: &CoreInput,
        want: &CoreOutput,
        progs: Programs,
    ) -> u64 {
        let c = cases::expected_cycles(&self.params, inp, want, progs.inv);
        match self.dut {
            Dut::Full(_) => c,
            Dut::Datapath(_) => c - u64::from(core_model::START_TO_PULSE),
        }
    }
}

/// The engine program length (for the expected CYCLES).
#[derive(Debug, Clone, Copy)]
pub(super) struct Programs {
    pub(super) inv: usize,
}

pub(super) fn programs() -> Result<Programs, FuzzError> {
    let p = fpe::programs().map_err(|e| FuzzError::Harness(format!("engine programs: {e}")))?;
    Ok(Programs { inv: p[0].len() })
}

/// What the RTL did in one run.
pub(super) struct RtlRun {
    pub(super) out: CoreOutput,
    pub(super) cycles: u32,
}

pub(super) fn run_rtl(core: &mut RtlCore, s: &Scaled) -> Result<RtlRun, String> {
    let t = Instant::now();
    let run = run_rtl_untimed(core, s);
    core.rtl_time.add(1, t);
    run
}

fn run_rtl_untimed(core: &mut RtlCore, s: &Scaled) -> Result<RtlRun, String> {
    match &mut core.dut {
        Dut::Full(est) => {
            if !core.back_to_back {
                est.bus().reset(2).map_err(|e| e.to_string())?;
            }
            let raw = est.run_image(&s.input).map_err(|e| e.to_string())?;
            Ok(RtlRun {
                out: raw.out,
                cycles: raw.cycles,
            })
        }
        Dut::Datapath(dp) => {
            if !core.back_to_back {
                dp.reset(2).map_err(|e| e.to_string())?;
            }
            let (out, cycles) = dp.run(&s.input).map_err(|e| e.to_string())?;
            Ok(RtlRun {
                out,
                cycles: u32::try_from(cycles).unwrap_or(u32::MAX),
            })
        }
    }
}

/// The evidence of a failing case, for its files.
pub(super) struct Evidence {
    pub(super) csv: String,
    pub(super) scaled: Option<Scaled>,
    pub(super) rtl: Option<RtlRun>,
    pub(super) want: Option<CoreOutput>,
}

/// A case ready to run: its problem, the model's answer, and its record
/// so far.
pub(super) struct Planned {
    prep: Prepared,
    record: CaseRecord,
    /// The register image and the model's output (None: the problem does
    /// not quantize, and the case ends without a run).
    run: Option<(Scaled, CoreOutput)>,
}

/// Prepares case `spec` for `core`: its problem and the model's answer
/// (with `inject`'s corruption of the expected bits).
fn plan(core: &RtlCore, spec: &CaseSpec, inject: Option<u64>) -> Result<Planned, String> {
    let prep = prepare(spec)?;
    let mut sample = prep.sample.clone();
    sample.outcome = Some(Outcome::NotRun.name().to_string());
    let record = CaseRecord {
        spec: spec.clone(),
        rows: prep.rows,
        verdict: Ok(Outcome::NotRun),
        cycles: None,
        digest: None,
        kind: match core.dut {
            Dut::Full(_) => TopKind::Full,
            Dut::Datapath(_) => TopKind::Datapath,
        },
        sample,
    };
    let run = prep.scaled.clone().map(|s| {
        let mut want = core_model::run(&core.params, &s.input);
        if inject == Some(spec.index) {
            want.x[0] ^= 1;
        }
        (s, want)
    });
    Ok(Planned { prep, record, run })
}

/// Runs one case on `core` (the build of `spec`).
pub(super) fn run_case(
    core: &mut RtlCore,
    spec: &CaseSpec,
    progs: Programs,
    inject: Option<u64>,
) -> Result<(CaseRecord, Option<Evidence>), String> {
    let planned = plan(core, spec, inject)?;
    let rtl = planned.run.as_ref().map(|(s, _)| run_rtl(core, s));
    Ok(finish(core, planned, rtl, progs))
}

/// Runs cases back to back on a full top, as the driver runs problems
/// (`Estimator::run_images`: no reset between them, each image written
/// while the run before it computes, each run's results read during the
/// next). When the batch fails on the bus or in the model, its cases are
/// run again one at a time, each after a reset, so that the failure is
/// pinned to its case (and the others are checked alone). On the datapath
/// top the cases simply run in turn.
pub(super) fn run_batch(
    core: &mut RtlCore,
    specs: &[CaseSpec],
    progs: Programs,
    inject: Option<u64>,
) -> Result<Vec<(CaseRecord, Option<Evidence>)>, String> {
    let plans: Vec<Planned> = specs
        .iter()
        .map(|s| plan(core, s, inject))
        .collect::<Result<_, _>>()?;
    let images: Vec<CoreInput> = plans
        .iter()
        .filter_map(|p| p.run.as_ref().map(|(s, _)| s.input.clone()))
        .collect();
    let t = Instant::now();
    let batch = match &mut core.dut {
        Dut::Full(est) => est.run_images(&images).ok(),
        Dut::Datapath(_) => None,
    };
    // (a batch that fails is not counted: its cases' runs one at a time
    // below are)
    if batch.is_some() {
        core.rtl_time.add(images.len(), t);
    }
    let Some(runs) = batch else {
        // one at a time, each after a reset
        let chained = core.back_to_back;
        core.back_to_back = false;
        let out = plans
            .into_iter()
            .map(|p| {
                let rtl = p.run.as_ref().map(|(s, _)| run_rtl(core, s));
                finish(core, p, rtl, progs)
            })
            .collect();
        core.back_to_back = chained;
        return Ok(out);
    };
    let mut runs = runs.into_iter();
    Ok(plans
        .into_iter()
        .map(|p| {
            let rtl = p.run.as_ref().map(|_| {
                runs.next()
                    .map(|raw| RtlRun {
                        out: raw.out,
                        cycles: raw.cycles,
                    })
                    .ok_or_else(|| "run_images returned fewer runs than images".to_string())
            });
            finish(core, p, rtl, progs)
        })
        .collect())
}

/// Checks a case's RTL run (None: no run, the problem did not quantize)
/// against the model, and completes its record.
fn finish(
    core: &RtlCore,
    planned: Planned,
    rtl: Option<Result<RtlRun, String>>,
    progs: Programs,
) -> (CaseRecord, Option<Evidence>) {
    let Planned {
        prep,
        mut record,
        run,
    } = planned;
    let (Some((s, want)), Some(rtl)) = (run, rtl) else {
        return (record, None);
    };
    let spec = record.spec.clone();
    let params = core.params;
    let rtl = match rtl {
        Ok(r) => r,
        Err(msg) => {
            record.verdict = Err(CaseFailure::Rtl(msg));
            record.sample.outcome = Some(FAILED.to_string());
            let ev = Evidence {
                csv: prep.csv,
                scaled: Some(s),
                rtl: None,
                want: Some(want),
            };
            return (record, Some(ev));
        }
    };
    record.cycles = Some(rtl.cycles);
    record.digest = Some(digest(&rtl.out, rtl.cycles));
    let mut verdict =
        cases::check(&params, spec.family, &s.input, &rtl.out, &want).map_err(CaseFailure::Check);
    if verdict.is_ok() {
        let model = core.expected_cycles(&s.input, &want, progs);
        if u64::from(rtl.cycles) != model {
            verdict = Err(CaseFailure::Check(CheckFailure::Cycles {
                rtl: u64::from(rtl.cycles),
                model,
            }));
        }
    }
    // CONFIG2, the nominal latency the driver reads at open: a clean
    // full-W run's CYCLES (docs/registers.md)
    if let (true, Dut::Full(est)) = (verdict.is_ok(), &core.dut) {
        let nominal =
            core_model::nominal_latency(&params, progs.inv) + u64::from(core_model::START_TO_PULSE);
        if u64::from(est.nominal_cycles) != nominal {
            verdict = Err(CaseFailure::Rtl(format!(
                "CONFIG2 (the nominal latency) reads {}, the latency model gives {nominal}",
                est.nominal_cycles
            )));
        }
    }
    record.verdict = verdict;
    record.sample.passes = Some(rtl.out.passes);
    record.sample.outcome = Some(match &record.verdict {
        Ok(o) => o.name().to_string(),
        Err(_) => FAILED.to_string(),
    });
    if record.verdict.is_ok() {
        return (record, None);
    }
    let ev = Evidence {
        csv: prep.csv,
        scaled: Some(s),
        rtl: Some(rtl),
        want: Some(want),
    };
    (record, Some(ev))
}
