//! Running Yosys: the RTL sources ([`rtl_sources`]), the script
//! ([`yosys_script`], with the checks of the top and parameter names and
//! values it interpolates), the run itself ([`run_yosys`]) and what to show
//! of a failed run's log ([`failure_tail`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use super::parse::parse_log;
use super::{SynthError, SynthOptions, SynthReport, MARK_CHECK, MARK_END, MARK_LTP, MARK_STAT};

/// The `ltp` selection: every cell except the register-like ones, which
/// thereby break paths. `ltp -noff` alone only skips Yosys's internal
/// `$dff`-style cells, not the Xilinx primitives `synth_xilinx` maps to (a
/// plain `ltp -noff` after `synth_xilinx` runs straight through `FDRE`s from
/// the clock net), hence the explicit selection.
///
/// Yosys selections are a stack: the six patterns are merged by five `%u`
/// and the union is inverted by `%n`.
pub const LTP_SELECTION: &str = "t:FD* t:LD* t:RAMB* t:FIFO* t:DSP48E1 t:SRL* %u %u %u %u %u %n";

fn check_ident(what: &'static str, s: &str) -> Result<(), SynthError> {
    let bad = |why| SynthError::BadArgument {
        what,
        value: s.to_string(),
        why,
    };
    let mut chars = s.chars();
    match chars.next() {
        Some(c) if c.is_ascii_alphabetic() || c == '_' => {}
        _ => return Err(bad("must start with a letter or `_`")),
    }
    if chars.all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '$') {
        Ok(())
    } else {
        Err(bad("only letters, digits, `_` and `$` are allowed"))
    }
}

fn check_value(s: &str) -> Result<(), SynthError> {
    let ok = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "_'+-.\"".contains(c));
    if ok {
        Ok(())
    } else {
        Err(SynthError::BadArgument {
            what: "parameter value",
            value: s.to_string(),
            why: "expected a number (e.g. 8, 32'd5) or a \"string\" without spaces",
        })
    }
}

/// The `.v` files under `rtl_root/{common,fp,core}`, relative to
/// `rtl_root`, sorted.
pub fn rtl_sources(rtl_root: &Path) -> Result<Vec<PathBuf>, SynthError> {
    let mut out = Vec::new();
    for sub in ["common", "fp", "core"] {
        let dir = rtl_root.join(sub);
        let rd = std::fs::read_dir(&dir).map_err(|source| SynthError::Io {
            path: dir.clone(),
            source,
        })?;
        let mut files = Vec::new();
        for e in rd {
            let e = e.map_err(|source| SynthError::Io {
                path: dir.clone(),
                source,
            })?;
            let p = e.path();
            if p.extension().is_some_and(|x| x == "v") && p.is_file() {
                if let Some(name) = p.file_name() {
                    files.push(Path::new(sub).join(name));
                }
            }
        }
        files.sort();
        out.extend(files);
    }
    if out.is_empty() {
        return Err(SynthError::NoSources {
            dir: rtl_root.to_path_buf(),
        });
    }
    Ok(out)
}

/// The Yosys script, to be run with `rtl_root` as the working directory
/// (sources are given relative to it).
///
/// `chparam` comes right after `read_verilog`, before any `hierarchy`: once
/// `hierarchy -top` has run, the unparameterized submodules are gone and
/// Yosys 0.23 cannot re-elaborate the top with new values. An unknown
/// parameter name is a Yosys error.
pub fn yosys_script(opts: &SynthOptions, sources: &[PathBuf]) -> Result<String, SynthError> {
    check_top_and_params(opts)?;
    let mut s = String::new();
    let files = source_list(sources)?;
    let _ = writeln!(s, "read_verilog -sv -Icore -Ifp{files}");
    yosys_script_tail(opts, s)
}

/// Checks the top's and the parameters' names and values that a script
/// interpolates.
pub(super) fn check_top_and_params(opts: &SynthOptions) -> Result<(), SynthError> {
    check_ident("top module", &opts.top)?;
    for (k, v) in &opts.params {
        check_ident("parameter name", k)?;
        check_value(v)?;
    }
    Ok(())
}

/// The sources as a script argument list (` a.v b.v`), each checked.
pub(super) fn source_list(sources: &[PathBuf]) -> Result<String, SynthError> {
    let mut files = String::new();
    for f in sources {
        let f = f.to_str().ok_or_else(|| SynthError::BadArgument {
            what: "source path",
            value: f.display().to_string(),
            why: "not valid UTF-8",
        })?;
        if f.chars().any(|c| c.is_whitespace() || c == '"' || c == ';') {
            return Err(SynthError::BadArgument {
                what: "source path",
                value: f.to_string(),
                why: "contains whitespace, `\"` or `;`",
            });
        }
        files.push(' ');
        files.push_str(f);
    }
    Ok(files)
}

/// The `chparam` line for the top's parameters (none when there are none):
/// right after `read_verilog`, before any `hierarchy`.
pub(super) fn chparam_line(opts: &SynthOptions) -> String {
    if opts.params.is_empty() {
        return String::new();
    }
    let sets: Vec<String> = opts
        .params
        .iter()
        .map(|(k, v)| format!("-set {k} {v}"))
        .collect();
    format!("chparam {} {}\n", sets.join(" "), opts.top)
}

fn yosys_script_tail(opts: &SynthOptions, mut s: String) -> Result<String, SynthError> {
    s.push_str(&chparam_line(opts));
    let run = if opts.structure_only {
        " -run begin:coarse"
    } else {
        ""
    };
    let _ = writeln!(
        s,
        "synth_xilinx -family xc7 -flatten -noiopad -top {}{run}",
        opts.top
    );
    let _ = writeln!(s, "log {MARK_STAT}");
    let _ = writeln!(s, "stat");
    let _ = writeln!(s, "log {MARK_CHECK}");
    let _ = writeln!(s, "check");
    if !opts.structure_only {
        let _ = writeln!(s, "log {MARK_LTP}");
        let _ = writeln!(s, "ltp -noff {LTP_SELECTION}");
    }
    let _ = writeln!(s, "log {MARK_END}");
    Ok(s)
}

/// Runs Yosys on the RTL and parses its report.
pub fn run_yosys(opts: &SynthOptions) -> Result<SynthReport, SynthError> {
    let sources = rtl_sources(&opts.rtl_root)?;
    let script = yosys_script(opts, &sources)?;
    let log = run_script(opts, &script)?;
    parse_log(&opts.top, &opts.params, &log)
}

/// Runs a Yosys `script` in `opts.rtl_root` and returns its log (kept at
/// `opts.log` too, also when Yosys fails).
pub(super) fn run_script(opts: &SynthOptions, script: &str) -> Result<String, SynthError> {
    let script_file = tempfile::Builder::new()
        .prefix("ivisnav-synth-")
        .suffix(".ys")
        .tempfile()
        .map_err(|source| SynthError::Io {
            path: std::env::temp_dir(),
            source,
        })?;
    std::fs::write(script_file.path(), script).map_err(|source| SynthError::Io {
        path: script_file.path().to_path_buf(),
        source,
    })?;
    let out = Command::new(&opts.yosys)
        .arg("-Q")
        .arg("-s")
        .arg(script_file.path())
        .current_dir(&opts.rtl_root)
        .output()
        .map_err(|source| {
            if source.kind() == std::io::ErrorKind::NotFound {
                SynthError::YosysMissing {
                    path: opts.yosys.clone(),
                }
            } else {
                SynthError::Io {
                    path: opts.yosys.clone(),
                    source,
                }
            }
        })?;
    let mut log = String::from_utf8_lossy(&out.stdout).into_owned();
    log.push_str(&String::from_utf8_lossy(&out.stderr));
    if let Some(p) = &opts.log {
        std::fs::write(p, &log).map_err(|source| SynthError::Io {
            path: p.clone(),
            source,
        })?;
    }
    if !out.status.success() {
        return Err(SynthError::YosysFailed {
            status: out.status.to_string(),
            tail: failure_tail(&log),
        });
    }
    Ok(log)
}

/// What to show of a failed tool's log: its ERROR lines, or else its last
/// 20 lines.
pub fn failure_tail(log: &str) -> String {
    let errors: Vec<&str> = log.lines().filter(|l| l.contains("ERROR")).collect();
    if errors.is_empty() {
        let lines: Vec<&str> = log.lines().collect();
        lines[lines.len().saturating_sub(20)..].join("\n")
    } else {
        errors.join("\n")
    }
}
