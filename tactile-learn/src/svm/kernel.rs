//! Kernels as strategy structs ([`Linear`], [`Rbf`], [`Polynomial`]), the [`Gamma`] rule that
//! picks the RBF/polynomial width from the training data like scikit-learn, and the resolved
//! [`FittedKernel`] a fitted model evaluates.

use ndarray::{Array1, Array2, ArrayView2, Axis};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use tactile_core::{Error, Result};

/// How the kernel width `gamma` is chosen.
///
/// Serialized as `"scale"`, `"auto"` or a positive number, as in scikit-learn's `SVC`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Gamma {
    /// `1 / (d · Var(X))`, with `Var(X)` the variance of all entries of the training matrix
    /// (`1` when that variance is zero); scikit-learn's default.
    #[default]
    Scale,
    /// `1 / d`.
    Auto,
    /// A fixed positive value.
    Value(f64),
}

impl Gamma {
    /// The numeric gamma for training matrix `x` (samples × features).
    ///
    /// ```
    /// use tactile_learn::svm::Gamma;
    /// let x = ndarray::array![[0.0, 2.0], [2.0, 0.0]];
    /// assert_eq!(Gamma::Auto.resolve(x.view()), 0.5);
    /// assert_eq!(Gamma::Scale.resolve(x.view()), 0.5); // 1 / (2 · 1)
    /// assert_eq!(Gamma::Value(0.1).resolve(x.view()), 0.1);
    /// ```
    ///
    /// Complexity O(n·d).
    pub fn resolve(&self, x: ArrayView2<'_, f64>) -> f64 {
        let d = x.ncols().max(1) as f64;
        match *self {
            Gamma::Value(g) => g,
            Gamma::Auto => 1.0 / d,
            Gamma::Scale => {
                let n = x.len();
                if n == 0 {
                    return 1.0;
                }
                let mean = x.sum() / n as f64;
                let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64;
                if var > 0.0 { 1.0 / (d * var) } else { 1.0 }
            }
        }
    }

    fn check(&self) -> Result<()> {
        match *self {
            Gamma::Value(g) if !(g.is_finite() && g > 0.0) => Err(Error::param(
                "gamma",
                g,
                "must be a finite number > 0, \"scale\" or \"auto\"",
            )),
            _ => Ok(()),
        }
    }
}

#[derive(Serialize, Deserialize)]
#[serde(untagged)]
enum GammaRepr {
    Value(f64),
    Name(String),
}

impl Serialize for Gamma {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match *self {
            Gamma::Scale => s.serialize_str("scale"),
            Gamma::Auto => s.serialize_str("auto"),
            Gamma::Value(v) => s.serialize_f64(v),
        }
    }
}

impl<'de> Deserialize<'de> for Gamma {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        match GammaRepr::deserialize(d)? {
            GammaRepr::Value(v) => Ok(Gamma::Value(v)),
            GammaRepr::Name(n) if n == "scale" => Ok(Gamma::Scale),
            GammaRepr::Name(n) if n == "auto" => Ok(Gamma::Auto),
            GammaRepr::Name(n) => Err(serde::de::Error::custom(format!(
                "gamma must be \"scale\", \"auto\" or a number, not {n:?}"
            ))),
        }
    }
}

/// The linear kernel `k(a, b) = a·b` (paper 4's "linear function" SVM).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Linear {}

/// The radial basis function kernel `k(a, b) = exp(-gamma · |a - b|²)` (paper 1 §3.4.5,
/// paper 4's "RBF" SVM).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Rbf {
    /// Width rule.
    pub gamma: Gamma,
}

/// The polynomial kernel `k(a, b) = (gamma · a·b + coef0)^degree`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Polynomial {
    /// Degree, at least 1 (default 3, as scikit-learn).
    pub degree: u32,
    /// Scale of the inner product.
    pub gamma: Gamma,
    /// Additive constant (default 0).
    pub coef0: f64,
}

impl Default for Polynomial {
    fn default() -> Self {
        Self {
            degree: 3,
            gamma: Gamma::Scale,
            coef0: 0.0,
        }
    }
}

/// The kernel of an SVM, one of the strategy structs.
///
/// In a config it is either a name (`"linear"`, `"rbf"`, `"polynomial"`, defaults for the
/// rest) or an object tagged by `type`: `{"type": "rbf", "gamma": 0.5}`.
///
/// ```
/// use tactile_learn::svm::{Gamma, Kernel, Rbf};
/// let k: Kernel = serde_json::from_str(r#""rbf""#).unwrap();
/// assert_eq!(k, Kernel::Rbf(Rbf { gamma: Gamma::Scale }));
/// let k: Kernel = serde_json::from_str(r#"{"type": "rbf", "gamma": 0.5}"#).unwrap();
/// assert_eq!(k, Kernel::Rbf(Rbf { gamma: Gamma::Value(0.5) }));
/// assert!(serde_json::from_str::<Kernel>(r#""sigmoid""#).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Kernel {
    /// [`Linear`].
    Linear(Linear),
    /// [`Rbf`].
    Rbf(Rbf),
    /// [`Polynomial`].
    Polynomial(Polynomial),
}

impl Default for Kernel {
    fn default() -> Self {
        Kernel::Rbf(Rbf::default())
    }
}

#[derive(Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
enum KernelTagged {
    Linear(Linear),
    Rbf(Rbf),
    Polynomial(Polynomial),
}

#[derive(Deserialize)]
#[serde(untagged)]
enum KernelRepr {
    Name(String),
    Tagged(KernelTagged),
}

impl<'de> Deserialize<'de> for Kernel {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        match KernelRepr::deserialize(d)? {
            KernelRepr::Name(n) => match n.as_str() {
                "linear" => Ok(Kernel::Linear(Linear {})),
                "rbf" => Ok(Kernel::Rbf(Rbf::default())),
                "polynomial" | "poly" => Ok(Kernel::Polynomial(Polynomial::default())),
                other => Err(serde::de::Error::custom(format!(
                    "unknown kernel {other:?}; use \"linear\", \"rbf\" or \"polynomial\""
                ))),
            },
            KernelRepr::Tagged(KernelTagged::Linear(k)) => Ok(Kernel::Linear(k)),
            KernelRepr::Tagged(KernelTagged::Rbf(k)) => Ok(Kernel::Rbf(k)),
            KernelRepr::Tagged(KernelTagged::Polynomial(k)) => Ok(Kernel::Polynomial(k)),
        }
    }
}

impl Kernel {
    /// The kernel's type name: `"linear"`, `"rbf"` or `"polynomial"`.
    pub fn type_name(&self) -> &'static str {
        match self {
            Kernel::Linear(_) => "linear",
            Kernel::Rbf(_) => "rbf",
            Kernel::Polynomial(_) => "polynomial",
        }
    }

    /// Validate the kernel's own settings.
    ///
    /// # Errors
    /// [`Error::InvalidParam`] for a non-positive gamma or a zero degree.
    pub fn check(&self) -> Result<()> {
        match self {
            Kernel::Linear(_) => Ok(()),
            Kernel::Rbf(k) => k.gamma.check(),
            Kernel::Polynomial(k) => {
                k.gamma.check()?;
                if k.degree == 0 {
                    return Err(Error::param("degree", 0, "must be at least 1"));
                }
                if !k.coef0.is_finite() {
                    return Err(Error::param("coef0", k.coef0, "must be finite"));
                }
                Ok(())
            }
        }
    }

    /// Resolve the gamma rule on training matrix `x`.
    pub fn resolve(&self, x: ArrayView2<'_, f64>) -> FittedKernel {
        match self {
            Kernel::Linear(_) => FittedKernel::Linear,
            Kernel::Rbf(k) => FittedKernel::Rbf {
                gamma: k.gamma.resolve(x),
            },
            Kernel::Polynomial(k) => FittedKernel::Polynomial {
                degree: k.degree,
                gamma: k.gamma.resolve(x),
                coef0: k.coef0,
            },
        }
    }
}

/// A kernel with every setting resolved to numbers; what a fitted SVM evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum FittedKernel {
    /// `a·b`.
    Linear,
    /// `exp(-gamma · |a - b|²)`.
    Rbf {
        /// Width.
        gamma: f64,
    },
    /// `(gamma · a·b + coef0)^degree`.
    Polynomial {
        /// Degree.
        degree: u32,
        /// Scale.
        gamma: f64,
        /// Constant.
        coef0: f64,
    },
}

impl FittedKernel {
    /// `k(a, b)` for two vectors of equal length.
    ///
    /// ```
    /// use tactile_learn::svm::FittedKernel;
    /// let k = FittedKernel::Rbf { gamma: 0.5 };
    /// assert!((k.eval(&[0.0, 0.0], &[1.0, 1.0]) - (-1.0f64).exp()).abs() < 1e-15);
    /// ```
    pub fn eval(&self, a: &[f64], b: &[f64]) -> f64 {
        match *self {
            FittedKernel::Linear => dot(a, b),
            FittedKernel::Rbf { gamma } => {
                let d2: f64 = a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum();
                (-gamma * d2).exp()
            }
            FittedKernel::Polynomial {
                degree,
                gamma,
                coef0,
            } => powi(gamma * dot(a, b) + coef0, degree),
        }
    }

    /// The kernel matrix `K[i, j] = k(a_i, b_j)` (rows of `a` × rows of `b`).
    ///
    /// Built from one matrix product (`a · bᵀ`, matrixmultiply); for the RBF kernel the
    /// squared distances come from `|a|² + |b|² - 2 a·b` after both sides are centred on
    /// the mean of `b`, which keeps the cancellation error small for data far from the
    /// origin. Complexity O(n_a · n_b · d).
    ///
    /// ```
    /// use tactile_learn::svm::FittedKernel;
    /// let a = ndarray::array![[1.0, 2.0], [0.0, 1.0]];
    /// let k = FittedKernel::Linear.matrix(a.view(), a.view());
    /// assert_eq!(k, ndarray::array![[5.0, 2.0], [2.0, 1.0]]);
    /// ```
    pub fn matrix(&self, a: ArrayView2<'_, f64>, b: ArrayView2<'_, f64>) -> Array2<f64> {
        match *self {
            FittedKernel::Linear => a.dot(&b.t()),
            FittedKernel::Polynomial {
                degree,
                gamma,
                coef0,
            } => {
                let mut k = a.dot(&b.t());
                k.mapv_inplace(|v| powi(gamma * v + coef0, degree));
                k
            }
            FittedKernel::Rbf { gamma } => {
                let center: Array1<f64> = if b.nrows() > 0 {
                    b.mean_axis(Axis(0))
                        .unwrap_or_else(|| Array1::zeros(b.ncols()))
                } else {
                    Array1::zeros(b.ncols())
                };
                let ac = &a - &center;
                let bc = &b - &center;
                let sa: Vec<f64> = ac.rows().into_iter().map(|r| r.dot(&r)).collect();
                let sb: Vec<f64> = bc.rows().into_iter().map(|r| r.dot(&r)).collect();
                let mut k = ac.dot(&bc.t());
                for (i, mut row) in k.rows_mut().into_iter().enumerate() {
                    for (j, v) in row.iter_mut().enumerate() {
                        let d2 = (sa[i] + sb[j] - 2.0 * *v).max(0.0);
                        *v = (-gamma * d2).exp();
                    }
                }
                k
            }
        }
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn powi(v: f64, degree: u32) -> f64 {
    v.powi(i32::try_from(degree).unwrap_or(i32::MAX))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_abs_diff_eq;
    use ndarray::array;

    #[test]
    fn gamma_scale_of_constant_matrix_is_one() {
        let x = Array2::from_elem((3, 2), 4.0);
        assert_eq!(Gamma::Scale.resolve(x.view()), 1.0);
        assert_eq!(Gamma::Scale.resolve(Array2::zeros((0, 2)).view()), 1.0);
    }

    #[test]
    fn gamma_rejects_bad_values_and_names() {
        assert!(Gamma::Value(0.0).check().is_err());
        assert!(Gamma::Value(f64::NAN).check().is_err());
        assert!(serde_json::from_str::<Gamma>(r#""wide""#).is_err());
        assert_eq!(
            serde_json::from_str::<Gamma>("2").unwrap(),
            Gamma::Value(2.0)
        );
        assert_eq!(serde_json::to_string(&Gamma::Auto).unwrap(), r#""auto""#);
    }

    #[test]
    fn kernel_round_trips_through_serde() {
        for k in [
            Kernel::Linear(Linear {}),
            Kernel::Rbf(Rbf {
                gamma: Gamma::Value(0.25),
            }),
            Kernel::Polynomial(Polynomial::default()),
        ] {
            let s = serde_json::to_string(&k).unwrap();
            assert_eq!(serde_json::from_str::<Kernel>(&s).unwrap(), k, "{s}");
        }
        assert!(serde_json::from_str::<Kernel>(r#"{"type": "rbf", "width": 1}"#).is_err());
        assert!(
            Kernel::Polynomial(Polynomial {
                degree: 0,
                ..Polynomial::default()
            })
            .check()
            .is_err()
        );
    }

    #[test]
    fn matrix_agrees_with_eval_far_from_origin() {
        let a = array![[1000.0, -2000.0, 3.0], [1000.5, -2000.25, 2.0]];
        let b = array![
            [1000.25, -2000.0, 2.5],
            [999.0, -1999.0, 3.0],
            [1000.0, -2000.0, 3.0]
        ];
        for k in [
            FittedKernel::Linear,
            FittedKernel::Rbf { gamma: 0.3 },
            FittedKernel::Polynomial {
                degree: 2,
                gamma: 1e-3,
                coef0: 1.0,
            },
        ] {
            let m = k.matrix(a.view(), b.view());
            for i in 0..2 {
                for j in 0..3 {
                    let e = k.eval(a.row(i).as_slice().unwrap(), b.row(j).as_slice().unwrap());
                    assert_abs_diff_eq!(m[[i, j]], e, epsilon = 1e-9 * e.abs().max(1.0));
                }
            }
        }
    }
}
