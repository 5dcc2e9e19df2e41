//! # hexadob-design: offline synthesis and analysis
//!
//! The design tools of the robust optimal attitude controller (LQR + disturbance observer)
//! for hexarotors: everything that is computed once, off the vehicle.
//!
//! | module | what | paper |
//! | --- | --- | --- |
//! | [`riccati`] | CARE AᵀS + SA − SBR⁻¹BᵀS + Q = 0 for general dense data: balancing, matrix sign function, Newton–Kleinman with exact line search and compensated residuals | eqs. 21, 23, 24 |
//! | [`care_file`] | the JSON problem file of `hexadob lqr`: A, B, Q, R | eq. 21 |
//! | [`lqr`] | the attitude error model and its LQR, in the paper's input units or in acceleration units | eqs. 16, 19–25 |
//! | [`robustness`] | δ_G of Theorem 9, the L1 norm of (sI − A_H)⁻¹B(I − G(s)), with an error estimate; bandwidth sweeps | eqs. 29, 35 |
//! | [`frequency`] | G(jω) and the disturbance-to-error map Δ → x₁ with and without the observer | eqs. 25, 29, 30 |
//! | [`system`] | state-space realisations of G(s) and of the disturbance loop | eqs. 25, 29 |
//! | [`lyapunov`] | AᵀX + XA = C (Bartels–Stewart) | — |
//! | [`balance`] | symplectic and Parlett–Reinsch balancing | — |
//! | [`linalg`] | eigenvalues and the decompositions behind them, bounded (never an endless QR loop, never a panic on NaN) | — |
//! | [`paper`] | Table 1 and Table 2 | Tables 1, 2 |
//!
//! Errors ([`DesignError`]) are for bad input and impossible problems; every answer carries
//! its diagnostics (residuals, iterations, error estimates).
//!
//! ```
//! use hexadob_design::{lqr, paper, riccati::CareSettings, robustness};
//!
//! // The literal design: Table 1 in SI units with the Table 2 weights.
//! let design = lqr::design_attitude_lqr(
//!     &paper::v_nominal(),
//!     &paper::q_weight(),
//!     &paper::r_weight(),
//!     lqr::InputUnits::RotorSpeedSquared,
//!     &CareSettings::default(),
//! )?;
//! assert!(design.diagnostics.relative_residual < 1e-12);
//! // Its closed-loop poles are slow: near 10⁻³ rad/s.
//! assert!(design.closed_loop_poles.iter().all(|p| p.re < 0.0 && p.norm() < 2e-3));
//! // k₃ = √(q₃/r) exactly for the integral state.
//! assert!((design.k[(2, 8)] - (15.0f64 / 1000.0).sqrt()).abs() < 1e-12);
//!
//! // δ_G of Theorem 9 with the Table 2 observer bandwidths, and with twice those.
//! let a_h = design.closed_loop_matrix();
//! let g = paper::observer_bandwidths();
//! let settings = robustness::L1Settings::default();
//! let d1 = robustness::delta_g(&a_h, &design.b, &g, &settings)?;
//! let d2 = robustness::delta_g(&a_h, &design.b, &(g * 2.0), &settings)?;
//! assert!(d1.converged && d1.error_estimate < 1e-6 * d1.value);
//! assert!(d2.value < d1.value);
//! # Ok::<(), hexadob_design::DesignError>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

pub mod acai;
pub mod balance;
pub mod care_file;
mod care_settings;
mod compensated;
pub mod error;
pub mod frequency;
pub mod linalg;
pub mod lyapunov;
mod newton;
mod range;
pub mod riccati;
pub mod robustness;
mod schur;
mod sign;
mod structure;
pub mod system;
mod validate;

pub use error::DesignError;
pub mod lqr;
pub mod paper;
