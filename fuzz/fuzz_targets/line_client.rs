//! Client side of the line protocols: the strain-gauge gripper's and the TakkTile scanner's
//! host clients reading whatever a device sends (handshake, then replies). Every outcome is
//! a value or a typed `HwError`, never a panic; a reply that parses is in range.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_hw::strain_gripper::StrainGripperConfig;
use tactile_hw::strain_gripper::acquisition::StrainDevice;
use tactile_hw::strain_gripper::serial::StrainGripperClient;
use tactile_hw::takktile::TakkTileSpec;
use tactile_hw::takktile::procedure::ScannerDevice;
use tactile_hw::takktile::serial::TakkTileClient;
use tactile_hw::transport::{LineConfig, LineTransport, ScriptedStream};

fn transport(data: &[u8]) -> LineTransport<ScriptedStream> {
    LineTransport::new(
        ScriptedStream::new(data.to_vec()),
        "fuzz",
        LineConfig::default(),
    )
}

fuzz_target!(|data: &[u8]| {
    // the first byte picks the device; the rest is what the device sends
    let Some((&which, script)) = data.split_first() else {
        return;
    };
    if which % 2 == 0 {
        let Ok(mut c) =
            StrainGripperClient::connect(transport(script), &StrainGripperConfig::default())
        else {
            return;
        };
        for i in 0..16u32 {
            let _ = match i % 5 {
                0 => c
                    .read_counts()
                    .map(|v| assert!(v <= 1023, "counts {v} out of range")),
                1 => c.close(i).map(|_| ()),
                2 => c.open().map(|_| ()),
                3 => c.set_rotation(0.5),
                _ => c.set_speed(100.0),
            };
        }
    } else {
        let Ok(mut c) = TakkTileClient::connect(transport(script), &TakkTileSpec::paper_units())
        else {
            return;
        };
        for i in 0..16 {
            if i % 2 == 0 {
                if let Ok(t) = c.read_taxels() {
                    assert!(t.iter().all(|v| v.is_finite()));
                }
            } else {
                let _ = c.move_to(1.0, 2.0, 3.0);
            }
        }
    }
});
