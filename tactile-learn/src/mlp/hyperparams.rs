//! [`MlpParams`] (unchecked, serde) → [`ParamGuard::check`] → [`Mlp`] (validated).

use serde::{Deserialize, Serialize};
use tactile_core::{Error, ParamGuard, Result};

/// Hidden-layer activation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Activation {
    /// `max(0, z)` (scikit-learn's default).
    #[default]
    Relu,
    /// `tanh(z)`.
    Tanh,
    /// `1 / (1 + e^-z)`.
    Logistic,
}

/// Output-layer function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Output {
    /// Softmax over the classes: scores are probabilities.
    #[default]
    Softmax,
    /// One logistic unit per class (each in (0, 1), not summing to one): decision scores.
    Sigmoid,
    /// Linear outputs: decision scores.
    Identity,
}

/// Training loss.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Loss {
    /// Cross-entropy `-(1/N) Σ_j log p_j[y_j]` (scikit-learn's `MLPClassifier`); needs the
    /// softmax output.
    #[default]
    CrossEntropy,
    /// Least squares on one-hot targets, paper 1 eq. (3) `J = Σ_j |y_j - ŷ_j|²`, scaled by
    /// `1/(2N)` (same minimizer; gradients comparable to the cross-entropy's). Works with
    /// every [`Output`].
    LeastSquares,
}

/// Unchecked settings of the one-hidden-layer perceptron.
///
/// Defaults are scikit-learn's `MLPClassifier(hidden_layer_sizes=(100,), max_iter=2000)`
/// with the Adam solver: relu, L2 `alpha = 1e-4`, learning rate `1e-3`, β₁ 0.9,
/// β₂ 0.999, ε 1e-8, mini-batches of `min(200, n)` shuffled every epoch, stop after
/// `n_iter_no_change = 10` epochs without the training loss improving by `tol = 1e-4`,
/// Glorot-uniform initialisation. `n_restarts` repeats training from different seeds and
/// keeps the network with the lowest final training loss (paper 1 §3.4.3).
///
/// ```
/// use tactile_core::ParamGuard;
/// use tactile_learn::mlp::{Loss, MlpParams, Output};
/// assert!(MlpParams { hidden: 0, ..MlpParams::default() }.check().is_err());
/// // cross-entropy needs softmax outputs
/// assert!(MlpParams { output: Output::Identity, ..MlpParams::default() }.check().is_err());
/// let p = MlpParams { loss: Loss::LeastSquares, output: Output::Sigmoid, ..MlpParams::default() };
/// assert!(p.check().is_ok());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MlpParams {
    /// Hidden units, ≥ 1.
    pub hidden: usize,
    /// Hidden activation.
    pub activation: Activation,
    /// Training loss.
    pub loss: Loss,
    /// Output function.
    pub output: Output,
    /// L2 penalty on the weights (not the biases), ≥ 0.
    pub alpha: f64,
    /// Adam step size, > 0.
    pub learning_rate: f64,
    /// Adam first-moment decay, in [0, 1).
    pub beta1: f64,
    /// Adam second-moment decay, in [0, 1).
    pub beta2: f64,
    /// Adam denominator guard, > 0.
    pub epsilon: f64,
    /// Mini-batch size; `None` = `min(200, n)`. Use a value ≥ n for full-batch training.
    pub batch_size: Option<usize>,
    /// Shuffle the samples every epoch.
    pub shuffle: bool,
    /// Maximum epochs, ≥ 1.
    pub max_iter: usize,
    /// Improvement the training loss must make, ≥ 0.
    pub tol: f64,
    /// Epochs without improvement before stopping, ≥ 1.
    pub n_iter_no_change: usize,
    /// Independent trainings from different initialisations; the lowest final training
    /// loss wins. ≥ 1.
    pub n_restarts: usize,
    /// Seed of the initialisation and the shuffling.
    pub seed: u64,
}

impl Default for MlpParams {
    fn default() -> Self {
        Self {
            hidden: 100,
            activation: Activation::Relu,
            loss: Loss::CrossEntropy,
            output: Output::Softmax,
            alpha: 1e-4,
            learning_rate: 1e-3,
            beta1: 0.9,
            beta2: 0.999,
            epsilon: 1e-8,
            batch_size: None,
            shuffle: true,
            max_iter: 2000,
            tol: 1e-4,
            n_iter_no_change: 10,
            n_restarts: 1,
            seed: 0,
        }
    }
}

/// A validated MLP configuration; implements [`tactile_core::Classifier`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mlp {
    pub(crate) params: MlpParams,
}

impl Mlp {
    /// All settings.
    pub fn params(&self) -> &MlpParams {
        &self.params
    }
}

fn finite_at_least(name: &str, v: f64, min: f64, strict: bool) -> Result<()> {
    let ok = v.is_finite() && if strict { v > min } else { v >= min };
    if ok {
        Ok(())
    } else {
        let op = if strict { ">" } else { "≥" };
        Err(Error::param(
            name,
            v,
            format!("must be a finite number {op} {min}"),
        ))
    }
}

impl ParamGuard for MlpParams {
    type Checked = Mlp;

    fn check(self) -> Result<Mlp> {
        if self.hidden == 0 {
            return Err(Error::param("hidden", 0, "needs at least one hidden unit"));
        }
        finite_at_least("alpha", self.alpha, 0.0, false)?;
        finite_at_least("learning_rate", self.learning_rate, 0.0, true)?;
        finite_at_least("epsilon", self.epsilon, 0.0, true)?;
        finite_at_least("tol", self.tol, 0.0, false)?;
        for (name, b) in [("beta1", self.beta1), ("beta2", self.beta2)] {
            if !(0.0..1.0).contains(&b) {
                return Err(Error::param(name, b, "must be in [0, 1)"));
            }
        }
        if self.batch_size == Some(0) {
            return Err(Error::param(
                "batch_size",
                0,
                "must be at least 1 (or absent)",
            ));
        }
        for (name, v) in [
            ("max_iter", self.max_iter),
            ("n_iter_no_change", self.n_iter_no_change),
            ("n_restarts", self.n_restarts),
        ] {
            if v == 0 {
                return Err(Error::param(name, 0, "must be at least 1"));
            }
        }
        if self.loss == Loss::CrossEntropy && self.output != Output::Softmax {
            return Err(Error::param(
                "output",
                format!("{:?}", self.output).to_lowercase(),
                "the cross-entropy loss needs the softmax output; use loss \"least_squares\" for sigmoid or identity outputs",
            ));
        }
        Ok(Mlp { params: self })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_settings_are_named() {
        let d = MlpParams::default;
        let cases = [
            (MlpParams { alpha: -1.0, ..d() }, "alpha"),
            (
                MlpParams {
                    learning_rate: 0.0,
                    ..d()
                },
                "learning_rate",
            ),
            (MlpParams { beta1: 1.0, ..d() }, "beta1"),
            (MlpParams { beta2: -0.1, ..d() }, "beta2"),
            (
                MlpParams {
                    epsilon: f64::NAN,
                    ..d()
                },
                "epsilon",
            ),
            (MlpParams { tol: -1.0, ..d() }, "tol"),
            (
                MlpParams {
                    batch_size: Some(0),
                    ..d()
                },
                "batch_size",
            ),
            (MlpParams { max_iter: 0, ..d() }, "max_iter"),
            (
                MlpParams {
                    n_iter_no_change: 0,
                    ..d()
                },
                "n_iter_no_change",
            ),
            (
                MlpParams {
                    n_restarts: 0,
                    ..d()
                },
                "n_restarts",
            ),
            (
                MlpParams {
                    output: Output::Sigmoid,
                    ..d()
                },
                "output",
            ),
        ];
        for (p, name) in cases {
            match p.check() {
                Err(Error::InvalidParam { name: n, .. }) => assert_eq!(n, name),
                other => panic!("{name}: {other:?}"),
            }
        }
    }

    #[test]
    fn config_names_are_snake_case() {
        let p: MlpParams = serde_json::from_str(
            r#"{"hidden": 8, "activation": "tanh", "loss": "least_squares", "output": "identity"}"#,
        )
        .unwrap();
        assert_eq!(p.activation, Activation::Tanh);
        assert!(p.check().is_ok());
        assert!(serde_json::from_str::<MlpParams>(r#"{"hiden": 8}"#).is_err());
    }
}
