//! Synthetic classification data of the scikit-learn peers' recipe, for tests, goldens and
//! benches: `make_synthetic` of `../shared/peers/p1_classifiers_cv.py`, generated with our
//! own seeded RNG (so the numbers are ours, not numpy's; `benches/svm_mlp.rs` can dump them
//! with `SVM_MLP_DUMP_CSV` for the peer to run on exactly the same rows).

use ndarray::{Array2, Axis};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// `make_synthetic(n, d, classes, seed, sep=0.7, noise=1.0)` of the peer: every class adds
/// its own offset `0.7·N(0, 1)` per feature to a shared smooth "pressure response" (4 blocks
/// of increasing levels when `d` is a multiple of 4), samples add `N(0, 1)`; balanced
/// classes (`n / classes` each), shuffled. Deterministic in `seed`.
///
/// ```
/// let (x, y) = tactile_learn::synthetic::make_synthetic(40, 8, 4, 0);
/// assert_eq!(x.dim(), (40, 8));
/// assert_eq!(y.iter().filter(|&&c| c == 3).count(), 10);
/// assert_eq!(tactile_learn::synthetic::make_synthetic(40, 8, 4, 0).0, x);
/// ```
///
/// # Panics
/// When `classes` is 0.
pub fn make_synthetic(n: usize, d: usize, classes: usize, seed: u64) -> (Array2<f64>, Vec<usize>) {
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
