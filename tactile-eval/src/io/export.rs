//! CSV export of tabular datasets, for the Python peers and for spreadsheets.

use std::collections::HashMap;
use std::path::Path;

use tactile_core::{Error, TabularDataset};

use super::OutFile;
use crate::{EvalError, Result};

/// Options of [`write_csv_table`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    /// Name of the class-name column. Default `"label"`.
    pub label_col: String,
    /// Name of the group column, or `None` to leave groups out. Default `Some("group")`.
    pub group_col: Option<String>,
    /// Name of the target column, written only when the dataset has targets; `None` leaves
    /// them out. Default `Some("target")`.
    pub target_col: Option<String>,
    /// More text columns appended after the others, one value per sample (e.g. a `fold`
    /// column). Default empty.
    pub extra_columns: Vec<(String, Vec<String>)>,
}

impl Default for ExportOptions {
    fn default() -> Self {
        Self {
            label_col: "label".into(),
            group_col: Some("group".into()),
            target_col: Some("target".into()),
            extra_columns: Vec::new(),
        }
    }
}

impl ExportOptions {
    /// Features and `label` only: what `p1_classifiers_cv.py --csv F --label-col label`
    /// expects, since that script takes every column but the label as a feature.
    ///
    /// ```
    /// # use tactile_eval::io::ExportOptions;
    /// let o = ExportOptions::for_peers();
    /// assert_eq!((o.label_col.as_str(), o.group_col, o.target_col), ("label", None, None));
    /// ```
    pub fn for_peers() -> Self {
        Self {
            group_col: None,
            target_col: None,
            ..Self::default()
        }
    }
}

/// Write a tabular dataset as CSV (gzip when the name ends in `.gz`).
///
/// Header: the feature names in order, then `label` (the class **name** of each sample), then
/// `group` and `target` when the options ask for them, then the extra columns. Numbers are
/// written in Rust's shortest round-trip form (`{:?}`: `0.30000000000000004`, `1e-300`,
/// `-0.0`), which Python's `float()` and [`read_csv_table`](super::read_csv_table) parse
/// back to the same bits. Text is quoted where CSV needs it.
///
/// Reading the file back with [`read_csv_table`](super::read_csv_table), the same label and
/// group columns and `ClassOrder::Given(class_names)` gives back the same dataset exactly;
/// with the default sorted order it does whenever the class names are sorted and every
/// class has a sample.
///
/// ```
/// # use tactile_core::{Labels, TabularDataset};
/// # use tactile_eval::io::{ExportOptions, write_csv_table};
/// let d = TabularDataset::new(ndarray::array![[0.5, 1e-300]], vec!["a".into(), "b".into()],
///     Labels::new(vec!["cup".into()], vec![0]).unwrap()).unwrap();
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("t.csv");
/// write_csv_table(&path, &d, &ExportOptions::default(), false).unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b,label,group\n0.5,1e-300,cup,0\n");
/// ```
///
/// Complexity: O(rows × columns).
///
/// # Errors
/// [`EvalError::WouldOverwrite`] when the file exists and `force` is false; [`EvalError::Core`]
/// when the dataset does not validate, a column name is empty or used twice (a feature named
/// `label`, say), a class or group name is empty, a target is not finite, or an extra column
/// has the wrong length (nothing is written then); [`EvalError::Io`].
pub fn write_csv_table(
    path: impl AsRef<Path>,
    dataset: &TabularDataset,
    options: &ExportOptions,
    force: bool,
) -> Result<()> {
    let path = path.as_ref();
    dataset.validate()?;
    let n = dataset.n_samples();
    let targets = match (&options.target_col, &dataset.labels.targets) {
        (Some(_), Some(t)) => Some(t),
        _ => None,
    };
    let mut header: Vec<&str> = dataset.feature_names.iter().map(String::as_str).collect();
    header.push(&options.label_col);
    if let Some(g) = &options.group_col {
        header.push(g);
    }
    if let (Some(t), Some(_)) = (&options.target_col, targets) {
        header.push(t);
    }
    for (name, values) in &options.extra_columns {
        if values.len() != n {
            return Err(Error::shape(format!("extra column `{name}`"), n, values.len()).into());
        }
        header.push(name);
    }
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for (i, h) in header.iter().enumerate() {
        if h.trim().is_empty() {
            return Err(Error::param(
                "column name",
                format!("column {}", i + 1),
                "is empty; a CSV column needs a name to be read back",
            )
            .into());
        }
        if let Some(j) = seen.insert(h, i) {
            return Err(Error::param(
                "column name",
                h,
                format!(
                    "is used by columns {} and {}; rename the feature or choose other label/group column names",
                    j + 1,
                    i + 1
                ),
            )
            .into());
        }
    }
    if let Some(c) = dataset
        .labels
        .class_names
        .iter()
        .find(|c| c.trim().is_empty())
    {
        return Err(Error::param("class name", format!("{c:?}"), "is empty").into());
    }
    if options.group_col.is_some()
        && let Some(i) = dataset
            .labels
            .groups
            .iter()
            .position(|g| g.trim().is_empty())
    {
        return Err(Error::param("group", format!("of sample {i}"), "is empty").into());
    }
    if let Some((i, &v)) = targets.and_then(|t| t.iter().enumerate().find(|(_, v)| !v.is_finite()))
    {
        return Err(Error::NonFinite {
            what: "targets".into(),
            row: i,
            col: 0,
            value: v,
        }
        .into());
    }

    let out = OutFile::create(path, force)?;
    let mut w = csv::Writer::from_writer(out);
    let csv_io = |e: csv::Error| match e.into_kind() {
        csv::ErrorKind::Io(io) => EvalError::io(path, io),
        other => EvalError::io(path, std::io::Error::other(format!("{other:?}"))),
    };
    w.write_record(&header).map_err(csv_io)?;
    let mut record: Vec<String> = Vec::with_capacity(header.len());
    for (i, row) in dataset.x.rows().into_iter().enumerate() {
        record.clear();
        record.extend(row.iter().map(|v| format!("{v:?}")));
        record.push(dataset.labels.class_names[dataset.labels.y[i]].clone());
        if options.group_col.is_some() {
            record.push(dataset.labels.groups[i].clone());
        }
        if let Some(t) = targets {
            record.push(format!("{:?}", t[i]));
        }
        for (_, values) in &options.extra_columns {
            record.push(values[i].clone());
        }
        w.write_record(&record).map_err(csv_io)?;
    }
    let out = w
        .into_inner()
        .map_err(|e| EvalError::io(path, std::io::Error::other(e.to_string())))?;
    out.finish(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::{ClassOrder, CsvOptions, read_csv_table};
    use ndarray::array;
    use tactile_core::Labels;

    fn dataset() -> TabularDataset {
        let mut labels = Labels::with_groups(
            vec!["ball".into(), "cup, red".into(), "empty class".into()],
            vec![1, 0, 1],
            vec!["o 1".into(), "o\"2".into(), "o3".into()],
        )
        .unwrap();
        labels.targets = Some(vec![0.5, -0.0, 1e300]);
        TabularDataset::new(
            array![
                [0.1 + 0.2, -0.0, 1e-300],
                [5e-324, f64::MAX, -1.0 / 3.0],
                [1e16, 123.0, f64::MIN_POSITIVE]
            ],
            vec!["f 1".into(), "f,2".into(), "é".into()],
            labels,
        )
        .unwrap()
    }

    fn bits(d: &TabularDataset) -> Vec<u64> {
        d.x.iter().map(|v| v.to_bits()).collect()
    }

    #[test]
    fn export_then_import_is_exact() {
        let dir = tempfile::tempdir().unwrap();
        let d = dataset();
        for name in ["t.csv", "t.csv.gz"] {
            let p = dir.path().join(name);
            write_csv_table(&p, &d, &ExportOptions::default(), false).unwrap();
            let o = CsvOptions {
                group_col: Some("group".into()),
                target_col: Some("target".into()),
                class_order: ClassOrder::Given(d.labels.class_names.clone()),
                ..CsvOptions::default()
            };
            let back = read_csv_table(&p, &o).unwrap();
            assert_eq!(back, d);
            assert_eq!(bits(&back), bits(&d));
            assert_eq!(
                back.labels.targets.as_ref().unwrap()[1].to_bits(),
                (-0.0f64).to_bits()
            );
        }
        // Default sorted order: exact as well here, except the class without samples.
        let back = read_csv_table(
            dir.path().join("t.csv"),
            &CsvOptions::with_label("label").group("group"),
        )
        .unwrap();
        assert_eq!(back.labels.class_names, ["ball", "cup, red"]);
        assert_eq!(back.labels.y, d.labels.y);
    }

    #[test]
    fn peer_export_has_features_and_label_only() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("p.csv");
        write_csv_table(&p, &dataset(), &ExportOptions::for_peers(), false).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next().unwrap(), "f 1,\"f,2\",é,label");
        assert_eq!(
            lines.next().unwrap(),
            "0.30000000000000004,-0.0,1e-300,\"cup, red\""
        );
        assert_eq!(
            lines.next().unwrap(),
            "5e-324,1.7976931348623157e308,-0.3333333333333333,ball"
        );
        assert_eq!(
            lines.next().unwrap(),
            "1e16,123.0,2.2250738585072014e-308,\"cup, red\""
        );
        assert!(lines.next().is_none());
    }

    #[test]
    fn extra_columns_and_refusals() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.csv");
        let d = dataset();
        let mut o = ExportOptions::for_peers();
        o.extra_columns = vec![("fold".into(), vec!["0".into(), "1".into(), "0".into()])];
        write_csv_table(&p, &d, &o, false).unwrap();
        assert!(
            std::fs::read_to_string(&p)
                .unwrap()
                .starts_with("f 1,\"f,2\",é,label,fold\n")
        );
        assert!(matches!(
            write_csv_table(&p, &d, &o, false),
            Err(EvalError::WouldOverwrite { .. })
        ));
        write_csv_table(&p, &d, &o, true).unwrap();

        let q = dir.path().join("bad.csv");
        o.extra_columns[0].1.pop();
        assert!(matches!(
            write_csv_table(&q, &d, &o, false),
            Err(EvalError::Core(Error::ShapeMismatch { .. }))
        ));
        let mut clash = d.clone();
        clash.feature_names[1] = "label".into();
        let e = write_csv_table(&q, &clash, &ExportOptions::default(), false).unwrap_err();
        assert!(e.to_string().contains("columns 2 and 4"), "{e}");
        let mut empty = d.clone();
        empty.feature_names[0] = String::new();
        assert!(write_csv_table(&q, &empty, &ExportOptions::default(), false).is_err());
        let mut bad = d.clone();
        bad.labels.groups[2] = " ".into();
        assert!(write_csv_table(&q, &bad, &ExportOptions::default(), false).is_err());
        // ...but groups left out are not checked.
        write_csv_table(&q, &bad, &ExportOptions::for_peers(), false).unwrap();
        let mut nan = d.clone();
        nan.x[[0, 0]] = f64::NAN;
        let r = dir.path().join("nan.csv");
        assert!(matches!(
            write_csv_table(&r, &nan, &ExportOptions::default(), false),
            Err(EvalError::Core(Error::NonFinite { .. }))
        ));
        assert!(!r.exists());
    }
}
