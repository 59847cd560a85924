//! `gen-vectors`: writes the bench-top data set, `benchtop.csv` (sensor
//! level) and `benchtop_truth.csv`, deterministically from a seed.
//!
//! ```text
//! cargo run -p ivisnav-model --release --bin gen-vectors -- [--seed S] [--out DIR] [--f0 HZ] [--check]
//! ```
//!
//! Defaults: seed 2021 (`benchtop::DEFAULT_SEED`), `--out vectors` (relative
//! to the current directory), f0 = 20 MHz (`sensor::DEFAULT_F0_HZ`). Files
//! are written atomically. `--check` writes nothing and exits with status 1
//! when the files in DIR differ from a fresh generation.

use ivisnav_model::benchtop;
use ivisnav_model::csvio;
use ivisnav_model::sensor::DEFAULT_F0_HZ;
use std::path::PathBuf;
use std::process::ExitCode;

struct Args {
    seed: u64,
    out: PathBuf,
    f0: f64,
    check: bool,
}

const USAGE: &str = "usage: gen-vectors [--seed S] [--out DIR] [--f0 HZ] [--check]\n\
  --seed S   RNG seed (default 2021)\n\
  --out DIR  output directory (default: vectors)\n\
  --f0 HZ    ToF modulation frequency in Hz (default 2e7)\n\
  --check    compare DIR's files with a fresh generation; write nothing";

fn parse_args() -> Result<Option<Args>, String> {
    let mut a = Args {
        seed: benchtop::DEFAULT_SEED,
        out: PathBuf::from("vectors"),
        f0: DEFAULT_F0_HZ,
        check: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        let mut value = |name: &str| it.next().ok_or_else(|| format!("{name} needs a value"));
        match arg.as_str() {
            "--seed" => {
                let v = value("--seed")?;
                a.seed = v
                    .parse()
                    .map_err(|_| format!("--seed: not an integer: {v}"))?;
            }
            "--out" => a.out = PathBuf::from(value("--out")?),
            "--f0" => {
                let v = value("--f0")?;
                a.f0 = v
                    .parse::<f64>()
                    .ok()
                    .filter(|f| f.is_finite() && *f > 0.0)
                    .ok_or_else(|| format!("--f0: not a positive frequency: {v}"))?;
            }
            "--check" => a.check = true,
            "-h" | "--help" => return Ok(None),
            other => return Err(format!("unknown argument: {other}")),
        }
    }
    Ok(Some(a))
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(Some(a)) => a,
        Ok(None) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("gen-vectors: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    let set = benchtop::generate_with(args.seed, args.f0, true);
    let files = [
        ("benchtop.csv", set.sensor_csv()),
        ("benchtop_truth.csv", set.truth_csv()),
    ];
    let mut status = ExitCode::SUCCESS;
    for (name, text) in &files {
        let path = args.out.join(name);
        if args.check {
            match std::fs::read_to_string(&path) {
                Ok(old) if old == *text => println!("{}: up to date", path.display()),
                Ok(_) => {
                    eprintln!("{}: differs from a fresh generation", path.display());
                    status = ExitCode::FAILURE;
                }
                Err(e) => {
                    eprintln!("{}: {e}", path.display());
                    status = ExitCode::FAILURE;
                }
            }
        } else if let Err(e) = csvio::write_atomic(&path, text) {
            eprintln!("gen-vectors: {e}");
            return ExitCode::FAILURE;
        } else {
            println!(
                "wrote {} ({} bytes, seed {}, f0 {} Hz)",
                path.display(),
                text.len(),
                args.seed,
                args.f0
            );
        }
    }
    status
}
