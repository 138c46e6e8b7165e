//! `tactile reproduce paper4` end to end in quick mode: files, the results document and the
//! no-overwrite rule. (Paper 1's reproduction is exercised by its unit tests and the
//! README's main command; its full run takes tens of seconds, too long for the suite.)

use tactile_eval::reproduce::{ReproduceOptions, paper4};

#[test]
fn paper4_quick_writes_report_results_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let opts = ReproduceOptions {
        out_dir: dir.path().to_path_buf(),
        seed: 3,
        quick: true,
        force: false,
    };
    let summary = paper4::run(&opts).unwrap();
    let out = dir.path().join("paper4");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(doc["paper"], 4);
    // 4 objects x 5 classifiers on the coarse scan
    assert_eq!(doc["coarse"].as_array().unwrap().len(), 20);
    for r in doc["coarse"].as_array().unwrap() {
        let a = r["accuracy"].as_f64().expect("every classifier trained");
        assert!((0.0..=1.0).contains(&a));
    }
    // 5 T values x (coarse, fine) x (svm map, label map) x 4 objects
    assert_eq!(doc["shapes"].as_array().unwrap().len(), 80);
    assert_eq!(doc["fine"].as_array().unwrap().len(), 4);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        md.contains("Table 2") && md.contains("94.85"),
        "paper numbers beside ours"
    );
    assert!(out.join("shape_square.svg").exists());
    assert!(summary.text.contains("svm_rbf"));
    // same seed, same numbers (timings aside)
    paper4::run(&ReproduceOptions {
        force: true,
        ..opts.clone()
    })
    .unwrap();
    let doc2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let accs = |d: &serde_json::Value| -> Vec<serde_json::Value> {
        d["coarse"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["accuracy"].clone())
            .collect()
    };
    assert_eq!(accs(&doc), accs(&doc2));
    assert_eq!(doc["shapes"], doc2["shapes"]);
    // existing outputs are not overwritten without force
    assert!(matches!(
        paper4::run(&opts),
        Err(tactile_eval::EvalError::WouldOverwrite { .. })
    ));
}
