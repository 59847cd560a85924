//! The ARM-side driver (the paper's PS software), generic over the bus.
//!
//! [`Estimator`] owns a [`RegisterBus`] and runs one estimate at a time:
//! build H from the beacons and W from the sigmas (or a full Sigma,
//! inverted in f64), scale by powers of two and quantize to Q1.31
//! ([`crate::quantize`]), write the registers, start, wait for DONE, read x,
//! P, the flags and the cycle count, undo the scaling and turn the flags into
//! typed errors or warnings. The same code drives the Verilated RTL (through
//! the AXI4-Lite master of `ivisnav-sim`) and real hardware.
//!
//! # Refinement on the core
//! A core answer is checked against the original problem in float64
//! ([`error_in_sigmas`]: a bound, in standard deviations, on its distance
//! from the least-squares solution) and refined on the core, the residual
//! written as y, while that is above [`INPUT_SIGMA_TOL`]
//! (docs/numerics.md, "Refinement on the core").
//!
//! # The processor-side fallback
//! When the core raises a run flag (SINGULAR, ILL_COND, OVERFLOW or
//! UNCERT), the problem may still have full rank in float64's sense (the
//! core's SINGULAR proves cond_2 >= 2^33 of the register image, float64
//! solves to 1e14): the core flags what binary32 cannot factor or refine,
//! or what its fixed-point x format cannot hold
//! (docs/numerics.md, "Edge cases"). [`Estimator::estimate_problem`] then solves
//! the same, unquantized problem in float64 on the processor side
//! ([`crate::reference::solve`]: Cholesky of H^T W H cross-checked against
//! QR of the whitened H) and says so, [`Estimate::solver`] =
//! [`Solver::Ps`], as LAPACK's DSPOSV falls back to a double factorization
//! when single-precision refinement does not converge. Only a problem that
//! float64 also finds rank deficient (condition number, raw or Jacobi-
//! equilibrated, above [`crate::reference::MAX_COND`] = 1e14) comes back
//! [`DriverError::Singular`]. [`Estimator::ps_fallback`] turns this off.

use nalgebra::{Matrix6, Vector6};

use crate::bus::RegisterBus;
use crate::core_model::{CoreInput, CoreOutput, CoreParams};
use crate::quantize::{self, QuantizeError, Scaled};
use crate::reference;
use crate::regs::{self, ctrl, status, Config0, Config1, State};
use crate::sensor::{Measurements, ModelError, Problem};

use super::precision::{covariance_bound, refine_covariance};
pub use super::precision::{covariance_residual, error_in_sigmas};

/// Driver errors; `E` is the bus's error type.
#[derive(Debug, thiserror::Error)]
pub enum DriverError<E: std::error::Error> {
    /// A bus transaction failed.
    #[error("register bus: {0}")]
    Bus(E),
    /// The ID register does not identify an iVisNav core.
    #[error("ID register reads {0:#010x}, expected {want:#010x}", want = regs::ID_VALUE)]
    BadId(u32),
    /// The core's configuration is not one this driver can drive.
    #[error("unsupported core configuration: {0}")]
    Config(String),
    /// The measurements are invalid.
    #[error("invalid measurements: {0}")]
    Measurements(#[from] ModelError),
    /// The problem cannot be put into the core's registers.
    #[error("cannot quantize: {0}")]
    Quantize(#[from] QuantizeError),
    /// The normal matrix is numerically rank deficient: proved by the
    /// core's rank proof (SINGULAR), or found by float64 on the processor
    /// side (the fallback).
    #[error("the normal matrix is numerically rank deficient (the core's SINGULAR: lambda_min <= 2^-33 of a diagonal entry, proved; or float64's condition number above 1e14) after {cycles} cycles")]
    Singular {
        /// START to DONE cycles.
        cycles: u32,
    },
    /// UNCERT without CERT, with the fallback off: binary32's factorization
    /// broke down (a pivot or `q_j` not positive, or P not finite), which
    /// says nothing of the rank; the core has no estimate.
    #[error("the core reports UNCERT without CERT (binary32's factorization broke down; no estimate, rank not decided) after {cycles} cycles")]
    Breakdown {
        /// START to DONE cycles.
        cycles: u32,
    },
    /// x or a correction saturated the core's fixed-point x format.
    #[error(
        "the core reports OVERFLOW (the estimate does not fit the x format) after {cycles} cycles"
    )]
    Overflow {
        /// START to DONE cycles.
        cycles: u32,
    },
    /// A [`RegisterBus::read_many`] returned another number of words than
    /// it was asked for (a defect of the bus implementation).
    #[error("the register bus returned {got} words for {want} reads")]
    ShortRead {
        /// Reads asked for.
        want: usize,
        /// Words returned.
        got: usize,
    },
    /// DONE did not arrive.
    #[error("no DONE after {polls} STATUS polls (state {state:?})")]
    Timeout {
        /// Polls made.
        polls: u32,
        /// Last state seen.
        state: State,
    },
}

/// A warning attached to a successful estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Warning {
    /// A refinement step failed to contract and was not applied: the
    /// estimate is the last accepted one, with roughly cond * 2^-24 accuracy.
    IllConditioned,
    /// UNCERT: the certificate failed and the rank proof did not show rank
    /// deficiency; the estimate is the core's best, held to no bound
    /// (only with the fallback off; with it on, such a problem is solved
    /// on the processor side).
    Uncertified,
    /// x may be more than [`INPUT_SIGMA_TOL`] standard deviations from the
    /// least-squares solution ([`error_in_sigmas`]) after
    /// [`MAX_CORE_RUNS`] core runs (only with the fallback off; with it on,
    /// such a problem is solved on the processor side).
    Precision {
        /// [`error_in_sigmas`] after the last run.
        sigmas: f64,
    },
}

/// The precision the driver asks of a core estimate, in standard deviations
/// of x: while [`error_in_sigmas`] is above this, the driver refines on the
/// core (see [`Estimator::estimate_problem`]). A tenth of the 1e-3 sigma
/// the end-to-end check allows (harness/model/tests/fallback_range.rs).
pub const INPUT_SIGMA_TOL: f64 = 1e-4;

/// Core runs per estimate at most: the first, and refinement runs on the
/// residual.
pub const MAX_CORE_RUNS: usize = 4;

/// Who computed an [`Estimate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// The core (the RTL, or its bit-true model).
    Core,
    /// The processor side, in float64, after the core raised a run flag
    /// (see the module's "processor-side fallback").
    Ps,
}

impl Solver {
    /// The name in the `solver` column of `ivisnav solve`: `core` or `ps`.
    pub fn name(self) -> &'static str {
        match self {
            Solver::Core => "core",
            Solver::Ps => "ps",
        }
    }
}

/// The raw result of one run: the register image read back.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RawRun {
    /// x, P, flags and passes as the core left them.
    pub out: CoreOutput,
    /// The CYCLES register: START accepted to DONE.
    pub cycles: u32,
}

/// How [`Estimator::run_images`] read the runs it made (counted over the
/// estimator's life): the three paths of its documentation.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct BatchCounts {
    /// Runs whose results were read during the next run (the fast path).
    pub hidden: u64,
    /// Runs whose results were read in DONE, before the next START.
    pub in_done: u64,
    /// Runs made again alone, their results replaced during the reads.
    pub repeated: u64,
}

/// A rate estimate.
#[derive(Debug, Clone, PartialEq)]
pub struct Estimate {
    /// (v_x, v_y, v_z, w_x, w_y, w_z), m/s and rad/s.
    pub x: Vector6<f64>,
    /// Covariance of x, P = (H^T W H)^-1.
    pub p: Matrix6<f64>,
    /// Square roots of P's diagonal.
    pub sigma: Vector6<f64>,
    /// Bound on P's error: `|P - A^-1|_2 <= p_bound |P|_2`, A = H^T W H
    /// formed in f64 (docs/numerics.md, "The covariance"); infinite when
    /// there is none (the core's P not contractive against A, or a run
    /// without the driver's check: `estimate_scaled`, or a flag with the
    /// fallback off).
    pub p_bound: f64,
    /// START to DONE cycles.
    pub cycles: u32,
    /// Solve passes applied (1 + refinement steps) in the first core run.
    pub passes: usize,
    /// Core runs: 1, or more when the driver refined on the residual
    /// (`cycles` is then their sum).
    pub core_runs: usize,
    /// Warnings (empty for a clean run, and for a [`Solver::Ps`] one).
    pub warnings: Vec<Warning>,
    /// Who computed x and P: the core, or the float64 fallback (then
    /// `raw.out.flags` says which flag the core raised).
    pub solver: Solver,
    /// The register image the core produced.
    pub raw: RawRun,
}

/// The covariance bound (`Estimate::p_bound`) above which the driver
/// takes float64's Cholesky inverse instead of the core's refined P, when
/// that one's bound is smaller (docs/numerics.md, "The covariance").
pub const P_BOUND_TOL: f64 = 1e-6;

/// Drives one iVisNav core.
pub struct Estimator<B: RegisterBus> {
    bus: B,
    params: CoreParams,
    /// Nominal latency read from CONFIG2.
    pub nominal_cycles: u32,
    /// STATUS polls before giving up.
    pub max_polls: u32,
    /// Solve in float64 when the core raises a run flag, or when refinement
    /// does not reach `sigma_tol` (on by default; see the module's
    /// "processor-side fallback").
    pub ps_fallback: bool,
    /// The precision asked of a core estimate, in standard deviations
    /// ([`INPUT_SIGMA_TOL`] by default): the driver refines on the core
    /// while its a-posteriori bound is above it. `f64::INFINITY` takes the
    /// core's first answer as it is.
    pub sigma_tol: f64,
    batch: BatchCounts,
}

impl<B: RegisterBus> Estimator<B> {
    /// Identifies the core and reads its configuration.
    pub fn new(mut bus: B) -> Result<Self, DriverError<B::Error>> {
        let id = bus.read32(regs::ID).map_err(DriverError::Bus)?;
        if id != regs::ID_VALUE {
            return Err(DriverError::BadId(id));
        }
        let c0 = Config0::from_word(bus.read32(regs::CONFIG0).map_err(DriverError::Bus)?);
        let n = usize::from(c0.n);
        if !(regs::N_MIN..=regs::NMAX).contains(&n) {
            return Err(DriverError::Config(format!("N = {n} is outside 6..=16")));
        }
        if c0.in_frac != 31 {
            return Err(DriverError::Config(format!(
                "input format Q.{} (this driver writes Q1.31)",
                c0.in_frac
            )));
        }
        if !(1..=47).contains(&c0.x_frac) {
            return Err(DriverError::Config(format!("x fraction {}", c0.x_frac)));
        }
        let c1 = Config1::from_word(bus.read32(regs::CONFIG1).map_err(DriverError::Bus)?);
        if c0.iters == 0 || c1.iters_max < c0.iters {
            return Err(DriverError::Config(format!(
                "passes: ITERS = {} and ITERS_MAX = {} (need 1 <= ITERS <= ITERS_MAX)",
                c0.iters, c1.iters_max
            )));
        }
        let params = CoreParams {
            n,
            iters: usize::from(c0.iters),
            max_iters: usize::from(c1.iters_max),
            x_int: 47 - u32::from(c0.x_frac),
        };
        let nominal_cycles = bus.read32(regs::CONFIG2).map_err(DriverError::Bus)?;
        Ok(Estimator {
            bus,
            params,
            nominal_cycles,
            max_polls: 100_000,
            ps_fallback: true,
            sigma_tol: INPUT_SIGMA_TOL,
            batch: BatchCounts::default(),
        })
    }

    /// The core's build parameters, as read back.
    pub fn params(&self) -> CoreParams {
        self.params
    }

    /// How the runs of [`Self::run_images`] were read so far.
    pub fn batch_counts(&self) -> BatchCounts {
        self.batch
    }

    /// The bus, for direct register access.
    pub fn bus(&mut self) -> &mut B {
        &mut self.bus
    }

    /// Gives the bus back.
    pub fn into_bus(self) -> B {
        self.bus
    }

    /// Writes a register image: H (N x 6), W's upper triangle, y, in that
    /// order, as one [`RegisterBus::write_many`] (overlapped on a bus that
    /// can).
    pub fn write_image(&mut self, inp: &CoreInput) -> Result<(), DriverError<B::Error>> {
        let n = self.params.n;
        let mut items = Vec::with_capacity(6 * n + n * (n + 1) / 2 + n);
        for (i, row) in inp.h.iter().enumerate().take(n) {
            for (j, v) in row.iter().enumerate() {
                items.push((regs::h_addr(i, j), *v as u32));
            }
        }
        for i in 0..n {
            for j in i..n {
                items.push((regs::w_addr(i, j), inp.w[i][j] as u32));
            }
        }
        for (i, v) in inp.y.iter().enumerate().take(n) {
            items.push((regs::y_addr(i), *v as u32));
        }
        self.bus.write_many(&items).map_err(DriverError::Bus)
    }

    /// Starts a run and polls STATUS until DONE; reads the results back.
    pub fn start_and_wait(&mut self) -> Result<RawRun, DriverError<B::Error>> {
        self.start()?;
        self.wait_and_read()
    }

    /// Polls STATUS until DONE and reads the results back, for a run that
    /// was started on the bus directly.
    pub fn wait_and_read(&mut self) -> Result<RawRun, DriverError<B::Error>> {
        let st = self.poll_done()?;
        self.read_run(st)
    }

    /// Writes CTRL = START (interrupt off).
    fn start(&mut self) -> Result<(), DriverError<B::Error>> {
        self.bus
            .write32(regs::CTRL, ctrl::START)
            .map_err(DriverError::Bus)
    }

    /// Reads STATUS.
    fn status(&mut self) -> Result<u32, DriverError<B::Error>> {
        self.bus.read32(regs::STATUS).map_err(DriverError::Bus)
    }

    /// Polls STATUS until `done(status)` holds, at most
    /// [`Self::max_polls`] reads; returns the STATUS that ended it.
    fn poll(&mut self, done: impl Fn(u32) -> bool) -> Result<u32, DriverError<B::Error>> {
        let mut polls = 0;
        loop {
            let st = self.status()?;
            polls += 1;
            if done(st) {
                return Ok(st);
            }
            if polls >= self.max_polls {
                return Err(DriverError::Timeout {
                    polls,
                    state: State::from_status(st),
                });
            }
        }
    }

    /// Polls STATUS until DONE.
    fn poll_done(&mut self) -> Result<u32, DriverError<B::Error>> {
        self.poll(|st| State::from_status(st) == State::Done)
    }

    /// The result words of the last run as one [`RegisterBus::read_many`]:
    /// x, P, CYCLES, PASSES.
    fn read_results(&mut self) -> Result<Vec<u32>, DriverError<B::Error>> {
        let addrs: Vec<u32> = (0..6)
            .map(regs::x_addr)
            .chain((0..21).map(regs::p_addr))
            .chain([regs::CYCLES, regs::PASSES])
            .collect();
        let words = self.bus.read_many(&addrs).map_err(DriverError::Bus)?;
        if words.len() != addrs.len() {
            return Err(DriverError::ShortRead {
                want: addrs.len(),
                got: words.len(),
            });
        }
        Ok(words)
    }

    /// Reads the results of the run whose DONE STATUS is `st`.
    fn read_run(&mut self, st: u32) -> Result<RawRun, DriverError<B::Error>> {
        let words = self.read_results()?;
        Ok(raw_run(st, &words))
    }

    /// Runs register images back to back, in order, and returns their runs
    /// (bit for bit what [`Self::run_image`] gives one at a time). The bus
    /// traffic is hidden behind the runs (docs/registers.md, "Runs back to
    /// back"):
    /// 1. After START k, run k's predecessor's results are read (they stay
    ///    until run k's DONE), then STATUS: while it still reads COMPUTE,
    ///    every read came before that DONE, so they are run k - 1's.
    /// 2. STATUS is polled until INPUTS_FREE and image k + 1 is written (its
    ///    writes are stored for the next run).
    /// 3. STATUS is polled until DONE (its flags are run k's; SEND_DATA
    ///    when run k ended during the writes, which keeps them too), and
    ///    START k + 1 is written at once.
    ///
    /// So a run after the first costs its CYCLES, the DONE poll and the
    /// START write. Two cases leave the hidden path, and neither loses a
    /// run:
    /// - run k ends before INPUTS_FREE is seen (a slow bus, or a device
    ///   that completes at START, such as [`crate::model_device`]): its
    ///   results are read in DONE before image k + 1 is written;
    /// - run k ends during step 1's reads (a slow bus): its DONE replaced
    ///   run k - 1's results, so run k's are read, image k - 1 is run again
    ///   alone, and the batch goes on from image k + 1 with the results
    ///   read before each START.
    pub fn run_images(
        &mut self,
        images: &[CoreInput],
    ) -> Result<Vec<RawRun>, DriverError<B::Error>> {
        let mut runs = Vec::with_capacity(images.len());
        let mut hide = true;
        let mut k = 0;
        'chain: while k < images.len() {
            self.write_image(&images[k])?;
            self.start()?;
            // the DONE STATUS of run k - 1, whose results are still unread
            let mut unread: Option<u32> = None;
            loop {
                // run k has been started
                if let Some(st_prev) = unread.take() {
                    let words = self.read_results()?;
                    let st = self.status()?;
                    if State::from_status(st) != State::Done {
                        runs.push(raw_run(st_prev, &words));
                        self.batch.hidden += 1;
                    } else {
                        // run k ended during the reads
                        hide = false;
                        self.batch.repeated += 1;
                        self.batch.in_done += 1;
                        let run_k = self.read_run(st)?;
                        runs.push(self.run_image(&images[k - 1])?);
                        runs.push(run_k);
                        k += 1;
                        continue 'chain;
                    }
                }
                let Some(next) = images.get(k + 1) else {
                    runs.push(self.wait_and_read()?);
                    self.batch.in_done += 1;
                    return Ok(runs);
                };
                let st = self.poll(|st| {
                    st & status::INPUTS_FREE != 0 || State::from_status(st) == State::Done
                })?;
                if State::from_status(st) == State::Done {
                    // run k ended before INPUTS_FREE was seen
                    runs.push(self.read_run(st)?);
                    self.batch.in_done += 1;
                    self.write_image(next)?;
                    self.start()?;
                    k += 1;
                    continue;
                }
                self.write_image(next)?;
                // DONE, or SEND_DATA when run k ended during the writes (the
                // later ones took DONE to SEND_DATA): either way its results
                // and flags stay until the next START
                let st = self
                    .poll(|st| matches!(State::from_status(st), State::Done | State::SendData))?;
                if hide {
                    self.start()?;
                    unread = Some(st);
                } else {
                    runs.push(self.read_run(st)?);
                    self.batch.in_done += 1;
                    self.start()?;
                }
                k += 1;
            }
        }
        Ok(runs)
    }

    /// Runs one register image (write, start, wait, read).
    pub fn run_image(&mut self, inp: &CoreInput) -> Result<RawRun, DriverError<B::Error>> {
        self.write_image(inp)?;
        self.start_and_wait()
    }

    /// Estimates the rates of one least-squares problem on the core, to
    /// [`Self::sigma_tol`] standard deviations of the float64 solution:
    /// while [`error_in_sigmas`] (in register coordinates) is above it, the
    /// residual is solved on the core and added, in at most
    /// [`MAX_CORE_RUNS`] runs. When the core raises a run flag (SINGULAR,
    /// ILL_COND, OVERFLOW, UNCERT), or the runs fall short, and
    /// [`Self::ps_fallback`] is on, the problem is solved in float64 on the
    /// processor side ([`Solver::Ps`]). Fails with
    /// [`DriverError::Singular`] only when float64 finds the problem rank
    /// deficient too (or cannot solve it to its own rounding bound).
    pub fn estimate_problem(&mut self, p: &Problem) -> Result<Estimate, DriverError<B::Error>> {
        let s = quantize::quantize(p, self.params.n)?;
        let raw = self.run_image(&s.input)?;
        if raw.out.flags.any() {
            return if self.ps_fallback {
                Self::on_ps(p, raw, 1)
            } else {
                Self::from_core(&s, raw)
            };
        }
        let mut est = Self::from_core(&s, raw)?;
        // refinement on the core (DSPOSV's, with the core as the low
        // precision solver), in register coordinates (every magnitude below
        // 1, so no f64 overflow whatever the problem's units): the residual
        // of the scaled problem in f64, its Q1.31 rounding at an exponent of
        // its own written as y (H and W stay), solved on the core, added to
        // x; each step scales every rounding down to the residual's size
        let e = &s.exact;
        let p_core = Matrix6::from_fn(|i, j| {
            f64::from(f32::from_bits(est.raw.out.p[crate::tri::tri_index(i, j)]))
        });
        // P refined on the processor side (Newton-Schulz against A in f64),
        // with its a-posteriori bound; x's test below uses it
        let (p_reg, rho) = refine_covariance(e, &p_core);
        est.p = Matrix6::from_fn(|i, j| {
            quantize::scale2(p_reg[(i, j)], s.w_exp + s.col_exp[i] + s.col_exp[j])
        });
        est.sigma = est.p.diagonal().map(f64::sqrt);
        // the bound is the SI matrix's: rho of register coordinates does
        // not carry over (I - A P is D^-1 (I - A' P') D)
        est.p_bound = covariance_bound(p, &est.p);
        // a bound still above P_BOUND_TOL (the refinement converges in
        // register coordinates, but I - A P in the problem's own units is
        // D^-1 (I - A' P') D, which a wide spread of column scales
        // amplifies): float64's Cholesky inverse when its bound is smaller
        if est.p_bound > P_BOUND_TOL {
            if let Ok(r) = reference::solve(p) {
                let b = covariance_bound(p, &r.p);
                if b < est.p_bound {
                    est.p = r.p;
                    est.p_bound = b;
                    est.sigma = est.p.diagonal().map(f64::sqrt);
                }
            }
        }
        let mut x_reg = Vector6::from_fn(|j, _| f64::from(f32::from_bits(est.raw.out.x[j])));
        // the covariance of x' is P' 2^(w + 2u) (docs/numerics.md,
        // "Refinement"): error_in_sigmas with P', then that factor's root
        let sigma_scale = |v: f64| {
            let k = s.w_exp + 2 * s.y_exp;
            let half = quantize::scale2(v, -k.div_euclid(2));
            if k.rem_euclid(2) == 1 {
                half * std::f64::consts::FRAC_1_SQRT_2
            } else {
                half
            }
        };
        // with a P that is not contractive against A there is no bound: the
        // estimate goes to the fallback (NaN is not precise)
        let mut bound = if rho < 1.0 {
            sigma_scale(error_in_sigmas(e, &x_reg, &p_reg))
        } else {
            f64::NAN
        };
        // NaN is not precise
        let tol = self.sigma_tol;
        let precise = |b: f64| b <= tol;
        while !precise(bound) && rho < 1.0 && est.core_runs < MAX_CORE_RUNS {
            let r = &e.y - &e.h * nalgebra::DVector::from_column_slice(x_reg.as_slice());
            let rmax = r.iter().map(|v| v.abs()).fold(0.0, f64::max);
            if r.iter().any(|v| !v.is_finite()) || rmax <= 0.0 {
                break;
            }
            let u2 = quantize::unit_exponent(rmax);
            let input = CoreInput {
                y: r.iter()
                    .map(|v| quantize::q31(quantize::scale2(*v, u2)))
                    .collect(),
                ..s.input.clone()
            };
            let raw = self.run_image(&input)?;
            est.core_runs += 1;
            est.cycles = est.cycles.saturating_add(raw.cycles);
            // SINGULAR, a breakdown and OVERFLOW leave no correction; an ILL_COND run's
            // x is the core's best correction, outside its own bound. Either
            // way a step is kept only when it lowers the bound (the test is
            // the driver's own, so no flag decides it)
            let f = raw.out.flags;
            if f.no_answer() || f.overflow {
                break;
            }
            let mut x_next = x_reg;
            for j in 0..6 {
                x_next[j] += quantize::scale2(f64::from(f32::from_bits(raw.out.x[j])), -u2);
            }
            let b_next = sigma_scale(error_in_sigmas(e, &x_next, &p_reg));
            // (NaN, a P that is not positive definite, is no improvement)
            if b_next.partial_cmp(&bound) != Some(std::cmp::Ordering::Less) {
                break;
            }
            x_reg = x_next;
            bound = b_next;
        }
        for j in 0..6 {
            est.x[j] = quantize::scale2(x_reg[j], s.col_exp[j] - s.y_exp);
        }
        if !precise(bound) {
            if self.ps_fallback {
                let mut e = Self::on_ps(p, est.raw, est.core_runs)?;
                e.cycles = est.cycles;
                return Ok(e);
            }
            est.warnings.push(Warning::Precision { sigmas: bound });
        }
        Ok(est)
    }

    /// The float64 solution of `p` after the core's run `raw` (the
    /// fallback), or `Singular` when float64 finds `p` rank deficient.
    fn on_ps(
        p: &Problem,
        raw: RawRun,
        core_runs: usize,
    ) -> Result<Estimate, DriverError<B::Error>> {
        match reference::solve(p) {
            Ok(r) => Ok(Estimate {
                x: r.x,
                sigma: r.sigma(),
                p_bound: covariance_bound(p, &r.p),
                p: r.p,
                cycles: raw.cycles,
                passes: raw.out.passes,
                core_runs,
                warnings: Vec::new(),
                solver: Solver::Ps,
                raw,
            }),
            Err(_) => Err(DriverError::Singular { cycles: raw.cycles }),
        }
    }

    /// Estimates the rates of an already scaled and quantized problem, on
    /// the core alone (no fallback: the unquantized problem is not known
    /// here).
    pub fn estimate_scaled(&mut self, s: &Scaled) -> Result<Estimate, DriverError<B::Error>> {
        let raw = self.run_image(&s.input)?;
        Self::from_core(s, raw)
    }

    /// [`Self::estimate_scaled`] of every problem of `ss`, run back to back
    /// ([`Self::run_images`]: each image written while the run before it
    /// computes). The outer error is the bus's (no estimate then); the inner
    /// ones are each run's flags, as [`Self::estimate_scaled`] gives them.
    #[allow(clippy::type_complexity)]
    pub fn estimate_scaled_many(
        &mut self,
        ss: &[Scaled],
    ) -> Result<Vec<Result<Estimate, DriverError<B::Error>>>, DriverError<B::Error>> {
        let images: Vec<CoreInput> = ss.iter().map(|s| s.input.clone()).collect();
        let runs = self.run_images(&images)?;
        Ok(ss
            .iter()
            .zip(runs)
            .map(|(s, raw)| Self::from_core(s, raw))
            .collect())
    }

    /// The core's answer: its flags as errors or warnings, x and P unscaled.
    fn from_core(s: &Scaled, raw: RawRun) -> Result<Estimate, DriverError<B::Error>> {
        if raw.out.flags.singular {
            return Err(DriverError::Singular { cycles: raw.cycles });
        }
        if raw.out.flags.breakdown() {
            return Err(DriverError::Breakdown { cycles: raw.cycles });
        }
        if raw.out.flags.overflow {
            return Err(DriverError::Overflow { cycles: raw.cycles });
        }
        let (x, pm) = quantize::unscale(s, &raw.out);
        let mut warnings = Vec::new();
        if raw.out.flags.ill_conditioned {
            warnings.push(Warning::IllConditioned);
        }
        if raw.out.flags.uncertified {
            warnings.push(Warning::Uncertified);
        }
        Ok(Estimate {
            x,
            sigma: pm.diagonal().map(f64::sqrt),
            p: pm,
            cycles: raw.cycles,
            passes: raw.out.passes,
            core_runs: 1,
            p_bound: f64::INFINITY,
            warnings,
            solver: Solver::Core,
            raw,
        })
    }

    /// Estimates the rates from sensor-level measurements at modulation
    /// frequency `f0` (Hz).
    pub fn estimate(
        &mut self,
        m: &Measurements,
        f0: f64,
    ) -> Result<Estimate, DriverError<B::Error>> {
        let p = m.to_problem(f0)?;
        self.estimate_problem(&p)
    }
}

/// A run from its DONE STATUS `st` (the flags) and its result words
/// (x, P, CYCLES, PASSES, in the order `read_results` reads them).
fn raw_run(st: u32, words: &[u32]) -> RawRun {
    let mut x = [0u32; 6];
    x.copy_from_slice(&words[..6]);
    let mut p = [0u32; 21];
    p.copy_from_slice(&words[6..27]);
    let flags = status::flags(st);
    RawRun {
        out: CoreOutput {
            x,
            p,
            flags,
            passes: words[28] as usize,
        },
        cycles: words[27],
    }
}
