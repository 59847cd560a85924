//! `ivisnav fuzz`: the random campaign through the RTL, with shards, jobs,
//! checkpoints and saved failures.
//!
//! This module owns the campaign: its arguments ([`FuzzArgs`]), the case
//! runner on the Verilated tops, the per-case record file, the
//! checkpoint, the failure files and the summary. The families, the
//! per-case seeds and the checks themselves are `ivisnav_model::cases`
//! (shared with `harness/sim/tests/core_proptest.rs`). The shard, the
//! progress bar, the failure folder and the checkpoint primitives are the
//! campaign layer shared with `ivisnav fuzz-fp` ([`crate::campaign`]).
//!
//! # What a case is
//! Case `i` of a campaign with seed `S` has the seed
//! `cases::case_seed(S, i)`, from which alone come its family (well spread,
//! ill conditioned, rank deficient, full scale, weight spread, paper-like),
//! its build (half the cases on `ivisnav_top` with 6 rows, half on
//! `ivisnav_top_n8` with 7 or 8), its weights (one case in four a full,
//! correlated W, `cases::case_full_w`; the others the family's diagonal
//! W) and its problem. The problem is written to the problem-level CSV of
//! `vectors/README.md` and read back, and the read-back problem is the one
//! that runs, so the CSV saved for a failure replays the case exactly with
//! `ivisnav solve --no-fallback --input FILE` (which picks the same build from the row
//! count). The driver scales and quantizes it; with `--top full` the
//! register image goes through the real AXI4-Lite register path of the top (reset, 63 or
//! 92 register writes, START, STATUS polls, 27 reads, CYCLES, PASSES), and
//! the image read back is checked by `cases::check` (bit for bit against
//! the bit-true model, flags, clean outputs, the error bound against the
//! f64 reference) and its CYCLES against the model's latency.
//!
//! Which top (`--top`): `full` (the default) runs the case as every user of
//! the core does, through the register file, the AXI4-Lite slave under the
//! protocol monitor, STATUS/CYCLES/PASSES and the driver, and a saved
//! failure replays on exactly that path with `ivisnav solve`. `datapath`
//! drives the datapath tops `ivisnav_core`/`ivisnav_core_n8` on their wide
//! ports (`rtl/tb/ivisnav_core_flat.v`; CYCLES then
//! counts one less): measured here, 1173 against 282 cases per second on one
//! thread (`cargo bench -p ivisnav --bench solves`: 2274 against 303 solves
//! per second for the RTL alone, measured before the input words moved to
//! LUT RAM). Most of that gap was one simulation cost of the full top, the
//! register file's read multiplexer over every word, which Verilator rebuilt
//! by wide concatenations on every clock edge; the two tops agree case by
//! case (`harness/cli/tests/fuzz.rs`).
//!
//! # Determinism
//! A case's result depends only on `(S, i)`: each case starts with an
//! AXI reset of its model, every model is created with the same fixed
//! Verilator seed and zero reset values (Verilator 5.006 seeds its random
//! generator per process, so model construction is serialized behind one
//! lock, and nothing in the RTL draws random numbers at run time), and the
//! records are written in case order whatever thread ran them. `--shard K/M`
//! runs the cases with `i % M == K`; the shards of a campaign are disjoint
//! and together are the whole campaign. `--jobs J` threads, each with its own
//! Verilated models (the bridge binds each model's own VerilatedContext on
//! every call), pull cases from one counter.
//!
//! # Files under `--out DIR`
//! - `cases.csv`: one line per case in case order (index, case seed,
//!   family, rows, top, verdict, outcome, CYCLES, a digest of the register
//!   image read back, error, bound, kappa, and the coverage features:
//!   cond_eq, w (diag or full), spread, xmag, passes);
//! - `checkpoint`: written atomically every `--checkpoint-every` cases (and
//!   at least every 2 s, and at the end) after `cases.csv` is flushed to
//!   disk; `--resume` truncates `cases.csv` to the length it names and
//!   continues after its last case, refusing a different seed, shard or
//!   case count;
//! - `coverage.json`, `coverage.txt`, `coverage.png`: the functional
//!   coverage of the cases so far (the `problem` group of
//!   `ivisnav_model::funcov::groups`; the JSON with each checkpoint, all
//!   three at the end; `ivisnav coverage merge` adds shards together);
//!   `--until-closed` stops the campaign when every goal bin is met;
//! - `failures/case-<i>.csv` (the problem, replayable), `case-<i>.fst` (the
//!   case replayed on a fresh model with tracing) and `case-<i>.txt`
//!   (campaign seed, case index, case seed, family, build, what failed, the
//!   RTL estimate as `ivisnav solve` prints it, the replay commands),
//!   written by the worker as soon as the case fails, each atomically, the
//!   `.txt` last. A killed campaign loses no failure found so far.
//!
//! # Self-test of the failure path
//! The hidden option `--inject-failure I` flips the lowest bit of x[0] in
//! the model's expected image for case `I` only, so that case fails as an
//! RTL/model mismatch and goes through the whole failure path (files, exit
//! code 3) while the RTL itself is untouched; `harness/cli/tests/fuzz.rs`
//! uses it to prove that the saved CSV replays.
//!
//! Exit codes: 0 every case passed (also a campaign stopped early by
//! `--stop-after` or `--time-limit`); 1 bad arguments, a checkpoint that
//! does not match, files that cannot be written, the RTL that cannot be
//! opened; 3 at least one case failed.

use std::collections::BTreeMap;
use std::fmt;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use ivisnav_model::cases::{self, CaseFamily, CheckFailure, Outcome};
use ivisnav_model::core_model::{self, CoreInput, CoreOutput, CoreParams};
use ivisnav_model::csvio::{self, InputSet};
use ivisnav_model::driver::Estimator;
use ivisnav_model::fpe;
use ivisnav_model::funcov::groups::{self, ProblemSample};
use ivisnav_model::funcov::Coverage;
use ivisnav_model::quantize::{self, Scaled};
use ivisnav_model::sensor::Problem;
use ivisnav_sim::axil::{AxiConfig, AxiLiteMaster};
use ivisnav_sim::datapath::Datapath;
use ivisnav_sim::{tops, Model, ModelOptions};

pub use crate::campaign::CampaignError as FuzzError;
use crate::campaign::{
    io_err, write_atomic, FailureStore, KeyValues, Progress, Shard, Unit, MODEL_LOCK,
};
use crate::exit::Exit;

/// Default `--out`.
pub const DEFAULT_OUT: &str = "ivisnav-fuzz";

/// Arguments of `ivisnav fuzz`.
#[derive(Debug, Clone, clap::Args)]
pub struct FuzzArgs {
    /// Cases in the whole campaign (all shards together).
    #[arg(long)]
    pub cases: u64,
    /// Campaign seed. Default: drawn from the clock and printed (on
    /// --resume: the checkpoint's).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Run shard K of M (0 <= K < M): the cases i with i % M == K.
    /// Default 0/1 (on --resume: the checkpoint's).
    #[arg(long, value_name = "K/M")]
    pub shard: Option<String>,
    /// Threads, each with its own Verilated models.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Which tops: `full` (behind AXI4-Lite, through the register map and
    /// the driver) or `datapath` (the datapath alone on wide ports, about 7x
    /// faster today). Default full (on --resume: the checkpoint's).
    #[arg(long, value_enum)]
    pub top: Option<TopKind>,
    /// Directory for cases.csv, the checkpoint and failures/.
    #[arg(long, default_value = DEFAULT_OUT)]
    pub out: PathBuf,
    /// Continue the campaign whose checkpoint is in --out.
    #[arg(long)]
    pub resume: bool,
    /// Stop taking new cases after this many seconds (finish, checkpoint,
    /// exit; --resume continues).
    #[arg(long, value_name = "SECS")]
    pub time_limit: Option<f64>,
    /// Stop after this many cases in this run (checkpoint, exit; --resume
    /// continues).
    #[arg(long, value_name = "K")]
    pub stop_after: Option<u64>,
    /// Write the checkpoint every this many cases (and at least every 2 s).
    #[arg(long, default_value_t = 64, value_name = "K")]
    pub checkpoint_every: u64,
    /// Run only case I of the campaign (needs --seed; no checkpoint, no
    /// cases.csv; a failure is saved under --out/failures as usual).
    #[arg(long, value_name = "I")]
    pub only: Option<u64>,
    /// Stop once the functional coverage is closed (every goal bin of the
    /// `problem` group met; coverage.txt lists them), or at --time-limit,
    /// --stop-after or --cases, whichever comes first.
    #[arg(long)]
    pub until_closed: bool,
    /// Stop at the first failing case, without saving it (no CSV, no
    /// waveform); exit 3. For `ivisnav mutate`, where a failure is the
    /// answer and its files are not needed.
    #[arg(long, hide = true)]
    pub first_failure: bool,
    /// Reset the core before every case and run it alone (register writes,
    /// START, DONE, result reads), instead of the default: the cases back to
    /// back on each core, as the driver runs problems, in batches of 16
    /// through `Estimator::run_images` (each image written while the run
    /// before it computes, each run's results read during the next, no
    /// reset between them, so that a state one run leaves behind shows in
    /// the next; 1137 against 997 cases/s of the full tops in one
    /// measurement, docs/architecture.md "Simulation speed"). A
    /// failing case is saved and replayed alone either way (its .txt says
    /// whether it fails alone); a batch that fails on the bus is run again
    /// one case at a time, each after a reset, to pin the failure down.
    #[arg(long)]
    pub reset_each: bool,
    /// The default (the cases back to back); kept for scripts.
    #[arg(long, hide = true, conflicts_with = "reset_each")]
    pub back_to_back: bool,
    /// The profile-guided build of the tops (instrumented build, a training
    /// run, optimized build: about 70 s per top the first time, cached
    /// until the RTL changes; a few per cent on the full top's solves/s in
    /// `cargo bench`, nothing measurable yet in a campaign, whose time is
    /// half the harness's own). `auto`
    /// takes it when it is already built and fresh, `on` builds it if
    /// needed, `off` never takes it. A failure's waveform replay always
    /// uses the plain traced build.
    #[arg(long, value_enum, default_value_t = PgoMode::Auto, value_name = "MODE")]
    pub pgo: PgoMode,
    /// Self-test: corrupt the expected bits of case I (see the module docs).
    #[arg(long, hide = true, value_name = "I")]
    pub inject_failure: Option<u64>,
}

/// `--pgo`: when to take the profile-guided build of a top.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PgoMode {
    /// When a fresh one is in the model cache.
    Auto,
    /// Always (built if needed).
    On,
    /// Never.
    Off,
}

/// Cases per batch when the cases run back to back (the default).
const BATCH: u64 = 16;

mod case;
mod checkpoint;
mod coverage;
mod failure;
mod worker;

use case::*;
pub use case::{CaseFailure, CaseRecord, CaseSpec, TopKind, CASES_HEADER};
pub use checkpoint::Checkpoint;
use checkpoint::*;
pub use coverage::{
    sample_of_line, write_all as write_coverage, COVERAGE_JSON, COVERAGE_PNG, COVERAGE_TXT,
};
use failure::*;
use worker::*;

// ----------------------------------------------------------------------
// the campaign
// ----------------------------------------------------------------------

/// Runs `ivisnav fuzz`; prints errors and the summary; returns the exit code.
pub fn run(args: &FuzzArgs) -> ExitCode {
    match campaign(args) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("ivisnav: error: {e}");
            ExitCode::from(Exit::Error)
        }
    }
}

fn clock_seed() -> u64 {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(1);
    cases::mix64(t ^ u64::from(std::process::id()))
}

fn check_args(args: &FuzzArgs) -> Result<(), FuzzError> {
    if args.cases == 0 {
        return Err(FuzzError::Args("--cases must be at least 1".into()));
    }
    if args.jobs == 0 || args.jobs > 256 {
        return Err(FuzzError::Args(format!(
            "--jobs {}: must be 1 to 256",
            args.jobs
        )));
    }
    if args.checkpoint_every == 0 {
        return Err(FuzzError::Args(
            "--checkpoint-every must be at least 1".into(),
        ));
    }
    if let Some(t) = args.time_limit {
        if t.is_nan() || t < 0.0 || !t.is_finite() {
            return Err(FuzzError::Args(format!(
                "--time-limit {t}: must be a non-negative number of seconds"
            )));
        }
    }
    if let Some(i) = args.inject_failure {
        if i >= args.cases {
            return Err(FuzzError::Args(format!(
                "--inject-failure {i}: the campaign has cases 0 to {}",
                args.cases - 1
            )));
        }
    }
    Ok(())
}

fn campaign(args: &FuzzArgs) -> Result<ExitCode, FuzzError> {
    check_args(args)?;
    let shard_arg = args.shard.as_deref().map(Shard::parse).transpose()?;
    let progs = programs()?;
    if let Some(i) = args.only {
        return only(args, i, shard_arg, progs);
    }
    let dir = &args.out;
    let ck_path = dir.join("checkpoint");
    let cases_path = dir.join("cases.csv");
    let mut cp = if args.resume {
        let text = std::fs::read_to_string(&ck_path).map_err(|e| {
            FuzzError::Resume(format!(
                "no checkpoint to resume from at {} ({e}); start without --resume",
                ck_path.display()
            ))
        })?;
        let cp = Checkpoint::parse(&ck_path, &text)?;
        let here = ck_path.display();
        if let Some(s) = args.seed {
            if s != cp.seed {
                return Err(FuzzError::Resume(format!(
                    "--seed {s} differs from the checkpoint's seed {} ({here}); pass --seed {} or leave it out",
                    cp.seed, cp.seed
                )));
            }
        }
        if let Some(sh) = shard_arg {
            if sh != cp.shard {
                return Err(FuzzError::Resume(format!(
                    "--shard {sh} differs from the checkpoint's shard {} ({here})",
                    cp.shard
                )));
            }
        }
        if let Some(t) = args.top {
            if t != cp.top {
                return Err(FuzzError::Resume(format!(
                    "--top {} differs from the checkpoint's top {} ({here})",
                    t.name(),
                    cp.top.name()
                )));
            }
        }
        if args.cases != cp.cases {
            return Err(FuzzError::Resume(format!(
                "--cases {} differs from the checkpoint's cases {} ({here})",
                args.cases, cp.cases
            )));
        }
        // cut cases.csv back to what the checkpoint covers
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(&cases_path)
            .map_err(|e| io_err(&cases_path, e))?;
        let len = f.metadata().map_err(|e| io_err(&cases_path, e))?.len();
        if len < cp.cases_csv_bytes {
            return Err(FuzzError::Resume(format!(
                "{} has {len} bytes but the checkpoint covers {}",
                cases_path.display(),
                cp.cases_csv_bytes
            )));
        }
        f.set_len(cp.cases_csv_bytes)
            .map_err(|e| io_err(&cases_path, e))?;
        cp
    } else {
        if let Ok(text) = std::fs::read_to_string(&ck_path) {
            let what = match Checkpoint::parse(&ck_path, &text) {
                Ok(c) => format!(
                    "a campaign (seed {}, shard {}, {} of {} cases done)",
                    c.seed,
                    c.shard,
                    c.done,
                    c.shard.len(c.cases)
                ),
                Err(_) => "a campaign checkpoint".to_string(),
            };
            return Err(FuzzError::Args(format!(
                "{} already holds {what}: continue it with --resume, or choose another --out",
                dir.display()
            )));
        }
        std::fs::create_dir_all(dir).map_err(|e| io_err(dir, e))?;
        let id = Ident {
            seed: args.seed.unwrap_or_else(clock_seed),
            shard: shard_arg.unwrap_or(Shard::ALL),
            cases: args.cases,
            top: args.top.unwrap_or(TopKind::Full),
        };
        let mut cp = Checkpoint::new(id);
        let header = format!("{CASES_HEADER}\n");
        std::fs::write(&cases_path, &header).map_err(|e| io_err(&cases_path, e))?;
        cp.cases_csv_bytes = header.len() as u64;
        write_atomic(&ck_path, &cp.to_text())?;
        cp
    };
    let id = Ident {
        seed: cp.seed,
        shard: cp.shard,
        cases: cp.cases,
        top: cp.top,
    };
    // the coverage of the cases so far (cases.csv is cut back to them)
    let mut cov = if args.resume {
        coverage::rebuild(&cases_path)?
    } else {
        groups::coverage()
    };
    let mut closed_at: Option<u64> = None;
    let slice = id.shard.len(id.cases);
    let start = cp.done;
    let end = args
        .stop_after
        .map_or(slice, |k| slice.min(start.saturating_add(k)));
    eprintln!(
        "ivisnav fuzz: seed {}, shard {}, top {}, {} cases ({} in this shard{}), {} job(s), out {}",
        id.seed,
        id.shard,
        id.top.name(),
        id.cases,
        slice,
        if start > 0 {
            format!(", resuming after {start}")
        } else {
            String::new()
        },
        args.jobs,
        dir.display()
    );

    let mut cases_file = std::fs::OpenOptions::new()
        .append(true)
        .open(&cases_path)
        .map_err(|e| io_err(&cases_path, e))?;

    // the PGO builds, when asked for or already fresh: every top the
    // campaign can open (N = 6 and 8) must have one for auto to take it
    let pgo_on = match args.pgo {
        PgoMode::On => true,
        PgoMode::Off => false,
        PgoMode::Auto => [6, 8]
            .iter()
            .all(|&n| tops::Top::find(id.top.top(n)).is_some_and(ivisnav_sim::cache::pgo_is_fresh)),
    };
    let next = AtomicU64::new(start);
    let stop = AtomicBool::new(false);
    let clock = RtlClock::default();
    let t0 = Instant::now();
    let elapsed_before = cp.elapsed_s;
    let solves_before = cp.solves;
    let mut progress = Progress::new("ivisnav fuzz", Unit::Cases, slice).starting_at(start, 0);
    let mut failures_this_run: Vec<(u64, PathBuf)> = Vec::new();
    let mut fatal: Option<FuzzError> = None;

    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<Msg>();
        for _ in 0..args.jobs {
            let tx = tx.clone();
            let (next, stop, clock) = (&next, &stop, &clock);
            let first = args.first_failure;
            let chained = !args.reset_each;
            let pgo = pgo_on;
            scope.spawn(move || {
                worker(
                    id,
                    dir,
                    progs,
                    args.inject_failure,
                    first,
                    chained,
                    pgo,
                    end,
                    next,
                    stop,
                    clock,
                    tx,
                )
            });
        }
        drop(tx);
        let mut pending: BTreeMap<u64, CaseRecord> = BTreeMap::new();
        let mut since_ck = 0u64;
        let mut last_ck = Instant::now();
        loop {
            match rx.recv_timeout(Duration::from_millis(200)) {
                Ok(Msg::Done(pos, rec)) => {
                    pending.insert(pos, rec);
                }
                Ok(Msg::Saved(index, path)) => {
                    progress.say(format_args!("case {index} FAILED: {}", path.display()));
                    failures_this_run.push((index, path));
                }
                Ok(Msg::Fatal(e)) => {
                    stop.store(true, Ordering::SeqCst);
                    if fatal.is_none() {
                        fatal = Some(e);
                    }
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
            if let Some(limit) = args.time_limit {
                if t0.elapsed().as_secs_f64() >= limit {
                    stop.store(true, Ordering::SeqCst);
                }
            }
            // commit the contiguous prefix, in case order
            let mut committed = false;
            while let Some(rec) = pending.remove(&cp.done) {
                let line = format!("{}\n", rec.line());
                if let Err(e) = cases_file.write_all(line.as_bytes()) {
                    stop.store(true, Ordering::SeqCst);
                    fatal.get_or_insert(io_err(&cases_path, e));
                    break;
                }
                cp.cases_csv_bytes += line.len() as u64;
                cp.add(&rec);
                if let Err(e) = rec.sample.sample_into(&mut cov) {
                    stop.store(true, Ordering::SeqCst);
                    fatal.get_or_insert(e.into());
                    break;
                }
                since_ck += 1;
                committed = true;
            }
            if committed && args.until_closed && closed_at.is_none() && problem_closed(&cov) {
                closed_at = Some(cp.done);
                stop.store(true, Ordering::SeqCst);
            }
            if committed {
                progress.advance(cp.done, cp.failures);
            }
            if since_ck >= args.checkpoint_every
                || (since_ck > 0 && last_ck.elapsed() >= Duration::from_secs(2))
            {
                cp.elapsed_s = elapsed_before + t0.elapsed().as_secs_f64();
                if let Err(e) = checkpoint(&mut cases_file, &cases_path, &ck_path, &cp, &cov) {
                    stop.store(true, Ordering::SeqCst);
                    fatal.get_or_insert(e);
                }
                since_ck = 0;
                last_ck = Instant::now();
            }
        }
    });
    progress.finish();
    let wall = t0.elapsed().as_secs_f64();
    cp.elapsed_s = elapsed_before + wall;
    checkpoint(&mut cases_file, &cases_path, &ck_path, &cp, &cov)?;
    if let Some(e) = fatal {
        return Err(e);
    }
    coverage::write_all(dir, &cov)?;
    let ran = cp.done - start;
    print_summary(&cp, slice, ran, wall, args.jobs, cp.solves - solves_before);
    print_rtl_share(&clock, wall, args.jobs);
    if let Some(sum) = cov.group_summary(groups::PROBLEM) {
        println!("coverage: {sum}");
    }
    if args.until_closed {
        match closed_at {
            Some(n) => println!("coverage closed after {n} cases"),
            None => println!(
                "coverage not closed: {} holes (listed in {})",
                cov.group_holes(groups::PROBLEM).len(),
                dir.join(COVERAGE_TXT).display()
            ),
        }
    }
    if !failures_this_run.is_empty() || cp.failures > 0 {
        println!(
            "failing cases are saved under {} (csv + txt + fst each)",
            FailureStore::dir_in(dir).display()
        );
    }
    if cp.done < slice {
        println!(
            "stopped early: {} of {slice} cases done; continue with: ivisnav fuzz --cases {} --seed {} --shard {} --top {} --out {} --resume",
            cp.done,
            id.cases,
            id.seed,
            id.shard,
            id.top.name(),
            dir.display()
        );
    }
    Ok(if cp.failures > 0 {
        ExitCode::from(Exit::Mismatch)
    } else {
        ExitCode::SUCCESS
    })
}

/// Flushes `cases.csv`, writes the coverage of its cases, then the
/// checkpoint (the coverage file may run ahead of a checkpoint that a kill
/// prevented; `--resume` rebuilds it from `cases.csv` anyway).
/// Every goal bin of the `problem` group met (the group this campaign
/// samples).
fn problem_closed(cov: &Coverage) -> bool {
    cov.group_summary(groups::PROBLEM)
        .is_some_and(|s| s.closed())
}

fn checkpoint(
    cases_file: &mut std::fs::File,
    cases_path: &Path,
    ck_path: &Path,
    cp: &Checkpoint,
    cov: &Coverage,
) -> Result<(), FuzzError> {
    cases_file.flush().map_err(|e| io_err(cases_path, e))?;
    cases_file.sync_data().map_err(|e| io_err(cases_path, e))?;
    if let Some(dir) = ck_path.parent() {
        coverage::write_json(dir, cov)?;
    }
    write_atomic(ck_path, &cp.to_text())
}

/// A column title of at most 9 characters.
fn short(outcome: &str) -> &str {
    match outcome {
        "ill_conditioned" => "ill_cond",
        "uncertified" => "uncert",
        "quantized_full_rank" => "full_rank",
        o => o,
    }
}

fn print_summary(cp: &Checkpoint, slice: u64, ran: u64, wall: f64, jobs: usize, solves: u64) {
    println!(
        "campaign: seed {}, shard {}, {} cases in all, {slice} in this shard",
        cp.seed, cp.shard, cp.cases
    );
    println!(
        "{:<16}{}",
        "family",
        OUTCOMES
            .iter()
            .map(|o| format!("{:>10}", short(o)))
            .collect::<String>()
    );
    for f in CaseFamily::ALL {
        let row: String = OUTCOMES
            .iter()
            .map(|o| {
                let n = cp
                    .counts
                    .get(&(f.name().to_string(), o.to_string()))
                    .copied()
                    .unwrap_or(0);
                format!("{n:>10}")
            })
            .collect();
        println!("{:<16}{row}", f.name());
    }
    println!("worst error/bound: {:.3e}", cp.worst_ratio);
    println!("seed: {}", cp.seed);
    println!("shard: {}", cp.shard);
    println!("top: {}", cp.top.name());
    println!("cases: {} of {slice}", cp.done);
    println!("failures: {}", cp.failures);
    let rate = if wall > 0.0 {
        solves as f64 / wall
    } else {
        0.0
    };
    println!(
        "solves/s: {rate:.1} ({ran} cases in {wall:.2} s this run, {jobs} job(s), {:.1} per job)",
        rate / jobs as f64
    );
}

/// `--only I`: one case, no checkpoint.
fn only(
    args: &FuzzArgs,
    index: u64,
    shard: Option<Shard>,
    progs: Programs,
) -> Result<ExitCode, FuzzError> {
    let seed = args
        .seed
        .ok_or_else(|| FuzzError::Args("--only needs the campaign's --seed".into()))?;
    if index >= args.cases {
        return Err(FuzzError::Args(format!(
            "--only {index}: the campaign has cases 0 to {}",
            args.cases - 1
        )));
    }
    if args.resume {
        return Err(FuzzError::Args(
            "--only and --resume exclude each other".into(),
        ));
    }
    let id = Ident {
        seed,
        shard: shard.unwrap_or(Shard::ALL),
        cases: args.cases,
        top: args.top.unwrap_or(TopKind::Full),
    };
    let spec = CaseSpec::new(seed, index);
    let mut core = open_rtl(id.top, spec.build_n, None, args.pgo == PgoMode::On)
        .map_err(FuzzError::Harness)?;
    let (rec, ev) = run_case(&mut core, &spec, progs, args.inject_failure)
        .map_err(|e| FuzzError::Harness(format!("case {index}: {e}")))?;
    println!("{CASES_HEADER}");
    println!("{}", rec.line());
    match (&rec.verdict, ev) {
        (Ok(o), _) => {
            println!("case {index}: ok ({})", o.name());
            Ok(ExitCode::SUCCESS)
        }
        (Err(f), Some(ev)) => {
            let p = save_failure(&args.out, id, &rec, &ev, args.inject_failure)?;
            println!("case {index}: FAILED: {f}; saved {}", p.display());
            Ok(ExitCode::from(Exit::Mismatch))
        }
        (Err(f), None) => {
            println!("case {index}: FAILED: {f}");
            Ok(ExitCode::from(Exit::Mismatch))
        }
    }
}

#[cfg(test)]
mod tests;
