//! End to end: cross-validate a tiny nearest-centroid classifier (defined here, so the
//! test does not depend on tactile-learn), summarize, and write results.json, the Markdown
//! report and the SVG plots; check the schema round trip, the no-overwrite rule, and that
//! the files hold the class names and numbers.

use ndarray::{Array2, ArrayView2};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use tactile_core::{Classifier, FittedClassifier, Labels, ScoreKind, Scores, TabularDataset};
use tactile_eval::EvalError;
use tactile_eval::cv::{cross_validate, summarize};
use tactile_eval::metrics::one_vs_rest_roc;
use tactile_eval::report::*;
use tactile_eval::split::Splitter;

/// Nearest centroid; scores are negative squared distances (decision values).
#[derive(Debug)]
struct Centroid;

#[derive(Debug, Serialize, Deserialize)]
struct CentroidModel {
    classes: Vec<usize>,
    centroids: Vec<Vec<f64>>,
}

impl Classifier for Centroid {
    fn name(&self) -> &str {
        "centroid"
    }
    fn fit(
        &self,
        x: ArrayView2<'_, f64>,
        y: &[usize],
    ) -> tactile_core::Result<Box<dyn FittedClassifier>> {
        let classes = tactile_core::check_fit_input(x, y)?;
        let centroids = classes
            .iter()
            .map(|&c| {
                let rows: Vec<usize> = (0..y.len()).filter(|&i| y[i] == c).collect();
                (0..x.ncols())
                    .map(|j| rows.iter().map(|&i| x[[i, j]]).sum::<f64>() / rows.len() as f64)
                    .collect()
            })
            .collect();
        Ok(Box::new(CentroidModel { classes, centroids }))
    }
}

#[typetag::serde(name = "test_centroid_report")]
impl FittedClassifier for CentroidModel {
    fn name(&self) -> &str {
        "centroid"
    }
    fn classes(&self) -> &[usize] {
        &self.classes
    }
    fn n_features(&self) -> usize {
        self.centroids[0].len()
    }
    fn scores(&self, x: ArrayView2<'_, f64>) -> tactile_core::Result<Scores> {
        tactile_core::check_predict_input(x, self.n_features())?;
        let mut v = Array2::zeros((x.nrows(), self.classes.len()));
        for (i, row) in x.outer_iter().enumerate() {
            for (k, c) in self.centroids.iter().enumerate() {
                v[[i, k]] = -c
                    .iter()
                    .zip(row)
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum::<f64>();
            }
        }
        Ok(Scores {
            kind: ScoreKind::Decision,
            values: v,
        })
    }
}

/// Three overlapping Gaussian blobs, 20 samples each, 5 objects per class.
fn blobs() -> TabularDataset {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let centers = [[0.0, 0.0], [1.5, 0.0], [0.0, 1.5]];
    let (mut x, mut y, mut g) = (Vec::new(), Vec::new(), Vec::new());
    for (c, ctr) in centers.iter().enumerate() {
        for i in 0..20 {
            for d in ctr {
                x.push(d + rng.random::<f64>() * 1.6 - 0.8);
            }
            y.push(c);
            g.push(format!("obj{c}_{}", i % 5));
        }
    }
    let labels = Labels::with_groups(
        vec!["rubber duck".into(), "soda can".into(), "sponge".into()],
        y,
        g,
    )
    .unwrap();
    TabularDataset::new(
        Array2::from_shape_vec((60, 2), x).unwrap(),
        vec!["f0".into(), "f1".into()],
        labels,
    )
    .unwrap()
}

fn experiment() -> (
    TabularDataset,
    ExperimentResults,
    tactile_eval::cv::CvOutcome,
) {
    let data = blobs();
    let splitter = Splitter::GroupedStratified {
        k: 5,
        shuffle: true,
        seed: 0,
    };
    let folds = splitter.split(&data.labels).unwrap();
    let out = cross_validate(&Centroid, &data, &folds).unwrap();
    let mut res = ExperimentResults::new(
        "blobs",
        DatasetInfo::from_dataset("three blobs (seed 11)", &data),
        ProtocolInfo::new(&splitter, folds.len(), "none"),
    );
    res.classifiers.push(summarize(&out, &data.labels).unwrap());
    res.notes.push("a test run".into());
    res.reference = Some(serde_json::json!({"accuracy_percent": {"centroid": 90.0}}));
    (data, res, out)
}

#[test]
fn results_json_round_trips_and_refuses_to_overwrite() {
    let (_, res, _) = experiment();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nested/dir/results.json");
    write_json(&path, &res, false).unwrap();
    let back = read_json(&path).unwrap();
    assert_eq!(back, res);
    assert_eq!(back.schema_version, SCHEMA_VERSION);
    // the documented field names are what is on disk
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for key in [
        "schema_version",
        "experiment",
        "dataset",
        "protocol",
        "classifiers",
        "reference",
        "notes",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert_eq!(v["protocol"]["splitter"]["kind"], "grouped_stratified");
    assert!(
        v.get("regressors").is_none(),
        "empty regressors are omitted"
    );
    assert_eq!(v["classifiers"][0]["score_kind"], "decision");
    assert!(v["classifiers"][0]["per_class"][0]["auc"].is_number());
    // no overwrite without force; the old file is untouched
    let before = std::fs::read_to_string(&path).unwrap();
    let mut other = res.clone();
    other.experiment = "other".into();
    let e = write_json(&path, &other, false).unwrap_err();
    assert!(matches!(e, EvalError::WouldOverwrite { .. }), "{e}");
    assert!(e.to_string().contains("--force"), "{e}");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), before);
    write_json(&path, &other, true).unwrap();
    assert_eq!(read_json(&path).unwrap().experiment, "other");
}

#[test]
fn regression_results_round_trip_and_render() {
    let (_, mut res, _) = experiment();
    res.regressors.push(RegressorResult {
        name: "ridge".into(),
        mae: 0.1234,
        rmse: 0.2345,
        fold_mae: vec![0.1, 0.15],
        fold_mae_mean: 0.125,
        fold_mae_std: 0.025,
        timings: Timings::default(),
    });
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("r.json");
    write_json(&p, &res, false).unwrap();
    assert_eq!(read_json(&p).unwrap(), res);
    let md = markdown_report(&res, None, &PlotLinks::default());
    assert!(md.contains("## Regression") && md.contains("| ridge | 0.1234 | 0.2345 |"));
}

#[test]
fn nan_results_and_wrong_versions_are_rejected() {
    let (_, mut res, _) = experiment();
    let dir = tempfile::tempdir().unwrap();
    res.classifiers[0].accuracy = f64::NAN;
    let p = dir.path().join("nan.json");
    assert!(matches!(
        write_json(&p, &res, false),
        Err(EvalError::Format { .. })
    ));
    assert!(!p.exists());
    let q = dir.path().join("v2.json");
    std::fs::write(&q, r#"{"schema_version": 2}"#).unwrap();
    let e = read_json(&q).unwrap_err();
    assert!(e.to_string().contains("schema_version"), "{e}");
    std::fs::write(&q, "{ not json").unwrap();
    assert!(matches!(read_json(&q), Err(EvalError::Format { .. })));
}

#[test]
fn cv_summary_is_consistent() {
    let (data, res, out) = experiment();
    let c = &res.classifiers[0];
    assert_eq!(out.predictions.len(), 60);
    let hits = (0..60)
        .filter(|&i| out.predictions[i] == data.labels.y[i])
        .count();
    assert_eq!(c.accuracy, hits as f64 / 60.0);
    // overlapping blobs: better than chance, not perfect
    assert!(c.accuracy > 0.5 && c.accuracy < 1.0, "{}", c.accuracy);
    for (k, row) in c.confusion_row_percent.iter().enumerate() {
        assert!((row.iter().sum::<f64>() - 100.0).abs() < 1e-9);
        assert_eq!(c.per_class[k].support, 20);
        assert!((row[k] / 100.0 - c.per_class[k].tpr).abs() < 1e-12);
    }
    assert_eq!(c.fold_accuracy.len(), 5);
}

#[test]
fn markdown_holds_the_numbers_and_the_paper_columns() {
    let (_, res, _) = experiment();
    let c = &res.classifiers[0];
    let mut reference = ReferenceColumns {
        source: "made-up paper".into(),
        ..Default::default()
    };
    reference.classifiers.insert(
        "centroid".into(),
        ReferenceClassifier {
            label: Some("NC".into()),
            accuracy: Some(0.9125),
            confusion_row_percent: Some(vec![vec![97.5, 2.5, 0.0]; 3]),
            per_class: Some(vec![
                ReferencePerClass {
                    tpr: Some(0.975),
                    fpr: Some(0.011),
                    auc: Some(0.996),
                };
                3
            ]),
        },
    );
    let mut plots = PlotLinks::default();
    plots
        .confusion
        .insert("centroid".into(), "plots/centroid_confusion.svg".into());
    plots.extra.push(("Figure 7".into(), "plots/f7.svg".into()));
    let md = markdown_report(&res, Some(&reference), &plots);
    assert!(md.starts_with("# blobs"));
    assert!(md.contains(&format!("{:.2}", 100.0 * c.accuracy)), "{md}");
    assert!(md.contains("| paper % |"));
    assert!(md.contains("91.25"), "paper accuracy");
    assert!(md.contains("97.5 | 2.5 | 0.0 | a = rubber duck |"), "{md}");
    assert!(md.contains("0.996"));
    assert!(md.contains(&format!("{:.1}", c.confusion_row_percent[1][1])));
    assert!(md.contains(&format!("{:.3}", c.per_class[2].auc.unwrap())));
    assert!(md.contains("](plots/centroid_confusion.svg)"));
    assert!(md.contains("## Notes"));
    let plain = markdown_report(&res, None, &PlotLinks::default());
    assert!(!plain.contains("paper"));
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("report.md");
    write_markdown(&p, &md, false).unwrap();
    assert!(write_markdown(&p, &md, false).is_err());
    write_markdown(&p, &plain, true).unwrap();
    assert_eq!(std::fs::read_to_string(&p).unwrap(), plain);
}

#[test]
fn svg_plots_exist_and_name_the_classes() {
    let (data, res, out) = experiment();
    let c = &res.classifiers[0];
    let dir = tempfile::tempdir().unwrap();
    let cm = dir.path().join("plots/confusion.svg");
    confusion_heatmap_svg(
        &cm,
        "centroid",
        &data.labels.class_names,
        &c.confusion_row_percent,
        false,
    )
    .unwrap();
    let text = std::fs::read_to_string(&cm).unwrap();
    assert!(text.starts_with("<svg"));
    for name in &data.labels.class_names {
        assert!(text.contains(name.as_str()), "{name} missing");
    }
    assert!(text.contains(&format!("{:.1}", c.confusion_row_percent[0][0])));
    assert!(matches!(
        confusion_heatmap_svg(
            &cm,
            "x",
            &data.labels.class_names,
            &c.confusion_row_percent,
            false
        ),
        Err(EvalError::WouldOverwrite { .. })
    ));

    let curves: Vec<(String, _)> = data
        .labels
        .class_names
        .iter()
        .cloned()
        .zip(one_vs_rest_roc(&data.labels.y, out.scores.view()).unwrap())
        .filter_map(|(n, r)| r.map(|r| (n, r)))
        .collect();
    let roc = dir.path().join("plots/roc.svg");
    roc_curves_svg(&roc, "ROC", &curves, false).unwrap();
    let text = std::fs::read_to_string(&roc).unwrap();
    for name in &data.labels.class_names {
        assert!(text.contains(name.as_str()), "{name} missing");
    }
    assert!(text.contains("<polyline") || text.contains("<path"));

    let f7 = dir.path().join("f7.svg");
    let series: Vec<(String, Vec<(f64, f64)>)> = ["0-180 deg", "45-225 deg"]
        .iter()
        .enumerate()
        .map(|(r, n)| {
            (
                n.to_string(),
                (1..=10)
                    .map(|j| (j as f64, (j as f64).sqrt() + r as f64))
                    .collect(),
            )
        })
        .collect();
    line_plot_svg(&f7, "apple", "pressure level", "volts", &series, false).unwrap();
    let text = std::fs::read_to_string(&f7).unwrap();
    assert!(text.contains("45-225 deg") && text.contains("pressure level"));

    let outline = dir.path().join("outline.svg");
    let pixels: Vec<(f64, f64, u8)> = (0..10)
        .flat_map(|i| {
            (0..10).map(move |j| (i as f64 * 2.0, j as f64 * 2.0, u8::from(i > 3 && j > 3)))
        })
        .collect();
    let square = vec![(7.0, 7.0), (19.0, 7.0), (19.0, 19.0), (7.0, 19.0)];
    outline_plot_svg(
        &outline,
        "square",
        &pixels,
        &[
            ("estimated outline".into(), square.clone(), true),
            ("true shape".into(), square.clone(), true),
        ],
        &[("significant points".into(), square)],
        false,
    )
    .unwrap();
    let text = std::fs::read_to_string(&outline).unwrap();
    assert!(text.contains("estimated outline") && text.contains("significant points"));
    assert!(text.matches("<rect").count() >= 100, "one cell per pixel");
}

// End-to-end golden: StratifiedKFold(4) (unshuffled) + nearest centroid (scores = minus the
// squared distance) + pooled confusion matrix and one-vs-rest AUC, as p1_classifiers_cv.py
// pools them. scikit-learn 1.9.1 / numpy 2.4:
//   rng = np.random.default_rng(3)
//   y = np.repeat([0, 1, 2], 8); rng.shuffle(y)
//   ctr = np.array([[0.0, 0.0], [1.0, 0.2], [0.3, 1.1]])
//   X = np.round(ctr[y] + rng.normal(0, 0.6, size=(24, 2)), 3)
//   pred = np.empty_like(y); S = np.zeros((24, 3)); accs = []
//   for tr, te in StratifiedKFold(4).split(X, y):
//       cls = np.unique(y[tr])
//       C = np.array([X[tr][y[tr] == c].mean(0) for c in cls])
//       s = -((X[te][:, None, :] - C[None]) ** 2).sum(-1)
//       pred[te] = cls[np.argmax(s, 1)]; S[np.ix_(te, cls)] = s
//       accs.append(float(np.mean(pred[te] == y[te])))
//   confusion_matrix(y, pred, labels=[0, 1, 2]); [roc_auc_score(y == c, S[:, c]) for c in range(3)]
#[test]
fn pooled_cross_validation_matches_sklearn() {
    #[rustfmt::skip]
    let x = [
        [0.367, -0.034], [1.289, 0.057], [1.575, 0.08], [0.315, 2.027], [0.327, -0.303],
        [0.19, 1.424], [1.161, -0.162], [0.154, 1.701], [0.468, 0.025], [1.53, 0.548],
        [0.355, 1.502], [-1.697, 0.613], [-0.576, -1.001], [1.166, 0.62], [-0.267, -0.646],
        [1.016, 0.168], [1.143, 1.548], [0.416, 1.767], [0.877, -0.356], [0.35, 0.35],
        [-0.129, -0.47], [0.137, -1.496], [0.714, 1.395], [-0.683, 1.137],
    ];
    let y = vec![
        1, 1, 1, 2, 0, 2, 0, 2, 1, 1, 2, 0, 0, 1, 0, 1, 2, 2, 1, 0, 0, 0, 2, 2,
    ];
    let labels = Labels::new(vec!["a".into(), "b".into(), "c".into()], y).unwrap();
    let data = TabularDataset::new(
        Array2::from_shape_vec((24, 2), x.iter().flatten().copied().collect()).unwrap(),
        vec!["f0".into(), "f1".into()],
        labels,
    )
    .unwrap();
    let folds = Splitter::Stratified {
        k: 4,
        shuffle: false,
        seed: 0,
    }
    .split(&data.labels)
    .unwrap();
    let out = cross_validate(&Centroid, &data, &folds).unwrap();
    assert_eq!(
        out.predictions,
        vec![
            1, 1, 1, 2, 0, 2, 1, 2, 0, 1, 2, 0, 0, 1, 0, 1, 2, 2, 1, 1, 0, 0, 2, 2
        ]
    );
    let r = summarize(&out, &data.labels).unwrap();
    assert_eq!(
        r.confusion_counts,
        vec![vec![6, 2, 0], vec![1, 7, 0], vec![0, 0, 8]]
    );
    let want_fold = [
        0.8333333333333334,
        0.8333333333333334,
        0.8333333333333334,
        1.0,
    ];
    for (a, b) in r.fold_accuracy.iter().zip(want_fold) {
        approx::assert_relative_eq!(*a, b, epsilon = 1e-12);
    }
    approx::assert_relative_eq!(r.fold_accuracy_std, 0.0721687836487032, epsilon = 1e-12);
    approx::assert_relative_eq!(r.accuracy, 21.0 / 24.0, epsilon = 1e-12);
    for (p, want) in r.per_class.iter().zip([0.78125, 0.9375, 0.9921875]) {
        approx::assert_relative_eq!(p.auc.unwrap(), want, epsilon = 1e-12);
    }
}
