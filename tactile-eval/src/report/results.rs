//! The documented results format, `results.json` (schema version 1).
//!
//! One JSON object, [`ExperimentResults`]:
//!
//! | field | type | meaning |
//! |---|---|---|
//! | `schema_version` | integer | always `1` for this layout ([`SCHEMA_VERSION`]) |
//! | `experiment` | string | name of the experiment, e.g. `"paper1_pressure_descriptor"` |
//! | `dataset` | object | [`DatasetInfo`]: `source` (path or simulator description), `n_samples`, `n_features`, `class_names` (label `c` is `class_names[c]`), `class_counts` (samples per class), `n_groups` (distinct physical objects / trials) |
//! | `protocol` | object | [`ProtocolInfo`]: `splitter` (the [`Splitter`] config with its `kind` tag), `n_folds`, `seed` (or `null`), `grouped` (true when no group straddles a split), `standardize` (free text: how features were scaled, e.g. `"z-score fitted on each training fold"`), `repeats` (cross-validations with seeds `seed`, `seed + 1`, …; 1 when absent) |
//! | `classifiers` | array | one [`ClassifierResult`] per classifier, in run order |
//! | `regressors` | array, optional | one [`RegressorResult`] per regressor (`name`, pooled out-of-fold `mae` and `rmse`, `fold_mae` with `fold_mae_mean` / `fold_mae_std`, `timings`); omitted when empty |
//! | `reference` | any JSON, optional | the paper's numbers the run is compared with, verbatim (e.g. `reference/paper1_pressure_descriptor.json`); omitted when absent |
//! | `notes` | array of strings | warnings and remarks (e.g. split warnings, deviations from the paper) |
//!
//! [`ClassifierResult`]:
//!
//! | field | type | meaning |
//! |---|---|---|
//! | `name` | string | classifier name as in the registry |
//! | `score_kind` | `"probability"` \| `"decision"` | what the per-class scores behind the AUC are |
//! | `accuracy` | number in \[0, 1\] | pooled out-of-fold accuracy (hits / samples) |
//! | `fold_accuracy` | array of numbers | accuracy of each test fold, in fold order |
//! | `fold_accuracy_mean`, `fold_accuracy_std` | numbers | mean and population std (`ddof = 0`) of `fold_accuracy` |
//! | `confusion_counts` | `n_classes × n_classes` integers | pooled confusion matrix, rows = true class, columns = predicted |
//! | `confusion_row_percent` | `n_classes × n_classes` numbers | each row as % of its true class (paper 1's Tables 2–6); a class without samples has a zero row |
//! | `per_class` | array | [`PerClass`] per class: `class` name, `support` (samples), `tpr` = TP/(TP+FN), `fpr` = FP/(FP+TN) (0 when undefined), `auc` one-vs-rest ROC AUC from the pooled out-of-fold scores (`null` when the class has no samples) |
//! | `timings` | object | [`Timings`]: `fit_s` and `predict_s` summed over folds, `wall_s` of the whole run, seconds |
//! | `repeated` | object, optional | [`Repeated`], for a repeated cross-validation only (the fields above are then those of the first repeat): `repeats`, `accuracy_mean` and `accuracy_std` (population) of the repeats' pooled accuracies, `accuracy_min`, `accuracy_max`, `wall_s` of all repeats, and `per_repeat`: one [`RepeatResult`] each (`seed`, `accuracy`, `fold_accuracy`, `confusion_counts`, per-class `auc`) |
//!
//! All rates are fractions in \[0, 1\] except the row percentages; numbers are never NaN.

use std::path::Path;

use serde::{Deserialize, Serialize};
use tactile_core::{ScoreKind, TabularDataset};

use crate::split::Splitter;
use crate::{EvalError, Result};

/// The schema version written by this crate.
pub const SCHEMA_VERSION: u32 = 1;

/// A whole experiment: dataset, protocol and one result per classifier. See the module
/// docs for the field-by-field description.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExperimentResults {
    /// [`SCHEMA_VERSION`].
    pub schema_version: u32,
    /// Name of the experiment.
    pub experiment: String,
    /// What was evaluated.
    pub dataset: DatasetInfo,
    /// How it was split.
    pub protocol: ProtocolInfo,
    /// One entry per classifier.
    pub classifiers: Vec<ClassifierResult>,
    /// One entry per regressor (e.g. paper 3's elasticity regression).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub regressors: Vec<RegressorResult>,
    /// The paper's numbers, verbatim, when the run reproduces a paper.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<serde_json::Value>,
    /// Warnings and remarks.
    #[serde(default)]
    pub notes: Vec<String>,
}

impl ExperimentResults {
    /// A results record with no classifier yet, schema version [`SCHEMA_VERSION`].
    pub fn new(
        experiment: impl Into<String>,
        dataset: DatasetInfo,
        protocol: ProtocolInfo,
    ) -> Self {
        Self {
            schema_version: SCHEMA_VERSION,
            experiment: experiment.into(),
            dataset,
            protocol,
            classifiers: Vec::new(),
            regressors: Vec::new(),
            reference: None,
            notes: Vec::new(),
        }
    }
}

/// The dataset part of `results.json`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct DatasetInfo {
    /// File path or simulator description.
    pub source: String,
    /// Number of samples.
    pub n_samples: usize,
    /// Number of features.
    pub n_features: usize,
    /// Class names; label `c` is `class_names[c]`.
    pub class_names: Vec<String>,
    /// Samples per class.
    pub class_counts: Vec<usize>,
    /// Number of distinct groups (physical objects / trials).
    pub n_groups: usize,
}

impl DatasetInfo {
    /// Describe a tabular dataset.
    ///
    /// ```
    /// # use ndarray::array;
    /// # use tactile_core::{Labels, TabularDataset};
    /// # use tactile_eval::report::DatasetInfo;
    /// let l = Labels::with_groups(vec!["a".into(), "b".into()], vec![0, 1, 1],
    ///     vec!["o1".into(), "o2".into(), "o2".into()]).unwrap();
    /// let d = TabularDataset::new(array![[1.0], [2.0], [3.0]], vec!["f".into()], l).unwrap();
    /// let info = DatasetInfo::from_dataset("sim", &d);
    /// assert_eq!((info.n_samples, info.n_groups, info.class_counts.clone()), (3, 2, vec![1, 2]));
    /// ```
    pub fn from_dataset(source: impl Into<String>, data: &TabularDataset) -> Self {
        let mut groups = data.labels.groups.clone();
        groups.sort();
        groups.dedup();
        Self {
            source: source.into(),
            n_samples: data.n_samples(),
            n_features: data.n_features(),
            class_names: data.labels.class_names.clone(),
            class_counts: data.labels.class_counts(),
            n_groups: groups.len(),
        }
    }
}

/// The protocol part of `results.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProtocolInfo {
    /// The splitter configuration.
    pub splitter: Splitter,
    /// Number of folds actually used.
    pub n_folds: usize,
    /// Seed of the split, when it has one.
    pub seed: Option<u64>,
    /// True when every group stays on one side of each split.
    pub grouped: bool,
    /// How features were standardized (free text).
    pub standardize: String,
    /// Repeats of the cross-validation (seeds `seed`, `seed + 1`, …); 1 for a single run.
    #[serde(default = "one")]
    pub repeats: usize,
}

fn one() -> usize {
    1
}

impl ProtocolInfo {
    /// Fill seed and grouping from the splitter.
    pub fn new(splitter: &Splitter, n_folds: usize, standardize: impl Into<String>) -> Self {
        Self {
            splitter: splitter.clone(),
            n_folds,
            seed: splitter.seed(),
            grouped: splitter.is_grouped(),
            standardize: standardize.into(),
            repeats: 1,
        }
    }

    /// The same protocol repeated `repeats` times with seeds `seed, seed + 1, …`.
    pub fn repeated(mut self, repeats: usize) -> Self {
        self.repeats = repeats;
        self
    }
}

/// The result of one classifier; see the module docs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClassifierResult {
    /// Classifier name.
    pub name: String,
    /// What the per-class scores are.
    pub score_kind: ScoreKind,
    /// Pooled out-of-fold accuracy.
    pub accuracy: f64,
    /// Accuracy per test fold.
    pub fold_accuracy: Vec<f64>,
    /// Mean of `fold_accuracy`.
    pub fold_accuracy_mean: f64,
    /// Population standard deviation of `fold_accuracy`.
    pub fold_accuracy_std: f64,
    /// Pooled confusion counts (rows true, columns predicted).
    pub confusion_counts: Vec<Vec<usize>>,
    /// Rows as percentages of their true class.
    pub confusion_row_percent: Vec<Vec<f64>>,
    /// Per-class rates.
    pub per_class: Vec<PerClass>,
    /// Times in seconds.
    pub timings: Timings,
    /// Every repeat of a repeated cross-validation (the fields above are those of the first
    /// repeat); `None` for a single run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repeated: Option<Repeated>,
}

/// The repeats of a repeated cross-validation of one classifier: the same splitter with
/// seeds `seed, seed + 1, …`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Repeated {
    /// Number of repeats.
    pub repeats: usize,
    /// Mean of the repeats' pooled accuracies.
    pub accuracy_mean: f64,
    /// Population standard deviation (`ddof = 0`) of the repeats' pooled accuracies.
    pub accuracy_std: f64,
    /// Lowest pooled accuracy of a repeat.
    pub accuracy_min: f64,
    /// Highest pooled accuracy of a repeat.
    pub accuracy_max: f64,
    /// Wall time of all repeats, seconds.
    pub wall_s: f64,
    /// One entry per repeat, in order.
    pub per_repeat: Vec<RepeatResult>,
}

/// One repeat of a repeated cross-validation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RepeatResult {
    /// Fold seed of this repeat.
    pub seed: u64,
    /// Pooled out-of-fold accuracy.
    pub accuracy: f64,
    /// Accuracy per test fold.
    pub fold_accuracy: Vec<f64>,
    /// Pooled confusion counts (rows true, columns predicted).
    pub confusion_counts: Vec<Vec<usize>>,
    /// One-vs-rest AUC per class (`null` where undefined).
    pub auc: Vec<Option<f64>>,
}

/// Per-class rates of one classifier.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PerClass {
    /// Class name.
    pub class: String,
    /// Samples of the class.
    pub support: usize,
    /// TP / (TP + FN), 0 when the class has no samples.
    pub tpr: f64,
    /// FP / (FP + TN), 0 when no sample is of another class.
    pub fpr: f64,
    /// One-vs-rest ROC AUC of the pooled scores; `None` when undefined.
    pub auc: Option<f64>,
}

/// The result of one regressor: pooled out-of-fold errors, in the targets' unit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RegressorResult {
    /// Regressor name.
    pub name: String,
    /// Mean absolute error of the pooled out-of-fold predictions.
    pub mae: f64,
    /// Root mean squared error of the pooled out-of-fold predictions.
    pub rmse: f64,
    /// MAE of each test fold.
    pub fold_mae: Vec<f64>,
    /// Mean of `fold_mae`.
    pub fold_mae_mean: f64,
    /// Population standard deviation of `fold_mae`.
    pub fold_mae_std: f64,
    /// Times in seconds.
    pub timings: Timings,
}

/// Times of one classifier's run, seconds.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Timings {
    /// Fitting, summed over folds.
    pub fit_s: f64,
    /// Scoring and predicting, summed over folds.
    pub predict_s: f64,
    /// The whole run, including data selection.
    pub wall_s: f64,
}

/// Write `results` as pretty JSON to `path`, creating parent directories.
///
/// # Errors
/// [`EvalError::WouldOverwrite`] when `path` exists and `force` is false;
/// [`EvalError::Io`] when it cannot be written; [`EvalError::Format`] when a number is
/// not finite (JSON has no NaN).
pub fn write_json(path: impl AsRef<Path>, results: &ExperimentResults, force: bool) -> Result<()> {
    let path = path.as_ref();
    let text = serde_json::to_string_pretty(results).map_err(|e| EvalError::Format {
        path: path.to_path_buf(),
        line: 0,
        reason: format!("cannot serialize the results: {e}"),
    })?;
    // serde_json writes NaN / inf as null, which would not read back: refuse instead.
    let back: std::result::Result<ExperimentResults, _> = serde_json::from_str(&text);
    if back.is_err() {
        return Err(EvalError::Format {
            path: path.to_path_buf(),
            line: 0,
            reason: "the results hold a non-finite number (NaN or infinity); JSON cannot store it"
                .into(),
        });
    }
    super::write_new(path, (text + "\n").as_bytes(), force)
}

/// Read a `results.json`.
///
/// # Errors
/// [`EvalError::Io`]; [`EvalError::Format`] for malformed JSON (with its line) or a
/// schema version other than [`SCHEMA_VERSION`].
pub fn read_json(path: impl AsRef<Path>) -> Result<ExperimentResults> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| EvalError::io(path, e))?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| EvalError::Format {
        path: path.to_path_buf(),
        line: e.line(),
        reason: e.to_string(),
    })?;
    match v.get("schema_version").and_then(|s| s.as_u64()) {
        Some(1) => {}
        other => {
            return Err(EvalError::Format {
                path: path.to_path_buf(),
                line: 0,
                reason: match other {
                    Some(v) => format!(
                        "results.json schema_version {v} is not supported; this reader reads version {SCHEMA_VERSION}"
                    ),
                    None => format!(
                        "no numeric `schema_version`; not a results.json of this tool (supported version: {SCHEMA_VERSION})"
                    ),
                },
            });
        }
    }
    serde_json::from_value(v).map_err(|e| EvalError::Format {
        path: path.to_path_buf(),
        line: 0,
        reason: e.to_string(),
    })
}
