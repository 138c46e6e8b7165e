//! Adversarial numerics for every registered plug-in (`tactile_eval::default_registry()`):
//! every classifier and every descriptor gives a result with finite scores / features or
//! a typed error on huge values, denormals, duplicate rows, zero-variance features, one
//! sample per class, classes absent from the test fold and constant inputs — never a
//! panic, never a NaN (`tactile_core::testkit::check_*_adversarial`).

use std::panic::{AssertUnwindSafe, catch_unwind};

use tactile_core::testkit::{
    AdversarialOutcome, check_classifier_adversarial, check_descriptor_adversarial, constant_images,
};
use tactile_core::{Action, Frame, PadReading, PluginConfig, Recording, Unit};

fn panic_message(e: Box<dyn std::any::Any + Send>) -> String {
    e.downcast_ref::<String>()
        .cloned()
        .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_default()
}

fn report(kind: &str, name: &str, outcomes: &[(impl AsRef<str>, AdversarialOutcome)]) {
    for (case, o) in outcomes {
        match o {
            AdversarialOutcome::Predicted => eprintln!("{kind} {name} / {}: result", case.as_ref()),
            AdversarialOutcome::Refused(m) => {
                eprintln!("{kind} {name} / {}: typed error: {m}", case.as_ref())
            }
        }
    }
}

#[test]
fn every_registered_classifier_survives_adversarial_numerics() {
    let reg = tactile_eval::default_registry().unwrap();
    let names = reg.classifiers.names();
    assert!(names.len() >= 5, "{names:?}");
    let mut failures = Vec::new();
    for name in &names {
        let clf = reg.classifiers.build(&PluginConfig::named(*name)).unwrap();
        match catch_unwind(AssertUnwindSafe(|| {
            check_classifier_adversarial(clf.as_ref())
        })) {
            Ok(outcomes) => report("classifier", name, &outcomes),
            Err(e) => failures.push(format!("{name}: {}", panic_message(e))),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_registered_image_descriptor_survives_constant_images() {
    let reg = tactile_eval::default_registry().unwrap();
    let names = reg.image_descriptors.names();
    assert!(!names.is_empty());
    let mut failures = Vec::new();
    for (rows, cols) in [(14, 6), (32, 32)] {
        let cases = constant_images(rows, cols, 40);
        for name in &names {
            let d = reg
                .image_descriptors
                .build(&PluginConfig::named(*name))
                .unwrap();
            match catch_unwind(AssertUnwindSafe(|| {
                check_descriptor_adversarial(d.as_ref(), &cases)
            })) {
                Ok(outcomes) => report("image descriptor", name, &outcomes),
                Err(e) => failures.push(format!("{name} ({rows}x{cols}): {}", panic_message(e))),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Paper 1's recordings (one bridge value per frame, 4 rotations x 10 levels) with every
/// value the same.
fn constant_recordings(value: f64, n: usize) -> Vec<Recording> {
    let frame = |t: usize| Frame {
        time_s: t as f64 * 0.01,
        pads: vec![PadReading {
            pad: "bridge".into(),
            unit: Unit::Volts,
            values: vec![value],
        }],
        joint_positions: vec![0.0, 0.0],
        joint_torques: vec![],
    };
    (0..n)
        .map(|i| Recording {
            device: "strain-gauge-gripper-sim".into(),
            object: None,
            action: Action {
                primitive: "palpate_rotations".into(),
                configuration: vec![0.0, 0.785, 1.571, 2.356],
                speed: 200.0,
            },
            trial: i as u32,
            frames: (0..40).map(frame).collect(),
        })
        .collect()
}

#[test]
fn every_registered_recording_descriptor_survives_constant_recordings() {
    let reg = tactile_eval::default_registry().unwrap();
    let names = reg.recording_descriptors.names();
    assert!(!names.is_empty());
    let cases: Vec<(String, Vec<Recording>)> = [0.0, 3.7, 1e150, 1e-310]
        .into_iter()
        .map(|v| {
            (
                format!("constant {v:e} recordings"),
                constant_recordings(v, 6),
            )
        })
        .collect();
    let mut failures = Vec::new();
    for name in &names {
        let d = reg
            .recording_descriptors
            .build(&PluginConfig::named(*name))
            .unwrap();
        match catch_unwind(AssertUnwindSafe(|| {
            check_descriptor_adversarial(d.as_ref(), &cases)
        })) {
            Ok(outcomes) => report("recording descriptor", name, &outcomes),
            Err(e) => failures.push(format!("{name}: {}", panic_message(e))),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
