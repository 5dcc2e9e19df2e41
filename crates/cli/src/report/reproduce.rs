//! The report of `hexadob reproduce`: the paper's section 5 as this
//! implementation produces it, beside what the paper claims (the claims,
//! their criteria and verdicts are `hexadob_study::claims`; the document
//! model and its Markdown and HTML writers are `hexadob-report`).
//!
//! | module | holds |
//! |---|---|
//! | [`content`] | the report's text, tables and figures, built from the runs |
//! | `parameters` | its parameter section: Tables 1–2 as run, K, poles, δ_G |
//! | [`paper_figures`] | the figures in the paper's layout (Figs. 5–18) |
//!
//! (This directory is loaded with a `#[path]` attribute from `main.rs`
//! because `src/report.rs`, the terminal tables of `simulate`, holds the
//! module name `report`.)

pub mod content;
pub mod paper_figures;
mod parameters;
