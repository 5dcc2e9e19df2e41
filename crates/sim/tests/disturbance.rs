//! The external disturbance w(t): sine (eq. 48), constant, step, Gauss–Markov
//! gust, time series (vectors and CSV text), and their sum.

use approx::assert_relative_eq;
use hexadob_sim::disturbance::{
    ConstantSpec, Disturbance, DisturbanceSettings, Entry, GaussMarkovGust, GustSpec, SeriesSpec,
    SineSpec, StepSpec, TimeSeries,
};
use hexadob_sim::SimError;
use nalgebra::Vector3;
use serde::de::value::Error as DeError;
use serde::de::IntoDeserializer;
use serde::Deserialize;

#[test]
fn eq48_sine_matches_the_formula() {
    let d = Disturbance::build(&DisturbanceSettings::eq48(), 30.0, &[]).unwrap();
    assert_eq!(d.entry(), Entry::Input);
    for t in [0.0, 0.37, 1.0, 2.5, 13.0, 29.99, 45.0] {
        let w = d.value(t);
        let expected = Vector3::new(
            70.0 * (1.2 * t).sin(),
            60.0 * (1.2 * t).sin(),
            5000.0 * (0.5 * t).sin(),
        );
        assert_relative_eq!(w, expected, epsilon = 1e-12);
    }
    let s = SineSpec {
        amplitude: [1.0, 2.0, 3.0],
        frequency_rad_s: [4.0, 5.0, 6.0],
        phase_rad: [0.1, 0.2, 0.3],
    };
    let t = 0.7;
    assert_relative_eq!(
        s.value(t),
        Vector3::new(
            (4.0 * t + 0.1).sin(),
            2.0 * (5.0 * t + 0.2).sin(),
            3.0 * (6.0 * t + 0.3).sin()
        ),
        epsilon = 1e-15
    );
}

#[test]
fn step_constant_and_sum() {
    let settings = DisturbanceSettings {
        entry: Entry::Torque,
        constant: vec![ConstantSpec {
            value: [0.1, -0.2, 0.3],
        }],
        step: vec![StepSpec {
            time_s: 2.0,
            value: [1.0, 2.0, 3.0],
        }],
        sine: vec![SineSpec {
            amplitude: [1.0, 0.0, 0.0],
            frequency_rad_s: [1.0, 0.0, 0.0],
            phase_rad: [0.0; 3],
        }],
        ..DisturbanceSettings::default()
    };
    let d = Disturbance::build(&settings, 10.0, &[]).unwrap();
    assert_eq!(d.entry(), Entry::Torque);
    let before = d.value(1.999_999);
    assert_relative_eq!(
        before,
        Vector3::new(0.1 + 1.999_999_f64.sin(), -0.2, 0.3),
        epsilon = 1e-15
    );
    assert_relative_eq!(
        d.value(2.0),
        Vector3::new(1.1 + 2.0_f64.sin(), 1.8, 3.3),
        epsilon = 1e-15
    );
    let none = Disturbance::build(&DisturbanceSettings::default(), 10.0, &[]).unwrap();
    assert!(none.is_empty());
    assert_eq!(none.value(3.0), Vector3::zeros());
}

#[test]
fn series_interpolates_linearly_and_holds_its_ends() {
    let s = TimeSeries::new(
        vec![1.0, 2.0, 4.0],
        vec![[0.0, 10.0, -1.0], [1.0, 20.0, -2.0], [3.0, 0.0, -6.0]],
    )
    .unwrap();
    assert_eq!(s.value(0.0), Vector3::new(0.0, 10.0, -1.0));
    assert_eq!(s.value(1.0), Vector3::new(0.0, 10.0, -1.0));
    assert_relative_eq!(
        s.value(1.25),
        Vector3::new(0.25, 12.5, -1.25),
        epsilon = 1e-14
    );
    assert_eq!(s.value(2.0), Vector3::new(1.0, 20.0, -2.0));
    assert_relative_eq!(s.value(3.0), Vector3::new(2.0, 10.0, -4.0), epsilon = 1e-14);
    assert_eq!(s.value(4.0), Vector3::new(3.0, 0.0, -6.0));
    assert_eq!(s.value(100.0), Vector3::new(3.0, 0.0, -6.0));
    let one = TimeSeries::new(vec![5.0], vec![[1.0, 2.0, 3.0]]).unwrap();
    assert_eq!(one.value(0.0), Vector3::new(1.0, 2.0, 3.0));
    assert_eq!(one.value(9.0), Vector3::new(1.0, 2.0, 3.0));

    let err = |r: Result<TimeSeries, SimError>| r.err().map(|e| e.to_string());
    assert_eq!(
        err(TimeSeries::new(vec![0.0, 1.0, 1.0], vec![[0.0; 3]; 3])).as_deref(),
        Some("series.t_s[2] must be greater than the previous time 1, got 1")
    );
    assert_eq!(
        err(TimeSeries::new(
            vec![0.0, 1.0],
            vec![[0.0; 3], [0.0, f64::NAN, 0.0]]
        ))
        .as_deref(),
        Some("series.value[1][1] must be finite, got not a number")
    );
    assert!(TimeSeries::new(vec![], vec![]).is_err());
    assert!(TimeSeries::new(vec![0.0], vec![]).is_err());
}

#[test]
fn series_from_csv_text() {
    let text = "t_s,w_phi,w_theta,w_psi\n0, 0, 0, 0\n\n# a comment\n1.0,2.0,4.0,-8.0\n2,2,4,-8\n";
    let s = TimeSeries::from_csv_str(text).unwrap();
    assert_eq!(s.t_s(), &[0.0, 1.0, 2.0]);
    assert_eq!(s.values()[1], [2.0, 4.0, -8.0]);
    assert_relative_eq!(s.value(0.5), Vector3::new(1.0, 2.0, -4.0));
    // Windows line ends too.
    let crlf = "t_s,w_phi,w_theta,w_psi\r\n0,1,2,3\r\n1,1,2,3\r\n";
    assert_eq!(TimeSeries::from_csv_str(crlf).unwrap().t_s(), &[0.0, 1.0]);
}

fn csv_error(text: &str) -> (u64, String) {
    match TimeSeries::from_csv_str(text) {
        Err(SimError::BadSeries { line, reason }) => (line, reason),
        other => panic!("expected a BadSeries error, got {other:?}"),
    }
}

#[test]
fn csv_errors_name_the_line_and_the_reason() {
    let h = "t_s,w_phi,w_theta,w_psi\n";
    let (line, reason) = csv_error(&format!("{h}0,0,0,0\n1,0,0,0\n1,0,0,0\n"));
    assert_eq!(line, 4);
    assert!(reason.contains("strictly increasing"), "{reason}");
    let (line, reason) = csv_error(&format!("{h}0,0,0,0\n0.5,0,0,0\n\n0.4,0,0,0\n"));
    assert_eq!((line, reason.contains("0.4")), (5, true), "{reason}");
    let (line, reason) = csv_error(&format!("{h}0,0,0,0\n1,nan,0,0\n"));
    assert_eq!(line, 3);
    assert_eq!(reason, "w_phi must be finite, got not a number");
    let (line, reason) = csv_error(&format!("{h}0,0,0,inf\n"));
    assert_eq!(
        (line, reason.as_str()),
        (2, "w_psi must be finite, got infinity")
    );
    let (line, reason) = csv_error(&format!("{h}0,0,0,0\n1,0,0\n"));
    assert_eq!((line, reason.as_str()), (3, "expected 4 columns, got 3"));
    let (line, reason) = csv_error(&format!("{h}0,0,0,0,0\n"));
    assert_eq!((line, reason.as_str()), (2, "expected 4 columns, got 5"));
    let (line, reason) = csv_error(&format!("{h}0,x,0,0\n"));
    assert_eq!((line, reason.as_str()), (2, "w_phi is not a number: `x`"));
    let (line, reason) = csv_error("time,a,b,c\n0,0,0,0\n");
    assert_eq!(line, 1);
    assert!(
        reason.starts_with("header must be `t_s,w_phi,w_theta,w_psi`"),
        "{reason}"
    );
    assert_eq!(csv_error(h).0, 2);
    assert_eq!(csv_error("").0, 1);
    assert_eq!(
        TimeSeries::from_csv_str(&format!("{h}0,0,0,0\n1,0,0\n"))
            .unwrap_err()
            .to_string(),
        "line 3: expected 4 columns, got 3"
    );
}

#[test]
fn series_enter_the_sum_in_order_and_must_match_in_number() {
    let settings = DisturbanceSettings {
        series: vec![
            SeriesSpec {
                file: "a.csv".into(),
            },
            SeriesSpec {
                file: "b.csv".into(),
            },
        ],
        ..DisturbanceSettings::default()
    };
    let a = TimeSeries::new(vec![0.0, 1.0], vec![[0.0; 3], [1.0, 1.0, 1.0]]).unwrap();
    let b = TimeSeries::new(vec![0.0], vec![[10.0, 20.0, 30.0]]).unwrap();
    let d = Disturbance::build(&settings, 5.0, &[a.clone(), b]).unwrap();
    assert_relative_eq!(d.value(0.5), Vector3::new(10.5, 20.5, 30.5));
    assert_eq!(
        Disturbance::build(&settings, 5.0, &[a]),
        Err(SimError::SeriesCountMismatch {
            expected: 2,
            got: 1
        })
    );
}

fn gust_spec(seed: u64) -> GustSpec {
    GustSpec {
        std_dev: [1.0, 2.0, 0.5],
        correlation_time_s: [0.02, 0.05, 0.5],
        seed,
        sample_period_s: 0.01,
    }
}

/// Sample mean, variance and lag-1 autocorrelation.
fn stats(x: &[f64]) -> (f64, f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n;
    let cov1 = x
        .windows(2)
        .map(|w| (w[0] - mean) * (w[1] - mean))
        .sum::<f64>()
        / (n - 1.0);
    (mean, var, cov1 / var)
}

#[test]
fn gust_has_the_stationary_variance_and_correlation() {
    // 10⁶ samples per axis (10⁴ s at h = 0.01 s).
    let spec = gust_spec(7);
    let g = GaussMarkovGust::new(&spec, 1.0e4).unwrap();
    let h = spec.sample_period_s;
    for axis in 0..3 {
        let x = g.samples(axis);
        let n = x.len() as f64;
        assert_eq!(x.len(), 1_000_001);
        let sigma = spec.std_dev[axis];
        let a = (-h / spec.correlation_time_s[axis]).exp();
        let (mean, var, rho1) = stats(x);
        // Tolerances: five standard errors of each estimator for a Gaussian
        // AR(1) with coefficient a (a correct generator fails with probability
        // < 10⁻⁶ per check, whatever the seed):
        //   mean:     σ·√((1 + a)/((1 − a)·N))
        //   variance: σ²·√(2·(1 + a²)/((1 − a²)·N))   (Σ_k ρ_k² = (1 + a²)/(1 − a²))
        //   lag-1 ρ:  √((1 − a²)/N)                    (Bartlett)
        // Here these are at most 0.0016σ, 1.6 % of σ² (axis 1: 5 %, τ = 0.5 s) and 0.004.
        // Dropping √(1 − a²) from the drive would give var = σ²/(1 − a²), ≥ 58 % off.
        let tol_mean = 5.0 * sigma * ((1.0 + a) / ((1.0 - a) * n)).sqrt();
        let tol_var = 5.0 * sigma * sigma * (2.0 * (1.0 + a * a) / ((1.0 - a * a) * n)).sqrt();
        let tol_rho = 5.0 * ((1.0 - a * a) / n).sqrt();
        assert!(
            mean.abs() < tol_mean,
            "axis {axis}: mean {mean} (tol {tol_mean})"
        );
        assert!(
            (var - sigma * sigma).abs() < tol_var,
            "axis {axis}: variance {var} vs {} (tol {tol_var})",
            sigma * sigma
        );
        assert!(
            (rho1 - a).abs() < tol_rho,
            "axis {axis}: lag-1 autocorrelation {rho1} vs {a} (tol {tol_rho})"
        );
    }
}

#[test]
fn gust_starts_stationary() {
    // x_0 ~ N(0, σ²): across 4000 seeds its variance is σ² (tolerance 5·σ²·√(2/4000) = 11 %).
    let spec = |seed| GustSpec {
        std_dev: [3.0, 0.0, 1.0],
        correlation_time_s: [1.0, 1.0, 100.0],
        seed,
        sample_period_s: 0.01,
    };
    let x0: Vec<f64> = (0..4000)
        .map(|seed| GaussMarkovGust::new(&spec(seed), 0.01).unwrap().samples(0)[0])
        .collect();
    let (_, var, _) = stats(&x0);
    assert!((var / 9.0 - 1.0).abs() < 0.11, "var(x_0) = {var}");
    // σ = 0 gives exactly zero.
    let g = GaussMarkovGust::new(&spec(1), 1.0).unwrap();
    assert!(g.samples(1).iter().all(|&x| x == 0.0));
}

#[test]
fn gust_is_interpolated_and_held_after_the_horizon() {
    let g = GaussMarkovGust::new(&gust_spec(3), 1.0).unwrap();
    let x = g.samples(0);
    assert_eq!(x.len(), 101);
    assert!(g.samples(3).is_empty());
    assert_eq!(g.value(0.0).x, x[0]);
    assert_eq!(g.value(-1.0).x, x[0]);
    assert_relative_eq!(g.value(0.255).x, 0.5 * (x[25] + x[26]), epsilon = 1e-12);
    assert_relative_eq!(g.value(0.5).x, x[50], epsilon = 1e-12);
    assert_eq!(g.value(1.0).x, x[100]);
    assert_eq!(g.value(7.0).x, x[100]);
    // A horizon that is not a multiple of h is still covered.
    assert_eq!(
        GaussMarkovGust::new(&gust_spec(3), 1.005)
            .unwrap()
            .samples(0)
            .len(),
        102
    );
    // Zero horizon: two samples.
    assert_eq!(
        GaussMarkovGust::new(&gust_spec(3), 0.0)
            .unwrap()
            .samples(0)
            .len(),
        2
    );
}

#[test]
fn gust_is_deterministic_per_seed() {
    let bits = |g: &GaussMarkovGust| -> Vec<u64> {
        (0..3)
            .flat_map(|a| g.samples(a).iter().map(|x| x.to_bits()))
            .collect()
    };
    let a = GaussMarkovGust::new(&gust_spec(42), 30.0).unwrap();
    let b = GaussMarkovGust::new(&gust_spec(42), 30.0).unwrap();
    let c = GaussMarkovGust::new(&gust_spec(43), 30.0).unwrap();
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(bits(&a), bits(&c));
    // Axes are independent streams: changing one axis's σ leaves the others alone.
    let mut other = gust_spec(42);
    other.std_dev[1] = 5.0;
    let d = GaussMarkovGust::new(&other, 30.0).unwrap();
    assert_eq!(a.samples(0), d.samples(0));
    assert_eq!(a.samples(2), d.samples(2));
    assert_ne!(a.samples(0), a.samples(2));
    // Through the builder too, evaluated between samples.
    let settings = DisturbanceSettings {
        gust: vec![gust_spec(42)],
        ..DisturbanceSettings::default()
    };
    let d1 = Disturbance::build(&settings, 30.0, &[]).unwrap();
    let d2 = Disturbance::build(&settings, 30.0, &[]).unwrap();
    for t in [0.0, 0.0123, 7.77, 29.995] {
        assert_eq!(d1.value(t), d2.value(t));
    }
}

#[test]
fn validation_names_the_component_and_field() {
    let msg = |s: &DisturbanceSettings| s.validate().err().map(|e| e.to_string());
    let mut s = DisturbanceSettings::eq48();
    assert_eq!(msg(&s), None);
    s.gust.push(GustSpec {
        correlation_time_s: [0.1, 0.0, 0.1],
        ..gust_spec(1)
    });
    assert_eq!(
        msg(&s).as_deref(),
        Some("disturbance.gust[0].correlation_time_s[1] must be positive and finite, got 0")
    );
    let mut s = DisturbanceSettings::eq48();
    s.sine[0].frequency_rad_s[2] = f64::INFINITY;
    assert_eq!(
        msg(&s).as_deref(),
        Some("disturbance.sine[0].frequency_rad_s[2] must be finite, got infinity")
    );
    let s = DisturbanceSettings {
        gust: vec![GustSpec {
            std_dev: [-1.0, 0.0, 0.0],
            ..gust_spec(1)
        }],
        ..DisturbanceSettings::default()
    };
    assert!(msg(&s).is_some_and(|m| m.starts_with("disturbance.gust[0].std_dev[0] ")));
    let s = DisturbanceSettings {
        step: vec![StepSpec {
            time_s: f64::NAN,
            value: [0.0; 3],
        }],
        series: vec![SeriesSpec { file: " ".into() }],
        ..DisturbanceSettings::default()
    };
    assert!(msg(&s).is_some_and(|m| m.starts_with("disturbance.step[0].time_s ")));
    let s = DisturbanceSettings {
        series: vec![SeriesSpec { file: "".into() }],
        ..DisturbanceSettings::default()
    };
    assert!(msg(&s).is_some_and(|m| m.starts_with("disturbance.series[0].file ")));
    // The builder validates, checks the horizon and bounds the gust's memory.
    let gusty = DisturbanceSettings {
        gust: vec![GustSpec {
            sample_period_s: 1e-9,
            ..gust_spec(1)
        }],
        ..DisturbanceSettings::default()
    };
    let e = Disturbance::build(&gusty, 30.0, &[])
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("disturbance.gust[0].sample_period_s must give at most"),
        "{e}"
    );
    assert!(Disturbance::build(&DisturbanceSettings::eq48(), -1.0, &[]).is_err());
    assert!(Disturbance::build(&DisturbanceSettings::eq48(), f64::NAN, &[]).is_err());
}

#[test]
fn entry_names_are_lowercase() {
    let parse = |s: &str| Entry::deserialize(IntoDeserializer::<DeError>::into_deserializer(s));
    assert_eq!(parse("input"), Ok(Entry::Input));
    assert_eq!(parse("torque"), Ok(Entry::Torque));
    assert!(parse("Input").is_err());
    assert_eq!(Entry::default(), Entry::Input);
}

#[test]
fn stage_sampler_matches_direct_evaluation() {
    // Two sines with phases, a constant and a step: the stage values of
    // consecutive controller steps (phasors rotated step to step, resynchronised
    // every RESYNC_STEPS) and of a jump must equal w(t) at the stage times.
    let settings = DisturbanceSettings {
        sine: vec![
            SineSpec::eq48(),
            SineSpec {
                amplitude: [3.0, -2.0, 40.0],
                frequency_rad_s: [37.0, 0.01, 250.0],
                phase_rad: [0.3, -1.0, 2.0],
            },
        ],
        constant: vec![ConstantSpec {
            value: [1.0, 2.0, 3.0],
        }],
        step: vec![StepSpec {
            time_s: 1.0005,
            value: [-5.0, 0.0, 5.0],
        }],
        ..DisturbanceSettings::default()
    };
    let only_sine = DisturbanceSettings {
        sine: vec![SineSpec::eq48()],
        ..DisturbanceSettings::default()
    };
    for (settings, steps) in [
        (settings, 30_000),
        (only_sine, 30_000),
        (DisturbanceSettings::default(), 10),
    ] {
        let d = Disturbance::build(&settings, 40.0, &[]).unwrap();
        let (h, grid, count) = (1e-3, 2.5e-4, 5);
        let mut sampler = d.stage_sampler(h, grid, count);
        // Stale values in the buffer must be overwritten.
        let mut out = vec![Vector3::repeat(7.0); count];
        let mut worst = 0.0_f64;
        let steps: Vec<u64> = (0..steps).chain([35_000, 35_001, 12]).collect();
        for k in steps {
            d.fill_stages(&mut sampler, k, &mut out);
            for (m, w) in out.iter().enumerate() {
                let t = k as f64 * h + m as f64 * grid;
                worst = worst.max((w - d.value(t)).amax());
            }
        }
        // Amplitudes up to 5000: 1e-9 absolute is 2e-13 relative.
        assert!(worst < 1e-9, "largest difference {worst:e}");
    }
}
