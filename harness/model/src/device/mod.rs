//! The core as a device: its register map, the register bus, the driver's
//! scaling and quantization, the ARM-side driver and its float64
//! precision tests, and the bit-true model behind the bus.

pub mod bus;
pub mod driver;
pub mod model_device;
pub mod precision;
pub mod quantize;
pub mod regs;
