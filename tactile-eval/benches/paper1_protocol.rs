//! Paper 1's whole protocol on the simulated gripper: acquisition of the 400 palpations,
//! the pressure descriptor, and each classifier's stratified 10-fold CV (standardized
//! inside each fold for kNN, SVM and MLP), as `tactile reproduce paper1` runs it.
//!
//! Compare with scikit-learn on exactly the same rows:
//! `tactile reproduce paper1 --out out` writes `out/paper1/palpations.csv`, then
//! `python ../shared/peers/p1_classifiers_cv.py --csv out/paper1/palpations.csv --label-col label`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use tactile_core::PluginConfig;
use tactile_eval::reproduce::paper1;
use tactile_eval::split::Splitter;
use tactile_eval::{cv, default_registry};

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("paper1");
    g.sample_size(10).measurement_time(Duration::from_secs(5));
    g.bench_function("acquire_400_palpations", |b| {
        b.iter(|| black_box(paper1::acquire(0).unwrap()))
    });
    let recs = paper1::acquire(0).unwrap();
    g.bench_function("pressure_descriptor_400", |b| {
        b.iter(|| black_box(paper1::per_palpation_dataset(&recs).unwrap()))
    });
    let data = paper1::per_palpation_dataset(&recs).unwrap();
    let folds = Splitter::Stratified {
        k: 10,
        shuffle: true,
        seed: 0,
    }
    .split(&data.labels)
    .unwrap();
    let reg = default_registry().unwrap();
    for (name, cfg) in [
        ("decision_tree", PluginConfig::named("decision_tree")),
        ("gaussian_nb", PluginConfig::named("gaussian_nb")),
        (
            "knn",
            PluginConfig::with_params("knn", serde_json::json!({"k": 5})),
        ),
        ("svm_rbf", PluginConfig::named("svm_rbf")),
        ("mlp", PluginConfig::named("mlp")),
    ] {
        let clf = reg.classifiers.build(&cfg).unwrap();
        g.bench_with_input(BenchmarkId::new("cv10", name), &data, |b, d| {
            b.iter(|| black_box(cv::cross_validate(clf.as_ref(), d, &folds).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
