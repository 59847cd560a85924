//! Second simulator: a few bench-top samples through `ivisnav_core` under
//! Icarus Verilog 11 (`iverilog -g2012`), checked by a self-checking
//! Verilog testbench (`harness/sim/icarus/ivisnav_core_tb.v`) against the
//! register images of the bit-true model, exported here. Skipped (with a
//! message) when iverilog is not installed; CI installs it.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::Command;

use ivisnav_model::benchtop;
use ivisnav_model::core_model::{self, CoreParams};
use ivisnav_model::sensor::DEFAULT_F0_HZ;
use ivisnav_model::{quantize, regs};

#[test]
fn benchtop_samples_under_icarus() {
    if Command::new("iverilog").arg("-V").output().is_err() {
        eprintln!("iverilog not installed: skipping (CI installs it)");
        return;
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = std::env::temp_dir().join(format!("ivisnav-icarus-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let params = CoreParams::default();
    let n = params.n;
    let set = benchtop::generate(benchtop::DEFAULT_SEED);
    let mut hex = String::new();
    let cases: Vec<_> = set.sensor_samples().into_iter().step_by(500).collect();
    for (_, meas) in &cases {
        let prob = meas.to_problem(DEFAULT_F0_HZ).expect("problem");
        let s = quantize::quantize(&prob, n).expect("quantize");
        let out = core_model::run(&params, &s.input);
        let mut words: Vec<u32> = s
            .input
            .h
            .iter()
            .flat_map(|r| r.iter().map(|&v| v as u32))
            .collect();
        for i in 0..n {
            for j in 0..n {
                let (a, b) = if i <= j { (i, j) } else { (j, i) };
                words.push(s.input.w[a][b] as u32);
            }
        }
        words.extend(s.input.y.iter().map(|&v| v as u32));
        words.extend(out.x);
        words.extend(out.p);
        // the datapath's 5-bit flag word {CERT, ILL_COND, OVERFLOW,
        // SINGULAR, UNCERT}
        words.push(regs::status::run_bits(&out.flags) >> regs::status::FLAGS_SHIFT);
        words.push(out.passes as u32);
        for w in words {
            let _ = writeln!(hex, "{w:08x}");
        }
    }
    std::fs::write(dir.join("vectors.hex"), hex).expect("vectors");
    let mut cmd = Command::new("iverilog");
    cmd.args(["-g2012", "-o"]).arg(dir.join("tb.vvp"));
    cmd.arg(format!("-P ivisnav_core_tb.CASES={}", cases.len()).replace("-P ", "-P"));
    for d in ivisnav_sim::tops::RTL_DIRS {
        cmd.arg("-y")
            .arg(root.join(d))
            .arg(format!("-I{}", root.join(d).display()));
    }
    cmd.arg(root.join("harness/sim/icarus/ivisnav_core_tb.v"));
    let out = cmd.output().expect("run iverilog");
    assert!(
        out.status.success(),
        "iverilog:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new("vvp")
        .current_dir(&dir)
        .arg("tb.vvp")
        .output()
        .expect("run vvp");
    let log = String::from_utf8_lossy(&run.stdout);
    eprintln!("{log}");
    assert!(
        log.contains(&format!("PASS {}", cases.len())),
        "Icarus run:\n{log}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
