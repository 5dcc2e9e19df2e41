//! The reference prefilter of eq. 47: r(s) = p(s)/(τs + 1)² per axis.
//!
//! The paper filters square waves p through 1/(s + 1)², i.e. τ = 1 s. With
//! a = −1/τ the filter is the critically damped second-order system
//!
//! ```text
//! d/dt [r, ṙ]ᵀ = [[0, 1], [−a², 2a]]·[r, ṙ]ᵀ + [0, a²]ᵀ·p,
//! r̈ = a²·(p − r) + 2a·ṙ.
//! ```
//!
//! It is stepped exactly for p held over the step (zero-order hold), not by
//! Euler: with e = exp(a·h),
//!
//! ```text
//! Φ(h) = e·[[1 − a·h, h], [−a²·h, 1 + a·h]],   Γ(h) = (I − Φ(h))·[1, 0]ᵀ,
//! ```
//!
//! (the fixed point of a constant p is r = p, ṙ = 0, which fixes Γ). The
//! coefficients are cached for the last step size used.
//!
//! Precision: at 1 kHz, Φ(h) − I is of order (h/τ)² ≈ 10⁻⁶, below f32's
//! resolution of 1. The update is therefore written as increments,
//! x⁺ = x + (Φ − I)·(x − x*), with Φ − I formed in double precision from
//! `expm1` once per step size and only then rounded to the working type, so an
//! f32 filter tracks the f64 one to rounding of the state itself.

use crate::error::{check_positive, SettingsError};
use crate::Real;
use nalgebra::Vector3;

/// The reference and its first two derivatives at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilteredReference<T: Real> {
    /// r, rad.
    pub r_rad: Vector3<T>,
    /// ṙ, rad/s.
    pub r_dot_rad_s: Vector3<T>,
    /// r̈, rad/s².
    pub r_ddot_rad_s2: Vector3<T>,
}

/// Exact-discretisation coefficients of one axis for one step size.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Coefficients<T: Real> {
    /// Φ₁₁ − 1.
    d11: Vector3<T>,
    /// Φ₁₂.
    phi12: Vector3<T>,
    /// Φ₂₁.
    phi21: Vector3<T>,
    /// Φ₂₂ − 1.
    d22: Vector3<T>,
}

/// Three independent critically damped reference filters (eq. 47).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prefilter<T: Real> {
    tau_s: Vector3<T>,
    /// a² per axis (a = −1/τ).
    a_sq: Vector3<T>,
    /// 2a per axis.
    two_a: Vector3<T>,
    r_rad: Vector3<T>,
    r_dot_rad_s: Vector3<T>,
    cached_h_s: T,
    coeffs: Coefficients<T>,
}

impl<T: Real> Prefilter<T> {
    /// A filter at rest (r = ṙ = 0) with time constants `tau_s` (s, positive;
    /// eq. 47 uses 1 s on every axis).
    pub fn new(tau_s: Vector3<T>) -> Result<Self, SettingsError> {
        check_positive("prefilter.time_constant_s", &tau_s)?;
        let zero = Vector3::zeros();
        Ok(Self {
            tau_s,
            a_sq: tau_s.map(|t| {
                let a = -T::one() / t;
                a * a
            }),
            two_a: tau_s.map(|t| T::lit(2.0) * (-T::one() / t)),
            r_rad: zero,
            r_dot_rad_s: zero,
            cached_h_s: -T::one(),
            coeffs: Coefficients {
                d11: zero,
                phi12: zero,
                phi21: zero,
                d22: zero,
            },
        })
    }

    /// The time constants τ, s.
    pub fn time_constant_s(&self) -> &Vector3<T> {
        &self.tau_s
    }

    /// Sets the filter state (e.g. r = current attitude, ṙ = 0 on arming).
    pub fn reset(&mut self, r_rad: Vector3<T>, r_dot_rad_s: Vector3<T>) {
        self.r_rad = r_rad;
        self.r_dot_rad_s = r_dot_rad_s;
    }

    /// The output (r, ṙ, r̈) at the current sample for input `p_rad`:
    /// r̈ = a²·(p − r) + 2a·ṙ.
    #[inline]
    pub fn output(&self, p_rad: &Vector3<T>) -> FilteredReference<T> {
        let mut r_ddot = Vector3::zeros();
        for i in 0..3 {
            r_ddot[i] =
                self.a_sq[i] * (p_rad[i] - self.r_rad[i]) + self.two_a[i] * self.r_dot_rad_s[i];
        }
        FilteredReference {
            r_rad: self.r_rad,
            r_dot_rad_s: self.r_dot_rad_s,
            r_ddot_rad_s2: r_ddot,
        }
    }

    /// Returns the output at the current sample, then advances the state
    /// exactly over `h_s` with `p_rad` held. A non-positive or non-finite
    /// `h_s` leaves the state unchanged.
    #[inline(always)]
    pub fn step(&mut self, p_rad: &Vector3<T>, h_s: T) -> FilteredReference<T> {
        let out = self.output(p_rad);
        if !(h_s > T::zero() && h_s.is_finite()) {
            return out;
        }
        if h_s != self.cached_h_s {
            self.coeffs = Self::coefficients(&self.tau_s, h_s);
            self.cached_h_s = h_s;
        }
        let c = &self.coeffs;
        for i in 0..3 {
            // Shift to the fixed point (p, 0): x - x* evolves by Phi alone.
            let dr = self.r_rad[i] - p_rad[i];
            let dv = self.r_dot_rad_s[i];
            self.r_rad[i] += c.d11[i] * dr + c.phi12[i] * dv;
            self.r_dot_rad_s[i] += c.phi21[i] * dr + c.d22[i] * dv;
        }
        out
    }

    fn coefficients(tau_s: &Vector3<T>, h: T) -> Coefficients<T> {
        let zero = Vector3::zeros();
        let mut c = Coefficients {
            d11: zero,
            phi12: zero,
            phi21: zero,
            d22: zero,
        };
        let h = h.to_f64();
        for i in 0..3 {
            let a = -1.0 / tau_s[i].to_f64();
            let ah = a * h;
            let e = libm::exp(ah);
            let em1 = libm::expm1(ah);
            // a·h·e → 0 as a·h → −∞, where e underflows to 0 first (a·h itself may be −∞:
            // a step far longer than τ).
            let ah_e = if e == 0.0 { 0.0 } else { ah * e };
            // Φ11 − 1 = e(1 − ah) − 1 = (e − 1) − ah·e; for small |ah| the two
            // terms cancel to −(ah)²/2 + ..., so use the series there.
            let d11 = if ah.abs() < 1e-2 {
                let x = ah;
                // e(1 − x) − 1 = −x²/2 − x³/3 − x⁴/8 − x⁵/30 − ...
                -x * x * (0.5 + x * (1.0 / 3.0 + x * (1.0 / 8.0 + x * (1.0 / 30.0 + x / 144.0))))
            } else {
                em1 - ah_e
            };
            // −a²·h·e, or −a·(a·h·e) where a²·h overflows (it cannot: |a·h·e| ≤ 1/e).
            let phi21 = -(a * a) * h * e;
            c.d11[i] = T::lit(d11);
            c.phi12[i] = T::lit(e * h);
            c.phi21[i] = T::lit(if phi21.is_finite() { phi21 } else { -a * ah_e });
            c.d22[i] = T::lit(em1 + ah_e);
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A step far longer than a short τ: a²·h and a·h overflow while e = exp(a·h) is 0,
    /// and ∞·0 made ṙ NaN (found by the `controller` fuzz target). The filter settles at
    /// the setpoint instead, and an ordinary τ on the other axes is unaffected.
    #[test]
    fn a_step_far_longer_than_tau_settles_finitely() {
        for (tau0, h) in [
            (1e-150, 1e10),
            (1e-150, 1e-3),
            (1e-300, 1e-3),
            (1e-5, 1e300),
        ] {
            let mut f = Prefilter::<f64>::new(Vector3::new(tau0, 1.0, 2.0)).unwrap();
            let p = Vector3::new(0.5, -0.25, 0.125);
            for _ in 0..3 {
                let out = f.step(&p, h);
                assert!(
                    out.r_rad.iter().all(|x: &f64| x.is_finite()),
                    "{tau0} {h}: {out:?}"
                );
                assert!(
                    out.r_dot_rad_s.iter().all(|x: &f64| x.is_finite()),
                    "{tau0} {h}: {out:?}"
                );
            }
            assert_eq!((f.r_rad[0], f.r_dot_rad_s[0]), (0.5, 0.0), "{tau0} {h}");
            assert!(
                f.r_rad.iter().all(|x: &f64| x.is_finite()),
                "{tau0} {h}: {:?}",
                f.r_rad
            );
        }
        // τ so short that a² overflows, with h/τ = 1/2 (e ≠ 0): ṙ(h) = (h/τ)/τ·e^(−h/τ) for a
        // unit step from rest, as the closed form gives.
        let (tau, h) = (1e-160, 5e-161);
        let mut f = Prefilter::<f64>::new(Vector3::new(tau, 1.0, 1.0)).unwrap();
        f.step(&Vector3::new(1.0, 0.0, 0.0), h);
        let want = h / tau / tau * (-h / tau).exp();
        assert!(
            (f.r_dot_rad_s[0] / want - 1.0).abs() < 1e-12,
            "{} vs {want}",
            f.r_dot_rad_s[0]
        );
    }

    /// Closed-form unit-step response of 1/(τs+1)²: 1 − (1 + t/τ)·e^(−t/τ).
    fn step_response(t: f64, tau: f64) -> (f64, f64, f64) {
        let e = (-t / tau).exp();
        let r = 1.0 - (1.0 + t / tau) * e;
        let r_dot = t / (tau * tau) * e;
        let r_ddot = (1.0 - t / tau) / (tau * tau) * e;
        (r, r_dot, r_ddot)
    }

    #[test]
    fn matches_closed_form_step_response_to_rounding() {
        let tau = Vector3::new(1.0, 0.5, 2.0);
        let mut f = Prefilter::new(tau).unwrap();
        let p = Vector3::repeat(1.0);
        let h = 0.01;
        for k in 0..=1000 {
            let t = k as f64 * h;
            let out = f.step(&p, h);
            for i in 0..3 {
                let (r, rd, rdd) = step_response(t, tau[i]);
                assert!((out.r_rad[i] - r).abs() < 1e-12, "r at t={t}");
                assert!((out.r_dot_rad_s[i] - rd).abs() < 1e-12, "r_dot at t={t}");
                assert!(
                    (out.r_ddot_rad_s2[i] - rdd).abs() < 1e-11,
                    "r_ddot at t={t}"
                );
            }
        }
    }

    #[test]
    fn exact_whatever_the_step_size() {
        // Exactness means two steps of h equal one step of 2h for held p.
        let mut a = Prefilter::new(Vector3::repeat(1.0)).unwrap();
        let mut b = a;
        let p = Vector3::new(0.3, -0.2, 0.5);
        a.step(&p, 0.2);
        a.step(&p, 0.2);
        b.step(&p, 0.4);
        let (oa, ob) = (a.output(&p), b.output(&p));
        assert!((oa.r_rad - ob.r_rad).norm() < 1e-15);
        assert!((oa.r_dot_rad_s - ob.r_dot_rad_s).norm() < 1e-15);
    }

    /// A step that is not positive and finite returns the current output and
    /// leaves the state (and the cached coefficients) as they were.
    #[test]
    fn a_step_not_positive_and_finite_changes_nothing() {
        let mut f = Prefilter::new(Vector3::new(1.0, 0.5, 2.0)).unwrap();
        let p = Vector3::new(0.3, -0.2, 0.5);
        f.step(&p, 0.01);
        let before = f;
        for h in [
            0.0,
            -0.01,
            -1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            let out = f.step(&p, h);
            assert_eq!(out, before.output(&p), "h = {h}");
            assert_eq!(
                (f.r_rad, f.r_dot_rad_s),
                (before.r_rad, before.r_dot_rad_s),
                "h = {h}"
            );
        }
    }

    /// `reset` sets (r, ṙ), which the next output reports with r̈ of eq. 47,
    /// and the filter keeps its time constants.
    #[test]
    fn reset_sets_the_state_the_output_reports() {
        let tau = Vector3::new(1.0, 0.5, 2.0);
        let mut f = Prefilter::<f64>::new(tau).unwrap();
        f.step(&Vector3::repeat(1.0), 0.1);
        let (r, r_dot) = (Vector3::new(0.1, -0.2, 0.3), Vector3::new(-1.0, 2.0, 0.5));
        f.reset(r, r_dot);
        let p = Vector3::new(0.5, 0.0, -0.5);
        let out = f.output(&p);
        assert_eq!((out.r_rad, out.r_dot_rad_s), (r, r_dot));
        for i in 0..3 {
            // r̈ = a²·(p − r) + 2a·ṙ with a = −1/τ.
            let a = -1.0 / tau[i];
            let want = a * a * (p[i] - r[i]) + 2.0 * a * r_dot[i];
            assert!((out.r_ddot_rad_s2[i] - want).abs() < 1e-12, "axis {i}");
        }
        assert_eq!(f.time_constant_s(), &tau);
    }

    /// Φ₁₁ − 1 = e^x·(1 − x) − 1 = Σ_{n≥2} (1 − n)·xⁿ/n! (x = a·h), summed to
    /// rounding: its terms fall fast for |x| ≤ 1/2.
    fn d11_reference(x: f64) -> f64 {
        let (mut term, mut sum) = (1.0, 0.0);
        for n in 1..=30 {
            term *= x / f64::from(n);
            if n >= 2 {
                sum += (1.0 - f64::from(n)) * term;
            }
        }
        sum
    }

    /// Φ₁₁ − 1 on each side of the switch at |a·h| = 10⁻²: below it the
    /// series (the closed form loses about 10⁻¹³ of it to cancellation at
    /// |a·h| = 2·10⁻³), from it on the closed form (the series, cut after x⁶,
    /// is off by x⁵/420 relative, 2·10⁻¹³ at the switch). Measured: 2·10⁻¹⁶
    /// at |a·h| ≤ 2·10⁻³, 8·10⁻¹⁵ at 5·10⁻³ (the series' x⁵/420), 3·10⁻¹⁵
    /// at 10⁻² and 2·10⁻².
    #[test]
    fn phi11_minus_one_is_accurate_on_both_sides_of_the_series_switch() {
        for x in [-1e-3, -2e-3, -5e-3, -1e-2, -2e-2, -0.5] {
            let c = Prefilter::<f64>::coefficients(&Vector3::new(1.0, 2.0, 0.5), -x);
            let want = d11_reference(x);
            let rel = (c.d11[0] / want - 1.0).abs();
            assert!(
                rel < 2e-14,
                "a·h = {x}: Φ₁₁ − 1 = {} vs {want}: {rel:e}",
                c.d11[0]
            );
        }
    }

    #[test]
    fn rejects_non_positive_time_constant() {
        let e = Prefilter::new(Vector3::new(1.0, 0.0, 1.0)).unwrap_err();
        assert_eq!((e.field, e.index), ("prefilter.time_constant_s", Some(1)));
    }
}
