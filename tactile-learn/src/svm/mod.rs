//! Support vector classification: C-SVC with an own SMO solver, linear / RBF / polynomial
//! kernels, one-vs-one multi-class with scikit-learn-compatible decision scores.
//!
//! Paper 1 (§3.4.5) classifies pressure descriptors with an RBF SVM; paper 4 compares linear
//! and RBF SVMs per taxel pixel. Both used MATLAB / scikit-learn, i.e. libsvm; this module
//! follows libsvm's algorithm so results agree with `sklearn.svm.SVC`:
//!
//! - the dual of every binary sub-problem is solved by SMO with the second-order
//!   working-set selection of Fan, Chen & Lin (2005) (libsvm's `Solver`, stopping at
//!   tolerance `tol` = 1e-3 on the maximal violating pair; no shrinking);
//! - the kernel matrix of the training set is computed once (one matrix product) and
//!   shared by all `k(k-1)/2` pairs when it fits in `cache_mb`; beyond that, rows are
//!   computed on demand with an LRU row cache;
//! - multi-class is one-vs-one with libsvm's voting for predictions and scikit-learn's
//!   `decision_function_shape="ovr"` transform for scores.
//!
//! ```
//! use tactile_core::{Classifier, ParamGuard, ScoreKind};
//! use tactile_learn::svm::SvmParams;
//! let x = ndarray::array![[0.0, 0.0], [0.2, 0.1], [3.0, 3.0], [3.1, 2.9], [0.0, 3.0], [0.1, 3.2]];
//! let y = [0, 0, 1, 1, 2, 2];
//! let model = SvmParams::default().check().unwrap().fit(x.view(), &y).unwrap();
//! assert_eq!(model.predict(x.view()).unwrap(), y);
//! let s = model.scores(x.view()).unwrap();
//! assert_eq!(s.kind, ScoreKind::Decision);
//! assert_eq!(s.values.dim(), (6, 3));
//! assert_eq!(s.argmax(), vec![0, 0, 1, 1, 2, 2]);
//! ```
//!
//! Registered names (see [`register`]): `"svm"` (kernel in the params, default RBF with
//! `gamma = "scale"`), `"svm_linear"`, `"svm_rbf"`; all standardize features inside the
//! training data by default (`"standardize": false` turns it off).

mod algorithm;
mod hyperparams;
mod kernel;
mod smo;

pub use algorithm::FittedSvm;
pub use hyperparams::{Svm, SvmParams};
pub use kernel::{FittedKernel, Gamma, Kernel, Linear, Polynomial, Rbf};

use tactile_core::{Classifier, Error, Registry, Result};

use crate::preprocessing::build_classifier;

/// The factory of an alias with a fixed kernel type: fill in `kernel` when absent, refuse
/// another kernel type.
fn build_alias(
    name: &str,
    kernel: &'static str,
    params: &serde_json::Value,
) -> Result<Box<dyn Classifier>> {
    let mut params = match params {
        serde_json::Value::Null => serde_json::json!({}),
        other => other.clone(),
    };
    if let serde_json::Value::Object(map) = &mut params {
        match map.get("kernel") {
            None => {
                map.insert("kernel".into(), serde_json::Value::String(kernel.into()));
            }
            Some(k) => {
                let given: Kernel =
                    serde_json::from_value(k.clone()).map_err(|source| Error::Config {
                        kind: "classifier".into(),
                        name: name.into(),
                        source,
                    })?;
                if given.type_name() != kernel {
                    return Err(Error::param(
                        "kernel",
                        k,
                        format!("`{name}` uses the {kernel} kernel; use `svm` for others"),
                    ));
                }
            }
        }
    }
    build_classifier::<SvmParams>(name, &params, true)
}

/// Register `"svm"`, `"svm_linear"` and `"svm_rbf"`.
///
/// ```
/// use tactile_core::{PluginConfig, Registry};
/// let mut reg = Registry::new();
/// tactile_learn::svm::register(&mut reg).unwrap();
/// let cfg = PluginConfig::with_params("svm_rbf", serde_json::json!({"kernel": {"type": "rbf", "gamma": 0.1}}));
/// assert_eq!(reg.classifiers.build(&cfg).unwrap().name(), "svm");
/// let clash = PluginConfig::with_params("svm_linear", serde_json::json!({"kernel": "rbf"}));
/// assert!(reg.classifiers.build(&clash).is_err());
/// ```
///
/// # Errors
/// [`Error::DuplicatePlugin`] on a duplicate name.
pub fn register(reg: &mut Registry) -> Result<()> {
    reg.classifiers.register(
        "svm",
        "C-SVC (own SMO, one-vs-one; kernel linear / rbf / polynomial, default rbf gamma=scale)",
        |params| build_classifier::<SvmParams>("svm", params, true),
    )?;
    reg.classifiers.register(
        "svm_linear",
        "C-SVC with the linear kernel (paper 4)",
        |params| build_alias("svm_linear", "linear", params),
    )?;
    reg.classifiers.register(
        "svm_rbf",
        "C-SVC with the RBF kernel, gamma=scale by default (papers 1 and 4)",
        |params| build_alias("svm_rbf", "rbf", params),
    )?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use tactile_core::PluginConfig;

    fn reg() -> Registry {
        let mut r = Registry::new();
        register(&mut r).unwrap();
        r
    }

    #[test]
    fn aliases_fix_the_kernel_and_standardize_by_default() {
        let r = reg();
        let x = ndarray::array![[0.0, 100.0], [0.1, 300.0], [3.0, 100.0], [3.1, 300.0]];
        let y = [0, 0, 1, 1];
        for name in ["svm", "svm_linear", "svm_rbf"] {
            let clf = r.classifiers.build(&PluginConfig::named(name)).unwrap();
            let m = clf.fit(x.view(), &y).unwrap();
            assert_eq!(m.predict(x.view()).unwrap(), y, "{name}");
            let json = serde_json::to_value(&m).unwrap();
            assert_eq!(json["model"], "standardized", "{name}");
            let plain = r
                .classifiers
                .build(&PluginConfig::with_params(
                    name,
                    serde_json::json!({"standardize": false}),
                ))
                .unwrap();
            let json = serde_json::to_value(plain.fit(x.view(), &y).unwrap()).unwrap();
            assert_eq!(json["model"], "svm", "{name}");
            let kernel = &json["kernel"]["type"];
            match name {
                "svm_linear" => assert_eq!(kernel, "linear"),
                _ => assert_eq!(kernel, "rbf"),
            }
        }
    }

    #[test]
    fn bad_configs_are_typed_errors() {
        let r = reg();
        let cases = [
            ("svm", serde_json::json!({"c": 0})),
            ("svm", serde_json::json!({"kernel": "sigmoid"})),
            ("svm", serde_json::json!({"gama": 1})),
            ("svm_rbf", serde_json::json!({"kernel": "linear"})),
            ("svm_linear", serde_json::json!({"kernel": {"type": "rbf"}})),
            (
                "svm_rbf",
                serde_json::json!({"kernel": {"type": "rbf", "gamma": -1}}),
            ),
        ];
        for (name, params) in cases {
            let e = r
                .classifiers
                .build(&PluginConfig::with_params(name, params.clone()))
                .err();
            assert!(
                matches!(e, Some(Error::InvalidParam { .. } | Error::Config { .. })),
                "{name} {params}: {e:?}"
            );
        }
    }
}
