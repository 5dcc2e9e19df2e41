//! The disturbance observer (eqs. 26–34).
//!
//! From eq. 17 the total disturbance is Δ = (V^N)⁻¹·ẍ1 − u (eq. 26). It is
//! not measurable (ẍ1 would need differentiating twice), so the observer
//! estimates its low-pass filtered version Δ̂ = G(s)·Δ with, per axis,
//!
//! G(s) = g² / (s + g)²  (eq. 29),
//!
//! which is realised without differentiators by two states per axis
//! (eqs. 31, 32, 34):
//!
//! ```text
//! q̇1 = −g·q1 − g²·x1 + V^N·u        (eq. 31, A_q1 = −g, B_q1 = [−g², V^N])
//! q̇2 = −g·q2 + 2g·x1 + q1           (eq. 32, A_q2 = −g, B_q2 = [2g, 1])
//! u_dist = λ·(V^N)⁻¹·(x1 − q2),  λ = −g²   (eq. 33)
//! Δ̂ = −u_dist                        (eq. 30)
//! ```
//!
//! Indeed x1 − q2 = (s²·x1 − V^N·u)/(s + g)², so −u_dist = G(s)·((V^N)⁻¹·s²·x1 − u).
//! All matrices are diagonal, so the code works per axis on 3-vectors.
//!
//! `u` must be the input that actually reached the actuators (after mixer
//! saturation): the observer then attributes the missing input to Δ only as
//! far as it really acts on the vehicle, and does not wind up (PAPER-NOTES).
//! The states are stepped by one of the discretisations of Remark 8
//! ([`Discretization`]).
//!
//! Eqs. 31–32 are linear with constant coefficients: per axis, with
//! q = (q1, q2) and the held inputs v = (x1, u),
//!
//! ```text
//! q̇ = A·q + B·v,   A = [[−g, 0], [1, −g]],   B = [[−g², V^N], [2g, 0]].
//! ```
//!
//! A one-step method applied to such a system is a fixed linear map: RK4
//! gives q⁺ = P(hA)·q + h·Q(hA)·B·v with P(M) = I + M + M²/2 + M³/6 + M⁴/24
//! and Q(M) = I + M/2 + M²/6 + M³/24, Euler the same with P = I + M, Q = I.
//! The observer forms P − I and Γ = h·Q(hA)·B in double precision once per
//! step size and then steps q⁺ = q + (P − I)·q + Γ·v: seven multiply-adds per
//! axis instead of four derivative evaluations, with the same result as the
//! staged method up to rounding (tested). Adams–Bashforth keeps its staged
//! form, because its map depends on the previous step size too.
//!
//! ## Anti-windup
//! Driven through the compensation (u = u_LQR − Δ̂ reaching the vehicle), the
//! observer and the law together have a pole at 0: with a vehicle that cannot
//! respond (on the ground, or saturated) Δ̂ grows without bound. With limits
//! set ([`DisturbanceObserver::set_limits`], done by the controller from its
//! settings, see [`crate::bounds`]) the estimate is held within ±D
//! ([`DisturbanceObserver::bounded_estimate`]), the state is moved back to the
//! one that holds Δ̂ at the bound at rest ([`DisturbanceObserver::hold_estimate`],
//! back-calculation), and q1 is clamped after every update.

use crate::envelope::{clamp_abs, clip};
use crate::error::{check_positive, SettingsError};
use crate::integrators::{Discretization, Integrator, OdeState};
use crate::Real;
use nalgebra::Vector3;

/// Settings of the disturbance observer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverSettings<T: Real> {
    /// Bandwidths g = (g_φ, g_θ, g_ψ) of G(s) (eq. 29), rad/s, positive.
    /// Table 2: (1, 2, 5).
    pub g_obs_rad_s: Vector3<T>,
    /// Diagonal of V^N (eq. 11), rad/s² per rad²/s², positive.
    pub v_nominal: Vector3<T>,
    /// Discretisation of eqs. 31–32 (Remark 8). Default: RK4.
    pub discretization: Discretization,
    /// When false the compensation input is zero and the estimate is still
    /// tracked, so LQR-only runs use the same code path (eq. 18 with u_dist = 0).
    pub enabled: bool,
}

impl<T: Real> ObserverSettings<T> {
    /// Checks that the bandwidths and V^N are positive and finite.
    pub fn validate(&self) -> Result<(), SettingsError> {
        check_positive("observer.g_obs_rad_s", &self.g_obs_rad_s)?;
        check_positive("observer.v_nominal", &self.v_nominal)
    }
}

/// The observer states q1, q2 (eqs. 31, 32).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObserverState<T: Real> {
    /// q1 (eq. 31).
    pub q1: Vector3<T>,
    /// q2 (eq. 32).
    pub q2: Vector3<T>,
}

impl<T: Real> OdeState<T> for ObserverState<T> {
    #[inline(always)]
    fn axpy(&self, h: T, dx: &Self) -> Self {
        Self {
            q1: self.q1 + dx.q1 * h,
            q2: self.q2 + dx.q2 * h,
        }
    }
}

/// The one-step map q⁺ = q + (P − I)·q + Γ·(x1, u) of Euler or RK4 for one
/// step size, per axis (see the module documentation). P − I is lower
/// triangular because A is.
#[derive(Clone, Copy, Debug, PartialEq)]
struct StepMap<T: Real> {
    /// The step size the map was formed for, s (negative: none yet).
    h_s: T,
    /// (P − I)₁₁.
    d11: Vector3<T>,
    /// (P − I)₂₁.
    d21: Vector3<T>,
    /// (P − I)₂₂.
    d22: Vector3<T>,
    /// Γ₁₁: x1 → q1.
    gamma11: Vector3<T>,
    /// Γ₁₂: u → q1.
    gamma12: Vector3<T>,
    /// Γ₂₁: x1 → q2.
    gamma21: Vector3<T>,
    /// Γ₂₂: u → q2.
    gamma22: Vector3<T>,
}

impl<T: Real> StepMap<T> {
    fn empty() -> Self {
        let z = Vector3::zeros();
        Self {
            h_s: -T::one(),
            d11: z,
            d21: z,
            d22: z,
            gamma11: z,
            gamma12: z,
            gamma21: z,
            gamma22: z,
        }
    }

    /// Forms the map in f64 for step `h_s` (RK4 when `rk4`, else Euler).
    fn new(settings: &ObserverSettings<T>, h_s: T, rk4: bool) -> Self {
        type M2 = [[f64; 2]; 2];
        fn mul(a: &M2, b: &M2) -> M2 {
            let mut c = [[0.0; 2]; 2];
            for (i, row) in c.iter_mut().enumerate() {
                for (j, cij) in row.iter_mut().enumerate() {
                    *cij = a[i][0] * b[0][j] + a[i][1] * b[1][j];
                }
            }
            c
        }
        fn lin(terms: &[(f64, &M2)]) -> M2 {
            let mut c = [[0.0; 2]; 2];
            for (w, m) in terms {
                for i in 0..2 {
                    for j in 0..2 {
                        c[i][j] += w * m[i][j];
                    }
                }
            }
            c
        }
        let h = h_s.to_f64();
        let mut map = Self::empty();
        map.h_s = h_s;
        for axis in 0..3 {
            let g = settings.g_obs_rad_s[axis].to_f64();
            let v = settings.v_nominal[axis].to_f64();
            let m1: M2 = [[-g * h, 0.0], [h, -g * h]];
            let eye: M2 = [[1.0, 0.0], [0.0, 1.0]];
            let (p_minus_i, q) = if rk4 {
                let m2 = mul(&m1, &m1);
                let m3 = mul(&m2, &m1);
                let m4 = mul(&m3, &m1);
                (
                    lin(&[(1.0, &m1), (0.5, &m2), (1.0 / 6.0, &m3), (1.0 / 24.0, &m4)]),
                    lin(&[(1.0, &eye), (0.5, &m1), (1.0 / 6.0, &m2), (1.0 / 24.0, &m3)]),
                )
            } else {
                (m1, eye)
            };
            let b: M2 = [[-g * g, v], [2.0 * g, 0.0]];
            let gamma = mul(&q, &b);
            map.d11[axis] = T::lit(p_minus_i[0][0]);
            map.d21[axis] = T::lit(p_minus_i[1][0]);
            map.d22[axis] = T::lit(p_minus_i[1][1]);
            map.gamma11[axis] = T::lit(h * gamma[0][0]);
            map.gamma12[axis] = T::lit(h * gamma[0][1]);
            map.gamma21[axis] = T::lit(h * gamma[1][0]);
            map.gamma22[axis] = T::lit(h * gamma[1][1]);
        }
        map
    }

    #[inline(always)]
    fn apply(&self, s: &ObserverState<T>, x1: &Vector3<T>, u: &Vector3<T>) -> ObserverState<T> {
        let mut next = *s;
        for i in 0..3 {
            let (q1, q2) = (s.q1[i], s.q2[i]);
            next.q1[i] = q1 + (self.d11[i] * q1 + self.gamma11[i] * x1[i] + self.gamma12[i] * u[i]);
            next.q2[i] = q2
                + (self.d21[i] * q1
                    + self.d22[i] * q2
                    + self.gamma21[i] * x1[i]
                    + self.gamma22[i] * u[i]);
        }
        next
    }
}

/// The disturbance observer of eqs. 31–34, with its discretisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DisturbanceObserver<T: Real> {
    settings: ObserverSettings<T>,
    /// g² per axis.
    g_sq: Vector3<T>,
    /// g²/V^N per axis: the magnitude of λ·(V^N)⁻¹.
    g_sq_over_v: Vector3<T>,
    state: ObserverState<T>,
    /// Staged integrator (Adams–Bashforth).
    integrator: Integrator<T, ObserverState<T>>,
    /// Cached one-step map (Euler, RK4).
    map: StepMap<T>,
    /// Anti-windup bound on each |Δ̂_i|, rad²/s² (the largest finite value: none).
    delta_max: Vector3<T>,
    /// V^N/g² per axis: turns an estimate back into x1 − q2.
    v_over_g_sq: Vector3<T>,
    /// Bound on each |q1_i|, rad/s (the largest finite value: none).
    q1_max: Vector3<T>,
}

impl<T: Real> DisturbanceObserver<T> {
    /// A new observer with q1 = q2 = 0.
    pub fn new(settings: ObserverSettings<T>) -> Result<Self, SettingsError> {
        settings.validate()?;
        let g_sq = settings.g_obs_rad_s.component_mul(&settings.g_obs_rad_s);
        let none = Vector3::repeat(T::max_value().unwrap_or_else(T::one));
        Ok(Self {
            settings,
            g_sq,
            g_sq_over_v: g_sq.component_div(&settings.v_nominal),
            delta_max: none,
            v_over_g_sq: settings.v_nominal.component_div(&g_sq),
            q1_max: none,
            state: ObserverState {
                q1: Vector3::zeros(),
                q2: Vector3::zeros(),
            },
            integrator: Integrator::new(settings.discretization),
            map: StepMap::empty(),
        })
    }

    /// Sets the bounds that keep the observer from winding up: the estimate
    /// is held within |Δ̂_i| ≤ `delta_max_rad2_s2`_i (see
    /// [`DisturbanceObserver::bounded_estimate`] and
    /// [`DisturbanceObserver::hold_estimate`]) and q1 is clamped to
    /// |q1_i| ≤ `q1_max_rad_s`_i after every update. A new observer has
    /// none (both at the largest finite value). [`crate::AttitudeController`]
    /// sets them from its settings (see [`crate::bounds`]).
    pub fn set_limits(&mut self, delta_max_rad2_s2: Vector3<T>, q1_max_rad_s: Vector3<T>) {
        self.delta_max = delta_max_rad2_s2;
        self.q1_max = q1_max_rad_s;
    }

    /// The anti-windup bound on |Δ̂_i|, rad²/s².
    pub fn delta_max(&self) -> &Vector3<T> {
        &self.delta_max
    }

    /// The bound on |q1_i|, rad/s.
    pub fn q1_max(&self) -> &Vector3<T> {
        &self.q1_max
    }

    /// The settings in use.
    pub fn settings(&self) -> &ObserverSettings<T> {
        &self.settings
    }

    /// The states q1, q2.
    pub fn state(&self) -> &ObserverState<T> {
        &self.state
    }

    /// Sets q1 = q2 = 0 (the paper's initial condition) and clears the AB2 history.
    pub fn reset(&mut self) {
        self.state = ObserverState {
            q1: Vector3::zeros(),
            q2: Vector3::zeros(),
        };
        self.integrator.reset();
    }

    /// Bumpless start: chooses q1, q2 so that Δ̂ = 0 and dΔ̂/dt = 0 at the
    /// current error (x1, x2): q2 = x1 and q̇2 = x2, i.e. q1 = x2 − g·x1.
    /// Without it a non-zero initial error x1(0) enters Δ̂ as a step of
    /// g²·x1(0)/V^N, a large kick.
    pub fn reset_bumpless(&mut self, x1: &Vector3<T>, x2: &Vector3<T>) {
        self.state = ObserverState {
            q1: x2 - self.settings.g_obs_rad_s.component_mul(x1),
            q2: *x1,
        };
        self.integrator.reset();
    }

    /// Eq. 33: the compensation input u_dist = λ·(V^N)⁻¹·(x1 − q2), rad²/s².
    /// Zero when the observer is disabled.
    #[inline]
    pub fn compensation(&self, x1: &Vector3<T>) -> Vector3<T> {
        if self.settings.enabled {
            -self.estimate(x1)
        } else {
            Vector3::zeros()
        }
    }

    /// Eq. 30: the estimate Δ̂ = G(s)·Δ = g²·(V^N)⁻¹·(x1 − q2), in the units of u.
    /// Tracked whether or not the compensation is enabled.
    #[inline]
    pub fn estimate(&self, x1: &Vector3<T>) -> Vector3<T> {
        self.g_sq_over_v.component_mul(&(x1 - self.state.q2))
    }

    /// Eq. 30 within the anti-windup bound: Δ̂ clipped to ±`delta_max`
    /// (a NaN component to 0), and whether any component was clipped.
    #[inline(always)]
    pub fn bounded_estimate(&self, x1: &Vector3<T>) -> (Vector3<T>, bool) {
        let mut est = self.estimate(x1);
        let mut limited = false;
        for i in 0..3 {
            if !(est[i].abs() <= self.delta_max[i]) {
                limited = true;
                est[i] = clip(est[i], self.delta_max[i]);
            }
        }
        (est, limited)
    }

    /// Anti-windup by back-calculation: on every axis where the estimate at
    /// `x1` lies beyond its bound, sets the state to the one that holds the
    /// estimate at `delta_hat` (the bound) and still, as
    /// [`DisturbanceObserver::reset_bumpless`] does for Δ̂ = 0: with
    /// e = (V^N/g²)·Δ̂, q2 = x1 − e and q1 = x2 − g·x1 − g·e, so Δ̂ = `delta_hat`
    /// and dΔ̂/dt = 0. Call it with the clipped estimate of
    /// [`DisturbanceObserver::bounded_estimate`] before the update. The
    /// estimate then leaves the bound as soon as the disturbance falls below
    /// it, following G(s) from there; without it the states run on past the
    /// bound and hold the estimate there long after.
    #[inline]
    pub fn hold_estimate(&mut self, x1: &Vector3<T>, x2: &Vector3<T>, delta_hat: &Vector3<T>) {
        let raw = self.estimate(x1);
        let g = &self.settings.g_obs_rad_s;
        let mut held = false;
        for i in 0..3 {
            if !(raw[i].abs() <= self.delta_max[i]) {
                let e = self.v_over_g_sq[i] * delta_hat[i];
                self.state.q2[i] = x1[i] - e;
                self.state.q1[i] = x2[i] - g[i] * x1[i] - g[i] * e;
                held = true;
            }
        }
        if held {
            self.integrator.reset();
        }
    }

    /// The right-hand side of eqs. 31–32 for held inputs x1 and u.
    #[inline(always)]
    fn derivative(
        &self,
        s: &ObserverState<T>,
        x1: &Vector3<T>,
        u: &Vector3<T>,
    ) -> ObserverState<T> {
        let g = &self.settings.g_obs_rad_s;
        let two = T::lit(2.0);
        ObserverState {
            q1: -g.component_mul(&s.q1) - self.g_sq.component_mul(x1)
                + self.settings.v_nominal.component_mul(u),
            q2: -g.component_mul(&s.q2) + g.component_mul(x1) * two + s.q1,
        }
    }

    /// Advances q1, q2 over `h_s` seconds with x1 and the applied input
    /// `u_applied` held (eqs. 31–32, stepped as [`ObserverSettings::discretization`]).
    #[inline(always)]
    pub fn update(&mut self, x1: &Vector3<T>, u_applied: &Vector3<T>, h_s: T) {
        let rk4 = match self.settings.discretization {
            Discretization::AdamsBashforth2 => {
                let mut integrator = self.integrator;
                let next = integrator.step(&self.state, h_s, |s| self.derivative(s, x1, u_applied));
                self.integrator = integrator;
                self.state = next;
                self.clamp_q1();
                return;
            }
            Discretization::RungeKutta4 => true,
            Discretization::Euler => false,
        };
        if h_s != self.map.h_s {
            self.map = StepMap::new(&self.settings, h_s, rk4);
        }
        self.state = self.map.apply(&self.state, x1, u_applied);
        self.clamp_q1();
    }

    /// |q1_i| ≤ q1_max_i.
    #[inline(always)]
    fn clamp_q1(&mut self) {
        for i in 0..3 {
            self.state.q1[i] = clamp_abs(self.state.q1[i], self.q1_max[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn observer(method: Discretization, g: f64, v: f64) -> DisturbanceObserver<f64> {
        DisturbanceObserver::new(ObserverSettings {
            g_obs_rad_s: Vector3::repeat(g),
            v_nominal: Vector3::repeat(v),
            discretization: method,
            enabled: true,
        })
        .unwrap()
    }

    #[test]
    fn compensation_is_minus_estimate_and_zero_when_disabled() {
        let mut obs = observer(Discretization::Euler, 2.0, 0.5);
        obs.update(
            &Vector3::new(0.1, 0.0, 0.0),
            &Vector3::new(1.0, 2.0, 3.0),
            0.01,
        );
        let x1 = Vector3::new(0.2, -0.1, 0.05);
        assert_eq!(obs.compensation(&x1), -obs.estimate(&x1));
        // eq. 33 written out: lambda V^-1 (x1 - q2)
        let expected = -(x1 - obs.state().q2) * (4.0 / 0.5);
        assert!((obs.compensation(&x1) - expected).norm() < 1e-12);
        let mut s = *obs.settings();
        s.enabled = false;
        let off = DisturbanceObserver::new(s).unwrap();
        assert_eq!(off.compensation(&x1), Vector3::zeros());
    }

    #[test]
    fn bumpless_start_gives_zero_estimate() {
        let mut obs = observer(Discretization::RungeKutta4, 3.0, 2.0);
        let x1 = Vector3::new(-0.0174, 0.0174, 0.0);
        obs.reset_bumpless(&x1, &Vector3::zeros());
        assert_eq!(obs.estimate(&x1), Vector3::zeros());
        // With x1 constant and u = 0 (a vehicle at rest) the estimate stays zero.
        for _ in 0..100 {
            obs.update(&x1, &Vector3::zeros(), 0.01);
        }
        assert!(obs.estimate(&x1).norm() < 1e-12);
    }

    #[test]
    fn held_estimate_unwinds_at_once_when_the_disturbance_falls() {
        // x1 = 0, u = -Delta: the observer's input is Delta (eq. 26). Delta = 10
        // for 2 s, beyond the bound 1, then 0. Held at the bound with the
        // state at rest there, the estimate leaves the bound on the first
        // step or two after the fall and follows G(s) from it: (1 + g t)·e^(-g t).
        for method in [
            Discretization::Euler,
            Discretization::RungeKutta4,
            Discretization::AdamsBashforth2,
        ] {
            let g = 5.0;
            let mut obs = observer(method, g, 2.2e-6);
            obs.set_limits(Vector3::repeat(1.0), Vector3::repeat(1e9));
            let (x1, x2) = (Vector3::zeros(), Vector3::zeros());
            let h = 1e-3;
            let mut at_bound = 0;
            for k in 0..4000 {
                let delta = if k < 2000 { 10.0 } else { 0.0 };
                let (est, limited) = obs.bounded_estimate(&x1);
                assert!(est.iter().all(|e| e.abs() <= 1.0), "{method:?} {k}");
                if limited {
                    at_bound = k;
                    obs.hold_estimate(&x1, &x2, &est);
                    // The raw estimate of the held state is the bound.
                    assert!((obs.estimate(&x1) - est).norm() < 1e-9);
                }
                if k > 2000 {
                    let t = (k - 2000) as f64 * h;
                    let expected = (1.0 + g * t) * (-g * t).exp();
                    assert!(
                        (est[0] - expected).abs() < 5e-3,
                        "{method:?} t = {t}: {} vs {expected}",
                        est[0]
                    );
                }
                obs.update(&x1, &Vector3::repeat(-delta), h);
            }
            // Euler's first step from rest changes Δ̂ only at second order.
            assert!(
                (2000..=2001).contains(&at_bound),
                "{method:?}: last at the bound on step {at_bound}"
            );
        }
    }

    #[test]
    fn q1_is_clamped_after_every_update() {
        for method in [Discretization::RungeKutta4, Discretization::AdamsBashforth2] {
            let mut obs = observer(method, 2.0, 1.0);
            obs.set_limits(Vector3::repeat(1e300), Vector3::new(0.5, 1.0, 2.0));
            for _ in 0..100 {
                obs.update(&Vector3::repeat(-50.0), &Vector3::repeat(1e3), 0.01);
            }
            assert_eq!(obs.state().q1, Vector3::new(0.5, 1.0, 2.0), "{method:?}");
        }
    }

    /// dΔ̂/dt = (g²/V^N)·(ẋ1 − q̇2) with ẋ1 = x2: zero when q̇2 = x2.
    fn estimate_rate(
        obs: &DisturbanceObserver<f64>,
        x1: &Vector3<f64>,
        x2: &Vector3<f64>,
        u: &Vector3<f64>,
    ) -> Vector3<f64> {
        let q2_dot = obs.derivative(obs.state(), x1, u).q2;
        obs.g_sq_over_v.component_mul(&(x2 - q2_dot))
    }

    #[test]
    fn bumpless_start_and_held_estimate_are_at_rest_at_any_error() {
        let mut obs = DisturbanceObserver::new(ObserverSettings {
            g_obs_rad_s: Vector3::new(1.0, 2.0, 5.0),
            v_nominal: Vector3::new(2.2e-6, 2.2e-6, 6.1e-9),
            discretization: Discretization::RungeKutta4,
            enabled: true,
        })
        .unwrap();
        let x1 = Vector3::new(0.02, -0.01, 0.03);
        let x2 = Vector3::new(-0.5, 0.25, 0.75);
        let u = Vector3::new(1e4, -2e4, 3e5);
        obs.reset_bumpless(&x1, &x2);
        // q2 = x1 and q1 = x2 − g·x1: Δ̂ = 0 and q̇2 = x2, whatever u (q̇2 has no u).
        assert_eq!(obs.state().q2, x1);
        assert_eq!(obs.estimate(&x1), Vector3::zeros());
        assert!(estimate_rate(&obs, &x1, &x2, &u).amax() < 1e-9);
        // Held at Δ̂ = (±)D beyond the bound D on every axis.
        let bound = Vector3::new(1e3, 2e3, 3e5);
        obs.set_limits(bound, Vector3::repeat(1e9));
        assert_eq!(
            (*obs.delta_max(), *obs.q1_max()),
            (bound, Vector3::repeat(1e9))
        );
        let x1_far = x1 * 2.0;
        let (held, limited) = obs.bounded_estimate(&x1_far);
        assert!(limited);
        assert_eq!(held.abs(), bound);
        obs.hold_estimate(&x1_far, &x2, &held);
        let est = obs.estimate(&x1_far);
        assert!(
            (est - held).amax() <= 1e-9 * bound.amax(),
            "{est} vs {held}"
        );
        let rate = estimate_rate(&obs, &x1_far, &x2, &u);
        assert!(rate.amax() <= 1e-6 * bound.amax(), "dΔ̂/dt = {rate}");
    }

    #[test]
    fn reset_zeroes_the_state_and_restarts_adams_bashforth_with_euler() {
        let mut ab = observer(Discretization::AdamsBashforth2, 2.0, 0.5);
        let mut eu = observer(Discretization::Euler, 2.0, 0.5);
        let (x1, u) = (Vector3::new(0.1, -0.2, 0.3), Vector3::new(1.0, 2.0, -3.0));
        for _ in 0..3 {
            ab.update(&x1, &u, 0.01);
        }
        ab.reset();
        let zero = Vector3::zeros();
        assert_eq!((ab.state().q1, ab.state().q2), (zero, zero));
        ab.update(&x1, &u, 0.01);
        eu.update(&x1, &u, 0.01);
        // The same Euler step, staged or through the one-step map: equal to rounding.
        let (a, e) = (ab.state(), eu.state());
        assert!(
            (a.q1 - e.q1).amax() + (a.q2 - e.q2).amax() < 1e-15,
            "{a:?} vs {e:?}"
        );
        // A new observer has no limits: the largest finite values.
        let fresh = observer(Discretization::Euler, 2.0, 0.5);
        assert_eq!(*fresh.delta_max(), Vector3::repeat(f64::MAX));
        assert_eq!(*fresh.q1_max(), Vector3::repeat(f64::MAX));
    }

    #[test]
    fn invalid_settings_name_their_field() {
        let e = DisturbanceObserver::new(ObserverSettings {
            g_obs_rad_s: Vector3::new(1.0, 0.0, 5.0),
            v_nominal: Vector3::repeat(1.0),
            discretization: Discretization::Euler,
            enabled: true,
        })
        .unwrap_err();
        assert_eq!((e.field, e.index), ("observer.g_obs_rad_s", Some(1)));
        let e = DisturbanceObserver::new(ObserverSettings {
            g_obs_rad_s: Vector3::repeat(1.0),
            v_nominal: Vector3::new(1.0, 1.0, f64::INFINITY),
            discretization: Discretization::Euler,
            enabled: true,
        })
        .unwrap_err();
        assert_eq!((e.field, e.index), ("observer.v_nominal", Some(2)));
    }

    #[test]
    fn one_step_map_equals_the_staged_method() {
        // The cached linear map must reproduce the staged Euler and RK4 steps
        // (same held inputs, same h), up to rounding.
        for method in [Discretization::Euler, Discretization::RungeKutta4] {
            let settings = ObserverSettings {
                g_obs_rad_s: Vector3::new(1.0, 2.0, 40.0),
                v_nominal: Vector3::new(2.2e-6, 2.2e-6, 6.1e-9),
                discretization: method,
                enabled: true,
            };
            let mut obs = DisturbanceObserver::new(settings).unwrap();
            let mut staged = Integrator::<f64, ObserverState<f64>>::new(method);
            let mut reference = *obs.state();
            for k in 0..500 {
                let t = f64::from(k) * 1e-3;
                let h = if k < 250 { 1e-3 } else { 2.5e-3 };
                let x1 = Vector3::new(0.1 * t.sin(), -0.05 * t.cos(), 0.02 * t);
                let u = Vector3::new(4e4 * t.cos(), -3e4, 1e6 * t.sin());
                obs.update(&x1, &u, h);
                reference = staged.step(&reference, h, |s| obs.derivative(s, &x1, &u));
                let scale = reference.q1.norm() + reference.q2.norm();
                let diff =
                    (obs.state().q1 - reference.q1).norm() + (obs.state().q2 - reference.q2).norm();
                assert!(
                    diff <= 1e-13 * scale,
                    "{method:?} step {k}: {diff} vs {scale}"
                );
            }
        }
    }
}
