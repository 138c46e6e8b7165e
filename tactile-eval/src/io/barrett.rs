//! The Barrett Hand's two recorded topics as streams, their alignment into
//! [`Recording`] frames, and the error type of the Barrett readers
//! ([`super::barrett_npz`], [`super::rosbag`]).
//!
//! Paper 3 (`../shared/papers/002_15507d4e1328afba.txt`, §2.1, §3.1) records `/joint_states`
//! and `/bhand_node/tact_array` at 200 Hz each. They are separate streams: one
//! [`JointSample`] per `sensor_msgs/JointState` and one [`TactileSample`] per
//! `bhand_controller/TactileArray`, each with its own time.
//!
//! # Alignment rule ([`align`])
//! 1. Each stream is sorted by time (stable: messages with equal times keep their order;
//!    [`AlignReport::reordered`] counts the messages that were out of order).
//! 2. The **reference** stream ([`AlignOptions::reference`], default the tactile stream) gives
//!    one frame per message, at that message's time.
//! 3. Each frame takes the message of the other stream **nearest in time**; on a tie, the
//!    earlier one (the value that was already published).
//! 4. When the nearest message is more than [`AlignOptions::max_gap_s`] away (default 7.5 ms,
//!    1.5 periods at 200 Hz), [`GapPolicy::Error`] (the default) fails with
//!    [`AlignError::Gap`] naming the frame's time and the gap; [`GapPolicy::Drop`] leaves
//!    the frame out and lists its time in [`AlignReport::dropped_s`]. Frames are never left
//!    out silently.
//! 5. Messages of the other stream nearest to no frame (the other stream ran faster, or
//!    longer) are counted in [`AlignReport::unused_other`]; with equal rates and a shared
//!    clock (the `bhand_node` stamps both messages of a cycle with the same time) it is 0.
//! 6. With [`AlignOptions::rebase_time`] (default), times are made relative to the earliest
//!    message of **either** stream, so the first frame of a bag is at (or near) 0 s.
//!
//! The recorded `bhand_node` publishes both messages of a control cycle with one
//! `header.stamp`, so on real data the nearest message is normally at 0 s distance.

use std::path::{Path, PathBuf};

use tactile_core::{Action, Frame, ObjectId, PadReading, Recording, Unit};
use tactile_hw::barrett::{CELLS_PER_PAD, DEVICE_NAME, JOINT_NAMES, PAD_NAMES};

use crate::EvalError;

/// Joints of the BH8-282 ([`JOINT_NAMES`]).
pub const N_JOINTS: usize = JOINT_NAMES.len();
/// Pads of the BH8-282 ([`PAD_NAMES`]).
pub const N_PADS: usize = PAD_NAMES.len();

/// One `/joint_states` message.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSample {
    /// Seconds (absolute or relative; see [`AlignOptions::rebase_time`]).
    pub time_s: f64,
    /// Joint positions, radians, in [`JOINT_NAMES`] order.
    pub position_rad: [f64; N_JOINTS],
    /// The `effort` field, N·m, in [`JOINT_NAMES`] order (fingertip torques; a finger's base
    /// joint repeats its tip's value, the spreads are 0).
    pub effort_nm: [f64; N_JOINTS],
}

/// One `/bhand_node/tact_array` message.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TactileSample {
    /// Seconds (absolute or relative; see [`AlignOptions::rebase_time`]).
    pub time_s: f64,
    /// Cell values, N/cm², of the pads in [`PAD_NAMES`] order (palm, finger1, finger2,
    /// finger3), each in the message's cell order.
    pub pads: [[f64; CELLS_PER_PAD]; N_PADS],
}

/// Both streams of one Barrett recording, as read from a file (not yet aligned).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BarrettStreams {
    /// `/joint_states` messages in file order.
    pub joints: Vec<JointSample>,
    /// `/bhand_node/tact_array` messages in file order.
    pub tactile: Vec<TactileSample>,
}

impl BarrettStreams {
    /// The streams of a Barrett [`Recording`] (one joint and one tactile sample per frame,
    /// both at the frame's time), e.g. a simulated one.
    ///
    /// # Errors
    /// [`AlignError::NotBarrett`] when a frame lacks one of the four pads, a pad has not 24
    /// values, or the frame has not 8 joint positions and 8 torques.
    pub fn from_recording(rec: &Recording) -> Result<Self, AlignError> {
        let mut s = BarrettStreams::default();
        for (i, f) in rec.frames.iter().enumerate() {
            let bad = |reason: String| AlignError::NotBarrett { frame: i, reason };
            let mut pads = [[0.0; CELLS_PER_PAD]; N_PADS];
            for (k, name) in PAD_NAMES.iter().enumerate() {
                let p = f.pad(name).ok_or_else(|| bad(format!("no pad `{name}`")))?;
                pads[k] = p.values.as_slice().try_into().map_err(|_| {
                    bad(format!(
                        "pad `{name}` has {} values, the Barrett's have {CELLS_PER_PAD}",
                        p.values.len()
                    ))
                })?;
            }
            let position_rad = f.joint_positions.as_slice().try_into().map_err(|_| {
                bad(format!(
                    "{} joint positions, the Barrett has {N_JOINTS}",
                    f.joint_positions.len()
                ))
            })?;
            let effort_nm = f.joint_torques.as_slice().try_into().map_err(|_| {
                bad(format!(
                    "{} joint torques, the Barrett's /joint_states has {N_JOINTS} efforts",
                    f.joint_torques.len()
                ))
            })?;
            s.joints.push(JointSample {
                time_s: f.time_s,
                position_rad,
                effort_nm,
            });
            s.tactile.push(TactileSample {
                time_s: f.time_s,
                pads,
            });
        }
        Ok(s)
    }
}

/// Which stream gives the frames ([`AlignOptions::reference`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Reference {
    /// One frame per tactile message (default).
    #[default]
    Tactile,
    /// One frame per joint-state message.
    Joints,
}

/// What to do with a frame whose nearest message of the other stream is too far.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GapPolicy {
    /// Fail with [`AlignError::Gap`] (default).
    #[default]
    Error,
    /// Leave the frame out and list its time in [`AlignReport::dropped_s`].
    Drop,
}

/// How the two streams are aligned (see the module docs for the rule).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlignOptions {
    /// The stream that gives the frames. Default [`Reference::Tactile`].
    pub reference: Reference,
    /// Largest distance in time to the other stream's nearest message, seconds. Default
    /// 0.0075 (1.5 periods at 200 Hz).
    pub max_gap_s: f64,
    /// What to do beyond `max_gap_s`. Default [`GapPolicy::Error`].
    pub gap_policy: GapPolicy,
    /// Make times relative to the earliest message of either stream. Default `true`.
    pub rebase_time: bool,
}

impl Default for AlignOptions {
    fn default() -> Self {
        Self {
            reference: Reference::Tactile,
            max_gap_s: 0.0075,
            gap_policy: GapPolicy::Error,
            rebase_time: true,
        }
    }
}

/// What [`align`] did, so nothing is lost silently.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AlignReport {
    /// Messages of the reference stream.
    pub n_reference: usize,
    /// Messages of the other stream.
    pub n_other: usize,
    /// Frames made (`n_reference - dropped_s.len()`).
    pub n_frames: usize,
    /// Messages of the other stream that were nearest to no frame.
    pub unused_other: usize,
    /// Messages (of both streams) that were not in time order in the file.
    pub reordered: usize,
    /// Largest distance between a frame and the message it took, seconds.
    pub max_gap_s: f64,
    /// Times (after rebasing) of the reference messages left out by [`GapPolicy::Drop`].
    pub dropped_s: Vec<f64>,
}

/// The metadata of a recording that neither topic carries.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordingMeta {
    /// [`Recording::device`]; default [`DEVICE_NAME`].
    pub device: String,
    /// [`Recording::object`]; default `None`.
    pub object: Option<ObjectId>,
    /// [`Recording::action`]; default empty.
    pub action: Action,
    /// [`Recording::trial`]; default 0.
    pub trial: u32,
}

impl Default for RecordingMeta {
    fn default() -> Self {
        Self {
            device: DEVICE_NAME.into(),
            object: None,
            action: Action::default(),
            trial: 0,
        }
    }
}

impl RecordingMeta {
    /// The metadata of `rec`.
    pub fn of(rec: &Recording) -> Self {
        Self {
            device: rec.device.clone(),
            object: rec.object.clone(),
            action: rec.action.clone(),
            trial: rec.trial,
        }
    }
}

/// Why two streams cannot be aligned into a recording.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum AlignError {
    /// A stream has no message.
    #[error("the {stream} stream has no message; a Barrett recording needs both topics")]
    EmptyStream {
        /// `"tactile"` or `"joint"`.
        stream: &'static str,
    },
    /// A time is NaN or infinite.
    #[error("message {index} of the {stream} stream has time {time_s}; times must be finite")]
    BadTime {
        /// `"tactile"` or `"joint"`.
        stream: &'static str,
        /// Index in file order.
        index: usize,
        /// The time.
        time_s: f64,
    },
    /// A frame's nearest message of the other stream is beyond the tolerance.
    #[error(
        "the frame at {time_s} s has its nearest {other} message {gap_s} s away (more than max_gap_s = {max_gap_s} s); raise max_gap_s, or set GapPolicy::Drop to leave such frames out (they are listed in the AlignReport)"
    )]
    Gap {
        /// Time of the frame (after rebasing).
        time_s: f64,
        /// Distance to the nearest message of the other stream, seconds.
        gap_s: f64,
        /// The tolerance.
        max_gap_s: f64,
        /// `"tactile"` or `"joint"`.
        other: &'static str,
    },
    /// Every frame was dropped.
    #[error(
        "every one of the {n_reference} frames is more than max_gap_s = {max_gap_s} s from the other stream; the topics do not overlap in time"
    )]
    NoFrames {
        /// Messages of the reference stream.
        n_reference: usize,
        /// The tolerance.
        max_gap_s: f64,
    },
    /// `max_gap_s` is negative or NaN.
    #[error("max_gap_s must be a non-negative number, got {0}")]
    BadTolerance(f64),
    /// A recording is not of the Barrett's shape (for the writer).
    #[error("frame {frame} is not a Barrett frame: {reason}")]
    NotBarrett {
        /// Frame index.
        frame: usize,
        /// What is wrong.
        reason: String,
    },
    /// The aligned recording fails [`Recording::validate`] (a NaN value, ...).
    #[error("the aligned recording is invalid: {0}")]
    Invalid(#[from] tactile_core::Error),
}

/// Errors of the Barrett readers and writers; every variant names its file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BarrettReadError {
    /// I/O on the file.
    #[error("I/O error on {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// The output exists and `force` was not given.
    #[error("{} already exists; pass force to overwrite it", path.display())]
    WouldOverwrite {
        /// The existing file.
        path: PathBuf,
    },
    /// An `.npz` lacks an array.
    #[error("{}: no array `{}` (the {what}); the file has {}", path.display(), tactile_core::quote::quote(.key), tactile_core::quote::shorten_quotes(&format!("{:?}", .present)))]
    MissingKey {
        /// The file.
        path: PathBuf,
        /// The missing key.
        key: String,
        /// What the key holds.
        what: &'static str,
        /// The keys present.
        present: Vec<String>,
    },
    /// An array has the wrong shape.
    #[error("{}: array `{key}` has shape {got:?}, expected {expected}", path.display())]
    WrongShape {
        /// The file.
        path: PathBuf,
        /// The array.
        key: String,
        /// The expected shape, e.g. `(T, 24)`.
        expected: String,
        /// The shape found.
        got: Vec<usize>,
    },
    /// An array has an unsupported dtype.
    #[error("{}: array `{key}` has dtype {}, supported: {supported}", path.display(), tactile_core::quote::quote(.dtype))]
    WrongDtype {
        /// The file.
        path: PathBuf,
        /// The array.
        key: String,
        /// The dtype found (NumPy descriptor).
        dtype: String,
        /// The dtypes accepted.
        supported: &'static str,
    },
    /// Two arrays of one topic disagree in length.
    #[error(
        "{}: `{key_a}` has {len_a} rows but `{key_b}` has {len_b}; the arrays of one topic need one row per message",
        path.display()
    )]
    LengthMismatch {
        /// The file.
        path: PathBuf,
        /// First array.
        key_a: String,
        /// Its length.
        len_a: usize,
        /// Second array.
        key_b: String,
        /// Its length.
        len_b: usize,
    },
    /// The file is truncated or corrupt (zip, `.npy` inside it, bag records).
    #[error("{}: truncated or corrupt: {}", path.display(), tactile_core::quote::shorten_quotes(.reason))]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// Where it broke and how.
        reason: String,
    },
    /// A bag lacks a topic.
    #[error("{}: no topic `{topic}`; the bag has {}", path.display(), tactile_core::quote::shorten_quotes(&format!("{:?}", .present)))]
    MissingTopic {
        /// The file.
        path: PathBuf,
        /// The missing topic.
        topic: String,
        /// The topics present, with their message types.
        present: Vec<String>,
    },
    /// A topic's messages are not of the layout this reader decodes.
    #[error("{}: topic `{topic}` ({}): {}", path.display(), tactile_core::quote::quote(.msg_type), tactile_core::quote::shorten_quotes(.reason))]
    MessageLayout {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// Its message type.
        msg_type: String,
        /// What differs from the expected layout.
        reason: String,
    },
    /// One message could not be decoded.
    #[error("{}: message {index} of `{topic}` (bag time {bag_time_ns} ns): {}", path.display(), tactile_core::quote::shorten_quotes(.reason))]
    Decode {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// Index of the message within its topic (file order).
        index: usize,
        /// Receive time of the message in the bag, nanoseconds since the epoch.
        bag_time_ns: u64,
        /// What is wrong.
        reason: String,
    },
    /// The metadata array of an `.npz` is not the expected JSON.
    #[error("{}: array `metadata`: {}", path.display(), tactile_core::quote::shorten_quotes(.reason))]
    Metadata {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// The streams cannot be aligned, or the recording is not valid.
    #[error("{}: {source}", path.display())]
    Align {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: AlignError,
    },
}

/// `Result` of the Barrett readers.
pub type BarrettResult<T> = std::result::Result<T, BarrettReadError>;

impl BarrettReadError {
    pub(crate) fn io(path: &Path, source: std::io::Error) -> Self {
        BarrettReadError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    pub(crate) fn corrupt(path: &Path, reason: impl Into<String>) -> Self {
        BarrettReadError::Corrupt {
            path: path.to_path_buf(),
            reason: reason.into(),
        }
    }

    pub(crate) fn align(path: &Path, source: AlignError) -> Self {
        BarrettReadError::Align {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// So the readers compose with the rest of the crate (`?` in a function returning
/// [`crate::Result`]): I/O and overwrite keep their variants, everything else becomes an
/// [`EvalError::Format`] (line 0) with the full message.
impl From<BarrettReadError> for EvalError {
    fn from(e: BarrettReadError) -> Self {
        match e {
            BarrettReadError::Io { path, source } => EvalError::Io { path, source },
            BarrettReadError::WouldOverwrite { path } => EvalError::WouldOverwrite { path },
            other => {
                let path = match &other {
                    BarrettReadError::MissingKey { path, .. }
                    | BarrettReadError::WrongShape { path, .. }
                    | BarrettReadError::WrongDtype { path, .. }
                    | BarrettReadError::LengthMismatch { path, .. }
                    | BarrettReadError::Corrupt { path, .. }
                    | BarrettReadError::MissingTopic { path, .. }
                    | BarrettReadError::MessageLayout { path, .. }
                    | BarrettReadError::Decode { path, .. }
                    | BarrettReadError::Metadata { path, .. }
                    | BarrettReadError::Align { path, .. } => path.clone(),
                    BarrettReadError::Io { path, .. }
                    | BarrettReadError::WouldOverwrite { path } => path.clone(),
                };
                let reason = other.to_string();
                // The message starts with the path already; keep only what follows it.
                let prefix = format!("{}: ", path.display());
                let reason = reason
                    .strip_prefix(&prefix)
                    .map(str::to_string)
                    .unwrap_or(reason);
                EvalError::Format {
                    path,
                    line: 0,
                    reason,
                }
            }
        }
    }
}

/// Sort indices of `times` stably by time; returns them and how many messages were out of
/// order (not at their sorted position).
fn sorted_order(times: &[f64]) -> (Vec<usize>, usize) {
    let mut idx: Vec<usize> = (0..times.len()).collect();
    idx.sort_by(|&a, &b| times[a].total_cmp(&times[b]));
    let moved = idx.iter().enumerate().filter(|(i, j)| *i != **j).count();
    (idx, moved)
}

fn check_times(times: &[f64], stream: &'static str) -> Result<(), AlignError> {
    if times.is_empty() {
        return Err(AlignError::EmptyStream { stream });
    }
    if let Some((index, &time_s)) = times.iter().enumerate().find(|(_, t)| !t.is_finite()) {
        return Err(AlignError::BadTime {
            stream,
            index,
            time_s,
        });
    }
    Ok(())
}

/// Align the two streams into a [`Recording`] by nearest timestamp (the rule is in the
/// module docs) and validate it.
///
/// Frames hold the four pads in [`PAD_NAMES`] order ([`Unit::NewtonsPerCm2`]), the eight
/// joint positions and the eight efforts (as [`Frame::joint_torques`]).
///
/// # Errors
/// [`AlignError`]: an empty stream, a non-finite time, a gap beyond the tolerance (with
/// [`GapPolicy::Error`]), no frame left, a bad tolerance, an invalid recording.
///
/// ```
/// use tactile_eval::io::barrett::{align, AlignOptions, BarrettStreams, JointSample,
///     RecordingMeta, TactileSample};
/// let j = |t: f64| JointSample { time_s: t, position_rad: [t; 8], effort_nm: [0.0; 8] };
/// let s = BarrettStreams {
///     joints: vec![j(10.000), j(10.005), j(10.010)],
///     tactile: vec![TactileSample { time_s: 10.006, pads: [[1.0; 24]; 4] }],
/// };
/// let (rec, report) = align(&s, &AlignOptions::default(), RecordingMeta::default()).unwrap();
/// assert_eq!(rec.frames.len(), 1);
/// assert!((rec.frames[0].time_s - 0.006).abs() < 1e-9); // rebased on the first joint message
/// assert_eq!(rec.frames[0].joint_positions[0], 10.005); // the nearest joint message
/// assert_eq!(report.unused_other, 2);
/// ```
pub fn align(
    streams: &BarrettStreams,
    options: &AlignOptions,
    meta: RecordingMeta,
) -> Result<(Recording, AlignReport), AlignError> {
    if options.max_gap_s.is_nan() || options.max_gap_s < 0.0 {
        return Err(AlignError::BadTolerance(options.max_gap_s));
    }
    let jt: Vec<f64> = streams.joints.iter().map(|s| s.time_s).collect();
    let tt: Vec<f64> = streams.tactile.iter().map(|s| s.time_s).collect();
    check_times(&jt, "joint")?;
    check_times(&tt, "tactile")?;
    let (j_order, j_moved) = sorted_order(&jt);
    let (t_order, t_moved) = sorted_order(&tt);
    let t0 = if options.rebase_time {
        jt[j_order[0]].min(tt[t_order[0]])
    } else {
        0.0
    };
    let (ref_order, ref_t, other_order, other_t, other_name) = match options.reference {
        Reference::Tactile => (&t_order, &tt, &j_order, &jt, "joint"),
        Reference::Joints => (&j_order, &jt, &t_order, &tt, "tactile"),
    };
    let mut used = vec![false; other_order.len()];
    let mut report = AlignReport {
        n_reference: ref_order.len(),
        n_other: other_order.len(),
        reordered: j_moved + t_moved,
        ..AlignReport::default()
    };
    let mut frames = Vec::with_capacity(ref_order.len());
    // `k` walks the sorted other stream: the last position whose time is <= the frame's.
    let mut k = 0usize;
    for &r in ref_order {
        let t = ref_t[r];
        while k + 1 < other_order.len() && other_t[other_order[k + 1]] <= t {
            k += 1;
        }
        // Candidates: k (at or before t, unless t precedes every message) and k + 1 (after).
        let mut best = k;
        if k + 1 < other_order.len() {
            let before = (t - other_t[other_order[k]]).abs();
            let after = (other_t[other_order[k + 1]] - t).abs();
            if after < before {
                best = k + 1;
            }
        }
        let o = other_order[best];
        let gap = (other_t[o] - t).abs();
        let time_s = t - t0;
        if gap > options.max_gap_s {
            match options.gap_policy {
                GapPolicy::Error => {
                    return Err(AlignError::Gap {
                        time_s,
                        gap_s: gap,
                        max_gap_s: options.max_gap_s,
                        other: other_name,
                    });
                }
                GapPolicy::Drop => {
                    report.dropped_s.push(time_s);
                    continue;
                }
            }
        }
        used[best] = true;
        report.max_gap_s = report.max_gap_s.max(gap);
        let (js, ts) = match options.reference {
            Reference::Tactile => (&streams.joints[o], &streams.tactile[r]),
            Reference::Joints => (&streams.joints[r], &streams.tactile[o]),
        };
        frames.push(Frame {
            time_s,
            pads: PAD_NAMES
                .iter()
                .zip(&ts.pads)
                .map(|(name, v)| PadReading {
                    pad: (*name).into(),
                    unit: Unit::NewtonsPerCm2,
                    values: v.to_vec(),
                })
                .collect(),
            joint_positions: js.position_rad.to_vec(),
            joint_torques: js.effort_nm.to_vec(),
        });
    }
    if frames.is_empty() {
        return Err(AlignError::NoFrames {
            n_reference: report.n_reference,
            max_gap_s: options.max_gap_s,
        });
    }
    report.n_frames = frames.len();
    report.unused_other = used.iter().filter(|u| !**u).count();
    let rec = Recording {
        device: meta.device,
        object: meta.object,
        action: meta.action,
        trial: meta.trial,
        frames,
    };
    rec.validate()?;
    // Joint values are not covered by `validate`; a NaN there would poison every feature.
    for (i, f) in rec.frames.iter().enumerate() {
        if let Some((col, &value)) = f
            .joint_positions
            .iter()
            .chain(&f.joint_torques)
            .enumerate()
            .find(|(_, v)| !v.is_finite())
        {
            return Err(AlignError::Invalid(tactile_core::Error::NonFinite {
                what: "joint positions then efforts".into(),
                row: i,
                col,
                value,
            }));
        }
    }
    Ok((rec, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn j(t: f64, v: f64) -> JointSample {
        JointSample {
            time_s: t,
            position_rad: [v; N_JOINTS],
            effort_nm: [0.0; N_JOINTS],
        }
    }

    fn tac(t: f64, v: f64) -> TactileSample {
        TactileSample {
            time_s: t,
            pads: [[v; CELLS_PER_PAD]; N_PADS],
        }
    }

    fn opts() -> AlignOptions {
        AlignOptions::default()
    }

    #[test]
    fn empty_streams_and_bad_times_are_errors() {
        let s = BarrettStreams {
            joints: vec![],
            tactile: vec![tac(0.0, 1.0)],
        };
        assert!(matches!(
            align(&s, &opts(), RecordingMeta::default()),
            Err(AlignError::EmptyStream { stream: "joint" })
        ));
        let s = BarrettStreams {
            joints: vec![j(0.0, 0.0)],
            tactile: vec![],
        };
        assert!(matches!(
            align(&s, &opts(), RecordingMeta::default()),
            Err(AlignError::EmptyStream { stream: "tactile" })
        ));
        let s = BarrettStreams {
            joints: vec![j(0.0, 0.0), j(f64::NAN, 0.0)],
            tactile: vec![tac(0.0, 1.0)],
        };
        assert!(matches!(
            align(&s, &opts(), RecordingMeta::default()),
            Err(AlignError::BadTime { index: 1, .. })
        ));
        let s = BarrettStreams {
            joints: vec![j(0.0, 0.0)],
            tactile: vec![tac(0.0, 1.0)],
        };
        let o = AlignOptions {
            max_gap_s: -1.0,
            ..opts()
        };
        assert!(matches!(
            align(&s, &o, RecordingMeta::default()),
            Err(AlignError::BadTolerance(_))
        ));
    }

    #[test]
    fn nearest_wins_and_ties_take_the_earlier_message() {
        let s = BarrettStreams {
            joints: vec![j(0.0, 0.0), j(0.010, 1.0)],
            tactile: vec![tac(0.004, 0.0), tac(0.005, 0.0), tac(0.006, 0.0)],
        };
        let (rec, rep) = align(&s, &opts(), RecordingMeta::default()).unwrap();
        let picked: Vec<f64> = rec.frames.iter().map(|f| f.joint_positions[0]).collect();
        assert_eq!(picked, [0.0, 0.0, 1.0]);
        assert_eq!(rep.unused_other, 0);
        assert_eq!(rep.n_frames, 3);
        assert!((rep.max_gap_s - 0.005).abs() < 1e-12);
        // Frames before the first and after the last joint message take the end ones.
        let s = BarrettStreams {
            joints: vec![j(1.0, 5.0), j(1.005, 6.0)],
            tactile: vec![tac(0.998, 0.0), tac(1.007, 0.0)],
        };
        let (rec, _) = align(&s, &opts(), RecordingMeta::default()).unwrap();
        let picked: Vec<f64> = rec.frames.iter().map(|f| f.joint_positions[0]).collect();
        assert_eq!(picked, [5.0, 6.0]);
        assert!(rec.frames[0].time_s.abs() < 1e-15); // rebased on the tactile message at 0.998
    }

    #[test]
    fn gaps_fail_by_default_and_are_listed_when_dropped() {
        let s = BarrettStreams {
            joints: vec![j(0.0, 0.0), j(0.005, 0.0)],
            tactile: vec![tac(0.0, 1.0), tac(0.005, 1.0), tac(0.5, 1.0)],
        };
        let e = align(&s, &opts(), RecordingMeta::default()).unwrap_err();
        assert!(
            matches!(e, AlignError::Gap { time_s, .. } if (time_s - 0.5).abs() < 1e-12),
            "{e}"
        );
        assert!(e.to_string().contains("GapPolicy::Drop"));
        let o = AlignOptions {
            gap_policy: GapPolicy::Drop,
            ..opts()
        };
        let (rec, rep) = align(&s, &o, RecordingMeta::default()).unwrap();
        assert_eq!(rec.frames.len(), 2);
        assert_eq!(rep.dropped_s, vec![0.5]);
        // Nothing overlaps: an error, not an empty recording.
        let s = BarrettStreams {
            joints: vec![j(0.0, 0.0)],
            tactile: vec![tac(10.0, 1.0)],
        };
        assert!(matches!(
            align(&s, &o, RecordingMeta::default()),
            Err(AlignError::NoFrames { .. })
        ));
    }

    #[test]
    fn out_of_order_messages_are_sorted_and_counted() {
        let s = BarrettStreams {
            joints: vec![j(0.005, 2.0), j(0.0, 1.0)],
            tactile: vec![tac(0.005, 0.0), tac(0.0, 0.0)],
        };
        let (rec, rep) = align(&s, &opts(), RecordingMeta::default()).unwrap();
        assert_eq!(rep.reordered, 4);
        assert_eq!(rec.frames[0].joint_positions[0], 1.0);
        assert_eq!(rec.frames[1].joint_positions[0], 2.0);
        assert_eq!(rec.frames[1].time_s, 0.005);
    }

    #[test]
    fn joint_reference_and_nan_values() {
        let s = BarrettStreams {
            joints: vec![j(0.0, 0.0), j(0.005, 0.0), j(0.010, 0.0)],
            tactile: vec![tac(0.005, 3.0)],
        };
        let o = AlignOptions {
            reference: Reference::Joints,
            ..opts()
        };
        let (rec, rep) = align(&s, &o, RecordingMeta::default()).unwrap();
        assert_eq!(rec.frames.len(), 3);
        assert_eq!(rep.unused_other, 0);
        assert!(rec.frames.iter().all(|f| f.pads[0].values[0] == 3.0));
        let s = BarrettStreams {
            joints: vec![j(0.0, f64::NAN)],
            tactile: vec![tac(0.0, 3.0)],
        };
        assert!(matches!(
            align(&s, &opts(), RecordingMeta::default()),
            Err(AlignError::Invalid(_))
        ));
        let s = BarrettStreams {
            joints: vec![j(0.0, 0.0)],
            tactile: vec![tac(0.0, f64::INFINITY)],
        };
        assert!(matches!(
            align(&s, &opts(), RecordingMeta::default()),
            Err(AlignError::Invalid(_))
        ));
    }

    #[test]
    fn from_recording_rejects_other_devices() {
        let rec = Recording {
            device: "x".into(),
            object: None,
            action: Action::default(),
            trial: 0,
            frames: vec![Frame::default()],
        };
        assert!(matches!(
            BarrettStreams::from_recording(&rec),
            Err(AlignError::NotBarrett { frame: 0, .. })
        ));
    }

    #[test]
    fn eval_error_conversion_keeps_the_path() {
        let e = BarrettReadError::MissingTopic {
            path: "a.bag".into(),
            topic: "/joint_states".into(),
            present: vec![],
        };
        let e: EvalError = e.into();
        match e {
            EvalError::Format { path, reason, .. } => {
                assert_eq!(path, PathBuf::from("a.bag"));
                assert!(reason.starts_with("no topic"), "{reason}");
            }
            other => panic!("{other:?}"),
        }
    }
}
