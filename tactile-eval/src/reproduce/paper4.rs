//! Paper 4, *Tactile object recognition robotic system using supervised machine learning*,
//! end to end on the simulated TakkTile fingertip and R-12 scanner of
//! [`tactile_hw::takktile`].
//!
//! 1. Scan: every object (4 cm square, 6 cm circle, right triangle with 5 cm legs, pentagon
//!    with 2 cm sides) twice with the coarse 34 × 20 grid (x = 3 mm, y = 5 mm), each scan
//!    with a fresh random placement and orientation; the square four times, as in the
//!    paper. `quick` scans every object twice.
//! 2. Label: paper 4's Table 1 rule ([`tactile_features::ThresholdRule`]: a pixel is object
//!    when every taxel exceeds its threshold), thresholds estimated from the *training*
//!    scan's air readings ([`tactile_features::BaselineParams`] defaults) and applied to
//!    both scans.
//! 3. Classify pixels: kNN (k = 5), Gaussian naive Bayes, kernel-density naive Bayes,
//!    linear SVM, RBF SVM; train on the first scan of an object, test on its second, as
//!    the paper does ("a newly collected data of the same ... shape"). Pixel accuracy per
//!    shape, its mean, and the wall time of fit + predict (Table 2).
//! 4. Shape: the RBF SVM's predicted pixel map → outer frame → Douglas–Peucker with
//!    ε = T/100 × outline length for T ∈ {3, 5, 10, 20, 30} → sharp edges → shape
//!    ([`tactile_features::estimate_shape`]); plots like Figures 9–15.
//! 5. Fine scan (2 × 2 mm pixels, the same 34 × 20 array — see
//!    [`tactile_hw::takktile::ScanConfig::fine`] for the reading chosen) of the square and
//!    the circle, compared with the coarse scan (the paper's 96.03 % and 98.8 %).
//!
//! Writes `report.md`, `results.json` (`{"paper": 4, "coarse": [...], "shapes": [...],
//! "fine": [...]}`) and SVG plots into `out/paper4/`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use ndarray::Array2;
use serde::Serialize;
use tactile_core::{Labels, PluginConfig, RasterScan, Registry, TabularDataset};
use tactile_features::{BaselineParams, ShapeClass, ShapeParams, ThresholdRule, estimate_shape};
use tactile_hw::takktile::{ObjectKind, ScanConfig, ScanResult, TakkTileSpec, simulate_scans};

use super::{ReproduceOptions, Summary, load_reference, prepare_output};
use crate::metrics::ConfusionMatrix;
use crate::report;
use crate::{EvalError, Result, cv};

/// The T values of the paper's ε = T/100 × outline length.
pub const T_VALUES: [f64; 5] = [3.0, 5.0, 10.0, 20.0, 30.0];

/// (our name, registry config, reference JSON key)
fn classifiers() -> Vec<(&'static str, PluginConfig, &'static str)> {
    vec![
        (
            "knn5",
            PluginConfig::with_params("knn", serde_json::json!({"k": 5})),
            "knn_k5",
        ),
        (
            "gaussian_nb",
            PluginConfig::named("gaussian_nb"),
            "naive_bayes_gaussian",
        ),
        (
            "kde_nb",
            PluginConfig::named("kde_nb"),
            "naive_bayes_kernel",
        ),
        (
            "svm_linear",
            PluginConfig::named("svm_linear"),
            "svm_linear",
        ),
        ("svm_rbf", PluginConfig::named("svm_rbf"), "svm_rbf"),
    ]
}

/// The reference JSON's key of a shape.
fn ref_shape(kind: ObjectKind) -> &'static str {
    match kind {
        ObjectKind::Square => "square",
        ObjectKind::Circle => "circle",
        ObjectKind::RightTriangle => "triangle",
        ObjectKind::Pentagon => "pentagon",
    }
}

fn expected_shape(kind: ObjectKind) -> ShapeClass {
    match kind {
        ObjectKind::Square => ShapeClass::Square,
        ObjectKind::Circle => ShapeClass::Circle,
        ObjectKind::RightTriangle => ShapeClass::Triangle,
        ObjectKind::Pentagon => ShapeClass::Pentagon,
    }
}

fn feat(e: tactile_features::FeatureError) -> EvalError {
    EvalError::Core(tactile_core::Error::Device {
        device: "shape estimation".into(),
        reason: e.to_string(),
    })
}

/// A scan as a pixels × 6 table labelled by `rule` (class 0 "background", 1 "object").
///
/// # Errors
/// Shape errors of the rule.
pub fn pixel_dataset(scan: &RasterScan, rule: &ThresholdRule) -> Result<TabularDataset> {
    let px = scan.pixels();
    let y = rule.label_classes(px.view()).map_err(feat)?;
    let labels = Labels::new(vec!["background".into(), "object".into()], y)?;
    let names = (1..=scan.n_taxels()).map(|t| format!("S{t}")).collect();
    Ok(TabularDataset::new(px, names, labels)?)
}

/// One classifier on one object: train scan → test scan.
#[derive(Debug, Clone, Serialize)]
pub struct PixelResult {
    /// Object.
    pub shape: String,
    /// Classifier.
    pub classifier: String,
    /// Pixel accuracy on the test scan (None when the classifier could not be trained).
    pub accuracy: Option<f64>,
    /// Confusion counts (rows true background/object).
    pub confusion: Option<Vec<Vec<usize>>>,
    /// Fit + predict wall time, seconds.
    pub seconds: f64,
    /// Why there is no accuracy.
    pub error: Option<String>,
    /// Object pixels in the test scan's labels.
    pub object_pixels: usize,
}

/// Shape estimation of one object at one T.
#[derive(Debug, Clone, Serialize)]
pub struct ShapeResult {
    /// Object.
    pub shape: String,
    /// Which pixel map: "svm_rbf" (predicted) or "labels" (threshold rule).
    pub source: String,
    /// T of ε = T/100 × outline length.
    pub t_percent: f64,
    /// Recognised shape, or the error.
    pub recognised: String,
    /// Whether it is the true shape.
    pub correct: bool,
    /// Sharp edges counted.
    pub sharp_edges: Option<usize>,
    /// Vertices after Douglas–Peucker.
    pub simplified_vertices: Option<usize>,
}

struct ObjectRun {
    kind: ObjectKind,
    test: ScanResult,
    predicted: Option<Array2<bool>>,
}

fn mask_from(pred: &[usize], rows: usize, cols: usize) -> Array2<bool> {
    Array2::from_shape_fn((rows, cols), |(r, c)| pred[r * cols + c] == 1)
}

/// The training scan's labelling rule (thresholds from its air readings) and its labelled
/// pixel table, computed once per object and reused for every test scan.
fn training_side(train: &ScanResult) -> Result<(ThresholdRule, TabularDataset)> {
    let rule = ThresholdRule::from_scan(&train.scan, &BaselineParams::default()).map_err(feat)?;
    let tr = pixel_dataset(&train.scan, &rule)?;
    Ok((rule, tr))
}

fn pixel_runs(
    reg: &Registry,
    kind: ObjectKind,
    (rule, tr): &(ThresholdRule, TabularDataset),
    test: &ScanResult,
    only: Option<&str>,
) -> Result<(Vec<PixelResult>, Option<Array2<bool>>)> {
    let te = pixel_dataset(&test.scan, rule)?;
    let mut out = Vec::new();
    let mut predicted = None;
    for (name, cfg, _) in classifiers() {
        if only.is_some_and(|o| o != name) {
            continue;
        }
        let clf = reg.classifiers.build(&cfg)?;
        let object_pixels = te.labels.y.iter().filter(|&&y| y == 1).count();
        match cv::train_test(clf.as_ref(), tr, &te) {
            Ok(o) => {
                let cm =
                    ConfusionMatrix::new(&te.labels.y, &o.predictions, &te.labels.class_names)?;
                if name == "svm_rbf" {
                    predicted = Some(mask_from(
                        &o.predictions,
                        test.scan.rows(),
                        test.scan.cols(),
                    ));
                }
                out.push(PixelResult {
                    shape: ref_shape(kind).into(),
                    classifier: name.into(),
                    accuracy: Some(cm.accuracy()),
                    confusion: Some(cm.counts.clone()),
                    seconds: o.wall_seconds,
                    error: None,
                    object_pixels,
                });
            }
            Err(e) => out.push(PixelResult {
                shape: ref_shape(kind).into(),
                classifier: name.into(),
                accuracy: None,
                confusion: None,
                seconds: 0.0,
                error: Some(e.to_string()),
                object_pixels,
            }),
        }
    }
    Ok((out, predicted))
}

fn shape_runs(run: &ObjectRun, rule_mask: &Array2<bool>) -> Vec<ShapeResult> {
    let mut out = Vec::new();
    for (source, mask) in [
        ("svm_rbf", run.predicted.as_ref()),
        ("labels", Some(rule_mask)),
    ] {
        let Some(mask) = mask else { continue };
        for t in T_VALUES {
            let params = ShapeParams {
                t_percent: t,
                ..ShapeParams::default()
            };
            let r = estimate_shape(mask, &run.test.scan, &params);
            let (recognised, correct, sharp, simplified) = match r {
                Ok(e) => (
                    format!("{:?}", e.shape),
                    e.shape == expected_shape(run.kind),
                    Some(e.sharp_edges),
                    Some(e.simplified.len()),
                ),
                Err(e) => (format!("error: {e}"), false, None, None),
            };
            out.push(ShapeResult {
                shape: ref_shape(run.kind).into(),
                source: source.into(),
                t_percent: t,
                recognised,
                correct,
                sharp_edges: sharp,
                simplified_vertices: simplified,
            });
        }
    }
    out
}

fn plot_object(run: &ObjectRun, dir: &Path, force: bool, t: f64) -> Result<Option<String>> {
    let Some(mask) = &run.predicted else {
        return Ok(None);
    };
    let scan = &run.test.scan;
    let pixels: Vec<(f64, f64, u8)> = (0..scan.rows() * scan.cols())
        .map(|i| {
            let (x, y) = scan.pixel_xy(i);
            (x, y, u8::from(mask[[i / scan.cols(), i % scan.cols()]]))
        })
        .collect();
    let mut polylines = Vec::new();
    if let Some(o) = &run.test.object {
        polylines.push((
            "true shape".to_string(),
            o.vertices_mm.iter().map(|v| (v[0], v[1])).collect(),
            true,
        ));
    }
    let mut points = Vec::new();
    if let Ok(e) = estimate_shape(
        mask,
        scan,
        &ShapeParams {
            t_percent: t,
            ..ShapeParams::default()
        },
    ) {
        polylines.push((
            format!("Douglas–Peucker, T = {t}"),
            e.simplified
                .iter()
                .map(|&i| (e.outline[i][0], e.outline[i][1]))
                .collect(),
            true,
        ));
        points.push((
            "significant points".to_string(),
            e.significant.iter().map(|p| (p[0], p[1])).collect(),
        ));
        points.push((
            "sharp edges".to_string(),
            e.significant
                .iter()
                .zip(&e.sharp)
                .filter(|(_, s)| **s)
                .map(|(p, _)| (p[0], p[1]))
                .collect(),
        ));
    }
    let file = format!("shape_{}.svg", ref_shape(run.kind));
    report::outline_plot_svg(
        dir.join(&file),
        &format!(
            "{}: SVM-RBF pixel map, estimated outline (T = {t}), true shape",
            ref_shape(run.kind)
        ),
        &pixels,
        &polylines,
        &points,
        force,
    )?;
    Ok(Some(file))
}

fn fmt_acc(v: Option<f64>) -> String {
    v.map_or("—".into(), |a| format!("{:.2}", 100.0 * a))
}

/// Run the reproduction (see the module docs).
///
/// # Errors
/// [`EvalError::WouldOverwrite`] when outputs exist and `force` is off; simulator,
/// classifier or I/O errors.
pub fn run(opts: &ReproduceOptions) -> Result<Summary> {
    let (dir, json, md_path) = prepare_output(opts, "paper4")?;
    let reference = load_reference("paper4_takktile_shapes.json");
    let refv = reference.as_ref().ok();
    let reg = crate::default_registry()?;
    let spec = TakkTileSpec::paper_units();
    let coarse = ScanConfig::coarse();

    let mut pixel_results = Vec::new();
    let mut shape_results = Vec::new();
    let mut plots = Vec::new();
    let mut files = Vec::new();
    for kind in ObjectKind::ALL {
        let n = if kind == ObjectKind::Square && !opts.quick {
            4
        } else {
            2
        };
        let scans = simulate_scans(&[kind], n, &coarse, &spec, opts.seed)?;
        // train on scan 0; test on scan 1 (and, for the square, also on scans 2 and 3: the
        // accuracy reported is over all its test scans pooled)
        // per classifier: confusion pooled over the test scans, seconds, first error, object pixels
        type Pooled = (Vec<Vec<usize>>, f64, Option<String>, usize);
        let mut per_clf: BTreeMap<String, Pooled> = BTreeMap::new();
        let mut first_run = None;
        let train = training_side(&scans[0])?;
        for test in &scans[1..] {
            let (res, predicted) = pixel_runs(&reg, kind, &train, test, None)?;
            for r in res {
                let e = per_clf
                    .entry(r.classifier.clone())
                    .or_insert_with(|| (vec![vec![0; 2]; 2], 0.0, None, 0));
                if let Some(cm) = &r.confusion {
                    for (acc, row) in e.0.iter_mut().zip(cm) {
                        for (a, v) in acc.iter_mut().zip(row) {
                            *a += v;
                        }
                    }
                }
                e.1 += r.seconds;
                e.2 = e.2.take().or(r.error.clone());
                e.3 += r.object_pixels;
            }
            if first_run.is_none() {
                first_run = Some(ObjectRun {
                    kind,
                    test: test.clone(),
                    predicted,
                });
            }
        }
        for (clf, (cm, secs, err, obj)) in per_clf {
            let total: usize = cm.iter().flatten().sum();
            let hits = cm[0][0] + cm[1][1];
            pixel_results.push(PixelResult {
                shape: ref_shape(kind).into(),
                classifier: clf,
                accuracy: (err.is_none() && total > 0).then(|| hits as f64 / total as f64),
                confusion: (err.is_none() && total > 0).then_some(cm),
                seconds: secs,
                error: err,
                object_pixels: obj,
            });
        }
        if let Some(run) = first_run {
            let rule_mask = train.0.label_scan(&run.test.scan).map_err(feat)?;
            shape_results.extend(shape_runs(&run, &rule_mask));
            if let Some(f) = plot_object(&run, &dir, opts.force, 20.0)? {
                files.push(dir.join(&f));
                plots.push(f);
            }
        }
    }

    // fine scan of every object, RBF SVM (the paper reports the square and the circle)
    let fine_cfg = ScanConfig::fine();
    let mut fine = Vec::new();
    for kind in ObjectKind::ALL {
        let scans = simulate_scans(&[kind], 2, &fine_cfg, &spec, opts.seed ^ 0xF1)?;
        let train = training_side(&scans[0])?;
        let (res, predicted) = pixel_runs(&reg, kind, &train, &scans[1], Some("svm_rbf"))?;
        fine.extend(res);
        let rule_mask = train.0.label_scan(&scans[1].scan).map_err(feat)?;
        let run = ObjectRun {
            kind,
            test: scans[1].clone(),
            predicted,
        };
        shape_results.extend(shape_runs(&run, &rule_mask).into_iter().map(|mut r| {
            r.source = format!("{} (fine)", r.source);
            r
        }));
    }

    // ---- tables
    let clfs = classifiers();
    let mut table = String::new();
    let _ = writeln!(
        table,
        "{:<12} {:>16} {:>16} {:>16} {:>16} {:>14} {:>12}",
        "classifier",
        "square ours|pap",
        "circle ours|pap",
        "triangle o|p",
        "pentagon o|p",
        "mean o|p",
        "time s o|p"
    );
    let mut md_table = String::from(
        "| classifier | square | circle | triangle | pentagon | mean | time (s) |\n|---|---:|---:|---:|---:|---:|---:|\n",
    );
    for (name, _, rkey) in &clfs {
        let mut cells = Vec::new();
        let mut accs = Vec::new();
        let mut secs = 0.0;
        for kind in ObjectKind::ALL {
            let r = pixel_results
                .iter()
                .find(|r| r.classifier == *name && r.shape == ref_shape(kind));
            let ours = r.and_then(|r| r.accuracy);
            secs += r.map_or(0.0, |r| r.seconds);
            if let Some(a) = ours {
                accs.push(a);
            }
            let paper =
                refv.and_then(|v| v["pixel_accuracy_percent"][rkey][ref_shape(kind)].as_f64());
            cells.push(format!(
                "{} \\| {}",
                fmt_acc(ours),
                paper.map_or("—".into(), |p| format!("{p:.2}"))
            ));
        }
        let mean = (accs.len() == 4).then(|| accs.iter().sum::<f64>() / 4.0);
        let pmean = refv.and_then(|v| v["pixel_accuracy_percent"][rkey]["mean"].as_f64());
        let ptime = refv.and_then(|v| v["pixel_accuracy_percent"][rkey]["time_s"].as_f64());
        cells.push(format!(
            "{} \\| {}",
            fmt_acc(mean),
            pmean.map_or("—".into(), |p| format!("{p:.2}"))
        ));
        cells.push(format!(
            "{secs:.3} \\| {}",
            ptime.map_or("—".into(), |p| format!("{p:.2}"))
        ));
        let _ = writeln!(
            table,
            "{:<12} {}",
            name,
            cells
                .iter()
                .map(|c| format!("{:>16}", c.replace("\\|", "|")))
                .collect::<Vec<_>>()
                .join(" ")
        );
        let _ = writeln!(md_table, "| {name} | {} |", cells.join(" | "));
    }
    let mut shapes_md = String::from(
        "| object | pixel map (scan) | T = 3 | T = 5 | T = 10 | T = 20 | T = 30 |\n|---|---|---|---|---|---|---|\n",
    );
    let mut shapes_txt = String::new();
    for kind in ObjectKind::ALL {
        for source in ["svm_rbf", "labels", "svm_rbf (fine)", "labels (fine)"] {
            let row: Vec<String> = T_VALUES
                .iter()
                .map(|t| {
                    shape_results
                        .iter()
                        .find(|s| {
                            s.shape == ref_shape(kind) && s.source == source && s.t_percent == *t
                        })
                        .map_or("—".into(), |s| {
                            format!("{}{}", s.recognised, if s.correct { " ✓" } else { "" })
                        })
                })
                .collect();
            let _ = writeln!(
                shapes_md,
                "| {} | {source} | {} |",
                ref_shape(kind),
                row.join(" | ")
            );
            if source == "svm_rbf" {
                let _ = writeln!(shapes_txt, "{:<10} {}", ref_shape(kind), row.join("  "));
            }
        }
    }
    let mut fine_md = String::from(
        "| object | coarse 3 × 5 mm (ours) | fine 2 × 2 mm (ours) | coarse (paper) | fine (paper) |\n|---|---:|---:|---:|---:|\n",
    );
    for kind in [ObjectKind::Square, ObjectKind::Circle] {
        let c = pixel_results
            .iter()
            .find(|r| r.classifier == "svm_rbf" && r.shape == ref_shape(kind))
            .and_then(|r| r.accuracy);
        let f = fine
            .iter()
            .find(|r| r.shape == ref_shape(kind))
            .and_then(|r| r.accuracy);
        let pc =
            refv.and_then(|v| v["pixel_accuracy_percent"]["svm_rbf"][ref_shape(kind)].as_f64());
        let pf = refv.and_then(|v| v["fine_scan_accuracy_percent"][ref_shape(kind)].as_f64());
        let _ = writeln!(
            fine_md,
            "| {} | {} | {} | {} | {} |",
            ref_shape(kind),
            fmt_acc(c),
            fmt_acc(f),
            pc.map_or("—".into(), |p| format!("{p:.2}")),
            pf.map_or("—".into(), |p| format!("{p:.2}"))
        );
    }
    let count = |source: &str, t: f64| {
        shape_results
            .iter()
            .filter(|s| s.source == source && s.t_percent == t && s.correct)
            .count()
    };
    let best_over_t = |source: &str| {
        T_VALUES
            .iter()
            .map(|&t| count(source, t))
            .max()
            .unwrap_or(0)
    };
    let paragraph = format!(
        "Pixel accuracies come from one training scan and one (square: three) test scans per object with fresh placement and orientation on the simulated TakkTile + R-12; labels follow the paper's every-taxel-above-threshold rule with thresholds estimated from the training scan's air readings and applied to both scans. Because the label is then a deterministic function of the six readings and the simulated sensor does not drift between scans, every classifier that can learn six thresholds is close to 100 %: the paper's lower numbers include effects the simulator does not model (baseline drift between sessions, sensor deformation, its own threshold choice), so only the ranking is comparable. The every-taxel rule marks a pixel as object only when the whole fingertip rests on the object, so the labelled region is the object eroded by the fingertip footprint (the 4 cm square shrinks to roughly 2.5 cm, the 2 cm-sided pentagon to a few pixels) and at 3 × 5 mm pixels few outline points remain. From the RBF SVM's pixel maps the shape estimator recognises {} of 4 objects at the paper's T = 20 and at most {} of 4 over the T values tried on the coarse scan; on the fine 2 × 2 mm scan {} of 4 at T = 20 and at most {} of 4. Taken literally (ε = T/100 of the outline length), T = 20 collapses a convex outline to two points, which is why the estimator's own default is T = 5 (see the tactile-features README). Nothing in the simulator or the estimator was tuned to these numbers.",
        count("svm_rbf", 20.0),
        best_over_t("svm_rbf"),
        count("svm_rbf (fine)", 20.0),
        best_over_t("svm_rbf (fine)"),
    );

    let mut text = String::new();
    let _ = writeln!(
        text,
        "Paper 4 — TakkTile 2x3 raster scan on the simulated R-12 (seed {})",
        opts.seed
    );
    let _ = writeln!(text, "pixel accuracy %, ours | paper:");
    text.push_str(&table);
    let _ = writeln!(
        text,
        "\nrecognised shape from the RBF SVM pixel map, T = 3 5 10 20 30:"
    );
    text.push_str(&shapes_txt);
    let _ = writeln!(text, "\n{paragraph}");

    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Paper 4 reproduction: TakkTile raster scan, per-pixel classifiers, Douglas–Peucker shapes\n"
    );
    let _ = writeln!(
        md,
        "Device: `tactile_hw::takktile` (TakkTile 2 × 3 MPL115A2 under rubber, R-12 arm), coarse grid {} × {} at {} × {} mm. Seed {}.\n",
        coarse.cols, coarse.rows, coarse.step_x_mm, coarse.step_y_mm, opts.seed
    );
    let _ = writeln!(
        md,
        "## Table 2: pixel accuracy (%), ours \\| paper\n\n{md_table}"
    );
    let _ = writeln!(
        md,
        "## RBF SVM confusion matrices (cf. Figures 10–13; pixels, rows = true class)\n"
    );
    for kind in ObjectKind::ALL {
        if let Some(cm) = pixel_results
            .iter()
            .find(|r| r.classifier == "svm_rbf" && r.shape == ref_shape(kind))
            .and_then(|r| r.confusion.as_ref())
        {
            let _ = writeln!(
                md,
                "**{}**\n\n| true \\ predicted | background | object |\n|---|---:|---:|\n| background | {} | {} |\n| object | {} | {} |\n",
                ref_shape(kind),
                cm[0][0],
                cm[0][1],
                cm[1][0],
                cm[1][1]
            );
        }
    }
    let _ = writeln!(
        md,
        "## Recognised shapes per T (✓ = correct)\n\n{shapes_md}"
    );
    let _ = writeln!(md, "## Coarse vs fine scan (RBF SVM)\n\n{fine_md}");
    let _ = writeln!(md, "## Honest comparison\n\n{paragraph}\n");
    let _ = writeln!(md, "## Figures\n");
    for p in &plots {
        let _ = writeln!(md, "![{p}]({p})\n");
    }
    let doc = serde_json::json!({"paper": 4, "seed": opts.seed, "coarse": pixel_results, "shapes": shape_results, "fine": fine, "reference": refv});
    let text_json = serde_json::to_string_pretty(&doc).map_err(|e| {
        EvalError::Core(tactile_core::Error::param("results", "json", e.to_string()))
    })?;
    report::write_new(&json, text_json.as_bytes(), opts.force)?;
    report::write_markdown(&md_path, &md, opts.force)?;
    files.push(json);
    files.push(md_path);
    Ok(Summary {
        paper: 4,
        files,
        text,
    })
}
