//! Paper 3's reproduction on a small protocol: the files it writes, the report's columns,
//! determinism, refusing to overwrite, a bad protocol.

use tactile_eval::EvalError;
use tactile_eval::reproduce::ReproduceOptions;
use tactile_eval::reproduce::paper3::{Protocol, run_protocol};

fn small() -> Protocol {
    Protocol {
        measurements: 4,
        validation_per_class: 2,
        hidden: 6,
        dense: 6,
        epochs_classes: 3,
        epochs_intervals: 3,
        epochs_regression: 3,
        only: [
            "foams",
            "action3-03",
            "objects4s",
            "densebin3",
            "stiffregres_new",
        ]
        .map(String::from)
        .to_vec(),
        ..Protocol::quick()
    }
}

#[test]
fn a_small_run_writes_the_report_the_json_and_the_plots() {
    let dir = tempfile::tempdir().unwrap();
    let opts = ReproduceOptions {
        out_dir: dir.path().into(),
        seed: 2,
        quick: true,
        force: false,
    };
    let s = run_protocol(&opts, &small()).unwrap();
    let out = dir.path().join("paper3");
    for f in [
        "report.md",
        "results.json",
        "confusion_foams.svg",
        "confusion_objects4s.svg",
        "squeeze_V4515_lateral_0.3_compression.svg",
        "squeeze_GV5030_opposite_0.3_active_map.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing: {:?}", s.files);
    }
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    // the thesis's numbers beside ours, the open choices, the §4.6 summary
    assert!(md.contains("| foams |") && md.contains("91.25"), "{md}");
    assert!(md.contains("never-before-seen foams"));
    assert!(md.contains("Action selection"));
    // the detector's onset beside the true one, for the default check datasets run here
    assert!(md.contains("automatic contact detector"), "{md}");
    assert!(md.contains("| foams | "));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(json["outcomes"].as_array().unwrap().len(), 5);
    assert_eq!(json["detected_onset"].as_array().unwrap().len(), 3);
    let acc = json["outcomes"][0]["accuracy_percent"].as_f64().unwrap();
    assert!((0.0..=100.0).contains(&acc));
    // the same seed again gives the same numbers; the second run must not overwrite
    assert!(matches!(
        run_protocol(&opts, &small()),
        Err(EvalError::WouldOverwrite { .. })
    ));
    let again = tempfile::tempdir().unwrap();
    run_protocol(
        &ReproduceOptions {
            out_dir: again.path().into(),
            ..opts.clone()
        },
        &small(),
    )
    .unwrap();
    let j2: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(again.path().join("paper3/results.json")).unwrap(),
    )
    .unwrap();
    let numbers = |j: &serde_json::Value| -> Vec<serde_json::Value> {
        j["outcomes"]
            .as_array()
            .unwrap()
            .iter()
            .map(|o| {
                serde_json::json!([
                    o["accuracy_percent"],
                    o["mae_hpa"],
                    o["confusion"],
                    o["per_item"]
                ])
            })
            .collect()
    };
    assert_eq!(numbers(&json), numbers(&j2));
}

#[test]
fn a_bad_protocol_fails_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let opts = ReproduceOptions {
        out_dir: dir.path().into(),
        seed: 0,
        quick: true,
        force: false,
    };
    let e = run_protocol(
        &opts,
        &Protocol {
            decimate: 0,
            ..small()
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("decimate"), "{e}");
    assert!(!dir.path().join("paper3").exists());
}
