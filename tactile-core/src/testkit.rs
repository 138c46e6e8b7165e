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

use std::panic::{AssertUnwindSafe, catch_unwind};

use ndarray::{Array2, ArrayView2};

use crate::{Classifier, Descriptor, Error, FittedClassifier, Result, ScoreKind};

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
}
