//! The problem: the iVisNav measurement model and the double-precision
//! weighted least-squares reference.

pub mod reference;
pub mod sensor;
