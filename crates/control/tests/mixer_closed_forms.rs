//! The mixer's closed forms on the paper's hexarotor (eqs. 8–10): the
//! effectiveness row by row, the pseudo-inverse, and the saturation priorities.

use hexadob_control::mixer::{effectiveness, Mixer, MixerLimits, RotorGeometry};
use nalgebra::{Matrix4, SMatrix, Vector3, Vector4};

fn mixer() -> Mixer<f64> {
    Mixer::new(
        &RotorGeometry::hexarotor_eq9(),
        MixerLimits {
            speed_min_rad_s: 1000.0,
            speed_max_rad_s: 4000.0,
        },
    )
    .unwrap()
}

#[test]
fn effectiveness_is_eq10_row_by_row() {
    let m = effectiveness(&RotorGeometry::<f64>::hexarotor_eq9());
    let h = 3f64.sqrt() / 2.0;
    let expected = SMatrix::<f64, 4, 6>::from_row_slice(&[
        1.0, 1.0, 1.0, 1.0, 1.0, 1.0, // eq. 8
        -0.5, -1.0, -0.5, 0.5, 1.0, 0.5, // u_phi: (w5-w2) + (w6+w4-w3-w1)/2
        h, 0.0, -h, -h, 0.0, h, // u_theta: (w1+w6-w4-w3) sqrt3/2
        1.0, -1.0, 1.0, -1.0, 1.0, -1.0, // u_psi
    ]);
    assert!((m - expected).abs().max() < 1e-15);
}

#[test]
fn hexarotor_pseudo_inverse_has_closed_form() {
    // Rows of M are orthogonal with squared norms (6, 3, 3, 6): M+ = M^T diag(1/6, 1/3, 1/3, 1/6).
    let mx = mixer();
    let m = *mx.effectiveness();
    let d = Matrix4::from_diagonal(&Vector4::new(1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0));
    assert!((mx.pseudo_inverse() - m.transpose() * d).abs().max() < 1e-14);
}

#[test]
fn torque_is_kept_and_thrust_gives_way() {
    let mx = mixer();
    // Hover near the top of the range: full torque doesn't fit at this collective.
    let u_t = 6.0 * 3900.0_f64.powi(2);
    let u = Vector3::new(4.0e6, -2.0e6, 1.0e6);
    let a = mx.allocate(u_t, &u);
    assert!(
        a.thrust_limited && !a.yaw_limited && !a.roll_pitch_limited,
        "{a:?}"
    );
    assert!((a.u - u).norm() < 1e-6 * u.norm());
    assert!(a.u_t < u_t);
    assert!(a.saturated_rotors != 0);
    for w in a.omega_sq {
        assert!((1.0e6..=1.6e7).contains(&w));
    }
}

#[test]
fn yaw_gives_way_before_roll_and_pitch() {
    let mx = mixer();
    let u_t = 6.0 * 2500.0_f64.powi(2);
    // Span of omega^2 is 1.5e7; roll/pitch need most of it, yaw asks too much.
    let u = Vector3::new(1.0e7, 0.0, 3.0e7);
    let a = mx.allocate(u_t, &u);
    assert!(a.yaw_limited && !a.roll_pitch_limited);
    assert!((a.u[0] - u[0]).abs() < 1e-6 * u[0]);
    assert!(a.u[2] > 0.0 && a.u[2] < u[2]);
    // The yaw that was kept is the largest that fits: a little more does not.
    let (lo, hi) = (1.0e6, 1.6e7);
    let max_w = a.omega_sq.iter().cloned().fold(f64::MIN, f64::max);
    let min_w = a.omega_sq.iter().cloned().fold(f64::MAX, f64::min);
    assert!((max_w - hi).abs() < 1.0 && (min_w - lo).abs() < 1.0);
}

#[test]
fn roll_pitch_scaled_keeping_direction_when_hopeless() {
    let mx = mixer();
    let u = Vector3::new(4.0e7, -3.0e7, 1.0e7);
    let a = mx.allocate(6.0 * 2500.0_f64.powi(2), &u);
    assert!(a.roll_pitch_limited && a.yaw_limited);
    let ratio = a.u[0] / a.u[1];
    assert!((ratio - u[0] / u[1]).abs() < 1e-9);
    assert!(a.u[2].abs() < 1e-3);
}

#[test]
fn rank_deficient_geometry_is_rejected() {
    let mut g = RotorGeometry::<f64>::hexarotor_eq9();
    g.spin = [1.0; 6]; // no yaw authority
    let e = Mixer::new(
        &g,
        MixerLimits {
            speed_min_rad_s: 0.0,
            speed_max_rad_s: 1.0,
        },
    )
    .unwrap_err();
    assert_eq!(e.field, "mixer.geometry");
    let e = Mixer::new(
        &RotorGeometry::<f64>::hexarotor_eq9(),
        MixerLimits {
            speed_min_rad_s: 5.0,
            speed_max_rad_s: 4.0,
        },
    )
    .unwrap_err();
    assert_eq!(e.field, "mixer.speed_max_rad_s");
}
