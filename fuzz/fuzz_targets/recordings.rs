//! Recordings files (JSON Lines, `read_recordings` and the streaming `RecordingReader`).
//! Recordings that read write back (`write_recordings`) and read back equal.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_eval::io::{RecordingReader, read_recordings, write_recordings};

fuzz_target!(|data: &[u8]| {
    let p = tactile_fuzz::input_file("in.jsonl", data);
    let all = read_recordings(&p);
    if let Ok(reader) = RecordingReader::open(&p) {
        let streamed: Result<Vec<_>, _> = reader.collect();
        assert_eq!(
            streamed.is_ok(),
            all.is_ok(),
            "streaming and whole-file readers agree"
        );
    }
    if let Ok(recs) = all {
        let out = tactile_fuzz::temp_path("out.jsonl");
        write_recordings(&out, &recs, true).expect("recordings that read write back");
        let back = read_recordings(&out).expect("written recordings read back");
        assert_eq!(back, recs);
    }
});
