//! ROS 1 bags (format 2.0) of the Barrett Hand: `/joint_states` and
//! `/bhand_node/tact_array` → [`Recording`].
//!
//! The bag's records and chunks (uncompressed, bz2 or lz4) are read by the `rosbag` crate
//! (pure Rust, read-only). The two message types are decoded here from their ROS 1
//! serialization (little-endian; a `string` or an array is a `u32` length then its items):
//!
//! - `sensor_msgs/JointState`: `Header header` (`u32 seq`, `time stamp` = `u32 sec` +
//!   `u32 nsec`, `string frame_id`), `string[] name`, `float64[] position`,
//!   `float64[] velocity`, `float64[] effort`. Joints are matched **by name** to
//!   `JOINT_NAMES` (the `bhand_node` fills the message in the order of a Python dict, so the
//!   index order is not to be trusted); other joints are ignored, a missing one is an error.
//!   `position` and `effort` need one value per name; `velocity` is skipped.
//! - `bhand_controller/TactileArray` (the Robotnik `barrett_hand` driver's message):
//!   `Header header`, `float32[] finger1`, `float32[] finger2`, `float32[] finger3`,
//!   `float32[] palm`, 24 values each (N/cm²).
//!
//! Before decoding, each topic's `message_definition` (stored in the bag with its
//! connection) is compared field by field with the layout above; a different layout is a
//! [`BarrettReadError::MessageLayout`] error naming the first difference. Every message
//! must be consumed exactly (no bytes left over).
//!
//! Time of a message: its `header.stamp` by default ([`TimeSource::HeaderStamp`]; the
//! `bhand_node` stamps both messages of a control cycle with one time), or the time the
//! recorder received it ([`TimeSource::BagTime`]). Times are rebased in integer nanoseconds
//! (exact) when [`AlignOptions::rebase_time`] is set, then aligned by [`align`].
//!
//! The tactile topic is `/bhand_node/tact_array` (Table 2.1 of the thesis); the thesis's
//! text also calls it `/bhand_node/tactile_array`, so both are looked for, in that order
//! ([`BagOptions::tactile_topics`]).
//!
//! # Truncated and unfinished bags
//! The bag header is checked before the `rosbag` crate sees the file: a file cut short
//! (its header points to an index past the end of the file) or never closed (index position
//! 0, as `rosbag record` leaves a `.bag.active`) is a [`BarrettReadError::Corrupt`] error
//! that says where it ends and what to run (`rosbag reindex`); a record broken inside the
//! chunk section fails with the chunk and the number of messages read before it. Nothing is
//! returned from a broken bag (a partial recording would look complete).

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

use rosbag::{ChunkRecord, MessageRecord, RosBag};
use tactile_core::Recording;
use tactile_hw::barrett::{CELLS_PER_PAD, JOINT_NAMES};

use super::barrett::{
    AlignOptions, AlignReport, BarrettReadError, BarrettResult, BarrettStreams, JointSample,
    N_JOINTS, N_PADS, RecordingMeta, TactileSample, align,
};

/// The joint-state topic.
pub const JOINT_STATES_TOPIC: &str = "/joint_states";
/// The tactile topic (Table 2.1 of the thesis).
pub const TACT_ARRAY_TOPIC: &str = "/bhand_node/tact_array";
/// The tactile topic as the thesis's §2.1.4 names it.
pub const TACTILE_ARRAY_TOPIC_ALT: &str = "/bhand_node/tactile_array";
/// Message type of [`JOINT_STATES_TOPIC`].
pub const JOINT_STATE_TYPE: &str = "sensor_msgs/JointState";
/// Message type of [`TACT_ARRAY_TOPIC`].
pub const TACTILE_ARRAY_TYPE: &str = "bhand_controller/TactileArray";

/// Fields of `sensor_msgs/JointState` (type, name).
const JOINT_STATE_FIELDS: [(&str, &str); 5] = [
    ("Header", "header"),
    ("string[]", "name"),
    ("float64[]", "position"),
    ("float64[]", "velocity"),
    ("float64[]", "effort"),
];
/// Fields of `bhand_controller/TactileArray` (type, name).
const TACTILE_ARRAY_FIELDS: [(&str, &str); 5] = [
    ("Header", "header"),
    ("float32[]", "finger1"),
    ("float32[]", "finger2"),
    ("float32[]", "finger3"),
    ("float32[]", "palm"),
];
/// Position in `PAD_NAMES` (palm, finger1, finger2, finger3) of the message's arrays
/// (finger1, finger2, finger3, palm).
const PAD_OF_FIELD: [usize; N_PADS] = [1, 2, 3, 0];

/// Which time a message gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TimeSource {
    /// The message's `header.stamp` (default).
    #[default]
    HeaderStamp,
    /// The time the recorder received the message (the bag record's time).
    BagTime,
}

/// Options of [`read_barrett_bag`].
#[derive(Debug, Clone, PartialEq)]
pub struct BagOptions {
    /// Joint-state topic. Default [`JOINT_STATES_TOPIC`].
    pub joint_topic: String,
    /// Tactile topics to look for; the first one the bag has is read. Default
    /// [`TACT_ARRAY_TOPIC`], then [`TACTILE_ARRAY_TOPIC_ALT`].
    pub tactile_topics: Vec<String>,
    /// Which time a message gets. Default [`TimeSource::HeaderStamp`].
    pub time: TimeSource,
    /// How the topics are aligned.
    pub align: AlignOptions,
    /// The recording's metadata (a bag holds none of it).
    pub meta: RecordingMeta,
}

impl Default for BagOptions {
    fn default() -> Self {
        Self {
            joint_topic: JOINT_STATES_TOPIC.into(),
            tactile_topics: vec![TACT_ARRAY_TOPIC.into(), TACTILE_ARRAY_TOPIC_ALT.into()],
            time: TimeSource::HeaderStamp,
            align: AlignOptions::default(),
            meta: RecordingMeta::default(),
        }
    }
}

/// One topic of a bag.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BagTopic {
    /// Topic name.
    pub topic: String,
    /// Message type.
    pub msg_type: String,
    /// Messages on it.
    pub messages: usize,
}

struct Conn {
    topic: String,
    msg_type: String,
    definition: String,
}

struct RawMessage {
    conn: u32,
    bag_time_ns: u64,
    data: Vec<u8>,
}

struct BagContents {
    conns: BTreeMap<u32, Conn>,
    messages: Vec<RawMessage>,
}

fn le_u32(b: &[u8]) -> u32 {
    u32::from_le_bytes([b[0], b[1], b[2], b[3]])
}

/// Check the version line and the bag header record, so a truncated or unfinished file is
/// reported (the `rosbag` crate would index past its end).
fn check_header(path: &Path) -> BarrettResult<()> {
    const VERSION: &[u8] = b"#ROSBAG V2.0\n";
    let file_len = std::fs::metadata(path)
        .map_err(|e| BarrettReadError::io(path, e))?
        .len();
    let mut head = Vec::new();
    std::fs::File::open(path)
        .map_err(|e| BarrettReadError::io(path, e))?
        .take(1 << 16)
        .read_to_end(&mut head)
        .map_err(|e| BarrettReadError::io(path, e))?;
    if !head.starts_with(VERSION) {
        let line: String = head
            .iter()
            .take(16)
            .take_while(|b| **b != b'\n')
            .map(|b| char::from(*b))
            .collect();
        let reason = if line.starts_with("#ROSBAG V") {
            format!(
                "bag format `{}`; only `#ROSBAG V2.0` (ROS 1 since C Turtle) is read",
                tactile_core::quote::quote(&line)
            )
        } else if head.len() < VERSION.len() && VERSION.starts_with(&head) {
            format!(
                "the file ends after {} bytes, inside its version line",
                head.len()
            )
        } else {
            "not a ROS 1 bag (it does not start with `#ROSBAG V2.0`)".into()
        };
        return Err(BarrettReadError::corrupt(path, reason));
    }
    let short = |what: &str| {
        BarrettReadError::corrupt(
            path,
            format!("the file ends after {file_len} bytes, inside its {what}"),
        )
    };
    let rest = &head[VERSION.len()..];
    if rest.len() < 4 {
        return Err(short("bag header record"));
    }
    let hlen = le_u32(rest) as usize;
    let fields = rest
        .get(4..4 + hlen)
        .ok_or_else(|| short("bag header record"))?;
    let mut index_pos = None;
    let mut f = fields;
    while !f.is_empty() {
        let flen = if f.len() >= 4 {
            le_u32(f) as usize
        } else {
            usize::MAX
        };
        let field = f
            .get(4..4usize.saturating_add(flen))
            .ok_or_else(|| BarrettReadError::corrupt(path, "the bag header record is malformed"))?;
        if let Some(v) = field.strip_prefix(b"index_pos=")
            && v.len() == 8
        {
            index_pos = Some(u64::from_le_bytes(v.try_into().unwrap_or([0; 8])));
        }
        f = &f[4 + flen..];
    }
    let index_pos = index_pos
        .ok_or_else(|| BarrettReadError::corrupt(path, "the bag header has no index_pos field"))?;
    let after_hdr = rest
        .get(4 + hlen..4 + hlen + 4)
        .ok_or_else(|| short("bag header record"))?;
    let start = (VERSION.len() + 4 + hlen + 4) as u64 + u64::from(le_u32(after_hdr));
    if start > file_len {
        return Err(short("bag header record"));
    }
    if index_pos == 0 {
        return Err(BarrettReadError::corrupt(
            path,
            "the bag was never closed (its header has no index: a `rosbag record` that was killed leaves such a `.bag.active`); run `rosbag reindex` on it",
        ));
    }
    if index_pos > file_len {
        return Err(BarrettReadError::corrupt(
            path,
            format!(
                "the file is cut short: it has {file_len} bytes but its header puts the index at byte {index_pos}; copy it again, or run `rosbag reindex` to recover the chunks before the cut"
            ),
        ));
    }
    if index_pos < start {
        return Err(BarrettReadError::corrupt(
            path,
            format!(
                "its header puts the index at byte {index_pos}, inside the header (the records start at byte {start})"
            ),
        ));
    }
    Ok(())
}

/// Read every connection and message of the chunk section.
fn read_contents(path: &Path) -> BarrettResult<BagContents> {
    check_header(path)?;
    let bag = RosBag::new(path).map_err(|e| {
        if e.kind() == std::io::ErrorKind::InvalidData {
            BarrettReadError::corrupt(path, e.to_string())
        } else {
            BarrettReadError::io(path, e)
        }
    })?;
    let mut out = BagContents {
        conns: BTreeMap::new(),
        messages: Vec::new(),
    };
    let broke = |chunk: usize, n: usize, e: rosbag::Error| {
        BarrettReadError::corrupt(
            path,
            format!("record {chunk} of the chunk section, after {n} messages: {e}"),
        )
    };
    for (c, record) in bag.chunk_records().enumerate() {
        let n = out.messages.len();
        match record.map_err(|e| broke(c, n, e))? {
            ChunkRecord::Chunk(chunk) => {
                for m in chunk.messages() {
                    match m.map_err(|e| broke(c, out.messages.len(), e))? {
                        MessageRecord::Connection(conn) => {
                            out.conns.insert(
                                conn.id,
                                Conn {
                                    topic: conn.topic.to_string(),
                                    msg_type: conn.tp.to_string(),
                                    definition: conn.message_definition.to_string(),
                                },
                            );
                        }
                        MessageRecord::MessageData(d) => out.messages.push(RawMessage {
                            conn: d.conn_id,
                            bag_time_ns: d.time,
                            data: d.data.to_vec(),
                        }),
                    }
                }
            }
            ChunkRecord::IndexData(_) => {}
        }
    }
    if let Some(m) = out
        .messages
        .iter()
        .find(|m| !out.conns.contains_key(&m.conn))
    {
        return Err(BarrettReadError::corrupt(
            path,
            format!(
                "a message (bag time {} ns) refers to connection {}, which the bag never defines",
                m.bag_time_ns, m.conn
            ),
        ));
    }
    Ok(out)
}

fn topics_of(c: &BagContents) -> Vec<BagTopic> {
    let mut t: BTreeMap<(&str, &str), usize> = BTreeMap::new();
    for conn in c.conns.values() {
        t.entry((&conn.topic, &conn.msg_type)).or_default();
    }
    for m in &c.messages {
        let conn = &c.conns[&m.conn];
        *t.entry((&conn.topic, &conn.msg_type)).or_default() += 1;
    }
    t.into_iter()
        .map(|((topic, msg_type), messages)| BagTopic {
            topic: topic.into(),
            msg_type: msg_type.into(),
            messages,
        })
        .collect()
}

/// The topics of a bag with their types and message counts (sorted by name).
///
/// # Errors
/// [`BarrettReadError::Io`], [`BarrettReadError::Corrupt`].
pub fn bag_topics(path: impl AsRef<Path>) -> BarrettResult<Vec<BagTopic>> {
    Ok(topics_of(&read_contents(path.as_ref())?))
}

/// The fields (type, name) of the main message of a `message_definition`: the text before
/// the first `====` line, without comments, blank lines and constants.
fn definition_fields(def: &str) -> Vec<(String, String)> {
    def.lines()
        .take_while(|l| !l.starts_with("=="))
        .filter_map(|l| {
            let l = l.split('#').next().unwrap_or("").trim();
            if l.is_empty() || l.contains('=') {
                return None;
            }
            let mut it = l.split_whitespace();
            let ty = it.next()?;
            let name = it.next()?;
            let ty = if ty == "std_msgs/Header" {
                "Header"
            } else {
                ty
            };
            Some((ty.to_string(), name.to_string()))
        })
        .collect()
}

/// Check a connection's layout against `expected` (see the module docs).
fn check_layout(
    path: &Path,
    conn: &Conn,
    expected_type: &str,
    expected: &[(&str, &str)],
) -> BarrettResult<()> {
    let err = |reason: String| BarrettReadError::MessageLayout {
        path: path.to_path_buf(),
        topic: conn.topic.clone(),
        msg_type: conn.msg_type.clone(),
        reason,
    };
    let fields = definition_fields(&conn.definition);
    if fields.is_empty() {
        // Some writers leave the definition out; then the type name is all there is.
        return if conn.msg_type == expected_type {
            Ok(())
        } else {
            Err(err(format!(
                "the bag stores no message definition and the type is not {expected_type}"
            )))
        };
    }
    let want: Vec<String> = expected.iter().map(|(t, n)| format!("{t} {n}")).collect();
    let got: Vec<String> = fields.iter().map(|(t, n)| format!("{t} {n}")).collect();
    if want != got {
        let first = want
            .iter()
            .zip(&got)
            .position(|(a, b)| a != b)
            .unwrap_or(want.len().min(got.len()));
        return Err(err(format!(
            "field {first} is `{}`, expected `{}` (the layout read is {expected_type}: {})",
            got.get(first).map_or("(none)", String::as_str),
            want.get(first).map_or("(none)", String::as_str),
            want.join("; ")
        )));
    }
    Ok(())
}

/// A little-endian reader of one serialized message.
struct Cur<'a> {
    b: &'a [u8],
    pos: usize,
}

impl<'a> Cur<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self.pos.checked_add(n).filter(|e| *e <= self.b.len());
        match end {
            Some(end) => {
                let s = &self.b[self.pos..end];
                self.pos = end;
                Ok(s)
            }
            None => Err(format!(
                "the message ends at byte {} inside {what} (needs {n} more bytes from byte {})",
                self.b.len(),
                self.pos
            )),
        }
    }

    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(le_u32(self.take(4, what)?))
    }

    fn string(&mut self, what: &str) -> Result<String, String> {
        let n = self.u32(what)? as usize;
        let s = self.take(n, what)?;
        String::from_utf8(s.to_vec()).map_err(|_| format!("{what} is not UTF-8"))
    }

    /// Header; returns the stamp in nanoseconds.
    fn header(&mut self) -> Result<u64, String> {
        let _seq = self.u32("header.seq")?;
        let sec = self.u32("header.stamp")?;
        let nsec = self.u32("header.stamp")?;
        let _frame = self.string("header.frame_id")?;
        Ok(u64::from(sec) * 1_000_000_000 + u64::from(nsec))
    }

    fn f64s(&mut self, what: &str) -> Result<Vec<f64>, String> {
        let n = self.u32(what)? as usize;
        let b = self.take(n.checked_mul(8).ok_or(format!("{what}: bad length"))?, what)?;
        Ok(b.chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
            .collect())
    }

    fn f32s(&mut self, what: &str) -> Result<Vec<f32>, String> {
        let n = self.u32(what)? as usize;
        let b = self.take(n.checked_mul(4).ok_or(format!("{what}: bad length"))?, what)?;
        Ok(b.chunks_exact(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap_or([0; 4])))
            .collect())
    }

    fn end(&self) -> Result<(), String> {
        if self.pos == self.b.len() {
            Ok(())
        } else {
            Err(format!(
                "{} bytes are left after the last field (the message has more fields than the layout read)",
                self.b.len() - self.pos
            ))
        }
    }
}

/// Decode a `sensor_msgs/JointState`: (stamp ns, positions, efforts) in `JOINT_NAMES` order.
fn decode_joint_state(b: &[u8]) -> Result<(u64, [f64; N_JOINTS], [f64; N_JOINTS]), String> {
    let mut c = Cur { b, pos: 0 };
    let stamp = c.header()?;
    let n = c.u32("name")? as usize;
    let mut names = Vec::with_capacity(n.min(64));
    for i in 0..n {
        names.push(c.string(&format!("name[{i}]"))?);
    }
    let position = c.f64s("position")?;
    let _velocity = c.f64s("velocity")?;
    let effort = c.f64s("effort")?;
    c.end()?;
    if position.len() != names.len() || effort.len() != names.len() {
        return Err(format!(
            "{} names but {} positions and {} efforts; the Barrett reader needs one position and one effort per joint",
            names.len(),
            position.len(),
            effort.len()
        ));
    }
    let mut p = [0.0; N_JOINTS];
    let mut e = [0.0; N_JOINTS];
    for (k, joint) in JOINT_NAMES.iter().enumerate() {
        let i = names
            .iter()
            .position(|n| n == joint)
            .ok_or_else(|| format!("no joint `{joint}`; the message names {names:?}"))?;
        p[k] = position[i];
        e[k] = effort[i];
    }
    Ok((stamp, p, e))
}

/// Decode a `bhand_controller/TactileArray`: (stamp ns, pads in `PAD_NAMES` order).
fn decode_tactile_array(b: &[u8]) -> Result<(u64, [[f64; CELLS_PER_PAD]; N_PADS]), String> {
    let mut c = Cur { b, pos: 0 };
    let stamp = c.header()?;
    let mut pads = [[0.0; CELLS_PER_PAD]; N_PADS];
    for (field, &(_, name)) in TACTILE_ARRAY_FIELDS[1..].iter().enumerate() {
        let v = c.f32s(name)?;
        if v.len() != CELLS_PER_PAD {
            return Err(format!(
                "`{name}` has {} cells, a Barrett pad has {CELLS_PER_PAD}",
                v.len()
            ));
        }
        for (dst, src) in pads[PAD_OF_FIELD[field]].iter_mut().zip(v) {
            *dst = f64::from(src);
        }
    }
    c.end()?;
    Ok((stamp, pads))
}

/// Read the two topics of a Barrett bag as streams (not aligned; times in seconds, rebased
/// in integer nanoseconds on the earliest message of either topic when
/// `options.align.rebase_time`).
///
/// # Errors
/// [`BarrettReadError::Io`]; [`BarrettReadError::Corrupt`] for a truncated, unfinished or
/// corrupt bag; [`BarrettReadError::MissingTopic`] naming the topic and listing those
/// present; [`BarrettReadError::MessageLayout`] for a topic of another layout;
/// [`BarrettReadError::Decode`] for a message that does not decode (too short, extra
/// bytes, a missing joint, a pad of another size, all stamps zero with
/// [`TimeSource::HeaderStamp`]).
pub fn read_barrett_bag_streams(
    path: impl AsRef<Path>,
    options: &BagOptions,
) -> BarrettResult<BarrettStreams> {
    let path = path.as_ref();
    let contents = read_contents(path)?;
    let present = || {
        topics_of(&contents)
            .into_iter()
            .map(|t| format!("{} ({}, {} messages)", t.topic, t.msg_type, t.messages))
            .collect::<Vec<_>>()
    };
    let conns_of = |topic: &str| -> Vec<u32> {
        contents
            .conns
            .iter()
            .filter(|(_, c)| c.topic == topic)
            .map(|(id, _)| *id)
            .collect()
    };
    let joint_conns = conns_of(&options.joint_topic);
    if joint_conns.is_empty() {
        return Err(BarrettReadError::MissingTopic {
            path: path.to_path_buf(),
            topic: options.joint_topic.clone(),
            present: present(),
        });
    }
    let (tactile_topic, tactile_conns) = options
        .tactile_topics
        .iter()
        .map(|t| (t.clone(), conns_of(t)))
        .find(|(_, c)| !c.is_empty())
        .ok_or_else(|| BarrettReadError::MissingTopic {
            path: path.to_path_buf(),
            topic: options.tactile_topics.join(" or "),
            present: present(),
        })?;
    for id in &joint_conns {
        check_layout(
            path,
            &contents.conns[id],
            JOINT_STATE_TYPE,
            &JOINT_STATE_FIELDS,
        )?;
    }
    for id in &tactile_conns {
        check_layout(
            path,
            &contents.conns[id],
            TACTILE_ARRAY_TYPE,
            &TACTILE_ARRAY_FIELDS,
        )?;
    }
    let mut joints = Vec::new(); // (ns, sample)
    let mut tactile = Vec::new();
    for m in &contents.messages {
        let is_joint = joint_conns.contains(&m.conn);
        if !is_joint && !tactile_conns.contains(&m.conn) {
            continue;
        }
        let (topic, index) = if is_joint {
            (&options.joint_topic, joints.len())
        } else {
            (&tactile_topic, tactile.len())
        };
        let decode_err = |reason: String| BarrettReadError::Decode {
            path: path.to_path_buf(),
            topic: topic.clone(),
            index,
            bag_time_ns: m.bag_time_ns,
            reason,
        };
        let pick = |stamp: u64| match options.time {
            TimeSource::HeaderStamp => stamp,
            TimeSource::BagTime => m.bag_time_ns,
        };
        if is_joint {
            let (stamp, p, e) = decode_joint_state(&m.data).map_err(decode_err)?;
            joints.push((pick(stamp), stamp, p, e));
        } else {
            let (stamp, pads) = decode_tactile_array(&m.data).map_err(decode_err)?;
            tactile.push((pick(stamp), stamp, pads));
        }
    }
    if options.time == TimeSource::HeaderStamp {
        let unstamped = |topic: &str, n: usize| BarrettReadError::Decode {
            path: path.to_path_buf(),
            topic: topic.into(),
            index: 0,
            bag_time_ns: 0,
            reason: format!(
                "all {n} messages have header.stamp 0 (never set); read with TimeSource::BagTime"
            ),
        };
        if !joints.is_empty() && joints.iter().all(|j| j.1 == 0) {
            return Err(unstamped(&options.joint_topic, joints.len()));
        }
        if !tactile.is_empty() && tactile.iter().all(|t| t.1 == 0) {
            return Err(unstamped(&tactile_topic, tactile.len()));
        }
    }
    let t0 = if options.align.rebase_time {
        joints
            .iter()
            .map(|j| j.0)
            .chain(tactile.iter().map(|t| t.0))
            .min()
            .unwrap_or(0)
    } else {
        0
    };
    let secs = |ns: u64| (ns - t0) as f64 * 1e-9;
    Ok(BarrettStreams {
        joints: joints
            .into_iter()
            .map(|(ns, _, position_rad, effort_nm)| JointSample {
                time_s: secs(ns),
                position_rad,
                effort_nm,
            })
            .collect(),
        tactile: tactile
            .into_iter()
            .map(|(ns, _, pads)| TactileSample {
                time_s: secs(ns),
                pads,
            })
            .collect(),
    })
}

/// Read a ROS 1 bag of the Barrett Hand into a [`Recording`]: `/joint_states` and the
/// tactile topic decoded (module docs) and aligned by nearest timestamp
/// ([`super::barrett`]), with the metadata `options.meta`.
///
/// # Errors
/// As [`read_barrett_bag_streams`]; [`BarrettReadError::Align`] when the topics cannot be
/// aligned (an empty topic, a gap beyond the tolerance) or the recording is invalid (a NaN
/// cell).
pub fn read_barrett_bag(
    path: impl AsRef<Path>,
    options: &BagOptions,
) -> BarrettResult<(Recording, AlignReport)> {
    let path = path.as_ref();
    let streams = read_barrett_bag_streams(path, options)?;
    align(&streams, &options.align, options.meta.clone())
        .map_err(|e| BarrettReadError::align(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header(seq: u32, sec: u32, nsec: u32, frame: &str) -> Vec<u8> {
        let mut b = Vec::new();
        b.extend(seq.to_le_bytes());
        b.extend(sec.to_le_bytes());
        b.extend(nsec.to_le_bytes());
        b.extend((frame.len() as u32).to_le_bytes());
        b.extend(frame.as_bytes());
        b
    }

    fn joint_state(names: &[&str], pos: &[f64], vel: &[f64], eff: &[f64]) -> Vec<u8> {
        let mut b = header(7, 12, 500, "");
        b.extend((names.len() as u32).to_le_bytes());
        for n in names {
            b.extend((n.len() as u32).to_le_bytes());
            b.extend(n.as_bytes());
        }
        for a in [pos, vel, eff] {
            b.extend((a.len() as u32).to_le_bytes());
            for v in a {
                b.extend(v.to_le_bytes());
            }
        }
        b
    }

    fn tactile(sizes: [usize; 4]) -> Vec<u8> {
        let mut b = header(1, 3, 4, "bhand");
        for (k, n) in sizes.iter().enumerate() {
            b.extend((*n as u32).to_le_bytes());
            for c in 0..*n {
                b.extend(((k * 100 + c) as f32).to_le_bytes());
            }
        }
        b
    }

    #[test]
    fn joint_state_is_matched_by_name() {
        let mut names: Vec<&str> = JOINT_NAMES.to_vec();
        names.reverse();
        names.push("extra_joint");
        let pos: Vec<f64> = (0..9).map(|i| i as f64).collect();
        let eff: Vec<f64> = (0..9).map(|i| -(i as f64)).collect();
        let (stamp, p, e) = decode_joint_state(&joint_state(&names, &pos, &[], &eff)).unwrap();
        assert_eq!(stamp, 12_000_000_500);
        // JOINT_NAMES[0] is at index 7 of the reversed list.
        assert_eq!(p[0], 7.0);
        assert_eq!(p[7], 0.0);
        assert_eq!(e[0], -7.0);
    }

    #[test]
    fn joint_state_errors() {
        let names = JOINT_NAMES.to_vec();
        let v8 = [0.5; 8];
        let ok = joint_state(&names, &v8, &v8, &v8);
        assert!(decode_joint_state(&ok).is_ok());
        let e = decode_joint_state(&ok[..ok.len() - 3]).unwrap_err();
        assert!(e.contains("inside effort"), "{e}");
        let mut extra = ok.clone();
        extra.push(0);
        assert!(
            decode_joint_state(&extra)
                .unwrap_err()
                .contains("1 bytes are left")
        );
        let e = decode_joint_state(&joint_state(&names[..7], &v8[..7], &[], &v8[..7])).unwrap_err();
        assert!(e.contains("no joint `bh_j33_joint`"), "{e}");
        let e = decode_joint_state(&joint_state(&names, &v8, &[], &[])).unwrap_err();
        assert!(e.contains("0 efforts"), "{e}");
        assert!(decode_joint_state(&[]).unwrap_err().contains("header.seq"));
    }

    #[test]
    fn tactile_array_goes_to_pad_order() {
        let (stamp, pads) = decode_tactile_array(&tactile([24; 4])).unwrap();
        assert_eq!(stamp, 3_000_000_004);
        // palm (the message's 4th array) first, then finger1..3.
        assert_eq!(pads[0][0], 300.0);
        assert_eq!(pads[1][5], 5.0);
        assert_eq!(pads[3][23], 223.0);
        let e = decode_tactile_array(&tactile([24, 24, 23, 24])).unwrap_err();
        assert!(e.contains("`finger3` has 23 cells"), "{e}");
        let t = tactile([24; 4]);
        assert!(decode_tactile_array(&t[..t.len() - 1]).is_err());
    }

    #[test]
    fn definitions_are_compared_field_by_field() {
        let def = "Header header\n\n# array sensor of the finger 1\nfloat32[] finger1\nfloat32[] finger2\nfloat32[] finger3\nfloat32[] palm\n\n================================================================================\nMSG: std_msgs/Header\nuint32 seq\ntime stamp\nstring frame_id\n";
        let conn = |d: &str| Conn {
            topic: TACT_ARRAY_TOPIC.into(),
            msg_type: TACTILE_ARRAY_TYPE.into(),
            definition: d.into(),
        };
        let p = Path::new("x.bag");
        assert!(check_layout(p, &conn(def), TACTILE_ARRAY_TYPE, &TACTILE_ARRAY_FIELDS).is_ok());
        let other = def.replace("float32[] palm", "float64[] palm");
        let e = check_layout(p, &conn(&other), TACTILE_ARRAY_TYPE, &TACTILE_ARRAY_FIELDS)
            .unwrap_err()
            .to_string();
        assert!(e.contains("field 4 is `float64[] palm`"), "{e}");
        // No definition: the type name decides.
        assert!(check_layout(p, &conn(""), TACTILE_ARRAY_TYPE, &TACTILE_ARRAY_FIELDS).is_ok());
        assert!(check_layout(p, &conn(""), JOINT_STATE_TYPE, &JOINT_STATE_FIELDS).is_err());
        // Constants and comments are skipped.
        let js = "# comment\nuint8 CONST=3\nstd_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n";
        assert!(check_layout(p, &conn(js), JOINT_STATE_TYPE, &JOINT_STATE_FIELDS).is_ok());
    }
}
