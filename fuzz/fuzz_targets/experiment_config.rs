//! Experiment files of `tactile eval --config` (`ExperimentFile::parse`), and building every
//! classifier they name from its parameters through the default registry. A file that
//! parses serializes and parses back equal.
#![no_main]
use std::path::Path;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;
use tactile_eval::cli::ExperimentFile;

fn registry() -> &'static tactile_core::Registry {
    static R: OnceLock<tactile_core::Registry> = OnceLock::new();
    R.get_or_init(|| tactile_eval::default_registry().expect("the default registry builds"))
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let path = Path::new("exp.json");
    if let Ok(f) = ExperimentFile::parse(text, path) {
        let again = serde_json::to_string(&f).expect("a parsed file serializes");
        assert_eq!(
            ExperimentFile::parse(&again, path).expect("and parses back"),
            f
        );
        for c in &f.classifiers {
            let reg = registry();
            if reg.classifiers.contains(&c.name) {
                let _ = reg.classifiers.build(c);
            } else {
                let _ = reg.transductive.build(c);
            }
        }
    }
});
