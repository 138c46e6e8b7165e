//! Shared fixtures of the unit tests.

use ndarray::{Array2, array};
use serde::Serialize;
use serde::de::DeserializeOwned;
use tactile_core::{Error, FittedClassifier};

/// Six rows, two well separated classes, two features.
pub(crate) fn two_blobs() -> (Array2<f64>, Vec<usize>) {
    let x = array![
        [0.0, 1.0],
        [0.2, 1.1],
        [0.1, 0.9],
        [2.0, 3.0],
        [2.2, 3.1],
        [1.9, 2.8]
    ];
    (x, vec![0, 0, 0, 1, 1, 1])
}

/// A model file is outside input: `good` (fitted on [`two_blobs`]) serialized, one JSON
/// field replaced (a JSON pointer and its new value) and read back must give a typed
/// `ShapeMismatch` from `scores` and an error from `predict`, never a panic; `also` runs
/// further checks on each corrupt model. `good` itself must still score.
pub(crate) fn assert_corrupt_rejected<M>(
    good: &M,
    mutations: &[(&str, serde_json::Value)],
    also: impl Fn(&M, &str),
) where
    M: FittedClassifier + Serialize + DeserializeOwned,
{
    let (x, _) = two_blobs();
    let json = serde_json::to_value(good).unwrap();
    for (pointer, value) in mutations {
        let mut bad = json.clone();
        *bad.pointer_mut(pointer).expect("field of the model") = value.clone();
        let bad: M = serde_json::from_value(bad).unwrap();
        assert!(
            matches!(bad.scores(x.view()), Err(Error::ShapeMismatch { .. })),
            "{pointer}"
        );
        assert!(bad.predict(x.view()).is_err(), "{pointer}");
        also(&bad, pointer);
    }
    assert!(good.scores(x.view()).is_ok());
}
