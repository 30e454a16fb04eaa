//! `fit|abstract --manifest FILE --shard i/n --out results.jsonl`: a dataset, or one worker's
//! share of it, with one JSON line per input, resumable (`supershape_batch` does the work).

use anyhow::{bail, Result};
use clap::Args;
use std::path::{Path, PathBuf};
use supershape_batch::{inputs_in_tree, read_manifest, run, Job, Shard};

/// The dataset options shared by `fit` and `abstract`.
#[derive(Args, Debug, Default)]
pub struct DatasetArgs {
    /// A file listing the inputs, one path per line (relative to the manifest; `#` comments).
    #[arg(long, value_name = "FILE")]
    pub manifest: Option<PathBuf>,
    /// Do share I of N of the inputs (those at positions k with k mod N = I, 0-based), as one
    /// task of a Slurm array: `--shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT`.
    #[arg(long, value_name = "I/N", requires = "out")]
    pub shard: Option<String>,
    /// Append one JSON line per input (`{"file", <fit document>}` or `{"file", "error"}`) to
    /// this file; inputs it already holds are skipped, so a stopped run resumes.
    #[arg(long, value_name = "FILE.jsonl")]
    pub out: Option<PathBuf>,
}

impl DatasetArgs {
    /// Whether the command runs over a dataset into a results file.
    pub fn is_batch(&self) -> bool {
        self.manifest.is_some() || self.out.is_some()
    }
}

/// Runs `job` over the manifest's inputs, or the folder tree `input`, into `--out`.
pub fn run_dataset(input: Option<&Path>, args: &DatasetArgs, job: &Job, json: bool) -> Result<()> {
    let Some(out) = args.out.as_deref() else { bail!("--manifest needs --out FILE.jsonl for the results") };
    let inputs = match (args.manifest.as_deref(), input) {
        (Some(manifest), None) => read_manifest(manifest)?,
        (None, Some(dir)) if dir.is_dir() => inputs_in_tree(dir)?,
        (None, Some(file)) => vec![file.to_path_buf()],
        (Some(_), Some(_)) => bail!("give INPUT or --manifest, not both"),
        (None, None) => bail!("give INPUT (a file or folder) or --manifest"),
    };
    let shard = args.shard.as_deref().map(str::parse).transpose()?.unwrap_or(Shard::ALL);
    let mine = shard.select(&inputs);
    let bar = crate::recover::progress(mine.len());
    let summary = run(&mine, job, out, &|_| bar.inc(1));
    bar.finish_and_clear();
    let summary = summary?;
    if json {
        crate::print_json(&serde_json::json!({"summary": summary, "shard": format!("{}/{}", shard.index, shard.count), "out": out}));
    } else {
        println!(
            "shard {}/{}: {} inputs, {} done now ({} with errors), {} already in {}",
            shard.index,
            shard.count,
            summary.total,
            summary.succeeded + summary.failed,
            summary.failed,
            summary.skipped,
            out.display()
        );
    }
    Ok(())
}
