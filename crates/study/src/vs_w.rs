//! Δ̂ against the external disturbance w (the paper's Figs. 15 and 18), computed from the
//! recorded samples as they stream past ([`VsWAccumulator`]): the rms of Δ̂ − w·scale and of
//! w·scale, and the same difference after a trailing moving average over [`SMOOTHING_S`] —
//! holding only the moving average's window, bit for bit the numbers the whole series gives.

use hexadob_sim::{Entry, Sample, Scenario};
use nalgebra::Vector3;
use std::collections::VecDeque;

/// The factor that puts w in the units of u (see [`VsW`]): 1 at the input,
/// 1/(J·V) of the true vehicle for a torque; `v_true` is the true input gain
/// s∘V of the scenario's vehicle.
pub fn w_scale(scenario: &Scenario, v_true: &Vector3<f64>) -> [f64; 3] {
    match scenario.disturbance.entry {
        Entry::Input => [1.0; 3],
        Entry::Torque => {
            let j = scenario
                .vehicle
                .scaled(&scenario.uncertainty.vehicle)
                .inertia_diag_kg_m2();
            std::array::from_fn(|i| 1.0 / (j[i] * v_true[i]))
        }
    }
}

/// Whether the scenario has an external disturbance w to compare Δ̂ with.
pub fn has_external_disturbance(scenario: &Scenario) -> bool {
    let d = &scenario.disturbance;
    !(d.sine.is_empty()
        && d.constant.is_empty()
        && d.step.is_empty()
        && d.gust.is_empty()
        && d.series.is_empty())
}

/// Δ̂ compared with the external disturbance w, from the recorded samples
/// (`timeseries.csv` columns `dhat_*` and `w_*`), per axis, in the units of u.
///
/// The paper's Figs. 15 and 18 compare Δ̂ with w itself. With w entering at
/// the input (the plant sees V·(u + w), V = s·V^N, s = 1.9) the true Δ of
/// eq. 26 is (s − 1)·u + s·w plus the nonlinear terms and −(V^N)⁻¹·r̈; a
/// loop that compensates Δ (u ≈ −Δ̂ ≈ −Δ) then has s·Δ ≈ s·w, i.e. Δ ≈ w:
/// the comparison is unscaled. With w a torque in N·m (`entry = "torque"`)
/// the same argument gives Δ ≈ w/(J·V) with the true J and V, so w is
/// compared in those units: `w_u = w·scale`, scale 1 for `input` and
/// 1/(J_true·V_true) per axis for `torque`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VsW {
    /// The factor that puts w in the units of u, per axis.
    pub scale: [f64; 3],
    /// √(mean (Δ̂ − w·scale)²) over the recorded samples.
    pub rms_dhat_minus_w: [f64; 3],
    /// √(mean (w·scale)²) over the recorded samples.
    pub rms_w: [f64; 3],
    /// As `rms_dhat_minus_w` after a trailing moving average over
    /// [`SMOOTHING_S`] of both signals: how far the low-frequency part of Δ̂
    /// is from w (informative; no verdict uses it).
    pub rms_smoothed_diff: [f64; 3],
}

/// Window of the moving average behind [`VsW::rms_smoothed_diff`], s.
pub const SMOOTHING_S: f64 = 0.2;

impl VsW {
    /// The comparison over `samples` with w scaled by `scale` (None when
    /// there are no samples).
    #[cfg(test)]
    pub fn of(samples: &[Sample], scale: [f64; 3]) -> Option<VsW> {
        let mut acc = VsWAccumulator::new(scale);
        for s in samples {
            acc.add(s);
        }
        acc.finish()
    }
}

/// [`VsW`] accumulated sample by sample, holding only the moving average's window.
///
/// The sums run in the samples' order with the operations of the whole-series formulas (x²
/// summed left to right from 0; the window's running sum adds the new value, then subtracts
/// the one leaving it), so the result equals them exactly. The window (the number of samples
/// in [`SMOOTHING_S`]) follows from the spacing of the first two samples: the first waits for
/// the second.
#[derive(Debug, Clone)]
pub struct VsWAccumulator {
    scale: [f64; 3],
    n: u64,
    sum_sq_diff: [f64; 3],
    sum_sq_w: [f64; 3],
    sum_sq_smoothed: [f64; 3],
    first: Option<Sample>,
    window: Option<Window>,
}

/// The moving averages' state: the last `len` values of Δ̂ and w·scale per axis and their
/// running sums.
#[derive(Debug, Clone)]
struct Window {
    len: usize,
    seen: usize,
    dhat: [VecDeque<f64>; 3],
    w: [VecDeque<f64>; 3],
    acc_dhat: [f64; 3],
    acc_w: [f64; 3],
}

/// Adds `x` to the running sum of the last `len` values in `ring`.
fn slide(acc: &mut f64, ring: &mut VecDeque<f64>, x: f64, len: usize) {
    *acc += x;
    ring.push_back(x);
    if ring.len() > len {
        if let Some(old) = ring.pop_front() {
            *acc -= old;
        }
    }
}

impl Window {
    fn new(len: usize) -> Self {
        let len = len.max(1);
        let ring = || VecDeque::with_capacity(len.min(1 << 16) + 1);
        Window {
            len,
            seen: 0,
            dhat: [ring(), ring(), ring()],
            w: [ring(), ring(), ring()],
            acc_dhat: [0.0; 3],
            acc_w: [0.0; 3],
        }
    }

    /// The moving averages of Δ̂ and w·scale on axis `i` after adding their next values.
    fn push(&mut self, i: usize, dhat: f64, w: f64) -> (f64, f64) {
        slide(&mut self.acc_dhat[i], &mut self.dhat[i], dhat, self.len);
        slide(&mut self.acc_w[i], &mut self.w[i], w, self.len);
        let count = (self.seen + 1).min(self.len) as f64;
        (self.acc_dhat[i] / count, self.acc_w[i] / count)
    }
}

impl VsWAccumulator {
    /// An empty accumulator for w scaled by `scale`.
    pub fn new(scale: [f64; 3]) -> Self {
        VsWAccumulator {
            scale,
            n: 0,
            sum_sq_diff: [0.0; 3],
            sum_sq_w: [0.0; 3],
            sum_sq_smoothed: [0.0; 3],
            first: None,
            window: None,
        }
    }

    /// Adds the next recorded sample.
    pub fn add(&mut self, s: &Sample) {
        if self.window.is_none() {
            match self.first.take() {
                None => {
                    self.first = Some(*s);
                    return;
                }
                Some(first) => {
                    self.start(s.t_s - first.t_s);
                    self.process(&first);
                }
            }
        }
        self.process(s);
    }

    fn start(&mut self, dt: f64) {
        let len = if dt > 0.0 {
            (SMOOTHING_S / dt).round() as usize
        } else {
            1
        };
        self.window = Some(Window::new(len));
    }

    fn process(&mut self, s: &Sample) {
        let Some(window) = self.window.as_mut() else {
            return;
        };
        self.n += 1;
        for i in 0..3 {
            let w = s.w[i] * self.scale[i];
            self.sum_sq_diff[i] += (s.delta_hat[i] - w).powi(2);
            self.sum_sq_w[i] += w.powi(2);
            let (dm, wm) = window.push(i, s.delta_hat[i], w);
            self.sum_sq_smoothed[i] += (dm - wm).powi(2);
        }
        window.seen += 1;
    }

    /// The comparison (None when no sample was added).
    pub fn finish(mut self) -> Option<VsW> {
        if self.window.is_none() {
            // A lone sample: its spacing is taken as SMOOTHING_S (a window of one).
            let first = self.first.take()?;
            self.start(SMOOTHING_S);
            self.process(&first);
        }
        let n = self.n as f64;
        Some(VsW {
            scale: self.scale,
            rms_dhat_minus_w: self.sum_sq_diff.map(|x| (x / n).sqrt()),
            rms_w: self.sum_sq_w.map(|x| (x / n).sqrt()),
            rms_smoothed_diff: self.sum_sq_smoothed.map(|x| (x / n).sqrt()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_scale_is_one_over_j_v() {
        let mut s = Scenario::default();
        let v = Vector3::new(2.0, 4.0, 8.0);
        assert_eq!(w_scale(&s, &v), [1.0; 3]);
        s.disturbance.entry = Entry::Torque;
        let j = s.vehicle.inertia_kg_m2;
        let k = w_scale(&s, &v);
        for i in 0..3 {
            assert!((k[i] * j[i] * v[i] - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn any_one_component_of_w_is_an_external_disturbance() {
        use hexadob_sim::disturbance::{
            ConstantSpec, DisturbanceSettings, GustSpec, SeriesSpec, SineSpec, StepSpec,
        };
        let mut s = Scenario {
            disturbance: DisturbanceSettings::default(),
            ..Scenario::default()
        };
        assert!(!has_external_disturbance(&s));
        let one_each: [fn(&mut DisturbanceSettings); 5] = [
            |d| d.sine.push(SineSpec::eq48()),
            |d| d.constant.push(ConstantSpec { value: [1.0; 3] }),
            |d| {
                d.step.push(StepSpec {
                    time_s: 1.0,
                    value: [1.0; 3],
                })
            },
            |d| {
                d.gust.push(GustSpec {
                    std_dev: [1.0; 3],
                    correlation_time_s: [1.0; 3],
                    seed: 0,
                    sample_period_s: 0.01,
                })
            },
            |d| {
                d.series.push(SeriesSpec {
                    file: "w.csv".into(),
                })
            },
        ];
        for add in one_each {
            let mut d = DisturbanceSettings::default();
            add(&mut d);
            s.disturbance = d;
            assert!(has_external_disturbance(&s), "{:?}", s.disturbance);
        }
    }

    /// The whole-series computation the accumulator replaced, kept as its reference.
    mod reference {
        use super::super::{VsW, SMOOTHING_S};
        use hexadob_sim::Sample;

        /// Trailing moving average over `n` samples (fewer at the start).
        pub fn moving_average(v: &[f64], n: usize) -> Vec<f64> {
            let n = n.max(1);
            let mut out = Vec::with_capacity(v.len());
            let mut acc = 0.0;
            for (i, x) in v.iter().enumerate() {
                acc += x;
                if i >= n {
                    acc -= v[i - n];
                }
                out.push(acc / (i + 1).min(n) as f64);
            }
            out
        }

        /// The comparison over the whole series at once (as computed before streaming).
        pub fn of_series(samples: &[Sample], scale: [f64; 3]) -> Option<VsW> {
            if samples.is_empty() {
                return None;
            }
            let n = samples.len() as f64;
            let rms = |value: &dyn Fn(&Sample) -> f64| {
                (samples.iter().map(|s| value(s).powi(2)).sum::<f64>() / n).sqrt()
            };
            let mut out = VsW {
                scale,
                rms_dhat_minus_w: std::array::from_fn(|i| {
                    rms(&|s| s.delta_hat[i] - s.w[i] * scale[i])
                }),
                rms_w: std::array::from_fn(|i| rms(&|s| s.w[i] * scale[i])),
                rms_smoothed_diff: [0.0; 3],
            };
            let dt = match samples {
                [a, b, ..] => b.t_s - a.t_s,
                _ => SMOOTHING_S,
            };
            let window = if dt > 0.0 {
                (SMOOTHING_S / dt).round() as usize
            } else {
                1
            };
            for (i, out_i) in out.rms_smoothed_diff.iter_mut().enumerate() {
                let dhat: Vec<f64> = samples.iter().map(|s| s.delta_hat[i]).collect();
                let w: Vec<f64> = samples.iter().map(|s| s.w[i] * scale[i]).collect();
                let (dm, wm) = (moving_average(&dhat, window), moving_average(&w, window));
                *out_i = (dm
                    .iter()
                    .zip(&wm)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
                    / n)
                    .sqrt();
            }
            Some(out)
        }
    }

    #[test]
    fn vs_w_compares_dhat_with_scaled_w_raw_and_smoothed() {
        // Δ̂ = 2·w plus an alternating ±1 (noise a moving average removes).
        let samples: Vec<Sample> = (0..1000)
            .map(|k| {
                let t = f64::from(k) * 1e-3;
                let w = (2.0 * t).sin();
                let noise = if k % 2 == 0 { 1.0 } else { -1.0 };
                Sample {
                    t_s: t,
                    eta_deg: [0.0; 3],
                    ref_deg: [0.0; 3],
                    err_deg: [0.0; 3],
                    u: [0.0; 3],
                    delta_hat: [2.0 * w + noise, 2.0 * w, 0.0],
                    delta: [0.0; 3],
                    w: [w; 3],
                    rotor_speed_rad_s: [0.0; 6].into(),
                }
            })
            .collect();
        let v = VsW::of(&samples, [2.0, 2.0, 1.0]).unwrap();
        assert!(v.rms_dhat_minus_w[1] < 1e-12);
        assert!((v.rms_dhat_minus_w[0] - 1.0).abs() < 1e-12);
        assert!(v.rms_smoothed_diff[0] < 0.05, "{:?}", v.rms_smoothed_diff);
        assert!((v.rms_dhat_minus_w[2] - v.rms_w[2]).abs() < 1e-12);
        assert!(VsW::of(&[], [1.0; 3]).is_none());
    }

    #[test]
    fn streaming_gives_the_whole_series_numbers_bit_for_bit() {
        let sample = |k: u32, dt: f64| {
            let t = f64::from(k) * dt;
            Sample {
                t_s: t,
                eta_deg: [0.0; 3],
                ref_deg: [0.0; 3],
                err_deg: [0.0; 3],
                u: [0.0; 3],
                delta_hat: [(3.1 * t).sin() * 7.0, (t * 0.37).cos(), 1e-3 * t],
                delta: [0.0; 3],
                w: [(2.9 * t).sin(), -0.5, (t * 11.0).sin() * 1e4],
                rotor_speed_rad_s: [0.0; 6].into(),
            }
        };
        let cases = [
            (0u32, 1e-3),
            (1, 1e-3),
            (2, 1e-3),
            (5000, 1e-3),
            (777, 0.05),
            (300, 1.0),
        ];
        for (count, dt) in cases {
            let samples: Vec<Sample> = (0..count).map(|k| sample(k, dt)).collect();
            let scale = [1.0, 0.37, 2.5e-3];
            let bits = |v: Option<VsW>| {
                v.map(|v| {
                    [v.rms_dhat_minus_w, v.rms_w, v.rms_smoothed_diff].map(|a| a.map(f64::to_bits))
                })
            };
            assert_eq!(
                bits(VsW::of(&samples, scale)),
                bits(reference::of_series(&samples, scale)),
                "{count} samples, dt {dt}"
            );
        }
    }
}
