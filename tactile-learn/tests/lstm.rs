//! The LSTM sequence learner: conformance kits, bad input, and the forward pass against
//! Keras.
//!
//! Golden numbers (`tests/lstm_keras_golden.json`) from keras 3.16.0 / tensorflow 2.22.0
//! (CPU) / numpy 2.4.6, float64, with this snippet derived from `../shared/peers/p3_lstm.py`
//! (same Masking(-1e4) → LSTM → Dense(relu) → Dense model; weights set from a fixed RNG):
//!
//! ```python
//! import numpy as np, tensorflow as tf, keras
//! keras.config.set_floatx("float64"); keras.utils.set_random_seed(0)
//! PAD = -1.0e4; C, H, D, K = 3, 4, 3, 2
//! seqs = [np.array([[0.5, -1.0, 2.0], [0.0, 0.0, 0.0], [1.5, 0.25, -0.5], [-2.0, 1.0, 0.75]]),
//!         np.array([[1.0, 1.0, 1.0], [-0.5, 0.5, 0.0]]),
//!         np.array([[0.0, 0.0, 0.0], [0.3, -0.7, 1.1], [0.0, 0.0, 0.0]])]
//! T = max(len(s) for s in seqs); xb = np.full((len(seqs), T, C), PAD)
//! for i, s in enumerate(seqs): xb[i, :len(s)] = s
//! inp = keras.Input((None, C)); x = keras.layers.Masking(PAD)(inp)
//! x = keras.layers.LSTM(H)(x); x = keras.layers.Dense(D, activation="relu")(x)
//! m = keras.Model(inp, keras.layers.Dense(K)(x)); lstm, d1, d2 = m.layers[2], m.layers[3], m.layers[4]
//! rng = np.random.default_rng(5); kw, rw, b = lstm.get_weights()
//! lstm.set_weights([rng.uniform(-0.8, 0.8, kw.shape), rng.uniform(-0.8, 0.8, rw.shape), rng.uniform(-0.5, 0.5, b.shape)])
//! d1.set_weights([rng.uniform(-0.9, 0.9, (H, D)), rng.uniform(0.0, 0.3, D)])
//! d2.set_weights([rng.uniform(-0.9, 0.9, (D, K)), rng.uniform(-0.3, 0.3, K)])
//! y = m.predict_on_batch(xb)                       # "outputs" (equal to one sequence at a time)
//! w = [a.tolist() for a in lstm.get_weights() + d1.get_weights() + d2.get_weights()]  # "weights"
//! m.compile(optimizer=keras.optimizers.SGD(0.1),
//!           loss=keras.losses.SparseCategoricalCrossentropy(from_logits=True))
//! loss = float(m.train_on_batch(xb, np.array([0, 1, 1])))   # "loss", then "weights_after_sgd"
//! ```
//! (The SGD step is checked by a unit test in `src/lstm/train.rs`.)

use approx::assert_relative_eq;
use ndarray::{Array1, Array2, array};
use tactile_core::testkit::{
    SequenceChecks, check_sequence_classifier, check_sequence_regressor, easy_sequence_problem,
};
use tactile_core::{Error, ParamGuard, SequenceClassifier, SequenceRegressor};
use tactile_learn::lstm::{
    Architecture, ClassWeight, FittedLstm, LstmParams, LstmRegressorParams, LstmWeights, Optimizer,
};

fn golden() -> serde_json::Value {
    serde_json::from_str(include_str!("lstm_keras_golden.json")).unwrap()
}

fn matrix(v: &serde_json::Value) -> Array2<f64> {
    let rows: Vec<Vec<f64>> = serde_json::from_value(v.clone()).unwrap();
    Array2::from_shape_fn((rows.len(), rows[0].len()), |(i, j)| rows[i][j])
}

fn vector(v: &serde_json::Value) -> Array1<f64> {
    Array1::from(serde_json::from_value::<Vec<f64>>(v.clone()).unwrap())
}

fn golden_sequences() -> Vec<Array2<f64>> {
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

#[test]
fn forward_pass_matches_keras() {
    let g = golden();
    let w = &g["weights"];
    let weights = LstmWeights {
        kernel: matrix(&w[0]),
        recurrent: matrix(&w[1]),
        bias: vector(&w[2]),
        dense_kernel: matrix(&w[3]),
        dense_bias: vector(&w[4]),
        out_kernel: matrix(&w[5]),
        out_bias: vector(&w[6]),
    };
    let model = FittedLstm::from_weights(weights, vec![0, 1]).unwrap();
    let got = model.logits(&golden_sequences()).unwrap();
    let want = matrix(&g["outputs"]);
    for (a, b) in got.iter().zip(&want) {
        assert_relative_eq!(a, b, max_relative = 1e-12, epsilon = 1e-14);
    }
}

fn small() -> Architecture {
    Architecture {
        hidden: 8,
        dense: 8,
        batch_size: 8,
        epochs: 40,
        seed: 3,
        standardize: false,
    }
}

fn adam(lr: f64) -> Optimizer {
    Optimizer::Adam {
        learning_rate: lr,
        beta1: 0.9,
        beta2: 0.999,
        epsilon: 1e-8,
        amsgrad: true,
    }
}

#[test]
fn classifier_conforms() {
    let clf = LstmParams {
        arch: small(),
        optimizer: adam(0.02),
        ..LstmParams::default()
    }
    .check()
    .unwrap();
    check_sequence_classifier(&clf, &SequenceChecks::default());
}

#[test]
fn interval_classifier_with_balanced_weights_conforms() {
    let clf = LstmParams {
        arch: small(),
        optimizer: adam(0.02),
        class_weight: ClassWeight::Balanced,
    }
    .check()
    .unwrap();
    check_sequence_classifier(&clf, &SequenceChecks::default());
}

#[test]
fn regressor_conforms() {
    let reg = LstmRegressorParams {
        arch: Architecture {
            epochs: 80,
            ..small()
        },
        optimizer: Optimizer::Sgd {
            learning_rate: 0.05,
            momentum: 0.9,
        },
        ..LstmRegressorParams::default()
    }
    .check()
    .unwrap();
    check_sequence_regressor(&reg, &SequenceChecks::default());
}

#[test]
fn bad_input_gives_typed_errors() {
    let clf = LstmParams {
        arch: Architecture {
            epochs: 1,
            ..small()
        },
        ..LstmParams::default()
    }
    .check()
    .unwrap();
    let (x, y, _) = easy_sequence_problem(&[0, 1], 3);
    let mut zero = x.clone();
    zero[0] = Array2::zeros((0, 3));
    assert!(matches!(clf.fit(&zero, &y), Err(Error::Empty { .. })));
    let mut nan = x.clone();
    nan[2][[0, 1]] = f64::NAN;
    assert!(matches!(
        clf.fit(&nan, &y),
        Err(Error::NonFinite { row: 0, col: 1, .. })
    ));
    assert!(matches!(
        clf.fit(&x, &vec![1; y.len()]),
        Err(Error::OneClass { .. })
    ));
    let m = clf.fit(&x, &y).unwrap();
    assert!(matches!(
        m.predict(&[Array2::zeros((5, 4))]),
        Err(Error::ShapeMismatch { .. })
    ));
    // an all-zero sequence is data and gets a prediction
    assert_eq!(m.predict(&[Array2::zeros((5, 3))]).unwrap().len(), 1);
}

#[test]
fn standardize_makes_training_invariant_to_channel_scale_and_keeps_raw_inputs() {
    // the same problem with every channel as 1000 x + 5000: standardised training sees
    // identical inputs, so the two fitted models (which take raw inputs: the scaling is folded
    // into their input kernels) predict the same probabilities
    let (x, y, _) = easy_sequence_problem(&[0, 1, 2], 4);
    let big: Vec<Array2<f64>> = x.iter().map(|s| s.mapv(|v| 1000.0 * v + 5000.0)).collect();
    let clf = LstmParams {
        arch: Architecture {
            epochs: 15,
            standardize: true,
            ..small()
        },
        optimizer: adam(0.01),
        ..LstmParams::default()
    }
    .check()
    .unwrap();
    let a = clf.fit(&x, &y).unwrap().scores(&x).unwrap().values;
    let b = clf.fit(&big, &y).unwrap().scores(&big).unwrap().values;
    let worst = a
        .iter()
        .zip(b.iter())
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst}");
    // without it the raw 1000 x + 5000 inputs saturate the gates: another model
    let raw = LstmParams {
        arch: Architecture {
            epochs: 15,
            ..small()
        },
        optimizer: adam(0.01),
        ..LstmParams::default()
    }
    .check()
    .unwrap();
    let c = raw.fit(&big, &y).unwrap().scores(&big).unwrap().values;
    let diff = a
        .iter()
        .zip(c.iter())
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(diff > 1e-3, "{diff}");
    let reg = LstmRegressorParams {
        arch: Architecture {
            epochs: 10,
            standardize: true,
            ..small()
        },
        ..LstmRegressorParams::default()
    }
    .check()
    .unwrap();
    let t: Vec<f64> = y.iter().map(|&c| c as f64).collect();
    let pa = reg.fit(&x, &t).unwrap().predict(&x).unwrap();
    let pb = reg.fit(&big, &t).unwrap().predict(&big).unwrap();
    let worst = pa
        .iter()
        .zip(&pb)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn standardized_classifier_conforms() {
    let clf = LstmParams {
        arch: Architecture {
            standardize: true,
            ..small()
        },
        optimizer: adam(0.01),
        ..LstmParams::default()
    }
    .check()
    .unwrap();
    check_sequence_classifier(&clf, &SequenceChecks::default());
}
