//! Principal component analysis with paper 2's intrinsic-dimensionality rule.
//!
//! Paper 2 (§2.1, §5) reduces every flattened tactile imprint (a 7 × 14 pad = 98 values) to
//! the first d principal components, d chosen by "estimating intrinsic dimensionality" with
//! the *Matlab Toolbox for Dimensionality Reduction* (van der Maaten): "the eigenvalues are
//! normalized to [0, 1] and eigenvectors with eigenvalues < 0,025 are discarded" (the paper
//! lands on d = 9 for every hand).
//!
//! # The decomposition
//! For n samples `x_i ∈ ℝ^s` with mean `m`, the covariance `C = (XᵀX − n m mᵀ) / (n − 1)`
//! (one `s × s` product of the data through faer's kernels, no centred copy: scikit-learn's
//! `covariance_eigh` computes it the same way), its eigenvalues
//! `Λ_1 ≥ … ≥ Λ_s ≥ 0` (negative rounding clipped to 0) and eigenvectors `γ_i` from faer's
//! self-adjoint eigen-solver (blocked tridiagonalization + divide and conquer: what
//! scikit-learn's `covariance_eigh` gets from LAPACK's `syevd`; nalgebra's `SymmetricEigen`,
//! on the design card, gave the same numbers but takes seconds at s = 1400, a 28 × 50 image). The first d eigenvectors are the rows of `components`; a
//! sample maps to `Eᵀ (x − m)`. Signs follow scikit-learn's `svd_flip(u_based_decision=False)`:
//! the entry of largest magnitude of every component is positive, so components compare
//! with scikit-learn's element for element.
//!
//! Complexity: O(n s²) for the covariance, O(s³) for the eigen-decomposition; the
//! transform O(n s d).
//!
//! # The intrinsic-dimensionality rule ([`Components::Intrinsic`])
//! Exactly the toolbox's `intrinsic_dim(X, 'EigValue')`: drop duplicate rows, centre, divide
//! every column by its population variance + 1e-7 (the toolbox divides by the variance, not
//! by the standard deviation), take the eigenvalues of the covariance of that, normalise them
//! by their **sum** (that is the toolbox's "normalized to [0, 1]"), and count the leading
//! eigenvalues above the threshold (0.025), at most s − 1. The PCA itself then runs on the
//! centred data as given (no scaling), as paper 2 applies the transform to the imprints.
//!
//! ```
//! use ndarray::Array2;
//! use tactile_core::ParamGuard;
//! use tactile_learn::pca::{Components, PcaParams};
//! // 3 strong directions + small noise in 6 dimensions
//! let x = Array2::from_shape_fn((50, 6), |(i, j)| {
//!     let t = i as f64;
//!     [t.sin(), (0.3 * t).cos(), (0.7 * t).sin()][j % 3] * (3.0 - (j / 3) as f64)
//!         + 1e-3 * ((i * 7 + j * 3) % 5) as f64
//! });
//! let pca = PcaParams::default().check()?.fit(x.view())?; // the paper's rule
//! assert_eq!(pca.n_components(), 3);
//! let z = pca.transform(x.view())?;
//! assert_eq!(z.dim(), (50, 3));
//! let fixed = PcaParams { components: Components::Fixed(2) }.check()?.fit(x.view())?;
//! assert_eq!(fixed.components().dim(), (2, 6));
//! # Ok::<(), tactile_core::Error>(())
//! ```

use nalgebra::DMatrix;
use ndarray::{Array1, Array2, ArrayView2, Axis};
use serde::{Deserialize, Serialize};
use tactile_core::{Error, ParamGuard, Result, check_finite};

use crate::linalg::{gemm, gram_lower};

/// Threshold of paper 2's intrinsic-dimensionality rule.
pub const PAPER2_THRESHOLD: f64 = 0.025;

/// How many components to keep.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Components {
    /// Exactly this many (≥ 1, at most min(n, s)).
    Fixed(usize),
    /// The dimensionality toolbox's eigenvalue rule with this threshold (module docs);
    /// paper 2: 0.025.
    Intrinsic {
        /// Eigenvalues (normalised by their sum) above this count.
        threshold: f64,
    },
}

impl Default for Components {
    /// Paper 2's rule, threshold 0.025.
    fn default() -> Self {
        Components::Intrinsic {
            threshold: PAPER2_THRESHOLD,
        }
    }
}

/// PCA settings (unchecked).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PcaParams {
    /// How many components.
    pub components: Components,
}

/// Validated PCA settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pca {
    params: PcaParams,
}

impl ParamGuard for PcaParams {
    type Checked = Pca;

    fn check(self) -> Result<Pca> {
        match self.components {
            Components::Fixed(0) => {
                Err(Error::param("components", 0, "keep at least one component"))
            }
            Components::Intrinsic { threshold } if !(threshold > 0.0 && threshold < 1.0) => {
                Err(Error::param(
                    "threshold",
                    threshold,
                    "must be in (0, 1): it compares eigenvalues normalised by their sum",
                ))
            }
            _ => Ok(Pca { params: self }),
        }
    }
}

/// A fitted PCA: mean, components (rows), the whole spectrum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PcaModel {
    mean: Array1<f64>,
    components: Array2<f64>,
    eigenvalues: Array1<f64>,
}

fn check_shape(x: ArrayView2<'_, f64>, what: &str) -> Result<()> {
    if x.nrows() < 2 || x.ncols() == 0 {
        return Err(Error::ShapeMismatch {
            what: what.to_string(),
            expected: "at least 2 samples × 1 feature for a PCA".into(),
            got: format!("{} × {}", x.nrows(), x.ncols()),
        });
    }
    Ok(())
}

/// After [`covariance`]: a non-finite sum means a non-finite input (found and named by
/// `check_finite`) or values so large that the products overflow.
fn check_sums(x: ArrayView2<'_, f64>, c: &DMatrix<f64>, what: &str) -> Result<()> {
    if c.iter().all(|v| v.is_finite()) {
        return Ok(());
    }
    check_finite(what, x)?;
    Err(Error::param(
        what,
        "values near the f64 range",
        "the covariance overflows; rescale the data",
    ))
}

fn check_data(x: ArrayView2<'_, f64>, what: &str) -> Result<()> {
    if x.nrows() < 2 || x.ncols() == 0 {
        return Err(Error::ShapeMismatch {
            what: what.to_string(),
            expected: "at least 2 samples × 1 feature for a PCA".into(),
            got: format!("{} × {}", x.nrows(), x.ncols()),
        });
    }
    check_finite(what, x)
}

/// Mean and covariance `(XᵀX − n m mᵀ) / (n − 1)` of the rows of `x` (scikit-learn's
/// `covariance_eigh` form: one `s × s` product of the data as given, no centred copy),
/// symmetrised.
fn covariance(x: ArrayView2<'_, f64>) -> (Array1<f64>, DMatrix<f64>) {
    let (n, s) = x.dim();
    let mut sum = Array1::<f64>::zeros(s);
    for row in x.rows() {
        sum += &row;
    }
    let mean = sum / n as f64;
    let mut g = Array2::<f64>::zeros((s, s));
    gram_lower(x, &mut g.view_mut());
    let nf = n as f64;
    let c = DMatrix::from_fn(s, s, |i, j| {
        let (a, b) = if i >= j { (i, j) } else { (j, i) };
        (g[[a, b]] - nf * mean[a] * mean[b]) / (nf - 1.0)
    });
    (mean, c)
}

fn faer_of(c: &DMatrix<f64>) -> faer::Mat<f64> {
    faer::Mat::from_fn(c.nrows(), c.ncols(), |i, j| c[(i, j)])
}

fn evd_error(e: faer::linalg::evd::EvdError) -> Error {
    Error::param(
        "covariance",
        format!("{e:?}"),
        "the symmetric eigen-decomposition did not converge",
    )
}

/// Descending eigenvalues (clipped at 0) and the matching eigenvectors as rows, signs as
/// scikit-learn's `svd_flip(u_based_decision=False)`. faer's self-adjoint eigen-solver
/// (blocked tridiagonalization and divide and conquer, as LAPACK's `syevd`).
fn spectrum(c: &DMatrix<f64>) -> Result<(Array1<f64>, Array2<f64>)> {
    let s = c.nrows();
    let eig = faer_of(c).self_adjoint_eigen(faer::Side::Lower);
    crate::linalg::clear_upper_state();
    let eig = eig.map_err(evd_error)?;
    let (u, vals) = (eig.U(), eig.S().column_vector());
    let mut order: Vec<usize> = (0..s).collect();
    order.sort_by(|&a, &b| vals[b].total_cmp(&vals[a]));
    let values = Array1::from_iter(order.iter().map(|&i| vals[i].max(0.0)));
    let mut vectors = Array2::<f64>::zeros((s, s));
    for (r, &i) in order.iter().enumerate() {
        let col = u.col(i);
        let (mut big, mut at) = (0.0f64, 0);
        for j in 0..s {
            if col[j].abs() > big {
                big = col[j].abs();
                at = j;
            }
        }
        let sign = if col[at] < 0.0 { -1.0 } else { 1.0 };
        for j in 0..s {
            vectors[[r, j]] = sign * col[j];
        }
    }
    Ok((values, vectors))
}

/// Indices of the first occurrence of every distinct row (sorted lexicographically; no
/// copy of the rows).
fn distinct_rows(x: ArrayView2<'_, f64>) -> Vec<usize> {
    let row = |i: usize| x.row(i);
    let cmp = |a: usize, b: usize| {
        row(a)
            .iter()
            .zip(row(b).iter())
            .map(|(p, q)| p.total_cmp(q))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    };
    let mut idx: Vec<usize> = (0..x.nrows()).collect();
    idx.sort_by(|&a, &b| cmp(a, b).then(a.cmp(&b)));
    idx.dedup_by(|b, a| cmp(*a, *b).is_eq());
    idx.sort_unstable();
    idx
}

/// The toolbox's rule on a covariance `c` of the distinct rows (`n` of them).
fn rule_on_covariance(c: &DMatrix<f64>, n: usize, threshold: f64) -> Result<usize> {
    let s = c.nrows();
    // the toolbox divides each centred column by its population variance + 1e-7
    let pop = (n as f64 - 1.0) / n as f64;
    let d: Vec<f64> = (0..s).map(|j| 1.0 / (c[(j, j)] * pop + 1e-7)).collect();
    let scaled = DMatrix::from_fn(s, s, |i, j| c[(i, j)] * d[i] * d[j]);
    let values = faer_of(&scaled).self_adjoint_eigenvalues(faer::Side::Lower);
    crate::linalg::clear_upper_state();
    let mut values: Vec<f64> = values
        .map_err(evd_error)?
        .iter()
        .map(|v| v.max(0.0))
        .collect();
    values.sort_by(|a, b| b.total_cmp(a));
    let total: f64 = values.iter().sum();
    if total <= 0.0 {
        return Ok(0);
    }
    Ok(values
        .iter()
        .take(s - 1)
        .take_while(|&&v| v / total > threshold)
        .count())
}

/// The intrinsic dimensionality of `x` by the dimensionality toolbox's eigenvalue rule
/// (module docs): how many leading eigenvalues, normalised by their sum, exceed
/// `threshold`; at most `s − 1`. Data without variance gives 0.
///
/// ```
/// use ndarray::array;
/// use tactile_learn::pca::intrinsic_dim;
/// // points on a line in 3-D (plus duplicates, which the rule drops)
/// let x = array![[0., 0., 0.], [1., 2., 3.], [2., 4., 6.1], [3., 6., 9.], [3., 6., 9.]];
/// assert_eq!(intrinsic_dim(x.view(), 0.025).unwrap(), 1);
/// ```
///
/// Complexity: O(n s log n) for the duplicate pass, O(n s²) for the covariance, O(s³).
///
/// # Errors
/// [`Error::ShapeMismatch`] for fewer than 2 distinct rows or no column, [`Error::NonFinite`],
/// [`Error::InvalidParam`] for a threshold outside (0, 1).
pub fn intrinsic_dim(x: ArrayView2<'_, f64>, threshold: f64) -> Result<usize> {
    if !(threshold > 0.0 && threshold < 1.0) {
        return Err(Error::param("threshold", threshold, "must be in (0, 1)"));
    }
    check_data(x, "intrinsic dimensionality data")?;
    intrinsic_dim_checked(x, None, threshold)
}

/// [`intrinsic_dim`] on checked data, reusing the covariance of all rows when they are
/// all distinct.
fn intrinsic_dim_checked(
    x: ArrayView2<'_, f64>,
    all_rows: Option<&DMatrix<f64>>,
    threshold: f64,
) -> Result<usize> {
    let keep = distinct_rows(x);
    if keep.len() < 2 {
        return Err(Error::ShapeMismatch {
            what: "intrinsic dimensionality data".into(),
            expected: "at least 2 distinct rows".into(),
            got: format!("{} distinct of {} rows", keep.len(), x.nrows()),
        });
    }
    if keep.len() == x.nrows() {
        if let Some(c) = all_rows {
            return rule_on_covariance(c, keep.len(), threshold);
        }
        let (_, c) = covariance(x);
        return rule_on_covariance(&c, keep.len(), threshold);
    }
    let u = x.select(Axis(0), &keep);
    let (_, c) = covariance(u.view());
    rule_on_covariance(&c, keep.len(), threshold)
}

impl Pca {
    /// The parameters this was checked from.
    pub fn params(&self) -> &PcaParams {
        &self.params
    }

    /// Fit on the rows of `x` (n samples × s features).
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] for fewer than 2 samples or no feature, [`Error::NonFinite`],
    /// [`Error::InvalidParam`] (`components`) when a fixed count exceeds min(n, s) or the
    /// intrinsic rule finds no direction with variance.
    pub fn fit(&self, x: ArrayView2<'_, f64>) -> Result<PcaModel> {
        // the finite check rides on the covariance: any NaN or ±∞ makes a sum non-finite
        check_shape(x, "PCA training data")?;
        let (n, s) = x.dim();
        let (mean, c) = covariance(x);
        check_sums(x, &c, "PCA training data")?;
        let k = match self.params.components {
            Components::Fixed(k) => {
                if k > n.min(s) {
                    return Err(Error::param(
                        "components",
                        k,
                        format!("at most min(samples, features) = min({n}, {s})"),
                    ));
                }
                k
            }
            Components::Intrinsic { threshold } => {
                let k = intrinsic_dim_checked(x, Some(&c), threshold)?;
                if k == 0 {
                    return Err(Error::param(
                        "components",
                        0,
                        format!(
                            "the intrinsic-dimensionality rule (threshold {threshold}) kept no direction: the data has no variance or one direction holds all of it beyond the limit of s - 1 = {}",
                            s.saturating_sub(1)
                        ),
                    ));
                }
                k
            }
        };
        let (eigenvalues, vectors) = spectrum(&c)?;
        Ok(PcaModel {
            mean,
            components: vectors.slice_axis(Axis(0), (0..k).into()).to_owned(),
            eigenvalues,
        })
    }
}

impl PcaModel {
    /// Number of components kept (d).
    pub fn n_components(&self) -> usize {
        self.components.nrows()
    }

    /// Number of input features (s).
    pub fn n_features(&self) -> usize {
        self.mean.len()
    }

    /// The training mean.
    pub fn mean(&self) -> &Array1<f64> {
        &self.mean
    }

    /// The components as rows (d × s), unit norm, largest entry of each positive.
    pub fn components(&self) -> &Array2<f64> {
        &self.components
    }

    /// Every eigenvalue of the training covariance, descending (scikit-learn's
    /// `explained_variance_` for the first d).
    pub fn eigenvalues(&self) -> &Array1<f64> {
        &self.eigenvalues
    }

    /// Fraction of the variance of each kept component (`explained_variance_ratio_`).
    pub fn explained_variance_ratio(&self) -> Array1<f64> {
        let total = self.eigenvalues.sum();
        let d = self.n_components();
        if total > 0.0 {
            self.eigenvalues
                .slice_axis(Axis(0), (0..d).into())
                .mapv(|v| v / total)
        } else {
            Array1::zeros(d)
        }
    }

    /// Project rows of `x` onto the components: `(x − mean) · Eᵀ`, n × d.
    ///
    /// # Errors
    /// [`Error::ShapeMismatch`] for a different number of features, [`Error::NonFinite`].
    pub fn transform(&self, x: ArrayView2<'_, f64>) -> Result<Array2<f64>> {
        if x.ncols() != self.n_features() {
            return Err(Error::shape(
                "PCA input (features)",
                self.n_features(),
                x.ncols(),
            ));
        }
        check_finite("PCA input", x)?;
        // x·Eᵀ − m·Eᵀ: no centred copy of the input
        let mut z = Array2::zeros((x.nrows(), self.n_components()));
        gemm(x, self.components.t(), &mut z.view_mut());
        let shift = self.components.dot(&self.mean);
        z -= &shift;
        Ok(z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use ndarray::array;

    /// The golden data: 40 × 6, a formula both sides evaluate.
    fn golden_x() -> Array2<f64> {
        Array2::from_shape_fn((40, 6), |(i, j)| {
            let (fi, fj) = (i as f64, j as f64);
            (0.7 * fi + 1.3 * fj).sin() * (1.0 + fj)
                + 0.5 * (0.31 * fi * (fj + 1.0)).cos()
                + 0.05 * fi * (j % 2) as f64
        })
    }

    // scikit-learn 1.9.1, numpy 2.4.6:
    //   n, d = 40, 6
    //   i = np.arange(n)[:, None].astype(float); j = np.arange(d)[None, :].astype(float)
    //   X = np.sin(0.7*i + 1.3*j)*(1 + j) + 0.5*np.cos(0.31*i*(j + 1)) + 0.05*i*(j % 2)
    //   p = PCA(n_components=3, svd_solver="covariance_eigh").fit(X)   # "full" agrees to 1e-15
    //   p.components_, p.explained_variance_, p.explained_variance_ratio_,
    //   p.transform(X[[0, 7, 39]])
    //   # the toolbox's EigValue rule:
    //   Xu = np.unique(X, axis=0); Xc = Xu - Xu.mean(0); Xs = Xc / (Xc.var(0) + 1e-7)
    //   lam = np.sort(np.linalg.eigvalsh(np.cov(Xs, rowvar=False)))[::-1]; lam /= lam.sum()
    //   k = 0
    //   while k < Xs.shape[1] - 1 and lam[k] > 0.025: k += 1
    //   # lam = [0.7557, 0.2068, 0.025940, 0.010255, 0.000906, 0.000371], k = 3
    const COMPONENTS: [[f64; 6]; 3] = [
        [
            0.14096974713596927,
            0.1519535135260469,
            -0.31862516456364587,
            -0.4277054546768508,
            0.22131923883660842,
            0.7896844326607635,
        ],
        [
            0.01978582770266217,
            -0.3106671299047402,
            -0.3309296537141066,
            0.38914054589797487,
            0.7963075265594216,
            -0.08968822885181191,
        ],
        [
            -0.09367585681481734,
            0.5287524181133099,
            0.06172424642810567,
            0.749611287118624,
            -0.0902515361478685,
            0.37117840729159957,
        ],
    ];
    const EXPLAINED: [f64; 3] = [29.704311617371076, 17.53663318394646, 0.9645998830294682];
    const RATIO: [f64; 3] = [
        0.6119847468438608,
        0.36129946917520767,
        0.019873223215049616,
    ];
    const TRANSFORMED: [[f64; 3]; 3] = [
        [0.28738339683293845, -5.427999907617672, -0.8945629832322264],
        [-7.665058664238725, -2.1886258195484314, -0.9863934844915381],
        [5.261604286287359, 3.7357083168764977, 1.3640267372248154],
    ];

    #[test]
    fn matches_scikit_learn_components_variances_and_transform() {
        let x = golden_x();
        let m = PcaParams {
            components: Components::Fixed(3),
        }
        .check()
        .unwrap()
        .fit(x.view())
        .unwrap();
        for (r, row) in COMPONENTS.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert_abs_diff_eq!(m.components()[[r, j]], v, epsilon = 1e-10);
            }
        }
        for (k, v) in EXPLAINED.iter().enumerate() {
            assert_abs_diff_eq!(m.eigenvalues()[k], v, epsilon = 1e-10);
            assert_abs_diff_eq!(m.explained_variance_ratio()[k], RATIO[k], epsilon = 1e-12);
        }
        let rows = x.select(Axis(0), &[0, 7, 39]);
        let z = m.transform(rows.view()).unwrap();
        for (r, row) in TRANSFORMED.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                assert_abs_diff_eq!(z[[r, j]], v, epsilon = 1e-10);
            }
        }
    }

    #[test]
    fn intrinsic_rule_matches_the_toolbox() {
        let x = golden_x();
        assert_eq!(intrinsic_dim(x.view(), 0.025).unwrap(), 3);
        // λ3 / Σλ = 0.025940: just above 0.025, just below 0.026
        assert_eq!(intrinsic_dim(x.view(), 0.026).unwrap(), 2);
        let m = PcaParams::default().check().unwrap().fit(x.view()).unwrap();
        assert_eq!(m.n_components(), 3);
    }

    #[test]
    fn bad_inputs_are_typed_errors() {
        let pca = PcaParams::default().check().unwrap();
        assert!(matches!(
            pca.fit(Array2::zeros((1, 3)).view()),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(matches!(
            pca.fit(Array2::zeros((3, 0)).view()),
            Err(Error::ShapeMismatch { .. })
        ));
        let mut x = golden_x();
        x[[4, 2]] = f64::NAN;
        assert!(matches!(pca.fit(x.view()), Err(Error::NonFinite { .. })));
        // no variance at all: the rule keeps nothing
        let c = Array2::from_elem((5, 3), 2.0);
        assert!(matches!(
            pca.fit(c.view()),
            Err(Error::ShapeMismatch { .. }) | Err(Error::InvalidParam { .. })
        ));
        // one distinct row: the message says so (not "has no samples")
        let msg = pca.fit(c.view()).map(|_| ()).unwrap_err().to_string();
        assert!(
            msg.contains("at least 2 distinct rows") && msg.contains("1 distinct of 5 rows"),
            "{msg}"
        );
        let fixed = |k| {
            PcaParams {
                components: Components::Fixed(k),
            }
            .check()
        };
        assert!(fixed(0).is_err());
        assert!(matches!(
            fixed(7).unwrap().fit(golden_x().view()),
            Err(Error::InvalidParam { .. })
        ));
        assert!(
            PcaParams {
                components: Components::Intrinsic { threshold: 1.5 }
            }
            .check()
            .is_err()
        );
        let m = fixed(2).unwrap().fit(golden_x().view()).unwrap();
        assert!(matches!(
            m.transform(Array2::zeros((2, 5)).view()),
            Err(Error::ShapeMismatch { .. })
        ));
        assert!(intrinsic_dim(array![[1.0, 2.0]].view(), 0.025).is_err());
    }

    #[test]
    fn constant_feature_and_serde_round_trip() {
        // a constant column gets a zero eigenvalue, not NaN
        let mut x = golden_x();
        x.column_mut(3).fill(5.0);
        let m = PcaParams {
            components: Components::Fixed(6),
        }
        .check()
        .unwrap()
        .fit(x.view())
        .unwrap();
        assert!(m.eigenvalues().iter().all(|v| v.is_finite() && *v >= 0.0));
        assert!(m.eigenvalues()[5].abs() < 1e-12);
        let back: PcaModel = serde_json::from_str(&serde_json::to_string(&m).unwrap()).unwrap();
        assert_eq!(back, m);
        let p: PcaParams = serde_json::from_str(r#"{"components": {"fixed": 4}}"#).unwrap();
        assert_eq!(p.components, Components::Fixed(4));
        let p: PcaParams =
            serde_json::from_str(r#"{"components": {"intrinsic": {"threshold": 0.05}}}"#).unwrap();
        assert_eq!(p.components, Components::Intrinsic { threshold: 0.05 });
    }

    proptest::proptest! {
        #[test]
        fn components_are_orthonormal_and_variances_descend(
            seed in 0u64..1000, n in 8usize..30, s in 2usize..7
        ) {
            let x = Array2::from_shape_fn((n, s), |(i, j)| {
                ((seed as f64 + 1.0) * (i as f64 + 0.5) * (j as f64 + 1.3)).sin()
            });
            let m = PcaParams { components: Components::Fixed(s.min(n)) }
                .check().unwrap().fit(x.view()).unwrap();
            let e = m.components();
            let g = e.dot(&e.t());
            for a in 0..g.nrows() {
                for b in 0..g.ncols() {
                    let want = if a == b { 1.0 } else { 0.0 };
                    proptest::prop_assert!((g[[a, b]] - want).abs() < 1e-8);
                }
            }
            let ev = m.eigenvalues();
            for w in ev.as_slice().unwrap().windows(2) {
                proptest::prop_assert!(w[0] >= w[1]);
            }
            // the projection keeps the total variance when all components are kept
            let z = m.transform(x.view()).unwrap();
            let var = |a: &Array2<f64>| {
                let c = a - &a.mean_axis(Axis(0)).unwrap();
                c.mapv(|v| v * v).sum()
            };
            proptest::prop_assert!((var(&z) - var(&x)).abs() < 1e-8 * (1.0 + var(&x)));
        }
    }
}
