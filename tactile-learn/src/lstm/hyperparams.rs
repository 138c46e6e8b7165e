//! [`LstmParams`] / [`LstmRegressorParams`] (unchecked, serde) → [`ParamGuard::check`] →
//! [`Lstm`] / [`LstmRegressor`] (validated).

use serde::{Deserialize, Serialize};
use tactile_core::{Error, ParamGuard, Result};

/// Optimiser of a training run (PyTorch's update rules, which the thesis used).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Optimizer {
    /// Adam; with `amsgrad` the denominator uses the running maximum of the second moment
    /// (`torch.optim.Adam(amsgrad=True)`, thesis 4.2).
    Adam {
        /// Step size, > 0.
        learning_rate: f64,
        /// First-moment decay, in [0, 1).
        beta1: f64,
        /// Second-moment decay, in [0, 1).
        beta2: f64,
        /// Denominator guard, > 0 (PyTorch 1e-8, Keras 1e-7).
        epsilon: f64,
        /// AMSGrad variant.
        amsgrad: bool,
    },
    /// SGD with momentum, `v ← μ·v + g`, `p ← p − lr·v` (`torch.optim.SGD`; thesis 4.4).
    Sgd {
        /// Step size, > 0.
        learning_rate: f64,
        /// Momentum μ, in [0, 1).
        momentum: f64,
    },
}

impl Optimizer {
    /// Adam with AMSGrad at PyTorch's defaults (lr 1e-3, β 0.9 / 0.999, ε 1e-8).
    pub const fn amsgrad() -> Self {
        Optimizer::Adam {
            learning_rate: 1e-3,
            beta1: 0.9,
            beta2: 0.999,
            epsilon: 1e-8,
            amsgrad: true,
        }
    }

    /// SGD, lr 0.01, momentum 0.9.
    pub const fn sgd_momentum() -> Self {
        Optimizer::Sgd {
            learning_rate: 0.01,
            momentum: 0.9,
        }
    }

    fn check(&self) -> Result<()> {
        let unit = |n: &str, v: f64| {
            if (0.0..1.0).contains(&v) {
                Ok(())
            } else {
                Err(Error::param(n, v, "must be in [0, 1)"))
            }
        };
        let pos = |n: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::param(n, v, "must be a finite number > 0"))
            }
        };
        match *self {
            Optimizer::Adam {
                learning_rate,
                beta1,
                beta2,
                epsilon,
                ..
            } => {
                pos("learning_rate", learning_rate)?;
                pos("epsilon", epsilon)?;
                unit("beta1", beta1)?;
                unit("beta2", beta2)
            }
            Optimizer::Sgd {
                learning_rate,
                momentum,
            } => {
                pos("learning_rate", learning_rate)?;
                unit("momentum", momentum)
            }
        }
    }
}

/// Class weights of the cross-entropy.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClassWeight {
    /// Every sequence counts the same (object classification, thesis 4.2).
    #[default]
    Uniform,
    /// `w_k = n / (K · n_k)`, loss `Σ w_{y_i} ℓ_i / Σ w_{y_i}` (PyTorch's weighted
    /// `CrossEntropyLoss`): the interval classification of thesis 2.4.2 / 4.3, where the
    /// stiffer / denser intervals have fewer foams.
    Balanced,
}

/// Regression loss.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum RegressionLoss {
    /// PyTorch's `SmoothL1Loss(beta)`: `0.5 e²/β` for `|e| < β`, else `|e| − 0.5 β`
    /// (thesis 4.4, `beta = 1`).
    SmoothL1 {
        /// Switch point, > 0.
        beta: f64,
    },
    /// Mean squared error (the peer script's regression loss).
    Mse,
}

/// Settings shared by the classifier and the regressor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Architecture {
    /// LSTM units H, ≥ 1 (thesis and peer: 64).
    pub hidden: usize,
    /// Units of the first linear layer (relu), ≥ 1 (peer: 64).
    pub dense: usize,
    /// Sequences per mini-batch, ≥ 1 (peer: 32).
    pub batch_size: usize,
    /// Training epochs, ≥ 1 (no early stopping: the thesis trains a fixed number of
    /// epochs and reports the model of a chosen epoch).
    pub epochs: usize,
    /// Seed of the initialisation and of the per-epoch shuffling.
    pub seed: u64,
    /// Standardise every input channel over the training frames (mean 0, sd 1; a constant
    /// channel is only centred) while training. The scaling is folded into the fitted input
    /// kernel and gate biases afterwards, so the model takes raw sequences and its file is
    /// unchanged. Off by default: the thesis fed raw values.
    pub standardize: bool,
}

impl Default for Architecture {
    fn default() -> Self {
        Self {
            hidden: 64,
            dense: 64,
            batch_size: 32,
            epochs: 100,
            seed: 0,
            standardize: false,
        }
    }
}

impl Architecture {
    fn check(&self) -> Result<()> {
        for (n, v) in [
            ("hidden", self.hidden),
            ("dense", self.dense),
            ("batch_size", self.batch_size),
            ("epochs", self.epochs),
        ] {
            if v == 0 {
                return Err(Error::param(n, 0, "must be at least 1"));
            }
        }
        Ok(())
    }
}

/// Unchecked settings of the LSTM sequence classifier (object classification and, with
/// `class_weight = "balanced"`, interval classification).
///
/// ```
/// use tactile_core::ParamGuard;
/// use tactile_learn::lstm::{Architecture, LstmParams, Optimizer};
/// let p = LstmParams::default();
/// assert_eq!((p.arch.hidden, p.arch.batch_size), (64, 32));
/// assert_eq!(p.optimizer, Optimizer::amsgrad());
/// let bad = LstmParams { arch: Architecture { hidden: 0, ..Architecture::default() }, ..p };
/// assert!(bad.check().is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LstmParams {
    /// Sizes, batch, epochs, seed.
    #[serde(flatten)]
    pub arch: Architecture,
    /// Optimiser (default Adam with AMSGrad).
    pub optimizer: Optimizer,
    /// Class weights of the cross-entropy.
    pub class_weight: ClassWeight,
}

impl Default for LstmParams {
    fn default() -> Self {
        Self {
            arch: Architecture::default(),
            optimizer: Optimizer::amsgrad(),
            class_weight: ClassWeight::Uniform,
        }
    }
}

/// A validated LSTM classifier; implements [`tactile_core::SequenceClassifier`].
#[derive(Debug, Clone, PartialEq)]
pub struct Lstm {
    pub(crate) params: LstmParams,
}

impl Lstm {
    /// All settings.
    pub fn params(&self) -> &LstmParams {
        &self.params
    }
}

impl ParamGuard for LstmParams {
    type Checked = Lstm;
    fn check(self) -> Result<Lstm> {
        self.arch.check()?;
        self.optimizer.check()?;
        Ok(Lstm { params: self })
    }
}

/// Unchecked settings of the LSTM sequence regressor (thesis 4.4: SGD with momentum,
/// SmoothL1 loss, MAE as the metric).
///
/// ```
/// use tactile_core::ParamGuard;
/// use tactile_learn::lstm::{LstmRegressorParams, Optimizer, RegressionLoss};
/// let p = LstmRegressorParams::default();
/// assert_eq!(p.loss, RegressionLoss::SmoothL1 { beta: 1.0 });
/// assert_eq!(p.optimizer, Optimizer::sgd_momentum());
/// assert!(LstmRegressorParams { loss: RegressionLoss::SmoothL1 { beta: 0.0 }, ..p }.check().is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LstmRegressorParams {
    /// Sizes, batch, epochs, seed.
    #[serde(flatten)]
    pub arch: Architecture,
    /// Optimiser (default SGD with momentum 0.9, lr 0.01).
    pub optimizer: Optimizer,
    /// Loss (default SmoothL1 with β = 1).
    pub loss: RegressionLoss,
}

impl Default for LstmRegressorParams {
    fn default() -> Self {
        Self {
            arch: Architecture::default(),
            optimizer: Optimizer::sgd_momentum(),
            loss: RegressionLoss::SmoothL1 { beta: 1.0 },
        }
    }
}

/// A validated LSTM regressor; implements [`tactile_core::SequenceRegressor`].
#[derive(Debug, Clone, PartialEq)]
pub struct LstmRegressor {
    pub(crate) params: LstmRegressorParams,
}

impl LstmRegressor {
    /// All settings.
    pub fn params(&self) -> &LstmRegressorParams {
        &self.params
    }
}

impl ParamGuard for LstmRegressorParams {
    type Checked = LstmRegressor;
    fn check(self) -> Result<LstmRegressor> {
        self.arch.check()?;
        self.optimizer.check()?;
        if let RegressionLoss::SmoothL1 { beta } = self.loss
            && !(beta.is_finite() && beta > 0.0)
        {
            return Err(Error::param(
                "loss.beta",
                beta,
                "must be a finite number > 0",
            ));
        }
        Ok(LstmRegressor { params: self })
    }
}
