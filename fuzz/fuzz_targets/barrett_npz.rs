//! Barrett `.npz` recordings (paper 3: `read_barrett_npz_streams`, `read_barrett_npz_meta`,
//! `read_barrett_npz` with the nearest-timestamp alignment of `io::barrett`). A recording
//! that reads writes back (`write_barrett_npz`) and reads back equal.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_eval::io::{
    NpzReadOptions, read_barrett_npz, read_barrett_npz_meta, read_barrett_npz_streams,
    write_barrett_npz,
};

fuzz_target!(|data: &[u8]| {
    let p = tactile_fuzz::input_file("in.npz", data);
    let opts = NpzReadOptions::default();
    let _ = read_barrett_npz_streams(&p, &opts.keys);
    let _ = read_barrett_npz_meta(&p, &opts.keys);
    if let Ok((rec, _report)) = read_barrett_npz(&p, &opts) {
        let out = tactile_fuzz::temp_path("out.npz");
        write_barrett_npz(&out, &rec, &opts.keys, true)
            .expect("a recording that reads writes back");
        let (back, _) = read_barrett_npz(&out, &opts).expect("a written recording reads back");
        assert_eq!(back, rec);
    }
});
