//! Inputs the simulator must refuse instead of silently changing, memory it must not take,
//! runs it must not report as successful, and samples streamed to a sink.

use hexadob_sim::disturbance::{GustSpec, MAX_TABLE_BYTES};
use hexadob_sim::run::{SampleSink, SinkError};
use hexadob_sim::{Sample, Scenario, SimError, Simulation};

fn short_scenario() -> Scenario {
    let mut s = Scenario::default();
    s.simulation.duration_s = 0.2;
    s
}

fn parse_err(text: &str) -> String {
    Scenario::from_toml_str(text)
        .expect_err("refused")
        .to_string()
}

#[test]
fn arrays_must_have_their_exact_length() {
    let e = parse_err("[controller]\nq_diag = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12]\n");
    assert!(
        e.contains("controller.q_diag: expected exactly 9 entries, got 12"),
        "{e}"
    );
    let e = parse_err("[controller]\nr_diag = [1, 2, 3, 4]\n");
    assert!(
        e.contains("controller.r_diag: expected exactly 3 entries, got 4"),
        "{e}"
    );
    let e = parse_err("[simulation]\ninitial_attitude_deg = [1, 2]\n");
    assert!(
        e.contains("simulation.initial_attitude_deg: expected exactly 3 entries, got 2"),
        "{e}"
    );
    let e =
        parse_err("[[disturbance.sine]]\namplitude = [1, 2, 3, 4]\nfrequency_rad_s = [1, 1, 1]\n");
    assert!(
        e.contains("disturbance.sine[].amplitude: expected exactly 3 entries, got 4"),
        "{e}"
    );
    let e = parse_err("[uncertainty.vehicle]\ninertia = [1, 1, 1, 1]\n");
    assert!(
        e.contains("uncertainty.vehicle.inertia: expected exactly 3 entries, got 4"),
        "{e}"
    );
    // Exact lengths still parse, and every array field of a full file round-trips.
    let text = Scenario::default().to_toml_string().unwrap();
    assert_eq!(Scenario::from_toml_str(&text).unwrap(), Scenario::default());
}

#[test]
fn a_parse_error_on_a_huge_line_is_short() {
    let text = format!("name = \"{}\n", "x".repeat(20_000_000));
    let e = parse_err(&text);
    assert!(e.len() < 2000, "{} bytes", e.len());
    assert!(e.contains("bytes omitted"), "{e}");
}

#[test]
fn the_settle_time_must_leave_a_sample_to_measure() {
    // 1 s at 1 kHz: the last sample is at 0.999 s.
    let mut s = short_scenario();
    s.simulation.duration_s = 1.0;
    s.simulation.settle_time_s = Some(0.999);
    assert!(s.validate().is_ok());
    for t in [0.9995, 1.0, 2.0] {
        s.simulation.settle_time_s = Some(t);
        let e = s.validate().expect_err("no sample after the settle time");
        assert!(
            matches!(&e, SimError::InvalidParameter { field, .. } if field == "simulation.settle_time_s"),
            "{e}"
        );
        assert!(e.to_string().contains("at least one sample"), "{e}");
    }
}

#[test]
fn gust_tables_beyond_the_budget_are_refused_before_any_allocation() {
    let mut s = short_scenario();
    s.simulation.duration_s = 50_000.0;
    s.controller.rate_hz = 100.0;
    // 40 gusts of 5·10⁶ samples: 40 × 3 × 8 × 5·10⁶ bytes ≈ 4.5 GiB.
    s.disturbance.gust = (0..40)
        .map(|seed| GustSpec {
            std_dev: [1.0; 3],
            correlation_time_s: [1.0; 3],
            seed,
            sample_period_s: 0.01,
        })
        .collect();
    let e = s.validate().expect_err("over the budget");
    let text = e.to_string();
    assert!(text.starts_with("disturbance "), "{text}");
    assert!(text.contains("MiB"), "{text}");
    assert!(
        text.contains(&format!("budget of {} MiB", MAX_TABLE_BYTES >> 20)),
        "{text}"
    );
    // One gust of that length is within the budget.
    s.disturbance.gust.truncate(1);
    assert!(s.validate().is_ok());
}

#[test]
fn a_pid_bandwidth_beyond_the_nyquist_frequency_is_refused() {
    let mut s = short_scenario();
    s.controller.kind = hexadob_sim::scenario::ControllerKind::Pid;
    s.controller.pid_bandwidth_rad_s = [1e101, 4.0, 2.0];
    let e = Simulation::new(&s, &[]).expect_err("refused").to_string();
    assert!(
        e.starts_with("controller.pid_bandwidth_rad_s[0] must be below the controller's Nyquist"),
        "{e}"
    );
    assert!(e.contains("got 1e101"), "{e}");
}

#[test]
fn a_run_whose_samples_the_controller_rejects_fails_with_the_reason() {
    // A gyro bias of 150 rad/s puts every measured roll rate beyond the
    // controller's 100 rad/s envelope: every sample is rejected, the command held.
    let mut s = short_scenario();
    s.sensors.gyro_bias_rad_s = [150.0, 0.0, 0.0];
    let mut sim = Simulation::new(&s, &[]).expect("builds");
    match sim.run(false, |_| {}) {
        Err(SimError::InputRejected {
            rejected,
            steps,
            first_t_s,
            reason,
        }) => {
            // 1 % of 200 samples may be rejected: the run stops at the third.
            assert_eq!((rejected, steps), (3, 3));
            assert_eq!(first_t_s, 0.0);
            assert!(
                reason.contains("outside the controller's input envelope"),
                "{reason}"
            );
        }
        other => panic!("{other:?}"),
    }
    // A hover collective u_T = m·g/b that overflows is refused before the run.
    let mut s = short_scenario();
    s.vehicle.mass_kg = 1e308;
    let e = Simulation::new(&s, &[]).expect_err("refused").to_string();
    assert!(
        e.starts_with("vehicle.mass_kg gives a hover collective"),
        "{e}"
    );
    // The nominal vehicle rejects nothing.
    let out = Simulation::new(&short_scenario(), &[])
        .unwrap()
        .run(false, |_| {})
        .unwrap();
    assert_eq!(out.metrics.rejected_steps, 0);
}

/// Counts the samples and fails at the `fail_at`-th.
struct Counting {
    seen: Vec<f64>,
    fail_at: Option<usize>,
}

#[derive(Debug, thiserror::Error)]
#[error("disk full")]
struct DiskFull;

impl SampleSink for Counting {
    fn record(&mut self, sample: &Sample) -> Result<(), SinkError> {
        if Some(self.seen.len()) == self.fail_at {
            return Err(SinkError::new(DiskFull));
        }
        self.seen.push(sample.t_s);
        Ok(())
    }
}

#[test]
fn a_sink_receives_the_samples_in_order_and_its_error_stops_the_run() {
    let mut s = short_scenario();
    s.simulation.output_every = 3;
    let kept = Simulation::new(&s, &[]).unwrap().run(true, |_| {}).unwrap();
    let mut sink = Counting {
        seen: Vec::new(),
        fail_at: None,
    };
    let summary = Simulation::new(&s, &[])
        .unwrap()
        .run_with(&mut sink, |_| {})
        .unwrap();
    let times: Vec<f64> = kept.samples.iter().map(|x| x.t_s).collect();
    assert_eq!(sink.seen, times);
    assert_eq!(summary.recorded, times.len() as u64);
    assert_eq!(summary.metrics.steps, kept.metrics.steps);
    assert_eq!(summary.metrics.axes, kept.metrics.axes);
    let mut failing = Counting {
        seen: Vec::new(),
        fail_at: Some(5),
    };
    let e = Simulation::new(&s, &[])
        .unwrap()
        .run_with(&mut failing, |_| {})
        .expect_err("the sink fails");
    match &e {
        SimError::Recording { t_s, source } => {
            assert!((t_s - 15.0e-3).abs() < 1e-12, "{t_s}");
            assert_eq!(source.inner().to_string(), "disk full");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(failing.seen.len(), 5);
}
