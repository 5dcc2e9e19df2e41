//! Linear active disturbance rejection control per axis, with Gao's
//! bandwidth parameterisation (Gao, "Scaling and bandwidth-parameterization
//! based controller tuning", ACC 2003).
//!
//! Each Euler angle y = η_i is taken as ÿ = f + b0·u, where f collects
//! everything but the nominal input gain b0 = V^N_i (eq. 11): coupling,
//! W(η)'s kinematics, disturbances, the error in b0. A third-order extended
//! state observer (ESO) estimates z = (y, ẏ, f):
//!
//! ```text
//! ż = A·z + B·u + L·(y − z1),  A = [[0,1,0],[0,0,1],[0,0,0]],  B = [0, b0, 0]ᵀ,
//! L = (3ω_o, 3ω_o², ω_o³)       (all three observer poles at −ω_o)
//! ```
//!
//! and a PD on the estimates cancels f: u = (k_p·(r − z1) + k_d·(ṙ − z2) − z3)/b0
//! with k_p = ω_c², k_d = 2ω_c (both closed-loop poles at −ω_c).
//!
//! ## Discretisation ([`EsoDiscretization`])
//! - `ZohCurrent` (default): the current discrete ESO of Miklosovic, Radke
//!   and Gao ("Discrete implementation and generalization of the extended state
//!   observer", ACC 2006). The model is discretised exactly for u held over the
//!   sample (ZOH): Φ = e^{AT} = [[1, T, T²/2], [0, 1, T], [0, 0, 1]],
//!   Γ = b0·(T²/2, T, 0)ᵀ; each step corrects the prediction with the newest
//!   sample and predicts the next one with the input actually delivered:
//!   ```text
//!   ẑ(k|k) = z̄(k) + L_c·(y(k) − z̄1(k)),   u(k) from ẑ(k|k),   z̄(k+1) = Φ·ẑ(k|k) + Γ·u(k),
//!   L_c = (1 − β³, (3/2T)(1 − β)²(1 + β), (1 − β)³/T²),   β = e^{−ω_o·T},
//!   ```
//!   which places the three poles of the estimation error at β, the image of
//!   −ω_o, for any ω_o·T.
//! - `Euler`: ẑ(k+1) = ẑ(k) + T·(A·ẑ(k) + B·u(k) + L·(y(k) − ẑ1(k))), u(k)
//!   from ẑ(k), as many flight codes write it. Its error poles sit at
//!   1 − ω_o·T, so it is stable only for ω_o·T < 2.
//!
//! ## Checks at build
//! For the nominal period T: ω_o·T < 2 (Euler); ω_c·T < 1, the limit of the
//! sampled PD on a double integrator (its characteristic polynomial
//! z² − (2 − 2a − a²/2)·z + (1 − 2a + a²/2), a = ω_c·T, has a root at −1 when
//! a = 1); and the whole nominal sampled loop (plant ẍ = b0·u with ZOH, ESO,
//! PD; five states) must be Schur stable (its characteristic polynomial by
//! Faddeev–LeVerrier, tested by the Schur–Cohn recursion: a fixed number of
//! operations). A step with another dt re-forms the coefficients and is
//! refused (flag `invalid_dt`) when it breaks the first two limits.
//!
//! ## Safety
//! Angles and the innovation are wrapped to (−π, π]; |z2| and |z3| are bounded
//! (flag `state_limited`), u by `u_max` (flag `output_limited`); the ESO is
//! driven by the delivered input, so saturation does not wind it up. The first
//! sample starts the ESO at z = (y, ẏ, 0) with ẏ = W(η)·Ω (no kick).

use super::{
    check_no_overflow, check_positive_scalar, clamp_abs, short_of_request, torque_authority,
};
use crate::controller::Reference;
use crate::error::{check_positive, SettingsError};
use crate::interface::{
    admit, Delivered, EnvelopeFields, FlightController, Output, SensorData, SensorEnvelope,
    StepFlags,
};
use crate::mixer::{MixerLimits, RotorGeometry};
use crate::Real;
use core::f64::consts::PI;
use nalgebra::{SMatrix, Vector3};

/// How the ESO is stepped on the flight computer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum EsoDiscretization {
    /// Current discrete ESO with the ZOH model (Miklosovic–Radke–Gao 2006).
    #[default]
    ZohCurrent,
    /// Forward Euler of the continuous ESO (predictor form), stable for ω_o·T < 2.
    Euler,
}

/// Settings of the ADRC controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdrcSettings<T: Real> {
    /// ω_o per axis, rad/s.
    pub observer_bandwidth_rad_s: Vector3<T>,
    /// ω_c per axis, rad/s: k_p = ω_c², k_d = 2ω_c.
    pub controller_bandwidth_rad_s: Vector3<T>,
    /// b0 per axis, rad/s² per rad²/s²: the nominal V^N of eq. 11.
    pub b0: Vector3<T>,
    /// ESO discretisation. Default: `ZohCurrent`.
    pub discretization: EsoDiscretization,
    /// Nominal sample period T, s.
    pub sample_period_s: T,
    /// Bound on |z3|, the estimated total disturbance, rad/s².
    /// Default 2·b0·u_max: twice what the rotors can cancel.
    pub disturbance_limit_rad_s2: Vector3<T>,
    /// Bound on |u| per axis, rad²/s² (see [`super::torque_authority`]).
    pub u_max: Vector3<T>,
    /// |θ| beyond which the near-singularity flag rises and W(η) is guarded. Default 80°.
    pub pitch_guard_rad: T,
    /// Accepted sensor envelope; |z2| is bounded by twice its rate range.
    pub envelope: SensorEnvelope<T>,
}

impl<T: Real> AdrcSettings<T> {
    /// Settings for an airframe: b0 = V^N, u_max from the rotors.
    pub fn for_airframe(
        v_nominal: Vector3<T>,
        geometry: &RotorGeometry<T>,
        limits: &MixerLimits<T>,
        controller_bandwidth_rad_s: Vector3<T>,
        observer_bandwidth_rad_s: Vector3<T>,
        sample_period_s: T,
    ) -> Result<Self, SettingsError> {
        let u_max = torque_authority(geometry, limits)?;
        Ok(Self {
            observer_bandwidth_rad_s,
            controller_bandwidth_rad_s,
            b0: v_nominal,
            discretization: EsoDiscretization::ZohCurrent,
            sample_period_s,
            disturbance_limit_rad_s2: v_nominal.component_mul(&u_max) * T::lit(2.0),
            u_max,
            pitch_guard_rad: T::lit(80f64.to_radians()),
            envelope: SensorEnvelope::default(),
        })
    }

    /// Checks every setting, including the stability of the nominal sampled
    /// loop; the error names the field.
    pub fn validate(&self) -> Result<(), SettingsError> {
        check_positive_scalar("adrc.sample_period_s", self.sample_period_s)?;
        check_positive(
            "adrc.observer_bandwidth_rad_s",
            &self.observer_bandwidth_rad_s,
        )?;
        check_positive(
            "adrc.controller_bandwidth_rad_s",
            &self.controller_bandwidth_rad_s,
        )?;
        check_positive("adrc.b0", &self.b0)?;
        check_positive(
            "adrc.disturbance_limit_rad_s2",
            &self.disturbance_limit_rad_s2,
        )?;
        check_positive("adrc.u_max", &self.u_max)?;
        if !(self.pitch_guard_rad > T::zero() && self.pitch_guard_rad < T::frac_pi_2()) {
            return Err(SettingsError::new(
                "adrc.pitch_guard_rad",
                "must lie strictly between 0 and pi/2",
            ));
        }
        self.envelope.validate(&EnvelopeFields {
            max_rate: "adrc.envelope.max_rate_rad_s",
            max_rotor_speed: "adrc.envelope.max_rotor_speed_rad_s",
            quaternion_norm_tolerance: "adrc.envelope.quaternion_norm_tolerance",
        })?;
        let h = self.sample_period_s.to_f64();
        for i in 0..3 {
            let wo = self.observer_bandwidth_rad_s[i].to_f64();
            let wc = self.controller_bandwidth_rad_s[i].to_f64();
            let b0 = self.b0[i].to_f64();
            limits_for_step(self.discretization, wo, wc, h)
                .map_err(|(field, reason)| SettingsError::at(field, i, reason))?;
            if !nominal_loop_is_stable(self.discretization, wo, wc, h) {
                return Err(SettingsError::at(
                    "adrc.observer_bandwidth_rad_s",
                    i,
                    "makes the nominal sampled loop (double integrator, ESO, PD) unstable at sample_period_s",
                ));
            }
            // Worst cases of the step: |u| before its clamp and the ESO correction.
            let z2_max = 2.0 * self.envelope.max_rate_rad_s.to_f64();
            let z3_max = self.disturbance_limit_rad_s2[i].to_f64();
            let u_worst = (wc * wc * PI + 2.0 * wc * z2_max + z3_max) / b0;
            check_no_overflow::<T>("adrc.b0", u_worst)?;
            let l = Gains::new(self.discretization, wo, h);
            check_no_overflow::<T>("adrc.observer_bandwidth_rad_s", l.l[2] * 2.0 * PI)?;
            check_no_overflow::<T>("adrc.u_max", b0 * self.u_max[i].to_f64() * h)?;
        }
        Ok(())
    }
}

/// The closed-form limits a step size must meet, with the field and reason.
fn limits_for_step(
    discretization: EsoDiscretization,
    wo: f64,
    wc: f64,
    h: f64,
) -> Result<(), (&'static str, &'static str)> {
    if discretization == EsoDiscretization::Euler && !(wo * h < 2.0) {
        return Err((
            "adrc.observer_bandwidth_rad_s",
            "times the sample period must stay below 2 for the Euler ESO (its poles sit at 1 - w_o T)",
        ));
    }
    if !(wc * h < 1.0) {
        return Err((
            "adrc.controller_bandwidth_rad_s",
            "times the sample period must stay below 1 (the sampled PD on a double integrator is unstable beyond)",
        ));
    }
    Ok(())
}

/// Observer gains of one axis for one step size, in f64.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Gains {
    /// L_c (ZOH current form) or T·L (Euler: the correction per step).
    l: [f64; 3],
}

impl Gains {
    fn new(discretization: EsoDiscretization, wo: f64, h: f64) -> Self {
        match discretization {
            EsoDiscretization::ZohCurrent => {
                let beta = libm::exp(-wo * h);
                let one_minus = -libm::expm1(-wo * h);
                Self {
                    l: [
                        1.0 - beta * beta * beta,
                        1.5 / h * one_minus * one_minus * (1.0 + beta),
                        one_minus * one_minus * one_minus / (h * h),
                    ],
                }
            }
            EsoDiscretization::Euler => Self {
                l: [3.0 * wo * h, 3.0 * wo * wo * h, wo * wo * wo * h],
            },
        }
    }
}

/// The closed-loop matrix of the nominal sampled axis (plant ÿ = b0·u with
/// ZOH, the ESO, the PD; r = 0), state (y, ẏ, z1, z2, z3). b0 cancels: the
/// loop is written in b0·u.
fn nominal_loop(discretization: EsoDiscretization, wo: f64, wc: f64, h: f64) -> SMatrix<f64, 5, 5> {
    let l = Gains::new(discretization, wo, h).l;
    let k = [wc * wc, 2.0 * wc, 1.0];
    let mut m = SMatrix::<f64, 5, 5>::zeros();
    // The estimate the control uses, as rows over the state: e_hat = N·X.
    let mut n = SMatrix::<f64, 3, 5>::zeros();
    for i in 0..3 {
        n[(i, 2 + i)] = 1.0;
    }
    if discretization == EsoDiscretization::ZohCurrent {
        for i in 0..3 {
            n[(i, 0)] += l[i];
            n[(i, 2)] -= l[i];
        }
    }
    // b0·u = −K·N·X.
    let bu = -(SMatrix::<f64, 1, 3>::from_row_slice(&k) * n);
    // Plant with ZOH.
    m[(0, 0)] = 1.0;
    m[(0, 1)] = h;
    m[(1, 1)] = 1.0;
    for j in 0..5 {
        m[(0, j)] += h * h / 2.0 * bu[j];
        m[(1, j)] += h * bu[j];
    }
    match discretization {
        EsoDiscretization::ZohCurrent => {
            // z̄⁺ = Φ·ẑ + (T²/2, T, 0)·b0u.
            let phi = SMatrix::<f64, 3, 3>::new(1.0, h, h * h / 2.0, 0.0, 1.0, h, 0.0, 0.0, 1.0);
            let next = phi * n;
            for i in 0..3 {
                for j in 0..5 {
                    m[(2 + i, j)] = next[(i, j)];
                }
            }
            for j in 0..5 {
                m[(2, j)] += h * h / 2.0 * bu[j];
                m[(3, j)] += h * bu[j];
            }
        }
        EsoDiscretization::Euler => {
            // ẑ⁺ = ẑ + T·(A·ẑ + (0, b0u, 0)) + T·L·(y − ẑ1).
            for i in 0..3 {
                m[(2 + i, 2 + i)] = 1.0;
                m[(2 + i, 0)] += l[i];
                m[(2 + i, 2)] -= l[i];
            }
            m[(2, 3)] += h;
            m[(3, 4)] += h;
            for j in 0..5 {
                m[(3, j)] += h * bu[j];
            }
        }
    }
    m
}

/// Whether every eigenvalue of the nominal sampled loop lies inside the unit circle.
fn nominal_loop_is_stable(discretization: EsoDiscretization, wo: f64, wc: f64, h: f64) -> bool {
    schur_stable(&characteristic_polynomial(&nominal_loop(
        discretization,
        wo,
        wc,
        h,
    )))
}

/// Coefficients c₀..c₅ (c₅ = 1) of det(zI − M) by Faddeev–LeVerrier.
fn characteristic_polynomial(m: &SMatrix<f64, 5, 5>) -> [f64; 6] {
    let mut c = [0.0; 6];
    c[5] = 1.0;
    let mut mk = SMatrix::<f64, 5, 5>::zeros();
    for k in 1..=5 {
        mk = m * mk + SMatrix::<f64, 5, 5>::identity() * c[6 - k];
        c[5 - k] = -(m * mk).trace() / k as f64;
    }
    c
}

/// The Schur–Cohn test: all roots of Σ cᵢzⁱ strictly inside the unit circle.
fn schur_stable(c: &[f64; 6]) -> bool {
    let mut a = *c;
    let mut n = 5;
    while n > 0 {
        let lead = a[n];
        if !(lead.abs() > 0.0) || !a.iter().all(|x| x.is_finite()) {
            return false;
        }
        let k = a[0] / lead;
        if !(k.abs() < 1.0 - 1e-12) {
            return false;
        }
        let mut b = [0.0; 6];
        for i in 0..n {
            b[i] = lead * a[i + 1] - a[0] * a[n - 1 - i];
        }
        a = b;
        n -= 1;
    }
    true
}

/// Per-step coefficients of the three axes for one step size.
#[derive(Clone, Copy, Debug, PartialEq)]
struct StepCoefficients<T: Real> {
    period_s: T,
    /// Observer correction gains per axis (L_c, or T·L).
    l1: Vector3<T>,
    l2: Vector3<T>,
    l3: Vector3<T>,
    /// T, T²/2.
    h: T,
    h2_half: T,
}

impl<T: Real> StepCoefficients<T> {
    fn new(settings: &AdrcSettings<T>, period_s: T) -> Result<Self, ()> {
        let h = period_s.to_f64();
        let mut c = Self {
            period_s,
            l1: Vector3::zeros(),
            l2: Vector3::zeros(),
            l3: Vector3::zeros(),
            h: period_s,
            h2_half: T::lit(h * h / 2.0),
        };
        for i in 0..3 {
            let wo = settings.observer_bandwidth_rad_s[i].to_f64();
            let wc = settings.controller_bandwidth_rad_s[i].to_f64();
            limits_for_step(settings.discretization, wo, wc, h).map_err(|_| ())?;
            let l = Gains::new(settings.discretization, wo, h).l;
            c.l1[i] = T::lit(l[0]);
            c.l2[i] = T::lit(l[1]);
            c.l3[i] = T::lit(l[2]);
        }
        Ok(c)
    }
}

/// The signals of the last step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdrcDiagnostics<T: Real> {
    /// z1 ≈ y, rad (after this step's correction).
    pub z1_rad: Vector3<T>,
    /// z2 ≈ ẏ, rad/s.
    pub z2_rad_s: Vector3<T>,
    /// z3 ≈ f, the total disturbance, rad/s².
    pub z3_rad_s2: Vector3<T>,
    /// u0 = k_p·(r − z1) + k_d·(ṙ − z2), rad/s².
    pub u0_rad_s2: Vector3<T>,
}

/// The ADRC controller, three independent axes. No allocation, no panics, `Copy`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdrcController<T: Real> {
    settings: AdrcSettings<T>,
    kp: Vector3<T>,
    kd: Vector3<T>,
    z2_limit: Vector3<T>,
    cos_theta_min: T,
    coefficients: StepCoefficients<T>,
    /// The estimate ẑ after the last correction (Euler: the estimate used).
    z: [Vector3<T>; 3],
    /// y and the step size of the last step (the Euler form needs y(k−1)).
    y_prev: Vector3<T>,
    requested_u: Vector3<T>,
    delivered_u: Vector3<T>,
    started: bool,
    last: Output<T>,
    diagnostics: AdrcDiagnostics<T>,
}

/// x wrapped to (−π, π].
#[inline]
fn wrap_pi<T: Real>(x: T) -> T {
    let two_pi = T::two_pi();
    let mut y = x - two_pi * ((x + T::pi()) / two_pi).floor();
    // (x + π)/2π rounds; keep the result in (−π, π].
    if y <= -T::pi() {
        y += two_pi;
    } else if y > T::pi() {
        y -= two_pi;
    }
    y
}

impl<T: Real> AdrcController<T> {
    /// Builds the controller, validating every setting.
    pub fn new(settings: AdrcSettings<T>) -> Result<Self, SettingsError> {
        settings.validate()?;
        let coefficients = StepCoefficients::new(&settings, settings.sample_period_s)
            .map_err(|_| SettingsError::new("adrc.sample_period_s", "breaks the step limits"))?;
        let wc = settings.controller_bandwidth_rad_s;
        let z = Vector3::zeros();
        Ok(Self {
            kp: wc.component_mul(&wc),
            kd: wc * T::lit(2.0),
            z2_limit: Vector3::repeat(settings.envelope.max_rate_rad_s * T::lit(2.0)),
            cos_theta_min: settings.pitch_guard_rad.cos(),
            coefficients,
            z: [z; 3],
            y_prev: z,
            requested_u: z,
            delivered_u: z,
            started: false,
            last: Output::idle(),
            diagnostics: AdrcDiagnostics {
                z1_rad: z,
                z2_rad_s: z,
                z3_rad_s2: z,
                u0_rad_s2: z,
            },
            settings,
        })
    }

    /// The settings in use.
    pub fn settings(&self) -> &AdrcSettings<T> {
        &self.settings
    }

    /// The signals of the last step.
    pub fn diagnostics(&self) -> &AdrcDiagnostics<T> {
        &self.diagnostics
    }

    /// Advances the ESO to this sample `y` with the coefficients of the last
    /// step and the input delivered over it.
    fn observe(&mut self, y: &Vector3<T>) {
        let c = &self.coefficients;
        let b0u = self.settings.b0.component_mul(&self.delivered_u);
        let [z1, z2, z3] = self.z;
        match self.settings.discretization {
            EsoDiscretization::ZohCurrent => {
                // Predict with the ZOH model, then correct with y(k).
                let p1 = z1 + z2 * c.h + (z3 + b0u) * c.h2_half;
                let p2 = z2 + (z3 + b0u) * c.h;
                let p3 = z3;
                let innovation = (y - p1).map(wrap_pi);
                self.z = [
                    (p1 + innovation.component_mul(&c.l1)).map(wrap_pi),
                    p2 + innovation.component_mul(&c.l2),
                    p3 + innovation.component_mul(&c.l3),
                ];
            }
            EsoDiscretization::Euler => {
                // One Euler step with y(k−1) and u(k−1).
                let innovation = (self.y_prev - z1).map(wrap_pi);
                self.z = [
                    (z1 + z2 * c.h + innovation.component_mul(&c.l1)).map(wrap_pi),
                    z2 + (z3 + b0u) * c.h + innovation.component_mul(&c.l2),
                    z3 + innovation.component_mul(&c.l3),
                ];
            }
        }
    }
}

impl<T: Real> FlightController<T> for AdrcController<T> {
    fn name(&self) -> &'static str {
        "adrc"
    }

    fn step(&mut self, sensors: &SensorData<T>, reference: &Reference<T>, dt_s: T) -> Output<T> {
        let checked = self.settings.envelope.check_euler(sensors);
        let ((euler, omega), r) = match admit(&mut self.last, checked, reference, dt_s) {
            Ok(admitted) => admitted,
            Err(held) => return held,
        };
        let y = euler.eta_rad;
        let (eta_dot, near_singularity) = euler.euler_rates(&omega, self.cos_theta_min);

        // This step's size sets the coefficients of the next prediction; a
        // size that breaks the limits is refused before any state changes.
        let next_coefficients = if dt_s != self.coefficients.period_s {
            match StepCoefficients::new(&self.settings, dt_s) {
                Ok(c) => Some(c),
                Err(()) => return self.last.hold(false, true),
            }
        } else {
            None
        };
        if self.started {
            // The ESO advances over the last step with the last step's coefficients.
            self.observe(&y);
        } else {
            self.z = [y, eta_dot, Vector3::zeros()];
        }
        if let Some(c) = next_coefficients {
            self.coefficients = c;
        }
        self.started = true;
        self.y_prev = y;
        let mut state_limited = clamp_abs(&mut self.z[1], &self.z2_limit);
        state_limited |= clamp_abs(&mut self.z[2], &self.settings.disturbance_limit_rad_s2);
        let [z1, z2, z3] = self.z;

        let e = (r.r_rad - z1).map(wrap_pi);
        let u0 = self.kp.component_mul(&e) + self.kd.component_mul(&(r.r_dot_rad_s - z2));
        // An infinite u0 (from a huge finite ṙ) clamps like any other value.
        let mut u = (u0 - z3).component_div(&self.settings.b0);
        let output_limited = clamp_abs(&mut u, &self.settings.u_max);

        let saturated =
            short_of_request(&self.requested_u, &self.delivered_u, &self.settings.u_max);
        self.requested_u = u;
        self.delivered_u = u;
        self.diagnostics = AdrcDiagnostics {
            z1_rad: z1,
            z2_rad_s: z2,
            z3_rad_s2: z3,
            u0_rad_s2: u0,
        };
        self.last = Output {
            u,
            u_t: r.u_t,
            flags: StepFlags {
                state_limited,
                output_limited,
                actuator_saturated: saturated,
                near_singularity,
                ..StepFlags::default()
            },
        };
        self.last
    }

    fn delivered(&mut self, delivered: &Delivered<T>) {
        if delivered.u.iter().all(|x| x.is_finite()) {
            let mut u = delivered.u;
            clamp_abs(&mut u, &self.settings.u_max);
            self.delivered_u = u;
        }
    }

    fn reset(&mut self) {
        if let Ok(c) = StepCoefficients::new(&self.settings, self.settings.sample_period_s) {
            self.coefficients = c;
        }
        let z = Vector3::zeros();
        self.z = [z; 3];
        self.y_prev = z;
        self.requested_u = z;
        self.delivered_u = z;
        self.started = false;
        self.last = Output::idle();
        self.diagnostics = AdrcDiagnostics {
            z1_rad: z,
            z2_rad_s: z,
            z3_rad_s2: z,
            u0_rad_s2: z,
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn current_eso_gains_place_the_error_poles_at_beta() {
        // Φ(I − L_c C) must have characteristic polynomial (z − β)³:
        // trace 3β, sum of principal 2×2 minors 3β², determinant β³.
        for (wo, h) in [(100.0, 0.0025), (300.0, 0.001), (50.0, 0.01)] {
            let l = Gains::new(EsoDiscretization::ZohCurrent, wo, h).l;
            let beta = (-wo * h).exp();
            let phi = SMatrix::<f64, 3, 3>::new(1.0, h, h * h / 2.0, 0.0, 1.0, h, 0.0, 0.0, 1.0);
            let ilc =
                SMatrix::<f64, 3, 3>::new(1.0 - l[0], 0.0, 0.0, -l[1], 1.0, 0.0, -l[2], 0.0, 1.0);
            let m = phi * ilc;
            let minors = (0..3)
                .flat_map(|i| (i + 1..3).map(move |j| (i, j)))
                .map(|(i, j)| m[(i, i)] * m[(j, j)] - m[(i, j)] * m[(j, i)])
                .sum::<f64>();
            assert!((m.trace() - 3.0 * beta).abs() < 1e-12);
            assert!((minors - 3.0 * beta * beta).abs() < 1e-12);
            assert!((m.determinant() - beta.powi(3)).abs() < 1e-12);
        }
    }

    #[test]
    fn faddeev_leverrier_and_schur_cohn_on_known_polynomials() {
        // diag(0.5, -0.9, 0.1, 0.99, 0) has polynomial with those roots: stable.
        let m =
            SMatrix::<f64, 5, 5>::from_diagonal(&nalgebra::Vector5::new(0.5, -0.9, 0.1, 0.99, 0.0));
        let c = characteristic_polynomial(&m);
        // Σ roots = −c4, product (times −1) = c0 (here 0).
        assert!((c[4] + 0.69).abs() < 1e-12);
        assert!(c[0].abs() < 1e-15);
        assert!(schur_stable(&c));
        let m =
            SMatrix::<f64, 5, 5>::from_diagonal(&nalgebra::Vector5::new(0.5, -1.01, 0.1, 0.2, 0.3));
        assert!(!schur_stable(&characteristic_polynomial(&m)));
    }

    #[test]
    fn sampled_loop_limits_are_where_the_theory_puts_them() {
        // Current ESO: separation, so the loop is stable iff ω_c T < 1.
        let h = 0.01;
        assert!(nominal_loop_is_stable(
            EsoDiscretization::ZohCurrent,
            400.0,
            99.0,
            h
        ));
        assert!(!nominal_loop_is_stable(
            EsoDiscretization::ZohCurrent,
            400.0,
            101.0,
            h
        ));
        // Euler ESO alone is unstable for ω_o T > 2.
        assert!(!nominal_loop_is_stable(
            EsoDiscretization::Euler,
            210.0,
            5.0,
            h
        ));
        assert!(nominal_loop_is_stable(
            EsoDiscretization::Euler,
            50.0,
            5.0,
            h
        ));
    }

    #[test]
    fn wrap_keeps_angles_in_half_open_interval() {
        for (x, y) in [
            (3.5_f64, 3.5 - 2.0 * PI),
            (-3.5, 2.0 * PI - 3.5),
            (PI, PI),
            (-PI, PI),
            (0.2, 0.2),
        ] {
            assert!((wrap_pi(x) - y).abs() < 1e-12, "{x}: {}", wrap_pi(x));
        }
    }
}
