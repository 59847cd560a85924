//! What the random campaigns draw and check: problem families, core cases
//! and their checks, binary32 operand streams.

pub mod cases;
pub mod fpvec;
pub mod generators;
