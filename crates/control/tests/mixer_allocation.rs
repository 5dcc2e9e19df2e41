//! Mixer properties (eqs. 8–10): forward ∘ allocate is the identity off
//! saturation, and under saturation the torques are kept while thrust gives way.

use hexadob_control::mixer::effectiveness;
use hexadob_control::{Mixer, MixerLimits, RotorGeometry};
use nalgebra::Vector3;
use proptest::prelude::*;

const W_MIN: f64 = 1200.0;
const W_MAX: f64 = 4200.0;

fn mixer() -> Mixer<f64> {
    mixer_between(W_MIN, W_MAX)
}

fn mixer_between(speed_min_rad_s: f64, speed_max_rad_s: f64) -> Mixer<f64> {
    Mixer::new(
        &RotorGeometry::hexarotor_eq9(),
        MixerLimits {
            speed_min_rad_s,
            speed_max_rad_s,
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

/// Relative closeness for the hand-worked cases (M⁺ is formed by inversion).
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0e6)
}

/// Hand-worked: ω ∈ [1000, 4000] rad/s, so ω² ∈ [1e6, 1.6e7], and a pure roll
/// input u_φ = 3e6. M⁺ = Mᵀ·diag(1/6, 1/3, 1/3, 1/6), so the torque part is
/// t = u_φ·(−½, −1, −½, ½, 1, ½)/3 = (−0.5, −1, −0.5, 0.5, 1, 0.5)·10⁶ and
/// each rotor gets tᵢ + c/6. Rotor 2 (t = −10⁶) sets c ≥ 6·(10⁶ + 10⁶) =
/// 1.2e7, rotor 5 (t = 10⁶) sets c ≤ 6·(1.6e7 − 10⁶) = 9e7: a request
/// outside [1.2e7, 9e7] goes to the nearer end, the torque is kept.
#[test]
fn collective_goes_to_the_nearest_feasible_value() {
    let mx = mixer_between(1000.0, 4000.0);
    let u = Vector3::new(3.0e6, 0.0, 0.0);
    let t = [-0.5e6, -1.0e6, -0.5e6, 0.5e6, 1.0e6, 0.5e6];
    // (request, delivered collective, rotors whose plain M⁺ demand is outside)
    for (u_t, c, bits) in [
        // All at 4000 rad/s: demand t + 1.6e7 exceeds 1.6e7 on rotors 4, 5, 6.
        (6.0 * 4000.0f64.powi(2), 9.0e7, 0b111_000),
        // All at 1000 rad/s: demand t + 1e6 is below 1e6 on rotors 1, 2, 3.
        (6.0 * 1000.0f64.powi(2), 1.2e7, 0b000_111),
        // Inside the interval: untouched.
        (5.0e7, 5.0e7, 0),
    ] {
        let a = mx.allocate(u_t, &u);
        assert!(
            close(a.u_t, c),
            "request {u_t}: collective {} not {c}",
            a.u_t
        );
        assert_eq!(a.thrust_limited, c != u_t, "request {u_t}");
        assert!(!a.yaw_limited && !a.roll_pitch_limited, "request {u_t}");
        assert_eq!(
            a.saturated_rotors, bits,
            "request {u_t}: {:06b}",
            a.saturated_rotors
        );
        for (i, (w, ti)) in a.omega_sq.iter().zip(t).enumerate() {
            assert!(
                close(*w, ti + c / 6.0),
                "request {u_t}, rotor {}: {w} vs {}",
                i + 1,
                ti + c / 6.0
            );
        }
        assert!((a.u - u).norm() <= 1e-12 * u.norm());
    }
}

/// Hand-worked: u_φ = 3.3e6 gives rotor 5 t = 1.1e6, rotors 4 and 6 0.55e6.
/// At the collective 9e7 (1.5e7 per rotor) only rotor 5's demand, 1.61e7,
/// is above 1.6e7: exactly bit 4 is set, and the collective drops to
/// 6·(1.6e7 − 1.1e6) = 8.94e7, which puts rotor 5 exactly at its limit.
#[test]
fn only_the_rotors_that_saturate_are_flagged() {
    let mx = mixer_between(1000.0, 4000.0);
    let a = mx.allocate(9.0e7, &Vector3::new(3.3e6, 0.0, 0.0));
    assert_eq!(a.saturated_rotors, 1 << 4, "{:06b}", a.saturated_rotors);
    assert!(a.thrust_limited && !a.yaw_limited && !a.roll_pitch_limited);
    assert!(close(a.u_t, 8.94e7), "{}", a.u_t);
    assert!(close(a.omega_sq[4], 1.6e7), "{}", a.omega_sq[4]);
    // Yaw alone on top of it: the spin signs (+, −, +, −, +, −) push rotors
    // 1, 3, 5 up and 2, 4, 6 down by u_ψ/6; at u_ψ = 6e5 the collective can
    // still absorb it (rotor 5 at 1.1e6 + 1e5, rotor 2 at −1.1e6 − 1e5), and only
    // rotor 5 is above its limit at the requested collective.
    let a = mx.allocate(9.0e7, &Vector3::new(3.3e6, 0.0, 6.0e5));
    assert_eq!(a.saturated_rotors, 1 << 4, "{:06b}", a.saturated_rotors);
    assert!(close(a.u_t, 6.0 * (1.6e7 - 1.2e6)), "{}", a.u_t);
    // Every rotor below its lower limit: all six bits.
    let a = mx.allocate(0.0, &Vector3::zeros());
    assert_eq!(a.saturated_rotors, 0b111_111);
    assert!(close(a.u_t, 6.0e6));
}

/// Hand-worked: requests exactly at the ends of the feasible range. With no
/// torque, u_T = 6·ω_max² puts every rotor at ω_max² = 1.6e7 and u_T = 6·ω_min²
/// at ω_min² = 1e6; with u_φ = 3e6 the ends are 1.2e7 (rotor 2 at 1e6) and 9e7
/// (rotor 5 at 1.6e7), as in `collective_goes_to_the_nearest_feasible_value`.
/// A rotor exactly at its limit is within it: no bit, no limited collective.
#[test]
fn rotors_exactly_at_their_limits_are_not_saturated() {
    let mx = mixer_between(1000.0, 4000.0);
    let roll = Vector3::new(3.0e6, 0.0, 0.0);
    for (u_t, u, at_limit, limit) in [
        (6.0 * 1.6e7, Vector3::zeros(), 0, 1.6e7),
        (6.0 * 1.0e6, Vector3::zeros(), 0, 1.0e6),
        (1.2e7, roll, 1, 1.0e6),
        (9.0e7, roll, 4, 1.6e7),
    ] {
        let a = mx.allocate(u_t, &u);
        assert_eq!(
            a.saturated_rotors, 0,
            "request {u_t}: {:06b}",
            a.saturated_rotors
        );
        assert!(
            !a.thrust_limited && !a.yaw_limited && !a.roll_pitch_limited,
            "request {u_t}: {a:?}"
        );
        assert!(close(a.omega_sq[at_limit], limit), "request {u_t}: {a:?}");
        assert!(close(a.u_t, u_t) && (a.u - u).norm() <= 1e-12 * 1.6e7);
    }
    // ω_min = 0: the zero request puts every rotor exactly at 0, its limit.
    let a = mixer_between(0.0, 4000.0).allocate(0.0, &Vector3::zeros());
    assert_eq!(
        (a.omega_sq, a.saturated_rotors, a.thrust_limited),
        ([0.0; 6], 0, false)
    );
}

/// A request 10 rad²/s² above full throttle (u_T = 6·ω_max² + 10) is moved
/// by 10: that is a limited collective, however small against u_T ≈ 1e8 (the
/// flag's tolerance only absorbs rounding, ~64·ε·(ω_max² + |u_T|) ≈ 2e-6).
#[test]
fn a_small_move_of_the_collective_is_reported() {
    let mx = mixer_between(1000.0, 4000.0);
    let a = mx.allocate(6.0 * 1.6e7 + 10.0, &Vector3::zeros());
    assert!(a.thrust_limited, "{a:?}");
    assert_eq!(a.saturated_rotors, 0b111_111);
    assert!(close(a.u_t, 6.0 * 1.6e7), "{}", a.u_t);
    for w in a.omega_sq {
        assert!(close(w, 1.6e7), "{w}");
    }
}

/// At the top end of the feasible range for a pure roll input, u_T = c_max =
/// 6·(ω_max² − u_φ/3) (rotor 5 carries t = u_φ/3, see above), the request is
/// feasible: the collective must not be reported as limited although the
/// interval's end, computed as (ω_max² − t₅)/n₅, and the request differ by
/// rounding. The same at the bottom end, u_T = 6·(ω_min² + u_φ/3) (rotor 2).
#[test]
fn requests_at_the_ends_of_the_interval_are_not_flagged_for_rounding() {
    let mx = mixer_between(1000.0, 4000.0);
    let (lo, hi) = (1.0e6, 1.6e7);
    for k in 1..=200 {
        let roll = 1.0e6 + 12_345.678 * f64::from(k);
        let u = Vector3::new(roll, 0.0, 0.0);
        for u_t in [6.0 * (hi - roll / 3.0), 6.0 * (lo + roll / 3.0)] {
            let a = mx.allocate(u_t, &u);
            assert!(!a.thrust_limited, "roll {roll}, request {u_t}: {a:?}");
            assert!(close(a.u_t, u_t), "roll {roll}: {} vs {u_t}", a.u_t);
            for w in a.omega_sq {
                assert!((lo..=hi).contains(&w), "roll {roll}, request {u_t}: {w}");
            }
        }
    }
}

/// On a lopsided layout (rotor 5 on an arm twice as long) the torque part t
/// of M⁺ is no longer symmetric between opposite rotors (for eq. 9,
/// t₄,₅,₆ = −t₁,₂,₃), so the feasible interval's two ends are set by different
/// rotors. A request below the interval goes to its lower end: the torques
/// are kept exactly and the lowest rotor sits exactly at ω_min²; above it, the
/// highest at ω_max². Every rotor stays within its limits.
#[test]
fn on_a_lopsided_layout_the_collective_goes_to_the_nearest_end() {
    let mut g = RotorGeometry::hexarotor_eq9();
    g.arm_ratio[4] = 2.0;
    let mx = Mixer::new(
        &g,
        MixerLimits {
            speed_min_rad_s: 1000.0,
            speed_max_rad_s: 4000.0,
        },
    )
    .unwrap();
    let (lo, hi) = (1.0e6, 1.6e7);
    let u = Vector3::new(3.0e6, 1.0e6, 5.0e5);
    for (u_t, at_lower_end) in [(6.0e6, true), (9.6e7, false)] {
        let a = mx.allocate(u_t, &u);
        assert!(
            a.thrust_limited && !a.yaw_limited && !a.roll_pitch_limited,
            "request {u_t}: {a:?}"
        );
        assert!((a.u - u).norm() <= 1e-9 * u.norm(), "request {u_t}: {a:?}");
        let min_w = a.omega_sq.iter().cloned().fold(f64::MAX, f64::min);
        let max_w = a.omega_sq.iter().cloned().fold(f64::MIN, f64::max);
        assert!(lo <= min_w && max_w <= hi, "request {u_t}: {a:?}");
        let end = if at_lower_end { min_w - lo } else { hi - max_w };
        assert!(end.abs() <= 1e-9 * hi, "request {u_t}: {a:?}");
    }
}

/// Roll and pitch requests beyond the authority (2·(ω_max² − ω_min²) = 3e7 in
/// roll) are scaled down until they fit: the rotors that bind sit at their
/// limits, where t + c·n rounds to either side of the bound, and the clamp
/// keeps every commanded ω² inside [ω_min², ω_max²] exactly, as documented.
#[test]
fn hopeless_requests_are_delivered_inside_the_limits_exactly() {
    let mx = mixer_between(1000.0, 4000.0);
    let (lo, hi) = (1.0e6, 1.6e7);
    for k in 0..400 {
        let size = 3.1e7 + 1.0e5 * f64::from(k);
        let angle = 0.05 * f64::from(k);
        let u = Vector3::new(size * angle.cos(), size * angle.sin(), 0.0);
        for u_t in [0.0, 5.0e7, 1.0e8] {
            let a = mx.allocate(u_t, &u);
            assert!(a.roll_pitch_limited, "{u}, {u_t}: {a:?}");
            for w in a.omega_sq {
                assert!((lo..=hi).contains(&w), "{u}, {u_t}: {w}");
            }
        }
    }
}

/// The yaw scale on the lopsided layout of the test above (the collective
/// direction n of M⁺ is then not the same on every rotor): roll needs most of
/// the range and yaw asks too much, so yaw gives way by the largest factor
/// that fits. Roll and pitch are kept exactly, the yaw kept has the sign asked
/// for, and the largest factor leaves one rotor at ω_max² and one at ω_min².
#[test]
fn on_a_lopsided_layout_yaw_gives_way_by_the_largest_factor() {
    let mut g = RotorGeometry::hexarotor_eq9();
    g.arm_ratio[4] = 2.0;
    let mx = Mixer::new(
        &g,
        MixerLimits {
            speed_min_rad_s: 1000.0,
            speed_max_rad_s: 4000.0,
        },
    )
    .unwrap();
    let (lo, hi) = (1.0e6, 1.6e7);
    let u = Vector3::new(2.0e7, 2.0e6, 6.0e7);
    let a = mx.allocate(6.0 * 2500.0f64.powi(2), &u);
    assert!(a.yaw_limited && !a.roll_pitch_limited, "{a:?}");
    assert!((a.u[0] - u[0]).abs() <= 1e-9 * u[0] && (a.u[1] - u[1]).abs() <= 1e-9 * u[0]);
    assert!(a.u[2] > 0.0 && a.u[2] < u[2], "{a:?}");
    let min_w = a.omega_sq.iter().cloned().fold(f64::MAX, f64::min);
    let max_w = a.omega_sq.iter().cloned().fold(f64::MIN, f64::max);
    assert!(
        (min_w - lo).abs() <= 1e-9 * hi && (max_w - hi).abs() <= 1e-9 * hi,
        "{a:?}"
    );
}
