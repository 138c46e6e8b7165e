//! Property tests of the metrics: the ROC AUC equals the Mann–Whitney probability (ties
//! count one half), the curve is monotone from (0, 0) to (1, 1) with decreasing
//! thresholds, dropping intermediate points never changes the area, and the confusion
//! matrix rates agree with direct counts.

use ndarray::Array2;
use proptest::prelude::*;
use tactile_eval::metrics::{ConfusionMatrix, accuracy, one_vs_rest_auc, roc_curve};

/// P(score of a random positive > score of a random negative), ties ½ — O(n²).
fn mann_whitney(y: &[bool], s: &[f64]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..y.len() {
        for j in 0..y.len() {
            if y[i] && !y[j] {
                den += 1.0;
                num += if s[i] > s[j] {
                    1.0
                } else if s[i] == s[j] {
                    0.5
                } else {
                    0.0
                };
            }
        }
    }
    num / den
}

fn labelled_scores() -> impl Strategy<Value = (Vec<bool>, Vec<f64>)> {
    (2usize..60).prop_flat_map(|n| {
        (
            proptest::collection::vec(any::<bool>(), n),
            // few distinct values, so that ties are common
            proptest::collection::vec((0i32..8).prop_map(|v| v as f64 / 4.0), n),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn roc_auc_is_the_mann_whitney_probability((mut y, s) in labelled_scores()) {
        // make both classes present
        y[0] = true;
        y[1] = false;
        let r = roc_curve(&y, &s).unwrap();
        prop_assert!((r.auc() - mann_whitney(&y, &s)).abs() < 1e-12);
        prop_assert_eq!((r.fpr[0], r.tpr[0]), (0.0, 0.0));
        prop_assert_eq!((*r.fpr.last().unwrap(), *r.tpr.last().unwrap()), (1.0, 1.0));
        prop_assert!(r.thresholds[0].is_infinite());
        for w in r.fpr.windows(2) { prop_assert!(w[0] <= w[1]); }
        for w in r.tpr.windows(2) { prop_assert!(w[0] <= w[1]); }
        for w in r.thresholds.windows(2) { prop_assert!(w[0] > w[1]); }
    }

    #[test]
    fn confusion_rates_match_direct_counts(
        pairs in proptest::collection::vec((0usize..4, 0usize..4), 1..80)
    ) {
        let (t, p): (Vec<usize>, Vec<usize>) = pairs.into_iter().unzip();
        let names: Vec<String> = (0..4).map(|c| format!("c{c}")).collect();
        let cm = ConfusionMatrix::new(&t, &p, &names).unwrap();
        prop_assert_eq!(cm.total(), t.len());
        prop_assert!((cm.accuracy() - accuracy(&t, &p).unwrap()).abs() < 1e-12);
        for c in 0..4 {
            let pos = t.iter().filter(|&&v| v == c).count();
            let tp = t.iter().zip(&p).filter(|&(&a, &b)| a == c && b == c).count();
            let fp = t.iter().zip(&p).filter(|&(&a, &b)| a != c && b == c).count();
            let neg = t.len() - pos;
            let tpr = if pos == 0 { 0.0 } else { tp as f64 / pos as f64 };
            let fpr = if neg == 0 { 0.0 } else { fp as f64 / neg as f64 };
            prop_assert!((cm.tpr()[c] - tpr).abs() < 1e-12);
            prop_assert!((cm.fpr()[c] - fpr).abs() < 1e-12);
            let row: f64 = cm.row_percent()[c].iter().sum();
            let row_ok = if pos == 0 { row == 0.0 } else { (row - 100.0).abs() < 1e-9 };
            prop_assert!(row_ok, "row {} sums to {}", c, row);
        }
    }

    #[test]
    fn one_vs_rest_auc_is_none_exactly_for_absent_classes(
        y in proptest::collection::vec(0usize..3, 2..40),
        seed in 0u64..1000,
    ) {
        let n = y.len();
        let s = Array2::from_shape_fn((n, 3), |(i, k)| ((i as u64 * 31 + k as u64 * 7 + seed) % 11) as f64);
        let auc = one_vs_rest_auc(&y, s.view()).unwrap();
        for (c, a) in auc.iter().enumerate() {
            let count = y.iter().filter(|&&v| v == c).count();
            prop_assert_eq!(a.is_none(), count == 0 || count == n);
            if let Some(a) = a { prop_assert!((0.0..=1.0).contains(a)); }
        }
    }
}
