//! The cluster side of `ibvessel sweep`: `--emit-slurm` writes the resolved scenes, a
//! manifest and a Slurm job array; `--collect` gathers the finished run folders into the same
//! `sweep.csv` (docs/sweep.md).

use super::*;
use serde::{Deserialize, Serialize};

/// `DIR/sweep.json`: what `--collect` needs to rebuild the table.
#[derive(Debug, Serialize, Deserialize)]
struct Manifest {
    format: String,
    /// The scene file as given (`<default>` for the embedded scene).
    scene: String,
    /// The `--set` overrides common to all variants.
    sets: Vec<String>,
    /// The varied keys, in `--vary` order.
    keys: Vec<String>,
    variants: Vec<ManifestVariant>,
}

#[derive(Debug, Serialize, Deserialize)]
struct ManifestVariant {
    /// Folder and scene file name.
    name: String,
    /// One value per key, as typed.
    values: Vec<String>,
}

/// The resolved scene for the cluster: `ibvessel run`'s serialisation of the scene (input
/// files by the absolute paths the validated model read), with its name fixed (the file stem
/// would otherwise become the name).
pub(super) fn emitted_scene(model: &Model) -> Result<String, String> {
    let mut scene: Scene = model.written_scene();
    scene.name = Some(model.name.clone());
    toml::to_string(&scene).map_err(|e| format!("the resolved scene could not be written: {e}"))
}

/// `ibvessel sweep --emit-slurm DIR`: the resolved scenes, `variants.txt`, the job-array
/// script and the manifest `--collect` reads.
pub(super) fn emit_slurm(dir: &Path, args: &SweepArgs, plan: &Plan) -> Result<u8, CliError> {
    let (base, keys, variants, models) = (&plan.base, &plan.keys, &plan.variants, &plan.models);
    if dir.join("sweep.json").exists() {
        return Err(CliError::input(format!(
            "{} already holds a sweep (sweep.json); choose another folder or remove it",
            dir.display()
        )));
    }
    if let Some(scene) = args.scene.as_deref() {
        // The scene would be overwritten by a resolved variant or the sweep's own files.
        let mut outputs: Vec<PathBuf> = variants
            .iter()
            .map(|v| dir.join("scenes").join(format!("{}.toml", v.name)))
            .collect();
        outputs.extend(["variants.txt", "sweep.slurm", "sweep.json"].map(|n| dir.join(n)));
        for output in &outputs {
            super::super::output_paths::keeps_input_as(scene, output, "--emit-slurm")?;
        }
    }
    super::super::output_folder(dir, "--emit-slurm")?;
    let io = |p: &Path, e: std::io::Error| {
        CliError::failed(format!("cannot write {}: {e}", p.display()))
    };
    let scenes = dir.join("scenes");
    let logs = dir.join("logs");
    for d in [&scenes, &logs] {
        std::fs::create_dir_all(d).map_err(|e| io(d, e))?;
    }
    let abs = std::fs::canonicalize(dir).map_err(|e| io(dir, e))?;
    for (v, m) in variants.iter().zip(models) {
        let path = scenes.join(format!("{}.toml", v.name));
        let text = emitted_scene(m).map_err(CliError::failed)?;
        std::fs::write(&path, text).map_err(|e| io(&path, e))?;
    }
    let list: String = variants.iter().map(|v| format!("{}\n", v.name)).collect();
    let path = dir.join("variants.txt");
    std::fs::write(&path, list).map_err(|e| io(&path, e))?;

    let binary = match std::env::var_os("IBVESSEL") {
        Some(b) if !b.is_empty() => PathBuf::from(b),
        _ => std::env::current_exe()
            .and_then(std::fs::canonicalize)
            .map_err(|e| {
                CliError::failed(format!("cannot find the path of this executable: {e}"))
            })?,
    };
    let path = dir.join("sweep.slurm");
    let script = slurm_script(&abs, &binary, &base.name, keys, variants.len());
    std::fs::write(&path, script).map_err(|e| io(&path, e))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755));
    }

    let manifest = Manifest {
        format: MANIFEST_FORMAT.into(),
        scene: base.origin.clone(),
        sets: args.set.clone(),
        keys: keys.to_vec(),
        variants: variants
            .iter()
            .map(|v| ManifestVariant {
                name: v.name.clone(),
                values: v.values.clone(),
            })
            .collect(),
    };
    let path = dir.join("sweep.json");
    let json = serde_json::to_string_pretty(&manifest).unwrap_or_default();
    crate::output::write_atomic(&path, json.as_bytes()).map_err(|e| io(&path, e))?;
    if !args.quiet {
        crate::say_stderr!(
            "ibvessel sweep: {} scenes in {}; submit with `sbatch {}`, then `ibvessel sweep --collect {}`",
            variants.len(),
            scenes.display(),
            abs.join("sweep.slurm").display(),
            dir.display()
        );
    }
    Ok(0)
}

/// A word for bash: single-quoted.
fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// The job-array script: task i runs line i + 1 of `variants.txt`.
fn slurm_script(dir: &Path, binary: &Path, name: &str, keys: &[String], n: usize) -> String {
    let dir_text = dir.display().to_string();
    // #SBATCH lines are not shell: a path with blanks or % cannot be given there, and Slurm
    // then writes its logs into the submission folder.
    let output = if dir_text.contains(|c: char| c.is_whitespace() || c == '%') {
        String::new()
    } else {
        format!("#SBATCH --output={dir_text}/logs/%A_%a.out\n")
    };
    let job = sanitise(&format!("ibvessel-{name}"));
    format!(
        r#"#!/bin/bash
# ibvessel sweep of {name} over {keys}: {n} variants, one Slurm array task each.
# Written by `ibvessel sweep --emit-slurm`. Submit with `sbatch sweep.slurm`; when the tasks
# are done, `ibvessel sweep --collect <this folder>` writes sweep.csv. Without Slurm, run a
# task by hand: SLURM_ARRAY_TASK_ID=0 bash sweep.slurm
#SBATCH --job-name={job}
#SBATCH --array=0-{last}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --requeue
{output}
set -u
sweep_dir={dir}
default_ibvessel={binary}
ibvessel="${{IBVESSEL:-$default_ibvessel}}"

task="${{SLURM_ARRAY_TASK_ID:-}}"
case "$task" in
    '' | *[!0-9]*)
        echo "sweep.slurm: SLURM_ARRAY_TASK_ID must be a variant index, 0 to {last} (got '$task')" >&2
        exit 2
        ;;
esac
variant="$(sed -n "$((10#$task + 1))p" "$sweep_dir/variants.txt")"
if [ -z "$variant" ]; then
    echo "sweep.slurm: no variant $task in $sweep_dir/variants.txt" >&2
    exit 2
fi

out="$sweep_dir/runs/$variant"
mkdir -p "$out" || exit 1
# Requeue-friendly: a task stopped at its time limit (SIGTERM: the run writes a checkpoint and
# exits 143) or killed continues from its newest checkpoint when it runs again; a finished or
# unstable run starts afresh.
if ls "$out"/checkpoints/step_*.ckpt > /dev/null 2>&1 &&
    ! grep -qE '"status": "(ok|unstable)"' "$out/summary.json" 2> /dev/null; then
    command=(run --resume "$out")
else
    command=(run "$sweep_dir/scenes/$variant.toml" --out "$out")
fi
rm -f "$out/summary.json" "$out/exit_code"
status=0
"$ibvessel" "${{command[@]}}" --quiet \
    --threads "${{SLURM_CPUS_PER_TASK:-1}}" 2> "$out/run.log" || status=$?
cat "$out/run.log" >&2
echo "$status" > "$out/exit_code"
exit "$status"
"#,
        keys = keys.join(", "),
        last = n.saturating_sub(1),
        dir = shell_quote(&dir_text),
        binary = shell_quote(&binary.display().to_string()),
    )
}

/// `ibvessel sweep --collect DIR`.
pub(super) fn collect(dir: &Path, quiet: bool) -> Result<u8, CliError> {
    let path = dir.join("sweep.json");
    let text = crate::input_file::read_text(&path).map_err(|e| {
        CliError::input(format!(
            "{}: cannot read the sweep manifest ({e}); --collect takes the folder given to --emit-slurm",
            path.display()
        ))
    })?;
    let manifest: Manifest = serde_json::from_str(&text)
        .map_err(|e| CliError::input(format!("{}: not a sweep manifest: {e}", path.display())))?;
    if manifest.format != MANIFEST_FORMAT {
        return Err(CliError::input(format!(
            "{}: format \"{}\", expected \"{MANIFEST_FORMAT}\"",
            path.display(),
            manifest.format
        )));
    }
    for v in &manifest.variants {
        if v.values.len() != manifest.keys.len() {
            return Err(CliError::input(format!(
                "{}: variant {} has {} values for {} keys",
                path.display(),
                v.name,
                v.values.len(),
                manifest.keys.len()
            )));
        }
        if !crate::output::folder::is_folder_name(&v.name) {
            return Err(CliError::input(format!(
                "{}: \"{}\" is not a variant folder name",
                path.display(),
                v.name
            )));
        }
    }
    let rows: Vec<Row> = manifest
        .variants
        .iter()
        .map(|v| {
            let run = dir.join("runs").join(&v.name);
            let (status, summary, why) = collected(&run);
            match why {
                // A broken result is an error of that variant: shown even when quiet.
                Some(why) => crate::say_stderr!("ibvessel sweep: {}: failed: {why}", v.name),
                None if status != Status::Ok && !quiet => {
                    crate::say_stderr!("ibvessel sweep: {}: {}", v.name, status.as_str())
                }
                None => {}
            }
            Row {
                values: v.values.clone(),
                status,
                summary,
                dir: format!("runs/{}", v.name),
            }
        })
        .collect();
    finish(&dir.join("sweep.csv"), &manifest.keys, &rows, quiet)
}

/// What a summary's `status` says of how its run ended; `Err` for a summary without one or
/// with a status no run writes (taken as `ok` until the nineteenth session: `{"steps": 10}`
/// collected as a finished run).
fn status_of(summary: &serde_json::Value) -> Result<Status, String> {
    match summary.get("status") {
        Some(serde_json::Value::String(s)) => match s.as_str() {
            "ok" => Ok(Status::Ok),
            "unstable" => Ok(Status::Unstable),
            "interrupted" => Ok(Status::Interrupted),
            other => Err(format!(
                "not a run summary: status \"{other}\" (a run writes \"ok\", \"unstable\" or \"interrupted\")"
            )),
        },
        Some(other) => Err(format!("not a run summary: status {other} is not a string")),
        None => Err("not a run summary: it has no `status`".into()),
    }
}

/// The outcome of one task from what it left in its folder, and for a `summary.json` that
/// cannot be read or parsed (a task killed while it was written, a full disk) why, naming
/// the file: the row is then `failed`.
fn collected(run: &Path) -> (Status, Option<serde_json::Value>, Option<String>) {
    let path = crate::output::RunFolder::new(run).summary();
    let broken = |why: String| {
        let why = format!("{}: {why}", path.display());
        (Status::Failed, None, Some(why))
    };
    match crate::input_file::read_text(&path) {
        Ok(text) => match serde_json::from_str::<serde_json::Value>(&text) {
            Ok(summary) if !summary.is_object() => {
                broken("not a run summary (expected a JSON object)".into())
            }
            Ok(summary) => match status_of(&summary) {
                Ok(Status::Ok) => (Status::Ok, Some(summary), None),
                Ok(other) => (other, None, None),
                Err(why) => broken(why),
            },
            Err(e) => broken(format!("cannot parse the run summary: {e}")),
        },
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            broken(format!("cannot read the run summary: {e}"))
        }
        Err(_) => (ended_without_summary(run), None, None),
    }
}

/// A task that left no `summary.json`: `missing` until its `exit_code` is written, then
/// `unstable` when its `run.log` says so, else `failed`.
fn ended_without_summary(run: &Path) -> Status {
    if crate::input_file::read_text(run.join("exit_code")).is_err() {
        return Status::Missing;
    }
    let log = crate::input_file::read_text(run.join("run.log")).unwrap_or_default();
    if log.contains(UNSTABLE_MARKER) {
        Status::Unstable
    } else {
        Status::Failed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unstable_summary_is_collected_as_unstable() {
        let dir = tempfile::tempdir().unwrap();
        let summary = crate::output::RunFolder::new(dir.path()).summary();
        std::fs::write(
            &summary,
            r#"{"status": "unstable", "failure": {"guard": "cfl"}}"#,
        )
        .unwrap();
        assert!(collected(dir.path()).0 == Status::Unstable);
        std::fs::write(&summary, r#"{"status": "ok", "steps": 3}"#).unwrap();
        assert!(collected(dir.path()).0 == Status::Ok);
    }
}
