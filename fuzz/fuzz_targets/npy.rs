//! `.npy` / `.npy.gz` arrays (`read_npy_info`, `read_npy_f64`). An array that reads writes
//! back as f64 `.npy` (ndarray-npy) and reads back bit-identical.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_eval::io::{read_npy_f64, read_npy_info};

fuzz_target!(|data: &[u8]| {
    let p = tactile_fuzz::input_file("in.npy", data);
    let info = read_npy_info(&p);
    if let Ok(a) = read_npy_f64(&p) {
        let info = info.expect("an array that reads has a readable header");
        assert_eq!(info.shape, a.shape(), "header shape and array shape");
        let out = tactile_fuzz::temp_path("out.npy");
        ndarray_npy::write_npy(&out, &a).expect("an f64 array writes");
        let back = read_npy_f64(&out).expect("a written array reads back");
        assert_eq!(back.shape(), a.shape());
        assert!(
            back.iter()
                .zip(a.iter())
                .all(|(x, y)| x.to_bits() == y.to_bits())
        );
    }
});
