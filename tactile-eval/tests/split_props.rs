//! Property tests of the splitters (every k-fold split partitions the samples, train and
//! test are disjoint, groups never straddle a split, seeds are reproducible) and two
//! scikit-learn goldens on a 30-sample problem.

use proptest::prelude::*;
use tactile_core::Labels;
use tactile_core::strategies::tabular_dataset;
use tactile_eval::split::{Fold, Splitter, fold_ids};

fn check_partition(folds: &[Fold], n: usize) {
    for f in folds {
        f.validate(n).unwrap();
        assert_eq!(
            f.train.len() + f.test.len(),
            n,
            "train ∪ test = all samples"
        );
    }
    let ids = fold_ids(folds, n).unwrap();
    assert_eq!(ids.len(), n);
}

fn check_groups(folds: &[Fold], labels: &Labels) {
    for f in folds {
        let test_groups: std::collections::HashSet<&str> =
            f.test.iter().map(|&i| labels.groups[i].as_str()).collect();
        for &i in &f.train {
            assert!(
                !test_groups.contains(labels.groups[i].as_str()),
                "group {} straddles train and test",
                labels.groups[i]
            );
        }
    }
}

fn n_groups(labels: &Labels) -> usize {
    let mut g = labels.groups.clone();
    g.sort();
    g.dedup();
    g.len()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn kfold_and_stratified_partition(
        data in tabular_dataset(2..60, 1, 3, 8),
        k in 2usize..7,
        shuffle in any::<bool>(),
        seed in 0u64..1000,
    ) {
        let labels = &data.labels;
        let n = labels.len();
        let kf = Splitter::KFold { k, shuffle, seed };
        match kf.split(labels) {
            Ok(folds) => {
                prop_assert_eq!(folds.len(), k);
                check_partition(&folds, n);
                // fold sizes differ by at most one
                let sizes: Vec<usize> = folds.iter().map(|f| f.test.len()).collect();
                prop_assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1);
                prop_assert_eq!(folds, kf.split(labels).unwrap());
            }
            Err(_) => prop_assert!(k > n),
        }
        let st = Splitter::Stratified { k, shuffle, seed };
        let counts = labels.class_counts();
        match st.split(labels) {
            Ok(folds) => {
                check_partition(&folds, n);
                // every class is spread as evenly as possible over the test folds
                for (c, &count) in counts.iter().enumerate() {
                    let per: Vec<usize> = folds
                        .iter()
                        .map(|f| f.test.iter().filter(|&&i| labels.y[i] == c).count())
                        .collect();
                    let (lo, hi) = (per.iter().min().unwrap(), per.iter().max().unwrap());
                    prop_assert!(hi - lo <= 1, "class {} of {} spread {:?}", c, count, per);
                }
                prop_assert_eq!(folds, st.split(labels).unwrap());
            }
            Err(_) => prop_assert!(k > n || counts.iter().all(|&c| c < k)),
        }
    }

    #[test]
    fn grouped_splits_keep_groups_whole(
        data in tabular_dataset(2..60, 1, 3, 12),
        k in 2usize..6,
        shuffle in any::<bool>(),
        seed in 0u64..1000,
    ) {
        let labels = &data.labels;
        let n = labels.len();
        let g = n_groups(labels);
        let s = Splitter::GroupedStratified { k, shuffle, seed };
        match s.split(labels) {
            Ok(folds) => {
                prop_assert_eq!(folds.len(), k);
                check_partition(&folds, n);
                check_groups(&folds, labels);
                prop_assert_eq!(folds, s.split(labels).unwrap());
            }
            Err(e) => {
                let all_small = labels.class_counts().iter().all(|&c| c < k);
                prop_assert!(k > g || all_small, "unexpected error {} (n {}, groups {})", e, n, g);
            }
        }
        match Splitter::LeaveOneGroupOut.split(labels) {
            Ok(folds) => {
                prop_assert_eq!(folds.len(), g);
                check_partition(&folds, n);
                check_groups(&folds, labels);
            }
            Err(_) => prop_assert!(g < 2),
        }
    }

    #[test]
    fn repeated_random_is_disjoint_and_reproducible(
        data in tabular_dataset(2..60, 1, 3, 8),
        repeats in 1usize..5,
        frac in 0.05f64..0.95,
        stratified in any::<bool>(),
        seed in 0u64..1000,
    ) {
        let labels = &data.labels;
        let n = labels.len();
        let s = Splitter::RepeatedRandom { repeats, test_fraction: frac, stratified, seed };
        match s.split(labels) {
            Ok(folds) => {
                prop_assert_eq!(folds.len(), repeats);
                let n_test = (frac * n as f64).ceil() as usize;
                for f in &folds {
                    f.validate(n).unwrap();
                    prop_assert_eq!(f.test.len(), n_test);
                    prop_assert_eq!(f.train.len(), n - n_test);
                }
                prop_assert_eq!(folds, s.split(labels).unwrap());
            }
            Err(_) => prop_assert!((frac * n as f64).ceil() as usize >= n),
        }
    }
}

// scikit-learn 1.9.1:
//   rng = np.random.default_rng(5)
//   y = rng.integers(0, 3, 30); g = ['g%d' % v for v in rng.integers(0, 9, 30)]
//   [list(te) for _, te in StratifiedGroupKFold(4).split(np.zeros(30), y, g)]
//   [list(te) for _, te in StratifiedKFold(4).split(np.zeros(30), y)]
const Y: [usize; 30] = [
    2, 2, 0, 2, 1, 1, 1, 0, 2, 0, 0, 1, 1, 1, 0, 0, 0, 0, 0, 2, 0, 1, 2, 0, 0, 1, 0, 2, 0, 2,
];
const G: [u8; 30] = [
    7, 7, 1, 3, 5, 4, 5, 6, 5, 0, 8, 5, 8, 2, 3, 7, 1, 0, 3, 6, 1, 7, 3, 2, 4, 8, 7, 7, 2, 0,
];

fn golden_labels() -> Labels {
    Labels::with_groups(
        vec!["a".into(), "b".into(), "c".into()],
        Y.to_vec(),
        G.iter().map(|g| format!("g{g}")).collect(),
    )
    .unwrap()
}

#[test]
fn grouped_stratified_matches_sklearn_on_30_samples() {
    let folds = Splitter::GroupedStratified {
        k: 4,
        shuffle: false,
        seed: 0,
    }
    .split(&golden_labels())
    .unwrap();
    let tests: Vec<Vec<usize>> = folds.into_iter().map(|f| f.test).collect();
    assert_eq!(
        tests,
        vec![
            vec![0, 1, 2, 15, 16, 20, 21, 26, 27],
            vec![4, 6, 7, 8, 11, 13, 19, 23, 28],
            vec![3, 5, 14, 18, 22, 24],
            vec![9, 10, 12, 17, 25, 29],
        ]
    );
}

#[test]
fn stratified_matches_sklearn_on_30_samples() {
    let folds = Splitter::Stratified {
        k: 4,
        shuffle: false,
        seed: 0,
    }
    .split(&golden_labels())
    .unwrap();
    let tests: Vec<Vec<usize>> = folds.into_iter().map(|f| f.test).collect();
    assert_eq!(
        tests,
        vec![
            vec![0, 1, 2, 4, 5, 7, 9, 10],
            vec![3, 6, 8, 11, 14, 15, 16, 17],
            vec![12, 13, 18, 19, 20, 22, 23],
            vec![21, 24, 25, 26, 27, 28, 29],
        ]
    );
}
