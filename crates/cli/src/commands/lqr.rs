//! `hexadob lqr --system FILE.json [--json]` (work in progress).

use clap::Args;

/// Arguments of `hexadob lqr`.
#[derive(Debug, Args)]
pub struct LqrArgs {
    /// JSON file holding {"a": [[..]], "b": [[..]], "q": [[..]], "r": [[..]]}.
    #[arg(long)]
    pub system: std::path::PathBuf,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// Runs `hexadob lqr`.
pub fn run(args: &LqrArgs) -> anyhow::Result<()> {
    Err(crate::exit::bad_input(format!(
        "{}: the lqr command is not built yet",
        args.system.display()
    )))
}
