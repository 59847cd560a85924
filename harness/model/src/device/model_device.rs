//! A software iVisNav core behind the [`RegisterBus`] trait.
//!
//! [`ModelDevice`] answers the register map of `docs/registers.md` and
//! computes with the bit-true [`crate::core_model`], so the driver (and the
//! `ivisnav` command with `--backend model`) runs without Verilator. A START
//! completes at once: the next STATUS read sees DONE, and CYCLES holds what
//! the RTL would have counted ([`crate::core_model::latency`]).
//!
//! Errors follow the RTL: holes are DECERR, writes to read-only registers
//! and to W's lower triangle are SLVERR.

use crate::bus::RegisterBus;
use crate::core_model::{self, CoreInput, CoreOutput, CoreParams};
use crate::fpe;
use crate::regs::{self, ctrl, decode, status, Access, Config0, Config1, Reg, State};

/// A bus error of the model device.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DeviceError {
    /// No register at this address.
    #[error("DECERR at {0:#05x}: no register there")]
    Decode(u32),
    /// The register refuses the write.
    #[error("SLVERR at {0:#05x}: read-only register")]
    ReadOnly(u32),
}

/// The software core.
#[derive(Debug, Clone)]
pub struct ModelDevice {
    params: CoreParams,
    input: CoreInput,
    out: CoreOutput,
    state: State,
    cycles: u32,
    irq_en: bool,
    inv_len: usize,
}

impl ModelDevice {
    /// A device built like `ivisnav_top` with these parameters.
    pub fn new(params: CoreParams) -> ModelDevice {
        let inv_len = fpe::programs().map(|p| p[0].len()).unwrap_or(0);
        let n = params.n;
        ModelDevice {
            params,
            input: CoreInput {
                h: vec![[0; 6]; n],
                w: vec![vec![0; n]; n],
                y: vec![0; n],
            },
            out: CoreOutput {
                x: [0; 6],
                p: [0; 21],
                flags: Default::default(),
                passes: 0,
            },
            state: State::Idle,
            cycles: 0,
            irq_en: false,
            inv_len,
        }
    }

    fn status(&self) -> u32 {
        self.state as u32 | status::run_bits(&self.out.flags)
    }

    /// The interrupt line: DONE and IRQ_EN.
    pub fn irq(&self) -> bool {
        self.irq_en && self.state == State::Done
    }
}

impl RegisterBus for ModelDevice {
    type Error = DeviceError;

    fn read32(&mut self, addr: u32) -> Result<u32, DeviceError> {
        let p = &self.params;
        let reg = decode(addr, p.n).ok_or(DeviceError::Decode(addr))?;
        Ok(match reg {
            Reg::Id => regs::ID_VALUE,
            Reg::Config0 => Config0 {
                n: p.n as u8,
                iters: p.iters as u8,
                in_frac: 31,
                x_frac: p.x_fmt().frac as u8,
            }
            .to_word(),
            Reg::Config1 => Config1 {
                g_frac: p.g_fmt().frac as u8,
                a_frac: p.a_fmt().frac as u8,
                res_frac: p.r_fmt().frac as u8,
                iters_max: p.max_iters.min(255) as u8,
            }
            .to_word(),
            Reg::Config2 => {
                core_model::nominal_latency(p, self.inv_len) as u32 + core_model::START_TO_PULSE
            }
            Reg::Ctrl => {
                if self.irq_en {
                    ctrl::IRQ_EN
                } else {
                    0
                }
            }
            Reg::Status => self.status(),
            Reg::Cycles => self.cycles,
            Reg::Passes => self.out.passes as u32,
            Reg::H { i, j } => self.input.h[i][j] as u32,
            Reg::W { i, j } => {
                let (a, b) = if i <= j { (i, j) } else { (j, i) };
                self.input.w[a][b] as u32
            }
            Reg::Y { i } => self.input.y[i] as u32,
            Reg::X { j } => self.out.x[j],
            Reg::P { k } => self.out.p[k],
        })
    }

    fn write32(&mut self, addr: u32, value: u32) -> Result<(), DeviceError> {
        let reg = decode(addr, self.params.n).ok_or(DeviceError::Decode(addr))?;
        if reg.access() != Access::ReadWrite {
            return Err(DeviceError::ReadOnly(addr));
        }
        match reg {
            Reg::Ctrl => {
                self.irq_en = value & ctrl::IRQ_EN != 0;
                if value & ctrl::SOFT_RESET != 0 {
                    let irq_en = self.irq_en;
                    *self = ModelDevice::new(self.params);
                    self.irq_en = irq_en;
                    return Ok(());
                }
                if value & ctrl::START != 0 {
                    self.out = core_model::run(&self.params, &self.input);
                    self.cycles =
                        core_model::latency(&self.params, &self.input, &self.out, self.inv_len)
                            as u32
                            + core_model::START_TO_PULSE;
                    self.state = State::Done;
                } else if value & ctrl::CLEAR != 0 && self.state == State::Done {
                    self.state = State::Idle;
                }
            }
            Reg::H { i, j } => self.input.h[i][j] = value as i32,
            Reg::W { i, j } => self.input.w[i][j] = value as i32,
            Reg::Y { i } => self.input.y[i] = value as i32,
            _ => return Err(DeviceError::ReadOnly(addr)),
        }
        if reg.is_input() {
            self.state = State::SendData;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::driver::{DriverError, Estimator};

    #[test]
    fn holes_and_read_only_registers_are_errors() {
        let mut d = ModelDevice::new(CoreParams::default());
        assert_eq!(d.read32(0x020), Err(DeviceError::Decode(0x020)));
        assert_eq!(d.write32(regs::ID, 1), Err(DeviceError::ReadOnly(regs::ID)));
        let lower = regs::w_addr(3, 1);
        assert_eq!(d.write32(lower, 1), Err(DeviceError::ReadOnly(lower)));
        d.write32(regs::w_addr(1, 3), 77).expect("upper W");
        assert_eq!(d.read32(lower), Ok(77));
        assert_eq!(
            d.read32(regs::h_addr(6, 0)),
            Err(DeviceError::Decode(regs::h_addr(6, 0)))
        );
    }

    #[test]
    fn start_with_no_data_breaks_down() {
        let mut e = Estimator::new(ModelDevice::new(CoreParams::default())).expect("driver");
        let zero = CoreInput {
            h: vec![[0; 6]; 6],
            w: vec![vec![0; 6]; 6],
            y: vec![0; 6],
        };
        let raw = e.run_image(&zero).expect("run");
        // A = 0: the first pivot is not positive, binary32 breaks down
        // (UNCERT without CERT), and float64 finds the problem singular
        assert!(raw.out.flags.breakdown(), "{:?}", raw.out.flags);
        assert_eq!(raw.out.x, [0; 6]);
        let p = crate::sensor::Problem::from_rows(&[[0.0; 6]; 6], &[0.0; 6], &[1.0; 6])
            .expect("problem");
        assert!(matches!(
            e.estimate_problem(&p),
            Err(DriverError::Singular { .. })
        ));
    }

    /// A device that completes at START never shows INPUTS_FREE: the
    /// batch takes the path that reads each run's results in DONE before
    /// the next image is written, and every run is the one-at-a-time run
    /// of its image, in order.
    #[test]
    fn run_images_on_a_device_that_completes_at_start() {
        use crate::cases::{self, CaseFamily};
        let images: Vec<CoreInput> = (0..24)
            .filter_map(|i| {
                let family = CaseFamily::from_index((i % 6) as u8)?;
                let g = cases::generate(cases::case_seed(0x5EED, i), family, 6);
                crate::quantize::quantize(&g.problem, 6)
                    .ok()
                    .map(|s| s.input)
            })
            .collect();
        assert!(images.len() > 12, "too few images: {}", images.len());
        let mut e = Estimator::new(ModelDevice::new(CoreParams::default())).expect("driver");
        let runs = e.run_images(&images).expect("run_images");
        assert_eq!(runs.len(), images.len());
        let mut single = Estimator::new(ModelDevice::new(CoreParams::default())).expect("driver");
        for (k, img) in images.iter().enumerate() {
            assert_eq!(runs[k], single.run_image(img).expect("run"), "image {k}");
        }
        let c = e.batch_counts();
        assert_eq!(
            (c.hidden, c.in_done, c.repeated),
            (0, images.len() as u64, 0)
        );
        assert!(e.run_images(&[]).expect("no images").is_empty());
    }
}
