//! The mixer told of a failed rotor: hexa-X (PX4's order) with rotor 1 out,
//! the collective carried by the five left, worked by hand.

use hexadob_control::mixer::{Mixer, MixerLimits, RotorGeometry};
use hexadob_control::reallocation::ReachableAxes;
use nalgebra::Vector3;

/// PX4's hexa-X: 90° CW, −90° CCW, −30° CW, 150° CCW, 30° CCW, −150° CW.
fn hexa_x() -> Mixer<f64, 6> {
    Mixer::new(
        &RotorGeometry::<f64, 6> {
            angle_rad: [90f64, -90.0, -30.0, 150.0, 30.0, -150.0].map(f64::to_radians),
            arm_ratio: [1.0; 6],
            spin: [-1.0, 1.0, -1.0, 1.0, 1.0, -1.0],
        },
        MixerLimits {
            speed_min_rad_s: 1000.0,
            speed_max_rad_s: 4000.0,
        },
    )
    .unwrap()
}

#[test]
fn rotor_1_out_hovers_on_the_other_five_with_thrust_kept_and_yaw_giving_way() {
    let mut mx = hexa_x();
    assert_eq!(mx.set_failed_rotors(0b1), ReachableAxes::All);
    assert_eq!(mx.failed_rotors(), 0b1);
    // By hand: with rotor 1 gone, zero roll, pitch and yaw force rotor 2 to
    // zero thrust (the torque-free collective gives it share 0), below
    // ω_min² = 1e6. The collective is therefore spread by least squares on
    // thrust, roll, pitch: n = (0, 1/9, 1/6, 5/18, 5/18, 1/6), which carries
    // u_ψ = u_T/3. The mixer asks the torques for −u_T/3 of yaw; in full that
    // would put rotor 2 at u_T/9 − u_T/9 = 0, so the compensation is scaled by
    // α with u_T/9 − α·u_T/9 = ω_min², α = 1 − 9·ω_min²/u_T = 5/6 at
    // u_T = 5.4e7. Rotors 3, 6: u_T/6 + α·u_T/12 = 1.275e7; rotors 4, 5:
    // 5u_T/18 − α·u_T/36 = 1.375e7. Thrust 5.4e7 kept, roll and pitch 0,
    // yaw residue 1e6 − 2·1.275e7 + 2·1.375e7 = 3e6 = 3·ω_min².
    let u_t = 5.4e7;
    let a = mx.allocate(u_t, &Vector3::zeros());
    let want = [0.0, 1.0e6, 1.275e7, 1.375e7, 1.375e7, 1.275e7];
    for (got, want) in a.omega_sq.iter().zip(want) {
        assert!((got - want).abs() < 1e-6 * 1.6e7, "{:?}", a.omega_sq);
    }
    assert!((a.u_t - u_t).abs() < 1e-6 * u_t, "{}", a.u_t);
    assert!(a.u[0].abs() < 1.0 && a.u[1].abs() < 1.0, "{}", a.u);
    assert!((a.u[2] - 3.0e6).abs() < 1.0, "{}", a.u);
    assert!(a.yaw_limited && !a.thrust_limited && !a.roll_pitch_limited);
    // Rotor 2 is held at ω_min² and flagged; the failed rotor 1 is commanded
    // 0 by the failure, not by the limits, and is not flagged saturated.
    assert_eq!(a.saturated_rotors, 0b10);
}

#[test]
fn rotor_1_out_delivers_a_roll_request_exactly_when_it_fits() {
    let mut mx = hexa_x();
    mx.set_failed_rotors(0b1);
    // Asking for more yaw than the residue above leaves rotor 2 room
    // (u_T/9 + ⅔·1e6 + ⅓·(6e6 − u_T/3) = 2.67e6 > ω_min²): everything fits
    // and the mixer delivers (u_T, u) exactly, rotor 1 commanded 0.
    let u = Vector3::new(-1.0e6, 5.0e5, 6.0e6);
    let a = mx.allocate(5.4e7, &u);
    assert_eq!(a.omega_sq[0], 0.0);
    assert!((a.u - u).norm() < 1e-6 * 1e7, "{} vs {u}", a.u);
    assert!((a.u_t - 5.4e7).abs() < 1.0);
    assert!(!a.yaw_limited && !a.thrust_limited && !a.roll_pitch_limited);
    // The failed rotor's 0 is not a saturation.
    assert_eq!(a.saturated_rotors, 0);
}

#[test]
fn clearing_the_failure_restores_the_intact_allocation_bit_for_bit() {
    let intact = hexa_x();
    let mut mx = hexa_x();
    mx.set_failed_rotors(0b1);
    assert_eq!(mx.set_failed_rotors(0), ReachableAxes::All);
    let u = Vector3::new(2.0e6, -1.0e6, 3.0e5);
    assert_eq!(mx.allocate(5.4e7, &u), intact.allocate(5.4e7, &u));
    // Bits beyond the rotor count are ignored.
    mx.set_failed_rotors(1 << 9);
    assert_eq!(mx.failed_rotors(), 0);
}

#[test]
fn a_stopped_pair_drops_yaw_and_says_so() {
    let mut mx = hexa_x();
    assert_eq!(mx.set_failed_rotors(0b11), ReachableAxes::NoYaw);
    let a = mx.allocate(5.4e7, &Vector3::new(1.0e6, 0.0, 1.0e5));
    assert_eq!((a.omega_sq[0], a.omega_sq[1]), (0.0, 0.0));
    assert!(a.yaw_limited, "{a:?}");
    for w in &a.omega_sq[2..] {
        assert!((1.0e6..=1.6e7).contains(w), "{:?}", a.omega_sq);
    }
    assert!((a.u[0] - 1.0e6).abs() < 1.0, "{}", a.u);
}

#[test]
fn on_one_rotor_roll_and_pitch_are_limited_exactly_when_the_request_differs_from_its_torque() {
    // Rotors 2–6 out: thrust only (rank 1). Rotor 1 alone (90°, CW) makes a
    // roll torque of its thrust and a yaw torque of minus its thrust (unit arm
    // and moment ratio here) whatever is asked: a zero torque request is
    // therefore not delivered, and both flags say so.
    let mut mx = hexa_x();
    assert_eq!(mx.set_failed_rotors(0b11_1110), ReachableAxes::ThrustOnly);
    let a = mx.allocate(4.0e6, &Vector3::zeros());
    assert_eq!(a.omega_sq, [4.0e6, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert!(a.roll_pitch_limited && a.yaw_limited, "{a:?}");
    assert!(
        (a.u - Vector3::new(4.0e6, 0.0, -4.0e6)).abs().max() < 1e-6,
        "{}",
        a.u
    );
    // Asking for exactly the torque it makes: delivered, no flag.
    let b = mx.allocate(4.0e6, &a.u);
    assert_eq!(b.omega_sq, a.omega_sq);
    assert!(!b.roll_pitch_limited && !b.yaw_limited, "{b:?}");
    // Any other roll or pitch is not, whichever axis differs.
    for du in [Vector3::new(1.0e5, 0.0, 0.0), Vector3::new(0.0, 1.0e5, 0.0)] {
        let c = mx.allocate(4.0e6, &(a.u + du));
        assert!(c.roll_pitch_limited && !c.yaw_limited, "{du} {c:?}");
    }
}
