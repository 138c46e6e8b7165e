//! A minimal ROS bag 2.0 writer (test and tool code only): records, one uncompressed chunk
//! per `chunk_len` messages, index data, connection and chunk-info records in the index
//! section, following the format description of the ROS wiki ("Bags/Format/2.0"). Used by
//! `tests/barrett_readers.rs` and by the fuzz seed generator
//! (`examples/fuzz_seeds.rs`); see `tests/barrett_readers.rs` for the md5 sums.
#![allow(dead_code)]

use std::path::Path;

use tactile_core::Recording;
use tactile_hw::barrett::JOINT_NAMES;

pub(crate) const JOINT_STATE_DEF: &str = "Header header\n\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n\n================================================================================\nMSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n";
pub(crate) const TACTILE_DEF: &str = "Header header\n\n# array sensor of the finger 1\nfloat32[] finger1\n# array sensor of the finger 2\nfloat32[] finger2\n# array sensor of the finger 3\nfloat32[] finger3\n# array sensor of the palm\nfloat32[] palm\n\n================================================================================\nMSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n";

pub(crate) struct BagConn {
    pub(crate) topic: String,
    pub(crate) msg_type: String,
    pub(crate) md5: String,
    pub(crate) definition: String,
}

pub(crate) fn joint_conn() -> BagConn {
    BagConn {
        topic: "/joint_states".into(),
        msg_type: "sensor_msgs/JointState".into(),
        md5: "3066dcd76a6cfaef579bd0f34173e9fd".into(),
        definition: JOINT_STATE_DEF.into(),
    }
}

pub(crate) fn tactile_conn(topic: &str) -> BagConn {
    BagConn {
        topic: topic.into(),
        msg_type: "bhand_controller/TactileArray".into(),
        md5: "c13cabdf3bf4be5ec7e27247c9867860".into(),
        definition: TACTILE_DEF.into(),
    }
}

pub(crate) fn field(name: &str, value: &[u8]) -> Vec<u8> {
    let mut f = ((name.len() + 1 + value.len()) as u32)
        .to_le_bytes()
        .to_vec();
    f.extend(name.as_bytes());
    f.push(b'=');
    f.extend(value);
    f
}

pub(crate) fn record(header: &[Vec<u8>], data: &[u8]) -> Vec<u8> {
    let h: Vec<u8> = header.concat();
    let mut r = (h.len() as u32).to_le_bytes().to_vec();
    r.extend(h);
    r.extend((data.len() as u32).to_le_bytes());
    r.extend(data);
    r
}

pub(crate) fn time_bytes(ns: u64) -> Vec<u8> {
    let mut b = ((ns / 1_000_000_000) as u32).to_le_bytes().to_vec();
    b.extend(((ns % 1_000_000_000) as u32).to_le_bytes());
    b
}

pub(crate) fn conn_record(id: u32, c: &BagConn) -> Vec<u8> {
    let data = [
        field("topic", c.topic.as_bytes()),
        field("type", c.msg_type.as_bytes()),
        field("md5sum", c.md5.as_bytes()),
        field("message_definition", c.definition.as_bytes()),
        field("callerid", b"/bhand_node"),
    ]
    .concat();
    record(
        &[
            field("op", &[0x07]),
            field("conn", &id.to_le_bytes()),
            field("topic", c.topic.as_bytes()),
        ],
        &data,
    )
}

/// Write a bag of `conns` and `msgs` (connection index, receive time ns, serialized
/// message), `chunk_len` messages per chunk.
pub(crate) fn write_bag(
    path: &Path,
    conns: &[BagConn],
    msgs: &[(u32, u64, Vec<u8>)],
    chunk_len: usize,
) {
    let mut out = b"#ROSBAG V2.0\n".to_vec();
    let header_at = out.len();
    out.extend(vec![0u8; 4096]); // placeholder for the bag header record
    let mut chunk_infos = Vec::new();
    for part in msgs.chunks(chunk_len.max(1)) {
        let chunk_pos = out.len() as u64;
        let mut data = Vec::new();
        let mut index: Vec<Vec<(u64, u32)>> = vec![Vec::new(); conns.len()];
        // Every connection before its first message in this chunk.
        for (id, c) in conns.iter().enumerate() {
            if part.iter().any(|m| m.0 as usize == id) {
                data.extend(conn_record(id as u32, c));
            }
        }
        for (conn, t, bytes) in part {
            index[*conn as usize].push((*t, data.len() as u32));
            data.extend(record(
                &[
                    field("op", &[0x02]),
                    field("conn", &conn.to_le_bytes()),
                    field("time", &time_bytes(*t)),
                ],
                bytes,
            ));
        }
        out.extend(record(
            &[
                field("op", &[0x05]),
                field("compression", b"none"),
                field("size", &(data.len() as u32).to_le_bytes()),
            ],
            &data,
        ));
        for (id, entries) in index.iter().enumerate() {
            if entries.is_empty() {
                continue;
            }
            let mut d = Vec::new();
            for (t, off) in entries {
                d.extend(time_bytes(*t));
                d.extend(off.to_le_bytes());
            }
            out.extend(record(
                &[
                    field("op", &[0x04]),
                    field("ver", &1u32.to_le_bytes()),
                    field("conn", &(id as u32).to_le_bytes()),
                    field("count", &(entries.len() as u32).to_le_bytes()),
                ],
                &d,
            ));
        }
        let start = part.iter().map(|m| m.1).min().unwrap_or(0);
        let end = part.iter().map(|m| m.1).max().unwrap_or(0);
        let counts: Vec<(u32, u32)> = index
            .iter()
            .enumerate()
            .filter(|(_, e)| !e.is_empty())
            .map(|(id, e)| (id as u32, e.len() as u32))
            .collect();
        chunk_infos.push((chunk_pos, start, end, counts));
    }
    let index_pos = out.len() as u64;
    for (id, c) in conns.iter().enumerate() {
        out.extend(conn_record(id as u32, c));
    }
    for (pos, start, end, counts) in &chunk_infos {
        let mut d = Vec::new();
        for (c, n) in counts {
            d.extend(c.to_le_bytes());
            d.extend(n.to_le_bytes());
        }
        out.extend(record(
            &[
                field("op", &[0x06]),
                field("ver", &1u32.to_le_bytes()),
                field("chunk_pos", &pos.to_le_bytes()),
                field("start_time", &time_bytes(*start)),
                field("end_time", &time_bytes(*end)),
                field("count", &(counts.len() as u32).to_le_bytes()),
            ],
            &d,
        ));
    }
    // The bag header record, padded with spaces to 4096 bytes.
    let fields = [
        field("op", &[0x03]),
        field("index_pos", &index_pos.to_le_bytes()),
        field("conn_count", &(conns.len() as u32).to_le_bytes()),
        field("chunk_count", &(chunk_infos.len() as u32).to_le_bytes()),
    ];
    let hlen: usize = fields.iter().map(Vec::len).sum();
    let pad = vec![b' '; 4096 - 4 - hlen - 4];
    let rec = record(&fields, &pad);
    assert_eq!(rec.len(), 4096);
    out[header_at..header_at + 4096].copy_from_slice(&rec);
    std::fs::write(path, out).unwrap();
}

pub(crate) fn ros_header(seq: u32, stamp_ns: u64) -> Vec<u8> {
    let mut b = seq.to_le_bytes().to_vec();
    b.extend(time_bytes(stamp_ns));
    b.extend(0u32.to_le_bytes()); // empty frame_id
    b
}

pub(crate) fn joint_msg(
    seq: u32,
    stamp_ns: u64,
    names: &[&str],
    pos: &[f64],
    eff: &[f64],
) -> Vec<u8> {
    let mut b = ros_header(seq, stamp_ns);
    b.extend((names.len() as u32).to_le_bytes());
    for n in names {
        b.extend((n.len() as u32).to_le_bytes());
        b.extend(n.as_bytes());
    }
    for a in [pos, &vec![0.0; pos.len()][..], eff] {
        b.extend((a.len() as u32).to_le_bytes());
        for v in a {
            b.extend(v.to_le_bytes());
        }
    }
    b
}

/// `pads` in the message's order: finger1, finger2, finger3, palm.
pub(crate) fn tactile_msg(seq: u32, stamp_ns: u64, pads: [&[f32]; 4]) -> Vec<u8> {
    let mut b = ros_header(seq, stamp_ns);
    for p in pads {
        b.extend((p.len() as u32).to_le_bytes());
        for v in p {
            b.extend(v.to_le_bytes());
        }
    }
    b
}

pub(crate) const EPOCH_NS: u64 = 1_590_000_000_000_000_000; // May 2020, the thesis's recordings

/// The messages of a recording as the `bhand_node` would publish them: per frame a joint
/// state (names in the driver's dict order, not `JOINT_NAMES` order) and a tactile array,
/// both stamped with the frame's time; tactile values as f32.
pub(crate) fn messages_of(rec: &Recording, tactile_conn_id: u32) -> Vec<(u32, u64, Vec<u8>)> {
    let order = [6usize, 7, 3, 4, 5, 0, 1, 2];
    let names: Vec<&str> = order.iter().map(|&i| JOINT_NAMES[i]).collect();
    let mut msgs = Vec::new();
    for (i, f) in rec.frames.iter().enumerate() {
        let stamp = EPOCH_NS + (f.time_s * 1e9).round() as u64;
        let pos: Vec<f64> = order.iter().map(|&k| f.joint_positions[k]).collect();
        let eff: Vec<f64> = order.iter().map(|&k| f.joint_torques[k]).collect();
        msgs.push((
            0,
            stamp + 150_000,
            joint_msg(i as u32, stamp, &names, &pos, &eff),
        ));
        let pad = |name: &str| -> Vec<f32> {
            f.pad(name)
                .unwrap()
                .values
                .iter()
                .map(|v| *v as f32)
                .collect()
        };
        let (f1, f2, f3, palm) = (pad("finger1"), pad("finger2"), pad("finger3"), pad("palm"));
        msgs.push((
            tactile_conn_id,
            stamp + 310_000,
            tactile_msg(i as u32, stamp, [&f1, &f2, &f3, &palm]),
        ));
    }
    msgs
}
