//! # hexadob-control: the flight code
//!
//! Robust optimal attitude control of a hexarotor: an LQR law on the 9-state
//! tracking-error model plus a disturbance observer (DOB) that estimates and
//! cancels the *total disturbance* (parametric uncertainty, external
//! disturbance, nonlinear dynamics and coupling). Equation numbers refer to the
//! paper "Robust Optimal Attitude Controller for MIMO Uncertain Hexarotor MAVs:
//! Disturbance Observer-Based".
//!
//! This crate is `#![no_std]`, allocates nothing, never panics in
//! [`AttitudeController::step`], and is generic over `f32` and `f64` (any
//! [`Real`]).
//!
//! ## Symbols (used throughout the crate)
//!
//! | symbol | code | meaning |
//! |---|---|---|
//! | η = (φ, θ, ψ) | `eta_rad` | z-y-x Euler angles (eq. 1): roll, pitch, yaw |
//! | Ω | `omega_b_rad_s` | body angular velocity (eq. 4) |
//! | W(η) | [`attitude::euler_rate_matrix`] | Euler-rate kinematics, η̇ = W(η)·Ω |
//! | r, ṙ, r̈ | `r_rad`, `r_dot_rad_s`, `r_ddot_rad_s2` | attitude reference and derivatives |
//! | x1, x2, x3 | [`ErrorState`] | x1 = η − r, x2 = ẋ1, ẋ3 = x1 (section 3) |
//! | u = (u_φ, u_θ, u_ψ) | `u` | attitude input in rotor-speed-squared units, rad²/s² (eq. 10) |
//! | u_T | `u_t` | collective input Σ ω_i² (eq. 8) |
//! | V^N | `v_nominal` | nominal input gain diag(d·b/J_xx, d·b/J_yy, k/J_zz) (eq. 11) |
//! | K | `k` (3×9) | LQR gain (eq. 23), computed offline by `hexadob-design` |
//! | q1, q2 | [`DisturbanceObserver`] | observer states (eqs. 31, 32) |
//! | g = (g_φ, g_θ, g_ψ) | `g_obs_rad_s` | observer bandwidths (eq. 29) |
//! | λ | | diag(−g²) (eq. 33) |
//! | Δ, Δ̂ | `delta_hat` | total disturbance (eq. 15/26) and its estimate Δ̂ = G(s)Δ = −u_dist (eq. 30) |
//!
//! ## Pieces
//!
//! - [`attitude`]: quaternion → Euler angles with their sines and cosines
//!   ([`attitude::EulerAngles`]), W(η), the pitch-singularity guard
//!   (Assumption 2, Remark 5).
//! - [`state`]: assembly of x = (x1, x2, x3) with a clamped integral.
//! - [`lqr`]: u_LQR = −K·x (eq. 22).
//! - [`observer`]: the disturbance observer (eqs. 28–34) and its compensation
//!   input (eq. 33).
//! - [`integrators`]: the discretisations of Remark 8 (Euler, RK4, AB2).
//! - [`prefilter`]: the reference filter r = p/(τs + 1)² of eq. 47, stepped
//!   exactly.
//! - [`mixer`]: airframe geometry → effectiveness matrix (eqs. 8–10),
//!   minimum-norm allocation with thrust-first desaturation.
//! - [`fault_detection`]: rotor-loss detection and isolation from Δ̂ (a
//!   lost rotor's torque along its effectiveness column).
//! - [`allocation`]: the choice of allocation method; [`desaturation`]
//!   (PX4's sequential desaturation) and [`wls`] (active-set weighted least
//!   squares) are the alternatives to the mixer's pseudo-inverse.
//! - [`pid`]: a per-axis PID on the same error signals, the classic baseline.
//! - [`envelope`]: the input envelope (design rate, accepted ranges of h,
//!   angles and rates) outside which a sample changes no state.
//! - [`bounds`]: the worst-case magnitudes inside the envelope, and the
//!   settings refused because they would overflow in use.
//! - [`controller`]: [`AttitudeController`], which owns all of the above and
//!   runs one fixed-rate step.
//! - [`interface`]: the [`FlightController`] trait every controller offers a
//!   simulator: sensors and reference in, u of eq. 10 out, flags.
//! - [`rivals`]: PX4's cascade, INDI and ADRC behind that trait.
//!
//! ## Example
//!
//! ```
//! use hexadob_control::{
//!     AttitudeController, ControllerSettings, Measurement, Reference, Attitude,
//! };
//! use nalgebra::{SMatrix, Vector3};
//!
//! // Nominal input gain V^N of Table 1 (eq. 11) and some LQR gain K (3x9),
//! // normally computed by hexadob-design.
//! let v_nominal = Vector3::new(2.1988e-6, 2.2050e-6, 6.0731e-9);
//! let mut k = SMatrix::<f64, 3, 9>::zeros();
//! for axis in 0..3 {
//!     k[(axis, axis)] = 4.0e5;       // on x1
//!     k[(axis, axis + 3)] = 1.0e5;   // on x2
//!     k[(axis, axis + 6)] = 1.0e5;   // on x3
//! }
//! let settings = ControllerSettings::hexarotor_default(v_nominal, k);
//! let mut controller = AttitudeController::new(settings).expect("valid settings");
//!
//! let measurement = Measurement {
//!     attitude: Attitude::Euler { eta_rad: Vector3::new(0.01, -0.02, 0.0) },
//!     omega_b_rad_s: Vector3::zeros(),
//! };
//! let reference = Reference::hold(Vector3::zeros(), 6.0 * 8.7e6);
//! let command = controller.step(&measurement, &reference, 1.0e-3);
//! assert!(command.u[0] < 0.0); // positive roll error -> negative roll input
//! assert!(command.flags.is_nominal());
//! ```
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]
#![deny(missing_docs)]
// `!(x > 0)` is used on purpose throughout: unlike `x <= 0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod allocation;
pub mod attitude;
pub mod bounds;
pub mod controller;
pub mod desaturation;
pub mod envelope;
pub mod error;
pub mod fault_detection;
pub mod integrators;
pub mod interface;
pub mod lqr;
pub mod mixer;
pub mod observer;
pub mod pid;
pub mod prefilter;
pub mod reallocation;
pub mod rivals;
pub mod state;
pub mod wls;

pub use allocation::{AllocationMethod, WlsSettings};
pub use attitude::Attitude;
pub use controller::{
    AttitudeController, Command, ControllerSettings, FeedbackLaw, Flags, Measurement,
    ObserverStart, Reference,
};
pub use envelope::InputEnvelope;
pub use error::SettingsError;
pub use integrators::Discretization;
pub use interface::{Delivered, FlightController, Output, SensorData, SensorEnvelope, StepFlags};
pub use lqr::LqrGain;
pub use mixer::{Allocation, Mixer, MixerLimits, RotorGeometry};
pub use observer::{DisturbanceObserver, ObserverSettings};
pub use pid::{PidGains, PidLaw};
pub use prefilter::Prefilter;
pub use state::{ErrorState, ErrorStateAssembler};

/// The scalar type of the flight code: `f32` on a microcontroller, `f64` in
/// simulation. Anything nalgebra accepts as a real field and that is `Copy`.
///
/// The trigonometric functions of the step (`atan2`, `asin`, `sin_cos`) are
/// taken from the `libm` crate on every target, not from the platform's math
/// library, so a desktop simulation evaluates them with the same code, and
/// gets the same bits, as the flight computer.
pub trait Real: nalgebra::RealField + Copy {
    /// Converts an `f64` literal (a tuning constant) into this scalar.
    fn lit(x: f64) -> Self;
    /// Widens this scalar to `f64` (for coefficients computed once in double precision).
    fn to_f64(self) -> f64;
    /// atan2(self, x) from `libm`.
    fn atan2_libm(self, x: Self) -> Self;
    /// asin(self) from `libm`.
    fn asin_libm(self) -> Self;

    /// (sin, cos)(self) from `libm`.
    fn sin_cos_libm(self) -> (Self, Self);
    /// The smallest positive normal number: below it a value keeps less than
    /// full relative precision (a subnormal).
    fn min_positive_normal() -> Self;
}

impl Real for f32 {
    #[inline(always)]
    fn lit(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline(always)]
    fn atan2_libm(self, x: Self) -> Self {
        libm::atan2f(self, x)
    }
    #[inline(always)]
    fn asin_libm(self) -> Self {
        libm::asinf(self)
    }

    #[inline(always)]
    fn sin_cos_libm(self) -> (Self, Self) {
        libm::sincosf(self)
    }

    #[inline(always)]
    fn min_positive_normal() -> Self {
        f32::MIN_POSITIVE
    }
}

impl Real for f64 {
    #[inline(always)]
    fn lit(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn atan2_libm(self, x: Self) -> Self {
        libm::atan2(self, x)
    }
    #[inline(always)]
    fn asin_libm(self) -> Self {
        libm::asin(self)
    }

    #[inline(always)]
    fn sin_cos_libm(self) -> (Self, Self) {
        libm::sincos(self)
    }

    #[inline(always)]
    fn min_positive_normal() -> Self {
        f64::MIN_POSITIVE
    }
}
