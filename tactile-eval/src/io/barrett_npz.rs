//! The Barrett recordings as NumPy `.npz` files (paper 3's `process_data.py` output format,
//! in a layout this crate defines).
//!
//! The thesis (`../shared/papers/002_15507d4e1328afba.txt`, §3.1) converts every `.bag` into
//! an `.npz` "of `.npy` files, each containing and named after one of the saved variables",
//! but its code repository (the thesis's reference 10, folder `BarrettHand/`) is not among the stored
//! sources, so the real key names are **unknown**. This module defines the layout below;
//! [`NpzKeys`] renames every key, so a thesis file with other names can be read once its
//! names are known.
//!
//! | key | shape | dtype | content |
//! |---|---|---|---|
//! | `joint_time` | `(J,)` | f64 or f32 | time of each `/joint_states` message, s |
//! | `joint_position` | `(J, 8)` | f64 or f32 | positions, rad, in `JOINT_NAMES` order (`bh_j11_joint` … `bh_j33_joint`) |
//! | `joint_effort` | `(J, 8)` | f64 or f32 | the `effort` field, N·m, same order |
//! | `tactile_time` | `(T,)` | f64 or f32 | time of each `/bhand_node/tact_array` message, s |
//! | `palm`, `finger1`, `finger2`, `finger3` | `(T, 24)` each | f64 or f32 | cells, N/cm², in message order |
//! | `metadata` (optional) | `(n,)` | u8 | UTF-8 JSON: `{"format":"tactile-barrett-npz","version":1,"device":…,"object":…,"action":…,"trial":…}` |
//!
//! Times may be absolute (ROS time) or relative; [`AlignOptions::rebase_time`] makes them
//! relative to the earliest message. The two topics are aligned by [`align`] (nearest
//! timestamp, rule in [`super::barrett`]).
//!
//! In Python: `z = np.load(path); z["palm"]`; the metadata is
//! `json.loads(z["metadata"].tobytes())`. The writer stores f64 (so a round trip is exact),
//! deflate-compressed like `np.savez_compressed`.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Seek};
use std::path::Path;

use ndarray::{Array1, Array2, ArrayD, Ix1, Ix2};
use ndarray_npy::{NpzReader, NpzWriter, ReadNpyError, ReadNpzError, ReadableElement};
use serde::{Deserialize, Serialize};
use tactile_core::{Action, ObjectId, Recording};
use tactile_hw::barrett::{CELLS_PER_PAD, PAD_NAMES};

use super::barrett::{
    AlignOptions, AlignReport, BarrettReadError, BarrettResult, BarrettStreams, JointSample,
    N_JOINTS, N_PADS, RecordingMeta, TactileSample, align,
};

/// `format` of the `metadata` array.
pub const BARRETT_NPZ_FORMAT: &str = "tactile-barrett-npz";
/// `version` of the `metadata` array.
pub const BARRETT_NPZ_VERSION: u32 = 1;

/// The names of the arrays (default: the module's table).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NpzKeys {
    /// Joint-state times.
    pub joint_time: String,
    /// Joint positions.
    pub joint_position: String,
    /// Joint efforts.
    pub joint_effort: String,
    /// Tactile times.
    pub tactile_time: String,
    /// The four pads, in `PAD_NAMES` order (palm, finger1, finger2, finger3).
    pub pads: [String; N_PADS],
    /// The optional metadata.
    pub metadata: String,
}

impl Default for NpzKeys {
    fn default() -> Self {
        Self {
            joint_time: "joint_time".into(),
            joint_position: "joint_position".into(),
            joint_effort: "joint_effort".into(),
            tactile_time: "tactile_time".into(),
            pads: PAD_NAMES.map(String::from),
            metadata: "metadata".into(),
        }
    }
}

/// Options of [`read_barrett_npz`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NpzReadOptions {
    /// Array names.
    pub keys: NpzKeys,
    /// How the topics are aligned.
    pub align: AlignOptions,
    /// Metadata to use instead of the file's `metadata` array (or of the defaults, when the
    /// file has none).
    pub meta: Option<RecordingMeta>,
}

#[derive(Serialize, Deserialize)]
struct MetaJson {
    format: String,
    version: u32,
    device: String,
    object: Option<ObjectId>,
    action: Action,
    trial: u32,
}

const SUPPORTED: &str = "f64, f32 (either byte order)";

type Npz = NpzReader<BufReader<File>>;

fn open(path: &Path) -> BarrettResult<Npz> {
    let file = File::open(path).map_err(|e| BarrettReadError::io(path, e))?;
    NpzReader::new(BufReader::new(file)).map_err(|e| npz_err(path, "", e))
}

fn npz_err(path: &Path, key: &str, e: ReadNpzError) -> BarrettReadError {
    let at = if key.is_empty() {
        String::new()
    } else {
        format!("array `{key}`: ")
    };
    match e {
        ReadNpzError::Zip(z) => {
            BarrettReadError::corrupt(path, format!("{at}not a readable zip archive: {z}"))
        }
        ReadNpzError::Npy(ReadNpyError::Io(e)) => {
            BarrettReadError::corrupt(path, format!("{at}the data end early or are corrupt: {e}"))
        }
        ReadNpzError::Npy(ReadNpyError::MissingData) => BarrettReadError::corrupt(
            path,
            format!("{at}the data end before the shape in its header is filled"),
        ),
        ReadNpzError::Npy(e) => BarrettReadError::corrupt(path, format!("{at}{e}")),
    }
}

/// The keys present (`.npy` stripped).
fn names(path: &Path, npz: &mut Npz) -> BarrettResult<Vec<String>> {
    npz.names().map_err(|e| npz_err(path, "", e))
}

fn try_read<T: ReadableElement + Copy, R: Read + Seek>(
    npz: &mut NpzReader<R>,
    key: &str,
    conv: fn(T) -> f64,
) -> Result<Option<ArrayD<f64>>, ReadNpzError> {
    match npz.by_name::<ndarray::OwnedRepr<T>, ndarray::IxDyn>(key) {
        Ok(a) => Ok(Some(a.mapv(conv))),
        Err(ReadNpzError::Npy(ReadNpyError::WrongDescriptor(_))) => Ok(None),
        Err(e) => Err(e),
    }
}

/// Read array `key` as f64 (from f64 or f32), checking it exists.
fn read_f64(
    path: &Path,
    npz: &mut Npz,
    present: &[String],
    key: &str,
    what: &'static str,
) -> BarrettResult<ArrayD<f64>> {
    if !present.iter().any(|n| n == key) {
        return Err(BarrettReadError::MissingKey {
            path: path.to_path_buf(),
            key: key.into(),
            what,
            present: present.to_vec(),
        });
    }
    if let Some(a) = try_read::<f64, _>(npz, key, |v| v).map_err(|e| npz_err(path, key, e))? {
        return Ok(a);
    }
    if let Some(a) = try_read::<f32, _>(npz, key, f64::from).map_err(|e| npz_err(path, key, e))? {
        return Ok(a);
    }
    Err(BarrettReadError::WrongDtype {
        path: path.to_path_buf(),
        key: key.into(),
        dtype: dtype_of(npz, key),
        supported: SUPPORTED,
    })
}

/// The dtype descriptor of an array, for an error message.
fn dtype_of(npz: &mut Npz, key: &str) -> String {
    // Every element type ndarray-npy reads; the first that matches names the dtype.
    macro_rules! probe {
        ($($t:ty => $n:expr),*) => {
            $(if npz.by_name::<ndarray::OwnedRepr<$t>, ndarray::IxDyn>(key).is_ok() {
                return $n.into();
            })*
        };
    }
    probe!(i64 => "int64", u64 => "uint64", i32 => "int32", u32 => "uint32", i16 => "int16",
        u16 => "uint16", i8 => "int8", u8 => "uint8", bool => "bool");
    "another dtype (complex, string, object or structured)".into()
}

fn shape_err(path: &Path, key: &str, expected: &str, got: &[usize]) -> BarrettReadError {
    BarrettReadError::WrongShape {
        path: path.to_path_buf(),
        key: key.into(),
        expected: expected.into(),
        got: got.to_vec(),
    }
}

fn as_1d(path: &Path, key: &str, a: ArrayD<f64>) -> BarrettResult<Array1<f64>> {
    let shape = a.shape().to_vec();
    a.into_dimensionality::<Ix1>()
        .map_err(|_| shape_err(path, key, "(N,)", &shape))
}

fn as_2d(path: &Path, key: &str, a: ArrayD<f64>, cols: usize) -> BarrettResult<Array2<f64>> {
    let shape = a.shape().to_vec();
    let expected = format!("(N, {cols})");
    let a = a
        .into_dimensionality::<Ix2>()
        .map_err(|_| shape_err(path, key, &expected, &shape))?;
    if a.ncols() != cols {
        return Err(shape_err(path, key, &expected, &shape));
    }
    Ok(a)
}

fn same_len(path: &Path, a: (&str, usize), b: (&str, usize)) -> BarrettResult<()> {
    if a.1 != b.1 {
        return Err(BarrettReadError::LengthMismatch {
            path: path.to_path_buf(),
            key_a: a.0.into(),
            len_a: a.1,
            key_b: b.0.into(),
            len_b: b.1,
        });
    }
    Ok(())
}

/// Read the two topics of a Barrett `.npz` as streams (not aligned).
///
/// # Errors
/// [`BarrettReadError::Io`]; [`BarrettReadError::Corrupt`] for a truncated or corrupt zip or
/// `.npy` member; [`BarrettReadError::MissingKey`] naming the missing array and listing
/// those present; [`BarrettReadError::WrongShape`], [`BarrettReadError::WrongDtype`];
/// [`BarrettReadError::LengthMismatch`] when the arrays of one topic disagree in length.
pub fn read_barrett_npz_streams(
    path: impl AsRef<Path>,
    keys: &NpzKeys,
) -> BarrettResult<BarrettStreams> {
    let path = path.as_ref();
    let mut npz = open(path)?;
    let present = names(path, &mut npz)?;
    let mut get = |key: &str, what| read_f64(path, &mut npz, &present, key, what);
    let jt = as_1d(
        path,
        &keys.joint_time,
        get(&keys.joint_time, "/joint_states times")?,
    )?;
    let jp = as_2d(
        path,
        &keys.joint_position,
        get(&keys.joint_position, "/joint_states positions")?,
        N_JOINTS,
    )?;
    let je = as_2d(
        path,
        &keys.joint_effort,
        get(&keys.joint_effort, "/joint_states efforts")?,
        N_JOINTS,
    )?;
    let tt = as_1d(
        path,
        &keys.tactile_time,
        get(&keys.tactile_time, "/bhand_node/tact_array times")?,
    )?;
    let mut pads = Vec::with_capacity(N_PADS);
    for key in &keys.pads {
        pads.push(as_2d(
            path,
            key,
            get(key, "a /bhand_node/tact_array pad")?,
            CELLS_PER_PAD,
        )?);
    }
    same_len(
        path,
        (&keys.joint_time, jt.len()),
        (&keys.joint_position, jp.nrows()),
    )?;
    same_len(
        path,
        (&keys.joint_time, jt.len()),
        (&keys.joint_effort, je.nrows()),
    )?;
    for (key, p) in keys.pads.iter().zip(&pads) {
        same_len(path, (&keys.tactile_time, tt.len()), (key, p.nrows()))?;
    }
    let row8 =
        |a: &Array2<f64>, i: usize| -> [f64; N_JOINTS] { std::array::from_fn(|c| a[[i, c]]) };
    let joints = (0..jt.len())
        .map(|i| JointSample {
            time_s: jt[i],
            position_rad: row8(&jp, i),
            effort_nm: row8(&je, i),
        })
        .collect();
    let tactile = (0..tt.len())
        .map(|i| TactileSample {
            time_s: tt[i],
            pads: std::array::from_fn(|k| std::array::from_fn(|c| pads[k][[i, c]])),
        })
        .collect();
    Ok(BarrettStreams { joints, tactile })
}

/// The `metadata` array of a Barrett `.npz`, if it has one.
///
/// # Errors
/// As [`read_barrett_npz_streams`]; [`BarrettReadError::Metadata`] when the array is not u8
/// JSON of this format.
pub fn read_barrett_npz_meta(
    path: impl AsRef<Path>,
    keys: &NpzKeys,
) -> BarrettResult<Option<RecordingMeta>> {
    let path = path.as_ref();
    let mut npz = open(path)?;
    let present = names(path, &mut npz)?;
    if !present.iter().any(|n| n == &keys.metadata) {
        return Ok(None);
    }
    let bad = |reason: String| BarrettReadError::Metadata {
        path: path.to_path_buf(),
        reason,
    };
    let bytes: Array1<u8> = match npz.by_name(&keys.metadata) {
        Ok(a) => a,
        Err(ReadNpzError::Npy(ReadNpyError::WrongDescriptor(_))) => {
            return Err(bad("not a 1-D uint8 array of UTF-8 JSON".into()));
        }
        Err(ReadNpzError::Npy(ReadNpyError::WrongNdim(_, _))) => {
            return Err(bad("not a 1-D uint8 array of UTF-8 JSON".into()));
        }
        Err(e) => return Err(npz_err(path, &keys.metadata, e)),
    };
    let m: MetaJson = serde_json::from_slice(&bytes.to_vec())
        .map_err(|e| bad(format!("not the expected JSON: {e}")))?;
    if m.format != BARRETT_NPZ_FORMAT || m.version != BARRETT_NPZ_VERSION {
        return Err(bad(format!(
            "format {:?} version {}, this reader knows {BARRETT_NPZ_FORMAT:?} version {BARRETT_NPZ_VERSION}",
            m.format, m.version
        )));
    }
    Ok(Some(RecordingMeta {
        device: m.device,
        object: m.object,
        action: m.action,
        trial: m.trial,
    }))
}

/// Read a Barrett `.npz` into a [`Recording`]: the two topics aligned by nearest timestamp
/// (see [`super::barrett`]), with the metadata of `options.meta`, else of the file's
/// `metadata` array, else the defaults of [`RecordingMeta`].
///
/// # Errors
/// As [`read_barrett_npz_streams`] and [`read_barrett_npz_meta`];
/// [`BarrettReadError::Align`] when the topics cannot be aligned or the recording is invalid.
pub fn read_barrett_npz(
    path: impl AsRef<Path>,
    options: &NpzReadOptions,
) -> BarrettResult<(Recording, AlignReport)> {
    let path = path.as_ref();
    let streams = read_barrett_npz_streams(path, &options.keys)?;
    let meta = match &options.meta {
        Some(m) => m.clone(),
        None => read_barrett_npz_meta(path, &options.keys)?.unwrap_or_default(),
    };
    align(&streams, &options.align, meta).map_err(|e| BarrettReadError::align(path, e))
}

/// Write a Barrett [`Recording`] (four 24-cell pads named as `PAD_NAMES`, 8 joint positions
/// and 8 torques per frame; e.g. a simulated one) as an `.npz` of the module's layout, keys
/// `keys`, with its metadata. Both topics get one row per frame at the frame's time.
/// Without `force` an existing file is never replaced.
///
/// # Errors
/// [`BarrettReadError::WouldOverwrite`], [`BarrettReadError::Io`];
/// [`BarrettReadError::Align`] with [`super::barrett::AlignError::NotBarrett`] or
/// [`super::barrett::AlignError::Invalid`] for a recording of another shape or an invalid
/// one.
pub fn write_barrett_npz(
    path: impl AsRef<Path>,
    rec: &Recording,
    keys: &NpzKeys,
    force: bool,
) -> BarrettResult<()> {
    let path = path.as_ref();
    rec.validate()
        .map_err(|e| BarrettReadError::align(path, e.into()))?;
    let s = BarrettStreams::from_recording(rec).map_err(|e| BarrettReadError::align(path, e))?;
    let meta = serde_json::to_vec(&MetaJson {
        format: BARRETT_NPZ_FORMAT.into(),
        version: BARRETT_NPZ_VERSION,
        device: rec.device.clone(),
        object: rec.object.clone(),
        action: rec.action.clone(),
        trial: rec.trial,
    })
    .map_err(|e| BarrettReadError::Metadata {
        path: path.to_path_buf(),
        reason: format!("cannot encode the metadata: {e}"),
    })?;
    let file = super::open_for_writing(path, force).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            BarrettReadError::WouldOverwrite {
                path: path.to_path_buf(),
            }
        } else {
            BarrettReadError::io(path, e)
        }
    })?;
    let n = rec.frames.len();
    let jt = Array1::from_iter(s.joints.iter().map(|j| j.time_s));
    let jp = Array2::from_shape_fn((n, N_JOINTS), |(i, c)| s.joints[i].position_rad[c]);
    let je = Array2::from_shape_fn((n, N_JOINTS), |(i, c)| s.joints[i].effort_nm[c]);
    let tt = Array1::from_iter(s.tactile.iter().map(|t| t.time_s));
    let write_err = |e: ndarray_npy::WriteNpzError| match e {
        ndarray_npy::WriteNpzError::Npy(ndarray_npy::WriteNpyError::Io(e)) => {
            BarrettReadError::io(path, e)
        }
        e => BarrettReadError::io(path, std::io::Error::other(e)),
    };
    // Deflate, as `np.savez_compressed`; zip's timestamps are its fixed default (1980), so
    // the same recording always gives the same bytes.
    let zip_options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .large_file(false);
    let mut w = NpzWriter::new_with_options(BufWriter::new(file), zip_options);
    w.add_array(keys.joint_time.as_str(), &jt)
        .map_err(write_err)?;
    w.add_array(keys.joint_position.as_str(), &jp)
        .map_err(write_err)?;
    w.add_array(keys.joint_effort.as_str(), &je)
        .map_err(write_err)?;
    w.add_array(keys.tactile_time.as_str(), &tt)
        .map_err(write_err)?;
    for (k, key) in keys.pads.iter().enumerate() {
        let p = Array2::from_shape_fn((n, CELLS_PER_PAD), |(i, c)| s.tactile[i].pads[k][c]);
        w.add_array(key.as_str(), &p).map_err(write_err)?;
    }
    w.add_array(keys.metadata.as_str(), &Array1::from_vec(meta))
        .map_err(write_err)?;
    let file = w
        .finish()
        .map_err(write_err)?
        .into_inner()
        .map_err(|e| BarrettReadError::io(path, e.into_error()))?;
    file.sync_all().map_err(|e| BarrettReadError::io(path, e))
}
