//! [`SvmParams`] (unchecked, serde) → [`ParamGuard::check`] → [`Svm`] (validated).

use serde::{Deserialize, Serialize};
use tactile_core::{Error, ParamGuard, Result};

use super::kernel::Kernel;

/// Unchecked settings of the C-support-vector classifier.
///
/// Defaults are scikit-learn's `SVC()`: `C = 1`, RBF kernel with `gamma = "scale"`,
/// tolerance `1e-3`, libsvm's iteration cap, a 200 MB kernel cache.
///
/// ```
/// use tactile_core::ParamGuard;
/// use tactile_learn::svm::SvmParams;
/// assert!(SvmParams { c: -1.0, ..SvmParams::default() }.check().is_err());
/// let p: SvmParams = serde_json::from_str(r#"{"c": 10, "kernel": "linear"}"#).unwrap();
/// assert_eq!(p.check().unwrap().c(), 10.0);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SvmParams {
    /// Box constraint (penalty of margin violations), > 0.
    #[serde(alias = "C")]
    pub c: f64,
    /// Kernel strategy.
    pub kernel: Kernel,
    /// Stopping tolerance on the maximal violating pair (libsvm `-e`), > 0.
    pub tol: f64,
    /// Iteration cap of each binary sub-problem; `None` = libsvm's `max(10⁷, 100·l)`.
    /// Reaching it keeps the model (as libsvm and scikit-learn do, which warn) and is
    /// reported by [`super::FittedSvm::converged`].
    pub max_iter: Option<usize>,
    /// Kernel cache budget in MB: the full training kernel matrix is precomputed when it
    /// fits (8·n² bytes), otherwise kernel rows are computed on demand and the most recent
    /// ones kept within this budget.
    pub cache_mb: f64,
}

impl Default for SvmParams {
    fn default() -> Self {
        Self {
            c: 1.0,
            kernel: Kernel::default(),
            tol: 1e-3,
            max_iter: None,
            cache_mb: 200.0,
        }
    }
}

impl SvmParams {
    /// Defaults with another kernel.
    pub fn with_kernel(kernel: Kernel) -> Self {
        Self {
            kernel,
            ..Self::default()
        }
    }
}

/// A validated SVM configuration; implements [`tactile_core::Classifier`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Svm {
    pub(crate) params: SvmParams,
}

impl Svm {
    /// Box constraint.
    pub fn c(&self) -> f64 {
        self.params.c
    }

    /// Kernel strategy.
    pub fn kernel(&self) -> &Kernel {
        &self.params.kernel
    }

    /// All settings.
    pub fn params(&self) -> &SvmParams {
        &self.params
    }
}

impl ParamGuard for SvmParams {
    type Checked = Svm;

    fn check(self) -> Result<Svm> {
        if !(self.c.is_finite() && self.c > 0.0) {
            return Err(Error::param("c", self.c, "must be a finite number > 0"));
        }
        if !(self.tol.is_finite() && self.tol > 0.0) {
            return Err(Error::param("tol", self.tol, "must be a finite number > 0"));
        }
        if self.max_iter == Some(0) {
            return Err(Error::param(
                "max_iter",
                0,
                "must be at least 1 (or absent)",
            ));
        }
        if !(self.cache_mb.is_finite() && self.cache_mb > 0.0) {
            return Err(Error::param(
                "cache_mb",
                self.cache_mb,
                "must be a finite number of megabytes > 0",
            ));
        }
        self.kernel.check()?;
        Ok(Svm { params: self })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_settings_are_named() {
        let bad = [
            SvmParams {
                c: 0.0,
                ..SvmParams::default()
            },
            SvmParams {
                tol: f64::NAN,
                ..SvmParams::default()
            },
            SvmParams {
                max_iter: Some(0),
                ..SvmParams::default()
            },
            SvmParams {
                cache_mb: -1.0,
                ..SvmParams::default()
            },
        ];
        for (p, name) in bad.into_iter().zip(["c", "tol", "max_iter", "cache_mb"]) {
            match p.check() {
                Err(Error::InvalidParam { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }

    #[test]
    fn unknown_keys_are_rejected() {
        assert!(serde_json::from_str::<SvmParams>(r#"{"cc": 1}"#).is_err());
        let p: SvmParams = serde_json::from_str(r#"{"C": 2}"#).unwrap();
        assert_eq!(p.c, 2.0);
    }
}
