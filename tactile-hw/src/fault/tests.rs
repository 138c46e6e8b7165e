use std::sync::{Arc, Mutex};
use std::time::Duration;

use tactile_core::{Action, Error, Gripper, Sensor};

use super::*;
use crate::strain_gripper::serial::{
    EmulatorFaults as StrainFaults, StrainGaugeGripperSerial, StrainGripperEmulator,
};
use crate::strain_gripper::{
    StrainGaugeGripperSim, StrainGripperConfig, StrainGripperPhysics, nominal_object,
};
use crate::takktile::{TakkTileFingertip, TakkTileSpec};
use crate::transport::{LineConfig, LineTransport};

const SEED: u64 = 11;

fn palpate() -> Action {
    Action {
        primitive: "palpate".into(),
        configuration: vec![0.0],
        speed: 400.0,
    }
}

fn strain_sim() -> StrainGaugeGripperSim {
    let mut g = StrainGaugeGripperSim::new(StrainGripperConfig::default(), SEED).unwrap();
    g.place(&nominal_object("apple").unwrap());
    g
}

fn values(frames: &[tactile_core::Frame]) -> Vec<Vec<f64>> {
    frames.iter().map(|f| f.tactile_values()).collect()
}

fn tip() -> TakkTileFingertip {
    TakkTileFingertip::new(TakkTileSpec::paper_units(), SEED).unwrap()
}

#[test]
fn plan_check_refuses_bad_indices_and_rates() {
    let pads = [tip().pad().clone()];
    let bad = [
        Fault::DeadTaxel { pad: 1, taxel: 0 },
        Fault::StuckTaxel { pad: 0, taxel: 6 },
        Fault::Drift {
            pad: 2,
            taxel: None,
            gain_per_s: 0.0,
            offset_per_s: 0.0,
        },
        Fault::Drift {
            pad: 0,
            taxel: None,
            gain_per_s: f64::NAN,
            offset_per_s: 0.0,
        },
        Fault::Stale {
            publish_hz: 200.0,
            refresh_hz: 0.0,
        },
        Fault::DropFrames { probability: 1.5 },
        Fault::DuplicateFrames { probability: -0.1 },
    ];
    for f in bad {
        let r = FaultInjector::new(FaultPlan::single(f.clone(), 0), &pads);
        assert!(
            matches!(r, Err(Error::InvalidParam { .. })),
            "{f:?} gave {r:?}"
        );
    }
    assert!(
        FaultPlan::random(
            FaultKind::Dead,
            &FaultContext {
                pads: &[],
                duration_s: 1.0,
                frames: 1
            },
            0
        )
        .is_err()
    );
}

#[test]
fn plans_are_seeded_and_round_trip_through_json() {
    let pads = [tip().pad().clone()];
    let ctx = FaultContext {
        pads: &pads,
        duration_s: 2.0,
        frames: 50,
    };
    for kind in FaultKind::ALL {
        let a = FaultPlan::random(kind, &ctx, 3).unwrap();
        assert_eq!(a, FaultPlan::random(kind, &ctx, 3).unwrap());
        assert_eq!(a.faults[0].kind(), kind);
        a.check(&pads).unwrap();
        let back: FaultPlan = serde_json::from_str(&serde_json::to_string(&a).unwrap()).unwrap();
        assert_eq!(a, back);
    }
    // different seeds pick different taxels somewhere
    let taxels: std::collections::BTreeSet<_> = (0..20)
        .map(|s| {
            FaultPlan::random(FaultKind::Dead, &ctx, s)
                .unwrap()
                .truth(&pads)
        })
        .collect();
    assert!(taxels.len() > 1);
}

#[test]
fn taxel_faults_on_a_sensor() {
    let spec = tip().pad().spec.clone();
    let clean: Vec<Vec<f64>> = {
        let mut s = tip();
        (0..20).map(|_| s.read().unwrap().values).collect()
    };
    let run = |f: Fault| -> Vec<Vec<f64>> {
        let mut s = FaultySensor::new(tip(), FaultPlan::single(f, 1)).unwrap();
        (0..20).map(|_| s.read().unwrap().values).collect()
    };
    let dead = run(Fault::DeadTaxel { pad: 0, taxel: 2 });
    let stuck = run(Fault::StuckTaxel { pad: 0, taxel: 4 });
    let rev = run(Fault::ReversedTaxel { pad: 0, taxel: 1 });
    for i in 0..20 {
        assert_eq!(dead[i][2], spec.quantize(0.0));
        assert_eq!(stuck[i][4], clean[0][4]);
        assert_eq!(
            rev[i][1],
            spec.quantize(spec.range_min + spec.range_max - clean[i][1])
        );
        for k in [0, 3, 5] {
            assert_eq!(dead[i][k], clean[i][k], "other taxels untouched");
        }
    }
    // drift grows with time: after 100 reads at 100 Hz (1 s), offset 10 units
    let mut s = FaultySensor::new(
        tip(),
        FaultPlan::single(
            Fault::Drift {
                pad: 0,
                taxel: Some(0),
                gain_per_s: 0.0,
                offset_per_s: 10.0,
            },
            1,
        ),
    )
    .unwrap();
    let mut c = tip();
    let mut last = 0.0;
    for _ in 0..101 {
        last = s.read().unwrap().values[0] - c.read().unwrap().values[0];
    }
    assert!((last - 10.0).abs() <= 1.0, "{last}");
}

#[test]
fn stale_sensor_repeats_eight_reads_and_dropped_duplicated_frames_are_counted() {
    let mut s = FaultySensor::new(
        tip(),
        FaultPlan::single(
            Fault::Stale {
                publish_hz: 200.0,
                refresh_hz: 25.0,
            },
            0,
        ),
    )
    .unwrap();
    let r: Vec<Vec<f64>> = (0..32).map(|_| s.read().unwrap().values).collect();
    for block in r.chunks(8) {
        assert!(block.iter().all(|v| v == &block[0]));
    }
    assert!(
        r[0] != r[8] || r[8] != r[16],
        "the pad refreshes every 8 reads"
    );

    let mut g = FaultyGripper::new(
        strain_sim(),
        FaultPlan::single(Fault::DropFrames { probability: 0.3 }, 4),
    )
    .unwrap();
    let n: usize = (0..10)
        .map(|_| g.execute(&palpate()).unwrap().frames.len())
        .sum();
    assert!(n < 100 && n > 40, "{n} of 100 frames kept");
    let mut g = FaultyGripper::new(
        strain_sim(),
        FaultPlan::single(Fault::DuplicateFrames { probability: 0.3 }, 4),
    )
    .unwrap();
    let rec = g.execute(&palpate()).unwrap();
    assert!(rec.frames.len() > 10);
    rec.validate().unwrap();
    assert!(rec.frames.windows(2).any(|w| w[0] == w[1]));
}

#[test]
fn interrupted_palpation_keeps_every_frame_read_before_the_failure() {
    let clean = strain_sim().execute(&palpate()).unwrap();
    assert_eq!(clean.frames.len(), 10);
    for (fault, reason) in [
        (Fault::Disconnect { after_frames: 6 }, "link dropped"),
        (Fault::GarbledLine { after_frames: 6 }, "non-finite"),
        (Fault::TruncatedLine { after_frames: 6 }, "shape mismatch"),
    ] {
        let mut g = FaultyGripper::new(strain_sim(), FaultPlan::single(fault.clone(), 2)).unwrap();
        let e = g.execute(&palpate()).unwrap_err();
        assert!(e.to_string().contains(reason), "{fault:?}: {e}");
        let partial = e.partial_recording().expect("Interrupted");
        assert_eq!(partial.frames, clean.frames[..6], "{fault:?}");
        assert_eq!(partial.action, palpate());
        // the link recovers: the next palpation completes
        assert_eq!(g.execute(&palpate()).unwrap().frames.len(), 10);
    }
}

fn strain_wire_pad() -> tactile_core::PadSpec {
    let mut pad = strain_sim().pads()[0].clone();
    pad.spec.range_min = 0.0;
    pad.spec.range_max = 1023.0;
    pad.spec.resolution = 1.0;
    pad.spec.unit = tactile_core::Unit::Raw;
    pad
}

/// The serial strain gripper against its emulator over an in-memory pipe, the plan on
/// the emulator's wire.
fn serial_palpate(
    injector: Arc<Mutex<FaultInjector>>,
) -> tactile_core::Result<tactile_core::Recording> {
    let (host, device) = duplex();
    let mut physics = StrainGripperPhysics::new(StrainGripperConfig::default(), SEED).unwrap();
    physics.place(Some(nominal_object("apple").unwrap()));
    let emu = std::thread::spawn(move || {
        StrainGripperEmulator::new(physics, StrainFaults::default())
            .serve(FaultyLineStream::new(device, injector, "V"))
    });
    let line = LineConfig {
        timeout: Duration::from_millis(300),
        max_line_len: 256,
    };
    let mut g = StrainGaugeGripperSerial::connect(
        LineTransport::new(host, "pipe", line),
        StrainGripperConfig::default(),
    )
    .map_err(tactile_core::Error::from)?;
    let r = g.execute(&palpate());
    drop(g);
    emu.join().unwrap().unwrap();
    r
}

#[test]
fn serial_wire_faults_are_typed_and_keep_the_frames() {
    let clean_inj =
        FaultyLineStream::<PipeEnd>::injector_for(FaultPlan::default(), &strain_wire_pad())
            .unwrap();
    let clean = serial_palpate(clean_inj.clone()).unwrap();
    let samples = clean_inj.lock().unwrap().delivered();
    assert!(samples > 10, "{samples}");
    let at = samples - 4; // inside the last levels
    assert_eq!(
        values(&clean.frames),
        values(&strain_sim().execute(&palpate()).unwrap().frames)
    );
    // a disconnect during the last levels
    let inj = FaultyLineStream::<PipeEnd>::injector_for(
        FaultPlan::single(Fault::Disconnect { after_frames: at }, 0),
        &strain_wire_pad(),
    )
    .unwrap();
    let e = serial_palpate(inj.clone()).unwrap_err();
    assert!(e.to_string().contains("disconnected"), "{e}");
    let kept = e.partial_recording().unwrap();
    assert!(
        !kept.frames.is_empty() && kept.frames.len() < 10,
        "{}",
        kept.frames.len()
    );
    assert_eq!(
        values(&kept.frames),
        values(&clean.frames[..kept.frames.len()])
    );
    // reconnect: the same plan continues on a new connection, the disconnect has fired
    assert_eq!(serial_palpate(inj).unwrap().frames.len(), 10);
    // a garbled value is a protocol error naming the line
    let inj = FaultyLineStream::<PipeEnd>::injector_for(
        FaultPlan::single(Fault::GarbledLine { after_frames: at }, 0),
        &strain_wire_pad(),
    )
    .unwrap();
    let e = serial_palpate(inj).unwrap_err();
    assert!(e.to_string().contains("x#~"), "{e}");
    assert!(e.partial_recording().is_some());
    // a dead bridge channel reads 0 counts: the palpation never finds contact
    let inj = FaultyLineStream::<PipeEnd>::injector_for(
        FaultPlan::single(Fault::DeadTaxel { pad: 0, taxel: 0 }, 0),
        &strain_wire_pad(),
    )
    .unwrap();
    let e = serial_palpate(inj).unwrap_err();
    assert!(e.to_string().contains("no contact"), "{e}");
}

#[test]
fn a_faulty_hand_runs_the_grasp_protocol_with_its_dead_taxel() {
    use crate::household::{gripper_objects, simulate_grasps};
    let objects = &gripper_objects()[..2];
    let clean = simulate_grasps(
        &mut crate::wrt102::Wrt102Sim::new(Default::default(), SEED).unwrap(),
        objects,
        2,
        2,
        SEED,
    )
    .unwrap();
    let hand = crate::wrt102::Wrt102Sim::new(Default::default(), SEED).unwrap();
    let mut faulty = FaultyGripper::new(
        hand,
        FaultPlan::single(Fault::DeadTaxel { pad: 1, taxel: 40 }, 0),
    )
    .unwrap();
    let got = simulate_grasps(&mut faulty, objects, 2, 2, SEED).unwrap();
    assert_eq!(got.recordings.len(), clean.recordings.len());
    for (a, b) in got.recordings.iter().zip(&clean.recordings) {
        for (fa, fb) in a.frames.iter().zip(&b.frames) {
            assert_eq!(fa.pads[1].values[40], 0.0);
            assert_eq!(fa.pads[0].values, fb.pads[0].values, "other pad untouched");
        }
    }
}
