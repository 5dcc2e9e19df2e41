//! The rotors (six by default, N in general) as actuators: speed limits and an optional first-order motor lag.
//!
//! | quantity | equation |
//! |---|---|
//! | limits | ω_min ≤ ω_i ≤ ω_max, applied to the command: ω_cmd,i = clamp(√(ω²_cmd,i), ω_min, ω_max) |
//! | motor lag | ω̇_i = (ω_cmd,i − ω_i)/τ_m, solved exactly over a hold interval: ω_i(s) = ω_cmd,i + (ω_i(0) − ω_cmd,i)·e^{−s/τ_m} |
//! | no lag (τ_m = 0) | ω_i(s) = ω_cmd,i for s ≥ 0 |
//!
//! The rotor speeds squared feed the thrust and torque maps of eqs. 5, 6, 9
//! ([`crate::vehicle::VehicleParams::rotor_torques_b_nm`]). The paper models
//! neither limits nor lag ("certain limit (upper and lower saturation values)"
//! is mentioned with eq. 10); the defaults make both inactive for its cases.

use hexadob_design::error::Num;
use serde::{Deserialize, Serialize};

use crate::error::{require_non_negative, SimError};
use crate::faults::RotorFault;

/// Rotor speed limits and motor lag.
///
/// TOML keys (all optional): `speed_min_rad_s` = 0.0, `speed_max_rad_s` = 10000.0
/// (about 3.4 × the Table 1 hover speed of 2947 rad/s, so it never binds in
/// the paper's cases; set a realistic value to study saturation),
/// `motor_time_constant_s` = 0.0 (no lag).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RotorSettings {
    /// Lowest rotor speed ω_min, rad/s (default 0.0).
    pub speed_min_rad_s: f64,
    /// Highest rotor speed ω_max, rad/s (default 10000.0).
    pub speed_max_rad_s: f64,
    /// First-order motor time constant τ_m, s; 0 means the speed follows the command at once (default 0.0).
    pub motor_time_constant_s: f64,
}

impl Default for RotorSettings {
    fn default() -> Self {
        Self {
            speed_min_rad_s: 0.0,
            speed_max_rad_s: 10_000.0,
            motor_time_constant_s: 0.0,
        }
    }
}

impl RotorSettings {
    /// Checks 0 ≤ ω_min < ω_max (finite) and τ_m ≥ 0 (finite); errors are named `rotors.<field>`.
    pub fn validate(&self) -> Result<(), SimError> {
        self.validate_at("rotors")
    }

    /// As [`RotorSettings::validate`], naming fields `<prefix>.<field>`.
    pub fn validate_at(&self, prefix: &str) -> Result<(), SimError> {
        require_non_negative(&format!("{prefix}.speed_min_rad_s"), self.speed_min_rad_s)?;
        require_non_negative(&format!("{prefix}.speed_max_rad_s"), self.speed_max_rad_s)?;
        if self.speed_max_rad_s <= self.speed_min_rad_s {
            return Err(SimError::invalid(
                format!("{prefix}.speed_max_rad_s"),
                format!(
                    "must be greater than speed_min_rad_s = {}, got {}",
                    Num(self.speed_min_rad_s),
                    Num(self.speed_max_rad_s)
                ),
            ));
        }
        require_non_negative(
            &format!("{prefix}.motor_time_constant_s"),
            self.motor_time_constant_s,
        )
    }
}

/// N rotors (six by default: the paper's hexarotor) with speed limits and
/// first-order lag, driven by sampled commands held over each interval.
///
/// Use: [`RotorBank::command`] at a controller sample, [`RotorBank::omega_sq_at`]
/// for the speeds the plant sees during the interval (e.g. at RK4 stage times),
/// [`RotorBank::advance`] at the end of each plant step.
#[derive(Debug, Clone, PartialEq)]
pub struct RotorBank<const N: usize = 6> {
    settings: RotorSettings,
    /// Speeds at the start of the current interval, rad/s.
    speed_rad_s: [f64; N],
    /// Held (limited) command, rad/s.
    speed_cmd_rad_s: [f64; N],
    /// The same command as speed squared, rad²/s² (kept so that without lag the
    /// plant sees exactly the limited command, not √ then squared).
    omega_sq_cmd_rad2_s2: [f64; N],
    /// Which rotors' last command was clamped.
    clamped: [bool; N],
    /// Injected faults ([`crate::faults`]), per rotor.
    faults: [Option<RotorFault>; N],
    /// Whether any rotor has a fault (the fault-free path skips them).
    any_fault: bool,
}

impl<const N: usize> RotorBank<N> {
    /// A bank spinning at `initial_speed_rad_s` (clamped to the limits), commanded to stay there.
    ///
    /// Fails if the settings do not validate.
    pub fn new(settings: RotorSettings, initial_speed_rad_s: [f64; N]) -> Result<Self, SimError> {
        settings.validate()?;
        let limited = initial_speed_rad_s
            .map(|w| limit_speed_sq(w * w, settings.speed_min_rad_s, settings.speed_max_rad_s).0);
        let speed = limited.map(f64::sqrt);
        Ok(Self {
            settings,
            speed_rad_s: speed,
            speed_cmd_rad_s: speed,
            omega_sq_cmd_rad2_s2: limited,
            clamped: [false; N],
            faults: [None; N],
            any_fault: false,
        })
    }

    /// A bank with every rotor at speed √(`omega_sq_rad2_s2`) (e.g. the hover value), clamped to the limits.
    pub fn uniform(settings: RotorSettings, omega_sq_rad2_s2: f64) -> Result<Self, SimError> {
        let w = omega_sq_rad2_s2.max(0.0).sqrt();
        Self::new(settings, [w; N])
    }

    /// The settings in use.
    pub fn settings(&self) -> &RotorSettings {
        &self.settings
    }

    /// Sets the commanded speeds squared (rad²/s², rotor 1 at `[0]`), held until the next call.
    /// Without lag (τ_m = 0) the speeds jump to the command at once.
    ///
    /// Each is limited to [ω_min², ω_max²]; negative values go to ω_min, +∞ to
    /// ω_max, NaN to ω_min. Which ones were changed is recorded ([`RotorBank::clamped`]).
    pub fn command(&mut self, omega_sq_cmd_rad2_s2: &[f64; N]) {
        for (i, &w2) in omega_sq_cmd_rad2_s2.iter().enumerate() {
            let (w2, hit) = limit_speed_sq(
                w2,
                self.settings.speed_min_rad_s,
                self.settings.speed_max_rad_s,
            );
            self.omega_sq_cmd_rad2_s2[i] = w2;
            self.speed_cmd_rad_s[i] = w2.sqrt();
            self.clamped[i] = hit;
        }
        if self.any_fault {
            for (i, f) in self.faults.iter().enumerate() {
                if let Some(RotorFault::Held(w)) = f {
                    self.omega_sq_cmd_rad2_s2[i] = w * w;
                    self.speed_cmd_rad_s[i] = *w;
                    self.clamped[i] = false;
                }
            }
        }
        if self.settings.motor_time_constant_s == 0.0 {
            // No lag: the new speed holds from the very start of the interval
            // (the first RK4 stage, at elapsed time 0, must see it).
            self.speed_rad_s = self.speed_cmd_rad_s;
        }
    }

    /// Which rotors' last command fell outside the limits (or was NaN).
    pub fn clamped(&self) -> [bool; N] {
        self.clamped
    }

    /// True if any rotor's last command was clamped.
    pub fn any_clamped(&self) -> bool {
        self.clamped.iter().any(|&c| c)
    }

    /// The held command after limiting, as speeds squared (rad²/s²).
    pub fn commanded_omega_sq_rad2_s2(&self) -> [f64; N] {
        self.omega_sq_cmd_rad2_s2
    }

    /// Rotor speeds at the start of the current interval, rad/s (after the command if τ_m = 0).
    pub fn speed_rad_s(&self) -> [f64; N] {
        self.speed_rad_s
    }

    /// Rotor speeds squared at the start of the current interval, rad²/s².
    pub fn omega_sq_rad2_s2(&self) -> [f64; N] {
        self.omega_sq_at(0.0)
    }

    /// Rotor speeds `elapsed_s` after the start of the current interval, rad/s
    /// (exact solution of the lag; `elapsed_s` ≤ 0 gives the start values).
    pub fn speed_at(&self, elapsed_s: f64) -> [f64; N] {
        let tau = self.settings.motor_time_constant_s;
        if tau == 0.0 || elapsed_s <= 0.0 {
            return self.speed_rad_s;
        }
        let decay = (-elapsed_s / tau).exp();
        let mut out = [0.0; N];
        for (o, (&w0, &wc)) in out
            .iter_mut()
            .zip(self.speed_rad_s.iter().zip(self.speed_cmd_rad_s.iter()))
        {
            *o = wc + (w0 - wc) * decay;
        }
        out
    }

    /// Rotor speeds squared `elapsed_s` after the start of the current interval, rad²/s².
    ///
    /// Without lag this is exactly the limited command.
    /// A rotor with an efficiency fault gives η·ω² (what its thrust and
    /// reaction torque follow), the others ω².
    pub fn omega_sq_at(&self, elapsed_s: f64) -> [f64; N] {
        let mut out = if self.settings.motor_time_constant_s == 0.0 {
            self.omega_sq_cmd_rad2_s2
        } else {
            self.speed_at(elapsed_s).map(|w| w * w)
        };
        if self.any_fault {
            for (o, f) in out.iter_mut().zip(&self.faults) {
                if let Some(RotorFault::Efficiency(e)) = f {
                    *o *= e;
                }
            }
        }
        out
    }

    /// Injects a fault into rotor `index` (0-based) from now on: a held
    /// rotor takes its speed at once (no spin-down) and keeps it; an
    /// efficiency fault scales what the rotor produces. An index beyond the
    /// bank is ignored (the scenario's validation refuses it).
    pub fn fail(&mut self, index: usize, fault: RotorFault) {
        if index >= N {
            return;
        }
        self.faults[index] = Some(fault);
        self.any_fault = true;
        if let RotorFault::Held(w) = fault {
            self.speed_rad_s[index] = w;
            self.speed_cmd_rad_s[index] = w;
            self.omega_sq_cmd_rad2_s2[index] = w * w;
        }
    }

    /// The faults injected so far, per rotor.
    pub fn faults(&self) -> &[Option<RotorFault>; N] {
        &self.faults
    }

    /// Moves the start of the interval forward by `dt_s` (the command stays held).
    pub fn advance(&mut self, dt_s: f64) {
        self.speed_rad_s = self.speed_at(dt_s);
    }
}

/// A commanded speed squared limited to [min², max²] (NaN → min²); and whether it was limited.
fn limit_speed_sq(omega_sq: f64, min_rad_s: f64, max_rad_s: f64) -> (f64, bool) {
    let (lo, hi) = (min_rad_s * min_rad_s, max_rad_s * max_rad_s);
    if omega_sq.is_nan() || omega_sq < lo {
        (lo, true)
    } else if omega_sq > hi {
        (hi, true)
    } else {
        (omega_sq, false)
    }
}
