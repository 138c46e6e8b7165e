//! The serial R-12 + TakkTile scanner end to end through a pseudo-terminal pair against the
//! device emulator (which answers from the simulator): a scan equal to the simulator's, a
//! disconnect mid-scan (the pixels already read are kept in the error), a garbled line,
//! and a silent device.
#![cfg(feature = "serial")]

use std::thread::JoinHandle;
use std::time::Duration;

use serialport::{SerialPort, TTYPort};
use tactile_core::{Action, Gripper};
use tactile_hw::HwError;
use tactile_hw::takktile::procedure::ScannerPhysics;
use tactile_hw::takktile::serial::{
    EmulatorFaults, EmulatorReport, R12ScannerSerial, TakkTileEmulator,
};
use tactile_hw::takktile::{
    ObjectKind, R12Scanner, ScanConfig, SimObject, TakkTileSpec, TapConfig,
};
use tactile_hw::transport::{LineConfig, LineTransport};

const SEED: u64 = 404;

/// 6 x 4 taps over the left part of the area; the object sits to the right, so the first
/// pixels are over air and take the full 25 reads each.
fn grid() -> ScanConfig {
    ScanConfig {
        origin_mm: [6.0, 40.0],
        cols: 6,
        rows: 4,
        ..ScanConfig::coarse()
    }
}

fn object() -> SimObject {
    SimObject::placed(ObjectKind::Square, [40.0, 50.0], 0.3).unwrap()
}

type Emulator = JoinHandle<Result<EmulatorReport, HwError>>;

fn start(
    faults: EmulatorFaults,
    timeout: Duration,
) -> (Result<R12ScannerSerial<TTYPort>, HwError>, Emulator) {
    let (mut master, slave) = TTYPort::pair().expect("a pseudo-terminal pair");
    let tap = TapConfig::default();
    let mut physics =
        ScannerPhysics::new(TakkTileSpec::paper_units(), tap.travel_speed_mm_per_s, SEED).unwrap();
    physics.place(Some(object()));
    let emu = std::thread::spawn(move || TakkTileEmulator::new(physics, faults).serve(slave));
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
        R12ScannerSerial::connect(transport, TakkTileSpec::paper_units(), tap),
        emu,
    )
}

fn raster_action() -> Action {
    Action {
        primitive: "raster_scan".into(),
        configuration: grid().to_configuration(),
        speed: 0.0,
    }
}

#[test]
fn scan_over_a_pty_matches_the_simulator() {
    let (g, emu) = start(EmulatorFaults::default(), Duration::from_secs(2));
    let mut g = g.unwrap();
    let serial = g.scan(&grid()).unwrap();
    let mut sim = R12Scanner::new(TakkTileSpec::paper_units(), TapConfig::default(), SEED).unwrap();
    sim.place(Some(object()));
    let direct = sim.scan(&grid()).unwrap();
    assert_eq!(serial, direct.scan);
    // The object is seen by the last columns.
    assert!(serial.taxels[[2, 5, 1]] > 39.0 + 1.0);
    // A tap through the Gripper trait: one frame per descent step, joints [x, y, z].
    let tap = g
        .execute(&Action {
            primitive: "tap".into(),
            configuration: vec![6.0, 40.0],
            speed: 0.0,
        })
        .unwrap();
    assert_eq!(tap.frames.len(), TapConfig::default().n_steps());
    assert_eq!(tap.frames[0].joint_positions, vec![6.0, 40.0, 6.0]);
    assert!(tap.frames.windows(2).all(|w| w[1].time_s >= w[0].time_s));
    drop(g);
    let report = emu.join().unwrap().unwrap();
    // Every tap of the scan plus the extra tap.
    assert_eq!(report.reads, 24 * 25 - count_early_stops(&direct) + 25);
}

/// Reads saved by taps that stopped before z_min (none in paper units, where the threshold
/// of 0.904 x 1023 is never reached).
fn count_early_stops(r: &tactile_hw::takktile::ScanResult) -> usize {
    let t = TapConfig::default();
    r.stop_z_mm
        .iter()
        .map(|&z| ((z - t.z_min_mm) / t.dz_mm).round() as usize)
        .sum()
}

#[test]
fn disconnect_mid_scan_keeps_the_pixels_already_read() {
    // 25 reads per pixel: hanging up after 60 reads leaves pixels 0 and 1 complete.
    let faults = EmulatorFaults {
        hang_up_after_reads: Some(60),
        ..Default::default()
    };
    let (g, emu) = start(faults, Duration::from_secs(2));
    let mut g = g.unwrap();
    let err = g.scan(&grid()).unwrap_err();
    match &err {
        HwError::Disconnected {
            after_samples,
            partial,
            ..
        } => {
            assert_eq!(*after_samples, 60);
            assert_eq!(partial.len(), 2);
            assert_eq!(partial[0].joint_positions[..2], [6.0, 40.0]);
            assert_eq!(partial[1].joint_positions[..2], [9.0, 40.0]);
        }
        other => panic!("expected a disconnect, got {other:?}"),
    }
    assert!(err.to_string().contains("2 frame(s)"));
    assert_eq!(g.take_partial().len(), 2);
    // Through the core trait after the hang-up: interrupted, with nothing read.
    let core = g.execute(&raster_action()).unwrap_err();
    let rec = core.partial_recording().expect("an interrupted action");
    assert!(rec.frames.is_empty(), "nothing read after the hang-up");
    assert_eq!(rec.action, raster_action());
    assert!(
        g.take_partial().is_empty(),
        "nothing read after the hang-up"
    );
    emu.join().unwrap().unwrap();
}

#[test]
fn garbled_line_is_a_protocol_error_naming_it() {
    let faults = EmulatorFaults {
        garble_read: Some((30, "P 97 39 6#3 104 65 73".into())),
        ..Default::default()
    };
    let (g, emu) = start(faults, Duration::from_secs(2));
    let mut g = g.unwrap();
    let err = g.execute_hw(&raster_action()).unwrap_err();
    match &err {
        HwError::Protocol {
            line,
            partial,
            after_samples,
            ..
        } => {
            assert_eq!(line, "P 97 39 6#3 104 65 73");
            assert_eq!(partial.len(), 1);
            assert_eq!(*after_samples, 29);
        }
        other => panic!("expected a protocol error, got {other:?}"),
    }
    assert_eq!(g.take_partial().len(), 1);
    drop(g);
    emu.join().unwrap().unwrap();
}

#[test]
fn garbled_line_through_the_core_trait_keeps_the_pixel_in_the_error() {
    let faults = EmulatorFaults {
        garble_read: Some((30, "P 97 39 6#3 104 65 73".into())),
        ..Default::default()
    };
    let (g, emu) = start(faults, Duration::from_secs(2));
    let mut g = g.unwrap();
    let err = g.execute(&raster_action()).unwrap_err();
    assert!(err.to_string().contains("6#3"), "{err}");
    let rec = err.into_partial_recording().expect("an interrupted action");
    assert_eq!(
        rec.frames.len(),
        1,
        "the pixel scanned before the garbled line"
    );
    assert_eq!(rec.action, raster_action());
    assert_eq!(rec.trial, 0);
    assert_eq!(g.take_partial().len(), 1);
    drop(g);
    emu.join().unwrap().unwrap();
}

#[test]
fn silent_device_times_out_with_progress() {
    let faults = EmulatorFaults {
        silent_after_reads: Some(3),
        ..Default::default()
    };
    let (g, emu) = start(faults, Duration::from_millis(200));
    let mut g = g.unwrap();
    let err = g
        .execute_hw(&Action {
            primitive: "tap".into(),
            configuration: vec![6.0, 40.0],
            speed: 0.0,
        })
        .unwrap_err();
    match &err {
        HwError::Timeout {
            partial,
            after_samples,
            ..
        } => {
            assert_eq!(partial.len(), 3);
            assert_eq!(*after_samples, 3);
        }
        other => panic!("expected a timeout, got {other:?}"),
    }
    drop(g);
    emu.join().unwrap().unwrap();
}

#[test]
fn bad_actions_fail_before_anything_moves() {
    let (g, emu) = start(EmulatorFaults::default(), Duration::from_secs(2));
    let mut g = g.unwrap();
    assert!(matches!(
        g.execute(&Action {
            primitive: "squeeze".into(),
            configuration: vec![],
            speed: 0.0
        }),
        Err(tactile_core::Error::Unsupported { .. })
    ));
    let outside = ScanConfig {
        origin_mm: [90.0, 0.0],
        ..ScanConfig::coarse()
    };
    assert!(matches!(
        g.scan(&outside),
        Err(HwError::Core(tactile_core::Error::InvalidParam { .. }))
    ));
    drop(g);
    let report = emu.join().unwrap().unwrap();
    assert_eq!(report, EmulatorReport { reads: 0, moves: 0 });
}
