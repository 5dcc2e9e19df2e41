//! What `hexadob bench` prints: the fastest of several timed runs of a
//! scenario's closed loop, as a short table or as one JSON object.

use crate::terminal::sig4;
use serde::Serialize;

/// The figures of a benchmark (`bench --json` prints them as they are).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchSummary {
    /// The scenario's display name.
    pub scenario: String,
    /// Controller steps of the fastest run.
    pub steps: u64,
    /// Time simulated, s: steps / controller rate.
    pub simulated_s: f64,
    /// Wall time of the fastest run, s.
    pub wall_time_s: f64,
    /// Controller steps per wall-clock second.
    pub steps_per_s: f64,
    /// Simulated time per wall-clock time.
    pub realtime_factor: f64,
    /// Runs timed.
    pub repeats: u32,
    /// `debug` or `release`: the build that was timed.
    pub build: &'static str,
}

impl BenchSummary {
    /// The summary of `repeats` runs of `scenario` whose fastest took
    /// `wall_time_s` for `steps` steps at `rate_hz`. A wall time below a
    /// clock tick (1 ns), the shortest a run can be said to take, counts as
    /// one tick in the rates.
    pub fn new(
        scenario: String,
        steps: u64,
        wall_time_s: f64,
        rate_hz: f64,
        repeats: u32,
        build: &'static str,
    ) -> Self {
        let wall = wall_time_s.max(1e-9);
        let simulated_s = steps as f64 / rate_hz;
        BenchSummary {
            scenario,
            steps,
            simulated_s,
            wall_time_s,
            steps_per_s: steps as f64 / wall,
            realtime_factor: simulated_s / wall,
            repeats,
            build,
        }
    }

    /// The table a terminal shows; `origin` says where the scenario came from.
    pub fn text(&self, origin: &str) -> String {
        format!(
            "{} ({origin}): {} steps, {} s simulated, best of {} ({} build)\n\
             steps/s          {}\n\
             realtime factor  {}\n\
             wall time        {} s\n",
            self.scenario,
            self.steps,
            sig4(self.simulated_s),
            self.repeats,
            self.build,
            sig4(self.steps_per_s),
            sig4(self.realtime_factor),
            sig4(self.wall_time_s),
        )
    }

    /// The JSON object, pretty-printed, with a final newline.
    pub fn json(&self) -> Result<String, serde_json::Error> {
        let mut text = serde_json::to_string_pretty(self)?;
        text.push('\n');
        Ok(text)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_come_from_the_fastest_run_and_a_zero_wall_time_counts_as_a_tick() {
        let b = BenchSummary::new("s".into(), 2000, 0.5, 1000.0, 3, "release");
        assert_eq!(
            (b.simulated_s, b.steps_per_s, b.realtime_factor),
            (2.0, 4000.0, 4.0)
        );
        assert_eq!(
            b.text("preset s"),
            "s (preset s): 2000 steps, 2.000 s simulated, best of 3 (release build)\n\
             steps/s          4000\n\
             realtime factor  4.000\n\
             wall time        0.5000 s\n"
        );
        let fast = BenchSummary::new("s".into(), 10, 0.0, 1000.0, 1, "debug");
        assert_eq!((fast.wall_time_s, fast.steps_per_s), (0.0, 1e10));
        let v: serde_json::Value = serde_json::from_str(&fast.json().unwrap()).unwrap();
        assert_eq!(v["steps_per_s"], 1e10);
        assert_eq!(v["build"], "debug");
    }
}
