//! `ivisnav mutate`: mutation testing of the RTL by the harness itself.
//!
//! Every single-site mutant of the RTL files ([`DEFAULT_FILES`]; the kinds
//! are in [`sites`]) has an id, its index in the list of all sites (stable
//! while the files do not change; `--list` prints them). A run draws
//! `--sample K` of them with `--seed S` (or takes `--only ID...`), and for
//! each one:
//! 1. writes the mutated file into a copy of `rtl/` under `--out DIR/work`;
//! 2. runs the fast selection against it, with `IVISNAV_ROOT` pointing at
//!    that copy: `ivisnav fuzz --cases C` (back to back, its default) through the full
//!    top (the cases run one after the other with no reset between them,
//!    as the driver runs problems, so a state one run leaves behind shows;
//!    every case bit for bit against the bit-true model, its flags, CYCLES
//!    against the latency model, the error bound, the AXI4-Lite protocol
//!    monitor), the regressions that check the mutated module on a top of
//!    its own ([`TARGETED`]: an Icarus bench, the register block's AXI
//!    tests, the engine's tests), and for a mutant of a binary32 unit or of `lzc`, `ivisnav
//!    fuzz-fp --vectors V` (the units against SoftFloat); a mutant that
//!    survives those also runs [`SURVIVOR_TESTS`] (the full top from
//!    random initial states, and SOFT_RESET in every cycle of a run
//!    followed at once by START). The Verilated tops are
//!    rebuilt incrementally in the campaign's own model cache,
//!    `--out/cache` (only the objects the mutated module touches
//!    recompile; the first mutant builds each top once);
//! 3. with `--full`, runs the full RTL regression on a survivor (`cargo
//!    test --release -p ivisnav-sim` against the copy);
//! 4. appends its line to `DIR/mutants.csv` (id, file, line, kind, the
//!    original and the mutated text, status, what killed it, seconds).
//!
//! A status is `killed` (by `fuzz`, `fuzz-fp` or `regression`), `survived`,
//! or `invalid` (the mutant does not build: Verilator rejects it). The
//! score is killed / (killed + survived). `DIR/report.txt` gives the score,
//! the counts by kind and the survivors with file:line and diff; it is
//! rewritten after every mutant. `--shard K/M` takes the drawn mutants
//! with position % M == K; `--resume` skips the ids already in
//! `mutants.csv`. With `--equiv`, a survivor of the fast selection is
//! screened by a formal miter of its module against the original
//! ([`equiv`]): one proved equivalent is `equivalent` (left out of the
//! score, and not run further); for the others the miter's verdict
//! (`differs`: a real gap; `unknown`) is recorded in `killed_by`. What no
//! proof settles is triaged by hand (a test that kills it, or the argument
//! that it is equivalent), docs/verification.md, "Mutation testing".
//!
//! Exit codes: 0 the run finished (whatever the score); 1 bad arguments or
//! a harness error.

pub mod equiv;
pub mod sites;

use std::collections::BTreeSet;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

use rand::seq::SliceRandom;
use rand::SeedableRng;

use crate::campaign::{io_err, write_atomic, CampaignError, Shard};
use crate::exit::Exit;
pub use sites::{mutants_of, Mutant};

/// The RTL files mutated by default: the core and the binary32 units, not
/// the generated ROM, the test benches, the include files or `mac_array.v`
/// (instances and wiring only: it has no site).
pub const DEFAULT_FILES: &[&str] = &[
    "rtl/common/lzc.v",
    "rtl/core/core_a_loader.v",
    "rtl/core/core_block_scale.v",
    "rtl/core/core_cert_check.v",
    "rtl/core/core_dx_scale.v",
    "rtl/core/core_m_fixed.v",
    "rtl/core/core_mv_stage.v",
    "rtl/core/core_newton_store.v",
    "rtl/core/core_p1p2_terms.v",
    "rtl/core/core_p_collect.v",
    "rtl/core/core_rank_seed.v",
    "rtl/core/core_row_store.v",
    "rtl/core/core_sequencer.v",
    "rtl/core/core_x_out.v",
    "rtl/core/core_x_update.v",
    "rtl/core/fpe.v",
    "rtl/core/ivisnav_core.v",
    "rtl/core/ivisnav_regs.v",
    "rtl/core/ivisnav_top.v",
    "rtl/core/mac_pe.v",
    "rtl/core/matvec_mac.v",
    "rtl/core/regs_addr_decode.v",
    "rtl/core/regs_input_bank.v",
    "rtl/core/regs_read_channel.v",
    "rtl/core/regs_write_channel.v",
    "rtl/fp/fix2fp.v",
    "rtl/fp/fp2fix.v",
    "rtl/fp/fp32_add.v",
    "rtl/fp/fp32_div.v",
    "rtl/fp/fp32_fma.v",
    "rtl/fp/fp32_mul.v",
];

/// Header of `mutants.csv`.
pub const MUTANTS_HEADER: &str = "id,file,line,kind,original,mutated,status,killed_by,seconds";

/// Arguments of `ivisnav mutate`.
#[derive(Debug, Clone, clap::Args)]
pub struct MutateArgs {
    /// Mutants to draw from all sites (0: every site).
    #[arg(long, default_value_t = 20)]
    pub sample: usize,
    /// Seed of the draw and of the fast selection's campaigns.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run only these mutant ids (from --list), instead of a draw.
    #[arg(long, value_name = "ID", num_args = 1..)]
    pub only: Vec<usize>,
    /// Print every site (id, file:line, kind, change) and stop.
    #[arg(long)]
    pub list: bool,
    /// Run shard K of M of the drawn mutants.
    #[arg(long, value_name = "K/M")]
    pub shard: Option<String>,
    /// Directory for mutants.csv, report.txt and the work copy of rtl/.
    #[arg(long, default_value = "out/mutate")]
    pub out: PathBuf,
    /// Skip the mutants already recorded in --out/mutants.csv.
    #[arg(long)]
    pub resume: bool,
    /// `ivisnav fuzz` cases per mutant (the fast selection).
    #[arg(long, default_value_t = 300)]
    pub fast_cases: u64,
    /// `ivisnav fuzz-fp` vectors per mutant of a binary32 unit or lzc.
    #[arg(long, default_value_t = 20000)]
    pub fp_vectors: u64,
    /// Run the full RTL regression (cargo test -p ivisnav-sim) on the
    /// survivors of the fast selection.
    #[arg(long)]
    pub full: bool,
    /// Screen the survivors of the fast selection with a formal miter of
    /// the mutated module against the original (Yosys `sat -tempinduct`).
    #[arg(long)]
    pub equiv: bool,
    /// Induction depth of the miter (cycles after reset).
    #[arg(long, default_value_t = 24)]
    pub equiv_depth: u32,
    /// Time limit of one miter, in seconds (a small module's miter closes
    /// in seconds; the datapath's wide ones run out of any limit).
    #[arg(long, default_value_t = 60)]
    pub equiv_limit: u64,
    /// The repository (rtl/ and, for --full, the cargo workspace).
    #[arg(long, default_value = ".")]
    pub root: PathBuf,
}

/// A mutant and its global id.
#[derive(Debug, Clone)]
pub struct Site {
    /// Index in the list of all sites.
    pub id: usize,
    /// The mutant.
    pub mutant: Mutant,
}

/// The files' texts: (path relative to the root, text).
pub type Texts = Vec<(String, String)>;

/// Every site of `files` under `root`, with ids, and the files' texts.
pub fn all_sites(root: &Path, files: &[&str]) -> Result<(Vec<Site>, Texts), CampaignError> {
    let mut sites = Vec::new();
    let mut texts = Vec::new();
    for f in files {
        let p = root.join(f);
        let text = std::fs::read_to_string(&p).map_err(|e| io_err(&p, e))?;
        for m in mutants_of(f, &text) {
            sites.push(Site {
                id: sites.len(),
                mutant: m,
            });
        }
        texts.push((f.to_string(), text));
    }
    Ok((sites, texts))
}

/// The ids a run takes: `only`, or `sample` drawn with `seed` (all when 0),
/// in increasing order.
pub fn draw(n_sites: usize, sample: usize, seed: u64, only: &[usize]) -> Vec<usize> {
    if !only.is_empty() {
        let mut v: Vec<usize> = only.to_vec();
        v.sort_unstable();
        v.dedup();
        return v;
    }
    let mut ids: Vec<usize> = (0..n_sites).collect();
    if sample > 0 && sample < n_sites {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        ids.shuffle(&mut rng);
        ids.truncate(sample);
        ids.sort_unstable();
    }
    ids
}

/// The outcome of one mutant.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Verdict {
    /// `killed`, `survived`, `equivalent` or `invalid`.
    pub status: &'static str,
    /// What killed it (`fuzz`, `test <target>`, `fuzz-fp`, `regression`), why it is
    /// invalid (`build`), what proved it equivalent (`miter`), or for a
    /// survivor screened with `--equiv` the miter's verdict (`miter:
    /// differs`, `miter: unknown (...)`).
    pub by: String,
}

/// The regressions that check a module on its own top, run in the fast
/// selection for that module's mutants: (module, test target of the
/// simulation crate, test-name filter). The Icarus benches
/// (`module_benches.rs`, each test named after its module), the register
/// block's AXI4-Lite tests on `regs_tb` (directed and 100k random
/// transactions against a shadow model), the engine's own tests, the
/// datapath top's random problems for the datapath's files, and the edge
/// case that raises OVERFLOW for the files that raise it.
pub const TARGETED: &[(&str, &str, &str)] = &[
    ("core_dx_scale", "module_benches", "core_dx_scale"),
    ("core_x_update", "module_benches", "core_x_update"),
    ("core_cert_check", "module_benches", "core_cert_check"),
    ("core_newton_store", "module_benches", "core_newton_store"),
    ("core_row_store", "module_benches", "core_row_store"),
    ("core_rank_seed", "module_benches", "core_rank_seed"),
    ("lzc", "module_benches", "lzc"),
    ("mac_pe", "module_benches", "mac_pe"),
    ("matvec_mac", "module_benches", "matvec_mac"),
    ("regs_input_bank", "module_benches", "regs_input_bank"),
    ("fpe", "fpe", ""),
    // (random problems through the datapath top, every other one with a
    // full W: the fuzz campaign's problems all have a diagonal W)
    ("core_a_loader", "core_datapath", "random_problems"),
    ("core_block_scale", "core_datapath", "random_problems"),
    ("core_dx_scale", "core_datapath", "random_problems"),
    ("core_mv_stage", "core_datapath", "random_problems"),
    ("core_p1p2_terms", "core_datapath", "random_problems"),
    ("core_p_collect", "core_datapath", "random_problems"),
    ("core_row_store", "core_datapath", "random_problems"),
    ("core_sequencer", "core_datapath", "random_problems"),
    ("core_x_out", "core_datapath", "random_problems"),
    ("core_x_update", "core_datapath", "random_problems"),
    ("ivisnav_core", "core_datapath", "random_problems"),
    ("mac_pe", "core_datapath", "random_problems"),
    ("matvec_mac", "core_datapath", "random_problems"),
    // (OVERFLOW: an estimate beyond the x format, which no fuzz family
    // produces)
    ("core_dx_scale", "edge_cases", "beyond_the_x_format"),
    ("core_sequencer", "edge_cases", "beyond_the_x_format"),
    ("core_x_update", "edge_cases", "beyond_the_x_format"),
    ("ivisnav_core", "edge_cases", "beyond_the_x_format"),
    // (the certificate step: its outcomes through both builds)
    ("core_cert_check", "core_cert", ""),
    ("core_newton_store", "core_cert", ""),
    ("core_mv_stage", "core_cert", ""),
    ("core_sequencer", "core_cert", ""),
    ("fpe", "core_cert", ""),
    ("core_p_collect", "core_cert", ""),
    ("ivisnav_core", "core_cert", ""),
    // (the rank proof after a failed certificate: its outcomes through
    // both builds)
    ("core_rank_seed", "core_cert", ""),
    ("core_x_update", "core_cert", ""),
    ("core_dx_scale", "core_cert", ""),
    // (the A shift: every value of s through both tops)
    ("core_row_store", "edge_cases", "every_a_shift"),
    ("core_a_loader", "edge_cases", "every_a_shift"),
    ("ivisnav_regs", "axil_regs", ""),
    ("ivisnav_regs", "axil_random", ""),
    ("regs_addr_decode", "axil_regs", ""),
    ("regs_addr_decode", "axil_random", ""),
    ("regs_input_bank", "axil_regs", ""),
    ("regs_input_bank", "axil_random", ""),
    ("regs_read_channel", "axil_regs", ""),
    ("regs_read_channel", "axil_random", ""),
    ("regs_write_channel", "axil_regs", ""),
    ("regs_write_channel", "axil_random", ""),
];

/// The regressions every mutant that survived the rest of the fast
/// selection runs (slower, or needing a top of their own): (test target,
/// filter). The full top from random initial states (`--x-initial
/// unique`, three seeds), which finds a register that reset no longer
/// defines: the other tops start from zeros; and SOFT_RESET in every cycle
/// of a run followed at once by START, which finds a reset that no longer
/// stops what the interrupted run had in flight.
pub const SURVIVOR_TESTS: &[(&str, &str)] = &[
    ("benchtop_rtl", "random_initial_state"),
    ("benchtop_rtl", "soft_reset_in_any_cycle"),
];

/// The message of a check whose mutant Verilator rejected.
const BUILD_FAILED: &str = "the mutant does not build";

fn is_fp_file(f: &str) -> bool {
    f.starts_with("rtl/fp/") || f.starts_with("rtl/common/")
}

/// Runs one check; `Ok(true)` when it passed, `Ok(false)` when it failed
/// (a mismatch, exit 3, or the harness stopping on the model, e.g. an ID
/// register that reads wrong, exit 1), `Err(msg)` when the mutant did not
/// build or the check could not run.
fn check(cmd: &mut Command, what: &str) -> Result<bool, String> {
    let out = cmd
        .output()
        .map_err(|e| format!("cannot run {what}: {e}"))?;
    let stderr = String::from_utf8_lossy(&out.stderr);
    match out.status.code() {
        Some(0) => Ok(true),
        Some(3) => Ok(false),
        // (killed from outside: no verdict on the mutant)
        None => Err(format!("{what} was stopped by a signal")),
        // Verilator refused the mutant (its lint warnings are errors)
        _ if stderr.contains("%Error") || stderr.contains("%Warning") => {
            Err(format!("{what}: {BUILD_FAILED}"))
        }
        // the model built but the harness stopped on it (it could not
        // identify the core, a bus that never answers): the RTL is wrong
        _ => Ok(false),
    }
}

fn run_mutant(args: &MutateArgs, work: &Path, m: &Mutant, id: usize) -> Result<Verdict, String> {
    let exe = std::env::current_exe().map_err(|e| format!("the ivisnav binary: {e}"))?;
    let scratch = work.join(format!("run-{id}"));
    let _ = std::fs::remove_dir_all(&scratch);
    // the mutants' models live in a cache of their own (`--out/cache`,
    // unless IVISNAV_MODEL_CACHE says otherwise), so a regression run
    // beside the campaign never waits for, or rebuilds over, a mutant
    let cache = std::env::var_os("IVISNAV_MODEL_CACHE")
        .map(PathBuf::from)
        .unwrap_or_else(|| work.parent().unwrap_or(work).join("cache"));
    // (a stuck bit `(e) | 1'b1` widens 1'b1 to e's width, as Verilog
    // does; Verilator only warns about it, and a mutant is not invalid
    // for a width warning alone)
    let vflags = match std::env::var("IVISNAV_VERILATOR_FLAGS") {
        Ok(f) => format!("{f} -Wno-WIDTH"),
        Err(_) => "-Wno-WIDTH".to_string(),
    };
    let env_cmd = |sub: &str| {
        let mut c = Command::new(&exe);
        c.arg(sub)
            .env("IVISNAV_ROOT", work)
            .env("IVISNAV_MODEL_CACHE", &cache)
            .env("IVISNAV_VERILATOR_FLAGS", &vflags);
        c
    };
    let invalid = |msg: &str| {
        if msg.ends_with(BUILD_FAILED) {
            Ok(Verdict {
                status: "invalid",
                by: "build".into(),
            })
        } else {
            Err(msg.to_string())
        }
    };
    let mut fuzz = env_cmd("fuzz");
    fuzz.args([
        "--cases",
        &args.fast_cases.to_string(),
        "--seed",
        &args.seed.to_string(),
        "--top",
        "full",
        "--first-failure",
        "--pgo",
        "off",
    ])
    .arg("--out")
    .arg(scratch.join("fuzz"));
    match check(&mut fuzz, "ivisnav fuzz") {
        Ok(true) => {}
        Ok(false) => {
            return Ok(Verdict {
                status: "killed",
                by: "fuzz".into(),
            })
        }
        Err(msg) => return invalid(&msg),
    }
    let stem = Path::new(&m.file)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("");
    // one regression test of the simulation crate against the mutant:
    // `Some(verdict)` when it decides the mutant
    let sim_test = |target: &str, filter: &str| -> Result<Option<Verdict>, String> {
        let mut t = Command::new("cargo");
        t.args(["test", "--release", "-p", "ivisnav-sim", "--quiet"])
            .args(["--test", target, "--", filter])
            .current_dir(&args.root)
            .env("IVISNAV_ROOT", work)
            .env("IVISNAV_MODEL_CACHE", &cache)
            .env("IVISNAV_VERILATOR_FLAGS", &vflags);
        match check(&mut t, target) {
            Ok(true) => Ok(None),
            Ok(false) => Ok(Some(Verdict {
                status: "killed",
                by: format!("test {target}"),
            })),
            Err(msg) => invalid(&msg).map(Some),
        }
    };
    for &(_, target, filter) in TARGETED.iter().filter(|(module, _, _)| *module == stem) {
        if let Some(v) = sim_test(target, filter)? {
            return Ok(v);
        }
    }
    if is_fp_file(&m.file) {
        let mut fp = env_cmd("fuzz-fp");
        fp.args([
            "--vectors",
            &args.fp_vectors.to_string(),
            "--seed",
            &args.seed.to_string(),
        ]);
        match check(&mut fp, "ivisnav fuzz-fp") {
            Ok(true) => {}
            Ok(false) => {
                return Ok(Verdict {
                    status: "killed",
                    by: "fuzz-fp".into(),
                })
            }
            Err(msg) => return invalid(&msg),
        }
    }
    for &(target, filter) in SURVIVOR_TESTS {
        if let Some(v) = sim_test(target, filter)? {
            return Ok(v);
        }
    }
    let mut screened = String::new();
    if args.equiv {
        let v = equiv::screen(
            "yosys",
            &args.root,
            work,
            &m.file,
            &scratch.join("equiv"),
            args.equiv_depth,
            std::time::Duration::from_secs(args.equiv_limit),
        );
        if v == equiv::Equiv::Equivalent {
            let _ = std::fs::remove_dir_all(&scratch);
            return Ok(Verdict {
                status: "equivalent",
                by: "miter".into(),
            });
        }
        screened = format!("miter: {}", v.word());
    }
    if args.full {
        let out = Command::new("cargo")
            .args(["test", "--release", "-p", "ivisnav-sim", "--quiet"])
            .current_dir(&args.root)
            .env("IVISNAV_ROOT", work)
            .env("IVISNAV_MODEL_CACHE", &cache)
            .env("IVISNAV_VERILATOR_FLAGS", &vflags)
            .output()
            .map_err(|e| format!("cannot run cargo test: {e}"))?;
        if !out.status.success() {
            return Ok(Verdict {
                status: "killed",
                by: "regression".into(),
            });
        }
    }
    let _ = std::fs::remove_dir_all(&scratch);
    Ok(Verdict {
        status: "survived",
        by: screened,
    })
}

fn csv_field(s: &str) -> String {
    let flat = s.split_whitespace().collect::<Vec<_>>().join(" ");
    if flat.contains([',', '"']) {
        format!("\"{}\"", flat.replace('"', "\"\""))
    } else {
        flat
    }
}

/// One recorded mutant (a line of `mutants.csv`).
#[derive(Debug, Clone)]
struct Row {
    id: usize,
    describe: String,
    kind: String,
    status: String,
    by: String,
    seconds: f64,
}

fn read_rows(path: &Path) -> Result<Vec<Row>, CampaignError> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(Vec::new());
    };
    let mut rows = Vec::new();
    let mut rd = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    for (i, rec) in rd.records().enumerate() {
        let bad = |msg: String| CampaignError::Record {
            path: path.to_path_buf(),
            line: i + 2,
            column: 1,
            field: "id",
            msg,
        };
        let r = rec.map_err(|e| bad(e.to_string()))?;
        let get = |k: usize| r.get(k).unwrap_or("").to_string();
        let id = get(0)
            .parse::<usize>()
            .map_err(|_| bad(format!("`{}` is not an id", get(0))))?;
        rows.push(Row {
            id,
            describe: format!(
                "{}:{} {}: `{}` -> `{}`",
                get(1),
                get(2),
                get(3),
                get(4),
                get(5)
            ),
            kind: get(3),
            status: get(6),
            by: get(7),
            seconds: get(8).parse().unwrap_or(0.0),
        });
    }
    Ok(rows)
}

/// The report of the recorded mutants.
fn report(rows: &[Row], sites: &[Site], texts: &[(String, String)]) -> String {
    let n = |st: &str| rows.iter().filter(|r| r.status == st).count();
    let (killed, survived, invalid) = (n("killed"), n("survived"), n("invalid"));
    let equivalent = n("equivalent");
    let scored = killed + survived;
    let score = if scored > 0 {
        100.0 * killed as f64 / scored as f64
    } else {
        0.0
    };
    let secs: f64 = rows.iter().map(|r| r.seconds).sum();
    let mut t = format!(
        "ivisnav mutate\nmutants: {}\nkilled: {killed} (fuzz {}, targeted tests {}, fuzz-fp {}, regression {})\nsurvived: {survived}\nequivalent: {equivalent} (proved by the miter; not scored)\ninvalid: {invalid}\nscore: {score:.1} % of {scored} valid mutants\ntime per mutant: {:.1} s\n",
        rows.len(),
        rows.iter().filter(|r| r.by == "fuzz").count(),
        rows.iter().filter(|r| r.by.starts_with("test ")).count(),
        rows.iter().filter(|r| r.by == "fuzz-fp").count(),
        rows.iter().filter(|r| r.by == "regression").count(),
        if rows.is_empty() { 0.0 } else { secs / rows.len() as f64 },
    );
    let kinds: BTreeSet<&str> = rows.iter().map(|r| r.kind.as_str()).collect();
    for k in kinds {
        let of = |st: &str| {
            rows.iter()
                .filter(|r| r.kind == k && r.status == st)
                .count()
        };
        t.push_str(&format!(
            "  {k}: {} killed, {} survived, {} invalid\n",
            of("killed"),
            of("survived"),
            of("invalid")
        ));
    }
    t.push_str("survivors:\n");
    for r in rows.iter().filter(|r| r.status == "survived") {
        let miter = if r.by.is_empty() {
            String::new()
        } else {
            format!(" [{}]", r.by)
        };
        t.push_str(&format!("  #{} {}{miter}\n", r.id, r.describe));
        if let Some(s) = sites.get(r.id) {
            if let Some((_, text)) = texts.iter().find(|(f, _)| *f == s.mutant.file) {
                let line = text.lines().nth(s.mutant.line - 1).unwrap_or("");
                let mutated = s.mutant.apply(text);
                let new_line = mutated.lines().nth(s.mutant.line - 1).unwrap_or("");
                t.push_str(&format!(
                    "    - {}\n    + {}\n",
                    line.trim(),
                    new_line.trim()
                ));
            }
        }
    }
    t
}

fn copy_dir(from: &Path, to: &Path) -> Result<(), CampaignError> {
    std::fs::create_dir_all(to).map_err(|e| io_err(to, e))?;
    for e in std::fs::read_dir(from).map_err(|e| io_err(from, e))? {
        let e = e.map_err(|e| io_err(from, e))?;
        let p = e.path();
        let q = to.join(e.file_name());
        if p.is_dir() {
            copy_dir(&p, &q)?;
        } else {
            std::fs::copy(&p, &q).map_err(|e| io_err(&q, e))?;
        }
    }
    Ok(())
}

fn run(args: &MutateArgs) -> Result<(), CampaignError> {
    let (sites, texts) = all_sites(&args.root, DEFAULT_FILES)?;
    if args.list {
        for s in &sites {
            let text = &texts
                .iter()
                .find(|(f, _)| *f == s.mutant.file)
                .map(|(_, t)| t.as_str())
                .unwrap_or("");
            println!("{} {}", s.id, s.mutant.describe(text));
        }
        return Ok(());
    }
    if let Some(&bad) = args.only.iter().find(|&&i| i >= sites.len()) {
        return Err(CampaignError::Args(format!(
            "--only {bad}: the sites are 0 to {}",
            sites.len() - 1
        )));
    }
    let shard = args
        .shard
        .as_deref()
        .map(Shard::parse)
        .transpose()?
        .unwrap_or(Shard::ALL);
    let drawn = draw(sites.len(), args.sample, args.seed, &args.only);
    let mine: Vec<usize> = drawn
        .iter()
        .enumerate()
        .filter(|(pos, _)| *pos as u64 % shard.m == shard.k)
        .map(|(_, &id)| id)
        .collect();
    std::fs::create_dir_all(&args.out).map_err(|e| io_err(&args.out, e))?;
    let csv_path = args.out.join("mutants.csv");
    let done: BTreeSet<usize> = if args.resume && csv_path.exists() {
        read_rows(&csv_path)?.iter().map(|r| r.id).collect()
    } else {
        if csv_path.exists() && !args.resume {
            return Err(CampaignError::Args(format!(
                "{} exists: continue with --resume, or choose another --out",
                csv_path.display()
            )));
        }
        std::fs::write(&csv_path, format!("{MUTANTS_HEADER}\n"))
            .map_err(|e| io_err(&csv_path, e))?;
        BTreeSet::new()
    };
    let work = args.out.join("work");
    let _ = std::fs::remove_dir_all(&work);
    copy_dir(&args.root.join("rtl"), &work.join("rtl"))?;
    let work = std::fs::canonicalize(&work).map_err(|e| io_err(&work, e))?;
    eprintln!(
        "ivisnav mutate: {} sites, {} drawn (seed {}), {} in shard {shard}, {} done before",
        sites.len(),
        drawn.len(),
        args.seed,
        mine.len(),
        mine.iter().filter(|i| done.contains(i)).count()
    );
    let report_path = args.out.join("report.txt");
    for &id in mine.iter().filter(|i| !done.contains(i)) {
        let m = &sites[id].mutant;
        let text = &texts
            .iter()
            .find(|(f, _)| *f == m.file)
            .map(|(_, t)| t.clone())
            .unwrap_or_default();
        let target = work.join(&m.file);
        std::fs::write(&target, m.apply(text)).map_err(|e| io_err(&target, e))?;
        let t0 = Instant::now();
        let verdict = run_mutant(args, &work, m, id);
        std::fs::write(&target, text).map_err(|e| io_err(&target, e))?;
        let v = verdict.map_err(|e| CampaignError::Harness(format!("mutant {id}: {e}")))?;
        let secs = t0.elapsed().as_secs_f64();
        eprintln!(
            "mutant {id}: {} {}{} ({secs:.1} s)",
            m.describe(text),
            v.status,
            if v.by.is_empty() {
                String::new()
            } else {
                format!(" by {}", v.by)
            }
        );
        let line = format!(
            "{id},{},{},{},{},{},{},{},{secs:.1}\n",
            m.file,
            m.line,
            m.kind,
            csv_field(m.original(text)),
            csv_field(&m.replacement),
            v.status,
            csv_field(&v.by)
        );
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&csv_path)
            .map_err(|e| io_err(&csv_path, e))?;
        f.write_all(line.as_bytes())
            .and_then(|_| f.sync_data())
            .map_err(|e| io_err(&csv_path, e))?;
        write_atomic(
            &report_path,
            &report(&read_rows(&csv_path)?, &sites, &texts),
        )?;
    }
    let rep = report(&read_rows(&csv_path)?, &sites, &texts);
    write_atomic(&report_path, &rep)?;
    print!("{rep}");
    Ok(())
}

/// Runs `ivisnav mutate`; prints the report or the error.
pub fn command(args: &MutateArgs) -> ExitCode {
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("ivisnav: error: {e}");
            ExitCode::from(Exit::Error)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_are_seeded_sorted_and_bounded() {
        let a = draw(1000, 20, 7, &[]);
        assert_eq!(a.len(), 20);
        assert!(a.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(a, draw(1000, 20, 7, &[]));
        assert_ne!(a, draw(1000, 20, 8, &[]));
        assert_eq!(draw(5, 0, 1, &[]), [0, 1, 2, 3, 4]);
        assert_eq!(draw(1000, 20, 7, &[9, 3, 9]), [3, 9]);
    }

    #[test]
    fn csv_fields_are_quoted_when_needed() {
        assert_eq!(csv_field("a  +\n b"), "a + b");
        assert_eq!(csv_field("{a, b}"), "\"{a, b}\"");
    }
}
