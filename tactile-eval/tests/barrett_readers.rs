//! The Barrett readers (`io::barrett_npz`, `io::rosbag`) on simulated recordings: round
//! trips, every error, and the alignment rule.
//!
//! The bags are written by a minimal ROS bag 2.0 writer below (records, one uncompressed
//! chunk per `chunk_len` messages, index data, connection and chunk-info records in the index
//! section), following the format description of the ROS wiki ("Bags/Format/2.0"). The md5
//! sums are ROS's: `sensor_msgs/JointState`'s is the published `3066dcd7…`, and
//! `bhand_controller/TactileArray`'s was computed the same way (md5 of the definition with
//! `Header` replaced by its md5, comments dropped):
//!
//! ```text
//! python3 -c "import hashlib; print(hashlib.md5(b'2176decaecbce78abc3b96ef049fabed header\n'
//!   b'float32[] finger1\nfloat32[] finger2\nfloat32[] finger3\nfloat32[] palm').hexdigest())"
//! c13cabdf3bf4be5ec7e27247c9867860
//! ```

use std::path::Path;

use ndarray::{Array1, Array2};
use ndarray_npy::NpzWriter;
use proptest::prelude::*;
use tactile_core::{Gripper, Recording};
use tactile_eval::io::{
    AlignError, AlignOptions, BagOptions, BarrettReadError, BarrettStreams, GapPolicy, JointSample,
    NpzKeys, NpzReadOptions, RecordingMeta, TactileSample, TimeSource, align, bag_topics,
    read_barrett_bag, read_barrett_npz, read_barrett_npz_streams, write_barrett_npz,
};
use tactile_hw::barrett::materials::{FoamSample, foams};
use tactile_hw::barrett::primitives::{Configuration, Speed, Squeeze};
use tactile_hw::barrett::{BarrettSim, BarrettSpec, JOINT_NAMES};

fn sim_recording(seed: u64) -> Recording {
    let mut sim = BarrettSim::new(BarrettSpec::default(), seed).unwrap();
    let gv = foams().into_iter().find(|f| f.name == "GV5030").unwrap();
    sim.place(FoamSample::draw(&gv, 0.15, seed).unwrap());
    let a = Squeeze {
        configuration: Configuration::Lateral,
        speed: Speed::Fast,
    }
    .to_action();
    sim.execute(&a).unwrap()
}

// ---------------------------------------------------------------------------------------------
// .npz

#[test]
fn a_simulated_recording_round_trips_through_npz() {
    let rec = sim_recording(3);
    assert!(rec.frames.len() > 50);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("gv5030.npz");
    write_barrett_npz(&p, &rec, &NpzKeys::default(), false).unwrap();
    let (back, report) = read_barrett_npz(&p, &NpzReadOptions::default()).unwrap();
    assert_eq!(back, rec);
    assert_eq!(report.n_frames, rec.frames.len());
    assert_eq!(report.unused_other, 0);
    assert_eq!(report.max_gap_s, 0.0);
    // Never replaced without force.
    let e = write_barrett_npz(&p, &rec, &NpzKeys::default(), false).unwrap_err();
    assert!(matches!(e, BarrettReadError::WouldOverwrite { .. }), "{e}");
    write_barrett_npz(&p, &rec, &NpzKeys::default(), true).unwrap();
    // Metadata given by the caller wins over the file's.
    let meta = RecordingMeta {
        trial: 9,
        ..RecordingMeta::default()
    };
    let o = NpzReadOptions {
        meta: Some(meta),
        ..NpzReadOptions::default()
    };
    assert_eq!(read_barrett_npz(&p, &o).unwrap().0.trial, 9);
}

#[test]
fn renamed_keys_round_trip() {
    let rec = sim_recording(4);
    let keys = NpzKeys {
        joint_time: "t_joints".into(),
        tactile_time: "t_tact".into(),
        ..NpzKeys::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("r.npz");
    write_barrett_npz(&p, &rec, &keys, false).unwrap();
    let e = read_barrett_npz(&p, &NpzReadOptions::default()).unwrap_err();
    assert!(
        matches!(&e, BarrettReadError::MissingKey { key, present, .. }
            if key == "joint_time" && present.contains(&"t_joints".to_string())),
        "{e}"
    );
    let o = NpzReadOptions {
        keys,
        ..NpzReadOptions::default()
    };
    assert_eq!(read_barrett_npz(&p, &o).unwrap().0, rec);
}

/// An npz of the layout with `j` joint rows and `t` tactile rows, then `edit` applied.
fn write_layout(
    path: &Path,
    j: usize,
    t: usize,
    edit: impl FnOnce(&mut NpzWriter<std::fs::File>) -> bool,
) {
    let mut w = NpzWriter::new(std::fs::File::create(path).unwrap());
    if edit(&mut w) {
        w.finish().unwrap();
        return;
    }
    let times = |n: usize| Array1::from_iter((0..n).map(|i| 100.0 + i as f64 * 0.005));
    w.add_array("joint_time", &times(j)).unwrap();
    w.add_array("joint_position", &Array2::<f64>::zeros((j, 8)))
        .unwrap();
    w.add_array("joint_effort", &Array2::<f64>::zeros((j, 8)))
        .unwrap();
    w.add_array("tactile_time", &times(t)).unwrap();
    // f32, as the thesis's messages hold.
    for pad in ["palm", "finger1", "finger2", "finger3"] {
        w.add_array(pad, &Array2::<f32>::from_elem((t, 24), 0.5))
            .unwrap();
    }
    w.finish().unwrap();
}

#[test]
fn f32_pads_and_absolute_times_are_read() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("a.npz");
    write_layout(&p, 5, 5, |_| false);
    let (rec, _) = read_barrett_npz(&p, &NpzReadOptions::default()).unwrap();
    assert_eq!(rec.frames.len(), 5);
    assert_eq!(rec.frames[0].time_s, 0.0);
    assert!((rec.frames[4].time_s - 0.02).abs() < 1e-9);
    assert_eq!(rec.frames[2].pads[0].values, vec![0.5; 24]);
    assert_eq!(rec.object, None); // no metadata array: the defaults
    assert_eq!(rec.device, "barrett-bh8-282");
}

#[test]
fn npz_errors_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.npz");
    let read = |p: &Path| read_barrett_npz(p, &NpzReadOptions::default()).unwrap_err();

    // Missing pad.
    write_layout(&p, 3, 3, |w| {
        for k in ["joint_time", "tactile_time"] {
            w.add_array(k, &Array1::<f64>::zeros(3)).unwrap();
        }
        for k in ["joint_position", "joint_effort"] {
            w.add_array(k, &Array2::<f64>::zeros((3, 8))).unwrap();
        }
        for k in ["finger1", "finger2", "finger3"] {
            w.add_array(k, &Array2::<f64>::zeros((3, 24))).unwrap();
        }
        true
    });
    let e = read(&p);
    assert!(
        matches!(&e, BarrettReadError::MissingKey { key, .. } if key == "palm"),
        "{e}"
    );
    assert!(e.to_string().contains("bad.npz"), "{e}");

    // Wrong shape: 23 cells.
    write_layout(&p, 3, 3, |w| {
        for k in ["joint_time", "tactile_time"] {
            w.add_array(k, &Array1::<f64>::zeros(3)).unwrap();
        }
        for k in ["joint_position", "joint_effort"] {
            w.add_array(k, &Array2::<f64>::zeros((3, 8))).unwrap();
        }
        w.add_array("palm", &Array2::<f64>::zeros((3, 23))).unwrap();
        for k in ["finger1", "finger2", "finger3"] {
            w.add_array(k, &Array2::<f64>::zeros((3, 24))).unwrap();
        }
        true
    });
    let e = read(&p);
    assert!(
        matches!(&e, BarrettReadError::WrongShape { key, got, .. } if key == "palm" && got == &[3, 23]),
        "{e}"
    );

    // Wrong dtype: integer times.
    write_layout(&p, 3, 3, |w| {
        w.add_array("joint_time", &Array1::<i64>::zeros(3)).unwrap();
        true
    });
    let e = read(&p);
    assert!(
        matches!(&e, BarrettReadError::WrongDtype { key, dtype, .. } if key == "joint_time" && dtype == "int64"),
        "{e}"
    );

    // Lengths of one topic disagree.
    write_layout(&p, 3, 3, |w| {
        w.add_array("joint_time", &Array1::<f64>::zeros(4)).unwrap();
        w.add_array("tactile_time", &Array1::<f64>::zeros(3))
            .unwrap();
        for k in ["joint_position", "joint_effort"] {
            w.add_array(k, &Array2::<f64>::zeros((3, 8))).unwrap();
        }
        for k in ["palm", "finger1", "finger2", "finger3"] {
            w.add_array(k, &Array2::<f64>::zeros((3, 24))).unwrap();
        }
        true
    });
    let e = read(&p);
    assert!(
        matches!(
            &e,
            BarrettReadError::LengthMismatch {
                len_a: 4,
                len_b: 3,
                ..
            }
        ),
        "{e}"
    );

    // A topic with no message cannot be aligned.
    write_layout(&p, 0, 3, |_| false);
    let e = read(&p);
    assert!(
        matches!(
            &e,
            BarrettReadError::Align {
                source: AlignError::EmptyStream { stream: "joint" },
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn truncated_and_corrupt_npz_are_errors() {
    let rec = sim_recording(5);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("r.npz");
    write_barrett_npz(&p, &rec, &NpzKeys::default(), false).unwrap();
    let bytes = std::fs::read(&p).unwrap();
    for cut in [bytes.len() / 2, bytes.len() - 10, 30, 0] {
        let q = dir.path().join(format!("cut{cut}.npz"));
        std::fs::write(&q, &bytes[..cut]).unwrap();
        let e = read_barrett_npz(&q, &NpzReadOptions::default()).unwrap_err();
        assert!(matches!(e, BarrettReadError::Corrupt { .. }), "{cut}: {e}");
    }
    // A flipped byte inside the compressed data of the first member.
    let mut bad = bytes.clone();
    bad[200] ^= 0xff;
    let q = dir.path().join("flip.npz");
    std::fs::write(&q, &bad).unwrap();
    assert!(read_barrett_npz(&q, &NpzReadOptions::default()).is_err());
    // Not an npz at all; and no file.
    std::fs::write(&q, b"joint_time,1,2,3\n").unwrap();
    let e = read_barrett_npz(&q, &NpzReadOptions::default()).unwrap_err();
    assert!(matches!(e, BarrettReadError::Corrupt { .. }), "{e}");
    let e = read_barrett_npz(dir.path().join("nope.npz"), &NpzReadOptions::default()).unwrap_err();
    assert!(matches!(e, BarrettReadError::Io { .. }), "{e}");
}

#[test]
fn bad_metadata_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.npz");
    write_layout(&p, 2, 2, |w| {
        let times = Array1::from_vec(vec![0.0, 0.005]);
        w.add_array("joint_time", &times).unwrap();
        w.add_array("tactile_time", &times).unwrap();
        for k in ["joint_position", "joint_effort"] {
            w.add_array(k, &Array2::<f64>::zeros((2, 8))).unwrap();
        }
        for k in ["palm", "finger1", "finger2", "finger3"] {
            w.add_array(k, &Array2::<f64>::zeros((2, 24))).unwrap();
        }
        w.add_array("metadata", &Array1::from_vec(b"{not json".to_vec()))
            .unwrap();
        true
    });
    let e = read_barrett_npz(&p, &NpzReadOptions::default()).unwrap_err();
    assert!(matches!(e, BarrettReadError::Metadata { .. }), "{e}");
    // The streams alone do not need it.
    assert_eq!(
        read_barrett_npz_streams(&p, &NpzKeys::default())
            .unwrap()
            .joints
            .len(),
        2
    );
}

#[test]
fn a_recording_of_another_device_is_not_written() {
    let mut rec = sim_recording(6);
    rec.frames[3].pads.pop();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.npz");
    let e = write_barrett_npz(&p, &rec, &NpzKeys::default(), false).unwrap_err();
    assert!(matches!(e, BarrettReadError::Align { .. }), "{e}");
}

// ---------------------------------------------------------------------------------------------
// A minimal ROS bag 2.0 writer (test code only).
// (tests/support/bag_writer.rs, shared with the fuzz seed generator)

#[path = "support/bag_writer.rs"]
mod bag_writer;
use bag_writer::*;

/// `rec` with its tactile values rounded to f32, as a bag holds them.
fn as_f32(rec: &Recording) -> Recording {
    let mut r = rec.clone();
    for f in &mut r.frames {
        for p in &mut f.pads {
            for v in &mut p.values {
                *v = f64::from(*v as f32);
            }
        }
    }
    r
}

fn assert_same_frames(a: &Recording, b: &Recording) {
    assert_eq!(a.frames.len(), b.frames.len());
    for (x, y) in a.frames.iter().zip(&b.frames) {
        assert!(
            (x.time_s - y.time_s).abs() < 1e-9,
            "{} {}",
            x.time_s,
            y.time_s
        );
        assert_eq!(x.pads, y.pads);
        assert_eq!(x.joint_positions, y.joint_positions);
        assert_eq!(x.joint_torques, y.joint_torques);
    }
}

#[test]
fn a_simulated_recording_round_trips_through_a_bag() {
    let rec = sim_recording(7);
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("squeeze.bag");
    let conns = [joint_conn(), tactile_conn("/bhand_node/tact_array")];
    write_bag(&p, &conns, &messages_of(&rec, 1), 100);
    let meta = RecordingMeta::of(&rec);
    let o = BagOptions {
        meta: meta.clone(),
        ..BagOptions::default()
    };
    let (back, report) = read_barrett_bag(&p, &o).unwrap();
    assert_same_frames(&back, &as_f32(&rec));
    assert_eq!((back.object.clone(), back.trial), (meta.object, meta.trial));
    assert_eq!(report.max_gap_s, 0.0);
    assert_eq!(report.unused_other, 0);
    assert_eq!(report.reordered, 0);
    let topics = bag_topics(&p).unwrap();
    assert_eq!(topics.len(), 2);
    assert_eq!(topics[0].messages, rec.frames.len());

    // Receive times instead of stamps: every message 0.15 / 0.31 ms late, still aligned.
    let o = BagOptions {
        time: TimeSource::BagTime,
        ..BagOptions::default()
    };
    let (back, report) = read_barrett_bag(&p, &o).unwrap();
    assert_eq!(back.frames.len(), rec.frames.len());
    assert!(
        (report.max_gap_s - 160e-6).abs() < 1e-9,
        "{}",
        report.max_gap_s
    );

    // The thesis's other name of the tactile topic.
    let q = dir.path().join("alt.bag");
    let conns = [joint_conn(), tactile_conn("/bhand_node/tactile_array")];
    write_bag(&q, &conns, &messages_of(&rec, 1), 1000);
    let (back, _) = read_barrett_bag(&q, &BagOptions::default()).unwrap();
    assert_same_frames(&back, &as_f32(&rec));
}

fn small_bag(path: &Path, n: usize, edit: impl Fn(usize, &mut Vec<(u32, u64, Vec<u8>)>)) {
    let mut msgs = Vec::new();
    for i in 0..n {
        let t = EPOCH_NS + i as u64 * 5_000_000;
        let v = [0.25f32; 24];
        msgs.push((
            0,
            t,
            joint_msg(i as u32, t, &JOINT_NAMES, &[0.1; 8], &[0.0; 8]),
        ));
        msgs.push((1, t, tactile_msg(i as u32, t, [&v, &v, &v, &v])));
        edit(i, &mut msgs);
    }
    let conns = [joint_conn(), tactile_conn("/bhand_node/tact_array")];
    write_bag(path, &conns, &msgs, 4);
}

#[test]
fn a_missing_topic_lists_the_topics_present() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("j.bag");
    let msgs: Vec<_> = (0..3)
        .map(|i| {
            let t = EPOCH_NS + i * 5_000_000;
            (0, t, joint_msg(0, t, &JOINT_NAMES, &[0.0; 8], &[0.0; 8]))
        })
        .collect();
    write_bag(&p, &[joint_conn()], &msgs, 10);
    let e = read_barrett_bag(&p, &BagOptions::default()).unwrap_err();
    match &e {
        BarrettReadError::MissingTopic { topic, present, .. } => {
            assert!(topic.contains("/bhand_node/tact_array"), "{topic}");
            assert_eq!(
                present,
                &["/joint_states (sensor_msgs/JointState, 3 messages)".to_string()]
            );
        }
        other => panic!("{other}"),
    }
}

#[test]
fn another_message_layout_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("l.bag");
    let mut c = tactile_conn("/bhand_node/tact_array");
    c.definition = c
        .definition
        .replace("float32[] palm", "float32[] palm\nfloat32[] extra");
    let t = EPOCH_NS;
    let v = [0.0f32; 24];
    let msgs = vec![
        (0, t, joint_msg(0, t, &JOINT_NAMES, &[0.0; 8], &[0.0; 8])),
        (1, t, tactile_msg(0, t, [&v, &v, &v, &v])),
    ];
    write_bag(&p, &[joint_conn(), c], &msgs, 10);
    let e = read_barrett_bag(&p, &BagOptions::default()).unwrap_err();
    assert!(
        matches!(&e, BarrettReadError::MessageLayout { reason, .. } if reason.contains("float32[] extra")),
        "{e}"
    );
}

#[test]
fn truncated_unfinished_and_corrupt_bags_say_where() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("ok.bag");
    small_bag(&p, 20, |_, _| {});
    assert_eq!(
        read_barrett_bag(&p, &BagOptions::default())
            .unwrap()
            .0
            .frames
            .len(),
        20
    );
    let bytes = std::fs::read(&p).unwrap();

    // Cut short (a partial copy).
    let q = dir.path().join("cut.bag");
    std::fs::write(&q, &bytes[..bytes.len() * 2 / 3]).unwrap();
    let e = read_barrett_bag(&q, &BagOptions::default()).unwrap_err();
    assert!(
        matches!(&e, BarrettReadError::Corrupt { reason, .. } if reason.contains("cut short") && reason.contains("index at byte")),
        "{e}"
    );
    // Cut inside the header and inside the version line.
    for cut in [100, 5, 0] {
        std::fs::write(&q, &bytes[..cut]).unwrap();
        let e = read_barrett_bag(&q, &BagOptions::default()).unwrap_err();
        assert!(matches!(e, BarrettReadError::Corrupt { .. }), "{cut}: {e}");
    }

    // Never closed: index_pos 0.
    let mut open = bytes.clone();
    let at = find(&open, b"index_pos=").unwrap() + 10;
    open[at..at + 8].copy_from_slice(&0u64.to_le_bytes());
    std::fs::write(&q, &open).unwrap();
    let e = read_barrett_bag(&q, &BagOptions::default()).unwrap_err();
    assert!(e.to_string().contains("never closed"), "{e}");

    // A chunk whose size field lies: an error naming the chunk record, not a panic.
    let mut bad = bytes.clone();
    let at = find(&bad, b"size=").unwrap() + 5;
    bad[at] ^= 0x01;
    std::fs::write(&q, &bad).unwrap();
    let e = read_barrett_bag(&q, &BagOptions::default()).unwrap_err();
    assert!(
        matches!(&e, BarrettReadError::Corrupt { reason, .. } if reason.contains("record 0 of the chunk section")),
        "{e}"
    );

    // Another format.
    std::fs::write(&q, b"#ROSBAG V1.2\nfoo").unwrap();
    let e = read_barrett_bag(&q, &BagOptions::default()).unwrap_err();
    assert!(e.to_string().contains("only `#ROSBAG V2.0`"), "{e}");
    std::fs::write(&q, b"\x89HDF\r\n").unwrap();
    let e = read_barrett_bag(&q, &BagOptions::default()).unwrap_err();
    assert!(e.to_string().contains("not a ROS 1 bag"), "{e}");
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

#[test]
fn a_bad_message_is_reported_with_its_index() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("m.bag");
    small_bag(&p, 10, |i, msgs| {
        if i == 6 {
            let t = EPOCH_NS + 6 * 5_000_000;
            let v = [0.0f32; 24];
            let short = [0.0f32; 23];
            msgs.pop();
            msgs.push((1, t, tactile_msg(6, t, [&v, &short, &v, &v])));
        }
    });
    let e = read_barrett_bag(&p, &BagOptions::default()).unwrap_err();
    assert!(
        matches!(&e, BarrettReadError::Decode { index: 6, reason, .. } if reason.contains("`finger2` has 23 cells")),
        "{e}"
    );
}

#[test]
fn unset_stamps_need_the_bag_time() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.bag");
    let v = [0.0f32; 24];
    let msgs: Vec<_> = (0..4u64)
        .flat_map(|i| {
            let t = EPOCH_NS + i * 5_000_000;
            [
                (0, t, joint_msg(0, 0, &JOINT_NAMES, &[0.0; 8], &[0.0; 8])),
                (1, t, tactile_msg(0, 0, [&v, &v, &v, &v])),
            ]
        })
        .collect();
    write_bag(
        &p,
        &[joint_conn(), tactile_conn("/bhand_node/tact_array")],
        &msgs,
        3,
    );
    let e = read_barrett_bag(&p, &BagOptions::default()).unwrap_err();
    assert!(e.to_string().contains("TimeSource::BagTime"), "{e}");
    let o = BagOptions {
        time: TimeSource::BagTime,
        ..BagOptions::default()
    };
    let (rec, _) = read_barrett_bag(&p, &o).unwrap();
    assert_eq!(rec.frames.len(), 4);
    assert!((rec.frames[3].time_s - 0.015).abs() < 1e-12);
}

#[test]
fn a_late_tactile_message_fails_or_is_dropped_and_listed() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("g.bag");
    small_bag(&p, 10, |i, msgs| {
        if i == 9 {
            let t = EPOCH_NS + 2_000_000_000; // 2 s after the start, no joint state near it
            let v = [0.0f32; 24];
            msgs.push((1, t, tactile_msg(10, t, [&v, &v, &v, &v])));
        }
    });
    let e = read_barrett_bag(&p, &BagOptions::default()).unwrap_err();
    assert!(
        matches!(
            &e,
            BarrettReadError::Align {
                source: AlignError::Gap { time_s, .. },
                ..
            } if (*time_s - 2.0).abs() < 1e-9
        ),
        "{e}"
    );
    let o = BagOptions {
        align: AlignOptions {
            gap_policy: GapPolicy::Drop,
            ..AlignOptions::default()
        },
        ..BagOptions::default()
    };
    let (rec, report) = read_barrett_bag(&p, &o).unwrap();
    assert_eq!(rec.frames.len(), 10);
    assert_eq!(report.dropped_s, vec![2.0]);
}

// ---------------------------------------------------------------------------------------------
// Alignment invariants.

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn alignment_takes_the_nearest_and_accounts_for_every_frame(
        jt in proptest::collection::vec(0u32..2000, 1..40),
        tt in proptest::collection::vec(0u32..2000, 1..40),
        max_gap_ms in 0u32..20,
    ) {
        let ms = |v: u32| f64::from(v) * 1e-3;
        let s = BarrettStreams {
            joints: jt.iter().map(|&t| JointSample {
                time_s: ms(t), position_rad: [ms(t); 8], effort_nm: [0.0; 8],
            }).collect(),
            tactile: tt.iter().map(|&t| TactileSample { time_s: ms(t), pads: [[0.0; 24]; 4] })
                .collect(),
        };
        let o = AlignOptions {
            max_gap_s: ms(max_gap_ms) + 1e-9,
            gap_policy: GapPolicy::Drop,
            rebase_time: false,
            ..AlignOptions::default()
        };
        match align(&s, &o, RecordingMeta::default()) {
            Ok((rec, rep)) => {
                prop_assert_eq!(rep.n_frames + rep.dropped_s.len(), tt.len());
                prop_assert_eq!(rec.frames.len(), rep.n_frames);
                for f in &rec.frames {
                    // The joint sample's position holds its own time.
                    let picked = f.joint_positions[0];
                    let best = jt.iter().map(|&t| (ms(t) - f.time_s).abs()).fold(f64::MAX, f64::min);
                    prop_assert!(((picked - f.time_s).abs() - best).abs() < 1e-12);
                    prop_assert!(best <= o.max_gap_s);
                }
                for w in rec.frames.windows(2) {
                    prop_assert!(w[0].time_s <= w[1].time_s);
                }
            }
            Err(AlignError::NoFrames { .. }) => {
                // Then every tactile message is farther than the tolerance from every joint one.
                for &t in &tt {
                    let best = jt.iter().map(|&j| (ms(j) - ms(t)).abs()).fold(f64::MAX, f64::min);
                    prop_assert!(best > o.max_gap_s);
                }
            }
            Err(e) => prop_assert!(false, "{e}"),
        }
    }
}

#[test]
fn gripper_trait_is_what_the_sim_reports() {
    // The readers' pad and joint order is the simulator's.
    let sim = BarrettSim::new(BarrettSpec::default(), 1).unwrap();
    let pads: Vec<&str> = sim.pads().iter().map(|p| p.name.as_str()).collect();
    assert_eq!(pads, ["palm", "finger1", "finger2", "finger3"]);
    let joints: Vec<&str> = sim.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(joints, JOINT_NAMES);
}

#[test]
fn the_writer_gives_the_same_bytes_every_time() {
    let rec = sim_recording(8);
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a.npz"), dir.path().join("b.npz"));
    write_barrett_npz(&a, &rec, &NpzKeys::default(), false).unwrap();
    write_barrett_npz(&b, &rec, &NpzKeys::default(), false).unwrap();
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

/// Not a test: writes `$TACTILE_NPZ_OUT` (a simulated squeeze) for a manual check with NumPy,
/// and reads `$TACTILE_NPZ_IN` (a file NumPy wrote) if set. Run with `--ignored`.
#[test]
#[ignore = "manual NumPy interop check"]
fn numpy_interop_files() {
    if let Ok(out) = std::env::var("TACTILE_NPZ_OUT") {
        write_barrett_npz(&out, &sim_recording(3), &NpzKeys::default(), true).unwrap();
    }
    if let Ok(inp) = std::env::var("TACTILE_NPZ_IN") {
        let (rec, rep) = read_barrett_npz(&inp, &NpzReadOptions::default()).unwrap();
        println!(
            "read {} frames, first {:?}, palm[0] {:?}, report {rep:?}",
            rec.frames.len(),
            rec.frames[0].time_s,
            &rec.frames[1].pads[0].values[..3]
        );
    }
}
