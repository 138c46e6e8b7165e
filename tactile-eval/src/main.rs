//! The `tactile` command-line tool: list devices, reproduce the papers, evaluate classifiers
//! on any dataset, export datasets for the Python peers.
//!
//! Exit codes: 0 on success, 2 with a one-line reason on bad arguments or files, 1 when a
//! run itself fails.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

use tactile_eval::cli;

/// Robotic tactile object recognition: devices, paper reproductions, evaluation.
#[derive(Debug, Parser)]
#[command(
    name = "tactile",
    version,
    about = "Robotic tactile object recognition: devices, paper reproductions, evaluation",
    long_about = None
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// List the devices, descriptors and classifiers that are available.
    Devices,
    /// Reproduce a paper on the built-in simulated devices and write report.md + results.json.
    Reproduce(ReproduceArgs),
    /// Cross-validate classifiers on a dataset file and write results.json + report.md.
    Eval(EvalArgs),
    /// Convert a dataset file to a tabular CSV (for the Python peers), optionally with folds.
    Export(ExportArgs),
    /// Read a Barrett Hand recording (ROS 1 .bag or .npz of the paper-3 topics) and write it
    /// as a recordings file (.jsonl) or an .npz.
    Import(ImportArgs),
}

#[derive(Debug, Args)]
struct ImportArgs {
    /// Input: a ROS 1 `.bag` (`/joint_states` + `/bhand_node/tact_array`) or an `.npz`.
    #[arg(long)]
    input: PathBuf,
    /// Output: `.jsonl` / `.jsonl.gz` (tactile recordings) or `.npz`.
    #[arg(long)]
    out: PathBuf,
    /// Object class of the recording.
    #[arg(long)]
    object: Option<String>,
    /// Trial number.
    #[arg(long, default_value_t = 0)]
    trial: u32,
    /// Largest gap between a tactile message and the nearest joint state, ms.
    #[arg(long, default_value_t = 7.5)]
    max_gap_ms: f64,
    /// Leave out (and count) tactile messages without a joint state within the gap instead of
    /// refusing the file.
    #[arg(long)]
    drop_gaps: bool,
    /// Overwrite an existing output file.
    #[arg(long)]
    force: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Paper {
    Paper1,
    Paper2,
    Paper3,
    Paper4,
    Paper5,
    All,
}

#[derive(Debug, Args)]
struct ReproduceArgs {
    /// Which paper (or all).
    #[arg(value_enum)]
    paper: Paper,
    /// Output directory (one sub-directory per paper).
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Seed of every random thing (simulators, folds, initialisations).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Smaller runs (fewer restarts and scans) for a quick look.
    #[arg(long)]
    quick: bool,
    /// Overwrite existing output files.
    #[arg(long)]
    force: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum NpyKindArg {
    /// (N, F) feature vectors.
    Tabular,
    /// (N, T, C) series (or (N, C, T) with --channels-first).
    Sequences,
    /// (N, H, W) images.
    Images,
}

#[derive(Debug, Args)]
struct DataArgs {
    /// Dataset file: a CSV table, a `.npy`/`.npy.gz` array (needs --labels), or a tactile dataset JSON.
    #[arg(long)]
    data: PathBuf,
    /// Labels CSV for a `.npy` array (one row per sample).
    #[arg(long)]
    labels: Option<PathBuf>,
    /// Name of the class column (in the CSV table or the labels CSV).
    #[arg(long, default_value = "label")]
    label_col: String,
    /// Name of the group column (physical object or trial), if any.
    #[arg(long)]
    group_col: Option<String>,
    /// How to read a 3-D `.npy` array: images (N, H, W) are flattened row-major, sequences
    /// (N, T, C) are flattened time-major.
    #[arg(long, value_enum, default_value = "images")]
    npy_kind: NpyKindArg,
    /// The `.npy` array is (N, C, T) instead of (N, T, C).
    #[arg(long)]
    channels_first: bool,
    /// Flatten every axis but the sample (and time) axis into one channel axis, row-major:
    /// e.g. phac2's electrodes (N, 2 fingers, 19, T) become 38 channels.
    #[arg(long)]
    flatten_channel_axes: bool,
}

#[derive(Debug, Args)]
struct EvalArgs {
    #[command(flatten)]
    data: DataArgs,
    /// Comma-separated classifier names (see `tactile devices`), e.g. `gaussian_nb,knn,svm`;
    /// a transductive classifier's name runs it with each test fold unlabelled.
    #[arg(long, value_delimiter = ',', required_unless_present = "config")]
    classifiers: Vec<String>,
    /// JSON experiment file: `{"classifiers": [{"name": "knn", "params": {"k": 3}}]}`.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Image descriptor fitted inside each training fold before the classifiers:
    /// `tactile_sift` (paper 5's Tactile-SIFT, 3 x 128 features per image) or
    /// `tactile_sift_bow` (its bag of words: a K-word histogram per image, the dictionary
    /// learnt from the training fold's images); see `tactile devices`, "image descriptors".
    /// Image datasets only (a 3-D .npy with --labels, or a dataset JSON of images). Example:
    /// `--descriptor tactile_sift_bow --descriptor-params '{"words": 50}' --classifiers
    /// svm,knn,emr`.
    #[arg(long)]
    descriptor: Option<String>,
    /// JSON parameters of --descriptor, e.g. `{"words": 50}` for `tactile_sift_bow`
    /// (dictionary size K; also `n_init`, `seed`) or `{"cells": 4, "bins": 8}` for
    /// `tactile_sift`; unknown keys are an error.
    #[arg(long, requires = "descriptor")]
    descriptor_params: Option<String>,
    /// Number of folds.
    #[arg(long, default_value_t = 10)]
    folds: usize,
    /// Keep every group (physical object / trial) inside one fold.
    #[arg(long)]
    grouped: bool,
    /// Seed of the fold assignment (repeat r uses seed + r). Classifiers take their own
    /// seeds from their parameters (--config).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Repeat the cross-validation with fold seeds seed, seed+1, ...; reports mean ± std
    /// over the repeats and keeps every repeat in results.json.
    #[arg(long, default_value_t = 1)]
    repeats: usize,
    /// Folds fitted at the same time (default: one per core). Results do not depend on it.
    #[arg(long)]
    jobs: Option<usize>,
    /// Output directory for results.json, report.md and the plots.
    #[arg(long, default_value = "out/eval")]
    out: PathBuf,
    /// Overwrite existing output files.
    #[arg(long)]
    force: bool,
}

#[derive(Debug, Args)]
struct ExportArgs {
    #[command(flatten)]
    data: DataArgs,
    /// Output CSV (features..., label[, group]).
    #[arg(long)]
    out: PathBuf,
    /// Also write the group column.
    #[arg(long)]
    with_group: bool,
    /// Also write a `fold` column with the test fold of every sample, for this many folds.
    #[arg(long)]
    folds: Option<usize>,
    /// Folds keep groups together.
    #[arg(long)]
    grouped: bool,
    /// Seed of the fold assignment.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Overwrite an existing output file.
    #[arg(long)]
    force: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Devices => cli::devices(),
        Command::Reproduce(a) => {
            let papers: Vec<u8> = match a.paper {
                Paper::Paper1 => vec![1],
                Paper::Paper2 => vec![2],
                Paper::Paper3 => vec![3],
                Paper::Paper4 => vec![4],
                Paper::Paper5 => vec![5],
                Paper::All => vec![1, 2, 3, 4, 5],
            };
            cli::reproduce(
                &papers,
                &tactile_eval::reproduce::ReproduceOptions {
                    out_dir: a.out,
                    seed: a.seed,
                    quick: a.quick,
                    force: a.force,
                },
            )
        }
        Command::Eval(a) => match descriptor_config(a.descriptor, a.descriptor_params) {
            Err(e) => Err(e),
            Ok(descriptor) => cli::eval(&cli::EvalRequest {
                data: to_source(&a.data),
                classifiers: a.classifiers,
                config: a.config,
                descriptor,
                folds: a.folds,
                grouped: a.grouped,
                seed: a.seed,
                repeats: a.repeats,
                jobs: a.jobs,
                out_dir: a.out,
                force: a.force,
            }),
        },
        Command::Import(a) => cli::import(&cli::ImportRequest {
            input: a.input,
            out: a.out,
            object: a.object,
            trial: a.trial,
            max_gap_ms: a.max_gap_ms,
            drop_gaps: a.drop_gaps,
            force: a.force,
        }),
        Command::Export(a) => cli::export(&cli::ExportRequest {
            data: to_source(&a.data),
            out: a.out,
            with_group: a.with_group,
            folds: a.folds,
            grouped: a.grouped,
            seed: a.seed,
            force: a.force,
        }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("tactile: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}

/// `--descriptor NAME [--descriptor-params JSON]` as a plug-in config.
fn descriptor_config(
    name: Option<String>,
    params: Option<String>,
) -> Result<Option<tactile_core::PluginConfig>, cli::CliError> {
    let Some(name) = name else {
        return Ok(None);
    };
    let params = match params {
        None => serde_json::json!({}),
        Some(text) => serde_json::from_str(&text).map_err(|e| cli::CliError {
            code: 2,
            message: format!("--descriptor-params is not JSON: {e}"),
        })?,
    };
    Ok(Some(tactile_core::PluginConfig::with_params(name, params)))
}

fn to_source(d: &DataArgs) -> cli::DataSource {
    cli::DataSource {
        data: d.data.clone(),
        labels: d.labels.clone(),
        label_col: d.label_col.clone(),
        group_col: d.group_col.clone(),
        npy_kind: match d.npy_kind {
            NpyKindArg::Tabular => tactile_eval::io::NpyKind::Tabular,
            NpyKindArg::Sequences => tactile_eval::io::NpyKind::Sequences,
            NpyKindArg::Images => tactile_eval::io::NpyKind::Images,
        },
        channels_first: d.channels_first,
        flatten_channel_axes: d.flatten_channel_axes,
    }
}
