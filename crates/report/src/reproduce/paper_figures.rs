//! The figures of section 5 in the paper's layout, one per paper figure,
//! built from the per-run figures of [`crate::run_figures`]:
//!
//! | figures | run | content |
//! |---|---|---|
//! | 5, 7, 9, 11, 13, 16 | Case 1–3 hover / aggressive | (a) attitude and reference, (b) tracking errors, per axis, deg |
//! | 6, 8, 10, 12, 14, 17 | same | control inputs u, rad²/s² |
//! | 15, 18 | Case 3 hover / aggressive | Δ̂ against w and the true Δ of eq. 26 |

use crate::run_figures::{
    attitude_figure, disturbance_figure, errors_figure, inputs_figure, short, RunContext,
    ON_W_SCALE_SHARE, SMOOTHING_S,
};
use crate::trace_buffer::TraceBuffer;
use hexadob_plot::Figure;
use hexadob_sim::{Entry, Scenario};
use hexadob_study::campaign::{preset_name, Half, Mission};
use hexadob_study::claims::PAPER_BOUNDS_DEG;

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

    /// What the figure draws besides the samples of its run of `scenario`:
    /// the run's context, with the paper's Case 3 bounds on the error plots.
    pub fn context(&self, scenario: &Scenario) -> RunContext {
        let ctx = RunContext::of(scenario);
        if self.case == 3 {
            ctx.with_error_bounds(PAPER_BOUNDS_DEG)
        } else {
            ctx
        }
    }

    /// The caption for the figure drawn from a run of `scenario`: what it
    /// shows, exactly as drawn, and which run it is.
    pub fn caption(&self, half: Half, scenario: &Scenario) -> String {
        let ctx = self.context(scenario);
        let window = format!(
            "; shaded: t ≥ {} s, the window of the ultimate bound",
            short(ctx.settle_time_s)
        );
        let bounds = match ctx.error_bounds_deg {
            Some(b) => format!(
                "; black dashed: the bounds section 5.3 states, ±({}, {}, {})°",
                short(b[0]),
                short(b[1]),
                short(b[2])
            ),
            None => String::new(),
        };
        let smoothed = |what: &str| {
            if ctx.noisy {
                format!(
                    "; with sensor noise, {what} drawn as a trailing {} s moving average (dark) over the raw samples (faint)",
                    short(SMOOTHING_S)
                )
            } else {
                String::new()
            }
        };
        let what = match self.kind {
            Kind::Tracking => format!(
                "(a) attitude (blue) and reference (red dashed), (b) tracking errors{window}{bounds}"
            ),
            Kind::Inputs => format!(
                "attitude control inputs u = u_LQR + u_dist{}",
                smoothed("u is")
            ),
            Kind::Disturbance => {
                let a = "(a) estimated total disturbance Δ̂ (blue) and the true total disturbance Δ of eq. 26 (grey)";
                let b = match (ctx.has_w, ctx.entry) {
                    (false, _) => String::new(),
                    (true, Entry::Input) => format!(", (b) the external disturbance w (red dashed) on its own axis, in the units of u, with Δ̂ (blue) on the same axis when at least {} % of it lies within w's range ± half its span (otherwise Δ̂ is far off w's scale and only (a) shows it)", short(100.0 * ON_W_SCALE_SHARE)),
                    (true, Entry::Torque) => ", (b) the external disturbance w (red dashed), a torque in N·m, on its own axis (Δ̂ is in the units of u, so the two are not drawn together)".into(),
                };
                format!("{a}{b}{}", smoothed("Δ̂ and Δ are"))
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

    /// The figure drawn from the recorded samples of its run of `scenario`.
    pub fn build(&self, half: Half, samples: &TraceBuffer, scenario: &Scenario) -> Figure {
        let ctx = self.context(scenario);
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
            Kind::Tracking => tracking_figure(samples, &title, &ctx),
            Kind::Inputs => inputs_figure(samples, &title, &ctx),
            Kind::Disturbance => disturbance_figure(samples, &title, &ctx),
        }
    }
}

/// Three rows (roll, pitch, yaw), two columns: (a) attitude and reference,
/// (b) tracking error.
pub fn tracking_figure(samples: &TraceBuffer, title: &str, ctx: &RunContext) -> Figure {
    let attitude = attitude_figure(samples, title).panels;
    let errors = errors_figure(samples, title, ctx).panels;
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
                rotor_speed_rad_s: [0.0; 6].into(),
            })
            .collect();
        let scenario = hexadob_study::presets::find("paper-case1-hover")
            .unwrap()
            .scenario()
            .unwrap();
        let ctx = PaperFigure::all()[0].context(&scenario);
        assert_eq!(ctx.error_bounds_deg, None);
        let f = tracking_figure(&TraceBuffer::of(&samples), "Fig. 5", &ctx);
        assert_eq!(f.columns, 2);
        assert_eq!(f.panels.len(), 6);
        assert!(f.panels[0].title.starts_with("(a) roll"));
        assert!(f.panels[1].title.starts_with("(b) roll"));
        assert!(f.panels[5].title.starts_with("(b) yaw"));
        assert!(f.panels.iter().all(|p| p.y_label.contains("[deg]")));
    }

    #[test]
    fn captions_say_what_is_drawn() {
        let scenario = |name: &str| {
            hexadob_study::presets::find(name)
                .unwrap()
                .scenario()
                .unwrap()
        };
        let all = PaperFigure::all();
        let fig15 = all.iter().find(|f| f.number == 15).unwrap();
        let fig13 = all.iter().find(|f| f.number == 13).unwrap();
        let fig14 = all.iter().find(|f| f.number == 14).unwrap();
        // Paper Case 3: w enters at the input, no sensor noise.
        let paper = fig15.caption(Half::Paper, &scenario("paper-case3-hover"));
        assert!(
            paper.contains("w (red dashed) on its own axis, in the units of u, with Δ̂ (blue) on the same axis when at least 90 %"),
            "{paper}"
        );
        assert!(!paper.contains("moving average"), "{paper}");
        // Tuned Case 3: w is a torque and the sensors are noisy.
        let tuned_sc = scenario("tuned-case3-hover");
        let tuned = fig15.caption(Half::Tuned, &tuned_sc);
        assert!(
            tuned.contains("a torque in N·m, on its own axis"),
            "{tuned}"
        );
        assert!(tuned.contains("0.2 s moving average"), "{tuned}");
        assert!(!tuned.contains("in the units of u, with Δ̂"), "{tuned}");
        let inputs = fig14.caption(Half::Tuned, &tuned_sc);
        assert!(
            inputs.contains("u is drawn as a trailing 0.2 s moving average"),
            "{inputs}"
        );
        // The error plots: the shaded window and, for Case 3, the paper's bounds.
        let track = fig13.caption(Half::Paper, &scenario("paper-case3-hover"));
        assert!(track.contains("shaded: t ≥ 15 s"), "{track}");
        assert!(track.contains("±(2e-4, 5e-5, 2e-6)°"), "{track}");
        let case1 = all[0].caption(Half::Paper, &scenario("paper-case1-hover"));
        assert!(!case1.contains("black dashed"), "{case1}");
        // What the captions promise is what the figures hold.
        let drawn = fig15.build(Half::Tuned, &TraceBuffer::of(&[]), &tuned_sc);
        assert_eq!(drawn.panels[1].y_label, "w_φ [N·m]");
    }
}
