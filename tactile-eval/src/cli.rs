//! The commands of the `tactile` binary, as library functions so they are tested like any
//! other code. Every failure is a [`CliError`] with the exit code the binary returns:
//! 2 for bad arguments or files (a one-line reason), 1 for a run that failed.

use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};
use serde::Deserialize;
use tactile_core::{PluginConfig, Registry, TabularDataset};

use crate::io::{self, CsvOptions, Dataset, ExportOptions, NpyKind, NpyOptions};
use crate::report::{self, ExperimentResults, PlotLinks};
use crate::reproduce::{self, ReproduceOptions};
use crate::split::{Splitter, fold_ids};
use crate::{EvalError, cv};

/// A failed command: exit code and a one-line message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliError {
    /// Process exit code (2: bad input, 1: the run failed).
    pub code: u8,
    /// One line, no trailing newline.
    pub message: String,
}

impl CliError {
    fn input(e: impl std::fmt::Display) -> Self {
        Self {
            code: 2,
            message: one_line(&e.to_string()),
        }
    }

    fn run(e: impl std::fmt::Display) -> Self {
        Self {
            code: 1,
            message: one_line(&e.to_string()),
        }
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Map a library error to an exit code: problems with the user's files, arguments or
/// existing outputs are input errors (2); everything else is a failed run (1).
fn classify(e: EvalError) -> CliError {
    match &e {
        EvalError::Format { .. }
        | EvalError::WouldOverwrite { .. }
        | EvalError::Io { .. }
        | EvalError::Split { .. }
        | EvalError::Dataset(_)
        | EvalError::Core(_) => CliError::input(e),
        _ => CliError::run(e),
    }
}

/// Result of a command.
pub type CliResult = std::result::Result<(), CliError>;

/// How to read the data file.
#[derive(Debug, Clone)]
pub struct DataSource {
    /// CSV table, `.npy`/`.npy.gz` array (with `labels`), or a tactile dataset JSON.
    pub data: PathBuf,
    /// Labels CSV for an array.
    pub labels: Option<PathBuf>,
    /// Class column name.
    pub label_col: String,
    /// Group column name.
    pub group_col: Option<String>,
    /// How to read a 3-D array.
    pub npy_kind: NpyKind,
    /// The array is (N, C, T).
    pub channels_first: bool,
    /// Flatten extra channel axes (e.g. (N, fingers, electrodes, T)) into one.
    pub flatten_channel_axes: bool,
}

/// `tactile eval` arguments.
#[derive(Debug, Clone)]
pub struct EvalRequest {
    /// The data.
    pub data: DataSource,
    /// Classifier names (default parameters).
    pub classifiers: Vec<String>,
    /// Experiment file with classifier configs (used instead of / in addition to `classifiers`).
    pub config: Option<PathBuf>,
    /// An image descriptor fitted inside each training fold before the classifiers (an
    /// image dataset only); `None`: the classifiers see the raw (flattened) values.
    pub descriptor: Option<PluginConfig>,
    /// Number of folds.
    pub folds: usize,
    /// Keep groups inside one fold.
    pub grouped: bool,
    /// Seed of the folds (repeat `r` uses `seed + r`).
    pub seed: u64,
    /// Cross-validations with seeds `seed, seed + 1, …` (1: a single run).
    pub repeats: usize,
    /// Folds fitted at the same time (`None`: one per core).
    pub jobs: Option<usize>,
    /// Output directory.
    pub out_dir: PathBuf,
    /// Overwrite existing outputs.
    pub force: bool,
}

/// A learner `tactile eval` cross-validates: a classifier, or a transductive
/// (semi-supervised) one that sees the test fold's features unlabelled.
enum Learner {
    Supervised(Box<dyn tactile_core::Classifier>),
    Transductive(Box<dyn tactile_core::TransductiveClassifier>),
    /// Fitted on the whole variable-length sequences (paper 3's LSTM).
    Sequence(Box<dyn tactile_core::SequenceClassifier>),
}

/// `tactile export` arguments.
#[derive(Debug, Clone)]
pub struct ExportRequest {
    /// The data.
    pub data: DataSource,
    /// Output CSV.
    pub out: PathBuf,
    /// Also write the group column.
    pub with_group: bool,
    /// Also write the test fold of every sample for this many folds.
    pub folds: Option<usize>,
    /// Folds keep groups together.
    pub grouped: bool,
    /// Seed of the folds.
    pub seed: u64,
    /// Overwrite an existing output file.
    pub force: bool,
}

/// An experiment file for `tactile eval --config`.
#[derive(Debug, Clone, PartialEq, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct ExperimentFile {
    /// Classifiers to cross-validate, in order.
    pub classifiers: Vec<PluginConfig>,
}

impl ExperimentFile {
    /// Parse the text of an experiment file; `path` names it in the error.
    ///
    /// ```
    /// use tactile_eval::cli::ExperimentFile;
    /// let f = ExperimentFile::parse(r#"{"classifiers":[{"name":"knn","params":{"k":3}}]}"#,
    ///     "exp.json".as_ref()).unwrap();
    /// assert_eq!(f.classifiers[0].name, "knn");
    /// assert!(ExperimentFile::parse("{}", "exp.json".as_ref()).unwrap_err().message.starts_with("exp.json: "));
    /// ```
    ///
    /// # Errors
    /// A [`CliError`] with code 2: the path and serde_json's reason (line and column).
    pub fn parse(text: &str, path: &Path) -> std::result::Result<Self, CliError> {
        serde_json::from_str(text).map_err(|e| {
            CliError::input(format!(
                "{}: {}",
                path.display(),
                tactile_core::quote::shorten_quotes(&e.to_string())
            ))
        })
    }

    /// Read and parse an experiment file.
    ///
    /// # Errors
    /// As [`ExperimentFile::parse`], and code 2 for a file that cannot be read.
    pub fn read(path: &Path) -> std::result::Result<Self, CliError> {
        let text =
            std::fs::read_to_string(path).map_err(|e| CliError::input(EvalError::io(path, e)))?;
        Self::parse(&text, path)
    }
}

fn is_npy(p: &Path) -> bool {
    let s = p.to_string_lossy().to_ascii_lowercase();
    s.ends_with(".npy") || s.ends_with(".npy.gz")
}

fn is_json(p: &Path) -> bool {
    let s = p.to_string_lossy().to_ascii_lowercase();
    s.ends_with(".json") || s.ends_with(".json.gz")
}

/// Read any supported data file.
///
/// # Errors
/// A [`CliError`] with code 2 naming the file and what is wrong with it.
pub fn load(src: &DataSource) -> std::result::Result<Dataset, CliError> {
    if is_npy(&src.data) {
        let labels = src.labels.as_ref().ok_or_else(|| CliError {
            code: 2,
            message: format!(
                "{} is an array: give its labels CSV with --labels",
                src.data.display()
            ),
        })?;
        let mut opts = NpyOptions::new(src.npy_kind);
        opts.class_col = src.label_col.clone();
        opts.group_col = src.group_col.clone();
        opts.channels_first = src.channels_first;
        opts.flatten_channel_axes = src.flatten_channel_axes;
        io::read_npy_dataset(&src.data, labels, &opts).map_err(classify)
    } else if is_json(&src.data) {
        io::read_dataset(&src.data).map_err(classify)
    } else {
        let mut opts = CsvOptions::with_label(src.label_col.clone());
        opts.group_col = src.group_col.clone();
        io::read_csv_table(&src.data, &opts)
            .map(Dataset::Tabular)
            .map_err(classify)
    }
}

/// Any dataset as a table: images are flattened row-major, equal-length sequences
/// time-major (`t{t}_{channel}` features).
///
/// # Errors
/// Code 2 for sequences of different lengths (they need a descriptor first).
pub fn to_tabular(d: Dataset) -> std::result::Result<TabularDataset, CliError> {
    match d {
        Dataset::Tabular(t) => Ok(t),
        Dataset::Images(i) => Ok(i.flatten()),
        Dataset::Sequences(s) => {
            let len = s.sequences.first().map_or(0, |q| q.nrows());
            if let Some((i, q)) = s
                .sequences
                .iter()
                .enumerate()
                .find(|(_, q)| q.nrows() != len)
            {
                return Err(CliError {
                    code: 2,
                    message: format!(
                        "sequence {i} has {} time steps but sequence 0 has {len}: variable-length sequences need a descriptor before tabular classifiers",
                        q.nrows()
                    ),
                });
            }
            let c = s.channel_names.len();
            let mut x = ndarray::Array2::zeros((s.sequences.len(), len * c));
            for (i, q) in s.sequences.iter().enumerate() {
                for (k, v) in q.iter().enumerate() {
                    x[[i, k]] = *v;
                }
            }
            let names = (0..len)
                .flat_map(|t| s.channel_names.iter().map(move |n| format!("t{t}_{n}")))
                .collect();
            TabularDataset::new(x, names, s.labels).map_err(CliError::input)
        }
    }
}

/// The registry with every built-in plug-in of the workspace.
///
/// # Errors
/// Code 1 if two crates register the same name (a bug).
fn registry() -> std::result::Result<Registry, CliError> {
    crate::default_registry().map_err(CliError::run)
}

/// `tactile devices`: print what is available.
///
/// # Errors
/// Code 1 on a registry bug.
pub fn devices() -> CliResult {
    let reg = registry()?;
    let mut out = String::new();
    let mut section = |title: &str, rows: Vec<(&str, &str)>| {
        out.push_str(&format!("{title}:\n"));
        if rows.is_empty() {
            out.push_str("  (none yet)\n");
        }
        for (n, s) in rows {
            out.push_str(&format!("  {n:<24} {s}\n"));
        }
    };
    section(
        "grippers (simulated; real transports behind the `serial` feature)",
        reg.grippers.summaries(),
    );
    section("sensors", reg.sensors.summaries());
    section(
        "recording descriptors",
        reg.recording_descriptors.summaries(),
    );
    section("image descriptors", reg.image_descriptors.summaries());
    section("classifiers", reg.classifiers.summaries());
    section("regressors", reg.regressors.summaries());
    section("transductive classifiers", reg.transductive.summaries());
    print!("{out}");
    for p in 1..=5u8 {
        match reproduce::status(p) {
            Ok(()) => println!("paper {p}: tactile reproduce paper{p}"),
            Err(why) => println!("paper {p}: {why}"),
        }
    }
    Ok(())
}

/// `tactile reproduce`: run each paper's reproduction; unimplemented papers are reported,
/// not failed.
///
/// # Errors
/// The first failed reproduction.
pub fn reproduce(papers: &[u8], opts: &ReproduceOptions) -> CliResult {
    for &p in papers {
        match reproduce::status(p) {
            Err(why) => println!("paper {p}: skipped — {why}"),
            Ok(()) => {
                let spinner = ProgressBar::new_spinner();
                spinner.set_style(
                    ProgressStyle::with_template("{spinner} {msg} {elapsed}")
                        .unwrap_or_else(|_| ProgressStyle::default_spinner()),
                );
                spinner.set_message(format!("reproducing paper {p}"));
                spinner.enable_steady_tick(std::time::Duration::from_millis(200));
                let result = reproduce::run(p, opts);
                spinner.finish_and_clear();
                let summary = result.map_err(classify)?;
                println!("{}", summary.text);
                for f in &summary.files {
                    println!("  wrote {}", f.display());
                }
            }
        }
    }
    Ok(())
}

fn progress_bar(len: u64, msg: String) -> ProgressBar {
    let pb = ProgressBar::new(len);
    pb.set_style(
        ProgressStyle::with_template("{msg:<16} [{bar:30}] {pos}/{len} folds {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    pb.set_message(msg);
    pb
}

/// `tactile eval`: cross-validate classifiers and write `results.json`, `report.md` and
/// SVG plots into the output directory.
///
/// # Errors
/// Code 2 for bad files, unknown classifiers, impossible splits or existing outputs
/// without `force`; code 1 when a classifier fails.
pub fn eval(req: &EvalRequest) -> CliResult {
    let reg = registry()?;
    let mut configs: Vec<PluginConfig> = req
        .classifiers
        .iter()
        .filter(|s| !s.is_empty())
        .map(PluginConfig::named)
        .collect();
    if let Some(path) = &req.config {
        configs.extend(ExperimentFile::read(path)?.classifiers);
    }
    if configs.is_empty() {
        return Err(CliError::input(
            "no classifier given: use --classifiers or --config",
        ));
    }
    // Build every classifier before reading data, so a typo fails fast.
    let classifiers = configs
        .iter()
        .map(|c| {
            if !reg.classifiers.contains(&c.name) && reg.transductive.contains(&c.name) {
                reg.transductive
                    .build(c)
                    .map(|b| (c.name.clone(), Learner::Transductive(b)))
            } else if !reg.classifiers.contains(&c.name)
                && reg.sequence_classifiers.contains(&c.name)
            {
                reg.sequence_classifiers
                    .build(c)
                    .map(|b| (c.name.clone(), Learner::Sequence(b)))
            } else {
                reg.classifiers
                    .build(c)
                    .map(|b| (c.name.clone(), Learner::Supervised(b)))
            }
        })
        .collect::<tactile_core::Result<Vec<_>>>()
        .map_err(CliError::input)?;
    let out = &req.out_dir;
    let json_path = out.join("results.json");
    let md_path = out.join("report.md");
    for p in [&json_path, &md_path] {
        if p.exists() && !req.force {
            return Err(classify(EvalError::WouldOverwrite { path: p.clone() }));
        }
    }
    let opts = match req.jobs {
        Some(j) => cv::CvOptions::with_jobs(j).map_err(CliError::input)?,
        None => cv::CvOptions::default(),
    };
    if req.repeats == 0 {
        return Err(CliError::input("--repeats 0: use at least 1"));
    }
    let descriptor = req
        .descriptor
        .as_ref()
        .map(|c| reg.image_descriptors.build(c))
        .transpose()
        .map_err(CliError::input)?;
    let loaded = load(&req.data)?;
    // the images themselves, for a descriptor fitted inside each fold
    let images: Option<Vec<ndarray::Array2<f64>>> = match (&descriptor, &loaded) {
        (None, _) => None,
        (Some(_), Dataset::Images(d)) => {
            Some(d.images.outer_iter().map(|v| v.to_owned()).collect())
        }
        (Some(_), _) => {
            return Err(CliError::input(format!(
                "--descriptor needs an image dataset (a 3-D .npy read with --npy-kind images, or a dataset JSON of images); {} is not one",
                req.data.data.display()
            )));
        }
    };
    // sequence classifiers see the whole sequences; the table of their final frames serves
    // the dataset checks and the report's dataset summary
    let n_seq = classifiers
        .iter()
        .filter(|(_, l)| matches!(l, Learner::Sequence(_)))
        .count();
    let (sequences, data) = if n_seq > 0 {
        if n_seq < classifiers.len() {
            return Err(CliError::input(
                "sequence classifiers (e.g. lstm) and tabular classifiers cannot share a run: run them separately",
            ));
        }
        if descriptor.is_some() {
            return Err(CliError::input(
                "--descriptor describes images; sequence classifiers take the sequences themselves",
            ));
        }
        match loaded {
            Dataset::Sequences(s) => {
                let d = io::final_frame_tabular(&s).map_err(classify)?;
                (Some(s), d)
            }
            _ => {
                return Err(CliError::input(format!(
                    "sequence classifiers need a sequence dataset (a 3-D .npy read with --npy-kind sequences, the iCub folder, or a dataset JSON of sequences); {} is not one",
                    req.data.data.display()
                )));
            }
        }
    } else {
        (None, to_tabular(loaded)?)
    };
    let splitter = if req.grouped {
        Splitter::GroupedStratified {
            k: req.folds,
            shuffle: true,
            seed: req.seed,
        }
    } else {
        Splitter::Stratified {
            k: req.folds,
            shuffle: true,
            seed: req.seed,
        }
    };
    // the whole dataset, once, before anything is fitted
    let mut warnings = crate::check::check_dataset(&data, &splitter).map_err(classify)?;
    if descriptor.is_some() || sequences.is_some() {
        // constant raw pixels (or final frames) say nothing about what the learners see
        warnings.retain(|w| !matches!(w, crate::check::DatasetWarning::ConstantFeatures { .. }));
    }
    for w in &warnings {
        eprintln!("tactile: warning: {w}");
    }
    let repeats = splitter
        .split_repeated(&data.labels, req.repeats)
        .map_err(classify)?;
    let seeds = splitter.repeat_seeds(req.repeats);
    let n_folds = repeats[0].len();
    std::fs::create_dir_all(out).map_err(|e| CliError::input(EvalError::io(out, e)))?;
    let mut results = ExperimentResults::new(
        format!("tactile eval: {}", req.data.data.display()),
        report::DatasetInfo::from_dataset(req.data.data.display().to_string(), &data),
        report::ProtocolInfo::new(&splitter, n_folds, "per classifier (see names)")
            .repeated(req.repeats),
    );
    results
        .notes
        .extend(warnings.iter().map(|w| format!("warning: {w}")));
    if let Some(c) = &req.descriptor {
        results.notes.push(format!(
            "descriptor `{}` with parameters {} fitted inside each training fold; the classifiers see its features, not the raw values (dataset features above are the raw ones)",
            c.name, c.params
        ));
    }
    if sequences.is_some() {
        results.notes.push(
            "sequence classifiers are fitted on the whole variable-length sequences; the dataset features above are the sequences' final frames (used only for the dataset checks)".into(),
        );
    }
    let mut plots = PlotLinks::default();
    for (name, clf) in &classifiers {
        let pb = progress_bar((n_folds * req.repeats) as u64, name.clone());
        let progress = |done: usize, _: usize| pb.set_position(done as u64);
        let outcomes = match (clf, &descriptor, &images) {
            (learner, Some(d), Some(imgs)) => {
                let learner = match learner {
                    Learner::Supervised(c) => cv::Learner::Supervised(c.as_ref()),
                    Learner::Transductive(t) => cv::Learner::Transductive(t.as_ref()),
                    Learner::Sequence(_) => {
                        return Err(CliError::input(
                            "--descriptor describes images; sequence classifiers take the sequences themselves",
                        ));
                    }
                };
                repeats
                    .iter()
                    .enumerate()
                    .map(|(r, folds)| {
                        let shifted =
                            |done: usize, total: usize| progress(r * n_folds + done, total);
                        cv::cross_validate_described(
                            d.as_ref(),
                            learner,
                            imgs,
                            &data.labels,
                            folds,
                            &opts,
                            &shifted,
                        )
                    })
                    .collect()
            }
            (Learner::Supervised(c), _, _) => {
                cv::cross_validate_repeated(c.as_ref(), &data, &repeats, &opts, &progress)
            }
            (Learner::Sequence(c), _, _) => {
                let seqs = sequences.as_ref().ok_or_else(|| {
                    CliError::run("internal: a sequence classifier without sequences")
                })?;
                repeats
                    .iter()
                    .enumerate()
                    .map(|(r, folds)| {
                        let shifted =
                            |done: usize, total: usize| progress(r * n_folds + done, total);
                        cv::cross_validate_sequences(c.as_ref(), seqs, folds, &opts, &shifted)
                    })
                    .collect()
            }
            (Learner::Transductive(t), _, _) => repeats
                .iter()
                .enumerate()
                .map(|(r, folds)| {
                    let shifted = |done: usize, total: usize| progress(r * n_folds + done, total);
                    cv::cross_validate_transductive(t.as_ref(), &data, folds, &opts, &shifted)
                })
                .collect(),
        }
        .map_err(CliError::run)?;
        pb.finish_and_clear();
        let mut res =
            cv::summarize_repeated(&outcomes, &seeds, &data.labels).map_err(CliError::run)?;
        res.name = name.clone();
        report::classifier_plots(
            out,
            "",
            "",
            &res,
            &data.labels,
            outcomes[0].scores.view(),
            &mut plots,
            req.force,
        )
        .map_err(classify)?;
        match &res.repeated {
            Some(r) => println!(
                "{name:<16} accuracy {:.4} ± {:.4} over {} repeats (seeds {}–{}; min {:.4}, max {:.4})  {:.3} s",
                r.accuracy_mean,
                r.accuracy_std,
                r.repeats,
                seeds[0],
                seeds[seeds.len() - 1],
                r.accuracy_min,
                r.accuracy_max,
                r.wall_s
            ),
            None => println!(
                "{name:<16} accuracy {:.4}  (fold mean {:.4} ± {:.4})  {:.3} s",
                res.accuracy,
                res.fold_accuracy_mean,
                res.fold_accuracy_std,
                outcomes[0].wall_seconds
            ),
        }
        results.classifiers.push(res);
    }
    report::write_json(&json_path, &results, req.force).map_err(classify)?;
    let md = report::markdown_report(&results, None, &plots);
    report::write_markdown(&md_path, &md, req.force).map_err(classify)?;
    println!("wrote {} and {}", json_path.display(), md_path.display());
    Ok(())
}

/// `tactile import` arguments.
#[derive(Debug, Clone)]
pub struct ImportRequest {
    /// A Barrett Hand recording: a ROS 1 `.bag` or an `.npz` of the topics.
    pub input: PathBuf,
    /// Output: a recordings file (`.jsonl`, optionally `.gz`) or an `.npz` of the topics.
    pub out: PathBuf,
    /// Object class (and instance) of the recording.
    pub object: Option<String>,
    /// Trial number.
    pub trial: u32,
    /// Largest gap between a tactile message and the nearest joint state, ms.
    pub max_gap_ms: f64,
    /// Leave out tactile messages without a joint state within `max_gap_ms` (listed) instead
    /// of refusing the file.
    pub drop_gaps: bool,
    /// Overwrite an existing output file.
    pub force: bool,
}

/// `tactile import`: read a Barrett Hand recording of the thesis's topics (paper 3) from a
/// ROS 1 bag or an `.npz` and write it as a recordings file or an `.npz`; prints how the two
/// topics were aligned.
///
/// # Errors
/// Code 2 for an unknown extension, a file without the topics, a truncated or corrupt file,
/// gaps between the topics (without `drop_gaps`), or an existing output without `force`.
pub fn import(req: &ImportRequest) -> CliResult {
    use crate::io::{
        AlignOptions, BagOptions, GapPolicy, NpzKeys, NpzReadOptions, RecordingMeta,
        read_barrett_bag, read_barrett_npz, write_barrett_npz, write_recordings,
    };
    let ext = |p: &std::path::Path| {
        p.file_name()
            .map(|n| n.to_string_lossy().to_lowercase())
            .unwrap_or_default()
    };
    if !(req.max_gap_ms.is_finite() && req.max_gap_ms > 0.0) {
        return Err(CliError::input(format!(
            "--max-gap-ms {} must be positive",
            req.max_gap_ms
        )));
    }
    let align = AlignOptions {
        max_gap_s: req.max_gap_ms * 1e-3,
        gap_policy: if req.drop_gaps {
            GapPolicy::Drop
        } else {
            GapPolicy::Error
        },
        ..AlignOptions::default()
    };
    let meta = RecordingMeta {
        object: req.object.as_ref().map(|o| tactile_core::ObjectId {
            class: o.clone(),
            instance: o.clone(),
        }),
        trial: req.trial,
        ..RecordingMeta::default()
    };
    let name = ext(&req.input);
    let (rec, report) = if name.ends_with(".bag") {
        read_barrett_bag(
            &req.input,
            &BagOptions {
                meta,
                align,
                ..BagOptions::default()
            },
        )
    } else if name.ends_with(".npz") {
        read_barrett_npz(
            &req.input,
            &NpzReadOptions {
                align,
                // the file's own metadata unless the user names the object
                meta: req.object.is_some().then_some(meta),
                ..NpzReadOptions::default()
            },
        )
    } else {
        return Err(CliError::input(format!(
            "{}: not a .bag or .npz Barrett Hand recording",
            req.input.display()
        )));
    }
    .map_err(|e| classify(e.into()))?;
    let out = ext(&req.out);
    if out.ends_with(".npz") {
        write_barrett_npz(&req.out, &rec, &NpzKeys::default(), req.force)
            .map_err(|e| classify(e.into()))?;
    } else if out.ends_with(".jsonl") || out.ends_with(".jsonl.gz") {
        write_recordings(&req.out, std::slice::from_ref(&rec), req.force).map_err(classify)?;
    } else {
        return Err(CliError::input(format!(
            "{}: the output must be a .jsonl, .jsonl.gz or .npz file",
            req.out.display()
        )));
    }
    println!(
        "{}: {} frames ({} tactile, {} joint-state messages; {} left out for gaps, {} joint states unused, {} out of order; largest gap {:.2} ms) -> {}",
        req.input.display(),
        report.n_frames,
        report.n_reference,
        report.n_other,
        report.dropped_s.len(),
        report.unused_other,
        report.reordered,
        report.max_gap_s * 1e3,
        req.out.display()
    );
    Ok(())
}

/// `tactile export`: write a dataset as a CSV table the peers read, optionally with the
/// test fold of every sample.
///
/// # Errors
/// Code 2 for bad files, impossible splits or an existing output without `force`.
pub fn export(req: &ExportRequest) -> CliResult {
    let data = to_tabular(load(&req.data)?)?;
    let mut opts = if req.with_group {
        ExportOptions::default()
    } else {
        ExportOptions::for_peers()
    };
    if let Some(k) = req.folds {
        let splitter = if req.grouped {
            Splitter::GroupedStratified {
                k,
                shuffle: true,
                seed: req.seed,
            }
        } else {
            Splitter::Stratified {
                k,
                shuffle: true,
                seed: req.seed,
            }
        };
        let folds = splitter.split(&data.labels).map_err(classify)?;
        let ids = fold_ids(&folds, data.n_samples()).map_err(classify)?;
        opts.extra_columns
            .push(("fold".into(), ids.iter().map(|i| i.to_string()).collect()));
    }
    io::write_csv_table(&req.out, &data, &opts, req.force).map_err(classify)?;
    println!(
        "wrote {} ({} samples × {} features)",
        req.out.display(),
        data.n_samples(),
        data.n_features()
    );
    Ok(())
}
