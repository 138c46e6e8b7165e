//! Reading and writing recordings and datasets: the on-disk formats of the workspace, and
//! importers for the formats real tactile datasets come in.
//!
//! | what | read | write | format |
//! |---|---|---|---|
//! | recordings ([`Recording`]) | [`read_recordings`], [`RecordingReader`] | [`write_recordings`], [`RecordingWriter`] | JSON Lines, optionally gzip |
//! | datasets (tabular, sequences, images) | [`read_dataset`] | [`write_dataset`] | one JSON document, optionally gzip |
//! | tabular datasets | [`read_csv_table`] | [`write_csv_table`] | CSV with a header |
//! | NumPy arrays + labels CSV | [`read_npy_dataset`], [`read_npy_info`] | — | `.npy` / `.npy.gz` |
//! | per-sample labels | [`read_labels_csv`] | — | CSV with a header |
//! | iCub grasp dataset | [`read_icub_dir`], [`read_icub_file`] | — | the author's text format |
//! | Barrett recordings (paper 3), `.npz` | [`read_barrett_npz`] | [`write_barrett_npz`] | NumPy zip, layout in [`barrett_npz`] |
//! | Barrett recordings (paper 3), ROS 1 bag | [`read_barrett_bag`], [`bag_topics`] | — | `#ROSBAG V2.0`, see [`rosbag`] |
//! | fitted models (classifier, regressor, sequence models) | [`read_model`], [`parse_model`] | [`write_model`] | JSON `tactile-model` version 2 (version 1, the bare model, is migrated), see [`ModelFile`] |
//!
//! The Barrett readers return their own [`BarrettReadError`] (missing key or topic, shape,
//! dtype, length mismatch, truncated file, message layout, alignment; every variant names the
//! file), which converts into [`EvalError`] with `?`. Every other reader returns an [`EvalError::Format`] that names the file, the 1-based line (0 when
//! the format is not line-oriented) and what was expected, or an [`EvalError::Io`] with the
//! path. Nothing is read silently wrong: NaN or infinite values, ragged rows, missing columns
//! and unknown versions are errors. Every writer takes `force`: without it an existing file is
//! never overwritten ([`EvalError::WouldOverwrite`]). A writer writes to the path directly, so an
//! interrupted write leaves a partial file behind.
//!
//! # Compression
//! A path whose name ends in `.gz` is written gzip-compressed (fast level). Readers do not look at the name:
//! a file that starts with the gzip magic bytes `1f 8b` is decompressed, any other file is read
//! as it is. So `recordings.jsonl`, `recordings.jsonl.gz`, `table.csv.gz` and `x.npy.gz` all
//! work with the same functions.
//!
//! # Recordings file (`tactile-recordings`, version 1)
//! UTF-8 [JSON Lines](https://jsonlines.org): line 1 is the header
//!
//! ```text
//! {"format":"tactile-recordings","version":1}
//! ```
//!
//! and every further line is one [`Recording`] as serde writes it:
//!
//! ```text
//! {"device":"sim-hand","object":{"class":"apple","instance":"apple_03"},
//!  "action":{"primitive":"squeeze","configuration":[0.5],"speed":0.2},"trial":0,
//!  "frames":[{"time_s":0.0,"pads":[{"pad":"tip","unit":"Kilopascal","values":[101.2,99.8]}],
//!             "joint_positions":[0.1],"joint_torques":[]}]}
//! ```
//!
//! (shown wrapped here; in the file each recording is on one line). `object` may be `null`.
//! Blank lines are skipped. Numbers are written in the shortest form that parses back to the
//! same `f64`, and this crate parses them back bit-exactly (including `-0.0`, subnormals and
//! values such as `0.1 + 0.2`; it enables serde_json's `float_roundtrip` feature for that,
//! since serde_json's default parser is off by one unit in the last place on some inputs).
//! Another JSON reader must parse numbers with correct rounding to get the same bits. JSON has no NaN or infinity, so a recording holding one is
//! refused by the writer; readers and writers both run [`Recording::validate`] (at least one
//! frame, time never going back, the same pads in every frame).
//!
//! # Dataset file (`tactile-dataset`, version 1)
//! One UTF-8 JSON object with the keys in this order:
//!
//! ```text
//! {"format":"tactile-dataset","version":1,"kind":"tabular","data":{...}}
//! ```
//!
//! `kind` is `"tabular"`, `"sequences"` or `"images"` and `data` is the serde form of
//! [`TabularDataset`], [`SequenceDataset`] or [`ImageDataset`]: ndarray arrays are
//! `{"v":1,"dim":[rows,cols],"data":[row-major values]}`, labels are
//! `{"class_names":[...],"y":[...],"groups":[...]}` (plus `"targets":[...]` when present).
//! `kind` must come before `data` (the writer always puts it there), so the reader can decode
//! the data in one pass. The dataset is validated after reading (shapes, label ranges,
//! finite values) and before writing. Round trip is exact, class names and their order
//! included.
//!
//! # Tabular CSV
//! A header row of column names, then one row per sample. See [`read_csv_table`] for the
//! columns it understands and [`write_csv_table`] for what it writes (features, then `label`,
//! then optionally `group`, `target` and extra columns). Numbers are written in Rust's
//! shortest round-trip form (`0.30000000000000004`, `1e-300`, `-0.0`), so CSV export and
//! import are exact too, except that a CSV has no place for a class without samples (import
//! with [`ClassOrder::Given`] to restore the full class list).
//!
//! # NumPy arrays
//! `.npy` (any version, C or Fortran order) of `u8`, `i8`, `u16`, `i16`, `u32`, `i32`, `f32` or
//! `f64`, read with the `ndarray-npy` crate and converted exactly to `f64`, plus a labels CSV
//! with one row per sample; see [`read_npy_dataset`].

use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Read, Write};
use std::path::Path;

use flate2::Compression;
use flate2::read::MultiGzDecoder;
use flate2::write::GzEncoder;
use serde::Serialize;
use tactile_core::{ImageDataset, Labels, SequenceDataset, TabularDataset};

use crate::{EvalError, Result};

pub mod barrett;
pub mod barrett_npz;
mod csv_table;
mod export;
mod format;
mod icub;
pub mod model;
mod npy;
pub mod rosbag;

pub use barrett::{
    AlignError, AlignOptions, AlignReport, BarrettReadError, BarrettResult, BarrettStreams,
    GapPolicy, JointSample, RecordingMeta, Reference, TactileSample, align,
};
pub use barrett_npz::{
    NpzKeys, NpzReadOptions, read_barrett_npz, read_barrett_npz_meta, read_barrett_npz_streams,
    write_barrett_npz,
};
pub use csv_table::{ClassOrder, CsvOptions, LabelOptions, read_csv_table, read_labels_csv};
pub use export::{ExportOptions, write_csv_table};
pub use format::{
    DATASET_FORMAT, DATASET_VERSION, RECORDINGS_FORMAT, RECORDINGS_VERSION, RecordingReader,
    RecordingWriter, read_dataset, read_recordings, write_dataset, write_recordings,
};
pub use icub::{
    ICUB_FINGERS, IcubOptions, final_frame_tabular, icub_channel_names, read_icub_dir,
    read_icub_file,
};
pub use model::{
    MODEL_FORMAT, MODEL_VERSION, MODEL_VERSIONS_READ, ModelFile, model_to_string, parse_model,
    read_model, write_model,
};
pub use npy::{NpyInfo, NpyKind, NpyOptions, read_npy_dataset, read_npy_f64, read_npy_info};
pub use rosbag::{
    BagOptions, BagTopic, TimeSource, bag_topics, read_barrett_bag, read_barrett_bag_streams,
};

// For the intra-doc links of the module docs.
#[allow(unused_imports)]
use tactile_core::Recording;

/// A dataset of any of the three shapes, as a reader that can return more than one gives it.
#[derive(Debug, Clone, PartialEq)]
pub enum Dataset {
    /// Samples × features.
    Tabular(TabularDataset),
    /// Variable-length multichannel time series.
    Sequences(SequenceDataset),
    /// Single-frame tactile images.
    Images(ImageDataset),
}

impl Dataset {
    /// `"tabular"`, `"sequences"` or `"images"` (the `kind` of the dataset file).
    ///
    /// ```
    /// # use tactile_core::{Labels, TabularDataset};
    /// # use tactile_eval::io::Dataset;
    /// let t = TabularDataset::new(ndarray::array![[1.0]], vec!["f".into()],
    ///     Labels::new(vec!["a".into()], vec![0]).unwrap()).unwrap();
    /// assert_eq!(Dataset::Tabular(t).kind(), "tabular");
    /// ```
    pub fn kind(&self) -> &'static str {
        self.as_ref().kind()
    }

    /// The labels, whatever the shape.
    pub fn labels(&self) -> &Labels {
        match self {
            Dataset::Tabular(d) => &d.labels,
            Dataset::Sequences(d) => &d.labels,
            Dataset::Images(d) => &d.labels,
        }
    }

    /// Number of samples.
    pub fn n_samples(&self) -> usize {
        self.labels().len()
    }

    /// A borrowed view, for [`write_dataset`].
    pub fn as_ref(&self) -> DatasetRef<'_> {
        match self {
            Dataset::Tabular(d) => DatasetRef::Tabular(d),
            Dataset::Sequences(d) => DatasetRef::Sequences(d),
            Dataset::Images(d) => DatasetRef::Images(d),
        }
    }

    /// The tabular dataset, if that is what this is.
    pub fn into_tabular(self) -> Option<TabularDataset> {
        match self {
            Dataset::Tabular(d) => Some(d),
            _ => None,
        }
    }

    /// The sequence dataset, if that is what this is.
    pub fn into_sequences(self) -> Option<SequenceDataset> {
        match self {
            Dataset::Sequences(d) => Some(d),
            _ => None,
        }
    }

    /// The image dataset, if that is what this is.
    pub fn into_images(self) -> Option<ImageDataset> {
        match self {
            Dataset::Images(d) => Some(d),
            _ => None,
        }
    }
}

impl From<TabularDataset> for Dataset {
    fn from(d: TabularDataset) -> Self {
        Dataset::Tabular(d)
    }
}

impl From<SequenceDataset> for Dataset {
    fn from(d: SequenceDataset) -> Self {
        Dataset::Sequences(d)
    }
}

impl From<ImageDataset> for Dataset {
    fn from(d: ImageDataset) -> Self {
        Dataset::Images(d)
    }
}

/// A borrowed dataset of any shape, so [`write_dataset`] needs no clone.
///
/// `&TabularDataset`, `&SequenceDataset`, `&ImageDataset` and `&Dataset` all convert into it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum DatasetRef<'a> {
    /// Samples × features.
    Tabular(&'a TabularDataset),
    /// Time series.
    Sequences(&'a SequenceDataset),
    /// Images.
    Images(&'a ImageDataset),
}

impl DatasetRef<'_> {
    /// `"tabular"`, `"sequences"` or `"images"`.
    pub fn kind(&self) -> &'static str {
        match self {
            DatasetRef::Tabular(_) => "tabular",
            DatasetRef::Sequences(_) => "sequences",
            DatasetRef::Images(_) => "images",
        }
    }

    /// The labels.
    pub fn labels(&self) -> &Labels {
        match self {
            DatasetRef::Tabular(d) => &d.labels,
            DatasetRef::Sequences(d) => &d.labels,
            DatasetRef::Images(d) => &d.labels,
        }
    }

    /// Run the dataset's own `validate`.
    fn validate(&self) -> tactile_core::Result<()> {
        match self {
            DatasetRef::Tabular(d) => d.validate(),
            DatasetRef::Sequences(d) => d.validate(),
            DatasetRef::Images(d) => d.validate(),
        }
    }
}

impl<'a> From<&'a TabularDataset> for DatasetRef<'a> {
    fn from(d: &'a TabularDataset) -> Self {
        DatasetRef::Tabular(d)
    }
}

impl<'a> From<&'a SequenceDataset> for DatasetRef<'a> {
    fn from(d: &'a SequenceDataset) -> Self {
        DatasetRef::Sequences(d)
    }
}

impl<'a> From<&'a ImageDataset> for DatasetRef<'a> {
    fn from(d: &'a ImageDataset) -> Self {
        DatasetRef::Images(d)
    }
}

impl<'a> From<&'a Dataset> for DatasetRef<'a> {
    fn from(d: &'a Dataset) -> Self {
        d.as_ref()
    }
}

// ---------------------------------------------------------------------------------------------
// Shared helpers.

/// A format error at `line` of `path`.
pub(crate) fn format_err(path: &Path, line: usize, reason: impl Into<String>) -> EvalError {
    EvalError::Format {
        path: path.to_path_buf(),
        line,
        reason: reason.into(),
    }
}

/// Open `path` for reading, transparently decompressing gzip (detected by its magic bytes).
pub(crate) fn open_read(path: &Path) -> Result<Box<dyn BufRead>> {
    let file = File::open(path).map_err(|e| EvalError::io(path, e))?;
    let mut reader = BufReader::with_capacity(1 << 16, file);
    let head = reader.fill_buf().map_err(|e| EvalError::io(path, e))?;
    if head.starts_with(&[0x1f, 0x8b]) {
        Ok(Box::new(BufReader::with_capacity(
            1 << 16,
            MultiGzDecoder::new(reader),
        )))
    } else {
        Ok(Box::new(reader))
    }
}

/// Open `path` for reading as a plain [`Read`] (gzip decompressed).
pub(crate) fn open_read_raw(path: &Path) -> Result<Box<dyn Read>> {
    Ok(Box::new(open_read(path)?))
}

/// True when the file name ends in `.gz`.
pub(crate) fn is_gz_path(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gz"))
}

/// A file being written: plain or gzip, finished explicitly so errors are not lost on drop.
pub(crate) enum OutFile {
    Plain(BufWriter<File>),
    // The outer buffer matters: serde and csv write a few bytes at a time, and every write
    // into a GzEncoder runs the compressor.
    Gz(BufWriter<GzEncoder<File>>),
}

/// Open `path` for writing: a new file, or — only with `force` — an existing one truncated.
/// The existence check and the creation are one atomic `create_new` open, so nothing the
/// user has is replaced without `force` (the error kind is then `AlreadyExists`).
pub(crate) fn open_for_writing(path: &Path, force: bool) -> std::io::Result<File> {
    let mut opts = std::fs::OpenOptions::new();
    opts.write(true);
    if force {
        opts.create(true).truncate(true);
    } else {
        opts.create_new(true);
    }
    opts.open(path)
}

/// [`open_for_writing`] with the crate's errors: [`EvalError::WouldOverwrite`] for an
/// existing file without `force`, else [`EvalError::Io`].
pub(crate) fn create_file(path: &Path, force: bool) -> Result<File> {
    open_for_writing(path, force).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            EvalError::WouldOverwrite {
                path: path.to_path_buf(),
            }
        } else {
            EvalError::io(path, e)
        }
    })
}

impl OutFile {
    /// Create `path` (never replacing an existing file unless `force`); gzip when it ends in
    /// `.gz`.
    pub(crate) fn create(path: &Path, force: bool) -> Result<Self> {
        let file = create_file(path, force)?;
        Ok(if is_gz_path(path) {
            OutFile::Gz(BufWriter::with_capacity(
                1 << 16,
                GzEncoder::new(file, Compression::fast()),
            ))
        } else {
            OutFile::Plain(BufWriter::with_capacity(1 << 16, file))
        })
    }

    /// Flush everything (and write the gzip trailer).
    pub(crate) fn finish(self, path: &Path) -> Result<()> {
        let file = match self {
            OutFile::Plain(w) => w
                .into_inner()
                .map_err(|e| EvalError::io(path, e.into_error()))?,
            OutFile::Gz(w) => w
                .into_inner()
                .map_err(|e| EvalError::io(path, e.into_error()))?
                .finish()
                .map_err(|e| EvalError::io(path, e))?,
        };
        file.sync_all().map_err(|e| EvalError::io(path, e))
    }
}

impl Write for OutFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            OutFile::Plain(w) => w.write(buf),
            OutFile::Gz(w) => w.write(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            OutFile::Plain(w) => w.flush(),
            OutFile::Gz(w) => w.flush(),
        }
    }
}
