//! A tuned design beside the literal one: Bryson's rule for the LQR weights
//! of eq. 20 and the observer-bandwidth sweep of Remark 10.
//!
//! The paper's Table 2 weights, read with Table 1 in SI units, put the
//! nominal closed-loop poles near 10⁻³ rad/s (PAPER-NOTES): the input u is
//! in rad²/s² (eq. 10) and of order 10⁶–10⁷, so r = 1000 penalises it
//! enormously against Q. This module states a rule that gives a realistic
//! loop instead, and the tuning procedure for g.
//!
//! ## Bryson's rule (eq. 20)
//!
//! The cost J = ∫ xᵀQx + uᵀru dt (eq. 20) on the state of section 3,
//! x = (x1, x2, x3) = (η − r, ẋ1, ∫x1), is normalised so that every term is 1
//! when its signal reaches the largest value one accepts:
//!
//! ```text
//! Q = diag(1/e_φ², 1/e_θ², 1/e_ψ², 1/ė_φ², 1/ė_θ², 1/ė_ψ², 1/i_φ², 1/i_θ², 1/i_ψ²)
//! r = diag(1/u_φ,max², 1/u_θ,max², 1/u_ψ,max²)
//! ```
//!
//! with e the acceptable attitude error (rad), ė the acceptable error rate
//! (rad/s), i the acceptable integral of the error (rad·s) and u_max the
//! available input in the units of eq. 10 (rad²/s²).
//!
//! ## The available input u_max (eqs. 8–10)
//!
//! The mixer realises (u_T, u) as ω² = M⁺·(u_T, u) with M the 4×6 map of
//! eqs. 8 and 10, whose rows are orthogonal with squared norms 6, 3, 3, 6, so
//! M⁺ = Mᵀ·diag(1/6, 1/3, 1/3, 1/6). At hover every rotor turns at
//! ω_h² = m·g/(6·b) (PAPER-NOTES) and a pure axis-j input u_j moves rotor i by
//! Δω_i² = M⁺_{i,1+j}·u_j. The largest u_j that keeps every rotor inside
//! [ω_min², ω_max²] without touching the collective is
//!
//! ```text
//! headroom = min(ω_max² − ω_h², ω_h² − ω_min²)
//! u_j,max  = f · headroom / max_i |M⁺_{i,1+j}|
//! ```
//!
//! i.e. 3·headroom in roll (rotors 2, 5 carry 1/3), 2√3·headroom in pitch
//! (rotors 1, 3, 4, 6 carry √3/6) and 6·headroom in yaw (every rotor carries
//! 1/6). The authority fraction f ∈ (0, 1] keeps the rest for the other axes,
//! the disturbance and the observer's compensation.
//!
//! ## Remark 10: the observer bandwidths
//!
//! [`remark10_sweep`] starts g small (0.5 rad/s in Remark 10) and raises it
//! along a grid (half-octave steps for the presets), running the simulator
//! for each value, until the ultimate bound stops improving (relative
//! improvement below a threshold on `patience` steps in a row), the rms
//! error grows (sensor noise dominates: the observer feeds the attitude
//! noise σ_η through to u with gain g²/V, eq. 33), the rotors are at their
//! limits more often than allowed, or the run diverges; it keeps the last g
//! that improved the bound ([`remark10_sweep_with`] has the exact rule).
//! [`remark10_tune_each`] applies it to g_φ, then g_θ, then g_ψ, each time
//! with the axes already tuned at their chosen values, as Remark 10
//! describes ("the similar tuning procedure is applied for g_θ and g_ψ").
//!
//! ## What limits the tuned observer (measured on `presets/tuned-*.toml`)
//!
//! Away from the rotor limits the observer leaves the residual
//! (1 − G(s))·Δ, |1 − G(jω)| ≈ 2ω/g for ω ≪ g (eq. 29). Three things cap
//! what that buys against the LQR alone:
//!
//! - attitude noise: u_dist contains g²·σ_η/V per sample (eq. 33); with
//!   σ_η = 0.001 rad it puts ~0.04–0.06° of true error on roll and pitch at
//!   g = 45–64 rad/s, and in yaw (V_ψ = 6.1·10⁻⁹) it drives the rotors to
//!   their limits in 5 % of the steps already at g_ψ = 11.3 rad/s, so the
//!   sweep stops at g_ψ = 8 rad/s, where a 0.5 rad/s disturbance is only
//!   reduced to |1 − G| = 0.125 (8×);
//! - turbulence near the LQR's own bandwidth (a few rad/s), where
//!   2ω/g is 0.1–0.3;
//! - the motor lag: with 30 ms (and no noise) the roll/pitch observer loop
//!   stays stable up to g = 128 rad/s and is unstable at 181; with 40 ms it
//!   is unstable at 128. In the presets noise binds first.
//!
//! On the tuned presets (30 s, bound from 15 s) case 3's ultimate bounds
//! are 13×, 9.5× and 8× below case 2's in hover and 13×, 7× and 3× in the
//! aggressive mission (roll, pitch, yaw), with the rotors at their limits in
//! at most 0.2 % of the steps: 10× on every axis is not reached with this
//! noise and these rotors (`tests/tuning.rs` has the numbers and reasons).

use hexadob_control::mixer::effectiveness;
use hexadob_control::RotorGeometry;
use hexadob_design::error::Num;
use hexadob_sim::error::{require_each, require_positive, SimError};
use hexadob_sim::scenario::{ControllerKind, Scenario};
use hexadob_sim::{ControllerDesign, Simulation, VehicleParams};
use nalgebra::{Complex, Matrix3, SMatrix};

/// The acceptable signal sizes and the rotor range that define the tuned LQR
/// weights by Bryson's rule (module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BrysonSpec {
    /// Acceptable attitude error e per axis (x1), rad.
    pub max_attitude_err_rad: [f64; 3],
    /// Acceptable error rate ė per axis (x2), rad/s.
    pub max_rate_err_rad_s: [f64; 3],
    /// Acceptable integral of the error i per axis (x3), rad·s.
    pub max_integral_rad_s: [f64; 3],
    /// Lowest rotor speed ω_min, rad/s.
    pub rotor_speed_min_rad_s: f64,
    /// Highest rotor speed ω_max, rad/s.
    pub rotor_speed_max_rad_s: f64,
    /// Share f ∈ (0, 1] of the per-axis headroom the LQR may plan to use.
    pub authority_fraction: f64,
}

impl BrysonSpec {
    /// The spec of the project's tuned presets (`presets/tuned-*.toml`):
    /// e = (8°, 8°, 10°), ė = (2, 2, 0.5) rad/s, i = (0.05, 0.05, 0.1) rad·s,
    /// ω ∈ [1000, 4170] rad/s (ω_max ≈ √2·ω_h: thrust-to-weight 2.0 on the
    /// Table 1 vehicle, ω_h = 2946.5 rad/s) and f = 0.1: the LQR plans on a
    /// tenth of each axis' headroom for an error of the acceptable size and
    /// leaves the rest to the observer's compensation (the disturbance and
    /// the model error V^Δ = 0.9·V^N), the reference and the other axes.
    pub fn project_tuned() -> Self {
        Self {
            max_attitude_err_rad: [8f64.to_radians(), 8f64.to_radians(), 10f64.to_radians()],
            max_rate_err_rad_s: [2.0, 2.0, 0.5],
            max_integral_rad_s: [0.05, 0.05, 0.1],
            rotor_speed_min_rad_s: 1000.0,
            rotor_speed_max_rad_s: 4170.0,
            authority_fraction: 0.1,
        }
    }

    /// Checks every size is positive and finite, 0 ≤ ω_min < ω_max and
    /// 0 < f ≤ 1; errors are named `bryson.<field>`.
    pub fn validate(&self) -> Result<(), SimError> {
        require_each(
            "bryson.max_attitude_err_rad",
            &self.max_attitude_err_rad,
            require_positive,
        )?;
        require_each(
            "bryson.max_rate_err_rad_s",
            &self.max_rate_err_rad_s,
            require_positive,
        )?;
        require_each(
            "bryson.max_integral_rad_s",
            &self.max_integral_rad_s,
            require_positive,
        )?;
        let (lo, hi) = (self.rotor_speed_min_rad_s, self.rotor_speed_max_rad_s);
        if !(lo.is_finite() && lo >= 0.0) {
            return Err(SimError::invalid(
                "bryson.rotor_speed_min_rad_s",
                format!("must be non-negative and finite, got {}", Num(lo)),
            ));
        }
        if !(hi.is_finite() && hi > lo) {
            return Err(SimError::invalid(
                "bryson.rotor_speed_max_rad_s",
                format!(
                    "must be finite and greater than rotor_speed_min_rad_s = {}, got {}",
                    Num(lo),
                    Num(hi)
                ),
            ));
        }
        let f = self.authority_fraction;
        if !(f.is_finite() && f > 0.0 && f <= 1.0) {
            return Err(SimError::invalid(
                "bryson.authority_fraction",
                format!("must lie in (0, 1], got {}", Num(f)),
            ));
        }
        Ok(())
    }

    /// As [`BrysonSpec::validate`], and the rotor range must contain the
    /// hover speed of `vehicle`.
    pub fn validate_for(&self, vehicle: &VehicleParams) -> Result<(), SimError> {
        self.validate()?;
        vehicle.validate()?;
        let hover = vehicle.hover_rotor_speed_rad_s();
        if !(self.rotor_speed_min_rad_s < hover && hover < self.rotor_speed_max_rad_s) {
            return Err(SimError::invalid(
                "bryson.rotor_speed_max_rad_s",
                format!(
                    "the rotor range [{}, {}] rad/s must contain the hover speed {} rad/s",
                    Num(self.rotor_speed_min_rad_s),
                    Num(self.rotor_speed_max_rad_s),
                    Num(hover)
                ),
            ));
        }
        Ok(())
    }
}

/// M⁺ = Mᵀ·diag(1/6, 1/3, 1/3, 1/6) (6×4) of the eq. 9 hexarotor: columns
/// (u_T, u_φ, u_θ, u_ψ), rows rotor 1..6 (module documentation).
pub fn hexarotor_pseudo_inverse() -> SMatrix<f64, 6, 4> {
    let m = effectiveness(&RotorGeometry::<f64>::hexarotor_eq9());
    let w = [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0];
    SMatrix::<f64, 6, 4>::from_fn(|i, c| m[(c, i)] * w[c])
}

/// The per-rotor ω² headroom around hover, min(ω_max² − ω_h², ω_h² − ω_min²), rad²/s².
pub fn hover_headroom_rad2_s2(spec: &BrysonSpec, vehicle: &VehicleParams) -> Result<f64, SimError> {
    spec.validate_for(vehicle)?;
    let hover_sq = vehicle.hover_rotor_speed_sq_rad2_s2();
    let up = spec.rotor_speed_max_rad_s.powi(2) - hover_sq;
    let down = hover_sq - spec.rotor_speed_min_rad_s.powi(2);
    Ok(up.min(down))
}

/// u_j,max = f·headroom / maxᵢ |M⁺_{i,1+j}| per axis, rad²/s² (eq. 10 units).
pub fn max_axis_input_rad2_s2(
    spec: &BrysonSpec,
    vehicle: &VehicleParams,
) -> Result<[f64; 3], SimError> {
    let headroom = hover_headroom_rad2_s2(spec, vehicle)?;
    let pinv = hexarotor_pseudo_inverse();
    Ok(std::array::from_fn(|j| {
        let largest = (0..6).map(|i| pinv[(i, 1 + j)].abs()).fold(0.0, f64::max);
        spec.authority_fraction * headroom / largest
    }))
}

/// Bryson's rule for eq. 20: q_diag = (1/e², 1/ė², 1/i²) per axis and
/// r_diag = 1/u_max² per axis (module documentation).
pub fn bryson_weights(
    spec: &BrysonSpec,
    vehicle: &VehicleParams,
) -> Result<([f64; 9], [f64; 3]), SimError> {
    let u_max = max_axis_input_rad2_s2(spec, vehicle)?;
    let mut q = [0.0; 9];
    for j in 0..3 {
        q[j] = spec.max_attitude_err_rad[j].powi(-2);
        q[3 + j] = spec.max_rate_err_rad_s[j].powi(-2);
        q[6 + j] = spec.max_integral_rad_s[j].powi(-2);
    }
    Ok((q, u_max.map(|u| u.powi(-2))))
}

/// The three nominal closed-loop poles of axis `axis` (0, 1, 2 = φ, θ, ψ).
///
/// With diagonal Q and r, eqs. 16–24 split into three decoupled axes with
/// state (x1_j, x2_j, x3_j) and closed loop
/// [[0, 1, 0], [−v·k1, −v·k2, −v·k3], [1, 0, 0]], (k1, k2, k3) the axis' own
/// entries of K; the nine poles of eq. 24 are the union of the three axes'.
/// Fails if K couples the axes (an off-axis entry larger than 10⁻⁹ of the
/// row's largest).
pub fn axis_closed_loop_poles(
    design: &ControllerDesign,
    axis: usize,
) -> Result<[Complex<f64>; 3], SimError> {
    if axis > 2 {
        return Err(SimError::invalid(
            "axis",
            format!("must be 0, 1 or 2, got {axis}"),
        ));
    }
    let k = &design.k;
    let row_max = (0..9).map(|c| k[(axis, c)].abs()).fold(0.0, f64::max);
    for c in 0..9 {
        if c % 3 != axis && k[(axis, c)].abs() > 1e-9 * row_max {
            return Err(SimError::invalid(
                "controller.q_diag",
                format!(
                    "K couples axis {axis} to state {c} ({:e}); the per-axis split needs diagonal weights",
                    k[(axis, c)]
                ),
            ));
        }
    }
    let v = design.v_nominal[axis];
    let a = Matrix3::new(
        0.0,
        1.0,
        0.0,
        -v * k[(axis, axis)],
        -v * k[(axis, 3 + axis)],
        -v * k[(axis, 6 + axis)],
        1.0,
        0.0,
        0.0,
    );
    // Bounded QR (nalgebra's complex_eigenvalues iterates without limit).
    let eig = hexadob_design::linalg::eigenvalues(
        &nalgebra::DMatrix::from_column_slice(3, 3, a.as_slice()),
        "the axis closed loop",
    )
    .map_err(|source| SimError::Design { source })?;
    match eig.as_slice() {
        [a, b, c] => Ok([*a, *b, *c]),
        _ => Err(SimError::invalid(
            "controller",
            "the axis closed loop has no three eigenvalues",
        )),
    }
}

/// Which observer bandwidths a sweep moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepTarget {
    /// Only g of this axis (0, 1, 2 = φ, θ, ψ); the others keep the base values.
    /// The stop rule looks at this axis only (the saturation test at the whole vehicle).
    Axis(usize),
    /// The same g on all three axes; the run continues while some axis still
    /// improves enough, and stops as soon as one axis' rms error grows.
    All,
}

/// The g values a sweep tries, in increasing order.
#[derive(Debug, Clone, PartialEq)]
pub enum GGrid {
    /// These values, rad/s (positive, strictly increasing).
    Explicit(Vec<f64>),
    /// g_k = start·2^(k/n), k = 0, 1, … while g_k ≤ `max` (rad/s): a
    /// geometric grid with n steps per doubling, computed as
    /// start·2^(k div n)·2^((k mod n)/n) so that every n-th value is exact.
    Geometric {
        /// First g, rad/s (Remark 10: e.g. 0.5).
        start: f64,
        /// n, steps per doubling of g (2: half-octave steps of √2).
        steps_per_doubling: u32,
        /// Largest g tried, rad/s.
        max: f64,
    },
}

impl GGrid {
    /// The values, or an error naming `grid` if they are not positive, finite
    /// and strictly increasing (or the grid would exceed 1000 values).
    pub fn values(&self) -> Result<Vec<f64>, SimError> {
        let v = match self {
            GGrid::Explicit(v) => v.clone(),
            GGrid::Geometric {
                start,
                steps_per_doubling,
                max,
            } => {
                require_positive("grid.start", *start)?;
                require_positive("grid.max", *max)?;
                let n = *steps_per_doubling;
                if n == 0 {
                    return Err(SimError::invalid(
                        "grid.steps_per_doubling",
                        "must be at least 1, got 0",
                    ));
                }
                let mut v = Vec::new();
                for k in 0..=1000u32 {
                    let octave = 2f64.powi((k / n) as i32);
                    let g = start * octave * (f64::from(k % n) / f64::from(n)).exp2();
                    if g > *max * (1.0 + 1e-12) {
                        break;
                    }
                    v.push(g);
                }
                v
            }
        };
        if v.is_empty() || v.len() > 1000 {
            return Err(SimError::invalid(
                "grid",
                format!("must hold between 1 and 1000 values, got {}", v.len()),
            ));
        }
        for (i, g) in v.iter().enumerate() {
            require_positive(&format!("grid[{i}]"), *g)?;
            if i > 0 && *g <= v[i - 1] {
                return Err(SimError::invalid(
                    format!("grid[{i}]"),
                    format!(
                        "must be greater than grid[{}] = {}, got {}",
                        i - 1,
                        Num(v[i - 1]),
                        Num(*g)
                    ),
                ));
            }
        }
        Ok(v)
    }
}

/// When a sweep stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopRule {
    /// Stop when the ultimate bound improves by less than this share of its
    /// previous value from one g to the next (e.g. 0.1).
    pub min_relative_improvement: f64,
    /// Stop when the rotors are at their limits in more than this share of the
    /// steps: max(`rotor_limit_fraction`, `saturation_fraction`) (e.g. 0.01).
    pub max_limit_fraction: f64,
    /// Stop when the rms error grows from one g to the next (noise dominates).
    pub stop_on_rms_growth: bool,
    /// How many consecutive steps may improve the bound by less than the
    /// threshold before the sweep stops (1: stop at the first; 2 tolerates
    /// one step in which the max-based bound happens to stall).
    pub patience: usize,
}

impl Default for StopRule {
    /// 5 % improvement per step, 1 % at the limits, stop on rms growth,
    /// patience 2 (the rule of the tuned presets).
    fn default() -> Self {
        Self {
            min_relative_improvement: 0.05,
            max_limit_fraction: 0.01,
            stop_on_rms_growth: true,
            patience: 2,
        }
    }
}

/// One simulated g of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// The observer bandwidths of this run, rad/s.
    pub g_rad_s: [f64; 3],
    /// Ultimate bound per axis, deg (`f64::NAN` if the run diverged).
    pub ultimate_bound_deg: [f64; 3],
    /// rms error per axis over the run, deg (`NAN` if diverged).
    pub rms_err_deg: [f64; 3],
    /// Share of steps in which the mixer limited thrust or torque.
    pub saturation_fraction: f64,
    /// Share of steps with some rotor demand outside its limits.
    pub rotor_limit_fraction: f64,
    /// The divergence message, if the run diverged.
    pub diverged: Option<String>,
}

/// Why a sweep stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The bound improved by less than `min_relative_improvement`.
    ImprovementBelowThreshold,
    /// The rms error grew: sensor noise dominates.
    RmsGrew,
    /// The rotors were at their limits too often.
    RotorLimits,
    /// The run diverged.
    Diverged,
    /// Every grid value improved enough; the last is kept.
    GridExhausted,
}

/// The table of a sweep and its choice.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    /// What was swept.
    pub target: SweepTarget,
    /// One row per simulated g, in grid order (the row that triggered the stop included).
    pub rows: Vec<SweepRow>,
    /// Index in `rows` of the chosen g.
    pub chosen_row: usize,
    /// The chosen bandwidths (all three axes), rad/s.
    pub chosen_g_rad_s: [f64; 3],
    /// Why the sweep stopped.
    pub stop: StopReason,
}

impl SweepResult {
    /// The table as Markdown: g, bound and rms per axis, saturation and
    /// rotor-limit fractions; the chosen row is marked.
    pub fn to_markdown(&self) -> String {
        let mut s = String::from(
            "| g_phi | g_theta | g_psi | bound phi deg | bound theta deg | bound psi deg | rms phi deg | rms theta deg | rms psi deg | saturation | rotor limit | |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
        );
        for (i, r) in self.rows.iter().enumerate() {
            let mark = if i == self.chosen_row {
                "chosen"
            } else if r.diverged.is_some() {
                "diverged"
            } else {
                ""
            };
            s.push_str(&format!(
                "| {} | {} | {} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {:.4} | {:.4} | {mark} |\n",
                r.g_rad_s[0],
                r.g_rad_s[1],
                r.g_rad_s[2],
                r.ultimate_bound_deg[0],
                r.ultimate_bound_deg[1],
                r.ultimate_bound_deg[2],
                r.rms_err_deg[0],
                r.rms_err_deg[1],
                r.rms_err_deg[2],
                r.saturation_fraction,
                r.rotor_limit_fraction,
            ));
        }
        s.push_str(&format!("\nstop: {:?}\n", self.stop));
        s
    }
}

fn run_row(base: &Scenario, g: [f64; 3]) -> Result<SweepRow, SimError> {
    let mut scenario = base.clone();
    scenario.controller.observer_bandwidth_rad_s = g;
    let mut sim = Simulation::new(&scenario, &[])?;
    match sim.run(false, |_| {}) {
        Ok(out) => {
            let m = out.metrics;
            let axes = m.axes.as_array();
            Ok(SweepRow {
                g_rad_s: g,
                ultimate_bound_deg: axes.map(|a| a.ultimate_bound_deg),
                rms_err_deg: axes.map(|a| a.rms_err_deg),
                saturation_fraction: m.saturation_fraction,
                rotor_limit_fraction: m.rotor_limit_fraction,
                diverged: None,
            })
        }
        Err(e @ SimError::Diverged { .. }) => Ok(SweepRow {
            g_rad_s: g,
            ultimate_bound_deg: [f64::NAN; 3],
            rms_err_deg: [f64::NAN; 3],
            saturation_fraction: f64::NAN,
            rotor_limit_fraction: f64::NAN,
            diverged: Some(e.to_string()),
        }),
        Err(e) => Err(e),
    }
}

/// Remark 10's tuning procedure, run on the simulator.
///
/// For each g of `grid` in turn (on the axis of `target`, the other axes at
/// the base scenario's values, or on all three), runs `base` with
/// `Simulation::new(&scenario, &[])` and `run(false, ..)` over its own
/// duration and settle time (shorten them with [`shortened`] for a quick
/// sweep), records a [`SweepRow`] and applies the stop rule of
/// [`remark10_sweep_with`]. The base scenario must be `"lqr+dob"`.
///
/// Deterministic: the runs are seeded by the scenario (sensor noise, gusts),
/// so the same input gives the same table and choice.
pub fn remark10_sweep(
    base: &Scenario,
    target: SweepTarget,
    grid: &GGrid,
    stop: &StopRule,
) -> Result<SweepResult, SimError> {
    if base.controller.kind != ControllerKind::LqrDob {
        return Err(SimError::invalid(
            "controller.kind",
            "the Remark 10 sweep tunes the observer: the base scenario must be \"lqr+dob\"",
        ));
    }
    remark10_sweep_with(
        target,
        base.controller.observer_bandwidth_rad_s,
        grid,
        stop,
        |g| run_row(base, g),
    )
}

/// The stop rule of Remark 10's sweep, with the runs left to `run` (which
/// gets the three bandwidths and returns their row; [`remark10_sweep`] runs
/// the simulator).
///
/// The rows are taken in grid order, g_0 first. The judged axes are the
/// target's (all three for [`SweepTarget::All`]); step k *improves* if the
/// ultimate bound of some judged axis fell by at least
/// `min_relative_improvement` of its value at step k − 1. The sweep stops
/// at the first step k ≥ 1 at which
///
/// 1. the run diverged ([`StopReason::Diverged`]), or
/// 2. max(rotor_limit_fraction, saturation_fraction) > `max_limit_fraction`
///    ([`StopReason::RotorLimits`]),
///
/// or, once some step has improved (a warm-up: while g is below the
/// disturbance's frequencies the observer cannot follow Δ yet and the error
/// may even grow a little, |1 − G(jω)| peaks at 1.118 for ω = g),
///
/// 3. with `stop_on_rms_growth`, the rms error of a judged axis exceeds its
///    value at step k − 1: sensor noise dominates ([`StopReason::RmsGrew`]),
/// 4. `patience` steps in a row have not improved
///    ([`StopReason::ImprovementBelowThreshold`]);
///
/// it chooses the last g that improved (never the stopping one); if the grid
/// runs out, the last g that improved ([`StopReason::GridExhausted`]); if no
/// step ever improved, the row with the smallest judged bound. The first g
/// is kept as a fallback even if it breaks 2; if it diverges the sweep fails.
pub fn remark10_sweep_with(
    target: SweepTarget,
    base_g_rad_s: [f64; 3],
    grid: &GGrid,
    stop: &StopRule,
    mut run: impl FnMut([f64; 3]) -> Result<SweepRow, SimError>,
) -> Result<SweepResult, SimError> {
    if let SweepTarget::Axis(j) = target {
        if j > 2 {
            return Err(SimError::invalid(
                "target",
                format!("axis must be 0, 1 or 2, got {j}"),
            ));
        }
    }
    if !(stop.min_relative_improvement.is_finite() && stop.min_relative_improvement >= 0.0) {
        return Err(SimError::invalid(
            "stop.min_relative_improvement",
            format!(
                "must be non-negative and finite, got {}",
                Num(stop.min_relative_improvement)
            ),
        ));
    }
    if !(stop.max_limit_fraction.is_finite() && stop.max_limit_fraction >= 0.0) {
        return Err(SimError::invalid(
            "stop.max_limit_fraction",
            format!(
                "must be non-negative and finite, got {}",
                Num(stop.max_limit_fraction)
            ),
        ));
    }
    if stop.patience == 0 {
        return Err(SimError::invalid(
            "stop.patience",
            "must be at least 1, got 0",
        ));
    }
    let values = grid.values()?;
    let judged: Vec<usize> = match target {
        SweepTarget::Axis(j) => vec![j],
        SweepTarget::All => vec![0, 1, 2],
    };
    let g_of = |g: f64| -> [f64; 3] {
        match target {
            SweepTarget::Axis(j) => {
                let mut out = base_g_rad_s;
                out[j] = g;
                out
            }
            SweepTarget::All => [g; 3],
        }
    };

    let first = run(g_of(values[0]))?;
    if let Some(reason) = &first.diverged {
        return Err(SimError::Diverged {
            t_s: f64::NAN,
            reason: format!(
                "the first g of the sweep ({:?}) already diverges: {reason}",
                first.g_rad_s
            ),
        });
    }
    let mut rows = vec![first];
    let mut improving = false;
    // Row of the last g that improved the bound by the threshold.
    let mut last_good = 0;
    let mut stalled = 0;
    for &g in &values[1..] {
        let row = run(g_of(g))?;
        let prev = &rows[rows.len() - 1];
        let improved = judged.iter().any(|&j| {
            let (b0, b1) = (prev.ultimate_bound_deg[j], row.ultimate_bound_deg[j]);
            b0 > 0.0 && (b0 - b1) / b0 >= stop.min_relative_improvement
        });
        let rms_grew = judged
            .iter()
            .any(|&j| row.rms_err_deg[j] > prev.rms_err_deg[j]);
        let hard = if row.diverged.is_some() {
            Some(StopReason::Diverged)
        } else if row.rotor_limit_fraction.max(row.saturation_fraction) > stop.max_limit_fraction {
            Some(StopReason::RotorLimits)
        } else {
            None
        };
        rows.push(row);
        let k = rows.len() - 1;
        let reason = if hard.is_some() {
            hard
        } else if !improving {
            if improved {
                improving = true;
                last_good = k;
            }
            None
        } else if stop.stop_on_rms_growth && rms_grew {
            Some(StopReason::RmsGrew)
        } else if improved {
            last_good = k;
            stalled = 0;
            None
        } else {
            stalled += 1;
            (stalled >= stop.patience).then_some(StopReason::ImprovementBelowThreshold)
        };
        if let Some(reason) = reason {
            let chosen_row = if improving {
                last_good.min(k - 1)
            } else {
                best_row(&rows[..k], &judged)
            };
            return Ok(SweepResult {
                target,
                chosen_g_rad_s: rows[chosen_row].g_rad_s,
                rows,
                chosen_row,
                stop: reason,
            });
        }
    }
    let chosen_row = if improving {
        last_good
    } else {
        best_row(&rows, &judged)
    };
    Ok(SweepResult {
        target,
        chosen_g_rad_s: rows[chosen_row].g_rad_s,
        rows,
        chosen_row,
        stop: StopReason::GridExhausted,
    })
}

/// The row with the smallest largest judged bound (the first of equals).
fn best_row(rows: &[SweepRow], judged: &[usize]) -> usize {
    let worst = |r: &SweepRow| {
        judged
            .iter()
            .map(|&j| r.ultimate_bound_deg[j])
            .fold(0.0, f64::max)
    };
    let mut best = 0;
    for (i, r) in rows.iter().enumerate() {
        if worst(r) < worst(&rows[best]) {
            best = i;
        }
    }
    best
}

/// Remark 10 axis by axis: sweeps g_φ (with g_θ, g_ψ at the grid's first
/// value), then g_θ with g_φ chosen, then g_ψ with both chosen. Returns the
/// three sweeps; the last one's `chosen_g_rad_s` holds all three choices.
pub fn remark10_tune_each(
    base: &Scenario,
    grid: &GGrid,
    stop: &StopRule,
) -> Result<[SweepResult; 3], SimError> {
    let start = grid.values()?[0];
    let mut scenario = base.clone();
    scenario.controller.observer_bandwidth_rad_s = [start; 3];
    let mut out = Vec::with_capacity(3);
    for j in 0..3 {
        let r = remark10_sweep(&scenario, SweepTarget::Axis(j), grid, stop)?;
        scenario.controller.observer_bandwidth_rad_s = r.chosen_g_rad_s;
        out.push(r);
    }
    let [a, b, c]: [SweepResult; 3] = out
        .try_into()
        .map_err(|_| SimError::invalid("sweep", "expected three axis sweeps"))?;
    Ok([a, b, c])
}

/// A copy of `scenario` lasting `duration_s` with the ultimate bound measured
/// from `settle_time_s` (for short sweep runs and affordable tests).
pub fn shortened(scenario: &Scenario, duration_s: f64, settle_time_s: f64) -> Scenario {
    let mut s = scenario.clone();
    s.simulation.duration_s = duration_s;
    s.simulation.settle_time_s = Some(settle_time_s);
    s
}
