//! The rigid-body plant on its own, no controller: invariants, closed forms,
//! Euler-angle reading of eq. 1 and the Euler-angle kinematics.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use hexadob_sim::plant::{
    angular_acceleration_b, angular_momentum_i, euler_accelerations, euler_rates, euler_zyx_rad,
    kinetic_energy_j, quaternion_from_euler_zyx, AttitudeState, Plant,
};
use hexadob_sim::vehicle::VehicleParams;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use proptest::prelude::*;

/// An asymmetric body (all three moments distinct, triangle inequality holds).
fn asymmetric_inertia() -> Vector3<f64> {
    Vector3::new(0.0358, 0.0500, 0.0728)
}

/// Largest relative drift of the vector H_i and of E over `duration_s` of torque-free motion at step `dt_s`.
fn torque_free_drift(dt_s: f64, duration_s: f64) -> (f64, f64) {
    let j = asymmetric_inertia();
    let mut plant = Plant::new(
        j,
        AttitudeState {
            q_ib: quaternion_from_euler_zyx(&Vector3::new(0.2, -0.3, 0.4)),
            omega_b_rad_s: Vector3::new(2.0, 3.0, -4.0),
        },
    );
    let h0 = plant.angular_momentum_i();
    let e0 = plant.kinetic_energy_j();
    let steps = (duration_s / dt_s).round() as usize;
    let (mut dh, mut de) = (0.0_f64, 0.0_f64);
    for k in 0..steps {
        plant.step_rk4(k as f64 * dt_s, dt_s, |_, _| Vector3::zeros());
        dh = dh.max((plant.angular_momentum_i() - h0).norm() / h0.norm());
        de = de.max((plant.kinetic_energy_j() - e0).abs() / e0);
    }
    (dh, de)
}

#[test]
fn torque_free_rotation_conserves_momentum_and_energy_at_fourth_order() {
    let (dh1, de1) = torque_free_drift(0.02, 10.0);
    let (dh2, de2) = torque_free_drift(0.01, 10.0);
    // Small in absolute terms ...
    assert!(
        dh1 < 1e-4 && de1 < 1e-4,
        "drift at dt = 0.02 s: {dh1:e}, {de1:e}"
    );
    // ... and falling at least as dt⁴ when dt halves. The momentum error
    // (which includes the attitude error) falls by 2⁴ = 16 (measured 15.9);
    // the energy error, which depends on Ω alone, falls faster (measured 29,
    // nearly dt⁵: like RK4's O(h⁶)-per-step energy error on an oscillator).
    // A second-order integrator would give 4 and fail both.
    let (rh, re) = (dh1 / dh2, de1 / de2);
    eprintln!("drift dt=0.02: H {dh1:e}, E {de1:e}; dt=0.01: H {dh2:e}, E {de2:e}; ratios {rh:.2}, {re:.2}");
    assert!((15.0..17.0).contains(&rh), "momentum error ratio {rh}");
    assert!((15.0..40.0).contains(&re), "energy error ratio {re}");
}

#[test]
fn constant_torque_about_a_principal_axis_from_rest_matches_closed_form() {
    let j = VehicleParams::table1().inertia_diag_kg_m2();
    for axis in 0..3 {
        let mut tau = Vector3::zeros();
        tau[axis] = 0.01;
        let mut plant = Plant::new(j, AttitudeState::default());
        let dt = 1e-3;
        let steps = 2000;
        for k in 0..steps {
            plant.step_rk4(k as f64 * dt, dt, |_, _| tau);
        }
        let t = steps as f64 * dt;
        let alpha = tau[axis] / j[axis]; // rad/s²
        let mut rate = Vector3::zeros();
        rate[axis] = alpha * t;
        assert_relative_eq!(plant.state.omega_b_rad_s, rate, epsilon = 1e-12);
        let mut axis_v = Vector3::zeros();
        axis_v[axis] = 1.0;
        let expected = UnitQuaternion::from_scaled_axis(axis_v * (0.5 * alpha * t * t));
        let err = plant.state.q_ib.angle_to(&expected);
        assert!(err < 1e-10, "axis {axis}: attitude error {err:e} rad");
    }
}

#[test]
fn quaternion_stays_unit_over_a_long_tumbling_run() {
    let j = asymmetric_inertia();
    let mut plant = Plant::new(
        j,
        AttitudeState {
            q_ib: UnitQuaternion::identity(),
            omega_b_rad_s: Vector3::new(5.0, -7.0, 3.0),
        },
    );
    let dt = 0.01;
    for k in 0..20_000 {
        plant.step_rk4(k as f64 * dt, dt, |t, s| {
            Vector3::new(0.01 * t.sin(), -0.02 * s.omega_b_rad_s.x.signum(), 0.005)
        });
        let n = plant.state.q_ib.quaternion().norm();
        assert!((n - 1.0).abs() < 1e-14, "step {k}: |q| = {n}");
    }
}

#[test]
fn angular_acceleration_is_eulers_equations() {
    let j = asymmetric_inertia();
    let w = Vector3::new(0.3, -1.1, 2.2);
    let tau = Vector3::new(0.01, -0.02, 0.03);
    let got = angular_acceleration_b(&j, &w, &tau);
    let expected = Vector3::new(
        (tau.x - (j.z - j.y) * w.y * w.z) / j.x,
        (tau.y - (j.x - j.z) * w.z * w.x) / j.y,
        (tau.z - (j.y - j.x) * w.x * w.y) / j.z,
    );
    assert_relative_eq!(got, expected, epsilon = 1e-12);
    // The plant's own form (τ/J plus precomputed gyroscopic coefficients).
    let plant = Plant::new(
        j,
        AttitudeState {
            q_ib: UnitQuaternion::identity(),
            omega_b_rad_s: w,
        },
    );
    assert_relative_eq!(
        plant.angular_acceleration_b(&tau),
        expected,
        epsilon = 1e-12
    );
    // H_i = R J Ω and E = ½ Ωᵀ J Ω, written out.
    let s = AttitudeState {
        q_ib: quaternion_from_euler_zyx(&Vector3::new(0.1, 0.2, 0.3)),
        omega_b_rad_s: w,
    };
    let h = s.q_ib.to_rotation_matrix().matrix() * Matrix3::from_diagonal(&j) * w;
    assert_relative_eq!(angular_momentum_i(&j, &s), h, epsilon = 1e-15);
    let e = 0.5 * (j.x * w.x * w.x + j.y * w.y * w.y + j.z * w.z * w.z);
    assert_relative_eq!(kinetic_energy_j(&j, &w), e, epsilon = 1e-15);
}

/// Eq. 1 written out entry by entry.
fn eq1(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    let (sf, cf) = phi.sin_cos();
    let (st, ct) = theta.sin_cos();
    let (ss, cs) = psi.sin_cos();
    Matrix3::new(
        ct * cs,
        sf * st * cs - cf * ss,
        cf * st * cs + sf * ss,
        ct * ss,
        sf * st * ss + cf * cs,
        cf * st * ss - sf * cs,
        -st,
        sf * ct,
        cf * ct,
    )
}

fn wrap_pi(a: f64) -> f64 {
    let r = (a + PI).rem_euclid(2.0 * PI) - PI;
    if r <= -PI {
        r + 2.0 * PI
    } else {
        r
    }
}

proptest! {
    #[test]
    fn euler_angles_round_trip_eq1(
        phi in -(PI - 1e-3)..(PI - 1e-3),
        theta in (-89.0_f64).to_radians()..89.0_f64.to_radians(),
        psi in -(PI - 1e-3)..(PI - 1e-3),
    ) {
        let eta = Vector3::new(phi, theta, psi);
        let q = quaternion_from_euler_zyx(&eta);
        let r = q.to_rotation_matrix();
        let diff = (r.matrix() - eq1(phi, theta, psi)).abs().max();
        prop_assert!(diff < 1e-14, "R differs from eq. 1 by {}", diff);
        let back = euler_zyx_rad(&q);
        for i in 0..3 {
            let e = wrap_pi(back[i] - eta[i]).abs();
            prop_assert!(e < 1e-11, "angle {} off by {:e} (eta {:?}, back {:?})", i, e, eta, back);
        }
    }
}

#[test]
fn euler_extraction_clamps_at_gimbal_lock() {
    let q = quaternion_from_euler_zyx(&Vector3::new(0.0, PI / 2.0, 0.0));
    let eta = euler_zyx_rad(&q);
    assert!(eta.iter().all(|x| x.is_finite()));
    assert_relative_eq!(eta.y, PI / 2.0, epsilon = 1e-7);
}

/// (η(t), Ω(t), Ω̇(t)) on a fine RK4 trajectory under a time-varying torque,
/// at the sample times `k·record_every·dt`.
/// (η, Ω, Ω̇) at one instant.
type Sample = (Vector3<f64>, Vector3<f64>, Vector3<f64>);

fn trajectory() -> (f64, Vec<Sample>) {
    let j = VehicleParams::table1().inertia_diag_kg_m2();
    let tau = |t: f64| {
        Vector3::new(
            0.01 * (2.0 * t).sin(),
            0.008 * (3.0 * t).cos(),
            0.02 * t.sin(),
        )
    };
    let mut plant = Plant::new(
        j,
        AttitudeState {
            q_ib: quaternion_from_euler_zyx(&Vector3::new(0.3, -0.4, 0.5)),
            omega_b_rad_s: Vector3::new(0.7, -0.5, 0.9),
        },
    );
    let dt = 1e-4;
    let record_every = 10; // samples every 1 ms
    let mut out = Vec::new();
    for k in 0..=10_000 {
        let t = k as f64 * dt;
        if k % record_every == 0 {
            let s = plant.state;
            out.push((
                s.euler_zyx_rad(),
                s.omega_b_rad_s,
                plant.angular_acceleration_b(&tau(t)),
            ));
        }
        plant.step_rk4(t, dt, |ts, _| tau(ts));
    }
    (dt * record_every as f64, out)
}

#[test]
fn euler_rates_and_accelerations_match_finite_differences() {
    let (h, traj) = trajectory();
    let (mut worst_rate, mut worst_acc) = (0.0_f64, 0.0_f64);
    for k in (50..traj.len() - 1).step_by(50) {
        let (eta_m, _, _) = traj[k - 1];
        let (eta, omega, omega_dot) = traj[k];
        let (eta_p, _, _) = traj[k + 1];
        // Central differences: O(h²) truncation ≈ h²/6·η⃛ and h²/12·η⁗ (≲ 1e-7 here),
        // round-off ≈ 1e-16/h² = 1e-10.
        let fd_rate = (eta_p - eta_m) / (2.0 * h);
        let fd_acc = (eta_p - 2.0 * eta + eta_m) / (h * h);
        worst_rate = worst_rate.max((euler_rates(&eta, &omega) - fd_rate).amax());
        worst_acc = worst_acc.max((euler_accelerations(&eta, &omega, &omega_dot) - fd_acc).amax());
    }
    eprintln!("worst FD mismatch: rate {worst_rate:e}, acceleration {worst_acc:e}");
    // η̈ is of order 1 rad/s² here; dropping the Ẇ·Ω term would be off by ~0.5.
    assert!(worst_rate < 1e-6, "η̇ vs finite differences: {worst_rate:e}");
    assert!(worst_acc < 1e-5, "η̈ vs finite differences: {worst_acc:e}");
}

#[test]
fn torque_is_evaluated_at_the_rk4_stage_times() {
    // The closure sees t, t + h/2, t + h/2, t + h ...
    let mut plant = Plant::new(asymmetric_inertia(), AttitudeState::default());
    let mut seen = Vec::new();
    plant.step_rk4(2.0, 0.1, |t, _| {
        seen.push(t);
        Vector3::zeros()
    });
    assert_eq!(seen, vec![2.0, 2.05, 2.05, 2.1]);
    // ... so a torque cubic in time about a principal axis is integrated
    // exactly (Simpson's rule): Ω_x(T) = c·T⁴/(4·J_xx) from rest, at any step.
    let j = asymmetric_inertia();
    let c = 0.003;
    let mut plant = Plant::new(j, AttitudeState::default());
    let dt = 0.25;
    for k in 0..8 {
        plant.step_rk4(k as f64 * dt, dt, |t, _| {
            Vector3::new(c * t.powi(3), 0.0, 0.0)
        });
    }
    let expected = c * 2.0_f64.powi(4) / (4.0 * j.x);
    assert_relative_eq!(plant.state.omega_b_rad_s.x, expected, max_relative = 1e-13);
}

#[test]
fn timed_step_equals_the_general_step_for_a_time_only_torque() {
    // step_rk4_timed takes the torque at t, t + h/2, t + h and factors the
    // kinematics stages into one quaternion product; for a torque that
    // depends on time only it must be the same RK4 step as step_rk4, up to
    // rounding, step after step.
    let j = asymmetric_inertia();
    let start = AttitudeState {
        q_ib: UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0),
        omega_b_rad_s: Vector3::new(0.7, -1.3, 0.4),
    };
    let tau = |t: f64| Vector3::new(0.02 * (3.0 * t).sin(), -0.01 * t, 0.005 * (t * t).cos());
    let mut general = Plant::new(j, start);
    let mut timed = Plant::new(j, start);
    let dt = 2e-3;
    for k in 0..5000 {
        let t = k as f64 * dt;
        general.step_rk4(t, dt, |ts, _| tau(ts));
        timed.step_rk4_timed(dt, &[tau(t), tau(t + 0.5 * dt), tau(t + dt)]);
        let dq = (general.state.q_ib.coords - timed.state.q_ib.coords).amax();
        let dw = (general.state.omega_b_rad_s - timed.state.omega_b_rad_s).amax();
        assert!(
            dq < 1e-12 && dw < 1e-12,
            "step {k}: |dq| = {dq:e}, |dw| = {dw:e}"
        );
    }
    // ... and both differ from a twice-as-coarse run by the O(h^4) amount,
    // so the comparison above is not vacuous.
    let mut coarse = Plant::new(j, start);
    for k in 0..2500 {
        let t = k as f64 * 2.0 * dt;
        coarse.step_rk4_timed(2.0 * dt, &[tau(t), tau(t + dt), tau(t + 2.0 * dt)]);
    }
    let d = (coarse.state.omega_b_rad_s - timed.state.omega_b_rad_s).amax();
    assert!(d > 1e-11, "coarse differs by {d:e}");
}
