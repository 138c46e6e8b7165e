//! Test data shared by the SVM and MLP tests: the peer's `make_synthetic` recipe
//! (`p1_classifiers_cv.py`), generated with our own seeded RNG — the same function as in
//! `benches/svm_mlp.rs`, whose `SVM_MLP_DUMP_CSV` dump fed the scikit-learn goldens.

use ndarray::{Array2, Axis};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// `make_synthetic(n, d, classes, seed, sep=0.7, noise=1.0)` of the peer.
pub(crate) fn make_synthetic(
    n: usize,
    d: usize,
    classes: usize,
    seed: u64,
) -> (Array2<f64>, Vec<usize>) {
    let (sep, noise) = (0.7, 1.0);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let normal = Normal::new(0.0, 1.0).unwrap();
    let per = n / classes;
    let blocks = if d.is_multiple_of(4) { 4 } else { 1 };
    let m = d / blocks;
    let base: Vec<f64> = (0..blocks)
        .flat_map(|b| {
            (0..m).map(move |i| {
                let level = if m > 1 {
                    i as f64 / (m - 1) as f64
                } else {
                    0.0
                };
                (b + 1) as f64 * 2.0 * level.sqrt()
            })
        })
        .collect();
    let protos: Vec<Vec<f64>> = (0..classes)
        .map(|_| {
            base.iter()
                .map(|b| b + sep * normal.sample(&mut rng))
                .collect()
        })
        .collect();
    let mut x = Array2::zeros((per * classes, d));
    let mut y = Vec::with_capacity(per * classes);
    for (c, proto) in protos.iter().enumerate() {
        for s in 0..per {
            for j in 0..d {
                x[[c * per + s, j]] = proto[j] + noise * normal.sample(&mut rng);
            }
            y.push(c);
        }
    }
    let mut perm: Vec<usize> = (0..y.len()).collect();
    perm.shuffle(&mut rng);
    let x = x.select(Axis(0), &perm);
    let y = perm.iter().map(|&i| y[i]).collect();
    (x, y)
}
