//! PX4's parameters for the multicopter attitude and rate controllers and the
//! gyro filters, under PX4's names, with PX4's defaults; and the allocator's
//! torque normalisation that maps PX4's normalised torque to u (eq. 10).
//!
//! ## Parameters
//! One table ([`Px4Params`]) holds every parameter the port reads, its PX4
//! name, its PX4 default and unit. The defaults are those of the parameter
//! definitions of the PX4 v1.14/v1.15 release line
//! (`mc_att_control_params.c`, `mc_rate_control_params.yaml`,
//! `imu_gyro_parameters.yaml`). [`Px4Params::from_params`] starts from them
//! and applies (name, value) pairs, e.g. the lines of a pasted `param show`,
//! rejecting unknown and repeated names.
//!
//! ## Torque normalisation (PX4 `ControlAllocationPseudoInverse`)
//! PX4's allocator holds the effectiveness B (torque and thrust per normalised
//! actuator command a ∈ [0, 1]) and its pseudo-inverse A = B⁺, and scales the
//! columns of A so that a unit torque command is a "full" command:
//!
//! ```text
//! s_roll  = √(‖A_roll‖² / (n_roll/2)),  s_pitch = √(‖A_pitch‖² / (n_pitch/2)),
//! s_rp    = max(s_roll, s_pitch)          (roll and pitch share one scale)
//! s_yaw   = maxᵢ A_yaw,i                  (the largest entry, signed)
//! ```
//!
//! with n the number of rotors acting on the axis. A normalised torque τ_n
//! then commands a = (A_col/s)·τ_n, which produces the torque τ_n/s (B·A = I).
//! Here the actuator is a = ω²/ω_max² (thrust ∝ ω², PX4's linear thrust model),
//! so B = M·ω_max² with M the effectiveness of eqs. 8–10, and PX4's torque
//! command τ_n reaches the plant as
//!
//! ```text
//! u = g ∘ τ_n,   g_axis = ω_max² / s_axis(M⁺)   (rad²/s² per unit τ_n).
//! ```
//!
//! For the hexarotor of eq. 9: s_rp = 1/√6, s_yaw = 1/6, so g = (√6, √6, 6)·ω_max².
//! PX4 counts the rotors acting on an axis with |A_i| > 10⁻³ in its N·m units;
//! the port counts |A_i| > 10⁻³·maxⱼ|A_j|, the same test made independent of units.

use crate::error::SettingsError;
use crate::interface::{EnvelopeFields, SensorEnvelope};
use crate::mixer::{effectiveness, RotorGeometry, ROTORS};
use crate::Real;
use core::fmt;
use nalgebra::{Matrix4, SMatrix, Vector3};

macro_rules! px4_params {
    ($( $field:ident = $name:literal, $default:expr, $unit:literal, $doc:literal; )*) => {
        /// PX4's parameters, named as in PX4 (lower case), in PX4's units.
        ///
        /// | PX4 name | default | unit | meaning |
        /// |---|---|---|---|
        $( #[doc = concat!("| `", $name, "` | ", stringify!($default), " | ", $unit, " | ", $doc, " |")] )*
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct Px4Params<T: Real> {
            $(
                #[doc = concat!("`", $name, "`: ", $doc, " (", $unit, "; PX4 default ", stringify!($default), ").")]
                pub $field: T,
            )*
        }

        impl<T: Real> Px4Params<T> {
            /// Every parameter name the port reads, in table order.
            pub const NAMES: &'static [&'static str] = &[$($name),*];

            /// PX4's default values.
            pub fn px4_defaults() -> Self {
                Self { $( $field: T::lit($default), )* }
            }

            /// The field for a PX4 name, with its index in [`Px4Params::NAMES`].
            fn field_mut(&mut self, name: &str) -> Option<(usize, &'static str, &mut T)> {
                let mut index = 0usize;
                $(
                    if name == $name {
                        return Some((index, concat!("px4.", $name), &mut self.$field));
                    }
                    index += 1;
                )*
                let _ = index;
                None
            }

            /// (settings path, value) of every parameter, in table order.
            fn entries(&self) -> [(&'static str, T); PARAM_COUNT] {
                [$( (concat!("px4.", $name), self.$field), )*]
            }
        }

        /// Number of parameters in the table.
        const PARAM_COUNT: usize = [$($name),*].len();
    };
}

px4_params! {
    mc_roll_p = "MC_ROLL_P", 6.5, "1/s", "roll attitude P gain: rate setpoint per rad of error";
    mc_pitch_p = "MC_PITCH_P", 6.5, "1/s", "pitch attitude P gain";
    mc_yaw_p = "MC_YAW_P", 2.8, "1/s", "yaw attitude P gain";
    mc_yaw_weight = "MC_YAW_WEIGHT", 0.4, "-", "share of the yaw error kept in the attitude error, in [0, 1]";
    mc_rollrate_max = "MC_ROLLRATE_MAX", 220.0, "deg/s", "roll rate setpoint limit";
    mc_pitchrate_max = "MC_PITCHRATE_MAX", 220.0, "deg/s", "pitch rate setpoint limit";
    mc_yawrate_max = "MC_YAWRATE_MAX", 200.0, "deg/s", "yaw rate setpoint limit";
    mc_rollrate_p = "MC_ROLLRATE_P", 0.15, "1/(rad/s)", "roll rate P gain: normalised torque per rad/s of error";
    mc_rollrate_i = "MC_ROLLRATE_I", 0.2, "1/rad", "roll rate I gain";
    mc_rr_int_lim = "MC_RR_INT_LIM", 0.3, "-", "roll rate integrator limit (normalised torque)";
    mc_rollrate_d = "MC_ROLLRATE_D", 0.003, "s²/rad", "roll rate D gain, on the filtered measured angular acceleration";
    mc_rollrate_ff = "MC_ROLLRATE_FF", 0.0, "1/(rad/s)", "roll rate feed-forward: torque per rad/s of rate setpoint";
    mc_rollrate_k = "MC_ROLLRATE_K", 1.0, "-", "roll rate controller gain K multiplying P, I and D";
    mc_pitchrate_p = "MC_PITCHRATE_P", 0.15, "1/(rad/s)", "pitch rate P gain";
    mc_pitchrate_i = "MC_PITCHRATE_I", 0.2, "1/rad", "pitch rate I gain";
    mc_pr_int_lim = "MC_PR_INT_LIM", 0.3, "-", "pitch rate integrator limit";
    mc_pitchrate_d = "MC_PITCHRATE_D", 0.003, "s²/rad", "pitch rate D gain";
    mc_pitchrate_ff = "MC_PITCHRATE_FF", 0.0, "1/(rad/s)", "pitch rate feed-forward";
    mc_pitchrate_k = "MC_PITCHRATE_K", 1.0, "-", "pitch rate controller gain K";
    mc_yawrate_p = "MC_YAWRATE_P", 0.2, "1/(rad/s)", "yaw rate P gain";
    mc_yawrate_i = "MC_YAWRATE_I", 0.1, "1/rad", "yaw rate I gain";
    mc_yr_int_lim = "MC_YR_INT_LIM", 0.3, "-", "yaw rate integrator limit";
    mc_yawrate_d = "MC_YAWRATE_D", 0.0, "s²/rad", "yaw rate D gain";
    mc_yawrate_ff = "MC_YAWRATE_FF", 0.0, "1/(rad/s)", "yaw rate feed-forward";
    mc_yawrate_k = "MC_YAWRATE_K", 1.0, "-", "yaw rate controller gain K";
    mc_yaw_tq_cutoff = "MC_YAW_TQ_CUTOFF", 2.0, "Hz", "first-order low-pass on the yaw torque setpoint; 0 disables";
    imu_gyro_cutoff = "IMU_GYRO_CUTOFF", 40.0, "Hz", "2nd-order Butterworth low-pass on the gyro; 0 disables";
    imu_dgyro_cutoff = "IMU_DGYRO_CUTOFF", 20.0, "Hz", "first-order low-pass on the angular acceleration (D term); 0 disables";
}

/// A `(name, value)` list could not be read into [`Px4Params`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamError<'a> {
    /// The name is not a parameter the port reads.
    Unknown {
        /// The name as given.
        name: &'a str,
    },
    /// The name appears more than once.
    Duplicate {
        /// The PX4 name.
        name: &'static str,
    },
    /// The value is not usable (the error names the parameter).
    Invalid(SettingsError),
}

impl fmt::Display for ParamError<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamError::Unknown { name } => write!(
                f,
                "unknown PX4 parameter `{name}` (the port reads MC_ROLL_P ... IMU_DGYRO_CUTOFF)"
            ),
            ParamError::Duplicate { name } => write!(f, "PX4 parameter `{name}` is given twice"),
            ParamError::Invalid(e) => e.fmt(f),
        }
    }
}

impl core::error::Error for ParamError<'_> {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            ParamError::Invalid(e) => Some(e),
            _ => None,
        }
    }
}

impl<T: Real> Px4Params<T> {
    /// PX4's defaults with the given `(name, value)` pairs applied, e.g. the
    /// lines of `param show MC_*` (names as PX4 prints them, upper case).
    /// Unknown names, repeated names and non-finite values are errors; the
    /// ranges are checked when the controller is built.
    pub fn from_params<'a>(pairs: &[(&'a str, f64)]) -> Result<Self, ParamError<'a>> {
        let mut params = Self::px4_defaults();
        let mut seen = [false; PARAM_COUNT];
        for &(name, value) in pairs {
            let Some((index, path, field)) = params.field_mut(name) else {
                return Err(ParamError::Unknown { name });
            };
            if seen[index] {
                return Err(ParamError::Duplicate {
                    name: Self::NAMES[index],
                });
            }
            seen[index] = true;
            if !value.is_finite() {
                return Err(ParamError::Invalid(SettingsError::new(
                    path,
                    "must be finite",
                )));
            }
            *field = T::lit(value);
        }
        Ok(params)
    }

    /// Checks every value against what the port can run; `sample_hz` is the
    /// loop rate (the gyro filters' cutoffs must lie below its Nyquist
    /// frequency: PX4 would silently disable them there; 0 disables on purpose).
    pub fn validate(&self, sample_hz: f64) -> Result<(), SettingsError> {
        for (path, x) in self.entries() {
            if !x.is_finite() {
                return Err(SettingsError::new(path, "must be finite"));
            }
            let v = x.to_f64();
            let nonneg = |p| {
                if v >= 0.0 {
                    Ok(())
                } else {
                    Err(SettingsError::new(p, "must be non-negative"))
                }
            };
            match path {
                "px4.MC_ROLLRATE_K" | "px4.MC_PITCHRATE_K" | "px4.MC_YAWRATE_K" => {
                    if !(v > 0.0) {
                        return Err(SettingsError::new(path, "must be positive"));
                    }
                }
                "px4.MC_ROLLRATE_MAX" | "px4.MC_PITCHRATE_MAX" | "px4.MC_YAWRATE_MAX" => {
                    if !(v > 0.0 && v <= 1800.0) {
                        return Err(SettingsError::new(
                            path,
                            "must lie in (0, 1800] deg/s (PX4's range)",
                        ));
                    }
                }
                "px4.MC_YAW_WEIGHT" => {
                    if !(0.0..=1.0).contains(&v) {
                        return Err(SettingsError::new(path, "must lie in [0, 1]"));
                    }
                }
                "px4.IMU_GYRO_CUTOFF" | "px4.IMU_DGYRO_CUTOFF" | "px4.MC_YAW_TQ_CUTOFF" => {
                    nonneg(path)?;
                    if v > 0.0 && !(v < sample_hz / 2.0) {
                        return Err(SettingsError::new(
                            path,
                            "must lie below half the loop rate (PX4 would silently disable the filter; 0 disables it)",
                        ));
                    }
                }
                _ => nonneg(path)?,
            }
        }
        Ok(())
    }
}

/// Everything the PX4 port needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Px4Settings<T: Real> {
    /// PX4's parameters.
    pub params: Px4Params<T>,
    /// g: the input u (rad²/s²) a unit normalised torque produces, per axis
    /// (see the module documentation; [`px4_torque_scale`] computes it from the airframe).
    pub torque_scale: Vector3<T>,
    /// The loop period the gyro filters are designed for, s (PX4 designs them
    /// for the gyro's sample rate). Default 1/400 s, PX4's `IMU_GYRO_RATEMAX`.
    pub sample_period_s: T,
    /// Accepted sensor envelope.
    pub envelope: SensorEnvelope<T>,
}

impl<T: Real> Px4Settings<T> {
    /// PX4's defaults for an airframe: its rotor layout and ω_max give g.
    pub fn px4_defaults(
        geometry: &RotorGeometry<T>,
        speed_max_rad_s: T,
    ) -> Result<Self, SettingsError> {
        Ok(Self {
            params: Px4Params::px4_defaults(),
            torque_scale: px4_torque_scale(geometry, speed_max_rad_s)?,
            sample_period_s: T::lit(1.0 / 400.0),
            envelope: SensorEnvelope::default(),
        })
    }

    /// Checks every setting; the error names the field.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let h = self.sample_period_s;
        if !(h.is_finite() && h > T::zero()) {
            return Err(SettingsError::new(
                "px4.sample_period_s",
                "must be positive and finite",
            ));
        }
        self.params.validate(1.0 / h.to_f64())?;
        for (i, g) in self.torque_scale.iter().enumerate() {
            if !(g.is_finite() && *g > T::zero()) {
                return Err(SettingsError::at(
                    "px4.torque_scale",
                    i,
                    "must be positive and finite",
                ));
            }
        }
        self.envelope.validate(&EnvelopeFields {
            max_rate: "px4.envelope.max_rate_rad_s",
            max_rotor_speed: "px4.envelope.max_rotor_speed_rad_s",
            quaternion_norm_tolerance: "px4.envelope.quaternion_norm_tolerance",
        })
    }
}

/// PX4's torque normalisation for a rotor layout with top speed ω_max: the
/// u (rad²/s²) that a unit normalised torque produces on each axis,
/// g = ω_max²/s (see the module documentation). Computed in `f64`.
pub fn px4_torque_scale<T: Real>(
    geometry: &RotorGeometry<T>,
    speed_max_rad_s: T,
) -> Result<Vector3<T>, SettingsError> {
    let w = speed_max_rad_s.to_f64();
    if !(w.is_finite() && w > 0.0) {
        return Err(SettingsError::new(
            "px4.speed_max_rad_s",
            "must be positive and finite",
        ));
    }
    let m: SMatrix<f64, 4, ROTORS> = effectiveness(geometry).map(|x| x.to_f64());
    if !m.iter().all(|x| x.is_finite()) {
        return Err(SettingsError::new("px4.geometry", "must be finite"));
    }
    let inv = (m * m.transpose()).try_inverse().ok_or(SettingsError::new(
        "px4.geometry",
        "cannot produce thrust, roll, pitch and yaw independently",
    ))?;
    let a: SMatrix<f64, ROTORS, 4> = m.transpose() * inv;
    let rp_scale = |col: usize| {
        let c = a.column(col);
        let largest = c.amax();
        let acting = c.iter().filter(|x| x.abs() > 1e-3 * largest).count();
        if acting == 0 {
            1.0
        } else {
            libm::sqrt(c.norm_squared() / (acting as f64 / 2.0))
        }
    };
    let s_rp = libm::fmax(rp_scale(1), rp_scale(2));
    let s_yaw = a.column(3).max();
    if !(s_rp > 0.0 && s_yaw > 0.0 && s_rp.is_finite() && s_yaw.is_finite()) {
        return Err(SettingsError::new(
            "px4.geometry",
            "gives no positive torque normalisation",
        ));
    }
    let w2 = w * w;
    let g = Vector3::new(w2 / s_rp, w2 / s_rp, w2 / s_yaw);
    // Residual check: M M⁺ = I (a rank-deficient M may still invert in floating point).
    if !((m * a - Matrix4::identity()).amax() < 1e-9) {
        return Err(SettingsError::new(
            "px4.geometry",
            "cannot produce thrust, roll, pitch and yaw independently",
        ));
    }
    Ok(g.map(T::lit))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hexarotor_scale_is_root6_and_6_times_omega_max_squared() {
        let g = px4_torque_scale(&RotorGeometry::<f64>::hexarotor_eq9(), 4000.0).unwrap();
        let w2 = 4000.0f64 * 4000.0;
        // Roll column of M+ : (-1, -2, -1, 1, 2, 1)/6, |.|^2 = 1/3, 6 rotors -> s = 1/3;
        // pitch column: (1, 0, -1, -1, 0, 1) sqrt3/6, |.|^2 = 1/3, 4 rotors -> s = 1/sqrt6;
        // yaw column: (1, -1, 1, -1, 1, -1)/6 -> s = 1/6.
        assert!((g[0] / w2 - 6f64.sqrt()).abs() < 1e-12);
        assert!((g[1] / w2 - 6f64.sqrt()).abs() < 1e-12);
        assert!((g[2] / w2 - 6.0).abs() < 1e-12);
    }

    #[test]
    fn from_params_overrides_defaults_and_rejects_unknown_and_repeated_names() {
        let p = Px4Params::<f64>::from_params(&[("MC_ROLL_P", 7.0), ("IMU_GYRO_CUTOFF", 60.0)])
            .unwrap();
        assert_eq!(p.mc_roll_p, 7.0);
        assert_eq!(p.imu_gyro_cutoff, 60.0);
        assert_eq!(p.mc_pitch_p, 6.5);
        assert_eq!(
            Px4Params::<f64>::from_params(&[("MC_ROLL_PP", 1.0)]).unwrap_err(),
            ParamError::Unknown { name: "MC_ROLL_PP" }
        );
        assert_eq!(
            Px4Params::<f64>::from_params(&[("MC_YAW_P", 1.0), ("MC_YAW_P", 2.0)]).unwrap_err(),
            ParamError::Duplicate { name: "MC_YAW_P" }
        );
        match Px4Params::<f64>::from_params(&[("MC_YAW_P", f64::NAN)]).unwrap_err() {
            ParamError::Invalid(e) => assert_eq!(e.field, "px4.MC_YAW_P"),
            other => panic!("{other:?}"),
        }
        assert_eq!(Px4Params::<f64>::NAMES.len(), PARAM_COUNT);
    }

    #[test]
    fn validation_names_the_parameter() {
        let geometry = RotorGeometry::<f64>::hexarotor_eq9();
        let mut s = Px4Settings::px4_defaults(&geometry, 4000.0).unwrap();
        s.validate().unwrap();
        s.params.mc_yaw_weight = 1.5;
        assert_eq!(s.validate().unwrap_err().field, "px4.MC_YAW_WEIGHT");
        let mut s = Px4Settings::px4_defaults(&geometry, 4000.0).unwrap();
        s.params.mc_pitchrate_k = 0.0;
        assert_eq!(s.validate().unwrap_err().field, "px4.MC_PITCHRATE_K");
        let mut s = Px4Settings::px4_defaults(&geometry, 4000.0).unwrap();
        s.sample_period_s = 1.0 / 60.0; // Nyquist 30 Hz < 40 Hz gyro cutoff
        assert_eq!(s.validate().unwrap_err().field, "px4.IMU_GYRO_CUTOFF");
        let mut s = Px4Settings::px4_defaults(&geometry, 4000.0).unwrap();
        s.params.mc_rollrate_i = -0.1;
        assert_eq!(s.validate().unwrap_err().field, "px4.MC_ROLLRATE_I");
    }
}
