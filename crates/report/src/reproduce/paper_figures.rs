//! The figures of section 5 in the paper's layout, one per paper figure,
//! built from the per-run figures of [`crate::run_figures`]:
//!
//! | figures | run | content |
//! |---|---|---|
//! | 5, 7, 9, 11, 13, 16 | Case 1–3 hover / aggressive | (a) attitude and reference, (b) tracking errors, per axis, deg |
//! | 6, 8, 10, 12, 14, 17 | same | control inputs u, rad²/s² |
//! | 15, 18 | Case 3 hover / aggressive | Δ̂ against w and the true Δ of eq. 26 |

use crate::run_figures::{attitude_figure, disturbance_figure, errors_figure, inputs_figure};
use crate::trace_buffer::TraceBuffer;
use hexadob_plot::Figure;
use hexadob_sim::Entry;
use hexadob_study::campaign::{preset_name, Half, Mission};

/// What a paper figure shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// (a) attitude and reference, (b) tracking errors.
    Tracking,
    /// Control inputs.
    Inputs,
    /// Δ̂ against w (and the true Δ).
    Disturbance,
}

/// One paper figure: its number, the run it shows and what it shows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PaperFigure {
    /// The paper's figure number (5–18).
    pub number: u8,
    /// The case (1–3).
    pub case: u8,
    /// The mission.
    pub mission: Mission,
    /// What it shows.
    pub kind: Kind,
}

impl PaperFigure {
    /// Every figure of section 5, in the paper's order.
    pub fn all() -> Vec<PaperFigure> {
        use Kind::*;
        use Mission::*;
        let list = [
            (5, 1, Hover, Tracking),
            (6, 1, Hover, Inputs),
            (7, 1, Aggressive, Tracking),
            (8, 1, Aggressive, Inputs),
            (9, 2, Hover, Tracking),
            (10, 2, Hover, Inputs),
            (11, 2, Aggressive, Tracking),
            (12, 2, Aggressive, Inputs),
            (13, 3, Hover, Tracking),
            (14, 3, Hover, Inputs),
            (15, 3, Hover, Disturbance),
            (16, 3, Aggressive, Tracking),
            (17, 3, Aggressive, Inputs),
            (18, 3, Aggressive, Disturbance),
        ];
        list.iter()
            .map(|&(number, case, mission, kind)| PaperFigure {
                number,
                case,
                mission,
                kind,
            })
            .collect()
    }

    /// The figures of `half`: all for the paper, Cases 2 and 3 for the tuned
    /// design (it has no Case 1).
    pub fn of(half: Half) -> Vec<PaperFigure> {
        Self::all()
            .into_iter()
            .filter(|f| half == Half::Paper || f.case >= 2)
            .collect()
    }

    /// The run it shows.
    pub fn run(&self, half: Half) -> String {
        preset_name(half, self.case, self.mission)
    }

    /// File stem inside `figures/`: `fig05`, or `tuned-fig09` for the tuned design.
    pub fn stem(&self, half: Half) -> String {
        match half {
            Half::Paper => format!("fig{:02}", self.number),
            Half::Tuned => format!("tuned-fig{:02}", self.number),
        }
    }

    /// The caption: what the paper's figure shows, and which run this is.
    pub fn caption(&self, half: Half) -> String {
        let what = match self.kind {
            Kind::Tracking => "(a) attitude (blue) and reference (red dashed), (b) tracking errors",
            Kind::Inputs => "attitude control inputs u = u_LQR + u_dist",
            Kind::Disturbance => {
                "estimated total disturbance Δ̂ (blue), external disturbance w (red dashed) and the true total disturbance Δ of eq. 26 (grey)"
            }
        };
        let design = match half {
            Half::Paper => "",
            Half::Tuned => "tuned design, ",
        };
        format!(
            "Fig. {}: Case {}, {} mission: {what} ({design}run `{}`)",
            self.number,
            self.case,
            self.mission.words(),
            self.run(half)
        )
    }

    /// The figure drawn from the run's recorded samples.
    pub fn build(&self, half: Half, samples: &TraceBuffer, entry: Entry) -> Figure {
        let title = match half {
            Half::Paper => format!(
                "Fig. {}: Case {}, {} mission",
                self.number,
                self.case,
                self.mission.words()
            ),
            Half::Tuned => format!(
                "Tuned design, as Fig. {}: Case {}, {} mission",
                self.number,
                self.case,
                self.mission.words()
            ),
        };
        match self.kind {
            Kind::Tracking => tracking_figure(samples, &title),
            Kind::Inputs => inputs_figure(samples, &title),
            Kind::Disturbance => disturbance_figure(samples, &title, entry),
        }
    }
}

/// Three rows (roll, pitch, yaw), two columns: (a) attitude and reference,
/// (b) tracking error.
pub fn tracking_figure(samples: &TraceBuffer, title: &str) -> Figure {
    let attitude = attitude_figure(samples, title).panels;
    let errors = errors_figure(samples, title).panels;
    let mut panels = Vec::with_capacity(6);
    for (mut a, mut b) in attitude.into_iter().zip(errors) {
        a.title = format!("(a) {}", a.title);
        b.title = format!("(b) {}", b.title);
        panels.push(a);
        panels.push(b);
    }
    Figure::new(
        format!("{title}: attitude tracking (a) and tracking errors (b)"),
        2,
        panels,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexadob_sim::Sample;

    #[test]
    fn fourteen_paper_figures_ten_tuned() {
        let paper = PaperFigure::of(Half::Paper);
        assert_eq!(paper.len(), 14);
        assert_eq!(paper[0].stem(Half::Paper), "fig05");
        assert_eq!(paper[0].run(Half::Paper), "paper-case1-hover");
        assert_eq!(paper[13].stem(Half::Paper), "fig18");
        let tuned = PaperFigure::of(Half::Tuned);
        assert_eq!(tuned.len(), 10);
        assert_eq!(tuned[0].stem(Half::Tuned), "tuned-fig09");
        assert_eq!(tuned[0].run(Half::Tuned), "tuned-case2-hover");
    }

    #[test]
    fn tracking_figure_pairs_attitude_and_error_rows() {
        let samples: Vec<Sample> = (0..20)
            .map(|k| Sample {
                t_s: f64::from(k) * 0.1,
                eta_deg: [1.0; 3],
                ref_deg: [0.0; 3],
                err_deg: [1.0; 3],
                u: [0.0; 3],
                delta_hat: [0.0; 3],
                delta: [0.0; 3],
                w: [0.0; 3],
                rotor_speed_rad_s: [0.0; 6],
            })
            .collect();
        let f = tracking_figure(&TraceBuffer::of(&samples), "Fig. 5");
        assert_eq!(f.columns, 2);
        assert_eq!(f.panels.len(), 6);
        assert!(f.panels[0].title.starts_with("(a) roll"));
        assert!(f.panels[1].title.starts_with("(b) roll"));
        assert!(f.panels[5].title.starts_with("(b) yaw"));
        assert!(f.panels.iter().all(|p| p.y_label.contains("[deg]")));
    }
}
