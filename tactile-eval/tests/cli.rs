//! End-to-end tests of the `tactile` binary: exit codes, one-line errors, no overwriting
//! without `--force`, and the whole import → split → fit → metrics → report path.

use std::path::Path;
use std::process::{Command, Output};

fn tactile(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tactile"))
        .args(args)
        .output()
        .expect("the tactile binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A small separable CSV with a group column: two classes, three objects each.
fn write_csv(dir: &Path) -> String {
    let mut s = String::from("f1,f2,label,object\n");
    for i in 0..24 {
        let class = i % 2;
        let x = class as f64 * 5.0 + (i as f64 * 0.37).sin();
        let y = -(class as f64) * 3.0 + (i as f64 * 0.91).cos();
        s.push_str(&format!(
            "{x},{y},{},obj{}\n",
            ["cup", "ball"][class],
            i % 6
        ));
    }
    let p = dir.join("table.csv");
    std::fs::write(&p, s).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn eval_runs_end_to_end_and_refuses_to_overwrite() {
    let dir = tempfile::tempdir().unwrap();
    let csv = write_csv(dir.path());
    let out = dir.path().join("out");
    let out_s = out.to_string_lossy().into_owned();
    let args = [
        "eval",
        "--data",
        &csv,
        "--label-col",
        "label",
        "--group-col",
        "object",
        "--classifiers",
        "gaussian_nb,knn",
        "--folds",
        "3",
        "--grouped",
        "--out",
        &out_s,
    ];
    let o = tactile(&args);
    assert!(o.status.success(), "eval failed: {}", stderr(&o));
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert_eq!(results["classifiers"].as_array().unwrap().len(), 2);
    assert_eq!(results["protocol"]["grouped"], true);
    let acc = results["classifiers"][0]["accuracy"].as_f64().unwrap();
    assert!(acc > 0.9, "separable data, accuracy {acc}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("gaussian_nb") && report.contains("cup"));
    assert!(out.join("confusion_knn.svg").exists());

    // a second run without --force must not touch the results
    let before = std::fs::read(out.join("results.json")).unwrap();
    let o = tactile(&args);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("--force"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one-line reason: {err}");
    assert_eq!(std::fs::read(out.join("results.json")).unwrap(), before);

    let mut forced = args.to_vec();
    forced.push("--force");
    assert!(tactile(&forced).status.success());
}

#[test]
fn bad_input_exits_2_with_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let csv = write_csv(dir.path());
    let out = dir.path().join("o").to_string_lossy().into_owned();
    let cases: Vec<Vec<&str>> = vec![
        vec![
            "eval",
            "--data",
            "/nonexistent/x.csv",
            "--classifiers",
            "knn",
            "--out",
            &out,
        ],
        vec![
            "eval",
            "--data",
            &csv,
            "--classifiers",
            "no_such_classifier",
            "--out",
            &out,
        ],
        vec![
            "eval",
            "--data",
            &csv,
            "--label-col",
            "nope",
            "--classifiers",
            "knn",
            "--out",
            &out,
        ],
        vec![
            "eval",
            "--data",
            &csv,
            "--classifiers",
            "knn",
            "--folds",
            "1",
            "--out",
            &out,
        ],
        vec![
            "eval",
            "--data",
            "/tmp/whatever.npy",
            "--classifiers",
            "knn",
            "--out",
            &out,
        ],
        vec!["reproduce", "paper9"],
        vec!["eval", "--data", &csv],
    ];
    for args in cases {
        let o = tactile(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).trim().is_empty(), "{args:?} printed no reason");
    }
    // our own errors (not clap's usage text) are exactly one line
    let o = tactile(&[
        "eval",
        "--data",
        &csv,
        "--classifiers",
        "no_such_classifier",
        "--out",
        &out,
    ]);
    let err = stderr(&o);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("no_such_classifier") && err.contains("gaussian_nb"),
        "{err}"
    );
}

#[test]
fn devices_lists_plugins_and_reproduce_reports_missing_papers() {
    let o = tactile(&["devices"]);
    assert!(o.status.success());
    let s = String::from_utf8_lossy(&o.stdout);
    for name in [
        "strain_gripper_sim",
        "r12_takktile_sim",
        "pressure",
        "svm_rbf",
        "kde_nb",
        "decision_tree",
    ] {
        assert!(s.contains(name), "devices does not list {name}:\n{s}");
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_string_lossy().into_owned();
    let o = tactile(&["reproduce", "paper2", "--out", &out]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).contains("not implemented"));
}

#[test]
fn export_writes_folds_that_keep_groups_together() {
    let dir = tempfile::tempdir().unwrap();
    let csv = write_csv(dir.path());
    let out = dir.path().join("export.csv");
    let out_s = out.to_string_lossy().into_owned();
    let args = [
        "export",
        "--data",
        &csv,
        "--group-col",
        "object",
        "--with-group",
        "--folds",
        "3",
        "--grouped",
        "--out",
        &out_s,
    ];
    let o = tactile(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, ["f1", "f2", "label", "group", "fold"]);
    let mut fold_of_group = std::collections::BTreeMap::new();
    for l in lines {
        let c: Vec<&str> = l.split(',').collect();
        let prev = fold_of_group.insert(c[3].to_string(), c[4].to_string());
        assert!(
            prev.is_none() || prev.as_deref() == Some(c[4]),
            "group {} straddles folds",
            c[3]
        );
    }
    assert_eq!(fold_of_group.len(), 6);
    // no overwrite without --force
    assert_eq!(tactile(&args).status.code(), Some(2));
}
