//! # supershape-batch
//!
//! Datasets beyond one file: the inputs of a run (a folder tree or a manifest of paths), a
//! share of them for one worker (`i/n` shards, as a Slurm array job splits a dataset), and
//! results written as JSON lines — one [`BatchEntry`] per input, the fit document or the error
//! of that input — appended as each input finishes, so a run that is stopped resumes where it
//! was ([`finished_inputs`]).
//!
//! The CLI's `fit|abstract --manifest --shard --out` and the Python package (local runs with
//! rayon, and Ray tasks, which call [`Job::entry`] per input) are thin layers over this crate;
//! it schedules nothing beyond one machine's rayon pool (ARCHITECTURE.md §5, "Results of a
//! dataset").
//!
//! ```no_run
//! use supershape_batch::{inputs_in_tree, run, Job, Shard};
//! let inputs = inputs_in_tree("scans/".as_ref())?;
//! let mine = "0/4".parse::<Shard>()?.select(&inputs);
//! let summary = run(&mine, &Job::fit_default(), "results.jsonl".as_ref(), &|_| {})?;
//! println!("{} fitted, {} failed, {} already done", summary.succeeded, summary.failed, summary.skipped);
//! # Ok::<(), supershape_batch::BatchError>(())
//! ```

mod documents;

pub use documents::{abstraction_document, deformed_fit_document, fit_document, model_fit, toroid_fit_document, ModelFit};

use rayon::prelude::*;
use std::collections::HashSet;
use std::io::{BufRead, Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;
use supershape::fit::{fit, fit_deformed, DeformMode, FitOptions};
use supershape_abstract::{abstract_mesh, abstract_points, AbstractOptions};
use supershape_io::{read_points_at_most, read_surface_at_most, BatchEntry, FitDocument, MeshPoints, Surface};

/// Errors of a batch run: its manifest, shard or results file (an input's own failure is
/// recorded in its [`BatchEntry`], never returned).
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    /// Reading the manifest or a folder, or writing the results.
    #[error("{path}: {error}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error (in the message, not a separate cause: one line).
        error: std::io::Error,
    },
    /// A shard that is not `i/n` with 0 ≤ i < n.
    #[error("invalid shard {0:?}: expected i/n with 0 <= i < n, e.g. 0/4")]
    Shard(String),
    /// A manifest or folder that names no input.
    #[error("{0}: no inputs")]
    NoInputs(PathBuf),
    /// Invalid options of the job.
    #[error(transparent)]
    Options(#[from] supershape::Error),
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> BatchError + '_ {
    move |error| BatchError::Io { path: path.to_path_buf(), error }
}

/// File extensions taken as inputs in a folder tree (clouds and meshes `supershape_io` reads).
pub const INPUT_EXTENSIONS: [&str; 11] = ["ply", "pcd", "xyz", "csv", "txt", "pts", "obj", "stl", "off", "glb", "gltf"];

/// Whether `path` has one of the [`INPUT_EXTENSIONS`] (any case).
pub fn is_input(path: &Path) -> bool {
    path.extension().and_then(|e| e.to_str()).is_some_and(|e| INPUT_EXTENSIONS.contains(&e.to_ascii_lowercase().as_str()))
}

/// Every input file under `dir`, at any depth, sorted (so every worker of a sharded run sees
/// the same order). Hidden entries (names starting with `.`) are skipped.
pub fn inputs_in_tree(dir: &Path) -> Result<Vec<PathBuf>, BatchError> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), BatchError> {
        for entry in std::fs::read_dir(dir).map_err(io_error(dir))? {
            let path = entry.map_err(io_error(dir))?.path();
            if path.file_name().and_then(|n| n.to_str()).is_some_and(|n| n.starts_with('.')) {
                continue;
            }
            if path.is_dir() {
                walk(&path, out)?;
            } else if is_input(&path) {
                out.push(path);
            }
        }
        Ok(())
    }
    let mut out = Vec::new();
    walk(dir, &mut out)?;
    out.sort();
    if out.is_empty() {
        return Err(BatchError::NoInputs(dir.to_path_buf()));
    }
    Ok(out)
}

/// The inputs a manifest names: one path per line, relative paths taken from the manifest's
/// folder (and cleaned of `.` and `..` steps, lexically, so results name each input once);
/// blank lines and lines starting with `#` are skipped. Order is kept.
pub fn read_manifest(manifest: &Path) -> Result<Vec<PathBuf>, BatchError> {
    let text = std::fs::read_to_string(manifest).map_err(io_error(manifest))?;
    let base = manifest.parent().unwrap_or(Path::new(""));
    let inputs: Vec<PathBuf> =
        text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#')).map(|l| lexically_clean(&base.join(l))).collect();
    if inputs.is_empty() {
        return Err(BatchError::NoInputs(manifest.to_path_buf()));
    }
    Ok(inputs)
}

/// `path` without `.` steps and with each `..` cancelling the step before it (kept at the start
/// of a relative path, dropped at the root).
fn lexically_clean(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut clean = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => match clean.components().next_back() {
                Some(Component::Normal(_)) => {
                    clean.pop();
                }
                // `/..` is `/`
                Some(Component::RootDir | Component::Prefix(_)) => {}
                _ => clean.push(".."),
            },
            other => clean.push(other),
        }
    }
    clean
}

/// Share `index` of `count` of a dataset: the inputs at positions k with k mod count = index.
/// Round-robin rather than contiguous blocks, so a dataset sorted by size or by folder gives
/// every worker a similar load.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This worker's share, 0-based (a Slurm array's `SLURM_ARRAY_TASK_ID` with `--array=0-(n-1)`).
    pub index: usize,
    /// The number of shares.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = BatchError;
    fn from_str(s: &str) -> Result<Shard, BatchError> {
        let bad = || BatchError::Shard(supershape::short_text(s));
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// The whole dataset.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// This shard's inputs, in their order.
    pub fn select<T: Clone>(&self, inputs: &[T]) -> Vec<T> {
        inputs.iter().skip(self.index).step_by(self.count).cloned().collect()
    }
}

/// How `fit` reads an input: a mesh as area-uniform surface samples (or its vertices), at most
/// `max_points` of a larger cloud (every k-th, streamed).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Reading {
    /// How a mesh input becomes points.
    pub mesh_points: MeshPoints,
    /// Keep at most this many points (`None`: all).
    pub max_points: Option<usize>,
}

/// What is done to each input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Job {
    /// One superquadric per input (`supershape fit`).
    Fit {
        /// The fit's options.
        options: FitOptions,
        /// How the input is read.
        reading: Reading,
        /// Fit a tapered and/or bent superquadric (`supershape fit --deform`).
        deform: Option<DeformMode>,
    },
    /// Shape abstraction of each input (`supershape abstract`).
    Abstract {
        /// The abstraction's options.
        options: AbstractOptions,
        /// Keep at most this many points of a larger cloud (`None`: all).
        max_points: Option<usize>,
        /// Include per-point labels in each document.
        labels: bool,
    },
}

impl Job {
    /// A default EMS fit of every point.
    pub fn fit_default() -> Job {
        Job::Fit { options: FitOptions::default(), reading: Reading::default(), deform: None }
    }

    /// The fit document of one input (with `input` set to its path).
    pub fn run(&self, path: &Path) -> Result<FitDocument, String> {
        let located = |e: &dyn std::fmt::Display| supershape::said_of(&path.display().to_string(), &e.to_string());
        let mut doc = match *self {
            Job::Fit { options, reading, deform } => {
                let points = read_points_at_most(path, reading.mesh_points, reading.max_points).map_err(|e| located(&e))?;
                let start = Instant::now();
                match deform {
                    None => {
                        let f = fit(&points, &options).map_err(|e| located(&e))?;
                        fit_document(&f, options.method, points.len(), start.elapsed().as_secs_f64())
                    }
                    Some(mode) => {
                        let f = fit_deformed(&points, &options, mode).map_err(|e| located(&e))?;
                        deformed_fit_document(&f, options.method, points.len(), start.elapsed().as_secs_f64())
                    }
                }
            }
            Job::Abstract { options, max_points, labels } => {
                let surface = read_surface_at_most(path, max_points).map_err(|e| located(&e))?;
                let start = Instant::now();
                let quiet = |_: &str| {};
                match &surface {
                    Surface::Points(points) => {
                        let result = abstract_points(points, &options, &quiet).map_err(|e| located(&e))?;
                        abstraction_document(&result, points, start.elapsed().as_secs_f64(), labels).map_err(|e| located(&e))?
                    }
                    Surface::Mesh(mesh) => {
                        let result = abstract_mesh(mesh, &options, &quiet).map_err(|e| located(&e))?;
                        let mut doc = abstraction_document(&result, &[], start.elapsed().as_secs_f64(), false).map_err(|e| located(&e))?;
                        doc.points = mesh.positions.len();
                        doc.input_kind = Some("mesh".into());
                        doc
                    }
                }
            }
        };
        doc.input = Some(path.to_path_buf());
        Ok(doc)
    }

    /// [`Job::run`] as a results line: the document, or the error of this input.
    pub fn entry(&self, path: &Path) -> BatchEntry {
        match self.run(path) {
            Ok(doc) => BatchEntry { file: path.to_path_buf(), fit: Some(doc), error: None },
            Err(e) => BatchEntry { file: path.to_path_buf(), fit: None, error: Some(e) },
        }
    }
}

/// The inputs a results file already holds a line for (a document or an error). A torn last
/// line (a run killed while writing) is not a result: its input is done again.
pub fn finished_inputs(results: &Path) -> Result<HashSet<PathBuf>, BatchError> {
    let file = match std::fs::File::open(results) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(HashSet::new()),
        Err(e) => return Err(io_error(results)(e)),
    };
    let mut done = HashSet::new();
    for line in std::io::BufReader::new(file).lines() {
        let line = line.map_err(io_error(results))?;
        #[derive(serde::Deserialize)]
        struct Line {
            file: PathBuf,
        }
        if let Ok(entry) = serde_json::from_str::<Line>(&line) {
            done.insert(entry.file);
        }
    }
    Ok(done)
}

/// A results file opened for appending whole lines from many threads.
pub struct ResultsFile {
    path: PathBuf,
    file: Mutex<std::fs::File>,
}

impl ResultsFile {
    /// Opens (or creates) `path` for appending; a torn last line is ended first so the next
    /// line starts clean.
    pub fn append(path: &Path) -> Result<ResultsFile, BatchError> {
        let mut file = std::fs::OpenOptions::new().create(true).read(true).append(true).open(path).map_err(io_error(path))?;
        let len = file.metadata().map_err(io_error(path))?.len();
        if len > 0 {
            let mut last = [0u8];
            file.seek(SeekFrom::Start(len - 1)).and_then(|_| file.read_exact(&mut last)).map_err(io_error(path))?;
            if last[0] != b'\n' {
                file.write_all(b"\n").map_err(io_error(path))?;
            }
        }
        Ok(ResultsFile { path: path.to_path_buf(), file: Mutex::new(file) })
    }

    /// Writes one entry as one line, at once (a single `write` of the whole line), so lines of
    /// concurrent workers never interleave.
    pub fn write(&self, entry: &BatchEntry) -> Result<(), BatchError> {
        let mut line = serde_json::to_vec(entry).expect("a fit document serialises");
        line.push(b'\n');
        let mut file = self.file.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        file.write_all(&line).map_err(io_error(&self.path))
    }
}

/// What a [`run`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Summary {
    /// Inputs given.
    pub total: usize,
    /// Inputs the results file already held (not done again).
    pub skipped: usize,
    /// Inputs done now with a document.
    pub succeeded: usize,
    /// Inputs done now whose line records an error.
    pub failed: usize,
}

/// Runs `job` on every input the results file does not yet hold, in parallel on rayon's pool,
/// appending one line per input as it finishes; `on_done` is called after each line (for a
/// progress bar).
pub fn run(inputs: &[PathBuf], job: &Job, results: &Path, on_done: &(dyn Fn(&BatchEntry) + Sync)) -> Result<Summary, BatchError> {
    match job {
        Job::Fit { options, .. } => options.check()?,
        Job::Abstract { options, .. } => options.check()?,
    }
    let done = finished_inputs(results)?;
    let pending: Vec<&PathBuf> = inputs.iter().filter(|p| !done.contains(*p)).collect();
    let out = ResultsFile::append(results)?;
    let failed = pending
        .par_iter()
        .map(|path| {
            let entry = job.entry(path);
            out.write(&entry)?;
            on_done(&entry);
            Ok::<usize, BatchError>(usize::from(entry.error.is_some()))
        })
        .try_reduce(|| 0, |a, b| Ok(a + b))?;
    Ok(Summary { total: inputs.len(), skipped: inputs.len() - pending.len(), succeeded: pending.len() - failed, failed })
}
