//! Bode plots of each design's Case 3 hover run (section 4's frequency-domain
//! view): the observer filter G(jω) of eq. 29 per axis (gain in dB and
//! phase), and the sensitivity S and complementary sensitivity T of the LQR
//! loop broken at the plant input, per axis (diagonal entries):
//!
//! T(jω) = K·(jωI − A_H)⁻¹·B,  S(jω) = I − T(jω) = (I + K·(jωI − A)⁻¹·B)⁻¹,
//!
//! A_H = A − B·K the closed loop of eq. 25 (the second form of S follows by
//! the matrix inversion lemma). The frequencies span a decade beyond the
//! slowest and fastest of the closed-loop poles and the bandwidths g.

use super::content::{axes3, half_title, RunRecord};
use crate::Document;
use hexadob_design::frequency::{
    frequency_response, log_grid, observer_filter_frequency_response, FrequencyResponse,
};
use hexadob_design::system::StateSpace;
use hexadob_plot::{render_svg, Color, Figure, LineStyle, Panel, Series};
use hexadob_study::campaign::{preset_name, Half, Mission};
use hexadob_study::claims::{num, AXIS_WORDS};
use nalgebra::{Complex, DMatrix};

/// Points of the frequency grid.
const GRID_POINTS: usize = 400;

const AXIS_COLORS: [Color; 3] = [Color::Blue, Color::Red, Color::Green];

/// The Bode figure of one design, and what its caption states.
#[derive(Debug, Clone)]
pub struct BodeFigure {
    /// Which design.
    pub half: Half,
    /// The run whose design it draws.
    pub run: String,
    /// File stem under `figures/`: `bode-paper`, `bode-tuned`.
    pub stem: String,
    /// The figure.
    pub figure: Figure,
    /// Peak |S_ii| per axis, dB, and where, rad/s.
    pub peak_s: [(f64, f64); 3],
}

fn db(x: f64) -> f64 {
    20.0 * x.log10()
}

/// The frequency grid for a design: a decade below the slowest and above
/// the fastest of its closed-loop poles and observer bandwidths.
fn grid(run: &RunRecord) -> Option<Vec<f64>> {
    let d = &run.design;
    let rates = d
        .closed_loop_poles
        .iter()
        .map(|p| p.norm())
        .chain(d.observer_bandwidth_rad_s.iter().copied())
        .filter(|w| w.is_finite() && *w > 0.0);
    let (lo, hi) = rates.fold((f64::INFINITY, 0.0f64), |(lo, hi), w| {
        (lo.min(w), hi.max(w))
    });
    log_grid(0.1 * lo, 10.0 * hi, GRID_POINTS).ok()
}

/// T(jω) = K·(jωI − A_H)⁻¹·B of `run`'s design over `omega`.
fn complementary(run: &RunRecord, omega: &[f64]) -> Option<FrequencyResponse> {
    let d = &run.design;
    let sys = StateSpace::new(
        DMatrix::from_column_slice(9, 9, d.a_h.as_slice()),
        DMatrix::from_column_slice(9, 3, d.b.as_slice()),
        DMatrix::from_column_slice(3, 9, d.k.as_slice()),
        DMatrix::zeros(3, 3),
    )
    .ok()?;
    frequency_response(&sys, omega).ok()
}

/// The Bode figures of the designs whose Case 3 hover run is in `runs`.
pub fn bode_figures(runs: &[RunRecord]) -> Vec<BodeFigure> {
    [Half::Paper, Half::Tuned]
        .into_iter()
        .filter_map(|half| {
            let name = preset_name(half, 3, Mission::Hover);
            let run = runs.iter().find(|r| r.facts.name == name)?;
            bode_figure(half, run)
        })
        .collect()
}

fn bode_figure(half: Half, run: &RunRecord) -> Option<BodeFigure> {
    let omega = grid(run)?;
    let g =
        observer_filter_frequency_response(&run.design.observer_bandwidth_rad_s, &omega).ok()?;
    let t = complementary(run, &omega)?;
    let one = Complex::new(1.0, 0.0);
    let s_mag: Vec<Vec<f64>> = (0..3)
        .map(|i| t.values.iter().map(|m| (one - m[(i, i)]).norm()).collect())
        .collect();
    let series = |i: usize, y: Vec<f64>, dashed: bool, label: String| {
        let style = if dashed {
            LineStyle::dashed(AXIS_COLORS[i])
        } else {
            LineStyle::solid(AXIS_COLORS[i])
        };
        Series::new(label, omega.clone(), y, style)
    };
    let mut gain = Panel::new("|G(jω)| of eq. 29", "ω [rad/s]", "|G| [dB]").log_x();
    let mut phase = Panel::new("∠G(jω)", "ω [rad/s]", "phase [deg]").log_x();
    let mut loop_panel = Panel::new(
        "|S(jω)| (solid), |T(jω)| (dashed): LQR loop at the plant input",
        "ω [rad/s]",
        "gain [dB]",
    )
    .log_x();
    for i in 0..3 {
        let w = AXIS_WORDS[i];
        gain.series
            .push(series(i, g.magnitude_db(i, i), false, w.to_owned()));
        phase
            .series
            .push(series(i, g.phase_deg(i, i), false, w.to_owned()));
        loop_panel.series.push(series(
            i,
            s_mag[i].iter().map(|&x| db(x)).collect(),
            false,
            format!("S {w}"),
        ));
        loop_panel
            .series
            .push(series(i, t.magnitude_db(i, i), true, format!("T {w}")));
    }
    let peak_s = std::array::from_fn(|i| {
        s_mag[i]
            .iter()
            .zip(&omega)
            .fold((f64::NEG_INFINITY, f64::NAN), |(best, at), (&m, &w)| {
                if db(m) > best {
                    (db(m), w)
                } else {
                    (best, at)
                }
            })
    });
    Some(BodeFigure {
        half,
        run: run.facts.name.clone(),
        stem: format!("bode-{}", half.id()),
        figure: Figure::new(
            format!(
                "{}: frequency responses of {}",
                half_title(half),
                run.facts.name
            ),
            1,
            vec![gain, phase, loop_panel],
        ),
        peak_s,
    })
}

/// The Bode figure of `half` in the report, with its caption.
pub(super) fn bode_section(doc: &mut Document, runs: &[RunRecord], half: Half) {
    let Some(f) = bode_figures(runs).into_iter().find(|f| f.half == half) else {
        return;
    };
    let Some(run) = runs.iter().find(|r| r.facts.name == f.run) else {
        return;
    };
    let peaks = (0..3)
        .map(|i| {
            format!(
                "{} {} dB at {} rad/s",
                AXIS_WORDS[i],
                num(f.peak_s[i].0),
                num(f.peak_s[i].1)
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    let caption = format!(
        "Bode plots of the design of `{}`: gain and phase of the observer filter G(s) = g²/(s + g)² of eq. 29 per axis, g = ({}) rad/s; and |S| (solid) and |T| (dashed) of the LQR loop broken at the plant input, T = K(sI − A_H)⁻¹B, S = I − T, diagonal entries per axis (the observer's compensation is not in this loop). Peak |S|: {peaks}.",
        f.run,
        axes3(run.design.observer_bandwidth_rad_s.into(), "")
    );
    match render_svg(&f.figure) {
        Ok(svg) => doc.figure(caption, format!("figures/{}", f.stem), svg),
        Err(e) => doc.para(format!("The Bode figure could not be drawn: {e}.")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexadob_sim::{ControllerDesign, Metrics};
    use hexadob_study::campaign::{CampaignRun, RunId};
    use hexadob_study::claims::{Outcome, RunFacts};
    use nalgebra::{Matrix3, SMatrix};

    fn record(half: Half) -> RunRecord {
        let id = RunId::Preset {
            half,
            case: 3,
            mission: Mission::Hover,
        };
        let scenario = CampaignRun::new(id).unwrap().scenario;
        RunRecord {
            half,
            facts: RunFacts {
                name: id.to_string(),
                scenario: scenario.clone(),
                outcome: Outcome::Completed {
                    metrics: Metrics::default(),
                    vs_w: None,
                },
            },
            design: ControllerDesign::for_scenario(&scenario).unwrap(),
            v_true: nalgebra::Vector3::zeros(),
            delta_g: None,
        }
    }

    #[test]
    fn each_design_gets_log_frequency_panels_of_g_and_of_s_and_t() {
        let runs = [record(Half::Paper), record(Half::Tuned)];
        let figures = bode_figures(&runs);
        assert_eq!(figures.len(), 2);
        for f in &figures {
            assert_eq!(f.stem, format!("bode-{}", f.half.id()));
            assert_eq!(f.figure.panels.len(), 3);
            assert!(f.figure.panels.iter().all(|p| p.x_log && !p.y_log));
            assert_eq!(f.figure.panels[2].series.len(), 6);
            // |G(jg)| = 1/2 on each axis: −6.02 dB where ω = g (eq. 29).
            let run = runs.iter().find(|r| r.half == f.half).unwrap();
            for i in 0..3 {
                let g = run.design.observer_bandwidth_rad_s[i];
                let s = &f.figure.panels[0].series[i];
                let k =
                    s.x.iter()
                        .enumerate()
                        .min_by(|a, b| (a.1 / g).ln().abs().total_cmp(&(b.1 / g).ln().abs()))
                        .unwrap()
                        .0;
                let expected = db(g * g / (s.x[k] * s.x[k] + g * g));
                assert!((s.y[k] - expected).abs() < 1e-9, "{} {}", s.y[k], expected);
            }
        }
        // Only the designs whose Case 3 hover run is there.
        assert_eq!(bode_figures(&runs[1..]).len(), 1);
        assert!(bode_figures(&[]).is_empty());
    }

    #[test]
    fn s_is_the_inverse_return_difference_of_the_open_loop() {
        // S = (I + K(jωI − A)⁻¹B)⁻¹ with A = A_H + BK, against the I − T drawn.
        let run = record(Half::Tuned);
        let f = bode_figure(Half::Tuned, &run).unwrap();
        let d = &run.design;
        let c = |m: &SMatrix<f64, 9, 9>| m.map(|x| Complex::new(x, 0.0));
        let a = c(&(d.a_h + d.b * d.k));
        let (b, k) = (
            d.b.map(|x| Complex::new(x, 0.0)),
            d.k.map(|x| Complex::new(x, 0.0)),
        );
        let panel = &f.figure.panels[2];
        for idx in [0, 57, 199, 333, GRID_POINTS - 1] {
            let w = panel.series[0].x[idx];
            let jw = SMatrix::<Complex<f64>, 9, 9>::identity() * Complex::new(0.0, w);
            let l = k * (jw - a).try_inverse().unwrap() * b;
            let s = (Matrix3::identity() + l).try_inverse().unwrap();
            for i in 0..3 {
                let drawn = panel.series[2 * i].y[idx];
                assert!(
                    (drawn - db(s[(i, i)].norm())).abs() < 1e-6 * (1.0 + drawn.abs()),
                    "axis {i} at {w} rad/s: {drawn} dB against {} dB",
                    db(s[(i, i)].norm())
                );
            }
        }
    }
}
