//! `ivisnav coverage`: the regression through a coverage-instrumented build
//! of the full top, with line, branch, toggle and FSM coverage.
//!
//! The top is `ivisnav_top_cov` (`harness/sim/build.rs`: `ivisnav_top`,
//! N = 6, verilated with `--coverage-line --coverage-toggle`). One model
//! instance runs, behind the AXI4-Lite master and its protocol monitor:
//! 1. the bench-top set (`vectors/benchtop.csv`, or its first `--benchtop`
//!    samples) through the driver;
//! 2. `--cases` random cases cycling through six families ([`FAMILIES`]):
//!    generator problems (well spread, ill-conditioned with cond 1e1..1e8,
//!    near-concurrent, rank-deficient, full scale) through the driver's
//!    scaling, and raw register images whose x overflows the x format
//!    (OVERFLOW, refused refinement steps); plus directed images: a
//!    breakdown (H = 0), a refused step, a certified inverse (CERT, no
//!    flag) and a proved rank deficiency (SINGULAR);
//! 3. AXI and control corner cases: a read of every word address and of
//!    unaligned ones (DECERR for holes), writes to every read-only, mirror
//!    and unmapped address (SLVERR/DECERR, nothing changes), partial
//!    strobes, input writes and START during COMPUTE (SLVERR, sticky
//!    errors, inputs unchanged, CLEAR), START from IDLE and from DONE
//!    without new data, the interrupt, CLEAR from DONE, random backpressure
//!    and AW/W order, bursts, SOFT_RESET at several points of a run, and
//!    ARESETN in each datapath state (P1 to UPD), each followed by a check
//!    that the core is clean and runs bit-exact again.
//!
//! Every run's register image is compared bit for bit with the bit-true
//! model (`core_model::run`), and CYCLES with `core_model::latency`.
//!
//! FSM coverage: the master's cycle hook samples the top's debug ports
//! `o_state` (datapath sequencer) and `o_regs_state` (register block) after
//! every clock edge; [`crate::fsm`] lists the legal transitions read from
//! the RTL, and the report gives states and transitions visited / total,
//! the missed ones, and any transition the RTL does not have.
//!
//! Outputs in `--out` (default `out/coverage`): `coverage.dat` (Verilator's
//! raw data), `coverage.info` (lcov, from `verilator_coverage --write-info`;
//! `SF:` paths are relative to the repository root, where the RTL was
//! verilated) and `summary.txt` (what is printed, plus every uncovered line
//! and branch point). Line, branch and toggle figures are counted from the
//! coverage points of `coverage.dat` (its `page` key says the type:
//! `v_line`, `v_branch`, `v_toggle`), per RTL file; points of modules
//! instantiated several times appear once per distinct point, as
//! `verilator_coverage` counts them.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use ivisnav_model::csvio::{self, CsvError, InputSet};

use crate::fsm::{FsmCoverage, REGS, SEQUENCER};

mod regression;
pub use regression::FAMILIES;

/// The coverage build of `ivisnav_top`.
pub const COVERAGE_TOP: &str = "ivisnav_top_cov";

/// Beacons of [`COVERAGE_TOP`].
pub const COVERAGE_N: usize = 6;

/// What to run.
#[derive(Debug, Clone)]
pub struct CoverageOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Random cases.
    pub cases: usize,
    /// Bench-top samples (`None`: all).
    pub benchtop: Option<usize>,
    /// The bench-top set (sensor-level CSV).
    pub input: PathBuf,
    /// Seed of the random cases.
    pub seed: u64,
    /// ToF modulation frequency, Hz.
    pub f0: f64,
    /// The `verilator_coverage` binary.
    pub tool: PathBuf,
}

/// Errors that stop the command (a failing regression is not one: it is
/// reported in [`CoverageReport`]).
#[derive(Debug, thiserror::Error)]
pub enum CoverageError {
    /// `verilator_coverage` cannot be run.
    #[error("cannot run `{tool}` ({msg}): it is part of Debian's verilator package (apt-get install -y verilator); set VERILATOR_COVERAGE=/path/to/verilator_coverage to use another")]
    ToolMissing {
        /// The binary tried.
        tool: String,
        /// Why.
        msg: String,
    },
    /// `verilator_coverage` failed.
    #[error("`{cmd}` failed: {stderr}")]
    ToolFailed {
        /// The command line.
        cmd: String,
        /// Its error output.
        stderr: String,
    },
    /// The bench-top CSV does not parse.
    #[error(transparent)]
    Csv(#[from] CsvError),
    /// The bench-top CSV is not sensor-level.
    #[error("{0}: the bench-top set must be sensor-level")]
    NotSensor(String),
    /// The output directory or a file in it cannot be written.
    #[error("cannot write {path}: {msg}")]
    Out {
        /// The path.
        path: PathBuf,
        /// Why.
        msg: String,
    },
    /// The model cannot be created or failed outside a check.
    #[error("simulation: {0}")]
    Sim(String),
    /// `coverage.dat` or `coverage.info` does not parse.
    #[error("{path}, line {line}: {msg}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        msg: String,
    },
}

/// Point type of a coverage point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Kind {
    /// A statement block (`v_line`).
    Line,
    /// An if/else or case branch (`v_branch`).
    Branch,
    /// A signal bit toggling (`v_toggle`).
    Toggle,
    /// Anything else (`v_user`, ...).
    Other,
}

/// One point of `coverage.dat`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Point {
    /// Source file (`f`).
    pub file: String,
    /// Source line (`l`).
    pub line: u32,
    /// Type, from the page (`page`).
    pub kind: Kind,
    /// The comment (`o`): block kind, or the signal bit for toggles.
    pub comment: String,
    /// The instance (`h`), when the point is per instance.
    pub hier: String,
    /// Hit count.
    pub count: u64,
}

/// Hit and total points.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Tally {
    /// Points with a count above 0.
    pub hit: u64,
    /// Points.
    pub total: u64,
}

impl Tally {
    fn add(&mut self, hit: bool) {
        self.total += 1;
        self.hit += u64::from(hit);
    }

    /// Percent hit (100 when there are no points).
    pub fn percent(&self) -> f64 {
        if self.total == 0 {
            100.0
        } else {
            100.0 * self.hit as f64 / self.total as f64
        }
    }

    fn cell(&self) -> String {
        if self.total == 0 {
            "-".to_string()
        } else {
            format!("{}/{} {:.1}%", self.hit, self.total, self.percent())
        }
    }
}

/// Coverage of one RTL file.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FileCoverage {
    /// The file, as verilated (relative to the repository root).
    pub file: String,
    /// Statement blocks.
    pub line: Tally,
    /// Branches.
    pub branch: Tally,
    /// Toggle bits.
    pub toggle: Tally,
    /// Lines of the lcov record (every point type folded onto its line).
    pub lcov_lines: Tally,
}

/// What the regression ran and found.
#[derive(Debug, Clone, Default)]
pub struct RunStats {
    /// Bench-top samples run.
    pub benchtop: usize,
    /// Random cases run.
    pub random: usize,
    /// Random cases skipped (the driver cannot quantize the problem).
    pub skipped: usize,
    /// Outcomes of all datapath runs by status (`ok`, `singular`, ...).
    pub outcomes: BTreeMap<&'static str, usize>,
    /// Runs compared with the model.
    pub compared: usize,
    /// Corner-case checks run.
    pub checks: usize,
    /// Failures (model mismatches, failed checks), with what happened.
    pub failures: Vec<String>,
    /// Clock cycles simulated.
    pub cycles: u64,
}

/// The result of [`run`].
#[derive(Debug, Clone)]
pub struct CoverageReport {
    /// What ran.
    pub stats: RunStats,
    /// Per RTL file, sorted by path.
    pub files: Vec<FileCoverage>,
    /// Sum over the files.
    pub total: FileCoverage,
    /// The two FSMs.
    pub fsms: Vec<FsmCoverage>,
    /// Uncovered line and branch points (`file:line: comment`).
    pub uncovered: Vec<String>,
    /// Files written.
    pub written: Vec<PathBuf>,
    /// Wall time of the simulation, s.
    pub seconds: f64,
}

impl CoverageReport {
    /// True when every run matched the model, every check passed and no
    /// FSM took a transition the RTL does not have.
    pub fn passed(&self) -> bool {
        self.stats.failures.is_empty() && self.fsms.iter().all(|f| f.unexpected.is_empty())
    }
}

// ----------------------------------------------------------------------
// coverage.dat and lcov parsing
// ----------------------------------------------------------------------

/// Parses Verilator's `coverage.dat` text (`C '<keys>' <count>` lines, keys
/// as `\x01key\x02value` pairs); `# ` lines are comments.
pub fn parse_coverage_dat(text: &str) -> Result<Vec<Point>, (usize, String)> {
    let mut out = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let l = raw.trim_end();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let err = |m: &str| (i + 1, m.to_string());
        let body = l
            .strip_prefix("C '")
            .ok_or_else(|| err("expected a `C '...' count` line"))?;
        let close = body.rfind("' ").ok_or_else(|| err("no closing quote"))?;
        let count: u64 = body[close + 2..]
            .trim()
            .parse()
            .map_err(|_| err("bad count"))?;
        let mut file = None;
        let mut line = 0;
        let mut page = "";
        let mut comment = String::new();
        let mut hier = String::new();
        for kv in body[..close].split('\u{1}').filter(|s| !s.is_empty()) {
            let (k, v) = kv
                .split_once('\u{2}')
                .ok_or_else(|| err("key without value"))?;
            match k {
                "f" => file = Some(v.to_string()),
                "l" => line = v.parse().map_err(|_| err("bad line number"))?,
                "page" => page = v,
                "o" => comment = v.to_string(),
                "h" => hier = v.to_string(),
                _ => {}
            }
        }
        let kind = match page.split('/').next() {
            Some("v_line") => Kind::Line,
            Some("v_branch") => Kind::Branch,
            Some("v_toggle") => Kind::Toggle,
            _ => Kind::Other,
        };
        out.push(Point {
            file: file.ok_or_else(|| err("point without a file"))?,
            line,
            kind,
            comment,
            hier,
            count,
        });
    }
    Ok(out)
}

/// Per-file line counts of an lcov `.info` text: for each `SF:` record,
/// the `DA:` lines found and hit.
pub fn parse_lcov(text: &str) -> Result<BTreeMap<String, Tally>, (usize, String)> {
    let mut out: BTreeMap<String, Tally> = BTreeMap::new();
    let mut cur: Option<String> = None;
    for (i, l) in text.lines().enumerate() {
        let l = l.trim();
        if let Some(f) = l.strip_prefix("SF:") {
            cur = Some(f.to_string());
            out.entry(f.to_string()).or_default();
        } else if let Some(da) = l.strip_prefix("DA:") {
            let f = cur
                .as_ref()
                .ok_or_else(|| (i + 1, "DA: outside an SF: record".to_string()))?;
            let count = da
                .split(',')
                .nth(1)
                .and_then(|c| c.trim().parse::<u64>().ok())
                .ok_or_else(|| (i + 1, format!("bad DA record `{l}`")))?;
            if let Some(t) = out.get_mut(f) {
                t.add(count > 0);
            }
        } else if l == "end_of_record" {
            cur = None;
        }
    }
    Ok(out)
}

/// Per-file tallies of the points (and the lcov lines, when given).
pub fn summarize(points: &[Point], lcov: &BTreeMap<String, Tally>) -> Vec<FileCoverage> {
    let mut by: BTreeMap<String, FileCoverage> = BTreeMap::new();
    for p in points {
        let f = by.entry(p.file.clone()).or_insert_with(|| FileCoverage {
            file: p.file.clone(),
            ..FileCoverage::default()
        });
        match p.kind {
            Kind::Line => f.line.add(p.count > 0),
            Kind::Branch => f.branch.add(p.count > 0),
            Kind::Toggle => f.toggle.add(p.count > 0),
            Kind::Other => {}
        }
    }
    for (file, t) in lcov {
        if let Some(f) = by.get_mut(file) {
            f.lcov_lines = *t;
        }
    }
    by.into_values().collect()
}

fn total_of(files: &[FileCoverage]) -> FileCoverage {
    let mut t = FileCoverage {
        file: "total".to_string(),
        ..FileCoverage::default()
    };
    for f in files {
        for (a, b) in [
            (&mut t.line, f.line),
            (&mut t.branch, f.branch),
            (&mut t.toggle, f.toggle),
            (&mut t.lcov_lines, f.lcov_lines),
        ] {
            a.hit += b.hit;
            a.total += b.total;
        }
    }
    t
}

// ----------------------------------------------------------------------
// the tool
// ----------------------------------------------------------------------

/// The `verilator_coverage` to use: `VERILATOR_COVERAGE`, else the one on
/// the PATH.
pub fn default_tool() -> PathBuf {
    std::env::var_os("VERILATOR_COVERAGE")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("verilator_coverage"))
}

/// Checks that `tool` runs (`--version`).
pub fn check_tool(tool: &Path) -> Result<String, CoverageError> {
    let missing = |msg: String| CoverageError::ToolMissing {
        tool: tool.display().to_string(),
        msg,
    };
    let out = Command::new(tool)
        .arg("--version")
        .output()
        .map_err(|e| missing(e.to_string()))?;
    if !out.status.success() {
        return Err(missing(format!("`--version` exited with {}", out.status)));
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn write_info(tool: &Path, dat: &Path, info: &Path) -> Result<(), CoverageError> {
    let out = Command::new(tool)
        .arg("--write-info")
        .arg(info)
        .arg(dat)
        .output()
        .map_err(|e| CoverageError::ToolMissing {
            tool: tool.display().to_string(),
            msg: e.to_string(),
        })?;
    if !out.status.success() || !info.is_file() {
        return Err(CoverageError::ToolFailed {
            cmd: format!(
                "{} --write-info {} {}",
                tool.display(),
                info.display(),
                dat.display()
            ),
            stderr: String::from_utf8_lossy(&out.stderr).trim().to_string(),
        });
    }
    Ok(())
}

// ----------------------------------------------------------------------
// the command
// ----------------------------------------------------------------------

fn out_err(path: &Path) -> impl Fn(std::io::Error) -> CoverageError + '_ {
    move |e| CoverageError::Out {
        path: path.to_path_buf(),
        msg: e.to_string(),
    }
}

/// Runs the regression on the coverage build and writes the outputs; see
/// the module header.
pub fn run(opts: &CoverageOptions) -> Result<CoverageReport, CoverageError> {
    check_tool(&opts.tool)?;
    let samples = match csvio::read_input(&opts.input)? {
        InputSet::Sensor(s) => s,
        InputSet::Problem(_) => {
            return Err(CoverageError::NotSensor(opts.input.display().to_string()))
        }
    };
    let take = opts.benchtop.unwrap_or(samples.len()).min(samples.len());
    std::fs::create_dir_all(&opts.out).map_err(out_err(&opts.out))?;
    let dat = opts.out.join("coverage.dat");
    let info = opts.out.join("coverage.info");
    let summary = opts.out.join("summary.txt");
    // coverage.dat and coverage.info are written under temporary names and
    // renamed once both are complete: whole or not at all
    let dat_part = opts.out.join(".coverage.dat.partial");
    let info_part = opts.out.join(".coverage.info.partial");
    // fail early, before the simulation, if the directory is not writable
    tempfile::NamedTempFile::new_in(&opts.out).map_err(out_err(&opts.out))?;

    let sim_run = regression::run_regression(opts, &samples[..take])?;
    let seconds = sim_run.seconds;
    let mut master = sim_run.master;
    master
        .model_mut()
        .write_coverage(&dat_part)
        .map_err(|e| CoverageError::Out {
            path: dat.clone(),
            msg: e.to_string(),
        })?;
    drop(master);
    let stats = sim_run.stats;

    write_info(&opts.tool, &dat_part, &info_part)?;
    let parse_err = |path: &Path| {
        let path = path.to_path_buf();
        move |(line, msg): (usize, String)| CoverageError::Parse {
            path: path.clone(),
            line,
            msg,
        }
    };
    let dat_text = std::fs::read_to_string(&dat_part).map_err(out_err(&dat))?;
    let points = parse_coverage_dat(&dat_text).map_err(parse_err(&dat))?;
    let info_text = std::fs::read_to_string(&info_part).map_err(out_err(&info))?;
    let lcov = parse_lcov(&info_text).map_err(parse_err(&info))?;
    std::fs::rename(&dat_part, &dat).map_err(out_err(&dat))?;
    std::fs::rename(&info_part, &info).map_err(out_err(&info))?;
    let files = summarize(&points, &lcov);
    let total = total_of(&files);
    let mut uncovered: Vec<String> = points
        .iter()
        .filter(|p| p.count == 0 && matches!(p.kind, Kind::Line | Kind::Branch))
        .map(|p| {
            let mut u = format!("{}:{}: {}", p.file, p.line, p.comment);
            if !p.hier.is_empty() {
                let _ = write!(u, " ({})", p.hier);
            }
            u
        })
        .collect();
    uncovered.sort();
    uncovered.dedup();
    let fsms = vec![
        FsmCoverage::of(&SEQUENCER, &sim_run.seq),
        FsmCoverage::of(&REGS, &sim_run.regs),
    ];
    let mut report = CoverageReport {
        stats,
        files,
        total,
        fsms,
        uncovered,
        written: vec![dat, info, summary.clone()],
        seconds,
    };
    let mut text = format_summary(&report);
    text += "\nuncovered line and branch points:\n";
    if report.uncovered.is_empty() {
        text += "  none\n";
    }
    for u in &report.uncovered {
        let _ = writeln!(text, "  {u}");
    }
    text += "\nfailures:\n";
    if report.stats.failures.is_empty() {
        text += "  none\n";
    }
    for f in &report.stats.failures {
        let _ = writeln!(text, "  {f}");
    }
    csvio::write_atomic(&summary, &text).map_err(|e| CoverageError::Out {
        path: summary.clone(),
        msg: e.to_string(),
    })?;
    report.written.dedup();
    Ok(report)
}

/// The summary `ivisnav coverage` prints (and writes to `summary.txt`,
/// followed by the uncovered points and the failures).
pub fn format_summary(r: &CoverageReport) -> String {
    let s = &r.stats;
    let mut t = String::new();
    let _ = writeln!(
        t,
        "coverage of {COVERAGE_TOP} (ivisnav_top, N = {COVERAGE_N}, --coverage-line --coverage-toggle)"
    );
    let outcomes: Vec<String> = s.outcomes.iter().map(|(k, v)| format!("{k} {v}")).collect();
    let _ = writeln!(
        t,
        "regression: {} bench-top samples, {} random cases ({} skipped: not quantizable), {} corner-case checks; {} cycles in {:.1} s",
        s.benchtop, s.random, s.skipped, s.checks, s.cycles, r.seconds
    );
    let _ = writeln!(t, "datapath runs: {} ({})", s.compared, outcomes.join(", "));
    let _ = writeln!(
        t,
        "core vs bit-true model and corner-case checks: {} failures",
        s.failures.len()
    );
    for f in s.failures.iter().take(10) {
        let _ = writeln!(t, "  FAIL {f}");
    }
    t.push('\n');
    let w = r
        .files
        .iter()
        .map(|f| f.file.len())
        .max()
        .unwrap_or(5)
        .max(5);
    let _ = writeln!(
        t,
        "{:<w$}  {:>20}  {:>20}  {:>20}  {:>20}",
        "file", "line", "branch", "toggle", "lcov lines"
    );
    for f in r.files.iter().chain(std::iter::once(&r.total)) {
        let _ = writeln!(
            t,
            "{:<w$}  {:>20}  {:>20}  {:>20}  {:>20}",
            f.file,
            f.line.cell(),
            f.branch.cell(),
            f.toggle.cell(),
            f.lcov_lines.cell()
        );
    }
    t.push('\n');
    for f in &r.fsms {
        let _ = writeln!(
            t,
            "FSM {} ({}, port {}): states {}/{}, transitions {}/{}, reset transitions {}/{}",
            f.name,
            f.rtl,
            f.port,
            f.states_hit,
            f.states_total,
            f.arcs_hit,
            f.arcs_total,
            f.reset_hit,
            f.reset_total
        );
        let list = |v: &[String]| {
            if v.is_empty() {
                "none".to_string()
            } else {
                v.join("; ")
            }
        };
        let _ = writeln!(t, "  states missed: {}", list(&f.states_missed));
        let _ = writeln!(t, "  transitions missed: {}", list(&f.arcs_missed));
        let _ = writeln!(t, "  reset transitions missed: {}", list(&f.reset_missed));
        if !f.unexpected.is_empty() {
            let _ = writeln!(t, "  UNEXPECTED transitions: {}", list(&f.unexpected));
        }
    }
    t
}

/// `ivisnav coverage`: runs, prints the summary and the files written.
/// Exit 0 when the regression passed, 3 when a run disagreed with the model
/// or a check failed (the coverage files are written all the same), 1 when
/// the command could not run (tool missing, bad input, unwritable output).
pub fn command(opts: &CoverageOptions) -> std::process::ExitCode {
    eprintln!(
        "ivisnav: coverage regression on {COVERAGE_TOP}: {} bench-top samples, {} random cases, corner cases",
        opts.benchtop.map_or("all".to_string(), |n| n.to_string()),
        opts.cases
    );
    match run(opts) {
        Ok(r) => {
            print!("{}", format_summary(&r));
            for p in &r.written {
                eprintln!("ivisnav: wrote {}", p.display());
            }
            if r.passed() {
                std::process::ExitCode::SUCCESS
            } else {
                eprintln!("ivisnav: the regression failed (see the summary)");
                std::process::ExitCode::from(crate::exit::Exit::Mismatch)
            }
        }
        Err(e) => {
            eprintln!("ivisnav: error: {e}");
            std::process::ExitCode::from(crate::exit::Exit::Error)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coverage_dat_points_are_parsed_by_type() {
        let text = "# SystemC::Coverage-3\n\
C '\u{1}t\u{2}\u{1}page\u{2}v_line/ivisnav_core\u{1}f\u{2}rtl/core/ivisnav_core.v\u{1}l\u{2}344\u{1}n\u{2}0\u{1}o\u{2}if\u{1}h\u{2}TOP.ivisnav_top.u_core' 12\n\
C '\u{1}t\u{2}\u{1}page\u{2}v_branch/ivisnav_core\u{1}f\u{2}rtl/core/ivisnav_core.v\u{1}l\u{2}344\u{1}n\u{2}0\u{1}o\u{2}else\u{1}h\u{2}TOP.ivisnav_top.u_core' 0\n\
C '\u{1}t\u{2}\u{1}page\u{2}v_toggle/mac_pe\u{1}f\u{2}rtl/core/mac_pe.v\u{1}l\u{2}20\u{1}n\u{2}5\u{1}o\u{2}acc[3]\u{1}h\u{2}TOP.x' 3\n";
        let pts = parse_coverage_dat(text).expect("parse");
        assert_eq!(pts.len(), 3);
        assert_eq!(pts[0].kind, Kind::Line);
        assert_eq!(pts[0].line, 344);
        assert_eq!(pts[0].count, 12);
        assert_eq!(pts[1].kind, Kind::Branch);
        assert_eq!(pts[2].kind, Kind::Toggle);
        assert_eq!(pts[2].comment, "acc[3]");
        assert_eq!(pts[2].hier, "TOP.x");
        let mut lcov = BTreeMap::new();
        lcov.insert("rtl/core/mac_pe.v".to_string(), Tally { hit: 1, total: 2 });
        let files = summarize(&pts, &lcov);
        assert_eq!(files.len(), 2);
        assert_eq!(files[0].file, "rtl/core/ivisnav_core.v");
        assert_eq!(files[0].line, Tally { hit: 1, total: 1 });
        assert_eq!(files[0].branch, Tally { hit: 0, total: 1 });
        assert_eq!(files[1].toggle, Tally { hit: 1, total: 1 });
        assert_eq!(files[1].lcov_lines, Tally { hit: 1, total: 2 });
        assert!(parse_coverage_dat("C 'x' y\n").is_err());
        assert!(parse_coverage_dat("garbage\n").is_err());
    }

    #[test]
    fn lcov_records_are_counted_per_file() {
        let text = "TN:verilator_coverage\nSF:rtl/a.v\nDA:3,0\nDA:4,7\nend_of_record\nSF:rtl/b.v\nDA:1,1\nend_of_record\n";
        let l = parse_lcov(text).expect("parse");
        assert_eq!(l["rtl/a.v"], Tally { hit: 1, total: 2 });
        assert_eq!(l["rtl/b.v"], Tally { hit: 1, total: 1 });
        assert!(parse_lcov("DA:1,1\n").is_err());
    }
}
