//! `ivisnav benchtop`: the bench-top set through the core, checked against
//! the bit-true model and the f64 reference, with the per-channel figures on
//! stdout and, with `--out`, the per-sample CSV and the plots.
//!
//! The run itself is `ivisnav_model::bench::run_set`; this module opens the
//! backend, prints the report and writes the outputs. Exit 0, 3 when the
//! core and the bit-true model disagree on a sample, 1 when it cannot run.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use ivisnav_model::bench;
use ivisnav_model::csvio::{self, EstimateRow, InputSet};

use crate::backend::{self, Backend};
use crate::exit::{fail, Exit};

/// What to run (the flags of `ivisnav benchtop`).
#[derive(Debug, Clone)]
pub struct BenchtopOptions {
    /// Sensor-level measurements.
    pub input: PathBuf,
    /// True rates per sample.
    pub truth: PathBuf,
    /// Directory for the per-sample CSV and the plots.
    pub out: Option<PathBuf>,
    /// Which core to run.
    pub backend: Backend,
    /// Clock for the latency in microseconds.
    pub clock_mhz: f64,
    /// ToF modulation frequency, Hz.
    pub f0: f64,
}

/// `ivisnav benchtop`: runs the set, prints the report, writes the outputs;
/// returns the exit code.
pub fn command(opts: &BenchtopOptions) -> ExitCode {
    let input = opts.input.as_path();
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
    let truth = match csvio::read_truth(&opts.truth) {
        Ok(t) => t,
        Err(e) => return fail(e),
    };
    let n = samples.first().map(|(_, m)| m.beacons.len()).unwrap_or(6);
    let mut est = match backend::open(opts.backend, n) {
        Ok(e) => e,
        Err(e) => return fail(e),
    };
    eprintln!(
        "ivisnav: {} samples through the {} (N = {n}, {} passes)",
        samples.len(),
        match opts.backend {
            Backend::Rtl => "RTL",
            Backend::Model => "bit-true model",
        },
        est.params().iters
    );
    let report = match bench::run_set(&mut est, &samples, &truth, opts.f0) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    print!("{}", bench::format_report(&report, opts.clock_mhz));
    if let Some(dir) = &opts.out {
        if let Err(e) = write_outputs(dir, &report) {
            return fail(e);
        }
    }
    if report.mismatches > 0 {
        return ExitCode::from(Exit::Mismatch);
    }
    ExitCode::SUCCESS
}

/// Writes `benchtop_results.csv` and the plots into `dir` (created if
/// needed), naming each file written on stderr.
fn write_outputs(dir: &Path, r: &bench::Report) -> Result<(), String> {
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
    let plots = crate::plots::write_benchtop_plots(r, dir, ivisnav_model::benchtop::SAMPLE_RATE_HZ)
        .map_err(|e| e.to_string())?;
    for p in plots {
        eprintln!("ivisnav: wrote {}", p.display());
    }
    Ok(())
}
