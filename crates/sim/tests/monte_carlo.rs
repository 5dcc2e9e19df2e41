//! Monte Carlo runs: `[[dispersion]]` errors before any run, the draw of run k
//! from (S, k) alone, the component seeds redrawn per run, and the row of a run
//! equal to a single simulation of its drawn scenario.

use hexadob_sim::failure::FailureReason;
use hexadob_sim::monte_carlo::{run_seed, MonteCarlo, RunOutcome};
use hexadob_sim::{Scenario, SimError, Simulation};

const DISPERSED: &str = include_str!("../../study/presets/paper-case3-hover-dispersed.toml");

fn short(text: &str, extra: &str) -> Result<Scenario, SimError> {
    Scenario::from_toml_str(&format!("{text}\n[simulation]\nduration_s = 0.5\n{extra}"))
}

fn with_dispersion(body: &str) -> Result<Scenario, SimError> {
    Scenario::from_toml_str(&format!(
        r#"
        [[disturbance.sine]]
        amplitude = [70.0, 60.0, 5000.0]
        frequency_rad_s = [1.2, 1.2, 0.5]
        [[disturbance.gust]]
        std_dev = [1.0, 1.0, 1.0]
        correlation_time_s = [0.5, 0.5, 0.5]
        [simulation]
        duration_s = 0.5
        [[dispersion]]
        {body}
        "#
    ))
}

fn error(body: &str) -> String {
    with_dispersion(body).expect_err(body).to_string()
}

#[test]
fn bad_dispersions_are_refused_naming_the_field_and_the_reason() {
    let cases = [
        (
            r#"field = "uncertainty.vehicle.inertai"
               distribution = "uniform"
               low = 0.9
               high = 1.1"#,
            "dispersion[0].field \"uncertainty.vehicle.inertai\" cannot be resolved: \
             `uncertainty.vehicle` has no field `inertai` (its fields: arm, inertia, mass, \
             thrust_coeff, torque_coeff)",
        ),
        (
            r#"field = "disturbance.sine[1].phase_rad"
               distribution = "uniform"
               low = 0.0
               high = 1.0"#,
            "`disturbance.sine` has 1 entries (indices 0 to 0), so no [1]",
        ),
        (
            r#"field = "controller.kind"
               distribution = "uniform"
               low = 0.0
               high = 1.0"#,
            "dispersion[0].field \"controller.kind\" is a string, not a number",
        ),
        (
            r#"field = "disturbance.sine"
               distribution = "uniform"
               low = 0.0
               high = 1.0"#,
            "is an array of 1 entries holding a table, not an array of numbers",
        ),
        (
            r#"field = "reference"
               distribution = "uniform"
               low = 0.0
               high = 1.0"#,
            "\"reference\" is a table, not a number",
        ),
        (
            r#"field = "sensors.delay_samples"
               distribution = "uniform"
               low = 0.0
               high = 3.0"#,
            "is an integer: disperse it with distribution = \"choice\" and whole values (got uniform)",
        ),
        (
            r#"field = "sensors.delay_samples"
               distribution = "choice"
               values = [0.0, 1.5]"#,
            "is an integer",
        ),
        (
            r#"field = "disturbance.gust[0].seed"
               distribution = "choice"
               values = [1.0, 2.0]"#,
            "is a seed: every run of a campaign draws its own seeds",
        ),
        (
            r#"field = "failure.max_ultimate_bound_deg"
               distribution = "uniform"
               low = 1.0
               high = 2.0"#,
            "is not a property of the simulated case: [failure] cannot be dispersed",
        ),
        (
            r#"field = "simulation.settle_time_s"
               distribution = "uniform"
               low = 0.1
               high = 0.2"#,
            "\"simulation.settle_time_s\" is not set in this scenario",
        ),
        (
            r#"field = "controller.rate_hz"
               distribution = "uniform"
               per_axis = false
               low = 500.0
               high = 1000.0"#,
            "dispersion[0].per_axis applies to arrays only, and \"controller.rate_hz\" is a single number",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia["
               distribution = "uniform"
               low = 0.9
               high = 1.1"#,
            "dispersion[0].field \"uncertainty.vehicle.inertia[\": expected an index",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "uniform"
               mean = 1.0
               low = 0.9
               high = 1.1"#,
            "dispersion[0].mean does not apply to distribution = \"uniform\" (it takes low, high)",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "uniform"
               low = 0.9"#,
            "dispersion[0].high is required by distribution = \"uniform\"",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "uniform"
               low = 1.1
               high = 1.1"#,
            "dispersion[0].high must exceed low = 1.1, got 1.1",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "uniform"
               low = 0.9
               high = inf"#,
            "dispersion[0].high must be finite",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "log-uniform"
               low = 0.0
               high = 1.1"#,
            "dispersion[0].low must be positive for a log-uniform, got 0",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "normal"
               mean = 1.0
               std_dev = 0.0"#,
            "dispersion[0].std_dev must be positive, got 0",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "truncated-normal"
               mean = 0.0
               std_dev = 0.01
               low = 0.9
               high = 1.1"#,
            "[0.9, 1.1] must have a finite end and reach within 37 standard deviations of the mean 0",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "truncated-normal"
               mean = 2.0
               std_dev = 0.01
               low = 0.9
               high = 1.1"#,
            "[0.9, 1.1] must have a finite end and reach within 37 standard deviations of the mean 2",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "truncated-normal"
               mean = 1.0
               std_dev = 0.01
               low = -inf
               high = inf"#,
            "[-infinity, infinity] must have a finite end",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "choice"
               values = []"#,
            "dispersion[0].values must list 1 to 10000 values, got 0",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "choice"
               values = [1.0, 2.0]
               weights = [1.0]"#,
            "dispersion[0].weights must have one weight per value (2), got 1",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "choice"
               values = [1.0, 2.0]
               weights = [1.0, -1.0]"#,
            "dispersion[0].weights[1] must be positive and finite, got -1",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "choice"
               values = [1.0, 2.0]
               weights = [1.0, 0.0]"#,
            "dispersion[0].weights[1] must be positive and finite, got 0",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "gamma""#,
            "unknown variant `gamma`",
        ),
        (
            r#"field = "uncertainty.vehicle.inertia"
               distribution = "uniform"
               low = 0.9
               hgih = 1.1"#,
            "unknown field `hgih`",
        ),
    ];
    for (body, says) in cases {
        let e = error(body);
        assert!(e.contains(says), "{body}\n  gave: {e}\n  want: {says}");
    }
}

#[test]
fn a_distribution_that_can_make_the_scenario_invalid_is_refused_before_any_run() {
    // The bounds themselves.
    let e = error(
        r#"field = "uncertainty.vehicle.inertia"
           distribution = "uniform"
           low = -0.1
           high = 1.1"#,
    );
    assert_eq!(
        e,
        "dispersion[0]: uncertainty.vehicle.inertia = -0.1 (a value its uniform distribution \
         can draw) makes the scenario invalid: uncertainty.vehicle.inertia[0] must be positive \
         and finite, got -0.1"
    );
    // A normal reaches μ − 6σ = −0.2: a truncated normal is the answer.
    let e = error(
        r#"field = "uncertainty.input_gain_scale[1]"
           distribution = "normal"
           mean = 1.0
           std_dev = 0.2"#,
    );
    assert!(
        e.contains("uncertainty.input_gain_scale[1] = -0.2 (a value its normal"),
        "{e}"
    );
    assert!(with_dispersion(
        r#"field = "uncertainty.input_gain_scale[1]"
           distribution = "truncated-normal"
           mean = 1.0
           std_dev = 0.2
           low = 0.5
           high = 1.5"#
    )
    .is_ok());
    // Every choice is checked.
    let e = error(
        r#"field = "sensors.delay_samples"
           distribution = "choice"
           values = [0.0, 200000.0]"#,
    );
    assert!(
        e.contains("sensors.delay_samples must be at most 100000"),
        "{e}"
    );
    let e = error(
        r#"field = "sensors.delay_samples"
           distribution = "choice"
           values = [-1.0, 0.0]"#,
    );
    assert!(e.contains("sensors.delay_samples = -1"), "{e}");
}

#[test]
fn a_number_is_dispersed_once() {
    let e = with_dispersion(
        r#"field = "uncertainty.vehicle.inertia"
           distribution = "uniform"
           low = 0.9
           high = 1.1
           [[dispersion]]
           field = "uncertainty.vehicle.inertia[2]"
           distribution = "uniform"
           low = 0.9
           high = 1.1"#,
    )
    .unwrap_err()
    .to_string();
    assert_eq!(
        e,
        "dispersion[1].field \"uncertainty.vehicle.inertia[2]\" overlaps dispersion[0].field \
         \"uncertainty.vehicle.inertia\": each number is dispersed once"
    );
}

#[test]
fn the_failure_section_is_read_and_checked() {
    let s = short("[failure]\nmax_ultimate_bound_deg = 2.0", "").unwrap();
    assert_eq!(s.failure.max_ultimate_bound_deg, 2.0);
    assert_eq!(s.failure.max_saturation_percent, 5.0);
    let e = short("[failure]\nmax_ultimate_bound_deg = -2.0", "").unwrap_err();
    assert!(
        e.to_string()
            .contains("failure.max_ultimate_bound_deg must be positive"),
        "{e}"
    );
    let e = short("[failure]\nmax_bound = 2.0", "").unwrap_err();
    assert!(e.to_string().contains("unknown field `max_bound`"), "{e}");
}

#[test]
fn a_dispersed_scenario_writes_back_and_reads_the_same() {
    let s = Scenario::from_toml_str(DISPERSED).unwrap();
    assert_eq!(s.dispersion.len(), 3);
    let text = s.to_toml_string().unwrap();
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), s);
    // A scenario without dispersions writes none.
    let plain = Scenario::default().to_toml_string().unwrap();
    assert!(
        !plain.contains("dispersion") && plain.contains("[failure]"),
        "{plain}"
    );
}

#[test]
fn per_axis_draws_one_value_per_entry_or_one_for_all() {
    let per_axis = with_dispersion(
        r#"field = "uncertainty.vehicle.inertia"
           distribution = "uniform"
           low = 0.5
           high = 1.5"#,
    )
    .unwrap();
    let mc = MonteCarlo::new(&per_axis, 9).unwrap();
    assert_eq!(
        mc.columns(),
        [
            "uncertainty.vehicle.inertia[0]",
            "uncertainty.vehicle.inertia[1]",
            "uncertainty.vehicle.inertia[2]"
        ]
    );
    let d = mc.draw(0).unwrap();
    assert_eq!(d.values.len(), 3);
    assert_eq!(d.scenario.uncertainty.vehicle.inertia.to_vec(), d.values);
    assert!(d.values[0] != d.values[1] && d.values[1] != d.values[2]);
    assert!(d.scenario.dispersion.is_empty());

    let together = with_dispersion(
        r#"field = "uncertainty.vehicle.inertia"
           distribution = "uniform"
           per_axis = false
           low = 0.5
           high = 1.5"#,
    )
    .unwrap();
    let mc = MonteCarlo::new(&together, 9).unwrap();
    assert_eq!(mc.columns(), ["uncertainty.vehicle.inertia"]);
    let d = mc.draw(0).unwrap();
    assert_eq!(d.scenario.uncertainty.vehicle.inertia, [d.values[0]; 3]);

    // Integers by choice.
    let delay = with_dispersion(
        r#"field = "sensors.delay_samples"
           distribution = "choice"
           values = [0.0, 1.0, 2.0, 3.0]"#,
    )
    .unwrap();
    let mc = MonteCarlo::new(&delay, 1).unwrap();
    let mut seen = [false; 4];
    for k in 0..64 {
        let d = mc.draw(k).unwrap();
        assert_eq!(f64::from(d.scenario.sensors.delay_samples), d.values[0]);
        seen[d.scenario.sensors.delay_samples as usize] = true;
    }
    assert_eq!(seen, [true; 4]);
}

#[test]
fn run_k_depends_on_the_seed_and_k_alone() {
    let s = Scenario::from_toml_str(DISPERSED).unwrap();
    let mc = MonteCarlo::new(&s, 2024).unwrap();
    let forward: Vec<_> = (0..50).map(|k| mc.draw(k).unwrap()).collect();
    let backward: Vec<_> = (0..50).rev().map(|k| mc.draw(k).unwrap()).collect();
    for (k, d) in forward.iter().enumerate() {
        assert_eq!(d.run_index, k as u64);
        assert_eq!(d.seed, run_seed(2024, k as u64));
        assert_eq!(d, &backward[49 - k]);
    }
    // On other threads, from another campaign object, in another order.
    let again = MonteCarlo::new(&s, 2024).unwrap();
    let threaded: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = [31u64, 7, 0, 49]
            .iter()
            .map(|&k| {
                let again = &again;
                scope.spawn(move || again.draw(k).unwrap())
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for d in threaded {
        let k = d.run_index as usize;
        assert_eq!(
            d.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            forward[k]
                .values
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        );
        assert_eq!(d, forward[k]);
    }
    // Replay from the row's seed alone.
    let k = 17;
    assert_eq!(mc.draw_from_seed(k, forward[17].seed).unwrap(), forward[17]);
    // Different runs and campaigns differ.
    assert_ne!(forward[0].values, forward[1].values);
    let other = MonteCarlo::new(&s, 2025).unwrap();
    assert_ne!(other.draw(0).unwrap().values, forward[0].values);
    assert_ne!(run_seed(1, 0), run_seed(1, 1));
    assert_ne!(run_seed(1, 0), run_seed(2, 0));
    // The phase draws spread over the period.
    let phases: Vec<f64> = forward
        .iter()
        .map(|d| d.scenario.disturbance.sine[0].phase_rad[0])
        .collect();
    assert!(phases
        .iter()
        .all(|p| (0.0..=std::f64::consts::TAU).contains(p)));
    let mean = phases.iter().sum::<f64>() / 50.0;
    assert!(
        (mean - std::f64::consts::PI).abs() < 5.0 * std::f64::consts::TAU / (12f64 * 50.0).sqrt()
    );
}

#[test]
fn component_seeds_are_redrawn_per_run_and_do_not_move_the_dispersions() {
    let s = with_dispersion(
        r#"field = "disturbance.sine[0].phase_rad"
           distribution = "uniform"
           low = 0.0
           high = 6.0"#,
    )
    .unwrap();
    let mc = MonteCarlo::new(&s, 5).unwrap();
    let (a, b) = (mc.draw(0).unwrap(), mc.draw(1).unwrap());
    assert_ne!(a.scenario.sensors.seed, b.scenario.sensors.seed);
    assert_ne!(
        a.scenario.disturbance.gust[0].seed,
        b.scenario.disturbance.gust[0].seed
    );
    assert_ne!(a.scenario.sensors.seed, a.scenario.disturbance.gust[0].seed);
    assert_ne!(
        a.scenario.disturbance.gust[0].seed,
        s.disturbance.gust[0].seed
    );
    // A second gust: the first keeps its seed, the dispersions their values.
    let mut two = s.clone();
    two.disturbance.gust.push(two.disturbance.gust[0]);
    let mc2 = MonteCarlo::new(&two, 5).unwrap();
    let a2 = mc2.draw(0).unwrap();
    assert_eq!(a2.values, a.values);
    assert_eq!(a2.scenario.sensors.seed, a.scenario.sensors.seed);
    assert_eq!(
        a2.scenario.disturbance.gust[0].seed,
        a.scenario.disturbance.gust[0].seed
    );
    assert_ne!(
        a2.scenario.disturbance.gust[1].seed,
        a2.scenario.disturbance.gust[0].seed
    );
}

#[test]
fn a_row_is_the_single_simulation_of_its_drawn_scenario() {
    let mut s = Scenario::from_toml_str(DISPERSED).unwrap();
    s.simulation.duration_s = 2.0;
    let mc = MonteCarlo::new(&s, 11).unwrap();
    assert_eq!(mc.seed(), 11);
    assert_eq!(mc.base().dispersion.len(), 0);
    for k in [0u64, 3] {
        let row = mc.simulate(k, &[]).unwrap();
        let draw = mc.draw(k).unwrap();
        let single = Simulation::new(&draw.scenario, &[])
            .unwrap()
            .run(false, |_| {})
            .unwrap();
        let axes = single.metrics.axes.as_array();
        assert_eq!((row.run_index, row.seed), (k, draw.seed));
        assert_eq!(row.dispersed, draw.values);
        assert_eq!(row.dispersed.len(), 9);
        let m = row.metrics().expect("completes");
        assert_eq!(m.ultimate_bound_deg, axes.map(|a| a.ultimate_bound_deg));
        assert_eq!(m.rms_err_deg, axes.map(|a| a.rms_err_deg));
        assert_eq!(m.max_abs_err_deg, axes.map(|a| a.max_abs_err_deg));
        assert_eq!(m.saturation_fraction, single.metrics.saturation_fraction);
        assert!(
            m.max_abs_err_deg[0] > 0.0 && m.max_abs_err_deg[0] < 1.0,
            "{m:?}"
        );
        assert!(!row.diverged() && row.diverged_at_s().is_none());
        assert!(!row.verdict.failed(), "{:?}", row.verdict);
    }
    // A tight bound makes the same runs fail, on every axis.
    s.failure.max_ultimate_bound_deg = 1e-9;
    let strict = MonteCarlo::new(&s, 11).unwrap();
    let row = strict.simulate(0, &[]).unwrap();
    assert_eq!(row.verdict.reasons.len(), 3);
    assert!(matches!(
        row.verdict.reasons[0],
        FailureReason::UltimateBound { axis: 0, .. }
    ));
}

#[test]
fn a_diverging_run_is_a_row_with_when_and_why() {
    let s = short(
        r#"
        [controller]
        kind = "lqr"
        [[disturbance.constant]]
        value = [0.0, 0.0, 0.0]
        [[dispersion]]
        field = "disturbance.constant[0].value"
        distribution = "choice"
        per_axis = false
        values = [0.0, 1.0e9]
        "#,
        "",
    )
    .unwrap();
    let mc = MonteCarlo::new(&s, 3).unwrap();
    let mut kinds = [0, 0];
    for k in 0..12 {
        let row = mc.simulate(k, &[]).unwrap();
        if row.dispersed[0] == 0.0 {
            assert!(!row.diverged() && !row.verdict.failed());
            kinds[0] += 1;
        } else {
            let t = row.diverged_at_s().expect("diverges");
            assert!(t > 0.0 && t < 0.5, "{t}");
            assert!(row.metrics().is_none());
            let RunOutcome::Diverged { reason, .. } = &row.outcome else {
                unreachable!()
            };
            assert!(!reason.is_empty());
            assert_eq!(row.verdict.reasons, [FailureReason::Diverged { t_s: t }]);
            kinds[1] += 1;
        }
    }
    assert!(kinds[0] > 0 && kinds[1] > 0, "{kinds:?}");
}

/// Each value alone is valid (checked before the runs); a run whose values
/// together are not is an error naming the run, its seed and the field.
#[test]
fn a_drawn_combination_the_scenario_refuses_names_the_run() {
    let s = short(
        r#"
        [reference]
        kind = "square"
        [[dispersion]]
        field = "reference.attitude_deg[1]"
        distribution = "uniform"
        low = 0.0
        high = 55.0
        [[dispersion]]
        field = "reference.amplitude_deg[1]"
        distribution = "uniform"
        low = 0.0
        high = 55.0
        "#,
        "",
    )
    .expect("each alone stays within the pitch limit");
    let mc = MonteCarlo::new(&s, 8).unwrap();
    let mut refused = 0;
    for k in 0..40 {
        match mc.draw(k) {
            Ok(d) => assert!(d.values[0] + d.values[1] < 80.0, "{:?}", d.values),
            Err(e) => {
                let seed = match &e {
                    SimError::DrawnRunInvalid { seed, .. } => *seed,
                    other => panic!("{other}"),
                };
                assert_eq!(seed, run_seed(8, k));
                let m = e.to_string();
                assert!(
                    m.starts_with(&format!("run {k} (seed {seed}): the drawn scenario cannot be run: reference.amplitude_deg[1] asks for a pitch")),
                    "{m}"
                );
                assert!(mc.simulate(k, &[]).is_err());
                refused += 1;
            }
        }
    }
    assert!(refused > 0 && refused < 40, "{refused}");
}

/// A truncated normal up to 37 σ from its mean is accepted, and draws there.
#[test]
fn a_truncated_normal_at_37_sigma_is_drawn_in_its_interval() {
    let s = with_dispersion(
        r#"field = "disturbance.sine[0].phase_rad[2]"
           distribution = "truncated-normal"
           mean = 0.0
           std_dev = 1.0
           low = 37.0
           high = 38.0"#,
    )
    .expect("37 sigma is within the limit");
    let mc = MonteCarlo::new(&s, 1).unwrap();
    for k in 0..8 {
        let v = mc.draw(k).unwrap().values[0];
        assert!((37.0..=38.0).contains(&v), "{v}");
    }
}
