//! Discrete integrators for the observer (Remark 8).
//!
//! The observer's states obey a linear ODE ẋ = f(x, v) driven by inputs v
//! (x1 and the applied u) that the flight computer samples once per step and
//! holds over the step. The paper names three ways to step it:
//!
//! | [`Discretization`] | update | global order |
//! |---|---|---|
//! | `Euler` | x⁺ = x + h·f(x) | 1 |
//! | `RungeKutta4` | classical four-stage RK4, input held over the step | 4 |
//! | `AdamsBashforth2` | x⁺ = x + h·[(1 + h/2h₋)·fₖ − (h/2h₋)·fₖ₋₁], first step by Euler | 2 |
//!
//! The orders are those of the ODE for an input that is constant over each
//! step. A sampled input that varies adds the error of its reconstruction:
//! Euler and RK4 hold uₖ over [tₖ, tₖ₊₁) (zero-order hold), which delays it by
//! h/2, a phase lag of ω·h/2 at frequency ω; AB2 evaluates the derivative at
//! each sample and combines fₖ and fₖ₋₁, which extrapolates the input linearly
//! to mid-step, so it carries no such delay (its error stays O(h²)). AB2 uses
//! the variable-step form, so a changing `dt` stays second order; it needs
//! one stored derivative.

use crate::Real;

/// How the observer's ODE (eqs. 31, 32) is stepped on the flight computer (Remark 8).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Discretization {
    /// Forward Euler, first order.
    #[cfg_attr(feature = "serde", serde(rename = "euler"))]
    Euler,
    /// Classical fourth-order Runge–Kutta, input held over the step.
    #[default]
    #[cfg_attr(feature = "serde", serde(rename = "rk4"))]
    RungeKutta4,
    /// Two-step Adams–Bashforth, second order; its first step is taken by Euler.
    #[cfg_attr(feature = "serde", serde(rename = "ab2"))]
    AdamsBashforth2,
}

impl Discretization {
    /// The global order of accuracy for an input held over each step.
    pub const fn order(self) -> u32 {
        match self {
            Discretization::Euler => 1,
            Discretization::RungeKutta4 => 4,
            Discretization::AdamsBashforth2 => 2,
        }
    }

    /// Number of derivative evaluations per step.
    pub const fn evaluations_per_step(self) -> u32 {
        match self {
            Discretization::Euler | Discretization::AdamsBashforth2 => 1,
            Discretization::RungeKutta4 => 4,
        }
    }
}

/// A state that an integrator can advance: a point in a vector space.
pub trait OdeState<T>: Copy {
    /// Returns `self + h·dx`.
    fn axpy(&self, h: T, dx: &Self) -> Self;
}

impl<T: Real, const N: usize> OdeState<T> for nalgebra::SVector<T, N> {
    #[inline(always)]
    fn axpy(&self, h: T, dx: &Self) -> Self {
        self + dx * h
    }
}

/// A fixed-step integrator with the memory a multistep method needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Integrator<T: Real, S: OdeState<T>> {
    method: Discretization,
    /// (fₖ₋₁, hₖ₋₁) for Adams–Bashforth; `None` before the first step.
    previous: Option<(S, T)>,
}

impl<T: Real, S: OdeState<T>> Integrator<T, S> {
    /// A new integrator with no history.
    pub const fn new(method: Discretization) -> Self {
        Self {
            method,
            previous: None,
        }
    }

    /// The discretisation in use.
    pub const fn method(&self) -> Discretization {
        self.method
    }

    /// Forgets the stored derivative: the next AB2 step is an Euler step.
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// Advances `x` by `h` under ẋ = f(x) (inputs held inside `f`).
    #[inline]
    pub fn step(&mut self, x: &S, h: T, f: impl Fn(&S) -> S) -> S {
        match self.method {
            Discretization::Euler => x.axpy(h, &f(x)),
            Discretization::RungeKutta4 => {
                let half = h * T::lit(0.5);
                let k1 = f(x);
                let k2 = f(&x.axpy(half, &k1));
                let k3 = f(&x.axpy(half, &k2));
                let k4 = f(&x.axpy(h, &k3));
                let sixth = h / T::lit(6.0);
                let third = h / T::lit(3.0);
                x.axpy(sixth, &k1)
                    .axpy(third, &k2)
                    .axpy(third, &k3)
                    .axpy(sixth, &k4)
            }
            Discretization::AdamsBashforth2 => {
                let fk = f(x);
                let next = match self.previous {
                    Some((f_prev, h_prev)) if h_prev > T::zero() => {
                        let beta = h / (T::lit(2.0) * h_prev);
                        x.axpy(h * (T::one() + beta), &fk)
                            .axpy(-(h * beta), &f_prev)
                    }
                    _ => x.axpy(h, &fk),
                };
                self.previous = Some((fk, h));
                next
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// Harmonic oscillator: exact solution cos/sin.
    fn error_at_1s(method: Discretization, n: usize) -> f64 {
        let mut integ = Integrator::<f64, Vector2<f64>>::new(method);
        let mut x = Vector2::new(1.0, 0.0);
        let h = 1.0 / n as f64;
        for _ in 0..n {
            x = integ.step(&x, h, |s| Vector2::new(s[1], -s[0]));
        }
        ((x[0] - 1.0_f64.cos()).powi(2) + (x[1] + 1.0_f64.sin()).powi(2)).sqrt()
    }

    #[test]
    fn each_method_converges_at_its_order() {
        for method in [
            Discretization::Euler,
            Discretization::RungeKutta4,
            Discretization::AdamsBashforth2,
        ] {
            let e1 = error_at_1s(method, 40);
            let e2 = error_at_1s(method, 80);
            let observed = (e1 / e2).log2();
            let expected = f64::from(method.order());
            assert!(
                (observed - expected).abs() < 0.25,
                "{method:?}: observed order {observed}, expected {expected}"
            );
        }
    }

    #[test]
    fn ab2_first_step_is_euler_and_reset_forgets() {
        let f = |s: &Vector2<f64>| Vector2::new(s[1], -s[0]);
        let x0 = Vector2::new(1.0, 0.0);
        let mut ab = Integrator::new(Discretization::AdamsBashforth2);
        let mut eu = Integrator::new(Discretization::Euler);
        assert_eq!(ab.step(&x0, 0.1, f), eu.step(&x0, 0.1, f));
        let _ = ab.step(&x0, 0.1, f);
        ab.reset();
        assert_eq!(ab.step(&x0, 0.1, f), eu.step(&x0, 0.1, f));
    }

    #[test]
    fn evaluations_per_step_counts_the_calls_of_f() {
        for method in [
            Discretization::Euler,
            Discretization::RungeKutta4,
            Discretization::AdamsBashforth2,
        ] {
            let mut integ = Integrator::<f64, Vector2<f64>>::new(method);
            assert_eq!(integ.method(), method);
            let calls = core::cell::Cell::new(0u32);
            let f = |s: &Vector2<f64>| {
                calls.set(calls.get() + 1);
                Vector2::new(s[1], -s[0])
            };
            let mut x = Vector2::new(1.0, 0.0);
            for _ in 0..3 {
                x = integ.step(&x, 0.1, f);
            }
            assert_eq!(calls.get(), 3 * method.evaluations_per_step(), "{method:?}");
        }
    }

    /// Hand-worked, ẋ = −x from x₀ = 1: an Euler step of h₀ = 0.1 gives
    /// x₁ = 0.9; then h₁ = 0.2, β = h₁/(2h₀) = 1 and
    /// x₂ = x₁ + h₁·[(1 + β)·(−x₁) − β·(−x₀)] = 0.9 + 0.2·(−1.8 + 1) = 0.74.
    #[test]
    fn ab2_variable_step_is_the_hand_worked_value() {
        let f = |s: &Vector2<f64>| -s;
        let mut ab = Integrator::new(Discretization::AdamsBashforth2);
        let x1 = ab.step(&Vector2::new(1.0, 2.0), 0.1, f);
        assert!((x1 - Vector2::new(0.9, 1.8)).norm() < 1e-15, "{x1}");
        let x2 = ab.step(&x1, 0.2, f);
        assert!((x2 - Vector2::new(0.74, 1.48)).norm() < 1e-15, "{x2}");
    }

    /// A zero-length step leaves no usable history (β = h/(2·0) would be
    /// infinite): the step after it is an Euler step, finite.
    #[test]
    fn ab2_after_a_zero_step_takes_an_euler_step() {
        let f = |s: &Vector2<f64>| Vector2::new(s[1], -s[0]);
        let x0 = Vector2::new(1.0, 0.5);
        let mut ab = Integrator::new(Discretization::AdamsBashforth2);
        let mut eu = Integrator::new(Discretization::Euler);
        assert_eq!(ab.step(&x0, 0.0, f), x0);
        assert_eq!(ab.step(&x0, 0.1, f), eu.step(&x0, 0.1, f));
    }
}
