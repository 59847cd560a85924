//! `ivisnav solve`: estimates for every sample of a recorded CSV
//! (sensor-level or problem-level, detected from the header), written as an
//! estimates CSV (atomically to `--output`, or to stdout).
//!
//! One build serves the whole file: the one that takes its largest sample.
//! Each row says who solved it (`solver`): `core`, or `ps` when the core
//! raised a run flag, or its refinement did not reach the driver's
//! precision, and the driver solved the same problem in float64
//! (`ivisnav_model::driver`, "processor-side fallback"; `--no-fallback`
//! turns it off), and in how many core runs (`core_runs`: more than 1 when
//! the driver refined on the core; `cycles` is their sum). A sample that comes back `singular` (rank deficient in
//! float64 too with the fallback; the core's rank proof without it) or, with the fallback off, `overflow` or `breakdown` (UNCERT
//! without CERT: binary32 broke down) gets a row of NaN
//! with its status, and the command exits 2 once every row is
//! written; a sample that cannot be estimated at all (bad measurements, not
//! quantizable) stops it with exit 1.

use std::path::PathBuf;
use std::process::ExitCode;

use ivisnav_model::csvio::{self, EstimateRow, InputSet};
use ivisnav_model::driver::{DriverError, Solver, Warning};
use ivisnav_model::sensor::Problem;

use crate::backend::{self, Backend};
use crate::exit::{fail, Exit};

/// What to estimate (the flags of `ivisnav solve`).
#[derive(Debug, Clone)]
pub struct SolveOptions {
    /// Input CSV (format detected from the header).
    pub input: PathBuf,
    /// Output CSV (written atomically); stdout when absent.
    pub output: Option<PathBuf>,
    /// ToF modulation frequency, Hz (sensor-level input).
    pub f0: f64,
    /// Which core to run.
    pub backend: Backend,
    /// Solve in float64 what the core raises a run flag on.
    pub ps_fallback: bool,
}

/// `ivisnav solve`: estimates every sample, writes the rows; returns the
/// exit code.
pub fn command(opts: &SolveOptions) -> ExitCode {
    let input = opts.input.as_path();
    let problems: Vec<(u64, Result<Problem, String>)> = match csvio::read_input(input) {
        Ok(InputSet::Sensor(s)) => s
            .into_iter()
            .map(|(id, m)| (id, m.to_problem(opts.f0).map_err(|e| e.to_string())))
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
    let mut est = match backend::open(opts.backend, n) {
        Ok(e) => e,
        Err(e) => return fail(e),
    };
    est.ps_fallback = opts.ps_fallback;
    let mut rows = Vec::with_capacity(problems.len());
    let mut flagged = false;
    for (id, p) in problems {
        let p = match p {
            Ok(p) => p,
            Err(e) => return fail(format!("{}: sample {id}: {e}", input.display())),
        };
        let nan = nalgebra::Vector6::repeat(f64::NAN);
        // a refusal is the fallback's when it is on (float64 found the
        // problem rank deficient too), else the core's
        let refused_by = if opts.ps_fallback {
            Solver::Ps
        } else {
            Solver::Core
        };
        let mut runs = 1;
        let (x, status, solver, cycles, sigma) = match est.estimate_problem(&p) {
            Ok(e) => {
                let status = if e.warnings.contains(&Warning::IllConditioned) {
                    "ill_conditioned"
                } else if e.warnings.contains(&Warning::Uncertified) {
                    "uncertified"
                } else if e
                    .warnings
                    .iter()
                    .any(|w| matches!(w, Warning::Precision { .. }))
                {
                    "imprecise"
                } else {
                    "ok"
                };
                runs = e.core_runs;
                (e.x, status, e.solver, e.cycles, e.sigma)
            }
            Err(DriverError::Singular { cycles }) => {
                flagged = true;
                (nan, "singular", refused_by, cycles, nan)
            }
            Err(DriverError::Overflow { cycles }) => {
                flagged = true;
                (nan, "overflow", refused_by, cycles, nan)
            }
            Err(DriverError::Breakdown { cycles }) => {
                flagged = true;
                (nan, "breakdown", refused_by, cycles, nan)
            }
            Err(DriverError::Quantize(e)) => {
                return fail(format!("{}: sample {id}: {e}", input.display()))
            }
            Err(e) => return fail(format!("sample {id}: {e}")),
        };
        let mut extra = vec![solver.name().to_string(), cycles.to_string()];
        extra.extend((0..6).map(|j| csvio::fmt_f64(sigma[j])));
        extra.push(runs.to_string());
        rows.push(EstimateRow {
            sample: id,
            x,
            status: status.to_string(),
            extra,
        });
    }
    let header = [
        "solver",
        "cycles",
        "sigma_vx",
        "sigma_vy",
        "sigma_vz",
        "sigma_wx",
        "sigma_wy",
        "sigma_wz",
        "core_runs",
    ];
    let res = match &opts.output {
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
