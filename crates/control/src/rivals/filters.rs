//! The discrete filters the rival controllers fly with, each written from
//! the equations of the autopilot it comes from.
//!
//! | filter | from | form |
//! |---|---|---|
//! | [`Px4LowPass2p`] | PX4 `math::LowPassFilter2p` (`IMU_GYRO_CUTOFF`) | 2nd-order Butterworth, bilinear transform with pre-warping, direct form II |
//! | [`AlphaFilter`] | PX4 `AlphaFilter` (`IMU_DGYRO_CUTOFF`, `MC_YAW_TQ_CUTOFF`) | 1st order, y ← y + α(x − y), α = dt/(dt + τ), τ = 1/(2π f_c) |
//! | [`PprzLowPass2`] | Paparazzi `Butterworth2LowPass` (`filters/low_pass_filter.h`) | 2nd order, Q = 0.7071, K = T/(2τ) (no pre-warping), direct form I |
//! | [`PprzLowPass1`] | Paparazzi `FirstOrderLowPass` | 1st order, bilinear: y = (x + x₋ + (c − 1)·y₋)/(1 + c), c = 2τ/T |
//!
//! Coefficients are formed in `f64` from the sample rate and rounded to the
//! working type once; PX4 and Paparazzi form them in `float`, which differs
//! by the rounding of the coefficients only. All filters work on 3-vectors
//! (one per body axis) with shared coefficients, or on six rotors.

use crate::Real;
use core::f64::consts::PI;
use nalgebra::SVector;

/// PX4's second-order Butterworth low-pass (`LowPassFilter2p`), per component.
///
/// With f_r = f_s/f_c, Ω = tan(π/f_r), c = 1 + 2cos(π/4)·Ω + Ω²:
/// b₀ = Ω²/c, b₁ = 2b₀, b₂ = b₀, a₁ = 2(Ω² − 1)/c, a₂ = (1 − 2cos(π/4)·Ω + Ω²)/c, and
/// w₀ = x − a₁w₁ − a₂w₂, y = b₀w₀ + b₁w₁ + b₂w₂ (direct form II). A cutoff of
/// 0 or at/above the Nyquist frequency disables the filter (y = x), as in PX4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Px4LowPass2p<T: Real, const N: usize> {
    b0: T,
    b1: T,
    b2: T,
    a1: T,
    a2: T,
    enabled: bool,
    w1: SVector<T, N>,
    w2: SVector<T, N>,
}

impl<T: Real, const N: usize> Px4LowPass2p<T, N> {
    /// A filter for `sample_hz` and `cutoff_hz` with zero state.
    pub fn new(sample_hz: f64, cutoff_hz: f64) -> Self {
        let mut f = Self {
            b0: T::one(),
            b1: T::zero(),
            b2: T::zero(),
            a1: T::zero(),
            a2: T::zero(),
            enabled: false,
            w1: SVector::zeros(),
            w2: SVector::zeros(),
        };
        let usable = sample_hz.is_finite()
            && cutoff_hz.is_finite()
            && sample_hz > 0.0
            && cutoff_hz > 0.0
            && cutoff_hz < sample_hz / 2.0;
        if usable {
            let fr = sample_hz / cutoff_hz;
            let ohm = libm::tan(PI / fr);
            let cos = libm::cos(PI / 4.0);
            let c = 1.0 + 2.0 * cos * ohm + ohm * ohm;
            let b0 = ohm * ohm / c;
            let coefficients = [
                b0,
                2.0 * b0,
                b0,
                2.0 * (ohm * ohm - 1.0) / c,
                (1.0 - 2.0 * cos * ohm + ohm * ohm) / c,
            ];
            if coefficients.iter().all(|x| x.is_finite()) {
                f.b0 = T::lit(coefficients[0]);
                f.b1 = T::lit(coefficients[1]);
                f.b2 = T::lit(coefficients[2]);
                f.a1 = T::lit(coefficients[3]);
                f.a2 = T::lit(coefficients[4]);
                f.enabled = true;
            }
        }
        f
    }

    /// Whether the filter filters (false: it passes its input through).
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// One sample in, one out.
    #[inline]
    pub fn apply(&mut self, x: &SVector<T, N>) -> SVector<T, N> {
        if !self.enabled {
            return *x;
        }
        let w0 = x - self.w1 * self.a1 - self.w2 * self.a2;
        let y = w0 * self.b0 + self.w1 * self.b1 + self.w2 * self.b2;
        self.w2 = self.w1;
        self.w1 = w0;
        y
    }

    /// Sets the state to the steady state of a constant input `x`
    /// (w = x/(1 + a₁ + a₂)) and returns the filtered `x` (= `x`), as PX4's `reset`.
    pub fn reset(&mut self, x: &SVector<T, N>) -> SVector<T, N> {
        if self.enabled {
            let w = x / (T::one() + self.a1 + self.a2);
            self.w1 = w;
            self.w2 = w;
        }
        self.apply(x)
    }
}

/// PX4's first-order `AlphaFilter` with a cutoff frequency: τ = 1/(2π f_c),
/// α = dt/(dt + τ) for each sample interval dt, y ← y + α·(x − y).
/// A cutoff of 0 gives τ = 0 and α = 1 (no filtering), as in PX4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AlphaFilter<T: Real, const N: usize> {
    time_constant_s: f64,
    /// (dt the α below was formed for, α).
    alpha: (T, T),
    state: SVector<T, N>,
}

impl<T: Real, const N: usize> AlphaFilter<T, N> {
    /// A filter with cutoff `cutoff_hz` (≤ 0: pass-through) and zero state.
    pub fn new(cutoff_hz: f64) -> Self {
        let time_constant_s = if cutoff_hz > 0.0 && cutoff_hz.is_finite() {
            1.0 / (2.0 * PI * cutoff_hz)
        } else {
            0.0
        };
        Self {
            time_constant_s,
            alpha: (-T::one(), T::one()),
            state: SVector::zeros(),
        }
    }

    /// α for the sample interval `dt_s` (cached for the last interval used).
    #[inline]
    fn alpha(&mut self, dt_s: T) -> T {
        if dt_s != self.alpha.0 {
            let dt = dt_s.to_f64();
            let denominator = self.time_constant_s + dt;
            let a = if denominator > f64::from(f32::EPSILON) {
                dt / denominator
            } else {
                1.0
            };
            self.alpha = (dt_s, T::lit(a));
        }
        self.alpha.1
    }

    /// One sample `x` after an interval `dt_s`.
    #[inline]
    pub fn update(&mut self, x: &SVector<T, N>, dt_s: T) -> SVector<T, N> {
        let a = self.alpha(dt_s);
        self.state += (x - self.state) * a;
        self.state
    }

    /// Sets the state.
    pub fn reset(&mut self, x: &SVector<T, N>) {
        self.state = *x;
    }

    /// The current output.
    pub fn state(&self) -> &SVector<T, N> {
        &self.state
    }
}

/// Paparazzi's second-order Butterworth low-pass (`Butterworth2LowPass`,
/// i.e. `SecondOrderLowPass` with Q = 0.7071), per component.
///
/// τ = 1/(2π f_c), K = T/(2τ), p = K² + K/Q + 1: a₀ = 2(K² − 1)/p,
/// a₁ = (K² − K/Q + 1)/p, b₀ = K²/p, b₁ = 2b₀, and
/// y = b₀x + b₁x₋₁ + b₀x₋₂ − a₀y₋₁ − a₁y₋₂ (direct form I). Paparazzi keeps
/// the last two outputs, and its INDI differentiates them:
/// ẏ ≈ (y₀ − y₋₁)/T ([`PprzLowPass2::difference`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PprzLowPass2<T: Real, const N: usize> {
    a0: T,
    a1: T,
    b0: T,
    b1: T,
    /// Inputs x₋₁, x₋₂.
    i: [SVector<T, N>; 2],
    /// Outputs y₀ (newest), y₋₁.
    o: [SVector<T, N>; 2],
}

impl<T: Real, const N: usize> PprzLowPass2<T, N> {
    /// Paparazzi's Q of a Butterworth section, as written in its source
    /// (0.7071, not 1/√2: the port keeps Paparazzi's rounding).
    #[allow(clippy::approx_constant)]
    pub const Q: f64 = 0.7071;

    /// A filter of cutoff `cutoff_hz` for sample period `sample_period_s`,
    /// with every history value at `value` (Paparazzi's `init`).
    pub fn new(cutoff_hz: f64, sample_period_s: f64, value: SVector<T, N>) -> Self {
        let tau = 1.0 / (2.0 * PI * cutoff_hz);
        let k = sample_period_s / (2.0 * tau);
        let poly = k * k + k / Self::Q + 1.0;
        let b0 = k * k / poly;
        Self {
            a0: T::lit(2.0 * (k * k - 1.0) / poly),
            a1: T::lit((k * k - k / Self::Q + 1.0) / poly),
            b0: T::lit(b0),
            b1: T::lit(2.0 * b0),
            i: [value; 2],
            o: [value; 2],
        }
    }

    /// One sample in, the newest output out.
    #[inline]
    pub fn update(&mut self, x: &SVector<T, N>) -> SVector<T, N> {
        let out = x * self.b0 + self.i[0] * self.b1 + self.i[1] * self.b0
            - self.o[0] * self.a0
            - self.o[1] * self.a1;
        self.i[1] = self.i[0];
        self.i[0] = *x;
        self.o[1] = self.o[0];
        self.o[0] = out;
        out
    }

    /// Sets every history value to `value`.
    pub fn reset(&mut self, value: &SVector<T, N>) {
        self.i = [*value; 2];
        self.o = [*value; 2];
    }

    /// New coefficients for another cutoff or sample period, keeping the history.
    pub fn retune(&mut self, cutoff_hz: f64, sample_period_s: f64) {
        let fresh = Self::new(cutoff_hz, sample_period_s, SVector::zeros());
        self.a0 = fresh.a0;
        self.a1 = fresh.a1;
        self.b0 = fresh.b0;
        self.b1 = fresh.b1;
    }

    /// The newest output y₀.
    pub fn output(&self) -> &SVector<T, N> {
        &self.o[0]
    }

    /// y₀ − y₋₁: multiplied by the sample rate, Paparazzi's finite-difference derivative.
    pub fn difference(&self) -> SVector<T, N> {
        self.o[0] - self.o[1]
    }
}

/// Paparazzi's first-order low-pass (`FirstOrderLowPass`, bilinear
/// transform of 1/(τs + 1)): c = 2τ/T, y = (x + x₋₁ + (c − 1)·y₋₁)/(1 + c),
/// with its own cutoff per component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PprzLowPass1<T: Real, const N: usize> {
    /// (c − 1)/(1 + c) per component.
    feedback: SVector<T, N>,
    /// 1/(1 + c) per component.
    gain: SVector<T, N>,
    last_in: SVector<T, N>,
    last_out: SVector<T, N>,
}

impl<T: Real, const N: usize> PprzLowPass1<T, N> {
    /// A filter of cutoffs `cutoff_hz` (τ = 1/(2π f_c)) for `sample_period_s`,
    /// starting at `value`.
    pub fn new(cutoff_hz: &SVector<f64, N>, sample_period_s: f64, value: SVector<T, N>) -> Self {
        let mut f = Self {
            feedback: SVector::zeros(),
            gain: SVector::zeros(),
            last_in: value,
            last_out: value,
        };
        f.retune(cutoff_hz, sample_period_s);
        f
    }

    /// New coefficients for other cutoffs or another sample period, keeping the history.
    pub fn retune(&mut self, cutoff_hz: &SVector<f64, N>, sample_period_s: f64) {
        for i in 0..N {
            let tau = 1.0 / (2.0 * PI * cutoff_hz[i]);
            let c = 2.0 * tau / sample_period_s;
            self.feedback[i] = T::lit((c - 1.0) / (1.0 + c));
            self.gain[i] = T::lit(1.0 / (1.0 + c));
        }
    }

    /// One sample in, one out.
    #[inline]
    pub fn update(&mut self, x: &SVector<T, N>) -> SVector<T, N> {
        let out = (x + self.last_in).component_mul(&self.gain)
            + self.last_out.component_mul(&self.feedback);
        self.last_in = *x;
        self.last_out = out;
        out
    }

    /// Sets input and output history to `value`.
    pub fn reset(&mut self, value: &SVector<T, N>) {
        self.last_in = *value;
        self.last_out = *value;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    /// |H(e^{jωT})| of a biquad b(z)/a(z) at frequency f.
    fn gain(b: [f64; 3], a: [f64; 3], f_hz: f64, fs_hz: f64) -> f64 {
        let w = 2.0 * PI * f_hz / fs_hz;
        let eval = |c: [f64; 3]| {
            let re = c[0] + c[1] * w.cos() + c[2] * (2.0 * w).cos();
            let im = -(c[1] * w.sin() + c[2] * (2.0 * w).sin());
            (re * re + im * im).sqrt()
        };
        eval(b) / eval(a)
    }

    #[test]
    fn px4_biquad_is_minus_3db_at_cutoff_and_unity_at_dc() {
        let f: Px4LowPass2p<f64, 1> = Px4LowPass2p::new(400.0, 40.0);
        let b = [f.b0, f.b1, f.b2];
        let a = [1.0, f.a1, f.a2];
        // Pre-warped bilinear Butterworth: exactly 1/sqrt(2) at f_c, 1 at DC.
        assert!((gain(b, a, 40.0, 400.0) - 0.5f64.sqrt()).abs() < 1e-12);
        assert!((gain(b, a, 0.0, 400.0) - 1.0).abs() < 1e-12);
        let off: Px4LowPass2p<f64, 1> = Px4LowPass2p::new(400.0, 200.0);
        assert!(!off.enabled());
    }

    #[test]
    fn px4_reset_is_a_steady_state() {
        let mut f: Px4LowPass2p<f64, 1> = Px4LowPass2p::new(1000.0, 30.0);
        let x = Vector1::new(2.5);
        assert!((f.reset(&x)[0] - 2.5).abs() < 1e-12);
        for _ in 0..10 {
            assert!((f.apply(&x)[0] - 2.5).abs() < 1e-12);
        }
    }

    #[test]
    fn alpha_filter_step_is_dt_over_dt_plus_tau() {
        let mut f: AlphaFilter<f64, 1> = AlphaFilter::new(2.0);
        let tau = 1.0 / (4.0 * PI);
        let y = f.update(&Vector1::new(1.0), 0.0025)[0];
        assert!((y - 0.0025 / (0.0025 + tau)).abs() < 1e-15);
        let mut pass: AlphaFilter<f64, 1> = AlphaFilter::new(0.0);
        assert_eq!(pass.update(&Vector1::new(3.0), 0.01)[0], 3.0);
    }

    #[test]
    #[allow(clippy::approx_constant)] // Paparazzi's literal Q = 0.7071
    fn pprz_second_order_matches_its_difference_equation() {
        let t = 1.0 / 512.0;
        let mut f: PprzLowPass2<f64, 1> = PprzLowPass2::new(20.0, t, Vector1::new(0.0));
        let tau = 1.0 / (2.0 * PI * 20.0);
        let k = t / (2.0 * tau);
        let p = k * k + k / 0.7071 + 1.0;
        let (a0, a1, b0) = (
            2.0 * (k * k - 1.0) / p,
            (k * k - k / 0.7071 + 1.0) / p,
            k * k / p,
        );
        // Unit step, written out: y0 = b0, y1 = b0 + 2 b0 - a0 y0, y2 = 4 b0 - a0 y1 - a1 y0.
        let y0 = b0;
        let y1 = 3.0 * b0 - a0 * y0;
        let y2 = 4.0 * b0 - a0 * y1 - a1 * y0;
        let one = Vector1::new(1.0);
        assert!((f.update(&one)[0] - y0).abs() < 1e-15);
        assert!((f.update(&one)[0] - y1).abs() < 1e-15);
        assert!((f.update(&one)[0] - y2).abs() < 1e-15);
        assert!((f.difference()[0] - (y2 - y1)).abs() < 1e-15);
        // DC gain 1: (b0 + 2 b0 + b0) / (1 + a0 + a1) = 1.
        assert!((4.0 * b0 / (1.0 + a0 + a1) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn pprz_first_order_matches_bilinear_form() {
        let t = 0.002;
        let mut f: PprzLowPass1<f64, 1> =
            PprzLowPass1::new(&Vector1::new(10.0), t, Vector1::new(0.0));
        let c = 2.0 / (2.0 * PI * 10.0) / t;
        let y0 = 1.0 / (1.0 + c);
        let y1 = (2.0 + (c - 1.0) * y0) / (1.0 + c);
        assert!((f.update(&Vector1::new(1.0))[0] - y0).abs() < 1e-15);
        assert!((f.update(&Vector1::new(1.0))[0] - y1).abs() < 1e-15);
    }
}
