//! The scenario's controller: its design (LQR gain from `hexadob-design`, or
//! the PID baseline's gains) and the flight code in f64 or f32.
//!
//! - `lqr` and `lqr+dob`: K from the CARE of eqs. 20–23 with Q = diag(q_diag),
//!   r = diag(r_diag) on the model of eq. 16 with the *nominal* V^N; `lqr+dob`
//!   enables the observer of eqs. 28–34 with bandwidths g.
//! - `pid`: per-axis gains placing a triple pole at −ω_c on the nominal axis
//!   (see `hexadob_control::pid`); no observer.

use crate::error::SimError;
use crate::faults::FaultHandling;
use crate::scenario::{ActuatorModel, ControllerKind, Precision, ReferenceKind, Scenario};
use hexadob_control::fault_detection::FaultDetectionSettings;
use hexadob_control::{
    AttitudeController, ControllerSettings, FeedbackLaw, InputEnvelope, Mixer, MixerLimits,
    ObserverSettings, PidGains, Real, RotorGeometry,
};
use hexadob_design::error::Num;
use hexadob_design::linalg::eigenvalues;
use hexadob_design::lqr::{attitude_model, design_attitude_lqr, InputUnits};
use hexadob_design::riccati::CareSettings;
use hexadob_design::robustness::{delta_g, DeltaG, L1Settings};
use hexadob_design::DesignError;
use nalgebra::{Complex, DMatrix, Matrix4xX, SMatrix, Vector3};

/// The scenario's design: the gain the controller flies with, how it was
/// obtained, and the closed loop it gives on the nominal model. Built once
/// here ([`ControllerDesign::for_scenario`]) for the simulator, `design` and
/// `reproduce` alike.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerDesign {
    /// The law.
    pub kind: ControllerKind,
    /// K (3×9) of u = −K·x (eq. 22); for PID the equivalent diagonal gain.
    pub k: SMatrix<f64, 3, 9>,
    /// S of eq. 21, the CARE solution (`None` for PID).
    pub s: Option<SMatrix<f64, 9, 9>>,
    /// B of eq. 16 for the nominal V^N.
    pub b: SMatrix<f64, 9, 3>,
    /// A_H = A − B·K (eq. 25) for the nominal model.
    pub a_h: SMatrix<f64, 9, 9>,
    /// Eigenvalues of A − B·K (eq. 24) for the nominal model.
    pub closed_loop_poles: Vec<Complex<f64>>,
    /// Relative CARE residual of the LQR solve (`None` for PID).
    pub care_relative_residual: Option<f64>,
    /// Iterations of the CARE solve (`None` for PID).
    pub care_iterations: Option<usize>,
    /// V^N (eq. 11) of the nominal vehicle.
    pub v_nominal: Vector3<f64>,
    /// Observer bandwidths g, rad/s (used by `lqr+dob`).
    pub observer_bandwidth_rad_s: Vector3<f64>,
}

impl ControllerDesign {
    /// Designs the scenario's controller on the nominal vehicle.
    pub fn for_scenario(scenario: &Scenario) -> Result<Self, SimError> {
        let c = &scenario.controller;
        let v_nominal = scenario.vehicle.v_diag();
        let design_err = |source: hexadob_design::DesignError| SimError::Design { source };
        let (a, b) = attitude_model(&v_nominal).map_err(design_err)?;
        let (k, s, poles, residual, iterations) = match c.kind {
            ControllerKind::Lqr | ControllerKind::LqrDob => {
                let q = SMatrix::<f64, 9, 9>::from_diagonal(&c.q_diag.into());
                let r = SMatrix::<f64, 3, 3>::from_diagonal(&c.r_diag.into());
                let d = design_attitude_lqr(
                    &v_nominal,
                    &q,
                    &r,
                    InputUnits::RotorSpeedSquared,
                    &CareSettings::default(),
                )
                .map_err(design_err)?;
                (
                    d.k,
                    Some(d.s),
                    d.closed_loop_poles.clone(),
                    Some(d.diagnostics.relative_residual),
                    Some(d.diagnostics.iterations),
                )
            }
            ControllerKind::Pid => {
                let gains = PidGains::pole_placement(&v_nominal, &c.pid_bandwidth_rad_s.into())
                    .map_err(|source| SimError::Controller { source })?;
                let k = gains.to_gain_matrix();
                // Bounded QR: nalgebra's complex_eigenvalues loops for ever on some inputs.
                let a_cl = a - b * k;
                let poles = eigenvalues(
                    &DMatrix::from_column_slice(9, 9, a_cl.as_slice()),
                    "the PID closed loop A − BK",
                )
                .map_err(design_err)?;
                (k, None, poles, None, None)
            }
        };
        Ok(Self {
            kind: c.kind,
            k,
            s,
            b,
            a_h: a - b * k,
            closed_loop_poles: poles,
            care_relative_residual: residual,
            care_iterations: iterations,
            v_nominal,
            observer_bandwidth_rad_s: c.observer_bandwidth_rad_s.into(),
        })
    }

    /// δ_G of Theorem 9 (eq. 35) for this closed loop A_H and the observer
    /// bandwidths g.
    pub fn delta_g(&self, settings: &L1Settings) -> Result<DeltaG, DesignError> {
        delta_g(&self.a_h, &self.b, &self.observer_bandwidth_rad_s, settings)
    }
}

/// The flight controller in the scenario's precision, for the airframe's
/// rotor count (six unless `[airframe]` says otherwise).
#[derive(Debug, Clone)]
pub enum FlightController {
    /// Double precision, six rotors.
    F64(Box<AttitudeController<f64>>),
    /// Single precision, as on a microcontroller, six rotors.
    F32(Box<AttitudeController<f32>>),
    /// Double precision, four rotors.
    F64Quad(Box<AttitudeController<f64, 4>>),
    /// Single precision, four rotors.
    F32Quad(Box<AttitudeController<f32, 4>>),
    /// Double precision, eight rotors.
    F64Octa(Box<AttitudeController<f64, 8>>),
    /// Single precision, eight rotors.
    F32Octa(Box<AttitudeController<f32, 8>>),
}

/// The mixer's matrix of the scenario's `[airframe]` normalised by the nominal
/// vehicle ([`crate::airframe::flight_mixer_effectiveness`]); `None` without
/// `[airframe]` (eq. 9's hexarotor, built from its geometry).
fn mixer_matrix(scenario: &Scenario) -> Result<Option<Matrix4xX<f64>>, SimError> {
    match &scenario.airframe {
        None => Ok(None),
        Some(airframe) => {
            crate::airframe::flight_mixer_effectiveness(airframe, &scenario.vehicle).map(Some)
        }
    }
}

/// The mixer's rotor limits in precision `T`.
fn mixer_limits<T: Real>(scenario: &Scenario) -> MixerLimits<T> {
    MixerLimits {
        speed_min_rad_s: T::lit(scenario.actuators.speed_min_rad_s),
        speed_max_rad_s: T::lit(scenario.actuators.speed_max_rad_s),
    }
}

/// The settings for an airframe of N rotors with mixer matrix `m` (4×N).
fn settings_n<T: Real, const N: usize>(
    scenario: &Scenario,
    design: &ControllerDesign,
    m: &Matrix4xX<f64>,
) -> ControllerSettings<T, N> {
    let m = SMatrix::<T, 4, N>::from_fn(|r, c| T::lit(m[(r, c)]));
    settings::<T>(scenario, design).with_rotors(m, mixer_limits(scenario))
}

/// Builds the mixer of an airframe's matrix `m` (4×N), as the flight code
/// would: the check of `[airframe]` against the rotor limits.
pub(crate) fn check_mixer(m: &Matrix4xX<f64>, scenario: &Scenario) -> Result<(), SimError> {
    let err = |source: hexadob_control::SettingsError| SimError::Controller { source };
    let limits = mixer_limits::<f64>(scenario);
    match m.ncols() {
        4 => Mixer::<f64, 4>::from_effectiveness(SMatrix::from_column_slice(m.as_slice()), limits)
            .map(|_| ()),
        6 => Mixer::<f64, 6>::from_effectiveness(SMatrix::from_column_slice(m.as_slice()), limits)
            .map(|_| ()),
        _ => Mixer::<f64, 8>::from_effectiveness(SMatrix::from_column_slice(m.as_slice()), limits)
            .map(|_| ()),
    }
    .map_err(err)
}

fn settings<T: Real>(scenario: &Scenario, design: &ControllerDesign) -> ControllerSettings<T> {
    let c = &scenario.controller;
    let v = design.v_nominal.map(T::lit);
    let law = FeedbackLaw::Lqr(design.k.map(T::lit));
    let mixer = match scenario.actuators.model {
        ActuatorModel::Ideal => None,
        // Built in T directly, as before airframes existed (bit for bit); an
        // `[airframe]` replaces it by its matrix (`settings_n`).
        ActuatorModel::Rotors => Some((RotorGeometry::hexarotor_eq9(), mixer_limits(scenario))),
    };
    ControllerSettings {
        law,
        observer: ObserverSettings {
            g_obs_rad_s: design.observer_bandwidth_rad_s.map(T::lit),
            v_nominal: v,
            discretization: c.discretization,
            enabled: c.kind == ControllerKind::LqrDob,
        },
        observer_start: c.observer_start,
        integral_limit_rad_s: Vector3::repeat(T::lit(c.integral_limit_rad_s)),
        freeze_integral_on_saturation: true,
        pitch_guard_rad: T::lit(c.pitch_guard_deg.to_radians()),
        prefilter_time_constant_s: Some(
            Vector3::from(scenario.reference.prefilter_time_constant_s).map(T::lit),
        ),
        mixer,
        allocation: c.allocation.method(),
        envelope: InputEnvelope::at_rate_hz(T::lit(c.rate_hz)),
        // `"observer"`: the flight code detects and isolates a lost rotor
        // from Δ̂ itself (hexadob_control::fault_detection, its defaults).
        fault_detection: (c.fault_handling == FaultHandling::Observer)
            .then(FaultDetectionSettings::default),
        ..ControllerSettings::hexarotor_default(v, design.k.map(T::lit))
    }
}

/// Refuses setpoints and initial rates that the flight code's input envelope
/// (its defaults, [`InputEnvelope::at_rate_hz`]) would reject on every
/// sample: the run would fly the safe idle, not the scenario.
fn check_envelope(scenario: &Scenario) -> Result<(), SimError> {
    let envelope = InputEnvelope::at_rate_hz(scenario.controller.rate_hz);
    let angle_deg = envelope.max_abs_angle_rad.to_degrees();
    let r = &scenario.reference;
    for i in 0..3 {
        let (field, largest) = match r.kind {
            ReferenceKind::Hover => ("reference.attitude_deg", r.attitude_deg[i].abs()),
            ReferenceKind::Square => (
                "reference.amplitude_deg",
                r.attitude_deg[i].abs() + r.amplitude_deg[i].abs(),
            ),
        };
        if !largest.is_finite() || largest > angle_deg {
            return Err(SimError::invalid(
                format!("{field}[{i}]"),
                format!(
                    "asks for setpoints up to {largest} deg, beyond the flight code's input \
                     envelope of +-{angle_deg} deg"
                ),
            ));
        }
    }
    let rate_deg_s = envelope.max_abs_rate_rad_s.to_degrees();
    for (i, w) in scenario.simulation.initial_rate_deg_s.iter().enumerate() {
        if !w.is_finite() || w.abs() > rate_deg_s {
            return Err(SimError::invalid(
                format!("simulation.initial_rate_deg_s[{i}]"),
                format!(
                    "{w} deg/s is beyond the flight code's input envelope of +-{rate_deg_s:.0} \
                     deg/s (a gyroscope's full scale is 2000-4000 deg/s)"
                ),
            ));
        }
    }
    Ok(())
}

impl FlightController {
    /// Builds the flight code for a scenario and its design. Refuses a
    /// vehicle whose hover collective u_T = m·g/b (eq. 8), the collective
    /// the loop feeds the controller, is not a finite number in the
    /// controller's precision: the controller would reject every sample.
    pub fn new(scenario: &Scenario, design: &ControllerDesign) -> Result<Self, SimError> {
        let err = |source: hexadob_control::SettingsError| SimError::Controller { source };
        check_envelope(scenario)?;
        let matrix = mixer_matrix(scenario)?;
        let u_t = 6.0 * scenario.vehicle.hover_rotor_speed_sq_rad2_s2();
        let representable = match scenario.controller.precision {
            Precision::F64 => u_t.is_finite(),
            Precision::F32 => f32::lit(u_t).is_finite(),
        };
        if !representable {
            return Err(SimError::invalid(
                "vehicle.mass_kg",
                format!(
                    "gives a hover collective u_T = m*g/b = {} rad^2/s^2 (mass {} kg) that \
                     overflows the controller's {} numbers",
                    Num(u_t),
                    Num(scenario.vehicle.mass_kg),
                    match scenario.controller.precision {
                        Precision::F64 => "f64",
                        Precision::F32 => "f32",
                    }
                ),
            ));
        }
        let f64 = scenario.controller.precision == Precision::F64;
        Ok(match (matrix, f64) {
            (None, true) => Self::F64(Box::new(
                AttitudeController::new(settings::<f64>(scenario, design)).map_err(err)?,
            )),
            (None, false) => Self::F32(Box::new(
                AttitudeController::new(settings::<f32>(scenario, design)).map_err(err)?,
            )),
            (Some(m), f64) => match (m.ncols(), f64) {
                (4, true) => Self::F64Quad(Box::new(
                    AttitudeController::new(settings_n(scenario, design, &m)).map_err(err)?,
                )),
                (4, false) => Self::F32Quad(Box::new(
                    AttitudeController::new(settings_n(scenario, design, &m)).map_err(err)?,
                )),
                (6, true) => Self::F64(Box::new(
                    AttitudeController::new(settings_n(scenario, design, &m)).map_err(err)?,
                )),
                (6, false) => Self::F32(Box::new(
                    AttitudeController::new(settings_n(scenario, design, &m)).map_err(err)?,
                )),
                (_, true) => Self::F64Octa(Box::new(
                    AttitudeController::new(settings_n(scenario, design, &m)).map_err(err)?,
                )),
                (_, false) => Self::F32Octa(Box::new(
                    AttitudeController::new(settings_n(scenario, design, &m)).map_err(err)?,
                )),
            },
        })
    }
}
