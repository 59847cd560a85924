//! The bit-true model of the whole core (register image in, register image
//! out), in the documented operation order.

pub mod core_model;
