//! Documents: one model, two writers.
//!
//! | module | holds |
//! |---|---|
//! | [`document`] | the document model (headings, paragraphs, tables, figures, inline markup) |
//! | [`markdown`] | the model as Markdown, figures linked |
//! | [`html`] | the model as one self-contained HTML page, figures embedded |
//!
//! The writers return text; the caller writes the files.
#![forbid(unsafe_code)]

pub mod document;
pub mod html;
pub mod markdown;

pub use document::Document;
