//! Why a figure could not be rendered.

/// Why a figure could not be rendered. Every message names the output (a
/// file path given by the caller, or "SVG"/"PNG") and, where it
/// applies, the figure, panel and series.
#[derive(Debug, thiserror::Error)]
pub enum FigureError {
    /// The figure description cannot be drawn: no panels, a panel without
    /// series, x and y of different lengths, a bad size or grid.
    #[error("{output}: figure {figure:?}: {reason}")]
    Invalid {
        /// The file (or in-memory format) that was to be produced.
        output: String,
        /// The figure's title.
        figure: String,
        /// What is wrong, naming the panel and series.
        reason: String,
    },
    /// Drawing or encoding failed (font, backend or PNG encoder).
    #[error("{output}: figure {figure:?}: drawing failed: {reason}")]
    Draw {
        /// The file (or in-memory format) that was to be produced.
        output: String,
        /// The figure's title.
        figure: String,
        /// The underlying error message.
        reason: String,
    },
}
