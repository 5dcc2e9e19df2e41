//! Sensor noise, bias and whole-sample delay.

use hexadob_sim::sensors::{SensorSettings, Sensors, MAX_DELAY_SAMPLES};
use nalgebra::Vector3;

/// The true signal at sample k (distinct for every k).
fn truth(k: usize) -> (Vector3<f64>, Vector3<f64>) {
    let t = k as f64;
    (
        Vector3::new(t, -t, 0.5 * t),
        Vector3::new(100.0 + t, 200.0 - t, 300.0 + 2.0 * t),
    )
}

#[test]
fn perfect_by_default() {
    let mut s = Sensors::new(&SensorSettings::default()).unwrap();
    for k in 0..50 {
        let (eta, omega) = truth(k);
        assert_eq!(s.measure(&eta, &omega), (eta, omega));
    }
    assert!(s.is_perfect());
    // Any noise, bias or delay makes the sensors imperfect.
    let imperfect = [
        SensorSettings {
            gyro_noise_std_rad_s: [0.0, 1e-3, 0.0],
            ..SensorSettings::default()
        },
        SensorSettings {
            gyro_bias_rad_s: [0.0, 0.0, -1e-4],
            ..SensorSettings::default()
        },
        SensorSettings {
            attitude_noise_std_rad: [1e-4, 0.0, 0.0],
            ..SensorSettings::default()
        },
        SensorSettings {
            delay_samples: 1,
            ..SensorSettings::default()
        },
    ];
    for settings in imperfect {
        assert!(
            !Sensors::new(&settings).unwrap().is_perfect(),
            "{settings:?}"
        );
    }
}

#[test]
fn delay_of_n_samples_is_exact_and_repeats_the_first_sample_at_first() {
    for n in [1_usize, 2, 5, 17] {
        let settings = SensorSettings {
            delay_samples: n as u32,
            ..SensorSettings::default()
        };
        let mut s = Sensors::new(&settings).unwrap();
        for k in 0..100 {
            let (eta, omega) = truth(k);
            let expected = truth(k.saturating_sub(n));
            assert_eq!(s.measure(&eta, &omega), expected, "delay {n}, sample {k}");
        }
    }
}

#[test]
fn noise_and_bias_have_the_set_statistics() {
    let settings = SensorSettings {
        gyro_noise_std_rad_s: [0.01, 0.02, 0.0],
        gyro_bias_rad_s: [0.5, -0.25, 0.125],
        attitude_noise_std_rad: [0.001, 0.0, 0.003],
        delay_samples: 0,
        seed: 11,
    };
    let mut s = Sensors::new(&settings).unwrap();
    let n = 100_000;
    let (mut gyro, mut att) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let eta = Vector3::new(0.1, 0.2, 0.3);
    let omega = Vector3::new(1.0, 2.0, 3.0);
    for _ in 0..n {
        let (e, w) = s.measure(&eta, &omega);
        gyro.push(w - omega);
        att.push(e - eta);
    }
    let check = |x: &[Vector3<f64>], mean_set: [f64; 3], std_set: [f64; 3], what: &str| {
        for j in 0..3 {
            let m = x.iter().map(|v| v[j]).sum::<f64>() / n as f64;
            let var = x.iter().map(|v| (v[j] - m).powi(2)).sum::<f64>() / (n as f64 - 1.0);
            let sd = var.sqrt();
            // White Gaussian: five standard errors, σ/√N for the mean and
            // σ/√(2N) for the standard deviation (0.16 % σ and 1.1 % here).
            let tol_m = 5.0 * std_set[j] / (n as f64).sqrt() + 1e-15;
            let tol_s = 5.0 * std_set[j] / (2.0 * n as f64).sqrt() + 1e-15;
            assert!((m - mean_set[j]).abs() <= tol_m, "{what}[{j}]: mean {m}");
            assert!((sd - std_set[j]).abs() <= tol_s, "{what}[{j}]: std {sd}");
        }
    };
    check(
        &gyro,
        settings.gyro_bias_rad_s,
        settings.gyro_noise_std_rad_s,
        "gyro",
    );
    check(&att, [0.0; 3], settings.attitude_noise_std_rad, "attitude");
    // Gyro and attitude noises are independent of each other.
    let corr = gyro
        .iter()
        .zip(&att)
        .map(|(g, a)| (g[0] - 0.5) * a[0])
        .sum::<f64>()
        / (n as f64 * 0.01 * 0.001);
    assert!(corr.abs() < 5.0 / (n as f64).sqrt(), "correlation {corr}");
}

fn run(settings: &SensorSettings) -> Vec<u64> {
    let mut s = Sensors::new(settings).unwrap();
    (0..200)
        .flat_map(|k| {
            let (eta, omega) = truth(k);
            let (e, w) = s.measure(&eta, &omega);
            e.iter()
                .chain(w.iter())
                .map(|x| x.to_bits())
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn deterministic_per_seed() {
    let settings = SensorSettings {
        gyro_noise_std_rad_s: [0.01; 3],
        attitude_noise_std_rad: [0.002; 3],
        delay_samples: 3,
        seed: 5,
        ..SensorSettings::default()
    };
    assert_eq!(run(&settings), run(&settings));
    assert_ne!(
        run(&settings),
        run(&SensorSettings {
            seed: 6,
            ..settings
        })
    );
    // The noise stream does not depend on the delay: delayed output is the undelayed one, shifted.
    let undelayed = run(&SensorSettings {
        delay_samples: 0,
        ..settings
    });
    let delayed = run(&settings);
    assert_eq!(delayed[6 * 3..], undelayed[..undelayed.len() - 6 * 3]);
}

#[test]
fn validation_names_the_field() {
    let msg = |s: SensorSettings| s.validate().err().map(|e| e.to_string());
    assert_eq!(msg(SensorSettings::default()), None);
    assert_eq!(
        msg(SensorSettings {
            gyro_noise_std_rad_s: [0.0, -0.1, 0.0],
            ..SensorSettings::default()
        })
        .as_deref(),
        Some("sensors.gyro_noise_std_rad_s[1] must be non-negative and finite, got -0.1")
    );
    assert!(msg(SensorSettings {
        gyro_bias_rad_s: [f64::NAN, 0.0, 0.0],
        ..SensorSettings::default()
    })
    .is_some_and(|m| m.starts_with("sensors.gyro_bias_rad_s[0] ")));
    assert!(msg(SensorSettings {
        attitude_noise_std_rad: [0.0, 0.0, f64::INFINITY],
        ..SensorSettings::default()
    })
    .is_some_and(|m| m.starts_with("sensors.attitude_noise_std_rad[2] ")));
    assert!(msg(SensorSettings {
        delay_samples: u32::MAX,
        ..SensorSettings::default()
    })
    .is_some_and(|m| m.starts_with("sensors.delay_samples must be at most")));
    assert!(Sensors::new(&SensorSettings {
        delay_samples: u32::MAX,
        ..SensorSettings::default()
    })
    .is_err());
    // The limit itself is accepted, one more is not.
    let at_limit = SensorSettings {
        delay_samples: MAX_DELAY_SAMPLES,
        seed: 7,
        ..SensorSettings::default()
    };
    assert_eq!(msg(at_limit), None);
    assert_eq!(Sensors::new(&at_limit).unwrap().settings(), &at_limit);
    assert_eq!(
        msg(SensorSettings {
            delay_samples: MAX_DELAY_SAMPLES + 1,
            ..SensorSettings::default()
        })
        .as_deref(),
        Some("sensors.delay_samples must be at most 100000, got 100001")
    );
}
