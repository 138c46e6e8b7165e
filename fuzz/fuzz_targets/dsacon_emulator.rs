//! Emulator side of the DSACON32 protocol: `DsaconEmulator::serve` answering whatever a
//! host sends. Every reply it writes is a well-formed packet.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_hw::dsacon::codec::{MatrixConfig, decode_packet};
use tactile_hw::dsacon::emulator::{DsaconEmulator, EmulatorFaults};
use tactile_hw::transport::ScriptedStream;

fuzz_target!(|data: &[u8]| {
    let m = vec![MatrixConfig::grid(2, 3, 3.4), MatrixConfig::grid(1, 2, 3.4)];
    let frames = vec![
        vec![vec![9, 4095, 0, 1, 2, 3], vec![7, 8]],
        vec![vec![0; 6], vec![4095; 2]],
    ];
    let emu = DsaconEmulator::new(m, frames, EmulatorFaults::default()).unwrap();
    let mut s = ScriptedStream::new(data.to_vec());
    let _ = emu.serve(&mut s);
    let mut out = s.written();
    while !out.is_empty() {
        let d = decode_packet(out).expect("every reply is a well-formed packet");
        assert_eq!(d.skipped, 0, "no garbage between replies");
        out = &out[d.consumed..];
    }
});
