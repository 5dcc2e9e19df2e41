//! The verdicts of `hexadob reproduce` in a few lines for the terminal: the
//! runs, the divergences with their time and reason, and each claim's verdict.

use super::content::RunRecord;
use hexadob_study::campaign::Half;
use hexadob_study::claims::{diverged_text, Claim, Outcome, Verdict};

/// The verdicts for the terminal.
pub fn terminal_summary(
    records: &[RunRecord],
    claims_by_half: &[(Half, Vec<Claim>)],
    figures: usize,
) -> String {
    let mut out = String::new();
    let diverged: Vec<String> = records
        .iter()
        .filter_map(|r| match &r.facts.outcome {
            Outcome::Diverged { t_s, reason } => Some(format!(
                "  {}\n",
                diverged_text(&r.facts.name, *t_s, reason)
            )),
            Outcome::Completed { .. } => None,
        })
        .collect();
    out.push_str(&format!(
        "reproduce: {} runs, {figures} paper figures\n",
        records.len()
    ));
    for d in diverged {
        out.push_str(&d);
    }
    for (half, list) in claims_by_half {
        let holds = list.iter().filter(|c| c.verdict == Verdict::Holds).count();
        out.push_str(&format!(
            "claims, {} design: {holds} of {} hold\n",
            half.id(),
            list.len()
        ));
        for c in list {
            out.push_str(&format!("  {:<14} {}\n", c.verdict.words(), c.id));
        }
    }
    out
}
