//! One module per subcommand.

pub mod bench;
pub mod lqr;
pub mod presets;
pub mod simulate;
