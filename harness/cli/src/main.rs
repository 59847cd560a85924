//! `ivisnav`: the command-line front end of the iVisNav core harness.
//!
//! Subcommands: `benchtop` (the main job: the bench-top set through the RTL,
//! checked against the bit-true model and the f64 reference), `solve`
//! (estimates for a recorded CSV), `wave` (one sample with an FST trace),
//! `coverage` (the regression on the coverage build), `fuzz` and `fuzz-fp`
//! (random campaigns, `ivisnav::fuzz`; exit 3 when a case fails), `synth`
//! (Yosys resources and logic depth against the paper's Table II) and
//! `formal` (the properties of an RTL file's FORMAL section, proved: the
//! register file's AXI4-Lite rules by default).
//!
//! Exit codes: 0 success; 1 bad input or environment (the message names
//! file, line and column); 2 a sample was flagged singular or overflow (all
//! rows are still written); 3 the RTL and the bit-true model disagree
//! (`coverage`: or a corner-case check failed); 4 `synth --check-only` found
//! a latch or a combinational loop; 5 `formal` found a failing property or
//! an unreached cover point.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use ivisnav::backend::{self, Backend};
use ivisnav::exit::Exit;
use ivisnav_model::bench;
use ivisnav_model::csvio::{self, EstimateRow, InputSet};
use ivisnav_model::driver::{DriverError, Warning};
use ivisnav_model::sensor::{Problem, DEFAULT_F0_HZ};

#[derive(Parser)]
#[command(
    name = "ivisnav",
    version,
    about = "iVisNav rate-estimation core: RTL harness"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run the bench-top set through the core; print per-channel figures.
    Benchtop {
        /// Sensor-level measurements.
        #[arg(long, default_value = "vectors/benchtop.csv")]
        input: PathBuf,
        /// True rates per sample.
        #[arg(long, default_value = "vectors/benchtop_truth.csv")]
        truth: PathBuf,
        /// Directory for the per-sample CSV and the plots.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Which core to run.
        #[arg(long, value_enum, default_value = "rtl")]
        backend: Backend,
        /// Clock for the latency in microseconds.
        #[arg(long, default_value_t = 100.0)]
        clock_mhz: f64,
        /// ToF modulation frequency, Hz.
        #[arg(long, default_value_t = DEFAULT_F0_HZ)]
        f0: f64,
    },
    /// Synthesize with Yosys (synth_xilinx -family xc7); print resources vs the paper.
    Synth {
        /// Top module.
        #[arg(long, default_value = "ivisnav_top")]
        top: String,
        /// Beacon count N (parameter of the top).
        #[arg(long)]
        n: Option<usize>,
        /// The rtl/ directory.
        #[arg(long, default_value = "rtl")]
        rtl: PathBuf,
        /// Keep the Yosys log here.
        #[arg(long)]
        log: Option<PathBuf>,
        /// Only check for latches and combinational loops (stops before the
        /// coarse stage, ~35 s for the top); exit 4 if any is found.
        #[arg(long)]
        check_only: bool,
    },
    /// Prove the properties of an RTL file's FORMAL section (Yosys + ABC
    /// pdr) and reach its cover points; by default the AXI4-Lite register
    /// file's.
    Formal {
        /// Beacon count N (parameter of ivisnav_regs; short for --param N=..).
        #[arg(long)]
        n: Option<usize>,
        /// The source with the `ifdef FORMAL` section; its top is the module
        /// named after the file (rtl/common/lzc.v: lzc).
        #[arg(long, default_value = "rtl/core/ivisnav_regs.v")]
        source: PathBuf,
        /// A parameter of the top, NAME=VALUE (repeatable).
        #[arg(long = "param", value_name = "NAME=VALUE", value_parser = parse_param)]
        params: Vec<(String, String)>,
        /// Scripts, models, logs and counterexamples go here.
        #[arg(long, default_value = "out/formal")]
        out: PathBuf,
        /// Cycles within which every cover point must be reached.
        #[arg(long, default_value_t = 16)]
        cover_depth: usize,
    },
    /// Replay one sample through the RTL (full top) with an FST waveform.
    Wave {
        /// Input CSV, sensor-level or problem-level (detected from the header).
        #[arg(long)]
        input: PathBuf,
        /// The sample to replay (its `sample` id).
        #[arg(long)]
        sample: u64,
        /// The FST file to write (whole or not at all).
        #[arg(long)]
        out: PathBuf,
        /// ToF modulation frequency, Hz (sensor-level input).
        #[arg(long, default_value_t = DEFAULT_F0_HZ)]
        f0: f64,
    },
    /// Run the regression on the coverage build; write lcov and a summary.
    Coverage {
        /// Output directory (coverage.dat, coverage.info, summary.txt).
        #[arg(long, default_value = "out/coverage")]
        out: PathBuf,
        /// Random cases (cycling through six families: five generator
        /// families and raw overflowing register images).
        #[arg(long, default_value_t = 500)]
        cases: usize,
        /// Bench-top samples to run (default: all).
        #[arg(long)]
        benchtop: Option<usize>,
        /// The bench-top set.
        #[arg(long, default_value = "vectors/benchtop.csv")]
        input: PathBuf,
        /// Seed of the random cases.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// ToF modulation frequency, Hz.
        #[arg(long, default_value_t = DEFAULT_F0_HZ)]
        f0: f64,
    },
    /// Random campaign through the RTL (sharded, resumable, failures saved).
    Fuzz(ivisnav::fuzz::FuzzArgs),
    /// Binary32 unit campaign: RTL units against SoftFloat (sharded).
    FuzzFp(ivisnav::fuzz_fp::FuzzFpArgs),
    /// Estimate every sample of a CSV (sensor-level or problem-level).
    Solve {
        /// Input CSV (format detected from the header).
        #[arg(long)]
        input: PathBuf,
        /// Output CSV (written atomically); stdout when absent.
        #[arg(long)]
        output: Option<PathBuf>,
        /// ToF modulation frequency, Hz (sensor-level input).
        #[arg(long, default_value_t = DEFAULT_F0_HZ)]
        f0: f64,
        /// Which core to run.
        #[arg(long, value_enum, default_value = "rtl")]
        backend: Backend,
    },
}

fn fail(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("ivisnav: error: {msg}");
    ExitCode::from(Exit::Error)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Fuzz(args) => ivisnav::fuzz::run(&args),
        Cmd::FuzzFp(args) => ivisnav::fuzz_fp::run(&args),
        Cmd::Wave {
            input,
            sample,
            out,
            f0,
        } => ivisnav::wave::command(&ivisnav::wave::WaveOptions {
            input,
            sample,
            out,
            f0,
        }),
        Cmd::Coverage {
            out,
            cases,
            benchtop,
            input,
            seed,
            f0,
        } => ivisnav::coverage::command(&ivisnav::coverage::CoverageOptions {
            out,
            cases,
            benchtop,
            input,
            seed,
            f0,
            tool: ivisnav::coverage::default_tool(),
        }),
        Cmd::Benchtop {
            input,
            truth,
            out,
            backend,
            clock_mhz,
            f0,
        } => benchtop(&input, &truth, out.as_deref(), backend, clock_mhz, f0),
        Cmd::Solve {
            input,
            output,
            f0,
            backend,
        } => solve(&input, output.as_deref(), f0, backend),
        Cmd::Formal {
            n,
            source,
            params,
            out,
            cover_depth,
        } => formal(n, source, params, out, cover_depth),
        Cmd::Synth {
            top,
            n,
            rtl,
            log,
            check_only,
        } => {
            let opts = ivisnav::synth::SynthOptions {
                top,
                params: n
                    .map(|n| vec![("N".to_string(), n.to_string())])
                    .unwrap_or_default(),
                rtl_root: rtl,
                log,
                structure_only: check_only,
                ..ivisnav::synth::SynthOptions::default()
            };
            match ivisnav::synth::run_yosys(&opts) {
                Ok(r) if check_only => {
                    print!("{}", ivisnav::synth::format_structure(&r));
                    if r.latches.is_empty() && r.loops.is_empty() {
                        ExitCode::SUCCESS
                    } else {
                        ExitCode::from(Exit::Structure)
                    }
                }
                Ok(r) => {
                    print!("{}", ivisnav::synth::format_table(&r));
                    ExitCode::SUCCESS
                }
                Err(e) => fail(e),
            }
        }
    }
}

/// `NAME=VALUE` of `formal --param`.
fn parse_param(s: &str) -> Result<(String, String), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.is_empty() && !v.is_empty() => Ok((k.to_string(), v.to_string())),
        _ => Err(format!("`{s}`: expected NAME=VALUE")),
    }
}

fn formal(
    n: Option<usize>,
    source: PathBuf,
    mut params: Vec<(String, String)>,
    out: PathBuf,
    cover_depth: usize,
) -> ExitCode {
    use ivisnav::formal::{self, FormalOptions, Verdict};
    let Some(top) = formal::module_of(&source) else {
        return fail(format!("{}: not a Verilog file name", source.display()));
    };
    if let Some(n) = n {
        params.push(("N".to_string(), n.to_string()));
    }
    let opts = FormalOptions {
        source,
        top,
        params,
        work: out,
        cover_depth,
        ..FormalOptions::default()
    };
    let mut ok = true;
    match formal::prove(&opts) {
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
    match formal::cover(&opts) {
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

fn benchtop(
    input: &Path,
    truth: &Path,
    out: Option<&Path>,
    backend: Backend,
    clock_mhz: f64,
    f0: f64,
) -> ExitCode {
    let samples = match csvio::read_input(input) {
        Ok(InputSet::Sensor(s)) => s,
        Ok(InputSet::Problem(_)) => {
            return fail(format!(
                "{}: benchtop needs sensor-level rows",
                input.display()
            ))
        }
        Err(e) => return fail(e),
    };
    let truth = match csvio::read_truth(truth) {
        Ok(t) => t,
        Err(e) => return fail(e),
    };
    let n = samples.first().map(|(_, m)| m.beacons.len()).unwrap_or(6);
    let mut est = match backend::open(backend, n) {
        Ok(e) => e,
        Err(e) => return fail(e),
    };
    eprintln!(
        "ivisnav: {} samples through the {} (N = {n}, {} passes)",
        samples.len(),
        match backend {
            Backend::Rtl => "RTL",
            Backend::Model => "bit-true model",
        },
        est.params().iters
    );
    let report = match bench::run_set(&mut est, &samples, &truth, f0) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    print!("{}", bench::format_report(&report, clock_mhz));
    if let Some(dir) = out {
        if let Err(e) = write_benchtop_outputs(dir, &report) {
            return fail(e);
        }
    }
    if report.mismatches > 0 {
        return ExitCode::from(Exit::Mismatch);
    }
    ExitCode::SUCCESS
}

fn write_benchtop_outputs(dir: &Path, r: &bench::Report) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let rows: Vec<EstimateRow> = r
        .rows
        .iter()
        .map(|s| {
            let mut extra = vec![s.cycles.to_string()];
            extra.extend((0..6).map(|j| csvio::fmt_f64(s.p[(j, j)].sqrt())));
            extra.extend((0..6).map(|j| csvio::fmt_f64(s.x_ref[j])));
            extra.extend((0..6).map(|j| csvio::fmt_f64(s.truth[j])));
            extra.push(u8::from(s.bit_exact).to_string());
            EstimateRow {
                sample: s.sample,
                x: s.x,
                status: "ok".to_string(),
                extra,
            }
        })
        .collect();
    let mut header: Vec<String> = vec!["cycles".into()];
    for p in ["sigma", "ref", "true"] {
        header.extend(
            ["vx", "vy", "vz", "wx", "wy", "wz"]
                .iter()
                .map(|c| format!("{p}_{c}")),
        );
    }
    header.push("bit_exact".into());
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    let path = dir.join("benchtop_results.csv");
    csvio::write_estimates(&path, &h, &rows).map_err(|e| e.to_string())?;
    eprintln!("ivisnav: wrote {}", path.display());
    let plots =
        ivisnav::plots::write_benchtop_plots(r, dir, ivisnav_model::benchtop::SAMPLE_RATE_HZ)
            .map_err(|e| e.to_string())?;
    for p in plots {
        eprintln!("ivisnav: wrote {}", p.display());
    }
    Ok(())
}

fn solve(input: &Path, output: Option<&Path>, f0: f64, backend: Backend) -> ExitCode {
    let problems: Vec<(u64, Result<Problem, String>)> = match csvio::read_input(input) {
        Ok(InputSet::Sensor(s)) => s
            .into_iter()
            .map(|(id, m)| (id, m.to_problem(f0).map_err(|e| e.to_string())))
            .collect(),
        Ok(InputSet::Problem(p)) => p.into_iter().map(|(id, p)| (id, Ok(p))).collect(),
        Err(e) => return fail(e),
    };
    // the build must take the largest sample
    let mut n = 0;
    for (id, p) in &problems {
        match p {
            Ok(p) => n = n.max(p.n()),
            Err(e) => return fail(format!("{}: sample {id}: {e}", input.display())),
        }
    }
    if problems.is_empty() {
        return fail(format!("{}: no samples", input.display()));
    }
    let mut est = match backend::open(backend, n) {
        Ok(e) => e,
        Err(e) => return fail(e),
    };
    let mut rows = Vec::with_capacity(problems.len());
    let mut flagged = false;
    for (id, p) in problems {
        let p = match p {
            Ok(p) => p,
            Err(e) => return fail(format!("{}: sample {id}: {e}", input.display())),
        };
        let nan = nalgebra::Vector6::repeat(f64::NAN);
        let (x, status, cycles, sigma) = match est.estimate_problem(&p) {
            Ok(e) => {
                let status = if e.warnings.contains(&Warning::IllConditioned) {
                    "ill_conditioned"
                } else {
                    "ok"
                };
                (e.x, status, e.cycles, e.sigma)
            }
            Err(DriverError::Singular { cycles }) => {
                flagged = true;
                (nan, "singular", cycles, nan)
            }
            Err(DriverError::Overflow { cycles }) => {
                flagged = true;
                (nan, "overflow", cycles, nan)
            }
            Err(DriverError::Quantize(e)) => {
                return fail(format!("{}: sample {id}: {e}", input.display()))
            }
            Err(e) => return fail(format!("sample {id}: {e}")),
        };
        let mut extra = vec![cycles.to_string()];
        extra.extend((0..6).map(|j| csvio::fmt_f64(sigma[j])));
        rows.push(EstimateRow {
            sample: id,
            x,
            status: status.to_string(),
            extra,
        });
    }
    let header = [
        "cycles", "sigma_vx", "sigma_vy", "sigma_vz", "sigma_wx", "sigma_wy", "sigma_wz",
    ];
    let res = match output {
        Some(path) => csvio::write_estimates(path, &header, &rows).map_err(|e| e.to_string()),
        None => csvio::estimates_csv_string(&header, &rows)
            .map(|s| print!("{s}"))
            .map_err(|e| e.to_string()),
    };
    if let Err(e) = res {
        return fail(e);
    }
    if flagged {
        return ExitCode::from(Exit::Flagged);
    }
    ExitCode::SUCCESS
}
