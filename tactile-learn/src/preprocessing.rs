//! Feature standardization: [`StandardScaler`] and the [`Standardized`] wrapper that makes
//! "scale inside the training fold, then fit" a [`Classifier`] of its own.
//!
//! Paper 1 (section 3.4) trains every classifier with scikit-learn, and the peer harness
//! (`p1_classifiers_cv.py`) wraps each one in `make_pipeline(StandardScaler(), est)`, so the
//! scaler sees the training rows of a fold only. [`Standardized`] reproduces that pipeline:
//! the mean and scale are learnt from the rows given to `fit`, stored in the fitted model, and
//! applied to every matrix given to `scores`/`predict`. Test rows never leak into the scaler.
//!
//! # The `standardize` convention of registry configs
//!
//! Every classifier registered by this crate accepts, next to its own parameters, an optional
//! boolean `"standardize"`:
//!
//! ```json
//! {"name": "knn", "params": {"k": 5, "standardize": false}}
//! ```
//!
//! When the key is absent the default of the algorithm applies: `true` for kNN, SVM and MLP
//! (distance/gradient based, scale sensitive), `false` for the decision tree, Gaussian NB and
//! kernel-density NB (per-feature models whose predictions do not change under an affine
//! rescaling of a feature — up to floating-point rounding and, for GNB, the
//! `var_smoothing` epsilon that scales with the largest variance). Any other value than a
//! boolean is an [`Error::InvalidParam`]; unknown keys stay an error of the algorithm's own
//! parameter struct (`deny_unknown_fields`).
//!
//! A registry factory follows the convention with one call, [`register_classifier`] (or
//! [`build_classifier`] inside a hand-written factory):
//!
//! ```
//! use tactile_core::{Registry, PluginConfig};
//! use tactile_learn::naive_bayes::GaussianNbParams;
//! use tactile_learn::preprocessing::register_classifier;
//! let mut reg = Registry::new();
//! register_classifier::<GaussianNbParams>(&mut reg, "my_gnb", "Gaussian NB", false).unwrap();
//! let cfg = PluginConfig::with_params("my_gnb", serde_json::json!({"standardize": true}));
//! let clf = reg.classifiers.build(&cfg).unwrap();
//! assert_eq!(clf.name(), "gaussian_nb");
//! let bad = PluginConfig::with_params("my_gnb", serde_json::json!({"standardize": 1}));
//! assert!(reg.classifiers.build(&bad).is_err());
//! ```

use ndarray::{Array1, Array2, ArrayView2, Axis};
use serde::{Deserialize, Serialize, de::DeserializeOwned};
use tactile_core::{
    Classifier, Error, FittedClassifier, ParamGuard, Registry, Result, Scores, check_finite,
    check_fit_input, check_predict_input, params_from_json,
};

/// Per-feature standardization `z = (x - mean) / scale`, fitted like scikit-learn's
/// `StandardScaler` (mean, **population** standard deviation, `ddof = 0`).
///
/// A feature whose variance is indistinguishable from zero (scikit-learn's bound
/// `var <= n·ε·var + (n·mean·ε)²` of the two-pass algorithm) gets scale 1, so a constant
/// column becomes all zeros instead of NaN.
///
/// Complexity: fit O(n·d), transform O(n·d).
///
/// ```
/// use ndarray::array;
/// use tactile_learn::preprocessing::StandardScaler;
/// let x = array![[1.0, 5.0], [3.0, 5.0]];
/// let s = StandardScaler::fit(x.view()).unwrap();
/// assert_eq!(s.mean().to_vec(), vec![2.0, 5.0]);
/// assert_eq!(s.scale().to_vec(), vec![1.0, 1.0]); // std 1, and constant → 1
/// let z = s.transform(x.view()).unwrap();
/// assert_eq!(z, array![[-1.0, 0.0], [1.0, 0.0]]);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StandardScaler {
    mean: Array1<f64>,
    scale: Array1<f64>,
}

impl StandardScaler {
    /// Learn the per-column mean and population standard deviation of `x`.
    ///
    /// # Errors
    /// [`Error::Empty`] for zero rows, [`Error::ShapeMismatch`] for zero columns,
    /// [`Error::NonFinite`] for NaN/∞.
    pub fn fit(x: ArrayView2<'_, f64>) -> Result<Self> {
        if x.nrows() == 0 {
            return Err(Error::Empty {
                what: "matrix to fit the scaler on".into(),
            });
        }
        if x.ncols() == 0 {
            return Err(Error::shape(
                "features of the scaler input",
                "at least 1",
                0,
            ));
        }
        check_finite("matrix to fit the scaler on", x)?;
        let n = x.nrows() as f64;
        let eps = f64::EPSILON;
        let mut mean = Array1::zeros(x.ncols());
        let mut scale = Array1::ones(x.ncols());
        for (j, col) in x.axis_iter(Axis(1)).enumerate() {
            // features near f64::MAX: squares would overflow, so the column is divided by
            // a power of two first (exact, so results elsewhere are unchanged) and the
            // mean and deviation multiplied back
            let amax = col.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let p = if amax > 1e150 {
                2f64.powi(amax.log2().floor() as i32)
            } else {
                1.0
            };
            // two-pass mean and variance (as scikit-learn's float64 accumulators)
            let m = col.iter().map(|v| v / p).sum::<f64>() / n;
            let var = col.iter().map(|v| (v / p - m) * (v / p - m)).sum::<f64>() / n;
            mean[j] = m * p;
            let upper_bound = n * eps * var + (n * m * eps).powi(2);
            if var > upper_bound {
                let s = var.sqrt() * p;
                // scikit-learn's second guard in `_handle_zeros_in_scale`
                scale[j] = if s < 10.0 * eps { 1.0 } else { s };
            }
        }
        Ok(Self { mean, scale })
    }

    /// Column means learnt at fit.
    pub fn mean(&self) -> &Array1<f64> {
        &self.mean
    }

    /// Column scales (standard deviation, or 1 for a constant column).
    pub fn scale(&self) -> &Array1<f64> {
        &self.scale
    }

    /// Number of features the scaler was fitted on.
    pub fn n_features(&self) -> usize {
        self.mean.len()
    }

    /// Standardize `x` with the learnt mean and scale (a new matrix; `x` is not modified).
    /// A matrix with zero rows gives a matrix with zero rows.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] when the column count differs from the fit;
    /// [`Error::NonFinite`].
    pub fn transform(&self, x: ArrayView2<'_, f64>) -> Result<Array2<f64>> {
        check_predict_input(x, self.n_features())?;
        let mut z = x.to_owned();
        for mut row in z.axis_iter_mut(Axis(0)) {
            for ((v, m), s) in row.iter_mut().zip(&self.mean).zip(&self.scale) {
                *v = (*v - m) / s;
            }
        }
        Ok(z)
    }

    /// Undo [`Self::transform`].
    ///
    /// # Errors
    /// As [`Self::transform`].
    pub fn inverse_transform(&self, z: ArrayView2<'_, f64>) -> Result<Array2<f64>> {
        check_predict_input(z, self.n_features())?;
        let mut x = z.to_owned();
        for mut row in x.axis_iter_mut(Axis(0)) {
            for ((v, m), s) in row.iter_mut().zip(&self.mean).zip(&self.scale) {
                *v = *v * s + m;
            }
        }
        Ok(x)
    }
}

/// A classifier preceded by a [`StandardScaler`] that is fitted on the training rows only
/// (scikit-learn's `make_pipeline(StandardScaler(), clf)`), itself a [`Classifier`].
///
/// `Standardized<C>` wraps a concrete classifier; `Standardized` (= `Standardized<dyn
/// Classifier>`) wraps a boxed one, as registry factories produce.
///
/// Complexity: the inner classifier's plus O(n·d) per fit and per prediction.
///
/// ```
/// use ndarray::array;
/// use tactile_core::{Classifier, ParamGuard};
/// use tactile_learn::naive_bayes::GaussianNbParams;
/// use tactile_learn::preprocessing::Standardized;
/// let x = array![[0.0, 0.0], [1.0, 1000.0], [0.1, 10.0], [0.9, 990.0]];
/// let y = [0, 1, 0, 1];
/// let gnb = GaussianNbParams::default().check().unwrap();
/// let m = Standardized::new(gnb).fit(x.view(), &y).unwrap();
/// assert_eq!(m.classes(), &[0, 1]);
/// assert_eq!(m.predict(x.view()).unwrap(), vec![0, 1, 0, 1]);
/// ```
#[derive(Debug)]
pub struct Standardized<C: ?Sized = dyn Classifier> {
    inner: Box<C>,
}

impl<C: Classifier> Standardized<C> {
    /// Wrap a classifier.
    pub fn new(inner: C) -> Self {
        Self {
            inner: Box::new(inner),
        }
    }
}

impl<C: Classifier + ?Sized> Standardized<C> {
    /// Wrap a boxed classifier (e.g. one a registry factory built).
    pub fn from_box(inner: Box<C>) -> Self {
        Self { inner }
    }

    /// The wrapped classifier.
    pub fn inner(&self) -> &C {
        &self.inner
    }
}

impl<C: Classifier + ?Sized> Classifier for Standardized<C> {
    /// The inner classifier's name (standardization is a preprocessing choice, not a new
    /// algorithm).
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn fit(&self, x: ArrayView2<'_, f64>, y: &[usize]) -> Result<Box<dyn FittedClassifier>> {
        check_fit_input(x, y)?;
        let scaler = StandardScaler::fit(x)?;
        let z = scaler.transform(x)?;
        let inner = self.inner.fit(z.view(), y)?;
        Ok(Box::new(StandardizedModel { scaler, inner }))
    }
}

/// The fitted model of [`Standardized`]: the scaler learnt on the training rows and the
/// inner fitted model; every matrix is standardized before it reaches the inner model.
#[derive(Debug, Serialize, Deserialize)]
pub struct StandardizedModel {
    scaler: StandardScaler,
    inner: Box<dyn FittedClassifier>,
}

impl StandardizedModel {
    /// The scaler fitted on the training rows.
    pub fn scaler(&self) -> &StandardScaler {
        &self.scaler
    }

    /// The inner fitted model (it expects standardized input).
    pub fn inner(&self) -> &dyn FittedClassifier {
        self.inner.as_ref()
    }
}

#[typetag::serde(name = "standardized")]
impl FittedClassifier for StandardizedModel {
    fn name(&self) -> &str {
        self.inner.name()
    }

    fn classes(&self) -> &[usize] {
        self.inner.classes()
    }

    fn n_features(&self) -> usize {
        self.scaler.n_features()
    }

    fn scores(&self, x: ArrayView2<'_, f64>) -> Result<Scores> {
        let z = self.scaler.transform(x)?;
        self.inner.scores(z.view())
    }

    fn predict(&self, x: ArrayView2<'_, f64>) -> Result<Vec<usize>> {
        let z = self.scaler.transform(x)?;
        self.inner.predict(z.view())
    }
}

/// `inner` wrapped in [`Standardized`] when `standardize` is true, else `inner` itself.
///
/// ```
/// use tactile_core::ParamGuard;
/// use tactile_learn::naive_bayes::GaussianNbParams;
/// use tactile_learn::preprocessing::maybe_standardized;
/// let gnb = Box::new(GaussianNbParams::default().check().unwrap());
/// let clf = maybe_standardized(gnb, true);
/// assert_eq!(clf.name(), "gaussian_nb");
/// ```
pub fn maybe_standardized(inner: Box<dyn Classifier>, standardize: bool) -> Box<dyn Classifier> {
    if standardize {
        Box::new(Standardized::from_box(inner))
    } else {
        inner
    }
}

/// Take the optional `"standardize"` key out of a config's parameters.
///
/// Returns the flag (or `default` when absent) and the remaining parameters, for the
/// algorithm's own (`deny_unknown_fields`) parameter struct. `null` parameters count as an
/// empty object.
///
/// ```
/// use tactile_learn::preprocessing::split_standardize;
/// let (s, rest) = split_standardize(&serde_json::json!({"k": 3, "standardize": false}), true).unwrap();
/// assert!(!s);
/// assert_eq!(rest, serde_json::json!({"k": 3}));
/// assert!(split_standardize(&serde_json::json!({"standardize": "yes"}), true).is_err());
/// ```
///
/// # Errors
/// [`Error::InvalidParam`] when `standardize` is present but not a boolean.
pub fn split_standardize(
    params: &serde_json::Value,
    default: bool,
) -> Result<(bool, serde_json::Value)> {
    match params {
        serde_json::Value::Null => Ok((default, serde_json::json!({}))),
        serde_json::Value::Object(map) => {
            let mut rest = map.clone();
            let flag = match rest.remove("standardize") {
                None => default,
                Some(serde_json::Value::Bool(b)) => b,
                Some(other) => {
                    return Err(Error::param(
                        "standardize",
                        other,
                        "must be true or false (scale features inside the training data)",
                    ));
                }
            };
            Ok((flag, serde_json::Value::Object(rest)))
        }
        // not an object: the parameter struct's own deserializer reports it
        other => Ok((default, other.clone())),
    }
}

/// The body of a registry factory that follows the `standardize` convention: split off
/// `"standardize"`, deserialize and check `P`, box the classifier and wrap it when asked.
///
/// # Errors
/// [`Error::InvalidParam`] for a non-boolean `standardize` or an invalid parameter,
/// [`Error::Config`] for JSON that does not fit `P` (including unknown keys).
pub fn build_classifier<P>(
    name: &str,
    params: &serde_json::Value,
    default_standardize: bool,
) -> Result<Box<dyn Classifier>>
where
    P: DeserializeOwned + ParamGuard,
    P::Checked: Classifier + 'static,
{
    let (standardize, rest) = split_standardize(params, default_standardize)?;
    let clf = params_from_json::<P>(name, &rest)?;
    Ok(maybe_standardized(Box::new(clf), standardize))
}

/// Register `P`'s classifier under `name` with a factory built by [`build_classifier`].
///
/// # Errors
/// [`Error::DuplicatePlugin`] when the name is taken.
pub fn register_classifier<P>(
    reg: &mut Registry,
    name: &'static str,
    summary: &str,
    default_standardize: bool,
) -> Result<()>
where
    P: DeserializeOwned + ParamGuard + 'static,
    P::Checked: Classifier + 'static,
{
    reg.classifiers.register(name, summary, move |params| {
        build_classifier::<P>(name, params, default_standardize)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use ndarray::array;
    use tactile_core::testkit::{ClassifierChecks, check_classifier};

    #[test]
    fn scaler_rejects_empty_nan_and_zero_columns() {
        assert!(matches!(
            StandardScaler::fit(Array2::zeros((0, 3)).view()),
            Err(Error::Empty { .. })
        ));
        assert!(matches!(
            StandardScaler::fit(Array2::zeros((3, 0)).view()),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(matches!(
            StandardScaler::fit(array![[1.0], [f64::NAN]].view()),
            Err(Error::NonFinite { row: 1, .. })
        ));
        let s = StandardScaler::fit(array![[1.0, 2.0]].view()).unwrap();
        assert!(matches!(
            s.transform(array![[1.0]].view()),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(matches!(
            s.transform(array![[1.0, f64::INFINITY]].view()),
            Err(Error::NonFinite { .. })
        ));
        assert_eq!(
            s.transform(Array2::zeros((0, 2)).view()).unwrap().nrows(),
            0
        );
    }

    #[test]
    fn one_sample_and_constant_columns_get_scale_one() {
        let s = StandardScaler::fit(array![[3.0, -2.0]].view()).unwrap();
        assert_eq!(s.scale().to_vec(), vec![1.0, 1.0]);
        // a "constant" column with rounding noise at 1e6 (sklearn's bound catches it)
        let x = array![[1e6], [1e6 + 1e-10], [1e6]];
        let s = StandardScaler::fit(x.view()).unwrap();
        assert_eq!(s.scale()[0], 1.0);
        let z = s.transform(x.view()).unwrap();
        assert!(z.iter().all(|v| v.abs() < 1e-9));
    }

    #[test]
    fn scaler_matches_sklearn() {
        // scikit-learn 1.9.1:
        //   X = np.array([[1., 10., 0.5], [2., 14., 0.5], [4., 9., 0.5], [7., 11., 0.5]])
        //   s = StandardScaler().fit(X); s.mean_, s.scale_, s.transform([[3., 12., 1.]])
        // mean_  = [3.5, 11.0, 0.5]; scale_ = [2.29128784747792, 1.8708286933869707, 1.0]
        // transform = [[-0.2182178902359924, 0.5345224838248488, 0.5]]
        let x = array![
            [1., 10., 0.5],
            [2., 14., 0.5],
            [4., 9., 0.5],
            [7., 11., 0.5]
        ];
        let s = StandardScaler::fit(x.view()).unwrap();
        assert_abs_diff_eq!(s.mean()[0], 3.5, epsilon = 1e-15);
        assert_abs_diff_eq!(s.scale()[0], 2.29128784747792, epsilon = 1e-14);
        assert_abs_diff_eq!(s.scale()[1], 1.8708286933869707, epsilon = 1e-14);
        assert_eq!(s.scale()[2], 1.0);
        let z = s.transform(array![[3., 12., 1.]].view()).unwrap();
        assert_abs_diff_eq!(z[[0, 0]], -0.2182178902359924, epsilon = 1e-14);
        assert_abs_diff_eq!(z[[0, 1]], 0.5345224838248488, epsilon = 1e-14);
        assert_abs_diff_eq!(z[[0, 2]], 0.5, epsilon = 1e-15);
        let back = s.inverse_transform(z.view()).unwrap();
        assert_abs_diff_eq!(back[[0, 1]], 12.0, epsilon = 1e-12);
    }

    #[test]
    fn huge_features_standardize_as_their_scaled_copy() {
        // (x * 1e300): the squares overflow unless the column is rescaled first
        let x = array![[1.0, -2.0], [3.0, 5.0], [-4.0, 0.5]];
        let big = &x * 1e300;
        let s = StandardScaler::fit(x.view()).unwrap();
        let b = StandardScaler::fit(big.view()).unwrap();
        let (z, zb) = (
            s.transform(x.view()).unwrap(),
            b.transform(big.view()).unwrap(),
        );
        for (a, c) in z.iter().zip(&zb) {
            assert_abs_diff_eq!(a, c, epsilon = 1e-12);
        }
        assert!(b.scale().iter().all(|v| v.is_finite() && *v > 1e299));
    }

    #[test]
    fn transform_does_not_modify_input() {
        let x = array![[1.0, 2.0], [3.0, 5.0]];
        let before = x.clone();
        let s = StandardScaler::fit(x.view()).unwrap();
        let _ = s.transform(x.view()).unwrap();
        assert_eq!(x, before);
    }

    #[test]
    fn standardized_uses_training_statistics_only() {
        let x = array![[0.0, 100.0], [2.0, 300.0], [1.0, 100.0], [3.0, 300.0]];
        let y = [0, 1, 0, 1];
        let gnb = crate::naive_bayes::GaussianNbParams::default()
            .check()
            .unwrap();
        let m = Standardized::new(gnb).fit(x.view(), &y).unwrap();
        let json = serde_json::to_value(&m).unwrap();
        assert_eq!(json["model"], "standardized");
        // the scaler inside holds the training mean, whatever we predict on later
        assert_eq!(
            json["scaler"]["mean"]["data"],
            serde_json::json!([1.5, 200.0])
        );
        let p = m.predict(array![[0.0, 100.0], [50.0, 1e6]].view()).unwrap();
        assert_eq!(p, vec![0, 1]);
    }

    #[test]
    fn standardized_reports_inner_errors_and_name() {
        let gnb = crate::naive_bayes::GaussianNbParams::default()
            .check()
            .unwrap();
        let s = Standardized::new(gnb);
        assert_eq!(s.name(), "gaussian_nb");
        assert!(matches!(
            s.fit(array![[1.0], [2.0]].view(), &[1, 1]),
            Err(Error::OneClass { .. })
        ));
    }

    #[test]
    fn split_standardize_defaults_and_errors() {
        let (s, r) = split_standardize(&serde_json::Value::Null, true).unwrap();
        assert!(s);
        assert_eq!(r, serde_json::json!({}));
        let (s, r) = split_standardize(&serde_json::json!({"k": 1}), false).unwrap();
        assert!(!s);
        assert_eq!(r, serde_json::json!({"k": 1}));
        assert!(matches!(
            split_standardize(&serde_json::json!({"standardize": null}), false),
            Err(Error::InvalidParam { .. })
        ));
    }

    #[test]
    fn build_classifier_rejects_unknown_keys() {
        let r = build_classifier::<crate::naive_bayes::GaussianNbParams>(
            "gaussian_nb",
            &serde_json::json!({"standardize": true, "bogus": 1}),
            false,
        );
        assert!(matches!(r, Err(Error::Config { .. })));
    }

    #[test]
    fn registry_factories_follow_the_standardize_convention() {
        let mut reg = Registry::new();
        crate::naive_bayes::register(&mut reg).unwrap();
        crate::kde_nb::register(&mut reg).unwrap();
        crate::knn::register(&mut reg).unwrap();
        crate::decision_tree::register(&mut reg).unwrap();
        assert_eq!(
            reg.classifiers.names(),
            vec!["decision_tree", "gaussian_nb", "kde_nb", "knn"]
        );
        let x = array![[0.0, 1.0], [0.1, 1.2], [5.0, 3.0], [5.2, 3.1], [4.9, 2.9]];
        let y = [0, 0, 1, 1, 1];
        let model_tag = |name: &str, params: serde_json::Value| {
            let cfg = tactile_core::PluginConfig::with_params(name, params);
            let clf = reg.classifiers.build(&cfg).unwrap();
            assert_eq!(clf.name(), name);
            let m = clf.fit(x.view(), &y).unwrap();
            serde_json::to_value(&m).unwrap()["model"]
                .as_str()
                .unwrap()
                .to_string()
        };
        assert_eq!(
            model_tag("knn", serde_json::json!({"k": 3})),
            "standardized"
        );
        assert_eq!(
            model_tag("knn", serde_json::json!({"k": 3, "standardize": false})),
            "knn"
        );
        assert_eq!(
            model_tag("decision_tree", serde_json::json!({})),
            "decision_tree"
        );
        assert_eq!(
            model_tag("gaussian_nb", serde_json::json!({})),
            "gaussian_nb"
        );
        assert_eq!(
            model_tag("kde_nb", serde_json::json!({"standardize": true})),
            "standardized"
        );
        for name in ["knn", "decision_tree", "gaussian_nb", "kde_nb"] {
            let cfg = tactile_core::PluginConfig::with_params(name, serde_json::json!({"nope": 1}));
            assert!(
                matches!(reg.classifiers.build(&cfg), Err(Error::Config { .. })),
                "{name} accepted an unknown key"
            );
        }
        let cfg = tactile_core::PluginConfig::with_params("knn", serde_json::json!({"k": 0}));
        assert!(matches!(
            reg.classifiers.build(&cfg),
            Err(Error::InvalidParam { .. })
        ));
    }

    #[test]
    fn standardized_conforms() {
        let boxed: Box<dyn Classifier> = Box::new(
            crate::naive_bayes::GaussianNbParams::default()
                .check()
                .unwrap(),
        );
        check_classifier(&Standardized::from_box(boxed), &ClassifierChecks::default());
    }
}
