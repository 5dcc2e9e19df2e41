//! The tuned controller credited alone: the tuned runs change the mission,
//! the disturbance, the sensors, the rotors and the uncertainty as well as
//! the gains, so the report lists every field in which `tuned-case3-*`
//! differs from `paper-case3-*` (computed from the scenarios as run by
//! [`hexadob_study::scenario_diff`]) and shows the run that changes the
//! controller only (`tuned-gains-paper-case3-*`, [`RunId::TunedGainsOnPaper`]).

use super::content::{find, metrics_block, s, ReportInput, RunRecord};
use crate::Document;
use hexadob_study::campaign::{preset_name, Half, Mission, RunId};
use hexadob_study::claims::{num, Outcome, AXIS_WORDS, PAPER_BOUNDS_DEG};
use hexadob_study::scenario_diff::{differing_fields, LABEL_FIELDS};

/// The section, when the gains-only runs were made.
pub(super) fn gains_alone_section(doc: &mut Document, input: &ReportInput<'_>) {
    let runs: Vec<(Mission, &RunRecord)> = Mission::BOTH
        .into_iter()
        .filter_map(|mission| {
            let gains = find(
                input.runs,
                &RunId::TunedGainsOnPaper { mission }.to_string(),
            )?;
            Some((mission, gains))
        })
        .collect();
    if runs.is_empty() {
        return;
    }
    doc.heading(
        2,
        "Tuned design: the gains alone, and every other change",
        "gains-alone",
    );
    doc.para(format!(
        "The tuned runs change more than the controller. The tables list every field of the scenario (as in `scenario.toml`, {} left out) whose value differs between the paper's Case 3 run and the tuned one, computed from the two scenarios as run; the third column is the run `tuned-gains-paper-case3-<mission>`: the paper's scenario with the `[controller]` of the tuned one, so that what the gains do is seen on the paper's own vehicle, actuators, disturbance and sensors.",
        LABEL_FIELDS.map(|f| format!("`{f}`")).join(" and ")
    ));
    for (mission, gains) in runs {
        doc.heading(
            3,
            format!("{} mission", capitalised(mission.words())),
            &format!("gains-alone-{}", mission.id()),
        );
        let paper_name = preset_name(Half::Paper, 3, mission);
        let (Some(paper), Some(tuned)) = (
            find(input.runs, &paper_name),
            find(input.runs, &preset_name(Half::Tuned, 3, mission)),
        ) else {
            doc.para(format!(
                "`{paper_name}` was not run (`--only tuned`): the comparison needs both halves."
            ));
            metrics_block(doc, gains);
            continue;
        };
        let names = [paper, gains, tuned].map(|r| r.facts.name.clone());
        let scenarios = [
            &paper.facts.scenario,
            &tuned.facts.scenario,
            &gains.facts.scenario,
        ];
        match differing_fields(&scenarios) {
            Ok(diffs) => doc.table(
                vec![
                    s("field"),
                    format!("`{}`", names[0]),
                    format!("`{}`", names[2]),
                    format!("`{}`", names[1]),
                ],
                diffs
                    .into_iter()
                    .map(|d| {
                        let mut row = vec![format!("`{}`", d.field)];
                        row.extend(d.values);
                        row
                    })
                    .collect(),
            ),
            Err(e) => doc.para(format!("The scenarios could not be compared: {e}.")),
        }
        let mut rows: Vec<Vec<String>> = [paper, gains, tuned]
            .iter()
            .map(|r| {
                let mut row = vec![format!("`{}`", r.facts.name)];
                match &r.facts.outcome {
                    Outcome::Completed { metrics, .. } => {
                        let a = metrics.axes.as_array();
                        row.extend(a.iter().map(|x| num(x.ultimate_bound_deg)));
                        row.extend(a.iter().map(|x| num(x.rms_err_deg)));
                    }
                    Outcome::Diverged { t_s, .. } => {
                        row.push(format!("diverged at t = {} s", num(*t_s)));
                        row.extend((0..5).map(|_| s("—")));
                    }
                }
                row
            })
            .collect();
        let mut bounds = vec![s("the paper's bound (5.3)")];
        bounds.extend(PAPER_BOUNDS_DEG.iter().map(|b| num(*b)));
        bounds.extend((0..3).map(|_| s("—")));
        rows.push(bounds);
        let mut header = vec![s("run")];
        header.extend(AXIS_WORDS.map(|w| format!("bound {w} [deg]")));
        header.extend(AXIS_WORDS.map(|w| format!("rms {w} [deg]")));
        doc.table(header, rows);
        metrics_block(doc, gains);
    }
}

fn capitalised(word: &str) -> String {
    let mut c = word.chars();
    match c.next() {
        Some(first) => first.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}
