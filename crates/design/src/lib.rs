//! # hexadob-design: offline synthesis and analysis
//!
//! Work in progress: the Riccati/LQR solver and the robustness analysis land here.
#![forbid(unsafe_code)]
#![deny(missing_docs)]
