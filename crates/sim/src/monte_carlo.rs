//! Run k of a Monte Carlo campaign: its seed, its draw, its row of results.
//!
//! ## Seeds
//!
//! A campaign with seed S gives run k the seed s_k, the first word of ChaCha8
//! keyed by S (through `seed_from_u64`) on stream k: a function of (S, k)
//! alone, so a run's numbers do not depend on which other runs are drawn, in
//! which order, on which thread or shard. From s_k, two ChaCha8 generators
//! keyed by s_k draw the run:
//!
//! - stream 0: the `[[dispersion]]` values, one word per value in the order
//!   of [`Dispersions::columns`];
//! - stream 1: the seeds of the seeded components, redrawn per run: word 0
//!   is `sensors.seed`, word 1 + i is `disturbance.gust[i].seed`.
//!
//! Adding a gust therefore does not change the dispersed values, and a run is
//! replayed from its scenario, S and k (or its s_k) alone:
//! [`MonteCarlo::draw_from_seed`] rebuilds the exact scenario of the run,
//! which a single `simulate` reproduces bit for bit.
//!
//! ## Rows
//!
//! [`MonteCarlo::simulate`] runs the drawn scenario without recording and
//! returns a [`RunRow`]: the run's index and seed, the drawn values, its
//! per-axis ultimate bound, rms and maximum error, its saturation share — or,
//! when it diverged (or the controller rejected too many samples), when and
//! why — and the `[failure]` verdict. Nothing here writes files.

use crate::dispersion::Dispersions;
use crate::disturbance::TimeSeries;
use crate::error::SimError;
use crate::failure::{FailureCriteria, RunMeasure, Verdict};
use crate::run::Simulation;
use crate::scenario::Scenario;
use rand::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The ChaCha8 stream of a run's generator that draws the dispersions.
pub const DISPERSION_STREAM: u64 = 0;
/// The ChaCha8 stream of a run's generator that draws the components' seeds.
pub const COMPONENT_SEED_STREAM: u64 = 1;

/// s_k, the seed of run `run_index` of a campaign seeded with `campaign_seed`.
pub fn run_seed(campaign_seed: u64, run_index: u64) -> u64 {
    let mut rng = ChaCha8Rng::seed_from_u64(campaign_seed);
    rng.set_stream(run_index);
    rng.next_u64()
}

/// The generator keyed by a run's seed, on `stream`.
fn run_rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

/// A campaign's scenario, dispersions and seed, ready to draw and run any run k.
#[derive(Debug, Clone)]
pub struct MonteCarlo {
    dispersions: Dispersions,
    seed: u64,
}

/// The scenario of one run and what was drawn for it.
#[derive(Debug, Clone, PartialEq)]
pub struct RunDraw {
    /// k.
    pub run_index: u64,
    /// s_k.
    pub seed: u64,
    /// The drawn values, in the order of [`MonteCarlo::columns`].
    pub values: Vec<f64>,
    /// The run's complete scenario (no dispersions, its own seeds).
    pub scenario: Scenario,
}

/// Per-axis figures of a completed run (arrays are φ, θ, ψ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowMetrics {
    /// max |η − r| from the settle time on, deg.
    pub ultimate_bound_deg: [f64; 3],
    /// rms of η − r, deg.
    pub rms_err_deg: [f64; 3],
    /// max |η − r|, deg.
    pub max_abs_err_deg: [f64; 3],
    /// Share of controller steps with thrust or torque limited, 0–1.
    pub saturation_fraction: f64,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RunOutcome {
    /// It ran to the end.
    Completed(RowMetrics),
    /// It stopped early: diverged, or its controller rejected too many samples.
    Diverged {
        /// When, s.
        t_s: f64,
        /// Why, as the simulator says it.
        reason: String,
    },
}

/// One row of a campaign's table.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    /// k.
    pub run_index: u64,
    /// s_k.
    pub seed: u64,
    /// The drawn values, in the order of [`MonteCarlo::columns`].
    pub dispersed: Vec<f64>,
    /// How the run ended.
    pub outcome: RunOutcome,
    /// The `[failure]` verdict.
    pub verdict: Verdict,
}

impl RunRow {
    /// Whether the run diverged.
    pub fn diverged(&self) -> bool {
        matches!(self.outcome, RunOutcome::Diverged { .. })
    }

    /// When it diverged, s.
    pub fn diverged_at_s(&self) -> Option<f64> {
        match self.outcome {
            RunOutcome::Diverged { t_s, .. } => Some(t_s),
            RunOutcome::Completed(_) => None,
        }
    }

    /// Its figures, if it completed.
    pub fn metrics(&self) -> Option<&RowMetrics> {
        match &self.outcome {
            RunOutcome::Completed(m) => Some(m),
            RunOutcome::Diverged { .. } => None,
        }
    }
}

impl MonteCarlo {
    /// Checks `scenario`'s dispersions (see [`crate::dispersion`]) for a campaign
    /// seeded with `seed`.
    pub fn new(scenario: &Scenario, seed: u64) -> Result<Self, SimError> {
        scenario.validate()?;
        Ok(Self {
            dispersions: Dispersions::new(scenario)?,
            seed,
        })
    }

    /// The campaign's seed S.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The nominal scenario (no dispersions).
    pub fn base(&self) -> &Scenario {
        self.dispersions.base()
    }

    /// The failure criteria of the scenario.
    pub fn failure(&self) -> &FailureCriteria {
        &self.dispersions.base().failure
    }

    /// The names of the drawn values (field paths), in draw order.
    pub fn columns(&self) -> Vec<String> {
        self.dispersions.columns()
    }

    /// The scenario of run `run_index`.
    pub fn draw(&self, run_index: u64) -> Result<RunDraw, SimError> {
        self.draw_from_seed(run_index, run_seed(self.seed, run_index))
    }

    /// The scenario of the run whose seed is `seed` (`run_index` only labels it).
    pub fn draw_from_seed(&self, run_index: u64, seed: u64) -> Result<RunDraw, SimError> {
        let values = self.dispersions.draw(&mut run_rng(seed, DISPERSION_STREAM));
        let invalid = |source| SimError::DrawnRunInvalid {
            run_index,
            seed,
            source: Box::new(source),
        };
        let mut scenario = self.dispersions.apply(&values).map_err(invalid)?;
        let mut seeds = run_rng(seed, COMPONENT_SEED_STREAM);
        scenario.sensors.seed = seeds.next_u64();
        for gust in &mut scenario.disturbance.gust {
            gust.seed = seeds.next_u64();
        }
        Ok(RunDraw {
            run_index,
            seed,
            values,
            scenario,
        })
    }

    /// Draws and runs run `run_index` (with `series` for the scenario's
    /// `[[disturbance.series]]`, in order), without recording.
    ///
    /// A divergence (or too many rejected samples) is an outcome, in the row; an
    /// error ([`SimError::DrawnRunInvalid`], naming the run and its seed) is a run
    /// that cannot be built: a combination of drawn values the scenario refuses, or
    /// a controller design that fails on a drawn nominal vehicle.
    pub fn simulate(&self, run_index: u64, series: &[TimeSeries]) -> Result<RunRow, SimError> {
        let draw = self.draw(run_index)?;
        self.simulate_draw(draw, series)
    }

    /// Runs a drawn run.
    pub fn simulate_draw(&self, draw: RunDraw, series: &[TimeSeries]) -> Result<RunRow, SimError> {
        let mut sim = Simulation::new(&draw.scenario, series).map_err(|source| {
            SimError::DrawnRunInvalid {
                run_index: draw.run_index,
                seed: draw.seed,
                source: Box::new(source),
            }
        })?;
        let rate_hz = draw.scenario.controller.rate_hz;
        let outcome = match sim.run(false, |_| {}) {
            Ok(out) => {
                let axes = out.metrics.axes.as_array();
                RunOutcome::Completed(RowMetrics {
                    ultimate_bound_deg: axes.map(|a| a.ultimate_bound_deg),
                    rms_err_deg: axes.map(|a| a.rms_err_deg),
                    max_abs_err_deg: axes.map(|a| a.max_abs_err_deg),
                    saturation_fraction: out.metrics.saturation_fraction,
                })
            }
            Err(SimError::Diverged { t_s, reason }) => RunOutcome::Diverged { t_s, reason },
            Err(e @ SimError::InputRejected { steps, .. }) => RunOutcome::Diverged {
                t_s: steps as f64 / rate_hz,
                reason: e.to_string(),
            },
            Err(e) => return Err(e),
        };
        let measure = match &outcome {
            RunOutcome::Completed(m) => RunMeasure::Completed {
                ultimate_bound_deg: m.ultimate_bound_deg,
                saturation_fraction: m.saturation_fraction,
            },
            RunOutcome::Diverged { t_s, .. } => RunMeasure::Diverged { t_s: *t_s },
        };
        Ok(RunRow {
            run_index: draw.run_index,
            seed: draw.seed,
            dispersed: draw.values,
            verdict: self.failure().classify(&measure),
            outcome,
        })
    }
}
