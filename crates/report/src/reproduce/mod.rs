//! The report of `hexadob reproduce`: the paper's section 5 as this
//! implementation produces it, beside what the paper claims (the claims,
//! their criteria and verdicts are `hexadob_study::claims`; the document
//! model and its Markdown and HTML writers are this crate's).
//!
//! | module | holds |
//! |---|---|
//! | [`content`] | the report's text, tables and figures, built from the runs; `claims.json` |
//! | `gains_alone` | the tuned controller on the paper's Case 3 scenario, and every field the tuned runs change |
//! | [`bode`] | Bode plots of G(s) per axis and of the loop's |S|, |T| |
//! | `authority` | the paper runs' inputs beside what six real rotors give |
//! | `parameters` | its parameter section: Tables 1–2 as run, K, poles, δ_G |
//! | [`paper_figures`] | the figures in the paper's layout (Figs. 5–18) |
//! | [`summary`] | the verdicts in a few lines for the terminal |

mod authority;
pub mod bode;
pub mod content;
mod gains_alone;
pub mod paper_figures;
mod parameters;
pub mod summary;

pub use content::{build, claims_json, runs_wall_text, RenderedFigure, ReportInput, RunRecord};
pub use paper_figures::PaperFigure;
pub use summary::terminal_summary;
