//! Mapping of errors to the documented exit codes.

use std::fmt;

/// Exit code of a run that failed (diverged, or output could not be written).
pub const EXIT_FAILED: u8 = 1;
/// Exit code for bad input or usage.
pub const EXIT_BAD_INPUT: u8 = 2;

/// Marks an error as caused by the user's input: it maps to exit code 2.
#[derive(Debug)]
pub struct BadInput(pub String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// Wraps any displayable error as bad input (exit code 2).
pub fn bad_input<E: fmt::Display>(e: E) -> anyhow::Error {
    anyhow::Error::new(BadInput(e.to_string()))
}

/// Bad input that keeps its error's source chain: displays as the error
/// itself, its sources follow.
#[derive(Debug)]
pub struct BadInputError(Box<dyn std::error::Error + Send + Sync>);

impl fmt::Display for BadInputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for BadInputError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        self.0.source()
    }
}

/// Marks a library error as bad input (exit code 2), keeping its sources.
pub fn bad_input_error<E: std::error::Error + Send + Sync + 'static>(e: E) -> anyhow::Error {
    anyhow::Error::new(BadInputError(Box::new(e)))
}

/// The exit code for an error: 2 when any error in its chain is bad input, else 1.
pub fn code_for(e: &anyhow::Error) -> u8 {
    if e.chain()
        .any(|c| c.is::<BadInput>() || c.is::<BadInputError>())
    {
        EXIT_BAD_INPUT
    } else {
        EXIT_FAILED
    }
}
