//! `results.json` (`read_json`). Results that read write back (`write_json`) and read back
//! equal.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_eval::report::{read_json, write_json};

fuzz_target!(|data: &[u8]| {
    let p = tactile_fuzz::input_file("results.json", data);
    if let Ok(r) = read_json(&p) {
        let out = tactile_fuzz::temp_path("out.json");
        write_json(&out, &r, true).expect("results that read write back");
        assert_eq!(read_json(&out).expect("written results read back"), r);
    }
});
