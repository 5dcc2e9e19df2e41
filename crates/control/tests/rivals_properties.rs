//! Property tests of the rival controllers behind the common interface:
//! random samples, references, step sizes and delivered inputs, with NaN and
//! infinities mixed in. The outputs stay finite, nothing panics, the
//! invalid-input and invalid-dt flags rise exactly when they should, and a
//! rejected sample changes nothing: a twin that never saw the bad samples
//! gives the same outputs, bit for bit.

use hexadob_control::rivals::{
    AdrcController, AdrcSettings, IndiController, IndiSettings, Px4Controller, Px4Settings,
};
use hexadob_control::{
    Attitude, AttitudeController, ControllerSettings, Delivered, FlightController, MixerLimits,
    PidGains, Real, Reference, RotorGeometry, SensorData,
};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use proptest::prelude::*;

const H: f64 = 1.0 / 400.0;

fn limits<T: Real>() -> MixerLimits<T> {
    MixerLimits {
        speed_min_rad_s: T::lit(1000.0),
        speed_max_rad_s: T::lit(4000.0),
    }
}

fn v<T: Real>() -> Vector3<T> {
    Vector3::new(2.2e-6, 2.2e-6, 1.0e-6).map(T::lit)
}

fn rivals<T: Real>() -> Vec<Box<dyn FlightController<T>>> {
    let g = RotorGeometry::hexarotor_eq9();
    let mut px4 = Px4Settings::px4_defaults(&g, T::lit(4000.0)).unwrap();
    px4.sample_period_s = T::lit(H);
    let indi = IndiSettings::for_airframe(
        v::<T>(),
        g,
        &limits(),
        Vector3::repeat(T::lit(8.0)),
        T::one(),
        T::lit(H),
    )
    .unwrap();
    let adrc = AdrcSettings::for_airframe(
        v::<T>(),
        &g,
        &limits(),
        Vector3::repeat(T::lit(8.0)),
        Vector3::repeat(T::lit(40.0)),
        T::lit(H),
    )
    .unwrap();
    vec![
        Box::new(Px4Controller::new(px4).unwrap()),
        Box::new(IndiController::new(indi).unwrap()),
        Box::new(AdrcController::new(adrc).unwrap()),
    ]
}

fn lqr<T: Real>() -> AttitudeController<T> {
    let k = PidGains::pole_placement(&v::<T>(), &Vector3::repeat(T::lit(4.0)))
        .unwrap()
        .to_gain_matrix();
    let mut s = ControllerSettings::hexarotor_default(v::<T>(), k);
    s.mixer = Some((RotorGeometry::hexarotor_eq9(), limits()));
    AttitudeController::new(s).unwrap()
}

/// A number that is usually ordinary and sometimes NaN or infinite.
fn num(range: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        12 => -range..range,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
    ]
}

#[derive(Clone, Debug)]
struct Sample {
    attitude: (u8, [f64; 4]),
    omega: [f64; 3],
    rotors: Option<[f64; 6]>,
    reference: (bool, [f64; 3], [f64; 3]),
    dt: f64,
    delivered_scale: f64,
}

fn sample() -> impl Strategy<Value = Sample> {
    (
        (0u8..3, prop::array::uniform4(num(3.5))),
        prop::array::uniform3(num(40.0)),
        prop::option::of(prop::array::uniform6(
            prop_oneof![8 => 0.0..4500.0, 1 => num(30000.0)],
        )),
        (
            any::<bool>(),
            prop::array::uniform3(num(3.5)),
            prop::array::uniform3(num(2.0)),
        ),
        prop_oneof![10 => Just(H), 1 => Just(0.0), 1 => Just(-H), 1 => Just(f64::NAN)],
        prop_oneof![3 => Just(1.0), 1 => 0.0..1.0, 1 => Just(f64::NAN)],
    )
        .prop_map(
            |(attitude, omega, rotors, reference, dt, delivered_scale)| Sample {
                attitude,
                omega,
                rotors,
                reference,
                dt,
                delivered_scale,
            },
        )
}

impl Sample {
    fn sensors<T: Real>(&self) -> SensorData<T> {
        let a = self.attitude.1;
        let attitude = match self.attitude.0 {
            0 => Attitude::Euler {
                eta_rad: Vector3::new(a[0], a[1], a[2]).map(T::lit),
            },
            1 => {
                // A unit quaternion unless a component is not finite.
                let q = Quaternion::new(a[0], a[1], a[2], a[3]);
                let n = q.norm();
                let q = if n > 1e-3 {
                    q / n
                } else {
                    Quaternion::identity()
                };
                Attitude::Quaternion {
                    q_ib: UnitQuaternion::new_unchecked(Quaternion::new(
                        T::lit(q.w),
                        T::lit(q.i),
                        T::lit(q.j),
                        T::lit(q.k),
                    )),
                }
            }
            _ => Attitude::Quaternion {
                // Not normalised: rejected unless its norm is within 1 %.
                q_ib: UnitQuaternion::new_unchecked(Quaternion::new(
                    T::lit(a[0]),
                    T::lit(a[1]),
                    T::lit(a[2]),
                    T::lit(a[3]),
                )),
            },
        };
        SensorData {
            attitude,
            omega_b_rad_s: Vector3::from(self.omega).map(T::lit),
            rotor_speed_rad_s: self.rotors.map(|w| w.map(T::lit)),
        }
    }

    fn reference<T: Real>(&self) -> Reference<T> {
        let (setpoint, r, r_dot) = self.reference;
        let r = Vector3::from(r).map(T::lit);
        if setpoint {
            Reference::hold(r, T::lit(3.75e7))
        } else {
            Reference::Trajectory {
                r_rad: r,
                r_dot_rad_s: Vector3::from(r_dot).map(T::lit),
                u_t: T::lit(3.75e7),
            }
        }
    }

    /// Whether the rivals must accept this sample: everything finite, within
    /// the default envelope (2000 °/s, rotors in [0, 20000] rad/s, quaternion
    /// norm within 1 %).
    fn acceptable<T: Real>(&self) -> bool {
        let s = self.sensors::<T>();
        let finite_rates = s
            .omega_b_rad_s
            .iter()
            .all(|w| w.is_finite() && w.abs() <= T::lit(2000f64.to_radians()));
        let rotors = s.rotor_speed_rad_s.is_none_or(|w| {
            w.iter()
                .all(|x| x.is_finite() && *x >= T::zero() && *x <= T::lit(20000.0))
        });
        let attitude = match s.attitude {
            Attitude::Euler { eta_rad } => eta_rad.iter().all(|x| x.is_finite()),
            Attitude::Quaternion { q_ib } => {
                let n2 = q_ib.into_inner().norm_squared();
                n2 >= T::lit(0.99 * 0.99) && n2 <= T::lit(1.01 * 1.01)
            }
            Attitude::Resolved(e) => e.is_finite(),
        };
        let reference = {
            let (_, r, r_dot) = self.reference;
            r.iter().all(|x| T::lit(*x).is_finite())
                && (self.reference.0 || r_dot.iter().all(|x| T::lit(*x).is_finite()))
        };
        finite_rates && rotors && attitude && reference
    }
}

fn check<T: Real>(samples: &[Sample]) -> Result<(), TestCaseError> {
    for (mut c, mut twin) in rivals::<T>().into_iter().zip(rivals::<T>()) {
        for s in samples {
            let out = c.step(&s.sensors(), &s.reference(), T::lit(s.dt));
            prop_assert!(
                out.u.iter().all(|x| x.is_finite()),
                "{}: {:?}",
                c.name(),
                out
            );
            prop_assert!(out.u_t.is_finite());
            let input_ok = s.acceptable::<T>();
            let dt_ok = s.dt > 0.0;
            prop_assert_eq!(out.flags.invalid_input, !input_ok, "{}: {:?}", c.name(), s);
            prop_assert_eq!(out.flags.invalid_dt, !dt_ok, "{}: {:?}", c.name(), s);
            // The allocator reports what it delivered for an accepted step
            // (for a held output it would report the same as before).
            if input_ok && dt_ok {
                let delivered = Delivered {
                    u: out.u * T::lit(s.delivered_scale),
                };
                c.delivered(&delivered);
                let t = twin.step(&s.sensors(), &s.reference(), T::lit(s.dt));
                prop_assert_eq!(t.u, out.u, "{} differs from its twin", c.name());
                twin.delivered(&delivered);
            }
        }
    }
    let mut l = lqr::<T>();
    for s in samples {
        let out = FlightController::step(&mut l, &s.sensors(), &s.reference(), T::lit(s.dt));
        prop_assert!(out.u.iter().all(|x| x.is_finite()), "lqr: {:?}", out);
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn outputs_stay_finite_and_flags_tell_the_truth_f64(samples in prop::collection::vec(sample(), 1..40)) {
        check::<f64>(&samples)?;
    }

    #[test]
    fn outputs_stay_finite_and_flags_tell_the_truth_f32(samples in prop::collection::vec(sample(), 1..40)) {
        check::<f32>(&samples)?;
    }
}
