//! The report of `hexadob reproduce`: the paper's section 5 as this
//! implementation produces it, beside what the paper claims.
//!
//! | module | holds |
//! |---|---|
//! | [`claims`] | the claims of section 5, their criteria and verdicts |
//! | [`content`] | the report's text, tables and figures, built from the runs |
//! | [`document`] | the document model shared by both renderings |
//! | [`markdown`] | `report.md` |
//! | [`html`] | `report.html`, self-contained |
//! | [`paper_figures`] | the figures in the paper's layout (Figs. 5–18) |
//! | [`vs_w`] | Δ̂ against w, accumulated as the samples stream past |
//!
//! (This directory is loaded with a `#[path]` attribute from `main.rs`
//! because `src/report.rs`, the terminal tables of `simulate`, holds the
//! module name `report`.)

pub mod claims;
pub mod content;
pub mod document;
pub mod html;
pub mod markdown;
pub mod paper_figures;
pub mod vs_w;
