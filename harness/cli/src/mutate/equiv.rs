//! The equivalence screen of `ivisnav mutate --equiv`: a formal miter of
//! the mutated module against the original, as MCY screens its mutants.
//!
//! For a mutant of `rtl/<dir>/<m>.v` (module `m`), Yosys reads the RTL
//! twice, the original tree and the mutated copy, elaborates `m` at its
//! default parameters with its submodules flattened into it (`proc`,
//! `flatten`, `memory`), and builds `miter -equiv -make_assert` of the two:
//! one assertion that every output of the mutant equals the original's.
//! `sat -tempinduct` then proves it, or finds a counterexample, from the
//! state after reset: every register zero at the start (`-set-init-zero`:
//! the RTL does not depend on initial values, so the two copies may start
//! alike), the module's reset asserted in the first cycle (`i_reset` high,
//! or `S_AXI_ARESETN` low; a module without one is a pipeline that only
//! the first cycle's outputs are skipped for, `-seq 1`), and any inputs
//! after it.
//!
//! The verdicts:
//! - [`Equiv::Equivalent`]: the induction closed within `--equiv-depth`
//!   steps: no input sequence after reset makes an output differ. The
//!   mutant is left out of the score;
//! - [`Equiv::Differs`]: the base case found inputs that make an output
//!   differ within that many cycles of reset. The mutant is a real gap of
//!   the tests (the module-level view: whether the core's ports see it is
//!   for the full regression to say);
//! - [`Equiv::Unknown`]: neither within the depth or the time limit (a
//!   datapath module with wide multipliers is beyond a SAT solver in
//!   seconds), or Yosys could not build the miter.

use std::fmt::Write as _;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The RTL folders read, as the synthesis flow reads them.
const DIRS: [&str; 3] = ["rtl/common", "rtl/core", "rtl/fp"];

/// What the miter said.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Equiv {
    /// Proved equivalent by induction.
    Equivalent,
    /// An output differs within the depth after reset.
    Differs,
    /// Neither (the reason).
    Unknown(String),
}

impl Equiv {
    /// The word the report and `mutants.csv` use.
    pub fn word(&self) -> String {
        match self {
            Equiv::Equivalent => "equivalent".into(),
            Equiv::Differs => "differs".into(),
            Equiv::Unknown(why) => format!("unknown ({why})"),
        }
    }
}

/// The reset of a module, from its port list: (port, active level).
pub fn reset_of(text: &str) -> Option<(&'static str, u8)> {
    let header = text.split(");").next().unwrap_or("");
    let has = |name: &str| {
        header.lines().any(|l| {
            let l = l.split("//").next().unwrap_or("");
            l.contains("input")
                && l.split(|c: char| !c.is_alphanumeric() && c != '_')
                    .any(|w| w == name)
        })
    };
    if has("i_reset") {
        Some(("i_reset", 1))
    } else if has("S_AXI_ARESETN") {
        Some(("S_AXI_ARESETN", 0))
    } else {
        None
    }
}

/// The Verilog files of the RTL tree under `root` (sorted, test benches
/// left out).
fn sources(root: &Path) -> Result<Vec<PathBuf>, String> {
    let mut v = Vec::new();
    for d in DIRS {
        let dir = root.join(d);
        let rd = std::fs::read_dir(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        for e in rd {
            let p = e.map_err(|e| format!("{}: {e}", dir.display()))?.path();
            if p.extension().is_some_and(|x| x == "v") {
                v.push(p);
            }
        }
    }
    v.sort();
    Ok(v)
}

/// The Yosys script of the miter of `module` from `gold` (a tree with
/// rtl/) against `gate`, proving to `depth` steps.
pub fn script(
    module: &str,
    gold: &Path,
    gate: &Path,
    reset: Option<(&str, u8)>,
    depth: u32,
) -> Result<String, String> {
    let mut s = String::new();
    for (name, root) in [("gold", gold), ("gate", gate)] {
        let inc: String = DIRS
            .iter()
            .map(|d| format!(" -I{}", root.join(d).display()))
            .collect();
        let files: String = sources(root)?
            .iter()
            .map(|p| format!(" {}", p.display()))
            .collect();
        let _ = writeln!(s, "read_verilog -sv -DSYNTHESIS{inc}{files}");
        let _ = writeln!(s, "hierarchy -top {module}");
        let _ = writeln!(s, "proc; flatten; memory; opt_clean");
        // (drops the submodules flatten has inlined)
        let _ = writeln!(s, "hierarchy -top {module}");
        let _ = writeln!(s, "rename {module} {name}");
        let _ = writeln!(s, "design -stash {name}");
    }
    s.push_str("design -copy-from gold -as gold gold\n");
    s.push_str("design -copy-from gate -as gate gate\n");
    s.push_str("miter -equiv -flatten -make_assert gold gate miter\n");
    s.push_str("hierarchy -top miter\nopt -fast\n");
    let set = match reset {
        Some((port, level)) => format!(" -set-at 1 in_{port} {level}"),
        None => String::new(),
    };
    let _ = writeln!(
        s,
        "sat -tempinduct -prove-asserts -seq 1{set} -set-init-zero -maxsteps {depth} miter"
    );
    Ok(s)
}

/// Runs `yosys` on `script` with a time limit; returns its output.
fn run_yosys(yosys: &str, script: &str, scratch: &Path, limit: Duration) -> Result<String, Equiv> {
    std::fs::create_dir_all(scratch)
        .map_err(|e| Equiv::Unknown(format!("{}: {e}", scratch.display())))?;
    let ys = scratch.join("miter.ys");
    std::fs::write(&ys, script).map_err(|e| Equiv::Unknown(format!("{}: {e}", ys.display())))?;
    let log = scratch.join("miter.log");
    let mut child = Command::new(yosys)
        .arg("-l")
        .arg(&log)
        .arg("-q")
        .arg("-s")
        .arg(&ys)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| Equiv::Unknown(format!("cannot run {yosys}: {e}")))?;
    let t0 = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(_)) => break,
            Ok(None) if t0.elapsed() > limit => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(Equiv::Unknown(format!("time limit {} s", limit.as_secs())));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(100)),
            Err(e) => return Err(Equiv::Unknown(format!("yosys: {e}"))),
        }
    }
    let mut err = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = e.read_to_string(&mut err);
    }
    let out = std::fs::read_to_string(&log).unwrap_or_default();
    Ok(format!("{out}\n{err}"))
}

/// The verdict in Yosys's output.
pub fn verdict_of(log: &str) -> Equiv {
    if log.contains("Induction step proven: SUCCESS!") {
        Equiv::Equivalent
    } else if log.contains("model found for base case: FAIL!") {
        Equiv::Differs
    } else if log.contains("Reached maximum number of time steps") {
        Equiv::Unknown("induction did not close".into())
    } else if let Some(l) = log.lines().find(|l| l.starts_with("ERROR")) {
        Equiv::Unknown(format!("yosys: {}", l.trim()))
    } else {
        Equiv::Unknown("no verdict in the yosys log".into())
    }
}

/// Screens the mutant of `file` (relative to both roots): `gold` holds the
/// original RTL, `gate` the mutated copy.
pub fn screen(
    yosys: &str,
    gold: &Path,
    gate: &Path,
    file: &str,
    scratch: &Path,
    depth: u32,
    limit: Duration,
) -> Equiv {
    let Some(module) = Path::new(file).file_stem().and_then(|s| s.to_str()) else {
        return Equiv::Unknown(format!("{file}: no module name"));
    };
    let text = match std::fs::read_to_string(gold.join(file)) {
        Ok(t) => t,
        Err(e) => return Equiv::Unknown(format!("{file}: {e}")),
    };
    let s = match script(module, gold, gate, reset_of(&text), depth) {
        Ok(s) => s,
        Err(e) => return Equiv::Unknown(e),
    };
    match run_yosys(yosys, &s, scratch, limit) {
        Ok(log) => verdict_of(&log),
        Err(v) => v,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resets_are_found_in_the_port_list() {
        let a = "module a (\n    input  wire i_clk,\n    input  wire i_reset, // sync\n    output wire o\n);\n";
        assert_eq!(reset_of(a), Some(("i_reset", 1)));
        let b = "module b (\n input wire S_AXI_ACLK,\n input wire S_AXI_ARESETN\n);\n reg i_reset;";
        assert_eq!(reset_of(b), Some(("S_AXI_ARESETN", 0)));
        let c = "module c (\n input wire i_clk, // no i_reset here\n output wire o\n);\n";
        assert_eq!(reset_of(c), None);
    }

    #[test]
    fn verdicts_are_read_from_the_log() {
        assert_eq!(
            verdict_of("...\nInduction step proven: SUCCESS!\n"),
            Equiv::Equivalent
        );
        assert_eq!(
            verdict_of("SAT temporal induction proof finished - model found for base case: FAIL!"),
            Equiv::Differs
        );
        assert!(matches!(verdict_of("ERROR: x"), Equiv::Unknown(_)));
    }

    /// Tiny trees: an output rewritten to the same function (equivalent),
    /// and a reset value the output shows two cycles later (differs).
    #[test]
    fn the_miter_tells_an_equivalent_mutant_from_a_real_one() {
        if Command::new("yosys").arg("-V").output().is_err() {
            eprintln!("yosys not installed: skipped (ci/setup.sh installs it)");
            return;
        }
        let base = std::env::temp_dir().join(format!("ivisnav-equiv-{}", std::process::id()));
        let module = |t_reset: &str, q_next: &str| {
            format!(
                "`default_nettype none\nmodule m (\n    input  wire i_clk,\n    input  wire i_reset,\n    input  wire i_a,\n    output reg  o_q\n);\n    reg t;\n    always @(posedge i_clk)\n        if (i_reset) begin t <= {t_reset}; o_q <= 1'b0; end\n        else begin t <= i_a; o_q <= {q_next}; end\nendmodule\n"
            )
        };
        let tree = |name: &str, text: &str| {
            let root = base.join(name);
            for d in DIRS {
                std::fs::create_dir_all(root.join(d)).expect("mkdir");
            }
            std::fs::write(root.join("rtl/core/m.v"), text).expect("write");
            root
        };
        let gold = tree("gold", &module("1'b0", "t"));
        let same = tree("same", &module("1'b0", "t | (t & i_a)"));
        let real = tree("real", &module("1'b1", "t"));
        let limit = Duration::from_secs(60);
        let scratch = base.join("scratch");
        let v = screen("yosys", &gold, &same, "rtl/core/m.v", &scratch, 8, limit);
        assert_eq!(v, Equiv::Equivalent);
        let v = screen("yosys", &gold, &real, "rtl/core/m.v", &scratch, 8, limit);
        assert_eq!(v, Equiv::Differs);
        let _ = std::fs::remove_dir_all(&base);
    }
}
