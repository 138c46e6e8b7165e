//! Golden: fold-by-fold parity of our cross-validation with scikit-learn on real data.
//!
//! The folds are ours (`Splitter`, seed 0), exported with a `fold` column; scikit-learn
//! 1.9.1 then trains `GaussianNB()` and `Pipeline(StandardScaler(), KNeighborsClassifier(5))`
//! on exactly those folds (`tools/peer_folds.py`). Accuracies are ratios of small integers,
//! so the per-fold accuracies must agree exactly (checked to 1e-12) when the fold
//! assignment survives the CSV round trip and the classifiers agree.
//!
//! Regenerate the tables and the numbers (from the workspace root):
//! ```text
//! TACTILE_GOLDEN_EXPORT=/tmp/golden cargo test -p tactile-eval --test golden_peer_folds \
//!     -- --ignored export_tables_for_peer
//! tactile export --data ../shared/data/taislab-tactile-images/images_u8.npy \
//!     --labels ../shared/data/taislab-tactile-images/labels.csv --label-col class_name \
//!     --folds 10 --seed 0 --out /tmp/golden/taislab_stratified.csv --force
//! /tmp/peers/bin/python tools/peer_folds.py --csv /tmp/golden/<table>.csv \
//!     --label-col label --fold-col fold
//! ```
//! The tests skip (and pass, printing why) only when `../shared/data` (beside the repository) is absent.

use std::path::Path;

use approx::abs_diff_eq;
use tactile_core::{PluginConfig, TabularDataset};
use tactile_eval::cli::{DataSource, load, to_tabular};
use tactile_eval::io::{
    ExportOptions, IcubOptions, NpyKind, final_frame_tabular, read_icub_dir, write_csv_table,
};
use tactile_eval::split::{Fold, Splitter, fold_ids};
use tactile_eval::{cv, default_registry};

const ICUB_DIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/data/icub-grasp/iCubGraspDataset"
);
const TAISLAB_NPY: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/data/taislab-tactile-images/images_u8.npy"
);
const TAISLAB_LABELS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/data/taislab-tactile-images/labels.csv"
);

/// False (after printing why the test is skipped) when the shared data are not on this
/// machine.
fn data_present(path: &str) -> bool {
    if Path::new(path).exists() {
        true
    } else {
        eprintln!(
            "skipping: {path} is absent (the real datasets live in ../shared/data beside the repository)"
        );
        false
    }
}

/// iCub grasps (full_coke left out, as the dataset's author advises), last time slice.
fn icub_final_frames() -> TabularDataset {
    let seqs = read_icub_dir(ICUB_DIR, &IcubOptions::default()).expect("read the iCub grasps");
    final_frame_tabular(&seqs).expect("final frames")
}

/// TaISLab 28 × 50 pressure images flattened row-major, classes by `class_name`; read
/// through the same path as `tactile export` / `tactile eval`.
fn taislab_flat() -> TabularDataset {
    let src = DataSource {
        data: TAISLAB_NPY.into(),
        labels: Some(TAISLAB_LABELS.into()),
        label_col: "class_name".into(),
        group_col: None,
        npy_kind: NpyKind::Images,
        channels_first: false,
        flatten_channel_axes: false,
    };
    to_tabular(load(&src).expect("read the TaISLab images")).expect("flatten")
}

fn stratified() -> Splitter {
    Splitter::Stratified {
        k: 10,
        shuffle: true,
        seed: 0,
    }
}

fn grouped() -> Splitter {
    Splitter::GroupedStratified {
        k: 10,
        shuffle: true,
        seed: 0,
    }
}

/// Our per-fold accuracies of the registry classifier `cfg` on `data` over `folds`.
fn our_fold_accuracy(cfg: &PluginConfig, data: &TabularDataset, folds: &[Fold]) -> Vec<f64> {
    let reg = default_registry().expect("registry");
    let clf = reg.classifiers.build(cfg).expect("build classifier");
    cv::cross_validate(clf.as_ref(), data, folds)
        .expect("cross-validate")
        .fold_accuracy
}

fn gnb() -> PluginConfig {
    PluginConfig::named("gaussian_nb")
}

fn knn5() -> PluginConfig {
    PluginConfig::with_params("knn", serde_json::json!({"k": 5}))
}

/// The exported fold assignment, summarized: test-fold sizes and the sum of the test row
/// indices of each fold (computed from the table's `fold` column:
/// `[sum(i for i, v in enumerate(fold) if v == j) for j in range(10)]`).
struct Exported {
    sizes: [usize; 10],
    index_sums: [usize; 10],
}

/// The fold assignment first (a changed splitter shows up there rather than as an accuracy
/// difference), then the accuracies fold by fold, with the fold number in the failure
/// message.
fn assert_folds(what: &str, folds: &[Fold], exported: &Exported, ours: &[f64], sklearn: &[f64]) {
    let got_sizes: Vec<usize> = folds.iter().map(|f| f.test.len()).collect();
    assert_eq!(
        got_sizes, exported.sizes,
        "{what}: fold sizes differ from the exported table"
    );
    let got_sums: Vec<usize> = folds.iter().map(|f| f.test.iter().sum()).collect();
    assert_eq!(
        got_sums, exported.index_sums,
        "{what}: the folds differ from the exported table (test-index sums)"
    );
    assert_eq!(ours.len(), sklearn.len(), "{what}: number of folds");
    for (j, (o, s)) in ours.iter().zip(sklearn).enumerate() {
        assert!(
            abs_diff_eq!(*o, *s, epsilon = 1e-12),
            "{what}: fold {j}: ours {o}, scikit-learn {s}"
        );
    }
}

/// Writes the tables `tools/peer_folds.py` and `p1_classifiers_cv.py` read into
/// `$TACTILE_GOLDEN_EXPORT` (the numbers below came from these files). Not a check:
/// ignored, run by hand to regenerate.
#[test]
#[ignore = "writes the peer tables; run by hand with TACTILE_GOLDEN_EXPORT=DIR"]
fn export_tables_for_peer() {
    let dir = std::env::var("TACTILE_GOLDEN_EXPORT").expect("set TACTILE_GOLDEN_EXPORT=DIR");
    let dir = Path::new(&dir);
    std::fs::create_dir_all(dir).expect("create the export dir");
    let icub = icub_final_frames();
    for (file, splitter) in [
        ("icub_stratified.csv", stratified()),
        ("icub_grouped.csv", grouped()),
    ] {
        let folds = splitter.split(&icub.labels).expect("split");
        let ids = fold_ids(&folds, icub.n_samples()).expect("fold ids");
        let mut opts = ExportOptions::default();
        opts.extra_columns
            .push(("fold".into(), ids.iter().map(usize::to_string).collect()));
        write_csv_table(dir.join(file), &icub, &opts, true).expect("write");
    }
    // features + label only, for p1_classifiers_cv.py and `tactile eval`
    write_csv_table(
        dir.join("icub_final.csv"),
        &icub,
        &ExportOptions::for_peers(),
        true,
    )
    .expect("write");
}

// /tmp/peers/bin/python tools/peer_folds.py --csv /tmp/golden/icub_stratified.csv
//   sklearn 1.9.1, numpy 2.4.6; 203 samples × 69 features (9 encoders + 60 taxels), 10 classes
const ICUB_STRATIFIED: Exported = Exported {
    sizes: [21, 21, 21, 20, 20, 20, 20, 20, 20, 20],
    index_sums: [2042, 2230, 2154, 1997, 1980, 2030, 1998, 2039, 1998, 2035],
};
const ICUB_STRATIFIED_GNB_HITS: [usize; 10] = [18, 19, 18, 18, 18, 14, 18, 17, 16, 16];
// kNN(5) after StandardScaler: every fold 100 % (fold_hits == fold sizes)

// /tmp/peers/bin/python tools/peer_folds.py --csv /tmp/golden/icub_grouped.csv
//   (every grasp is its own group `object_trial`, so this exercises the grouped splitter)
const ICUB_GROUPED: Exported = Exported {
    sizes: [20, 20, 20, 21, 21, 20, 20, 20, 21, 20],
    index_sums: [2035, 1978, 1996, 2160, 2216, 2035, 1993, 2040, 2058, 1992],
};
const ICUB_GROUPED_GNB_HITS: [usize; 10] = [17, 17, 17, 20, 18, 16, 19, 16, 16, 14];

/// scikit-learn's per-fold accuracy `hits / size`, computed the way it prints it.
fn ratios(hits: &[usize], sizes: &[usize]) -> Vec<f64> {
    hits.iter()
        .zip(sizes)
        .map(|(&h, &n)| h as f64 / n as f64)
        .collect()
}

#[test]
fn icub_stratified_gnb_and_knn_match_sklearn_fold_by_fold() {
    if !data_present(ICUB_DIR) {
        return;
    }
    let data = icub_final_frames();
    assert_eq!((data.n_samples(), data.n_features()), (203, 69));
    let folds = stratified().split(&data.labels).unwrap();
    let ex = &ICUB_STRATIFIED;
    let sizes = ex.sizes;
    let gnb_acc = our_fold_accuracy(&gnb(), &data, &folds);
    assert_folds(
        "icub stratified gnb",
        &folds,
        ex,
        &gnb_acc,
        &ratios(&ICUB_STRATIFIED_GNB_HITS, &sizes),
    );
    let knn_acc = our_fold_accuracy(&knn5(), &data, &folds);
    assert_folds(
        "icub stratified knn",
        &folds,
        ex,
        &knn_acc,
        &ratios(&sizes, &sizes),
    );
}

#[test]
fn icub_grouped_gnb_and_knn_match_sklearn_fold_by_fold() {
    if !data_present(ICUB_DIR) {
        return;
    }
    let data = icub_final_frames();
    let folds = grouped().split(&data.labels).unwrap();
    let ex = &ICUB_GROUPED;
    let sizes = ex.sizes;
    let gnb_acc = our_fold_accuracy(&gnb(), &data, &folds);
    assert_folds(
        "icub grouped gnb",
        &folds,
        ex,
        &gnb_acc,
        &ratios(&ICUB_GROUPED_GNB_HITS, &sizes),
    );
    let knn_acc = our_fold_accuracy(&knn5(), &data, &folds);
    assert_folds(
        "icub grouped knn",
        &folds,
        ex,
        &knn_acc,
        &ratios(&sizes, &sizes),
    );
}

// tactile export --data .../images_u8.npy --labels .../labels.csv --label-col class_name \
//     --folds 10 --seed 0 --out /tmp/golden/taislab_stratified.csv --force
// /tmp/peers/bin/python tools/peer_folds.py --csv /tmp/golden/taislab_stratified.csv
//   sklearn 1.9.1, numpy 2.4.6; 1100 images × 1400 pixels, 22 classes × 50; no group column
//   gaussian_nb fold_accuracy [0.3727…, 0.3363…, 0.3636…, 0.3363…, 0.3363…, 0.3181…,
//     0.3545…, 0.2636…, 0.3727…, 0.3727…], accuracy 0.3427
//   knn fold_accuracy [0.4545…, 0.5, 0.5272…, 0.5090…, 0.4818…, 0.4909…, 0.5181…,
//     0.5090…, 0.5181…, 0.4454…], accuracy 0.4955
const TAISLAB: Exported = Exported {
    sizes: [110; 10],
    index_sums: [
        60108, 60346, 60476, 60576, 60425, 60719, 60470, 60517, 60609, 60204,
    ],
};
const TAISLAB_GNB_HITS: [usize; 10] = [41, 37, 40, 37, 37, 35, 39, 29, 41, 41];
const TAISLAB_KNN_HITS: [usize; 10] = [50, 55, 58, 56, 53, 54, 57, 56, 57, 49];

#[test]
fn taislab_stratified_gnb_matches_sklearn_fold_by_fold() {
    if !data_present(TAISLAB_NPY) {
        return;
    }
    let data = taislab_flat();
    assert_eq!((data.n_samples(), data.n_features()), (1100, 1400));
    let folds = stratified().split(&data.labels).unwrap();
    let gnb_acc = our_fold_accuracy(&gnb(), &data, &folds);
    assert_folds(
        "taislab gnb",
        &folds,
        &TAISLAB,
        &gnb_acc,
        &ratios(&TAISLAB_GNB_HITS, &TAISLAB.sizes),
    );
}

/// 10 folds × 110 queries × 990 rows × 1400 pixels: the neighbours are pre-selected with
/// a matrix product and then measured exactly (`knn` module), well under a second here
/// (the direct loop took 7–9 s and kept this test out of the default suite).
#[test]
fn taislab_stratified_knn_matches_sklearn_fold_by_fold() {
    if !data_present(TAISLAB_NPY) {
        return;
    }
    let data = taislab_flat();
    let folds = stratified().split(&data.labels).unwrap();
    let knn_acc = our_fold_accuracy(&knn5(), &data, &folds);
    assert_folds(
        "taislab knn",
        &folds,
        &TAISLAB,
        &knn_acc,
        &ratios(&TAISLAB_KNN_HITS, &TAISLAB.sizes),
    );
}
