//! ROS 1 bags of the Barrett Hand (paper 3: `bag_topics`, `read_barrett_bag_streams`,
//! `read_barrett_bag`). No bag writer exists; a bag that reads gives a valid recording.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_eval::io::{BagOptions, bag_topics, read_barrett_bag, read_barrett_bag_streams};

fuzz_target!(|data: &[u8]| {
    let p = tactile_fuzz::input_file("in.bag", data);
    let _ = bag_topics(&p);
    let opts = BagOptions::default();
    let _ = read_barrett_bag_streams(&p, &opts);
    if let Ok((rec, _)) = read_barrett_bag(&p, &opts) {
        rec.validate()
            .expect("a recording read from a bag is valid");
    }
});
