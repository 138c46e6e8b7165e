//! Paper 2's bag of keypoints (`tactile_features::bag_of_keypoints`): edge cases first,
//! then the recording contract, serde, conformance and the invariants (proptest).

use std::sync::OnceLock;

use ndarray::Array2;
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use tactile_core::{
    Action, Descriptor, Error, FittedDescriptor, Frame, JointSpec, JointUnit, PadReading, PadSpec,
    ParamGuard, Recording, SensorSpec, TaxelLayout, Unit,
};
use tactile_features::bag_of_keypoints::{
    BagOfKeypoints, BagOfKeypointsParams, EmptyContact, FittedBagOfKeypoints, JointScaling,
    Modality, Palpation,
};
use tactile_features::contact::{ContactNormParams, PressureNorm};
use tactile_learn::pca::{Components, PcaParams};
use tactile_learn::som::{Activation, SomParams};

const SHAPES: [(usize, usize); 2] = [(6, 4), (5, 7)];

/// A Gaussian blob of `radius` taxels at `(cx, cy)` (col, row), 12-bit counts.
fn blob(rows: usize, cols: usize, cx: f64, cy: f64, radius: f64, peak: f64) -> Array2<f64> {
    Array2::from_shape_fn((rows, cols), |(r, c)| {
        let (dx, dy) = (c as f64 - cx, r as f64 - cy);
        (peak * (-(dx * dx + dy * dy) / (radius * radius)).exp())
            .round()
            .clamp(0.0, 4095.0)
    })
}

/// A random palpation of the 2-pad, 3-joint test hand.
fn palpation(rng: &mut ChaCha8Rng) -> Palpation {
    let pads = SHAPES
        .iter()
        .map(|&(r, c)| {
            blob(
                r,
                c,
                rng.random_range(0.0..c as f64),
                rng.random_range(0.0..r as f64),
                rng.random_range(0.8..2.5),
                rng.random_range(500.0..3000.0),
            )
        })
        .collect();
    let joints = vec![
        rng.random_range(0.0..90.0),
        rng.random_range(-5.0..5.0),
        rng.random_range(10.0..40.0),
    ];
    Palpation::new(pads, joints)
}

fn palpations(n: usize, seed: u64) -> Vec<Palpation> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n).map(|_| palpation(&mut rng)).collect()
}

/// Small, fast settings: 3 × 3 SOMs, 3 PCA components.
fn small(modality: Modality) -> BagOfKeypointsParams {
    BagOfKeypointsParams {
        modality,
        som: SomParams {
            rows: 3,
            cols: 3,
            iterations: 600,
            ..SomParams::default()
        },
        pca: PcaParams {
            components: Components::Fixed(3),
        },
        seed: 7,
        ..BagOfKeypointsParams::default()
    }
}

fn fit(params: BagOfKeypointsParams, train: &[Palpation]) -> FittedBagOfKeypoints {
    params.check().unwrap().fit_palpations(train).unwrap()
}

fn fused() -> &'static (FittedBagOfKeypoints, Vec<Palpation>) {
    static F: OnceLock<(FittedBagOfKeypoints, Vec<Palpation>)> = OnceLock::new();
    F.get_or_init(|| {
        let train = palpations(40, 1);
        (fit(small(Modality::Fused), &train), palpations(12, 2))
    })
}

fn assert_blocks_sum_to_one(d: &[f64], k: usize) {
    for (b, block) in d.chunks(k).enumerate() {
        let s: f64 = block.iter().sum();
        assert!((s - 1.0).abs() < 1e-12, "block {b} sums to {s}");
        assert!(block.iter().all(|v| *v >= 0.0 && v.is_finite()));
    }
}

// ---------------------------------------------------------------- edge cases

#[test]
fn empty_training_and_empty_set_are_typed_errors() {
    let bok = small(Modality::Fused).check().unwrap();
    assert!(matches!(bok.fit_palpations(&[]), Err(Error::Empty { .. })));
    assert!(matches!(
        Descriptor::fit(&bok, &[]),
        Err(Error::Empty { .. })
    ));
    assert!(matches!(
        Descriptor::fit(&bok, &[vec![], vec![]]),
        Err(Error::Empty { .. })
    ));
    let (f, _) = fused();
    let e = f.describe(&vec![]).unwrap_err();
    assert!(matches!(e, Error::Empty { .. }), "{e}");
    assert!(matches!(
        f.describe_from_activations(&[]),
        Err(Error::Empty { .. })
    ));
}

#[test]
fn one_training_palpation() {
    let one = palpations(1, 3);
    // a 1 × 1 map on the joints works …
    let kin = fit(
        BagOfKeypointsParams {
            som: SomParams {
                rows: 1,
                cols: 1,
                iterations: 5,
                ..SomParams::default()
            },
            ..small(Modality::Kinesthetic)
        },
        &one,
    );
    assert_eq!(kin.describe(&one).unwrap(), vec![1.0]);
    // … the PCA of one imprint per pad cannot, and says which pad
    let e = BagOfKeypointsParams {
        som: SomParams {
            rows: 1,
            cols: 1,
            iterations: 5,
            ..SomParams::default()
        },
        ..small(Modality::Tactile)
    }
    .check()
    .unwrap()
    .fit_palpations(&one)
    .unwrap_err();
    assert!(matches!(e, Error::ShapeMismatch { .. }), "{e}");
    assert!(e.to_string().contains("pad 0"), "{e}");
}

#[test]
fn som_larger_than_the_data_is_a_typed_error() {
    let e = BagOfKeypointsParams::default() // 10 x 10
        .check()
        .unwrap()
        .fit_palpations(&palpations(99, 4))
        .unwrap_err();
    assert!(matches!(e, Error::InvalidParam { .. }), "{e}");
    assert!(e.to_string().contains("larger than the data"), "{e}");
}

#[test]
fn one_pad_and_the_lengths_of_each_modality() {
    let train: Vec<Palpation> = palpations(30, 5)
        .into_iter()
        .map(|mut p| {
            p.pads.truncate(1);
            p
        })
        .collect();
    let t = fit(small(Modality::Tactile), &train);
    assert_eq!((t.len(), t.n_blocks(), t.n_pads()), (9, 1, 1));
    assert!(t.kinesthetic_som().is_none());
    assert_eq!(t.tactile_soms().len(), 1);
    let k = fit(small(Modality::Kinesthetic), &train);
    assert_eq!((k.len(), k.n_blocks(), k.n_joints()), (9, 1, 3));
    assert!(k.tactile_soms().is_empty());
    let f = fit(small(Modality::Fused), &palpations(30, 5));
    assert_eq!(f.len(), 3 * 9);
    assert_eq!(f.block_names(), ["kin", "tact_pad0", "tact_pad1"]);
    let names = f.feature_names();
    assert_eq!(names.len(), 27);
    assert_eq!(names[8], "kin_n8");
    assert_eq!(names[9], "tact_pad0_n0");
    assert_eq!(names[26], "tact_pad1_n8");
    // the tactile modality ignores the joints, the kinesthetic one the pads
    let mut p = train[0].clone();
    p.joints.clear();
    assert!(t.activation(&p).is_ok());
    let mut p = train[0].clone();
    p.pads.clear();
    assert!(k.activation(&p).is_ok());
}

#[test]
fn a_modality_without_its_inputs_is_a_typed_error() {
    let no_pads: Vec<Palpation> = palpations(20, 6)
        .into_iter()
        .map(|p| Palpation::new(vec![], p.joints))
        .collect();
    let e = small(Modality::Fused)
        .check()
        .unwrap()
        .fit_palpations(&no_pads)
        .unwrap_err();
    assert!(
        matches!(e, Error::Empty { .. }) && e.to_string().contains("pad"),
        "{e}"
    );
    let no_joints: Vec<Palpation> = palpations(20, 6)
        .into_iter()
        .map(|p| Palpation::new(p.pads, vec![]))
        .collect();
    let e = small(Modality::Kinesthetic)
        .check()
        .unwrap()
        .fit_palpations(&no_joints)
        .unwrap_err();
    assert!(
        matches!(e, Error::Empty { .. }) && e.to_string().contains("joint"),
        "{e}"
    );
}

#[test]
fn constant_joints_are_centred_not_divided_by_zero() {
    let mut train = palpations(30, 8);
    for p in &mut train {
        p.joints[1] = 0.1; // constant, not exactly representable: the mean rounds
        p.joints[2] = 0.0;
    }
    let f = fit(small(Modality::Kinesthetic), &train);
    let km = f.kinesthetic_model().unwrap();
    assert_eq!(&km.scale()[1..], &[1.0, 1.0]);
    assert!(km.scale()[0] > 1.0); // joint 0 spreads over 0..90
    let mut p = train[0].clone();
    p.joints[1] = 0.3;
    p.joints[2] = 2.0;
    let a = f.activation(&p).unwrap();
    assert!(a.iter().all(|v| v.is_finite() && (0.0..=1.0).contains(v)));
    // every joint constant: one point, the map collapses onto it; still finite
    let mut all = train.clone();
    for p in &mut all {
        p.joints = vec![5.0, 0.1, -3.0];
    }
    let f = fit(small(Modality::Kinesthetic), &all);
    assert_eq!(f.kinesthetic_model().unwrap().scale(), &[1.0, 1.0, 1.0]);
    let d = f.describe(&all[..4].to_vec()).unwrap();
    assert_blocks_sum_to_one(&d, 9);
    // without scaling the values go in as they are
    let f = fit(
        BagOfKeypointsParams {
            joint_scaling: JointScaling::None,
            ..small(Modality::Kinesthetic)
        },
        &train,
    );
    let km = f.kinesthetic_model().unwrap();
    assert_eq!((km.offset(), km.scale()), (&[0.0; 3][..], &[1.0; 3][..]));
}

#[test]
fn nan_is_a_typed_error_naming_the_pad_or_joint() {
    let bok = small(Modality::Fused).check().unwrap();
    let mut train = palpations(20, 9);
    train[5].pads[1][[2, 3]] = f64::NAN;
    let e = bok.fit_palpations(&train).unwrap_err();
    assert!(matches!(e, Error::NonFinite { row: 2, col: 3, .. }), "{e}");
    assert!(
        e.to_string().contains("pad 1 of training palpation 5"),
        "{e}"
    );
    let mut train = palpations(20, 9);
    train[7].joints[2] = f64::INFINITY;
    let e = bok.fit_palpations(&train).unwrap_err();
    assert!(matches!(e, Error::NonFinite { col: 2, .. }), "{e}");
    assert!(e.to_string().contains("joint 2"), "{e}");

    let (f, test) = fused();
    let mut p = test[0].clone();
    p.joints[0] = f64::NAN;
    assert!(matches!(f.activation(&p), Err(Error::NonFinite { .. })));
    let e = f.describe(&vec![test[1].clone(), p]).unwrap_err();
    assert!(e.to_string().contains("palpation 1 of the set"), "{e}");
    let mut p = test[0].clone();
    p.pads[0][[0, 0]] = f64::NEG_INFINITY;
    assert!(matches!(f.activation(&p), Err(Error::NonFinite { .. })));
}

#[test]
fn mismatched_pad_shapes_and_counts_are_typed_errors() {
    let bok = small(Modality::Fused).check().unwrap();
    let mut train = palpations(20, 10);
    train[3].pads[1] = Array2::zeros((7, 5));
    let e = bok.fit_palpations(&train).unwrap_err();
    assert!(matches!(e, Error::ShapeMismatch { .. }), "{e}");
    assert!(
        e.to_string().contains("pad 1 of training palpation 3"),
        "{e}"
    );
    let mut train = palpations(20, 10);
    train[4].pads.pop();
    assert!(matches!(
        bok.fit_palpations(&train),
        Err(Error::ShapeMismatch { .. })
    ));
    let mut train = palpations(20, 10);
    train[4].joints.push(1.0);
    assert!(matches!(
        bok.fit_palpations(&train),
        Err(Error::ShapeMismatch { .. })
    ));

    let (f, test) = fused();
    let mut p = test[0].clone();
    p.pads[0] = Array2::zeros((4, 6)); // transposed
    assert!(matches!(f.activation(&p), Err(Error::ShapeMismatch { .. })));
    let mut p = test[0].clone();
    p.pads.push(Array2::zeros((6, 4)));
    assert!(matches!(f.activation(&p), Err(Error::ShapeMismatch { .. })));
    let mut p = test[0].clone();
    p.joints.pop();
    assert!(matches!(
        f.describe(&vec![p]),
        Err(Error::ShapeMismatch { .. })
    ));
    let a = f.activation(&test[0]).unwrap();
    assert!(matches!(
        f.describe_from_activations(&[&a[1..]]),
        Err(Error::ShapeMismatch { .. })
    ));
    let mut neg = a.clone();
    neg[3] = -0.5;
    assert!(matches!(
        f.describe_from_activations(&[&a, &neg]),
        Err(Error::InvalidParam { .. })
    ));
    let zero = vec![0.0; a.len()];
    assert!(matches!(
        f.describe_from_activations(&[&zero]),
        Err(Error::InvalidParam { .. })
    ));
    let mut nan = a.clone();
    nan[0] = f64::NAN;
    assert!(matches!(
        f.describe_from_activations(&[&nan]),
        Err(Error::NonFinite { .. })
    ));
}

#[test]
fn k1_equals_the_activation_normalised_per_block() {
    let (f, test) = fused();
    let k = f.block_len();
    for p in test.iter().take(4) {
        let a = f.activation(p).unwrap();
        assert_eq!(a.len(), f.len());
        // the winner of every block has activation 1 (D_min / D_i)
        for block in a.chunks(k) {
            assert!(block.contains(&1.0));
        }
        let d = f.describe(&vec![p.clone()]).unwrap();
        for (db, ab) in d.chunks(k).zip(a.chunks(k)) {
            let s: f64 = ab.iter().sum();
            for (x, y) in db.iter().zip(ab) {
                assert!((x - y / s).abs() < 1e-15);
            }
        }
    }
}

#[test]
fn cached_activations_give_the_same_descriptor() {
    let (f, test) = fused();
    let acts = f.activations(test).unwrap();
    assert_eq!(acts.dim(), (test.len(), f.len()));
    for (i, p) in test.iter().enumerate() {
        assert_eq!(acts.row(i).to_vec(), f.activation(p).unwrap());
    }
    let rows: Vec<&[f64]> = (0..4).map(|i| acts.row(i).to_slice().unwrap()).collect();
    let a = f.describe_from_activations(&rows).unwrap();
    let b = f.describe(&test[..4].to_vec()).unwrap();
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-15);
    }
}

#[test]
fn same_seed_same_numbers_other_seed_other_maps() {
    let train = palpations(30, 11);
    let test = palpations(4, 12);
    let a = fit(small(Modality::Fused), &train);
    let b = fit(small(Modality::Fused), &train);
    assert_eq!(a, b);
    assert_eq!(a.describe(&test).unwrap(), b.describe(&test).unwrap());
    let c = fit(
        BagOfKeypointsParams {
            seed: 8,
            ..small(Modality::Fused)
        },
        &train,
    );
    assert_ne!(a.kinesthetic_som(), c.kinesthetic_som());
    assert_ne!(a.tactile_soms(), c.tactile_soms());
    // the SOMs of the two pads use different streams
    let t = a.tactile_soms();
    assert_ne!(t[0].weights(), t[1].weights());
}

#[test]
fn fused_is_kinesthetic_then_tactile() {
    let train = palpations(30, 13);
    let test = palpations(8, 14);
    let f = fit(small(Modality::Fused), &train);
    let k = fit(small(Modality::Kinesthetic), &train);
    let t = fit(small(Modality::Tactile), &train);
    for set in test.chunks(4) {
        let set = set.to_vec();
        let mut cat = k.describe(&set).unwrap();
        cat.extend(t.describe(&set).unwrap());
        assert_eq!(f.describe(&set).unwrap(), cat);
    }
    let mut cat = k.activation(&test[0]).unwrap();
    cat.extend(t.activation(&test[0]).unwrap());
    assert_eq!(f.activation(&test[0]).unwrap(), cat);
}

#[test]
fn zero_imprints_are_valid_without_contact_normalization() {
    let mut train = palpations(30, 15);
    for p in train.iter_mut().step_by(3) {
        p.pads[1].fill(0.0); // pad 1 touches nothing in a third of the grasps
    }
    let f = fit(small(Modality::Tactile), &train);
    let mut p = train[1].clone();
    p.pads[1].fill(0.0);
    let a = f.activation(&p).unwrap();
    // the zero image maps where the training zero images mapped
    let zero_winner = f.tactile_soms()[1]
        .winner(
            f.pad_models()[1]
                .pca()
                .transform(Array2::zeros((1, 35)).view())
                .unwrap()
                .row(0),
        )
        .unwrap();
    assert_eq!(a[9 + zero_winner], 1.0);
    assert_blocks_sum_to_one(&f.describe(&vec![p]).unwrap(), 9);
}

#[test]
fn empty_imprints_under_contact_normalization_error_or_zero_image() {
    let contact = Some(ContactNormParams {
        pressure: PressureNorm::Equalize { levels: 4096 },
        ..Default::default()
    });
    let mut train = palpations(30, 16);
    train[4].pads[0].fill(0.0);
    let e = BagOfKeypointsParams {
        contact,
        ..small(Modality::Tactile)
    }
    .check()
    .unwrap()
    .fit_palpations(&train)
    .unwrap_err();
    assert!(matches!(e, Error::Empty { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("pad 0 of training palpation 4") && msg.contains("no contact"),
        "{msg}"
    );
    // on request the zero image, not centred
    let f = fit(
        BagOfKeypointsParams {
            contact,
            empty_contact: EmptyContact::ZeroImage,
            ..small(Modality::Tactile)
        },
        &train,
    );
    let d = f
        .describe(&vec![train[4].clone(), train[5].clone()])
        .unwrap();
    assert_blocks_sum_to_one(&d, 9);
    // the fitted model refuses an empty imprint at describe time too (default policy)
    let f = fit(
        BagOfKeypointsParams {
            contact,
            ..small(Modality::Tactile)
        },
        &palpations(30, 16),
    );
    assert!(matches!(f.activation(&train[4]), Err(Error::Empty { .. })));
    // and contact normalization changes the descriptor (imprints are centred)
    let plain = fit(small(Modality::Tactile), &palpations(30, 16));
    assert_ne!(
        plain.activation(&train[5]).unwrap(),
        f.activation(&train[5]).unwrap()
    );
}

#[test]
fn the_intrinsic_rule_names_a_pad_without_variance() {
    let mut train = palpations(30, 17);
    for p in &mut train {
        p.pads[1].fill(0.0);
    }
    let e = BagOfKeypointsParams {
        pca: PcaParams::default(),
        ..small(Modality::Tactile)
    }
    .check()
    .unwrap()
    .fit_palpations(&train)
    .unwrap_err();
    assert!(e.to_string().contains("pad 1"), "{e}");
    // a fixed number of components keeps such a pad (its block is then uniform)
    let f = fit(small(Modality::Tactile), &train);
    let d = f.describe(&train[..4].to_vec()).unwrap();
    assert!(d[9..].iter().all(|v| (v - 1.0 / 9.0).abs() < 1e-12));
}

#[test]
fn params_are_checked_and_serde() {
    assert!(
        BagOfKeypointsParams {
            som: SomParams {
                seed: 3,
                ..SomParams::default()
            },
            ..BagOfKeypointsParams::default()
        }
        .check()
        .is_err()
    );
    assert!(
        BagOfKeypointsParams {
            activation: Activation::Gaussian { width: 0.0 },
            ..BagOfKeypointsParams::default()
        }
        .check()
        .is_err()
    );
    assert!(
        BagOfKeypointsParams {
            som: SomParams {
                rows: 0,
                ..SomParams::default()
            },
            ..BagOfKeypointsParams::default()
        }
        .check()
        .is_err()
    );
    let p: BagOfKeypointsParams = serde_json::from_str(
        r#"{"modality": "tactile", "joint_scaling": "none", "contact": {"pressure": {"binarize": {"threshold": 100}}}, "seed": 3}"#,
    )
    .unwrap();
    assert_eq!(p.modality, Modality::Tactile);
    assert_eq!(p.som, SomParams::default());
    assert!(serde_json::from_str::<BagOfKeypointsParams>(r#"{"modalty": "tactile"}"#).is_err());
    let d = BagOfKeypointsParams::default();
    assert_eq!(
        (
            d.modality,
            d.joint_scaling,
            d.contact,
            d.som.rows,
            d.som.cols
        ),
        (Modality::Fused, JointScaling::ZScore, None, 10, 10)
    );
    assert_eq!(d.pca.components, Components::Intrinsic { threshold: 0.025 });
    assert_eq!(d.activation, Activation::DistanceRatio);
}

#[test]
fn fitted_model_round_trips_through_serde() {
    let (f, test) = fused();
    let json = serde_json::to_string(f).unwrap();
    let back: FittedBagOfKeypoints = serde_json::from_str(&json).unwrap();
    assert_eq!(&back, f);
    assert_eq!(
        back.describe(&test[..4].to_vec()).unwrap(),
        f.describe(&test[..4].to_vec()).unwrap()
    );
    // an inconsistent file is refused
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    v["modality"] = "kinesthetic".into();
    assert!(serde_json::from_value::<FittedBagOfKeypoints>(v).is_err());
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    v["n_joints"] = 2.into();
    assert!(serde_json::from_value::<FittedBagOfKeypoints>(v).is_err());
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    v["tactile"][0]["rows"] = 5.into();
    assert!(serde_json::from_value::<FittedBagOfKeypoints>(v).is_err());
}

#[test]
fn conformance_of_the_descriptor() {
    let bok: BagOfKeypoints = small(Modality::Fused).check().unwrap();
    let pool = palpations(40, 18);
    let train: Vec<Vec<Palpation>> = pool.chunks(4).map(<[Palpation]>::to_vec).collect();
    let mut nan = pool[0].clone();
    nan.pads[1][[0, 0]] = f64::NAN;
    let mut shape = pool[1].clone();
    shape.pads[0] = Array2::zeros((2, 2));
    let mut joints = pool[2].clone();
    joints.joints.push(0.0);
    let bad = vec![
        vec![],
        vec![pool[0].clone(), nan],
        vec![shape],
        vec![joints],
    ];
    let m = tactile_core::testkit::check_descriptor(&bok, &train, &bad);
    assert_eq!(m.dim(), (10, 27));
    for row in m.rows() {
        assert_blocks_sum_to_one(row.as_slice().unwrap(), 9);
    }
    assert_eq!(Descriptor::name(&bok), "bag_of_keypoints");
    // fitting on sets = fitting on their palpations
    let direct = bok.fit_palpations(&pool).unwrap();
    let via = Descriptor::fit(&bok, &train).unwrap();
    assert_eq!(
        via.describe(&train[0]).unwrap(),
        direct.describe(&train[0]).unwrap()
    );
}

// ---------------------------------------------------------------- the recording contract

fn pad_specs() -> Vec<PadSpec> {
    SHAPES
        .iter()
        .enumerate()
        .map(|(i, &(r, c))| PadSpec {
            name: format!("pad{i}"),
            layout: TaxelLayout::grid(r, c, 3.4, 3.4, None).unwrap(),
            spec: SensorSpec {
                model: "test".into(),
                unit: Unit::Raw,
                range_min: 0.0,
                range_max: 4095.0,
                resolution: 1.0,
                rate_hz: 30.0,
                noise_std: 0.0,
            },
        })
        .collect()
}

fn recording(p: &Palpation) -> Recording {
    let frame = |scale: f64, t: f64| Frame {
        time_s: t,
        pads: p
            .pads
            .iter()
            .enumerate()
            .map(|(i, img)| PadReading {
                pad: format!("pad{i}"),
                unit: Unit::Raw,
                values: img.iter().map(|v| (v * scale).round()).collect(),
            })
            .collect(),
        joint_positions: p.joints.iter().map(|j| j * scale).collect(),
        joint_torques: vec![],
    };
    Recording {
        device: "test_hand".into(),
        object: None,
        action: Action {
            primitive: "grasp".into(),
            ..Action::default()
        },
        trial: 0,
        frames: vec![frame(0.0, 0.0), frame(0.5, 0.1), frame(1.0, 0.2)],
    }
}

#[test]
fn palpation_from_recording_takes_the_last_frame() {
    let p = palpations(1, 19).remove(0);
    let rec = recording(&p);
    let specs = pad_specs();
    let q = Palpation::from_recording(&rec, &specs).unwrap();
    assert_eq!(q, p);
    let joints: Vec<JointSpec> = (0..3)
        .map(|j| JointSpec::new(format!("j{j}"), -180.0, 180.0, JointUnit::Degrees).unwrap())
        .collect();
    assert_eq!(
        Palpation::from_recording_with_joints(&rec, &specs, &joints).unwrap(),
        p
    );
    let e = Palpation::from_recording_with_joints(&rec, &specs, &joints[..2]).unwrap_err();
    assert!(matches!(e, Error::ShapeMismatch { .. }), "{e}");

    // no frame
    let mut r = rec.clone();
    r.frames.clear();
    assert!(matches!(
        Palpation::from_recording(&r, &specs),
        Err(Error::Empty { .. })
    ));
    // pad count, name, unit, length
    let e = Palpation::from_recording(&rec, &specs[..1]).unwrap_err();
    assert!(matches!(e, Error::ShapeMismatch { .. }), "{e}");
    let mut r = rec.clone();
    r.frames[2].pads[1].pad = "palm".into();
    let e = Palpation::from_recording(&r, &specs).unwrap_err();
    assert!(
        e.to_string().contains("pad1") && e.to_string().contains("palm"),
        "{e}"
    );
    let mut r = rec.clone();
    r.frames[2].pads[0].unit = Unit::Kilopascal;
    assert!(matches!(
        Palpation::from_recording(&r, &specs),
        Err(Error::ShapeMismatch { .. })
    ));
    let mut r = rec.clone();
    r.frames[2].pads[1].values.pop();
    let e = Palpation::from_recording(&r, &specs).unwrap_err();
    assert!(e.to_string().contains("`pad1`"), "{e}");
    // NaN in a pad (row, col of the grid) and in a joint
    let mut r = rec.clone();
    r.frames[2].pads[1].values[9] = f64::NAN;
    let e = Palpation::from_recording(&r, &specs).unwrap_err();
    assert!(matches!(e, Error::NonFinite { row: 1, col: 2, .. }), "{e}");
    let mut r = rec.clone();
    r.frames[2].joint_positions[1] = f64::NAN;
    let e = Palpation::from_recording_with_joints(&r, &specs, &joints).unwrap_err();
    assert!(e.to_string().contains("`j1`"), "{e}");
    assert!(matches!(
        Palpation::from_recording(&r, &specs),
        Err(Error::NonFinite { col: 1, .. })
    ));
    // frames disagreeing on the joint count
    let mut r = rec.clone();
    r.frames[0].joint_positions.pop();
    assert!(matches!(
        Palpation::from_recording(&r, &specs),
        Err(Error::ShapeMismatch { .. })
    ));
    // a pad without a grid
    let mut s = specs.clone();
    s[0].layout.grid = None;
    assert!(matches!(
        Palpation::from_recording(&rec, &s),
        Err(Error::Unsupported { .. })
    ));
    // a grasp that touches nothing is still a palpation
    let mut r = rec.clone();
    r.frames[2].pads[0].values.fill(0.0);
    assert!(
        Palpation::from_recording(&r, &specs).unwrap().pads[0]
            .iter()
            .all(|v| *v == 0.0)
    );
}

// ---------------------------------------------------------------- invariants

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// The descriptor of a set does not depend on the palpations' order, and every SOM
    /// block sums to 1, for any K ≥ 1 (repeats allowed).
    #[test]
    fn permutation_invariant_and_blocks_sum_to_one(
        picks in prop::collection::vec(0usize..12, 1..9),
        perm_seed in any::<u64>(),
    ) {
        let (f, pool) = fused();
        let set: Vec<Palpation> = picks.iter().map(|&i| pool[i].clone()).collect();
        let d = f.describe(&set).unwrap();
        prop_assert_eq!(d.len(), f.len());
        for block in d.chunks(f.block_len()) {
            let s: f64 = block.iter().sum();
            prop_assert!((s - 1.0).abs() < 1e-12);
            prop_assert!(block.iter().all(|v| *v > 0.0 && *v <= 1.0));
        }
        let mut shuffled = set.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(perm_seed);
        for i in (1..shuffled.len()).rev() {
            shuffled.swap(i, rng.random_range(0..=i));
        }
        let e = f.describe(&shuffled).unwrap();
        for (x, y) in d.iter().zip(&e) {
            prop_assert!((x - y).abs() < 1e-14);
        }
    }

    /// Noise on a palpation moves its descriptor continuously (no NaN, blocks still sum
    /// to 1) whatever the noise level.
    #[test]
    fn any_finite_palpation_describes(i in 0usize..12, sigma in 0.0f64..500.0, seed in any::<u64>()) {
        let (f, pool) = fused();
        let mut p = pool[i].clone();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let n = Normal::new(0.0, sigma.max(1e-9)).unwrap();
        for img in &mut p.pads {
            img.mapv_inplace(|v| (v + n.sample(&mut rng)).max(0.0));
        }
        for j in &mut p.joints {
            *j += n.sample(&mut rng);
        }
        let d = f.describe(&vec![p]).unwrap();
        for block in d.chunks(f.block_len()) {
            prop_assert!((block.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        }
    }
}
