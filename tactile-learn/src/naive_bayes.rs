//! Gaussian naive Bayes (paper 1, section 3.4.2; paper 4, section 2.4.2 "Normal
//! distribution"), fitted like scikit-learn's `GaussianNB`.
//!
//! Each class `c` gets a prior `π_c` and, per feature `j`, a normal density with the class
//! mean `θ_cj` and population variance `σ²_cj + ε`, where `ε = var_smoothing · max_j
//! var(x_j)` over all training rows (scikit-learn's stabiliser). Features are assumed
//! independent given the class, so
//!
//! `log p(c | x) = log π_c − ½ Σ_j [log(2π σ²_cj) + (x_j − θ_cj)² / σ²_cj] − log Z`,
//!
//! normalised with log-sum-exp so that far-away samples give exact 0/1 probabilities
//! instead of NaN.

use ndarray::{Array1, Array2, ArrayView2, Axis};
use serde::{Deserialize, Serialize};
use tactile_core::{
    Classifier, Error, FittedClassifier, ParamGuard, Registry, Result, ScoreKind, Scores,
    check_fit_input, check_predict_input,
};

/// Unchecked parameters of [`GaussianNb`] (scikit-learn's defaults).
///
/// ```
/// use tactile_core::ParamGuard;
/// use tactile_learn::naive_bayes::GaussianNbParams;
/// assert!(GaussianNbParams::default().check().is_ok());
/// assert!(GaussianNbParams { var_smoothing: -1.0, priors: None }.check().is_err());
/// assert!(GaussianNbParams { priors: Some(vec![0.5, 0.6]), ..Default::default() }.check().is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaussianNbParams {
    /// Portion of the largest feature variance added to every variance (default 1e-9).
    /// Must be positive (scikit-learn also allows 0, which divides by zero on a constant
    /// feature of one class).
    pub var_smoothing: f64,
    /// Class priors in the order of the sorted training classes; `None` (default) uses the
    /// class frequencies. Non-negative, summing to one.
    pub priors: Option<Vec<f64>>,
}

impl Default for GaussianNbParams {
    fn default() -> Self {
        Self {
            var_smoothing: 1e-9,
            priors: None,
        }
    }
}

impl ParamGuard for GaussianNbParams {
    type Checked = GaussianNb;

    fn check(self) -> Result<GaussianNb> {
        if !(self.var_smoothing.is_finite() && self.var_smoothing > 0.0) {
            return Err(Error::param(
                "var_smoothing",
                self.var_smoothing,
                "must be a positive finite number (scikit-learn's default is 1e-9)",
            ));
        }
        if let Some(p) = &self.priors {
            if p.is_empty() || p.iter().any(|v| !v.is_finite() || *v < 0.0) {
                return Err(Error::param(
                    "priors",
                    format!("{p:?}"),
                    "must be non-negative finite numbers, one per class",
                ));
            }
            let s: f64 = p.iter().sum();
            if (s - 1.0).abs() > 1e-8 {
                return Err(Error::param(
                    "priors",
                    format!("{p:?}"),
                    format!("must sum to 1 (they sum to {s})"),
                ));
            }
        }
        Ok(GaussianNb { params: self })
    }
}

/// Validated Gaussian naive Bayes; [`Classifier::fit`] gives a [`GaussianNbModel`].
///
/// Complexity: fit O(n·d), prediction O(n·d·k) for `k` classes.
///
/// ```
/// use ndarray::array;
/// use tactile_core::{Classifier, ParamGuard};
/// use tactile_learn::naive_bayes::GaussianNbParams;
/// let x = array![[0.0], [0.2], [1.0], [1.2]];
/// let m = GaussianNbParams::default().check().unwrap().fit(x.view(), &[0, 0, 1, 1]).unwrap();
/// assert_eq!(m.predict(array![[0.1], [1.1]].view()).unwrap(), vec![0, 1]);
/// let p = m.predict_proba(array![[0.6]].view()).unwrap();
/// assert!((p.sum() - 1.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GaussianNb {
    params: GaussianNbParams,
}

impl GaussianNb {
    /// The checked parameters.
    pub fn params(&self) -> &GaussianNbParams {
        &self.params
    }
}

impl Classifier for GaussianNb {
    fn name(&self) -> &str {
        "gaussian_nb"
    }

    fn fit(&self, x: ArrayView2<'_, f64>, y: &[usize]) -> Result<Box<dyn FittedClassifier>> {
        Ok(Box::new(self.fit_model(x, y)?))
    }
}

impl GaussianNb {
    /// [`Classifier::fit`] with the concrete model type.
    ///
    /// # Errors
    /// As [`Classifier::fit`]; [`Error::ShapeMismatch`] when `priors` does not have one
    /// entry per training class.
    pub fn fit_model(&self, x: ArrayView2<'_, f64>, y: &[usize]) -> Result<GaussianNbModel> {
        let classes = check_fit_input(x, y)?;
        let (k, d) = (classes.len(), x.ncols());
        let n = x.nrows() as f64;
        // ε = var_smoothing · largest population variance over all rows
        let max_var = x
            .axis_iter(Axis(1))
            .map(|c| {
                let m = c.sum() / n;
                c.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / n
            })
            .fold(0.0, f64::max);
        // all features constant: any positive scale gives the priors; use 1
        let epsilon = self.params.var_smoothing * if max_var > 0.0 { max_var } else { 1.0 };

        let class_index = |c: usize| classes.binary_search(&c).expect("class seen at fit");
        let mut counts = vec![0usize; k];
        let mut theta = Array2::<f64>::zeros((k, d));
        for (row, &c) in x.axis_iter(Axis(0)).zip(y) {
            let ci = class_index(c);
            counts[ci] += 1;
            theta.row_mut(ci).zip_mut_with(&row, |t, v| *t += v);
        }
        for (ci, mut t) in theta.axis_iter_mut(Axis(0)).enumerate() {
            t /= counts[ci] as f64;
        }
        let mut var = Array2::<f64>::zeros((k, d));
        for (row, &c) in x.axis_iter(Axis(0)).zip(y) {
            let ci = class_index(c);
            for j in 0..d {
                let dv = row[j] - theta[[ci, j]];
                var[[ci, j]] += dv * dv;
            }
        }
        for (ci, mut v) in var.axis_iter_mut(Axis(0)).enumerate() {
            v.mapv_inplace(|s| s / counts[ci] as f64 + epsilon);
        }
        let priors: Vec<f64> = match &self.params.priors {
            Some(p) if p.len() != k => {
                return Err(Error::shape("priors vs training classes", k, p.len()));
            }
            Some(p) => p.clone(),
            None => counts.iter().map(|&c| c as f64 / n).collect(),
        };
        let log_norm = Array1::from_iter((0..k).map(|ci| {
            priors[ci].ln()
                - 0.5
                    * var
                        .row(ci)
                        .iter()
                        .map(|v| (2.0 * std::f64::consts::PI * v).ln())
                        .sum::<f64>()
        }));
        Ok(GaussianNbModel {
            classes,
            priors,
            theta,
            var,
            epsilon,
            log_norm,
        })
    }
}

/// A fitted Gaussian naive Bayes model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaussianNbModel {
    classes: Vec<usize>,
    priors: Vec<f64>,
    theta: Array2<f64>,
    var: Array2<f64>,
    epsilon: f64,
    /// log π_c − ½ Σ_j log(2π σ²_cj), per class.
    log_norm: Array1<f64>,
}

impl GaussianNbModel {
    /// Class means, classes × features (scikit-learn's `theta_`).
    pub fn theta(&self) -> &Array2<f64> {
        &self.theta
    }

    /// Smoothed class variances, classes × features (scikit-learn's `var_`).
    pub fn var(&self) -> &Array2<f64> {
        &self.var
    }

    /// Class priors, in the order of [`FittedClassifier::classes`].
    pub fn priors(&self) -> &[f64] {
        &self.priors
    }

    /// The variance added to every class variance.
    pub fn epsilon(&self) -> f64 {
        self.epsilon
    }

    /// A deserialized model is outside input: its arrays must fit together.
    fn check_consistent(&self) -> Result<()> {
        let k = self.classes.len();
        let d = self.theta.ncols();
        if self.theta.nrows() != k
            || self.var.dim() != (k, d)
            || self.log_norm.len() != k
            || self.priors.len() != k
        {
            return Err(Error::shape(
                "arrays of a fitted Gaussian NB (corrupt model file?)",
                format!("{k} × {d} means and variances, {k} priors and norms"),
                format!(
                    "{:?} means, {:?} variances, {} priors, {} norms",
                    self.theta.dim(),
                    self.var.dim(),
                    self.priors.len(),
                    self.log_norm.len()
                ),
            ));
        }
        Ok(())
    }

    /// Joint log-likelihood `log π_c + log p(x | c)`, samples × classes.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`], [`Error::NonFinite`].
    pub fn joint_log_likelihood(&self, x: ArrayView2<'_, f64>) -> Result<Array2<f64>> {
        self.check_consistent()?;
        check_predict_input(x, self.theta.ncols())?;
        let k = self.classes.len();
        let mut out = Array2::zeros((x.nrows(), k));
        for (row, mut o) in x.axis_iter(Axis(0)).zip(out.axis_iter_mut(Axis(0))) {
            for ci in 0..k {
                let mut s = 0.0;
                for ((xv, t), v) in row.iter().zip(self.theta.row(ci)).zip(self.var.row(ci)) {
                    let dv = xv - t;
                    s += dv * dv / v;
                }
                o[ci] = self.log_norm[ci] - 0.5 * s;
            }
        }
        Ok(out)
    }
}

#[typetag::serde(name = "gaussian_nb")]
impl FittedClassifier for GaussianNbModel {
    fn name(&self) -> &str {
        "gaussian_nb"
    }

    fn classes(&self) -> &[usize] {
        &self.classes
    }

    fn n_features(&self) -> usize {
        self.theta.ncols()
    }

    fn scores(&self, x: ArrayView2<'_, f64>) -> Result<Scores> {
        let mut jll = self.joint_log_likelihood(x)?;
        log_rows_to_proba(&mut jll);
        Ok(Scores {
            kind: ScoreKind::Probability,
            values: jll,
        })
    }
}

/// Turn each row of joint log-likelihoods into probabilities in place:
/// `p_k = exp(l_k − logsumexp(l))`. Rows whose entries are all `-∞` become uniform.
pub(crate) fn log_rows_to_proba(l: &mut Array2<f64>) {
    for mut row in l.axis_iter_mut(Axis(0)) {
        let m = row.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if m == f64::NEG_INFINITY {
            let u = 1.0 / row.len() as f64;
            row.fill(u);
            continue;
        }
        let s: f64 = row.iter().map(|v| (v - m).exp()).sum();
        let lse = m + s.ln();
        row.mapv_inplace(|v| (v - lse).exp());
    }
}

/// Register `"gaussian_nb"` (default `standardize: false`).
///
/// # Errors
/// On a duplicate name.
pub(crate) fn register(reg: &mut Registry) -> Result<()> {
    crate::preprocessing::register_classifier::<GaussianNbParams>(
        reg,
        "gaussian_nb",
        "Gaussian naive Bayes (scikit-learn's GaussianNB); params var_smoothing, priors, standardize",
        false,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::{assert_abs_diff_eq, assert_relative_eq};
    use ndarray::array;
    use proptest::prelude::*;
    use tactile_core::testkit::{ClassifierChecks, check_classifier};

    /// A model file is outside input: arrays that do not fit together are a typed error
    /// at prediction time, never a panic (or an endless walk).
    #[test]
    fn corrupt_deserialized_model_is_an_error() {
        let (x, y) = crate::test_support::two_blobs();
        let good = gnb().fit_model(x.view(), &y).unwrap();
        crate::test_support::assert_corrupt_rejected(
            &good,
            &[
                (
                    "/log_norm",
                    serde_json::json!({"v": 1, "dim": [1], "data": [0.0]}),
                ),
                (
                    "/theta",
                    serde_json::json!({"v": 1, "dim": [1, 2], "data": [0.0, 0.0]}),
                ),
            ],
            |_, _| {},
        );
    }

    fn gnb() -> GaussianNb {
        GaussianNbParams::default().check().unwrap()
    }

    #[test]
    fn params_are_validated() {
        assert!(
            GaussianNbParams {
                var_smoothing: f64::NAN,
                priors: None
            }
            .check()
            .is_err()
        );
        assert!(
            GaussianNbParams {
                var_smoothing: 0.0,
                priors: None
            }
            .check()
            .is_err()
        );
        assert!(
            GaussianNbParams {
                priors: Some(vec![-0.5, 1.5]),
                ..Default::default()
            }
            .check()
            .is_err()
        );
        assert!(
            GaussianNbParams {
                priors: Some(vec![]),
                ..Default::default()
            }
            .check()
            .is_err()
        );
    }

    #[test]
    fn priors_length_must_match_classes() {
        let m = GaussianNbParams {
            priors: Some(vec![0.2, 0.3, 0.5]),
            ..Default::default()
        }
        .check()
        .unwrap();
        assert!(matches!(
            m.fit(array![[0.0], [1.0]].view(), &[0, 1]),
            Err(Error::ShapeMismatch { .. })
        ));
    }

    #[test]
    fn all_constant_features_give_the_priors() {
        let x = array![[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]];
        let m = gnb().fit(x.view(), &[0, 1, 1]).unwrap();
        let p = m
            .predict_proba(array![[1.0, 2.0], [5.0, -3.0]].view())
            .unwrap();
        assert_abs_diff_eq!(p[[0, 0]], 1.0 / 3.0, epsilon = 1e-12);
        // far from the (zero-width) data the log-likelihood is ~-2e10 and rounding blurs the
        // priors, but the majority class still wins
        assert!(p[[1, 0]] < p[[1, 1]]);
    }

    #[test]
    fn far_away_sample_gives_finite_probabilities() {
        let x = array![[0.0], [0.1], [1.0], [1.1]];
        let m = gnb().fit(x.view(), &[0, 0, 1, 1]).unwrap();
        let p = m.predict_proba(array![[1e6], [-1e6]].view()).unwrap();
        assert!(p.iter().all(|v| v.is_finite()));
        assert_eq!(m.predict(array![[1e6], [-1e6]].view()).unwrap(), vec![1, 0]);
    }

    #[test]
    fn matches_sklearn_gaussian_nb() {
        // scikit-learn 1.9.1 (numpy 2.4):
        //   from sklearn.naive_bayes import GaussianNB
        //   X = np.array([[1.0, 2.1, 0.5], [1.3, 1.9, 0.5], [0.7, 2.6, 0.5], [2.9, 0.4, 0.5],
        //                 [3.3, 1.1, 0.5], [3.1, 0.2, 0.5], [2.0, 4.0, 0.5], [2.4, 3.1, 0.5],
        //                 [1.8, 3.7, 0.5]])
        //   y = np.array([0, 0, 0, 2, 2, 2, 5, 5, 5])
        //   T = np.array([[1.1, 2.2, 0.5], [2.5, 2.5, 0.5], [3.0, 0.9, 0.4], [0.0, 0.0, 1.0]])
        //   m = GaussianNB().fit(X, y); np.set_printoptions(precision=17)
        //   print(m.var_, m.predict_proba(T))
        let x = array![
            [1.0, 2.1, 0.5],
            [1.3, 1.9, 0.5],
            [0.7, 2.6, 0.5],
            [2.9, 0.4, 0.5],
            [3.3, 1.1, 0.5],
            [3.1, 0.2, 0.5],
            [2.0, 4.0, 0.5],
            [2.4, 3.1, 0.5],
            [1.8, 3.7, 0.5]
        ];
        let y = [0, 0, 0, 2, 2, 2, 5, 5, 5];
        let t = array![
            [1.1, 2.2, 0.5],
            [2.5, 2.5, 0.5],
            [3.0, 0.9, 0.4],
            [0.0, 0.0, 1.0]
        ];
        let m = gnb().fit_model(x.view(), &y).unwrap();
        let sk_var = array![
            [
                0.06000000166172841,
                0.0866666683283951,
                1.6617283950617286e-09
            ],
            [
                0.02666666832839505,
                0.14888889055061733,
                1.6617283950617286e-09
            ],
            [
                0.06222222388395059,
                0.14000000166172838,
                1.6617283950617286e-09
            ]
        ];
        for (a, b) in m.var().iter().zip(sk_var.iter()) {
            assert_abs_diff_eq!(*a, *b, epsilon = 1e-14);
        }
        let p = m.predict_proba(t.view()).unwrap();
        // printed by the snippet above; the off-pattern rows 3 and 4 put jll near -1e8, so
        // the tiny probabilities carry a relative rounding of ~1e-8
        let sk_proba = [
            [
                9.999995802328716e-01,
                4.284185746899218e-37,
                4.1976712882377413e-07,
            ],
            [
                1.8862745616430354e-06,
                2.0886028619568024e-06,
                0.9999960251225762,
            ],
            [2.978796166408508e-19, 1.0, 5.316562519207327e-15],
            [1.0, 1.207223389444872e-63, 4.233375234265025e-20],
        ];
        for (i, row) in sk_proba.iter().enumerate() {
            for (k, v) in row.iter().enumerate() {
                assert_relative_eq!(p[[i, k]], *v, epsilon = 1e-12, max_relative = 1e-6);
            }
        }
    }

    #[test]
    fn conforms() {
        check_classifier(&gnb(), &ClassifierChecks::default());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        #[test]
        fn probabilities_sum_to_one(d in tactile_core::strategies::tabular_dataset(3..40, 3, 3, 2)) {
            let m = gnb().fit(d.x.view(), &d.labels.y).unwrap();
            let p = m.predict_proba(d.x.view()).unwrap();
            for r in p.rows() {
                prop_assert!((r.sum() - 1.0).abs() < 1e-9);
                prop_assert!(r.iter().all(|v| *v >= 0.0));
            }
        }
    }
}
