//! The serial strain-gauge gripper end to end through a pseudo-terminal pair against the
//! device emulator (which answers from the simulator): normal palpation, a disconnect
//! mid-palpation, a garbled line, and a silent device.
#![cfg(feature = "serial")]

use std::thread::JoinHandle;
use std::time::Duration;

use serialport::{SerialPort, TTYPort};
use tactile_core::{Action, Gripper, Recording};
use tactile_hw::HwError;
use tactile_hw::strain_gripper::serial::{
    EmulatorFaults, EmulatorReport, StrainGaugeGripperSerial, StrainGripperEmulator,
};
use tactile_hw::strain_gripper::{
    StrainGaugeGripperSim, StrainGripperConfig, StrainGripperPhysics, nominal_object,
};
use tactile_hw::transport::{LineConfig, LineTransport};

const SEED: u64 = 77;

fn action(angles: Vec<f64>) -> Action {
    Action {
        primitive: if angles.len() == 1 {
            "palpate"
        } else {
            "palpate_rotations"
        }
        .into(),
        configuration: angles,
        speed: 500.0,
    }
}

/// The same palpation on the simulator directly (the emulator's physics, same seed).
fn reference(angles: Vec<f64>) -> Recording {
    let mut sim = StrainGaugeGripperSim::new(StrainGripperConfig::default(), SEED).unwrap();
    sim.place(&nominal_object("apple").unwrap());
    sim.execute(&action(angles)).unwrap()
}

/// Samples the direct simulator takes before its first recorded level (baseline + search).
fn samples_before_first_level() -> usize {
    let cfg = StrainGripperConfig::default();
    let mut p = StrainGripperPhysics::new(cfg.clone(), SEED).unwrap();
    p.place(Some(nominal_object("apple").unwrap()));
    let pal = tactile_hw::strain_gripper::palpate(&mut p, &cfg, 0.0, 500.0).unwrap();
    pal.samples - pal.frames.len()
}

type Emulator = JoinHandle<Result<EmulatorReport, HwError>>;

fn start(
    faults: EmulatorFaults,
    timeout: Duration,
) -> (Result<StrainGaugeGripperSerial<TTYPort>, HwError>, Emulator) {
    let (mut master, slave) = TTYPort::pair().expect("a pseudo-terminal pair");
    let mut physics = StrainGripperPhysics::new(StrainGripperConfig::default(), SEED).unwrap();
    physics.place(Some(nominal_object("apple").unwrap()));
    let emu = std::thread::spawn(move || StrainGripperEmulator::new(physics, faults).serve(slave));
    master.set_timeout(Duration::from_millis(20)).unwrap();
    let transport = LineTransport::new(
        master,
        "pty",
        LineConfig {
            timeout,
            max_line_len: 256,
        },
    );
    (
        StrainGaugeGripperSerial::connect(transport, StrainGripperConfig::default()),
        emu,
    )
}

#[test]
fn palpation_over_a_pty_matches_the_simulator() {
    let (g, emu) = start(EmulatorFaults::default(), Duration::from_secs(2));
    let mut g = g.unwrap();
    let angles = vec![0.0, std::f64::consts::FRAC_PI_4];
    let rec = g.execute(&action(angles.clone())).unwrap();
    let want = reference(angles);
    assert_eq!(rec.frames.len(), 20);
    assert_eq!(rec.frames, want.frames);
    assert_eq!(rec.device, "strain-gauge-gripper-serial");
    assert!(rec.object.is_none());
    drop(g);
    let report = emu.join().unwrap().unwrap();
    assert!(report.reads >= 20);
}

#[test]
fn disconnect_mid_palpation_keeps_the_samples_read() {
    let k = 4;
    let before = samples_before_first_level();
    let faults = EmulatorFaults {
        hang_up_after_reads: Some(before + k),
        ..EmulatorFaults::default()
    };
    let (g, emu) = start(faults, Duration::from_secs(2));
    let mut g = g.unwrap();
    let err = g.execute_hw(&action(vec![0.0])).unwrap_err();
    match &err {
        HwError::Disconnected {
            after_samples,
            partial,
            ..
        } => {
            assert_eq!(*after_samples, before + k);
            assert_eq!(partial.len(), k);
            assert_eq!(partial[..], reference(vec![0.0]).frames[..k]);
        }
        other => panic!("expected a disconnect, got {other}"),
    }
    assert!(err.to_string().contains("disconnected"));
    let report = emu.join().unwrap().unwrap();
    assert_eq!(report.reads, before + k);
}

#[test]
fn disconnect_through_the_core_trait_keeps_the_frames_in_the_error() {
    let before = samples_before_first_level();
    let faults = EmulatorFaults {
        hang_up_after_reads: Some(before + 2),
        ..EmulatorFaults::default()
    };
    let (g, emu) = start(faults, Duration::from_secs(2));
    let mut g = g.unwrap();
    let err = g.execute(&action(vec![0.0])).unwrap_err();
    assert!(
        matches!(err, tactile_core::Error::Interrupted { .. }),
        "{err}"
    );
    assert!(err.to_string().contains("disconnected"), "{err}");
    let rec = err
        .partial_recording()
        .expect("the frames travel in the error");
    assert_eq!(rec.frames[..], reference(vec![0.0]).frames[..2]);
    assert_eq!(rec.action, action(vec![0.0]));
    assert_eq!(rec.device, g.name());
    assert_eq!(g.take_partial().len(), 2);
    assert!(g.take_partial().is_empty());
    emu.join().unwrap().unwrap();
}

#[test]
fn garbled_line_is_a_protocol_error_naming_the_line() {
    let before = samples_before_first_level();
    let faults = EmulatorFaults {
        garble_read: Some((before + 3, "V 12x?".into())),
        ..EmulatorFaults::default()
    };
    let (g, emu) = start(faults, Duration::from_secs(2));
    let mut g = g.unwrap();
    let err = g.execute_hw(&action(vec![0.0])).unwrap_err();
    match &err {
        HwError::Protocol {
            line,
            partial,
            after_samples,
            ..
        } => {
            assert_eq!(line, "V 12x?");
            assert_eq!(partial.len(), 2);
            assert_eq!(*after_samples, before + 2);
        }
        other => panic!("expected a protocol error, got {other}"),
    }
    assert!(err.to_string().contains("\"V 12x?\""));
    drop(g);
    emu.join().unwrap().unwrap();
}

#[test]
fn silent_device_times_out() {
    let faults = EmulatorFaults {
        silent_after_reads: Some(3),
        ..EmulatorFaults::default()
    };
    let (g, emu) = start(faults, Duration::from_millis(300));
    let mut g = g.unwrap();
    let t0 = std::time::Instant::now();
    let err = g.execute_hw(&action(vec![0.0])).unwrap_err();
    let waited = t0.elapsed();
    match &err {
        HwError::Timeout {
            timeout_ms,
            after_samples,
            ..
        } => {
            assert_eq!(*timeout_ms, 300);
            assert_eq!(*after_samples, 3);
        }
        other => panic!("expected a timeout, got {other}"),
    }
    assert!(waited >= Duration::from_millis(300));
    drop(g);
    emu.join().unwrap().unwrap();
}

#[test]
fn silent_at_connect_fails_the_handshake_with_a_timeout() {
    let faults = EmulatorFaults {
        silent_after_reads: Some(0),
        ..EmulatorFaults::default()
    };
    let (g, emu) = start(faults, Duration::from_millis(100));
    assert!(matches!(g, Err(HwError::Timeout { .. })));
    drop(g);
    emu.join().unwrap().unwrap();
}

#[test]
fn streaming_over_a_pty_delivers_frames_as_read_and_stops_early() {
    let (g, emu) = start(EmulatorFaults::default(), Duration::from_secs(2));
    let mut g = g.unwrap();
    let want = reference(vec![0.0]);
    let mut seen = vec![];
    let rec = g
        .execute_streaming(&action(vec![0.0]), &mut |f| {
            seen.push(f.clone());
            if seen.len() == 2 {
                std::ops::ControlFlow::Break(())
            } else {
                std::ops::ControlFlow::Continue(())
            }
        })
        .unwrap();
    assert_eq!(rec.frames.len(), 2);
    assert_eq!(seen, rec.frames);
    assert_eq!(rec.frames[..], want.frames[..2]);
    drop(g);
    let report = emu.join().unwrap().unwrap();
    assert_eq!(report.reads, samples_before_first_level() + 2);
}
