//! The three allocation methods: unsaturated requests give the
//! pseudo-inverse solution; saturated cases worked by hand (sequential
//! desaturation); the weighted least squares against the optimum over all
//! active sets found by enumeration (N = 4 and 6); failed rotors honoured.

use hexadob_control::allocation::{unconstrained_demand, AllocationMethod, WlsSettings};
use hexadob_control::mixer::{Allocation, Mixer, MixerLimits, RotorGeometry};
use hexadob_control::reallocation::ReachableAxes;
use hexadob_control::wls;
use nalgebra::{Vector3, Vector4};

const LIMITS: MixerLimits<f64> = MixerLimits {
    speed_min_rad_s: 1000.0,
    speed_max_rad_s: 4000.0,
};
const LO: f64 = 1e6;
const HI: f64 = 1.6e7;

fn eq9() -> Mixer<f64, 6> {
    Mixer::new(&RotorGeometry::hexarotor_eq9(), LIMITS).unwrap()
}

/// PX4's hexa-X: 90° CW, −90° CCW, −30° CW, 150° CCW, 30° CCW, −150° CW.
fn hexa_x() -> Mixer<f64, 6> {
    Mixer::new(
        &RotorGeometry::<f64, 6> {
            angle_rad: [90f64, -90.0, -30.0, 150.0, 30.0, -150.0].map(f64::to_radians),
            arm_ratio: [1.0; 6],
            spin: [-1.0, 1.0, -1.0, 1.0, 1.0, -1.0],
        },
        LIMITS,
    )
    .unwrap()
}

/// A quad-X: 45° CCW, −135° CCW, −45° CW, 135° CW (PX4's order).
fn quad_x() -> Mixer<f64, 4> {
    Mixer::new(
        &RotorGeometry::<f64, 4> {
            angle_rad: [45f64, -135.0, -45.0, 135.0].map(f64::to_radians),
            arm_ratio: [1.0; 4],
            spin: [1.0, 1.0, -1.0, -1.0],
        },
        LIMITS,
    )
    .unwrap()
}

fn with<const N: usize>(mut m: Mixer<f64, N>, method: AllocationMethod<f64>) -> Mixer<f64, N> {
    m.set_allocation(method).unwrap();
    m
}

fn methods() -> [AllocationMethod<f64>; 3] {
    [
        AllocationMethod::PseudoInverse,
        AllocationMethod::SequentialDesaturation,
        AllocationMethod::WeightedLeastSquares(WlsSettings::default()),
    ]
}

fn assert_close<const N: usize>(a: &[f64; N], b: &[f64; N], tol: f64) {
    for i in 0..N {
        assert!((a[i] - b[i]).abs() <= tol, "rotor {i}: {a:?} vs {b:?}");
    }
}

fn no_flags<const N: usize>(a: &Allocation<f64, N>) -> bool {
    a.saturated_rotors == 0 && !a.thrust_limited && !a.yaw_limited && !a.roll_pitch_limited
}

#[test]
fn unsaturated_requests_give_the_pseudo_inverse_solution_with_every_method() {
    let requests = [
        (4.8e7, Vector3::new(0.0, 0.0, 0.0)),
        (4.8e7, Vector3::new(3e6, -2e6, 1e6)),
        (3.0e7, Vector3::new(-1e6, 4e6, -5e6)),
    ];
    for method in methods() {
        for (u_t, u) in requests {
            let mx = with(eq9(), method);
            let plain = mx.unconstrained(u_t, &u);
            let a = mx.allocate(u_t, &u);
            assert_close(&a.omega_sq, &plain, 1e-6 * HI);
            assert!(no_flags(&a), "{method:?} {a:?}");
            let mq = with(quad_x(), method);
            let plain = mq.unconstrained(u_t / 1.5, &u);
            let a = mq.allocate(u_t / 1.5, &u);
            assert_close(&a.omega_sq, &plain, 1e-6 * HI);
            assert!(no_flags(&a), "{method:?} {a:?}");
        }
    }
}

#[test]
fn the_default_method_is_the_pseudo_inverse_bit_for_bit() {
    let mx = eq9();
    assert_eq!(*mx.allocation(), AllocationMethod::PseudoInverse);
    for (u_t, u) in [
        (8.4e7, Vector3::new(1.2e7, 0.0, 0.0)),
        (1.2e7, Vector3::new(1.2e7, -3e6, 2e7)),
    ] {
        assert_eq!(mx.allocate(u_t, &u), mx.allocate_pseudo_inverse(u_t, &u));
    }
}

#[test]
fn sequential_desaturation_at_high_thrust_lowers_the_collective_by_hand() {
    // Eq. 9: M⁺ = Mᵀ·diag(1/6, 1/3, 1/3, 1/6) (orthogonal rows of squared
    // norms 6, 3, 3, 6); the roll column is (−1/6, −1/3, −1/6, 1/6, 1/3, 1/6).
    // u_T = 8.4e7 (1.4e7 each) and u_φ = 1.2e7: rotor 5 asks 1.8e7 > 1.6e7.
    // The thrust pass (lowering only) gains (1.6e7 − 1.8e7)/(1/6) = −1.2e7:
    // every rotor −2e6. Nothing is left outside; roll is kept in full.
    let mx = with(eq9(), AllocationMethod::SequentialDesaturation);
    let a = mx.allocate(8.4e7, &Vector3::new(1.2e7, 0.0, 0.0));
    assert_close(&a.omega_sq, &[1.0e7, 8e6, 1.0e7, 1.4e7, 1.6e7, 1.4e7], 1e-6);
    assert!((a.u_t - 7.2e7).abs() < 1e-6 && (a.u[0] - 1.2e7).abs() < 1e-6);
    assert!(a.thrust_limited && !a.roll_pitch_limited && !a.yaw_limited);
    assert_eq!(a.saturated_rotors, 0b1_0000);
}

#[test]
fn sequential_desaturation_at_low_thrust_cuts_roll_where_the_pseudo_inverse_raises_thrust() {
    // u_T = 1.2e7 (2e6 each), u_φ = 1.2e7: rotor 2 asks −2e6 and rotors 1,
    // 3 ask 0, below ω_min² = 1e6. Raising the collective is not allowed, so
    // the roll pass gains min((1e6 + 2e6)/(−1/3), (1e6 − 0)/(−1/6)) = −9e6:
    // roll 3e6 delivered, thrust kept at 1.2e7, rotor 2 exactly at ω_min².
    let sd = with(eq9(), AllocationMethod::SequentialDesaturation);
    let u = Vector3::new(1.2e7, 0.0, 0.0);
    let a = sd.allocate(1.2e7, &u);
    assert_close(&a.omega_sq, &[1.5e6, 1e6, 1.5e6, 2.5e6, 3e6, 2.5e6], 1e-6);
    assert!((a.u[0] - 3e6).abs() < 1e-6 && (a.u_t - 1.2e7).abs() < 1e-6);
    assert!(a.roll_pitch_limited && !a.thrust_limited && !a.yaw_limited);
    assert_eq!(a.saturated_rotors, 0b111);
    // The pseudo-inverse mixer keeps the roll and raises the collective to
    // the least c with 1e6 ≤ c/6 − 4e6 (rotor 2): c = 3e7.
    let pi = eq9().allocate(1.2e7, &u);
    assert!((pi.u[0] - 1.2e7).abs() < 1e-6 && (pi.u_t - 3e7).abs() < 1e-6);
    assert!(pi.thrust_limited && !pi.roll_pitch_limited);
}

#[test]
fn sequential_desaturation_gives_yaw_way_with_the_margin_then_cuts_thrust() {
    // Hover near the top: 1.5e7 each (u_T = 9e7) and u_ψ = 6e6: the yaw
    // column is (1, −1, 1, −1, 1, −1)/6, so rotors 1, 3, 5 ask 1.6e7 (at the
    // limit) and 2, 4, 6 ask 1.4e7. Within the widened band nothing moves; the
    // last thrust pass finds nothing above 1.6e7 either: exact.
    let sd = with(eq9(), AllocationMethod::SequentialDesaturation);
    let a = sd.allocate(9e7, &Vector3::new(0.0, 0.0, 6e6));
    assert_close(
        &a.omega_sq,
        &[1.6e7, 1.4e7, 1.6e7, 1.4e7, 1.6e7, 1.4e7],
        1e-6,
    );
    assert!(no_flags(&a));
    // u_ψ = 1.2e7: rotors 1, 3, 5 ask 1.7e7, inside the widened limit 1.6e7
    // + 0.15·1.5e7 = 1.825e7, so yaw is kept; the thrust pass then lowers
    // the collective by (1.6e7 − 1.7e7)·6 = −6e6 (1e6 per rotor).
    let a = sd.allocate(9e7, &Vector3::new(0.0, 0.0, 1.2e7));
    assert_close(
        &a.omega_sq,
        &[1.6e7, 1.2e7, 1.6e7, 1.2e7, 1.6e7, 1.2e7],
        1e-6,
    );
    assert!((a.u[2] - 1.2e7).abs() < 1e-6 && (a.u_t - 8.4e7).abs() < 1e-6);
    assert!(a.thrust_limited && !a.yaw_limited);
}

/// The optimum of the WLS problem by enumeration of every active set (each
/// rotor free, at its lower or at its upper limit): for each, the stationary
/// point of the cost with the held rotors fixed; the best one within the
/// limits is the global optimum of this strictly convex problem.
fn enumerated_optimum<const N: usize>(
    m: &[[f64; N]; 4],
    wv: &[f64; 4],
    v: &[f64; 4],
    pref: &[f64; N],
    reg: f64,
    lo: f64,
) -> ([f64; N], f64) {
    let h = |i: usize, j: usize| {
        (0..4)
            .map(|a| wv[a] * wv[a] * m[a][i] * m[a][j])
            .sum::<f64>()
            + if i == j { reg } else { 0.0 }
    };
    let c = |i: usize| (0..4).map(|a| wv[a] * wv[a] * m[a][i] * v[a]).sum::<f64>() + reg * pref[i];
    let cost = |x: &[f64; N]| {
        let mut j = 0.0;
        for a in 0..4 {
            let r: f64 = (0..N).map(|i| m[a][i] * x[i]).sum::<f64>() - v[a];
            j += wv[a] * wv[a] * r * r;
        }
        j + reg * (0..N).map(|i| (x[i] - pref[i]).powi(2)).sum::<f64>()
    };
    let mut best = ([0.0; N], f64::INFINITY);
    for code in 0..3usize.pow(N as u32) {
        let mut hold = [0u8; N];
        let mut k = code;
        for h in hold.iter_mut() {
            *h = (k % 3) as u8;
            k /= 3;
        }
        let mut x = [0.0; N];
        let free: Vec<usize> = (0..N).filter(|&i| hold[i] == 0).collect();
        for i in 0..N {
            x[i] = match hold[i] {
                1 => lo,
                2 => 1.0,
                _ => 0.0,
            };
        }
        if !free.is_empty() {
            let hf: Vec<Vec<f64>> = free
                .iter()
                .map(|&i| free.iter().map(|&j| h(i, j)).collect())
                .collect();
            let rhs: Vec<f64> = free
                .iter()
                .map(|&i| {
                    c(i) - (0..N)
                        .filter(|j| hold[*j] != 0)
                        .map(|j| h(i, j) * x[j])
                        .sum::<f64>()
                })
                .collect();
            let sol = gauss(hf, rhs);
            for (a, &i) in free.iter().enumerate() {
                x[i] = sol[a];
            }
        }
        if x.iter().all(|&xi| xi >= lo - 1e-12 && xi <= 1.0 + 1e-12) {
            let j = cost(&x);
            if j < best.1 {
                best = (x, j);
            }
        }
    }
    best
}

/// Gaussian elimination with partial pivoting (the test's own solver).
fn gauss(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        a.swap(k, p);
        b.swap(k, p);
        let bk = b[k];
        let (top, rest) = a.split_at_mut(k + 1);
        let pivot = &top[k];
        for (row, bi) in rest.iter_mut().zip(b[(k + 1)..].iter_mut()) {
            let f = row[k] / pivot[k];
            for (x, p) in row[k..].iter_mut().zip(&pivot[k..]) {
                *x -= f * p;
            }
            *bi -= f * bk;
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = ((i + 1)..n).map(|j| a[i][j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    x
}

fn check_wls_against_enumeration<const N: usize>(mixer: Mixer<f64, N>, settings: WlsSettings<f64>) {
    let mx = with(mixer, AllocationMethod::WeightedLeastSquares(settings));
    let mut m = [[0.0; N]; 4];
    for (a, row) in m.iter_mut().enumerate() {
        for (i, x) in row.iter_mut().enumerate() {
            *x = mx.effectiveness()[(a, i)];
        }
    }
    let wv: [f64; 4] = settings.axis_weights.into();
    let reg = settings.gamma * settings.rotor_weight.powi(2);
    let requests = [
        (4.0 * N as f64 * 1e6 / 1.0, Vector3::new(2e7, 0.0, 0.0)),
        (1.2e7 * N as f64 / 6.0, Vector3::new(1.2e7, -5e6, 0.0)),
        (15e6 * N as f64, Vector3::new(3e6, 3e6, 2e7)),
        (8e6 * N as f64, Vector3::new(-4e6, 9e6, -3e7)),
        (1e6 * N as f64, Vector3::new(0.0, 0.0, 0.0)),
        (1.2e8, Vector3::new(5e7, 5e7, 5e7)),
    ];
    let mut saturated = 0;
    for (u_t, u) in requests {
        let pref = unconstrained_demand(&mx, u_t, &u).map(|x| x / HI);
        let v = [u_t, u[0], u[1], u[2]].map(|x| x / HI);
        let (x_best, j_best) = enumerated_optimum(&m, &wv, &v, &pref, reg, LO / HI);
        let a = mx.allocate(u_t, &u);
        let x = a.omega_sq.map(|w| w / HI);
        let sol = wls::solve(
            &m,
            &wv,
            &v,
            &pref,
            settings.rotor_weight,
            settings.gamma,
            LO / HI,
            0xffff,
            100,
        );
        assert_close(&x, &x_best, 1e-6);
        assert!(
            sol.converged && sol.iterations <= 2 * N as u16 + 2,
            "{sol:?}"
        );
        assert!(j_best.is_finite());
        if a.saturated_rotors != 0 {
            saturated += 1;
        }
    }
    assert!(
        saturated >= 4,
        "the cases must mostly saturate: {saturated}"
    );
}

#[test]
fn weighted_least_squares_finds_the_optimum_over_all_active_sets() {
    check_wls_against_enumeration(quad_x(), WlsSettings::default());
    check_wls_against_enumeration(eq9(), WlsSettings::default());
    check_wls_against_enumeration(hexa_x(), WlsSettings::default());
    let equal = WlsSettings {
        axis_weights: Vector4::new(1.0, 1.0, 1.0, 1.0),
        gamma: 1e-3,
        ..WlsSettings::default()
    };
    check_wls_against_enumeration(hexa_x(), equal);
}

#[test]
fn weighted_least_squares_trades_the_axes_by_their_weights() {
    // Eq. 9 at the top with a yaw request beyond the rotors: with yaw weighed
    // 0.1 the roll is kept and yaw gives way; weighed 100, yaw is kept
    // better, roll worse.
    let u = Vector3::new(1.2e7, 0.0, 3e7);
    let low = with(
        eq9(),
        AllocationMethod::WeightedLeastSquares(WlsSettings::default()),
    );
    let high = with(
        eq9(),
        AllocationMethod::WeightedLeastSquares(WlsSettings {
            axis_weights: Vector4::new(1.0, 10.0, 10.0, 100.0),
            ..WlsSettings::default()
        }),
    );
    let (a, b) = (low.allocate(8.4e7, &u), high.allocate(8.4e7, &u));
    assert!((a.u[0] - u[0]).abs() < (b.u[0] - u[0]).abs(), "{a:?} {b:?}");
    assert!((a.u[2] - u[2]).abs() > (b.u[2] - u[2]).abs(), "{a:?} {b:?}");
    assert!(a.yaw_limited && b.roll_pitch_limited);
}

#[test]
fn the_iteration_bound_returns_a_point_within_the_limits() {
    let mx = with(
        eq9(),
        AllocationMethod::WeightedLeastSquares(WlsSettings {
            max_iterations: 1,
            ..WlsSettings::default()
        }),
    );
    let a = mx.allocate(2e8, &Vector3::new(1e8, -1e8, 1e8));
    assert!(a.omega_sq.iter().all(|w| (LO..=HI).contains(w)), "{a:?}");
}

#[test]
fn wls_settings_out_of_range_are_refused_naming_the_field() {
    let mut mx = eq9();
    let cases = [
        (
            WlsSettings {
                gamma: 0.0,
                ..WlsSettings::default()
            },
            "allocation.wls.gamma",
        ),
        (
            WlsSettings {
                max_iterations: 0,
                ..WlsSettings::default()
            },
            "allocation.wls.max_iterations",
        ),
        (
            WlsSettings {
                axis_weights: Vector4::zeros(),
                ..WlsSettings::default()
            },
            "allocation.wls.axis_weights",
        ),
        (
            WlsSettings {
                axis_weights: Vector4::new(1.0, f64::NAN, 1.0, 1.0),
                ..WlsSettings::default()
            },
            "allocation.wls.axis_weights",
        ),
        (
            WlsSettings {
                rotor_weight: -1.0,
                ..WlsSettings::default()
            },
            "allocation.wls.rotor_weight",
        ),
    ];
    for (s, field) in cases {
        let e = mx
            .set_allocation(AllocationMethod::WeightedLeastSquares(s))
            .unwrap_err();
        assert_eq!(e.field, field);
    }
    assert_eq!(*mx.allocation(), AllocationMethod::PseudoInverse);
}

#[test]
fn failed_rotors_are_honoured_by_every_method() {
    for method in methods() {
        // Hexa-X rotor 1 out at hover: rotor 1 commanded 0, the rest within
        // the limits, the thrust delivered within 1 % of the request.
        let mut mx = with(hexa_x(), method);
        assert_eq!(mx.set_failed_rotors(0b1), ReachableAxes::All);
        let a = mx.allocate(5.4e7, &Vector3::zeros());
        assert_eq!(a.omega_sq[0], 0.0, "{method:?}");
        assert!(
            a.omega_sq[1..].iter().all(|w| (LO..=HI).contains(w)),
            "{method:?} {a:?}"
        );
        assert!((a.u_t - 5.4e7).abs() < 0.01 * 5.4e7, "{method:?} {a:?}");
        assert!(
            a.u[0].abs() < 1e-3 * HI && a.u[1].abs() < 1e-3 * HI,
            "{method:?} {a:?}"
        );
        // A small torque request on the five left: roll and pitch delivered
        // exactly, yaw capped by rotor 2's lower limit; the weighted least
        // squares trades a little roll for yaw, by its weights (100 : 0.01).
        let u = Vector3::new(1e6, -1e6, 0.0);
        let a = mx.allocate(6e7, &u);
        let rp = (a.u[0] - u[0]).abs().max((a.u[1] - u[1]).abs());
        let yaw = (a.u[2] - u[2]).abs();
        assert!(yaw > 1e6 && a.yaw_limited, "{method:?} {a:?}");
        match method {
            AllocationMethod::WeightedLeastSquares(_) => assert!(rp < 1e-3 * yaw, "{a:?}"),
            _ => assert!(rp < 1e-3, "{method:?} {a:?}"),
        }
        // PX4 #28589: the pair 1, 2 stopped drops yaw; a yaw request is flagged
        // and moves nothing; roll and pitch are still delivered.
        assert_eq!(mx.set_failed_rotors(0b11), ReachableAxes::NoYaw);
        let u = Vector3::new(2e6, 1e6, 3e6);
        let a = mx.allocate(5e7, &u);
        assert_eq!((a.omega_sq[0], a.omega_sq[1]), (0.0, 0.0), "{method:?}");
        assert!(
            a.omega_sq[2..].iter().all(|w| (LO..=HI).contains(w)),
            "{method:?}"
        );
        assert!(a.yaw_limited, "{method:?} {a:?}");
        assert!(
            (a.u[0] - u[0]).abs() < 1e-3 && (a.u[1] - u[1]).abs() < 1e-3,
            "{method:?} {a:?}"
        );
        assert!((a.u_t - 5e7).abs() < 1e-3, "{method:?} {a:?}");
    }
}

#[test]
fn the_controller_settings_carry_the_method_and_refuse_bad_wls_settings() {
    use hexadob_control::{AttitudeController, ControllerSettings};
    let mut s = ControllerSettings::hexarotor_default(
        Vector3::new(2.2e-6, 2.2e-6, 6e-9),
        nalgebra::SMatrix::<f64, 3, 9>::zeros(),
    );
    s.mixer = Some((RotorGeometry::hexarotor_eq9(), LIMITS));
    assert_eq!(s.allocation, AllocationMethod::PseudoInverse);
    s.allocation = AllocationMethod::SequentialDesaturation;
    let c = AttitudeController::new(s).unwrap();
    assert_eq!(
        *c.mixer().unwrap().allocation(),
        AllocationMethod::SequentialDesaturation
    );
    s.allocation = AllocationMethod::WeightedLeastSquares(WlsSettings {
        gamma: f64::NAN,
        ..WlsSettings::default()
    });
    assert_eq!(s.validate().unwrap_err().field, "allocation.wls.gamma");
}
