//! Progress bars on stderr, drawn only when stderr is a terminal (tests and
//! pipes see nothing).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal as _;

/// Resolution of a fraction-done bar.
const TICKS: u64 = 1000;

/// A bar for a task reporting its fraction done in [0, 1] (see
/// [`set_fraction`]); hidden unless stderr is a terminal.
pub fn fraction_bar(message: impl Into<String>) -> ProgressBar {
    let target = if std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    };
    let bar = ProgressBar::with_draw_target(Some(TICKS), target);
    let style = ProgressStyle::with_template("{msg} [{wide_bar}] {percent:>3}% eta {eta}")
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
    bar.set_style(style);
    bar.set_message(message.into());
    bar
}

/// Moves `bar` to `fraction` (clamped to [0, 1]) of the way.
pub fn set_fraction(bar: &ProgressBar, fraction: f64) {
    let f = if fraction.is_nan() {
        0.0
    } else {
        fraction.clamp(0.0, 1.0)
    };
    bar.set_position((f * TICKS as f64).round() as u64);
}
