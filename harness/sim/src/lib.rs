//! The Verilator bridge: safe Rust handles on the Verilated RTL models.
//!
//! Every top of [`tops::TOPS`] is verilated and compiled into a shared
//! object of its own the first time a [`Model`] asks for it, and cached
//! under `target/verilated/` until a file it reads changes ([`cache`]), by
//! the Verilator release that [`release`] reads (any from 5.006); the
//! cxx bridge's loader (`cpp/sim.cpp`) opens it. A [`Model`]
//! owns one instance of one top; ports are looked up once by name into a
//! [`Port`] handle, then set and read by handle (straight in the model's memory,
//! no call into C++). [`Model::tick`] runs whole
//! clock cycles (falling edge, then rising edge: the clock rests high) and
//! counts them; [`Model::edge`] runs one half.
//!
//! Waveforms: when the environment variable `IVISNAV_WAVES` names a file,
//! every model created with [`Model::new`] writes an FST trace. The first
//! model of the process writes exactly that path; later ones insert `.N`
//! before the extension (`waves.fst`, `waves.1.fst`, ...). Tracing can also
//! be asked for explicitly with [`ModelOptions::waves`].
//!
//! Errors: `$stop`, failed immediate assertions and `$fatal` are not fatal
//! to the process (the context runs with `fatalOnError(false)`); they come
//! back as [`SimError::Simulation`] from the call that ran the edge.
//!
//! Randomness: Verilator 5.006 keeps one random generator per process and
//! reseeds it globally when a context sets a seed, so every model here is
//! created with an explicit, deterministic seed ([`ModelOptions::seed`],
//! default 1) and the reset-value policy of [`RandReset`].

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

pub mod axil;
pub mod cache;
pub mod datapath;
pub mod fpcheck;
pub mod pgo;
pub mod release;
pub mod tops;

#[cxx::bridge(namespace = "ivisnav")]
mod ffi {
    unsafe extern "C++" {
        include!("ivisnav-sim/cpp/sim.h");

        type SimModel;

        fn dump_profile(lib: &str) -> Result<()>;

        fn new_model(
            lib: &str,
            name: &str,
            rand_reset: i32,
            seed: u32,
        ) -> Result<UniquePtr<SimModel>>;

        fn port_count(self: &SimModel) -> usize;
        fn port_name(self: &SimModel, idx: usize) -> String;
        fn port_bits(self: &SimModel, idx: usize) -> u32;
        fn port_is_input(self: &SimModel, idx: usize) -> bool;
        fn port_addr(self: &SimModel, idx: usize) -> Result<usize>;
        fn set_word(self: Pin<&mut SimModel>, idx: usize, w: usize, value: u32) -> Result<()>;
        fn get_word(self: &SimModel, idx: usize, w: usize) -> Result<u32>;
        fn eval(self: Pin<&mut SimModel>) -> Result<()>;
        fn tick(self: Pin<&mut SimModel>, clk_idx: usize, n: u32) -> Result<()>;
        fn edge(self: Pin<&mut SimModel>, clk_idx: usize, level: bool) -> Result<()>;
        fn cycles(self: &SimModel) -> u64;
        fn open_trace(self: Pin<&mut SimModel>, path: &str) -> Result<()>;
        fn close_trace(self: Pin<&mut SimModel>);
        fn write_coverage(self: Pin<&mut SimModel>, path: &str) -> Result<()>;
    }
}

// SAFETY: a SimModel owns its VerilatedContext and model outright and has no
// thread affinity; it is only ever used through &mut from one thread at a
// time, which the borrow rules of `Model` enforce.
unsafe impl Send for ffi::SimModel {}

/// Errors from the bridge.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The requested top is not in [`tops::TOPS`].
    #[error("unknown RTL top '{0}' (tops: {1})")]
    UnknownTop(String, String),
    /// Verilating or compiling a top failed, or Verilator is missing.
    #[error("cannot build the Verilated model of '{top}': {msg}")]
    Build { top: String, msg: String },
    /// The top has no port of that name.
    #[error("top '{top}' has no port named '{port}'")]
    NoSuchPort { top: String, port: String },
    /// The port exists but is an output.
    #[error("port '{port}' of top '{top}' is an output and cannot be driven")]
    NotAnInput { top: String, port: String },
    /// `$stop`, an assertion, `$fatal` or another runtime error in the model.
    #[error("simulation error in '{top}' after {cycles} cycles: {msg}")]
    Simulation {
        top: String,
        cycles: u64,
        msg: String,
    },
    /// A waveform file could not be opened.
    #[error("cannot trace to {path}: {msg}")]
    Trace { path: PathBuf, msg: String },
    /// A coverage file could not be written.
    #[error("cannot write coverage data to {path}: {msg}")]
    Coverage { path: PathBuf, msg: String },
}

/// Initial values of variables that the RTL does not reset
/// (`--x-initial unique` builds only; other builds use zeros).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RandReset {
    /// All zeros.
    #[default]
    Zeros,
    /// All ones.
    Ones,
    /// Random, from the model's seed.
    Random,
}

/// Options for [`Model::with_options`].
#[derive(Debug, Clone)]
pub struct ModelOptions {
    /// Write an FST trace here.
    pub waves: Option<PathBuf>,
    /// Reset-value policy for unreset state.
    pub rand_reset: RandReset,
    /// Seed of the Verilator random generator (must be nonzero to be fixed).
    pub seed: u32,
    /// Name of the clock port driven by [`Model::tick`].
    pub clock: String,
    /// The profile-guided build of the top ([`pgo`]; untraced models of the
    /// tops that have a training workload only, others ignore it).
    pub pgo: bool,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            waves: None,
            rand_reset: RandReset::Zeros,
            seed: 1,
            clock: "clk".to_string(),
            pgo: false,
        }
    }
}

/// A handle on one port of one top.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Port {
    idx: usize,
    bits: u32,
    input: bool,
}

impl Port {
    /// Width in bits.
    pub fn bits(&self) -> u32 {
        self.bits
    }
    /// True for inputs.
    pub fn is_input(&self) -> bool {
        self.input
    }
}

/// One instance of a Verilated top.
pub struct Model {
    inner: cxx::UniquePtr<ffi::SimModel>,
    /// Where each port's value lives in the model, by port index: `get`
    /// and `set` read and write it there, with no call into C++.
    cells: Vec<Cell>,
    clk: Port,
    top: String,
    lib: PathBuf,
}

/// A port's value in the Verilated model: Verilator's CData, SData, IData
/// or QData (up to 8, 16, 32, 64 bits), or an array of 32-bit words above.
#[derive(Debug, Clone, Copy)]
struct Cell {
    addr: usize,
    bits: u32,
    input: bool,
}

static WAVE_COUNTER: AtomicUsize = AtomicUsize::new(0);

/// The path for the next auto-named waveform under `IVISNAV_WAVES`.
fn env_wave_path() -> Option<PathBuf> {
    let base = std::env::var_os("IVISNAV_WAVES")?;
    let base = PathBuf::from(base);
    let n = WAVE_COUNTER.fetch_add(1, Ordering::SeqCst);
    Some(numbered(&base, n))
}

fn numbered(base: &Path, n: usize) -> PathBuf {
    if n == 0 {
        return base.to_path_buf();
    }
    let stem = base
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = base.extension().map(|s| s.to_string_lossy().into_owned());
    let name = match ext {
        Some(e) => format!("{stem}.{n}.{e}"),
        None => format!("{stem}.{n}"),
    };
    base.with_file_name(name)
}

impl Model {
    /// Names of the tops the harness can build.
    pub fn tops() -> Vec<String> {
        tops::TOPS.iter().map(|t| t.name.to_string()).collect()
    }

    /// A new instance of `top`, clocked on `clk`, with waves if
    /// `IVISNAV_WAVES` is set.
    pub fn new(top: &str) -> Result<Model, SimError> {
        let opts = ModelOptions {
            waves: env_wave_path(),
            ..ModelOptions::default()
        };
        Model::with_options(top, &opts)
    }

    /// A new instance of `top` with explicit options. The first call for a
    /// top (traced, when `opts.waves` is set, or not) in a process builds
    /// it if the cache has no fresh build ([`cache::ensure`]).
    pub fn with_options(top: &str, opts: &ModelOptions) -> Result<Model, SimError> {
        let spec = tops::Top::find(top)
            .ok_or_else(|| SimError::UnknownTop(top.to_string(), Model::tops().join(", ")))?;
        let lib = if opts.pgo && opts.waves.is_none() && pgo::has_workload(spec) {
            cache::ensure_pgo(spec, pgo::WORKLOAD, &|lib| pgo::train(spec, lib))?
        } else {
            cache::ensure(spec, opts.waves.is_some())?
        };
        Model::open_lib(&lib, top, opts)
    }

    /// An instance of `top` from the shared object `lib` (a build of it).
    pub(crate) fn open_lib(lib: &Path, top: &str, opts: &ModelOptions) -> Result<Model, SimError> {
        let rr = match opts.rand_reset {
            RandReset::Zeros => 0,
            RandReset::Ones => 1,
            RandReset::Random => 2,
        };
        let inner = ffi::new_model(&lib.to_string_lossy(), top, rr, opts.seed).map_err(|e| {
            SimError::Simulation {
                top: top.to_string(),
                cycles: 0,
                msg: e.what().to_string(),
            }
        })?;
        let placeholder = Port {
            idx: 0,
            bits: 1,
            input: true,
        };
        let cells = (0..inner.port_count())
            .map(|i| {
                let addr = inner.port_addr(i).map_err(|e| SimError::Simulation {
                    top: top.to_string(),
                    cycles: 0,
                    msg: e.what().to_string(),
                })?;
                Ok(Cell {
                    addr,
                    bits: inner.port_bits(i),
                    input: inner.port_is_input(i),
                })
            })
            .collect::<Result<Vec<Cell>, SimError>>()?;
        let mut m = Model {
            inner,
            cells,
            clk: placeholder,
            top: top.to_string(),
            lib: lib.to_path_buf(),
        };
        m.clk = m.input(&opts.clock)?;
        // the clock starts low, as the shim's count of rising edges
        // assumes, and the trace's first sample shows it low: a release that
        // randomizes the inputs' initial values as well (5.048 under
        // --x-initial unique) may start it high
        m.set(m.clk, 0);
        m.eval()?;
        if let Some(path) = &opts.waves {
            m.inner
                .pin_mut()
                .open_trace(&path.to_string_lossy())
                .map_err(|e| SimError::Trace {
                    path: path.clone(),
                    msg: e.what().to_string(),
                })?;
        }
        Ok(m)
    }

    /// The shared object this model was created from (a plain, traced or
    /// profile-guided build: its folder in the cache says which).
    pub fn library(&self) -> &Path {
        &self.lib
    }

    /// The top's name.
    pub fn top(&self) -> &str {
        &self.top
    }

    /// Looks up a port by name.
    pub fn port(&self, name: &str) -> Result<Port, SimError> {
        let n = self.inner.port_count();
        (0..n)
            .find(|&i| self.inner.port_name(i) == name)
            .map(|i| Port {
                idx: i,
                bits: self.inner.port_bits(i),
                input: self.inner.port_is_input(i),
            })
            .ok_or_else(|| SimError::NoSuchPort {
                top: self.top.clone(),
                port: name.to_string(),
            })
    }

    /// Looks up an input port by name.
    pub fn input(&self, name: &str) -> Result<Port, SimError> {
        let p = self.port(name)?;
        if !p.input {
            return Err(SimError::NotAnInput {
                top: self.top.clone(),
                port: name.to_string(),
            });
        }
        Ok(p)
    }

    /// All port names with their widths and directions (true = input).
    pub fn ports(&self) -> Vec<(String, u32, bool)> {
        (0..self.inner.port_count())
            .map(|i| {
                (
                    self.inner.port_name(i),
                    self.inner.port_bits(i),
                    self.inner.port_is_input(i),
                )
            })
            .collect()
    }

    /// Drives an input (masked to its width). Takes effect at the next
    /// [`Model::eval`], [`Model::edge`] or [`Model::tick`].
    ///
    /// # Panics
    /// If `port` is an output (a handle from [`Model::input`] never is), or
    /// wider than 64 bits (drive those with [`Model::set_wide`]), or not a
    /// port of this model (an index beyond its port table).
    pub fn set(&mut self, port: Port, value: u64) {
        // (this model's own table decides: a handle from another model
        // names one of this model's ports)
        let c = self.cells[port.idx];
        assert!(port.input && c.input, "set() on an output port");
        assert!(
            c.bits <= 64,
            "set() on a port wider than 64 bits: use set_wide"
        );
        let v = if c.bits >= 64 {
            value
        } else {
            value & ((1u64 << c.bits) - 1)
        };
        // SAFETY: `c.addr` is the address of this port's value inside the
        // model that `self.inner` owns (the shim's port table), allocated
        // once when the model was created and freed only when `inner` is
        // dropped with `self`; its type is the one Verilator gives a port of
        // `c.bits` bits (naturally aligned members). `&mut self` excludes any
        // evaluation while it is written.
        unsafe {
            match c.bits {
                0..=8 => *(c.addr as *mut u8) = v as u8,
                9..=16 => *(c.addr as *mut u16) = v as u16,
                17..=32 => *(c.addr as *mut u32) = v as u32,
                _ => *(c.addr as *mut u64) = v,
            }
        }
    }

    /// Reads a port (the low 32 bits of a port wider than 64 bits).
    pub fn get(&self, port: Port) -> u64 {
        let c = self.cells[port.idx];
        // SAFETY: as in `set`; `&self` excludes an evaluation meanwhile.
        unsafe {
            match c.bits {
                0..=8 => u64::from(*(c.addr as *const u8)),
                9..=16 => u64::from(*(c.addr as *const u16)),
                17..=32 => u64::from(*(c.addr as *const u32)),
                33..=64 => *(c.addr as *const u64),
                _ => u64::from(*(c.addr as *const u32)),
            }
        }
    }

    /// Drives a port wider than 64 bits from 32-bit words, LSB word first.
    /// Missing words are zero; extra words are an error.
    pub fn set_wide(&mut self, port: Port, words: &[u32]) -> Result<(), SimError> {
        let n = port.bits.div_ceil(32) as usize;
        if port.bits <= 64 || words.len() > n || !port.input {
            return Err(SimError::Simulation {
                top: self.top.clone(),
                cycles: self.cycles(),
                msg: format!(
                    "set_wide: port of {} bits (input: {}) given {} words",
                    port.bits,
                    port.input,
                    words.len()
                ),
            });
        }
        for w in 0..n {
            let v = words.get(w).copied().unwrap_or(0);
            let _ = self.inner.pin_mut().set_word(port.idx, w, v);
        }
        Ok(())
    }

    /// Reads a port wider than 64 bits as 32-bit words, LSB word first.
    pub fn get_wide(&self, port: Port) -> Vec<u32> {
        let n = port.bits.div_ceil(32) as usize;
        (0..n)
            .map(|w| self.inner.get_word(port.idx, w).unwrap_or(0))
            .collect()
    }

    /// Settles combinational logic without a clock edge.
    pub fn eval(&mut self) -> Result<(), SimError> {
        // no allocation on the success path: this runs every AXI cycle
        let res = self.inner.pin_mut().eval();
        res.map_err(|e| self.sim_error(&e))
    }

    /// One clock cycle: falling edge, then rising edge. The clock rests
    /// high between cycles, so the outputs read after a tick are those of
    /// the rising edge, and inputs set after it are settled by
    /// [`Model::eval`] (no edge) or seen at the next tick's rising edge.
    pub fn tick(&mut self) -> Result<(), SimError> {
        self.ticks(1)
    }

    /// Half a cycle: the clock set low (`false`) or high (`true`), one
    /// evaluation. A falling half settles the inputs set before it, so a
    /// caller that samples outputs just before the rising edge takes
    /// `edge(false)`, reads, then `edge(true)`: two evaluations a cycle,
    /// where `eval` and `tick` take three (the AXI master does this).
    pub fn edge(&mut self, level: bool) -> Result<(), SimError> {
        let clk = self.clk.idx;
        let res = self.inner.pin_mut().edge(clk, level);
        res.map_err(|e| self.sim_error(&e))
    }

    /// `n` clock cycles.
    pub fn ticks(&mut self, n: u32) -> Result<(), SimError> {
        let clk = self.clk.idx;
        let res = self.inner.pin_mut().tick(clk, n);
        res.map_err(|e| self.sim_error(&e))
    }

    /// A run-time error of the model (`$stop`, an assertion, a fatal), at
    /// the cycle it came in.
    fn sim_error(&self, e: &cxx::Exception) -> SimError {
        SimError::Simulation {
            top: self.top.clone(),
            cycles: self.cycles(),
            msg: e.what().to_string(),
        }
    }

    /// Clock cycles run so far.
    pub fn cycles(&self) -> u64 {
        self.inner.cycles()
    }

    /// Flushes and closes the waveform, if any.
    pub fn close_waves(&mut self) {
        self.inner.pin_mut().close_trace();
    }

    /// Writes the coverage points counted so far (Verilator's
    /// `coverage.dat` format, for `verilator_coverage`). Only tops built
    /// with `--coverage-*` flags (`ivisnav_top_cov`) have points; for the
    /// others the file holds just the format line.
    pub fn write_coverage(&mut self, path: &Path) -> Result<(), SimError> {
        self.inner
            .pin_mut()
            .write_coverage(&path.to_string_lossy())
            .map_err(|e| SimError::Coverage {
                path: path.to_path_buf(),
                msg: e.what().to_string(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wave_names_are_numbered() {
        assert_eq!(
            numbered(Path::new("/t/w.fst"), 0),
            PathBuf::from("/t/w.fst")
        );
        assert_eq!(
            numbered(Path::new("/t/w.fst"), 2),
            PathBuf::from("/t/w.2.fst")
        );
        assert_eq!(numbered(Path::new("w"), 1), PathBuf::from("w.1"));
    }

    #[test]
    fn unknown_top_and_port_are_errors() {
        assert!(matches!(Model::new("nope"), Err(SimError::UnknownTop(..))));
        let m = Model::new("fp_units_tb").expect("fp_units_tb is built");
        assert!(matches!(m.port("nope"), Err(SimError::NoSuchPort { .. })));
        assert!(matches!(
            m.input("add_result"),
            Err(SimError::NotAnInput { .. })
        ));
        assert_eq!(m.port("fix").map(|p| p.bits()).ok(), Some(64));
    }
}
