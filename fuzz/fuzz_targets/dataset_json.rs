//! Dataset files (`read_dataset`: tabular, sequences, images). A dataset that reads writes
//! back (`write_dataset`) and reads back equal.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_eval::io::{read_dataset, write_dataset};

fuzz_target!(|data: &[u8]| {
    let p = tactile_fuzz::input_file("in.json", data);
    if let Ok(d) = read_dataset(&p) {
        let out = tactile_fuzz::temp_path("out.json");
        write_dataset(&out, &d, true).expect("a dataset that reads writes back");
        let back = read_dataset(&out).expect("a written dataset reads back");
        assert_eq!(back, d);
    }
});
