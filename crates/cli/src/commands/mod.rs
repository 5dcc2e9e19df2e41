//! One module per subcommand.

pub mod lqr;
