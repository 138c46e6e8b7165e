//! NumPy `.npy` / `.npy.gz` arrays plus a labels CSV → datasets.

use std::path::Path;

use ndarray::{Array2, ArrayD, Axis, Ix3, Order};
use ndarray_npy::npy::header::{Header, Layout, ReadHeaderError};
use ndarray_npy::{ReadNpyError, ReadNpyExt, ReadableElement};
use tactile_core::{ImageDataset, Labels, SequenceDataset, TabularDataset};

use super::csv_table::ClassOrder;
use super::{Dataset, LabelOptions, format_err, open_read_raw, read_labels_csv};
use crate::{EvalError, Result};

/// What the samples of an array are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NpyKind {
    /// `(N, F)`: one feature vector per sample.
    Tabular,
    /// `(N, T, C)` (or `(N, C, T)` with `channels_first`): one `T × C` series per sample.
    Sequences,
    /// `(N, H, W)`: one `H × W` image per sample.
    Images,
}

/// Options of [`read_npy_dataset`].
#[derive(Debug, Clone, PartialEq)]
pub struct NpyOptions {
    /// How to read the array.
    pub kind: NpyKind,
    /// Class column of the labels CSV. Default `"class_name"`.
    pub class_col: String,
    /// Group column of the labels CSV (physical object, trial, `content_group`...). Without
    /// one every sample is its own group. Default `None`.
    pub group_col: Option<String>,
    /// How class names are numbered. Default [`ClassOrder::Sorted`].
    pub class_order: ClassOrder,
    /// Sequences only: the time axis is the **last** axis, `(N, C, T)`, instead of axis 1,
    /// `(N, T, C)`. Default `false`.
    pub channels_first: bool,
    /// Arrays with more than one channel (or feature) axis: flatten every axis except the
    /// sample axis (and the time axis, for sequences) row-major into one channel axis. For
    /// sequences, `(N, R, C, T)` with `channels_first` gives `T × (R·C)` series and
    /// `(N, T, R, C)` without it the same; for tabular, `(N, A, B)` gives `A·B` features.
    /// Without it such arrays are rejected, since their layout cannot be guessed. Default
    /// `false`.
    pub flatten_channel_axes: bool,
    /// Names of the features (tabular) or channels (sequences); default `f{j}` / `c{j}`,
    /// with one index per flattened axis (`c{a}_{b}`). Ignored for images.
    pub names: Option<Vec<String>>,
}

impl NpyOptions {
    /// Options for `kind` with the defaults of every other field.
    pub fn new(kind: NpyKind) -> Self {
        Self {
            kind,
            class_col: "class_name".into(),
            group_col: None,
            class_order: ClassOrder::Sorted,
            channels_first: false,
            flatten_channel_axes: false,
            names: None,
        }
    }
}

/// What the header of a `.npy` file says, read without reading the data.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NpyInfo {
    /// The shape.
    pub shape: Vec<usize>,
    /// The NumPy type descriptor, e.g. `"<f8"`, `"|u1"`, `"<u2"`.
    pub dtype: String,
    /// True for Fortran (column-major) order.
    pub fortran_order: bool,
}

/// Read the header of a `.npy` or `.npy.gz` file: shape and dtype, without the data (cheap
/// even for a large compressed file: only the first bytes are decompressed).
///
/// # Errors
/// [`EvalError::Io`]; [`EvalError::Format`] when the file is not a NumPy array file.
pub fn read_npy_info(path: impl AsRef<Path>) -> Result<NpyInfo> {
    let path = path.as_ref();
    let mut r = open_read_raw(path)?;
    let header = Header::from_reader(&mut r).map_err(|e| match e {
        ReadHeaderError::Io(e) if e.kind() != std::io::ErrorKind::UnexpectedEof => {
            data_io_err(path, e)
        }
        e => format_err(path, 0, format!("not a NumPy .npy file: {e}")),
    })?;
    Ok(NpyInfo {
        shape: header.shape,
        dtype: header
            .type_descriptor
            .to_string()
            .trim_matches(|c| c == '\'' || c == '"')
            .to_string(),
        fortran_order: header.layout == Layout::Fortran,
    })
}

const SUPPORTED: &str = "u8, i8, u16, i16, u32, i32, f32, f64";

fn data_io_err(path: &Path, e: std::io::Error) -> EvalError {
    use std::io::ErrorKind::{InvalidData, InvalidInput, UnexpectedEof};
    if matches!(e.kind(), UnexpectedEof | InvalidData | InvalidInput) {
        format_err(path, 0, format!("truncated or corrupt file: {e}"))
    } else {
        EvalError::io(path, e)
    }
}

fn npy_err(path: &Path, e: ReadNpyError) -> EvalError {
    match e {
        ReadNpyError::Io(e) => data_io_err(path, e),
        ReadNpyError::MissingData => format_err(
            path,
            0,
            "truncated file: the data end before the shape in the header is filled",
        ),
        ReadNpyError::ExtraBytes(n) => format_err(
            path,
            0,
            format!("{n} bytes after the end of the array data; the file is corrupt"),
        ),
        other => format_err(path, 0, format!("unreadable .npy file: {other}")),
    }
}

/// Try to read the file as an array of `T`; `None` when its dtype is another one.
fn try_read<T: ReadableElement + Copy>(
    path: &Path,
    conv: fn(T) -> f64,
) -> Result<Option<ArrayD<f64>>> {
    match ArrayD::<T>::read_npy(open_read_raw(path)?) {
        Ok(a) => Ok(Some(a.mapv(conv))),
        Err(ReadNpyError::WrongDescriptor(_)) => Ok(None),
        Err(e) => Err(npy_err(path, e)),
    }
}

/// A reader of one dtype (see [`try_read`]).
type Reader = fn(&Path) -> Result<Option<ArrayD<f64>>>;

/// Read a whole `.npy` or `.npy.gz` array of any supported dtype (`u8`, `i8`, `u16`, `i16`,
/// `u32`, `i32`, `f32`, `f64`, either byte order) as `f64`; every such value converts exactly.
///
/// # Errors
/// [`EvalError::Io`]; [`EvalError::Format`] for a file that is not a `.npy` array, another
/// dtype (e.g. `i64`, complex, structured), or truncated or corrupt data.
pub fn read_npy_f64(path: impl AsRef<Path>) -> Result<ArrayD<f64>> {
    let path = path.as_ref();
    let info = read_npy_info(path)?;
    let readers: [Reader; 8] = [
        |p| try_read::<f64>(p, |v| v),
        |p| try_read::<f32>(p, f64::from),
        |p| try_read::<u8>(p, f64::from),
        |p| try_read::<i8>(p, f64::from),
        |p| try_read::<u16>(p, f64::from),
        |p| try_read::<i16>(p, f64::from),
        |p| try_read::<u32>(p, f64::from),
        |p| try_read::<i32>(p, f64::from),
    ];
    for read in readers {
        if let Some(a) = read(path)? {
            return Ok(a);
        }
    }
    Err(format_err(
        path,
        0,
        format!("unsupported dtype `{}`; supported: {SUPPORTED}", info.dtype),
    ))
}

/// Names `prefix{i}` or `prefix{a}_{b}...` for the row-major flattening of `dims`.
fn index_names(prefix: &str, dims: &[usize]) -> Vec<String> {
    let total: usize = dims.iter().product();
    (0..total)
        .map(|mut flat| {
            let mut idx = vec![0; dims.len()];
            for (k, &d) in dims.iter().enumerate().rev() {
                idx[k] = flat % d;
                flat /= d;
            }
            let parts: Vec<String> = idx.iter().map(usize::to_string).collect();
            format!("{prefix}{}", parts.join("_"))
        })
        .collect()
}

/// The shape rules of [`read_npy_dataset`]: returns (channel or feature axes) for a valid
/// shape, or the reason it is not supported.
fn check_shape(shape: &[usize], o: &NpyOptions) -> std::result::Result<Vec<usize>, String> {
    let nd = shape.len();
    match o.kind {
        NpyKind::Images => {
            if nd == 3 {
                Ok(vec![])
            } else {
                Err(format!(
                    "images must be a 3-D array (samples, rows, cols); this one is {nd}-D {shape:?}{}",
                    if nd > 3 {
                        ". An (N, rows, cols, time) array can be read as sequences with channels_first and flatten_channel_axes"
                    } else {
                        ""
                    }
                ))
            }
        }
        NpyKind::Tabular => match nd {
            2 => Ok(shape[1..].to_vec()),
            n if n > 2 && o.flatten_channel_axes => Ok(shape[1..].to_vec()),
            n if n > 2 => Err(format!(
                "a tabular array must be 2-D (samples, features); this one is {n}-D {shape:?}. Set flatten_channel_axes to flatten every axis but the first into features (row-major)"
            )),
            n => Err(format!(
                "a tabular array must be 2-D (samples, features); this one is {n}-D {shape:?}"
            )),
        },
        NpyKind::Sequences => {
            let layouts = "supported: (N, T, C), or (N, C, T) with channels_first; with flatten_channel_axes also (N, T, C1, C2, ...), or (N, C1, C2, ..., T) with channels_first, whose channel axes are flattened row-major";
            if nd < 3 {
                return Err(format!(
                    "sequences need a 3-D array; this one is {nd}-D {shape:?} ({layouts})"
                ));
            }
            if nd > 3 && !o.flatten_channel_axes {
                return Err(format!(
                    "a {nd}-D array {shape:?} is ambiguous as sequences: set flatten_channel_axes to flatten its channel axes ({layouts})"
                ));
            }
            Ok(if o.channels_first {
                shape[1..nd - 1].to_vec()
            } else {
                shape[2..].to_vec()
            })
        }
    }
}

/// Read a `.npy` or `.npy.gz` array and a labels CSV (one row per sample, in order) into a
/// dataset.
///
/// The array (dtype `u8`, `i8`, `u16`, `i16`, `u32`, `i32`, `f32` or `f64`, converted exactly
/// to `f64`) is read with the `ndarray-npy` crate; its first axis is the sample axis. By
/// `options.kind`:
/// - [`NpyKind::Images`]: `(N, H, W)` → [`ImageDataset`];
/// - [`NpyKind::Sequences`]: `(N, T, C)`, or `(N, C, T)` with `channels_first` (e.g. the
///   lstm-haptic-fusion kinesthetic files, `(N, 4, 41)` = channels × time) → [`SequenceDataset`]
///   of `T × C` series; more axes only with `flatten_channel_axes` (e.g. phac2's electrodes
///   `(60, 2, 19, 1000)` = trial, finger, electrode, time → `1000 × 38`, channels `c{finger}_{electrode}`);
/// - [`NpyKind::Tabular`]: `(N, F)` → [`TabularDataset`].
///
/// The labels CSV gives the class (`options.class_col`) and optionally the group of each
/// sample (see [`read_labels_csv`]). The shape and the label count are checked from the
/// header before the data are read.
///
/// ```
/// # use tactile_eval::io::{Dataset, NpyKind, NpyOptions, read_npy_dataset};
/// use ndarray_npy::WriteNpyExt;
/// let dir = tempfile::tempdir().unwrap();
/// let data = dir.path().join("x.npy");
/// let a = ndarray::Array3::<u16>::from_shape_fn((2, 3, 5), |(n, c, t)| (100 * n + 10 * c + t) as u16);
/// a.write_npy(std::fs::File::create(&data).unwrap()).unwrap();
/// let labels = dir.path().join("labels.csv");
/// std::fs::write(&labels, "class_name\nfoam\ncup\n").unwrap();
/// let opts = NpyOptions { channels_first: true, ..NpyOptions::new(NpyKind::Sequences) };
/// let Dataset::Sequences(d) = read_npy_dataset(&data, &labels, &opts).unwrap() else { panic!() };
/// assert_eq!(d.sequences[1].dim(), (5, 3)); // time × channels
/// assert_eq!(d.sequences[1][[4, 2]], 124.0);
/// assert_eq!(d.labels.class_names, ["cup", "foam"]);
/// ```
///
/// Complexity: O(array size) time; memory about 2 × the `f64` array.
///
/// # Errors
/// [`EvalError::Io`] for a missing file; [`EvalError::Format`] for a shape the kind does not
/// support (saying which shapes are), a labels row count that differs from N, an
/// unsupported dtype, a truncated or corrupt file, a NaN or infinite value, or a bad labels
/// CSV; [`EvalError::Core`] when `names` has the wrong length.
pub fn read_npy_dataset(
    data_path: impl AsRef<Path>,
    labels_path: impl AsRef<Path>,
    options: &NpyOptions,
) -> Result<Dataset> {
    let path = data_path.as_ref();
    let info = read_npy_info(path)?;
    let shape = info.shape.clone();
    let channel_dims = check_shape(&shape, options).map_err(|why| format_err(path, 0, why))?;
    let labels = read_labels_csv(
        labels_path.as_ref(),
        &LabelOptions {
            class_col: options.class_col.clone(),
            group_col: options.group_col.clone(),
            target_col: None,
            class_order: options.class_order.clone(),
        },
    )?;
    let n = shape[0];
    if labels.len() != n {
        return Err(format_err(
            labels_path.as_ref(),
            0,
            format!(
                "{} label rows, but the array {} has {n} samples (shape {shape:?}); expected one row per sample",
                labels.len(),
                path.display()
            ),
        ));
    }
    let n_channels: usize = channel_dims.iter().product();
    let names = match (&options.names, options.kind) {
        (_, NpyKind::Images) => vec![],
        (Some(names), _) => {
            if names.len() != n_channels {
                return Err(tactile_core::Error::shape(
                    "names of the features or channels",
                    n_channels,
                    names.len(),
                )
                .into());
            }
            names.clone()
        }
        (None, NpyKind::Tabular) => index_names("f", &channel_dims),
        (None, NpyKind::Sequences) => index_names("c", &channel_dims),
    };
    let array = read_npy_f64(path)?;
    let invalid = |e: tactile_core::Error| format_err(path, 0, format!("{e}"));
    build(array, labels, names, n_channels, options).map_err(invalid)
}

fn build(
    array: ArrayD<f64>,
    labels: Labels,
    names: Vec<String>,
    n_channels: usize,
    options: &NpyOptions,
) -> tactile_core::Result<Dataset> {
    let n = array.len_of(Axis(0));
    let shape_err =
        |e: ndarray::ShapeError| tactile_core::Error::shape("array shape", "reshapable", e);
    Ok(match options.kind {
        NpyKind::Images => {
            let images = array
                .into_dimensionality::<Ix3>()
                .map_err(shape_err)?
                .as_standard_layout()
                .into_owned();
            Dataset::Images(ImageDataset::new(images, labels)?)
        }
        NpyKind::Tabular => {
            let x = array
                .to_shape(((n, n_channels), Order::RowMajor))
                .map_err(shape_err)?
                .into_owned();
            Dataset::Tabular(TabularDataset::new(x, names, labels)?)
        }
        NpyKind::Sequences => {
            let shape = array.shape().to_vec();
            let t_len = if options.channels_first {
                shape[shape.len() - 1]
            } else {
                shape[1]
            };
            let mut sequences = Vec::with_capacity(n);
            for sample in array.axis_iter(Axis(0)) {
                let s: Array2<f64> = if options.channels_first {
                    let ct = sample
                        .to_shape(((n_channels, t_len), Order::RowMajor))
                        .map_err(shape_err)?;
                    ct.t().as_standard_layout().into_owned()
                } else {
                    sample
                        .to_shape(((t_len, n_channels), Order::RowMajor))
                        .map_err(shape_err)?
                        .into_owned()
                };
                sequences.push(s);
            }
            Dataset::Sequences(SequenceDataset::new(sequences, names, labels)?)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{Array1, Array3, Array4};
    use ndarray_npy::{WritableElement, WriteNpyExt};
    use std::path::PathBuf;

    fn write_npy<A: WritableElement, D: ndarray::Dimension>(
        dir: &tempfile::TempDir,
        name: &str,
        a: &ndarray::Array<A, D>,
    ) -> PathBuf {
        let p = dir.path().join(name);
        let f = std::fs::File::create(&p).unwrap();
        if name.ends_with(".gz") {
            let mut gz = flate2::write::GzEncoder::new(f, flate2::Compression::fast());
            a.write_npy(&mut gz).unwrap();
            gz.finish().unwrap();
        } else {
            a.write_npy(f).unwrap();
        }
        p
    }

    fn labels(dir: &tempfile::TempDir, n: usize) -> PathBuf {
        let p = dir.path().join(format!("labels{n}.csv"));
        let mut s = String::from("index,class_name,obj\n");
        for i in 0..n {
            s.push_str(&format!("{i},{},o{}\n", ["b", "a"][i % 2], i / 2));
        }
        std::fs::write(&p, s).unwrap();
        p
    }

    fn format_reason(r: Result<Dataset>) -> String {
        match r {
            Err(EvalError::Format { reason, .. }) => reason,
            other => panic!("expected a format error, got {other:?}"),
        }
    }

    #[test]
    fn empty_and_garbage_files_are_format_errors() {
        let dir = tempfile::tempdir().unwrap();
        let l = labels(&dir, 2);
        let o = NpyOptions::new(NpyKind::Images);
        let e = dir.path().join("e.npy");
        std::fs::write(&e, b"").unwrap();
        assert!(format_reason(read_npy_dataset(&e, &l, &o)).contains("not a NumPy"));
        std::fs::write(&e, b"hello, world, this is not numpy").unwrap();
        assert!(format_reason(read_npy_dataset(&e, &l, &o)).contains("not a NumPy"));
        let missing = dir.path().join("none.npy");
        assert!(matches!(
            read_npy_dataset(&missing, &l, &o),
            Err(EvalError::Io { path, .. }) if path == missing
        ));
        let a = write_npy(&dir, "a.npy", &Array3::<u8>::zeros((2, 2, 2)));
        assert!(matches!(
            read_npy_dataset(&a, dir.path().join("nolabels.csv"), &o),
            Err(EvalError::Io { .. })
        ));
    }

    #[test]
    fn one_sample_every_dtype_converts_exactly() {
        let dir = tempfile::tempdir().unwrap();
        let l = dir.path().join("one.csv");
        std::fs::write(&l, "class_name\nonly\n").unwrap();
        let o = NpyOptions::new(NpyKind::Tabular);
        macro_rules! check {
            ($t:ty, $vals:expr) => {{
                let v: Vec<$t> = $vals;
                let a = Array1::from(v.clone())
                    .into_shape_with_order((1, v.len()))
                    .unwrap();
                for name in ["x.npy", "x.npy.gz"] {
                    let p = write_npy(&dir, name, &a);
                    let d = read_npy_dataset(&p, &l, &o)
                        .unwrap()
                        .into_tabular()
                        .unwrap();
                    let want: Vec<f64> = v.iter().map(|&x| f64::from(x)).collect();
                    assert_eq!(d.x.row(0).to_vec(), want, stringify!($t));
                    assert_eq!(d.feature_names[0], "f0");
                }
            }};
        }
        check!(u8, vec![0, 1, 255]);
        check!(i8, vec![-128, 0, 127]);
        check!(u16, vec![0, 65535]);
        check!(i16, vec![-32768, 32767]);
        check!(u32, vec![0, u32::MAX]);
        check!(i32, vec![i32::MIN, i32::MAX]);
        check!(f32, vec![0.1, -0.0, f32::MAX]);
        check!(f64, vec![0.1 + 0.2, 5e-324, -0.0]);
        let i64s = write_npy(&dir, "i64.npy", &Array2::<i64>::zeros((1, 2)));
        let r = format_reason(read_npy_dataset(&i64s, &l, &o));
        assert!(
            r.contains("unsupported dtype `<i8`") && r.contains("f64"),
            "{r}"
        );
    }

    #[test]
    fn label_count_must_match() {
        let dir = tempfile::tempdir().unwrap();
        let a = write_npy(&dir, "a.npy", &Array3::<u8>::zeros((3, 2, 2)));
        let r = format_reason(read_npy_dataset(
            &a,
            labels(&dir, 2),
            &NpyOptions::new(NpyKind::Images),
        ));
        assert!(r.contains("2 label rows") && r.contains("3 samples"), "{r}");
    }

    #[test]
    fn nan_in_float_array_is_rejected() {
        let dir = tempfile::tempdir().unwrap();
        let mut a = Array3::<f32>::zeros((2, 2, 2));
        a[[1, 0, 1]] = f32::NAN;
        let p = write_npy(&dir, "nan.npy", &a);
        let r = format_reason(read_npy_dataset(
            &p,
            labels(&dir, 2),
            &NpyOptions::new(NpyKind::Images),
        ));
        assert!(r.contains("non-finite") && r.contains("row 1"), "{r}");
    }

    #[test]
    fn truncated_plain_and_gz_files_are_typed_errors() {
        let dir = tempfile::tempdir().unwrap();
        let a = Array3::<u16>::from_shape_fn((4, 5, 6), |(i, j, k)| (i * j * k) as u16);
        let l = labels(&dir, 4);
        let o = NpyOptions::new(NpyKind::Sequences);
        for name in ["t.npy", "t.npy.gz"] {
            let p = write_npy(&dir, name, &a);
            assert!(read_npy_dataset(&p, &l, &o).is_ok());
            let bytes = std::fs::read(&p).unwrap();
            for cut in [bytes.len() - 1, bytes.len() / 2, 20, 3] {
                let q = dir.path().join(format!("cut-{cut}-{name}"));
                std::fs::write(&q, &bytes[..cut]).unwrap();
                let r = format_reason(read_npy_dataset(&q, &l, &o));
                assert!(
                    r.contains("truncated") || r.contains("not a NumPy") || r.contains("corrupt"),
                    "{name} cut at {cut}: {r}"
                );
            }
            let mut longer = bytes.clone();
            if !name.ends_with(".gz") {
                longer.extend_from_slice(&[0, 0, 0]);
                let q = dir.path().join("long.npy");
                std::fs::write(&q, &longer).unwrap();
                assert!(format_reason(read_npy_dataset(&q, &l, &o)).contains("after the end"));
            }
        }
    }

    #[test]
    fn layouts_and_shape_rules() {
        let dir = tempfile::tempdir().unwrap();
        let l = labels(&dir, 2);
        // (N, T, C)
        let a = Array3::<i16>::from_shape_fn((2, 4, 3), |(n, t, c)| (100 * n + 10 * t + c) as i16);
        let p = write_npy(&dir, "ntc.npy", &a);
        let o = NpyOptions {
            group_col: Some("obj".into()),
            ..NpyOptions::new(NpyKind::Sequences)
        };
        let d = read_npy_dataset(&p, &l, &o)
            .unwrap()
            .into_sequences()
            .unwrap();
        assert_eq!(d.sequences[1].dim(), (4, 3));
        assert_eq!(d.sequences[1][[3, 2]], 132.0);
        assert_eq!(d.channel_names, ["c0", "c1", "c2"]);
        assert_eq!(d.labels.class_names, ["a", "b"]);
        assert_eq!(d.labels.y, [1, 0]);
        assert_eq!(d.labels.groups, ["o0", "o0"]);
        // The same array as images and with names.
        let im = read_npy_dataset(&p, &l, &NpyOptions::new(NpyKind::Images))
            .unwrap()
            .into_images()
            .unwrap();
        assert_eq!(im.images[[1, 3, 2]], 132.0);
        let bad_names = NpyOptions {
            names: Some(vec!["x".into()]),
            ..o.clone()
        };
        assert!(matches!(
            read_npy_dataset(&p, &l, &bad_names),
            Err(EvalError::Core(tactile_core::Error::ShapeMismatch { .. }))
        ));
        // (N, R, C, T) with channels_first + flatten: T × (R·C), row-major channels.
        let a4 = Array4::<u8>::from_shape_fn((2, 2, 3, 5), |(n, r, c, t)| {
            (100 * n + 30 * r + 10 * c + t) as u8
        });
        let p4 = write_npy(&dir, "nrct.npy.gz", &a4);
        let r = format_reason(read_npy_dataset(&p4, &l, &o));
        assert!(
            r.contains("4-D") && r.contains("flatten_channel_axes"),
            "{r}"
        );
        let r = format_reason(read_npy_dataset(&p4, &l, &NpyOptions::new(NpyKind::Images)));
        assert!(r.contains("3-D") && r.contains("channels_first"), "{r}");
        let o4 = NpyOptions {
            channels_first: true,
            flatten_channel_axes: true,
            ..o.clone()
        };
        let d = read_npy_dataset(&p4, &l, &o4)
            .unwrap()
            .into_sequences()
            .unwrap();
        assert_eq!(d.sequences[1].dim(), (5, 6));
        assert_eq!(
            d.channel_names,
            ["c0_0", "c0_1", "c0_2", "c1_0", "c1_1", "c1_2"]
        );
        // channel c1_2 = (r 1, c 2) at time 4 of sample 1
        assert_eq!(d.sequences[1][[4, 5]], (100 + 30 + 20 + 4) as f64);
        // (N, T, R, C) without channels_first.
        let o5 = NpyOptions {
            channels_first: false,
            ..o4.clone()
        };
        let d = read_npy_dataset(&p4, &l, &o5)
            .unwrap()
            .into_sequences()
            .unwrap();
        assert_eq!(d.sequences[0].dim(), (2, 15));
        assert_eq!(d.sequences[1][[1, 14]], (100 + 30 + 20 + 4) as f64);
        // Tabular: 2-D; 3-D only with flattening.
        let r = format_reason(read_npy_dataset(&p, &l, &NpyOptions::new(NpyKind::Tabular)));
        assert!(r.contains("2-D"), "{r}");
        let t = read_npy_dataset(
            &p,
            &l,
            &NpyOptions {
                flatten_channel_axes: true,
                ..NpyOptions::new(NpyKind::Tabular)
            },
        )
        .unwrap()
        .into_tabular()
        .unwrap();
        assert_eq!(t.n_features(), 12);
        assert_eq!(t.feature_names[11], "f3_2");
        assert_eq!(t.x[[1, 11]], 132.0);
        // Sequences need 3 axes.
        let p2 = write_npy(&dir, "two.npy", &Array2::<f64>::zeros((2, 3)));
        assert!(format_reason(read_npy_dataset(&p2, &l, &o)).contains("3-D"));
    }

    #[test]
    fn fortran_order_is_read_in_logical_order() {
        let dir = tempfile::tempdir().unwrap();
        let a = Array3::<f64>::from_shape_fn((2, 3, 4), |(n, t, c)| (100 * n + 10 * t + c) as f64);
        let f = a.t().as_standard_layout().t().to_owned();
        assert!(!f.is_standard_layout());
        let p = write_npy(&dir, "f.npy", &f);
        assert!(read_npy_info(&p).unwrap().fortran_order);
        let d = read_npy_dataset(&p, labels(&dir, 2), &NpyOptions::new(NpyKind::Sequences))
            .unwrap()
            .into_sequences()
            .unwrap();
        assert_eq!(d.sequences[1][[2, 3]], 123.0);
        let im = read_npy_dataset(&p, labels(&dir, 2), &NpyOptions::new(NpyKind::Images))
            .unwrap()
            .into_images()
            .unwrap();
        assert_eq!(im.images, a);
    }

    #[test]
    fn index_names_are_row_major() {
        assert_eq!(index_names("c", &[3]), ["c0", "c1", "c2"]);
        assert_eq!(index_names("f", &[2, 2]), ["f0_0", "f0_1", "f1_0", "f1_1"]);
    }
}
