//! The controller told of failed rotors (`AttitudeController::set_failed_rotors`):
//! before its first step it holds the safe idle, flagged with the mask; once
//! it has started, the command it holds is kept (only the failure mask in its
//! flags changes) until the next step allocates on the rotors left.

mod common;

use common::{v_nominal, with_mixer, LinearPlant};
use hexadob_control::reallocation::ReachableAxes;
use hexadob_control::{AttitudeController, Reference};
use nalgebra::Vector3;

fn controller() -> AttitudeController<f64> {
    AttitudeController::new(with_mixer(1000.0, 4000.0)).unwrap()
}

#[test]
fn a_started_controller_keeps_the_command_it_holds_when_told_of_a_failure() {
    let mut c = controller();
    let plant = LinearPlant::new(v_nominal() * 1.9);
    let r = Reference::hold(Vector3::new(0.1, -0.05, 0.02), 6.0 * 2600f64.powi(2));
    let held = *c.step(&plant.measure(), &r, 1e-3);
    assert!(!held.flags.safe_idle);
    assert_eq!(c.set_failed_rotors(0b1), Some(ReachableAxes::All));
    let now = *c.last_command();
    assert_eq!(now.flags.failed_rotors, 0b1);
    assert!(!now.flags.safe_idle);
    assert_eq!(now.u, held.u);
    assert_eq!(now.u_applied, held.u_applied);
    assert_eq!(now.omega_sq, held.omega_sq);
    assert_eq!(now.u_t, held.u_t);
}

#[test]
fn before_its_first_step_it_holds_the_safe_idle_flagged_with_the_mask() {
    let mut c = controller();
    let idle = *c.last_command();
    assert!(idle.flags.safe_idle);
    assert_eq!(idle.flags.failed_rotors, 0);
    assert_eq!(c.set_failed_rotors(0b100), Some(ReachableAxes::All));
    let now = *c.last_command();
    assert!(now.flags.safe_idle);
    assert_eq!(now.flags.failed_rotors, 0b100);
    // The idle of the reduced mixer: the failed rotor commanded 0.
    assert_eq!(now.omega_sq[2], 0.0);
}

#[test]
fn a_reset_holds_the_safe_idle_of_the_reduced_mixer_still_flagged_with_the_mask() {
    let mut c = controller();
    let plant = LinearPlant::new(v_nominal() * 1.9);
    let r = Reference::hold(Vector3::new(0.1, -0.05, 0.02), 6.0 * 2600f64.powi(2));
    c.step(&plant.measure(), &r, 1e-3);
    c.set_failed_rotors(0b10_0001);
    c.reset();
    // A reset does not repair rotors: the idle it holds is the reduced
    // mixer's (rotors 1 and 6 commanded 0), and its flags say which failed.
    let idle = *c.last_command();
    assert!(idle.flags.safe_idle);
    assert_eq!(idle.flags.failed_rotors, 0b10_0001);
    assert_eq!(idle.omega_sq, c.mixer().unwrap().idle().omega_sq);
    assert_eq!((idle.omega_sq[0], idle.omega_sq[5]), (0.0, 0.0));
}
