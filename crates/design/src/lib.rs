//! # hexadob-design: offline synthesis and analysis
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod balance;
mod compensated;
pub mod error;
mod linalg;
pub mod lyapunov;
pub mod riccati;
pub mod robustness;
mod schur;
mod sign;
mod validate;

pub use error::DesignError;
pub mod lqr;
pub mod paper;
