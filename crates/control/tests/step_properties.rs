//! Property test of the controller step: random settings (sane and absurd)
//! × random input streams (NaN, ±∞, huge, zero and negative step sizes,
//! garbage quaternions and trigonometry), in f64 and f32. Asserted:
//!
//! - building never panics: settings are accepted or refused with a field;
//! - stepping never panics and every output is finite;
//! - |u_i| ≤ `max_abs_u`_i, |u_dist_i| and |Δ̂_i| ≤ the anti-windup bound
//!   (`max_abs_u`, or the rotors' authority with the compensation on), |x3_i| ≤ the
//!   integral limit; with the eq. 9 mixer every ω² lies in [ω_min², ω_max²]
//!   and |u_applied,i| within the rotors' authority (computed here from eq. 10:
//!   (2, √3, 3)·(ω_max² − ω_min²)); with ideal actuation u_applied = u and no
//!   rotor speed;
//! - the flags tell the truth, judged here from the documented envelope:
//!   `invalid_input` exactly when a rejected sample holds a non-finite number,
//!   `out_of_envelope` exactly when a finite sample lies outside the envelope,
//!   `invalid_dt` exactly when h lies outside [h_min, h_max]; a nominal step
//!   had valid input; a rejected sample holds the last command;
//! - a rejected sample changes no state: a shadow controller that is given
//!   only the fully valid samples returns, on each of them, bit for bit the
//!   same command.
//!
//! 1000 cases per precision by default (settings from proptest strategies,
//! the stream of up to 99 samples from a seeded generator), a few seconds in
//! total; set `PROPTEST_CASES` for longer runs (e.g. `PROPTEST_CASES=100000
//! cargo test -p hexadob-control --release --test step_properties`).
//! `STEP_PROPERTIES_REFUSALS=1` (with `-- --nocapture`) prints every refused
//! setting, to see what the settings generator exercises.

use hexadob_control::attitude::EulerAngles;
use hexadob_control::{
    Attitude, AttitudeController, Command, ControllerSettings, Discretization, FeedbackLaw,
    InputEnvelope, Measurement, MixerLimits, ObserverSettings, ObserverStart, PidGains, Real,
    Reference, RotorGeometry,
};
use nalgebra::{Quaternion, SMatrix, UnitQuaternion, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The number of cases: `PROPTEST_CASES` if set, else 1000.
fn config() -> Config {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1000);
    Config {
        cases,
        ..Config::default()
    }
}

/// A number that is usually drawn from `normal` and sometimes absurd.
fn num(normal: std::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![
        40 => normal,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => prop_oneof![Just(1e10), Just(-1e10), Just(1e30), Just(-1e300), Just(1e300)],
        1 => prop_oneof![Just(1e-300), Just(-1e-40), Just(5e-324)],
        1 => (-30.0..30.0f64).prop_map(|e| 10f64.powf(e)),
        1 => (-30.0..30.0f64).prop_map(|e| -(10f64.powf(e))),
    ]
}

/// A positive setting, log-uniform over 10^range, sometimes absurd.
fn pos(lo_exp: f64, hi_exp: f64) -> impl Strategy<Value = f64> {
    prop_oneof![
        200 => (lo_exp..hi_exp).prop_map(|e| 10f64.powf(e)),
        1 => num(-1.0..1.0),
    ]
}

#[derive(Debug, Clone)]
struct SettingsCase {
    law_kind: u8,
    k: Vec<f64>,
    pid: [f64; 9],
    v: [f64; 3],
    g_fraction: [f64; 3],
    method: u8,
    enabled: bool,
    zero_start: bool,
    integral_limit: [f64; 3],
    freeze: bool,
    pitch_guard: f64,
    tau: Option<[f64; 3]>,
    mixer: Option<(f64, f64)>,
    rate_hz: f64,
    dt_ratios: (f64, f64),
    angle_max: f64,
    rate_max: f64,
    max_abs_u: [f64; 3],
}

fn settings_case() -> impl Strategy<Value = SettingsCase> {
    let law = (
        0u8..3,
        prop::collection::vec(
            prop_oneof![50 => (-2.0..8.0f64).prop_map(|e| 10f64.powf(e)), 1 => num(-1e6..1e6)],
            27,
        ),
        prop::array::uniform9(pos(-1.0, 8.0)),
    );
    let observer = (
        prop::array::uniform3(pos(-9.0, -3.0)),
        // g as a fraction of the stability limit at the longest step (> 1: refused).
        prop::array::uniform3(prop_oneof![
            50 => (-3.0..-0.01f64).prop_map(|e| 10f64.powf(e)),
            1 => pos(-1.0, 3.0)
        ]),
        0u8..3,
        any::<bool>(),
        any::<bool>(),
    );
    let state = (
        prop::array::uniform3(pos(-3.0, 3.0)),
        any::<bool>(),
        prop_oneof![50 => 0.1..1.55f64, 1 => num(0.0..1.0)],
        prop::option::of(prop::array::uniform3(pos(-2.0, 1.0))),
        prop::option::of((
            prop_oneof![5 => 0.0..2000.0f64, 1 => num(0.0..10.0)],
            pos(2.0, 4.0),
        )),
    );
    let envelope = (
        pos(1.5, 3.5),
        (
            prop_oneof![50 => 0.05..1.0f64, 1 => num(0.0..1.0)],
            prop_oneof![50 => 1.0..8.0f64, 1 => num(1.0..2.0)],
        ),
        prop_oneof![3 => Just(core::f64::consts::TAU), 1 => pos(-1.0, 2.0)],
        prop_oneof![3 => Just(100.0), 1 => pos(-1.0, 3.0)],
        prop::array::uniform3(pos(2.0, 12.0)),
    );
    (law, observer, state, envelope).prop_map(
        |(
            (law_kind, k, pid),
            (v, g_fraction, method, enabled, zero_start),
            (integral_limit, freeze, pitch_guard, tau, mixer),
            (rate_hz, dt_ratios, angle_max, rate_max, max_abs_u),
        )| SettingsCase {
            law_kind,
            k,
            pid,
            v,
            g_fraction,
            method,
            enabled,
            zero_start,
            integral_limit,
            freeze,
            pitch_guard,
            tau,
            mixer: mixer.map(|(lo, span)| (lo, lo + span)),
            rate_hz,
            dt_ratios,
            angle_max,
            rate_max,
            max_abs_u,
        },
    )
}

fn method(m: u8) -> Discretization {
    match m {
        0 => Discretization::Euler,
        1 => Discretization::RungeKutta4,
        _ => Discretization::AdamsBashforth2,
    }
}

impl SettingsCase {
    fn build<T: Real>(&self) -> ControllerSettings<T> {
        let l = T::lit;
        let v = Vector3::from(self.v).map(l);
        let law = match self.law_kind {
            0 => {
                FeedbackLaw::Lqr(SMatrix::<f64, 3, 9>::from_iterator(self.k.iter().copied()).map(l))
            }
            1 => FeedbackLaw::Pid(PidGains {
                kp: Vector3::new(self.pid[0], self.pid[1], self.pid[2]).map(l),
                ki: Vector3::new(self.pid[3], self.pid[4], self.pid[5]).map(l),
                kd: Vector3::new(self.pid[6], self.pid[7], self.pid[8]).map(l),
            }),
            _ => FeedbackLaw::Lqr(
                PidGains::pole_placement(&v, &Vector3::new(4.0, 4.0, 2.0).map(l))
                    .map(|g| g.to_gain_matrix())
                    .unwrap_or_else(|_| SMatrix::zeros()),
            ),
        };
        let dt_max_s = self.dt_ratios.1 / self.rate_hz;
        let limit = match method(self.method) {
            Discretization::Euler => 2.0,
            Discretization::RungeKutta4 => 2.78,
            Discretization::AdamsBashforth2 => 1.0,
        };
        let g = Vector3::from(self.g_fraction).map(|f| l(f * limit / dt_max_s));
        let mut s = ControllerSettings::hexarotor_default(v, SMatrix::zeros());
        s.law = law;
        s.observer = ObserverSettings {
            g_obs_rad_s: g,
            v_nominal: v,
            discretization: method(self.method),
            enabled: self.enabled,
        };
        s.observer_start = if self.zero_start {
            ObserverStart::Zero
        } else {
            ObserverStart::Bumpless
        };
        s.integral_limit_rad_s = Vector3::from(self.integral_limit).map(l);
        s.freeze_integral_on_saturation = self.freeze;
        s.pitch_guard_rad = l(self.pitch_guard);
        s.prefilter_time_constant_s = self.tau.map(|t| Vector3::from(t).map(l));
        s.mixer = self.mixer.map(|(lo, hi)| {
            (
                RotorGeometry::hexarotor_eq9(),
                MixerLimits {
                    speed_min_rad_s: l(lo),
                    speed_max_rad_s: l(hi),
                },
            )
        });
        s.envelope = InputEnvelope {
            rate_hz: l(self.rate_hz),
            dt_min_ratio: l(self.dt_ratios.0),
            dt_max_ratio: l(self.dt_ratios.1),
            max_abs_angle_rad: l(self.angle_max),
            max_abs_rate_rad_s: l(self.rate_max),
        };
        s.max_abs_u = Vector3::from(self.max_abs_u).map(l);
        s
    }
}

#[derive(Debug, Clone)]
struct Sample {
    attitude_kind: u8,
    a: [f64; 4],
    trig: [f64; 4],
    omega: [f64; 3],
    trajectory: bool,
    r: [f64; 3],
    r_dot: [f64; 3],
    u_t: f64,
    dt: DtKind,
}

#[derive(Debug, Clone, Copy)]
enum DtKind {
    /// This many design periods.
    Periods(f64),
    /// This many seconds.
    Seconds(f64),
}

/// The input stream's generator: SplitMix64 from a seed that proptest draws
/// (and records on failure), much faster than a strategy per number.
struct Stream(u64);

impl Stream {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn pick<const N: usize>(&mut self, from: [f64; N]) -> f64 {
        from[(self.next_u64() % N as u64) as usize]
    }

    /// Usually uniform in [lo, hi), one time in five something absurd: NaN,
    /// ±∞, ±0, huge, tiny or subnormal, or ±10^e for e in [−30, 30).
    fn num(&mut self, lo: f64, hi: f64) -> f64 {
        match self.next_u64() % 50 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => self.pick([0.0, -0.0]),
            4 => self.pick([1e10, -1e10, 1e30, -1e300, 1e300]),
            5 => self.pick([1e-300, -1e-40, 5e-324]),
            6 => 10f64.powf(60.0 * self.unit() - 30.0),
            7 => -(10f64.powf(60.0 * self.unit() - 30.0)),
            8 => hi + (hi - lo) * self.unit(),
            9 => lo - (hi - lo) * self.unit(),
            _ => lo + (hi - lo) * self.unit(),
        }
    }

    /// One sample: two in three entirely ordinary, the rest with absurd numbers.
    fn sample(&mut self) -> Sample {
        let dirty = self.next_u64() % 3 == 0;
        let mut arr = |n: usize, lo: f64, hi: f64, out: &mut [f64]| {
            for x in out.iter_mut().take(n) {
                *x = if dirty {
                    self.num(lo, hi)
                } else {
                    lo + (hi - lo) * self.unit()
                };
            }
        };
        let (mut a, mut trig, mut omega) = ([0.0; 4], [0.0; 4], [0.0; 3]);
        let (mut r, mut r_dot) = ([0.0; 3], [0.0; 3]);
        arr(4, -1.0, 1.0, &mut a);
        arr(4, -1.0, 1.0, &mut trig);
        arr(3, -5.0, 5.0, &mut omega);
        arr(3, -0.5, 0.5, &mut r);
        arr(3, -1.0, 1.0, &mut r_dot);
        let dt = match self.next_u64() % 40 {
            0 => DtKind::Seconds(self.pick([
                0.0,
                -1e-3,
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                1e100,
                1e30,
                10.0,
                5e-324,
            ])),
            1 | 2 => DtKind::Periods(10.0 * self.unit()),
            _ => DtKind::Periods(0.8 + 0.4 * self.unit()),
        };
        Sample {
            attitude_kind: (self.next_u64() % 4) as u8,
            a,
            trig,
            omega,
            trajectory: self.next_u64() % 2 == 0,
            r,
            r_dot,
            u_t: if dirty {
                self.num(1e5, 1e8)
            } else {
                1e5 + 1e8 * self.unit()
            },
            dt,
        }
    }
}

impl Sample {
    fn inputs<T: Real>(&self, envelope: &InputEnvelope<T>) -> (Measurement<T>, Reference<T>, T) {
        let l = T::lit;
        let v3 = |a: &[f64]| Vector3::new(l(a[0]), l(a[1]), l(a[2]));
        let attitude = match self.attitude_kind {
            0 => Attitude::Euler {
                eta_rad: v3(&self.a),
            },
            1 => Attitude::Quaternion {
                q_ib: UnitQuaternion::new_unchecked(Quaternion::new(
                    l(self.a[0]),
                    l(self.a[1]),
                    l(self.a[2]),
                    l(self.a[3]),
                )),
            },
            2 => Attitude::Quaternion {
                q_ib: UnitQuaternion::from_euler_angles(l(self.a[0]), l(self.a[1]), l(self.a[2])),
            },
            _ => Attitude::Resolved(EulerAngles {
                eta_rad: v3(&self.a),
                sin_phi: l(self.trig[0]),
                cos_phi: l(self.trig[1]),
                sin_theta: l(self.trig[2]),
                cos_theta: l(self.trig[3]),
            }),
        };
        let reference = if self.trajectory {
            Reference::Trajectory {
                r_rad: v3(&self.r),
                r_dot_rad_s: v3(&self.r_dot),
                u_t: l(self.u_t),
            }
        } else {
            Reference::hold(v3(&self.r), l(self.u_t))
        };
        let dt = match self.dt {
            DtKind::Periods(p) => l(p) / envelope.rate_hz,
            DtKind::Seconds(s) => l(s),
        };
        (
            Measurement {
                attitude,
                omega_b_rad_s: v3(&self.omega),
            },
            reference,
            dt,
        )
    }
}

/// (every number finite, every number inside the envelope), judged from the
/// envelope's documentation.
fn judge<T: Real>(env: &InputEnvelope<T>, m: &Measurement<T>, r: &Reference<T>) -> (bool, bool) {
    let e = m.attitude.resolve();
    let trig = [e.sin_phi, e.cos_phi, e.sin_theta, e.cos_theta];
    let (angles, rates): (Vec<T>, Vec<T>) = match r {
        Reference::Setpoint { p_rad, .. } => (p_rad.iter().copied().collect(), vec![]),
        Reference::Trajectory {
            r_rad, r_dot_rad_s, ..
        } => (
            r_rad.iter().copied().collect(),
            r_dot_rad_s.iter().copied().collect(),
        ),
    };
    let u_t = match r {
        Reference::Setpoint { u_t, .. } | Reference::Trajectory { u_t, .. } => *u_t,
    };
    let all: Vec<T> = e
        .eta_rad
        .iter()
        .chain(trig.iter())
        .chain(m.omega_b_rad_s.iter())
        .chain(angles.iter())
        .chain(rates.iter())
        .copied()
        .chain([u_t])
        .collect();
    let finite = all.iter().all(|x| x.is_finite());
    let a = env.max_abs_angle_rad;
    let w = env.max_abs_rate_rad_s;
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

/// What the cases exercised: settings built and refused, samples accepted,
/// rejected (by kind), and steps with a bound active.
#[derive(Debug, Default)]
struct Coverage {
    built: AtomicUsize,
    refused: AtomicUsize,
    accepted: AtomicUsize,
    non_finite: AtomicUsize,
    out_of_envelope: AtomicUsize,
    bad_dt: AtomicUsize,
    disturbance_limited: AtomicUsize,
    u_clipped: AtomicUsize,
}

fn count(c: &AtomicUsize) {
    c.fetch_add(1, Ordering::Relaxed);
}

fn check<T: Real>(
    case: &SettingsCase,
    stream: &[Sample],
    seen: &Coverage,
) -> Result<(), TestCaseError> {
    let settings = case.build::<T>();
    let mut real = match AttitudeController::new(settings) {
        Ok(c) => {
            count(&seen.built);
            c
        }
        Err(e) => {
            count(&seen.refused);
            if std::env::var("STEP_PROPERTIES_REFUSALS").is_ok() {
                eprintln!("refused: {e}");
            }
            prop_assert!(!e.field.is_empty() && !e.reason.is_empty());
            prop_assert_eq!(settings.validate(), Err(e));
            return Ok(());
        }
    };
    let mut shadow = real;
    let env = settings.envelope;
    let (dt_min, dt_max) = (env.dt_min_s(), env.dt_max_s());
    // With the mixer: the authority of eq. 10 and the rotor range, in f64.
    let rotors = case.mixer.map(|(lo, hi)| {
        let (lo, hi) = (T::lit(lo).to_f64().powi(2), T::lit(hi).to_f64().powi(2));
        let span = hi - lo;
        (lo, hi, [2.0 * span, 3f64.sqrt() * span, 3.0 * span])
    });
    let max_u = settings.max_abs_u;
    let tol = 1e-5;
    let mut accepted_any = false;
    let mut previous = *real.last_command();
    for (k, sample) in stream.iter().enumerate() {
        let (m, r, dt) = sample.inputs(&env);
        let (all_finite, inside) = judge(&env, &m, &r);
        let dt_ok = dt >= dt_min && dt <= dt_max;
        let cmd = *real.step(&m, &r, dt);
        let f = cmd.flags;
        prop_assert!(finite(&cmd), "step {}: {:?}", k, cmd);
        // Bounds.
        for i in 0..3 {
            prop_assert!(cmd.u[i].abs() <= max_u[i], "step {}: u {:?}", k, cmd.u);
            let mut d = max_u[i].to_f64();
            match (rotors, settings.observer.enabled) {
                (Some((_, hi, auth)), true) => {
                    // The library forms the authority in T from ω_min² and
                    // ω_max²: allow its rounding (relative to ω_max²).
                    d = d.min(auth[i] + tol * hi);
                }
                (_, false) => prop_assert_eq!(cmd.u_dist[i], T::zero()),
                _ => {}
            }
            prop_assert!(
                cmd.u_dist[i].to_f64().abs() <= d,
                "step {}: u_dist {:?}",
                k,
                cmd.u_dist
            );
            prop_assert!(cmd.delta_hat[i].to_f64().abs() <= d, "step {}", k);
            prop_assert!(cmd.state.x3[i].abs() <= settings.integral_limit_rad_s[i]);
        }
        match rotors {
            Some((lo, hi, auth)) => {
                for w in cmd.omega_sq {
                    let w = w.to_f64();
                    prop_assert!(
                        w >= lo * (1.0 - tol) - tol && w <= hi * (1.0 + tol),
                        "step {}: {}",
                        k,
                        w
                    );
                }
                for (u, a) in cmd.u_applied.iter().zip(auth) {
                    prop_assert!(u.to_f64().abs() <= a * (1.0 + tol) + tol * hi);
                }
            }
            None => {
                prop_assert_eq!(cmd.u_applied, cmd.u);
                prop_assert!(cmd.omega_sq.iter().all(|w| *w == T::zero()));
            }
        }
        // Flags.
        prop_assert_eq!(f.invalid_dt, !dt_ok, "step {}", k);
        for (happened, counter) in [
            (inside, &seen.accepted),
            (!all_finite, &seen.non_finite),
            (all_finite && !inside, &seen.out_of_envelope),
            (!dt_ok, &seen.bad_dt),
            (inside && f.disturbance_limited, &seen.disturbance_limited),
            (
                inside && (0..3).any(|i| cmd.u[i].abs() == max_u[i]),
                &seen.u_clipped,
            ),
        ] {
            if happened {
                count(counter);
            }
        }
        if inside {
            prop_assert!(!f.invalid_input && !f.out_of_envelope, "step {}", k);
            accepted_any = true;
        } else {
            prop_assert_eq!(f.invalid_input, !all_finite, "step {}", k);
            prop_assert_eq!(f.out_of_envelope, all_finite, "step {}", k);
            // The last command, held.
            let mut held = cmd;
            held.flags = previous.flags;
            prop_assert_eq!(held, previous, "step {}", k);
        }
        prop_assert_eq!(f.safe_idle, !accepted_any, "step {}", k);
        if f.is_nominal() {
            prop_assert!(inside && dt_ok);
        }
        // No state change from rejected samples.
        if inside && dt_ok {
            let twin = *shadow.step(&m, &r, dt);
            prop_assert_eq!(cmd, twin, "step {}", k);
        }
        previous = cmd;
    }
    Ok(())
}

/// Runs the property for precision `T` on a thread with room for the
/// strategies' value trees (deeper than a test thread's default stack).
fn run<T: Real>() {
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(|| {
            let mut runner = TestRunner::new(config());
            let seen = Coverage::default();
            let strategy = (settings_case(), any::<u64>(), 1usize..100);
            let result = runner.run(&strategy, |(case, seed, len)| {
                let mut gen = Stream(seed);
                let stream: Vec<Sample> = (0..len).map(|_| gen.sample()).collect();
                check::<T>(&case, &stream, &seen)
            });
            if let Err(e) = result {
                panic!("{e}");
            }
            // The generator reaches every branch: most settings build, and
            // the streams hold accepted samples, each kind of rejected one,
            // and steps at the anti-windup and command bounds.
            eprintln!("{seen:?}");
            let n = |c: &AtomicUsize| c.load(Ordering::Relaxed);
            let cases = n(&seen.built) + n(&seen.refused);
            assert!(n(&seen.built) * 2 > cases, "{seen:?}");
            assert!(n(&seen.refused) * 20 > cases, "{seen:?}");
            for c in [
                &seen.accepted,
                &seen.non_finite,
                &seen.out_of_envelope,
                &seen.bad_dt,
                &seen.disturbance_limited,
                &seen.u_clipped,
            ] {
                assert!(n(c) * 100 > cases, "{seen:?}");
            }
        })
        .expect("a test thread")
        .join()
        .expect("the property holds");
}

#[test]
fn step_is_finite_bounded_and_truthful_f64() {
    run::<f64>();
}

#[test]
fn step_is_finite_bounded_and_truthful_f32() {
    run::<f32>();
}
