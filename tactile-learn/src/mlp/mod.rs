//! Multi-layer perceptron with one hidden layer, trained by Adam on mini-batches.
//!
//! Paper 1 (§3.4.3) trains an artificial neural network on the least-squares loss of its
//! eq. (3), repeats training from several random initialisations and keeps the best; its
//! peer harness uses scikit-learn's `MLPClassifier(hidden_layer_sizes=(100,))`. This module
//! offers both: the default reproduces scikit-learn (relu, softmax + cross-entropy, Adam,
//! L2 1e-4, scikit-learn's stopping rule, Glorot-uniform initialisation), and
//! `loss = "least_squares"` with `n_restarts > 1` is the paper's variant.
//!
//! ```
//! use tactile_core::{Classifier, ParamGuard, ScoreKind};
//! use tactile_learn::mlp::MlpParams;
//! let x = ndarray::array![[0.0, 0.0], [0.2, 0.1], [3.0, 3.0], [3.1, 2.9], [0.0, 3.0], [0.1, 3.2]];
//! let y = [0, 0, 1, 1, 2, 2];
//! let clf = MlpParams { hidden: 16, learning_rate: 0.05, ..MlpParams::default() }.check().unwrap();
//! let model = clf.fit(x.view(), &y).unwrap();
//! assert_eq!(model.predict(x.view()).unwrap(), y);
//! let s = model.scores(x.view()).unwrap();
//! assert_eq!(s.kind, ScoreKind::Probability);
//! assert!(s.values.rows().into_iter().all(|r| (r.sum() - 1.0).abs() < 1e-12));
//! ```
//!
//! Registered as `"mlp"` (see [`register`]); features are standardized inside the training
//! data by default (`"standardize": false` turns it off).

mod algorithm;
mod hyperparams;

pub use algorithm::FittedMlp;
pub use hyperparams::{Activation, Loss, Mlp, MlpParams, Output};

use tactile_core::{Registry, Result};

/// Register `"mlp"`.
///
/// ```
/// use tactile_core::{PluginConfig, Registry};
/// let mut reg = Registry::new();
/// tactile_learn::mlp::register(&mut reg).unwrap();
/// let cfg = PluginConfig::with_params("mlp", serde_json::json!({"hidden": 10, "loss": "least_squares", "n_restarts": 3}));
/// assert_eq!(reg.classifiers.build(&cfg).unwrap().name(), "mlp");
/// ```
///
/// # Errors
/// [`tactile_core::Error::DuplicatePlugin`] on a duplicate name.
pub fn register(reg: &mut Registry) -> Result<()> {
    crate::preprocessing::register_classifier::<MlpParams>(
        reg,
        "mlp",
        "one-hidden-layer perceptron (Adam; cross-entropy or least-squares loss; restarts)",
        true,
    )
}
