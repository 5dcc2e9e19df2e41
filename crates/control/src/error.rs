//! Errors of the flight code. They are raised only when settings are built or
//! validated, never inside [`crate::AttitudeController::step`].

use core::fmt;

/// A setting that cannot be used, with the field it came from and why.
///
/// `field` is a static path such as `"observer.g_obs_rad_s"`; `index` names the
/// axis or rotor where it applies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SettingsError {
    /// The settings field, e.g. `"observer.g_obs_rad_s"`.
    pub field: &'static str,
    /// The component (axis 0..3 = φ, θ, ψ, or rotor 0..6) if the field is a vector.
    pub index: Option<usize>,
    /// Why the value is rejected, e.g. `"must be positive and finite"`.
    pub reason: &'static str,
}

impl SettingsError {
    /// A new error for `field` with `reason`.
    pub const fn new(field: &'static str, reason: &'static str) -> Self {
        Self {
            field,
            index: None,
            reason,
        }
    }

    /// A new error for component `index` of the vector `field`.
    pub const fn at(field: &'static str, index: usize, reason: &'static str) -> Self {
        Self {
            field,
            index: Some(index),
            reason,
        }
    }
}

impl fmt::Display for SettingsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.index {
            Some(i) => write!(f, "{}[{}] {}", self.field, i, self.reason),
            None => write!(f, "{} {}", self.field, self.reason),
        }
    }
}

impl core::error::Error for SettingsError {}

/// Checks that every component of `v` is positive and finite.
pub(crate) fn check_positive<T: crate::Real, const N: usize>(
    field: &'static str,
    v: &nalgebra::SVector<T, N>,
) -> Result<(), SettingsError> {
    for (i, x) in v.iter().enumerate() {
        if !(x.is_finite() && *x > T::zero()) {
            return Err(SettingsError::at(field, i, "must be positive and finite"));
        }
    }
    Ok(())
}

/// Checks that every entry of `m` is finite.
pub(crate) fn check_finite<T: crate::Real, const R: usize, const C: usize>(
    field: &'static str,
    m: &nalgebra::SMatrix<T, R, C>,
) -> Result<(), SettingsError> {
    for (i, x) in m.iter().enumerate() {
        if !x.is_finite() {
            return Err(SettingsError::at(field, i, "must be finite"));
        }
    }
    Ok(())
}
