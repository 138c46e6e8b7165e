use super::*;

fn tiny() -> Protocol {
    Protocol {
        measurements: 3,
        validation_per_class: 2,
        hidden: 4,
        dense: 4,
        epochs_classes: 2,
        epochs_intervals: 2,
        epochs_regression: 2,
        ..Protocol::quick()
    }
}

#[test]
fn bad_protocols_are_typed_errors() {
    for p in [
        Protocol {
            measurements: 1,
            ..tiny()
        },
        Protocol {
            validation_per_class: 3,
            ..tiny()
        },
        Protocol {
            decimate: 0,
            ..tiny()
        },
        Protocol {
            adam_lr: f64::NAN,
            ..tiny()
        },
        Protocol {
            only: vec!["objects9".into()],
            ..tiny()
        },
    ] {
        let e = p.check().unwrap_err().to_string();
        assert!(!e.is_empty());
    }
    let e = Protocol {
        only: vec!["objects9".into()],
        ..tiny()
    }
    .check()
    .unwrap_err()
    .to_string();
    assert!(e.contains("objects9") && e.contains("stiffbin"), "{e}");
}

#[test]
fn sequences_average_runs_of_messages_and_keep_107_channels() {
    let mut sim = BarrettSim::new(BarrettSpec::default(), 3).unwrap();
    let f = foams().into_iter().find(|f| f.name == "RL4040").unwrap();
    sim.place(FoamSample::draw(&f, 0.15, 1).unwrap());
    let rec = sim.execute(&squeeze(3, 1.2).to_action()).unwrap();
    let t0 = sim.last_contact_step().unwrap();
    let s1 = to_sequence(&rec, t0, 1).unwrap();
    let s8 = to_sequence(&rec, t0, 8).unwrap();
    assert_eq!(s1.ncols(), 107);
    assert_eq!(s1.nrows(), rec.frames.len() - t0);
    assert_eq!(s8.nrows(), (rec.frames.len() - t0).div_ceil(8));
    // step 0 of the decimated sequence is the mean of the first 8 messages
    for c in [0, 50, 100, 106] {
        let mean: f64 = (0..8).map(|k| s1[[k, c]]).sum::<f64>() / 8.0;
        assert!((s8[[0, c]] - mean).abs() < 1e-12);
    }
    // the joints are in columns 96..104, the tip torques in 104..107
    assert_eq!(
        s1[[0, 96 + joint::F3_BASE]],
        rec.frames[t0].joint_positions[joint::F3_BASE]
    );
    assert_eq!(s1[[0, 106]], rec.frames[t0].joint_torques[joint::F3_TIP]);
    // nothing after the start, and a frame of another layout, are typed errors
    assert!(matches!(
        to_sequence(&rec, rec.frames.len(), 8),
        Err(EvalError::Core(tactile_core::Error::Empty { .. }))
    ));
    let mut bad = rec.clone();
    bad.frames[t0 + 1].joint_torques.pop();
    assert!(matches!(
        to_sequence(&bad, t0, 8),
        Err(EvalError::Core(tactile_core::Error::ShapeMismatch { .. }))
    ));
}

#[test]
fn intervals_bin_every_foam_as_the_thesis_counts() {
    // Table 3.1's validation counts with 4 per foam: stiffbin [28, 40, 12], densebin [40, 28, 12]
    let fs = foams();
    for (p, want) in [
        (Property::Elasticity, [7, 10, 3]),
        (Property::Density, [10, 7, 3]),
    ] {
        let mut n = [0; 3];
        for f in &fs {
            n[p.bin(f).unwrap()] += 1;
        }
        assert_eq!(n, want, "{p:?}");
    }
}

#[test]
fn table_3_1_follows_the_rules_and_every_dataset_trains() {
    let p = tiny();
    let lib = simulate(&p, 5).unwrap();
    // 9 objects × 5 actions − 2 dice × 2 lateral actions, 20 foams × 2, × 3 squeezes
    assert_eq!(lib.measurements.len(), (9 * 5 - 4 + 40) * 3);
    assert!(lib.measurements.iter().all(|m| m.sequence.nrows() > 3));
    let ds = table_3_1(&lib, &p, None, 5);
    let names: Vec<&str> = ds.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(names, DATASET_NAMES.to_vec());
    let by = |n: &str| ds.iter().find(|d| d.name == n).unwrap();
    let labels = |idx: &[usize]| {
        let mut v: Vec<&str> = idx.iter().map(|&i| lib.measurements[i].label).collect();
        v.sort();
        v.dedup();
        v
    };
    // same-action splits are disjoint; transfers keep the objects and swap the actions
    for d in &ds {
        assert!(d.train.iter().all(|i| !d.val.contains(i)), "{}", d.name);
        for &i in &d.train {
            let m = &lib.measurements[i];
            assert!(
                d.train_actions.contains(&action_tuple(m.squeeze)),
                "{}",
                d.name
            );
        }
    }
    assert_eq!(labels(&by("action1-03").val).len(), 9);
    assert_eq!(labels(&by("action3-03").val).len(), 7);
    assert_eq!(labels(&by("objects2").train).len(), 7);
    assert_eq!(by("objects1").train, by("objects1s").val);
    assert_eq!(by("foams").val.len(), 20 * p.validation_per_class);
    // unseen foams are never trained on; stiffregres_new drops the three mislabelled
    for n in ["stiffbin2", "stiffbin3", "densebin4", "stiffregres_old"] {
        let d = by(n);
        let tr = labels(&d.train);
        assert!(!d.unseen.is_empty());
        assert!(d.unseen.iter().all(|u| !tr.contains(&u.as_str())), "{n}");
        assert_eq!(labels(&d.val), {
            let mut u: Vec<&str> = d.unseen.iter().map(|s| s.as_str()).collect();
            u.sort();
            u
        });
    }
    let new = labels(&by("stiffregres_new").train);
    assert!(
        ["N4072", "T1820", "RP50080"]
            .iter()
            .all(|m| !new.contains(m))
    );
    assert!(labels(&by("stiffregres_old").train).contains(&"N4072"));
    assert!(by("experiment").val.is_empty());
    // one of each task trains end to end
    for n in [
        "action3-03",
        "foams_torque_only",
        "densebin3",
        "stiffregres_new",
        "experiment_a3",
    ] {
        let o = run_dataset(&lib, by(n), &p, 1).unwrap();
        assert_eq!(o.n_train, by(n).train.len());
        match o.task {
            Task::Regression => assert!(o.mae_hpa.unwrap().is_finite()),
            _ => {
                let a = o.accuracy_percent.unwrap();
                assert!((0.0..=100.0).contains(&a));
                let total: usize = o.confusion.iter().flatten().sum();
                assert_eq!(total, o.n_val);
            }
        }
    }
    // the same seed gives the same datasets
    let again = table_3_1(&lib, &p, None, 5);
    assert_eq!(by("stiffbin2").unseen, again[18].unseen);
}

#[test]
fn action_selection_compares_only_what_ran() {
    let o = |name: &str, acc: f64| Outcome {
        name: name.into(),
        task: Task::Classes,
        channels: Channels::All,
        n_train: 1,
        n_val: 1,
        accuracy_percent: Some(acc),
        mae_hpa: None,
        classes: vec![],
        confusion: vec![],
        rows: vec![],
        per_item: vec![],
        train_score: 0.0,
        final_loss: 0.0,
        seconds: 0.0,
    };
    let f = action_selection(&[o("densebin3", 100.0), o("densebin4", 60.0)]);
    assert_eq!(f.len(), 2);
    assert!(f[0].answer.contains("configuration 1"), "{:?}", f[0]);
    let f = action_selection(&[o("objects1", 80.0), o("objects1s", 79.0)]);
    assert!(
        f[0].answer.contains("no consistent difference"),
        "{:?}",
        f[0]
    );
    // a better mean carried by one pair out of three is not a consistent difference
    let f = action_selection(&[
        o("objects1", 100.0),
        o("objects1s", 50.0),
        o("objects3", 70.0),
        o("objects3s", 72.0),
        o("objects4", 70.0),
        o("objects4s", 71.0),
    ]);
    assert!(f[0].answer.contains("1 of 3"), "{:?}", f[0]);
    let f = action_selection(&[
        o("objects1", 90.0),
        o("objects1s", 60.0),
        o("objects3", 80.0),
        o("objects3s", 70.0),
    ]);
    assert_eq!(f[0].answer, "train at the lower speed");
}
