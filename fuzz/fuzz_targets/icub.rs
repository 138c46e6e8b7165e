//! The iCub grasp text format (`read_icub_file`, with and without the per-finger maxima).
//! No writer exists; a file that reads gives rows of the documented width, all finite.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_eval::io::read_icub_file;

fuzz_target!(|data: &[u8]| {
    let p = tactile_fuzz::input_file("grasp.txt", data);
    for (with_max, width) in [(false, 69), (true, 74)] {
        if let Ok(a) = read_icub_file(&p, with_max) {
            assert_eq!(a.ncols(), width);
            assert!(a.iter().all(|v| v.is_finite()));
        }
    }
});
