//! The three dataset shapes (tabular, sequences, images), their labels and groups, and the
//! input checks every fitting algorithm shares.

use ndarray::{Array2, Array3, ArrayView2, Axis};
use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// Per-sample annotations shared by every dataset shape.
///
/// `groups[i]` names the physical object (or trial) sample `i` came from. Leakage-free
/// cross-validation never puts one group on both sides of a split. When a source has no
/// group column, every sample is its own group ([`Labels::new`] does that).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Labels {
    /// Class names; a label `c` means `class_names[c]`.
    pub class_names: Vec<String>,
    /// One class index per sample.
    pub y: Vec<usize>,
    /// One group name per sample.
    pub groups: Vec<String>,
    /// Optional continuous target per sample (regression, e.g. a foam's elasticity).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub targets: Option<Vec<f64>>,
}

impl Labels {
    /// Labels where every sample is its own group.
    ///
    /// ```
    /// # use tactile_core::Labels;
    /// let l = Labels::new(vec!["a".into(), "b".into()], vec![0, 1, 1]).unwrap();
    /// assert_eq!(l.groups, ["0", "1", "2"]);
    /// assert!(Labels::new(vec!["a".into()], vec![0, 1]).is_err()); // label 1 has no name
    /// ```
    ///
    /// # Errors
    /// [`Error::LabelOutOfRange`] when a label has no class name.
    pub fn new(class_names: Vec<String>, y: Vec<usize>) -> Result<Self> {
        let groups = (0..y.len()).map(|i| i.to_string()).collect();
        Self::with_groups(class_names, y, groups)
    }

    /// Labels with explicit groups.
    ///
    /// # Errors
    /// [`Error::LabelOutOfRange`], or [`Error::ShapeMismatch`] when `groups` and `y` differ
    /// in length.
    pub fn with_groups(
        class_names: Vec<String>,
        y: Vec<usize>,
        groups: Vec<String>,
    ) -> Result<Self> {
        let l = Self {
            class_names,
            y,
            groups,
            targets: None,
        };
        l.validate()?;
        Ok(l)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// Number of classes (named, whether or not every one occurs).
    pub fn n_classes(&self) -> usize {
        self.class_names.len()
    }

    /// Check lengths and label ranges.
    ///
    /// # Errors
    /// [`Error::LabelOutOfRange`], [`Error::ShapeMismatch`].
    pub fn validate(&self) -> Result<()> {
        if self.groups.len() != self.y.len() {
            return Err(Error::shape(
                "groups vs labels",
                self.y.len(),
                self.groups.len(),
            ));
        }
        if let Some(t) = self.targets.as_ref().filter(|t| t.len() != self.y.len()) {
            return Err(Error::shape("targets vs labels", self.y.len(), t.len()));
        }
        check_labels(&self.y, self.class_names.len())
    }

    /// The labels of the samples at `indices`, in that order (class names kept whole).
    ///
    /// # Panics
    /// When an index is out of bounds (a bug in the caller's split).
    pub fn select(&self, indices: &[usize]) -> Self {
        Self {
            class_names: self.class_names.clone(),
            y: indices.iter().map(|&i| self.y[i]).collect(),
            groups: indices.iter().map(|&i| self.groups[i].clone()).collect(),
            targets: self
                .targets
                .as_ref()
                .map(|t| indices.iter().map(|&i| t[i]).collect()),
        }
    }

    /// Samples per class, indexed by class.
    pub fn class_counts(&self) -> Vec<usize> {
        let mut c = vec![0; self.class_names.len()];
        for &y in &self.y {
            if y < c.len() {
                c[y] += 1;
            }
        }
        c
    }
}

/// Samples × features, with names for the features.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TabularDataset {
    /// One row per sample, one column per feature.
    pub x: Array2<f64>,
    /// One name per column.
    pub feature_names: Vec<String>,
    /// Labels, groups and optional targets.
    pub labels: Labels,
}

impl TabularDataset {
    /// Build and validate.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] when rows, names and labels disagree; [`Error::NonFinite`].
    pub fn new(x: Array2<f64>, feature_names: Vec<String>, labels: Labels) -> Result<Self> {
        let d = Self {
            x,
            feature_names,
            labels,
        };
        d.validate()?;
        Ok(d)
    }

    /// Number of samples.
    pub fn n_samples(&self) -> usize {
        self.x.nrows()
    }

    /// Number of features.
    pub fn n_features(&self) -> usize {
        self.x.ncols()
    }

    /// Check shapes, label ranges and finiteness.
    ///
    /// # Errors
    /// As [`TabularDataset::new`].
    pub fn validate(&self) -> Result<()> {
        if self.feature_names.len() != self.x.ncols() {
            return Err(Error::shape(
                "feature names vs columns",
                self.x.ncols(),
                self.feature_names.len(),
            ));
        }
        if self.labels.len() != self.x.nrows() {
            return Err(Error::shape(
                "labels vs rows",
                self.x.nrows(),
                self.labels.len(),
            ));
        }
        self.labels.validate()?;
        check_finite("features", self.x.view())
    }

    /// The rows at `indices`, in that order.
    ///
    /// # Panics
    /// When an index is out of bounds.
    pub fn select(&self, indices: &[usize]) -> Self {
        Self {
            x: self.x.select(Axis(0), indices),
            feature_names: self.feature_names.clone(),
            labels: self.labels.select(indices),
        }
    }
}

/// Variable-length multichannel time series: sample `i` is `T_i × C` (time × channels).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SequenceDataset {
    /// One `T_i × C` array per sample; every sample has the same `C`.
    pub sequences: Vec<Array2<f64>>,
    /// One name per channel.
    pub channel_names: Vec<String>,
    /// Labels, groups and optional targets.
    pub labels: Labels,
}

impl SequenceDataset {
    /// Build and validate.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] on a channel count or label count that differs;
    /// [`Error::Empty`] for a zero-length sequence; [`Error::NonFinite`].
    pub fn new(
        sequences: Vec<Array2<f64>>,
        channel_names: Vec<String>,
        labels: Labels,
    ) -> Result<Self> {
        let d = Self {
            sequences,
            channel_names,
            labels,
        };
        d.validate()?;
        Ok(d)
    }

    /// Number of samples.
    pub fn n_samples(&self) -> usize {
        self.sequences.len()
    }

    /// Check shapes, labels and finiteness.
    ///
    /// # Errors
    /// As [`SequenceDataset::new`].
    pub fn validate(&self) -> Result<()> {
        if self.labels.len() != self.sequences.len() {
            return Err(Error::shape(
                "labels vs sequences",
                self.sequences.len(),
                self.labels.len(),
            ));
        }
        self.labels.validate()?;
        for (i, s) in self.sequences.iter().enumerate() {
            if s.ncols() != self.channel_names.len() {
                return Err(Error::shape(
                    format!("channels of sequence {i}"),
                    self.channel_names.len(),
                    s.ncols(),
                ));
            }
            if s.nrows() == 0 {
                return Err(Error::Empty {
                    what: format!("sequence {i}"),
                });
            }
            check_finite(&format!("sequence {i}"), s.view())?;
        }
        Ok(())
    }

    /// The samples at `indices`, in that order.
    ///
    /// # Panics
    /// When an index is out of bounds.
    pub fn select(&self, indices: &[usize]) -> Self {
        Self {
            sequences: indices.iter().map(|&i| self.sequences[i].clone()).collect(),
            channel_names: self.channel_names.clone(),
            labels: self.labels.select(indices),
        }
    }
}

/// Single-frame tactile images: `N × rows × cols`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ImageDataset {
    /// `images[[i, r, c]]` is taxel (r, c) of sample i.
    pub images: Array3<f64>,
    /// Labels, groups and optional targets.
    pub labels: Labels,
}

impl ImageDataset {
    /// Build and validate.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`], [`Error::NonFinite`].
    pub fn new(images: Array3<f64>, labels: Labels) -> Result<Self> {
        let d = Self { images, labels };
        d.validate()?;
        Ok(d)
    }

    /// Number of samples.
    pub fn n_samples(&self) -> usize {
        self.images.len_of(Axis(0))
    }

    /// Check shapes, labels and finiteness.
    ///
    /// # Errors
    /// As [`ImageDataset::new`].
    pub fn validate(&self) -> Result<()> {
        if self.labels.len() != self.n_samples() {
            return Err(Error::shape(
                "labels vs images",
                self.n_samples(),
                self.labels.len(),
            ));
        }
        self.labels.validate()?;
        if let Some((idx, &v)) = self.images.indexed_iter().find(|(_, v)| !v.is_finite()) {
            return Err(Error::NonFinite {
                what: "images".into(),
                row: idx.0,
                col: idx.1 * self.images.len_of(Axis(2)) + idx.2,
                value: v,
            });
        }
        Ok(())
    }

    /// Flatten every image row-major into a tabular dataset (`r{row}c{col}` features).
    pub fn flatten(&self) -> TabularDataset {
        let (n, h, w) = self.images.dim();
        let x = self
            .images
            .to_shape((n, h * w))
            .map(|v| v.to_owned())
            .unwrap_or_else(|_| {
                self.images
                    .as_standard_layout()
                    .to_shape((n, h * w))
                    .unwrap()
                    .to_owned()
            });
        let feature_names = (0..h)
            .flat_map(|r| (0..w).map(move |c| format!("r{r}c{c}")))
            .collect();
        TabularDataset {
            x,
            feature_names,
            labels: self.labels.clone(),
        }
    }

    /// The samples at `indices`, in that order.
    ///
    /// # Panics
    /// When an index is out of bounds.
    pub fn select(&self, indices: &[usize]) -> Self {
        Self {
            images: self.images.select(Axis(0), indices),
            labels: self.labels.select(indices),
        }
    }
}

/// Return the first non-finite value of a matrix as an error.
///
/// # Errors
/// [`Error::NonFinite`] with its row and column.
pub fn check_finite(what: &str, x: ArrayView2<'_, f64>) -> Result<()> {
    let fast = match x.as_slice_memory_order() {
        Some(s) => all_finite(s),
        None => x.iter().all(|v| v.is_finite()),
    };
    if fast {
        return Ok(());
    }
    // the slow walk only to name the first offending cell (row-major order)
    for ((row, col), &value) in x.indexed_iter() {
        if !value.is_finite() {
            return Err(Error::NonFinite {
                what: what.to_string(),
                row,
                col,
                value,
            });
        }
    }
    Ok(())
}

/// True when no value is NaN or infinite: `v − v` is 0 for a finite `v` and NaN
/// otherwise, summed in eight independent lanes so the scan vectorizes (the checks run on
/// every fit and predict, on matrices of millions of values).
#[allow(clippy::eq_op)] // `v - v` is the test itself, not a mistake
fn all_finite(s: &[f64]) -> bool {
    let mut acc = [0.0f64; 8];
    let mut chunks = s.chunks_exact(8);
    for c in &mut chunks {
        for (a, v) in acc.iter_mut().zip(c) {
            *a += v - v;
        }
    }
    let rest: f64 = chunks.remainder().iter().map(|v| v - v).sum();
    acc.iter().sum::<f64>() + rest == 0.0
}

/// Check every label is below `n_classes`.
///
/// # Errors
/// [`Error::LabelOutOfRange`].
pub fn check_labels(y: &[usize], n_classes: usize) -> Result<()> {
    match y.iter().enumerate().find(|(_, l)| **l >= n_classes) {
        Some((index, &label)) => Err(Error::LabelOutOfRange {
            index,
            label,
            n_classes,
        }),
        None => Ok(()),
    }
}

/// The checks every supervised `fit` runs first: non-empty, rows match labels, at least
/// one feature, all finite, at least two distinct classes. Returns the sorted distinct
/// classes.
///
/// ```
/// # use ndarray::array;
/// # use tactile_core::{check_fit_input, Error};
/// let x = array![[1.0, 2.0], [3.0, 4.0]];
/// assert_eq!(check_fit_input(x.view(), &[1, 0]).unwrap(), vec![0, 1]);
/// assert!(matches!(check_fit_input(x.view(), &[1, 1]), Err(Error::OneClass { .. })));
/// assert!(matches!(check_fit_input(x.view(), &[1]), Err(Error::ShapeMismatch { .. })));
/// ```
///
/// # Errors
/// [`Error::Empty`], [`Error::ShapeMismatch`], [`Error::NonFinite`], [`Error::OneClass`].
pub fn check_fit_input(x: ArrayView2<'_, f64>, y: &[usize]) -> Result<Vec<usize>> {
    if x.nrows() == 0 {
        return Err(Error::Empty {
            what: "training matrix".into(),
        });
    }
    if x.nrows() != y.len() {
        return Err(Error::shape("training labels vs rows", x.nrows(), y.len()));
    }
    if x.ncols() == 0 {
        return Err(Error::shape("training features", "at least 1", 0));
    }
    check_finite("training matrix", x)?;
    let mut classes = y.to_vec();
    classes.sort_unstable();
    classes.dedup();
    if classes.len() < 2 {
        return Err(Error::OneClass {
            class: classes[0].to_string(),
        });
    }
    Ok(classes)
}

/// The checks every `predict` runs: the feature count the model was fitted with and
/// finiteness. An empty matrix is allowed (and gives an empty prediction).
///
/// # Errors
/// [`Error::ShapeMismatch`], [`Error::NonFinite`].
pub fn check_predict_input(x: ArrayView2<'_, f64>, n_features: usize) -> Result<()> {
    if x.ncols() != n_features {
        return Err(Error::shape(
            "features of the matrix to predict",
            n_features,
            x.ncols(),
        ));
    }
    check_finite("matrix to predict", x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::{Array3, array};

    fn names(n: usize) -> Vec<String> {
        (0..n).map(|i| format!("c{i}")).collect()
    }

    #[test]
    fn check_finite_names_the_first_bad_cell_in_any_layout() {
        let mut x = Array2::from_shape_fn((5, 11), |(r, c)| (r * 11 + c) as f64 * 1e300);
        assert!(check_finite("x", x.view()).is_ok(), "large but finite");
        x[[3, 9]] = f64::INFINITY;
        x[[4, 2]] = f64::NAN;
        let at = |v: ArrayView2<'_, f64>| match check_finite("x", v) {
            Err(Error::NonFinite { row, col, .. }) => Some((row, col)),
            _ => None,
        };
        assert_eq!(at(x.view()), Some((3, 9)));
        // transposed: contiguous in memory, row-major order of the view decides
        assert_eq!(at(x.t()), Some((2, 4)));
        // strided (every other column): the fallback scan
        let odd = x.slice_axis(Axis(1), ndarray::Slice::new(1, None, 2));
        assert_eq!(at(odd), Some((3, 4)));
        let even = x.slice_axis(Axis(1), ndarray::Slice::new(0, None, 2));
        assert_eq!(at(even), Some((4, 1)));
        assert_eq!(at(Array2::<f64>::zeros((0, 3)).view()), None);
        assert!(all_finite(&[0.0; 7]) && !all_finite(&[0.0, 0.0, f64::NEG_INFINITY]));
    }

    #[test]
    fn tabular_checks_shapes_and_nan() {
        let l = Labels::new(names(2), vec![0, 1]).unwrap();
        assert!(TabularDataset::new(array![[1.0], [2.0]], vec!["f".into()], l.clone()).is_ok());
        assert!(matches!(
            TabularDataset::new(array![[1.0], [2.0]], vec![], l.clone()),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(matches!(
            TabularDataset::new(array![[1.0], [f64::NAN]], vec!["f".into()], l.clone()),
            Err(Error::NonFinite { row: 1, col: 0, .. })
        ));
        assert!(matches!(
            TabularDataset::new(array![[1.0]], vec!["f".into()], l),
            Err(Error::ShapeMismatch { .. })
        ));
    }

    #[test]
    fn labels_reject_out_of_range_and_mismatched_groups() {
        assert!(matches!(
            Labels::new(names(1), vec![0, 3]),
            Err(Error::LabelOutOfRange { index: 1, .. })
        ));
        assert!(matches!(
            Labels::with_groups(names(2), vec![0, 1], vec!["g".into()]),
            Err(Error::ShapeMismatch { .. })
        ));
    }

    #[test]
    fn select_keeps_groups_and_classes() {
        let l = Labels::with_groups(
            names(3),
            vec![0, 1, 2],
            vec!["a".into(), "b".into(), "c".into()],
        )
        .unwrap();
        let d = TabularDataset::new(array![[0.0], [1.0], [2.0]], vec!["f".into()], l).unwrap();
        let s = d.select(&[2, 0]);
        assert_eq!(s.x, array![[2.0], [0.0]]);
        assert_eq!(s.labels.groups, ["c", "a"]);
        assert_eq!(s.labels.n_classes(), 3);
    }

    #[test]
    fn sequences_reject_empty_and_wrong_channels() {
        let l = Labels::new(names(2), vec![0, 1]).unwrap();
        let ok = SequenceDataset::new(
            vec![Array2::zeros((3, 2)), Array2::zeros((5, 2))],
            vec!["a".into(), "b".into()],
            l.clone(),
        );
        assert!(ok.is_ok());
        assert!(matches!(
            SequenceDataset::new(
                vec![Array2::zeros((0, 2)), Array2::zeros((5, 2))],
                vec!["a".into(), "b".into()],
                l.clone()
            ),
            Err(Error::Empty { .. })
        ));
        assert!(matches!(
            SequenceDataset::new(
                vec![Array2::zeros((3, 1)), Array2::zeros((5, 2))],
                vec!["a".into(), "b".into()],
                l
            ),
            Err(Error::ShapeMismatch { .. })
        ));
    }

    #[test]
    fn images_flatten_row_major() {
        let mut im = Array3::zeros((1, 2, 3));
        im[[0, 1, 2]] = 7.0;
        let d = ImageDataset::new(im, Labels::new(names(1), vec![0]).unwrap()).unwrap();
        let t = d.flatten();
        assert_eq!(t.x[[0, 5]], 7.0);
        assert_eq!(t.feature_names[5], "r1c2");
    }

    #[test]
    fn fit_input_checks() {
        let x = array![[1.0], [2.0]];
        assert!(matches!(
            check_fit_input(Array2::zeros((0, 1)).view(), &[]),
            Err(Error::Empty { .. })
        ));
        assert!(matches!(
            check_fit_input(Array2::zeros((2, 0)).view(), &[0, 1]),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(matches!(
            check_predict_input(x.view(), 2),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(check_predict_input(Array2::zeros((0, 1)).view(), 1).is_ok());
    }
}
