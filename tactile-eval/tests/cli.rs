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
        // descriptors: unknown, unparsable parameters, on a table instead of images
        vec![
            "eval",
            "--data",
            &csv,
            "--classifiers",
            "knn",
            "--descriptor",
            "no_such_descriptor",
            "--out",
            &out,
        ],
        vec![
            "eval",
            "--data",
            &csv,
            "--classifiers",
            "knn",
            "--descriptor",
            "x",
            "--descriptor-params",
            "{",
            "--out",
            &out,
        ],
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
fn devices_lists_plugins_and_every_papers_reproduction() {
    let o = tactile(&["devices"]);
    assert!(o.status.success());
    let s = String::from_utf8_lossy(&o.stdout);
    for name in [
        "strain_gripper_sim",
        "r12_takktile_sim",
        "wrt102_sim",
        "sdh2_sim",
        "frh4_sim",
        "pressure",
        "svm_rbf",
        "kde_nb",
        "decision_tree",
    ] {
        assert!(s.contains(name), "devices does not list {name}:\n{s}");
    }
    // every paper has a reproduction (paper 3's own run is tested in reproduce_paper3.rs)
    for p in 1..=5 {
        assert!(
            s.contains(&format!("paper {p}: tactile reproduce paper{p}")),
            "devices does not list paper {p}:\n{s}"
        );
    }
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

/// A CSV from rows of `(features, label, group)`.
fn write_rows(dir: &Path, name: &str, header: &str, rows: &[String]) -> String {
    let p = dir.join(name);
    std::fs::write(&p, format!("{header}\n{}\n", rows.join("\n"))).unwrap();
    p.to_string_lossy().into_owned()
}

/// `tactile eval` on `csv` with extra arguments; the output directory is fresh.
fn eval_csv(dir: &Path, csv: &str, extra: &[&str]) -> Output {
    let out = dir.join(format!("out_{}", extra.len()));
    let out_s = out.to_string_lossy().into_owned();
    let mut args = vec![
        "eval",
        "--data",
        csv,
        "--label-col",
        "label",
        "--group-col",
        "object",
        "--classifiers",
        "gaussian_nb,svm",
        "--out",
        &out_s,
        "--force",
    ];
    args.extend_from_slice(extra);
    tactile(&args)
}

fn rows(n: usize, f: impl Fn(usize) -> (String, String, String)) -> Vec<String> {
    (0..n)
        .map(|i| {
            let (x, label, group) = f(i);
            format!("{x},{label},{group}")
        })
        .collect()
}

/// Exit 2, one line, containing every needle; nothing fitted (no results written).
fn assert_refused(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
    assert!(!err.contains("failed on fold"), "{err}");
}

#[test]
fn dataset_problems_exit_2_before_anything_is_fitted() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let header = "f1,f2,label,object";
    let sep = |i: usize| format!("{},{}", i % 2, (i * 7 % 5) as f64 * 0.1);

    // one class only
    let csv = write_rows(
        d,
        "one_class.csv",
        header,
        &rows(30, |i| (sep(i), "cup".into(), format!("o{}", i % 6))),
    );
    assert_refused(&eval_csv(d, &csv, &[]), &["all 30 samples", "`cup`"]);

    // NaN and inf cells: the reader names file, line and column
    for (name, bad) in [("nan.csv", "nan"), ("inf.csv", "-inf")] {
        let csv = write_rows(
            d,
            name,
            header,
            &rows(30, |i| {
                let x = if i == 4 { format!("0.5,{bad}") } else { sep(i) };
                (x, ["cup", "ball"][i % 2].into(), format!("o{}", i % 6))
            }),
        );
        assert_refused(&eval_csv(d, &csv, &[]), &[name, ":6:", "`f2`"]);
    }

    // ±1e308: finite, but its squares overflow (used to be "svm failed on fold 1")
    let csv = write_rows(
        d,
        "huge.csv",
        header,
        &rows(30, |i| {
            let big = if i % 2 == 0 { "1e308" } else { "-1e308" };
            (
                format!("{big},{}", i as f64 * 0.1),
                ["cup", "ball"][i % 2].into(),
                format!("o{}", i % 6),
            )
        }),
    );
    assert_refused(&eval_csv(d, &csv, &[]), &["row 0", "`f1`", "1e308"]);

    // grouped with fewer groups than folds
    let csv = write_rows(
        d,
        "few_groups.csv",
        header,
        &rows(30, |i| {
            (sep(i), ["cup", "ball"][i % 2].into(), format!("o{}", i % 4))
        }),
    );
    assert_refused(
        &eval_csv(d, &csv, &["--grouped", "--folds", "5"]),
        &["4 groups", "5 grouped folds", "--folds 4"],
    );
    // fewer samples than folds
    assert_refused(
        &eval_csv(d, &csv, &["--folds", "31"]),
        &["30 samples", "31 folds"],
    );
    // bad --jobs and --repeats values
    assert_refused(&eval_csv(d, &csv, &["--jobs", "0"]), &["jobs"]);
    assert_refused(&eval_csv(d, &csv, &["--repeats", "0"]), &["repeats"]);
}

#[test]
fn small_classes_and_constant_features_are_warnings_in_stderr_and_notes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // class `rare` has 2 samples (< 5 folds); f2 is constant
    let csv = write_rows(
        d,
        "warn.csv",
        "f1,f2,label,object",
        &rows(30, |i| {
            let label = if i < 2 {
                "rare"
            } else {
                ["cup", "ball"][i % 2]
            };
            (
                format!("{},3.0", (i % 2) as f64 + 0.01 * i as f64),
                label.into(),
                format!("o{i}"),
            )
        }),
    );
    let o = eval_csv(d, &csv, &["--folds", "5"]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("warning: class `rare` has only 2 samples"),
        "{err}"
    );
    assert!(
        err.contains("warning: constant features") && err.contains("f2"),
        "{err}"
    );
    let out = d.join("out_2");
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let notes: Vec<&str> = results["notes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|n| n.as_str())
        .collect();
    assert!(notes.iter().any(|n| n.contains("`rare`")), "{notes:?}");
    assert!(notes.iter().any(|n| n.contains("constant")), "{notes:?}");
}

/// `tactile eval` of gaussian_nb and knn, 3 grouped folds, on the small CSV; returns
/// results.json, stdout and the output directory.
fn eval_grouped(
    dir: &Path,
    csv: &str,
    out: &str,
    extra: &[&str],
) -> (serde_json::Value, String, std::path::PathBuf) {
    let out = dir.join(out);
    let out_s = out.to_string_lossy().into_owned();
    let mut args = vec![
        "eval",
        "--data",
        csv,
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
    args.extend_from_slice(extra);
    let o = tactile(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let v =
        serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    (v, String::from_utf8_lossy(&o.stdout).into_owned(), out)
}

#[test]
fn repeats_and_jobs_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let csv = write_csv(d);
    let (rep, stdout, out) = eval_grouped(
        d,
        &csv,
        "rep",
        &["--seed", "4", "--repeats", "3", "--jobs", "2"],
    );
    assert_eq!(rep["protocol"]["repeats"], 3);
    let r = &rep["classifiers"][0]["repeated"];
    assert_eq!(r["repeats"], 3);
    let seeds: Vec<u64> = r["per_repeat"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["seed"].as_u64().unwrap())
        .collect();
    assert_eq!(seeds, vec![4, 5, 6]);
    assert!(stdout.contains("over 3 repeats"), "{stdout}");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("Over 3 repeats"), "{md}");
    // repeat k is a single serial run with seed 4 + k
    for k in 0..3usize {
        let seed = (4 + k).to_string();
        let (single, _, _) = eval_grouped(
            d,
            &csv,
            &format!("single{k}"),
            &["--seed", &seed, "--jobs", "1"],
        );
        for c in 0..2 {
            let rk = &rep["classifiers"][c]["repeated"]["per_repeat"][k];
            let sc = &single["classifiers"][c];
            assert_eq!(
                rk["fold_accuracy"], sc["fold_accuracy"],
                "classifier {c}, repeat {k}"
            );
            assert_eq!(rk["confusion_counts"], sc["confusion_counts"]);
            assert!(sc["repeated"].is_null());
            if k == 0 {
                // the top-level numbers of a repeated run are the first repeat's
                assert_eq!(rep["classifiers"][c]["accuracy"], sc["accuracy"]);
            }
        }
    }
}

/// A tiny image dataset as a `.npy` (n × 14 × 6, f64) plus its labels CSV: class `rows`
/// has its pressure rise along the rows, class `cols` along the columns (the edge at a
/// position that varies with the sample), so Tactile-SIFT's orientation bins tell them
/// apart.
fn write_images(dir: &Path, n: usize) -> (String, String) {
    use ndarray_npy::WriteNpyExt;
    let imgs = ndarray::Array3::from_shape_fn((n, 14, 6), |(i, r, c)| {
        let shift = (i / 2 % 5) as f64 * 0.7;
        let t = if i % 2 == 0 {
            r as f64 - 4.0 - shift
        } else {
            c as f64 - 1.5 - shift * 0.5
        };
        1.0 / (1.0 + (-2.0 * t).exp()) + 0.01 * ((i * 31 + r * 7 + c * 3) % 11) as f64
    });
    let npy = dir.join("images.npy");
    imgs.write_npy(std::fs::File::create(&npy).unwrap())
        .unwrap();
    let mut labels = String::from("index,class_name\n");
    for i in 0..n {
        labels.push_str(&format!("{i},{}\n", ["rows", "cols"][i % 2]));
    }
    let lab = dir.join("labels.csv");
    std::fs::write(&lab, labels).unwrap();
    (
        npy.to_string_lossy().into_owned(),
        lab.to_string_lossy().into_owned(),
    )
}

#[test]
fn a_descriptor_on_a_table_is_refused_with_the_reason() {
    let dir = tempfile::tempdir().unwrap();
    let csv = write_csv(dir.path());
    let out = dir.path().join("out");
    let out_s = out.to_string_lossy().into_owned();
    for descriptor in ["tactile_sift", "tactile_sift_bow"] {
        let o = tactile(&[
            "eval",
            "--data",
            &csv,
            "--group-col",
            "object",
            "--classifiers",
            "knn",
            "--descriptor",
            descriptor,
            "--out",
            &out_s,
        ]);
        assert_refused(&o, &["--descriptor needs an image dataset", "table.csv"]);
        assert!(
            !out.join("results.json").exists(),
            "{descriptor}: results written"
        );
    }
    // a descriptor parameter that does not exist names itself
    let (npy, labels) = write_images(dir.path(), 12);
    let o = tactile(&[
        "eval",
        "--data",
        &npy,
        "--labels",
        &labels,
        "--label-col",
        "class_name",
        "--classifiers",
        "knn",
        "--descriptor",
        "tactile_sift_bow",
        "--descriptor-params",
        r#"{"k": 5}"#,
        "--out",
        &out_s,
    ]);
    assert_refused(&o, &["tactile_sift_bow", "unknown field `k`", "words"]);
}

#[test]
fn a_descriptor_with_a_transductive_classifier_runs_on_tiny_images() {
    let dir = tempfile::tempdir().unwrap();
    let (npy, labels) = write_images(dir.path(), 30);
    // emr's default ks reach 40 > 30 samples: small graphs through the config
    let config = dir.path().join("emr.json");
    std::fs::write(
        &config,
        r#"{"classifiers": [{"name": "emr", "params": {"ks": [3, 6]}}]}"#,
    )
    .unwrap();
    let config_s = config.to_string_lossy().into_owned();
    for (descriptor, params) in [
        ("tactile_sift_bow", r#"{"words": 6}"#),
        ("tactile_sift", "{}"),
    ] {
        let out = dir.path().join(format!("out_{descriptor}"));
        let out_s = out.to_string_lossy().into_owned();
        let o = tactile(&[
            "eval",
            "--data",
            &npy,
            "--labels",
            &labels,
            "--label-col",
            "class_name",
            "--config",
            &config_s,
            "--descriptor",
            descriptor,
            "--descriptor-params",
            params,
            "--folds",
            "3",
            "--out",
            &out_s,
        ]);
        assert!(o.status.success(), "{descriptor}: {}", stderr(&o));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap())
                .unwrap();
        let c = &v["classifiers"][0];
        assert_eq!(c["name"], "emr");
        assert_eq!(c["fold_accuracy"].as_array().unwrap().len(), 3);
        // every test sample was predicted (the test folds are the unlabelled points)
        let counts: u64 = c["confusion_counts"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|r| r.as_array().unwrap())
            .map(|x| x.as_u64().unwrap())
            .sum();
        assert_eq!(counts, 30, "{descriptor}");
        let acc = c["accuracy"].as_f64().unwrap();
        assert!(acc >= 0.9, "{descriptor}: accuracy {acc}");
        let notes = v["notes"].to_string();
        assert!(
            notes.contains(&format!("descriptor `{descriptor}`")),
            "{descriptor}: {notes}"
        );
    }
}

#[test]
fn eval_help_documents_the_descriptor_flags_with_an_example() {
    let o = tactile(&["eval", "--help"]);
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout);
    for needle in [
        "--descriptor <DESCRIPTOR>",
        "--descriptor-params",
        "tactile_sift_bow",
        r#"{"words": 50}"#,
    ] {
        assert!(help.contains(needle), "`{needle}` missing from:\n{help}");
    }
}

#[test]
fn eval_runs_the_lstm_on_variable_length_sequences_and_refuses_mixing() {
    use tactile_core::{Labels, SequenceDataset};
    let dir = tempfile::tempdir().unwrap();
    let (x, y, _) = tactile_core::testkit::easy_sequence_problem(&[0, 1], 12);
    let labels = Labels::new(vec!["soft".into(), "hard".into()], y).unwrap();
    let names = (0..x[0].ncols()).map(|c| format!("ch{c}")).collect();
    let ds = SequenceDataset::new(x, names, labels).unwrap();
    let data = dir.path().join("seqs.json");
    tactile_eval::io::write_dataset(&data, &ds, false).unwrap();
    let cfg = dir.path().join("lstm.json");
    std::fs::write(
        &cfg,
        r#"{"classifiers": [{"name": "lstm", "params": {"hidden": 6, "dense": 6, "batch_size": 8, "epochs": 20, "seed": 0}}]}"#,
    )
    .unwrap();
    let out = dir.path().join("out").to_string_lossy().into_owned();
    let data = data.to_string_lossy().into_owned();
    let cfg = cfg.to_string_lossy().into_owned();
    let o = tactile(&[
        "eval", "--data", &data, "--config", &cfg, "--folds", "3", "--out", &out,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("lstm"));
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/results.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(json["classifiers"][0]["name"], "lstm");
    // a sequence and a tabular classifier in one run: refused with exit code 2
    let o = tactile(&[
        "eval",
        "--data",
        &data,
        "--config",
        &cfg,
        "--classifiers",
        "knn",
        "--folds",
        "3",
        "--out",
        &out,
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("separately"), "{}", stderr(&o));
}

#[test]
fn import_converts_a_barrett_npz_to_recordings_and_refuses_bad_input() {
    use tactile_core::Gripper;
    use tactile_hw::barrett::materials::{FoamSample, foams};
    use tactile_hw::barrett::primitives::{Configuration, Speed, Squeeze};
    use tactile_hw::barrett::{BarrettSim, BarrettSpec};
    let dir = tempfile::tempdir().unwrap();
    let mut sim = BarrettSim::new(BarrettSpec::default(), 2).unwrap();
    let f = foams().into_iter().find(|f| f.name == "RL4040").unwrap();
    sim.place(FoamSample::draw(&f, 0.15, 1).unwrap());
    let rec = sim
        .execute(
            &Squeeze {
                configuration: Configuration::Lateral,
                speed: Speed::Fast,
            }
            .to_action(),
        )
        .unwrap();
    let npz = dir.path().join("squeeze.npz");
    tactile_eval::io::write_barrett_npz(&npz, &rec, &Default::default(), false).unwrap();
    let out = dir.path().join("squeeze.jsonl");
    let (npz_s, out_s) = (
        npz.to_string_lossy().into_owned(),
        out.to_string_lossy().into_owned(),
    );
    let o = tactile(&["import", "--input", &npz_s, "--out", &out_s]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        stdout.contains(&format!("{} frames", rec.frames.len())),
        "{stdout}"
    );
    let back = tactile_eval::io::read_recordings(&out).unwrap();
    assert_eq!(back.len(), 1);
    assert_eq!(back[0].frames, rec.frames);
    // nothing the user has is overwritten; unknown formats and missing files are exit 2
    let again = tactile(&["import", "--input", &npz_s, "--out", &out_s]);
    assert_eq!(again.status.code(), Some(2));
    assert!(
        stderr(&again).contains("squeeze.jsonl"),
        "{}",
        stderr(&again)
    );
    let txt = dir.path().join("squeeze.txt");
    std::fs::write(&txt, "x").unwrap();
    let bad = tactile(&["import", "--input", &txt.to_string_lossy(), "--out", &out_s]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains(".bag or .npz"), "{}", stderr(&bad));
    let cut = dir.path().join("cut.npz");
    let bytes = std::fs::read(&npz).unwrap();
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let o = tactile(&[
        "import",
        "--input",
        &cut.to_string_lossy(),
        "--out",
        &dir.path().join("cut.jsonl").to_string_lossy(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cut.npz"), "{}", stderr(&o));
    assert_eq!(stderr(&o).trim_end().lines().count(), 1);
}
