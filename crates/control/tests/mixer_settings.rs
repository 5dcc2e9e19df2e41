//! Mixer settings and closed forms: limits and geometries that are refused
//! name their field, the torque authority matches a brute-force maximum over
//! the rotor-speed box, the idle is every rotor at ω_min, and non-finite or
//! oversized requests are bounded as documented.

use hexadob_control::mixer::effectiveness;
use hexadob_control::{Mixer, MixerLimits, RotorGeometry};
use nalgebra::Vector3;

fn limits(speed_min_rad_s: f64, speed_max_rad_s: f64) -> MixerLimits<f64> {
    MixerLimits {
        speed_min_rad_s,
        speed_max_rad_s,
    }
}

#[test]
fn limits_are_refused_naming_the_field() {
    for (lo, hi, field) in [
        (-1.0, 4000.0, "mixer.speed_min_rad_s"),
        (f64::NAN, 4000.0, "mixer.speed_min_rad_s"),
        (f64::INFINITY, 4000.0, "mixer.speed_min_rad_s"),
        (1000.0, 1000.0, "mixer.speed_max_rad_s"),
        (1000.0, 999.0, "mixer.speed_max_rad_s"),
        (1000.0, f64::INFINITY, "mixer.speed_max_rad_s"),
        (1000.0, f64::NAN, "mixer.speed_max_rad_s"),
    ] {
        let e = limits(lo, hi).validate().unwrap_err();
        assert_eq!(e.field, field, "limits ({lo}, {hi})");
        assert_eq!(e.index, None);
    }
    // The boundary values that are allowed: ω_min = 0, ω_max just above it.
    assert_eq!(limits(0.0, 1e-3).validate(), Ok(()));
    assert_eq!(limits(1000.0, 1000.5).validate(), Ok(()));
}

/// ω_max whose square the scalar type cannot hold as the mixer needs it is
/// refused: a subnormal ω_max² (found by the `controller` fuzz target: in f32,
/// ω_max = 1.03e-22 rad/s gave ω² = 1.1e-44 against ω_max² = 1.06e-44 in f64)
/// and a collective cap 12·ω_max² that overflows; the stated limits are the
/// boundary.
#[test]
fn speeds_the_scalar_type_cannot_square_are_refused() {
    fn check<T: hexadob_control::Real>(ok: &[f64], refused: &[(f64, &str)]) {
        let limits = |hi: f64| MixerLimits {
            speed_min_rad_s: T::zero(),
            speed_max_rad_s: T::lit(hi),
        };
        for &hi in ok {
            assert_eq!(limits(hi).validate(), Ok(()), "ω_max {hi:e}");
            assert!(Mixer::new(&RotorGeometry::hexarotor_eq9(), limits(hi)).is_ok());
        }
        for &(hi, needle) in refused {
            let e = limits(hi).validate().unwrap_err();
            assert_eq!(e.field, "mixer.speed_max_rad_s", "ω_max {hi:e}");
            assert!(e.reason.contains(needle), "ω_max {hi:e}: {}", e.reason);
            let e = Mixer::new(&RotorGeometry::hexarotor_eq9(), limits(hi)).unwrap_err();
            assert_eq!(e.field, "mixer.speed_max_rad_s");
        }
    }
    check::<f32>(
        &[1.09e-19, 1.0, 4000.0, 5.32e18],
        &[
            (1.03e-22, "at least 1.09e-19 rad/s in f32"),
            (1.08e-19, "too small"),
            (5.33e18, "at most 5.32e18 rad/s in f32"),
            (1.5e19, "too large"),
        ],
    );
    check::<f64>(
        &[1.50e-154, 1e-100, 1e100, 3.87e153],
        &[
            (1.49e-154, "1.50e-154 rad/s in f64"),
            (1e-160, "too small"),
            (3.88e153, "3.87e153 rad/s in f64"),
            (1e200, "too large"),
        ],
    );
}

/// A geometry whose torques, at full speed, overflow the scalar type is refused
/// at build, not found as ∞ in a command.
#[test]
fn geometry_whose_authority_overflows_is_refused() {
    let mut g = RotorGeometry::<f64>::hexarotor_eq9();
    g.arm_ratio = [1e6; 6];
    // 12·ω_max² = 1.08e308 is finite; the torques reach 1e6·9e306.
    let limits = MixerLimits {
        speed_min_rad_s: 0.0,
        speed_max_rad_s: 3e153,
    };
    assert_eq!(limits.validate(), Ok(()));
    let e = Mixer::new(&g, limits).unwrap_err();
    assert_eq!((e.field, e.index), ("mixer.geometry", None), "{e}");
    assert!(e.reason.contains("overflows"), "{e}");
    // The same layout with speeds it can hold builds.
    let limits = MixerLimits {
        speed_min_rad_s: 0.0,
        speed_max_rad_s: 3e150,
    };
    assert!(Mixer::new(&g, limits).is_ok());
}

/// One change to the eq. 9 layout.
type Edit = fn(&mut RotorGeometry<f64>);

#[test]
fn geometries_are_refused_naming_the_rotor() {
    let ok = limits(1000.0, 4000.0);
    let cases: [(Edit, &str, usize); 5] = [
        (|g| g.angle_rad[3] = f64::NAN, "mixer.geometry", 3),
        (|g| g.arm_ratio[2] = 0.0, "mixer.geometry", 2),
        (|g| g.arm_ratio[5] = f64::INFINITY, "mixer.geometry", 5),
        (|g| g.arm_ratio[1] = -1.0, "mixer.geometry", 1),
        (|g| g.spin[4] = 0.5, "mixer.geometry.spin", 4),
    ];
    for (edit, field, index) in cases {
        let mut g = RotorGeometry::hexarotor_eq9();
        edit(&mut g);
        let e = Mixer::new(&g, ok).unwrap_err();
        assert_eq!((e.field, e.index), (field, Some(index)), "{e}");
    }
    assert!(Mixer::new(&RotorGeometry::hexarotor_eq9(), ok).is_ok());
}

/// max over the 2⁶ corners of the box [ω_min², ω_max²]⁶ of |(M·ω²)_axis|: a
/// linear function takes its extremes at the corners.
fn brute_force_authority(g: &RotorGeometry<f64>, lo: f64, hi: f64) -> Vector3<f64> {
    let m = effectiveness(g);
    let mut best = Vector3::zeros();
    for corner in 0..64u32 {
        for axis in 0..3 {
            let v: f64 = (0..6)
                .map(|i| m[(axis + 1, i)] * if corner >> i & 1 == 1 { hi } else { lo })
                .sum();
            best[axis] = f64::max(best[axis], v.abs());
        }
    }
    best
}

#[test]
fn authority_is_the_largest_torque_the_rotors_give() {
    let (lo, hi) = (1.0e6, 1.6e7);
    let span = hi - lo;
    // Eq. 9: 2·span in roll, √3·span in pitch, 3·span in yaw.
    let mx = Mixer::new(&RotorGeometry::hexarotor_eq9(), limits(1000.0, 4000.0)).unwrap();
    let expected = Vector3::new(2.0 * span, 3f64.sqrt() * span, 3.0 * span);
    assert!(
        (mx.authority() - expected).norm() <= 1e-9 * span,
        "{}",
        mx.authority()
    );
    // A longer arm on rotor 5 (+y) or rotor 2 (−y) makes roll lopsided: the
    // authority is then the larger of the two directions, 3·hi − 2·lo in both.
    for rotor in [4, 1] {
        let mut g = RotorGeometry::hexarotor_eq9();
        g.arm_ratio[rotor] = 2.0;
        let mx = Mixer::new(&g, limits(1000.0, 4000.0)).unwrap();
        let brute = brute_force_authority(&g, lo, hi);
        assert!(
            (mx.authority() - brute).norm() <= 1e-9 * hi,
            "rotor {rotor}: {} vs {brute}",
            mx.authority()
        );
        assert!((mx.authority()[0] - (3.0 * hi - 2.0 * lo)).abs() <= 1e-9 * hi);
    }
}

#[test]
fn idle_is_every_rotor_at_the_lowest_speed() {
    let mx = Mixer::new(&RotorGeometry::hexarotor_eq9(), limits(1000.0, 4000.0)).unwrap();
    let a = mx.idle();
    assert_eq!(a, mx.allocate(0.0, &Vector3::zeros()));
    for w in a.omega_sq {
        assert!((w - 1.0e6).abs() <= 1e-6, "{w}");
    }
    assert!((a.u_t - 6.0e6).abs() <= 1e-5 && a.u.norm() <= 1e-5);
    assert!(a.thrust_limited);
    assert_eq!(mx.limits(), &limits(1000.0, 4000.0));
}

#[test]
fn non_finite_and_oversized_requests_are_bounded() {
    let mx = Mixer::new(&RotorGeometry::hexarotor_eq9(), limits(1000.0, 4000.0)).unwrap();
    // Non-finite values count as zero: the idle.
    let a = mx.allocate(
        f64::NAN,
        &Vector3::new(f64::INFINITY, f64::NAN, -f64::INFINITY),
    );
    assert_eq!(a, mx.idle());
    // A collective far beyond what the rotors give: every rotor at ω_max.
    let a = mx.allocate(1.0e300, &Vector3::zeros());
    for w in a.omega_sq {
        assert!((w - 1.6e7).abs() <= 1e-6, "{w}");
    }
    assert!(a.thrust_limited && a.saturated_rotors == 0b111_111);
}
