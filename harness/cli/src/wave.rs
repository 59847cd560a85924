//! `ivisnav wave`: one sample of a recorded set through the Verilated full
//! top with an FST trace.
//!
//! The sample (sensor-level or problem-level CSV, detected from the header
//! as `ivisnav solve` does) is identified by its `sample` id. It runs through
//! `ivisnav_top` (N = 6) or `ivisnav_top_n8` (7 or 8 beacons) behind the
//! AXI4-Lite master, exactly as the driver runs it on hardware: reset,
//! identification, the register image, START, STATUS polls until DONE, the
//! result reads. The whole session is traced.
//!
//! The trace is written whole or not at all: Verilator writes a temporary
//! file in the directory of `--out`, which is renamed over `--out` only
//! after the run succeeded and the trace was closed.
//!
//! Cycle numbers: edge `k` is the k-th rising edge of `S_AXI_ACLK` since the
//! model was created (0-based). In the trace, one clock period is 10 time
//! units: each cycle is a falling edge, where the master's new inputs
//! appear, then the rising edge, so edge `k` is at time `10 k + 10` and the
//! falling edge before it at `10 k + 5` (Verilator's default timescale,
//! 1 ps, so viewers show picoseconds: read "10 ps" as one 100 MHz cycle).

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use nalgebra::Vector6;

use ivisnav_model::csvio::{self, CsvError, InputSet};
use ivisnav_model::driver::{DriverError, Estimator};
use ivisnav_model::quantize::{self, QuantizeError};
use ivisnav_model::sensor::ModelError;
use ivisnav_sim::axil::{AxiConfig, AxiError, AxiLiteMaster};
use ivisnav_sim::{Model, ModelOptions, SimError};

use crate::fsm::{Recorder, REGS};

/// What to replay.
#[derive(Debug, Clone)]
pub struct WaveOptions {
    /// Input CSV.
    pub input: PathBuf,
    /// The `sample` id.
    pub sample: u64,
    /// The FST file to write.
    pub out: PathBuf,
    /// ToF modulation frequency, Hz (sensor-level input).
    pub f0: f64,
}

/// Errors of [`run`].
#[derive(Debug, thiserror::Error)]
pub enum WaveError {
    /// The CSV does not parse (names file, line and column).
    #[error(transparent)]
    Csv(#[from] CsvError),
    /// The file has no sample with that id.
    #[error("{path}: sample {sample} is out of range: the file has {count} samples{ids}")]
    SampleOutOfRange {
        /// Input file.
        path: String,
        /// The id asked for.
        sample: u64,
        /// Samples in the file.
        count: usize,
        /// ", ids A..=B" when there are any.
        ids: String,
    },
    /// The sample's measurements do not form a problem.
    #[error("{path}: sample {sample}: {err}")]
    Measurements {
        /// Input file.
        path: String,
        /// The sample id.
        sample: u64,
        /// Why.
        err: ModelError,
    },
    /// No RTL build takes that many beacons.
    #[error("{path}: sample {sample} has {n} beacons; the RTL builds take 6 (ivisnav_top) or 7 to 8 (ivisnav_top_n8)")]
    NoBuild {
        /// Input file.
        path: String,
        /// The sample id.
        sample: u64,
        /// Its beacon count.
        n: usize,
    },
    /// The problem does not fit the core's registers.
    #[error("{path}: sample {sample}: {err}")]
    Quantize {
        /// Input file.
        path: String,
        /// The sample id.
        sample: u64,
        /// Why.
        err: QuantizeError,
    },
    /// The output cannot be written.
    #[error("cannot write {path}: {msg}")]
    Out {
        /// The --out path.
        path: PathBuf,
        /// Why.
        msg: String,
    },
    /// The simulation failed (model, AXI protocol, driver).
    #[error("simulation of sample {sample}: {msg}")]
    Sim {
        /// The sample id.
        sample: u64,
        /// What happened.
        msg: String,
    },
}

/// What the replay produced.
#[derive(Debug, Clone)]
pub struct WaveReport {
    /// The sample id.
    pub sample: u64,
    /// Its position in the file (0-based) and the file's sample count.
    pub index: usize,
    /// Samples in the file.
    pub count: usize,
    /// Beacons of the sample.
    pub n: usize,
    /// The Verilated top.
    pub top: &'static str,
    /// The core's status ([`ivisnav_model::core_model::CoreFlags::status`]).
    pub status: &'static str,
    /// The estimate (not for singular, breakdown or overflow).
    pub x: Option<Vector6<f64>>,
    /// Its standard deviations.
    pub sigma: Option<Vector6<f64>>,
    /// Solve passes applied.
    pub passes: usize,
    /// The CYCLES register: START accepted to DONE.
    pub cycles: u32,
    /// Edge at which START was accepted (the register block entered COMPUTE).
    pub start_edge: u64,
    /// Edge at which the register block entered DONE.
    pub done_edge: u64,
    /// Edges in the trace.
    pub edges: u64,
    /// The file written.
    pub out: PathBuf,
    /// Its size in bytes.
    pub bytes: u64,
}

/// Trace time of edge `k` (see the module header).
pub fn edge_time(k: u64) -> u64 {
    10 * k + 10
}

/// Replays one sample with an FST trace; see the module header.
pub fn run(opts: &WaveOptions) -> Result<WaveReport, WaveError> {
    let path = opts.input.display().to_string();
    let sample = opts.sample;
    let set = csvio::read_input(&opts.input)?;
    let count = set.len();
    let ids: Vec<u64> = match &set {
        InputSet::Sensor(v) => v.iter().map(|(id, _)| *id).collect(),
        InputSet::Problem(v) => v.iter().map(|(id, _)| *id).collect(),
    };
    let Some(index) = ids.iter().position(|&id| id == sample) else {
        let ids = match (ids.iter().min(), ids.iter().max()) {
            (Some(a), Some(b)) => format!(", ids {a}..={b}"),
            _ => String::new(),
        };
        return Err(WaveError::SampleOutOfRange {
            path,
            sample,
            count,
            ids,
        });
    };
    let problem = match set {
        InputSet::Sensor(mut v) => {
            v.swap_remove(index)
                .1
                .to_problem(opts.f0)
                .map_err(|err| WaveError::Measurements {
                    path: path.clone(),
                    sample,
                    err,
                })?
        }
        InputSet::Problem(mut v) => v.swap_remove(index).1,
    };
    let n = problem.n();
    let top = ivisnav_sim::tops::full_top(n).ok_or_else(|| WaveError::NoBuild {
        path: path.clone(),
        sample,
        n,
    })?;

    // the temporary trace, next to --out (same file system: rename is atomic)
    let out = opts.out.clone();
    let out_err = |msg: String| WaveError::Out {
        path: out.clone(),
        msg,
    };
    if out.is_dir() {
        return Err(out_err("is a directory".into()));
    }
    let name = out
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .ok_or_else(|| out_err("not a file path".into()))?;
    let dir = match out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if !dir.is_dir() {
        return Err(out_err(format!("no directory {}", dir.display())));
    }
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(".tmp")
        .tempfile_in(&dir)
        .map_err(|e| {
            out_err(format!(
                "cannot create a file in {}: {}",
                dir.display(),
                e.kind()
            ))
        })?;

    let sim = |msg: String| WaveError::Sim { sample, msg };
    let opts_m = ModelOptions {
        waves: Some(tmp.path().to_path_buf()),
        clock: "S_AXI_ACLK".to_string(),
        ..ModelOptions::default()
    };
    let model = Model::with_options(top, &opts_m).map_err(|e| match e {
        SimError::Trace { msg, .. } => out_err(msg),
        e => sim(e.to_string()),
    })?;
    let mut master =
        AxiLiteMaster::new(model, AxiConfig::default()).map_err(|e| sim(e.to_string()))?;
    let regs = Arc::new(Mutex::new(Recorder::with_log()));
    let port = master
        .model()
        .port(REGS.port)
        .map_err(|e| sim(e.to_string()))?;
    let rec = Arc::clone(&regs);
    master.set_cycle_hook(Some(Box::new(move |m: &Model| {
        let mut r = rec.lock().unwrap_or_else(|p| p.into_inner());
        r.sample(m.cycles().saturating_sub(1), m.get(port) as u8);
    })));
    master.reset(4).map_err(|e| sim(e.to_string()))?;
    let drv = |e: DriverError<AxiError>| sim(e.to_string());
    let mut est = Estimator::new(master).map_err(drv)?;
    let s = quantize::quantize(&problem, est.params().n).map_err(|err| WaveError::Quantize {
        path: path.clone(),
        sample,
        err,
    })?;
    let raw = est.run_image(&s.input).map_err(drv)?;
    // a few quiet cycles after the last read, so the end of the session is
    // visible in the trace
    est.bus().idle(4).map_err(|e| sim(e.to_string()))?;
    let mut master = est.into_bus();
    master.set_cycle_hook(None);
    let edges = master.model().cycles();
    master.model_mut().close_waves();
    drop(master);

    let log = regs
        .lock()
        .map(|r| r.log.clone().unwrap_or_default())
        .unwrap_or_default();
    let start_edge = log.iter().rev().find(|(_, _, to)| *to == 2).map(|e| e.0);
    let done_edge = log
        .iter()
        .rev()
        .find(|(_, from, to)| *from == 2 && *to == 3)
        .map(|e| e.0);
    let (Some(start_edge), Some(done_edge)) = (start_edge, done_edge) else {
        return Err(sim(format!(
            "the register block never went COMPUTE -> DONE (transitions seen: {log:?})"
        )));
    };

    let f = raw.out.flags;
    let status = f.status();
    let (x, sigma) = if f.no_answer() || f.overflow {
        (None, None)
    } else {
        let (x, p) = quantize::unscale(&s, &raw.out);
        (Some(x), Some(p.diagonal().map(f64::sqrt)))
    };

    tmp.persist(&out)
        .map_err(|e| out_err(e.error.to_string()))?;
    let bytes = std::fs::metadata(&out).map(|m| m.len()).unwrap_or(0);
    Ok(WaveReport {
        sample,
        index,
        count,
        n,
        top,
        status,
        x,
        sigma,
        passes: raw.out.passes,
        cycles: raw.cycles,
        start_edge,
        done_edge,
        edges,
        out,
        bytes,
    })
}

/// The report `ivisnav wave` prints.
pub fn format_report(r: &WaveReport) -> String {
    let mut s = String::new();
    s += &format!(
        "sample {} (row {} of {}), N = {}, through {}\n",
        r.sample,
        r.index + 1,
        r.count,
        r.n,
        r.top
    );
    s += &format!("status: {} ({} solve passes)\n", r.status, r.passes);
    let names = ["vx", "vy", "vz", "wx", "wy", "wz"];
    if let (Some(x), Some(sg)) = (r.x, r.sigma) {
        for j in 0..6 {
            s += &format!("  {} = {:>14.6e}  sigma {:.3e}\n", names[j], x[j], sg[j]);
        }
    }
    s += &format!(
        "START accepted at edge {} (t = {}), DONE at edge {} (t = {}): {} cycles (CYCLES register: {})\n",
        r.start_edge,
        edge_time(r.start_edge),
        r.done_edge,
        edge_time(r.done_edge),
        r.done_edge - r.start_edge,
        r.cycles
    );
    s += &format!(
        "trace: edges 0..{} (t = 0..{}, one clock = 10 time units), {} ({} bytes)\n",
        r.edges.saturating_sub(1),
        10 * r.edges,
        r.out.display(),
        r.bytes
    );
    s
}

/// `ivisnav wave`: runs, prints the report; exit 0, or 1 with the message.
pub fn command(opts: &WaveOptions) -> std::process::ExitCode {
    match run(opts) {
        Ok(r) => {
            print!("{}", format_report(&r));
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("ivisnav: error: {e}");
            std::process::ExitCode::from(crate::exit::Exit::Error)
        }
    }
}
