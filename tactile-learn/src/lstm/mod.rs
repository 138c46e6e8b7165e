//! LSTM over variable-length multichannel sequences: classification, interval
//! classification and regression (paper 3, thesis 2.4 and chapter 4).
//!
//! Architecture (thesis 2.4.1; peer `../shared/peers/p3_lstm.py`): one LSTM layer of
//! `hidden` units, the output of each sequence's **last valid step** → `Dense(dense, relu)`
//! → `Dense(K)` → softmax (classification) or the value itself (regression). Batches are
//! packed with their lengths kept (see `network`): padding never enters the state, and an
//! all-zero frame is data, never a mask. Gate layout and initialisation are Keras's
//! (Glorot-uniform kernels, orthogonal recurrent kernel, unit forget bias), so weights
//! exported from Keras load through [`FittedLstm::from_weights`]; the backward pass (BPTT)
//! is written by hand and tested against finite differences.
//!
//! Heads and optimisers (thesis 4.2–4.4):
//! - object classification: [`LstmParams`] defaults, Adam with AMSGrad, cross-entropy;
//! - interval classification: `class_weight = "balanced"` (class-weighted cross-entropy);
//! - regression: [`LstmRegressorParams`] defaults, SGD with momentum, SmoothL1 loss, MAE
//!   as the metric ([`FittedLstmRegressor::mae`]).
//!
//! Training runs a fixed number of epochs over seeded shuffled mini-batches; there is no
//! early stopping (the thesis does not stop early: it trains a fixed number of epochs and
//! shows the model of a chosen epoch).
//!
//! Cost: one epoch over `N` steps in total is about `6N·4H·(C + H)` flops in dense products
//! (faer, through the crate's shared `linalg`), memory `O(B·T·(C + H))` per batch.
//!
//! ```
//! use ndarray::Array2;
//! use tactile_core::{FittedSequenceClassifier, ParamGuard, ScoreKind, SequenceClassifier};
//! use tactile_learn::lstm::{Architecture, LstmParams, Optimizer};
//! // class 1 has a positive level on channel 0, class 0 a negative one; lengths differ
//! let x: Vec<Array2<f64>> = (0..8)
//!     .map(|i| Array2::from_elem((3 + i % 4, 2), if i % 2 == 1 { 1.0 } else { -1.0 }))
//!     .collect();
//! let y: Vec<usize> = (0..8).map(|i| i % 2).collect();
//! let p = LstmParams {
//!     arch: Architecture { hidden: 8, dense: 8, batch_size: 4, epochs: 60, seed: 1, standardize: false },
//!     optimizer: Optimizer::Adam { learning_rate: 0.02, beta1: 0.9, beta2: 0.999, epsilon: 1e-8, amsgrad: true },
//!     ..LstmParams::default()
//! };
//! let model = p.check().unwrap().fit(&x, &y).unwrap();
//! assert_eq!(model.predict(&x).unwrap(), y);
//! let s = model.scores(&x).unwrap();
//! assert_eq!(s.kind, ScoreKind::Probability);
//! ```

mod hyperparams;
mod network;
mod train;

pub use hyperparams::{
    Architecture, ClassWeight, Lstm, LstmParams, LstmRegressor, LstmRegressorParams, Optimizer,
    RegressionLoss,
};
pub use network::LstmWeights;
pub use train::{FittedLstm, FittedLstmRegressor};

use tactile_core::{Registry, Result, params_from_json};

/// The three sequences of the Keras golden problem (`tests/lstm.rs`).
#[cfg(test)]
pub(crate) fn golden_sequences() -> Vec<ndarray::Array2<f64>> {
    use ndarray::array;
    vec![
        array![
            [0.5, -1.0, 2.0],
            [0.0, 0.0, 0.0],
            [1.5, 0.25, -0.5],
            [-2.0, 1.0, 0.75]
        ],
        array![[1.0, 1.0, 1.0], [-0.5, 0.5, 0.0]],
        array![[0.0, 0.0, 0.0], [0.3, -0.7, 1.1], [0.0, 0.0, 0.0]],
    ]
}

/// Register `"lstm"` (sequence classifier; `"class_weight": "balanced"` for intervals) and
/// `"lstm_regressor"` (sequence regressor).
///
/// ```
/// use tactile_core::{PluginConfig, Registry};
/// let mut reg = Registry::new();
/// tactile_learn::lstm::register(&mut reg).unwrap();
/// let cfg = PluginConfig::with_params("lstm", serde_json::json!({"hidden": 16, "class_weight": "balanced"}));
/// assert_eq!(reg.sequence_classifiers.build(&cfg).unwrap().name(), "lstm");
/// let bad = PluginConfig::with_params("lstm", serde_json::json!({"hidden": 0}));
/// assert!(reg.sequence_classifiers.build(&bad).is_err());
/// assert_eq!(reg.sequence_regressors.names(), vec!["lstm_regressor"]);
/// ```
///
/// # Errors
/// [`tactile_core::Error::DuplicatePlugin`] on a duplicate name.
pub fn register(reg: &mut Registry) -> Result<()> {
    reg.sequence_classifiers.register(
        "lstm",
        "LSTM over variable-length sequences (Adam/AMSGrad, cross-entropy; balanced class weights for intervals)",
        |p| Ok(Box::new(params_from_json::<LstmParams>("lstm", p)?)),
    )?;
    reg.sequence_regressors.register(
        "lstm_regressor",
        "LSTM regression over variable-length sequences (SGD with momentum, SmoothL1)",
        |p| {
            Ok(Box::new(params_from_json::<LstmRegressorParams>(
                "lstm_regressor",
                p,
            )?))
        },
    )
}
