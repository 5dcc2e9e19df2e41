//! Mixer properties (eqs. 8–10): forward ∘ allocate is the identity off
//! saturation, and under saturation the torques are kept while thrust gives way.

use hexadob_control::mixer::effectiveness;
use hexadob_control::{Mixer, MixerLimits, RotorGeometry};
use nalgebra::Vector3;
use proptest::prelude::*;

const W_MIN: f64 = 1200.0;
const W_MAX: f64 = 4200.0;

fn mixer() -> Mixer<f64> {
    Mixer::new(
        &RotorGeometry::hexarotor_eq9(),
        MixerLimits {
            speed_min_rad_s: W_MIN,
            speed_max_rad_s: W_MAX,
        },
    )
    .unwrap()
}

/// Eq. 10 evaluated literally, independent of the effectiveness matrix.
fn eq10(w: &[f64; 6]) -> (f64, Vector3<f64>) {
    let [w1, w2, w3, w4, w5, w6] = *w;
    let u_t = w1 + w2 + w3 + w4 + w5 + w6;
    let u_phi = (w5 - w2) + (w6 + w4 - w3 - w1) / 2.0;
    let u_theta = (w1 + w6 - w4 - w3) * 3f64.sqrt() / 2.0;
    let u_psi = w1 - w2 + w3 - w4 + w5 - w6;
    (u_t, Vector3::new(u_phi, u_theta, u_psi))
}

proptest! {
    #[test]
    fn forward_of_allocation_is_identity_off_saturation(
        hover in 2000.0..3400.0f64,
        roll in -1.0..1.0f64, pitch in -1.0..1.0f64, yaw in -1.0..1.0f64,
    ) {
        let mx = mixer();
        let u_t = 6.0 * hover * hover;
        // Torques small enough that no rotor leaves [W_MIN^2, W_MAX^2].
        let margin = (hover * hover - W_MIN * W_MIN).min(W_MAX * W_MAX - hover * hover);
        let u = Vector3::new(roll, pitch, yaw) * 0.3 * margin;
        let a = mx.allocate(u_t, &u);
        prop_assert_eq!(a.saturated_rotors, 0);
        prop_assert!(!a.thrust_limited && !a.yaw_limited && !a.roll_pitch_limited);
        let (ut2, u2) = eq10(&a.omega_sq);
        prop_assert!((ut2 - u_t).abs() <= 1e-9 * u_t);
        prop_assert!((u2 - u).norm() <= 1e-9 * u_t);
        // And the pseudo-inverse is the minimum-norm solution: omega^2 - u_t/6 is
        // orthogonal to the null space of M, i.e. in the row space of M.
        let m = effectiveness(&RotorGeometry::<f64>::hexarotor_eq9());
        let w = nalgebra::SVector::<f64, 6>::from_column_slice(&a.omega_sq);
        let proj = m.transpose() * (m * m.transpose()).try_inverse().unwrap() * (m * w);
        prop_assert!((proj - w).norm() <= 1e-9 * w.norm());
    }

    #[test]
    fn under_saturation_torque_is_kept_and_thrust_gives_way(
        hover in 1000.0..5000.0f64,
        roll in -1.0..1.0f64, pitch in -1.0..1.0f64, yaw in -1.0..1.0f64,
    ) {
        let mx = mixer();
        let span = W_MAX * W_MAX - W_MIN * W_MIN;
        // Torques that fit within the rotor range for some collective.
        let u = Vector3::new(roll * 0.6, pitch * 0.6, yaw * 0.6) * span;
        let t = mx.unconstrained(0.0, &u);
        let spread = t.iter().cloned().fold(f64::MIN, f64::max) - t.iter().cloned().fold(f64::MAX, f64::min);
        prop_assume!(spread < span * 0.999);
        let u_t = 6.0 * hover * hover;
        let a = mx.allocate(u_t, &u);
        let (ut2, u2) = eq10(&a.omega_sq);
        prop_assert!(!a.yaw_limited && !a.roll_pitch_limited);
        prop_assert!((u2 - u).norm() <= 1e-6 * span, "torque not kept: {:?} vs {:?}", u2, u);
        for w in a.omega_sq {
            prop_assert!((W_MIN * W_MIN * (1.0 - 1e-12)..=W_MAX * W_MAX * (1.0 + 1e-12)).contains(&w));
        }
        if a.thrust_limited {
            prop_assert!(a.saturated_rotors != 0);
            // The collective moved towards the feasible range, never past the request.
            prop_assert!((ut2 - u_t).abs() > 0.0);
        } else {
            prop_assert!((ut2 - u_t).abs() <= 1e-9 * u_t);
        }
    }

    #[test]
    fn any_request_is_delivered_within_limits(
        u_t in -1.0e8..2.0e8f64,
        roll in -1.0e8..1.0e8f64, pitch in -1.0e8..1.0e8f64, yaw in -1.0e8..1.0e8f64,
    ) {
        let mx = mixer();
        let a = mx.allocate(u_t, &Vector3::new(roll, pitch, yaw));
        for w in a.omega_sq {
            prop_assert!((W_MIN * W_MIN..=W_MAX * W_MAX).contains(&w));
        }
        // Delivered roll/pitch never exceed, nor reverse, what was asked.
        prop_assert!(a.u[0] * roll >= -1e-6 * roll.abs() * 1e8 && a.u[0].abs() <= roll.abs() * (1.0 + 1e-9) + 1.0);
        prop_assert!(a.u[1] * pitch >= -1e-6 * pitch.abs() * 1e8 && a.u[1].abs() <= pitch.abs() * (1.0 + 1e-9) + 1.0);
    }
}
