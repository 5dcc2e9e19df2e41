//! Which gives way at the edges of the rotor range, the collective or yaw:
//! after a failure (hexa-X, PX4's order, rotor 1 out; the shares worked by
//! hand in `mixer_failed_rotors.rs`) yaw first while roll and pitch fit at the
//! requested collective, the collective otherwise; intact, the collective.

use hexadob_control::mixer::{effectiveness, Mixer, MixerLimits, RotorGeometry};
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
    // the collective gives way (yaw is not scaled), to the largest that fits: c = 18/5·ω_max² = 5.76e7, ω² = c·n.
    let mx = hexa_x_rotor_1_out();
    let u_t = 6.48e7;
    let a = mx.allocate(u_t, &Vector3::new(0.0, 0.0, u_t / 3.0));
    let c = 5.76e7;
    let n = [0.0, 1.0 / 9.0, 1.0 / 6.0, 5.0 / 18.0, 5.0 / 18.0, 1.0 / 6.0];
    for (got, share) in a.omega_sq.iter().zip(n) {
        assert!((got - c * share).abs() < 1e-6 * 1.6e7, "{:?}", a.omega_sq);
    }
    assert!((a.u_t - c).abs() < 1e-6 * c, "{}", a.u_t);
    // The torque the shares carry at c: yaw c/3, no roll or pitch. Yaw is
    // therefore short of the u_T/3 asked, and its flag says so with thrust's.
    assert!(
        a.thrust_limited && a.yaw_limited && !a.roll_pitch_limited,
        "{a:?}"
    );
    assert!(
        (a.u - Vector3::new(0.0, 0.0, c / 3.0)).abs().max() < 1.0,
        "{}",
        a.u
    );
    // Rotors 4 and 5 were asked beyond ω_max² (the plain demand at u_T).
    assert_eq!(a.saturated_rotors, 0b1_1000);
}

#[test]
fn yaw_gives_way_at_the_top_of_the_range_with_the_collective_kept() {
    // Rotor 1 out, u_T = 5.4e7: bases u_T·n = (0, 6e6, 9e6, 1.5e7, 1.5e7,
    // 9e6). The yaw column of the reduced pseudo-inverse is (0, ⅓, −¼, 1/12,
    // 1/12, −¼) (from the hover case: −u_T/3 of yaw moves rotor 2 by −u_T/9,
    // rotors 3, 6 by u_T/12, rotors 4, 5 by −u_T/36). Asking u_ψ = 4.2e7 leaves
    // 4.2e7 − u_T/3 = 2.4e7 to allocate, +2e6 on rotors 4 and 5: 1.7e7 >
    // ω_max², so yaw is scaled by α = (1.6e7 − 1.5e7)/2e6 = ½ at the top of
    // the range: ω² = (0, 1e7, 6e6, 1.6e7, 1.6e7, 6e6), thrust kept, yaw
    // delivered u_T/3 + ½·2.4e7 = 3e7.
    let mx = hexa_x_rotor_1_out();
    let u_t = 5.4e7;
    let a = mx.allocate(u_t, &Vector3::new(0.0, 0.0, 4.2e7));
    let want = [0.0, 1.0e7, 6.0e6, 1.6e7, 1.6e7, 6.0e6];
    for (got, want) in a.omega_sq.iter().zip(want) {
        assert!((got - want).abs() < 1e-6 * 1.6e7, "{:?}", a.omega_sq);
    }
    assert!(a.yaw_limited, "{a:?}");
    assert!(!a.thrust_limited && !a.roll_pitch_limited, "{a:?}");
    assert!((a.u_t - u_t).abs() < 1e-6 * u_t, "{}", a.u_t);
    assert!(
        (a.u - Vector3::new(0.0, 0.0, 3.0e7)).abs().max() < 1.0,
        "{}",
        a.u
    );
    assert_eq!(a.saturated_rotors, 0b1_1000);
}

#[test]
fn intact_the_collective_gives_way_before_yaw() {
    // The change of priority is for failures only. The paper's hexarotor
    // (eq. 9), intact: n = 1/6 each, yaw column ±1/6. At u_T = 6·3500² =
    // 7.35e7 a yaw of 2.4e7 asks ±4e6 on top of 1.225e7: 1.625e7 > ω_max² on
    // rotors 1, 3, 5. The full torque fits for c/6 + 4e6 ≤ 1.6e7 and
    // c/6 − 4e6 ≥ 1e6, so the collective moves to the nearest c = 7.2e7 and
    // yaw is delivered whole: ω² = 1.6e7 on rotors 1, 3, 5, 8e6 on 2, 4, 6.
    let mx = Mixer::new(
        &RotorGeometry::<f64>::hexarotor_eq9(),
        MixerLimits {
            speed_min_rad_s: 1000.0,
            speed_max_rad_s: 4000.0,
        },
    )
    .unwrap();
    let u = Vector3::new(0.0, 0.0, 2.4e7);
    let a = mx.allocate(7.35e7, &u);
    let want = [1.6e7, 8.0e6, 1.6e7, 8.0e6, 1.6e7, 8.0e6];
    for (got, want) in a.omega_sq.iter().zip(want) {
        assert!((got - want).abs() < 1e-6 * 1.6e7, "{:?}", a.omega_sq);
    }
    assert!(a.thrust_limited, "{a:?}");
    assert!(!a.yaw_limited && !a.roll_pitch_limited, "{a:?}");
    assert!((a.u_t - 7.2e7).abs() < 1e-6 * 7.2e7, "{}", a.u_t);
    assert!((a.u - u).abs().max() < 1.0, "{}", a.u);
    assert_eq!(a.saturated_rotors, 0b01_0101);
}

#[test]
fn the_yaw_scale_set_by_one_rotor_is_the_one_the_later_rotors_are_checked_at() {
    // Rotor 1 out, u_T = 5.4e7, u_ψ = −1.2e7: −1.2e7 − u_T/3 = −3e7 to
    // allocate, −1e7 on rotor 2 (base 6e6) and +7.5e6 on rotors 3 and 6 (base
    // 9e6). Rotor 2 binds first, α = (1e6 − 6e6)/(−1e7) = ½; at that α rotors 3
    // and 6 fit (1.275e7), although the full yaw would put them at 1.65e7 >
    // ω_max². ω² = (0, 1e6, 1.275e7, 1.375e7, 1.375e7, 1.275e7), yaw delivered
    // u_T/3 − ½·3e7 = 3e6.
    let mx = hexa_x_rotor_1_out();
    let u_t = 5.4e7;
    let a = mx.allocate(u_t, &Vector3::new(0.0, 0.0, -1.2e7));
    let want = [0.0, 1.0e6, 1.275e7, 1.375e7, 1.375e7, 1.275e7];
    for (got, want) in a.omega_sq.iter().zip(want) {
        assert!((got - want).abs() < 1e-6 * 1.6e7, "{:?}", a.omega_sq);
    }
    assert!(
        a.yaw_limited && !a.thrust_limited && !a.roll_pitch_limited,
        "{a:?}"
    );
    assert!(
        (a.u - Vector3::new(0.0, 0.0, 3.0e6)).abs().max() < 1.0,
        "{}",
        a.u
    );
    assert_eq!(a.saturated_rotors, 0b10_0110);
}

#[test]
fn a_collective_moved_by_a_little_flags_the_yaw_it_carried() {
    // The case above with u_T just 1.5 above the largest collective that fits
    // (c = 5.76e7): the collective's yaw falls short of the u_T/3 asked by
    // (u_T − c)/3 = 0.5, far below any torque of interest but far above
    // rounding (~1e-6 here), and the flag says so.
    let mx = hexa_x_rotor_1_out();
    let u_t = 5.76e7 + 1.5;
    let a = mx.allocate(u_t, &Vector3::new(0.0, 0.0, u_t / 3.0));
    assert!(((u_t / 3.0 - a.u[2]) - 0.5).abs() < 1e-3, "{}", a.u);
    assert!(
        a.thrust_limited && a.yaw_limited && !a.roll_pitch_limited,
        "{a:?}"
    );
}

#[test]
fn a_shortfall_within_rounding_of_the_scaled_matrix_is_not_flagged() {
    // The same airframe given as 4·M: the tolerance on a delivered torque is
    // 64·N·ε·max|M|·(ω_max² + |u_T|), here 8.4e-5. A yaw shortfall of 2e-5
    // (the collective 6e-5 above its largest, c = 4·5.76e7) is within it;
    // scaling the tolerance by 1/max|M| instead (5.2e-6) would flag it.
    let m = effectiveness(&RotorGeometry::<f64, 6> {
        angle_rad: [90f64, -90.0, -30.0, 150.0, 30.0, -150.0].map(f64::to_radians),
        arm_ratio: [1.0; 6],
        spin: [-1.0, 1.0, -1.0, 1.0, 1.0, -1.0],
    }) * 4.0;
    let limits = MixerLimits {
        speed_min_rad_s: 1000.0,
        speed_max_rad_s: 4000.0,
    };
    let mut mx = Mixer::from_effectiveness(m, limits).unwrap();
    mx.set_failed_rotors(0b1);
    let u_t = 4.0 * 5.76e7 + 6e-5;
    let a = mx.allocate(u_t, &Vector3::new(0.0, 0.0, u_t / 3.0));
    let short = u_t / 3.0 - a.u[2];
    assert!(short > 1e-5 && short < 3e-5, "{short}");
    assert!(
        a.thrust_limited && !a.yaw_limited && !a.roll_pitch_limited,
        "{a:?}"
    );
}
