//! A `[[dispersion]]` of each distribution, drawn run by run into the
//! scenario as a campaign draws it, has the distribution's analytic mean and
//! variance (within 5 standard errors of 20 000 runs), stays in its support,
//! and `choice` hits each value with its weight.

use hexadob_sim::monte_carlo::MonteCarlo;
use hexadob_sim::Scenario;

const RUNS: u64 = 20_000;

/// The sine phase of axis 0 of runs 0..RUNS, dispersed by `body`.
fn drawn(body: &str) -> (Vec<f64>, hexadob_sim::distributions::Distribution) {
    let s = Scenario::from_toml_str(&format!(
        r#"
        [[disturbance.sine]]
        amplitude = [70.0, 60.0, 5000.0]
        frequency_rad_s = [1.2, 1.2, 0.5]
        [[dispersion]]
        field = "disturbance.sine[0].phase_rad[0]"
        {body}
        "#
    ))
    .unwrap();
    let mc = MonteCarlo::new(&s, 11).unwrap();
    let xs = (0..RUNS)
        .map(|k| {
            let draw = mc.draw(k).unwrap();
            let x = draw.scenario.disturbance.sine[0].phase_rad[0];
            assert_eq!(draw.values, [x], "the row's value is the scenario's");
            x
        })
        .collect();
    (xs, s.dispersion[0].to_distribution(0).unwrap())
}

#[test]
fn each_distribution_drawn_into_the_scenario_has_its_moments() {
    for body in [
        "distribution = \"uniform\"\nlow = -1.0\nhigh = 3.0",
        "distribution = \"normal\"\nmean = 0.5\nstd_dev = 0.2",
        "distribution = \"truncated-normal\"\nmean = 0.0\nstd_dev = 1.0\nlow = -0.5\nhigh = 2.0",
        "distribution = \"log-uniform\"\nlow = 0.1\nhigh = 10.0",
        "distribution = \"choice\"\nvalues = [0.0, 1.0, 2.5]\nweights = [1.0, 2.0, 1.0]",
    ] {
        let (xs, d) = drawn(body);
        let n = xs.len() as f64;
        let mean = xs.iter().sum::<f64>() / n;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let m4 = xs.iter().map(|x| (x - mean).powi(4)).sum::<f64>() / n;
        let (se_mean, se_var) = ((d.variance() / n).sqrt(), ((m4 - var * var) / n).sqrt());
        assert!(
            (mean - d.mean()).abs() < 5.0 * se_mean,
            "{body}: mean {mean} vs {}",
            d.mean()
        );
        assert!(
            (var - d.variance()).abs() < 5.0 * se_var,
            "{body}: variance {var} vs {}",
            d.variance()
        );
        let support = d.checked_values();
        let (lo, hi) = (
            support.iter().copied().fold(f64::INFINITY, f64::min),
            support.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        if !body.contains("\"normal\"") {
            assert!(xs.iter().all(|x| (lo..=hi).contains(x)), "{body}");
        }
        if body.contains("choice") {
            for (v, w) in [(0.0, 0.25), (1.0, 0.5), (2.5, 0.25)] {
                let share = xs.iter().filter(|&&x| x == v).count() as f64 / n;
                let se = (w * (1.0 - w) / n).sqrt();
                assert!((share - w).abs() < 5.0 * se, "{v}: {share} vs {w}");
            }
            assert!(xs.iter().all(|x| [0.0, 1.0, 2.5].contains(x)));
        }
    }
}
