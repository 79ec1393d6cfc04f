//! `ibvessel study accuracy`: the hook into [`crate::study`].

use super::{CliError, StudyCommand};
use crate::study::{accuracy, AccuracyOptions};

pub fn study(cmd: &StudyCommand) -> Result<u8, CliError> {
    let StudyCommand::Accuracy(args) = cmd;
    let mut command = String::from("ibvessel study accuracy");
    if args.quick {
        command.push_str(" --quick");
    }
    if let Some(j) = args.jobs {
        command.push_str(&format!(" --jobs {j}"));
        super::threads::warn_oversubscribed("--jobs", j);
    }
    let opts = AccuracyOptions {
        quick: args.quick,
        out: args.out.clone(),
        jobs: args.jobs.unwrap_or_else(super::threads::cores),
        verbose: !args.quiet,
        command,
    };
    super::output_folder(&opts.out, "--out")?;
    let report = accuracy(&opts).map_err(CliError::failed)?;
    for f in &report.files {
        println!("wrote {}", f.display());
    }
    Ok(0)
}
