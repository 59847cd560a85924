//! Data sets: the documented CSV formats and the bench-top data set's
//! generator.

pub mod benchtop;
pub mod csvio;
