//! A closed-loop run: the flight controller of `hexadob-control` against the
//! nonlinear plant, sample by sample.
//!
//! Per controller step k (period h = 1/rate, t_k = k·h):
//!
//! 1. the sensors read the true η (eq. 1, from the quaternion, by an
//!    [`EulerTracker`]) and Ω;
//! 2. the controller steps (prefilter eq. 47, LQR eq. 22, observer eqs. 31–33,
//!    mixer eqs. 8–10) and returns u, the applied input and Δ̂;
//! 3. the actuators take the command: `ideal` applies τ = J·V·(u + w_in) with
//!    the *true* J and V = diag(s)·V(true vehicle); `rotors` sends the ω² to the
//!    rotor bank (limits, motor lag) and τ = s∘τ_eq9(ω²(t)) with the true b, k,
//!    d — or, with `[airframe]`, τ = s∘(E·ω²(t)) with the moment rows of the
//!    true airframe's effectiveness E ([`crate::airframe`]); a torque-entry disturbance adds w in N·m (eq. 13 read literally), an
//!    input-entry one adds J·V·w (PAPER-NOTES);
//! 4. the true total disturbance of eq. 26, Δ = (V^N)⁻¹·ẍ1 − u_applied, is
//!    evaluated exactly from the plant's own derivative at t_k: Ω̇ from
//!    Euler's equation (eq. 4), η̈ = W·Ω̇ + Ẇ·Ω, ẍ1 = η̈ − r̈;
//! 5. the plant advances over h by `plant_steps_per_control` RK4 steps.
//!
//! The run stops with [`SimError::Diverged`] when the state stops being
//! finite, |θ| reaches `max_abs_pitch_deg` (the Euler-angle error model is
//! singular at 90°, Remark 5) or a true body rate leaves the flight code's
//! input envelope (`max_abs_rate_rad_s`, 100 rad/s by default: beyond it the
//! controller holds its last command, so the loop is open), and with [`SimError::InputRejected`] when the
//! controller rejects more than [`crate::metrics::MAX_REJECTED_FRACTION`] of
//! its samples (holding its last command instead of using them).
//!
//! The faults are stepped in `run/fault_steps.rs` and the divergence checks
//! live in `run/divergence.rs`.
//!
//! ## Recording
//!
//! Every `output_every`-th sample goes to a [`SampleSink`] as the loop makes
//! it, so that memory stays flat in the run length: the CLI writes each as a
//! CSV row. [`NoRecording`] compiles the recording out of the loop (its
//! [`SampleSink::RECORDS`] is `false`); a `Vec<Sample>` keeps every sample
//! (what [`Simulation::run`] returns: for short runs and tests).

use crate::airframe::{effectiveness, rotor_moments_b_nm};
use crate::controllers::{ControllerDesign, FlightController};
use crate::disturbance::{Disturbance, Entry, TimeSeries};
use crate::error::SimError;
use crate::euler_tracking::EulerTracker;
use crate::faults::FaultSpec;
use crate::metrics::{MetricSample, Metrics, MetricsAccumulator};
use crate::plant::{euler_accelerations_at, AttitudeState, Plant};
use crate::rotors::RotorBank;
use crate::scenario::{ActuatorModel, Scenario};
use crate::sensors::Sensors;
use crate::vehicle::VehicleParams;
use hexadob_control::attitude::EulerAngles;
use hexadob_control::{Attitude, AttitudeController, Command, Measurement, Real, Reference};
use nalgebra::{Matrix6xX, UnitQuaternion, Vector3};
use std::sync::Arc;
use std::time::Instant;

mod divergence;
mod fault_steps;
mod sample;

use divergence::DivergenceLimits;
use fault_steps::FaultSteps;
pub use sample::{RotorSpeeds, Sample, ROTOR_COLUMNS, TIMESERIES_COLUMNS};

/// Why a [`SampleSink`] could not take a sample: the sink's own error, kept as the
/// source (Display says only that the sink failed).
#[derive(Debug, Clone)]
pub struct SinkError(Arc<dyn std::error::Error + Send + Sync + 'static>);

impl SinkError {
    /// Wraps the sink's error.
    pub fn new(e: impl std::error::Error + Send + Sync + 'static) -> Self {
        Self(Arc::new(e))
    }

    /// The sink's error.
    pub fn inner(&self) -> &(dyn std::error::Error + Send + Sync + 'static) {
        &*self.0
    }
}

impl std::fmt::Display for SinkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the sample sink failed")
    }
}

impl std::error::Error for SinkError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&*self.0)
    }
}

impl PartialEq for SinkError {
    /// The same error (the sink's errors need not be comparable).
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// Where the recorded samples of a run go, in order, as the loop makes them.
pub trait SampleSink {
    /// Whether the loop builds and hands over samples at all. `false` (as for
    /// [`NoRecording`]) removes the recording from the loop at compile time.
    const RECORDS: bool = true;

    /// Takes one recorded sample. An error stops the run with
    /// [`SimError::Recording`].
    fn record(&mut self, sample: &Sample) -> Result<(), SinkError>;
}

/// Records nothing: the loop as fast as it goes (`hexadob bench`).
#[derive(Debug, Clone, Copy, Default)]
pub struct NoRecording;

impl SampleSink for NoRecording {
    const RECORDS: bool = false;

    #[inline(always)]
    fn record(&mut self, _: &Sample) -> Result<(), SinkError> {
        Ok(())
    }
}

/// Keeps every sample in memory (about 230 bytes each).
impl SampleSink for Vec<Sample> {
    #[inline]
    fn record(&mut self, sample: &Sample) -> Result<(), SinkError> {
        self.push(*sample);
        Ok(())
    }
}

impl<S: SampleSink + ?Sized> SampleSink for &mut S {
    const RECORDS: bool = S::RECORDS;

    #[inline(always)]
    fn record(&mut self, sample: &Sample) -> Result<(), SinkError> {
        (**self).record(sample)
    }
}

/// What [`Simulation::run_with`] reports (the samples went to the sink).
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// The metrics of the whole run.
    pub metrics: Metrics,
    /// Whether rotor speeds are modelled (and recorded).
    pub rotors_modelled: bool,
    /// Samples handed to the sink.
    pub recorded: u64,
}

/// What a run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutput {
    /// Recorded samples (every `output_every`-th controller sample), empty if
    /// the run was not recorded.
    pub samples: Vec<Sample>,
    /// The metrics of the whole run.
    pub metrics: Metrics,
    /// Whether rotor speeds are modelled (and recorded).
    pub rotors_modelled: bool,
}

/// A scenario ready to run.
#[derive(Debug, Clone)]
pub struct Simulation {
    design: ControllerDesign,
    controller: FlightController,
    /// The rotor bank, of the flight controller's rotor count.
    bank: Bank,
    world: World,
}

/// The rotors when they are modelled, one variant per rotor count flown
/// ([`crate::airframe::FLOWN_ROTOR_COUNTS`]).
#[derive(Debug, Clone)]
enum Bank {
    /// Ideal actuation: no rotors.
    None,
    Four(RotorBank<4>),
    Six(RotorBank<6>),
    Eight(RotorBank<8>),
}

/// Everything outside the flight computer: the vehicle, its actuators, the
/// disturbance, the sensors and the scenario that sets them up.
#[derive(Debug, Clone)]
struct World {
    scenario: Scenario,
    plant: Plant,
    disturbance: Disturbance,
    sensors: Sensors,
    /// True vehicle.
    truth: VehicleParams,
    /// E (6×N) of the true airframe when the scenario has `[airframe]`; `None`:
    /// the rotor torques are eq. 9 of `truth`, in eq. 9's own arithmetic.
    airframe_e: Option<Matrix6xX<f64>>,
    /// s∘V(true vehicle), rad/s² per rad²/s².
    v_true: Vector3<f64>,
    /// J∘V of the true vehicle: torque per unit of u, N·m per rad²/s².
    jv_true: Vector3<f64>,
    /// 1/V^N per axis (V^N is the controller's model).
    inv_v_nominal: Vector3<f64>,
    /// s, the input-gain scale.
    gain_scale: Vector3<f64>,
    /// Collective u_T for hover: m·g/b of the nominal vehicle.
    u_t: f64,
    /// The scenario's `[[fault]]` entries in time order (stable for equal times).
    faults: Vec<FaultSpec>,
}

impl Simulation {
    /// Builds the run: designs the controller (LQR, eqs. 20–23), the true
    /// vehicle, actuators, disturbance (with `series` data in the order of
    /// `[[disturbance.series]]`) and sensors.
    pub fn new(scenario: &Scenario, series: &[TimeSeries]) -> Result<Self, SimError> {
        scenario.validate()?;
        let design = ControllerDesign::for_scenario(scenario)?;
        let controller = FlightController::new(scenario, &design)?;
        let truth = scenario.vehicle.scaled(&scenario.uncertainty.vehicle);
        truth.validate_at("uncertainty.vehicle (true vehicle)")?;
        let gain_scale = Vector3::from(scenario.uncertainty.input_gain_scale);
        let v_true = gain_scale.component_mul(&truth.v_diag());
        let j_true = truth.inertia_diag_kg_m2();
        let sim = &scenario.simulation;
        let eta0 = Vector3::from(sim.initial_attitude_deg).map(f64::to_radians);
        let omega0 = Vector3::from(sim.initial_rate_deg_s).map(f64::to_radians);
        let state = AttitudeState {
            q_ib: UnitQuaternion::from_euler_angles(eta0[0], eta0[1], eta0[2]),
            omega_b_rad_s: omega0,
        };
        let plant = Plant::new(j_true, state);
        let airframe_e = scenario.airframe.as_ref().map(|airframe| {
            let s = &scenario.uncertainty.vehicle;
            let rotors: Vec<_> = airframe
                .rotors(&scenario.vehicle)
                .iter()
                .map(|r| r.scaled(s.arm, s.thrust_coeff, s.torque_coeff))
                .collect();
            effectiveness(&rotors)
        });
        let hover_sq = scenario.vehicle.hover_rotor_speed_sq_rad2_s2();
        let rotor_count = airframe_e.as_ref().map_or(6, |e| e.ncols());
        // Each rotor starts at its share of m·g/b (u_T = 6·hover_sq).
        let share = 6.0 * hover_sq / rotor_count as f64;
        let settings = scenario.actuators.rotor_settings();
        let bank = match (scenario.actuators.model, rotor_count) {
            (ActuatorModel::Ideal, _) => Bank::None,
            (ActuatorModel::Rotors, 4) => Bank::Four(RotorBank::uniform(settings, share)?),
            (ActuatorModel::Rotors, 8) => Bank::Eight(RotorBank::uniform(settings, share)?),
            (ActuatorModel::Rotors, _) => Bank::Six(RotorBank::uniform(settings, hover_sq)?),
        };
        let disturbance = Disturbance::build(&scenario.disturbance, scenario.horizon_s(), series)?;
        let sensors = Sensors::new(&scenario.sensors)?;
        Ok(Self {
            design,
            controller,
            bank,
            world: World {
                scenario: scenario.clone(),
                inv_v_nominal: scenario.vehicle.v_diag().map(|v| 1.0 / v),
                plant,
                disturbance,
                sensors,
                truth,
                airframe_e,
                v_true,
                jv_true: j_true.component_mul(&v_true),
                gain_scale,
                u_t: 6.0 * hover_sq,
                faults: {
                    let mut f = scenario.fault.clone();
                    f.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
                    f
                },
            },
        })
    }

    /// The controller design used (K, closed-loop poles, residual).
    pub fn design(&self) -> &ControllerDesign {
        &self.design
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.world.scenario
    }

    /// The true vehicle's input gain s∘V(true), the V the plant really has.
    pub fn v_true(&self) -> Vector3<f64> {
        self.world.v_true
    }

    /// Whether rotor speeds are modelled (the time series then has the first
    /// [`Simulation::rotor_count`] of [`ROTOR_COLUMNS`]).
    pub fn rotors_modelled(&self) -> bool {
        !matches!(self.bank, Bank::None)
    }

    /// The number of modelled rotors, whose speeds each [`Sample`] records
    /// (0 with ideal actuation).
    pub fn rotor_count(&self) -> usize {
        match self.bank {
            Bank::None => 0,
            Bank::Four(_) => 4,
            Bank::Six(_) => 6,
            Bank::Eight(_) => 8,
        }
    }

    /// Runs the scenario, keeping every `output_every`-th sample in memory if
    /// `record` (memory grows with the run: for long runs use
    /// [`Simulation::run_with`] and a sink that writes them out); `progress`
    /// is called with the fraction done about a hundred times.
    pub fn run(&mut self, record: bool, progress: impl FnMut(f64)) -> Result<RunOutput, SimError> {
        if record {
            let s = &self.world.scenario.simulation;
            let steps = (s.duration_s * self.world.scenario.controller.rate_hz).round() as u64;
            let mut samples = Vec::with_capacity((steps / u64::from(s.output_every) + 1) as usize);
            let summary = self.run_with(&mut samples, progress)?;
            Ok(RunOutput {
                samples,
                metrics: summary.metrics,
                rotors_modelled: summary.rotors_modelled,
            })
        } else {
            let summary = self.run_with(&mut NoRecording, progress)?;
            Ok(RunOutput {
                samples: Vec::new(),
                metrics: summary.metrics,
                rotors_modelled: summary.rotors_modelled,
            })
        }
    }

    /// Runs the scenario, handing every `output_every`-th sample to `sink` as
    /// it is made; `progress` is called with the fraction done about a hundred
    /// times.
    pub fn run_with<S: SampleSink>(
        &mut self,
        sink: &mut S,
        progress: impl FnMut(f64),
    ) -> Result<RunSummary, SimError> {
        // One loop per precision of the flight code, so that an f64
        // controller's command is read in place.
        let w = &mut self.world;
        match (&mut self.controller, &mut self.bank) {
            (FlightController::F64(c), Bank::None) => w.run(c, None, sink, progress),
            (FlightController::F32(c), Bank::None) => w.run(c, None, sink, progress),
            (FlightController::F64(c), Bank::Six(b)) => w.run(c, Some(b), sink, progress),
            (FlightController::F32(c), Bank::Six(b)) => w.run(c, Some(b), sink, progress),
            (FlightController::F64Quad(c), Bank::Four(b)) => w.run(c, Some(b), sink, progress),
            (FlightController::F32Quad(c), Bank::Four(b)) => w.run(c, Some(b), sink, progress),
            (FlightController::F64Octa(c), Bank::Eight(b)) => w.run(c, Some(b), sink, progress),
            (FlightController::F32Octa(c), Bank::Eight(b)) => w.run(c, Some(b), sink, progress),
            // Not built by `Simulation::new`: both follow the airframe's rotor count.
            _ => Err(SimError::invalid(
                "airframe",
                "gives the flight controller and the rotor bank different rotor counts",
            )),
        }
    }
}

impl World {
    /// Body torques at the stage times t_k + m·`grid_s` of one controller
    /// step, N·m: `tau[m]` with w(t) from `w[m]` and the held input
    /// `u_applied` (ideal actuation) or the rotor bank's ω²(t).
    #[inline(always)]
    fn fill_torques_b_nm<const N: usize>(
        &self,
        bank: Option<&RotorBank<N>>,
        grid_s: f64,
        u_applied: &Vector3<f64>,
        w: &[Vector3<f64>],
        tau: &mut [Vector3<f64>],
    ) {
        let entry = self.disturbance.entry();
        match bank {
            None => {
                // τ = J·V·u (+ J·V·w for input entry, + w for torque entry).
                let base = self.jv_true.component_mul(u_applied);
                match entry {
                    Entry::Input => {
                        for (t, w) in tau.iter_mut().zip(w) {
                            *t = base + self.jv_true.component_mul(w);
                        }
                    }
                    Entry::Torque => {
                        for (t, w) in tau.iter_mut().zip(w) {
                            *t = base + w;
                        }
                    }
                }
            }
            Some(bank) => {
                for (m, (t, w)) in tau.iter_mut().zip(w).enumerate() {
                    let omega_sq = bank.omega_sq_at(m as f64 * grid_s);
                    // Without `[airframe]` N is 6 (eq. 9 of `truth`); with
                    // one, E has N columns.
                    let moments = match (&self.airframe_e, <&[f64; 6]>::try_from(&omega_sq[..])) {
                        (None, Ok(eq9)) => self.truth.rotor_torques_b_nm(eq9),
                        (Some(e), _) => rotor_moments_b_nm(e, &omega_sq),
                        (None, Err(_)) => Vector3::zeros(),
                    };
                    let rotors = self.gain_scale.component_mul(&moments);
                    *t = match entry {
                        Entry::Input => rotors + self.jv_true.component_mul(w),
                        Entry::Torque => rotors + w,
                    };
                }
            }
        }
    }

    /// The collective thrust of rotor speeds squared `omega_sq`, N: the true
    /// airframe's thrust along −z, or b·Σω² of the true vehicle (eq. 7).
    fn thrust_n(&self, omega_sq: &[f64]) -> f64 {
        match &self.airframe_e {
            Some(e) => -omega_sq
                .iter()
                .enumerate()
                .map(|(i, w)| e[(5, i)] * w)
                .sum::<f64>(),
            None => self.truth.thrust_coeff_n_s2 * omega_sq.iter().sum::<f64>(),
        }
    }

    /// m·g of the true vehicle, N.
    fn weight_n(&self) -> f64 {
        self.truth.mass_kg * self.truth.gravity_m_s2
    }

    /// The closed loop with `controller`, the flight code in precision `T`.
    fn run<T: Real, const N: usize, S: SampleSink>(
        &mut self,
        controller: &mut AttitudeController<T, N>,
        mut bank: Option<&mut RotorBank<N>>,
        sink: &mut S,
        mut progress: impl FnMut(f64),
    ) -> Result<RunSummary, SimError> {
        let started = Instant::now();
        let sim = self.scenario.simulation;
        let h = 1.0 / self.scenario.controller.rate_hz;
        let steps = (sim.duration_s * self.scenario.controller.rate_hz).round() as u64;
        let substeps = sim.plant_steps_per_control;
        let hp = h / f64::from(substeps);
        let output_every = u64::from(sim.output_every);
        let limits = DivergenceLimits {
            max_pitch_rad: sim.max_abs_pitch_deg.to_radians(),
            max_rate_rad_s: controller.settings().envelope.max_abs_rate_rad_s.to_f64(),
        };
        let mut acc = MetricsAccumulator::new(sim.settle_time_s());
        let mut recorded = 0u64;
        let mut rejections = Rejections::new(steps);
        let report_every = (steps / 100).max(1);
        // w at the RK4 stage times of one controller step: t_k + m·hp/2.
        let grid = 0.5 * hp;
        let stages = 2 * substeps as usize + 1;
        let mut sampler = self.disturbance.stage_sampler(h, grid, stages);
        let mut w_stages = vec![Vector3::zeros(); stages];
        let mut tau_stages = vec![Vector3::zeros(); stages];
        let perfect_sensors = self.sensors.is_perfect();
        let mut setpoints = self.scenario.reference.setpoint_schedule(h);
        // η with its sines and cosines, read off the quaternion (eq. 1)
        // sample after sample.
        let mut tracker = EulerTracker::new(&self.plant.state.q_ib);
        let mut attitude = *tracker.angles();

        // The metrics of step k are added during step k + 1 (see below).
        let mut pending: Option<MetricSample> = None;
        let mut faults = FaultSteps::new(&self.faults, self.scenario.controller.fault_handling);

        for k in 0..steps {
            let t_k = k as f64 * h;
            // Work that does not need η(k) comes first, so that it runs while
            // the attitude extraction of the last step completes.
            self.disturbance.fill_stages(&mut sampler, k, &mut w_stages);
            let p = Vector3::from(setpoints.at(k));
            if let Some(sample) = &pending {
                acc.add(sample);
            }

            let eta = attitude.eta_rad;
            let omega = self.plant.state.omega_b_rad_s;
            let (measured, omega_meas) = if perfect_sensors {
                (attitude, omega)
            } else {
                let (eta_meas, omega_meas) = self.sensors.measure(&eta, &omega);
                (EulerAngles::from_angles(&eta_meas), omega_meas)
            };
            faults.tell_controller(t_k, controller);
            let cmd = controller.step(
                &Measurement {
                    attitude: Attitude::Resolved(euler_in_precision(&measured)),
                    omega_b_rad_s: omega_meas.map(T::lit),
                },
                &Reference::hold(p.map(T::lit), T::lit(self.u_t)),
                T::lit(h),
            );
            let out = CommandView::new(cmd);
            let rejected = cmd.flags.rejected();
            if rejected {
                rejections.add(k, t_k, &cmd.flags)?;
            }
            if let Some(bank) = bank.as_deref_mut() {
                faults.apply_to_bank(t_k, bank);
                bank.command(&cmd.omega_sq.map(T::to_f64));
            }
            if faults.watched() {
                let thrust_mg = bank
                    .as_deref()
                    .map(|b| self.thrust_n(&b.omega_sq_rad2_s2()) / self.weight_n());
                let err_deg = wrap_angles(eta - out.r_rad).map(f64::to_degrees);
                faults.note(t_k, cmd.flags.failed_rotors, &err_deg, omega[2], thrust_mg);
            }
            // The torque depends on time only over [t_k, t_k + h]: it is
            // evaluated once per stage time and shared by neighbouring substeps.
            self.fill_torques_b_nm(
                bank.as_deref(),
                grid,
                &out.u_applied,
                &w_stages,
                &mut tau_stages,
            );

            // Eq. 26 from the plant's own derivative at t_k.
            let omega_dot = self.plant.angular_acceleration_b(&tau_stages[0]);
            let eta_ddot = euler_accelerations_at(&attitude, &omega, &omega_dot);
            let x1_ddot = eta_ddot - out.r_ddot_rad_s2;
            let delta = x1_ddot.component_mul(&self.inv_v_nominal) - out.u_applied;

            let err_rad = wrap_angles(eta - out.r_rad);
            let err_deg = err_rad.map(f64::to_degrees);
            pending = Some(MetricSample {
                t_s: t_k,
                err_deg: err_deg.into(),
                delta_hat: out.delta_hat.into(),
                delta: delta.into(),
                u: out.u.into(),
                saturated: cmd.flags.thrust_limited || cmd.flags.torque_limited(),
                rotor_limited: cmd.flags.saturated_rotors != 0,
                near_singularity: cmd.flags.near_singularity,
                rejected,
            });
            if S::RECORDS && k % output_every == 0 {
                let sample = Sample {
                    t_s: t_k,
                    eta_deg: eta.map(f64::to_degrees).into(),
                    ref_deg: out.r_rad.map(f64::to_degrees).into(),
                    err_deg: err_deg.into(),
                    u: out.u.into(),
                    delta_hat: out.delta_hat.into(),
                    delta: delta.into(),
                    w: w_stages[0].into(),
                    rotor_speed_rad_s: bank.as_deref().map_or(RotorSpeeds::NONE, |b| {
                        RotorSpeeds::from_slice(&b.speed_rad_s())
                    }),
                };
                sink.record(&sample)
                    .map_err(|source| SimError::Recording { t_s: t_k, source })?;
                recorded += 1;
            }

            // Plant over [t_k, t_k + h].
            for taus in tau_stages.windows(3).step_by(2) {
                if let Ok(taus) = <&[Vector3<f64>; 3]>::try_from(taus) {
                    self.plant.step_rk4_timed(hp, taus);
                }
            }
            if let Some(bank) = bank.as_deref_mut() {
                bank.advance(h);
            }
            attitude = *tracker.update(&self.plant.state.q_ib);
            limits.check(&self.plant.state, t_k + h, &attitude.eta_rad)?;
            if k % report_every == 0 {
                progress(k as f64 / steps as f64);
            }
        }
        if let Some(sample) = pending {
            acc.add(&sample);
        }
        progress(1.0);
        let mut metrics = acc.finish(&self.scenario.name, started.elapsed().as_secs_f64());
        metrics.fault = faults.metrics(steps as f64 * h);
        Ok(RunSummary {
            metrics,
            rotors_modelled: bank.is_some(),
            recorded,
        })
    }
}

/// The samples the controller rejected (held its last command instead of
/// using), against the share a run may reject.
struct Rejections {
    count: u64,
    allowed: u64,
    first: Option<(f64, &'static str)>,
}

impl Rejections {
    fn new(steps: u64) -> Self {
        Self {
            count: 0,
            allowed: (crate::metrics::MAX_REJECTED_FRACTION * steps as f64).floor() as u64,
            first: None,
        }
    }

    /// Notes the rejected sample `k` at `t_s`; an error once more are
    /// rejected than allowed.
    #[cold]
    fn add(&mut self, k: u64, t_s: f64, flags: &hexadob_control::Flags) -> Result<(), SimError> {
        self.count += 1;
        let reason = if flags.invalid_dt {
            "the step size was not positive and finite, or outside the controller's range"
        } else if flags.invalid_input {
            "a measurement or the reference (attitude, rates, hover collective u_T) was not finite"
        } else {
            "a measurement or the reference lay outside the controller's input envelope \
             (|angles| up to 2 pi rad, |rates| up to its max_abs_rate_rad_s)"
        };
        let (first_t_s, reason) = *self.first.get_or_insert((t_s, reason));
        if self.count > self.allowed {
            return Err(SimError::InputRejected {
                rejected: self.count,
                steps: k + 1,
                first_t_s,
                reason,
            });
        }
        Ok(())
    }
}

/// η with its sines and cosines in the flight code's precision.
#[inline(always)]
fn euler_in_precision<T: Real>(a: &EulerAngles<f64>) -> EulerAngles<T> {
    EulerAngles {
        eta_rad: a.eta_rad.map(T::lit),
        sin_phi: T::lit(a.sin_phi),
        cos_phi: T::lit(a.cos_phi),
        sin_theta: T::lit(a.sin_theta),
        cos_theta: T::lit(a.cos_theta),
    }
}

/// The numbers of a [`Command`] that the loop uses, in f64 (in place for an
/// f64 controller: the conversions are then the identity).
struct CommandView {
    u: Vector3<f64>,
    u_applied: Vector3<f64>,
    delta_hat: Vector3<f64>,
    r_rad: Vector3<f64>,
    r_ddot_rad_s2: Vector3<f64>,
}

impl CommandView {
    #[inline(always)]
    fn new<T: Real, const N: usize>(cmd: &Command<T, N>) -> Self {
        let f = |v: &Vector3<T>| v.map(T::to_f64);
        Self {
            u: f(&cmd.u),
            u_applied: f(&cmd.u_applied),
            delta_hat: f(&cmd.delta_hat),
            r_rad: f(&cmd.reference.r_rad),
            r_ddot_rad_s2: f(&cmd.reference.r_ddot_rad_s2),
        }
    }
}

/// Wraps each angle to (−π, π].
#[inline]
fn wrap_angles(v: Vector3<f64>) -> Vector3<f64> {
    use std::f64::consts::PI;
    v.map(|a| {
        if a > -PI && a <= PI {
            a
        } else {
            let x = a - 2.0 * PI * ((a + PI) / (2.0 * PI)).floor();
            if x <= -PI {
                x + 2.0 * PI
            } else {
                x
            }
        }
    })
}
