//! Properties of every allocation method, f32 and f64, intact or with failed
//! rotors: the rotor speeds stay finite and within the limits, failed rotors
//! are commanded 0, what is reported delivered is M·ω², and an axis whose
//! delivered value differs from the request is flagged.

use hexadob_control::allocation::{AllocationMethod, WlsSettings};
use hexadob_control::mixer::{Mixer, MixerLimits, RotorGeometry};
use hexadob_control::Real;
use nalgebra::{Vector3, Vector4};
use proptest::prelude::*;

fn geometry<T: Real, const N: usize>(spins: [f64; N]) -> RotorGeometry<T, N> {
    let mut angle_rad = [T::zero(); N];
    for (i, a) in angle_rad.iter_mut().enumerate() {
        *a = T::lit((30.0 + 360.0 * i as f64 / N as f64).to_radians());
    }
    RotorGeometry {
        angle_rad,
        arm_ratio: [T::one(); N],
        spin: spins.map(T::lit),
    }
}

fn method<T: Real>(
    k: usize,
    weights: [f64; 4],
    gamma: f64,
    iterations: u16,
) -> AllocationMethod<T> {
    match k {
        0 => AllocationMethod::PseudoInverse,
        1 => AllocationMethod::SequentialDesaturation,
        _ => AllocationMethod::WeightedLeastSquares(WlsSettings {
            axis_weights: Vector4::from(weights.map(T::lit)),
            rotor_weight: T::one(),
            gamma: T::lit(gamma),
            max_iterations: iterations,
        }),
    }
}

#[allow(clippy::too_many_arguments)]
fn check<T: Real, const N: usize>(
    spins: [f64; N],
    k: usize,
    weights: [f64; 4],
    gamma: f64,
    iterations: u16,
    failed: u16,
    u_t: f64,
    u: [f64; 3],
) -> Result<(), TestCaseError> {
    let limits = MixerLimits {
        speed_min_rad_s: T::lit(1000.0),
        speed_max_rad_s: T::lit(4000.0),
    };
    let mut mx = Mixer::new(&geometry::<T, N>(spins), limits).unwrap();
    mx.set_allocation(method(k, weights, gamma, iterations))
        .unwrap();
    mx.set_failed_rotors(failed);
    let request = Vector3::from(u.map(T::lit));
    let a = mx.allocate(T::lit(u_t), &request);
    let (lo, hi) = (T::lit(1e6), T::lit(1.6e7));
    for i in 0..N {
        let w = a.omega_sq[i];
        prop_assert!(w.is_finite());
        if failed & (1 << i) != 0 {
            prop_assert!(w == T::zero(), "failed rotor {} at {:?}", i, w);
        } else {
            prop_assert!(w >= lo && w <= hi, "rotor {} at {:?}", i, w);
        }
    }
    let (ut2, u2) = mx.forward(&a.omega_sq);
    prop_assert!(ut2 == a.u_t && u2 == a.u);
    prop_assert!(a.u_t.is_finite() && a.u.iter().all(|x| x.is_finite()));
    // The flags tell the truth: an unflagged axis was delivered as requested
    // (to rounding: 1e-3 of the rotor range in f32, 1e-9 in f64).
    if !(request.iter().all(|x| x.is_finite()) && T::lit(u_t).is_finite()) {
        return Ok(());
    }
    let tol = T::lit(1e-9f64.max(T::default_epsilon().to_f64() * 1e4)) * hi * T::lit(N as f64);
    if !a.roll_pitch_limited {
        prop_assert!((a.u[0] - request[0]).abs() <= tol && (a.u[1] - request[1]).abs() <= tol);
    }
    if !a.yaw_limited {
        prop_assert!((a.u[2] - request[2]).abs() <= tol);
    }
    Ok(())
}

fn weights() -> impl Strategy<Value = [f64; 4]> {
    prop::array::uniform4(0.01..100.0f64)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn hexa_within_limits_f64(
        k in 0..3usize, w in weights(), gamma in 1e-9..1.0f64, it in 1..40u16,
        failed in 0..64u16, u_t in -1e9..1e9f64,
        u in prop::array::uniform3(-1e8..1e8f64),
    ) {
        check::<f64, 6>([1.0, -1.0, 1.0, -1.0, 1.0, -1.0], k, w, gamma, it, failed, u_t, u)?;
    }

    #[test]
    fn hexa_within_limits_f32(
        k in 0..3usize, w in weights(), gamma in 1e-9..1.0f64, it in 1..40u16,
        failed in 0..64u16, u_t in -1e9..1e9f64,
        u in prop::array::uniform3(-1e8..1e8f64),
    ) {
        check::<f32, 6>([1.0, -1.0, 1.0, -1.0, 1.0, -1.0], k, w, gamma, it, failed, u_t, u)?;
    }

    #[test]
    fn quad_and_octo_within_limits(
        k in 0..3usize, w in weights(), gamma in 1e-9..1.0f64, it in 1..40u16,
        failed in 0..256u16, u_t in 0.0..2e8f64,
        u in prop::array::uniform3(-5e7..5e7f64),
    ) {
        check::<f64, 4>([1.0, -1.0, 1.0, -1.0], k, w, gamma, it, failed & 0xf, u_t, u)?;
        check::<f32, 8>([1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0], k, w, gamma, it, failed, u_t, u)?;
    }

    #[test]
    fn non_finite_requests_stay_finite(
        k in 0..3usize, failed in 0..64u16, pick in 0..4usize,
    ) {
        let mut u = [1e6, -2e6, 3e6];
        let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300][pick];
        u[pick % 3] = bad;
        check::<f64, 6>([1.0, -1.0, 1.0, -1.0, 1.0, -1.0], k, [1.0, 10.0, 10.0, 0.1], 1e-6, 100, failed, 4e7, u)?;
        check::<f64, 6>([1.0, -1.0, 1.0, -1.0, 1.0, -1.0], k, [1.0, 10.0, 10.0, 0.1], 1e-6, 100, failed, bad, [0.0; 3])?;
    }
}
