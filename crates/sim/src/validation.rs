//! Validation of a [`Scenario`]: every section's values checked, each error naming the
//! field's path and the reason (with the value, in short form), before anything is built or
//! run. Also the memory budget of the precomputed disturbance tables
//! ([`crate::disturbance::MAX_TABLE_BYTES`]).

use crate::error::{require_each, require_finite, require_positive, SimError};
use crate::scenario::{ActuatorModel, ControllerKind, ReferenceKind, Scenario, MAX_CONTROL_STEPS};
use hexadob_control::bounds::stability_limit;
use hexadob_control::InputEnvelope;
use hexadob_design::error::Num;

/// The most `[[fault]]` entries a scenario may have.
pub const MAX_FAULTS: usize = 64;

impl Scenario {
    /// Checks every section; errors name the field and the reason.
    pub fn validate(&self) -> Result<(), SimError> {
        self.vehicle.validate_at("vehicle")?;
        self.validate_airframe()?;
        self.validate_faults()?;
        if self.actuators.model == ActuatorModel::Rotors {
            let rotors = self.actuators.rotor_settings();
            rotors.validate_at("actuators")?;
            let hover = self.vehicle.hover_rotor_speed_rad_s();
            if !(rotors.speed_min_rad_s < hover && hover < rotors.speed_max_rad_s) {
                return Err(SimError::invalid(
                    "actuators.speed_max_rad_s",
                    format!(
                        "the rotor range [{}, {}] rad/s must contain the hover speed {} rad/s",
                        Num(rotors.speed_min_rad_s),
                        Num(rotors.speed_max_rad_s),
                        Num(hover)
                    ),
                ));
            }
        }
        require_each(
            "uncertainty.input_gain_scale",
            &self.uncertainty.input_gain_scale,
            require_positive,
        )?;
        self.uncertainty
            .vehicle
            .validate_at("uncertainty.vehicle")?;
        self.disturbance.validate_at("disturbance")?;
        self.sensors.validate_at("sensors")?;
        self.validate_reference()?;
        self.validate_controller()?;
        self.validate_simulation()?;
        self.failure.validate()?;
        // The gusts are generated up to the run's horizon (Simulation::new): their tables
        // must fit the memory budget (the series are checked when loaded).
        self.disturbance.check_table_budget(self.horizon_s(), 0)?;
        if !self.dispersion.is_empty() {
            crate::dispersion::Dispersions::new(self)?;
        }
        Ok(())
    }

    /// `[airframe]`: its own checks, then what the run needs of it: rotors
    /// modelled (ideal actuation applies J⁻¹τ = V·u of eq. 11 from
    /// `[vehicle]`, which no airframe enters, so an airframe there would be
    /// ignored) and a geometry the flight controller's mixer can fly.
    fn validate_airframe(&self) -> Result<(), SimError> {
        let Some(airframe) = &self.airframe else {
            return Ok(());
        };
        airframe.validate()?;
        if self.actuators.model != ActuatorModel::Rotors {
            return Err(SimError::invalid(
                "airframe",
                "acts through the rotors: set actuators.model = \"rotors\" (ideal actuation \
                 applies J^-1 tau = V u of eq. 11 from [vehicle], which no airframe enters)",
            ));
        }
        let m = crate::airframe::flight_mixer_effectiveness(airframe, &self.vehicle)?;
        crate::controllers::check_mixer(&m, self)
    }

    /// `[[fault]]`: at most [`MAX_FAULTS`] entries, on modelled rotors, each
    /// naming a rotor of the airframe (six without `[airframe]`).
    fn validate_faults(&self) -> Result<(), SimError> {
        if self.fault.is_empty() {
            return Ok(());
        }
        if self.fault.len() > MAX_FAULTS {
            return Err(SimError::invalid(
                "fault",
                format!(
                    "lists {} faults, more than the {MAX_FAULTS} a scenario may have",
                    self.fault.len()
                ),
            ));
        }
        if self.actuators.model != ActuatorModel::Rotors {
            return Err(SimError::invalid(
                "fault",
                "acts on the rotors: set actuators.model = \"rotors\"",
            ));
        }
        let rotors = self
            .airframe
            .as_ref()
            .map_or(6, |a| a.rotors(&self.vehicle).len());
        let limits = self.actuators.rotor_settings();
        for (i, f) in self.fault.iter().enumerate() {
            f.validate(i, rotors, limits.speed_min_rad_s, limits.speed_max_rad_s)?;
        }
        Ok(())
    }

    fn validate_reference(&self) -> Result<(), SimError> {
        let r = &self.reference;
        require_each("reference.attitude_deg", &r.attitude_deg, require_finite)?;
        require_each(
            "reference.prefilter_time_constant_s",
            &r.prefilter_time_constant_s,
            require_positive,
        )?;
        if r.kind == ReferenceKind::Square {
            require_each("reference.amplitude_deg", &r.amplitude_deg, require_finite)?;
            require_each("reference.period_s", &r.period_s, require_positive)?;
            require_each("reference.phase_s", &r.phase_s, require_finite)?;
        }
        let pitch = r.max_abs_pitch_deg();
        let guard = self
            .simulation
            .max_abs_pitch_deg
            .min(self.controller.pitch_guard_deg);
        if pitch >= guard {
            let field = if r.kind == ReferenceKind::Square && r.amplitude_deg[1] != 0.0 {
                "reference.amplitude_deg[1]"
            } else {
                "reference.attitude_deg[1]"
            };
            return Err(SimError::invalid(
                field,
                format!(
                    "asks for a pitch of {} deg, at or beyond the {} deg limit of the \
                     Euler-angle error model (Assumption 2: |theta| < 90 deg)",
                    Num(pitch),
                    Num(guard)
                ),
            ));
        }
        Ok(())
    }

    fn validate_controller(&self) -> Result<(), SimError> {
        let c = &self.controller;
        for (i, q) in c.q_diag.iter().enumerate() {
            if !(q.is_finite() && *q >= 0.0) {
                return Err(SimError::invalid(
                    format!("controller.q_diag[{i}]"),
                    format!(
                        "must be finite and non-negative (Q is positive semi-definite), got {}",
                        Num(*q)
                    ),
                ));
            }
        }
        for (i, r) in c.r_diag.iter().enumerate() {
            if !(r.is_finite() && *r > 0.0) {
                return Err(SimError::invalid(
                    format!("controller.r_diag[{i}]"),
                    format!(
                        "must be positive and finite (r is positive definite), got {}",
                        Num(*r)
                    ),
                ));
            }
        }
        require_each(
            "controller.observer_bandwidth_rad_s",
            &c.observer_bandwidth_rad_s,
            require_positive,
        )?;
        require_positive("controller.rate_hz", c.rate_hz)?;
        if c.kind != ControllerKind::Pid {
            self.validate_observer_rate()?;
        }
        require_each(
            "controller.pid_bandwidth_rad_s",
            &c.pid_bandwidth_rad_s,
            require_positive,
        )?;
        if c.kind == ControllerKind::Pid {
            // A sampled controller cannot place poles beyond its Nyquist frequency (and
            // gains ∝ ω³ overflow long before the limit of the floating-point range).
            let nyquist = std::f64::consts::PI * c.rate_hz;
            for (i, w) in c.pid_bandwidth_rad_s.iter().enumerate() {
                if *w >= nyquist {
                    return Err(SimError::invalid(
                        format!("controller.pid_bandwidth_rad_s[{i}]"),
                        format!(
                            "must be below the controller's Nyquist frequency π·rate_hz = {} rad/s, got {}",
                            Num(nyquist),
                            Num(*w)
                        ),
                    ));
                }
            }
        }
        require_positive("controller.integral_limit_rad_s", c.integral_limit_rad_s)?;
        if !(c.pitch_guard_deg > 0.0 && c.pitch_guard_deg < 90.0) {
            return Err(SimError::invalid(
                "controller.pitch_guard_deg",
                format!(
                    "must lie strictly between 0 and 90, got {}",
                    Num(c.pitch_guard_deg)
                ),
            ));
        }
        Ok(())
    }

    /// The observer's discretisation must be stable at every step the flight code accepts:
    /// g·h below the method's real-axis limit ([`stability_limit`]: Euler 2, RK4 2.78, AB2 1)
    /// up to the envelope's longest step h = `dt_max_ratio`/`rate_hz`, the check the flight
    /// code makes when it is built. The LQR-only controller builds its observer too (it
    /// runs open loop, for Δ̂), so both kinds are checked.
    fn validate_observer_rate(&self) -> Result<(), SimError> {
        let c = &self.controller;
        let envelope = InputEnvelope::at_rate_hz(c.rate_hz);
        let h_max_s = envelope.dt_max_s();
        let limit = stability_limit(c.discretization);
        let method = crate::scenario::discretization_key(c.discretization);
        for (i, g) in c.observer_bandwidth_rad_s.iter().enumerate() {
            // g and rate_hz are positive and finite (checked above).
            if g * h_max_s >= limit {
                return Err(SimError::invalid(
                    format!("controller.observer_bandwidth_rad_s[{i}]"),
                    format!(
                        "= {} rad/s is too high for the controller rate: the {method} \
                         discretisation of the observer is stable for g·h < {} and the flight \
                         code accepts steps up to h = {}/rate_hz = {} s, so at rate_hz = {} Hz \
                         g must be below {} rad/s (raise controller.rate_hz or lower g)",
                        Num(*g),
                        Num(limit),
                        Num(envelope.dt_max_ratio),
                        Num(h_max_s),
                        Num(c.rate_hz),
                        Num(limit / h_max_s)
                    ),
                ));
            }
        }
        Ok(())
    }

    fn validate_simulation(&self) -> Result<(), SimError> {
        let s = &self.simulation;
        require_positive("simulation.duration_s", s.duration_s)?;
        let steps = s.duration_s * self.controller.rate_hz;
        if steps < 1.0 {
            return Err(SimError::invalid(
                "simulation.duration_s",
                format!(
                    "must last at least one controller period (1/{} s), got {} s",
                    Num(self.controller.rate_hz),
                    Num(s.duration_s)
                ),
            ));
        }
        if steps > MAX_CONTROL_STEPS {
            return Err(SimError::invalid(
                "simulation.duration_s",
                format!(
                    "asks for {} controller steps, more than the {} allowed",
                    Num(steps),
                    Num(MAX_CONTROL_STEPS)
                ),
            ));
        }
        if s.plant_steps_per_control == 0 || s.plant_steps_per_control > 1000 {
            return Err(SimError::invalid(
                "simulation.plant_steps_per_control",
                format!(
                    "must be between 1 and 1000, got {}",
                    s.plant_steps_per_control
                ),
            ));
        }
        if s.output_every == 0 {
            return Err(SimError::invalid(
                "simulation.output_every",
                "must be at least 1, got 0",
            ));
        }
        if let Some(t) = s.settle_time_s {
            // The ultimate bound is the max over the samples t_k = k/rate ≥ settle_time_s,
            // k < steps: a window past the last sample would measure nothing (a bound of 0).
            let last_sample_s = (steps.round() - 1.0) / self.controller.rate_hz;
            if !(t.is_finite() && t >= 0.0 && t <= last_sample_s) {
                return Err(SimError::invalid(
                    "simulation.settle_time_s",
                    format!(
                        "must lie in [0, {}], from the start to the last controller sample \
                         (duration_s = {}), so that the ultimate bound is measured over at \
                         least one sample; got {}",
                        Num(last_sample_s),
                        Num(s.duration_s),
                        Num(t)
                    ),
                ));
            }
        }
        require_each(
            "simulation.initial_attitude_deg",
            &s.initial_attitude_deg,
            require_finite,
        )?;
        require_each(
            "simulation.initial_rate_deg_s",
            &s.initial_rate_deg_s,
            require_finite,
        )?;
        if !(s.max_abs_pitch_deg > 0.0 && s.max_abs_pitch_deg <= 90.0) {
            return Err(SimError::invalid(
                "simulation.max_abs_pitch_deg",
                format!("must lie in (0, 90], got {}", Num(s.max_abs_pitch_deg)),
            ));
        }
        if s.initial_attitude_deg[1].abs() >= s.max_abs_pitch_deg {
            return Err(SimError::invalid(
                "simulation.initial_attitude_deg[1]",
                format!(
                    "initial pitch {} deg is at or beyond max_abs_pitch_deg = {}",
                    Num(s.initial_attitude_deg[1]),
                    Num(s.max_abs_pitch_deg)
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexadob_control::Discretization;

    fn scenario(kind: ControllerKind, method: Discretization, g: [f64; 3]) -> Scenario {
        let mut s = Scenario::default();
        s.controller.kind = kind;
        s.controller.discretization = method;
        // At 1024 Hz the longest accepted step is 4/1024 = 2⁻⁸ s: g·h is exact.
        s.controller.rate_hz = 1024.0;
        s.controller.observer_bandwidth_rad_s = g;
        s
    }

    #[test]
    fn observer_bandwidths_beyond_the_discretisations_limit_are_refused_with_the_limit() {
        use Discretization::*;
        for (method, limit, g_max_text) in [
            (Euler, 2.0, "512"),
            (RungeKutta4, 2.78, "711.68"),
            (AdamsBashforth2, 1.0, "256"),
        ] {
            let g_max = limit * 256.0;
            for kind in [ControllerKind::Lqr, ControllerKind::LqrDob] {
                let below = scenario(kind, method, [1.0, 2.0, g_max - 0.5]);
                assert!(below.validate().is_ok(), "{method:?} {kind:?}");
                for axis in [0, 2] {
                    let mut g = [1.0, 2.0, 5.0];
                    g[axis] = g_max;
                    let err = scenario(kind, method, g)
                        .validate()
                        .unwrap_err()
                        .to_string();
                    let field = format!("controller.observer_bandwidth_rad_s[{axis}]");
                    assert!(err.contains(&field), "{err}");
                    assert!(err.contains("too high for the controller rate"), "{err}");
                    assert!(err.contains(&format!("g·h < {}", Num(limit))), "{err}");
                    assert!(err.contains(&format!("below {g_max_text} rad/s")), "{err}");
                    assert!(err.contains("rate_hz = 1024 Hz"), "{err}");
                }
            }
            // The PID baseline has no observer.
            let pid = scenario(ControllerKind::Pid, method, [g_max; 3]);
            assert!(pid.validate().is_ok(), "{method:?}");
        }
    }
}
