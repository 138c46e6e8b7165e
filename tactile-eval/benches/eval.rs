//! Benches of the evaluation kernels on 10^4 samples: splits (stratified, grouped
//! stratified), the confusion matrix, a ROC curve and the one-vs-rest AUC of 10 classes.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tactile_core::Labels;
use tactile_eval::metrics::{ConfusionMatrix, one_vs_rest_auc, roc_curve};
use tactile_eval::split::Splitter;

const N: usize = 10_000;
const CLASSES: usize = 10;

fn data() -> (Labels, Vec<usize>, Array2<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let y: Vec<usize> = (0..N).map(|_| rng.random_range(0..CLASSES)).collect();
    let groups: Vec<String> = (0..N).map(|i| format!("obj{}", i / 40)).collect();
    let pred: Vec<usize> = y
        .iter()
        .map(|&c| {
            if rng.random::<f64>() < 0.9 {
                c
            } else {
                rng.random_range(0..CLASSES)
            }
        })
        .collect();
    let mut scores = Array2::<f64>::zeros((N, CLASSES));
    for (i, &c) in y.iter().enumerate() {
        for k in 0..CLASSES {
            // quantised so that ties occur, as with kNN vote fractions
            let s: f64 = rng.random::<f64>() + if k == c { 0.5 } else { 0.0 };
            scores[[i, k]] = (s * 20.0).round() / 20.0;
        }
    }
    let names = (0..CLASSES).map(|c| format!("c{c}")).collect();
    (Labels::with_groups(names, y, groups).unwrap(), pred, scores)
}

fn bench(c: &mut Criterion) {
    let (labels, pred, scores) = data();
    let mut g = c.benchmark_group("split");
    for (name, s) in [
        (
            "stratified_k10",
            Splitter::Stratified {
                k: 10,
                shuffle: true,
                seed: 0,
            },
        ),
        (
            "grouped_stratified_k10",
            Splitter::GroupedStratified {
                k: 10,
                shuffle: true,
                seed: 0,
            },
        ),
    ] {
        g.bench_with_input(BenchmarkId::new(name, N), &labels, |b, l| {
            b.iter(|| s.split(l).unwrap())
        });
    }
    g.finish();

    let mut g = c.benchmark_group("metrics");
    g.bench_with_input(BenchmarkId::new("confusion", N), &pred, |b, p| {
        b.iter(|| ConfusionMatrix::new(&labels.y, p, &labels.class_names).unwrap())
    });
    let pos: Vec<bool> = labels.y.iter().map(|&c| c == 0).collect();
    let col: Vec<f64> = scores.column(0).to_vec();
    g.bench_with_input(BenchmarkId::new("roc_curve", N), &col, |b, s| {
        b.iter(|| roc_curve(&pos, s).unwrap())
    });
    g.bench_with_input(
        BenchmarkId::new("one_vs_rest_auc_10_classes", N),
        &scores,
        |b, s| b.iter(|| one_vs_rest_auc(&labels.y, s.view()).unwrap()),
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
