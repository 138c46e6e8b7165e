//! Learning contracts: [`Classifier`] → [`FittedClassifier`], [`Regressor`] →
//! [`FittedRegressor`], [`TransductiveClassifier`], and the [`ParamGuard`] that turns
//! unchecked settings into validated ones.
//!
//! The life cycle of every learner is the one linfa uses:
//!
//! ```text
//! FooParams (serde, unchecked) --check()--> Foo (validated, impl Classifier)
//!     --fit(x, y)--> Box<dyn FittedClassifier> (serde via typetag, predict / scores)
//! ```
//!
//! A fitted model never holds "not fitted yet" state: it exists only once fitted.

use std::fmt::Debug;

use ndarray::{Array2, ArrayView2, Axis};
use serde::{Deserialize, Serialize};

use crate::{Error, Result};

/// Turn unchecked hyper-parameters into a validated value.
///
/// ```
/// use tactile_core::{Error, ParamGuard, Result};
/// #[derive(serde::Deserialize)]
/// struct KnnParams { k: usize }
/// struct Knn { k: usize }
/// impl ParamGuard for KnnParams {
///     type Checked = Knn;
///     fn check(self) -> Result<Knn> {
///         if self.k == 0 { return Err(Error::param("k", 0, "k must be at least 1")); }
///         Ok(Knn { k: self.k })
///     }
/// }
/// assert!(KnnParams { k: 0 }.check().is_err());
/// assert_eq!(KnnParams { k: 5 }.check().unwrap().k, 5);
/// ```
pub trait ParamGuard {
    /// The validated type.
    type Checked;
    /// Validate.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] naming the first bad setting.
    fn check(self) -> Result<Self::Checked>;
}

/// What the columns of [`Scores::values`] mean.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScoreKind {
    /// Class probabilities: every row is non-negative and sums to one.
    Probability,
    /// Decision values (e.g. one-vs-rest SVM margins): larger means more likely; usable for
    /// ROC curves and argmax, but not probabilities.
    Decision,
}

/// Per-class scores of a batch: `values[[i, k]]` scores sample `i` for class
/// `classes()[k]` of the model that produced them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scores {
    /// Probability or decision value.
    pub kind: ScoreKind,
    /// Samples × classes.
    pub values: Array2<f64>,
}

impl Scores {
    /// Column of the maximum score per row (first one on ties).
    pub fn argmax(&self) -> Vec<usize> {
        self.values
            .axis_iter(Axis(0))
            .map(|row| {
                let mut best = 0;
                for (k, &v) in row.iter().enumerate() {
                    if v > row[best] {
                        best = k;
                    }
                }
                best
            })
            .collect()
    }
}

/// A validated classifier configuration that can be fitted to tabular data.
///
/// Contract:
/// - `fit` runs [`crate::check_fit_input`] semantics: an empty matrix, rows ≠ labels,
///   non-finite values or a single class give an error, never a panic.
/// - `fit` is deterministic: implementations that use randomness take a seed in their
///   parameters, and the same seed gives the same fitted model.
/// - `fit` never modifies its inputs.
///
/// Labels are class indices; the fitted model reports which it saw in
/// [`FittedClassifier::classes`].
pub trait Classifier: Send + Sync + Debug {
    /// Short name, e.g. `"gaussian_nb"`.
    fn name(&self) -> &str;

    /// Fit to `x` (samples × features) and labels `y`.
    ///
    /// # Errors
    /// [`Error::Empty`], [`Error::ShapeMismatch`], [`Error::NonFinite`], [`Error::OneClass`],
    /// or an implementation-specific error (e.g. a solver that did not converge).
    fn fit(&self, x: ArrayView2<'_, f64>, y: &[usize]) -> Result<Box<dyn FittedClassifier>>;
}

/// A fitted classifier. Serializable (`Box<dyn FittedClassifier>` round-trips through serde
/// with its concrete type, via `typetag`), and a round trip predicts identically.
///
/// Contract:
/// - `scores(x)` has one row per row of `x` and one column per entry of `classes()`.
/// - `predict(x)` returns class labels (values from `classes()`), one per row.
/// - A matrix with the wrong number of features or a non-finite value is an error.
/// - An empty matrix (0 rows) gives an empty result.
#[typetag::serde(tag = "model")]
pub trait FittedClassifier: Send + Sync + Debug {
    /// Short name of the algorithm.
    fn name(&self) -> &str;

    /// The classes seen in training, ascending; the column order of [`Self::scores`].
    fn classes(&self) -> &[usize];

    /// Number of features the model was fitted on.
    fn n_features(&self) -> usize;

    /// Class scores (probabilities or decision values) per sample.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`], [`Error::NonFinite`].
    fn scores(&self, x: ArrayView2<'_, f64>) -> Result<Scores>;

    /// Predicted class labels; by default the argmax of [`Self::scores`].
    ///
    /// # Errors
    /// As [`Self::scores`].
    fn predict(&self, x: ArrayView2<'_, f64>) -> Result<Vec<usize>> {
        let s = self.scores(x)?;
        let classes = self.classes();
        Ok(s.argmax().into_iter().map(|k| classes[k]).collect())
    }

    /// Class probabilities; [`Error::Unsupported`] for models whose scores are decision
    /// values.
    ///
    /// # Errors
    /// As [`Self::scores`], or [`Error::Unsupported`].
    fn predict_proba(&self, x: ArrayView2<'_, f64>) -> Result<Array2<f64>> {
        let s = self.scores(x)?;
        match s.kind {
            ScoreKind::Probability => Ok(s.values),
            ScoreKind::Decision => Err(Error::unsupported("class probabilities", self.name())),
        }
    }
}

/// A validated regressor configuration (paper 3's stiffness / elasticity regression).
///
/// Contract as [`Classifier`], with continuous targets; a constant target is allowed.
pub trait Regressor: Send + Sync + Debug {
    /// Short name.
    fn name(&self) -> &str;

    /// Fit to `x` and targets `y`.
    ///
    /// # Errors
    /// [`Error::Empty`], [`Error::ShapeMismatch`], [`Error::NonFinite`].
    fn fit(&self, x: ArrayView2<'_, f64>, y: &[f64]) -> Result<Box<dyn FittedRegressor>>;
}

/// A fitted regressor; serializable like [`FittedClassifier`].
#[typetag::serde(tag = "model")]
pub trait FittedRegressor: Send + Sync + Debug {
    /// Short name.
    fn name(&self) -> &str;
    /// Number of features the model was fitted on.
    fn n_features(&self) -> usize;
    /// One prediction per row.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`], [`Error::NonFinite`].
    fn predict(&self, x: ArrayView2<'_, f64>) -> Result<Vec<f64>>;
}

/// The result of a transductive (semi-supervised) fit: labels and scores for every sample,
/// labelled or not.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Transduction {
    /// Column order of `scores`.
    pub classes: Vec<usize>,
    /// Samples × classes.
    pub scores: Scores,
    /// Inferred label of every sample.
    pub labels: Vec<usize>,
}

/// Graph-based semi-supervised learning (paper 5's ensemble manifold regularization): fit on
/// all samples at once, some labelled, and label the rest.
///
/// Contract: `x.nrows() == y.len()`; at least one labelled sample per class that should
/// be inferred and at least two classes among the labelled ones; labelled samples keep
/// their label in [`Transduction::labels`] unless the implementation documents otherwise.
pub trait TransductiveClassifier: Send + Sync + Debug {
    /// Short name.
    fn name(&self) -> &str;
    /// Infer labels for every sample; `y[i]` is `Some(class)` for the labelled ones.
    ///
    /// # Errors
    /// [`Error::Empty`], [`Error::ShapeMismatch`], [`Error::NonFinite`], [`Error::OneClass`].
    fn fit_transductive(&self, x: ArrayView2<'_, f64>, y: &[Option<usize>])
    -> Result<Transduction>;
}

#[cfg(test)]
mod tests {
    use super::*;
    use ndarray::array;

    #[test]
    fn argmax_takes_first_on_ties() {
        let s = Scores {
            kind: ScoreKind::Decision,
            values: array![[0.0, 1.0, 1.0], [2.0, 2.0, -1.0]],
        };
        assert_eq!(s.argmax(), vec![1, 0]);
    }
}
