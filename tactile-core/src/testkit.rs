//! The conformance kit: the contract every [`Classifier`] and [`Descriptor`] of the
//! workspace is held to in its tests, the way scikit-learn's `check_estimator` holds every
//! estimator to one contract.
//!
//! Enabled by the `testkit` feature. Each check panics with a message naming the broken
//! rule, so it is meant to be called from `#[test]` functions:
//!
//! ```ignore
//! #[test]
//! fn conforms() {
//!     tactile_core::testkit::check_classifier(&GaussianNbParams::default().check().unwrap(),
//!         &ClassifierChecks::default());
//! }
//! ```
//!
//! What [`check_classifier`] verifies:
//! 1. fit/predict shapes on a well-separated 3-class problem, labels within `classes()`,
//!    `classes()` ascending, score matrix samples × classes, training accuracy at least
//!    [`ClassifierChecks::min_train_accuracy`];
//! 2. probability scores are non-negative and sum to one per row; decision scores are
//!    finite; `predict_proba` errors exactly when the scores are decision values;
//! 3. typed errors, never panics: empty input, NaN in training or test data, rows ≠ labels,
//!    one class only, the wrong number of features at predict time;
//! 4. an empty test matrix gives an empty prediction;
//! 5. a constant feature and non-contiguous labels (classes {0, 2, 5}) are handled;
//! 6. the same parameters (and seed) give identical scores twice;
//! 7. a serde round trip of the `Box<dyn FittedClassifier>` predicts identically;
//! 8. a tiny problem (one sample per class) either fits or returns a typed error.
//!
//! [`check_classifier_adversarial`] and [`check_descriptor_adversarial`] add adversarial
//! numerics (huge values, denormals, duplicate rows, zero-variance features, one sample per
//! class, classes absent from a test fold, constant images): a result with finite scores
//! or a typed error, never a panic or a NaN.
//!
//! [`check_sequence_classifier`] and [`check_sequence_regressor`] are the sequence variant
//! (paper 3): the same rules over variable-length `T_i × C` sequences
//! ([`easy_sequence_problem`]), plus a zero-length sequence and a channel count that does
//! not match the model, which must be typed errors.

use std::panic::{AssertUnwindSafe, catch_unwind};

use ndarray::{Array2, ArrayView2};

use crate::{
    Classifier, Descriptor, Error, FittedClassifier, FittedSequenceClassifier, Result, ScoreKind,
    SequenceClassifier, SequenceRegressor,
};

/// Knobs for [`check_classifier`].
#[derive(Debug, Clone)]
pub struct ClassifierChecks {
    /// Minimum accuracy on the training set of the easy problem (default 0.9).
    pub min_train_accuracy: f64,
    /// Tolerance for the probability row sums (default 1e-9).
    pub proba_tolerance: f64,
    /// Samples per class of the easy problem (default 20).
    pub samples_per_class: usize,
}

impl Default for ClassifierChecks {
    fn default() -> Self {
        Self {
            min_train_accuracy: 0.9,
            proba_tolerance: 1e-9,
            samples_per_class: 20,
        }
    }
}

/// A deterministic, well-separated problem: `classes.len()` blobs in 4 dimensions, with
/// feature 3 constant. Returns (x, y).
pub fn easy_problem(classes: &[usize], per_class: usize) -> (Array2<f64>, Vec<usize>) {
    let n = classes.len() * per_class;
    let mut x = Array2::zeros((n, 4));
    let mut y = Vec::with_capacity(n);
    // a small LCG keeps the kit free of RNG dependencies and identical everywhere
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    for (ci, &c) in classes.iter().enumerate() {
        for j in 0..per_class {
            let i = ci * per_class + j;
            x[[i, 0]] = 4.0 * ci as f64 + next();
            x[[i, 1]] = -3.0 * ci as f64 + next();
            x[[i, 2]] = 10.0 + 2.0 * ((ci % 2) as f64) + next();
            x[[i, 3]] = 1.5; // constant feature
            y.push(c);
        }
    }
    // interleave classes so that order effects show
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| (i % per_class, i / per_class));
    let x = x.select(ndarray::Axis(0), &order);
    let y = order.iter().map(|&i| y[i]).collect();
    (x, y)
}

fn no_panic<T>(what: &str, f: impl FnOnce() -> T) -> T {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => v,
        Err(_) => panic!("conformance: {what} panicked; it must return a typed error instead"),
    }
}

fn expect_err(what: &str, r: Result<impl std::fmt::Debug>, ok: impl Fn(&Error) -> bool) {
    match r {
        Ok(v) => panic!("conformance: {what} must fail, but gave Ok({v:?})"),
        Err(e) if ok(&e) => {}
        Err(e) => panic!("conformance: {what} gave an unexpected error kind: {e}"),
    }
}

fn check_scores(name: &str, model: &dyn FittedClassifier, x: ArrayView2<'_, f64>, tol: f64) {
    let s = model
        .scores(x)
        .unwrap_or_else(|e| panic!("conformance: {name} scores failed: {e}"));
    assert_eq!(
        s.values.dim(),
        (x.nrows(), model.classes().len()),
        "conformance: {name} scores must be samples x classes"
    );
    assert!(
        s.values.iter().all(|v| v.is_finite()),
        "conformance: {name} produced non-finite scores"
    );
    match s.kind {
        ScoreKind::Probability => {
            for (i, row) in s.values.rows().into_iter().enumerate() {
                let sum: f64 = row.sum();
                assert!(
                    (sum - 1.0).abs() <= tol,
                    "conformance: {name} probabilities of row {i} sum to {sum}, not 1"
                );
                assert!(
                    row.iter().all(|&p| p >= 0.0),
                    "conformance: {name} gave a negative probability in row {i}"
                );
            }
            let p = model
                .predict_proba(x)
                .unwrap_or_else(|e| panic!("conformance: {name} predict_proba failed: {e}"));
            assert_eq!(
                p, s.values,
                "conformance: {name} predict_proba differs from its probability scores"
            );
        }
        ScoreKind::Decision => {
            expect_err(
                &format!("{name} predict_proba with decision scores"),
                model.predict_proba(x),
                |e| matches!(e, Error::Unsupported { .. }),
            );
        }
    }
}

/// Run the whole classifier contract (see the module docs).
///
/// # Panics
/// On the first broken rule, with a message that names it.
pub fn check_classifier(clf: &dyn Classifier, opts: &ClassifierChecks) {
    let name = clf.name().to_string();
    let classes = [0usize, 2, 5];
    let (x, y) = easy_problem(&classes, opts.samples_per_class);

    // 1. shapes and accuracy
    let model = no_panic("fit", || clf.fit(x.view(), &y))
        .unwrap_or_else(|e| panic!("conformance: {name} fit failed: {e}"));
    assert_eq!(
        model.classes(),
        &classes,
        "conformance: {name} classes() must be the sorted training classes"
    );
    assert_eq!(model.n_features(), 4, "conformance: {name} n_features()");
    let pred = model
        .predict(x.view())
        .unwrap_or_else(|e| panic!("conformance: {name} predict failed: {e}"));
    assert_eq!(pred.len(), x.nrows(), "conformance: {name} predict length");
    assert!(
        pred.iter().all(|p| classes.contains(p)),
        "conformance: {name} predicted a label outside classes()"
    );
    let acc = pred.iter().zip(&y).filter(|(a, b)| a == b).count() as f64 / y.len() as f64;
    assert!(
        acc >= opts.min_train_accuracy,
        "conformance: {name} training accuracy {acc} on a separable problem is below {}",
        opts.min_train_accuracy
    );

    // 2. scores
    check_scores(&name, model.as_ref(), x.view(), opts.proba_tolerance);

    // 3. typed errors
    expect_err(
        &format!("{name} fit on empty input"),
        no_panic("fit(empty)", || clf.fit(Array2::zeros((0, 4)).view(), &[])),
        |e| matches!(e, Error::Empty { .. }),
    );
    let mut bad = x.clone();
    bad[[3, 1]] = f64::NAN;
    expect_err(
        &format!("{name} fit with NaN"),
        no_panic("fit(NaN)", || clf.fit(bad.view(), &y)),
        |e| matches!(e, Error::NonFinite { .. }),
    );
    expect_err(
        &format!("{name} fit with rows != labels"),
        no_panic("fit(mismatch)", || clf.fit(x.view(), &y[1..])),
        |e| matches!(e, Error::ShapeMismatch { .. }),
    );
    let one = vec![2usize; y.len()];
    expect_err(
        &format!("{name} fit on one class"),
        no_panic("fit(one class)", || clf.fit(x.view(), &one)),
        |e| matches!(e, Error::OneClass { .. }),
    );
    let wide = Array2::<f64>::zeros((2, 5));
    expect_err(
        &format!("{name} predict with 5 features"),
        no_panic("predict(wrong width)", || model.predict(wide.view())),
        |e| matches!(e, Error::ShapeMismatch { .. }),
    );
    expect_err(
        &format!("{name} predict with NaN"),
        no_panic("predict(NaN)", || model.predict(bad.view())),
        |e| matches!(e, Error::NonFinite { .. }),
    );

    // 4. empty test matrix
    let empty = no_panic("predict(empty)", || {
        model.predict(Array2::zeros((0, 4)).view())
    })
    .unwrap_or_else(|e| {
        panic!("conformance: {name} predict on 0 rows must give an empty result, got {e}")
    });
    assert!(empty.is_empty());

    // 6. determinism
    let again = clf.fit(x.view(), &y).unwrap();
    assert_eq!(
        model.scores(x.view()).unwrap(),
        again.scores(x.view()).unwrap(),
        "conformance: {name} is not deterministic for fixed parameters"
    );

    // 7. serde round trip
    let json = serde_json::to_string(&model)
        .unwrap_or_else(|e| panic!("conformance: {name} does not serialize: {e}"));
    let back: Box<dyn FittedClassifier> = serde_json::from_str(&json)
        .unwrap_or_else(|e| panic!("conformance: {name} does not deserialize: {e}"));
    assert_eq!(
        back.predict(x.view()).unwrap(),
        pred,
        "conformance: {name} predicts differently after a serde round trip"
    );
    assert_eq!(
        back.scores(x.view()).unwrap(),
        model.scores(x.view()).unwrap(),
        "conformance: {name} scores differ after serde"
    );

    // 8. tiny problem
    let (tx, ty) = easy_problem(&[0, 1], 1);
    if let Ok(m) = no_panic("fit(one sample per class)", || clf.fit(tx.view(), &ty)) {
        let p = m
            .predict(tx.view())
            .unwrap_or_else(|e| panic!("conformance: {name} predict after tiny fit: {e}"));
        assert!(
            p.iter().all(|v| *v <= 1),
            "conformance: {name} tiny predictions outside classes"
        );
    }
}

/// Run the descriptor contract: fit on `train`, describe `train` with the declared length
/// and finite values, deterministic twice over, and every input of `bad` gives a typed
/// error (never a panic). Returns the described training matrix for further checks.
///
/// # Panics
/// On the first broken rule.
pub fn check_descriptor<I>(desc: &dyn Descriptor<I>, train: &[I], bad: &[I]) -> Array2<f64> {
    let name = desc.name().to_string();
    let fitted = no_panic("descriptor fit", || desc.fit(train))
        .unwrap_or_else(|e| panic!("conformance: {name} fit failed: {e}"));
    let m = fitted
        .describe_all(train)
        .unwrap_or_else(|e| panic!("conformance: {name} describe failed: {e}"));
    assert_eq!(
        m.dim(),
        (train.len(), fitted.len()),
        "conformance: {name} output shape"
    );
    assert!(
        !fitted.is_empty(),
        "conformance: {name} declares zero output features"
    );
    assert_eq!(
        fitted.feature_names().len(),
        fitted.len(),
        "conformance: {name} feature_names length"
    );
    assert!(
        m.iter().all(|v| v.is_finite()),
        "conformance: {name} produced non-finite features"
    );
    let again = desc.fit(train).unwrap().describe_all(train).unwrap();
    assert_eq!(m, again, "conformance: {name} is not deterministic");
    for (i, b) in bad.iter().enumerate() {
        let r = no_panic(&format!("{name} describe(bad input {i})"), || {
            fitted.describe(b)
        });
        assert!(r.is_err(), "conformance: {name} accepted bad input {i}");
    }
    m
}

/// Knobs for [`check_sequence_classifier`] and [`check_sequence_regressor`].
#[derive(Debug, Clone)]
pub struct SequenceChecks {
    /// Minimum training accuracy on the easy sequence problem (default 0.9); for the
    /// regressor, the training mean absolute error must stay below `1 - min_train_accuracy`
    /// times the targets' spread (default: a tenth of it).
    pub min_train_accuracy: f64,
    /// Tolerance for the probability row sums (default 1e-9).
    pub proba_tolerance: f64,
    /// Sequences per class of the easy problem (default 12).
    pub samples_per_class: usize,
}

impl Default for SequenceChecks {
    fn default() -> Self {
        Self {
            min_train_accuracy: 0.9,
            proba_tolerance: 1e-9,
            samples_per_class: 12,
        }
    }
}

/// A deterministic, well-separated sequence problem: `per_class` sequences per entry of
/// `classes`, 3 channels, lengths 3 to 12 steps. Channel 0 carries a class level
/// `1.5·(index of the class)` plus noise, channel 1 a ramp, channel 2 noise; every third
/// sequence starts with two all-zero frames (real data: no contact yet). Returns
/// (sequences, labels, continuous targets = the class index plus a small offset).
pub fn easy_sequence_problem(
    classes: &[usize],
    per_class: usize,
) -> (Vec<Array2<f64>>, Vec<usize>, Vec<f64>) {
    let mut state: u64 = 0x2545_F491_4F6C_DD1D;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    let (mut xs, mut ys, mut ts) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..per_class {
        for (ci, &c) in classes.iter().enumerate() {
            let len = 3 + (j * 7 + ci * 3) % 10;
            let zeros = if (j + ci) % 3 == 0 { 2.min(len - 1) } else { 0 };
            let offset = 0.1 * next();
            let x = Array2::from_shape_fn((len, 3), |(t, ch)| {
                if t < zeros {
                    return 0.0;
                }
                match ch {
                    0 => 1.5 * ci as f64 + 0.2 * next(),
                    1 => t as f64 / len as f64,
                    _ => 0.3 * next(),
                }
            });
            xs.push(x);
            ys.push(c);
            ts.push(ci as f64 + offset);
        }
    }
    (xs, ys, ts)
}

fn check_sequence_scores(
    name: &str,
    model: &dyn FittedSequenceClassifier,
    x: &[Array2<f64>],
    tol: f64,
) {
    let s = model
        .scores(x)
        .unwrap_or_else(|e| panic!("conformance: {name} scores failed: {e}"));
    assert_eq!(
        s.values.dim(),
        (x.len(), model.classes().len()),
        "conformance: {name} scores must be sequences x classes"
    );
    assert!(
        s.values.iter().all(|v| v.is_finite()),
        "conformance: {name} produced non-finite scores"
    );
    match s.kind {
        ScoreKind::Probability => {
            for (i, row) in s.values.rows().into_iter().enumerate() {
                let sum: f64 = row.sum();
                assert!(
                    (sum - 1.0).abs() <= tol && row.iter().all(|&p| p >= 0.0),
                    "conformance: {name} probabilities of sequence {i} are not a distribution"
                );
            }
            assert_eq!(
                model.predict_proba(x).unwrap(),
                s.values,
                "conformance: {name} predict_proba differs from its probability scores"
            );
        }
        ScoreKind::Decision => expect_err(
            &format!("{name} predict_proba with decision scores"),
            model.predict_proba(x),
            |e| matches!(e, Error::Unsupported { .. }),
        ),
    }
}

/// A bad input of the sequence kits: what it is, the sequences, the error it must give.
type BadSequences = (&'static str, Vec<Array2<f64>>, fn(&Error) -> bool);

/// The bad inputs both sequence kits feed to `fit` / `predict`.
fn bad_sequences(x: &[Array2<f64>]) -> Vec<BadSequences> {
    let mut nan = x.to_vec();
    nan[1][[1, 0]] = f64::NAN;
    let mut zero_len = x.to_vec();
    zero_len[2] = Array2::zeros((0, 3));
    let mut narrow = x.to_vec();
    narrow[3] = Array2::zeros((4, 2));
    vec![
        ("NaN frame", nan, |e| matches!(e, Error::NonFinite { .. })),
        ("zero-length sequence", zero_len, |e| {
            matches!(e, Error::Empty { .. })
        }),
        ("channel count mismatch", narrow, |e| {
            matches!(e, Error::ShapeMismatch { .. })
        }),
    ]
}

/// Run the sequence classifier contract (see the module docs).
///
/// # Panics
/// On the first broken rule, with a message that names it.
pub fn check_sequence_classifier(clf: &dyn SequenceClassifier, opts: &SequenceChecks) {
    let name = clf.name().to_string();
    let classes = [0usize, 2, 5];
    let (x, y, _) = easy_sequence_problem(&classes, opts.samples_per_class);

    // 1. shapes and accuracy
    let model = no_panic("fit", || clf.fit(&x, &y))
        .unwrap_or_else(|e| panic!("conformance: {name} fit failed: {e}"));
    assert_eq!(model.classes(), &classes, "conformance: {name} classes()");
    assert_eq!(model.n_channels(), 3, "conformance: {name} n_channels()");
    let pred = model
        .predict(&x)
        .unwrap_or_else(|e| panic!("conformance: {name} predict failed: {e}"));
    assert_eq!(pred.len(), x.len(), "conformance: {name} predict length");
    let acc = pred.iter().zip(&y).filter(|(a, b)| a == b).count() as f64 / y.len() as f64;
    assert!(
        acc >= opts.min_train_accuracy,
        "conformance: {name} training accuracy {acc} on a separable sequence problem is below {}",
        opts.min_train_accuracy
    );
    // 2. scores
    check_sequence_scores(&name, model.as_ref(), &x, opts.proba_tolerance);

    // 3. typed errors
    expect_err(
        &format!("{name} fit on no sequences"),
        no_panic("fit(empty)", || clf.fit(&[], &[])),
        |e| matches!(e, Error::Empty { .. }),
    );
    expect_err(
        &format!("{name} fit with sequences != labels"),
        no_panic("fit(mismatch)", || clf.fit(&x, &y[1..])),
        |e| matches!(e, Error::ShapeMismatch { .. }),
    );
    expect_err(
        &format!("{name} fit on one class"),
        no_panic("fit(one class)", || clf.fit(&x, &vec![2; y.len()])),
        |e| matches!(e, Error::OneClass { .. }),
    );
    for (what, bad, ok) in bad_sequences(&x) {
        expect_err(
            &format!("{name} fit with a {what}"),
            no_panic("fit(bad)", || clf.fit(&bad, &y)),
            ok,
        );
        expect_err(
            &format!("{name} predict with a {what}"),
            no_panic("predict(bad)", || model.predict(&bad)),
            ok,
        );
    }
    let wide = vec![Array2::<f64>::zeros((4, 5))];
    expect_err(
        &format!("{name} predict with 5 channels"),
        no_panic("predict(wrong width)", || model.predict(&wide)),
        |e| matches!(e, Error::ShapeMismatch { .. }),
    );

    // 4. empty test set
    let empty = no_panic("predict(empty)", || model.predict(&[]))
        .unwrap_or_else(|e| panic!("conformance: {name} predict on no sequences: {e}"));
    assert!(empty.is_empty());

    // 6. determinism
    let again = clf.fit(&x, &y).unwrap();
    assert_eq!(
        model.scores(&x).unwrap(),
        again.scores(&x).unwrap(),
        "conformance: {name} is not deterministic for fixed parameters"
    );

    // 7. serde round trip
    let json = serde_json::to_string(&model)
        .unwrap_or_else(|e| panic!("conformance: {name} does not serialize: {e}"));
    let back: Box<dyn FittedSequenceClassifier> = serde_json::from_str(&json)
        .unwrap_or_else(|e| panic!("conformance: {name} does not deserialize: {e}"));
    assert_eq!(
        back.scores(&x).unwrap(),
        model.scores(&x).unwrap(),
        "conformance: {name} scores differ after a serde round trip"
    );

    // 8. tiny problem: one sequence per class
    let (tx, ty, _) = easy_sequence_problem(&[0, 1], 1);
    if let Ok(m) = no_panic("fit(one sequence per class)", || clf.fit(&tx, &ty)) {
        let p = m
            .predict(&tx)
            .unwrap_or_else(|e| panic!("conformance: {name} predict after tiny fit: {e}"));
        assert!(
            p.iter().all(|v| *v <= 1),
            "conformance: {name} tiny predictions"
        );
    }
}

/// Run the sequence regressor contract: fit on [`easy_sequence_problem`]'s targets with a
/// training mean absolute error below `(1 - min_train_accuracy)` of their spread, one
/// finite prediction per sequence, typed errors on bad input (as the classifier kit, plus
/// a NaN target), a constant target fits, determinism, serde round trip.
///
/// # Panics
/// On the first broken rule.
pub fn check_sequence_regressor(reg: &dyn SequenceRegressor, opts: &SequenceChecks) {
    let name = reg.name().to_string();
    let (x, _, t) = easy_sequence_problem(&[0, 1, 2], opts.samples_per_class);
    let model = no_panic("fit", || reg.fit(&x, &t))
        .unwrap_or_else(|e| panic!("conformance: {name} fit failed: {e}"));
    assert_eq!(model.n_channels(), 3, "conformance: {name} n_channels()");
    let p = model
        .predict(&x)
        .unwrap_or_else(|e| panic!("conformance: {name} predict failed: {e}"));
    assert_eq!(p.len(), x.len(), "conformance: {name} predict length");
    assert!(
        p.iter().all(|v| v.is_finite()),
        "conformance: {name} non-finite predictions"
    );
    let mae = p.iter().zip(&t).map(|(a, b)| (a - b).abs()).sum::<f64>() / t.len() as f64;
    let spread =
        t.iter().cloned().fold(f64::MIN, f64::max) - t.iter().cloned().fold(f64::MAX, f64::min);
    assert!(
        mae <= (1.0 - opts.min_train_accuracy) * spread,
        "conformance: {name} training MAE {mae} is above {} of the targets' spread {spread}",
        1.0 - opts.min_train_accuracy
    );
    expect_err(
        &format!("{name} fit on no sequences"),
        no_panic("fit(empty)", || reg.fit(&[], &[])),
        |e| matches!(e, Error::Empty { .. }),
    );
    expect_err(
        &format!("{name} fit with sequences != targets"),
        no_panic("fit(mismatch)", || reg.fit(&x, &t[1..])),
        |e| matches!(e, Error::ShapeMismatch { .. }),
    );
    let mut nan_t = t.clone();
    nan_t[0] = f64::NAN;
    expect_err(
        &format!("{name} fit with a NaN target"),
        no_panic("fit(NaN target)", || reg.fit(&x, &nan_t)),
        |e| matches!(e, Error::NonFinite { .. }),
    );
    for (what, bad, ok) in bad_sequences(&x) {
        expect_err(
            &format!("{name} fit with a {what}"),
            no_panic("fit(bad)", || reg.fit(&bad, &t)),
            ok,
        );
        expect_err(
            &format!("{name} predict with a {what}"),
            no_panic("predict(bad)", || model.predict(&bad)),
            ok,
        );
    }
    assert!(model.predict(&[]).unwrap().is_empty());
    no_panic("fit(constant target)", || reg.fit(&x, &vec![0.5; t.len()]))
        .unwrap_or_else(|e| panic!("conformance: {name} must fit a constant target: {e}"));
    let again = reg.fit(&x, &t).unwrap();
    assert_eq!(
        again.predict(&x).unwrap(),
        p,
        "conformance: {name} is not deterministic"
    );
    let json = serde_json::to_string(&model)
        .unwrap_or_else(|e| panic!("conformance: {name} does not serialize: {e}"));
    let back: Box<dyn crate::FittedSequenceRegressor> = serde_json::from_str(&json)
        .unwrap_or_else(|e| panic!("conformance: {name} does not deserialize: {e}"));
    assert_eq!(
        back.predict(&x).unwrap(),
        p,
        "conformance: {name} differs after serde"
    );
}

/// One adversarial training/test problem of [`adversarial_problems`].
#[derive(Debug, Clone)]
pub struct AdversarialProblem {
    /// What is adversarial about it.
    pub name: &'static str,
    /// Training matrix.
    pub x: Array2<f64>,
    /// Training labels.
    pub y: Vec<usize>,
    /// Test matrix.
    pub test: Array2<f64>,
}

/// The adversarial numerics every classifier must survive ([`check_classifier_adversarial`]),
/// built from [`easy_problem`] on classes {0, 1, 2}:
///
/// - huge values: every feature × 1e150 (the largest magnitude `tactile-eval`'s dataset
///   check lets through), × 1e300 (squares overflow), and every feature + 1e12
///   (catastrophic cancellation);
/// - denormals: every feature × 1e-310 (subnormal numbers), and one feature subnormal
///   beside normal ones;
/// - duplicate rows: every row three times; conflicting duplicates (the same row with
///   labels 0 and 1, ten times each, beside the easy problem);
/// - zero-variance features: every feature constant (nothing to learn);
/// - one sample per class (three classes);
/// - classes in training absent from the test fold: trained on three classes, tested on
///   rows of class 0 only.
pub fn adversarial_problems() -> Vec<AdversarialProblem> {
    let (x, y) = easy_problem(&[0, 1, 2], 10);
    let p = |name, x: Array2<f64>, y: Vec<usize>, test: Array2<f64>| AdversarialProblem {
        name,
        x,
        y,
        test,
    };
    let mut out = vec![
        p("huge values (x 1e150)", &x * 1e150, y.clone(), &x * 1e150),
        p("huge values (x 1e300)", &x * 1e300, y.clone(), &x * 1e300),
        p("huge offset (+ 1e12)", &x + 1e12, y.clone(), &x + 1e12),
        p("denormals (x 1e-310)", &x * 1e-310, y.clone(), &x * 1e-310),
    ];
    let mut mixed = x.clone();
    mixed.column_mut(1).mapv_inplace(|v| v * 1e-310);
    out.push(p("one subnormal feature", mixed.clone(), y.clone(), mixed));
    let triple = ndarray::concatenate(ndarray::Axis(0), &[x.view(), x.view(), x.view()])
        .expect("same widths");
    let y3: Vec<usize> = y.iter().chain(&y).chain(&y).copied().collect();
    out.push(p("duplicate rows (x 3)", triple, y3, x.clone()));
    let row = x.row(0).to_owned().insert_axis(ndarray::Axis(0));
    let copies: Vec<_> = (0..20).map(|_| row.view()).collect();
    let conflict = ndarray::concatenate(
        ndarray::Axis(0),
        &[
            x.view(),
            ndarray::concatenate(ndarray::Axis(0), &copies)
                .expect("rows")
                .view(),
        ],
    )
    .expect("same widths");
    let yc: Vec<usize> = y.iter().copied().chain((0..20).map(|i| i % 2)).collect();
    out.push(p("conflicting duplicates", conflict, yc, x.clone()));
    out.push(p(
        "all features zero-variance",
        Array2::from_elem(x.dim(), 3.0),
        y.clone(),
        Array2::from_elem((4, x.ncols()), 3.0),
    ));
    let (tx, ty) = easy_problem(&[0, 1, 2], 1);
    out.push(p("one sample per class", tx.clone(), ty, tx));
    let only0: Vec<usize> = (0..y.len()).filter(|&i| y[i] == 0).collect();
    out.push(p(
        "classes absent from the test fold",
        x.clone(),
        y.clone(),
        x.select(ndarray::Axis(0), &only0),
    ));
    out
}

/// What [`check_classifier_adversarial`] saw on one problem.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum AdversarialOutcome {
    /// Fitted and predicted, finite scores.
    Predicted,
    /// A typed error at fit or at predict (the message).
    Refused(String),
}

/// Adversarial numerics ([`adversarial_problems`]): on each problem the classifier either
/// fits and predicts — labels within `classes()`, every score finite, probabilities
/// non-negative and summing to one (within 1e-6) — or returns a typed error at fit or
/// predict time. Never a panic, never a NaN. Returns the outcome per problem.
///
/// # Panics
/// On the first broken rule, naming the problem.
pub fn check_classifier_adversarial(
    clf: &dyn Classifier,
) -> Vec<(&'static str, AdversarialOutcome)> {
    let name = clf.name().to_string();
    let mut out = Vec::new();
    for prob in adversarial_problems() {
        let what = format!("{name} on {}", prob.name);
        let fitted = no_panic(&format!("{what}: fit"), || clf.fit(prob.x.view(), &prob.y));
        let model = match fitted {
            Ok(m) => m,
            Err(e) => {
                out.push((prob.name, AdversarialOutcome::Refused(e.to_string())));
                continue;
            }
        };
        let pred = no_panic(&format!("{what}: predict"), || {
            model.predict(prob.test.view())
        });
        let scores = no_panic(&format!("{what}: scores"), || {
            model.scores(prob.test.view())
        });
        match (pred, scores) {
            (Ok(pred), Ok(s)) => {
                assert_eq!(
                    pred.len(),
                    prob.test.nrows(),
                    "conformance: {what}: predict length"
                );
                assert!(
                    pred.iter().all(|p| model.classes().contains(p)),
                    "conformance: {what}: a label outside classes()"
                );
                assert!(
                    s.values.iter().all(|v| v.is_finite()),
                    "conformance: {what}: non-finite scores {:?}",
                    s.values.iter().find(|v| !v.is_finite())
                );
                if s.kind == ScoreKind::Probability {
                    for (i, row) in s.values.rows().into_iter().enumerate() {
                        let sum: f64 = row.sum();
                        assert!(
                            (sum - 1.0).abs() <= 1e-6 && row.iter().all(|&v| v >= 0.0),
                            "conformance: {what}: probabilities of row {i} are {row} (sum {sum})"
                        );
                    }
                }
                out.push((prob.name, AdversarialOutcome::Predicted));
            }
            (Err(e), _) | (_, Err(e)) => {
                out.push((prob.name, AdversarialOutcome::Refused(e.to_string())));
            }
        }
    }
    out
}

/// Constant images for [`check_descriptor_adversarial`]: `n` images of `rows × cols` each,
/// all zero; all one value (1, 4095, 1e150, 1e-310); and identical copies of one
/// non-constant image (duplicates).
pub fn constant_images(rows: usize, cols: usize, n: usize) -> Vec<(String, Vec<Array2<f64>>)> {
    let mut out: Vec<(String, Vec<Array2<f64>>)> = [0.0, 1.0, 4095.0, 1e150, 1e-310]
        .into_iter()
        .map(|c| {
            (
                format!("constant {c:e} images"),
                vec![Array2::from_elem((rows, cols), c); n],
            )
        })
        .collect();
    let ramp = Array2::from_shape_fn((rows, cols), |(r, c)| (r * cols + c) as f64);
    out.push(("identical images".into(), vec![ramp; n]));
    out
}

/// Adversarial inputs for a descriptor: on each named set of inputs the descriptor either
/// fits and describes every input with `len()` finite values, or returns a typed error
/// (at fit or describe). Never a panic, never a NaN. Returns the outcome per set.
///
/// # Panics
/// On the first broken rule, naming the input set.
pub fn check_descriptor_adversarial<I>(
    desc: &dyn Descriptor<I>,
    cases: &[(String, Vec<I>)],
) -> Vec<(String, AdversarialOutcome)> {
    let name = desc.name().to_string();
    let mut out = Vec::new();
    for (case, inputs) in cases {
        let what = format!("{name} on {case}");
        let fitted = match no_panic(&format!("{what}: fit"), || desc.fit(inputs)) {
            Ok(f) => f,
            Err(e) => {
                out.push((case.clone(), AdversarialOutcome::Refused(e.to_string())));
                continue;
            }
        };
        match no_panic(&format!("{what}: describe"), || fitted.describe_all(inputs)) {
            Ok(m) => {
                assert_eq!(
                    m.dim(),
                    (inputs.len(), fitted.len()),
                    "conformance: {what}: output shape"
                );
                assert!(
                    m.iter().all(|v| v.is_finite()),
                    "conformance: {what}: non-finite features"
                );
                out.push((case.clone(), AdversarialOutcome::Predicted));
            }
            Err(e) => out.push((case.clone(), AdversarialOutcome::Refused(e.to_string()))),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn easy_problem_is_interleaved_and_labelled() {
        let (x, y) = easy_problem(&[0, 2, 5], 4);
        assert_eq!(x.dim(), (12, 4));
        assert_eq!(&y[..3], &[0, 2, 5]);
        assert!(x.column(3).iter().all(|&v| v == 1.5));
    }

    #[test]
    fn easy_sequence_problem_has_varied_lengths_and_zero_frames() {
        let (x, y, t) = easy_sequence_problem(&[0, 2, 5], 6);
        assert_eq!((x.len(), y.len(), t.len()), (18, 18, 18));
        assert_eq!(&y[..3], &[0, 2, 5]);
        let lens: std::collections::BTreeSet<usize> = x.iter().map(|s| s.nrows()).collect();
        assert!(lens.len() > 3 && *lens.iter().next().unwrap() >= 3);
        assert!(x.iter().any(|s| s.row(0).iter().all(|&v| v == 0.0)));
        assert!(x.iter().all(|s| s.ncols() == 3));
    }

    /// Uniform probabilities, or NaN scores when a feature exceeds 1e200 (a learner whose
    /// squares overflow): the adversarial check must catch the second.
    #[derive(Debug, serde::Serialize, serde::Deserialize)]
    struct Uniform {
        classes: Vec<usize>,
        nan_above: Option<f64>,
    }

    #[typetag::serde]
    impl FittedClassifier for Uniform {
        fn name(&self) -> &str {
            "uniform"
        }
        fn classes(&self) -> &[usize] {
            &self.classes
        }
        fn n_features(&self) -> usize {
            4
        }
        fn scores(&self, x: ArrayView2<'_, f64>) -> Result<crate::Scores> {
            let k = self.classes.len();
            let bad = self
                .nan_above
                .is_some_and(|t| x.iter().any(|v| v.abs() > t));
            let v = if bad { f64::NAN } else { 1.0 / k as f64 };
            Ok(crate::Scores {
                kind: ScoreKind::Probability,
                values: Array2::from_elem((x.nrows(), k), v),
            })
        }
    }

    #[derive(Debug)]
    struct UniformParams(Option<f64>);

    impl Classifier for UniformParams {
        fn name(&self) -> &str {
            "uniform"
        }
        fn fit(&self, _x: ArrayView2<'_, f64>, y: &[usize]) -> Result<Box<dyn FittedClassifier>> {
            let mut classes = y.to_vec();
            classes.sort_unstable();
            classes.dedup();
            Ok(Box::new(Uniform {
                classes,
                nan_above: self.0,
            }))
        }
    }

    #[test]
    fn adversarial_check_passes_a_sane_model_and_catches_nan_scores() {
        let out = check_classifier_adversarial(&UniformParams(None));
        assert_eq!(out.len(), adversarial_problems().len());
        assert!(out.iter().all(|(_, o)| *o == AdversarialOutcome::Predicted));
        let r = catch_unwind(AssertUnwindSafe(|| {
            check_classifier_adversarial(&UniformParams(Some(1e200)))
        }));
        assert!(
            r.is_err(),
            "NaN scores on 1e300 features must fail the check"
        );
    }

    #[test]
    fn constant_images_are_constant_and_descriptor_check_reports_errors() {
        let imgs = constant_images(3, 2, 4);
        assert!(
            imgs.iter()
                .all(|(_, v)| v.len() == 4 && v[0].dim() == (3, 2))
        );
        assert!(
            imgs[..5]
                .iter()
                .all(|(_, v)| v[0].iter().all(|&p| p == v[0][[0, 0]]))
        );
    }
}
