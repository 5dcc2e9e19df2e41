//! The external disturbance w(t) of eqs. 4, 13 and 48, as a sum of components
//! that can be evaluated at any time (RK4 stages call it between samples).
//!
//! | component | w(t) per axis j |
//! |---|---|
//! | `sine` | A_j·sin(ω_j·t + φ_j); eq. 48 is A = (70, 60, 5000), ω = (1.2, 1.2, 0.5) rad/s, φ = 0 |
//! | `constant` | c_j |
//! | `step` | 0 for t < t_step, c_j for t ≥ t_step |
//! | `gust` | first-order Gauss–Markov (Dryden-style) coloured noise, exact discretisation x_{k+1} = e^{−h/τ_j}·x_k + σ_j·√(1 − e^{−2h/τ_j})·n_k, x_0 ~ N(0, σ_j²), linearly interpolated |
//! | `series` | a time series, linearly interpolated, held at its ends |
//!
//! Where w enters (PAPER-NOTES, "Units of w(t)"): with [`Entry::Input`] (the
//! default and the paper presets) w is added to the attitude input before the
//! true input gain, the plant sees V·(u + w) and w is in rad²/s²; with
//! [`Entry::Torque`] w is a body torque in N·m as eq. 13 reads (J⁻¹w). Eq. 13
//! taken literally puts 70 N·m on J_xx = 0.0358 kg·m² (≈ 2000 rad/s²), far
//! beyond the rotors; the paper's Fig. 15 (Δ̂ ≈ w) only holds for `input`.
//! This module only produces the numbers; the caller applies them.

use hexadob_design::error::Num;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::error::{
    require_each, require_finite, require_non_negative, require_positive, SimError,
};

/// Most samples a single gust component may hold per axis (bounds memory: 10⁷ samples ≈ 80 MB per axis).
pub const MAX_GUST_SAMPLES: usize = 10_000_000;

/// Most memory the precomputed tables of one run's disturbance may take together, bytes
/// (256 MiB): the gusts' samples (3 axes × 8 bytes per sample) and the loaded series (32
/// bytes per row). Checked when the scenario is validated (gusts) and when the series are
/// loaded, before any run: [`DisturbanceSettings::check_table_budget`].
pub const MAX_TABLE_BYTES: u64 = 256 << 20;

/// Where the disturbance enters the plant (PAPER-NOTES, "Units of w(t)").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Entry {
    /// Added to the attitude input u before the true input gain: the plant sees V·(u + w); w in rad²/s².
    #[default]
    Input,
    /// Added as a body torque, eq. 13 literally (J⁻¹w in Ω̇); w in N·m.
    Torque,
}

/// One sinusoid per axis, `[[disturbance.sine]]`.
///
/// TOML keys: `amplitude` (required; rad²/s² or N·m per [`Entry`]),
/// `frequency_rad_s` (required), `phase_rad` (default [0, 0, 0]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SineSpec {
    /// Amplitude A per axis (φ, θ, ψ), in the units of the entry point.
    #[serde(deserialize_with = "crate::toml_input::sine_amplitude")]
    pub amplitude: [f64; 3],
    /// Angular frequency ω per axis, rad/s.
    #[serde(deserialize_with = "crate::toml_input::sine_frequency_rad_s")]
    pub frequency_rad_s: [f64; 3],
    /// Phase φ per axis, rad (default 0).
    #[serde(deserialize_with = "crate::toml_input::sine_phase_rad", default)]
    pub phase_rad: [f64; 3],
}

impl SineSpec {
    /// Eq. 48: w = (70 sin 1.2t, 60 sin 1.2t, 5000 sin 0.5t).
    pub fn eq48() -> Self {
        Self {
            amplitude: [70.0, 60.0, 5000.0],
            frequency_rad_s: [1.2, 1.2, 0.5],
            phase_rad: [0.0; 3],
        }
    }

    /// The value A·sin(ω·t + φ) per axis.
    pub fn value(&self, t_s: f64) -> Vector3<f64> {
        Vector3::from_fn(|j, _| {
            self.amplitude[j] * (self.frequency_rad_s[j] * t_s + self.phase_rad[j]).sin()
        })
    }

    fn validate_at(&self, prefix: &str) -> Result<(), SimError> {
        require_each(
            &format!("{prefix}.amplitude"),
            &self.amplitude,
            require_finite,
        )?;
        require_each(
            &format!("{prefix}.frequency_rad_s"),
            &self.frequency_rad_s,
            require_finite,
        )?;
        require_each(
            &format!("{prefix}.phase_rad"),
            &self.phase_rad,
            require_finite,
        )
    }
}

/// A constant per axis, `[[disturbance.constant]]`. TOML key: `value` (required).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantSpec {
    /// The constant per axis, in the units of the entry point.
    #[serde(deserialize_with = "crate::toml_input::constant_value")]
    pub value: [f64; 3],
}

/// A step per axis, `[[disturbance.step]]`: 0 before `time_s`, `value` from `time_s` on.
/// TOML keys: `time_s`, `value` (both required).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepSpec {
    /// Time of the step, s.
    pub time_s: f64,
    /// Value after the step per axis, in the units of the entry point.
    #[serde(deserialize_with = "crate::toml_input::step_value")]
    pub value: [f64; 3],
}

impl StepSpec {
    /// 0 for t < `time_s`, `value` for t ≥ `time_s`.
    pub fn value(&self, t_s: f64) -> Vector3<f64> {
        if t_s >= self.time_s {
            Vector3::from(self.value)
        } else {
            Vector3::zeros()
        }
    }
}

fn default_sample_period_s() -> f64 {
    0.01
}

/// First-order Gauss–Markov coloured noise per axis, `[[disturbance.gust]]`.
///
/// TOML keys: `std_dev` (required; stationary standard deviation σ per axis),
/// `correlation_time_s` (required; τ per axis, > 0), `seed` (default 0),
/// `sample_period_s` (default 0.01). Two gusts with the same seed are
/// identical up to their σ and τ; give each its own seed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GustSpec {
    /// Stationary standard deviation σ per axis, in the units of the entry point.
    #[serde(deserialize_with = "crate::toml_input::gust_std_dev")]
    pub std_dev: [f64; 3],
    /// Correlation time τ per axis, s (autocorrelation e^{−|s|/τ}).
    #[serde(deserialize_with = "crate::toml_input::gust_correlation_time_s")]
    pub correlation_time_s: [f64; 3],
    /// Seed of the ChaCha8 generator (default 0); axis j uses stream j.
    #[serde(default)]
    pub seed: u64,
    /// Grid spacing h of the generated samples, s (default 0.01).
    #[serde(default = "default_sample_period_s")]
    pub sample_period_s: f64,
}

impl GustSpec {
    fn validate_at(&self, prefix: &str) -> Result<(), SimError> {
        require_each(
            &format!("{prefix}.std_dev"),
            &self.std_dev,
            require_non_negative,
        )?;
        require_each(
            &format!("{prefix}.correlation_time_s"),
            &self.correlation_time_s,
            require_positive,
        )?;
        require_positive(&format!("{prefix}.sample_period_s"), self.sample_period_s)
    }
}

/// A time series read from a file, `[[disturbance.series]]`. TOML key: `file`
/// (required; CSV with header `t_s,w_phi,w_theta,w_psi`, loaded by the caller).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeriesSpec {
    /// Path of the CSV file, as written in the scenario.
    pub file: String,
}

/// The scenario file's `[disturbance]` section.
///
/// TOML keys (all optional): `entry` = `"input"` (default) | `"torque"`, and
/// arrays of tables `[[disturbance.sine]]`, `[[disturbance.constant]]`,
/// `[[disturbance.step]]`, `[[disturbance.gust]]`, `[[disturbance.series]]`
/// (each default empty). No component means w = 0.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DisturbanceSettings {
    /// Where w enters the plant (default `input`).
    pub entry: Entry,
    /// Sinusoids.
    pub sine: Vec<SineSpec>,
    /// Constants.
    pub constant: Vec<ConstantSpec>,
    /// Steps.
    pub step: Vec<StepSpec>,
    /// Gauss–Markov gusts.
    pub gust: Vec<GustSpec>,
    /// Time series files.
    pub series: Vec<SeriesSpec>,
}

impl DisturbanceSettings {
    /// Eq. 48 as a single sine, entering at the input (the paper presets).
    pub fn eq48() -> Self {
        Self {
            sine: vec![SineSpec::eq48()],
            ..Self::default()
        }
    }

    /// Checks every component; errors are named `disturbance.<list>[i].<field>`.
    pub fn validate(&self) -> Result<(), SimError> {
        self.validate_at("disturbance")
    }

    /// Bytes of the gusts' precomputed samples for a run of `horizon_s` seconds (3 axes ×
    /// 8 bytes × (⌈horizon/h⌉ + 1) samples per gust, as [`GaussMarkovGust::new`] makes them).
    /// Fails as the gust itself would for one beyond [`MAX_GUST_SAMPLES`].
    pub fn gust_table_bytes(&self, horizon_s: f64) -> Result<f64, SimError> {
        let mut bytes = 0.0;
        for (i, g) in self.gust.iter().enumerate() {
            let n = GaussMarkovGust::samples_for(g, horizon_s, &format!("disturbance.gust[{i}]"))?;
            bytes += 24.0 * n as f64;
        }
        Ok(bytes)
    }

    /// Fails, naming the figures, if the gusts' tables for `horizon_s` plus `series_bytes`
    /// of loaded series exceed [`MAX_TABLE_BYTES`] (or a gust alone its sample limit).
    pub fn check_table_budget(&self, horizon_s: f64, series_bytes: u64) -> Result<(), SimError> {
        let gusts = self.gust_table_bytes(horizon_s)?;
        let total = gusts + series_bytes as f64;
        if total.is_nan() || total > MAX_TABLE_BYTES as f64 {
            let mib = |b: f64| Num(b / f64::from(1u32 << 20));
            return Err(SimError::invalid(
                "disturbance",
                format!(
                    "its precomputed tables would take {} MiB ({} gust(s): {} MiB for a {} s run; \
                     series: {} MiB), above the budget of {} MiB; use a longer \
                     gust sample_period_s, fewer components or a shorter run",
                    mib(total),
                    self.gust.len(),
                    mib(gusts),
                    Num(horizon_s),
                    mib(series_bytes as f64),
                    mib(MAX_TABLE_BYTES as f64)
                ),
            ));
        }
        Ok(())
    }

    /// As [`DisturbanceSettings::validate`], naming fields `<prefix>.<list>[i].<field>`.
    pub fn validate_at(&self, prefix: &str) -> Result<(), SimError> {
        for (i, s) in self.sine.iter().enumerate() {
            s.validate_at(&format!("{prefix}.sine[{i}]"))?;
        }
        for (i, c) in self.constant.iter().enumerate() {
            require_each(
                &format!("{prefix}.constant[{i}].value"),
                &c.value,
                require_finite,
            )?;
        }
        for (i, s) in self.step.iter().enumerate() {
            require_finite(&format!("{prefix}.step[{i}].time_s"), s.time_s)?;
            require_each(
                &format!("{prefix}.step[{i}].value"),
                &s.value,
                require_finite,
            )?;
        }
        for (i, g) in self.gust.iter().enumerate() {
            g.validate_at(&format!("{prefix}.gust[{i}]"))?;
        }
        for (i, s) in self.series.iter().enumerate() {
            if s.file.trim().is_empty() {
                return Err(SimError::invalid(
                    format!("{prefix}.series[{i}].file"),
                    "must name a file, got an empty string",
                ));
            }
        }
        Ok(())
    }
}

/// Gauss–Markov coloured noise generated on a grid, linearly interpolated.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussMarkovGust {
    sample_period_s: f64,
    /// Samples per axis at t = k·h, k = 0..n.
    samples: [Vec<f64>; 3],
}

impl GaussMarkovGust {
    /// Generates the samples on t = 0, h, 2h, … up to at least `horizon_s`.
    ///
    /// Axis j draws from ChaCha8 (seed `spec.seed`, stream j) with
    /// [`StandardNormal`]: x_0 = σ·n_0 (the stationary law), then
    /// x_{k+1} = a·x_k + σ·√(1 − a²)·n_{k+1}, a = e^{−h/τ}. Errors name `gust.<field>`.
    pub fn new(spec: &GustSpec, horizon_s: f64) -> Result<Self, SimError> {
        Self::new_at(spec, horizon_s, "gust")
    }

    /// The number of samples per axis for `horizon_s` (at least two, so that interpolation
    /// always has an interval), or an error naming `<prefix>.sample_period_s` beyond
    /// [`MAX_GUST_SAMPLES`].
    fn samples_for(spec: &GustSpec, horizon_s: f64, prefix: &str) -> Result<usize, SimError> {
        spec.validate_at(prefix)?;
        require_non_negative("horizon_s", horizon_s)?;
        let h = spec.sample_period_s;
        let intervals = (horizon_s / h).ceil();
        if intervals.is_nan() || intervals >= MAX_GUST_SAMPLES as f64 {
            return Err(SimError::invalid(
                format!("{prefix}.sample_period_s"),
                format!(
                    "must give at most {MAX_GUST_SAMPLES} samples over the horizon of {} s, got {} (that is {} samples)",
                    Num(horizon_s),
                    Num(h),
                    Num(intervals)
                ),
            ));
        }
        Ok((intervals as usize).max(1) + 1)
    }

    fn new_at(spec: &GustSpec, horizon_s: f64, prefix: &str) -> Result<Self, SimError> {
        let n = Self::samples_for(spec, horizon_s, prefix)?;
        let h = spec.sample_period_s;
        let samples = std::array::from_fn(|j| {
            let sigma = spec.std_dev[j];
            let a = (-h / spec.correlation_time_s[j]).exp();
            let drive = sigma * (1.0 - a * a).sqrt();
            let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
            rng.set_stream(j as u64);
            let mut xs = Vec::with_capacity(n);
            let n0: f64 = StandardNormal.sample(&mut rng);
            let mut x = sigma * n0;
            xs.push(x);
            for _ in 1..n {
                let nk: f64 = StandardNormal.sample(&mut rng);
                x = a * x + drive * nk;
                xs.push(x);
            }
            xs
        });
        Ok(Self {
            sample_period_s: h,
            samples,
        })
    }

    /// The grid spacing h, s.
    pub fn sample_period_s(&self) -> f64 {
        self.sample_period_s
    }

    /// The generated samples of axis `axis` (0, 1, 2 = φ, θ, ψ) at t = k·h; empty for another axis.
    pub fn samples(&self, axis: usize) -> &[f64] {
        self.samples.get(axis).map_or(&[], |s| s.as_slice())
    }

    /// Linear interpolation between grid samples; the first sample before t = 0,
    /// the last after the grid ends.
    pub fn value(&self, t_s: f64) -> Vector3<f64> {
        let n = self.samples[0].len();
        let pos = t_s / self.sample_period_s;
        Vector3::from_fn(|j, _| {
            let xs = &self.samples[j];
            if pos.is_nan() || pos <= 0.0 {
                xs[0]
            } else if pos >= (n - 1) as f64 {
                xs[n - 1]
            } else {
                let k = (pos.floor() as usize).min(n - 2);
                let frac = pos - k as f64;
                xs[k] + (xs[k + 1] - xs[k]) * frac
            }
        })
    }
}

pub use crate::series::{TimeSeries, SERIES_CSV_HEADER};

/// One term of the sum.
#[derive(Debug, Clone, PartialEq)]
enum Component {
    Sine(SineSpec),
    Constant(Vector3<f64>),
    Step(StepSpec),
    Gust(GaussMarkovGust),
    Series(TimeSeries),
}

impl Component {
    fn value(&self, t_s: f64) -> Vector3<f64> {
        match self {
            Component::Sine(s) => s.value(t_s),
            Component::Constant(c) => *c,
            Component::Step(s) => s.value(t_s),
            Component::Gust(g) => g.value(t_s),
            Component::Series(s) => s.value(t_s),
        }
    }
}

/// The runtime disturbance: w(t) = Σ components, and where it enters.
#[derive(Debug, Clone, PartialEq)]
pub struct Disturbance {
    entry: Entry,
    components: Vec<Component>,
}

impl Default for Disturbance {
    /// No disturbance (w = 0), entering at the input.
    fn default() -> Self {
        Self {
            entry: Entry::Input,
            components: Vec::new(),
        }
    }
}

impl Disturbance {
    /// Builds the disturbance of `settings` for a run of `horizon_s` seconds
    /// (gusts are generated up to it and held after).
    ///
    /// `series_data` are the loaded `settings.series` files, in the same order.
    /// Fails if the settings do not validate, the horizon is negative or not
    /// finite, or the series count differs.
    pub fn build(
        settings: &DisturbanceSettings,
        horizon_s: f64,
        series_data: &[TimeSeries],
    ) -> Result<Self, SimError> {
        settings.validate()?;
        require_non_negative("horizon_s", horizon_s)?;
        if series_data.len() != settings.series.len() {
            return Err(SimError::SeriesCountMismatch {
                expected: settings.series.len(),
                got: series_data.len(),
            });
        }
        settings.check_table_budget(
            horizon_s,
            series_data.iter().map(TimeSeries::table_bytes).sum(),
        )?;
        let mut components = Vec::new();
        components.extend(settings.sine.iter().copied().map(Component::Sine));
        components.extend(
            settings
                .constant
                .iter()
                .map(|c| Component::Constant(Vector3::from(c.value))),
        );
        components.extend(settings.step.iter().copied().map(Component::Step));
        for (i, g) in settings.gust.iter().enumerate() {
            let gust = GaussMarkovGust::new_at(g, horizon_s, &format!("disturbance.gust[{i}]"))?;
            components.push(Component::Gust(gust));
        }
        components.extend(series_data.iter().cloned().map(Component::Series));
        Ok(Self {
            entry: settings.entry,
            components,
        })
    }

    /// Where w enters the plant.
    pub fn entry(&self) -> Entry {
        self.entry
    }

    /// True if there is no component (w ≡ 0).
    pub fn is_empty(&self) -> bool {
        self.components.is_empty()
    }

    /// w(t), summed over the components; units per [`Disturbance::entry`].
    pub fn value(&self, t_s: f64) -> Vector3<f64> {
        self.components
            .iter()
            .fold(Vector3::zeros(), |acc, c| acc + c.value(t_s))
    }

    /// Precomputes what [`Disturbance::fill_stages`] needs to evaluate w at
    /// the `count` equally spaced times t_k + m·`dt_grid_s`, m = 0..count, of
    /// controller steps t_k = k·`step_s` (the RK4 stage times of one step).
    pub fn stage_sampler(&self, step_s: f64, dt_grid_s: f64, count: usize) -> StageSampler {
        let mut sines = Vec::new();
        for c in &self.components {
            if let Component::Sine(s) = c {
                let rotation = |dt: f64| {
                    let mut sin = [0.0; 3];
                    let mut cos = [1.0; 3];
                    for j in 0..3 {
                        (sin[j], cos[j]) = (s.frequency_rad_s[j] * dt).sin_cos();
                    }
                    (sin, cos)
                };
                let offset = |dt: f64| {
                    let (sin, cos) = rotation(dt);
                    StageOffset {
                        a_sin: std::array::from_fn(|j| s.amplitude[j] * sin[j]),
                        a_cos: std::array::from_fn(|j| s.amplitude[j] * cos[j]),
                    }
                };
                let (step_sin, step_cos) = rotation(step_s);
                sines.push(SinePhasor {
                    spec: *s,
                    offsets: (0..count).map(|m| offset(m as f64 * dt_grid_s)).collect(),
                    step_sin,
                    step_cos,
                    at_sin: [0.0; 3],
                    at_cos: [1.0; 3],
                });
            }
        }
        StageSampler {
            step_s,
            dt_grid_s,
            count,
            only_sines: self
                .components
                .iter()
                .all(|c| matches!(c, Component::Sine(_))),
            sines,
            at_step: None,
        }
    }

    /// Fills `out[m]` with w(t_k + m·dt_grid) for m = 0..count at step `k`
    /// (t_k = k·step_s), as [`Disturbance::value`] would up to rounding.
    ///
    /// Sines are evaluated from their phasor (sin, cos)(ω·t_k + φ) by angle
    /// addition, sin(a + b) = sin a·cos b + cos a·sin b, with the offsets of
    /// the stages. When `k` follows the previous call's step the phasor is
    /// rotated by ω·step_s instead of being evaluated afresh; it is evaluated
    /// exactly every [`StageSampler::RESYNC_STEPS`] steps and whenever `k`
    /// jumps, so rounding cannot accumulate (the drift stays below about
    /// 10⁻¹³ of the amplitude).
    pub fn fill_stages(&self, sampler: &mut StageSampler, k: u64, out: &mut [Vector3<f64>]) {
        let n = sampler.count.min(out.len());
        let out = &mut out[..n];
        let t_k_s = k as f64 * sampler.step_s;
        // Sines are added below (the first one assigns when there is nothing else).
        let mut assign = sampler.only_sines;
        if !assign {
            for (m, o) in out.iter_mut().enumerate() {
                *o = Vector3::zeros();
                let t = t_k_s + m as f64 * sampler.dt_grid_s;
                for c in &self.components {
                    if !matches!(c, Component::Sine(_)) {
                        *o += c.value(t);
                    }
                }
            }
        }
        if assign && sampler.sines.is_empty() {
            // No component at all: w = 0.
            out.fill(Vector3::zeros());
        }
        let rotate = sampler.at_step.is_some_and(|prev| prev + 1 == k)
            && k % StageSampler::RESYNC_STEPS != 0;
        sampler.at_step = Some(k);
        for sine in &mut sampler.sines {
            // (sin, cos)(ω·t_k + φ) per axis.
            if rotate {
                let (s0, c0) = (sine.at_sin, sine.at_cos);
                let (sr, cr) = (&sine.step_sin, &sine.step_cos);
                for j in 0..3 {
                    sine.at_sin[j] = s0[j] * cr[j] + c0[j] * sr[j];
                    sine.at_cos[j] = c0[j] * cr[j] - s0[j] * sr[j];
                }
            } else {
                for j in 0..3 {
                    let angle = sine.spec.frequency_rad_s[j] * t_k_s + sine.spec.phase_rad[j];
                    (sine.at_sin[j], sine.at_cos[j]) = angle.sin_cos();
                }
            }
            // A·sin(ω·(t_k + m·Δ) + φ) = sin(·)·A·cos(ω·m·Δ) + cos(·)·A·sin(ω·m·Δ).
            let (sk, ck) = (&sine.at_sin, &sine.at_cos);
            let value = |offset: &StageOffset| {
                Vector3::new(
                    sk[0] * offset.a_cos[0] + ck[0] * offset.a_sin[0],
                    sk[1] * offset.a_cos[1] + ck[1] * offset.a_sin[1],
                    sk[2] * offset.a_cos[2] + ck[2] * offset.a_sin[2],
                )
            };
            let stages = out.iter_mut().zip(&sine.offsets);
            if assign {
                stages.for_each(|(o, offset)| *o = value(offset));
            } else {
                stages.for_each(|(o, offset)| *o += value(offset));
            }
            assign = false;
        }
    }
}

/// A·(sin, cos)(ω·m·Δ) per axis for one stage m.
#[derive(Debug, Clone, Copy, PartialEq)]
struct StageOffset {
    a_sin: [f64; 3],
    a_cos: [f64; 3],
}

/// One sine component's phasor for [`Disturbance::fill_stages`].
#[derive(Debug, Clone, PartialEq)]
struct SinePhasor {
    spec: SineSpec,
    /// Per stage m: A·(sin, cos)(ω·m·Δ) per axis.
    offsets: Vec<StageOffset>,
    /// (sin, cos)(ω·step) per axis.
    step_sin: [f64; 3],
    step_cos: [f64; 3],
    /// (sin, cos)(ω·t_k + φ) per axis at the last step filled.
    at_sin: [f64; 3],
    at_cos: [f64; 3],
}
/// State of [`Disturbance::fill_stages`]: stage offsets and sine phasors.
#[derive(Debug, Clone, PartialEq)]
pub struct StageSampler {
    step_s: f64,
    dt_grid_s: f64,
    count: usize,
    only_sines: bool,
    sines: Vec<SinePhasor>,
    /// The step the phasors belong to; `None` before the first call.
    at_step: Option<u64>,
}

impl StageSampler {
    /// Steps between exact re-evaluations of the sine phasors.
    pub const RESYNC_STEPS: u64 = 1024;

    /// The controller period, s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }

    /// The grid spacing, s.
    pub fn dt_grid_s(&self) -> f64 {
        self.dt_grid_s
    }

    /// Number of stage times.
    pub fn count(&self) -> usize {
        self.count
    }
}
