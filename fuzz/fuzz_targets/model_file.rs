//! Model files (`parse_model`, versions 1 and 2) of every registered classifier, sequence
//! classifier and sequence regressor. A model that reads writes back (`model_to_string`)
//! to text that reads back and writes the same text again; a classifier that loads predicts
//! labels among its `classes()` or gives a typed error.
#![no_main]
use std::path::Path;

use libfuzzer_sys::fuzz_target;
use tactile_core::{FittedClassifier, FittedSequenceClassifier, FittedSequenceRegressor};
use tactile_eval::io::{ModelFile, model_to_string, parse_model};

fn round_trip<M: ModelFile + ?Sized>(data: &[u8])
where
    Box<M>: serde::de::DeserializeOwned,
{
    let path = Path::new("model.json");
    if let Ok((m, _version)) = parse_model::<M>(data, path) {
        // a model holding a value JSON cannot store is refused by the writer (typed)
        if let Ok(text) = model_to_string(m.as_ref()) {
            let (back, v) =
                parse_model::<M>(text.as_bytes(), path).expect("a written model reads back");
            assert_eq!(v, tactile_eval::io::MODEL_VERSION);
            assert_eq!(
                model_to_string(back.as_ref()).expect("and writes again"),
                text
            );
        }
    }
}

fuzz_target!(|data: &[u8]| {
    round_trip::<dyn FittedClassifier>(data);
    // a classifier that loads predicts (a value or a typed error, never a panic)
    if let Ok((m, _)) = parse_model::<dyn FittedClassifier>(data, Path::new("model.json")) {
        let n = m.n_features();
        if n <= 256 {
            let x = ndarray::Array2::from_shape_fn((2, n), |(i, j)| (i + j) as f64 * 0.5);
            if let Ok(p) = m.predict(x.view()) {
                assert!(
                    p.iter().all(|c| m.classes().contains(c)),
                    "a prediction outside classes()"
                );
            }
        }
    }
    round_trip::<dyn FittedSequenceClassifier>(data);
    round_trip::<dyn FittedSequenceRegressor>(data);
});
