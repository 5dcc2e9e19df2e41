//! Documents: one model, two writers, and what hexadob's reports say.
//!
//! | module | holds |
//! |---|---|
//! | [`document`] | the document model (headings, paragraphs, tables, figures, inline markup) |
//! | [`markdown`] | the model as Markdown, figures linked |
//! | [`html`] | the model as one self-contained HTML page, figures embedded |
//! | [`trace_buffer`] | a run's recorded samples as its figures need them, in bounded memory |
//! | [`run_figures`] | the figures of one run (attitude, errors, inputs, disturbance, rotors) |
//! | [`reproduce`] | the report of `hexadob reproduce`: section 5 beside the paper's claims |
//! | [`terminal`] | plain-text summaries for a terminal (a run's metrics table, a failure-boundary search's line) |
//! | [`airframe_summary`] | what `hexadob airframe` prints: a PX4 geometry's effectiveness matrix and `[airframe]` section |
//! | [`campaign`] | the report of a Monte Carlo campaign: failures, quantiles, CDFs, the worst runs with their replay scenarios |
//! | [`folder`] | the file layer: output folders written atomically with their manifest, capped input reads |
//! | [`care_summary`] | what `hexadob lqr` prints: S, K, closed-loop poles, residual and iterations of a CARE solution |
//! | [`bench_summary`] | what `hexadob bench` prints: the fastest timed run's steps/s and realtime factor, as text or JSON |
//! | [`design_summary`] | what `hexadob design` prints: K, poles, CARE residual, δ_G |
//!
//! The writers and builders return text, documents and figures; nothing here
//! prints. Only [`folder`] touches files: the output folders the command
//! writes into, and the input files it reads.
#![forbid(unsafe_code)]

pub mod airframe_summary;
pub mod bench_summary;
pub mod campaign;
pub mod care_summary;
pub mod design_summary;
pub mod document;
pub mod folder;
pub mod html;
pub mod markdown;
pub mod reproduce;
pub mod run_figures;
pub mod terminal;
pub mod trace_buffer;

pub use document::Document;
pub use trace_buffer::TraceBuffer;
