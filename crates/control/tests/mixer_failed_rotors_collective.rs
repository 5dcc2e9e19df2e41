//! The mixer told of a failed rotor, where roll and pitch do not fit at the
//! requested collective: the collective gives way (hexa-X, PX4's order, with
//! rotor 1 out; the shares worked by hand in `mixer_failed_rotors.rs`).

use hexadob_control::mixer::{Mixer, MixerLimits, RotorGeometry};
use nalgebra::Vector3;

/// PX4's hexa-X: 90° CW, −90° CCW, −30° CW, 150° CCW, 30° CCW, −150° CW.
fn hexa_x_rotor_1_out() -> Mixer<f64, 6> {
    let mut mx = Mixer::new(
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
    .unwrap();
    mx.set_failed_rotors(0b1);
    mx
}

#[test]
fn above_the_top_of_the_range_the_collective_gives_way_and_the_torque_is_kept() {
    // Rotor 1 out: n = (0, 1/9, 1/6, 5/18, 5/18, 1/6), carrying u_ψ = u_T/3.
    // Asking for exactly that yaw leaves no torque to allocate. At u_T =
    // 6.48e7 rotors 4 and 5 would need 5/18·u_T = 1.8e7 > ω_max² = 1.6e7, so
    // the collective (not yaw, which is not asked to change) gives way, to the
    // largest that fits: c = 18/5·ω_max² = 5.76e7, ω² = c·n.
    let mx = hexa_x_rotor_1_out();
    let u_t = 6.48e7;
    let a = mx.allocate(u_t, &Vector3::new(0.0, 0.0, u_t / 3.0));
    let c = 5.76e7;
    let n = [0.0, 1.0 / 9.0, 1.0 / 6.0, 5.0 / 18.0, 5.0 / 18.0, 1.0 / 6.0];
    for (got, share) in a.omega_sq.iter().zip(n) {
        assert!((got - c * share).abs() < 1e-6 * 1.6e7, "{:?}", a.omega_sq);
    }
    assert!(a.thrust_limited, "{a:?}");
    assert!(!a.yaw_limited && !a.roll_pitch_limited, "{a:?}");
    assert!((a.u_t - c).abs() < 1e-6 * c, "{}", a.u_t);
    // The torque the shares carry at c: yaw c/3, no roll or pitch.
    assert!(
        (a.u - Vector3::new(0.0, 0.0, c / 3.0)).abs().max() < 1.0,
        "{}",
        a.u
    );
    // Rotors 4 and 5 were asked beyond ω_max² (the plain demand at u_T).
    assert_eq!(a.saturated_rotors, 0b1_1000);
}
