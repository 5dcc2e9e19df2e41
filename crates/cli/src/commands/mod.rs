//! One module per subcommand.

pub mod airframe;
pub mod bench;
pub mod design;
pub mod lqr;
pub mod merge;
pub mod montecarlo;
pub mod presets;
pub mod reproduce;
pub mod simulate;
