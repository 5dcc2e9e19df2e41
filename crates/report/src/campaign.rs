//! `report.html` of a Monte Carlo campaign (issue 13), written by
//! `montecarlo` and, identically, by `merge`: the failure rate with its Wilson
//! interval, each metric's quantiles with their intervals, the empirical CDFs
//! of the worst axis's ultimate bound and rms error and of the saturation
//! share, and the worst runs with their seeds and the one-line `simulate`
//! that replays each.
//!
//! The worst runs are the diverged ones (earliest divergence first), then the
//! completed ones by their largest ultimate bound over the axes. Each gets
//! `replay/run-K.toml`, the run's complete scenario (its drawn values and
//! seeds, no dispersions: [`MonteCarlo::draw_from_seed`]), which a single
//! `hexadob simulate replay/run-K.toml` runs bit for bit as the campaign did.
//!
//! The caller reads the rows back from `runs.parquet` and hands them to
//! [`CampaignRows::add`], which keeps the [`WORST_RUNS`] worst, and hands
//! [`CampaignCdfs::select`] a source that reads the table again.
//! [`CampaignRows::report`] returns the page and the replay scenarios; the
//! caller writes them. Nothing in it depends on the wall time, so a merge
//! writes it byte for byte as the unsharded run does.
//!
//! ## Memory
//!
//! No per-run value is kept. Each CDF is drawn through at most [`CDF_POINTS`]
//! points, the values of ranks fixed by the number n of completed runs alone
//! ([`cdf_ranks`]); [`CampaignCdfs::select`] finds them exactly by radix
//! selection ([`hexadob_sim::rank_select`]) in eight reads of the rows, with
//! at most one 1 KiB histogram per rank (about 1 MB per CDF at n ≥ 1001),
//! whatever n. The worst runs are [`WORST_RUNS`] rows.

use crate::terminal::sig4;
use crate::Document;
use hexadob_plot::{render_svg, Color, Figure, FigureError, LineStyle, Panel, Series};
use hexadob_sim::monte_carlo::{MonteCarlo, RowMetrics};
use hexadob_sim::rank_select::{select_ranks, Selected};
use hexadob_sim::stats::{Interval, QuantileEstimate};
use hexadob_sim::{Scenario, SimError};
use hexadob_study::campaign_table::TableRow;
use hexadob_study::montecarlo::CampaignSummary;

/// Worst runs listed (and given a replay scenario).
pub const WORST_RUNS: usize = 5;

/// Most points drawn per CDF.
pub const CDF_POINTS: usize = 1001;

/// How bad a run was: diverged runs first (earlier is worse), then the
/// largest ultimate bound over the axes.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Badness {
    diverged_at_s: Option<f64>,
    ultimate_bound_deg: f64,
}

impl Badness {
    fn of(row: &TableRow) -> Self {
        Badness {
            diverged_at_s: row.diverged_at_s,
            ultimate_bound_deg: row.metrics.map_or(f64::NAN, |m| {
                m.ultimate_bound_deg
                    .iter()
                    .copied()
                    .fold(f64::MIN, f64::max)
            }),
        }
    }

    /// Whether `self` is worse than `other`.
    fn worse_than(&self, other: &Self) -> bool {
        match (self.diverged_at_s, other.diverged_at_s) {
            (Some(a), Some(b)) => a < b,
            (Some(_), None) => true,
            (None, Some(_)) => false,
            (None, None) => self.ultimate_bound_deg > other.ultimate_bound_deg,
        }
    }
}

/// The 1-based ranks the empirical CDF of n values is drawn through: at most
/// [`CDF_POINTS`], evenly spaced, the first and the last always among them
/// (rank (j·(n − 1)) div (points − 1) + 1 for j = 0 … points − 1).
pub fn cdf_ranks(n: u64) -> Vec<u64> {
    if n == 0 {
        return Vec::new();
    }
    let points = n.min(CDF_POINTS as u64);
    (0..points)
        .map(|j| {
            if points == 1 {
                n
            } else {
                j * (n - 1) / (points - 1) + 1
            }
        })
        .collect()
}

/// The empirical CDF of a channel selected at [`cdf_ranks`]: x = the value of
/// rank r, y = r / n.
fn cdf_of(s: &Selected) -> (Vec<f64>, Vec<f64>) {
    let n = s.count();
    cdf_ranks(n)
        .into_iter()
        .map(|r| {
            let x = s.rank(r).expect("each CDF rank was selected");
            (x, r as f64 / n as f64)
        })
        .unzip()
}

/// The worst axis's ultimate bound and rms error and the saturation share of
/// a completed run: the three CDFs' values. None is NaN (the axes' maxima
/// fold from `f64::MIN`; the share is a count over the steps).
fn cdf_values(m: &RowMetrics) -> [f64; 3] {
    let worst = |v: &[f64; 3]| v.iter().copied().fold(f64::MIN, f64::max);
    [
        worst(&m.ultimate_bound_deg),
        worst(&m.rms_err_deg),
        m.saturation_fraction,
    ]
}

/// The empirical CDFs the report draws, (x, y) each: the worst axis's
/// ultimate bound, the worst axis's rms error, the saturation share.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CampaignCdfs {
    curves: [(Vec<f64>, Vec<f64>); 3],
}

impl CampaignCdfs {
    /// The CDFs over the completed runs of a campaign. `metrics` reads them
    /// (any order), handing each completed run's figures to its visitor; it
    /// is called [`hexadob_sim::rank_select::PASSES`] times at most, and its
    /// error is the result's. The points are the same bits as sorting all
    /// the values and reading [`cdf_ranks`] off them (module doc, Memory).
    pub fn select<E, S>(mut metrics: S) -> Result<Self, E>
    where
        S: FnMut(&mut dyn FnMut(&RowMetrics)) -> Result<(), E>,
    {
        let selected = select_ranks(3, &cdf_ranks, |visit| {
            metrics(&mut |m| {
                for (i, x) in cdf_values(m).into_iter().enumerate() {
                    visit(i, x);
                }
            })
        })?;
        let mut curves = selected.iter().map(cdf_of);
        let mut next = || curves.next().unwrap_or_default();
        Ok(CampaignCdfs {
            curves: [next(), next(), next()],
        })
    }
}

fn interval_text(i: Option<Interval>) -> String {
    i.map_or("–".to_owned(), |i| {
        format!("[{}, {}]", sig4(i.low), sig4(i.high))
    })
}

fn quantile_text(q: &QuantileEstimate) -> String {
    format!("{} {}", sig4(q.value), interval_text(q.interval_95))
}

/// Why a campaign's report cannot be made.
#[derive(Debug, thiserror::Error)]
pub enum CampaignReportError {
    /// The CDF figure cannot be drawn.
    #[error("cannot draw the campaign's CDFs")]
    Figure(#[source] FigureError),
    /// The scenario's dispersions cannot be drawn.
    #[error("cannot draw the worst runs again")]
    Dispersion(#[source] SimError),
    /// A worst run cannot be drawn again.
    #[error("cannot draw run {run} again")]
    Draw {
        /// k.
        run: u64,
        /// Why.
        #[source]
        source: SimError,
    },
    /// A worst run's scenario cannot be encoded.
    #[error("cannot encode run {run}'s scenario")]
    Encode {
        /// k.
        run: u64,
        /// Why.
        #[source]
        source: SimError,
    },
}

/// `report.html` of a campaign and its replay scenarios.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignReport {
    /// The page.
    pub html: String,
    /// `replay/run-K.toml` of each worst run (path in the folder, text), in
    /// the table's order; the page links them.
    pub replays: Vec<(String, String)>,
    /// The empirical CDFs drawn on the page, for `cdf.svg` and `cdf.png`
    /// beside it (the figure's links); `None` when no run completed.
    pub figure: Option<Figure>,
}

/// The rows of a campaign, as the report keeps them: the worst runs.
#[derive(Debug, Clone, Default)]
pub struct CampaignRows {
    worst: Vec<(Badness, TableRow)>,
}

impl CampaignRows {
    /// No rows yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the next row (in run-index order).
    pub fn add(&mut self, row: TableRow) {
        let worst = &mut self.worst;
        let b = Badness::of(&row);
        // Keep the worst, in order; ties keep the lower run index first.
        let at = worst
            .iter()
            .position(|(w, _)| b.worse_than(w))
            .unwrap_or(worst.len());
        if at < WORST_RUNS {
            worst.insert(at, (b, row));
            worst.truncate(WORST_RUNS);
        }
    }

    /// The report of the campaign of `summary` with these rows and `cdfs`
    /// over the same rows. `scenario` is the folder's `scenario.toml` (series
    /// files under `series/`), `name` its display name.
    pub fn report(
        self,
        summary: &CampaignSummary,
        cdfs: CampaignCdfs,
        scenario: &Scenario,
        name: &str,
    ) -> Result<CampaignReport, CampaignReportError> {
        let CampaignRows { worst } = self;
        let [ub, rms, sat] = cdfs.curves;
        let mut doc = Document::default();
        doc.heading(1, format!("Monte Carlo campaign: {name}"), "campaign");
        let s = &summary.settings;
        doc.para(format!(
            "{} runs of `{name}`, seed {}, scenario SHA-256 `{}`, hexadob {}. Run k depends on (seed, k) alone.",
            s.runs, s.seed, summary.scenario_sha256, summary.version
        ));
        doc.heading(2, "Failures", "failures");
        let p = summary.failure_probability.map_or("–".to_owned(), sig4);
        doc.table(
            vec![
                "runs".into(),
                "failed".into(),
                "failure probability".into(),
                "95 % Wilson interval".into(),
                "diverged".into(),
            ],
            vec![vec![
                summary.runs.to_string(),
                summary.failures.to_string(),
                p,
                interval_text(summary.failure_wilson_95),
                summary.diverged.to_string(),
            ]],
        );
        let f = &scenario.failure;
        doc.para(format!(
            "A run fails (`[failure]`) when it diverges, its ultimate bound exceeds {}° on some axis, or its mixer saturates in more than {} % of its steps.",
            sig4(f.max_ultimate_bound_deg),
            sig4(f.max_saturation_percent)
        ));
        doc.heading(2, "Metrics over the completed runs", "metrics");
        doc.para("p95 and p99 with their distribution-free 95 % order-statistic intervals (– where the runs are too few for one).");
        let rows = summary
            .metrics
            .iter()
            .map(|m| match &m.summary {
                Some(q) => vec![
                    format!("`{}`", m.name),
                    q.count.to_string(),
                    sig4(q.p50),
                    quantile_text(&q.p95),
                    quantile_text(&q.p99),
                    sig4(q.max),
                ],
                None => vec![
                    format!("`{}`", m.name),
                    "0".into(),
                    "–".into(),
                    "–".into(),
                    "–".into(),
                    "–".into(),
                ],
            })
            .collect();
        doc.table(
            ["metric", "runs", "p50", "p95 [95 %]", "p99 [95 %]", "max"]
                .map(str::to_owned)
                .to_vec(),
            rows,
        );

        doc.heading(2, "Distributions", "distributions");
        let panel =
            |title: &str, x_label: &str, (x, y): (Vec<f64>, Vec<f64>), limit: Option<f64>| {
                let mut p = Panel::new(title, x_label, "fraction of runs ≤ x")
                    .with_series(Series::new("", x, y, LineStyle::solid(Color::Blue)));
                if let Some(l) = limit.filter(|l| l.is_finite()) {
                    p = p.with_series(Series::new(
                        "failure limit",
                        vec![l, l],
                        vec![0.0, 1.0],
                        LineStyle::dashed(Color::Red),
                    ));
                }
                p
            };
        let figure = Figure::new(
            "Empirical CDFs over the completed runs",
            1,
            vec![
                panel(
                    "Ultimate bound, worst axis",
                    "deg",
                    ub,
                    Some(f.max_ultimate_bound_deg),
                ),
                panel("Rms error, worst axis", "deg", rms, None),
                panel(
                    "Saturation share",
                    "fraction of steps",
                    sat,
                    Some(f.max_saturation_percent / 100.0),
                ),
            ],
        );
        let drawn = summary.runs > summary.diverged;
        if drawn {
            let svg = render_svg(&figure).map_err(CampaignReportError::Figure)?;
            doc.figure(
                "Empirical CDFs of the worst axis's ultimate bound and rms error and of the saturation share (dashed: the failure limit).",
                "cdf",
                svg,
            );
        } else {
            doc.para("No run completed: no distribution to draw.");
        }

        doc.heading(2, "Worst runs", "worst");
        doc.para("Diverged runs first (earliest first), then by the largest ultimate bound over the axes. Each replays as one `simulate` of its complete scenario, written beside this report.");
        let mc = MonteCarlo::new(scenario, s.seed).map_err(CampaignReportError::Dispersion)?;
        let mut table = Vec::new();
        let mut commands = Vec::new();
        let mut replays = Vec::new();
        for (b, row) in &worst {
            let k = row.run_index;
            let mut draw = mc
                .draw_from_seed(k, row.seed)
                .map_err(|source| CampaignReportError::Draw { run: k, source })?;
            // The replay scenario lives in replay/: its series are in ../series/.
            for spec in &mut draw.scenario.disturbance.series {
                spec.file = format!("../{}", spec.file);
            }
            let rel = format!("replay/run-{k}.toml");
            let text = draw
                .scenario
                .to_toml_string()
                .map_err(|source| CampaignReportError::Encode { run: k, source })?;
            let outcome = match b.diverged_at_s {
                Some(t) => format!("diverged at {} s", sig4(t)),
                None => format!("ultimate bound {}°", sig4(b.ultimate_bound_deg)),
            };
            table.push(vec![
                k.to_string(),
                row.seed.to_string(),
                outcome,
                if row.failed { "yes" } else { "no" }.to_owned(),
                format!("[{rel}]({rel})"),
            ]);
            commands.push(format!("hexadob simulate {rel} --out run-{k}"));
            replays.push((rel, text));
        }
        doc.table(
            ["run", "seed", "outcome", "failed", "scenario"]
                .map(str::to_owned)
                .to_vec(),
            table,
        );
        if !commands.is_empty() {
            doc.para("Replay, from this folder:");
            doc.code(commands.join("\n"));
        }
        let html = crate::html::render(&doc, &format!("Monte Carlo campaign: {name}"));
        Ok(CampaignReport {
            html,
            replays,
            figure: drawn.then_some(figure),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use proptest::prelude::*;

    /// The plain reference: all values sorted, the ranks of [`cdf_ranks`]
    /// read off them (the report's CDFs before selection).
    fn cdf_points(values: &mut [f64]) -> (Vec<f64>, Vec<f64>) {
        values.sort_by(f64::total_cmp);
        let n = values.len();
        cdf_ranks(n as u64)
            .into_iter()
            .map(|r| (values[r as usize - 1], r as f64 / n as f64))
            .unzip()
    }

    /// The CDFs selected from completed runs whose three figures are `v`.
    fn selected(v: &[[f64; 3]]) -> CampaignCdfs {
        let mut reads = 0;
        let cdfs = CampaignCdfs::select::<(), _>(|visit| {
            reads += 1;
            for &[ub, rms, sat] in v {
                visit(&RowMetrics {
                    // The worst axis is the one the CDF draws.
                    ultimate_bound_deg: [ub - 1.0, ub, f64::MIN],
                    rms_err_deg: [rms, rms, rms],
                    max_abs_err_deg: [f64::NAN; 3],
                    saturation_fraction: sat,
                });
            }
            Ok(())
        })
        .unwrap();
        assert!(reads <= hexadob_sim::rank_select::PASSES);
        cdfs
    }

    /// Bit for bit, since PartialEq would equate 0.0 and −0.0.
    fn bits(c: &(Vec<f64>, Vec<f64>)) -> (Vec<u64>, Vec<u64>) {
        let b = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect();
        (b(&c.0), b(&c.1))
    }

    fn same_as_sorting(v: &[[f64; 3]]) {
        let cdfs = selected(v);
        for (channel, curve) in cdfs.curves.iter().enumerate() {
            let mut values: Vec<f64> = v.iter().map(|r| r[channel]).collect();
            assert_eq!(bits(curve), bits(&cdf_points(&mut values)), "{channel}");
        }
    }

    #[test]
    fn the_cdf_has_the_first_and_last_values_and_at_most_its_points() {
        assert_eq!(cdf_ranks(3), vec![1, 2, 3]);
        assert_eq!(cdf_ranks(1), vec![1]);
        assert!(cdf_ranks(0).is_empty());
        let r = cdf_ranks(5000);
        assert_eq!(r.len(), CDF_POINTS);
        assert_eq!((r[0], r[CDF_POINTS - 1]), (1, 5000));
        // Evenly spaced ranks: 1 + j·4999/1000 rounded down.
        assert_eq!(r[500], 2500);
        assert!(r.windows(2).all(|w| w[0] < w[1]));

        let three = selected(&[[3.0, 0.3, 0.03], [1.0, 0.1, 0.01], [2.0, 0.2, 0.02]]);
        assert_eq!(
            three.curves[0],
            (vec![1.0, 2.0, 3.0], vec![1.0 / 3.0, 2.0 / 3.0, 1.0])
        );
        assert_eq!(three.curves[1].0, vec![0.1, 0.2, 0.3]);
        assert_eq!(three.curves[2].0, vec![0.01, 0.02, 0.03]);
        let many: Vec<[f64; 3]> = (0..5000).rev().map(|i| [f64::from(i); 3]).collect();
        let (x, y) = &selected(&many).curves[0];
        assert_eq!(x.len(), CDF_POINTS);
        assert_eq!((x[0], y[0]), (0.0, 1.0 / 5000.0));
        assert_eq!((x[CDF_POINTS - 1], y[CDF_POINTS - 1]), (4999.0, 1.0));
        assert_eq!(x[500], 2499.0);
        assert_eq!(selected(&[]), CampaignCdfs::default());
        assert_eq!(
            selected(&[[7.0, 8.0, 0.5]]).curves[0],
            (vec![7.0], vec![1.0])
        );
    }

    #[test]
    fn selection_equals_sorting_with_ties_signed_zeros_and_many_runs() {
        same_as_sorting(&[]);
        same_as_sorting(&[[-0.0, 0.0, 0.0]]);
        same_as_sorting(&[[2.0, -0.0, 1.0]; 7]);
        let ties: Vec<[f64; 3]> = (0..3000)
            .map(|i| {
                let t = f64::from(i % 7);
                [t, -t, if i % 2 == 0 { 0.0 } else { -0.0 }]
            })
            .collect();
        same_as_sorting(&ties);
        // n = 1001, 1002 and 2001: all ranks, and the even spacing's rounding.
        for n in [1001, 1002, 2001] {
            let v: Vec<[f64; 3]> = (0..n)
                .map(|i| {
                    let x = f64::from(i * 7919 % n);
                    [x, 1.0 / (1.0 + x), x * 1e-3]
                })
                .collect();
            same_as_sorting(&v);
        }
    }

    proptest! {
        #[test]
        fn selection_equals_sorting(
            v in proptest::collection::vec(
                prop_oneof![
                    (-3i8..4).prop_map(f64::from),
                    -1e6f64..1e6,
                    Just(f64::INFINITY),
                    Just(-0.0),
                ].prop_flat_map(|a| (Just(a), -5.0f64..5.0, 0.0f64..=1.0))
                 .prop_map(|(a, b, c)| [a, b, c]),
                0..2500,
            ),
        ) {
            same_as_sorting(&v);
        }
    }

    #[test]
    fn diverged_runs_are_worst_earliest_first_then_the_largest_bound() {
        let d = |t| Badness {
            diverged_at_s: Some(t),
            ultimate_bound_deg: f64::NAN,
        };
        let c = |u| Badness {
            diverged_at_s: None,
            ultimate_bound_deg: u,
        };
        assert!(d(1.0).worse_than(&d(2.0)));
        assert!(!d(2.0).worse_than(&d(1.0)));
        assert!(!d(1.0).worse_than(&d(1.0)));
        assert!(d(9.0).worse_than(&c(1e9)));
        assert!(!c(1e9).worse_than(&d(9.0)));
        assert!(c(2.0).worse_than(&c(1.0)));
        assert!(!c(1.0).worse_than(&c(2.0)));
        assert!(!c(1.0).worse_than(&c(1.0)));
    }
}
