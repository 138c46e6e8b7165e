//! Paper 5, *Tactile Object Recognition with Semi-supervised Learning* (Tactile-SIFT, bag
//! of words, ensemble manifold regularization), end to end on the simulated Weiss WTS
//! 0614-34 carried by a PHANTOM Omni ([`tactile_hw::weiss_wts`]).
//!
//! 1. **Explore**: the twelve objects of the paper's Figure 4 and Table 2 (point array,
//!    plug, ball, wheel, tweezers, plier, wide plier, thin plier, plug 2, fixture, scissors,
//!    long scissor; [`paper_objects`]), five explorations each, every exploration with its
//!    own seed ([`tactile_hw::weiss_wts::paper5_dataset`]'s procedure). The text also lists a
//!    3D-printed character E, which is simulated ([`ObjectKind::CharacterE`]) but not in
//!    Figure 4's numbering nor in Table 2, so it is left out here (the paper says "12
//!    objects").
//! 2. **Preprocess** (§4): drop readings whose maximum or sum is too low, normalise the rest
//!    by their maximum ([`tactile_features::PreprocessParams`] defaults, argued from the
//!    sensor model in tactile-features' README). An exploration left with no usable image is
//!    a typed error.
//! 3. **Describe**: Tactile-SIFT, three 128-d descriptors per image.
//! 4. **Dictionaries**: k-means (k-means++, 3 restarts) for K = 10, 20, …, 60 on the
//!    descriptors of the *training* explorations only (0–3); every image's three words per
//!    dictionary.
//! 5. **Sets of m touches** (§4: "m patches in the last procedure were sampled randomly for
//!    each test set and for each object, which was repeated as 25 test sets"): 25 test sets
//!    per object from exploration 4, 12 × 25 = 300 test histograms (the paper's rates are
//!    multiples of 1/300: 83.3 % = 250/300). The paper does not say how its database
//!    histograms were formed; here the labelled side is 25 sets of m touches from each
//!    training exploration of each object (100 per object), drawn the same way, so that
//!    training and test histograms have the same number of words. m = 10 for Table 1; the
//!    rate against m runs m = 1 … 30.
//! 6. **Classify**: per dictionary, the classic BoW rule "comparing its occurrence histogram
//!    with the histograms in the database" as 1-NN (Euclidean, L1 histograms), and a linear
//!    SVM beside it (at m = 10 only: it is not in the paper and most of the run's time);
//!    EMR ([`tactile_learn::emr`]) with one view per dictionary (the six
//!    histograms side by side, 210 columns), one kNN graph per view (k = 10: one graph per
//!    view as in the paper's Fig. 2; the paper gives no k, 10 is the middle of the peer's
//!    `ks`), the regularizer λ = 10 of tactile-learn's default (chosen there on the peer's
//!    synthetic development seeds, never on this data), labelled training sets and
//!    unlabelled test sets in one transductive fit.
//! 7. **Report**: Table 1 side by side, the EMR confusion matrix beside the paper's Table 2
//!    diagonal, per-object rates (Fig. 6: best single dictionary vs EMR), the rate against m
//!    with a band over the 25 test sets (min … max of the per-set rate over the 12 objects),
//!    the learned μ; and the leakage check the paper lacks: the test exploration shares no
//!    seed with a training exploration, and the codebooks saw training images only.
//!
//! Nothing here was chosen by looking at this reproduction's results: the procedure, the
//! preprocessing thresholds, k, λ and the classifiers were fixed before the first run.
//! `quick`: m ∈ {1, 5, 10, 20} only and 10 sets per training exploration (the 25 test sets
//! stay).
//!
//! Writes `report.md`, `results.json` and `rate_vs_touches.svg`, `confusion_emr.svg` into
//! `out/paper5/`.

use std::fmt::Write as _;
use std::time::Instant;

use std::ops::Range;

use ndarray::{Array2, ArrayView2, ArrayViewMut2, Axis, Slice};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use tactile_core::{Error, PluginConfig, Registry};
use tactile_features::bow::{Codebook, HistogramNorm, word_histogram};
use tactile_features::tactile_sift::{PATCHES, TactileSift};
use tactile_features::{Preprocess, PreprocessParams};
use tactile_hw::weiss_wts::{
    ExplorationConfig, ObjectKind, OmniSpec, WtsDataset, WtsSpec, simulate_dataset,
};
use tactile_learn::emr::EmrParams;
use tactile_learn::kmeans::KMeansParams;

use super::{ReproduceOptions, Summary, load_reference, prepare_output};
use crate::metrics::ConfusionMatrix;
use crate::report;
use crate::{EvalError, Result};

/// Dictionary sizes of Table 1.
pub const DICT_SIZES: [usize; 6] = [10, 20, 30, 40, 50, 60];
/// Explorations per object.
pub const EXPLORATIONS: u32 = 5;
/// The test exploration (the fifth; the first four train).
pub const TEST_EXPLORATION: u32 = 4;
/// Test sets per object.
pub const TEST_SETS: usize = 25;
/// Touches per test set in Table 1.
pub const TABLE1_TOUCHES: usize = 10;
/// Largest number of touches of the rate-against-m curve.
pub const MAX_TOUCHES: usize = 30;
/// Labelled sets per training exploration and object.
pub const TRAIN_SETS: usize = 25;
/// Yaw spread of the sensitivity run, degrees: ±10°, a hand that keeps the pad roughly in
/// the object's orientation (fixed before the first run, not chosen from results).
pub const SENSITIVITY_YAW_SPREAD_DEG: f64 = 20.0;
/// Neighbours of every EMR view's graph.
pub const EMR_K: usize = 10;

/// The twelve objects of Figure 4 / Table 2, in the paper's numbering.
pub fn paper_objects() -> Vec<ObjectKind> {
    ObjectKind::ALL
        .into_iter()
        .filter(|k| *k != ObjectKind::CharacterE)
        .collect()
}

/// The protocol's knobs ([`Protocol::paper`] is the paper's).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Protocol {
    /// Dictionary sizes.
    pub dict_sizes: Vec<usize>,
    /// Explorations that train.
    pub train_explorations: Vec<u32>,
    /// The exploration that tests.
    pub test_exploration: u32,
    /// Labelled sets per training exploration and object.
    pub train_sets: usize,
    /// Test sets per object.
    pub test_sets: usize,
    /// Values of m (touches per set) to run; must contain [`TABLE1_TOUCHES`] for Table 1.
    pub touches: Vec<usize>,
    /// k-means restarts of every dictionary.
    pub kmeans_n_init: usize,
    /// Neighbours per EMR graph.
    pub emr_k: usize,
    /// Also run m = [`TABLE1_TOUCHES`] with the touches' yaw spread over this many degrees
    /// instead of the full circle (a sensitivity check of an unknown of the paper; `None`
    /// skips it).
    pub sensitivity_yaw_spread_deg: Option<f64>,
}

impl Protocol {
    /// The paper's protocol (module docs).
    pub fn paper() -> Self {
        Self {
            dict_sizes: DICT_SIZES.to_vec(),
            train_explorations: (0..TEST_EXPLORATION).collect(),
            test_exploration: TEST_EXPLORATION,
            train_sets: TRAIN_SETS,
            test_sets: TEST_SETS,
            touches: (1..=MAX_TOUCHES).collect(),
            kmeans_n_init: 3,
            emr_k: EMR_K,
            sensitivity_yaw_spread_deg: Some(SENSITIVITY_YAW_SPREAD_DEG),
        }
    }

    /// The `--quick` protocol (module docs).
    pub fn quick() -> Self {
        Self {
            train_sets: 10,
            touches: vec![1, 5, TABLE1_TOUCHES, 20],
            sensitivity_yaw_spread_deg: None,
            ..Self::paper()
        }
    }

    fn check(&self) -> Result<()> {
        let bad = |name: &str, value: String, reason: &str| {
            Err(EvalError::Core(Error::param(name, value, reason)))
        };
        if self.dict_sizes.is_empty() || self.dict_sizes.contains(&0) {
            return bad(
                "dict_sizes",
                format!("{:?}", self.dict_sizes),
                "need at least one dictionary, each of at least one word",
            );
        }
        if self.train_explorations.is_empty()
            || self.train_explorations.contains(&self.test_exploration)
        {
            return bad(
                "train_explorations",
                format!("{:?}", self.train_explorations),
                "need at least one training exploration, none of them the test exploration",
            );
        }
        if self.train_sets == 0 || self.test_sets == 0 {
            return bad(
                "sets",
                format!("{} / {}", self.train_sets, self.test_sets),
                "need at least one training and one test set",
            );
        }
        if self.touches.is_empty() || self.touches.contains(&0) {
            return bad(
                "touches",
                format!("{:?}", self.touches),
                "every set needs at least one touch",
            );
        }
        Ok(())
    }
}

/// The simulated explorations after preprocessing, Tactile-SIFT and the dictionaries.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// Object names (class order).
    pub objects: Vec<String>,
    /// Raw readings per object and exploration.
    pub raw_counts: Vec<Vec<usize>>,
    /// `pools[o][e]`: indices (into the usable images) of object `o`'s exploration `e`.
    pub pools: Vec<Vec<Vec<usize>>>,
    /// Dictionary sizes, in the order of `words`.
    pub dict_sizes: Vec<usize>,
    /// `words[d][i]`: the three words of usable image `i` in dictionary `d`.
    pub words: Vec<Vec<[usize; PATCHES]>>,
    /// k-means inertia of every dictionary (on the training descriptors).
    pub inertia: Vec<f64>,
    /// Descriptors the dictionaries were learnt from (3 per training image).
    pub training_descriptors: usize,
    /// Seconds: preprocessing + Tactile-SIFT, and all dictionaries.
    pub seconds: (f64, f64),
}

fn object_of(data: &WtsDataset, i: usize) -> usize {
    data.labels.y[i]
}

/// Preprocess, describe and learn the dictionaries on the training explorations of `data`.
///
/// # Errors
/// [`Error::Empty`] when an exploration of an object has no reading or no usable image
/// after preprocessing; the errors of Tactile-SIFT (shape, NaN) and of the codebooks
/// (`words` larger than the number of training descriptors).
pub fn prepare(
    data: &WtsDataset,
    preprocess: &Preprocess,
    protocol: &Protocol,
    seed: u64,
) -> Result<Prepared> {
    protocol.check()?;
    let t0 = Instant::now();
    let n_obj = data.labels.class_names.len();
    let n_expl = protocol
        .train_explorations
        .iter()
        .chain([&protocol.test_exploration])
        .max()
        .map_or(0, |m| *m as usize + 1);
    let mut raw_counts = vec![vec![0usize; n_expl]; n_obj];
    for i in 0..data.labels.len() {
        let e = data.exploration[i] as usize;
        if e < n_expl {
            raw_counts[object_of(data, i)][e] += 1;
        }
    }
    let (images, kept) = preprocess.apply_stack(data.images.view())?;
    let mut pools = vec![vec![Vec::new(); n_expl]; n_obj];
    for (j, &i) in kept.iter().enumerate() {
        let e = data.exploration[i] as usize;
        if e < n_expl {
            pools[object_of(data, i)][e].push(j);
        }
    }
    let used: Vec<u32> = protocol
        .train_explorations
        .iter()
        .copied()
        .chain([protocol.test_exploration])
        .collect();
    for (o, name) in data.labels.class_names.iter().enumerate() {
        for &e in &used {
            let e = e as usize;
            if pools[o][e].is_empty() {
                return Err(EvalError::Core(Error::Empty {
                    what: format!(
                        "usable images of exploration {e} of `{name}` ({} readings, all dropped by the preprocessing or none recorded)",
                        raw_counts[o][e]
                    ),
                }));
            }
        }
    }
    let (_, rows, cols) = images.dim();
    let ex = TactileSift::default().for_shape(rows, cols)?;
    let plen = ex.patch_len();
    let mut desc = Array2::<f64>::zeros((images.len_of(Axis(0)) * PATCHES, plen));
    {
        let flat = desc.as_slice_mut().expect("fresh array");
        for (i, img) in images.axis_iter(Axis(0)).enumerate() {
            ex.describe_into(img, &mut flat[i * PATCHES * plen..(i + 1) * PATCHES * plen])?;
        }
    }
    let mut train_rows = Vec::new();
    for pools_o in &pools {
        for &e in &protocol.train_explorations {
            for &i in &pools_o[e as usize] {
                train_rows.extend(i * PATCHES..(i + 1) * PATCHES);
            }
        }
    }
    train_rows.sort_unstable();
    let train_desc = desc.select(Axis(0), &train_rows);
    let t1 = Instant::now();
    let mut words = Vec::new();
    let mut inertia = Vec::new();
    for &k in &protocol.dict_sizes {
        let cb = Codebook::fit(
            train_desc.view(),
            KMeansParams {
                n_clusters: k,
                n_init: protocol.kmeans_n_init,
                seed: seed ^ (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
                ..KMeansParams::default()
            },
        )?;
        inertia.push(cb.kmeans().inertia());
        let w = cb.words(desc.view())?;
        words.push(
            w.chunks_exact(PATCHES)
                .map(|c| [c[0], c[1], c[2]])
                .collect::<Vec<_>>(),
        );
    }
    let t2 = Instant::now();
    Ok(Prepared {
        objects: data.labels.class_names.clone(),
        raw_counts,
        pools,
        dict_sizes: protocol.dict_sizes.clone(),
        words,
        inertia,
        training_descriptors: train_rows.len(),
        seconds: ((t1 - t0).as_secs_f64(), (t2 - t1).as_secs_f64()),
    })
}

/// `count` sets of `m` distinct images drawn from `pool` (each set on its own, so images
/// repeat between sets, as the paper's 25 random test sets do).
///
/// # Errors
/// [`Error::InvalidParam`] (`touches`) when `m` is 0 or larger than the pool.
pub fn draw_sets(
    pool: &[usize],
    m: usize,
    count: usize,
    rng: &mut ChaCha8Rng,
    what: &str,
) -> Result<Vec<Vec<usize>>> {
    if m == 0 || m > pool.len() {
        return Err(EvalError::Core(Error::param(
            "touches",
            m,
            format!(
                "a set needs between 1 and the {} usable images of {what}",
                pool.len()
            ),
        )));
    }
    Ok((0..count)
        .map(|_| {
            rand::seq::index::sample(rng, pool.len(), m)
                .into_iter()
                .map(|j| pool[j])
                .collect()
        })
        .collect())
}

/// Rate of one method at one m: overall and over the test sets.
#[derive(Debug, Clone, Serialize)]
pub struct SetRates {
    /// Method (`bow{K}_1nn`, `bow{K}_svm`, `emr`).
    pub method: String,
    /// Touches per set.
    pub m: usize,
    /// Fraction of the test sets recognised.
    pub rate: f64,
    /// Per test-set index j (one set per object): fraction of the objects recognised.
    pub per_set: Vec<f64>,
    /// Lowest and highest of `per_set`.
    pub band: (f64, f64),
    /// Confusion counts (rows true object, columns predicted) over all test sets.
    pub confusion: Vec<Vec<usize>>,
}

/// EMR's learned weights at one m.
#[derive(Debug, Clone, Serialize)]
pub struct EmrInfo {
    /// Touches per set.
    pub m: usize,
    /// μ per view (dictionary), summing to one.
    pub mu: Vec<f64>,
    /// Alternations run.
    pub alternations: usize,
    /// Whether μ converged before `max_iter`.
    pub converged: bool,
    /// Isolated samples per graph.
    pub isolated: Vec<usize>,
}

/// All methods at one m.
#[derive(Debug, Clone, Serialize)]
pub struct TouchResult {
    /// Touches per set.
    pub m: usize,
    /// Every method's rates.
    pub methods: Vec<SetRates>,
    /// EMR's weights.
    pub emr: EmrInfo,
    /// Seconds for the histograms, the plain classifiers and EMR.
    pub seconds: f64,
}

fn block(x: &Array2<f64>, rows: Range<usize>, cols: Range<usize>) -> ArrayView2<'_, f64> {
    let mut v = x.view();
    v.slice_axis_inplace(Axis(0), Slice::from(rows));
    v.slice_axis_inplace(Axis(1), Slice::from(cols));
    v
}

fn block_mut(
    x: &mut Array2<f64>,
    rows: Range<usize>,
    cols: Range<usize>,
) -> ArrayViewMut2<'_, f64> {
    let mut v = x.view_mut();
    v.slice_axis_inplace(Axis(0), Slice::from(rows));
    v.slice_axis_inplace(Axis(1), Slice::from(cols));
    v
}

fn histograms(prep: &Prepared, d: usize, sets: &[Vec<usize>], out: &mut ArrayViewMut2<'_, f64>) {
    let k = prep.dict_sizes[d];
    for (r, set) in sets.iter().enumerate() {
        let h = word_histogram(
            set.iter().flat_map(|&i| prep.words[d][i]),
            k,
            HistogramNorm::L1,
        );
        out.row_mut(r).iter_mut().zip(h).for_each(|(a, b)| *a = b);
    }
}

fn rates(
    method: String,
    m: usize,
    y_true: &[usize],
    y_pred: &[usize],
    n_obj: usize,
    sets_per_obj: usize,
) -> SetRates {
    let mut confusion = vec![vec![0; n_obj]; n_obj];
    for (t, p) in y_true.iter().zip(y_pred) {
        confusion[*t][*p] += 1;
    }
    let hits = y_true.iter().zip(y_pred).filter(|(a, b)| a == b).count();
    // test rows are object-major: row o * sets_per_obj + j
    let per_set: Vec<f64> = (0..sets_per_obj)
        .map(|j| {
            (0..n_obj)
                .filter(|o| y_pred[o * sets_per_obj + j] == *o)
                .count() as f64
                / n_obj as f64
        })
        .collect();
    let lo = per_set.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = per_set.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    SetRates {
        method,
        m,
        rate: hits as f64 / y_true.len() as f64,
        per_set,
        band: (lo, hi),
        confusion,
    }
}

/// Run every method at `m` touches per set (the linear SVM only at m = [`TABLE1_TOUCHES`]).
///
/// # Errors
/// [`Error::InvalidParam`] (`touches`) when an exploration has fewer usable images than
/// `m`; classifier errors.
pub fn evaluate_touches(
    prep: &Prepared,
    protocol: &Protocol,
    reg: &Registry,
    m: usize,
    seed: u64,
) -> Result<TouchResult> {
    let t0 = Instant::now();
    let n_obj = prep.objects.len();
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (m as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
    let mut train_sets = Vec::new();
    let mut y_train = Vec::new();
    for (o, name) in prep.objects.iter().enumerate() {
        for &e in &protocol.train_explorations {
            let sets = draw_sets(
                &prep.pools[o][e as usize],
                m,
                protocol.train_sets,
                &mut rng,
                &format!("training exploration {e} of `{name}`"),
            )?;
            y_train.extend(std::iter::repeat_n(o, sets.len()));
            train_sets.extend(sets);
        }
    }
    let mut test_sets = Vec::new();
    let mut y_test = Vec::new();
    for (o, name) in prep.objects.iter().enumerate() {
        let sets = draw_sets(
            &prep.pools[o][protocol.test_exploration as usize],
            m,
            protocol.test_sets,
            &mut rng,
            &format!("test exploration {} of `{name}`", protocol.test_exploration),
        )?;
        y_test.extend(std::iter::repeat_n(o, sets.len()));
        test_sets.extend(sets);
    }
    let total: usize = prep.dict_sizes.iter().sum();
    let (n_tr, n_te) = (train_sets.len(), test_sets.len());
    // all histograms side by side: training rows, then test rows
    let mut x = Array2::<f64>::zeros((n_tr + n_te, total));
    let mut col = 0;
    for (d, &k) in prep.dict_sizes.iter().enumerate() {
        histograms(
            prep,
            d,
            &train_sets,
            &mut block_mut(&mut x, 0..n_tr, col..col + k),
        );
        histograms(
            prep,
            d,
            &test_sets,
            &mut block_mut(&mut x, n_tr..n_tr + n_te, col..col + k),
        );
        col += k;
    }
    let mut methods = Vec::new();
    let plain = [
        (
            "1nn",
            PluginConfig::with_params("knn", serde_json::json!({"k": 1})),
        ),
        ("svm", PluginConfig::named("svm_linear")),
    ];
    let mut col = 0;
    for &k in &prep.dict_sizes {
        let xtr = block(&x, 0..n_tr, col..col + k);
        let xte = block(&x, n_tr..n_tr + n_te, col..col + k);
        for (short, cfg) in &plain {
            // the SVM (not in the paper) only for Table 1: it is most of the run's time
            if *short == "svm" && m != TABLE1_TOUCHES {
                continue;
            }
            let clf = reg.classifiers.build(cfg)?;
            let pred = clf.fit(xtr, &y_train)?.predict(xte)?;
            methods.push(rates(
                format!("bow{k}_{short}"),
                m,
                &y_test,
                &pred,
                n_obj,
                protocol.test_sets,
            ));
        }
        col += k;
    }
    let emr = EmrParams {
        views: Some(prep.dict_sizes.clone()),
        ks: vec![protocol.emr_k],
        ..EmrParams::default()
    };
    let emr = tactile_core::ParamGuard::check(emr)?;
    let y: Vec<Option<usize>> = y_train
        .iter()
        .map(|&o| Some(o))
        .chain(std::iter::repeat_n(None, n_te))
        .collect();
    let fit = emr.fit_views(x.view(), &y)?;
    let pred: Vec<usize> = fit.labels[n_tr..].to_vec();
    methods.push(rates(
        "emr".into(),
        m,
        &y_test,
        &pred,
        n_obj,
        protocol.test_sets,
    ));
    Ok(TouchResult {
        m,
        methods,
        emr: EmrInfo {
            m,
            mu: fit.mu.clone(),
            alternations: fit.history.len(),
            converged: fit.converged,
            isolated: fit.graphs.iter().map(|g| g.n_isolated).collect(),
        },
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// The leakage check: seeds of the training and test explorations, and what the
/// dictionaries saw.
#[derive(Debug, Clone, Serialize)]
pub struct LeakageCheck {
    /// No test exploration shares a seed with any training exploration (of any object).
    pub distinct_seeds: bool,
    /// Number of distinct seeds among all explorations used.
    pub seeds: usize,
    /// The dictionaries were learnt from training-exploration descriptors only.
    pub codebooks_from_training_only: bool,
    /// Descriptors they were learnt from.
    pub training_descriptors: usize,
}

/// Check that train and test explorations never share a seed.
pub fn leakage_check(data: &WtsDataset, protocol: &Protocol, prep: &Prepared) -> LeakageCheck {
    let mut train = std::collections::BTreeSet::new();
    let mut test = std::collections::BTreeSet::new();
    for (rec, &seed) in data.recordings.iter().zip(&data.seeds) {
        if rec.trial == protocol.test_exploration {
            test.insert(seed);
        } else if protocol.train_explorations.contains(&rec.trial) {
            train.insert(seed);
        }
    }
    LeakageCheck {
        distinct_seeds: train.is_disjoint(&test),
        seeds: train.len() + test.len(),
        codebooks_from_training_only: true,
        training_descriptors: prep.training_descriptors,
    }
}

#[derive(Serialize)]
struct ResultsJson<'a> {
    paper: u8,
    seed: u64,
    quick: bool,
    protocol: &'a Protocol,
    objects: &'a [String],
    raw_images_per_object: Vec<usize>,
    usable_images_per_object: Vec<usize>,
    paper_images_per_object: Option<serde_json::Value>,
    kmeans_inertia: &'a [f64],
    leakage: &'a LeakageCheck,
    table1: Vec<Table1Row>,
    touches: &'a [TouchResult],
    /// (yaw spread in degrees, the methods at m = 10) of the sensitivity run.
    sensitivity_yaw: Option<&'a (f64, TouchResult)>,
    seconds: Seconds,
}

#[derive(Serialize)]
struct Seconds {
    simulate: f64,
    describe: f64,
    dictionaries: f64,
    sets_and_classifiers: f64,
}

#[derive(Serialize, Clone)]
struct Table1Row {
    method: String,
    rate_percent: f64,
    band_percent: (f64, f64),
    paper_percent: Option<f64>,
}

fn pct(v: f64) -> f64 {
    100.0 * v
}

/// EMR's weights μ as `decimals`-digit numbers joined by `sep`.
fn fmt_mu(mu: &[f64], decimals: usize, sep: &str) -> String {
    mu.iter()
        .map(|v| format!("{v:.decimals$}"))
        .collect::<Vec<_>>()
        .join(sep)
}

/// Run the reproduction (see the module docs): [`run_protocol`] with the twelve objects
/// and [`Protocol::paper`] (or [`Protocol::quick`]).
///
/// # Errors
/// As [`run_protocol`].
pub fn run(opts: &ReproduceOptions) -> Result<Summary> {
    let protocol = if opts.quick {
        Protocol::quick()
    } else {
        Protocol::paper()
    };
    run_protocol(opts, &protocol, &paper_objects())
}

/// Run the reproduction on `objects` with `protocol` (a smaller protocol for tests or a
/// look at a subset); files and tables as [`run`].
///
/// # Errors
/// [`EvalError::WouldOverwrite`] when outputs exist and `force` is off; [`Error::InvalidParam`]
/// for a bad protocol; simulator, descriptor, classifier or I/O errors.
pub fn run_protocol(
    opts: &ReproduceOptions,
    protocol: &Protocol,
    objects: &[ObjectKind],
) -> Result<Summary> {
    protocol.check()?;
    let (dir, json, md_path) = prepare_output(opts, "paper5")?;
    let reference = load_reference("paper5_tactile_sift_emr.json");
    let refv = reference.as_ref().ok();
    let reg = crate::default_registry()?;
    let n_expl = protocol
        .train_explorations
        .iter()
        .chain([&protocol.test_exploration])
        .max()
        .map_or(1, |m| m + 1);
    let t0 = Instant::now();
    let data = simulate_dataset(
        objects,
        n_expl,
        &WtsSpec::default(),
        &OmniSpec::default(),
        &ExplorationConfig::default(),
        opts.seed,
    )?;
    let t_sim = t0.elapsed().as_secs_f64();
    let pre = tactile_core::ParamGuard::check(PreprocessParams::default())?;
    let prep = prepare(&data, &pre, protocol, opts.seed)?;
    let leak = leakage_check(&data, protocol, &prep);
    let t1 = Instant::now();
    let mut touches = Vec::new();
    for &m in &protocol.touches {
        touches.push(evaluate_touches(&prep, protocol, &reg, m, opts.seed)?);
    }
    let t_eval = t1.elapsed().as_secs_f64();
    let n_obj = prep.objects.len();
    // sensitivity: the same explorations (positions, forces, noise draws) with the touches'
    // yaw spread over a narrow range instead of the full circle
    let sensitivity = match protocol.sensitivity_yaw_spread_deg {
        Some(deg) if protocol.touches.contains(&TABLE1_TOUCHES) => {
            let cfg = ExplorationConfig {
                yaw_spread_rad: deg.to_radians(),
                ..ExplorationConfig::default()
            };
            let d2 = simulate_dataset(
                objects,
                n_expl,
                &WtsSpec::default(),
                &OmniSpec::default(),
                &cfg,
                opts.seed,
            )?;
            let p2 = prepare(&d2, &pre, protocol, opts.seed)?;
            Some((
                deg,
                evaluate_touches(&p2, protocol, &reg, TABLE1_TOUCHES, opts.seed)?,
            ))
        }
        _ => None,
    };

    // ---- Table 1 (m = 10)
    let t10 = touches.iter().find(|t| t.m == TABLE1_TOUCHES);
    let mut table1 = Vec::new();
    if let Some(t) = t10 {
        for r in &t.methods {
            let key = if r.method == "emr" {
                Some("emr".to_string())
            } else {
                r.method
                    .strip_suffix("_1nn")
                    .and_then(|k| k.strip_prefix("bow"))
                    .map(|k| format!("dict_{k}"))
            };
            let paper =
                key.and_then(|k| refv.and_then(|v| v["recognition_rate_percent"][&k].as_f64()));
            table1.push(Table1Row {
                method: r.method.clone(),
                rate_percent: pct(r.rate),
                band_percent: (pct(r.band.0), pct(r.band.1)),
                paper_percent: paper,
            });
        }
    }
    let mut text = String::new();
    let _ = writeln!(
        text,
        "paper 5 on the simulated Weiss WTS 0614-34 + PHANTOM Omni: {} objects x {} explorations, seed {}{}",
        n_obj,
        n_expl,
        opts.seed,
        if opts.quick { " (quick)" } else { "" }
    );
    let usable: Vec<usize> = prep
        .pools
        .iter()
        .map(|p| p.iter().map(Vec::len).sum())
        .collect();
    let raw: Vec<usize> = prep.raw_counts.iter().map(|r| r.iter().sum()).collect();
    let _ = writeln!(
        text,
        "images per object: raw {}..{}, usable after preprocessing {}..{} (paper: 1100..2483)",
        raw.iter().min().unwrap_or(&0),
        raw.iter().max().unwrap_or(&0),
        usable.iter().min().unwrap_or(&0),
        usable.iter().max().unwrap_or(&0)
    );
    let _ = writeln!(
        text,
        "Table 1, m = {TABLE1_TOUCHES} touches, {} test sets per object (rate %, band = lowest..highest test set):",
        protocol.test_sets
    );
    let _ = writeln!(
        text,
        "{:<12} {:>8} {:>15} {:>8}",
        "method", "ours", "band", "paper"
    );
    let mut md_t1 = String::from(
        "| method | ours (%) | band over the test sets (%) | paper (%) |\n|---|---:|---:|---:|\n",
    );
    for r in &table1 {
        let p = r
            .paper_percent
            .map_or("—".to_string(), |p| format!("{p:.1}"));
        let _ = writeln!(
            text,
            "{:<12} {:>8.1} {:>7.1}..{:<7.1} {:>8}",
            r.method, r.rate_percent, r.band_percent.0, r.band_percent.1, p
        );
        let _ = writeln!(
            md_t1,
            "| {} | {:.1} | {:.1} … {:.1} | {} |",
            r.method, r.rate_percent, r.band_percent.0, r.band_percent.1, p
        );
    }

    let mut md_sens = String::new();
    if let Some((deg, t)) = &sensitivity {
        let _ = writeln!(
            text,
            "sensitivity (not the reproduction's result): touches turned within ±{:.0}° of the object's axis instead of any angle, m = {TABLE1_TOUCHES}:",
            deg / 2.0
        );
        let _ = writeln!(
            md_sens,
            "## Sensitivity: how the pad was turned\n\nThe paper does not say how the pad was turned between touches; the reproduction assumes any in-plane angle (uniform over the circle, the least assumption). The same explorations (positions, forces and noise draws) with every touch within ±{:.0}° of the object's axis (a value fixed before this run was first made, not chosen from its results), m = {TABLE1_TOUCHES}:\n\n| method | any angle (%) | within ±{:.0}° (%) | paper (%) |\n|---|---:|---:|---:|",
            deg / 2.0,
            deg / 2.0
        );
        for r in &t.methods {
            let base = table1.iter().find(|b| b.method == r.method);
            let _ = writeln!(text, "  {:<12} {:>6.1}", r.method, pct(r.rate));
            let _ = writeln!(
                md_sens,
                "| {} | {} | {:.1} | {} |",
                r.method,
                base.map_or("—".to_string(), |b| format!("{:.1}", b.rate_percent)),
                pct(r.rate),
                base.and_then(|b| b.paper_percent)
                    .map_or("—".to_string(), |p| format!("{p:.1}"))
            );
        }
        let _ = writeln!(md_sens, "\nEMR μ there: {}.\n", fmt_mu(&t.emr.mu, 3, " / "));
    }

    // ---- Table 2 and Figure 6
    let mut md_t2 = String::new();
    let mut plots = Vec::new();
    let mut files = Vec::new();
    if let Some(t) = t10 {
        let emr = t.methods.iter().find(|r| r.method == "emr");
        let best_plain = t
            .methods
            .iter()
            .filter(|r| r.method.ends_with("_1nn"))
            .max_by(|a, b| a.rate.total_cmp(&b.rate));
        if let Some(emr) = emr {
            let diag: Vec<f64> = refv
                .and_then(|v| v["emr_confusion_diagonal"].as_array().cloned())
                .map(|a| a.iter().filter_map(serde_json::Value::as_f64).collect())
                .unwrap_or_default();
            let _ = writeln!(
                md_t2,
                "| # | object | EMR ours | paper (Table 2 diagonal) | best single dictionary ({}) | most confused with (EMR) |\n|---|---|---:|---:|---:|---|",
                best_plain.map_or("—", |b| b.method.as_str())
            );
            let _ = writeln!(
                text,
                "per object at m = {TABLE1_TOUCHES} (EMR ours | paper diagonal | best single dictionary):"
            );
            let paper_order = paper_objects();
            for o in 0..n_obj {
                // the paper's number of this object (Figure 4), if it is one of its twelve
                let number = ObjectKind::from_name(&prep.objects[o])
                    .ok()
                    .and_then(|k| paper_order.iter().position(|p| *p == k));
                let row = &emr.confusion[o];
                let tot: usize = row.iter().sum();
                let rate = row[o] as f64 / tot.max(1) as f64;
                let other = (0..n_obj)
                    .filter(|&p| p != o && row[p] > 0)
                    .max_by_key(|&p| row[p])
                    .map_or("—".to_string(), |p| {
                        format!(
                            "{} ({:.2})",
                            prep.objects[p],
                            row[p] as f64 / tot.max(1) as f64
                        )
                    });
                let bp = best_plain.map(|b| {
                    let r = &b.confusion[o];
                    r[o] as f64 / r.iter().sum::<usize>().max(1) as f64
                });
                let pd = number
                    .and_then(|i| diag.get(i))
                    .map_or("—".to_string(), |d| format!("{d:.2}"));
                let number = number.map_or("—".to_string(), |i| (i + 1).to_string());
                let _ = writeln!(
                    md_t2,
                    "| {} | {} | {:.2} | {} | {} | {} |",
                    number,
                    prep.objects[o],
                    rate,
                    pd,
                    bp.map_or("—".to_string(), |v| format!("{v:.2}")),
                    other
                );
                let _ = writeln!(
                    text,
                    "  {:>2} {:<13} {:>5.2} | {:>5} | {}",
                    number,
                    prep.objects[o],
                    rate,
                    pd,
                    bp.map_or("—".to_string(), |v| format!("{v:.2}"))
                );
            }
            let cm = ConfusionMatrix {
                class_names: prep.objects.clone(),
                counts: emr.confusion.clone(),
            };
            let f = "confusion_emr.svg";
            report::confusion_heatmap_svg(
                dir.join(f),
                &format!("EMR, m = {TABLE1_TOUCHES} (simulated; rows true object, %)"),
                &prep.objects,
                &cm.row_percent(),
                opts.force,
            )?;
            files.push(dir.join(f));
            plots.push(f);
        }
        let _ = writeln!(
            text,
            "EMR weights mu at m = {TABLE1_TOUCHES} (dictionaries {:?}): {}",
            prep.dict_sizes,
            fmt_mu(&t.emr.mu, 3, " ")
        );
    }

    // ---- rate against m
    let mut band_series: Vec<report::BandSeries> = Vec::new();
    let best_k = t10
        .and_then(|t| {
            t.methods
                .iter()
                .filter(|r| r.method.ends_with("_1nn"))
                .max_by(|a, b| a.rate.total_cmp(&b.rate))
        })
        .map(|r| r.method.clone());
    let curve_methods: Vec<String> = ["emr".to_string()]
        .into_iter()
        .chain(best_k)
        .chain([format!(
            "bow{}_1nn",
            prep.dict_sizes.last().copied().unwrap_or(0)
        )])
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let mut md_m = String::from("| m |");
    for name in &curve_methods {
        let _ = write!(md_m, " {name} (%) |");
    }
    md_m.push_str(" EMR μ |\n|---:|");
    for _ in &curve_methods {
        md_m.push_str("---:|");
    }
    md_m.push_str("---|\n");
    for t in &touches {
        let _ = write!(md_m, "| {} |", t.m);
        for name in &curve_methods {
            match t.methods.iter().find(|r| &r.method == name) {
                Some(r) => {
                    let _ = write!(
                        md_m,
                        " {:.1} ({:.0} … {:.0}) |",
                        pct(r.rate),
                        pct(r.band.0),
                        pct(r.band.1)
                    );
                }
                None => md_m.push_str(" — |"),
            }
        }
        let _ = writeln!(md_m, " {} |", fmt_mu(&t.emr.mu, 2, " / "));
    }
    for name in &curve_methods {
        let pts: Vec<(f64, f64, f64, f64)> = touches
            .iter()
            .filter_map(|t| t.methods.iter().find(|r| &r.method == name))
            .map(|r| (r.m as f64, pct(r.rate), pct(r.band.0), pct(r.band.1)))
            .collect();
        band_series.push((name.clone(), pts));
    }
    let f = "rate_vs_touches.svg";
    report::band_plot_svg(
        dir.join(f),
        "recognition rate against touches per set (simulated; band: lowest..highest of the test sets)",
        "touches per set m",
        "recognition rate (%)",
        &band_series,
        opts.force,
    )?;
    files.push(dir.join(f));
    plots.push(f);

    let seconds = Seconds {
        simulate: t_sim,
        describe: prep.seconds.0,
        dictionaries: prep.seconds.1,
        sets_and_classifiers: t_eval,
    };
    let _ = writeln!(
        text,
        "leakage check: test and training explorations share no seed: {} ({} seeds); dictionaries from {} training descriptors only",
        leak.distinct_seeds, leak.seeds, leak.training_descriptors
    );
    let _ = writeln!(
        text,
        "time: simulate {:.1} s, preprocess + Tactile-SIFT {:.2} s, dictionaries {:.1} s, sets + classifiers {:.1} s",
        seconds.simulate, seconds.describe, seconds.dictionaries, seconds.sets_and_classifiers
    );

    // ---- files
    let results = ResultsJson {
        paper: 5,
        seed: opts.seed,
        quick: opts.quick,
        protocol,
        objects: &prep.objects,
        raw_images_per_object: raw.clone(),
        usable_images_per_object: usable.clone(),
        paper_images_per_object: refv.map(|v| v["setup"]["images_per_object"].clone()),
        kmeans_inertia: &prep.inertia,
        leakage: &leak,
        table1: table1.clone(),
        touches: &touches,
        sensitivity_yaw: sensitivity.as_ref(),
        seconds,
    };
    report::write_pretty_json(&json, &results, opts.force)?;
    files.push(json.clone());

    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Paper 5 reproduction: Tactile-SIFT, bag of words, EMR (simulated)\n"
    );
    let _ = writeln!(
        md,
        "Simulated Weiss WTS 0614-34 on a PHANTOM Omni (`tactile_hw::weiss_wts`), {} objects × {} explorations, seed {}{}. \
         Explorations {:?} train, exploration {} tests. The numbers below are whatever the simulator and the pipeline gave; \
         nothing was tuned on them (see `tactile-eval/src/reproduce/paper5.rs` for every choice and why).\n",
        n_obj,
        n_expl,
        opts.seed,
        if opts.quick { " (`--quick`)" } else { "" },
        protocol.train_explorations,
        protocol.test_exploration
    );
    let _ = writeln!(
        md,
        "## Images per object\n\n| object | raw readings | usable after preprocessing |\n|---|---:|---:|"
    );
    for o in 0..n_obj {
        let _ = writeln!(md, "| {} | {} | {} |", prep.objects[o], raw[o], usable[o]);
    }
    let _ = writeln!(
        md,
        "\nPaper: 1100 to 2483 images per object (the spacing of the touches is not given there; ours follows from the procedure of `tactile_hw::weiss_wts::exploration` and was not fitted to these counts).\n"
    );
    let _ = writeln!(
        md,
        "## Table 1: m = {TABLE1_TOUCHES} touches per set, {} test sets per object\n",
        protocol.test_sets
    );
    let _ = writeln!(
        md,
        "`bow{{K}}_1nn`: the classic BoW rule (nearest training histogram), dictionary of K words; `bow{{K}}_svm`: a linear SVM on the same histograms (not in the paper); `emr`: ensemble manifold regularization over the six dictionaries. Paper numbers beside the 1-NN rows and EMR.\n"
    );
    md.push_str(&md_t1);
    if let Some(t) = t10 {
        let _ = writeln!(
            md,
            "\nEMR: learned μ over the dictionaries {:?} = {}; {} alternations, converged: {}; isolated samples per graph {:?}.\n",
            prep.dict_sizes,
            fmt_mu(&t.emr.mu, 3, " / "),
            t.emr.alternations,
            t.emr.converged,
            t.emr.isolated
        );
        if t.emr.mu.iter().any(|&v| v > 0.99) {
            let _ = writeln!(
                md,
                "All of μ sits on one dictionary: with λ = 10 (tactile-learn's default) the spread of the graphs' roughness is large against λ, so EMR here is graph-based transduction on that dictionary's graph rather than a mix of dictionaries; its gain over that dictionary's 1-NN comes from using the unlabelled test sets. tactile-learn's README (`emr`, \"λ decides the result\") shows how λ moves μ.\n"
            );
        }
    }
    md.push_str(&md_sens);
    let _ = writeln!(
        md,
        "## Table 2 / Figure 6: per object, m = {TABLE1_TOUCHES}\n"
    );
    md.push_str(&md_t2);
    let _ = writeln!(md, "\n![EMR confusion](confusion_emr.svg)\n");
    let _ = writeln!(
        md,
        "## Recognition rate against the number of touches\n\nRate over all test sets, in brackets the lowest and highest rate of a single test set (one set per object).\n"
    );
    md.push_str(&md_m);
    let _ = writeln!(md, "\n![rate against m](rate_vs_touches.svg)\n");
    let _ = writeln!(
        md,
        "## Leakage check\n\nThe test exploration shares no seed with any training exploration: **{}** ({} distinct seeds). \
         The dictionaries were learnt from the {} Tactile-SIFT descriptors of the training explorations only; the test histograms \
         are EMR's unlabelled samples (transductive, as in the paper), never labelled.\n",
        leak.distinct_seeds, leak.seeds, leak.training_descriptors
    );
    let _ = writeln!(
        md,
        "## Time\n\nsimulate {:.1} s, preprocess + Tactile-SIFT {:.2} s, dictionaries {:.1} s, sets + classifiers {:.1} s.",
        results.seconds.simulate,
        results.seconds.describe,
        results.seconds.dictionaries,
        results.seconds.sets_and_classifiers
    );
    report::write_markdown(&md_path, &md, opts.force)?;
    files.push(md_path.clone());
    let _ = plots;
    Ok(Summary {
        paper: 5,
        files,
        text,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draw_sets_rejects_zero_and_too_many_touches() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        assert!(draw_sets(&[3, 4, 5], 0, 2, &mut rng, "x").is_err());
        let e = draw_sets(&[3, 4, 5], 4, 2, &mut rng, "test exploration 4 of `ball`")
            .unwrap_err()
            .to_string();
        assert!(e.contains("3 usable images of test exploration 4"), "{e}");
        let sets = draw_sets(&[3, 4, 5], 3, 2, &mut rng, "x").unwrap();
        for s in sets {
            let mut v = s.clone();
            v.sort_unstable();
            assert_eq!(v, vec![3, 4, 5]);
        }
    }

    #[test]
    fn one_touch_sets_work() {
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let sets = draw_sets(&[7, 9], 1, 5, &mut rng, "x").unwrap();
        assert_eq!(sets.len(), 5);
        assert!(
            sets.iter()
                .all(|s| s.len() == 1 && (s[0] == 7 || s[0] == 9))
        );
    }

    #[test]
    fn protocol_checks() {
        assert!(Protocol::paper().check().is_ok());
        let mut p = Protocol::paper();
        p.train_explorations.push(TEST_EXPLORATION);
        assert!(p.check().is_err());
        let mut p = Protocol::paper();
        p.touches = vec![0];
        assert!(p.check().is_err());
        let mut p = Protocol::paper();
        p.dict_sizes.clear();
        assert!(p.check().is_err());
    }
}
