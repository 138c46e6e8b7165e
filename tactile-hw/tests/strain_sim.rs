//! Cross-module behaviour of the simulated strain-gauge gripper: calibration against
//! Table 1, determinism, the frame contract, and physical invariants (proptest).

use proptest::prelude::*;
use tactile_core::{Action, Gripper, Unit};
use tactile_hw::strain_gripper::{
    PAPER1_CLASSES, StrainDevice, StrainGaugeGripperSim, StrainGripperConfig, StrainGripperPhysics,
    acquire_dataset, nominal_object, paper1_catalog,
};

const TABLE_1: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/reference/paper1_pressure_descriptor.json"
);

/// Table 1 (the apple descriptor) from the shared reference file; falls back to the
/// paper's numbers when the file is not there.
fn table_1() -> Vec<Vec<f64>> {
    match std::fs::read_to_string(TABLE_1) {
        Ok(s) => {
            let v: serde_json::Value = serde_json::from_str(&s).unwrap();
            v["example_descriptor_apple_volts"]["values"]
                .as_array()
                .unwrap()
                .iter()
                .map(|r| {
                    r.as_array()
                        .unwrap()
                        .iter()
                        .map(|x| x.as_f64().unwrap())
                        .collect()
                })
                .collect()
        }
        Err(_) => vec![
            vec![
                0.020, 1.104, 1.733, 2.290, 2.705, 2.705, 2.827, 3.223, 3.315, 3.452,
            ],
            vec![
                0.005, 0.449, 1.636, 2.163, 2.944, 3.311, 3.350, 3.276, 3.740, 3.638,
            ],
            vec![
                0.005, 0.234, 1.182, 2.056, 2.788, 2.769, 3.262, 3.149, 3.647, 3.687,
            ],
            vec![
                0.005, 1.074, 1.890, 2.881, 2.568, 3.369, 3.223, 3.716, 3.608, 3.691,
            ],
        ],
    }
}

fn palpate(angle: f64) -> Action {
    Action {
        primitive: "palpate".into(),
        configuration: vec![angle],
        speed: 200.0,
    }
}

fn volts(rec: &tactile_core::Recording) -> Vec<f64> {
    rec.frames.iter().map(|f| f.pads[0].values[0]).collect()
}

#[test]
fn table_1_lies_on_the_5_over_1024_grid() {
    // The ADC conversion of the spec (V = counts · 5 / 1024) reproduces every printed value.
    let c = StrainGripperConfig::default();
    for row in table_1() {
        for v in row {
            let counts = (v / c.lsb_v()).round() as u16;
            assert!((c.counts_to_volts(counts) - v).abs() < 0.0005, "{v}");
        }
    }
}

#[test]
fn calibration_apple_lands_in_table_1_range() {
    let t1 = table_1();
    let lo = t1.iter().flatten().cloned().fold(f64::INFINITY, f64::min);
    let hi = t1.iter().flatten().cloned().fold(0.0, f64::max);
    assert!((lo - 0.005).abs() < 1e-9 && (hi - 3.74).abs() < 1e-9);
    let catalog = paper1_catalog(11);
    let apples: Vec<_> = catalog
        .into_iter()
        .filter(|o| o.id.class == "apple")
        .collect();
    let recs = acquire_dataset(&StrainGripperConfig::default(), &apples, 200.0, 5).unwrap();
    assert_eq!(recs.len(), 40);
    let mut last_levels = vec![];
    for r in &recs {
        let v = volts(r);
        assert_eq!(v.len(), 10);
        // Level 1 is the contact reading: a few counts at most, as in Table 1.
        assert!(v[0] <= 0.05, "contact level {}", v[0]);
        // Loose bounds around Table 1's top: within a factor two, below the 4.1 V swing.
        assert!(v[9] > 0.5 * hi && v[9] <= 4.1, "10th level {}", v[9]);
        last_levels.push(v[9]);
    }
    let mean = last_levels.iter().sum::<f64>() / last_levels.len() as f64;
    let t1_mean = t1.iter().map(|r| r[9]).sum::<f64>() / 4.0;
    assert!(
        (mean - t1_mean).abs() < 0.6,
        "mean 10th level {mean} vs Table 1 {t1_mean}"
    );
}

#[test]
fn same_seed_same_recordings_different_seed_different() {
    let cfg = StrainGripperConfig::default();
    let cat: Vec<_> = paper1_catalog(2).into_iter().step_by(10).collect();
    let a = acquire_dataset(&cfg, &cat, 300.0, 42).unwrap();
    let b = acquire_dataset(&cfg, &cat, 300.0, 42).unwrap();
    let c = acquire_dataset(&cfg, &cat, 300.0, 43).unwrap();
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert_eq!(a.len(), 40);
}

#[test]
fn frame_contract_holds_for_every_class() {
    let cfg = StrainGripperConfig::default();
    let mut sim = StrainGaugeGripperSim::new(cfg.clone(), 3).unwrap();
    assert_eq!(sim.pads()[0].name, "bridge");
    assert_eq!(sim.joints().len(), 2);
    assert!(sim.joints()[0].is_prismatic() && !sim.joints()[1].is_prismatic());
    assert_eq!(sim.joints()[0].unit, tactile_core::JointUnit::Metres);
    assert_eq!(sim.primitives(), vec!["palpate", "palpate_rotations"]);
    for class in PAPER1_CLASSES {
        sim.place(&nominal_object(class).unwrap());
        let rec = sim.execute(&palpate(0.3)).unwrap();
        rec.validate().unwrap();
        assert_eq!(rec.frames.len(), 10, "{class}");
        assert_eq!(rec.object.as_ref().unwrap().class, class);
        let step = cfg.travel_per_microstep_m() * 8.0;
        for (j, f) in rec.frames.iter().enumerate() {
            assert_eq!(f.pads.len(), 1);
            assert_eq!(f.pads[0].unit, Unit::Volts);
            assert_eq!(f.pads[0].values.len(), 1);
            assert_eq!(f.joint_positions.len(), 2);
            assert_eq!(f.joint_positions[1], 0.3);
            assert!(f.joint_torques.is_empty());
            if j > 0 {
                let d = f.joint_positions[0] - rec.frames[j - 1].joint_positions[0];
                assert!((d - step).abs() < 1e-12);
                assert!((f.time_s - rec.frames[j - 1].time_s - 8.0 / 200.0).abs() < 1e-12);
            }
        }
        // Contact reading: at least one count above the idle 0.
        assert!(
            rec.frames[0].pads[0].values[0] >= cfg.lsb_v() - 1e-12,
            "{class}"
        );
    }
}

#[test]
fn stiffer_objects_read_higher() {
    // Same shape, same seed, stiffer law: never lower at the tenth level.
    let cfg = StrainGripperConfig::default();
    let mut soft = nominal_object("stress_ball").unwrap();
    let mut hard = soft.clone();
    if let tactile_hw::strain_gripper::ContactLaw::Hertz {
        youngs_modulus_pa, ..
    } = &mut hard.law
    {
        *youngs_modulus_pa *= 10.0;
    }
    soft.id.instance = "soft".into();
    let mut s = StrainGaugeGripperSim::new(cfg.clone(), 8).unwrap();
    s.place(&soft);
    let vs = volts(&s.execute(&palpate(0.0)).unwrap());
    let mut h = StrainGaugeGripperSim::new(cfg, 8).unwrap();
    h.place(&hard);
    let vh = volts(&h.execute(&palpate(0.0)).unwrap());
    assert!(vh[9] > vs[9], "{vh:?} vs {vs:?}");
}

#[test]
fn no_object_between_the_fingers_is_no_contact() {
    let cfg = StrainGripperConfig::default();
    let mut sim = StrainGaugeGripperSim::new(cfg, 1).unwrap();
    let mut tiny = nominal_object("soda_can").unwrap();
    tiny.shape = tactile_hw::strain_gripper::Shape::Circle { radius_m: 0.0001 };
    sim.place(&tiny);
    let e = sim.execute_hw(&palpate(0.0)).unwrap_err();
    assert!(matches!(e, tactile_hw::HwError::NoContact { .. }), "{e}");
}

fn noiseless() -> StrainGripperConfig {
    let mut c = StrainGripperConfig::default();
    c.amplifier.noise_density_v_per_sqrt_hz = 0.0;
    c.placement.squeeze_jitter_std_m = 0.0;
    c
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, .. ProptestConfig::default() })]

    #[test]
    fn simulator_is_deterministic_by_seed(seed in 0u64..1000, class in 0usize..10, angle in 0.0f64..std::f64::consts::PI) {
        let obj = nominal_object(PAPER1_CLASSES[class]).unwrap();
        let run = |seed| {
            let mut s = StrainGaugeGripperSim::new(StrainGripperConfig::default(), seed).unwrap();
            s.place(&obj);
            s.execute(&palpate(angle)).unwrap()
        };
        prop_assert_eq!(run(seed), run(seed));
    }

    #[test]
    fn bridge_voltage_is_monotone_in_squeeze_without_noise(seed in 0u64..1000, class in 0usize..10, angle in 0.0f64..std::f64::consts::PI) {
        let cfg = noiseless();
        let mut p = StrainGripperPhysics::new(cfg.clone(), seed).unwrap();
        p.place(Some(nominal_object(PAPER1_CLASSES[class]).unwrap()));
        p.set_rotation(angle).unwrap();
        let mut last = p.noiseless_output_v();
        let mut last_counts = p.read_counts().unwrap();
        let limit = cfg.full_travel_microsteps();
        let mut pos = 0;
        while pos + 4 <= limit {
            p.close(4).unwrap();
            pos += 4;
            if p.slipped_microsteps() > 0 {
                // Pull-out unloads the gauges: hysteresis territory, outside this property.
                break;
            }
            let v = p.noiseless_output_v();
            let c = p.read_counts().unwrap();
            prop_assert!(v >= last - 1e-12, "voltage fell from {} to {} at {}", last, v, pos);
            prop_assert!(c >= last_counts);
            last = v;
            last_counts = c;
        }
    }

    #[test]
    fn adc_output_is_on_the_grid_within_range(seed in 0u64..1000, class in 0usize..10, angle in 0.0f64..std::f64::consts::TAU, speed in 50.0f64..2000.0) {
        let cfg = StrainGripperConfig::default();
        let mut s = StrainGaugeGripperSim::new(cfg.clone(), seed).unwrap();
        s.place(&nominal_object(PAPER1_CLASSES[class]).unwrap());
        let rec = s.execute(&Action { primitive: "palpate".into(), configuration: vec![angle], speed }).unwrap();
        for f in &rec.frames {
            let v = f.pads[0].values[0];
            prop_assert!((0.0..=5.0).contains(&v));
            let k = v / cfg.lsb_v();
            prop_assert!((k - k.round()).abs() < 1e-9, "{} is off the 10-bit grid", v);
            prop_assert!(k.round() <= 1023.0);
            prop_assert_eq!(cfg.sensor_spec().quantize(v), v);
        }
    }
}
