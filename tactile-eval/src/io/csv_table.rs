//! CSV importers: a tabular dataset with a label column, and per-sample labels for arrays.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use ndarray::Array2;
use tactile_core::{Labels, TabularDataset};

use super::{format_err, open_read};
use tactile_core::quote::quote;

use crate::{EvalError, Result};

/// The order in which class names are numbered when they are read from a text column.
///
/// Label `c` of the result means `class_names[c]`, so the order decides the label numbers
/// and the row/column order of confusion matrices.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum ClassOrder {
    /// Sorted by Unicode code points (Rust's `str` order, the same as Python's `sorted()`),
    /// e.g. `"10" < "2" < "a" < "b"`. The default.
    #[default]
    Sorted,
    /// Shorter names first, equal lengths sorted as [`ClassOrder::Sorted`] (length in
    /// characters), e.g. `"2" < "10" < "ab"`. This is the order of
    /// `sorted(set(y), key=lambda s: (len(s), s))` in the peer script `p1_classifiers_cv.py`;
    /// use it to compare confusion matrices with the peer's. For numeric class ids without
    /// leading zeros it is numeric order.
    LengthThenName,
    /// In order of first appearance in the file.
    FirstSeen,
    /// Exactly these names in this order (classes without samples included); a name in the
    /// file that is not in the list is an error.
    Given(Vec<String>),
}

impl ClassOrder {
    /// Number the class names of `raw` (one per sample). On a name missing from a
    /// [`ClassOrder::Given`] list, returns the index of the first sample that has it.
    fn encode(
        &self,
        raw: &[String],
    ) -> std::result::Result<(Vec<String>, Vec<usize>), (usize, String)> {
        let names: Vec<String> = match self {
            ClassOrder::Given(list) => {
                let mut seen = HashMap::new();
                for (i, n) in list.iter().enumerate() {
                    if let Some(j) = seen.insert(n.as_str(), i) {
                        return Err((
                            usize::MAX,
                            format!(
                                "the given class list names `{n}` twice (positions {j} and {i})"
                            ),
                        ));
                    }
                }
                list.clone()
            }
            ClassOrder::FirstSeen => {
                let mut seen = std::collections::HashSet::new();
                raw.iter()
                    .filter(|n| seen.insert(n.as_str()))
                    .cloned()
                    .collect()
            }
            ClassOrder::Sorted | ClassOrder::LengthThenName => {
                let mut v: Vec<String> = raw.to_vec();
                v.sort_unstable();
                v.dedup();
                if *self == ClassOrder::LengthThenName {
                    v.sort_by_key(|s| s.chars().count()); // stable: ties stay sorted
                }
                v
            }
        };
        let index: HashMap<&str, usize> = names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.as_str(), i))
            .collect();
        let mut y = Vec::with_capacity(raw.len());
        for (row, n) in raw.iter().enumerate() {
            match index.get(n.as_str()) {
                Some(&c) => y.push(c),
                None => {
                    return Err((
                        row,
                        format!("class `{n}` is not in the given class list {names:?}"),
                    ));
                }
            }
        }
        Ok((names, y))
    }
}

/// Options of [`read_csv_table`].
#[derive(Debug, Clone, PartialEq)]
pub struct CsvOptions {
    /// Name of the class column (text; required). Default `"label"`.
    pub label_col: String,
    /// Name of the group column (physical object or trial), if any. Without one every sample
    /// is its own group, named by its 0-based row number. Default `None`.
    pub group_col: Option<String>,
    /// Name of a numeric target column (regression), if any. Default `None`.
    pub target_col: Option<String>,
    /// Columns that are neither features nor labels and are skipped (e.g. `"index"` or a
    /// `"fold"` column). Default empty.
    pub ignore_cols: Vec<String>,
    /// How class names are numbered. Default [`ClassOrder::Sorted`].
    pub class_order: ClassOrder,
}

impl Default for CsvOptions {
    fn default() -> Self {
        Self {
            label_col: "label".into(),
            group_col: None,
            target_col: None,
            ignore_cols: Vec::new(),
            class_order: ClassOrder::Sorted,
        }
    }
}

impl CsvOptions {
    /// Options with this label column and no group column.
    pub fn with_label(label_col: impl Into<String>) -> Self {
        Self {
            label_col: label_col.into(),
            ..Self::default()
        }
    }

    /// The same options with a group column.
    pub fn group(mut self, group_col: impl Into<String>) -> Self {
        self.group_col = Some(group_col.into());
        self
    }
}

/// Options of [`read_labels_csv`] (and of the labels file of
/// [`read_npy_dataset`](super::read_npy_dataset)).
#[derive(Debug, Clone, PartialEq)]
pub struct LabelOptions {
    /// Name of the class column (required). Default `"class_name"`, as in the converted
    /// datasets of `shared/data`.
    pub class_col: String,
    /// Name of the group column, if any; without one every sample is its own group (its
    /// 0-based row number). Default `None`.
    pub group_col: Option<String>,
    /// Name of a numeric target column, if any. Default `None`.
    pub target_col: Option<String>,
    /// How class names are numbered. Default [`ClassOrder::Sorted`].
    pub class_order: ClassOrder,
}

impl Default for LabelOptions {
    fn default() -> Self {
        Self {
            class_col: "class_name".into(),
            group_col: None,
            target_col: None,
            class_order: ClassOrder::Sorted,
        }
    }
}

/// A CSV file split into its header and its rows (all of the header's width).
pub(crate) struct Table {
    path: PathBuf,
    pub(crate) header: Vec<String>,
    /// (1-based line, record).
    pub(crate) rows: Vec<(usize, csv::StringRecord)>,
}

impl Table {
    /// Read the whole file (plain or gzip); checks the header and the width of every row.
    pub(crate) fn read(path: &Path) -> Result<Self> {
        let reader = open_read(path)?;
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(reader);
        let mut header: Option<Vec<String>> = None;
        let mut rows = Vec::new();
        for rec in rdr.records() {
            let rec = rec.map_err(|e| csv_err(path, e))?;
            let line = rec.position().map_or(0, |p| p.line() as usize);
            match &header {
                None => {
                    let mut names: Vec<String> = rec.iter().map(str::to_string).collect();
                    if let Some(first) = names.first_mut()
                        && let Some(rest) = first.strip_prefix('\u{feff}')
                    {
                        *first = rest.to_string();
                    }
                    let mut seen: HashMap<&str, usize> = HashMap::new();
                    for (i, n) in names.iter().enumerate() {
                        if n.trim().is_empty() {
                            return Err(format_err(
                                path,
                                line,
                                format!(
                                    "column {} of the header has no name; every column needs a unique name",
                                    i + 1
                                ),
                            ));
                        }
                        if let Some(j) = seen.insert(n.as_str(), i) {
                            return Err(format_err(
                                path,
                                line,
                                format!(
                                    "duplicate column name `{n}` (columns {} and {}); names must be unique",
                                    j + 1,
                                    i + 1
                                ),
                            ));
                        }
                    }
                    header = Some(names);
                }
                Some(h) => {
                    if rec.len() != h.len() {
                        return Err(format_err(
                            path,
                            line,
                            format!(
                                "ragged row: {} fields, but the header has {} columns",
                                rec.len(),
                                h.len()
                            ),
                        ));
                    }
                    rows.push((line, rec));
                }
            }
        }
        let header = header.ok_or_else(|| {
            format_err(
                path,
                1,
                "empty file; expected a header row with the column names, then one row per sample",
            )
        })?;
        if rows.is_empty() {
            return Err(format_err(
                path,
                2,
                "the file has a header but no data rows; expected at least one sample",
            ));
        }
        Ok(Self {
            path: path.to_path_buf(),
            header,
            rows,
        })
    }

    /// Index of the column named `name`, or an error listing the columns.
    pub(crate) fn column(&self, name: &str, role: &str) -> Result<usize> {
        self.header.iter().position(|h| h == name).ok_or_else(|| {
            format_err(
                &self.path,
                1,
                format!(
                    "no {role} column `{name}`; the columns are: {}",
                    self.header.join(", ")
                ),
            )
        })
    }

    /// Number of data rows.
    pub(crate) fn n_rows(&self) -> usize {
        self.rows.len()
    }

    /// The text of column `col` in every row; empty cells are an error.
    pub(crate) fn text_column(&self, col: usize, role: &str) -> Result<Vec<String>> {
        self.rows
            .iter()
            .map(|(line, r)| {
                let v = &r[col];
                if v.trim().is_empty() {
                    Err(format_err(
                        &self.path,
                        *line,
                        format!(
                            "empty {role} in column `{}`; every sample needs one",
                            self.header[col]
                        ),
                    ))
                } else {
                    Ok(v.to_string())
                }
            })
            .collect()
    }

    /// The cell at (`row`, `col`) as a finite number.
    pub(crate) fn number(&self, row: usize, col: usize) -> Result<f64> {
        let (line, r) = &self.rows[row];
        parse_finite(&r[col]).map_err(|why| {
            format_err(
                &self.path,
                *line,
                format!("column `{}` (column {}): {why}", self.header[col], col + 1),
            )
        })
    }

    /// Labels from a class column, an optional group column and an optional target column.
    pub(crate) fn labels(
        &self,
        class_col: &str,
        group_col: Option<&str>,
        target_col: Option<&str>,
        order: &ClassOrder,
    ) -> Result<Labels> {
        let ci = self.column(class_col, "class")?;
        let raw = self.text_column(ci, "class name")?;
        let (names, y) = order.encode(&raw).map_err(|(row, why)| {
            let line = self.rows.get(row).map_or(0, |r| r.0);
            format_err(&self.path, line, why)
        })?;
        let groups = match group_col {
            Some(g) => {
                let gi = self.column(g, "group")?;
                self.text_column(gi, "group")?
            }
            None => (0..self.n_rows()).map(|i| i.to_string()).collect(),
        };
        let targets = match target_col {
            Some(t) => {
                let ti = self.column(t, "target")?;
                Some(
                    (0..self.n_rows())
                        .map(|r| self.number(r, ti))
                        .collect::<Result<Vec<f64>>>()?,
                )
            }
            None => None,
        };
        let mut labels = Labels::with_groups(names, y, groups)?;
        labels.targets = targets;
        Ok(labels)
    }
}

/// Parse a number cell: surrounding spaces are allowed; empty, non-numeric, NaN and infinite
/// cells are not.
pub(crate) fn parse_finite(cell: &str) -> std::result::Result<f64, String> {
    let t = cell.trim();
    if t.is_empty() {
        return Err("empty cell; expected a number (missing values must be imputed first)".into());
    }
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(v) => Err(format!(
            "`{}` is {v}; expected a finite number (clean or impute the data first)",
            quote(t)
        )),
        Err(_) => Err(format!("`{}` is not a number", quote(t))),
    }
}

fn csv_err(path: &Path, e: csv::Error) -> EvalError {
    let line = e.position().map_or(0, |p| p.line() as usize);
    if e.is_io_error() {
        match e.into_kind() {
            csv::ErrorKind::Io(io) => EvalError::io(path, io),
            kind => format_err(path, line, format!("unreadable CSV: {kind:?}")),
        }
    } else {
        format_err(path, line, format!("unreadable CSV: {e}"))
    }
}

/// Read a tabular dataset from a CSV file with a header row (plain or gzip).
///
/// Columns: the label column (`options.label_col`, class names as text), optionally a group
/// column, a numeric target column and ignored columns; **every other column is a feature**
/// and must hold a finite number in every row (surrounding spaces allowed). Features keep the
/// file's column order and names. Class names are numbered by `options.class_order` (sorted
/// by default; see [`ClassOrder`] for the peer script's order). Without a group column every
/// sample is its own group, named by its 0-based row number. A UTF-8 byte order mark is
/// skipped; blank lines are skipped.
///
/// ```
/// # use tactile_eval::io::{CsvOptions, read_csv_table};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("t.csv");
/// std::fs::write(&path, "f1,label,f2\n1.5,cup,2\n0,ball,-3e2\n").unwrap();
/// let d = read_csv_table(&path, &CsvOptions::with_label("label")).unwrap();
/// assert_eq!(d.feature_names, ["f1", "f2"]);
/// assert_eq!(d.labels.class_names, ["ball", "cup"]);
/// assert_eq!(d.labels.y, [1, 0]);
/// assert_eq!(d.x[[1, 1]], -300.0);
/// ```
///
/// Complexity: O(rows × columns) time and memory.
///
/// # Errors
/// [`EvalError::Io`] with the path when the file cannot be read; [`EvalError::Format`] with
/// the line for an empty file, a header without rows, a missing label/group/target column
/// (listing the columns that exist), an empty or duplicate column name, a ragged row, an
/// empty class or group cell, and a feature cell that is empty, not a number, NaN or
/// infinite (naming the column and the value).
pub fn read_csv_table(path: impl AsRef<Path>, options: &CsvOptions) -> Result<TabularDataset> {
    let path = path.as_ref();
    let table = Table::read(path)?;
    let mut non_feature = vec![table.column(&options.label_col, "label")?];
    if let Some(g) = &options.group_col {
        non_feature.push(table.column(g, "group")?);
    }
    if let Some(t) = &options.target_col {
        non_feature.push(table.column(t, "target")?);
    }
    for c in &options.ignore_cols {
        non_feature.push(table.column(c, "ignored")?);
    }
    let features: Vec<usize> = (0..table.header.len())
        .filter(|c| !non_feature.contains(c))
        .collect();
    if features.is_empty() {
        return Err(format_err(
            path,
            1,
            format!(
                "no feature columns: the columns are {}, all of them label, group, target or ignored",
                table.header.join(", ")
            ),
        ));
    }
    let mut x = Array2::zeros((table.n_rows(), features.len()));
    for r in 0..table.n_rows() {
        for (j, &c) in features.iter().enumerate() {
            x[[r, j]] = table.number(r, c)?;
        }
    }
    let labels = table.labels(
        &options.label_col,
        options.group_col.as_deref(),
        options.target_col.as_deref(),
        &options.class_order,
    )?;
    let names = features.iter().map(|&c| table.header[c].clone()).collect();
    Ok(TabularDataset::new(x, names, labels)?)
}

/// Read per-sample labels from a CSV file with a header: one row per sample, in sample order.
///
/// Only the named class, group and target columns are read; other columns are ignored.
///
/// ```
/// # use tactile_eval::io::{LabelOptions, read_labels_csv};
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("labels.csv");
/// std::fs::write(&path, "index,class_name,trial\n0,foam,a\n1,cup,a\n2,foam,b\n").unwrap();
/// let opts = LabelOptions { group_col: Some("trial".into()), ..LabelOptions::default() };
/// let l = read_labels_csv(&path, &opts).unwrap();
/// assert_eq!(l.class_names, ["cup", "foam"]);
/// assert_eq!(l.y, [1, 0, 1]);
/// assert_eq!(l.groups, ["a", "a", "b"]);
/// ```
///
/// # Errors
/// As [`read_csv_table`] for the columns it reads.
pub fn read_labels_csv(path: impl AsRef<Path>, options: &LabelOptions) -> Result<Labels> {
    let table = Table::read(path.as_ref())?;
    table.labels(
        &options.class_col,
        options.group_col.as_deref(),
        options.target_col.as_deref(),
        &options.class_order,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> PathBuf {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    fn err(path: &Path, opts: &CsvOptions) -> (usize, String) {
        match read_csv_table(path, opts) {
            Err(EvalError::Format { line, reason, .. }) => (line, reason),
            other => panic!("expected a format error, got {other:?}"),
        }
    }

    #[test]
    fn empty_file_and_header_only_are_errors() {
        let dir = tempfile::tempdir().unwrap();
        let o = CsvOptions::default();
        let (l, r) = err(&write(&dir, "e.csv", ""), &o);
        assert_eq!(l, 1);
        assert!(r.contains("empty file"), "{r}");
        let (l, r) = err(&write(&dir, "h.csv", "a,label\n"), &o);
        assert_eq!(l, 2);
        assert!(r.contains("no data rows"), "{r}");
    }

    #[test]
    fn missing_file_is_io_error_with_path() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("missing.csv");
        let e = read_csv_table(&p, &CsvOptions::default()).unwrap_err();
        assert!(
            matches!(&e, EvalError::Io { path, .. } if path == &p),
            "{e}"
        );
        assert!(e.to_string().contains("missing.csv"));
    }

    #[test]
    fn one_row_one_class() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(&dir, "one.csv", "a,b,label\n1, 2 ,x\n");
        let d = read_csv_table(&p, &CsvOptions::default()).unwrap();
        assert_eq!(d.x, ndarray::array![[1.0, 2.0]]);
        assert_eq!(d.labels.class_names, ["x"]);
        assert_eq!(d.labels.groups, ["0"]);
    }

    #[test]
    fn missing_label_column_lists_the_columns() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(&dir, "t.csv", "a,b,class\n1,2,x\n");
        let (l, r) = err(&p, &CsvOptions::default());
        assert_eq!(l, 1);
        assert!(r.contains("`label`") && r.contains("a, b, class"), "{r}");
        let (_, r) = err(&p, &CsvOptions::with_label("class").group("obj"));
        assert!(r.contains("group column `obj`"), "{r}");
    }

    #[test]
    fn bad_cells_name_line_column_and_value() {
        let dir = tempfile::tempdir().unwrap();
        let o = CsvOptions::default();
        for (cell, needle) in [
            ("abc", "`abc` is not a number"),
            ("NaN", "`NaN` is NaN"),
            ("nan", "finite"),
            ("inf", "`inf` is inf"),
            ("-Infinity", "finite"),
            ("", "empty cell"),
            ("1e999", "finite"),
        ] {
            let p = write(&dir, "t.csv", &format!("a,b,label\n1,2,x\n3,{cell},y\n"));
            let (l, r) = err(&p, &o);
            assert_eq!(l, 3, "{r}");
            assert!(
                r.contains("column `b` (column 2)") && r.contains(needle),
                "{cell}: {r}"
            );
        }
    }

    #[test]
    fn ragged_rows_and_bad_headers() {
        let dir = tempfile::tempdir().unwrap();
        let o = CsvOptions::default();
        let (l, r) = err(&write(&dir, "r.csv", "a,label\n1,x\n2,y,3\n"), &o);
        assert_eq!(l, 3);
        assert!(
            r.contains("ragged row: 3 fields") && r.contains("2 columns"),
            "{r}"
        );
        let (l, r) = err(&write(&dir, "r2.csv", "a,b,label\n1,x\n"), &o);
        assert_eq!(l, 2);
        assert!(r.contains("ragged"), "{r}");
        let (l, r) = err(&write(&dir, "d.csv", "a,b,a,label\n1,2,3,x\n"), &o);
        assert_eq!(l, 1);
        assert!(
            r.contains("duplicate column name `a` (columns 1 and 3)"),
            "{r}"
        );
        let (_, r) = err(&write(&dir, "n.csv", "a,,label\n1,2,x\n"), &o);
        assert!(r.contains("column 2 of the header has no name"), "{r}");
        let (_, r) = err(
            &write(&dir, "f.csv", "label,g\nx,1\n"),
            &o.clone().group("g"),
        );
        assert!(r.contains("no feature columns"), "{r}");
        let (l, r) = err(&write(&dir, "el.csv", "a,label\n1,x\n2, \n"), &o);
        assert_eq!(l, 3);
        assert!(r.contains("empty class name"), "{r}");
    }

    #[test]
    fn groups_targets_ignored_columns_bom_and_quotes() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(
            &dir,
            "t.csv",
            "\u{feff}idx,\"f,1\",label,obj,y\n0,1.5,\"cup, red\",o1,0.25\n\n1,-2,ball,o2,1e-3\n",
        );
        let o = CsvOptions {
            group_col: Some("obj".into()),
            target_col: Some("y".into()),
            ignore_cols: vec!["idx".into()],
            ..CsvOptions::default()
        };
        let d = read_csv_table(&p, &o).unwrap();
        assert_eq!(d.feature_names, ["f,1"]);
        assert_eq!(d.labels.class_names, ["ball", "cup, red"]);
        assert_eq!(d.labels.y, [1, 0]);
        assert_eq!(d.labels.groups, ["o1", "o2"]);
        assert_eq!(d.labels.targets, Some(vec![0.25, 1e-3]));
        // The BOM is not part of the first name.
        let d = read_csv_table(
            &p,
            &CsvOptions {
                ignore_cols: vec![],
                ..o
            },
        )
        .unwrap();
        assert_eq!(d.feature_names, ["idx", "f,1"]);
    }

    #[test]
    fn class_orders() {
        let raw: Vec<String> = ["b", "10", "2", "a", "2", "ab"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let (n, y) = ClassOrder::Sorted.encode(&raw).unwrap();
        assert_eq!(n, ["10", "2", "a", "ab", "b"]);
        assert_eq!(y, [4, 0, 1, 2, 1, 3]);
        let (n, _) = ClassOrder::LengthThenName.encode(&raw).unwrap();
        assert_eq!(n, ["2", "a", "b", "10", "ab"]);
        let (n, y) = ClassOrder::FirstSeen.encode(&raw).unwrap();
        assert_eq!(n, ["b", "10", "2", "a", "ab"]);
        assert_eq!(y, [0, 1, 2, 3, 2, 4]);
        let given: Vec<String> = ["ab", "a", "b", "2", "10", "unused"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let (n, y) = ClassOrder::Given(given.clone()).encode(&raw).unwrap();
        assert_eq!(n, given);
        assert_eq!(y, [2, 4, 3, 1, 3, 0]);
        let (row, why) = ClassOrder::Given(vec!["b".into()])
            .encode(&raw)
            .unwrap_err();
        assert_eq!(row, 1);
        assert!(why.contains("`10`"));
        assert!(
            ClassOrder::Given(vec!["b".into(), "b".into()])
                .encode(&raw)
                .is_err()
        );
        // Length is counted in characters, as Python does, not in bytes.
        let raw: Vec<String> = vec!["éé".into(), "abc".into()];
        let (n, _) = ClassOrder::LengthThenName.encode(&raw).unwrap();
        assert_eq!(n, ["éé", "abc"]);
    }

    #[test]
    fn given_class_order_error_names_the_line() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(&dir, "t.csv", "a,label\n1,x\n2,y\n");
        let o = CsvOptions {
            class_order: ClassOrder::Given(vec!["x".into()]),
            ..CsvOptions::default()
        };
        let (l, r) = err(&p, &o);
        assert_eq!(l, 3);
        assert!(r.contains("`y`"), "{r}");
    }

    #[test]
    fn invalid_utf8_is_a_format_error() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.csv");
        std::fs::write(&p, b"a,label\n1,\xff\xfe\n").unwrap();
        let e = read_csv_table(&p, &CsvOptions::default()).unwrap_err();
        assert!(matches!(e, EvalError::Format { line: 2, .. }), "{e}");
    }

    #[test]
    fn labels_csv_reads_only_named_columns() {
        let dir = tempfile::tempdir().unwrap();
        let p = write(&dir, "l.csv", "class_name,junk\nb,not a number\na,\n");
        let l = read_labels_csv(&p, &LabelOptions::default()).unwrap();
        assert_eq!(l.class_names, ["a", "b"]);
        assert_eq!(l.y, [1, 0]);
        assert_eq!(l.groups, ["0", "1"]);
        let e = read_labels_csv(
            &p,
            &LabelOptions {
                target_col: Some("junk".into()),
                ..LabelOptions::default()
            },
        )
        .unwrap_err();
        assert!(e.to_string().contains("not a number"), "{e}");
    }
}
