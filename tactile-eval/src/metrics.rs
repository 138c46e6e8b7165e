//! Classification and regression metrics: accuracy, the confusion matrix (counts and row
//! percentages, as in paper 1's Tables 2–6), per-class TPR / FPR (paper 1 eqs. 10–11,
//! with the standard FPR = FP / (FP + TN) instead of the paper's typo FP / (FP + FN)),
//! ROC curves and their area exactly as scikit-learn computes them, one-vs-rest per-class
//! AUC, and MAE / RMSE.
//!
//! Paper: "Object recognition using tactile sensing in a robotic gripper", sections 4.3–4.4.
//!
//! ```
//! use tactile_eval::metrics::{ConfusionMatrix, roc_auc};
//!
//! let names = vec!["a".to_string(), "b".to_string()];
//! let cm = ConfusionMatrix::new(&[0, 0, 1, 1], &[0, 1, 1, 1], &names).unwrap();
//! assert_eq!(cm.counts, vec![vec![1, 1], vec![0, 2]]);
//! assert_eq!(cm.row_percent()[0], vec![50.0, 50.0]);
//! assert_eq!(cm.tpr(), vec![0.5, 1.0]);
//! assert_eq!(cm.fpr(), vec![0.0, 0.5]);
//! // perfectly ranked scores
//! assert_eq!(roc_auc(&[false, false, true], &[0.1, 0.2, 0.9]).unwrap(), 1.0);
//! ```

use ndarray::ArrayView2;
use serde::{Deserialize, Serialize};

use crate::{EvalError, Result};

fn shape(what: &str, expected: usize, got: usize) -> EvalError {
    EvalError::Core(tactile_core::Error::shape(what, expected, got))
}

fn empty(what: &str) -> EvalError {
    EvalError::Core(tactile_core::Error::Empty { what: what.into() })
}

/// Fraction of `y_pred` equal to `y_true`.
///
/// ```
/// # use tactile_eval::metrics::accuracy;
/// assert_eq!(accuracy(&[0, 1, 2, 2], &[0, 1, 1, 2]).unwrap(), 0.75);
/// assert!(accuracy(&[], &[]).is_err());
/// ```
///
/// # Errors
/// [`tactile_core::Error::Empty`] for no samples, [`tactile_core::Error::ShapeMismatch`]
/// when the lengths differ (both wrapped in [`EvalError::Core`]).
pub fn accuracy(y_true: &[usize], y_pred: &[usize]) -> Result<f64> {
    if y_true.len() != y_pred.len() {
        return Err(shape("predictions vs labels", y_true.len(), y_pred.len()));
    }
    if y_true.is_empty() {
        return Err(empty("labels for accuracy"));
    }
    let hits = y_true.iter().zip(y_pred).filter(|(a, b)| a == b).count();
    Ok(hits as f64 / y_true.len() as f64)
}

/// The four counts of one class against the rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct BinaryCounts {
    /// Samples of the class predicted as the class.
    pub tp: usize,
    /// Samples of other classes predicted as the class.
    pub fp: usize,
    /// Samples of the class predicted as another class.
    pub fn_: usize,
    /// Samples of other classes predicted as another class.
    pub tn: usize,
}

/// A confusion matrix: `counts[t][p]` samples of true class `t` predicted as `p` (rows =
/// true, columns = predicted, both in `class_names` order), as scikit-learn's
/// `confusion_matrix(y_true, y_pred, labels=range(n_classes))`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ConfusionMatrix {
    /// One name per class.
    pub class_names: Vec<String>,
    /// `n_classes × n_classes` counts.
    pub counts: Vec<Vec<usize>>,
}

impl ConfusionMatrix {
    /// Count true/predicted pairs. Complexity O(n + c²).
    ///
    /// # Errors
    /// [`tactile_core::Error::ShapeMismatch`] when the lengths differ,
    /// [`tactile_core::Error::LabelOutOfRange`] when a label has no class name (in
    /// [`EvalError::Core`]). Empty inputs give an all-zero matrix.
    pub fn new(y_true: &[usize], y_pred: &[usize], class_names: &[String]) -> Result<Self> {
        if y_true.len() != y_pred.len() {
            return Err(shape("predictions vs labels", y_true.len(), y_pred.len()));
        }
        let c = class_names.len();
        tactile_core::check_labels(y_true, c)?;
        tactile_core::check_labels(y_pred, c)?;
        let mut counts = vec![vec![0usize; c]; c];
        for (&t, &p) in y_true.iter().zip(y_pred) {
            counts[t][p] += 1;
        }
        Ok(Self {
            class_names: class_names.to_vec(),
            counts,
        })
    }

    /// Number of classes.
    pub fn n_classes(&self) -> usize {
        self.counts.len()
    }

    /// Total number of samples.
    pub fn total(&self) -> usize {
        self.counts.iter().flatten().sum()
    }

    /// Fraction on the diagonal (0 for an empty matrix).
    pub fn accuracy(&self) -> f64 {
        let total = self.total();
        if total == 0 {
            return 0.0;
        }
        let diag: usize = (0..self.n_classes()).map(|i| self.counts[i][i]).sum();
        diag as f64 / total as f64
    }

    /// Each row as percentages of its true class (the layout of paper 1's Tables 2–6);
    /// a class with no samples gives a row of zeros.
    pub fn row_percent(&self) -> Vec<Vec<f64>> {
        self.counts
            .iter()
            .map(|row| {
                let s: usize = row.iter().sum();
                row.iter()
                    .map(|&v| {
                        if s == 0 {
                            0.0
                        } else {
                            100.0 * v as f64 / s as f64
                        }
                    })
                    .collect()
            })
            .collect()
    }

    /// TP / FP / FN / TN of class `class` against the rest.
    ///
    /// # Panics
    /// When `class >= self.n_classes()`.
    pub fn binary_counts(&self, class: usize) -> BinaryCounts {
        let c = self.n_classes();
        let tp = self.counts[class][class];
        let fn_ = self.counts[class].iter().sum::<usize>() - tp;
        let fp = (0..c).map(|t| self.counts[t][class]).sum::<usize>() - tp;
        let tn = self.total() - tp - fn_ - fp;
        BinaryCounts { tp, fp, fn_, tn }
    }

    /// Per-class true positive rate (recall) TP / (TP + FN); 0 for a class with no
    /// samples (scikit-learn's `zero_division=0` convention, as in the peer script).
    pub fn tpr(&self) -> Vec<f64> {
        (0..self.n_classes())
            .map(|c| {
                let b = self.binary_counts(c);
                ratio(b.tp, b.tp + b.fn_)
            })
            .collect()
    }

    /// Per-class false positive rate FP / (FP + TN); 0 when no sample belongs to another
    /// class. (Paper 1's eq. 11 prints FP / (FP + FN), a typo.)
    pub fn fpr(&self) -> Vec<f64> {
        (0..self.n_classes())
            .map(|c| {
                let b = self.binary_counts(c);
                ratio(b.fp, b.fp + b.tn)
            })
            .collect()
    }
}

fn ratio(a: usize, b: usize) -> f64 {
    if b == 0 { 0.0 } else { a as f64 / b as f64 }
}

/// A receiver operating characteristic curve: points `(fpr[i], tpr[i])` for the rule
/// "positive when `score >= thresholds[i]`"; `thresholds[0]` is `+inf` (the empty rule,
/// point (0, 0)) and thresholds decrease. Serialized `inf` becomes JSON `null`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RocCurve {
    /// False positive rates, non-decreasing from 0 to 1.
    pub fpr: Vec<f64>,
    /// True positive rates, non-decreasing from 0 to 1.
    pub tpr: Vec<f64>,
    /// Decreasing score thresholds.
    pub thresholds: Vec<f64>,
}

impl RocCurve {
    /// Area under the curve by the trapezoid rule.
    pub fn auc(&self) -> f64 {
        trapezoid(&self.fpr, &self.tpr)
    }
}

/// Area under `y(x)` by the trapezoid rule, for `x` sorted either way (scikit-learn's
/// `auc`; a decreasing `x` gives the same positive area). Fewer than two points give 0.
pub fn trapezoid(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len().min(y.len());
    let mut area = 0.0;
    for i in 1..n {
        area += (x[i] - x[i - 1]) * (y[i] + y[i - 1]) / 2.0;
    }
    if n >= 2 && x[n - 1] < x[0] {
        -area
    } else {
        area
    }
}

/// The ROC curve of binary labels and scores, exactly as scikit-learn 1.9's
/// `roc_curve(y_true, y_score, drop_intermediate=True)`: samples sorted by decreasing
/// score, one point per distinct score (tied scores move together, so ties give a
/// diagonal segment), collinear intermediate points dropped, and a first point (0, 0) at
/// threshold `+inf`.
///
/// Complexity O(n log n).
///
/// ```
/// # use tactile_eval::metrics::roc_curve;
/// let roc = roc_curve(&[true, false, true, false], &[0.9, 0.8, 0.8, 0.1]).unwrap();
/// assert_eq!(roc.tpr, vec![0.0, 0.5, 1.0, 1.0]);
/// assert_eq!(roc.fpr, vec![0.0, 0.0, 0.5, 1.0]);
/// assert_eq!(roc.thresholds[1..], [0.9, 0.8, 0.1]);
/// ```
///
/// # Errors
/// [`EvalError::Core`] for empty or mismatched inputs or a non-finite score;
/// [`EvalError::Metric`] when `y_true` holds only positives or only negatives (the curve
/// is undefined; scikit-learn returns NaN with a warning there).
pub fn roc_curve(y_true: &[bool], scores: &[f64]) -> Result<RocCurve> {
    if y_true.len() != scores.len() {
        return Err(shape("scores vs labels", y_true.len(), scores.len()));
    }
    if y_true.is_empty() {
        return Err(empty("labels for the ROC curve"));
    }
    if let Some((i, &v)) = scores.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(EvalError::Core(tactile_core::Error::NonFinite {
            what: "scores".into(),
            row: i,
            col: 0,
            value: v,
        }));
    }
    let n_pos = y_true.iter().filter(|&&b| b).count();
    if n_pos == 0 || n_pos == y_true.len() {
        return Err(EvalError::Metric {
            metric: "ROC curve".into(),
            reason: format!(
                "all {} labels are {}; it needs both positive and negative samples",
                y_true.len(),
                if n_pos == 0 { "negative" } else { "positive" }
            ),
        });
    }
    let mut order: Vec<usize> = (0..scores.len()).collect();
    order.sort_by(|&a, &b| scores[b].total_cmp(&scores[a]));
    // cumulative counts at the last index of every distinct score
    let mut tps = Vec::new();
    let mut fps = Vec::new();
    let mut thr = Vec::new();
    let mut tp = 0usize;
    for (pos, &i) in order.iter().enumerate() {
        if y_true[i] {
            tp += 1;
        }
        let last = pos + 1 == order.len() || scores[order[pos + 1]] != scores[i];
        if last {
            tps.push(tp as f64);
            fps.push((pos + 1 - tp) as f64);
            thr.push(scores[i]);
        }
    }
    // drop_intermediate: keep points where the second difference of fps or tps is nonzero
    if fps.len() > 2 {
        let m = fps.len();
        let keep: Vec<usize> = (0..m)
            .filter(|&j| {
                j == 0 || j == m - 1 || {
                    let d2 = |v: &[f64]| v[j + 1] - 2.0 * v[j] + v[j - 1];
                    d2(&fps) != 0.0 || d2(&tps) != 0.0
                }
            })
            .collect();
        tps = keep.iter().map(|&j| tps[j]).collect();
        fps = keep.iter().map(|&j| fps[j]).collect();
        thr = keep.iter().map(|&j| thr[j]).collect();
    }
    let (p, nn) = (n_pos as f64, (y_true.len() - n_pos) as f64);
    let mut tpr = vec![0.0];
    tpr.extend(tps.iter().map(|t| t / p));
    let mut fpr = vec![0.0];
    fpr.extend(fps.iter().map(|f| f / nn));
    let mut thresholds = vec![f64::INFINITY];
    thresholds.extend(thr);
    Ok(RocCurve {
        fpr,
        tpr,
        thresholds,
    })
}

/// Area under the ROC curve, = scikit-learn's binary `roc_auc_score(y_true, scores)`:
/// the probability that a random positive scores above a random negative, ties counting
/// one half.
///
/// # Errors
/// As [`roc_curve`]: a typed [`EvalError::Metric`] when only one class is present.
pub fn roc_auc(y_true: &[bool], scores: &[f64]) -> Result<f64> {
    Ok(roc_curve(y_true, scores)?.auc())
}

/// One-vs-rest ROC curve of every class from a samples × classes score matrix: class
/// `c`'s curve uses `y == c` as the positives and column `c` as the scores (as the peer
/// script does with pooled out-of-fold scores). `None` for a class that has no samples or
/// that every sample belongs to.
///
/// # Errors
/// [`EvalError::Core`] when `scores` has a row count other than `y.len()`, a label is
/// `>= scores.ncols()`, or a score is not finite.
pub fn one_vs_rest_roc(y: &[usize], scores: ArrayView2<'_, f64>) -> Result<Vec<Option<RocCurve>>> {
    if scores.nrows() != y.len() {
        return Err(shape("score rows vs labels", y.len(), scores.nrows()));
    }
    tactile_core::check_labels(y, scores.ncols())?;
    (0..scores.ncols())
        .map(|c| {
            let pos: Vec<bool> = y.iter().map(|&l| l == c).collect();
            let col: Vec<f64> = scores.column(c).to_vec();
            match roc_curve(&pos, &col) {
                Ok(r) => Ok(Some(r)),
                Err(EvalError::Metric { .. }) => Ok(None),
                Err(e) => Err(e),
            }
        })
        .collect()
}

/// One-vs-rest AUC per class (see [`one_vs_rest_roc`]); `None` where undefined.
///
/// ```
/// # use ndarray::array;
/// # use tactile_eval::metrics::one_vs_rest_auc;
/// let s = array![[0.8, 0.2, 0.0], [0.3, 0.7, 0.0], [0.6, 0.4, 0.0]];
/// let auc = one_vs_rest_auc(&[0, 1, 0], s.view()).unwrap();
/// assert_eq!(auc, vec![Some(1.0), Some(1.0), None]); // class 2 has no samples
/// ```
///
/// # Errors
/// As [`one_vs_rest_roc`].
pub fn one_vs_rest_auc(y: &[usize], scores: ArrayView2<'_, f64>) -> Result<Vec<Option<f64>>> {
    Ok(one_vs_rest_roc(y, scores)?
        .into_iter()
        .map(|r| r.map(|r| r.auc()))
        .collect())
}

fn check_regression(y_true: &[f64], y_pred: &[f64]) -> Result<()> {
    if y_true.len() != y_pred.len() {
        return Err(shape("predictions vs targets", y_true.len(), y_pred.len()));
    }
    if y_true.is_empty() {
        return Err(empty("regression targets"));
    }
    for (what, v) in [("targets", y_true), ("predictions", y_pred)] {
        if let Some((i, &x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(EvalError::Core(tactile_core::Error::NonFinite {
                what: what.into(),
                row: i,
                col: 0,
                value: x,
            }));
        }
    }
    Ok(())
}

/// Mean absolute error, = scikit-learn's `mean_absolute_error`.
///
/// ```
/// # use tactile_eval::metrics::mae;
/// assert_eq!(mae(&[1.0, 2.0], &[2.0, 4.0]).unwrap(), 1.5);
/// ```
///
/// # Errors
/// [`EvalError::Core`] for empty or mismatched inputs or a non-finite value.
pub fn mae(y_true: &[f64], y_pred: &[f64]) -> Result<f64> {
    check_regression(y_true, y_pred)?;
    Ok(y_true
        .iter()
        .zip(y_pred)
        .map(|(a, b)| (a - b).abs())
        .sum::<f64>()
        / y_true.len() as f64)
}

/// Root mean squared error, = `sqrt(mean_squared_error)` of scikit-learn.
///
/// # Errors
/// As [`mae`].
pub fn rmse(y_true: &[f64], y_pred: &[f64]) -> Result<f64> {
    check_regression(y_true, y_pred)?;
    let mse = y_true
        .iter()
        .zip(y_pred)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        / y_true.len() as f64;
    Ok(mse.sqrt())
}

/// Mean and population standard deviation (NumPy's `np.mean`, `np.std` with `ddof = 0`,
/// as the peer script reports fold accuracies); `(NaN, NaN)` for an empty slice.
pub fn mean_std(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len() as f64;
    (m, var.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use ndarray::array;

    fn names(n: usize) -> Vec<String> {
        (0..n).map(|i| format!("c{i}")).collect()
    }

    #[test]
    fn empty_and_mismatched_inputs_are_errors() {
        assert!(accuracy(&[], &[]).is_err());
        assert!(accuracy(&[1], &[1, 2]).is_err());
        assert!(roc_curve(&[], &[]).is_err());
        assert!(roc_curve(&[true], &[0.1, 0.2]).is_err());
        assert!(mae(&[], &[]).is_err());
        assert!(rmse(&[1.0], &[]).is_err());
        assert!(ConfusionMatrix::new(&[0], &[], &names(2)).is_err());
        let e = one_vs_rest_auc(&[0, 1], array![[1.0, 0.0]].view()).unwrap_err();
        assert!(e.to_string().contains("shape mismatch"), "{e}");
    }

    #[test]
    fn empty_confusion_matrix_is_zero() {
        let cm = ConfusionMatrix::new(&[], &[], &names(2)).unwrap();
        assert_eq!(cm.total(), 0);
        assert_eq!(cm.accuracy(), 0.0);
        assert_eq!(cm.tpr(), vec![0.0, 0.0]);
        assert_eq!(cm.row_percent(), vec![vec![0.0, 0.0]; 2]);
    }

    #[test]
    fn one_sample_and_out_of_range_labels() {
        let cm = ConfusionMatrix::new(&[1], &[1], &names(2)).unwrap();
        assert_eq!(cm.tpr(), vec![0.0, 1.0]);
        assert_eq!(cm.fpr(), vec![0.0, 0.0]);
        assert!(ConfusionMatrix::new(&[2], &[0], &names(2)).is_err());
        assert!(ConfusionMatrix::new(&[0], &[5], &names(2)).is_err());
        assert_eq!(accuracy(&[3], &[3]).unwrap(), 1.0);
    }

    #[test]
    fn one_class_roc_is_a_typed_error() {
        let e = roc_curve(&[true, true], &[0.1, 0.2]).unwrap_err();
        assert!(matches!(e, EvalError::Metric { .. }));
        assert!(e.to_string().contains("all 2 labels are positive"), "{e}");
        assert!(matches!(
            roc_auc(&[false], &[0.3]),
            Err(EvalError::Metric { .. })
        ));
    }

    #[test]
    fn nan_scores_and_targets_are_errors() {
        let e = roc_curve(&[true, false], &[f64::NAN, 0.1]).unwrap_err();
        assert!(e.to_string().contains("non-finite"), "{e}");
        assert!(roc_curve(&[true, false], &[f64::INFINITY, 0.1]).is_err());
        assert!(mae(&[1.0], &[f64::NAN]).is_err());
    }

    #[test]
    fn constant_scores_give_the_diagonal() {
        // sklearn: roc_curve([0,1,0,1], [1,1,1,1]) -> fpr [0, 1], tpr [0, 1], thr [inf, 1]
        let r = roc_curve(&[false, true, false, true], &[1.0; 4]).unwrap();
        assert_eq!(r.fpr, vec![0.0, 1.0]);
        assert_eq!(r.tpr, vec![0.0, 1.0]);
        assert_eq!(r.thresholds, vec![f64::INFINITY, 1.0]);
        assert_eq!(r.auc(), 0.5);
    }

    #[test]
    fn trapezoid_handles_direction_and_short_input() {
        assert_eq!(trapezoid(&[0.0], &[1.0]), 0.0);
        assert_eq!(trapezoid(&[0.0, 1.0], &[1.0, 1.0]), 1.0);
        assert_eq!(trapezoid(&[1.0, 0.0], &[1.0, 1.0]), 1.0);
    }

    #[test]
    fn mean_std_is_population() {
        let (m, s) = mean_std(&[1.0, 3.0]);
        assert_eq!((m, s), (2.0, 1.0));
        assert!(mean_std(&[]).0.is_nan());
        assert_eq!(mean_std(&[0.5]), (0.5, 0.0));
    }

    // Golden numbers from scikit-learn 1.9.1 / numpy 2.4 (`from sklearn.metrics import
    // roc_curve, roc_auc_score, confusion_matrix, mean_absolute_error, mean_squared_error`):
    //   y = [1,0,1,1,0,0,1,0,1,0,0,1]; s = [.9,.8,.8,.7,.5,.5,.5,.3,.2,.2,.1,.9]
    //   roc_curve(y, s); roc_auc_score(y, s)
    #[test]
    fn roc_with_ties_matches_sklearn() {
        let y: Vec<bool> = [1, 0, 1, 1, 0, 0, 1, 0, 1, 0, 0, 1]
            .iter()
            .map(|&v| v == 1)
            .collect();
        let s = [0.9, 0.8, 0.8, 0.7, 0.5, 0.5, 0.5, 0.3, 0.2, 0.2, 0.1, 0.9];
        let r = roc_curve(&y, &s).unwrap();
        let fpr = [
            0.0,
            0.0,
            0.16666666666666666,
            0.16666666666666666,
            0.5,
            0.6666666666666666,
            0.8333333333333334,
            1.0,
        ];
        let tpr = [
            0.0,
            0.3333333333333333,
            0.5,
            0.6666666666666666,
            0.8333333333333334,
            0.8333333333333334,
            1.0,
            1.0,
        ];
        let thr = [f64::INFINITY, 0.9, 0.8, 0.7, 0.5, 0.3, 0.2, 0.1];
        assert_eq!(r.fpr.len(), fpr.len());
        for i in 0..fpr.len() {
            assert_relative_eq!(r.fpr[i], fpr[i], epsilon = 1e-12);
            assert_relative_eq!(r.tpr[i], tpr[i], epsilon = 1e-12);
        }
        assert_eq!(r.thresholds, thr);
        assert_relative_eq!(r.auc(), 0.7777777777777778, epsilon = 1e-12);
    }

    //   y = [1,1,1,0,0,1,0,0,1,1]; s = [.95,.9,.8,.7,.6,.5,.4,.3,.3,.1]
    //   roc_curve(y, s)  (drop_intermediate drops 0.9 and 0.7)
    //   -> fpr [0, 0, 0, .5, .5, .75, 1, 1], tpr [0, 1/6, 1/2, 1/2, 2/3, 2/3, 5/6, 1]
    //      thresholds [inf, .95, .8, .6, .5, .4, .3, .1]; auc 0.6041666666666666
    #[test]
    fn roc_drops_collinear_points_like_sklearn() {
        let y: Vec<bool> = [1, 1, 1, 0, 0, 1, 0, 0, 1, 1]
            .iter()
            .map(|&v| v == 1)
            .collect();
        let s = [0.95, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.3, 0.1];
        let r = roc_curve(&y, &s).unwrap();
        assert_eq!(
            r.thresholds,
            [f64::INFINITY, 0.95, 0.8, 0.6, 0.5, 0.4, 0.3, 0.1]
        );
        let fpr = [0.0, 0.0, 0.0, 0.5, 0.5, 0.75, 1.0, 1.0];
        let tpr = [
            0.0,
            1.0 / 6.0,
            0.5,
            0.5,
            2.0 / 3.0,
            2.0 / 3.0,
            5.0 / 6.0,
            1.0,
        ];
        for i in 0..fpr.len() {
            assert_relative_eq!(r.fpr[i], fpr[i], epsilon = 1e-12);
            assert_relative_eq!(r.tpr[i], tpr[i], epsilon = 1e-12);
        }
        assert_relative_eq!(
            roc_auc(&y, &s).unwrap(),
            0.6041666666666666,
            epsilon = 1e-12
        );
    }

    //   yt = [0,0,1,1,2,2,2,3,3,0]; yp = [0,1,1,1,2,0,2,3,2,0]
    //   confusion_matrix(yt, yp, labels=[0,1,2,3]) -> [[2,1,0,0],[0,2,0,0],[1,0,2,0],[0,0,1,1]]
    //   tpr (peer's per_class_rates) [2/3, 1, 2/3, 0.5]; fpr [1/7, 1/8, 1/7, 0]; acc 0.7
    //   ovr auc with S below: [0.9523809523809524, 1.0, 0.9523809523809524, 1.0]
    #[test]
    fn multiclass_confusion_rates_and_ovr_auc_match_sklearn() {
        let yt = [0, 0, 1, 1, 2, 2, 2, 3, 3, 0];
        let yp = [0, 1, 1, 1, 2, 0, 2, 3, 2, 0];
        let cm = ConfusionMatrix::new(&yt, &yp, &names(4)).unwrap();
        assert_eq!(
            cm.counts,
            vec![
                vec![2, 1, 0, 0],
                vec![0, 2, 0, 0],
                vec![1, 0, 2, 0],
                vec![0, 0, 1, 1]
            ]
        );
        let tpr = [2.0 / 3.0, 1.0, 2.0 / 3.0, 0.5];
        let fpr = [0.14285714285714285, 0.125, 0.14285714285714285, 0.0];
        for c in 0..4 {
            assert_relative_eq!(cm.tpr()[c], tpr[c], epsilon = 1e-12);
            assert_relative_eq!(cm.fpr()[c], fpr[c], epsilon = 1e-12);
        }
        assert_relative_eq!(cm.accuracy(), 0.7, epsilon = 1e-12);
        assert_relative_eq!(accuracy(&yt, &yp).unwrap(), 0.7, epsilon = 1e-12);
        assert_relative_eq!(cm.row_percent()[0][1], 100.0 / 3.0, epsilon = 1e-12);
        assert_eq!(
            cm.binary_counts(0),
            BinaryCounts {
                tp: 2,
                fp: 1,
                fn_: 1,
                tn: 6
            }
        );
        let s = array![
            [0.7, 0.2, 0.1, 0.0],
            [0.3, 0.4, 0.2, 0.1],
            [0.1, 0.8, 0.1, 0.0],
            [0.2, 0.5, 0.2, 0.1],
            [0.1, 0.1, 0.6, 0.2],
            [0.5, 0.1, 0.3, 0.1],
            [0.2, 0.2, 0.5, 0.1],
            [0.0, 0.1, 0.2, 0.7],
            [0.1, 0.1, 0.45, 0.35],
            [0.6, 0.2, 0.1, 0.1]
        ];
        let auc = one_vs_rest_auc(&yt, s.view()).unwrap();
        let want = [0.9523809523809524, 1.0, 0.9523809523809524, 1.0];
        for c in 0..4 {
            assert_relative_eq!(auc[c].unwrap(), want[c], epsilon = 1e-12);
        }
    }

    //   a = [3, -0.5, 2, 7]; b = [2.5, 0, 2, 8]
    //   mean_absolute_error(a, b) -> 0.5; sqrt(mean_squared_error(a, b)) -> 0.6123724356957945
    #[test]
    fn regression_errors_match_sklearn() {
        let a = [3.0, -0.5, 2.0, 7.0];
        let b = [2.5, 0.0, 2.0, 8.0];
        assert_relative_eq!(mae(&a, &b).unwrap(), 0.5, epsilon = 1e-12);
        assert_relative_eq!(rmse(&a, &b).unwrap(), 0.6123724356957945, epsilon = 1e-12);
        assert_eq!(mae(&[4.0], &[4.0]).unwrap(), 0.0);
    }
}
