//! Fuzz target `controller`: the flight controller ([`AttitudeController`]) built from
//! arbitrary settings and stepped with an arbitrary stream of measurements, references
//! and step sizes, in f32 or f64 (the first byte chooses).
//!
//! The bytes are read as numbers that are mostly of a sensible magnitude for their
//! setting (so that most settings build) and otherwise absurd: NaN, ±∞, ±0, huge, tiny,
//! subnormal, or any bit pattern. Asserted, the controller's contract:
//!
//! - `new` refuses with a named field and a reason (the same error as `validate`), or
//! - every step's outputs are finite; |u_i| ≤ `max_abs_u`_i; |u_dist_i|, |Δ̂_i| within
//!   `max_abs_u` (and, with the mixer and the compensation on, the rotors' authority);
//!   |x3_i| within the integral limit; with the mixer every ω² in [ω_min², ω_max²], and
//!   without it u_applied = u and no rotor speed;
//! - the flags tell the truth, judged from the documented envelope: `invalid_dt` exactly
//!   when h lies outside [h_min, h_max], `invalid_input` exactly when a rejected sample
//!   holds a non-finite number, `out_of_envelope` exactly when a finite sample lies
//!   outside the envelope, `safe_idle` until a sample is accepted; a nominal step had
//!   valid input; a rejected sample holds the last command;
//! - a rejected sample changes no state: a twin stepped only with the valid samples gives
//!   the same command on each of them, bit for bit.

#![no_main]

use hexadob_control::attitude::EulerAngles;
use hexadob_control::{
    Attitude, AttitudeController, Command, ControllerSettings, Discretization, FeedbackLaw,
    InputEnvelope, Measurement, MixerLimits, ObserverSettings, ObserverStart, PidGains, Real,
    Reference, RotorGeometry,
};
use libfuzzer_sys::arbitrary::Unstructured;
use libfuzzer_sys::fuzz_target;
use nalgebra::{Quaternion, SMatrix, UnitQuaternion, Vector3};

/// Most steps per input.
const MAX_STEPS: usize = 256;

/// Numbers from the fuzzer's bytes.
struct Bytes<'a>(Unstructured<'a>);

impl Bytes<'_> {
    fn byte(&mut self) -> u8 {
        self.0.arbitrary().unwrap_or(0)
    }

    fn flag(&mut self) -> bool {
        self.byte() & 1 == 1
    }

    /// In [0, 1).
    fn unit(&mut self) -> f64 {
        let x: u32 = self.0.arbitrary().unwrap_or(0);
        f64::from(x) / 4_294_967_296.0
    }

    /// Something absurd.
    fn absurd(&mut self) -> f64 {
        const SPECIAL: [f64; 16] = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            1e10,
            -1e10,
            1e30,
            -1e30,
            1e300,
            -1e300,
            f64::MAX,
            1e-300,
            -1e-40,
            5e-324,
            f64::MIN_POSITIVE,
        ];
        match self.byte() % 4 {
            0 => f64::from_bits(self.0.arbitrary().unwrap_or(0)),
            1 => 10f64.powf(80.0 * self.unit() - 40.0) * if self.flag() { -1.0 } else { 1.0 },
            _ => SPECIAL[usize::from(self.byte() % 16)],
        }
    }

    /// Mostly uniform in [lo, hi), one time in 16 absurd.
    fn num(&mut self, lo: f64, hi: f64) -> f64 {
        if self.byte().is_multiple_of(16) {
            self.absurd()
        } else {
            lo + (hi - lo) * self.unit()
        }
    }

    /// Mostly 10^e for e uniform in [lo_exp, hi_exp), one time in 32 absurd.
    fn pos(&mut self, lo_exp: f64, hi_exp: f64) -> f64 {
        if self.byte().is_multiple_of(32) {
            self.absurd()
        } else {
            10f64.powf(lo_exp + (hi_exp - lo_exp) * self.unit())
        }
    }

    fn vec3(&mut self, f: impl Fn(&mut Self) -> f64) -> [f64; 3] {
        [f(self), f(self), f(self)]
    }
}

fn method(m: u8) -> Discretization {
    match m % 3 {
        0 => Discretization::Euler,
        1 => Discretization::RungeKutta4,
        _ => Discretization::AdamsBashforth2,
    }
}

/// Settings from the bytes; also the mixer's speed range (f64) when there is a mixer.
fn settings<T: Real>(b: &mut Bytes) -> (ControllerSettings<T>, Option<(f64, f64)>) {
    let l = T::lit;
    let v3 = |a: [f64; 3]| Vector3::from(a).map(l);
    let v = v3(b.vec3(|b| b.pos(-9.0, -3.0)));
    let law = match b.byte() % 3 {
        0 => {
            let k: Vec<f64> = (0..27)
                .map(|_| {
                    if b.byte().is_multiple_of(8) {
                        b.num(-1e6, 1e6)
                    } else {
                        b.pos(-2.0, 8.0)
                    }
                })
                .collect();
            FeedbackLaw::Lqr(SMatrix::<f64, 3, 9>::from_iterator(k).map(l))
        }
        1 => FeedbackLaw::Pid(PidGains {
            kp: v3(b.vec3(|b| b.pos(-1.0, 8.0))),
            ki: v3(b.vec3(|b| b.pos(-1.0, 8.0))),
            kd: v3(b.vec3(|b| b.pos(-1.0, 8.0))),
        }),
        _ => {
            let bw = v3(b.vec3(|b| b.pos(-1.0, 1.5)));
            FeedbackLaw::Lqr(
                PidGains::pole_placement(&v, &bw)
                    .map(|g| g.to_gain_matrix())
                    .unwrap_or_else(|_| SMatrix::zeros()),
            )
        }
    };
    let rate_hz = b.pos(1.5, 3.5);
    let dt_min_ratio = b.num(0.05, 1.0);
    let dt_max_ratio = b.num(1.0, 8.0);
    let discretization = method(b.byte());
    // g as a fraction of the stability limit at the longest step (> 1 is refused).
    let limit = match discretization {
        Discretization::Euler => 2.0,
        Discretization::RungeKutta4 => 2.78,
        Discretization::AdamsBashforth2 => 1.0,
    };
    let dt_max_s = dt_max_ratio / rate_hz;
    let g = v3(b.vec3(|b| b.pos(-3.0, 0.1) * limit / dt_max_s));
    let mut s = ControllerSettings::hexarotor_default(v, SMatrix::zeros());
    s.law = law;
    s.observer = ObserverSettings {
        g_obs_rad_s: g,
        v_nominal: v,
        discretization,
        enabled: !b.byte().is_multiple_of(4),
    };
    s.observer_start = if b.flag() {
        ObserverStart::Zero
    } else {
        ObserverStart::Bumpless
    };
    s.integral_limit_rad_s = v3(b.vec3(|b| b.pos(-3.0, 3.0)));
    s.freeze_integral_on_saturation = b.flag();
    s.pitch_guard_rad = l(b.num(0.1, 1.55));
    s.prefilter_time_constant_s = if b.flag() {
        Some(v3(b.vec3(|b| b.pos(-2.0, 1.0))))
    } else {
        None
    };
    let rotors = if b.flag() {
        let lo = b.num(0.0, 2000.0);
        Some((lo, lo + b.pos(2.0, 4.0)))
    } else {
        None
    };
    s.mixer = rotors.map(|(lo, hi)| {
        (
            RotorGeometry::hexarotor_eq9(),
            MixerLimits {
                speed_min_rad_s: l(lo),
                speed_max_rad_s: l(hi),
            },
        )
    });
    s.envelope = InputEnvelope {
        rate_hz: l(rate_hz),
        dt_min_ratio: l(dt_min_ratio),
        dt_max_ratio: l(dt_max_ratio),
        max_abs_angle_rad: l(if b.flag() {
            core::f64::consts::TAU
        } else {
            b.pos(-1.0, 2.0)
        }),
        max_abs_rate_rad_s: l(if b.flag() { 100.0 } else { b.pos(-1.0, 3.0) }),
    };
    s.max_abs_u = v3(b.vec3(|b| b.pos(2.0, 12.0)));
    (s, rotors)
}

/// One sample (measurement, reference, step size) from the bytes.
fn sample<T: Real>(b: &mut Bytes, env: &InputEnvelope<T>) -> (Measurement<T>, Reference<T>, T) {
    let l = T::lit;
    let v3 = |b: &mut Bytes, lo: f64, hi: f64| Vector3::from(b.vec3(|b| b.num(lo, hi))).map(l);
    let kind = b.byte() % 4;
    let attitude = match kind {
        0 => Attitude::Euler {
            eta_rad: v3(b, -1.0, 1.0),
        },
        1 => {
            let w = l(b.num(-1.0, 1.0));
            let xyz = v3(b, -1.0, 1.0);
            Attitude::Quaternion {
                q_ib: UnitQuaternion::new_unchecked(Quaternion::new(w, xyz[0], xyz[1], xyz[2])),
            }
        }
        2 => {
            let e = v3(b, -1.5, 1.5);
            Attitude::Quaternion {
                q_ib: UnitQuaternion::from_euler_angles(e[0], e[1], e[2]),
            }
        }
        _ => {
            let eta_rad = v3(b, -1.0, 1.0);
            let t = v3(b, -1.0, 1.0);
            Attitude::Resolved(EulerAngles {
                eta_rad,
                sin_phi: t[0],
                cos_phi: t[1],
                sin_theta: t[2],
                cos_theta: l(b.num(-1.0, 1.0)),
            })
        }
    };
    let omega_b_rad_s = v3(b, -5.0, 5.0);
    let r_rad = v3(b, -0.5, 0.5);
    let u_t = l(b.num(1e5, 1e8));
    let reference = if b.flag() {
        Reference::Trajectory {
            r_rad,
            r_dot_rad_s: v3(b, -1.0, 1.0),
            u_t,
        }
    } else {
        Reference::hold(r_rad, u_t)
    };
    let dt = match b.byte() % 16 {
        0 => l(b.absurd()),
        1 => l(10.0 * b.unit()) / env.rate_hz,
        _ => l(0.8 + 0.4 * b.unit()) / env.rate_hz,
    };
    (
        Measurement {
            attitude,
            omega_b_rad_s,
        },
        reference,
        dt,
    )
}

/// (every number finite, every number inside the envelope), judged from the envelope's
/// documentation.
fn judge<T: Real>(env: &InputEnvelope<T>, m: &Measurement<T>, r: &Reference<T>) -> (bool, bool) {
    let e = m.attitude.resolve();
    let trig = [e.sin_phi, e.cos_phi, e.sin_theta, e.cos_theta];
    let (angles, rates, u_t) = match r {
        Reference::Setpoint { p_rad, u_t } => (*p_rad, None, *u_t),
        Reference::Trajectory {
            r_rad,
            r_dot_rad_s,
            u_t,
        } => (*r_rad, Some(*r_dot_rad_s), *u_t),
    };
    let rates: &[T] = match &rates {
        Some(r) => r.as_slice(),
        None => &[],
    };
    let numbers = || {
        e.eta_rad
            .iter()
            .chain(trig.iter())
            .chain(m.omega_b_rad_s.iter())
            .chain(angles.iter())
            .chain(rates.iter())
            .chain(core::iter::once(&u_t))
    };
    let finite = numbers().all(|x| x.is_finite());
    let (a, w) = (env.max_abs_angle_rad, env.max_abs_rate_rad_s);
    let s = T::lit(1.0 + 1.0 / 1024.0);
    let inside = e.eta_rad.iter().chain(angles.iter()).all(|x| x.abs() <= a)
        && m.omega_b_rad_s
            .iter()
            .chain(rates.iter())
            .all(|x| x.abs() <= w)
        && trig.iter().all(|x| x.abs() <= s)
        && u_t.is_finite();
    (finite, inside)
}

fn finite<T: Real>(c: &Command<T>) -> bool {
    [
        c.u,
        c.u_lqr,
        c.u_dist,
        c.u_applied,
        c.delta_hat,
        c.state.x1,
        c.state.x2,
        c.state.x3,
        c.reference.r_rad,
        c.reference.r_dot_rad_s,
        c.reference.r_ddot_rad_s2,
    ]
    .iter()
    .all(|v| v.iter().all(|x| x.is_finite()))
        && c.u_t.is_finite()
        && c.omega_sq.iter().all(|x| x.is_finite())
}

fn check<T: Real>(b: &mut Bytes) {
    let (settings, rotors) = settings::<T>(b);
    let mut real = match AttitudeController::new(settings) {
        Ok(c) => c,
        Err(e) => {
            assert!(!e.field.is_empty() && !e.reason.is_empty(), "{e:?}");
            assert_eq!(settings.validate(), Err(e));
            return;
        }
    };
    let mut twin = real;
    let env = settings.envelope;
    let (dt_min, dt_max) = (env.dt_min_s(), env.dt_max_s());
    // With the mixer: the rotor range and the authority of eq. 10, in f64, from the
    // speeds as the controller holds them.
    let rotors = rotors.map(|(lo, hi)| {
        let (lo, hi) = (T::lit(lo).to_f64().powi(2), T::lit(hi).to_f64().powi(2));
        let span = hi - lo;
        (lo, hi, [2.0 * span, 3f64.sqrt() * span, 3.0 * span])
    });
    let max_u = settings.max_abs_u;
    let tol = 1e-5;
    let mut accepted_any = false;
    let mut previous = *real.last_command();
    for k in 0..MAX_STEPS {
        if b.0.is_empty() {
            break;
        }
        let (m, r, dt) = sample(b, &env);
        let (all_finite, inside) = judge(&env, &m, &r);
        let dt_ok = dt >= dt_min && dt <= dt_max;
        let cmd = *real.step(&m, &r, dt);
        let f = cmd.flags;
        assert!(finite(&cmd), "step {k}: not finite: {cmd:?}");
        for i in 0..3 {
            assert!(cmd.u[i].abs() <= max_u[i], "step {k}: u {:?}", cmd.u);
            let mut d = max_u[i].to_f64();
            match (rotors, settings.observer.enabled) {
                // The library forms the authority in T: allow its rounding.
                (Some((_, hi, auth)), true) => d = d.min(auth[i] + tol * hi),
                (_, false) => assert_eq!(cmd.u_dist[i], T::zero(), "step {k}"),
                _ => {}
            }
            assert!(
                cmd.u_dist[i].to_f64().abs() <= d,
                "step {k}: u_dist {:?}",
                cmd.u_dist
            );
            assert!(
                cmd.delta_hat[i].to_f64().abs() <= d,
                "step {k}: {:?}",
                cmd.delta_hat
            );
            assert!(
                cmd.state.x3[i].abs() <= settings.integral_limit_rad_s[i],
                "step {k}"
            );
        }
        match rotors {
            Some((lo, hi, auth)) => {
                for w in cmd.omega_sq {
                    let w = w.to_f64();
                    assert!(
                        w >= lo * (1.0 - tol) - tol && w <= hi * (1.0 + tol),
                        "step {k}: {w}"
                    );
                }
                for (u, a) in cmd.u_applied.iter().zip(auth) {
                    assert!(u.to_f64().abs() <= a * (1.0 + tol) + tol * hi, "step {k}");
                }
            }
            None => {
                assert_eq!(cmd.u_applied, cmd.u, "step {k}");
                assert!(cmd.omega_sq.iter().all(|w| *w == T::zero()), "step {k}");
            }
        }
        assert_eq!(f.invalid_dt, !dt_ok, "step {k}: dt {dt:?}");
        if inside {
            assert!(!f.invalid_input && !f.out_of_envelope, "step {k}: {f:?}");
            accepted_any = true;
        } else {
            assert_eq!(f.invalid_input, !all_finite, "step {k}: {f:?}");
            assert_eq!(f.out_of_envelope, all_finite, "step {k}: {f:?}");
            let mut held = cmd;
            held.flags = previous.flags;
            assert_eq!(held, previous, "step {k}: the last command is not held");
        }
        assert_eq!(f.safe_idle, !accepted_any, "step {k}: {f:?}");
        if f.is_nominal() {
            assert!(
                inside && dt_ok,
                "step {k}: nominal flags on a rejected sample"
            );
        }
        if inside && dt_ok {
            assert_eq!(
                cmd,
                *twin.step(&m, &r, dt),
                "step {k}: a rejected sample changed state"
            );
        }
        previous = cmd;
    }
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(Unstructured::new(data));
    if b.flag() {
        check::<f32>(&mut b);
    } else {
        check::<f64>(&mut b);
    }
});
