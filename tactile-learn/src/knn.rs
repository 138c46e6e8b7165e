//! k-nearest-neighbour classification (paper 1, section 3.4.4; paper 4, section 2.4.1,
//! `k = 5` with the Euclidean distance), by brute force like scikit-learn's
//! `KNeighborsClassifier(algorithm="brute")`.
//!
//! The distance is a strategy: [`Euclidean`], or [`Mahalanobis`] with the covariance
//! estimated on the training rows (implemented by whitening: `d(a, b) = ‖W (a − b)‖` with
//! `Wᵀ W = Σ⁺`, the pseudo-inverse, so a constant or collinear feature is handled).
//!
//! Neighbours are ranked by `(distance, training index)`: between equally distant training
//! samples the one that came first in the training matrix wins, the stable order of
//! scikit-learn's brute force. Class probabilities are the (optionally distance-weighted)
//! vote fractions of the `k` neighbours; `predict` takes the first class on a tied vote, as
//! scikit-learn does.
//!
//! Complexity: fit O(n·d) (plus O(n·d² + d³) for Mahalanobis); prediction O(m·n·d) for `m`
//! queries, with an O(n) partial selection per query. From 16 features on, the O(m·n·d)
//! part is one matrix product (faer), which only pre-selects candidates: the reported
//! neighbours and distances are always the exact ones (see `KnnModel::kneighbors`). Brute
//! force is the right choice at the sizes of these papers (n ≤ ~10⁴); a k-d tree only pays
//! off in low dimension with much more data.

use nalgebra::{DMatrix, SymmetricEigen};
use ndarray::{Array2, ArrayView1, ArrayView2, Axis, CowArray, Ix2, Slice};
use serde::{Deserialize, Serialize};
use tactile_core::{
    Classifier, Error, FittedClassifier, ParamGuard, Registry, Result, ScoreKind, Scores,
    check_fit_input, check_predict_input,
};

use crate::linalg::gemm;

/// Plain Euclidean distance `‖a − b‖₂`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Euclidean;

/// Mahalanobis distance `√((a − b)ᵀ Σ⁻¹ (a − b))` with `Σ` the sample covariance (`ddof =
/// 1`, numpy's `np.cov`) of the training rows, plus `ridge · I`.
///
/// With `ridge = 0` (default) a singular `Σ` (a constant feature, collinear features, fewer
/// samples than features) uses the Moore–Penrose pseudo-inverse: eigenvalues below
/// `d · ε · λ_max` are dropped, so directions without variance do not count.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Mahalanobis {
    /// Added to the covariance diagonal before inversion (≥ 0).
    pub ridge: f64,
}

/// The distance strategy of [`KnnParams`] (in configs: `{"kind": "euclidean"}` or
/// `{"kind": "mahalanobis", "ridge": 0.0}`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Distance {
    /// [`Euclidean`].
    Euclidean(Euclidean),
    /// [`Mahalanobis`].
    Mahalanobis(Mahalanobis),
}

impl Default for Distance {
    fn default() -> Self {
        Distance::Euclidean(Euclidean)
    }
}

impl From<Euclidean> for Distance {
    fn from(d: Euclidean) -> Self {
        Distance::Euclidean(d)
    }
}

impl From<Mahalanobis> for Distance {
    fn from(d: Mahalanobis) -> Self {
        Distance::Mahalanobis(d)
    }
}

/// How the `k` neighbours vote.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Weights {
    /// Every neighbour counts once (default; scikit-learn's `"uniform"`).
    #[default]
    Uniform,
    /// A neighbour counts `1 / distance`; neighbours at distance 0 take the whole vote
    /// (scikit-learn's `"distance"`).
    Distance,
}

/// Unchecked parameters of [`Knn`].
///
/// ```
/// use tactile_core::ParamGuard;
/// use tactile_learn::knn::{KnnParams, Mahalanobis};
/// assert!(KnnParams::default().check().is_ok());
/// assert!(KnnParams { k: 0, ..KnnParams::default() }.check().is_err());
/// let p = KnnParams { distance: Mahalanobis { ridge: -1.0 }.into(), ..KnnParams::default() };
/// assert!(p.check().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KnnParams {
    /// Number of neighbours (default 5, as in both papers); at most the training size.
    pub k: usize,
    /// Distance strategy (default [`Euclidean`]).
    pub distance: Distance,
    /// Vote weighting (default [`Weights::Uniform`]).
    pub weights: Weights,
}

impl Default for KnnParams {
    fn default() -> Self {
        Self {
            k: 5,
            distance: Distance::default(),
            weights: Weights::default(),
        }
    }
}

impl ParamGuard for KnnParams {
    type Checked = Knn;

    fn check(self) -> Result<Knn> {
        if self.k == 0 {
            return Err(Error::param("k", 0, "k must be at least 1"));
        }
        if let Distance::Mahalanobis(m) = self.distance
            && !(m.ridge.is_finite() && m.ridge >= 0.0)
        {
            return Err(Error::param(
                "distance.ridge",
                m.ridge,
                "must be a finite number >= 0",
            ));
        }
        Ok(Knn { params: self })
    }
}

/// Validated k-nearest-neighbour classifier; [`Classifier::fit`] gives a [`KnnModel`].
///
/// ```
/// use ndarray::array;
/// use tactile_core::{Classifier, ParamGuard};
/// use tactile_learn::knn::KnnParams;
/// let x = array![[0.0], [0.1], [0.2], [1.0], [1.1]];
/// let knn = KnnParams { k: 3, ..KnnParams::default() }.check().unwrap();
/// let m = knn.fit(x.view(), &[0, 0, 0, 1, 1]).unwrap();
/// let p = m.predict_proba(array![[0.9]].view()).unwrap();
/// assert_eq!(p.row(0).to_vec(), vec![1.0 / 3.0, 2.0 / 3.0]);
/// assert!(knn.fit(x.slice(ndarray::s![..2, ..]), &[0, 1]).is_err()); // k = 3 > n = 2
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Knn {
    params: KnnParams,
}

impl Knn {
    /// The checked parameters.
    pub fn params(&self) -> &KnnParams {
        &self.params
    }

    /// [`Classifier::fit`] with the concrete model type.
    ///
    /// # Errors
    /// As [`Classifier::fit`]; [`Error::InvalidParam`] when `k` exceeds the number of
    /// training samples.
    pub fn fit_model(&self, x: ArrayView2<'_, f64>, y: &[usize]) -> Result<KnnModel> {
        let classes = check_fit_input(x, y)?;
        let n = x.nrows();
        if self.params.k > n {
            return Err(Error::param(
                "k",
                self.params.k,
                format!("k must not exceed the number of training samples (n = {n})"),
            ));
        }
        let y_index = y
            .iter()
            .map(|c| classes.binary_search(c).expect("class seen at fit"))
            .collect();
        let whitening = match self.params.distance {
            Distance::Euclidean(_) => None,
            Distance::Mahalanobis(m) => Some(whitening_matrix(x, m.ridge)),
        };
        let train = match &whitening {
            None => x.to_owned(),
            Some(w) => x.dot(&w.t()),
        };
        Ok(KnnModel {
            classes,
            n_features: x.ncols(),
            k: self.params.k,
            weights: self.params.weights,
            whitening,
            train,
            y_index,
        })
    }
}

/// `W` (r × d) with `Wᵀ W = (Σ + ridge·I)⁺`, `Σ` the `ddof = 1` covariance of `x`'s rows.
fn whitening_matrix(x: ArrayView2<'_, f64>, ridge: f64) -> Array2<f64> {
    let (n, d) = x.dim();
    let mean = x.mean_axis(Axis(0)).expect("non-empty");
    let centred = &x - &mean;
    let denom = if n > 1 { (n - 1) as f64 } else { 1.0 };
    let cov = centred.t().dot(&centred) / denom;
    let mut m = DMatrix::from_fn(d, d, |i, j| cov[[i, j]]);
    for i in 0..d {
        m[(i, i)] += ridge;
    }
    let eig = SymmetricEigen::new(m);
    let lmax = eig.eigenvalues.iter().copied().fold(0.0, f64::max);
    let tol = d as f64 * f64::EPSILON * lmax;
    let kept: Vec<usize> = (0..d).filter(|&i| eig.eigenvalues[i] > tol).collect();
    let mut w = Array2::zeros((kept.len(), d));
    for (r, &i) in kept.iter().enumerate() {
        let s = eig.eigenvalues[i].sqrt();
        for j in 0..d {
            w[[r, j]] = eig.eigenvectors[(j, i)] / s;
        }
    }
    w
}

impl Classifier for Knn {
    fn name(&self) -> &str {
        "knn"
    }

    fn fit(&self, x: ArrayView2<'_, f64>, y: &[usize]) -> Result<Box<dyn FittedClassifier>> {
        Ok(Box::new(self.fit_model(x, y)?))
    }
}

/// A fitted kNN model: the (whitened, for Mahalanobis) training rows and their classes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KnnModel {
    classes: Vec<usize>,
    n_features: usize,
    k: usize,
    weights: Weights,
    whitening: Option<Array2<f64>>,
    train: Array2<f64>,
    /// Column of `classes` for each training row.
    y_index: Vec<usize>,
}

impl KnnModel {
    /// The `k` nearest training rows of each query: `(training index, distance)`, nearest
    /// first, ties in training order. Distances are the exact `sqrt(Σ (a − b)²)`: with 16
    /// or more features a matrix product (`‖q‖² + ‖t‖² − 2 q·t`, as scikit-learn computes
    /// them) first narrows the candidates within a proven rounding bound, so the result is
    /// the same as measuring every training row.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`], [`Error::NonFinite`].
    pub fn kneighbors(&self, x: ArrayView2<'_, f64>) -> Result<Vec<Vec<(usize, f64)>>> {
        self.check_consistent()?;
        check_predict_input(x, self.n_features)?;
        let q = self.queries(x);
        let mut out = Vec::with_capacity(q.nrows());
        self.for_each_nearest(q.view(), |_, nb| {
            out.push(nb.iter().map(|&(d2, i)| (i, d2.sqrt())).collect());
        });
        Ok(out)
    }

    /// A deserialized model is outside input: its arrays must fit together and `k` must
    /// be between 1 and the training size.
    fn check_consistent(&self) -> Result<()> {
        let (n, d) = self.train.dim();
        let whitening_ok = match &self.whitening {
            None => d == self.n_features,
            Some(w) => w.ncols() == self.n_features && w.nrows() == d,
        };
        if !(1..=n).contains(&self.k)
            || self.y_index.len() != n
            || self.y_index.iter().any(|&c| c >= self.classes.len())
            || !whitening_ok
        {
            return Err(Error::shape(
                "arrays of a fitted kNN (corrupt model file?)",
                format!(
                    "1 ≤ k ≤ {n} training rows, {n} class indices below {}, {} features",
                    self.classes.len(),
                    self.n_features
                ),
                format!(
                    "k = {}, {} class indices, {n} × {d} training rows",
                    self.k,
                    self.y_index.len()
                ),
            ));
        }
        Ok(())
    }

    /// The queries in the space of the stored training rows (whitened for Mahalanobis;
    /// borrowed, not copied, for Euclidean).
    fn queries<'a>(&self, x: ArrayView2<'a, f64>) -> CowArray<'a, f64, Ix2> {
        match &self.whitening {
            None => CowArray::from(x),
            Some(w) => CowArray::from(x.dot(&w.t())),
        }
    }

    /// Call `f(query row, neighbours)` for every row of `q` (already whitened) in order,
    /// with its `k` nearest training rows as `(squared distance, index)` sorted by
    /// `(distance, index)`.
    ///
    /// The squared distances are always the exact `Σ (a − b)²` of [`sq_dist`]. From
    /// [`GEMM_MIN_FEATURES`] features on, a product `Q·Tᵀ` first gives every distance
    /// approximately (`‖q‖² + ‖t‖² − 2 q·t`, scikit-learn's formula); only the training
    /// rows whose approximation is within twice its rounding bound of the `k`-th smallest
    /// are then measured exactly and ranked. Every true neighbour is among them (its
    /// approximation is at most the `k`-th approximation plus twice the bound), so the
    /// result is the same as measuring every row exactly, at the cost of a GEMM.
    fn for_each_nearest(&self, q: ArrayView2<'_, f64>, mut f: impl FnMut(usize, &[(f64, usize)])) {
        let (n, d, k) = (self.train.nrows(), self.train.ncols(), self.k);
        let mut buf = Vec::with_capacity(n);
        if d < GEMM_MIN_FEATURES || q.nrows() == 0 {
            for (r, row) in q.rows().into_iter().enumerate() {
                self.nearest(row, &mut buf);
                f(r, &buf[..k]);
            }
            return;
        }
        let train_sq: Vec<f64> = self.train.rows().into_iter().map(|t| t.dot(&t)).collect();
        let train_sq_max = train_sq.iter().copied().fold(0.0, f64::max);
        // |computed − exact| ≤ (2 γ_d + 6 ε)(‖q‖² + ‖t‖²), γ_d = d ε / (1 − d ε); doubled
        let rel = 2.0
            * (2.0 * d as f64 * f64::EPSILON / (1.0 - d as f64 * f64::EPSILON)
                + 6.0 * f64::EPSILON);
        let block = (BLOCK_ENTRIES / n.max(1)).clamp(1, q.nrows());
        let mut products = Array2::zeros((block, n));
        let mut exact = Vec::with_capacity(n);
        for start in (0..q.nrows()).step_by(block) {
            let rows = q.slice_axis(Axis(0), Slice::from(start..(start + block).min(q.nrows())));
            let mut g = products.slice_axis_mut(Axis(0), Slice::from(0..rows.nrows()));
            gemm(rows.view(), self.train.t(), &mut g);
            for (i, (qrow, grow)) in rows.rows().into_iter().zip(g.rows()).enumerate() {
                let q_sq = qrow.dot(&qrow);
                let bound = rel * (q_sq + train_sq_max);
                if !bound.is_finite() {
                    // values near the overflow range: measure every row exactly
                    self.nearest(qrow, &mut buf);
                    f(start + i, &buf[..k]);
                    continue;
                }
                buf.clear();
                buf.extend(
                    grow.iter()
                        .zip(&train_sq)
                        .enumerate()
                        .map(|(j, (&g, &t))| (q_sq + t - 2.0 * g, j)),
                );
                select_k(&mut buf, k);
                let cut = buf[k - 1].0 + 2.0 * bound;
                exact.clear();
                exact.extend(
                    buf[..k]
                        .iter()
                        .chain(buf[k..].iter().filter(|c| c.0 <= cut))
                        .map(|&(_, j)| (sq_dist(qrow, self.train.row(j)), j)),
                );
                select_k(&mut exact, k);
                f(start + i, &exact[..k]);
            }
        }
    }

    /// Fill `buf` with the exact `(squared distance, index)` of every training row and
    /// move the `k` smallest to the front, sorted by `(distance, index)`.
    fn nearest(&self, q: ArrayView1<'_, f64>, buf: &mut Vec<(f64, usize)>) {
        buf.clear();
        match (q.as_slice(), self.train.as_slice()) {
            // the common case, contiguous query and training rows: plain slices
            (Some(qs), Some(ts)) if !qs.is_empty() => {
                for (i, t) in ts.chunks_exact(qs.len()).enumerate() {
                    buf.push((sq_dist_slices(qs, t), i));
                }
            }
            _ => {
                for (i, t) in self.train.rows().into_iter().enumerate() {
                    buf.push((sq_dist(q, t), i));
                }
            }
        }
        select_k(buf, self.k);
    }
}

/// From this many features on, neighbours are pre-selected with a matrix product
/// (see `KnnModel::for_each_nearest`); below it the direct loop is faster.
const GEMM_MIN_FEATURES: usize = 16;

/// Distances held at once by the pre-selection (query rows per block × training rows).
const BLOCK_ENTRIES: usize = 1 << 20;

/// Exact squared Euclidean distance, summed in feature order.
fn sq_dist(a: ArrayView1<'_, f64>, b: ArrayView1<'_, f64>) -> f64 {
    match (a.as_slice(), b.as_slice()) {
        (Some(a), Some(b)) => sq_dist_slices(a, b),
        _ => a.iter().zip(&b).map(|(u, v)| (u - v) * (u - v)).sum(),
    }
}

/// [`sq_dist`] on slices (the same sum, in the same order).
fn sq_dist_slices(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(u, v)| (u - v) * (u - v)).sum::<f64>()
}

/// Move the `k` smallest `(distance, index)` pairs (`1 ≤ k ≤ len`) to the front, sorted.
fn select_k(buf: &mut [(f64, usize)], k: usize) {
    let cmp = |a: &(f64, usize), b: &(f64, usize)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
    if k < buf.len() {
        buf.select_nth_unstable_by(k - 1, cmp);
    }
    buf[..k].sort_unstable_by(cmp);
}

#[typetag::serde(name = "knn")]
impl FittedClassifier for KnnModel {
    fn name(&self) -> &str {
        "knn"
    }

    fn classes(&self) -> &[usize] {
        &self.classes
    }

    fn n_features(&self) -> usize {
        self.n_features
    }

    fn scores(&self, x: ArrayView2<'_, f64>) -> Result<Scores> {
        self.check_consistent()?;
        check_predict_input(x, self.n_features)?;
        let q = self.queries(x);
        let nc = self.classes.len();
        let mut values = Array2::zeros((x.nrows(), nc));
        self.for_each_nearest(q.view(), |r, nb| {
            let mut out = values.row_mut(r);
            match self.weights {
                Weights::Uniform => {
                    for &(_, i) in nb {
                        out[self.y_index[i]] += 1.0;
                    }
                }
                Weights::Distance => {
                    let exact = nb.iter().any(|&(d2, _)| d2 == 0.0);
                    for &(d2, i) in nb {
                        let w = if exact {
                            if d2 == 0.0 { 1.0 } else { 0.0 }
                        } else {
                            1.0 / d2.sqrt()
                        };
                        out[self.y_index[i]] += w;
                    }
                }
            }
            let s: f64 = out.sum();
            if s > 0.0 && s.is_finite() {
                out /= s;
            } else {
                // distance weights that all underflow (distances near f64::MAX): count
                // the neighbours uniformly instead of dividing by zero
                out.fill(0.0);
                for &(_, i) in nb {
                    out[self.y_index[i]] += 1.0 / self.k as f64;
                }
            }
        });
        Ok(Scores {
            kind: ScoreKind::Probability,
            values,
        })
    }
}

/// Register `"knn"` (default `standardize: true`, as the peer pipelines scale first).
///
/// # Errors
/// On a duplicate name.
pub(crate) fn register(reg: &mut Registry) -> Result<()> {
    crate::preprocessing::register_classifier::<KnnParams>(
        reg,
        "knn",
        "k-nearest neighbours, brute force; params k, distance {kind: euclidean|mahalanobis}, weights uniform|distance, standardize (default true)",
        true,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::preprocessing::Standardized;
    use approx::assert_abs_diff_eq;
    use ndarray::array;
    use proptest::prelude::*;
    use tactile_core::testkit::{ClassifierChecks, check_classifier};

    /// A model file is outside input: arrays that do not fit together are a typed error
    /// at prediction time, never a panic (or an endless walk).
    #[test]
    fn corrupt_deserialized_model_is_an_error() {
        let (x, y) = crate::test_support::two_blobs();
        let good = knn(3).fit_model(x.view(), &y).unwrap();
        crate::test_support::assert_corrupt_rejected(
            &good,
            &[
                ("/k", serde_json::json!(0)),
                ("/k", serde_json::json!(7)),
                ("/y_index", serde_json::json!([0, 0, 0, 1, 1, 5])),
                ("/n_features", serde_json::json!(3)),
            ],
            |bad, pointer| {
                let (x, _) = crate::test_support::two_blobs();
                assert!(bad.kneighbors(x.view()).is_err(), "{pointer}");
            },
        );
    }

    fn knn(k: usize) -> Knn {
        KnnParams {
            k,
            ..KnnParams::default()
        }
        .check()
        .unwrap()
    }

    /// The pre-selection by a product must give exactly the neighbours of the direct loop,
    /// also where the product's formula cancels badly (a large common offset, differences
    /// of 1e-6), on exact duplicates (ties broken by index) and for k = n.
    #[test]
    fn product_preselection_equals_the_exact_brute_force() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let d = 40;
        for (offset, scale) in [(0.0, 1.0), (1e6, 1e-6), (-3e3, 1e-3)] {
            let mut train =
                Array2::from_shape_fn((300, d), |_| offset + scale * rng.random_range(-1.0..1.0));
            // duplicates of row 5 at rows 17 and 250
            let r5 = train.row(5).to_owned();
            train.row_mut(17).assign(&r5);
            train.row_mut(250).assign(&r5);
            let y: Vec<usize> = (0..300).map(|i| i % 3).collect();
            let mut queries =
                Array2::from_shape_fn((90, d), |_| offset + scale * rng.random_range(-1.0..1.0));
            queries.row_mut(0).assign(&r5);
            for k in [1, 5, 300] {
                let m = knn(k).fit_model(train.view(), &y).unwrap();
                let mut buf = Vec::new();
                let mut rows = 0;
                m.for_each_nearest(queries.view(), |r, nb| {
                    m.nearest(queries.row(r), &mut buf);
                    assert_eq!(nb, &buf[..k], "offset {offset}, k {k}, query {r}");
                    rows += 1;
                });
                assert_eq!(rows, 90);
                // a strided view of the queries (borrowed, not copied) gives the same
                let every_other = queries.slice_axis(Axis(0), Slice::new(0, None, 2));
                assert_eq!(
                    m.kneighbors(every_other).unwrap(),
                    m.kneighbors(every_other.to_owned().view()).unwrap()
                );
                let first = &m
                    .kneighbors(queries.slice_axis(Axis(0), Slice::from(0..1)))
                    .unwrap()[0];
                assert_eq!(first[0], (5, 0.0));
                if k >= 5 {
                    assert_eq!((first[1].0, first[2].0), (17, 250));
                }
            }
        }
    }

    #[test]
    fn k_larger_than_n_is_a_typed_error_naming_n() {
        let e = knn(5)
            .fit(array![[0.0], [1.0], [2.0]].view(), &[0, 1, 1])
            .unwrap_err();
        assert!(matches!(e, Error::InvalidParam { .. }));
        assert!(e.to_string().contains("n = 3"), "{e}");
    }

    #[test]
    fn k_equal_to_n_uses_every_sample() {
        let m = knn(3)
            .fit(array![[0.0], [1.0], [2.0]].view(), &[0, 1, 1])
            .unwrap();
        let p = m.predict_proba(array![[100.0]].view()).unwrap();
        assert_abs_diff_eq!(p[[0, 1]], 2.0 / 3.0, epsilon = 1e-15);
    }

    #[test]
    fn ties_go_to_the_earlier_training_sample() {
        // query 0.5 is at distance 0.5 from both training points; with k = 1 the first
        // training row (class 1) wins — scikit-learn 1.9.1 brute force gives the same:
        //   KNeighborsClassifier(1, algorithm="brute").fit([[1.],[0.]],[1,0]).predict([[.5]])
        //   -> [1];   .fit([[0.],[1.]],[0,1]).predict([[.5]]) -> [0]
        let m = knn(1).fit(array![[1.0], [0.0]].view(), &[1, 0]).unwrap();
        assert_eq!(m.predict(array![[0.5]].view()).unwrap(), vec![1]);
        let m = knn(1).fit(array![[0.0], [1.0]].view(), &[0, 1]).unwrap();
        assert_eq!(m.predict(array![[0.5]].view()).unwrap(), vec![0]);
    }

    #[test]
    fn tied_vote_predicts_the_first_class() {
        let m = knn(2).fit(array![[0.0], [1.0]].view(), &[3, 1]).unwrap();
        assert_eq!(m.predict(array![[0.4]].view()).unwrap(), vec![1]);
    }

    #[test]
    fn distance_weights_give_exact_matches_the_vote() {
        let p = KnnParams {
            k: 3,
            weights: Weights::Distance,
            ..KnnParams::default()
        }
        .check()
        .unwrap();
        let m = p
            .fit(array![[0.0], [1.0], [1.5], [3.0]].view(), &[0, 1, 1, 0])
            .unwrap();
        let pr = m.predict_proba(array![[0.0], [1.2]].view()).unwrap();
        assert_eq!(pr.row(0).to_vec(), vec![1.0, 0.0]);
        // neighbours of 1.2: 1.0 (d .2), 1.5 (d .3), 0.0 (d 1.2)
        let w = [1.0 / 1.2, 1.0 / 0.2 + 1.0 / 0.3];
        assert_abs_diff_eq!(pr[[1, 0]], w[0] / (w[0] + w[1]), epsilon = 1e-12);
    }

    #[test]
    fn mahalanobis_handles_a_constant_feature() {
        let p = KnnParams {
            k: 1,
            distance: Mahalanobis::default().into(),
            ..KnnParams::default()
        }
        .check()
        .unwrap();
        let x = array![[0.0, 7.0], [1.0, 7.0], [4.0, 7.0], [5.0, 7.0]];
        let m = p.fit_model(x.view(), &[0, 0, 1, 1]).unwrap();
        // the constant direction is dropped: the query's second coordinate is ignored
        assert_eq!(
            m.predict(array![[0.9, 100.0], [4.2, -3.0]].view()).unwrap(),
            vec![0, 1]
        );
        let nb = m.kneighbors(array![[2.0, 7.0]].view()).unwrap();
        // var of feature 0 (ddof 1) = 17/3, nearest is x = 1, so d = 1 / sqrt(17/3)
        assert_abs_diff_eq!(nb[0][0].1, 1.0 / (17.0f64 / 3.0).sqrt(), epsilon = 1e-12);
    }

    #[test]
    fn mahalanobis_ridge_regularizes() {
        let p = KnnParams {
            k: 1,
            distance: Mahalanobis { ridge: 1.0 }.into(),
            ..KnnParams::default()
        }
        .check()
        .unwrap();
        let x = array![[0.0, 7.0], [2.0, 7.0]];
        let m = p.fit_model(x.view(), &[0, 1]).unwrap();
        // Σ = diag(2, 0) + I = diag(3, 1)
        let nb = m.kneighbors(array![[0.0, 8.0]].view()).unwrap();
        assert_abs_diff_eq!(nb[0][0].1, 1.0, epsilon = 1e-12);
    }

    // scikit-learn 1.9.1 golden:
    //   rng = np.random.default_rng(3); X = rng.normal(size=(30, 3)); X[:, 1] *= 4
    //   y = (X[:, 0] + 0.3 * X[:, 1] > 0).astype(int) + (X[:, 2] > 0.8).astype(int)
    //   T = rng.normal(size=(6, 3)); T[:, 1] *= 4
    //   m = KNeighborsClassifier(5, algorithm="brute").fit(X, y); m.predict_proba(T)
    //   VI = np.linalg.pinv(np.cov(X.T))
    //   KNeighborsClassifier(5, algorithm="brute", metric="mahalanobis",
    //                        metric_params={"VI": VI}, weights="distance").fit(X, y)
    // (printed with repr by /tmp/knn_gold.py, the snippet above)
    fn golden_knn_data() -> (Array2<f64>, Vec<usize>, Array2<f64>) {
        let x = array![
            [2.0409191213851825, -10.222660125256727, 0.41809884672577885],
            [
                -0.5677696061279298,
                -1.8105971684417834,
                -0.2155971630897659
            ],
            [-2.019986129147251, -0.9277295105767579, -0.8652130762749417],
            [3.3229995166448827, 0.903146452911687, -0.3526307943415954],
            [
                -0.2812874181513504,
                -2.6721853844358003,
                -1.0551505512051214
            ],
            [
                -0.39080097723465473,
                1.9277815540271435,
                -0.2385536065733667
            ],
            [0.9577587029597641, -0.79920851626632, 0.024259565076664623],
            [1.545820851212812, 2.1804220907505782, -0.505228735614018],
            [-0.1828389745977349, 2.1621005270192084, 1.9350880340988528],
            [-0.2696203273419135, -0.9742347163164182, 1.0023136012756912],
            [-0.8864599431605871, -1.166880929759456, 0.8825389674564839],
            [0.5803500161908991, 0.36606681312940875, 0.6701043548284794],
            [-2.8281623068437627, 4.08522727000032, -0.9596447598081417],
            [-1.6686198426559695, 1.1057830380839986, 0.7005448853493901],
            [
                -0.4447674556827841,
                -4.305623360403231,
                0.026124833534033623
            ],
            [-0.05274730824287927, 5.62239266407237, 0.7474079874793504],
            [0.19381564626462, 4.4465328208959685, -0.20552304990579248],
            [-0.9258995736483681, 2.336233244100992, 0.5825384186556901],
            [
                -0.2148289111268558,
                -3.1312343118558648,
                0.22915390521326254
            ],
            [-2.4938942784579905, 2.760499080651248, 0.4913682607449912],
            [
                -1.6388571438904884,
                0.24541403935268635,
                -0.9640996635412404
            ],
            [0.7572210447581504, -8.136669093773712, -0.9144945379945887],
            [0.7095799877420675, 4.625604193728628, -2.158005380126208],
            [
                -0.49803984475130336,
                1.3120803701703079,
                -0.6092161379498706
            ],
            [1.5906402313231438, -4.764906726471123, 0.354531946286926],
            [
                -1.0484055185445111,
                5.623851772539541,
                -0.021651229055558368
            ],
            [-0.3722505640006159, -6.872739798930466, 1.6818255450666806],
            [0.7527785926973876, 3.014255350037448, 1.1378812589177814],
            [0.3492265781230293, -2.5569864423056847, -0.8002412270301018],
            [-0.800199979361005, 5.480289365334847, -1.4603812011954127]
        ];
        let y = vec![
            0, 0, 0, 1, 0, 1, 1, 1, 2, 1, 1, 1, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 1, 0, 1, 1, 1, 2, 0,
            1,
        ];
        let t = array![
            [
                -0.5963695117707888,
                -1.2849756771447822,
                0.22461902534909414
            ],
            [0.5753493885078089, -4.996388036382171, -1.730013451272522],
            [-0.004414232621967487, 4.854255301144327, 0.7570580592965243],
            [0.21565078369996044, -1.2686225760694207, 0.2932336958002246],
            [-0.24333508574217566, 3.26882632197038, -0.7944473388868819],
            [
                0.13423994708633882,
                -0.44312054444637616,
                0.5433593895301524
            ]
        ];
        (x, y, t)
    }
    const GOLDEN_EUCLIDEAN: [[f64; 3]; 6] = [
        [0.4, 0.6, 0.0],
        [0.8, 0.2, 0.0],
        [0.0, 0.8, 0.2],
        [0.4, 0.6, 0.0],
        [0.4, 0.6, 0.0],
        [0.2, 0.8, 0.0],
    ];
    const GOLDEN_MAHALANOBIS: [[f64; 3]; 6] = [
        [0.6826769108712748, 0.3173230891287252, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 0.8525320740372685, 0.1474679259627315],
        [0.3947993540502376, 0.6052006459497624, 0.0],
        [0.2625496553655492, 0.7374503446344508, 0.0],
        [0.3065378119365007, 0.6934621880634992, 0.0],
    ];

    #[test]
    fn matches_sklearn_euclidean_and_mahalanobis() {
        let (x, y, t) = golden_knn_data();
        let m = knn(5).fit(x.view(), &y).unwrap();
        let p = m.predict_proba(t.view()).unwrap();
        for (a, b) in p.iter().zip(GOLDEN_EUCLIDEAN.iter().flatten()) {
            assert_abs_diff_eq!(*a, *b, epsilon = 1e-12);
        }
        let mh = KnnParams {
            k: 5,
            distance: Mahalanobis::default().into(),
            weights: Weights::Distance,
        }
        .check()
        .unwrap()
        .fit(x.view(), &y)
        .unwrap();
        let p = mh.predict_proba(t.view()).unwrap();
        for (a, b) in p.iter().zip(GOLDEN_MAHALANOBIS.iter().flatten()) {
            assert_abs_diff_eq!(*a, *b, epsilon = 1e-9);
        }
    }

    #[test]
    fn conforms() {
        check_classifier(&knn(5), &ClassifierChecks::default());
        check_classifier(&Standardized::new(knn(5)), &ClassifierChecks::default());
        let mh = KnnParams {
            distance: Mahalanobis::default().into(),
            weights: Weights::Distance,
            ..KnnParams::default()
        }
        .check()
        .unwrap();
        check_classifier(&mh, &ClassifierChecks::default());
    }

    #[test]
    fn config_parses_strategies() {
        let p: KnnParams = serde_json::from_value(serde_json::json!({
            "k": 3, "distance": {"kind": "mahalanobis", "ridge": 0.5}, "weights": "distance"
        }))
        .unwrap();
        assert_eq!(
            p.distance,
            Distance::Mahalanobis(Mahalanobis { ridge: 0.5 })
        );
        assert!(
            serde_json::from_value::<KnnParams>(serde_json::json!({"distance": {"kind": "l7"}}))
                .is_err()
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        #[test]
        fn probabilities_sum_to_one(d in tactile_core::strategies::tabular_dataset(5..40, 3, 3, 2)) {
            let m = knn(5).fit(d.x.view(), &d.labels.y).unwrap();
            let p = m.predict_proba(d.x.view()).unwrap();
            for r in p.rows() {
                prop_assert!((r.sum() - 1.0).abs() < 1e-12);
            }
        }

        /// The product pre-selection never changes a neighbour: on random shapes (16 to 40
        /// features, so it is used), offsets that make `‖q‖² + ‖t‖² − 2 q·t` cancel, grey-level
        /// data with many exact ties, and every k, it agrees with the exact loop.
        #[test]
        fn preselection_agrees_with_the_exact_loop(
            n in 1usize..60,
            d in 16usize..40,
            k_frac in 0.0f64..1.0,
            offset in prop_oneof![Just(0.0), -1e4..1e4f64],
            levels in prop_oneof![Just(None), (2u32..6).prop_map(Some)],
            seed in 0u64..1000,
        ) {
            use rand::{RngExt, SeedableRng};
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let mut value = || match levels {
                // few grey levels: many rows at exactly equal distances
                Some(l) => offset + f64::from(rng.random_range(0..l)),
                None => offset + rng.random_range(-1.0..1.0),
            };
            let train = Array2::from_shape_simple_fn((n, d), &mut value);
            let queries = Array2::from_shape_simple_fn((7, d), &mut value);
            let y: Vec<usize> = (0..n).map(|i| i % 2).collect();
            let k = 1 + ((n - 1) as f64 * k_frac) as usize;
            let m = knn(k).fit_model(train.view(), &y);
            // one class only when n = 1: a typed error, nothing to compare
            prop_assume!(m.is_ok());
            let m = m.unwrap();
            let mut buf = Vec::new();
            let mut seen = 0;
            m.for_each_nearest(queries.view(), |r, nb| {
                m.nearest(queries.row(r), &mut buf);
                assert_eq!(nb, &buf[..k], "query {r}");
                seen += 1;
            });
            prop_assert_eq!(seen, 7);
        }
    }
}
