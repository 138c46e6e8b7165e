//! The workspace's own formats: recordings as JSON Lines, datasets as one JSON document
//! (specified in the [module docs](super)).

use std::fmt;
use std::io::{BufRead, Read, Write};
use std::path::{Path, PathBuf};

use serde::de::{self, DeserializeSeed, IgnoredAny, MapAccess, Visitor};
use serde::{Deserialize, Serialize};
use tactile_core::{Error, Recording};

use super::{Dataset, DatasetRef, OutFile, format_err, open_read};
use crate::{EvalError, Result};

/// The `format` value of a recordings file's header line.
pub const RECORDINGS_FORMAT: &str = "tactile-recordings";
/// The recordings format version this crate writes and reads.
pub const RECORDINGS_VERSION: u32 = 1;
/// The `format` value of a dataset file.
pub const DATASET_FORMAT: &str = "tactile-dataset";
/// The dataset format version this crate writes and reads.
pub const DATASET_VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
struct RecordingsHeader {
    format: String,
    version: u32,
}

/// Check that a recording can be stored: [`Recording::validate`] plus finiteness of every
/// number JSON would otherwise turn into `null` (time, joints, torques, action).
fn check_storable(r: &Recording, index: usize) -> tactile_core::Result<()> {
    r.validate()?;
    let non_finite = |what: String, row: usize, col: usize, value: f64| Error::NonFinite {
        what: format!("recording {index}: {what}"),
        row,
        col,
        value,
    };
    if !r.action.speed.is_finite() {
        return Err(non_finite("action speed".into(), 0, 0, r.action.speed));
    }
    if let Some((c, &v)) = r
        .action
        .configuration
        .iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
    {
        return Err(non_finite("action configuration".into(), 0, c, v));
    }
    for (i, f) in r.frames.iter().enumerate() {
        if !f.time_s.is_finite() {
            return Err(non_finite("frame time_s".into(), i, 0, f.time_s));
        }
        for (name, vals) in [
            ("joint_positions", &f.joint_positions),
            ("joint_torques", &f.joint_torques),
        ] {
            if let Some((c, &v)) = vals.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(non_finite(name.into(), i, c, v));
            }
        }
    }
    Ok(())
}

/// Writes a recordings file one [`Recording`] at a time (for simulators that produce more than
/// fits in memory).
///
/// ```
/// # use tactile_core::{Action, Frame, Recording};
/// # use tactile_eval::io::{RecordingWriter, read_recordings};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("r.jsonl.gz");
/// let rec = Recording { device: "d".into(), object: None, action: Action::default(), trial: 0,
///     frames: vec![Frame { time_s: 0.1 + 0.2, ..Frame::default() }] };
/// let mut w = RecordingWriter::create(&path, false).unwrap();
/// w.write(&rec).unwrap();
/// w.finish().unwrap();
/// assert_eq!(read_recordings(&path).unwrap(), vec![rec]);
/// ```
pub struct RecordingWriter {
    path: PathBuf,
    out: OutFile,
    count: usize,
}

impl RecordingWriter {
    /// Create the file (gzip when its name ends in `.gz`) and write the header line.
    ///
    /// # Errors
    /// [`EvalError::WouldOverwrite`] when the file exists and `force` is false;
    /// [`EvalError::Io`].
    pub fn create(path: impl AsRef<Path>, force: bool) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let mut out = OutFile::create(&path, force)?;
        let header = RecordingsHeader {
            format: RECORDINGS_FORMAT.into(),
            version: RECORDINGS_VERSION,
        };
        serde_json::to_writer(&mut out, &header).map_err(|e| EvalError::io(&path, e.into()))?;
        out.write_all(b"\n").map_err(|e| EvalError::io(&path, e))?;
        Ok(Self {
            path,
            out,
            count: 0,
        })
    }

    /// Append one recording as one line.
    ///
    /// # Errors
    /// [`EvalError::Core`] when the recording does not validate or holds a NaN or infinite
    /// number (which JSON cannot store); nothing is written then. [`EvalError::Io`].
    pub fn write(&mut self, recording: &Recording) -> Result<()> {
        check_storable(recording, self.count)?;
        let line =
            serde_json::to_vec(recording).map_err(|e| EvalError::io(&self.path, e.into()))?;
        self.out
            .write_all(&line)
            .and_then(|()| self.out.write_all(b"\n"))
            .map_err(|e| EvalError::io(&self.path, e))?;
        self.count += 1;
        Ok(())
    }

    /// Number of recordings written so far.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Flush and close the file. Dropping a writer without `finish` may lose the tail of the
    /// file (a gzip file is then unreadable).
    ///
    /// # Errors
    /// [`EvalError::Io`].
    pub fn finish(self) -> Result<()> {
        self.out.finish(&self.path)
    }
}

/// Reads a recordings file one [`Recording`] at a time; an iterator of `Result<Recording>`.
///
/// Iteration stops after the first error.
pub struct RecordingReader {
    path: PathBuf,
    reader: Box<dyn BufRead>,
    line: usize,
    buf: String,
    done: bool,
}

impl RecordingReader {
    /// Open the file (plain or gzip) and check its header line.
    ///
    /// # Errors
    /// [`EvalError::Io`]; [`EvalError::Format`] when line 1 is not a
    /// `{"format":"tactile-recordings","version":1}` header.
    pub fn open(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let mut reader = open_read(&path)?;
        let mut buf = String::new();
        let n = reader
            .read_line(&mut buf)
            .map_err(|e| read_err(&path, 1, e))?;
        let expected = format!(
            "expected the header {{\"format\":\"{RECORDINGS_FORMAT}\",\"version\":{RECORDINGS_VERSION}}}"
        );
        if n == 0 {
            return Err(format_err(&path, 1, format!("empty file; {expected}")));
        }
        let header: RecordingsHeader = serde_json::from_str(buf.trim_end())
            .map_err(|e| format_err(&path, 1, format!("{expected}: {e}")))?;
        if header.format != RECORDINGS_FORMAT {
            return Err(format_err(
                &path,
                1,
                format!(
                    "this is a `{}` file, not `{RECORDINGS_FORMAT}`",
                    header.format
                ),
            ));
        }
        if header.version != RECORDINGS_VERSION {
            return Err(format_err(
                &path,
                1,
                format!(
                    "{RECORDINGS_FORMAT} version {} is not supported (this reader knows version {RECORDINGS_VERSION})",
                    header.version
                ),
            ));
        }
        Ok(Self {
            path,
            reader,
            line: 1,
            buf,
            done: false,
        })
    }

    fn next_recording(&mut self) -> Option<Result<Recording>> {
        loop {
            self.buf.clear();
            self.line += 1;
            match self.reader.read_line(&mut self.buf) {
                Ok(0) => return None,
                Ok(_) => {}
                Err(e) => return Some(Err(read_err(&self.path, self.line, e))),
            }
            let text = self.buf.trim();
            if text.is_empty() {
                continue;
            }
            let rec: Recording = match serde_json::from_str(text) {
                Ok(r) => r,
                Err(e) => {
                    return Some(Err(format_err(
                        &self.path,
                        self.line,
                        format!("not a valid recording (column {}): {e}", e.column()),
                    )));
                }
            };
            if let Err(e) = rec.validate() {
                return Some(Err(format_err(
                    &self.path,
                    self.line,
                    format!("the recording does not validate: {e}"),
                )));
            }
            return Some(Ok(rec));
        }
    }
}

impl Iterator for RecordingReader {
    type Item = Result<Recording>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.done {
            return None;
        }
        let item = self.next_recording();
        if !matches!(item, Some(Ok(_))) {
            self.done = true;
        }
        item
    }
}

/// An I/O error while reading: invalid UTF-8 and corrupt gzip data are format errors.
fn read_err(path: &Path, line: usize, e: std::io::Error) -> EvalError {
    match e.kind() {
        std::io::ErrorKind::InvalidData | std::io::ErrorKind::UnexpectedEof => {
            format_err(path, line, format!("unreadable data: {e}"))
        }
        _ => EvalError::io(path, e),
    }
}

/// Write recordings to a JSON Lines file (gzip when the name ends in `.gz`).
///
/// Format: see the [module docs](super#recordings-file-tactile-recordings-version-1).
///
/// # Errors
/// [`EvalError::WouldOverwrite`] when the file exists and `force` is false; [`EvalError::Core`]
/// when a recording does not validate or holds a non-finite number (the file is then left
/// incomplete); [`EvalError::Io`].
pub fn write_recordings(
    path: impl AsRef<Path>,
    recordings: &[Recording],
    force: bool,
) -> Result<()> {
    let path = path.as_ref();
    // Check everything first so a bad recording does not leave a half-written file behind.
    for (i, r) in recordings.iter().enumerate() {
        check_storable(r, i)?;
    }
    let mut w = RecordingWriter::create(path, force)?;
    for r in recordings {
        w.write(r)?;
    }
    w.finish()
}

/// Read every recording of a JSON Lines file (plain or gzip).
///
/// ```
/// # use tactile_core::{Action, Frame, Recording};
/// # use tactile_eval::io::{read_recordings, write_recordings};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("r.jsonl");
/// let rec = Recording { device: "d".into(), object: None, action: Action::default(), trial: 2,
///     frames: vec![Frame { time_s: 1e-300, ..Frame::default() }] };
/// write_recordings(&path, &[rec.clone()], false).unwrap();
/// assert_eq!(read_recordings(&path).unwrap(), vec![rec.clone()]);
/// assert!(write_recordings(&path, &[rec], false).is_err()); // no overwrite without force
/// ```
///
/// # Errors
/// [`EvalError::Io`] (missing file, with its path); [`EvalError::Format`] with the line number
/// for a missing or wrong header, a line that is not a recording, or a recording that does
/// not validate.
pub fn read_recordings(path: impl AsRef<Path>) -> Result<Vec<Recording>> {
    RecordingReader::open(path)?.collect()
}

#[derive(Serialize)]
struct DatasetEnvelopeOut<'a> {
    format: &'static str,
    version: u32,
    kind: &'static str,
    data: DatasetRef<'a>,
}

/// Write a dataset as one JSON document (gzip when the name ends in `.gz`).
///
/// Format: see the [module docs](super#dataset-file-tactile-dataset-version-1).
///
/// ```
/// # use tactile_core::{Labels, TabularDataset};
/// # use tactile_eval::io::{Dataset, read_dataset, write_dataset};
/// let d = TabularDataset::new(ndarray::array![[0.1 + 0.2, -0.0]], vec!["a".into(), "b".into()],
///     Labels::new(vec!["x".into(), "unused".into()], vec![0]).unwrap()).unwrap();
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("d.json");
/// write_dataset(&path, &d, false).unwrap();
/// assert_eq!(read_dataset(&path).unwrap(), Dataset::Tabular(d));
/// ```
///
/// # Errors
/// [`EvalError::WouldOverwrite`] when the file exists and `force` is false; [`EvalError::Core`]
/// when the dataset does not validate or a target is not finite; [`EvalError::Io`].
pub fn write_dataset<'a>(
    path: impl AsRef<Path>,
    dataset: impl Into<DatasetRef<'a>>,
    force: bool,
) -> Result<()> {
    let path = path.as_ref();
    let data = dataset.into();
    data.validate()?;
    if let Some(t) = &data.labels().targets
        && let Some((i, &v)) = t.iter().enumerate().find(|(_, v)| !v.is_finite())
    {
        return Err(Error::NonFinite {
            what: "targets".into(),
            row: i,
            col: 0,
            value: v,
        }
        .into());
    }
    let env = DatasetEnvelopeOut {
        format: DATASET_FORMAT,
        version: DATASET_VERSION,
        kind: data.kind(),
        data,
    };
    let mut out = OutFile::create(path, force)?;
    serde_json::to_writer(&mut out, &env).map_err(|e| EvalError::io(path, e.into()))?;
    out.write_all(b"\n").map_err(|e| EvalError::io(path, e))?;
    out.finish(path)
}

/// Read a dataset file written by [`write_dataset`] (plain or gzip).
///
/// # Errors
/// [`EvalError::Io`]; [`EvalError::Format`] (with the line of the JSON error) when the file is
/// not a `tactile-dataset` document, has another version, an unknown `kind`, `data` before
/// `kind`, or data that does not validate.
pub fn read_dataset(path: impl AsRef<Path>) -> Result<Dataset> {
    let path = path.as_ref();
    let mut text = String::new();
    open_read(path)?
        .read_to_string(&mut text)
        .map_err(|e| read_err(path, 0, e))?;
    if text.trim().is_empty() {
        return Err(format_err(
            path,
            1,
            format!("empty file; expected a {DATASET_FORMAT} JSON document"),
        ));
    }
    let mut de = serde_json::Deserializer::from_str(&text);
    let dataset = EnvelopeSeed
        .deserialize(&mut de)
        .and_then(|d| de.end().map(|()| d))
        .map_err(|e| format_err(path, e.line(), e.to_string()))?;
    let check = match &dataset {
        Dataset::Tabular(d) => d.validate(),
        Dataset::Sequences(d) => d.validate(),
        Dataset::Images(d) => d.validate(),
    };
    check.map_err(|e| format_err(path, 0, format!("the dataset does not validate: {e}")))?;
    Ok(dataset)
}

/// Decodes the dataset envelope in one pass, choosing the data type from `kind`.
struct EnvelopeSeed;

impl<'de> DeserializeSeed<'de> for EnvelopeSeed {
    type Value = Dataset;

    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Dataset, D::Error> {
        d.deserialize_map(EnvelopeVisitor)
    }
}

struct EnvelopeVisitor;

impl<'de> Visitor<'de> for EnvelopeVisitor {
    type Value = Dataset;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "a {{\"format\":\"{DATASET_FORMAT}\",\"version\":{DATASET_VERSION},\"kind\":...,\"data\":...}} object"
        )
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Dataset, A::Error> {
        let mut format_seen = false;
        let mut version_seen = false;
        let mut kind: Option<String> = None;
        let mut data: Option<Dataset> = None;
        while let Some(key) = map.next_key::<String>()? {
            match key.as_str() {
                "format" => {
                    let f: String = map.next_value()?;
                    if f != DATASET_FORMAT {
                        return Err(de::Error::custom(format!(
                            "this is a `{f}` file, not `{DATASET_FORMAT}`"
                        )));
                    }
                    format_seen = true;
                }
                "version" => {
                    let v: u64 = map.next_value()?;
                    if v != u64::from(DATASET_VERSION) {
                        return Err(de::Error::custom(format!(
                            "{DATASET_FORMAT} version {v} is not supported (this reader knows version {DATASET_VERSION})"
                        )));
                    }
                    version_seen = true;
                }
                "kind" => kind = Some(map.next_value()?),
                "data" => {
                    let k = kind.as_deref().ok_or_else(|| {
                        de::Error::custom("`kind` must come before `data` in a dataset file")
                    })?;
                    data = Some(match k {
                        "tabular" => Dataset::Tabular(map.next_value()?),
                        "sequences" => Dataset::Sequences(map.next_value()?),
                        "images" => Dataset::Images(map.next_value()?),
                        other => {
                            return Err(de::Error::custom(format!(
                                "unknown dataset kind `{other}`; expected tabular, sequences or images"
                            )));
                        }
                    });
                }
                _ => {
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        if !format_seen {
            return Err(de::Error::custom(format!(
                "no `format` key: not a {DATASET_FORMAT} file"
            )));
        }
        if !version_seen {
            return Err(de::Error::missing_field("version"));
        }
        data.ok_or_else(|| de::Error::missing_field("data"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{Array2, Array3, array};
    use tactile_core::{
        Action, Frame, ImageDataset, Labels, ObjectId, PadReading, SequenceDataset, TabularDataset,
        Unit,
    };

    fn awkward() -> Vec<f64> {
        vec![
            0.1 + 0.2,
            1e-300,
            -0.0,
            0.0,
            5e-324,
            f64::MIN_POSITIVE,
            2.225_073_858_507_201e-308, // largest subnormal
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            1.0 / 3.0,
            123_456_789.123_456_79,
            9_007_199_254_740_993.0,
            std::f64::consts::PI,
            -2.5e-12,
            1.7976931348623157e308,
        ]
    }

    fn rec(values: Vec<f64>) -> Recording {
        Recording {
            device: "sim-hand \"quoted\" ✓".into(),
            object: Some(ObjectId {
                class: "apple".into(),
                instance: "apple_03".into(),
            }),
            action: Action {
                primitive: "squeeze".into(),
                configuration: vec![0.5, -0.0],
                speed: 0.1 + 0.2,
            },
            trial: 7,
            frames: vec![
                Frame {
                    time_s: 0.0,
                    pads: vec![PadReading {
                        pad: "tip".into(),
                        unit: Unit::Kilopascal,
                        values: values.clone(),
                    }],
                    joint_positions: values.clone(),
                    joint_torques: vec![],
                },
                Frame {
                    time_s: 0.1 + 0.2,
                    pads: vec![PadReading {
                        pad: "tip".into(),
                        unit: Unit::Kilopascal,
                        values: values.iter().map(|v| -v).collect(),
                    }],
                    joint_positions: values.clone(),
                    joint_torques: values,
                },
            ],
        }
    }

    fn bits(r: &Recording) -> Vec<u64> {
        let mut out = vec![r.action.speed.to_bits()];
        out.extend(r.action.configuration.iter().map(|v| v.to_bits()));
        for f in &r.frames {
            out.push(f.time_s.to_bits());
            out.extend(f.tactile_values().iter().map(|v| v.to_bits()));
            out.extend(f.joint_positions.iter().map(|v| v.to_bits()));
            out.extend(f.joint_torques.iter().map(|v| v.to_bits()));
        }
        out
    }

    #[test]
    fn empty_file_and_missing_file_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("empty.jsonl");
        std::fs::write(&p, "").unwrap();
        let e = read_recordings(&p).unwrap_err();
        assert!(
            matches!(&e, EvalError::Format { line: 1, reason, .. } if reason.contains("empty")),
            "{e}"
        );
        let missing = dir.path().join("nope.jsonl");
        let e = read_recordings(&missing).unwrap_err();
        assert!(
            matches!(&e, EvalError::Io { path, .. } if path == &missing),
            "{e}"
        );
        assert!(matches!(read_dataset(&missing), Err(EvalError::Io { .. })));
        std::fs::write(&p, "  \n").unwrap();
        assert!(matches!(read_dataset(&p), Err(EvalError::Format { .. })));
    }

    #[test]
    fn header_only_is_zero_recordings_and_empty_slice_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.jsonl");
        write_recordings(&p, &[], false).unwrap();
        assert_eq!(
            std::fs::read_to_string(&p).unwrap(),
            "{\"format\":\"tactile-recordings\",\"version\":1}\n"
        );
        assert!(read_recordings(&p).unwrap().is_empty());
    }

    #[test]
    fn recordings_round_trip_bit_exactly_plain_and_gz() {
        let dir = tempfile::tempdir().unwrap();
        let recs = vec![rec(awkward()), rec(vec![1.0, 2.0])];
        for name in ["r.jsonl", "r.jsonl.gz"] {
            let p = dir.path().join(name);
            write_recordings(&p, &recs, false).unwrap();
            let back = read_recordings(&p).unwrap();
            assert_eq!(back.len(), 2);
            for (a, b) in recs.iter().zip(&back) {
                assert_eq!(bits(a), bits(b));
                assert_eq!(a.device, b.device);
                assert_eq!(a.object, b.object);
            }
            // -0.0 == 0.0 under PartialEq; the bit comparison above is the real check.
            assert_eq!(back, recs);
        }
        let raw = std::fs::read(dir.path().join("r.jsonl.gz")).unwrap();
        assert_eq!(&raw[..2], &[0x1f, 0x8b]);
    }

    #[test]
    fn random_bit_patterns_round_trip() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut vals = Vec::new();
        while vals.len() < 20_000 {
            let v = f64::from_bits(rng.random::<u64>());
            if v.is_finite() {
                vals.push(v);
            }
        }
        // Also decimal-looking values, the common case in sensor data.
        for _ in 0..20_000 {
            vals.push((rng.random_range(-1e6..1e6_f64) * 1e3).round() / 1e3);
        }
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.jsonl");
        let r = rec(vals);
        write_recordings(&p, std::slice::from_ref(&r), false).unwrap();
        let back = read_recordings(&p).unwrap();
        assert_eq!(bits(&r), bits(&back[0]));
    }

    #[test]
    fn writer_refuses_overwrite_and_non_finite() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.jsonl");
        write_recordings(&p, &[rec(vec![1.0])], false).unwrap();
        assert!(matches!(
            write_recordings(&p, &[rec(vec![2.0])], false),
            Err(EvalError::WouldOverwrite { .. })
        ));
        assert_eq!(
            read_recordings(&p).unwrap()[0].frames[0].pads[0].values,
            [1.0]
        );
        write_recordings(&p, &[rec(vec![2.0])], true).unwrap();
        assert_eq!(
            read_recordings(&p).unwrap()[0].frames[0].pads[0].values,
            [2.0]
        );

        let mut bad = rec(vec![1.0]);
        bad.frames[1].joint_torques = vec![0.0, f64::INFINITY];
        let q = dir.path().join("bad.jsonl");
        let e = write_recordings(&q, &[rec(vec![1.0]), bad], false).unwrap_err();
        assert!(
            matches!(&e, EvalError::Core(Error::NonFinite { row: 1, col: 1, what, .. }) if what.contains("recording 1")),
            "{e}"
        );
        assert!(!q.exists(), "nothing written when a recording is bad");
        let mut nan = rec(vec![1.0]);
        nan.frames[0].pads[0].values[0] = f64::NAN;
        assert!(matches!(
            write_recordings(&q, &[nan], false),
            Err(EvalError::Core(Error::NonFinite { .. }))
        ));
        let mut empty = rec(vec![1.0]);
        empty.frames.clear();
        assert!(matches!(
            write_recordings(&q, &[empty], false),
            Err(EvalError::Core(Error::Empty { .. }))
        ));
    }

    #[test]
    fn malformed_recordings_files_name_the_line() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.jsonl");
        let good = serde_json::to_string(&rec(vec![1.0])).unwrap();
        let cases: Vec<(String, usize, &str)> = vec![
            (good.clone(), 1, "header"),
            (
                "{\"format\":\"tactile-dataset\",\"version\":1}\n".into(),
                1,
                "not `tactile-recordings`",
            ),
            (
                "{\"format\":\"tactile-recordings\",\"version\":2}\n".into(),
                1,
                "version 2",
            ),
            (
                format!(
                    "{{\"format\":\"tactile-recordings\",\"version\":1}}\n{good}\n\n{{\"device\":1}}\n"
                ),
                4,
                "not a valid recording",
            ),
            (
                format!(
                    "{{\"format\":\"tactile-recordings\",\"version\":1}}\n{}\n",
                    good.replace("\"time_s\":0.30000000000000004", "\"time_s\":-1.0")
                ),
                2,
                "does not validate",
            ),
        ];
        for (text, line, needle) in cases {
            std::fs::write(&p, &text).unwrap();
            let e = read_recordings(&p).unwrap_err();
            match &e {
                EvalError::Format {
                    line: l, reason, ..
                } => {
                    assert_eq!(*l, line, "{e}");
                    assert!(reason.contains(needle), "{e}");
                }
                other => panic!("expected a format error, got {other}"),
            }
        }
    }

    #[test]
    fn truncated_gzip_recordings_are_a_typed_error() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.jsonl.gz");
        write_recordings(&p, &[rec(awkward()), rec(awkward())], false).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        let q = dir.path().join("cut.jsonl.gz");
        std::fs::write(&q, &bytes[..bytes.len() / 2]).unwrap();
        let e = read_recordings(&q).unwrap_err();
        assert!(matches!(e, EvalError::Format { .. }), "{e}");
    }

    fn labels() -> Labels {
        let mut l = Labels::with_groups(
            vec!["b".into(), "a".into(), "never".into()],
            vec![0, 1, 0],
            vec!["g1".into(), "g2".into(), "g1".into()],
        )
        .unwrap();
        l.targets = Some(vec![0.1 + 0.2, -0.0, 1e-300]);
        l
    }

    #[test]
    fn every_dataset_kind_round_trips_exactly() {
        let dir = tempfile::tempdir().unwrap();
        let a = awkward();
        let x = Array2::from_shape_fn((3, 4), |(i, j)| a[(i * 4 + j) % a.len()]);
        let tab = TabularDataset::new(
            x.clone(),
            vec!["f,1".into(), "f\"2".into(), "é".into(), "".into()],
            labels(),
        )
        .unwrap();
        let seq = SequenceDataset::new(
            vec![x.clone(), x.select(ndarray::Axis(0), &[0]), x.clone()],
            (0..4).map(|i| format!("c{i}")).collect(),
            labels(),
        )
        .unwrap();
        let img = ImageDataset::new(
            Array3::from_shape_fn((3, 2, 2), |(i, r, c)| a[(i * 4 + r * 2 + c) % a.len()]),
            labels(),
        )
        .unwrap();
        for (i, d) in [
            Dataset::Tabular(tab),
            Dataset::Sequences(seq),
            Dataset::Images(img),
        ]
        .into_iter()
        .enumerate()
        {
            for ext in ["json", "json.gz"] {
                let p = dir.path().join(format!("d{i}.{ext}"));
                write_dataset(&p, &d, false).unwrap();
                let back = read_dataset(&p).unwrap();
                assert_eq!(back, d);
                assert_eq!(
                    serde_json::to_string(&back.as_ref()).unwrap(),
                    serde_json::to_string(&d.as_ref()).unwrap(),
                    "bit-exact (the JSON text of -0.0 differs from 0.0)"
                );
                assert!(matches!(
                    write_dataset(&p, &d, false),
                    Err(EvalError::WouldOverwrite { .. })
                ));
            }
        }
        let text = std::fs::read_to_string(dir.path().join("d0.json")).unwrap();
        assert!(text.starts_with(
            "{\"format\":\"tactile-dataset\",\"version\":1,\"kind\":\"tabular\",\"data\":{"
        ));
    }

    #[test]
    fn dataset_writer_refuses_invalid_data() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("d.json");
        let mut l = labels();
        l.targets = Some(vec![0.0, f64::NAN, 1.0]);
        let t = TabularDataset {
            x: array![[1.0], [2.0], [3.0]],
            feature_names: vec!["f".into()],
            labels: l,
        };
        assert!(matches!(
            write_dataset(&p, &t, false),
            Err(EvalError::Core(Error::NonFinite { row: 1, .. }))
        ));
        let t = TabularDataset {
            x: array![[1.0], [f64::INFINITY], [3.0]],
            feature_names: vec!["f".into()],
            labels: labels(),
        };
        assert!(matches!(
            write_dataset(&p, &t, false),
            Err(EvalError::Core(Error::NonFinite { .. }))
        ));
        assert!(!p.exists());
    }

    #[test]
    fn malformed_dataset_files_are_format_errors() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("d.json");
        let t =
            TabularDataset::new(array![[1.0], [2.0], [3.0]], vec!["f".into()], labels()).unwrap();
        write_dataset(&p, &t, false).unwrap();
        let good = std::fs::read_to_string(&p).unwrap();
        let cases = [
            (good.replace("\"version\":1", "\"version\":9"), "version 9"),
            (
                good.replace("tactile-dataset", "tactile-recordings"),
                "not `tactile-dataset`",
            ),
            (
                good.replace("\"kind\":\"tabular\"", "\"kind\":\"graph\""),
                "unknown dataset kind",
            ),
            (
                good.replace("\"kind\":\"tabular\",", "")
                    .replace("}}\n", "},\"kind\":\"tabular\"}\n"),
                "must come before",
            ),
            (
                good.replace("\"y\":[0,1,0]", "\"y\":[0,1,5]"),
                "does not validate",
            ),
            (good.replace("\"dim\":[3,1]", "\"dim\":[2,1]"), ""),
            (
                good.replace(",\"data\":{", ",\"extra\":[1,2],\"data\":{"),
                "OK",
            ),
            (format!("{good} trailing"), "trailing"),
            ("[1,2]".into(), "expected"),
            ("{\"version\":1}".into(), "no `format`"),
        ];
        for (text, needle) in cases {
            std::fs::write(&p, &text).unwrap();
            let r = read_dataset(&p);
            if needle == "OK" {
                assert_eq!(
                    r.unwrap(),
                    Dataset::Tabular(t.clone()),
                    "unknown keys are skipped"
                );
                continue;
            }
            let e = r.unwrap_err();
            assert!(
                matches!(&e, EvalError::Format { reason, .. } if reason.contains(needle)),
                "{needle}: {e}"
            );
        }
    }
}
