//! Fitting ([`Svm`] as a [`Classifier`]) and the fitted one-vs-one model [`FittedSvm`].

use ndarray::{Array2, ArrayView2, Axis};
use serde::{Deserialize, Serialize};
use tactile_core::{
    Classifier, Error, FittedClassifier, Result, ScoreKind, Scores, check_fit_input,
    check_predict_input,
};

use super::hyperparams::Svm;
use super::kernel::FittedKernel;
use super::smo::{CachedQ, GramQ, QMatrix, solve};

impl Classifier for Svm {
    fn name(&self) -> &str {
        "svm"
    }

    /// Fit one binary C-SVC per pair of classes (one-vs-one, as libsvm / scikit-learn's
    /// `SVC`), each solved by SMO with second-order working-set selection.
    ///
    /// Complexity: the kernel matrix O(n²·d) once (shared by every pair), then per pair
    /// O(l) per SMO iteration for the pair's l samples.
    fn fit(&self, x: ArrayView2<'_, f64>, y: &[usize]) -> Result<Box<dyn FittedClassifier>> {
        Ok(Box::new(self.fit_svm(x, y)?))
    }
}

impl Svm {
    /// [`Classifier::fit`] with the concrete model type (support vectors, coefficients).
    ///
    /// ```
    /// use tactile_core::ParamGuard;
    /// use tactile_learn::svm::{Kernel, Linear, SvmParams};
    /// let x = ndarray::array![[0.0], [1.0], [3.0], [4.0]];
    /// let m = SvmParams::with_kernel(Kernel::Linear(Linear {})).check().unwrap()
    ///     .fit_svm(x.view(), &[0, 0, 1, 1]).unwrap();
    /// assert_eq!(m.n_support(), &[1, 1]); // the two inner points
    /// assert_eq!(m.predict_labels(ndarray::array![[-5.0], [9.0]].view()).unwrap(), vec![0, 1]);
    /// ```
    ///
    /// # Errors
    /// As [`Classifier::fit`].
    pub fn fit_svm(&self, x: ArrayView2<'_, f64>, y: &[usize]) -> Result<FittedSvm> {
        let classes = check_fit_input(x, y)?;
        let p = &self.params;
        let kernel = p.kernel.resolve(x);
        let n = x.nrows();
        let k = classes.len();

        // samples grouped by class, in training order within a class (libsvm's layout)
        let mut by_class: Vec<Vec<usize>> = vec![Vec::new(); k];
        for (i, label) in y.iter().enumerate() {
            if let Ok(c) = classes.binary_search(label) {
                by_class[c].push(i);
            }
        }
        // With several class pairs the full Gram matrix is computed once and shared by
        // every pair. A single pair (two classes) needs only the rows SMO touches — about
        // the support vectors on easy problems — so there the row cache is cheaper.
        let full_bytes = 8.0 * (n as f64) * (n as f64);
        let gram = (k > 2 && full_bytes <= p.cache_mb * 1e6).then(|| kernel.matrix(x, x));

        let n_pairs = k * (k - 1) / 2;
        let mut pair_alpha: Vec<(Vec<usize>, Vec<f64>)> = Vec::with_capacity(n_pairs);
        let mut rho = Vec::with_capacity(n_pairs);
        let mut n_iter = Vec::with_capacity(n_pairs);
        let mut converged = Vec::with_capacity(n_pairs);
        let mut is_sv = vec![false; n];
        for a in 0..k {
            for b in a + 1..k {
                let idx: Vec<usize> = by_class[a].iter().chain(&by_class[b]).copied().collect();
                let ys: Vec<f64> = by_class[a]
                    .iter()
                    .map(|_| 1.0)
                    .chain(by_class[b].iter().map(|_| -1.0))
                    .collect();
                let l = idx.len();
                let max_iter = p.max_iter.unwrap_or_else(|| 10_000_000usize.max(100 * l));
                let sol = match &gram {
                    Some(g) => {
                        let mut q = GramQ {
                            gram: g,
                            idx: &idx,
                            y: &ys,
                        };
                        solve(&mut q as &mut dyn QMatrix, &ys, p.c, p.tol, max_iter)
                    }
                    None => {
                        let xs = x.select(Axis(0), &idx);
                        let rows = ((p.cache_mb * 1e6) / (8.0 * l as f64)) as usize;
                        let mut q = CachedQ::new(xs.view(), kernel, &ys, rows);
                        solve(&mut q as &mut dyn QMatrix, &ys, p.c, p.tol, max_iter)
                    }
                };
                // an overflowing kernel (features near f64::MAX) leaves NaN or infinite
                // multipliers; refuse them instead of indexing with them
                if let Some((i, &v)) = sol
                    .alpha
                    .iter()
                    .chain(std::iter::once(&sol.rho))
                    .enumerate()
                    .find(|(_, v)| !v.is_finite())
                {
                    return Err(Error::NonFinite {
                        what: format!(
                            "the SVM dual solution of classes {} vs {} (the kernel overflowed; scale the features)",
                            classes[a], classes[b]
                        ),
                        row: idx.get(i).copied().unwrap_or(i),
                        col: 0,
                        value: v,
                    });
                }
                let coef: Vec<f64> = sol.alpha.iter().zip(&ys).map(|(a, y)| a * y).collect();
                for (&g, &al) in idx.iter().zip(&sol.alpha) {
                    if al > 0.0 {
                        is_sv[g] = true;
                    }
                }
                pair_alpha.push((idx, coef));
                rho.push(sol.rho);
                n_iter.push(sol.n_iter);
                converged.push(sol.converged);
            }
        }

        // support vectors grouped by class; dense coefficient matrix n_sv × n_pairs
        let mut support = Vec::new();
        let mut n_support = vec![0usize; k];
        for (c, members) in by_class.iter().enumerate() {
            for &i in members {
                if is_sv[i] {
                    support.push(i);
                    n_support[c] += 1;
                }
            }
        }
        let mut pos = vec![usize::MAX; n];
        for (s, &i) in support.iter().enumerate() {
            pos[i] = s;
        }
        let mut dual_coef = Array2::zeros((support.len(), n_pairs));
        for (pi, (idx, coef)) in pair_alpha.iter().enumerate() {
            for (&g, &cf) in idx.iter().zip(coef) {
                if cf != 0.0 {
                    dual_coef[[pos[g], pi]] = cf;
                }
            }
        }
        Ok(FittedSvm {
            classes,
            n_features: x.ncols(),
            kernel,
            support_vectors: x.select(Axis(0), &support),
            support,
            n_support,
            dual_coef,
            intercept: rho.iter().map(|r| -r).collect(),
            n_iter,
            converged,
        })
    }
}

/// A fitted one-vs-one SVM: support vectors, per-pair dual coefficients and intercepts.
///
/// Pairs `(a, b)`, `a < b` (indices into [`FittedClassifier::classes`]), come in the order
/// `(0,1), (0,2), …, (0,k-1), (1,2), …` as in libsvm. The pair decision value is
/// `f_ab(x) = Σ_s dual_coef[s, p] · k(sv_s, x) + intercept[p]`; positive means class `a`.
///
/// Scores ([`ScoreKind::Decision`]):
/// - k > 2 classes: scikit-learn's `decision_function_shape="ovr"` transform of the pair
///   values (`_ovr_decision_function`): votes plus `s / (3 (|s| + 1))` with `s` the summed
///   pair confidences, so the integer part counts the pair wins;
/// - k = 2: two columns `[-f, f]` where `f = -f_01` is scikit-learn's binary
///   `decision_function` (positive means the second class).
///
/// Predictions are the libsvm vote winners (`f_ab > 0` votes for `a`, otherwise `b`; ties
/// go to the lowest class index), which is what `SVC.predict` returns; on ties they can
/// differ from the argmax of the ovr scores.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FittedSvm {
    classes: Vec<usize>,
    n_features: usize,
    kernel: FittedKernel,
    support_vectors: Array2<f64>,
    support: Vec<usize>,
    n_support: Vec<usize>,
    dual_coef: Array2<f64>,
    intercept: Vec<f64>,
    n_iter: Vec<usize>,
    converged: Vec<bool>,
}

impl FittedSvm {
    /// The resolved kernel (gamma as a number).
    pub fn kernel(&self) -> &FittedKernel {
        &self.kernel
    }

    /// Support vectors (n_sv × d), grouped by class in training order.
    pub fn support_vectors(&self) -> &Array2<f64> {
        &self.support_vectors
    }

    /// Training-row index of every support vector (scikit-learn's `support_`).
    pub fn support(&self) -> &[usize] {
        &self.support
    }

    /// Support vectors per class (scikit-learn's `n_support_`).
    pub fn n_support(&self) -> &[usize] {
        &self.n_support
    }

    /// Dense `n_sv × n_pairs` matrix of `y_i α_i` per pair (zero where a support vector is
    /// not part of a pair).
    pub fn dual_coef(&self) -> &Array2<f64> {
        &self.dual_coef
    }

    /// Per-pair intercepts `-ρ` (scikit-learn's `intercept_` for k > 2; for k = 2
    /// scikit-learn reports the negated value).
    pub fn intercept(&self) -> &[f64] {
        &self.intercept
    }

    /// SMO iterations of every pair.
    pub fn n_iter(&self) -> &[usize] {
        &self.n_iter
    }

    /// True when every pair met the tolerance before `max_iter`.
    pub fn converged(&self) -> bool {
        self.converged.iter().all(|&c| c)
    }

    /// The raw one-vs-one decision values (samples × pairs), scikit-learn's
    /// `decision_function_shape="ovo"` for k > 2.
    ///
    /// Complexity O(n · n_sv · (d + n_pairs)).
    ///
    /// # Errors
    /// [`tactile_core::Error::ShapeMismatch`], [`tactile_core::Error::NonFinite`].
    pub fn decision_ovo(&self, x: ArrayView2<'_, f64>) -> Result<Array2<f64>> {
        check_predict_input(x, self.n_features)?;
        self.check_consistent()?;
        let n_pairs = self.intercept.len();
        if x.nrows() == 0 {
            return Ok(Array2::zeros((0, n_pairs)));
        }
        let kx = self.kernel.matrix(x, self.support_vectors.view());
        let mut dec = kx.dot(&self.dual_coef);
        for mut row in dec.rows_mut() {
            for (v, b) in row.iter_mut().zip(&self.intercept) {
                *v += b;
            }
        }
        Ok(dec)
    }

    /// A deserialized model is outside input: check that its arrays fit together before
    /// they meet a matrix product (which would panic on a mismatch).
    fn check_consistent(&self) -> Result<()> {
        let k = self.classes.len();
        let n_pairs = k * k.saturating_sub(1) / 2;
        let what = "arrays of a fitted SVM (corrupt model file?)";
        if k < 2 || self.intercept.len() != n_pairs || self.dual_coef.ncols() != n_pairs {
            return Err(tactile_core::Error::shape(
                what,
                format!("{n_pairs} pairs for {k} classes"),
                format!(
                    "{} intercepts, {} coefficient columns",
                    self.intercept.len(),
                    self.dual_coef.ncols()
                ),
            ));
        }
        if self.support_vectors.ncols() != self.n_features
            || self.support_vectors.nrows() != self.dual_coef.nrows()
        {
            return Err(tactile_core::Error::shape(
                what,
                format!("{} × {}", self.dual_coef.nrows(), self.n_features),
                format!(
                    "{} × {} support vectors",
                    self.support_vectors.nrows(),
                    self.support_vectors.ncols()
                ),
            ));
        }
        Ok(())
    }

    /// libsvm's vote winners as class indices (into `classes()`).
    fn votes_to_index(&self, dec: &Array2<f64>) -> Vec<usize> {
        let k = self.classes.len();
        let mut out = Vec::with_capacity(dec.nrows());
        let mut votes = vec![0usize; k];
        for row in dec.rows() {
            votes.iter_mut().for_each(|v| *v = 0);
            let mut p = 0;
            for a in 0..k {
                for b in a + 1..k {
                    if row[p] > 0.0 {
                        votes[a] += 1;
                    } else {
                        votes[b] += 1;
                    }
                    p += 1;
                }
            }
            let mut best = 0;
            for (c, &v) in votes.iter().enumerate() {
                if v > votes[best] {
                    best = c;
                }
            }
            out.push(best);
        }
        out
    }

    /// Predicted labels by one-vs-one voting (see the type docs).
    ///
    /// # Errors
    /// As [`Self::decision_ovo`].
    pub fn predict_labels(&self, x: ArrayView2<'_, f64>) -> Result<Vec<usize>> {
        let dec = self.decision_ovo(x)?;
        Ok(self
            .votes_to_index(&dec)
            .into_iter()
            .map(|c| self.classes[c])
            .collect())
    }
}

/// scikit-learn's `_ovr_decision_function(dec < 0, -dec, k)`.
fn ovr_decision(dec: &Array2<f64>, k: usize) -> Array2<f64> {
    let mut out = Array2::zeros((dec.nrows(), k));
    let mut conf = vec![0.0; k];
    for (row, mut o) in dec.rows().into_iter().zip(out.rows_mut()) {
        conf.iter_mut().for_each(|v| *v = 0.0);
        let mut p = 0;
        for a in 0..k {
            for b in a + 1..k {
                let d = row[p];
                conf[a] += d;
                conf[b] -= d;
                if d < 0.0 {
                    o[b] += 1.0;
                } else {
                    o[a] += 1.0;
                }
                p += 1;
            }
        }
        for (v, s) in o.iter_mut().zip(&conf) {
            *v += s / (3.0 * (s.abs() + 1.0));
        }
    }
    out
}

#[typetag::serde(name = "svm")]
impl FittedClassifier for FittedSvm {
    fn name(&self) -> &str {
        "svm"
    }

    fn classes(&self) -> &[usize] {
        &self.classes
    }

    fn n_features(&self) -> usize {
        self.n_features
    }

    /// Decision values (see [`FittedSvm`]): sklearn's ovr transform for k > 2, `[-f, f]`
    /// for two classes.
    fn scores(&self, x: ArrayView2<'_, f64>) -> Result<Scores> {
        let dec = self.decision_ovo(x)?;
        let k = self.classes.len();
        let values = if k == 2 {
            let mut v = Array2::zeros((dec.nrows(), 2));
            for (i, d) in dec.column(0).iter().enumerate() {
                v[[i, 0]] = *d;
                v[[i, 1]] = -*d;
            }
            v
        } else {
            ovr_decision(&dec, k)
        };
        Ok(Scores {
            kind: ScoreKind::Decision,
            values,
        })
    }

    fn predict(&self, x: ArrayView2<'_, f64>) -> Result<Vec<usize>> {
        self.predict_labels(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preprocessing::Standardized;
    use crate::svm::{Gamma, Kernel, Linear, Rbf, SvmParams};
    use approx::assert_abs_diff_eq;
    use ndarray::array;
    use tactile_core::testkit::{ClassifierChecks, check_classifier};
    use tactile_core::{Error, ParamGuard};

    fn rbf() -> Svm {
        SvmParams::default().check().unwrap()
    }

    fn linear() -> Svm {
        SvmParams::with_kernel(Kernel::Linear(Linear {}))
            .check()
            .unwrap()
    }

    /// The golden data set, built by formula so Python and Rust agree without a file:
    /// `X[i, j] = 1.5 sin(0.37 i (j+1) + 1.7 j + 0.3) + 0.8 y_i off_j`, `y_i = i mod k`,
    /// `off = (1.0, -0.5, 0.3)`; test rows `T = 0.9 X[:6] + 0.1`.
    fn golden_data(n: usize, k: usize) -> (Array2<f64>, Vec<usize>, Array2<f64>) {
        let off = [1.0, -0.5, 0.3];
        let y: Vec<usize> = (0..n).map(|i| i % k).collect();
        let x = Array2::from_shape_fn((n, 3), |(i, j)| {
            1.5 * (0.37 * (i * (j + 1)) as f64 + 1.7 * j as f64 + 0.3).sin()
                + 0.8 * y[i] as f64 * off[j]
        });
        let t = x
            .slice_axis(Axis(0), ndarray::Slice::from(0..6))
            .mapv(|v| 0.9 * v + 0.1);
        (x, y, t)
    }

    // --- edge cases first

    #[test]
    fn bad_input_is_a_typed_error() {
        let m = rbf();
        assert!(matches!(
            m.fit_svm(Array2::zeros((0, 2)).view(), &[]),
            Err(Error::Empty { .. })
        ));
        assert!(matches!(
            m.fit_svm(array![[1.0], [2.0]].view(), &[0]),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(matches!(
            m.fit_svm(array![[1.0], [f64::NAN]].view(), &[0, 1]),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            m.fit_svm(array![[1.0], [2.0]].view(), &[3, 3]),
            Err(Error::OneClass { .. })
        ));
    }

    #[test]
    fn one_sample_per_class_separates_them() {
        let x = array![[0.0, 1.0], [2.0, 1.0]];
        for m in [rbf(), linear()] {
            let f = m.fit_svm(x.view(), &[4, 7]).unwrap();
            assert_eq!(f.predict_labels(x.view()).unwrap(), vec![4, 7]);
            assert_eq!(f.n_support(), &[1, 1]);
            assert!(f.converged());
        }
    }

    #[test]
    fn constant_features_fit_without_panic() {
        // every kernel value is equal: the decision is the sign of the intercept only
        let x = Array2::from_elem((6, 2), 3.0);
        let f = rbf().fit_svm(x.view(), &[0, 1, 1, 0, 1, 1]).unwrap();
        assert_eq!(f.kernel(), &FittedKernel::Rbf { gamma: 1.0 });
        let s = f.scores(x.view()).unwrap();
        assert!(s.values.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn empty_prediction_matrix_gives_empty_scores() {
        let (x, y, _) = golden_data(36, 3);
        let f = rbf().fit_svm(x.view(), &y).unwrap();
        assert_eq!(
            f.decision_ovo(Array2::zeros((0, 3)).view()).unwrap().dim(),
            (0, 3)
        );
        assert!(
            f.predict_labels(Array2::zeros((0, 3)).view())
                .unwrap()
                .is_empty()
        );
    }

    #[test]
    fn conforms_to_the_classifier_contract() {
        check_classifier(&rbf(), &ClassifierChecks::default());
        check_classifier(&linear(), &ClassifierChecks::default());
        check_classifier(&Standardized::new(rbf()), &ClassifierChecks::default());
        check_classifier(&Standardized::new(linear()), &ClassifierChecks::default());
    }

    #[test]
    fn row_cache_gives_the_same_model_as_the_full_gram() {
        let (x, y, t) = golden_data(36, 3);
        let full = rbf().fit_svm(x.view(), &y).unwrap();
        // 36² · 8 bytes = 10 kB > 1 kB: forces the row cache (capacity 3 rows of 24)
        let tiny = SvmParams {
            cache_mb: 0.001,
            ..SvmParams::default()
        }
        .check()
        .unwrap()
        .fit_svm(x.view(), &y)
        .unwrap();
        assert_eq!(full.support(), tiny.support());
        let (a, b) = (
            full.decision_ovo(t.view()).unwrap(),
            tiny.decision_ovo(t.view()).unwrap(),
        );
        for (p, q) in a.iter().zip(&b) {
            assert_abs_diff_eq!(p, q, epsilon = 1e-10);
        }
    }

    // --- goldens against scikit-learn 1.9.1 (libsvm 3.x inside):
    //
    // import numpy as np; from sklearn.svm import SVC
    // def data(n, k):
    //     i = np.arange(n)[:, None]; j = np.arange(3)[None, :]
    //     y = np.arange(n) % k; off = np.array([1.0, -0.5, 0.3])
    //     X = 1.5*np.sin(0.37*i*(j+1) + 1.7*j + 0.3) + 0.8*y[:, None]*off[None, :]
    //     return X, y
    // for k in (3, 2):
    //     X, y = data(36 if k == 3 else 24, k); T = X[:6]*0.9 + 0.1
    //     for kern in ("rbf", "linear"):
    //         m = SVC(kernel=kern, C=1.0, gamma="scale").fit(X, y)
    //         print(m.n_support_, m.intercept_, m.decision_function(T), m.predict(X))
    //         if k > 2: m.decision_function_shape = "ovo"; print(m.decision_function(T))

    const PRED3_RBF: [usize; 36] = [
        0, 1, 2, 2, 2, 2, 0, 1, 2, 0, 1, 1, 0, 1, 1, 0, 1, 2, 0, 2, 2, 2, 2, 2, 0, 1, 2, 0, 1, 2,
        0, 1, 2, 0, 1, 2,
    ];
    const PRED3_LIN: [usize; 36] = [
        0, 1, 2, 2, 2, 2, 1, 1, 1, 0, 1, 1, 0, 1, 2, 0, 1, 2, 0, 2, 2, 2, 2, 2, 0, 0, 1, 0, 1, 1,
        0, 1, 2, 0, 1, 2,
    ];

    fn assert_close(got: &Array2<f64>, want: &Array2<f64>, tol: f64) {
        assert_eq!(got.dim(), want.dim());
        for (g, w) in got.iter().zip(want) {
            assert_abs_diff_eq!(g, w, epsilon = tol);
        }
    }

    #[test]
    fn golden_rbf_three_classes() {
        let (x, y, t) = golden_data(36, 3);
        let f = rbf().fit_svm(x.view(), &y).unwrap();
        assert_eq!(f.n_support(), &[12, 12, 11]);
        let want_b = [
            0.25765739055350423,
            -0.07144160097467823,
            -0.11238547499278462,
        ];
        for (g, w) in f.intercept().iter().zip(want_b) {
            assert_abs_diff_eq!(*g, w, epsilon = 2e-3);
        }
        let ovo = array![
            [0.49373025630887857, 0.901796397529848, 1.361797940191028],
            [-0.6885673086462533, -0.2506981124843415, 0.3553726589084546],
            [-0.8859267754703533, -1.232299694878019, -1.0235615200102277],
            [-0.8896099647621849, -1.131764036152777, -0.6410712679420331],
            [-0.416751055431265, -0.8143689279878995, -0.861526219292474],
            [-0.6995028355530043, -1.080102670171833, -1.016167992283712]
        ];
        assert_close(&f.decision_ovo(t.view()).unwrap(), &ovo, 2e-3);
        let ovr = array![
            [2.1941850868301347, 1.1548958301264836, -0.23119645636898736],
            [-0.16144694289844408, 2.1702496133490716, 0.9684146651268014],
            [-0.22643496129299434, 0.9596722512210947, 2.2309538670928553],
            [-0.22300825168756883, 1.0663545571189594, 2.21311943788809],
            [-0.1839315370110647, 0.8973830727007301, 2.2087644264865482],
            [-0.2134122392619608, 0.9198315139547981, 2.2256769396674843]
        ];
        assert_close(&f.scores(t.view()).unwrap().values, &ovr, 1e-3);
        assert_eq!(f.predict_labels(x.view()).unwrap(), PRED3_RBF);
        assert_eq!(f.predict_labels(t.view()).unwrap(), vec![0, 1, 2, 2, 2, 2]);
    }

    #[test]
    fn golden_linear_three_classes() {
        let (x, y, t) = golden_data(36, 3);
        let f = linear().fit_svm(x.view(), &y).unwrap();
        assert_eq!(f.n_support(), &[10, 12, 9]);
        let want_b = [0.20392160130562748, 0.4599108615553731, 1.2691774741479023];
        for (g, w) in f.intercept().iter().zip(want_b) {
            assert_abs_diff_eq!(*g, w, epsilon = 5e-3);
        }
        let ovo = array![
            [0.7203270365867562, 1.1953124488569213, 1.7877342225354824],
            [
                -0.9370837786640678,
                -0.33992203670078003,
                0.26066150424542656
            ],
            [
                -3.0401505324217406,
                -2.4756233943106962,
                -1.7326111589233184
            ],
            [-2.094950175036588, -1.79243017026499, -0.8977132367885448],
            [
                -3.2171723993744723,
                -2.8945072357041846,
                -1.9580076886762487
            ],
            [-3.3745703707894683, -2.893324074909395, -2.069842439864737]
        ];
        assert_close(&f.decision_ovo(t.view()).unwrap(), &ovo, 5e-3);
        let ovr = array![
            [2.219007356134335, 1.1721007829200156, -0.24964530232745868],
            [-0.18694225647087798, 2.1816627389630665, 1.0244798884890296],
            [-0.2821754299005948, 1.1888793157067685, 2.2693321195004517],
            [-0.26513047008497187, 1.1816276490118622, 2.243002607243886],
            [-0.2864620806282547, 1.185786174972174, 2.276377761644873],
            [-0.28746952286885974, 1.188703102206838, 2.2774346203747937]
        ];
        assert_close(&f.scores(t.view()).unwrap().values, &ovr, 1e-3);
        // training row 11 sits on the (1, 2) boundary: scikit-learn's f_12 = 1.78e-4, below
        // the solver tolerance, so either side is a correct solution; every other row agrees.
        let pred = f.predict_labels(x.view()).unwrap();
        for (i, (p, w)) in pred.iter().zip(PRED3_LIN).enumerate() {
            if i == 11 {
                assert!(*p == 1 || *p == 2);
            } else {
                assert_eq!(*p, w, "row {i}");
            }
        }
        let f11 = f
            .decision_ovo(x.slice_axis(Axis(0), ndarray::Slice::from(11..12)))
            .unwrap();
        assert_abs_diff_eq!(f11[[0, 2]], 1.78226566e-04, epsilon = 5e-3);
    }

    #[test]
    fn golden_binary_rbf_and_linear() {
        let (x, y, t) = golden_data(24, 2);
        let cases = [
            (
                rbf(),
                [12, 12],
                0.2562582354179644,
                [
                    -0.5564128447146066,
                    0.8874487597985237,
                    0.36359314847366314,
                    0.8869247273032304,
                    0.33229125739910315,
                    0.7462263655546175,
                ],
                vec![
                    0, 1, 1, 1, 1, 1, 1, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 1, 1, 1, 1, 1, 1,
                ],
            ),
            (
                linear(),
                [10, 10],
                -0.5257253274762134,
                [
                    -0.5128147792583241,
                    0.47402188290126135,
                    0.34977446777518384,
                    1.0746180753411934,
                    0.5611776430252989,
                    0.8782643825990187,
                ],
                vec![
                    0, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 1, 1, 1, 1, 1,
                ],
            ),
        ];
        for (m, nsv, sk_intercept, sk_dec, pred) in cases {
            let f = m.fit_svm(x.view(), &y).unwrap();
            assert_eq!(f.n_support(), &nsv);
            // scikit-learn negates the binary intercept and decision
            assert_abs_diff_eq!(f.intercept()[0], -sk_intercept, epsilon = 5e-3);
            let s = f.scores(t.view()).unwrap().values;
            for (i, w) in sk_dec.iter().enumerate() {
                assert_abs_diff_eq!(s[[i, 1]], *w, epsilon = 2e-3);
                assert_abs_diff_eq!(s[[i, 0]], -*w, epsilon = 2e-3);
            }
            assert_eq!(f.predict_labels(x.view()).unwrap(), pred);
        }
    }

    // --- goldens on the synthetic 400 × 40, 10-class data (`synthetic::make_synthetic`,
    // dumped by `SVM_MLP_DUMP_CSV=synth.csv cargo bench --bench svm_mlp`), scikit-learn 1.9.1:
    //
    // d = np.loadtxt("synth.csv", delimiter=",", skiprows=1); X, y = d[:, :-1], d[:, -1].astype(int)
    // for kern in ("rbf", "linear"):
    //     m = make_pipeline(StandardScaler(), SVC(kernel=kern, C=1.0, gamma="scale")).fit(X[:300], y[:300])
    //     print(m[-1].n_support_, m.predict(X[300:]), m.decision_function(X[300:303]))

    const SYNTH_PRED_RBF: [usize; 100] = [
        4, 9, 9, 7, 4, 5, 0, 9, 5, 5, 3, 8, 4, 2, 1, 1, 5, 6, 8, 2, 7, 9, 1, 0, 2, 2, 8, 9, 9, 2,
        2, 8, 7, 1, 2, 9, 4, 0, 5, 1, 3, 3, 3, 0, 5, 5, 8, 3, 4, 6, 8, 0, 8, 6, 4, 5, 1, 7, 5, 3,
        0, 9, 8, 2, 0, 5, 0, 6, 2, 7, 2, 5, 4, 3, 6, 8, 3, 1, 0, 4, 0, 5, 2, 3, 0, 4, 6, 2, 9, 7,
        7, 9, 7, 2, 7, 9, 0, 1, 7, 4,
    ];
    const SYNTH_PRED_LIN: [usize; 100] = [
        4, 9, 9, 7, 4, 5, 0, 9, 5, 5, 3, 8, 4, 2, 1, 2, 5, 6, 8, 2, 7, 9, 1, 0, 2, 2, 8, 9, 9, 2,
        2, 8, 7, 1, 2, 9, 4, 0, 5, 1, 3, 3, 3, 0, 5, 2, 8, 3, 4, 6, 8, 0, 8, 6, 4, 5, 1, 7, 5, 3,
        0, 9, 8, 2, 0, 5, 0, 6, 2, 7, 2, 5, 4, 3, 6, 8, 3, 1, 0, 4, 0, 5, 2, 3, 0, 4, 6, 2, 9, 7,
        7, 9, 7, 2, 7, 9, 0, 1, 7, 4,
    ];

    #[test]
    fn golden_synthetic_ten_classes() {
        use crate::preprocessing::StandardScaler;
        let (x, y) = crate::synthetic::make_synthetic(400, 40, 10, 0);
        let (xtr, xte) = x.view().split_at(Axis(0), 300);
        let scaler = StandardScaler::fit(xtr).unwrap();
        let (ztr, zte) = (
            scaler.transform(xtr).unwrap(),
            scaler.transform(xte).unwrap(),
        );
        let rbf_dec = array![
            [
                8.23559067908854,
                1.767480167749591,
                4.899671792400557,
                -0.2506708222350925,
                9.286282523867818,
                6.100714834433575,
                7.195725515485877,
                2.781531263059566,
                3.8592574008708787,
                0.7797404838221801
            ],
            [
                0.7569431762055524,
                4.920756596533302,
                8.234054358162723,
                1.7532259271693134,
                -0.2733468994956919,
                7.15568464948009,
                2.8364451240284727,
                6.201242693412215,
                3.867969843888482,
                9.293045347349446
            ],
            [
                2.774377331330299,
                4.842623042724489,
                7.236731747409803,
                -0.2597461548254277,
                0.7735756134966256,
                8.251973358936496,
                1.7808730402444564,
                5.8732905799482005,
                3.7897088169737527,
                9.293318398863049
            ]
        ];
        let lin_dec = array![
            [
                8.294035554414497,
                0.7073138153642815,
                5.095360241439572,
                -0.29806953305606154,
                9.308479905752554,
                7.229650417451622,
                6.245106230873291,
                2.72184724157592,
                2.838831746094356,
                2.7382301897116337
            ],
            [
                0.7204489303881613,
                4.789417348362679,
                7.2784503459678485,
                1.7231640172805607,
                -0.3011961892773126,
                7.251115198107123,
                3.774555732522004,
                6.260317966771246,
                3.864646482583016,
                9.308206047801631
            ],
            [
                2.745901751168484,
                2.7593403666294236,
                7.26888028282347,
                0.7111475768109513,
                1.7374255069133595,
                8.29081485282343,
                1.7352054854457175,
                6.059990141070548,
                3.7584549044695734,
                9.30617229152468
            ]
        ];
        let cases = [
            (
                rbf(),
                vec![27, 32, 27, 30, 28, 28, 32, 30, 30, 26],
                SYNTH_PRED_RBF,
                rbf_dec,
            ),
            (
                linear(),
                vec![22, 28, 23, 24, 24, 27, 28, 25, 26, 23],
                SYNTH_PRED_LIN,
                lin_dec,
            ),
        ];
        for (m, nsv, pred, dec) in cases {
            let f = m.fit_svm(ztr.view(), &y[..300]).unwrap();
            assert!(f.converged());
            assert_eq!(f.n_support(), nsv.as_slice());
            assert_eq!(f.predict_labels(zte.view()).unwrap(), pred);
            let s = f
                .scores(zte.slice_axis(Axis(0), ndarray::Slice::from(0..3)))
                .unwrap();
            assert_close(&s.values, &dec, 1e-3);
        }
    }

    #[test]
    fn golden_polynomial_three_classes() {
        // m = SVC(kernel="poly", degree=3, coef0=1.0, C=1.0, gamma="scale",
        //         decision_function_shape="ovo").fit(X, y)   # data(36, 3) as above
        // m.n_support_ -> [9 12 10]; m._gamma -> 0.21428987788210346
        let (x, y, t) = golden_data(36, 3);
        let f = SvmParams::with_kernel(Kernel::Polynomial(crate::svm::Polynomial {
            degree: 3,
            gamma: Gamma::Scale,
            coef0: 1.0,
        }))
        .check()
        .unwrap()
        .fit_svm(x.view(), &y)
        .unwrap();
        match f.kernel() {
            FittedKernel::Polynomial { gamma, .. } => {
                assert_abs_diff_eq!(*gamma, 0.21428987788210346, epsilon = 1e-14)
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(f.n_support(), &[9, 12, 10]);
        let ovo = array![
            [0.6325852889485055, 1.103465470520077, 2.2255515280935114],
            [-1.124578942623049, 0.16122109888961933, 0.900249934978985],
            [
                -2.3532297225644467,
                -1.5965656368611358,
                -1.4695332415558626
            ],
            [-1.221202397853557, -0.5429486568780716, 0.15382008507536704],
            [
                -1.1734284692318677,
                -0.6181729852837877,
                -0.4590732809230089
            ],
            [
                -1.8288461913186045,
                -1.4363727112900997,
                -1.2619934683960197
            ]
        ];
        assert_close(&f.decision_ovo(t.view()).unwrap(), &ovo, 5e-3);
        let want = [
            0, 1, 2, 1, 2, 2, 0, 1, 2, 0, 1, 1, 0, 1, 1, 0, 1, 2, 0, 2, 2, 1, 2, 2, 0, 1, 2, 0, 1,
            2, 0, 1, 2, 0, 1, 2,
        ];
        assert_eq!(f.predict_labels(x.view()).unwrap(), want);
    }

    #[test]
    fn gamma_value_and_auto_are_used() {
        let (x, y, _) = golden_data(36, 3);
        let auto = SvmParams::with_kernel(Kernel::Rbf(Rbf { gamma: Gamma::Auto }))
            .check()
            .unwrap()
            .fit_svm(x.view(), &y)
            .unwrap();
        assert_eq!(auto.kernel(), &FittedKernel::Rbf { gamma: 1.0 / 3.0 });
    }

    #[test]
    fn ovr_transform_matches_hand_computation() {
        // 3 classes, pair values (0,1) = 0.5, (0,2) = -1, (1,2) = 2
        let dec = array![[0.5, -1.0, 2.0]];
        let o = ovr_decision(&dec, 3);
        let conf = [0.5 - 1.0, -0.5 + 2.0, 1.0 - 2.0];
        let votes = [1.0, 1.0, 1.0]; // 0 beats 1, 2 beats 0, 1 beats 2
        for c in 0..3 {
            let s: f64 = conf[c];
            assert_abs_diff_eq!(
                o[[0, c]],
                votes[c] + s / (3.0 * (s.abs() + 1.0)),
                epsilon = 1e-15
            );
        }
    }

    #[test]
    fn corrupt_deserialized_model_is_an_error() {
        let (x, y, t) = golden_data(36, 3);
        let f = rbf().fit_svm(x.view(), &y).unwrap();
        let mut json = serde_json::to_value(&f).unwrap();
        json["intercept"] = serde_json::json!([0.0]);
        let bad: FittedSvm = serde_json::from_value(json).unwrap();
        assert!(matches!(
            bad.scores(t.view()),
            Err(Error::ShapeMismatch { .. })
        ));
    }

    #[test]
    fn vote_ties_go_to_the_lowest_class() {
        // a cyclic 3-class vote: 0 beats 1, 1 beats 2, 2 beats 0 → one vote each → class 0
        let (x, y, _) = golden_data(36, 3);
        let f = rbf().fit_svm(x.view(), &y).unwrap();
        assert_eq!(f.votes_to_index(&array![[1.0, -1.0, 1.0]]), vec![0]);
        assert_eq!(f.votes_to_index(&array![[-1.0, 1.0, -1.0]]), vec![0]);
    }
}
