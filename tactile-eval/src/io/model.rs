//! Model files: a fitted classifier, regressor, sequence classifier or sequence regressor as
//! one JSON document that carries its format version.
//!
//! # Format (`tactile-model`, version 2)
//! ```text
//! {"format":"tactile-model","version":2,"kind":"classifier","model":{"model":"knn",...}}
//! ```
//!
//! `kind` is `"classifier"`, `"regressor"`, `"sequence_classifier"` or
//! `"sequence_regressor"`; `model` is the fitted model as serde writes a
//! `Box<dyn FittedClassifier>` (and the other three traits) through `typetag`: an object whose
//! `"model"` key names the concrete type (`"knn"`, `"standardized"`, `"lstm"`, ...), so a file
//! reads back with its concrete type, built-in or a plug-in crate's, as long as that type is
//! linked into the program.
//!
//! # Versions
//! | version | what it is | read |
//! |---|---|---|
//! | 1 | the bare typetag object, `{"model":"knn",...}`, without `format`, `version` or `kind`: what `serde_json::to_string(&model)` writes, and every model file written before model files carried a version (e.g. by `examples/downstream`'s `save_model`) | yes, migrated on reading: the kind is the one asked for |
//! | 2 | the envelope above | yes; written by [`write_model`] |
//!
//! Any other version is refused with an [`EvalError::Format`] that names the file, its
//! version and the supported ones ([`MODEL_VERSIONS_READ`]); so is a file of another
//! `format`, a model of another kind than the one asked for, and a corrupt or truncated file
//! (with the line of the JSON error). A `.gz` path is written gzip-compressed, and a gzip
//! file is read transparently, as for every other file of the crate.
//!
//! Golden files of today's version for every registered classifier and sequence model live in
//! `tactile-eval/tests/data/models/` (`tests/model_files.rs` loads them and checks their
//! predictions), so a change that breaks reading them fails CI.

use std::io::{Read, Write};
use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;
use tactile_core::{
    FittedClassifier, FittedRegressor, FittedSequenceClassifier, FittedSequenceRegressor,
};

use super::{OutFile, format_err, open_read};
use crate::{EvalError, Result};

/// The `format` of a model file.
pub const MODEL_FORMAT: &str = "tactile-model";
/// The model file version [`write_model`] writes.
pub const MODEL_VERSION: u32 = 2;
/// The versions [`read_model`] reads (1: the bare typetag object, migrated on reading).
pub const MODEL_VERSIONS_READ: &[u32] = &[1, 2];

/// What a model file holds: one of the four fitted-model traits of `tactile-core`.
pub trait ModelFile: Serialize {
    /// The `kind` of the file.
    const KIND: &'static str;
}

impl ModelFile for dyn FittedClassifier {
    const KIND: &'static str = "classifier";
}

impl ModelFile for dyn FittedRegressor {
    const KIND: &'static str = "regressor";
}

impl ModelFile for dyn FittedSequenceClassifier {
    const KIND: &'static str = "sequence_classifier";
}

impl ModelFile for dyn FittedSequenceRegressor {
    const KIND: &'static str = "sequence_regressor";
}

#[derive(Serialize)]
struct Envelope<'a, M: ?Sized + Serialize> {
    format: &'static str,
    version: u32,
    kind: &'static str,
    model: &'a M,
}

/// Write `model` to `path` as a version-[`MODEL_VERSION`] model file (gzip when the name ends
/// in `.gz`); never replaces an existing file unless `force`.
///
/// ```
/// use tactile_core::{Classifier, FittedClassifier, ParamGuard};
/// use tactile_eval::io::{read_model, write_model};
/// let x = ndarray::array![[0.0], [0.1], [1.0], [1.1]];
/// let nb = tactile_learn::naive_bayes::GaussianNbParams::default().check().unwrap();
/// let fitted = nb.fit(x.view(), &[0, 0, 1, 1]).unwrap();
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("nb.json");
/// write_model(&path, fitted.as_ref(), false).unwrap();
/// let back: Box<dyn FittedClassifier> = read_model(&path).unwrap();
/// assert_eq!(back.predict(x.view()).unwrap(), vec![0, 0, 1, 1]);
/// ```
///
/// # Errors
/// [`EvalError::WouldOverwrite`] for an existing file without `force`; [`EvalError::Io`];
/// [`EvalError::Format`] when the model does not serialize (a non-finite parameter).
pub fn write_model<M: ModelFile + ?Sized>(
    path: impl AsRef<Path>,
    model: &M,
    force: bool,
) -> Result<()> {
    let path = path.as_ref();
    let text = model_to_string(model)
        .map_err(|e| format_err(path, 0, format!("cannot serialize the model: {e}")))?;
    let mut out = OutFile::create(path, force)?;
    out.write_all(text.as_bytes())
        .and_then(|()| out.write_all(b"\n"))
        .map_err(|e| EvalError::io(path, e))?;
    out.finish(path)
}

/// The model file text of `model` (what [`write_model`] writes, without the final newline).
///
/// # Errors
/// The serializer's error (a model holding NaN or infinity is refused: JSON has no place
/// for it and it would not read back).
pub fn model_to_string<M: ModelFile + ?Sized>(model: &M) -> serde_json::Result<String> {
    let text = serde_json::to_string(&Envelope {
        format: MODEL_FORMAT,
        version: MODEL_VERSION,
        kind: M::KIND,
        model,
    })?;
    // serde_json writes NaN and infinity as null, which would not read back
    let v: serde_json::Value = serde_json::from_str(&text)?;
    if contains_null_number(&v["model"]) {
        return Err(serde::ser::Error::custom(
            "the model holds a non-finite number (NaN or infinity)",
        ));
    }
    Ok(text)
}

fn contains_null_number(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Array(a) => a.iter().any(|x| x.is_null() || contains_null_number(x)),
        serde_json::Value::Object(o) => o.values().any(contains_null_number),
        _ => false,
    }
}

/// Read a model file of any version in [`MODEL_VERSIONS_READ`].
///
/// # Errors
/// [`EvalError::Io`]; [`EvalError::Format`] naming the file for corrupt JSON (with its
/// line), another `format`, an unsupported version (with the supported ones), another kind,
/// or a model type this program does not link.
pub fn read_model<M: ModelFile + ?Sized>(path: impl AsRef<Path>) -> Result<Box<M>>
where
    Box<M>: DeserializeOwned,
{
    let path = path.as_ref();
    let mut bytes = Vec::new();
    open_read(path)?
        .read_to_end(&mut bytes)
        .map_err(|e| EvalError::io(path, e))?;
    Ok(parse_model::<M>(&bytes, path)?.0)
}

/// [`read_model`] of bytes already in memory (gzip not decoded); `path` names the source
/// in errors. Returns the model and the file's version (1 for a bare model object).
///
/// # Errors
/// As [`read_model`].
pub fn parse_model<M: ModelFile + ?Sized>(bytes: &[u8], path: &Path) -> Result<(Box<M>, u32)>
where
    Box<M>: DeserializeOwned,
{
    let v: serde_json::Value = serde_json::from_slice(bytes).map_err(|e| {
        format_err(
            path,
            e.line(),
            format!("not a model file (corrupt or truncated JSON): {e}"),
        )
    })?;
    let Some(obj) = v.as_object() else {
        return Err(format_err(
            path,
            0,
            "not a model file: expected a JSON object",
        ));
    };
    let (model, version) = match obj.get("format") {
        // version 1: the bare typetag object
        None => (v.clone(), 1),
        Some(f) => {
            if f.as_str() != Some(MODEL_FORMAT) {
                return Err(format_err(
                    path,
                    0,
                    format!("`format` is {f}, not \"{MODEL_FORMAT}\"; this is not a model file"),
                ));
            }
            let version = obj.get("version").and_then(serde_json::Value::as_u64);
            let Some(version) = version.and_then(|n| u32::try_from(n).ok()) else {
                return Err(format_err(
                    path,
                    0,
                    format!(
                        "{MODEL_FORMAT} file without a valid `version` (got {}); supported versions: {MODEL_VERSIONS_READ:?}",
                        obj.get("version")
                            .map_or_else(|| "none".to_string(), ToString::to_string)
                    ),
                ));
            };
            if !MODEL_VERSIONS_READ.contains(&version) {
                return Err(format_err(
                    path,
                    0,
                    format!(
                        "{MODEL_FORMAT} version {version} is not supported; this reader reads versions {MODEL_VERSIONS_READ:?} (a newer tactile wrote it? update, or re-save the model with this version)"
                    ),
                ));
            }
            let kind = obj.get("kind").and_then(serde_json::Value::as_str);
            if kind != Some(M::KIND) {
                return Err(format_err(
                    path,
                    0,
                    format!(
                        "a model file of kind {}, expected a {}",
                        kind.map_or_else(|| "(none)".to_string(), |k| format!("`{k}`")),
                        M::KIND
                    ),
                ));
            }
            let Some(model) = obj.get("model") else {
                return Err(format_err(path, 0, "model file without a `model`"));
            };
            (model.clone(), version)
        }
    };
    let model = serde_json::from_value::<Box<M>>(model).map_err(|e| {
        format_err(
            path,
            0,
            format!("not a fitted {} this program knows: {e}", M::KIND),
        )
    })?;
    Ok((model, version))
}

#[cfg(test)]
mod tests {
    use super::*;
    use tactile_core::{Classifier, ParamGuard};

    fn fitted() -> Box<dyn FittedClassifier> {
        let x = ndarray::array![[0.0, 1.0], [0.2, 1.1], [1.0, 0.0], [1.1, 0.3]];
        tactile_learn::naive_bayes::GaussianNbParams::default()
            .check()
            .unwrap()
            .fit(x.view(), &[0, 0, 1, 1])
            .unwrap()
    }

    fn err(bytes: &[u8]) -> String {
        parse_model::<dyn FittedClassifier>(bytes, Path::new("m.json"))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn version_1_bare_objects_are_migrated() {
        let bare = serde_json::to_string(fitted().as_ref()).unwrap();
        let (m, v) = parse_model::<dyn FittedClassifier>(bare.as_bytes(), Path::new("m")).unwrap();
        assert_eq!(v, 1);
        assert_eq!(m.name(), "gaussian_nb");
        let text = model_to_string(fitted().as_ref()).unwrap();
        assert!(text.starts_with(r#"{"format":"tactile-model","version":2,"kind":"classifier","#));
        let (_, v) = parse_model::<dyn FittedClassifier>(text.as_bytes(), Path::new("m")).unwrap();
        assert_eq!(v, 2);
    }

    #[test]
    fn bad_files_are_refused_with_the_path_and_the_reason() {
        let good = model_to_string(fitted().as_ref()).unwrap();
        let e = err(good.replace("\"version\":2", "\"version\":3").as_bytes());
        assert!(
            e.starts_with("m.json:0:") && e.contains("version 3") && e.contains("[1, 2]"),
            "{e}"
        );
        let e = err(good
            .replace("\"version\":2", "\"version\":\"2\"")
            .as_bytes());
        assert!(e.contains("valid `version`"), "{e}");
        let e = err(good.replace("tactile-model", "tactile-dataset").as_bytes());
        assert!(e.contains("not a model file"), "{e}");
        let e = err(good
            .replace("\"classifier\"", "\"sequence_regressor\"")
            .as_bytes());
        assert!(
            e.contains("kind `sequence_regressor`, expected a classifier"),
            "{e}"
        );
        let e = err(&good.as_bytes()[..good.len() / 2]);
        assert!(e.starts_with("m.json:1:") && e.contains("truncated"), "{e}");
        let e = err(good.replace("gaussian_nb", "no_such_model").as_bytes());
        assert!(e.contains("no_such_model"), "{e}");
        assert!(err(b"[1,2]").contains("expected a JSON object"));
        assert!(err(b"").contains("m.json"));
    }
}
