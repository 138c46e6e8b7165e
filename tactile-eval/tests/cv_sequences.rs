//! Cross-validation of a sequence classifier (paper 3's LSTM) over variable-length
//! sequences: pooled predictions, thread independence, typed fold errors.

use tactile_core::testkit::easy_sequence_problem;
use tactile_core::{Labels, ParamGuard, SequenceDataset};
use tactile_eval::cv::{CvOptions, cross_validate_sequences};
use tactile_eval::split::Splitter;
use tactile_learn::lstm::{Architecture, LstmParams, Optimizer};

fn data() -> SequenceDataset {
    let (x, y, _) = easy_sequence_problem(&[0, 1, 2], 20);
    let c = x[0].ncols();
    let names = (0..c).map(|i| format!("ch{i}")).collect();
    let labels = Labels::new(vec!["a".into(), "b".into(), "c".into()], y).unwrap();
    SequenceDataset::new(x, names, labels).unwrap()
}

fn lstm() -> tactile_learn::lstm::Lstm {
    LstmParams {
        arch: Architecture {
            hidden: 8,
            dense: 8,
            batch_size: 8,
            epochs: 80,
            seed: 1,
            standardize: false,
        },
        // a larger step than the default 1e-3: 48 training sequences, a few hundred steps
        optimizer: Optimizer::Adam {
            learning_rate: 1e-2,
            beta1: 0.9,
            beta2: 0.999,
            epsilon: 1e-8,
            amsgrad: true,
        },
        ..LstmParams::default()
    }
    .check()
    .unwrap()
}

#[test]
fn lstm_cross_validates_on_variable_length_sequences() {
    let d = data();
    let lens: std::collections::BTreeSet<usize> = d.sequences.iter().map(|s| s.nrows()).collect();
    assert!(lens.len() > 1, "the problem must have variable lengths");
    let folds = Splitter::Stratified {
        k: 3,
        shuffle: true,
        seed: 0,
    }
    .split(&d.labels)
    .unwrap();
    let clf = lstm();
    let out =
        cross_validate_sequences(&clf, &d, &folds, &CvOptions::default(), &|_, _| {}).unwrap();
    assert_eq!(out.predictions.len(), d.n_samples());
    assert_eq!(out.scores.ncols(), 3);
    let acc = out
        .predictions
        .iter()
        .zip(&d.labels.y)
        .filter(|(a, b)| a == b)
        .count() as f64
        / d.n_samples() as f64;
    // three separable classes: chance is 1/3; fails if predictions are shuffled or constant
    assert!(acc > 0.7, "accuracy {acc}");
    let serial =
        cross_validate_sequences(&clf, &d, &folds, &CvOptions::serial(), &|_, _| {}).unwrap();
    assert_eq!(serial.predictions, out.predictions);
    assert_eq!(serial.scores, out.scores);
}

#[test]
fn a_fold_the_classifier_cannot_fit_is_a_typed_fold_error() {
    let d = data();
    // train on one class only
    let fold = tactile_eval::split::Fold {
        train: (0..d.n_samples()).filter(|&i| d.labels.y[i] == 0).collect(),
        test: (0..d.n_samples()).filter(|&i| d.labels.y[i] != 0).collect(),
    };
    let rest = tactile_eval::split::Fold {
        train: fold.test.clone(),
        test: fold.train.clone(),
    };
    let err =
        cross_validate_sequences(&lstm(), &d, &[fold, rest], &CvOptions::serial(), &|_, _| {})
            .unwrap_err();
    assert!(err.to_string().contains("fold"), "{err}");
    assert!(cross_validate_sequences(&lstm(), &d, &[], &CvOptions::serial(), &|_, _| {}).is_err());
}
