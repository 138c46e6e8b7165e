//! Fit + predict and 10-fold cross-validation of the decision tree, Gaussian NB,
//! kernel-density NB and kNN on the synthetic 400 × 40, 10-class data of the peer
//! `p1_classifiers_cv.py` (`make_synthetic`: same recipe, our own seeded RNG).
//!
//! The `cv10/*` entries time what the peer times: every fold standardizes inside the
//! training rows (the peer's `make_pipeline(StandardScaler(), clf)`), fits, predicts and
//! computes class probabilities of the held-out rows.
//!
//! Run: `cargo bench -p tactile-learn --bench classifiers`.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use ndarray::{Array2, Axis};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use tactile_core::{Classifier, ParamGuard};
use tactile_learn::decision_tree::DecisionTreeParams;
use tactile_learn::kde_nb::KdeNbParams;
use tactile_learn::knn::KnnParams;
use tactile_learn::naive_bayes::GaussianNbParams;
use tactile_learn::preprocessing::Standardized;
use tactile_learn::synthetic::make_synthetic;

/// Stratified fold of every row: each class's rows are shuffled and dealt round-robin.
fn stratified_folds(y: &[usize], k: usize, seed: u64) -> Vec<usize> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut fold = vec![0; y.len()];
    let n_classes = y.iter().max().map_or(0, |m| m + 1);
    let mut offset = 0;
    for c in 0..n_classes {
        let mut rows: Vec<usize> = (0..y.len()).filter(|&i| y[i] == c).collect();
        rows.shuffle(&mut rng);
        for (r, &i) in rows.iter().enumerate() {
            fold[i] = (r + offset) % k;
        }
        offset += rows.len();
    }
    fold
}

/// One full cross-validation: returns the accuracy (so nothing is optimized away).
fn cross_validate(clf: &dyn Classifier, x: &Array2<f64>, y: &[usize], fold: &[usize]) -> f64 {
    let k = fold.iter().max().map_or(0, |m| m + 1);
    let mut correct = 0;
    for f in 0..k {
        let tr: Vec<usize> = (0..y.len()).filter(|&i| fold[i] != f).collect();
        let te: Vec<usize> = (0..y.len()).filter(|&i| fold[i] == f).collect();
        let xtr = x.select(Axis(0), &tr);
        let ytr: Vec<usize> = tr.iter().map(|&i| y[i]).collect();
        let xte = x.select(Axis(0), &te);
        let m = clf.fit(xtr.view(), &ytr).expect("fit");
        let pred = m.predict(xte.view()).expect("predict");
        black_box(m.scores(xte.view()).expect("scores"));
        correct += pred.iter().zip(&te).filter(|(p, i)| **p == y[**i]).count();
    }
    correct as f64 / y.len() as f64
}

fn classifiers() -> Vec<(&'static str, Box<dyn Classifier>)> {
    vec![
        (
            "decision_tree",
            Box::new(DecisionTreeParams::default().check().expect("valid")),
        ),
        (
            "gaussian_nb",
            Box::new(GaussianNbParams::default().check().expect("valid")),
        ),
        (
            "kde_nb",
            Box::new(KdeNbParams::default().check().expect("valid")),
        ),
        (
            "knn",
            Box::new(KnnParams::default().check().expect("valid")),
        ),
    ]
}

fn bench(c: &mut Criterion) {
    let (x, y) = make_synthetic(400, 40, 10, 0);
    let fold = stratified_folds(&y, 10, 0);

    let tr: Vec<usize> = (0..y.len()).filter(|&i| fold[i] != 0).collect();
    let te: Vec<usize> = (0..y.len()).filter(|&i| fold[i] == 0).collect();
    let xtr = x.select(Axis(0), &tr);
    let ytr: Vec<usize> = tr.iter().map(|&i| y[i]).collect();
    let xte = x.select(Axis(0), &te);

    let mut g = c.benchmark_group("fit_predict");
    for (name, clf) in classifiers() {
        g.bench_with_input(BenchmarkId::new(name, "360x40"), &(), |b, _| {
            b.iter(|| {
                let m = clf.fit(xtr.view(), &ytr).expect("fit");
                black_box(m.predict_proba(xte.view()).expect("proba"))
            })
        });
    }
    g.finish();

    let mut g = c.benchmark_group("cv10");
    g.sample_size(20);
    for (name, clf) in classifiers() {
        let pipeline = Standardized::from_box(clf);
        g.bench_with_input(BenchmarkId::new(name, "400x40"), &(), |b, _| {
            b.iter(|| black_box(cross_validate(&pipeline, &x, &y, &fold)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
