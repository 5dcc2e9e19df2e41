//! The failure-boundary search on cases with a known answer.
//!
//! The hover loop of case 3 (ideal actuators, no sensor noise, starting at
//! rest on its reference) is excited by the eq. 48 sine alone and stays
//! within thousandths of a degree, where the nonlinear plant is linear to a
//! few parts in 10⁵: its ultimate bound on each axis is c_axis × A for a sine
//! of amplitude A on all three axes. With A drawn per run and a multiplier m
//! on it, run k fails (`max_ultimate_bound_deg` = L) exactly when
//! m·A_k·max(c) > L, so the failure rate crosses P at the multiplier
//! m* = L / (max(c)·A_(j)), A_(j) the j-th largest draw, j = ⌈P·N⌉: the search
//! must bracket m*. The constant max(c) comes from one run at A = 1.

use hexadob_sim::dispersion::{DispersionSpec, DistributionName};
use hexadob_sim::monte_carlo::MonteCarlo;
use hexadob_sim::{Scenario, Simulation};
use hexadob_study::limit::{find_limit, LimitOutcome, LimitSettings};
use hexadob_study::montecarlo::{run_campaign, CampaignSettings, Shard};

/// Case-3 hover, 0.4 s, ultimate bound from 0.2 s.
fn hover() -> Scenario {
    let mut s = hexadob_study::presets::find("paper-case3-hover")
        .unwrap()
        .scenario()
        .unwrap();
    s.simulation.duration_s = 0.4;
    s.simulation.settle_time_s = Some(0.2);
    s
}

/// max over axes of the ultimate bound per unit sine amplitude on every axis.
fn bound_per_unit_amplitude(s: &Scenario) -> f64 {
    let mut unit = s.clone();
    unit.disturbance.sine[0].amplitude = [1.0; 3];
    let out = Simulation::new(&unit, &[])
        .unwrap()
        .run(false, |_| {})
        .unwrap();
    out.metrics
        .axes
        .as_array()
        .iter()
        .map(|a| a.ultimate_bound_deg)
        .fold(0.0, f64::max)
}

#[test]
fn the_limit_multiplier_of_a_linear_bound_is_the_known_quantile() {
    let mut s = hover();
    let c = bound_per_unit_amplitude(&s);
    assert!(c > 0.0 && c.is_finite());
    // A ~ U(50, 100) on all three axes at once; fail above 2.5 × c × 75.
    s.dispersion = vec![DispersionSpec {
        field: "disturbance.sine[0].amplitude".into(),
        distribution: DistributionName::Uniform,
        per_axis: Some(false),
        low: Some(50.0),
        high: Some(100.0),
        mean: None,
        std_dev: None,
        values: None,
        weights: None,
    }];
    let limit_deg = 2.5 * c * 75.0;
    s.failure.max_ultimate_bound_deg = limit_deg;
    s.failure.max_saturation_percent = f64::INFINITY;

    let (runs, seed, p) = (40u64, 7u64, 0.2);
    let mc = MonteCarlo::new(&s, seed).unwrap();
    let mut a: Vec<f64> = (0..runs).map(|k| mc.draw(k).unwrap().values[0]).collect();
    a.sort_by(|x, y| y.total_cmp(x));
    let j = (p * runs as f64).ceil() as usize; // 8 failures reach P = 0.2
    let m_star = limit_deg / (c * a[j - 1]);

    let settings = LimitSettings::new("disturbance.sine[0].amplitude", p, runs, seed);
    let mut seen = 0;
    let search = find_limit(&s, &[], &settings, |_| seen += 1).unwrap();
    assert_eq!(seen, search.evaluations.len());
    assert_eq!(search.evaluations[0].x, 1.0, "starts at the nominal");
    assert_eq!(search.total_runs, runs * search.evaluations.len() as u64);
    let LimitOutcome::Bracketed {
        safe,
        failing,
        converged,
    } = search.outcome
    else {
        panic!("no bracket: {:?}", search.outcome);
    };
    assert!(converged);
    assert!(
        failing.x - safe.x <= 1e-3 * failing.x,
        "{safe:?} {failing:?}"
    );
    // The bracket holds m*, up to the plant's nonlinearity (10⁻⁴).
    assert!(
        safe.x < m_star * (1.0 + 1e-4) && failing.x > m_star * (1.0 - 1e-4),
        "m* = {m_star}, bracket [{}, {}]",
        safe.x,
        failing.x
    );
    // Each evaluation fails exactly the runs the linear bound says.
    for e in &search.evaluations {
        let predicted = a.iter().filter(|&&ak| e.x * ak * c > limit_deg).count() as u64;
        assert_eq!(e.failures, predicted, "at multiplier {}", e.x);
        assert_eq!(e.runs, runs);
        let w = e.wilson_95;
        assert!(w.low <= e.failure_probability && e.failure_probability <= w.high);
    }
    assert!(failing.failures >= j as u64 && safe.failures < j as u64);

    // The same search on a given bracket, either way round, finds the same crossing.
    for bracket in [(0.5, 4.0), (4.0, 0.5)] {
        let given = LimitSettings {
            bracket: Some(bracket),
            ..settings.clone()
        };
        let again = find_limit(&s, &[], &given, |_| {}).unwrap();
        let LimitOutcome::Bracketed { safe, failing, .. } = again.outcome else {
            panic!("{:?}", again.outcome);
        };
        assert!(safe.x < m_star * (1.0 + 1e-4) && failing.x > m_star * (1.0 - 1e-4));
    }
    // Deterministic: the same settings give the same evaluations, bit for bit.
    let twice = find_limit(&s, &[], &settings, |_| {}).unwrap();
    assert_eq!(twice.evaluations, search.evaluations);
}

/// The worst axis's ultimate bound of `s` with `delay` samples, deg.
fn worst_bound_deg(s: &Scenario, delay: u32) -> f64 {
    let mut at = s.clone();
    at.sensors.delay_samples = delay;
    let out = Simulation::new(&at, &[])
        .unwrap()
        .run(false, |_| {})
        .unwrap();
    out.metrics
        .axes
        .as_array()
        .iter()
        .map(|a| a.ultimate_bound_deg)
        .fold(0.0, f64::max)
}

#[test]
fn a_delay_limit_is_the_whole_value_where_the_bound_crosses_the_limit() {
    // The bound grows with the delay (by parts in 10³ over 50 samples in
    // this short run): fail midway between its values at 10 and 50 samples.
    let mut s = hover();
    let (b10, b50) = (worst_bound_deg(&s, 10), worst_bound_deg(&s, 50));
    assert!(b10 < b50, "{b10} {b50}");
    s.failure.max_ultimate_bound_deg = 0.5 * (b10 + b50);
    s.failure.max_saturation_percent = f64::INFINITY;
    let (runs, seed, p) = (2u64, 3u64, 0.5);
    let settings = LimitSettings::new("sensors.delay_samples", p, runs, seed);
    let search = find_limit(&s, &[], &settings, |_| {}).unwrap();
    assert_eq!(search.evaluations[0].x, 0.0);
    // Up by 1, 2, 4, ... from 0.
    let xs: Vec<f64> = search.evaluations.iter().take(5).map(|e| e.x).collect();
    assert_eq!(xs, [0.0, 1.0, 3.0, 7.0, 15.0]);
    let LimitOutcome::Bracketed {
        safe,
        failing,
        converged,
    } = search.outcome
    else {
        panic!("no bracket: {:?}", search.outcome);
    };
    assert!(converged);
    assert_eq!(failing.x - safe.x, 1.0, "neighbouring whole values");
    assert!(10.0 <= safe.x && failing.x <= 50.0);
    // The runs are identical (perfect sensors, nothing dispersed): the
    // crossing is where one run's bound passes the limit.
    let limit = s.failure.max_ultimate_bound_deg;
    assert!(worst_bound_deg(&s, safe.x as u32) <= limit);
    assert!(worst_bound_deg(&s, failing.x as u32) > limit);
    assert_eq!((safe.failures, failing.failures), (0, runs));
    // A plain campaign at each end, the delay written in, agrees.
    for point in [safe, failing] {
        let mut at = s.clone();
        at.sensors.delay_samples = point.x as u32;
        let settings = CampaignSettings {
            runs,
            seed,
            shard: Shard::WHOLE,
        };
        let count = run_campaign(&at, &[], &settings, |_| Ok(()))
            .unwrap()
            .count();
        assert_eq!(count.failures, point.failures, "delay {}", point.x);
    }
}

#[test]
fn a_bracket_without_a_crossing_says_which_side_it_is_on() {
    let mut s = hover();
    s.failure.max_saturation_percent = f64::INFINITY;
    s.failure.max_ultimate_bound_deg = 1e6;
    let settings = LimitSettings {
        bracket: Some((1.0, 2.0)),
        ..LimitSettings::new("disturbance.sine[0].amplitude", 0.5, 2, 0)
    };
    let search = find_limit(&s, &[], &settings, |_| {}).unwrap();
    assert!(
        matches!(search.outcome, LimitOutcome::NeverFails { last, .. } if last.x == 2.0),
        "{:?}",
        search.outcome
    );
    assert_eq!(search.evaluations.len(), 2);
    s.failure.max_ultimate_bound_deg = 1e-12;
    let search = find_limit(&s, &[], &settings, |_| {}).unwrap();
    assert!(
        matches!(search.outcome, LimitOutcome::AlwaysFails { last, .. } if last.x == 1.0),
        "{:?}",
        search.outcome
    );
}
