//! Emulator side of the line protocols: the strain-gauge gripper's and the TakkTile
//! scanner's device emulators answering whatever a host sends. Every command gets a reply
//! line or the session ends with a typed result; never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_hw::strain_gripper::serial::{EmulatorFaults as StrainFaults, StrainGripperEmulator};
use tactile_hw::strain_gripper::{StrainGripperConfig, StrainGripperPhysics, nominal_object};
use tactile_hw::takktile::TakkTileSpec;
use tactile_hw::takktile::procedure::ScannerPhysics;
use tactile_hw::takktile::serial::{EmulatorFaults as TakkFaults, TakkTileEmulator};
use tactile_hw::transport::ScriptedStream;

fuzz_target!(|data: &[u8]| {
    let Some((&which, script)) = data.split_first() else {
        return;
    };
    let mut s = ScriptedStream::new(script.to_vec());
    if which % 2 == 0 {
        let mut physics = StrainGripperPhysics::new(StrainGripperConfig::default(), 1).unwrap();
        physics.place(Some(nominal_object("apple").unwrap()));
        let _ = StrainGripperEmulator::new(physics, StrainFaults::default()).serve(&mut s);
    } else {
        let physics = ScannerPhysics::new(TakkTileSpec::paper_units(), 50.0, 1).unwrap();
        let _ = TakkTileEmulator::new(physics, TakkFaults::default()).serve(&mut s);
    }
    // every reply is one ASCII line
    assert!(s.written().is_ascii());
});
