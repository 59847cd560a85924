//! `ivisnav fuzz-fp`: the binary32 unit campaign (RTL units of
//! `fp_units_tb` against SoftFloat, the Rust model and exact integer
//! arithmetic), sharded and threaded.
//!
//! This module owns the campaign's arguments, its split into blocks and the
//! report; the bench and the oracles are `ivisnav_sim::fpcheck` (shared with
//! `harness/sim/tests/fp_units.rs`).
//!
//! A campaign of `--vectors V` random vectors with seed `S` is cut into
//! blocks of 2^20 random vectors. Block `b` draws its vectors from the seed
//! `cases::case_seed(S, b)` (`FpStream`); block 0 also runs the 9,065
//! directed vectors first. Vector indices are campaign-wide (directed ones
//! first), so a report names the same vector whatever shard or thread ran
//! it. `--shard K/M` runs the blocks with `b % M == K`; `--jobs J` threads,
//! each with its own `fp_units_tb` model, take blocks from one counter.
//! Mismatches are printed (the first 40, with unit, vector index, operands,
//! RTL, oracle and model bits and flags, block and seed) and, with `--out
//! DIR`, written to `DIR/failures/fp-block-<b>.txt` (atomically) as soon as
//! the block ends. Exit codes: 0 no mismatch, 1 bad arguments or a harness
//! error, 3 a mismatch. The hidden `--inject-failure I` flips bit 0 of the
//! adder's expected result for vector `I` (a self-test of that path).
//!
//! Every vector is also binned into the functional coverage's `fp` group
//! ([`block_coverage`]: the operation, the operands' classes and signs, the
//! result's class and the rounding); the summary prints the group's closure
//! and `--out DIR` writes `coverage.json`, `coverage.txt` and
//! `coverage.png` (`ivisnav coverage merge` adds shards and `fuzz` runs).
//!
//! The shard, the progress bar and the failure folder are the campaign
//! layer shared with `ivisnav fuzz` ([`crate::campaign`]).

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use std::collections::HashMap;

use ivisnav_model::cases;
use ivisnav_model::fixed;
use ivisnav_model::fp32;
use ivisnav_model::fpvec::FpStream;
use ivisnav_model::funcov::groups::{self, FpBins};
use ivisnav_sim::fpcheck::{self, FpBench, FpFailure, Kind, MAX_KEPT};
use ivisnav_sim::{Model, ModelOptions};

use crate::campaign::{
    CampaignError as FuzzError, FailureStore, Progress, Shard, Unit, MODEL_LOCK,
};
use crate::exit::Exit;

/// Random vectors per block.
pub const BLOCK: u64 = 1 << 20;

/// Arguments of `ivisnav fuzz-fp`.
#[derive(Debug, Clone, clap::Args)]
pub struct FuzzFpArgs {
    /// Random vectors in the whole campaign (all shards together), after
    /// the 9,065 directed ones (which shard 0 runs).
    #[arg(long)]
    pub vectors: u64,
    /// Campaign seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run shard K of M (0 <= K < M): the blocks b with b % M == K.
    #[arg(long, value_name = "K/M")]
    pub shard: Option<String>,
    /// Threads, each with its own Verilated fp_units_tb.
    #[arg(long, default_value_t = 1)]
    pub jobs: usize,
    /// Write each failing block's mismatches to DIR/failures/fp-block-<b>.txt,
    /// and the functional coverage to DIR/coverage.json, .txt and .png.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Random vectors per block (for tests; blocks are the unit of sharding).
    #[arg(long, hide = true, default_value_t = BLOCK)]
    pub block_size: u64,
    /// Self-test: flip bit 0 of the adder's expected result for vector I.
    #[arg(long, hide = true, value_name = "I")]
    pub inject_failure: Option<u64>,
}

/// One block of the campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Block {
    /// Block number.
    pub b: u64,
    /// Its stream seed.
    pub seed: u64,
    /// Random vectors in it.
    pub random: u64,
    /// Campaign index of its first vector.
    pub first: u64,
    /// Whether it starts with the directed vectors (block 0).
    pub directed: bool,
}

/// The blocks of a campaign of `vectors` random vectors in blocks of
/// `size` (at least one block: block 0 holds the directed vectors).
pub fn blocks(seed: u64, vectors: u64, size: u64) -> Vec<Block> {
    let size = size.max(1);
    let d = FpStream::directed_len() as u64;
    let n = vectors.div_ceil(size).max(1);
    (0..n)
        .map(|b| Block {
            b,
            seed: cases::case_seed(seed, b),
            random: size.min(vectors.saturating_sub(b * size)),
            first: if b == 0 { 0 } else { d + b * size },
            directed: b == 0,
        })
        .collect()
}

impl Block {
    /// Vectors the block sends.
    pub fn len(&self) -> u64 {
        self.random
            + if self.directed {
                FpStream::directed_len() as u64
            } else {
                0
            }
    }

    /// True for a block with nothing to send.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn stream(&self) -> FpStream {
        if self.directed {
            FpStream::new(self.seed, self.random)
        } else {
            FpStream::random_only(self.seed, self.random)
        }
    }
}

enum Msg {
    Done(Block, u64, u64, Vec<FpFailure>, HashMap<FpBins, u64>),
    Fatal(String),
}

/// The functional coverage of a block: each vector's operation on every
/// unit kind of `fp_units_tb` (the adder, multiplier, divider and FMA once
/// each, every converter format), binned as [`groups::FP`] with the bit-true
/// model's results, tallied by bins. (The divider's and FMA's other
/// configurations see the same operands.)
pub fn block_coverage(block: &Block) -> HashMap<FpBins, u64> {
    let mut t: HashMap<FpBins, u64> = HashMap::new();
    let mut seen_div = false;
    let mut seen_fma = false;
    let units: Vec<Kind> = fpcheck::UNITS
        .iter()
        .map(|(_, k)| *k)
        .filter(|k| match k {
            Kind::Div => !std::mem::replace(&mut seen_div, true),
            Kind::Fma => !std::mem::replace(&mut seen_fma, true),
            _ => true,
        })
        .collect();
    for (k, v) in block.stream().enumerate() {
        let idx = block.first + k as u64;
        for kind in &units {
            let bins = match *kind {
                Kind::Add => {
                    let sub = idx & 1 == 1;
                    let r = if sub {
                        fp32::sub(v.a, v.b)
                    } else {
                        fp32::add(v.a, v.b)
                    };
                    FpBins::add(v.a, v.b, sub, r.0)
                }
                Kind::Mul => FpBins::mul(v.a, v.b, fp32::mul(v.a, v.b).0),
                Kind::Div => FpBins::div(v.a, v.b, fp32::div(v.a, v.b).0),
                Kind::Fma => {
                    let (a, b, c, np, nc) = fpcheck::fma_operands(&v, idx);
                    let (a, c) = (a ^ (u32::from(np) << 31), c ^ (u32::from(nc) << 31));
                    FpBins::fma(a, b, c, fp32::fma(a, b, c).0)
                }
                Kind::ToFloat(fmt) => {
                    let raw = fmt.sign_extend(u128::from(v.fix));
                    FpBins::fix2fp(raw, fixed::fix_to_f32(raw, fmt).0)
                }
                Kind::ToFix(fmt) => FpBins::fp2fix(v.a, fmt.frac),
            };
            *t.entry(bins).or_insert(0) += 1;
        }
    }
    t
}

/// Runs `ivisnav fuzz-fp`; returns the exit code.
pub fn run(args: &FuzzFpArgs) -> ExitCode {
    match campaign(args) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("ivisnav: error: {e}");
            ExitCode::from(Exit::Error)
        }
    }
}

fn campaign(args: &FuzzFpArgs) -> Result<ExitCode, FuzzError> {
    if args.jobs == 0 || args.jobs > 256 {
        return Err(FuzzError::Args(format!(
            "--jobs {}: must be 1 to 256",
            args.jobs
        )));
    }
    if args.block_size == 0 {
        return Err(FuzzError::Args("--block-size must be at least 1".into()));
    }
    let shard = args
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()?
        .unwrap_or(Shard::ALL);
    let all = blocks(args.seed, args.vectors, args.block_size);
    let mine: Vec<Block> = all
        .iter()
        .copied()
        .filter(|b| b.b % shard.m == shard.k)
        .collect();
    let total: u64 = mine.iter().map(Block::len).sum();
    eprintln!(
        "ivisnav fuzz-fp: seed {}, shard {shard}: {} of {} blocks, {total} vectors, {} job(s)",
        args.seed,
        mine.len(),
        all.len(),
        args.jobs
    );
    let progress = Progress::new("ivisnav fuzz-fp", Unit::Vectors, total);
    let next = AtomicU64::new(0);
    let t0 = Instant::now();
    let mut vectors = 0u64;
    let mut failures = 0u64;
    let mut kept: Vec<(u64, FpFailure)> = Vec::new();
    let mut fatal: Option<FuzzError> = None;
    let mut cov = groups::coverage();
    std::thread::scope(|scope| {
        let (tx, rx) = mpsc::channel::<Msg>();
        for _ in 0..args.jobs {
            let tx = tx.clone();
            let (next, mine, progress) = (&next, &mine, &progress);
            scope.spawn(move || {
                let model = {
                    let _g = MODEL_LOCK.lock().unwrap_or_else(|p| p.into_inner());
                    Model::with_options(fpcheck::TOP, &ModelOptions::default())
                };
                let mut bench = match model.and_then(FpBench::new) {
                    Ok(mut b) => {
                        b.set_inject(args.inject_failure);
                        b
                    }
                    Err(e) => {
                        let _ = tx.send(Msg::Fatal(format!("cannot open {}: {e}", fpcheck::TOP)));
                        return;
                    }
                };
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst) as usize;
                    let Some(block) = mine.get(i).copied() else {
                        return;
                    };
                    let mut sent = 0u64;
                    let res = bench.run(block.stream(), block.first, |n| {
                        progress.inc(n - sent);
                        sent = n;
                    });
                    match res {
                        Ok(o) => {
                            let tally = block_coverage(&block);
                            if tx
                                .send(Msg::Done(block, o.vectors, o.failures, o.kept, tally))
                                .is_err()
                            {
                                return;
                            }
                        }
                        Err(e) => {
                            let _ = tx.send(Msg::Fatal(format!("block {}: {e}", block.b)));
                            return;
                        }
                    }
                    if bench.reset(2).is_err() {
                        let _ = tx.send(Msg::Fatal("reset of fp_units_tb failed".into()));
                        return;
                    }
                }
            });
        }
        drop(tx);
        for msg in rx {
            match msg {
                Msg::Done(block, n, f, k, tally) => {
                    for (bins, count) in tally {
                        if let Err(e) = bins.sample_into(&mut cov, count) {
                            fatal.get_or_insert(e.into());
                        }
                    }
                    vectors += n;
                    failures += f;
                    if f > 0 {
                        progress.say(format_args!(
                            "block {} (seed {}): {f} mismatches",
                            block.b, block.seed
                        ));
                        if let Some(dir) = &args.out {
                            if let Err(e) = save_block(dir, args, shard, &block, f, &k) {
                                fatal.get_or_insert(e);
                            }
                        }
                    }
                    kept.extend(k.into_iter().map(|x| (block.b, x)));
                    progress.set_failures(failures);
                }
                Msg::Fatal(e) => {
                    fatal.get_or_insert(FuzzError::Harness(e));
                }
            }
        }
    });
    progress.finish();
    if let Some(e) = fatal {
        return Err(e);
    }
    let wall = t0.elapsed().as_secs_f64();
    kept.sort_by_key(|(b, _)| *b);
    for (b, f) in kept.iter().take(MAX_KEPT) {
        println!("mismatch: block {b}: {f}");
    }
    if failures > 0 {
        println!(
            "replay: ivisnav fuzz-fp --vectors {} --seed {} --shard {shard}",
            args.vectors, args.seed
        );
    }
    let d = FpStream::directed_len() as u64;
    let directed = if mine.iter().any(|b| b.directed) {
        d
    } else {
        0
    };
    println!(
        "fp units: seed {}, shard {shard}, {} of {} blocks, {} units per vector",
        args.seed,
        mine.len(),
        all.len(),
        fpcheck::UNITS.len()
    );
    println!("seed: {}", args.seed);
    println!("shard: {shard}");
    println!(
        "vectors: {vectors} ({directed} directed, {} random)",
        vectors - directed
    );
    println!("failures: {failures}");
    if let Some(sum) = cov.group_summary(groups::FP) {
        println!("coverage: {sum}");
    }
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| crate::campaign::io_err(dir, e))?;
        crate::fuzz::write_coverage(dir, &cov)?;
        println!(
            "coverage files: {}",
            dir.join(crate::fuzz::COVERAGE_TXT).display()
        );
    }
    let rate = if wall > 0.0 {
        vectors as f64 / wall
    } else {
        0.0
    };
    println!(
        "vectors/s: {rate:.0} ({} job(s), {:.0} per job, {wall:.2} s)",
        args.jobs,
        rate / args.jobs as f64
    );
    Ok(if failures > 0 {
        ExitCode::from(Exit::Mismatch)
    } else {
        ExitCode::SUCCESS
    })
}

fn save_block(
    dir: &std::path::Path,
    args: &FuzzFpArgs,
    shard: Shard,
    block: &Block,
    failures: u64,
    kept: &[FpFailure],
) -> Result<(), FuzzError> {
    let store = FailureStore::open(dir)?;
    let mut t = format!(
        "# ivisnav fuzz-fp: a block with mismatches\nseed = {}\nvectors = {}\nshard = {shard}\nblock = {}\nblock_seed = {}\nfirst_index = {}\nfailures = {failures}\nreplay = ivisnav fuzz-fp --vectors {} --seed {} --shard {shard}\n",
        args.seed, args.vectors, block.b, block.seed, block.first, args.vectors, args.seed
    );
    for f in kept {
        t.push_str(&format!("mismatch = {f}\n"));
    }
    store.write(&format!("fp-block-{}.txt", block.b), &t)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_cover_the_campaign_once() {
        let d = FpStream::directed_len() as u64;
        let bl = blocks(3, 25, 10);
        assert_eq!(bl.len(), 3);
        assert_eq!(bl.iter().map(|b| b.random).collect::<Vec<_>>(), [10, 10, 5]);
        assert_eq!(bl[0].len(), d + 10);
        assert_eq!(bl[1].first, d + 10);
        assert_eq!(bl[2].first, d + 20);
        assert_ne!(bl[1].seed, bl[2].seed);
        assert_eq!(blocks(3, 0, 10).len(), 1);
        assert_eq!(blocks(3, 0, 10)[0].len(), d);
        assert_eq!(bl[1].stream().count(), 10);
    }
}
