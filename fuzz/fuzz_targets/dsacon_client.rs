//! Client side of the DSACON32 protocol: `DsaController::connect` and frame reads over
//! whatever bytes the controller sends. A value or a typed `DsaError`, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_hw::dsacon::{DsaController, DsaLinkConfig};
use tactile_hw::transport::ScriptedStream;

fuzz_target!(|data: &[u8]| {
    let s = ScriptedStream::new(data.to_vec());
    let Ok(mut c) = DsaController::connect(s, "fuzz", DsaLinkConfig::default()) else {
        return;
    };
    let cells: Vec<usize> = c
        .matrices()
        .iter()
        .map(|m| usize::from(m.cells_x) * usize::from(m.cells_y))
        .collect();
    for i in 0..4 {
        let r = if i == 2 {
            c.start_periodic(10).and_then(|()| c.next_frame())
        } else {
            c.read_frame()
        };
        if let Ok(f) = r {
            assert_eq!(f.matrices.len(), cells.len());
            for (m, n) in f.matrices.iter().zip(&cells) {
                assert_eq!(m.len(), *n);
            }
            let _ = c.core_frame(&f);
        }
    }
});
