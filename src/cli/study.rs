//! `ibvessel study accuracy`: the hook into [`crate::study`].

use super::{CliError, StudyCommand};
use crate::study::{accuracy, run_dirs, AccuracyOptions, OUTPUT_FILES};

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
    check_outputs(&opts)?;
    super::output_folder(&opts.out, "--out")?;
    let report = accuracy(&opts).map_err(CliError::failed)?;
    for f in &report.files {
        println!("wrote {}", f.display());
    }
    Ok(0)
}

/// Every place the study writes, checked before the first of its runs: its three files and the
/// scene runs' folders under `runs/`.
fn check_outputs(opts: &AccuracyOptions) -> Result<(), CliError> {
    use super::output_paths as paths;
    paths::can_make_folder(&opts.out, "--out")?;
    for name in OUTPUT_FILES {
        paths::output_file(&opts.out.join(name), "--out")?;
    }
    let runs = opts.out.join("runs");
    if runs.exists() && !runs.is_dir() {
        return Err(CliError::input(format!(
            "{}: a file where the study's runs go (--out); move it away or choose another folder",
            runs.display()
        )));
    }
    run_dirs(opts)
        .iter()
        .try_for_each(|dir| paths::run_folder(dir, "--out"))
}
