//! Sensor models: what the controller measures of the attitude η (eq. 1) and
//! the body rate Ω (eq. 4).
//!
//! | quantity | model, at controller sample k |
//! |---|---|
//! | gyro | Ω̃_k = Ω(t_{k−N}) + b_g + σ_g ⊙ n_{k−N} |
//! | attitude | η̃_k = η(t_{k−N}) + σ_η ⊙ m_{k−N} |
//! | delay | N = `delay_samples` whole samples; for k < N the first sample (k = 0) is repeated |
//!
//! n, m are independent standard normal vectors (ChaCha8 seeded with `seed`,
//! [`StandardNormal`]); six normals are drawn every sample, gyro axes first,
//! whatever the settings, so the stream does not depend on which noises are
//! on. The paper assumes perfect measurement (Assumption 4: η is the output);
//! the defaults are perfect sensors. Noise is added to the Euler angles
//! without wrapping.

use std::collections::VecDeque;

use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::error::{require_each, require_finite, require_non_negative, SimError};

/// Largest `delay_samples` accepted (bounds the ring buffer's memory).
pub const MAX_DELAY_SAMPLES: u32 = 100_000;

/// Sensor imperfections. All default to zero: perfect, undelayed sensors.
///
/// TOML keys (all optional): `gyro_noise_std_rad_s` = [0, 0, 0],
/// `gyro_bias_rad_s` = [0, 0, 0], `attitude_noise_std_rad` = [0, 0, 0],
/// `delay_samples` = 0, `seed` = 0.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorSettings {
    /// Standard deviation of the white gyro noise per body axis, rad/s.
    #[serde(deserialize_with = "crate::toml_input::sensors_gyro_noise_std_rad_s")]
    pub gyro_noise_std_rad_s: [f64; 3],
    /// Constant gyro bias per body axis, rad/s.
    #[serde(deserialize_with = "crate::toml_input::sensors_gyro_bias_rad_s")]
    pub gyro_bias_rad_s: [f64; 3],
    /// Standard deviation of the white noise on (φ, θ, ψ), rad.
    #[serde(deserialize_with = "crate::toml_input::sensors_attitude_noise_std_rad")]
    pub attitude_noise_std_rad: [f64; 3],
    /// Delay of both measurements, in whole controller samples (≤ 100 000).
    pub delay_samples: u32,
    /// Seed of the noise generator.
    pub seed: u64,
}

impl SensorSettings {
    /// Checks noise levels are non-negative and finite, biases finite and the
    /// delay at most [`MAX_DELAY_SAMPLES`]; errors are named `sensors.<field>`.
    pub fn validate(&self) -> Result<(), SimError> {
        self.validate_at("sensors")
    }

    /// As [`SensorSettings::validate`], naming fields `<prefix>.<field>`.
    pub fn validate_at(&self, prefix: &str) -> Result<(), SimError> {
        require_each(
            &format!("{prefix}.gyro_noise_std_rad_s"),
            &self.gyro_noise_std_rad_s,
            require_non_negative,
        )?;
        require_each(
            &format!("{prefix}.gyro_bias_rad_s"),
            &self.gyro_bias_rad_s,
            require_finite,
        )?;
        require_each(
            &format!("{prefix}.attitude_noise_std_rad"),
            &self.attitude_noise_std_rad,
            require_non_negative,
        )?;
        if self.delay_samples > MAX_DELAY_SAMPLES {
            return Err(SimError::invalid(
                format!("{prefix}.delay_samples"),
                format!(
                    "must be at most {MAX_DELAY_SAMPLES}, got {}",
                    self.delay_samples
                ),
            ));
        }
        Ok(())
    }
}

/// One corrupted measurement.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sample {
    eta_rad: Vector3<f64>,
    omega_b_rad_s: Vector3<f64>,
}

/// The runtime sensors: noise, bias and delay, seeded and deterministic.
#[derive(Debug, Clone)]
pub struct Sensors {
    settings: SensorSettings,
    rng: ChaCha8Rng,
    /// The last `delay_samples + 1` measurements, oldest first.
    buffer: VecDeque<Sample>,
}

impl Sensors {
    /// Sensors with `settings`; fails if they do not validate.
    pub fn new(settings: &SensorSettings) -> Result<Self, SimError> {
        settings.validate()?;
        Ok(Self {
            settings: *settings,
            rng: ChaCha8Rng::seed_from_u64(settings.seed),
            buffer: VecDeque::with_capacity(settings.delay_samples as usize + 1),
        })
    }

    /// The settings in use.
    pub fn settings(&self) -> &SensorSettings {
        &self.settings
    }

    /// True when the sensors are perfect: no noise, no bias, no delay, so
    /// that [`Sensors::measure`] returns its arguments.
    pub fn is_perfect(&self) -> bool {
        let s = &self.settings;
        s.delay_samples == 0
            && s.gyro_noise_std_rad_s
                .iter()
                .chain(&s.attitude_noise_std_rad)
                .chain(&s.gyro_bias_rad_s)
                .all(|x| *x == 0.0)
    }

    /// One controller sample: takes the true (η, Ω) and returns the measured
    /// (η̃, Ω̃) of `delay_samples` samples ago (the first measurement while
    /// fewer have been taken).
    pub fn measure(
        &mut self,
        eta_rad: &Vector3<f64>,
        omega_b_rad_s: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let s = &self.settings;
        let noisy = s
            .gyro_noise_std_rad_s
            .iter()
            .chain(s.attitude_noise_std_rad.iter())
            .any(|x| *x != 0.0);
        // Without noise the draws would be multiplied by zero: skip them.
        let (gyro_noise, att_noise) = if noisy {
            let mut normal = || -> f64 { StandardNormal.sample(&mut self.rng) };
            (
                Vector3::new(normal(), normal(), normal()),
                Vector3::new(normal(), normal(), normal()),
            )
        } else {
            (Vector3::zeros(), Vector3::zeros())
        };
        let sample = Sample {
            eta_rad: eta_rad + Vector3::from(s.attitude_noise_std_rad).component_mul(&att_noise),
            omega_b_rad_s: omega_b_rad_s
                + Vector3::from(s.gyro_bias_rad_s)
                + Vector3::from(s.gyro_noise_std_rad_s).component_mul(&gyro_noise),
        };
        let depth = s.delay_samples as usize + 1;
        if self.buffer.is_empty() {
            self.buffer.extend(std::iter::repeat_n(sample, depth - 1));
        }
        self.buffer.push_back(sample);
        let out = self.buffer.pop_front().unwrap_or(sample);
        (out.eta_rad, out.omega_b_rad_s)
    }
}
