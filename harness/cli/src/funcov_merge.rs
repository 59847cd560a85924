//! `ivisnav coverage merge DIR...`: the functional coverage of several runs
//! (the shards of a campaign, `fuzz` and `fuzz-fp` runs, regressions) added
//! into one report.
//!
//! Each argument is a directory holding `coverage.json` (what `ivisnav
//! fuzz` and `fuzz-fp` write under `--out`) or such a file itself. The files
//! must hold the same coverage model (a file of another model or version is
//! an error naming it). The merged `coverage.json`, `coverage.txt` and
//! `coverage.png` go to `--out`, each written whole or not at all, and the
//! text report is printed. Exit 0, closed or not; 1 on a file that cannot
//! be read or merged.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use ivisnav_model::funcov::Coverage;

use crate::campaign::{io_err, write_atomic, CampaignError};
use crate::exit::Exit;
use crate::fuzz::{COVERAGE_JSON, COVERAGE_PNG, COVERAGE_TXT};

/// Arguments of `ivisnav coverage merge`.
#[derive(Debug, Clone, clap::Args)]
pub struct MergeArgs {
    /// Directories holding coverage.json, or coverage files.
    #[arg(required = true, value_name = "DIR")]
    pub inputs: Vec<PathBuf>,
    /// Directory for the merged coverage.json, coverage.txt and
    /// coverage.png.
    #[arg(long, default_value = "out/coverage-merged")]
    pub out: PathBuf,
}

/// The coverage file an argument names.
fn file_of(p: &Path) -> PathBuf {
    if p.is_dir() {
        p.join(COVERAGE_JSON)
    } else {
        p.to_path_buf()
    }
}

/// The merged coverage of `inputs`.
pub fn merge(inputs: &[PathBuf]) -> Result<Coverage, CampaignError> {
    let mut it = inputs.iter();
    let first = it
        .next()
        .ok_or_else(|| CampaignError::Args("no coverage to merge".into()))?;
    let mut cov = Coverage::read(&file_of(first))?;
    for p in it {
        let f = file_of(p);
        let other = Coverage::read(&f)?;
        cov.merge(&other).map_err(|e| CampaignError::Io {
            path: f.clone(),
            msg: format!("cannot be merged with {}: {e}", file_of(first).display()),
        })?;
    }
    Ok(cov)
}

fn run(args: &MergeArgs) -> Result<String, CampaignError> {
    let cov = merge(&args.inputs)?;
    std::fs::create_dir_all(&args.out).map_err(|e| io_err(&args.out, e))?;
    cov.write(&args.out.join(COVERAGE_JSON))?;
    let text = cov.report_text();
    write_atomic(&args.out.join(COVERAGE_TXT), &text)?;
    if let Err(e) = crate::funcov_plot::write_cross_heatmaps(&cov, &args.out.join(COVERAGE_PNG)) {
        eprintln!("ivisnav: warning: no {COVERAGE_PNG}: {e}");
    }
    Ok(format!(
        "{text}merged {} files into {}\n",
        args.inputs.len(),
        args.out.display()
    ))
}

/// Runs `ivisnav coverage merge`; prints the report or the error.
pub fn command(args: &MergeArgs) -> ExitCode {
    match run(args) {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("ivisnav: error: {e}");
            ExitCode::from(Exit::Error)
        }
    }
}
