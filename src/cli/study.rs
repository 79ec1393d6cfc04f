//! `ibvessel study accuracy`: the hook into [`crate::study`].

use super::{CliError, StudyCommand};
use crate::study::{accuracy, AccuracyOptions};

pub fn study(cmd: &StudyCommand) -> Result<u8, CliError> {
    let StudyCommand::Accuracy(args) = cmd;
    let available = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut command = String::from("ibvessel study accuracy");
    if args.quick {
        command.push_str(" --quick");
    }
    if let Some(j) = args.jobs {
        command.push_str(&format!(" --jobs {j}"));
    }
    let opts = AccuracyOptions {
        quick: args.quick,
        out: args.out.clone(),
        jobs: args.jobs.map_or(available, usize::from),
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
