//! The campaign of the paper's section 5 as data: which runs `reproduce`
//! makes, for the paper's literal design and the tuned design beside it.
//!
//! A run is named by a typed [`RunId`]: a preset run (`paper-case3-hover`,
//! `tuned-case2-aggressive`: design half, case 1–3 of section 5, mission) or
//! the torque-entry reading of eq. 13 ([`TORQUE_RUN`]:
//! `paper-case3-hover` with `disturbance.entry = "torque"`, w a body torque
//! in N·m), and the tuned controller on the paper's exact Case 3 scenario
//! ([`RunId::TunedGainsOnPaper`]: `paper-case3-<mission>` with the
//! `[controller]` of `tuned-case3-<mission>`, so that the gain change is
//! credited alone). [`campaign()`] builds the scenarios of every run of the
//! halves asked for, in report order.

use crate::presets::{self, PresetError};
use hexadob_sim::{Entry, Scenario};
use std::fmt;

/// Which design a run or claim belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Half {
    /// The paper's literal design: Table 1, Table 2.
    Paper,
    /// The tuned design beside it (Bryson weights, Remark 10 observer, rotors).
    Tuned,
}

impl Half {
    /// `paper` or `tuned`: the prefix of preset names and claim ids.
    pub fn id(self) -> &'static str {
        match self {
            Half::Paper => "paper",
            Half::Tuned => "tuned",
        }
    }
}

/// Hovering or aggressive mission.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Mission {
    /// r = 0 (possibly from an initial attitude).
    Hover,
    /// Eq. 47 square waves.
    Aggressive,
}

impl Mission {
    /// Both missions, in the paper's order.
    pub const BOTH: [Mission; 2] = [Mission::Hover, Mission::Aggressive];

    /// `hover` or `aggressive`, as in preset names.
    pub fn id(self) -> &'static str {
        match self {
            Mission::Hover => "hover",
            Mission::Aggressive => "aggressive",
        }
    }

    /// For prose: "hovering" or "aggressive".
    pub fn words(self) -> &'static str {
        match self {
            Mission::Hover => "hovering",
            Mission::Aggressive => "aggressive",
        }
    }
}

impl Half {
    /// The cases of section 5 this half runs: all three for the paper, Cases
    /// 2 and 3 for the tuned design (Case 1 has no disturbance to reject).
    pub fn cases(self) -> &'static [u8] {
        match self {
            Half::Paper => &[1, 2, 3],
            Half::Tuned => &[2, 3],
        }
    }
}

/// The preset name of a case: `paper-case3-hover`, `tuned-case2-aggressive`.
pub fn preset_name(half: Half, case: u8, mission: Mission) -> String {
    RunId::Preset {
        half,
        case,
        mission,
    }
    .to_string()
}

/// The name of the torque-entry run (paper-case3-hover with `entry = "torque"`).
pub const TORQUE_RUN: &str = "paper-case3-hover-torque-entry";

/// Why the torque-entry run is expected to diverge (see [`RunId::expected_divergence`]).
pub const TORQUE_DIVERGENCE: &str =
    "eq. 13 read literally makes w of eq. 48 a body torque in N·m, \
     far more than the rotors or the literal design can hold";

/// The name of a run of the campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum RunId {
    /// A built-in preset run as it is: `<half>-case<case>-<mission>`.
    Preset {
        /// The design.
        half: Half,
        /// The case of section 5 (1, 2 or 3).
        case: u8,
        /// The mission.
        mission: Mission,
    },
    /// [`TORQUE_RUN`]: `paper-case3-hover` with w a body torque (eq. 13 read
    /// literally).
    TorqueEntry,
    /// `tuned-gains-paper-case3-<mission>`: the paper's Case 3 scenario
    /// (ideal actuators, no sensor noise, eq. 48's w at the input) flown by
    /// the tuned controller (the `[controller]` section of
    /// `tuned-case3-<mission>`: weights, observer bandwidths, rate).
    TunedGainsOnPaper {
        /// The mission.
        mission: Mission,
    },
}

impl RunId {
    /// Why the run is expected to diverge, for a run that is (the torque-entry run): its
    /// divergence is a result, printed as expected wherever it is printed.
    pub fn expected_divergence(self) -> Option<&'static str> {
        match self {
            RunId::TorqueEntry => Some(TORQUE_DIVERGENCE),
            RunId::Preset { .. } | RunId::TunedGainsOnPaper { .. } => None,
        }
    }

    /// The design the run belongs to.
    pub fn half(self) -> Half {
        match self {
            RunId::Preset { half, .. } => half,
            RunId::TorqueEntry => Half::Paper,
            RunId::TunedGainsOnPaper { .. } => Half::Tuned,
        }
    }

    /// The runs of `half`, in report order: its cases × both missions, then
    /// (paper) the torque-entry run or (tuned) its controller on the paper's
    /// Case 3 scenario, both missions.
    pub fn of(half: Half) -> Vec<RunId> {
        let mut ids: Vec<RunId> = half
            .cases()
            .iter()
            .flat_map(|&case| {
                Mission::BOTH.map(|mission| RunId::Preset {
                    half,
                    case,
                    mission,
                })
            })
            .collect();
        match half {
            Half::Paper => ids.push(RunId::TorqueEntry),
            Half::Tuned => {
                ids.extend(Mission::BOTH.map(|mission| RunId::TunedGainsOnPaper { mission }))
            }
        }
        ids
    }
}

impl fmt::Display for RunId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RunId::Preset {
                half,
                case,
                mission,
            } => write!(f, "{}-case{case}-{}", half.id(), mission.id()),
            RunId::TorqueEntry => f.write_str(TORQUE_RUN),
            RunId::TunedGainsOnPaper { mission } => {
                write!(f, "tuned-gains-paper-case3-{}", mission.id())
            }
        }
    }
}

/// One run of a campaign: its id and the scenario it runs.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignRun {
    /// Which run.
    pub id: RunId,
    /// The scenario as it will run (`name` is the run's name).
    pub scenario: Scenario,
}

impl CampaignRun {
    /// The run's scenario, built from its preset.
    pub fn new(id: RunId) -> Result<Self, PresetError> {
        let scenario = match id {
            RunId::Preset { .. } => presets::find(&id.to_string())?.scenario()?,
            RunId::TorqueEntry => {
                let base = preset_name(Half::Paper, 3, Mission::Hover);
                let mut scenario = presets::find(&base)?.scenario()?;
                scenario.name = TORQUE_RUN.to_owned();
                scenario.description = format!(
                    "{base} with disturbance.entry = \"torque\": eq. 13 read literally, w of eq. 48 a body torque in N·m"
                );
                scenario.disturbance.entry = Entry::Torque;
                scenario
            }
            RunId::TunedGainsOnPaper { mission } => {
                let base = preset_name(Half::Paper, 3, mission);
                let tuned = preset_name(Half::Tuned, 3, mission);
                let mut scenario = presets::find(&base)?.scenario()?;
                scenario.controller = presets::find(&tuned)?.scenario()?.controller;
                scenario.name = id.to_string();
                scenario.description = format!(
                    "{base} (ideal actuators, no sensor noise) flown by the controller of {tuned}: the tuned gains credited alone"
                );
                scenario
            }
        };
        Ok(CampaignRun { id, scenario })
    }

    /// The run's name: the scenario's and its output folder's.
    pub fn name(&self) -> String {
        self.id.to_string()
    }

    /// The run shortened (or lengthened) to `duration_s`, the
    /// ultimate-bound window scaled with it.
    pub fn with_duration(mut self, duration_s: f64) -> Self {
        let sim = &mut self.scenario.simulation;
        let old = sim.duration_s;
        sim.settle_time_s = sim.settle_time_s.map(|t| t * duration_s / old);
        sim.duration_s = duration_s;
        self
    }
}

/// [`RunId::expected_divergence`] of the campaign run called `name` (None for any other name).
pub fn expected_divergence(name: &str) -> Option<&'static str> {
    [Half::Paper, Half::Tuned]
        .into_iter()
        .flat_map(RunId::of)
        .find(|id| id.to_string() == name)
        .and_then(RunId::expected_divergence)
}

/// Every run of `halves`, in report order (see [`RunId::of`]), each for
/// `duration_s` instead of its own duration when given.
pub fn campaign(halves: &[Half], duration_s: Option<f64>) -> Result<Vec<CampaignRun>, PresetError> {
    halves
        .iter()
        .flat_map(|&half| RunId::of(half))
        .map(|id| {
            let run = CampaignRun::new(id)?;
            Ok(match duration_s {
                Some(d) => run.with_duration(d),
                None => run,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_torque_entry_run_is_expected_to_diverge() {
        assert_eq!(expected_divergence(TORQUE_RUN), Some(TORQUE_DIVERGENCE));
        for run in campaign(&[Half::Paper, Half::Tuned], None).unwrap() {
            let expected = run.id.expected_divergence();
            assert_eq!(
                expected.is_some(),
                run.id == RunId::TorqueEntry,
                "{}",
                run.name()
            );
            assert_eq!(expected_divergence(&run.name()), expected);
        }
        assert_eq!(expected_divergence("my-scenario"), None);
    }

    #[test]
    fn the_campaign_is_the_thirteen_runs_of_section_5_in_report_order() {
        let names: Vec<String> = campaign(&[Half::Paper, Half::Tuned], None)
            .unwrap()
            .iter()
            .map(CampaignRun::name)
            .collect();
        assert_eq!(
            names,
            [
                "paper-case1-hover",
                "paper-case1-aggressive",
                "paper-case2-hover",
                "paper-case2-aggressive",
                "paper-case3-hover",
                "paper-case3-aggressive",
                "paper-case3-hover-torque-entry",
                "tuned-case2-hover",
                "tuned-case2-aggressive",
                "tuned-case3-hover",
                "tuned-case3-aggressive",
                "tuned-gains-paper-case3-hover",
                "tuned-gains-paper-case3-aggressive",
            ]
        );
        let tuned = campaign(&[Half::Tuned], None).unwrap();
        assert!(tuned.iter().all(|r| r.id.half() == Half::Tuned));
    }

    #[test]
    fn each_run_is_its_preset_and_the_torque_run_differs_only_in_the_entry() {
        for run in campaign(&[Half::Paper, Half::Tuned], None).unwrap() {
            assert_eq!(run.scenario.name, run.name());
        }
        let base = CampaignRun::new(RunId::Preset {
            half: Half::Paper,
            case: 3,
            mission: Mission::Hover,
        })
        .unwrap();
        let torque = CampaignRun::new(RunId::TorqueEntry).unwrap();
        assert_eq!(torque.scenario.disturbance.entry, Entry::Torque);
        assert_ne!(base.scenario.disturbance.entry, Entry::Torque);
        let mut same = torque.scenario.clone();
        same.name = base.scenario.name.clone();
        same.description = base.scenario.description.clone();
        same.disturbance.entry = base.scenario.disturbance.entry;
        assert_eq!(same, base.scenario);
    }

    #[test]
    fn the_tuned_gains_run_is_the_paper_scenario_with_the_tuned_controller() {
        for mission in Mission::BOTH {
            let preset = |half| {
                CampaignRun::new(RunId::Preset {
                    half,
                    case: 3,
                    mission,
                })
                .unwrap()
                .scenario
            };
            let (paper, tuned) = (preset(Half::Paper), preset(Half::Tuned));
            let run = CampaignRun::new(RunId::TunedGainsOnPaper { mission }).unwrap();
            assert_eq!(run.id.half(), Half::Tuned);
            assert_eq!(run.scenario.controller, tuned.controller);
            assert_ne!(run.scenario.controller, paper.controller);
            let mut same = run.scenario.clone();
            same.controller = paper.controller;
            same.name = paper.name.clone();
            same.description = paper.description.clone();
            assert_eq!(same, paper);
        }
    }

    #[test]
    fn a_shorter_run_scales_its_settle_time() {
        let run = CampaignRun::new(RunId::Preset {
            half: Half::Paper,
            case: 3,
            mission: Mission::Aggressive,
        })
        .unwrap();
        let sim = run.scenario.simulation;
        let short = run.with_duration(sim.duration_s / 4.0).scenario.simulation;
        assert_eq!(short.duration_s, sim.duration_s / 4.0);
        assert_eq!(short.settle_time_s, sim.settle_time_s.map(|t| t / 4.0));
    }
}
