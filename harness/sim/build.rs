//! Build script: verilates every RTL top in [`TOPS`], generates a C++ port
//! table for each, and links them with the Verilator runtime and the cxx
//! bridge into one static library.
//!
//! Each top is verilated with `verilator --cc --build` (Debian's package;
//! override the binary with `VERILATOR=/path/to/verilator`). Modules are
//! found through `-y` library directories, so every module must live in a
//! file named after it. Cargo reruns this script when anything under
//! `rtl/` changes.
//!
//! Under `cargo clippy` the script builds nothing: a lint (check) build
//! links nothing, and the Rust side of the cxx bridge needs no generated
//! file, so verilating and compiling the 12 models (minutes) would be
//! thrown away. Clippy is recognised by its driver, which Cargo names to
//! build scripts in `RUSTC_WORKSPACE_WRAPPER`; a change of that variable
//! reruns the script, so a later real build of the same profile builds the
//! models.

use std::env;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One Verilated model: `name` is the C++ prefix (`V<name>`) and the name the
/// Rust side asks for; `module` and `file` select the top; `params` are
/// `-G` overrides; `flags` are extra Verilator flags.
struct Top {
    name: &'static str,
    module: &'static str,
    file: &'static str,
    params: &'static [(&'static str, &'static str)],
    flags: &'static [&'static str],
}

const TOPS: &[Top] = &[
    Top {
        name: "fp_units_tb",
        module: "fp_units_tb",
        file: "rtl/tb/fp_units_tb.v",
        params: &[],
        flags: &[],
    },
    Top {
        name: "fpe",
        module: "fpe",
        file: "rtl/core/fpe.v",
        params: &[],
        flags: &[],
    },
    Top {
        name: "ivisnav_core",
        module: "ivisnav_core",
        file: "rtl/core/ivisnav_core.v",
        params: &[],
        flags: &[],
    },
    Top {
        name: "ivisnav_core_n8",
        module: "ivisnav_core",
        file: "rtl/core/ivisnav_core.v",
        params: &[("N", "8")],
        flags: &[],
    },
    // ITERS = 2 (one refinement step): the pass count is a parameter of
    // the core, so a second value is built and tested (tests/core_iters.rs)
    Top {
        name: "ivisnav_core_i2",
        module: "ivisnav_core",
        file: "rtl/core/ivisnav_core.v",
        params: &[("ITERS", "2")],
        flags: &[],
    },
    Top {
        name: "regs_tb",
        module: "regs_tb",
        file: "rtl/tb/regs_tb.v",
        params: &[],
        flags: &[],
    },
    Top {
        name: "regs_tb_n8",
        module: "regs_tb",
        file: "rtl/tb/regs_tb.v",
        params: &[("N", "8")],
        flags: &[],
    },
    Top {
        name: "ivisnav_top",
        module: "ivisnav_top",
        file: "rtl/core/ivisnav_top.v",
        params: &[],
        flags: &[],
    },
    Top {
        name: "ivisnav_top_n8",
        module: "ivisnav_top",
        file: "rtl/core/ivisnav_top.v",
        params: &[("N", "8")],
        flags: &[],
    },
    // Randomized initial state (issue 6): every variable the RTL does not
    // reset starts from the model's seeded random generator, and X
    // assignments take unique values; run with RandReset::Random.
    Top {
        name: "ivisnav_top_xrand",
        module: "ivisnav_top",
        file: "rtl/core/ivisnav_top.v",
        params: &[],
        flags: &["--x-assign", "unique", "--x-initial", "unique"],
    },
    // Coverage build (`ivisnav coverage`): line and toggle coverage points,
    // read out with Model::write_coverage. N = 6 only: the instrumented
    // build is the slowest of the table (about 45 s of the build).
    Top {
        name: "ivisnav_top_cov",
        module: "ivisnav_top",
        file: "rtl/core/ivisnav_top.v",
        params: &[],
        flags: &["--coverage-line", "--coverage-toggle"],
    },
    Top {
        name: "sim_probe_xrand",
        module: "sim_probe_tb",
        file: "rtl/tb/sim_probe_tb.v",
        params: &[],
        flags: &["--x-assign", "unique", "--x-initial", "unique"],
    },
    Top {
        name: "sim_probe_tb",
        module: "sim_probe_tb",
        file: "rtl/tb/sim_probe_tb.v",
        params: &[],
        flags: &[],
    },
];

/// RTL library directories searched for modules (relative to the repo root).
const RTL_DIRS: &[&str] = &["rtl/common", "rtl/fp", "rtl/core", "rtl/axi", "rtl/tb"];

struct Port {
    name: String,
    bits: u32,
    input: bool,
    /// VL_INW/VL_OUTW: a VlWide array of 32-bit words
    wide: bool,
}

fn main() {
    let manifest = PathBuf::from(env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let root = manifest
        .parent()
        .and_then(Path::parent)
        .expect("harness/sim sits two levels below the repo root")
        .to_path_buf();
    let out = PathBuf::from(env::var("OUT_DIR").expect("OUT_DIR"));
    let verilator = env::var("VERILATOR").unwrap_or_else(|_| "verilator".to_string());

    println!("cargo:rerun-if-changed={}", root.join("rtl").display());
    println!("cargo:rerun-if-changed=cpp");
    println!("cargo:rerun-if-changed=src/lib.rs");
    println!("cargo:rerun-if-env-changed=VERILATOR");
    println!("cargo:rerun-if-env-changed=RUSTC_WORKSPACE_WRAPPER");
    if under_clippy() {
        return;
    }

    let vroot = verilator_root(&verilator);
    let vinc = vroot.join("include");

    let mut generated = String::new();
    generated.push_str("// Generated by harness/sim/build.rs: do not edit.\n");
    generated.push_str("#include \"ivisnav-sim/cpp/sim.h\"\n#include \"verilated.h\"\n");
    generated.push_str("#include \"verilated_fst_c.h\"\n");
    let mut factories = String::new();
    let mut names = Vec::new();

    for top in TOPS {
        let mdir = out.join(format!("obj_{}", top.name));
        let prefix = format!("V{}", top.name);
        verilate(&verilator, &root, &mdir, top, &prefix);
        // Verilator names its archive V<prefix>__ALL.a; rustc wants lib*.a.
        let archive = mdir.join(format!("{prefix}__ALL.a"));
        let renamed = mdir.join(format!("lib{prefix}__ALL.a"));
        fs::copy(&archive, &renamed).unwrap_or_else(|e| {
            panic!("cannot copy {}: {e}", archive.display());
        });
        println!("cargo:rustc-link-search=native={}", mdir.display());

        let header = mdir.join(format!("{prefix}.h"));
        let text = fs::read_to_string(&header)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", header.display()));
        let ports = parse_ports(&text, &header);
        writeln!(generated, "#include \"{}\"", header.display()).unwrap();
        write_factory(&mut factories, top.name, &prefix, &ports);
        names.push(top.name);
    }

    generated.push_str("\nnamespace ivisnav {\n");
    generated.push_str(&factories);
    generated.push_str(
        "std::unique_ptr<SimModel> make_generated(const std::string& top, VerilatedContext* ctx) {\n",
    );
    for n in &names {
        writeln!(generated, "    if (top == \"{n}\") return make_{n}(ctx);").unwrap();
    }
    generated.push_str("    return nullptr;\n}\n");
    generated.push_str("std::vector<std::string> generated_names() {\n    return {");
    for n in &names {
        write!(generated, "\"{n}\", ").unwrap();
    }
    generated.push_str("};\n}\n}  // namespace ivisnav\n");
    let gen_path = out.join("models_gen.cpp");
    fs::write(&gen_path, generated).expect("write models_gen.cpp");

    let mut build = cxx_build::bridge("src/lib.rs");
    build
        .file("cpp/sim.cpp")
        .file(&gen_path)
        .file(vinc.join("verilated.cpp"))
        .file(vinc.join("verilated_threads.cpp"))
        .file(vinc.join("verilated_fst_c.cpp"))
        .file(vinc.join("verilated_cov.cpp"))
        .include(&vinc)
        .include(vinc.join("vltstd"))
        .define("VM_TRACE", "1")
        .define("VM_TRACE_FST", "1")
        .flag("-std=c++17")
        .flag_if_supported("-faligned-new")
        .flag_if_supported("-Wno-unused-parameter")
        .flag_if_supported("-Wno-unused-variable")
        .flag_if_supported("-Wno-sign-compare")
        .flag_if_supported("-Wno-shadow")
        .opt_level(2)
        .warnings(false);
    build.compile("ivisnav_sim");

    for n in &names {
        println!("cargo:rustc-link-lib=static=V{n}__ALL");
    }
    println!("cargo:rustc-link-lib=z");
    println!("cargo:rustc-link-lib=pthread");
}

/// True when the crate is being linted by `cargo clippy` (a check build:
/// nothing is linked, so no model is needed).
fn under_clippy() -> bool {
    env::var_os("RUSTC_WORKSPACE_WRAPPER").is_some_and(|w| {
        Path::new(&w)
            .file_stem()
            .is_some_and(|s| s.to_string_lossy().starts_with("clippy-driver"))
    })
}

fn verilator_root(verilator: &str) -> PathBuf {
    let out = Command::new(verilator)
        .arg("--getenv")
        .arg("VERILATOR_ROOT")
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "cannot run `{verilator}` ({e}). Install Verilator 5 \
                 (Debian: apt-get install -y verilator zlib1g-dev) or set VERILATOR."
            )
        });
    assert!(
        out.status.success(),
        "`{verilator} --getenv VERILATOR_ROOT` failed"
    );
    PathBuf::from(String::from_utf8_lossy(&out.stdout).trim())
}

fn verilate(verilator: &str, root: &Path, mdir: &Path, top: &Top, prefix: &str) {
    let _ = fs::remove_dir_all(mdir);
    fs::create_dir_all(mdir).expect("create obj dir");
    let mut cmd = Command::new(verilator);
    cmd.current_dir(root)
        .args(["--cc", "--build", "-j", "2", "--trace-fst", "-O3"])
        .args(["--x-assign", "fast", "--x-initial", "fast"])
        .arg("--prefix")
        .arg(prefix)
        .arg("--top-module")
        .arg(top.module)
        .arg("-Mdir")
        .arg(mdir)
        .args(["-MAKEFLAGS", "OPT_FAST=-O2 OPT_GLOBAL=-O2 OPT_SLOW=-O1"])
        .args(["-CFLAGS", "-fPIC"]);
    for d in RTL_DIRS {
        cmd.arg("-y").arg(d);
    }
    for (k, v) in top.params {
        cmd.arg(format!("-G{k}={v}"));
    }
    cmd.args(top.flags);
    cmd.arg(top.file);
    let status = cmd
        .status()
        .unwrap_or_else(|e| panic!("cannot run verilator for {}: {e}", top.name));
    assert!(status.success(), "verilator failed for top {}", top.name);
}

/// Reads the `VL_IN8(&clk,0,0);`-style port declarations of a Verilated
/// model header.
fn parse_ports(text: &str, header: &Path) -> Vec<Port> {
    let mut ports = Vec::new();
    for line in text.lines() {
        let l = line.trim();
        let (input, rest) = if let Some(r) = l.strip_prefix("VL_IN") {
            (true, r)
        } else if let Some(r) = l.strip_prefix("VL_OUT") {
            (false, r)
        } else {
            continue;
        };
        let Some(open) = rest.find("(&") else {
            continue;
        };
        let kind = &rest[..open];
        let args: Vec<&str> = rest[open + 2..]
            .trim_end_matches(';')
            .trim_end_matches(')')
            .split(',')
            .collect();
        let msb: u32 = args[1].trim().parse().expect("msb");
        let lsb: u32 = args[2].trim().parse().expect("lsb");
        ports.push(Port {
            name: args[0].trim().to_string(),
            bits: msb - lsb + 1,
            input,
            wide: kind == "W",
        });
    }
    assert!(!ports.is_empty(), "{}: no ports found", header.display());
    ports
}

fn write_factory(out: &mut String, name: &str, prefix: &str, ports: &[Port]) {
    writeln!(
        out,
        "static std::unique_ptr<SimModel> make_{name}(VerilatedContext* ctx) {{\n    \
         auto m = std::make_unique<SimModel>();\n    \
         auto t = std::make_shared<{prefix}>(ctx, \"TOP\");\n    \
         {prefix}* raw = t.get();\n    \
         m->top = t;\n    \
         m->name = \"{name}\";\n    \
         m->eval_fn = [raw]() {{ raw->eval(); }};\n    \
         m->final_fn = [raw]() {{ raw->final(); }};\n    \
         m->trace_fn = [raw](VerilatedFstC* tfp) {{ raw->trace(tfp, 99); }};"
    )
    .unwrap();
    for p in ports {
        let ptr = if p.wide {
            format!("raw->{}.data()", p.name)
        } else {
            format!("&raw->{}", p.name)
        };
        writeln!(
            out,
            "    m->ports.push_back(PortEntry{{\"{}\", {ptr}, {}, {}}});",
            p.name, p.bits, p.input
        )
        .unwrap();
    }
    out.push_str("    return m;\n}\n");
}
