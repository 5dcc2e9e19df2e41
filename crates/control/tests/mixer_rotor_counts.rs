//! Mixers of other rotor counts than the paper's six: a quadrotor and an
//! octorotor from their geometry or their matrix, and the rank test that
//! refuses airframes that cannot produce thrust, roll, pitch and yaw
//! independently.

use hexadob_control::mixer::{effectiveness, rank_test, MAX_CONDITION_NUMBER};
use hexadob_control::{Mixer, MixerLimits, RotorGeometry};
use nalgebra::{Matrix4, Vector3, Vector4};

fn quad_x() -> RotorGeometry<f64, 4> {
    // PX4's quad-X order: 45+, -135+, -45-, 135-.
    RotorGeometry {
        angle_rad: [45f64, -135.0, -45.0, 135.0].map(f64::to_radians),
        arm_ratio: [1.0; 4],
        spin: [1.0, 1.0, -1.0, -1.0],
    }
}

fn limits() -> MixerLimits<f64> {
    MixerLimits {
        speed_min_rad_s: 1000.0,
        speed_max_rad_s: 4000.0,
    }
}

#[test]
fn a_quadrotor_mixer_has_the_closed_form_pseudo_inverse() {
    // Rows of M are orthogonal with squared norms (4, 2, 2, 4).
    let mx = Mixer::new(&quad_x(), limits()).unwrap();
    let m = *mx.effectiveness();
    let d = Matrix4::from_diagonal(&Vector4::new(0.25, 0.5, 0.5, 0.25));
    assert!((mx.pseudo_inverse() - m.transpose() * d).abs().max() < 1e-14);
    // The same matrix given directly builds the same mixer.
    assert_eq!(Mixer::from_effectiveness(m, limits()).unwrap(), mx);
    // Hover: a quarter of the collective on each rotor.
    let a = mx.allocate(4.0 * 2500.0_f64.powi(2), &Vector3::zeros());
    for w in a.omega_sq {
        assert!((w - 2500.0_f64.powi(2)).abs() < 1e-6, "{a:?}");
    }
    // Roll authority: two rotors each side at sin 45°, one side at ω_max,
    // the other at ω_min: 2·sin 45°·(ω_max² − ω_min²).
    let h = 0.5_f64.sqrt();
    let span = 4000.0_f64.powi(2) - 1000.0_f64.powi(2);
    assert!((mx.authority()[0] - 2.0 * h * span).abs() < 1e-6 * span);
}

#[test]
fn an_octorotor_saturates_and_reports_rotors_beyond_the_eighth_bit() {
    let g = RotorGeometry::<f64, 8> {
        angle_rad: core::array::from_fn(|i| (22.5 + 45.0 * i as f64).to_radians()),
        arm_ratio: [1.0; 8],
        spin: core::array::from_fn(|i| if i % 2 == 0 { 1.0 } else { -1.0 }),
    };
    let mx = Mixer::new(&g, limits()).unwrap();
    // Far beyond the top: every rotor's demand is out of range, bits 0..8.
    let a = mx.allocate(1.0e9, &Vector3::zeros());
    assert_eq!(a.saturated_rotors, 0xff);
    assert!(a.thrust_limited);
    assert!((a.u_t - 8.0 * 4000.0_f64.powi(2)).abs() < 1.0);
    let t = rank_test(mx.effectiveness());
    assert_eq!(t.rank, 4);
    assert!((t.condition_number - 1.0).abs() < 1e-9, "{t:?}");
}

#[test]
fn the_rank_test_counts_the_independent_axes() {
    let t = rank_test(&effectiveness(&RotorGeometry::<f64>::hexarotor_eq9()));
    assert_eq!(t.rank, 4);
    assert!((t.condition_number - 1.0).abs() < 1e-12, "{t:?}");
    // A quad whose rotors all spin one way has no yaw: rank 3.
    let mut g = quad_x();
    g.spin = [1.0; 4];
    let t = rank_test(&effectiveness(&g));
    assert_eq!(t.rank, 3, "{t:?}");
    assert!(!t.is_full());
    let e = Mixer::new(&g, limits()).unwrap_err();
    assert_eq!(e.field, "mixer.geometry");
    // Rows nearly parallel: full rank but beyond MAX_CONDITION_NUMBER.
    let mut m = effectiveness(&quad_x());
    let roll = m.row(1).into_owned();
    m.set_row(2, &(roll + m.row(2) * 1e-5));
    let t = rank_test(&m);
    assert_eq!(t.rank, 4, "{t:?}");
    assert!(t.condition_number > MAX_CONDITION_NUMBER, "{t:?}");
    let e = Mixer::from_effectiveness(m, limits()).unwrap_err();
    assert!(e.reason.contains("condition number"), "{e}");
    // Not finite: named by its entry.
    let mut m = effectiveness(&quad_x());
    m[(3, 2)] = f64::NAN;
    let e = Mixer::from_effectiveness(m, limits()).unwrap_err();
    assert_eq!((e.field, e.index), ("mixer.effectiveness", Some(11)));
}
