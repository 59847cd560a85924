//! The formal proof of the AXI4-Lite register file (`ivisnav formal`).
//!
//! `rtl/core/ivisnav_regs.v` carries its properties in a section under
//! `ifdef FORMAL`: the AXI4-Lite master's handshake rules as assumptions,
//! the slave's rules, the request/response bookkeeping, the control FSM
//! and the input/result stability as assertions, and a few cover points.
//! This module turns that section into an AIGER model with Yosys and hands
//! it to ABC (`yosys-abc`, which ships with Yosys), so no SMT solver is
//! needed:
//! - [`prove`]: `pdr` (property-directed reachability) either proves every
//!   assertion for every reachable state, with no depth bound, or reports
//!   the first failing output and frame, and writes the counterexample
//!   (an AIGER witness, `prove.aiw`, beside the model and its map
//!   `prove.aim`);
//! - [`cover`]: every `cover` becomes a bad-state output (a techmap that
//!   negates its condition) and `bmc3 -a` looks for a trace to each within
//!   [`FormalOptions::cover_depth`] cycles. A cover point that no trace
//!   reaches means the assumptions exclude it: the proof would be vacuous
//!   there.
//!
//! The model is prepared as SymbiYosys prepares one for its `abc pdr`
//! engine: `prep`, `async2sync`, `chformal -assume -early`, flatten, map
//! to AND gates, `write_aiger -zinit` (flip-flops without an `initial`
//! value start anywhere; the assumptions put ARESETN low in the first
//! cycle).
//!
//! [`command`] is `ivisnav formal` itself: [`prove`], then [`cover`], one
//! line of output each, and the exit code.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use crate::exit::{fail, Exit};

/// What to prove, and with which tools.
#[derive(Debug, Clone)]
pub struct FormalOptions {
    /// The Verilog source with the `ifdef FORMAL` section.
    pub source: PathBuf,
    /// Its top module.
    pub top: String,
    /// Parameters of the top, `(name, value)`, applied with `chparam -set`.
    pub params: Vec<(String, String)>,
    /// The Yosys binary.
    pub yosys: PathBuf,
    /// ABC as Yosys ships it.
    pub abc: PathBuf,
    /// Where the scripts, models, logs and counterexamples are written.
    pub work: PathBuf,
    /// Cycles within which every cover point must be reached.
    pub cover_depth: usize,
}

impl Default for FormalOptions {
    fn default() -> Self {
        Self {
            source: PathBuf::from("rtl/core/ivisnav_regs.v"),
            top: "ivisnav_regs".into(),
            params: Vec::new(),
            yosys: PathBuf::from("yosys"),
            abc: PathBuf::from("yosys-abc"),
            work: PathBuf::from("out/formal"),
            cover_depth: 16,
        }
    }
}

/// The module a source file holds: the project keeps one module per file,
/// named after it (`rtl/common/lzc.v`: `lzc`).
pub fn module_of(source: &Path) -> Option<String> {
    source.file_stem().map(|t| t.to_string_lossy().into_owned())
}

/// Why a formal run could not give a verdict.
#[derive(Debug, thiserror::Error)]
pub enum FormalError {
    /// A tool binary was not found.
    #[error("{} not found; apt-get install yosys (it ships yosys-abc too)", path.display())]
    ToolMissing {
        /// The binary tried.
        path: PathBuf,
    },
    /// A tool exited with an error.
    #[error("{tool} failed ({status}), log {}:\n{tail}", log.display())]
    ToolFailed {
        /// Which tool.
        tool: &'static str,
        /// Exit status.
        status: String,
        /// The full log.
        log: PathBuf,
        /// Its ERROR lines, or its last lines.
        tail: String,
    },
    /// The top name or a parameter is not acceptable in a Yosys script.
    #[error("invalid {what} `{value}`: no blanks, quotes or `;` in a path, and only letters, digits and _ in a name")]
    BadArgument {
        /// Which argument.
        what: &'static str,
        /// Its value.
        value: String,
    },
    /// ABC's output has no verdict.
    #[error("no verdict in the ABC log {}", log.display())]
    NoVerdict {
        /// The log.
        log: PathBuf,
    },
    /// A file operation failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The path concerned.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}

/// The outcome of [`prove`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    /// Every assertion holds in every reachable state.
    Proved,
    /// An assertion fails.
    Failed {
        /// The failing bad-state output of the model (assertions in
        /// Yosys's cell order).
        output: usize,
        /// ABC's time frame of the failure: frame 0 is the first (reset)
        /// cycle, and a clocked assertion fails one frame after the cycle
        /// whose edge it checks.
        frame: usize,
        /// The counterexample.
        witness: PathBuf,
    },
}

/// The outcome of [`cover`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CoverReport {
    /// Cover points in the model.
    pub total: usize,
    /// `(output, frame)` of each point reached.
    pub reached: Vec<(usize, usize)>,
}

impl CoverReport {
    /// The cover points no trace reached within the bound.
    pub fn missed(&self) -> Vec<usize> {
        (0..self.total)
            .filter(|o| !self.reached.iter().any(|(r, _)| r == o))
            .collect()
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Mode {
    Prove,
    Cover,
}

impl Mode {
    fn name(self) -> &'static str {
        match self {
            Mode::Prove => "prove",
            Mode::Cover => "cover",
        }
    }
}

/// A techmap that turns `cover(c)` into a bad state when `c` holds.
const COVER_AS_BAD: &str = "\
(* techmap_celltype = \"$cover\" *)
module cover_as_bad (A, EN);
    input A, EN;
    \\$assert _TECHMAP_REPLACE_ (.A(!A), .EN(EN));
endmodule
";

fn check_ident(what: &'static str, value: &str) -> Result<(), FormalError> {
    let ok = !value.is_empty() && value.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if ok {
        Ok(())
    } else {
        Err(FormalError::BadArgument {
            what,
            value: value.to_string(),
        })
    }
}

/// A path as a Yosys script argument (Yosys 0.23 keeps quotes as part of
/// a file name, so a path must be free of blanks and quotes).
fn script_path(what: &'static str, p: &Path) -> Result<String, FormalError> {
    let s = p.display().to_string();
    if s.is_empty() || s.chars().any(|c| c.is_whitespace() || c == '"' || c == ';') {
        return Err(FormalError::BadArgument { what, value: s });
    }
    Ok(s)
}

/// The Yosys script that writes the AIGER model of `mode`.
fn script(opts: &FormalOptions, mode: Mode) -> Result<String, FormalError> {
    check_ident("top", &opts.top)?;
    let mut s = String::new();
    let src = script_path("source", &opts.source)?;
    // generated includes (ivisnav_regmap.vh, fp32_defs.vh): beside the
    // source, then in the repository's RTL folders (a broken copy under
    // test lives in a work directory of its own)
    let mut inc = String::new();
    let root = ivisnav_sim::cache::repo_root();
    let dirs = opts
        .source
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .map(Path::to_path_buf)
        .into_iter()
        .chain(ivisnav_sim::tops::RTL_DIRS.iter().map(|d| root.join(d)));
    let mut lib = String::new();
    for d in dirs {
        let d = script_path("include directory", &d)?;
        let _ = write!(inc, " -I{d}");
        let _ = write!(lib, " -libdir {d}");
    }
    // the submodules, found by name in the same folders (`hierarchy
    // -libdir` reads them with these defaults)
    let _ = writeln!(s, "verilog_defaults -add{inc}");
    let _ = writeln!(s, "read_verilog -formal -DFORMAL {src}");
    for (k, v) in &opts.params {
        check_ident("parameter name", k)?;
        check_ident("parameter value", v)?;
        let _ = writeln!(s, "chparam -set {k} {v} {}", opts.top);
    }
    let _ = writeln!(s, "hierarchy{lib} -top {}", opts.top);
    let _ = writeln!(s, "prep -top {}", opts.top);
    match mode {
        Mode::Prove => s.push_str("chformal -cover -remove\n"),
        Mode::Cover => {
            let map = script_path("work directory", &opts.work.join("cover_as_bad.v"))?;
            let _ = writeln!(s, "chformal -assert -remove");
            let _ = writeln!(s, "techmap -map {map} t:$cover");
        }
    }
    // the SymbiYosys preparation for an AIGER engine, lean
    s.push_str(
        "async2sync\nchformal -assume -early\ndffunmap\nflatten\nsetattr -unset keep\n\
         delete -output\nopt_clean\nmemory_map\ntechmap\nopt -fast\ndffunmap\n\
         abc -g AND -fast\nopt_clean\n",
    );
    let base = script_path("work directory", &opts.work.join(mode.name()))?;
    let _ = writeln!(s, "write_aiger -I -B -zinit -map {base}.aim {base}.aig");
    Ok(s)
}

fn write(path: &Path, text: &str) -> Result<(), FormalError> {
    std::fs::write(path, text).map_err(|source| FormalError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Runs `tool args`, writing its output to `log`; returns the output.
fn run(tool: &'static str, bin: &Path, args: &[&str], log: &Path) -> Result<String, FormalError> {
    let out = Command::new(bin).args(args).output().map_err(|e| {
        if e.kind() == std::io::ErrorKind::NotFound {
            FormalError::ToolMissing {
                path: bin.to_path_buf(),
            }
        } else {
            FormalError::Io {
                path: bin.to_path_buf(),
                source: e,
            }
        }
    })?;
    let mut text = String::from_utf8_lossy(&out.stdout).into_owned();
    text.push_str(&String::from_utf8_lossy(&out.stderr));
    write(log, &text)?;
    if !out.status.success() {
        return Err(FormalError::ToolFailed {
            tool,
            status: out.status.to_string(),
            log: log.to_path_buf(),
            tail: crate::synth::failure_tail(&text),
        });
    }
    Ok(text)
}

/// Builds the model of `mode`; returns the path of its `.aig`.
fn model(opts: &FormalOptions, mode: Mode) -> Result<PathBuf, FormalError> {
    std::fs::create_dir_all(&opts.work).map_err(|source| FormalError::Io {
        path: opts.work.clone(),
        source,
    })?;
    if mode == Mode::Cover {
        write(&opts.work.join("cover_as_bad.v"), COVER_AS_BAD)?;
    }
    let ys = opts.work.join(format!("{}.ys", mode.name()));
    write(&ys, &script(opts, mode)?)?;
    let ys_s = ys.display().to_string();
    let log = opts.work.join(format!("{}.yosys.log", mode.name()));
    run("yosys", &opts.yosys, &["-q", "-s", &ys_s], &log)?;
    Ok(opts.work.join(format!("{}.aig", mode.name())))
}

/// Proves the assertions of `opts.source` for every reachable state.
pub fn prove(opts: &FormalOptions) -> Result<Verdict, FormalError> {
    check(opts, "pdr", "prove")
}

/// Looks for an assertion failure within `depth` cycles (ABC's `bmc3`):
/// faster than [`prove`] at finding a shallow counterexample, but a
/// [`Verdict::Proved`] here means only "none within `depth`".
pub fn bounded(opts: &FormalOptions, depth: usize) -> Result<Verdict, FormalError> {
    check(opts, &format!("bmc3 -F {depth}"), "bounded")
}

/// Runs ABC's `engine` on the assertion model; its log is `<name>.abc.log`.
fn check(opts: &FormalOptions, engine: &str, name: &str) -> Result<Verdict, FormalError> {
    let aig = model(opts, Mode::Prove)?;
    let witness = opts.work.join("prove.aiw");
    let cmd = format!(
        "read_aiger {}; fold; strash; {engine}; write_cex -a {}",
        aig.display(),
        witness.display()
    );
    let log = opts.work.join(format!("{name}.abc.log"));
    let text = run("yosys-abc", &opts.abc, &["-c", &cmd], &log)?;
    // bmc3 when it finds nothing within its bound
    if text.contains("No output asserted in") {
        return Ok(Verdict::Proved);
    }
    parse_pdr(&text, &witness).ok_or(FormalError::NoVerdict { log })
}

/// Looks for a trace to every cover point of `opts.source`. A source
/// without one (a module whose inputs no assumption restricts, such as the
/// combinational `lzc`) gives an empty report.
pub fn cover(opts: &FormalOptions) -> Result<CoverReport, FormalError> {
    let text = std::fs::read_to_string(&opts.source).map_err(|source| FormalError::Io {
        path: opts.source.clone(),
        source,
    })?;
    if !text.contains("cover(") {
        return Ok(CoverReport {
            total: 0,
            reached: Vec::new(),
        });
    }
    let aig = model(opts, Mode::Cover)?;
    let cmd = format!(
        "read_aiger {}; fold; strash; print_stats; bmc3 -a -F {}",
        aig.display(),
        opts.cover_depth
    );
    let log = opts.work.join("cover.abc.log");
    let text = run("yosys-abc", &opts.abc, &["-c", &cmd], &log)?;
    parse_bmc_all(&text).ok_or(FormalError::NoVerdict { log })
}

/// `(output, frame)` of a line in which ABC reports an output asserted:
/// `Output 7 of miter "x" was asserted in frame 3.  Time = ...` (`pdr`,
/// `bmc3`) or `Output 3 was asserted in frame  5 (solved 4 out of 4
/// outputs).` (`bmc3 -a`).
fn asserted(line: &str) -> Option<(usize, usize)> {
    let (output, rest) = line.strip_prefix("Output ")?.split_once(' ')?;
    let frame = rest.split("asserted in frame").nth(1)?.trim_start();
    let frame = frame.split(|c: char| !c.is_ascii_digit()).next()?;
    Some((output.parse().ok()?, frame.parse().ok()?))
}

/// The verdict in the output of ABC's `pdr` (or `bmc3` that found a
/// failure).
pub fn parse_pdr(text: &str, witness: &Path) -> Option<Verdict> {
    if text.lines().any(|l| l.starts_with("Property proved")) {
        return Some(Verdict::Proved);
    }
    let (output, frame) = text.lines().find_map(asserted)?;
    Some(Verdict::Failed {
        output,
        frame,
        witness: witness.to_path_buf(),
    })
}

/// The cover points reached in the output of ABC's `print_stats; bmc3 -a`.
pub fn parse_bmc_all(text: &str) -> Option<CoverReport> {
    // print_stats after fold: "... : i/o = 1048/    4  lat = ..."; fold
    // has turned the assumptions (AIGER constraints) into logic, so the
    // outputs left are the cover points
    let total = text.lines().find_map(|l| {
        let rest = l.split("i/o =").nth(1)?;
        let outs = rest.split('/').nth(1)?;
        outs.split_whitespace().next()?.parse::<usize>().ok()
    })?;
    let reached = text.lines().filter_map(asserted).collect();
    Some(CoverReport { total, reached })
}

// ----------------------------------------------------------------------
// the command
// ----------------------------------------------------------------------

/// The flags of `ivisnav formal`; [`command`] turns them into
/// [`FormalOptions`].
#[derive(Debug, Clone)]
pub struct FormalArgs {
    /// Beacon count N (parameter of `ivisnav_regs`; short for
    /// `--param N=..`, applied after the `--param`s).
    pub n: Option<usize>,
    /// The source with the `ifdef FORMAL` section; its top is the module
    /// named after the file ([`module_of`]).
    pub source: PathBuf,
    /// Parameters of the top, `(name, value)`.
    pub params: Vec<(String, String)>,
    /// Scripts, models, logs and counterexamples go here.
    pub out: PathBuf,
    /// Cycles within which every cover point must be reached.
    pub cover_depth: usize,
}

/// `ivisnav formal`: proves the assertions, then looks for every cover
/// point, printing one line for each. Exit 0 when every assertion holds and
/// every cover point is reached, 5 ([`Exit::NotCovered`]) when
/// an assertion fails or a cover point is missed, 1 when a tool cannot run
/// or gives no verdict.
pub fn command(args: &FormalArgs) -> ExitCode {
    let Some(top) = module_of(&args.source) else {
        return fail(format!(
            "{}: not a Verilog file name",
            args.source.display()
        ));
    };
    let mut params = args.params.clone();
    if let Some(n) = args.n {
        params.push(("N".to_string(), n.to_string()));
    }
    let cover_depth = args.cover_depth;
    let opts = FormalOptions {
        source: args.source.clone(),
        top,
        params,
        work: args.out.clone(),
        cover_depth,
        ..FormalOptions::default()
    };
    let mut ok = true;
    match prove(&opts) {
        Ok(Verdict::Proved) => println!("prove: every assertion holds (pdr, unbounded)"),
        Ok(Verdict::Failed {
            output,
            frame,
            witness,
        }) => {
            println!(
                "prove: assertion output {output} fails in frame {frame}; counterexample {}",
                witness.display()
            );
            ok = false;
        }
        Err(e) => return fail(e),
    }
    match cover(&opts) {
        Ok(r) if r.total == 0 => println!("cover: no cover points in the source"),
        Ok(r) => {
            let missed = r.missed();
            println!(
                "cover: {} of {} points reached within {cover_depth} cycles{}",
                r.reached.len(),
                r.total,
                if missed.is_empty() {
                    String::new()
                } else {
                    format!("; not reached: {missed:?}")
                }
            );
            ok &= missed.is_empty();
        }
        Err(e) => return fail(e),
    }
    if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(Exit::NotCovered)
    }
}
