//! The controller under rotor saturation, step by step: the observer is
//! stepped with the input the mixer delivered (u_applied, PAPER-NOTES), the
//! integral x3 is frozen exactly on the steps where the mixer limits the
//! torques and moves by the rectangle rule on all others (including steps
//! where only the collective gave way), and the flags are the allocator's.
//!
//! Each test runs the controller against the linear stand-in plant
//! η̈ = 1.9·V^N·(u_applied + w) through setpoint steps large enough that
//! the rotors saturate for a while after each step and not in between.

mod common;

use common::{limits, v_nominal, with_mixer, LinearPlant};
use hexadob_control::{
    AttitudeController, Command, ControllerSettings, DisturbanceObserver, Mixer, Reference,
    RotorGeometry,
};
use nalgebra::Vector3;

const H_S: f64 = 1e-3;
const SPEED_MIN_RAD_S: f64 = 2000.0;
const SPEED_MAX_RAD_S: f64 = 3200.0;

/// The collective asked for: every rotor at 3100 rad/s, close enough to the
/// top that moderate torques only move the collective (thrust-limited) and
/// large ones exceed the rotors' span (torque-limited).
fn u_t() -> f64 {
    6.0 * 3100.0f64.powi(2)
}

/// Setpoint steps of 0.3 rad on roll, then pitch, then yaw, unfiltered.
fn setpoint(k: usize) -> Vector3<f64> {
    match k / 1000 {
        0 => Vector3::new(0.3, 0.0, 0.0),
        1 => Vector3::new(0.0, -0.3, 0.0),
        2 => Vector3::new(0.0, 0.0, 0.3),
        _ => Vector3::zeros(),
    }
}

fn saturating_settings(freeze: bool) -> ControllerSettings<f64> {
    let mut s = with_mixer(SPEED_MIN_RAD_S, SPEED_MAX_RAD_S);
    s.prefilter_time_constant_s = None;
    s.freeze_integral_on_saturation = freeze;
    s
}

/// Runs 4 s; calls `check(k, command, controller after the step)` each step.
fn run(
    settings: ControllerSettings<f64>,
    mut check: impl FnMut(usize, &Command<f64>, &AttitudeController<f64>),
) {
    let mut c = AttitudeController::new(settings).unwrap();
    let mut plant = LinearPlant::new(v_nominal() * 1.9);
    let w = Vector3::new(2.0e4, -1.0e4, 2.0e5);
    for k in 0..4000 {
        let cmd = *c.step(&plant.measure(), &Reference::hold(setpoint(k), u_t()), H_S);
        check(k, &cmd, &c);
        plant.step(&cmd.u_applied, &w, H_S);
    }
}

fn mixer() -> Mixer<f64> {
    Mixer::new(
        &RotorGeometry::hexarotor_eq9(),
        limits(SPEED_MIN_RAD_S, SPEED_MAX_RAD_S),
    )
    .unwrap()
}

#[test]
fn observer_is_stepped_with_the_input_the_mixer_delivered() {
    let settings = saturating_settings(true);
    let mixer = mixer();
    // An observer of the same settings, fed by hand with the allocator's output.
    let mut reference = DisturbanceObserver::new(settings.observer).unwrap();
    let (mut saturated, mut bounded) = (0, 0);
    run(settings, |k, cmd, c| {
        if k == 0 {
            // The controller's anti-windup bounds, as it set them from its settings.
            reference.set_limits(*c.observer().delta_max(), *c.observer().q1_max());
            reference.reset_bumpless(&cmd.state.x1, &cmd.state.x2);
        }
        let a = mixer.allocate(u_t(), &cmd.u);
        assert_eq!(cmd.u_applied, a.u, "step {k}: u_applied is the allocator's");
        let (estimate, limited) = reference.bounded_estimate(&cmd.state.x1);
        assert_eq!(cmd.delta_hat, estimate, "step {k}");
        assert_eq!(cmd.flags.disturbance_limited, limited, "step {k}");
        if limited {
            bounded += 1;
            reference.hold_estimate(&cmd.state.x1, &cmd.state.x2, &estimate);
        }
        reference.update(&cmd.state.x1, &a.u, H_S);
        assert_eq!(
            c.observer().state(),
            reference.state(),
            "step {k}: the observer was not stepped with u_applied"
        );
        if (cmd.u - cmd.u_applied).norm() > 1e-3 * cmd.u.norm() {
            saturated += 1;
        }
    });
    // The check means something only if u and u_applied differ often.
    assert!(saturated > 100, "only {saturated} saturated steps");
    // The yaw disturbance winds the estimate up to its bound while yaw is
    // saturated: the anti-windup path is stepped too.
    assert!(bounded > 0, "the estimate never reached its bound");
}

/// x3 after one rectangle-rule step, clamped as the assembler clamps it.
fn integrated(x3: &Vector3<f64>, x1: &Vector3<f64>, limit: &Vector3<f64>) -> Vector3<f64> {
    Vector3::from_fn(|i, _| (x3[i] + H_S * x1[i]).clamp(-limit[i], limit[i]))
}

#[test]
fn integral_is_frozen_exactly_while_the_mixer_limits_torque() {
    for freeze in [true, false] {
        let settings = saturating_settings(freeze);
        let limit = settings.integral_limit_rad_s;
        let mut previous: Option<Command<f64>> = None;
        let (mut frozen, mut torque_limited, mut thrust_only, mut free) = (0, 0, 0, 0);
        run(settings, |k, cmd, _| {
            if let Some(p) = previous {
                let moved = integrated(&p.state.x3, &p.state.x1, &limit);
                let f = p.flags;
                // Torque-limited: yaw reduced, or roll and pitch scaled.
                let torque_limited_step = f.yaw_limited || f.roll_pitch_limited;
                assert_eq!(f.torque_limited(), torque_limited_step);
                if torque_limited_step && freeze {
                    assert_eq!(cmd.state.x3, p.state.x3, "step {k}: x3 moved under {f:?}");
                    // Counted where integrating would have changed x3.
                    frozen += usize::from(moved != p.state.x3);
                } else {
                    assert_eq!(cmd.state.x3, moved, "step {k}: x3 frozen under {f:?}");
                }
                if torque_limited_step {
                    torque_limited += 1;
                } else if f.thrust_limited {
                    thrust_only += 1;
                } else {
                    free += 1;
                }
            }
            previous = Some(*cmd);
        });
        // Every regime occurs: torque-limited, thrust-only limited, unlimited.
        assert!(torque_limited > 50, "{torque_limited} torque-limited steps");
        // (Thrust-only steps are the rarest: with the estimate bounded, about
        // 50 of the 4000, in the short stretches after each setpoint step.)
        assert!(thrust_only > 25, "{thrust_only} thrust-only steps");
        assert!(free > 50, "{free} unlimited steps");
        if freeze {
            assert!(frozen > 50, "{frozen} steps held x3 that would have moved");
        }
    }
}

#[test]
fn flags_are_the_allocators() {
    let mixer = mixer();
    let mut seen = [false; 3];
    run(saturating_settings(true), |k, cmd, _| {
        let a = mixer.allocate(u_t(), &cmd.u);
        let f = cmd.flags;
        assert_eq!(
            (
                f.saturated_rotors,
                f.thrust_limited,
                f.yaw_limited,
                f.roll_pitch_limited
            ),
            (
                a.saturated_rotors,
                a.thrust_limited,
                a.yaw_limited,
                a.roll_pitch_limited
            ),
            "step {k}"
        );
        assert_eq!((cmd.u_t, cmd.omega_sq), (a.u_t, a.omega_sq), "step {k}");
        seen[0] |= f.roll_pitch_limited;
        seen[1] |= f.yaw_limited && !f.roll_pitch_limited;
        seen[2] |= f.saturated_rotors.count_ones() == 1;
    });
    assert_eq!(
        seen, [true; 3],
        "roll/pitch-limited, yaw-limited, one rotor"
    );
}
