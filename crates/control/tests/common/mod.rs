//! Helpers shared by the closed-loop tests of the flight code: Table 1's
//! nominal input gain, a pole-placement gain, the controller settings with
//! and without the eq. 9 mixer, and the linear stand-in plant
//! η̈ = V·(u_applied + w) stepped exactly for inputs held over each sample.
// Each test file uses its own subset.
#![allow(dead_code)]

use hexadob_control::attitude::euler_rate_matrix;
use hexadob_control::{
    Attitude, ControllerSettings, Measurement, MixerLimits, PidGains, RotorGeometry,
};
use nalgebra::{SMatrix, Vector3};

/// Table 1: V^N = (d·b/J_xx, d·b/J_yy, k/J_zz) (eq. 11).
pub fn v_nominal() -> Vector3<f64> {
    Vector3::new(
        0.275 * 2.8625e-7 / 0.0358,
        0.275 * 2.8625e-7 / 0.0357,
        4.4212e-10 / 0.0728,
    )
}

/// Triple poles at −4, −4, −2 rad/s on the nominal axes, as a 3×9 gain.
pub fn gain() -> SMatrix<f64, 3, 9> {
    PidGains::pole_placement(&v_nominal(), &Vector3::new(4.0, 4.0, 2.0))
        .unwrap()
        .to_gain_matrix()
}

/// The paper's controller with `gain()`, observer bandwidths 40 rad/s,
/// the observer enabled or not.
pub fn settings(observer: bool) -> ControllerSettings<f64> {
    let mut s = ControllerSettings::hexarotor_default(v_nominal(), gain());
    s.observer.enabled = observer;
    s.observer.g_obs_rad_s = Vector3::new(40.0, 40.0, 40.0);
    s
}

/// The eq. 9 mixer with rotor speeds limited to [min, max] rad/s.
pub fn limits(speed_min_rad_s: f64, speed_max_rad_s: f64) -> MixerLimits<f64> {
    MixerLimits {
        speed_min_rad_s,
        speed_max_rad_s,
    }
}

/// The observer-based controller with the eq. 9 mixer and rotor speed limits.
pub fn with_mixer(speed_min_rad_s: f64, speed_max_rad_s: f64) -> ControllerSettings<f64> {
    let mut s = settings(true);
    s.mixer = Some((
        RotorGeometry::hexarotor_eq9(),
        limits(speed_min_rad_s, speed_max_rad_s),
    ));
    s
}

/// The double integrator η̈ = V·(u + w) per axis, with η̇ = W(η)·Ω measured
/// back as Ω = W(η)⁻¹·η̇.
pub struct LinearPlant {
    /// True input gain V, rad/s² per rad²/s².
    pub v: Vector3<f64>,
    /// η, rad.
    pub eta_rad: Vector3<f64>,
    /// η̇, rad/s.
    pub eta_dot_rad_s: Vector3<f64>,
}

impl LinearPlant {
    /// At rest at η = 0 with input gain `v`.
    pub fn new(v: Vector3<f64>) -> Self {
        Self {
            v,
            eta_rad: Vector3::zeros(),
            eta_dot_rad_s: Vector3::zeros(),
        }
    }

    /// The perfect measurement of the current state.
    pub fn measure(&self) -> Measurement<f64> {
        let (w, _) = euler_rate_matrix(&self.eta_rad, 0.1);
        Measurement {
            attitude: Attitude::Euler {
                eta_rad: self.eta_rad,
            },
            omega_b_rad_s: w.try_inverse().unwrap() * self.eta_dot_rad_s,
        }
    }

    /// The acceleration V·(u + w), rad/s².
    pub fn acceleration(&self, u: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
        self.v.component_mul(&(u + w))
    }

    /// Exact step over `h_s` with u + w held; returns the acceleration.
    pub fn step(&mut self, u: &Vector3<f64>, w: &Vector3<f64>, h_s: f64) -> Vector3<f64> {
        let acc = self.acceleration(u, w);
        self.eta_rad += self.eta_dot_rad_s * h_s + acc * (h_s * h_s / 2.0);
        self.eta_dot_rad_s += acc * h_s;
        acc
    }
}
