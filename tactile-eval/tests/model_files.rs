//! Model files across versions (issue 14): golden files of today's version for every
//! registered classifier and sequence model load and predict what they predicted when they
//! were written; a version-1 file (the bare model, as written before model files carried a
//! version) is migrated; other versions and corrupt files are refused with the path.
//!
//! The golden files in `tests/data/models/` are written by
//!
//! ```text
//! TACTILE_WRITE_GOLDEN=1 cargo test -p tactile-eval --test model_files -- --ignored
//! ```
//!
//! Regenerate them only for a deliberate format change (bump `MODEL_VERSION` and keep
//! reading the old version), never to make this test pass.

use std::path::{Path, PathBuf};

use ndarray::Array2;
use serde_json::json;
use tactile_core::{
    FittedClassifier, FittedSequenceClassifier, FittedSequenceRegressor, PluginConfig,
};
use tactile_eval::io::{self, MODEL_VERSION, parse_model, read_model, write_model};

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/models")
}

/// 36 samples, 3 features, 3 classes: a fixed formula, so the fixture is the same forever.
fn tabular() -> (Array2<f64>, Vec<usize>) {
    let n = 36;
    let x = Array2::from_shape_fn((n, 3), |(i, j)| {
        let c = (i % 3) as f64;
        c * 2.0 + ((i * 7 + j * 13) as f64 * 0.37).sin() * 0.8 + j as f64 * 0.1
    });
    let y = (0..n).map(|i| i % 3).collect();
    (x, y)
}

/// 12 sequences of 2 channels, 5 to 8 frames, 2 classes; targets for the regressor.
fn sequences() -> (Vec<Array2<f64>>, Vec<usize>, Vec<f64>) {
    let seqs: Vec<Array2<f64>> = (0..12)
        .map(|i| {
            let len = 5 + i % 4;
            Array2::from_shape_fn((len, 2), |(t, c)| {
                let class = (i % 2) as f64;
                class + ((t * 3 + c + i) as f64 * 0.5).cos() * 0.3
            })
        })
        .collect();
    let y = (0..12).map(|i| i % 2).collect();
    let targets = (0..12)
        .map(|i| (i % 2) as f64 * 1.5 + i as f64 * 0.01)
        .collect();
    (seqs, y, targets)
}

/// Parameters of each golden model: the registry's defaults, smaller where a default
/// would make a large file.
fn params(name: &str) -> serde_json::Value {
    match name {
        "mlp" => json!({"hidden": 6}),
        "lstm" | "lstm_regressor" => json!({"hidden": 3, "dense": 3, "epochs": 2, "batch_size": 4}),
        _ => json!({}),
    }
}

fn registry() -> tactile_core::Registry {
    tactile_eval::default_registry().unwrap()
}

fn classifier_names() -> Vec<String> {
    registry()
        .classifiers
        .names()
        .into_iter()
        .map(String::from)
        .collect()
}

#[derive(serde::Serialize, serde::Deserialize, Debug, PartialEq)]
struct Expected {
    predictions: serde_json::Value,
    scores: Option<Array2<f64>>,
}

fn read_expected(name: &str) -> Expected {
    let p = data_dir().join(format!("{name}.expected.json"));
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; regenerate the golden files (see the module docs)",
            p.display()
        )
    });
    serde_json::from_str(&text).unwrap()
}

fn assert_scores(name: &str, got: &Array2<f64>, want: &Array2<f64>) {
    assert_eq!(got.dim(), want.dim(), "{name}");
    for (g, w) in got.iter().zip(want) {
        approx::assert_relative_eq!(*g, *w, epsilon = 1e-12, max_relative = 1e-9);
    }
}

#[test]
fn every_registered_classifier_has_a_golden_file_that_loads_and_predicts_the_same() {
    let names = classifier_names();
    assert!(names.len() >= 6, "{names:?}");
    let (x, _) = tabular();
    for name in &names {
        let path = data_dir().join(format!("{name}.json"));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| {
            panic!("no golden model file for `{name}` ({e}); every registered classifier needs one (see the module docs)")
        });
        assert!(
            text.contains(&format!("\"version\":{MODEL_VERSION}")),
            "{name}"
        );
        let m: Box<dyn FittedClassifier> = read_model(&path).unwrap();
        let want = read_expected(name);
        let pred = m.predict(x.view()).unwrap();
        assert_eq!(json!(pred), want.predictions, "{name}");
        assert_scores(
            name,
            &m.scores(x.view()).unwrap().values,
            want.scores.as_ref().unwrap(),
        );
    }
}

#[test]
fn golden_sequence_models_load_and_predict_the_same() {
    let (seqs, _, _) = sequences();
    let m: Box<dyn FittedSequenceClassifier> = read_model(data_dir().join("lstm.json")).unwrap();
    let want = read_expected("lstm");
    assert_eq!(json!(m.predict(&seqs).unwrap()), want.predictions);
    assert_scores(
        "lstm",
        &m.scores(&seqs).unwrap().values,
        want.scores.as_ref().unwrap(),
    );
    let r: Box<dyn FittedSequenceRegressor> =
        read_model(data_dir().join("lstm_regressor.json")).unwrap();
    let want = read_expected("lstm_regressor");
    let got = r.predict(&seqs).unwrap();
    let want: Vec<f64> = serde_json::from_value(want.predictions).unwrap();
    for (g, w) in got.iter().zip(&want) {
        approx::assert_relative_eq!(*g, *w, epsilon = 1e-12, max_relative = 1e-9);
    }
}

#[test]
fn a_version_1_file_without_an_envelope_is_migrated() {
    let path = data_dir().join("knn.v1.json");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        !text.contains("\"version\""),
        "a version-1 file has no version field"
    );
    let (m, version) = parse_model::<dyn FittedClassifier>(text.as_bytes(), &path).unwrap();
    assert_eq!(version, 1);
    let (x, _) = tabular();
    let want = read_expected("knn");
    assert_eq!(json!(m.predict(x.view()).unwrap()), want.predictions);
    // re-saved, it is a version-2 file that predicts the same
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("knn.json.gz");
    write_model(&out, m.as_ref(), false).unwrap();
    let back: Box<dyn FittedClassifier> = read_model(&out).unwrap();
    assert_eq!(json!(back.predict(x.view()).unwrap()), want.predictions);
    assert!(matches!(
        write_model(&out, m.as_ref(), false),
        Err(tactile_eval::EvalError::WouldOverwrite { .. })
    ));
}

#[test]
fn other_versions_kinds_and_corrupt_files_are_refused_with_the_path() {
    let dir = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(data_dir().join("gaussian_nb.json")).unwrap();
    let cases = [
        (
            good.replace("\"version\":2", "\"version\":7"),
            vec!["version 7", "[1, 2]"],
        ),
        (
            good[..good.len() / 3].to_string(),
            vec!["corrupt or truncated"],
        ),
        (
            good.replace("\"gaussian_nb\"", "\"gone_model\""),
            vec!["gone_model"],
        ),
        ("\u{0}\u{1}garbage".to_string(), vec!["corrupt"]),
    ];
    for (i, (text, needles)) in cases.iter().enumerate() {
        let p = dir.path().join(format!("bad{i}.json"));
        std::fs::write(&p, text).unwrap();
        let e = read_model::<dyn FittedClassifier>(&p)
            .unwrap_err()
            .to_string();
        assert!(e.contains(&p.display().to_string()), "{e}");
        for n in needles {
            assert!(e.contains(n), "`{n}` missing from {e}");
        }
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    // a classifier file read as a sequence classifier
    let e = read_model::<dyn FittedSequenceClassifier>(data_dir().join("gaussian_nb.json"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("kind `classifier`, expected a sequence_classifier"),
        "{e}"
    );
}

/// Writes the golden files; see the module docs for the command.
#[test]
#[ignore = "writes tests/data/models; run with TACTILE_WRITE_GOLDEN=1 for a deliberate format change"]
fn regenerate_golden_models() {
    if std::env::var_os("TACTILE_WRITE_GOLDEN").is_none() {
        eprintln!("TACTILE_WRITE_GOLDEN is not set; nothing written");
        return;
    }
    let dir = data_dir();
    std::fs::create_dir_all(&dir).unwrap();
    let reg = registry();
    let write_expected = |name: &str, e: &Expected| {
        let p = dir.join(format!("{name}.expected.json"));
        std::fs::write(p, serde_json::to_string(e).unwrap() + "\n").unwrap();
    };
    let (x, y) = tabular();
    for name in classifier_names() {
        let clf = reg
            .classifiers
            .build(&PluginConfig::with_params(&name, params(&name)))
            .unwrap();
        let m = clf.fit(x.view(), &y).unwrap();
        write_model(dir.join(format!("{name}.json")), m.as_ref(), true).unwrap();
        if name == "knn" {
            // version 1: the bare typetag object, as files were written before the envelope
            let bare = serde_json::to_string(m.as_ref()).unwrap();
            std::fs::write(dir.join("knn.v1.json"), bare + "\n").unwrap();
        }
        let e = Expected {
            predictions: json!(m.predict(x.view()).unwrap()),
            scores: Some(m.scores(x.view()).unwrap().values),
        };
        write_expected(&name, &e);
    }
    let (seqs, ys, targets) = sequences();
    let lstm = reg
        .sequence_classifiers
        .build(&PluginConfig::with_params("lstm", params("lstm")))
        .unwrap()
        .fit(&seqs, &ys)
        .unwrap();
    write_model(dir.join("lstm.json"), lstm.as_ref(), true).unwrap();
    write_expected(
        "lstm",
        &Expected {
            predictions: json!(lstm.predict(&seqs).unwrap()),
            scores: Some(lstm.scores(&seqs).unwrap().values),
        },
    );
    let reg_m = reg
        .sequence_regressors
        .build(&PluginConfig::with_params(
            "lstm_regressor",
            params("lstm_regressor"),
        ))
        .unwrap()
        .fit(&seqs, &targets)
        .unwrap();
    write_model(dir.join("lstm_regressor.json"), reg_m.as_ref(), true).unwrap();
    write_expected(
        "lstm_regressor",
        &Expected {
            predictions: json!(reg_m.predict(&seqs).unwrap()),
            scores: None,
        },
    );
    let _ = io::MODEL_FORMAT;
}
