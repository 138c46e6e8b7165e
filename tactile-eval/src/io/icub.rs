//! The iCub grasp dataset (Soh, Su & Demiris, IROS 2012): one text file per grasp.
//!
//! File `<object>_<trial>.txt`: line 1 is `-10000` (a marker, ignored); then one block of 7
//! whitespace-separated lines per time slice: 9 encoder values (iCub arm/hand joints 7–15),
//! 5 per-finger summaries `max(255 − taxel)`, then 12 raw capacitive taxel readings for each
//! of thumb, index, middle, ring and little finger (a lower reading means more pressure).

use std::path::{Path, PathBuf};

use ndarray::Array2;
use tactile_core::{Error, Labels, SequenceDataset, TabularDataset};

use super::{format_err, open_read};
use crate::{EvalError, Result};

/// The fingers of the iCub hand, in file order.
pub const ICUB_FINGERS: [&str; 5] = ["thumb", "index", "middle", "ring", "little"];

/// The object the author marks as unreliable ("we had problems during data collection").
const FULL_COKE: &str = "full_coke";

/// Options of [`read_icub_dir`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct IcubOptions {
    /// Also read the `full_coke` grasps, which the dataset's author says "should not be
    /// considered reliable". Default `false`: they are left out.
    pub include_full_coke: bool,
    /// Also keep line 2 of each time slice, the per-finger `max(255 − taxel)` the recording
    /// software logged, as 5 channels `{finger}_max` after the encoders. It is not always
    /// equal to the maximum recomputed from the taxel lines (off by one in about a third of
    /// the slices), so it is kept as recorded. Default `false` (9 encoders + 60 taxels).
    pub include_finger_max: bool,
}

/// Channel names of the iCub sequences: `encoder_7` … `encoder_15`, then (with
/// `include_finger_max`) `thumb_max` … `little_max`, then `thumb_0` … `thumb_11`, `index_0`
/// … `little_11`.
///
/// ```
/// let names = tactile_eval::io::icub_channel_names(false);
/// assert_eq!(names.len(), 69);
/// assert_eq!((names[0].as_str(), names[9].as_str()), ("encoder_7", "thumb_0"));
/// ```
pub fn icub_channel_names(include_finger_max: bool) -> Vec<String> {
    let mut names: Vec<String> = (7..=15).map(|j| format!("encoder_{j}")).collect();
    if include_finger_max {
        names.extend(ICUB_FINGERS.iter().map(|f| format!("{f}_max")));
    }
    for f in ICUB_FINGERS {
        names.extend((0..12).map(|i| format!("{f}_{i}")));
    }
    names
}

/// Read one grasp file: a `T × 69` array (`T × 74` with `include_finger_max`), one row per
/// time slice, columns as [`icub_channel_names`].
///
/// # Errors
/// [`EvalError::Io`]; [`EvalError::Format`] with the line for a missing header line, a line
/// with the wrong number of values, a value that is not a finite number, an incomplete last
/// block, or no time slice at all.
pub fn read_icub_file(path: impl AsRef<Path>, include_finger_max: bool) -> Result<Array2<f64>> {
    let path = path.as_ref();
    let mut text = String::new();
    std::io::Read::read_to_string(&mut open_read(path)?, &mut text).map_err(|e| {
        if e.kind() == std::io::ErrorKind::InvalidData {
            format_err(path, 0, format!("not a text file: {e}"))
        } else {
            EvalError::io(path, e)
        }
    })?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty());
    let header_ok = lines.next().is_some_and(|(_, l)| {
        let t: Vec<&str> = l.split_whitespace().collect();
        t.len() == 1 && t[0].parse::<f64>().is_ok()
    });
    if !header_ok {
        return Err(format_err(
            path,
            1,
            "expected the header line `-10000` of an iCub grasp file",
        ));
    }
    let width = if include_finger_max { 74 } else { 69 };
    let mut values: Vec<f64> = Vec::new();
    let mut slices = 0;
    let mut in_block = 0;
    let mut block_start = 0;
    for (line_no, line) in lines {
        let (expected, what) = match in_block {
            0 => (9, "encoder values"),
            1 => (5, "per-finger max(255 - taxel) values"),
            k => (12, ICUB_FINGERS[k - 2]),
        };
        if in_block == 0 {
            block_start = line_no;
        }
        let tokens: Vec<&str> = line.split_whitespace().collect();
        if tokens.len() != expected {
            let what = if in_block >= 2 {
                format!("taxel readings of the {what} finger")
            } else {
                what.to_string()
            };
            return Err(format_err(
                path,
                line_no,
                format!(
                    "expected {expected} {what} (line {} of the time slice starting at line {block_start}), found {} values",
                    in_block + 1,
                    tokens.len()
                ),
            ));
        }
        if in_block != 1 || include_finger_max {
            for tok in tokens {
                match tok.parse::<f64>() {
                    Ok(v) if v.is_finite() => values.push(v),
                    _ => {
                        return Err(format_err(
                            path,
                            line_no,
                            format!(
                                "`{}` is not a finite number",
                                tactile_core::quote::quote(tok)
                            ),
                        ));
                    }
                }
            }
        }
        in_block = (in_block + 1) % 7;
        if in_block == 0 {
            slices += 1;
        }
    }
    if in_block != 0 {
        return Err(format_err(
            path,
            block_start,
            format!(
                "incomplete time slice starting at line {block_start}: {in_block} of its 7 lines"
            ),
        ));
    }
    if slices == 0 {
        return Err(format_err(
            path,
            1,
            "no time slice after the header; expected blocks of 7 lines",
        ));
    }
    Array2::from_shape_vec((slices, width), values)
        .map_err(|e| format_err(path, 0, format!("internal shape error: {e}")))
}

/// Split `blue_bear_12.txt` into ("blue_bear", 12).
fn parse_name(path: &Path) -> Option<(String, u32)> {
    let stem = path.file_stem()?.to_str()?;
    let (object, trial) = stem.rsplit_once('_')?;
    if object.is_empty() {
        return None;
    }
    Some((object.to_string(), trial.parse().ok()?))
}

/// Read the iCub grasp dataset directory as a [`SequenceDataset`]: one `T × 69` series per
/// grasp file (4–22 time slices; up to 24 with full_coke), channels as [`icub_channel_names`].
///
/// `dir` is the folder of the `<object>_<trial>.txt` files, or its parent when that holds
/// an `iCubGraspDataset` folder. Class = object (from the file name), group = file stem
/// (e.g. `book_7`: every grasp is its own group, since each trial is a separate grasp of the
/// one physical object of its class). Classes are sorted by name; samples are ordered by
/// class, then trial number. `full_coke` is excluded unless `options.include_full_coke`
/// (the author marks it unreliable). Every `.txt` file of the folder must be a grasp file.
///
/// On the copy in `shared/data/icub-grasp` this gives 203 grasps of 10 classes.
///
/// Complexity: O(total size of the files).
///
/// # Errors
/// [`EvalError::Io`] when the folder or a file cannot be read; [`EvalError::Format`] for a
/// `.txt` file whose name is not `<object>_<trial>.txt`, a malformed file (see
/// [`read_icub_file`]), or a folder with no grasp file.
pub fn read_icub_dir(dir: impl AsRef<Path>, options: &IcubOptions) -> Result<SequenceDataset> {
    let mut dir = dir.as_ref().to_path_buf();
    if dir.join("iCubGraspDataset").is_dir() {
        dir.push("iCubGraspDataset");
    }
    let entries = std::fs::read_dir(&dir).map_err(|e| EvalError::io(&dir, e))?;
    let mut files: Vec<(String, u32, PathBuf)> = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| EvalError::io(&dir, e))?.path();
        if !path.is_file()
            || !path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("txt"))
        {
            continue;
        }
        let (object, trial) = parse_name(&path).ok_or_else(|| {
            format_err(
                &path,
                0,
                "the file name is not `<object>_<trial>.txt` (e.g. `book_7.txt`); move other .txt files out of the dataset folder",
            )
        })?;
        if object == FULL_COKE && !options.include_full_coke {
            continue;
        }
        files.push((object, trial, path));
    }
    if files.is_empty() {
        return Err(format_err(
            &dir,
            0,
            "no iCub grasp files `<object>_<trial>.txt` in this folder",
        ));
    }
    files.sort();
    let mut class_names: Vec<String> = files.iter().map(|f| f.0.clone()).collect();
    class_names.dedup();
    let mut sequences = Vec::with_capacity(files.len());
    let mut y = Vec::with_capacity(files.len());
    let mut groups = Vec::with_capacity(files.len());
    for (object, trial, path) in &files {
        sequences.push(read_icub_file(path, options.include_finger_max)?);
        y.push(class_names.binary_search(object).unwrap_or_default());
        groups.push(format!("{object}_{trial}"));
    }
    let labels = Labels::with_groups(class_names, y, groups)?;
    Ok(SequenceDataset::new(
        sequences,
        icub_channel_names(options.include_finger_max),
        labels,
    )?)
}

/// One row per sequence: its last time step, with the channel names as feature names and the
/// labels unchanged. For the iCub grasps this is the hand at the end of the grasp (final joint
/// angles and fingertip pressures), the tabular form used for paper 1's classifiers.
///
/// ```
/// # use ndarray::array;
/// # use tactile_core::{Labels, SequenceDataset};
/// let s = SequenceDataset::new(vec![array![[1.0, 2.0], [3.0, 4.0]], array![[5.0, 6.0]]],
///     vec!["a".into(), "b".into()], Labels::new(vec!["x".into()], vec![0, 0]).unwrap()).unwrap();
/// let t = tactile_eval::io::final_frame_tabular(&s).unwrap();
/// assert_eq!(t.x, array![[3.0, 4.0], [5.0, 6.0]]);
/// ```
///
/// Complexity: O(samples × channels).
///
/// # Errors
/// [`EvalError::Core`] when the dataset does not validate (e.g. an empty sequence).
pub fn final_frame_tabular(sequences: &SequenceDataset) -> Result<TabularDataset> {
    sequences.validate()?;
    let c = sequences.channel_names.len();
    let mut x = Array2::zeros((sequences.n_samples(), c));
    for (i, s) in sequences.sequences.iter().enumerate() {
        let last = s.nrows().checked_sub(1).ok_or_else(|| Error::Empty {
            what: format!("sequence {i}"),
        })?;
        x.row_mut(i).assign(&s.row(last));
    }
    Ok(TabularDataset::new(
        x,
        sequences.channel_names.clone(),
        sequences.labels.clone(),
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slice(enc0: f64) -> String {
        let mut s = format!("{enc0} 1 2 3 4 5 6 7 -0.5\n19.0 16.0 17.0 13.0 11.0\n");
        for f in 0..5 {
            let row: Vec<String> = (0..12).map(|i| format!("{}.0", 230 + f + i)).collect();
            s.push_str(&row.join(" "));
            s.push_str(" \r\n");
        }
        s
    }

    fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    fn reason(r: Result<Array2<f64>>) -> (usize, String) {
        match r {
            Err(EvalError::Format { line, reason, .. }) => (line, reason),
            other => panic!("expected a format error, got {other:?}"),
        }
    }

    #[test]
    fn empty_header_only_and_malformed_files() {
        let d = tempfile::tempdir().unwrap();
        let (l, r) = reason(read_icub_file(write(d.path(), "a_1.txt", ""), false));
        assert_eq!(l, 1);
        assert!(r.contains("-10000"), "{r}");
        let (_, r) = reason(read_icub_file(
            write(d.path(), "a_1.txt", "-10000\r\n"),
            false,
        ));
        assert!(r.contains("no time slice"), "{r}");
        let (l, r) = reason(read_icub_file(
            write(d.path(), "a_1.txt", &format!("{}-10000\n", slice(1.0))),
            false,
        ));
        assert_eq!(l, 1);
        assert!(r.contains("header"), "{r}");
        // Missing value on the ring finger line of slice 2 (line 1 + 7 + 6 = 14).
        let mut text = format!("-10000\n{}{}", slice(1.0), slice(2.0));
        let lines: Vec<&str> = text.lines().collect();
        let mut broken: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        broken[13] = broken[13]
            .split_whitespace()
            .skip(1)
            .collect::<Vec<_>>()
            .join(" ");
        let (l, r) = reason(read_icub_file(
            write(d.path(), "a_1.txt", &broken.join("\n")),
            false,
        ));
        assert_eq!(l, 14);
        assert!(
            r.contains("12 taxel readings of the ring finger") && r.contains("found 11"),
            "{r}"
        );
        let (l, r) = reason(read_icub_file(
            write(d.path(), "a_1.txt", &text.replace("-0.5", "x")),
            false,
        ));
        assert_eq!(l, 2);
        assert!(r.contains("`x`"), "{r}");
        let (_, r) = reason(read_icub_file(
            write(d.path(), "a_1.txt", &text.replace("-0.5", "NaN")),
            false,
        ));
        assert!(r.contains("finite"), "{r}");
        text.push_str("1 2 3 4 5 6 7 8 9\n");
        let (l, r) = reason(read_icub_file(write(d.path(), "a_1.txt", &text), false));
        assert_eq!(l, 16);
        assert!(r.contains("incomplete time slice"), "{r}");
        assert!(matches!(
            read_icub_file(d.path().join("missing_1.txt"), false),
            Err(EvalError::Io { .. })
        ));
    }

    #[test]
    fn one_slice_parses_in_channel_order() {
        let d = tempfile::tempdir().unwrap();
        let p = write(
            d.path(),
            "a_1.txt",
            &format!("-10000\n\n{}\n\n", slice(21.5)),
        );
        let a = read_icub_file(&p, false).unwrap();
        assert_eq!(a.dim(), (1, 69));
        assert_eq!(a[[0, 0]], 21.5);
        assert_eq!(a[[0, 8]], -0.5);
        assert_eq!(a[[0, 9]], 230.0); // thumb_0
        assert_eq!(a[[0, 68]], 234.0 + 11.0); // little_11
        let b = read_icub_file(&p, true).unwrap();
        assert_eq!(b.dim(), (1, 74));
        assert_eq!(b[[0, 9]], 19.0); // thumb_max
        assert_eq!(b[[0, 14]], 230.0);
    }

    #[test]
    fn dir_reader_orders_excludes_full_coke_and_rejects_stray_files() {
        let d = tempfile::tempdir().unwrap();
        let sub = d.path().join("iCubGraspDataset");
        std::fs::create_dir(&sub).unwrap();
        let one = format!("-10000\n{}", slice(1.0));
        let two = format!("-10000\n{}{}", slice(2.0), slice(3.0));
        write(&sub, "med_coke_10.txt", &one);
        write(&sub, "med_coke_2.txt", &two);
        write(&sub, "book_1.txt", &one);
        write(&sub, "full_coke_1.txt", &one);
        write(&sub, "notes.md", "ignored: not .txt");
        // The parent folder works too.
        let s = read_icub_dir(d.path(), &IcubOptions::default()).unwrap();
        assert_eq!(s.labels.class_names, ["book", "med_coke"]);
        assert_eq!(s.labels.groups, ["book_1", "med_coke_2", "med_coke_10"]);
        assert_eq!(s.labels.y, [0, 1, 1]);
        assert_eq!(s.sequences[1].nrows(), 2);
        assert_eq!(s.channel_names, icub_channel_names(false));
        let t = final_frame_tabular(&s).unwrap();
        assert_eq!(t.x[[1, 0]], 3.0);
        assert_eq!(t.x[[2, 0]], 1.0);
        let all = read_icub_dir(
            &sub,
            &IcubOptions {
                include_full_coke: true,
                ..IcubOptions::default()
            },
        )
        .unwrap();
        assert_eq!(all.labels.class_names, ["book", "full_coke", "med_coke"]);
        write(&sub, "README.txt", "hello");
        let e = read_icub_dir(&sub, &IcubOptions::default()).unwrap_err();
        assert!(e.to_string().contains("README.txt"), "{e}");
        let empty = tempfile::tempdir().unwrap();
        assert!(matches!(
            read_icub_dir(empty.path(), &IcubOptions::default()),
            Err(EvalError::Format { .. })
        ));
        assert!(matches!(
            read_icub_dir(empty.path().join("nope"), &IcubOptions::default()),
            Err(EvalError::Io { .. })
        ));
    }

    #[test]
    fn final_frame_rejects_invalid_sequences() {
        let s = SequenceDataset {
            sequences: vec![Array2::zeros((0, 1))],
            channel_names: vec!["a".into()],
            labels: Labels::new(vec!["x".into()], vec![0]).unwrap(),
        };
        assert!(matches!(
            final_frame_tabular(&s),
            Err(EvalError::Core(Error::Empty { .. }))
        ));
    }

    #[test]
    fn parse_name_cases() {
        assert_eq!(
            parse_name(Path::new("full_vitamin_water_13.txt")),
            Some(("full_vitamin_water".into(), 13))
        );
        assert_eq!(
            parse_name(Path::new("none_2.txt")),
            Some(("none".into(), 2))
        );
        assert_eq!(parse_name(Path::new("README.txt")), None);
        assert_eq!(parse_name(Path::new("_3.txt")), None);
        assert_eq!(parse_name(Path::new("a_b.txt")), None);
    }
}
