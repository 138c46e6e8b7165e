//! One LSTM training epoch at the shapes of `../shared/peers/p3_lstm.py` (300 sequences of
//! which 240 train, 107 channels, 200–1000 steps, batch 32, hidden 64, dense 64, 5 classes),
//! and inference (the forward pass only: class probabilities) of the same 240 sequences;
//! the numbers beside Keras/TF's are in the crate README's LSTM section.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use ndarray::Array2;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tactile_core::{ParamGuard, SequenceClassifier};
use tactile_learn::lstm::{Architecture, LstmParams};

fn data(n: usize, c: usize) -> (Vec<Array2<f64>>, Vec<usize>) {
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let x = (0..n)
        .map(|i| {
            let t = rng.random_range(200..=1000);
            Array2::from_shape_simple_fn((t, c), || {
                rng.random_range(-1.0..1.0) + (i % 5) as f64 * 0.1
            })
        })
        .collect();
    (x, (0..n).map(|i| i % 5).collect())
}

fn bench(cr: &mut Criterion) {
    let (x, y) = data(240, 107);
    let clf = LstmParams {
        arch: Architecture {
            hidden: 64,
            dense: 64,
            batch_size: 32,
            epochs: 1,
            seed: 0,
            standardize: false,
        },
        ..LstmParams::default()
    }
    .check()
    .unwrap();
    let mut g = cr.benchmark_group("lstm");
    g.sample_size(10);
    g.bench_function(
        BenchmarkId::new("train_epoch", "240x107x200-1000_h64_b32"),
        |b| b.iter(|| clf.fit(&x, &y).unwrap()),
    );
    let fitted = clf.fit(&x, &y).unwrap();
    g.bench_function(BenchmarkId::new("infer", "240x107x200-1000_h64_b32"), |b| {
        b.iter(|| fitted.scores(&x).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
