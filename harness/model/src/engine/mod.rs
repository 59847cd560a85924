//! The binary32 engine: its programs, static schedule and ROM.

pub mod fpe;
